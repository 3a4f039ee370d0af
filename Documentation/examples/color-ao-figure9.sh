#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# A pair in the spirit of Figure 9 of González, Sbert and Feixas: the grey
# information AO of the bundled Spot mesh, and its colour AO from a palette on
# the viewpoint sphere with 4-band toon shading.
#
#   sh Documentation/examples/color-ao-figure9.sh [ITAO]   (ITAO: the itao program, default build/bin/itao)
#
# Writes Documentation/images/spot-grey-ao.png and spot-color-ao-toon.png.
# Spot is modelled with +Y up, hence --texture-up +y: the top of the palette
# (yellow) is the sky, its bottom (violet) the ground.
set -e
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
ITAO=${1:-$ROOT/build/bin/itao}
OUT=$ROOT/Documentation/images
TMP=${TMPDIR:-/tmp}/itao-figure9.$$
mkdir -p "$OUT" "$TMP"
COMMON="--subdivision 3 --resolution 256 --png-size 400 -q"
"$ITAO" "$ROOT/Data/spot.obj" -o "$TMP/grey.vtp" --png "$OUT/spot-grey-ao.png" $COMMON
"$ITAO" "$ROOT/Data/spot.obj" -o "$TMP/colour.vtp" --png "$OUT/spot-color-ao-toon.png" $COMMON \
  --texture "$ROOT/Data/palettes/gradient-sunset.png" --texture-up +y --toon 4
rm -rf "$TMP"
echo "wrote $OUT/spot-grey-ao.png and $OUT/spot-color-ao-toon.png"
