#!/usr/bin/env bash
# Records golden outputs of a build: every array the `itao` program and the
# filter (through pvpython and the plugin) write, on the bundled meshes, for
# every backend and several option sets. Compare two recordings with
# compare.py. Used to show that a restructuring changes no output.
#
# Usage: Testing/Golden/record.sh BUILD_DIR OUT_DIR
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$(cd "$1" && pwd)"
out="$2"
mkdir -p "$out"
itao="$build/bin/itao"
data="$here/Data"
tex="$data/spot-texture.png"

run() { # name input options...
  local name="$1" input="$2"
  shift 2
  "$itao" "$input" -o "$out/cli-$name.vtp" --viewpoints "$out/cli-$name-views.vtp" -q "$@" \
    > "$out/cli-$name.log" 2>&1 || echo "exit $?" >> "$out/cli-$name.log"
}

run bunny-embree "$data/bunny.obj" --backend embree
run bunny-osmesa "$data/bunny.obj" --backend osmesa --subdivision 2
run bunny-egl "$data/bunny.obj" --backend egl --subdivision 1 --resolution 128
run cup-crosscheck "$data/cup.obj" --backend crosscheck --subdivision 1
run cup-best "$data/cup.obj" --backend embree --importance best-views --best-views 3 \
  --saliency --classic-ao --classic-ao-samples 64 --entropic-index 2
run cup-salient "$data/cup.obj" --backend embree --importance salient-views --subdivision 2 \
  --selection-threshold 0.5 --clip 0
run teapot-ortho "$data/teapot.obj" --backend embree --orthographic --pixel-count \
  --area-estimator pixels --resolution 128 --cull-back-faces --distance 5
run spot-texture "$data/spot.obj" --backend embree --subdivision 2 --texture "$tex" \
  --texture-up +y --model-texture "$tex"
run teapot-uniform "$data/teapot.obj" --backend osmesa --subdivision 1 --importance uniform \
  --importance-floor 0.2 --classic-ao --classic-ao-max-distance 0.5

# The build's own plugin, not a copy that an install test left under Testing/
ITAO_PLUGIN="$(find "$build/lib" -name 'ITAO.so' | head -n 1)"
export ITAO_PLUGIN ITAO_GOLDEN_OUT="$out" ITAO_DATA="$data"
pvpython --force-offscreen-rendering "$here/Testing/Golden/record_filter.py" > "$out/filter.log" 2>&1 ||
  echo "exit $?" >> "$out/filter.log"
ls "$out" | wc -l
