#!/usr/bin/env bash
# GPU check of the EGL backend (issue 25): builds ITAO, runs the EGL backend
# against OSMesa and Embree on the bunny and on a large mesh (a bundled mesh
# subdivided, by default the cup's 6,144 triangles split 18 x 18 into
# 1,990,656), checks that their InformationAO and PMI agree, and prints the
# times per view. Needs no network: only the repository, the Debian packages
# of .ci/packages.txt and python3. Exit status 0 when every comparison agrees,
# 1 on disagreement or on a failed run, 2 when the build fails.
#
# Usage: Testing/Benchmarks/gpu_check.sh
# Environment (all optional):
#   GPU_CHECK_BUILD=0          use the build in ITAO_BUILD_DIR as it is (default: bash .ci/build
#                              with -DITAO_BUILD_BENCHMARKS=ON)
#   ITAO_BUILD_DIR=DIR         the build (default: ./build)
#   GPU_CHECK_DIR=DIR          where the meshes and outputs go (default: a new temporary folder)
#   GPU_CHECK_LARGE=FILE:N     the large mesh: Data/FILE with every triangle split N x N
#                              (default cup.obj:18); FILE:1 is the mesh as it is
#   GPU_CHECK_SUBDIVISION=S    viewpoint icosphere level (default 3: 642 views)
#   GPU_CHECK_RESOLUTION=R     pixels a side per view (default 256)
#   GPU_CHECK_MAX_RMS=X        largest RMS difference of the cell InformationAO (default 0.02,
#                              issue 7's accuracy target)
#   GPU_CHECK_MIN_PMI_R=X      smallest Pearson correlation of the cell PMI (default 0.99)
#   GPU_CHECK_REQUIRE_NVIDIA=1 fail unless EGL renders on an NVIDIA GPU (default: 1 when
#                              nvidia-smi lists a GPU, else 0)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${ITAO_BUILD_DIR:-$here/build}"
work="${GPU_CHECK_DIR:-$(mktemp -d -t itao-gpu-check.XXXXXX)}"
large="${GPU_CHECK_LARGE:-cup.obj:18}"
subdivision="${GPU_CHECK_SUBDIVISION:-3}"
resolution="${GPU_CHECK_RESOLUTION:-256}"
max_rms="${GPU_CHECK_MAX_RMS:-0.02}"
min_r="${GPU_CHECK_MIN_PMI_R:-0.99}"
mkdir -p "$work"

gpus="$(nvidia-smi -L 2>/dev/null || true)"
require_nvidia="${GPU_CHECK_REQUIRE_NVIDIA:-$([ -n "$gpus" ] && echo 1 || echo 0)}"
echo "== gpu_check: $(date -u +%FT%TZ), $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo '?')"
echo "   CPU: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores"
echo "   GPU: ${gpus:-none listed by nvidia-smi (EGL takes what it finds, e.g. llvmpipe)}"

if [ "${GPU_CHECK_BUILD:-1}" != 0 ]; then
  echo "== building into $build"
  ITAO_BUILD_DIR="$build" ITAO_CMAKE_ARGS="-DITAO_BUILD_BENCHMARKS=ON ${ITAO_CMAKE_ARGS:-}" \
    bash "$here/.ci/build" > "$work/build.log" 2>&1 || { tail -30 "$work/build.log"; exit 2; }
fi
itao="$build/bin/itao"
bench="$build/bin/itao_benchmark"
for tool in "$itao" "$bench"; do
  [ -x "$tool" ] || { echo "error: $tool is missing (configure with -DITAO_BUILD_BENCHMARKS=ON)" >&2; exit 2; }
done

# The large mesh: every triangle of Data/FILE split N x N, the points of a
# shared edge computed once (so a closed mesh stays closed).
large_file="${large%%:*}"
large_split="${large##*:}"
large_mesh="$work/${large_file%.obj}-x$((large_split * large_split)).obj"
python3 "$here/Testing/Benchmarks/split_mesh.py" "$here/Data/$large_file" "$large_split" "$large_mesh"

