#!/usr/bin/env bash
# On-demand benchmarks (see README.md here). Usage:
#   Testing/Benchmarks/run_benchmarks.sh [BUILD_DIR] [what...]
# what: ratio sweep threads accuracy estimators meshlab (default: all but estimators, which
# takes minutes); PYTHON names an interpreter with
# pymeshlab for the meshlab part (default python3). Prints one line per
# measurement; copy the results into RESULTS.md with the date and CPU model.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$here/build}"; shift || true
what="${*:-ratio sweep threads accuracy meshlab}"
bench="$build/bin/itao_benchmark"
bunny="$here/Data/bunny.obj"
if [ ! -x "$bench" ]; then
  cmake -S "$here" -B "$build" -DITAO_BUILD_BENCHMARKS=ON >/dev/null && cmake --build "$build" --target itao_benchmark || exit 1
fi
echo "# $(date -u +%F) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //') ($(nproc) threads)"

ratio() { # filter / bare for one backend and settings
  local f b
  f=$("$bench" "$@" --mode filter) || return
  b=$("$bench" "$@" --mode bare) || return
  echo "$f"; echo "$b"
  awk -v f="$f" -v b="$b" 'BEGIN {
    split(f, x, "total="); split(x[2], y, " "); split(b, u, "total="); split(u[2], w, " ");
    printf "ratio filter/bare = %.3f\n", y[1] / w[1] }'
}

for w in $what; do
  case $w in
    ratio)
      for be in embree osmesa egl; do ratio "$bunny" --backend $be; done
      "$bench" "$bunny" --backend embree --mode bare-depth ;;
    sweep) # about 10k, 70k, 280k, 1.1M, 4.4M triangles
      "$bench" "$bunny" --backend embree --decimate 10000 --mode filter
      for k in 0 1 2 3; do "$bench" "$bunny" --backend embree --refine $k --mode filter; done ;;
    threads) # the whole process on 1, 2, ... cores (taskset), Embree on as many threads
      for t in $(printf '%s\n' 1 2 "$(nproc)" | sort -un); do
        [ "$t" -le "$(nproc)" ] || continue
        echo "== $t core(s)"
        taskset -c "0-$((t - 1))" "$bench" "$bunny" --backend embree --threads $t --mode filter
        taskset -c "0-$((t - 1))" "$bench" "$bunny" --backend embree --threads $t --mode bare
      done ;;
    accuracy) # each resolution against 4x itself, both estimators
      for e in analytic pixels; do
        for r in 128 256 512; do
          "$bench" "$bunny" --backend embree --mode accuracy --resolution $r --estimator $e
        done
      done ;;
    estimators) # the analytic estimator against pixel counting at 2048^2 (the nearest to exact)
      for r in 256 1024; do
        "$bench" "$bunny" --backend embree --mode accuracy --resolution $r \
          --reference-resolution 2048 --reference-estimator pixels
      done ;;
    meshlab) # MeshLab's Embree AO, 642 rays per vertex (pip install pymeshlab)
      "${PYTHON:-python3}" - "$bunny" <<'PY' || echo "meshlab: pymeshlab not importable (pip install pymeshlab)"
import sys, time
import pymeshlab
ms = pymeshlab.MeshSet()
ms.load_new_mesh(sys.argv[1])
t = time.time()
ms.compute_scalar_ambient_occlusion(rays=642)
print("meshlab compute_scalar_ambient_occlusion rays=642 vertices=%d: %.3f s"
      % (ms.current_mesh().vertex_number(), time.time() - t))
PY
      ;;
  esac
done
