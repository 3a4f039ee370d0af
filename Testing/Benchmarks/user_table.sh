#!/usr/bin/env bash
# The table of issue 25 as a user meets it: per mesh, the whole `itao` process
# (Embree, and the default backend), the filter alone (itao's summary line), the
# bare all-pixel Embree loop (itao_benchmark --mode bare), MeshLab's Embree
# ambient occlusion with 642 rays (pymeshlab) and, optionally, itao on OSMesa.
#
# Usage: user_table.sh BUILD MESH [MESH ...]
#   REPEAT    interleaved rounds of the ITAO runs (default 3; medians printed)
#   SLOW_REPEAT rounds of MeshLab and OSMesa (default 1)
#   PYTHON    an interpreter with pymeshlab (pip install pymeshlab); unset or
#             without it, the MeshLab column says "-"
#   OSMESA    1 (default) to time itao --backend osmesa as well, 0 to leave it out
#   ITAO_MIN_OSMESA_SKIP  meshes above this many cells skip OSMesa (default: none)
# Prints every run, then one Markdown row per mesh (seconds; ratios
# whole/filter and filter/bare). Outputs go to a temporary folder.
set -uo pipefail
. "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/common.sh" # field, median
build="${1:?usage: user_table.sh BUILD MESH [MESH ...]}"; shift
[ $# -gt 0 ] || { echo "usage: user_table.sh BUILD MESH [MESH ...]" >&2; exit 2; }
itao="$build/bin/itao"
bench="$build/bin/itao_benchmark"
for b in "$itao" "$bench"; do
  [ -x "$b" ] || { echo "missing $b (configure with -DITAO_BUILD_BENCHMARKS=ON)" >&2; exit 1; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "# $(date -u '+%F %H:%M') UTC; $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //') ($(nproc) threads)"

# Wall seconds of a whole command (its output to $tmp/last.txt).
wall() {
  local t0 t1
  t0=$(date +%s.%N)
  "$@" >"$tmp/last.txt" 2>&1 || { echo "failed: $* ($(tail -1 "$tmp/last.txt"))" >&2; return 1; }
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f\n", b - a }'
}
# The filter's seconds from itao's summary line ("..., Embree, 1.58 s, I(V,O) ...").
summary_seconds() { sed -n 's/^itao: .*, \([0-9.]*\) s, I(V,O).*/\1/p' "$tmp/last.txt"; }
summary_cells() { sed -n 's/^itao: \([0-9]*\) cells, .*/\1/p' "$tmp/last.txt"; }
summary_backend() { sed -n 's/^itao: [0-9]* cells, [0-9]* views, \([A-Za-z]*\), .*/\1/p' "$tmp/last.txt"; }

meshlab() {
  [ -n "${PYTHON:-}" ] || return 1
  "$PYTHON" - "$1" <<'PY'
import sys, time
import pymeshlab
ms = pymeshlab.MeshSet()
ms.load_new_mesh(sys.argv[1])
t = time.time()
ms.compute_scalar_ambient_occlusion(rays=642)
print("%.3f" % (time.time() - t))
PY
}

rows=()
for mesh in "$@"; do
  name=$(basename "$mesh")
  cells="?"
  : >"$tmp/embree"; : >"$tmp/filter"; : >"$tmp/default"; : >"$tmp/bare"; : >"$tmp/meshlab"; : >"$tmp/osmesa"
  ran=""
  for i in $(seq "${REPEAT:-3}"); do
    s=$(wall "$itao" "$mesh" -o "$tmp/out.vtp" --backend embree) && {
      echo "$s" >>"$tmp/embree"; summary_seconds >>"$tmp/filter"; cells=$(summary_cells)
      echo "$name round $i: itao --backend embree $s s (filter $(summary_seconds) s)"; }
    s=$(wall "$itao" "$mesh" -o "$tmp/out.vtp") && {
      echo "$s" >>"$tmp/default"; ran=$(summary_backend)
      echo "$name round $i: itao (default, ran $ran) $s s"; }
    line=$("$bench" "$mesh" --mode bare 2>/dev/null | tail -1)
    b=$(echo "$line" | field total)
    [ -n "$b" ] && { echo "$b" >>"$tmp/bare"; echo "$name round $i: $line"; }
  done
  for i in $(seq "${SLOW_REPEAT:-1}"); do
    m=$(meshlab "$mesh" 2>/dev/null | tail -1) && [ -n "$m" ] && {
      echo "$m" >>"$tmp/meshlab"; echo "$name round $i: meshlab 642 rays $m s"; }
    if [ "${OSMESA:-1}" = 1 ] && { [ -z "${ITAO_MIN_OSMESA_SKIP:-}" ] || [ "$cells" = "?" ] || [ "$cells" -le "$ITAO_MIN_OSMESA_SKIP" ]; }; then
      s=$(wall "$itao" "$mesh" -o "$tmp/out.vtp" --backend osmesa) && {
        echo "$s" >>"$tmp/osmesa"; echo "$name round $i: itao --backend osmesa $s s"; }
    fi
  done
  e=$(median <"$tmp/embree"); f=$(median <"$tmp/filter"); d=$(median <"$tmp/default")
  b=$(median <"$tmp/bare"); m=$(median <"$tmp/meshlab"); o=$(median <"$tmp/osmesa")
  ratios=$(awk -v e="$e" -v f="$f" -v b="$b" 'BEGIN {
    w = (e + 0 > 0 && f + 0 > 0) ? sprintf("%.2f", e / f) : "-";
    r = (f + 0 > 0 && b + 0 > 0) ? sprintf("%.2f", f / b) : "-"; print w " | " r }')
  rows+=("| $name | $cells | $e | $f | $ratios | $b | $m | $d ($ran) | $o |")
done
echo
echo "| mesh | cells | itao --backend embree, whole process | filter alone (summary line) | whole / filter | filter / bare | bare Embree loop, 256² | MeshLab Embree AO, 642 rays | itao default backend, whole process | itao --backend osmesa, whole process |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
printf '%s\n' "${rows[@]}"
