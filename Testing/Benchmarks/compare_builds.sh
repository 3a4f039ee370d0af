#!/usr/bin/env bash
# Old code against new on the same machine, interleaved: the filter and the
# bare loop of itao_benchmark from two builds, REPEAT (default 5) rounds of
# old filter, new filter, old bare, new bare. Prints every run, the medians
# and each build's filter/bare ratio (wall and CPU seconds).
#   Testing/Benchmarks/compare_builds.sh OLD_BUILD NEW_BUILD [itao_benchmark arguments]
# default arguments: Data/bunny.obj --backend embree
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
. "$here/Testing/Benchmarks/common.sh" # field, median
old="$1/bin/itao_benchmark"; new="$2/bin/itao_benchmark"; shift 2
args=("$@"); [ ${#args[@]} -gt 0 ] || args=("$here/Data/bunny.obj" --backend embree)
echo "# $(date -u +%F) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //') ($(nproc) threads): ${args[*]}"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for i in $(seq "${REPEAT:-5}"); do
  for m in filter bare; do
    for b in old new; do
      exe=$old; [ $b = new ] && exe=$new
      line=$("$exe" "${args[@]}" --mode $m) || exit 1
      echo "$b $line"
      echo "$line" | field total >>"$tmp/$b.$m"; echo "$line" | field cpu >>"$tmp/$b.$m.cpu"
    done
  done
done
for b in old new; do
  awk -v b=$b -v f="$(median <"$tmp/$b.filter")" -v r="$(median <"$tmp/$b.bare")" \
    -v fc="$(median <"$tmp/$b.filter.cpu")" -v rc="$(median <"$tmp/$b.bare.cpu")" \
    'BEGIN { printf "%s: filter %.3f s, bare %.3f s, ratio %.3f; cpu ratio %.3f\n", b, f, r, f / r, fc / rc }'
done