status=0
fail() { echo "DISAGREE: $*"; status=1; }

# The default backend, auto, must pick EGL where EGL renders on a GPU.
auto_line="$("$itao" "$here/Data/cup.obj" -o "$work/cup-auto.vtp" --subdivision 0 \
  --resolution 64 2>&1 | grep '^itao:' || true)"
echo "== the default backend (auto): ${auto_line:-did not run}"
if [ "$require_nvidia" = 1 ] && ! grep -q ', EGL, ' <<<"$auto_line"; then
  fail "the default backend (auto) did not pick EGL on this GPU: $auto_line"
fi

# run MESH NAME BACKEND: the itao output NAME-BACKEND.vtp, and the filter's and
# the bare loop's times per view.
run() {
  local mesh="$1" name="$2" backend="$3" out summary bare desc
  out="$work/$name-$backend.vtp"
  summary="$("$itao" "$mesh" -o "$out" --backend "$backend" --subdivision "$subdivision" \
    --resolution "$resolution" 2>&1 | grep '^itao:' || true)"
  bare="$("$bench" "$mesh" --backend "$backend" --mode bare --subdivision "$subdivision" \
    --resolution "$resolution" 2>"$work/$name-$backend-bare.err" || true)"
  desc="$(sed -n 's/^itao_benchmark: //p' "$work/$name-$backend-bare.err" | head -1)"
  if [ -z "$summary" ] || [ -z "$bare" ]; then
    fail "$name $backend did not run: $(tail -2 "$work/$name-$backend-bare.err")"
    return
  fi
  python3 - "$name" "$backend" "$summary" "$bare" <<'PY'
import re, sys
name, backend, summary, bare = sys.argv[1:]
views = int(re.search(r'(\d+) views', summary).group(1))
filt = float(re.search(r', ([0-9.]+) s,', summary).group(1))
field = dict(kv.split('=') for kv in bare.split() if '=' in kv)
print(f"   {name:>10} {backend:>7}  filter {filt:8.3f} s = {1000 * filt / views:8.3f} ms/view   "
      f"bare: setup {float(field['setup']):7.3f} s, visibility {float(field['visibility']):8.3f} s "
      f"= {float(field['per_view_ms']):8.3f} ms/view ({views} views)")
PY
  echo "              $backend: $desc"
  if [ "$backend" = egl ] && [ "$require_nvidia" = 1 ] && ! grep -qi nvidia <<<"$desc"; then
    fail "EGL did not render on an NVIDIA GPU: $desc"
  fi
}

compare() {
  pvpython "$here/Testing/Benchmarks/compare_outputs.py" "$1" "$2" "$max_rms" "$min_r" || fail "$(basename "$1") vs $(basename "$2")"
}

for entry in "bunny:$here/Data/bunny.obj" "$(basename "${large_mesh%.obj}"):$large_mesh"; do
  name="${entry%%:*}"
  mesh="${entry#*:}"
  echo "== $name ($(grep -c '^f ' "$mesh") triangles)"
  for backend in egl osmesa embree; do
    run "$mesh" "$name" "$backend"
  done
  for other in osmesa embree; do
    [ -f "$work/$name-egl.vtp" ] && [ -f "$work/$name-$other.vtp" ] && compare "$work/$name-egl.vtp" "$work/$name-$other.vtp"
  done
  [ -f "$work/$name-osmesa.vtp" ] && [ -f "$work/$name-embree.vtp" ] &&
    { pvpython "$here/Testing/Benchmarks/compare_outputs.py" "$work/$name-osmesa.vtp" "$work/$name-embree.vtp" "$max_rms" "$min_r" || true; }
done
echo "== outputs in $work"
[ $status = 0 ] && echo "== gpu_check: every comparison agrees" || echo "== gpu_check: DISAGREEMENT (see above)"
exit $status
