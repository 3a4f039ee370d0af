#!/usr/bin/env bash
# On-demand benchmarks (see README.md here). Usage:
#   Testing/Benchmarks/run_benchmarks.sh [BUILD_DIR] [what...]
# what: ratio stages isa sweep threads accuracy estimators meshlab (default: all but isa and
# estimators, which take minutes); PYTHON names an interpreter with
# pymeshlab for the meshlab part (default python3). Prints one line per
# measurement; copy the results into RESULTS.md with the date and CPU model.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$here/build}"; shift || true
what="${*:-ratio stages sweep threads accuracy meshlab}"
bench="$build/bin/itao_benchmark"
bunny="$here/Data/bunny.obj"
if [ ! -x "$bench" ]; then
  cmake -S "$here" -B "$build" -DITAO_BUILD_BENCHMARKS=ON >/dev/null && cmake --build "$build" --target itao_benchmark || exit 1
fi
echo "# $(date -u +%F) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //') ($(nproc) threads)"

. "$here/Testing/Benchmarks/common.sh" # field, median
# filter / bare (and filter / bare-depth, Embree) for one backend and settings: REPEAT (default
# 5) interleaved runs of each, as the machine this was written on is shared and runs spread by
# +-15 %; prints every run and the ratio of the medians.
ratio() {
  local modes="filter bare" m i line
  case " $* " in *" embree "*) modes="filter bare bare-depth" ;; esac
  local tmp; tmp=$(mktemp -d)
  for i in $(seq "${REPEAT:-5}"); do
    for m in $modes; do
      line=$("$bench" "$@" --mode $m) || { rm -rf "$tmp"; return; }
      echo "$line"; echo "$line" | field total >>"$tmp/$m"; echo "$line" | field cpu >>"$tmp/$m.cpu"
    done
  done
  for m in $modes; do echo "median $m $(median <"$tmp/$m") s"; done
  awk -v f="$(median <"$tmp/filter")" -v b="$(median <"$tmp/bare")" \
    'BEGIN { printf "ratio filter/bare = %.3f\n", f / b }'
  awk -v f="$(median <"$tmp/filter.cpu")" -v b="$(median <"$tmp/bare.cpu")" \
    'BEGIN { printf "cpu ratio filter/bare = %.3f (CPU seconds of every thread)\n", f / b }'
  if [ -f "$tmp/bare-depth" ]; then
    awk -v f="$(median <"$tmp/filter")" -v b="$(median <"$tmp/bare-depth")" \
      'BEGIN { printf "ratio filter/bare-depth = %.3f\n", f / b }'
  fi
  rm -rf "$tmp"
}

for w in $what; do
  case $w in
    ratio)
      for be in embree osmesa egl; do ratio "$bunny" --backend $be; done ;;
    stages) # the per-view work on one thread, stage by stage
      "$bench" "$bunny" --backend embree --mode stages ;;
    isa) # the vector paths (ITAO_VECTOR_ISA chooses them), interleaved: stages, then the filter
      for i in $(seq "${REPEAT:-5}"); do
        for isa in avx512-wide avx512 avx2 sse2; do
          for m in stages filter; do
            echo "ITAO_VECTOR_ISA=$isa $(ITAO_VECTOR_ISA=$isa "$bench" "$bunny" --backend embree --mode $m)"
          done
        done
      done ;;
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
