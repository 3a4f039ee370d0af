#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Makes every picture of the documentation (README.md and Documentation/*.md)
# from the current code: run it after a change that can show, then look at
# the pictures before committing them. Nothing in Documentation/images is made
# by hand; Testing/Python/TestDocumentation.py checks that every picture the
# docs show is in the list below and that the folder holds nothing else.
#
#   bash Documentation/make_images.sh [BUILD]     (BUILD: the build folder, default build/)
#
# Needs a build (itao, the plugin) and ParaView's pvpython; the ParaView
# screenshots run under Testing/Python/run_under_xvfb.sh. The Python page's
# picture needs the itao package with PyVista in a virtual environment
# ($ITAO_PYTHON, default venv/bin/python: see Documentation/Python.md).
# A few minutes on 2 cores.
#
# IMAGES (the pictures it writes, one per line after "# image:"):
# image: readme.png
# image: bunny-ao.png
# image: spot-ao-pvpython.png
# image: spot-grey-ao.png
# image: spot-color-ao-toon.png
# image: importance-figure7.png
# image: figure3-cup.png
# image: figure3-bunny.png
# image: entropic-index-cup.png
# image: entropic-index-cup-clip5.png
# image: teapot-temperature-ao.png
# image: spot-texture.png
# image: spot-texture-ao.png
# image: python-pyvista.png
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=$(cd "${1:-$ROOT/build}" && pwd)
ITAO=$BUILD/bin/itao
OUT=$ROOT/Documentation/images
EX=$ROOT/Documentation/examples
PLUGIN=$(find "$BUILD/lib" -name ITAO.so | head -n 1)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

step() { echo "== $*"; }

step "README strip"
pvpython "$EX/readme_figure.py" --itao "$ITAO" --output "$OUT/readme.png"
step "the user guide's itao picture"
"$ITAO" "$ROOT/Data/bunny.obj" -o "$TMP/bunny.vtp" --png "$OUT/bunny-ao.png" --png-size 480 \
  --backend embree -q
step "the user guide's pvpython picture"
ITAO_PLUGIN=$PLUGIN bash "$ROOT/Testing/Python/run_under_xvfb.sh" pvpython "$EX/ambient_occlusion.py" \
  "$ROOT/Data/spot.obj" "$TMP/spot-ao.vtp" "$OUT/spot-ao-pvpython.png"
step "colour AO (ColorAO.md)"
sh "$EX/color-ao-figure9.sh" "$ITAO"
step "Figure 7 (Importance.md)"
pvpython "$EX/importance_figure7.py" --itao "$ITAO"
step "Figure 3 and the entropic index (GeneralizedAndClassicAO.md)"
pvpython "$EX/generalized_and_classic_ao.py" --itao "$ITAO"
step "a scalar and a model texture shaded by the AO (UserGuide.md)"
ITAO_PLUGIN=$PLUGIN bash "$ROOT/Testing/Python/run_under_xvfb.sh" pvpython "$EX/shading_by_ao.py" \
  --output-dir "$OUT"
step "the PyVista example (Python.md)"
VTK_DEFAULT_OPENGL_WINDOW=vtkOSOpenGLRenderWindow "${ITAO_PYTHON:-$ROOT/venv/bin/python}" \
  "$EX/pyvista_ambient_occlusion.py" "$ROOT/Data/bunny.obj" "$OUT/python-pyvista.png"
echo "wrote the pictures of $OUT"
