#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Writes Data/spot-texture.png: a cow-patch texture for Data/spot.obj (python3 and numpy).

    python3 Data/make_spot_texture.py

Spot's texture coordinates (its `vt` lines) cut the surface into charts, so
patches drawn in the image would break off at the charts' seams. Instead the
pattern is a solid texture, a function of the 3D position, baked into the
image: every triangle is rasterised in texture space (texel centres, v up as
in OBJ, row 0 at the top of the PNG), each texel gets the 3D point of the
surface it maps to, and the pattern there decides its colour, so a patch runs
on across a seam. Texels that no triangle covers are filled from their covered
neighbours (a few rings), so that bilinear lookups near a chart's edge do not
pull in the background.

The pattern: off-white hide with dark patches, the union of PATCHES
ellipsoids centred on random vertices (fixed seed), their surfaces wobbled by
a sum of sines; the patch edges are
antialiased over about one texel. 512 x 512, 8-bit RGB, written with zlib.
"""
import os
import struct
import zlib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SIZE = 512
HIDE = np.array([0.95, 0.93, 0.88])
PATCH = np.array([0.13, 0.11, 0.10])
SEED = 5
PATCHES = 22


def read_obj(path):
    """Positions, texture coordinates and triangles (position and texture indices)."""
    v, vt, fv, ft = [], [], [], []
    with open(path) as f:
        for line in f:
            w = line.split()
            if not w:
                continue
            if w[0] == "v":
                v.append([float(x) for x in w[1:4]])
            elif w[0] == "vt":
                vt.append([float(x) for x in w[1:3]])
            elif w[0] == "f":
                corners = [c.split("/") for c in w[1:]]
                for k in range(1, len(corners) - 1):  # fan
                    tri = (corners[0], corners[k], corners[k + 1])
                    fv.append([int(c[0]) - 1 for c in tri])
                    ft.append([int(c[1]) - 1 for c in tri])
    return np.array(v), np.array(vt), np.array(fv), np.array(ft)


def bake_positions(v, vt, fv, ft):
    """The 3D point of every covered texel (NaN elsewhere), rows from the top."""
    pos = np.full((SIZE, SIZE, 3), np.nan)
    for tv, tt in zip(fv, ft):
        uv = vt[tt] * SIZE - 0.5                 # texel-centre coordinates, x right
        uv[:, 1] = (SIZE - 1) - uv[:, 1]         # y down (row 0 at the top: v = 1)
        x0, y0 = np.floor(uv.min(axis=0)).astype(int)
        x1, y1 = np.ceil(uv.max(axis=0)).astype(int)
        x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, SIZE - 1), min(y1, SIZE - 1)
        if x1 < x0 or y1 < y0:
            continue
        xs, ys = np.meshgrid(np.arange(x0, x1 + 1), np.arange(y0, y1 + 1))
        a, b, c = uv
        det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
        if abs(det) < 1e-12:
            continue
        l1 = ((xs - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (ys - a[1])) / det
        l2 = ((b[0] - a[0]) * (ys - a[1]) - (xs - a[0]) * (b[1] - a[1])) / det
        l0 = 1.0 - l1 - l2
        inside = (l0 >= -1e-9) & (l1 >= -1e-9) & (l2 >= -1e-9)
        p = v[tv]
        pts = l0[..., None] * p[0] + l1[..., None] * p[1] + l2[..., None] * p[2]
        pos[ys[inside], xs[inside]] = pts[inside]
    return pos


def cow_pattern(p, surface):
    """1 inside a patch, 0 on the hide, for 3D points p (..., 3); the patches
    are centred on points of `surface` (the mesh's vertices)."""
    rng = np.random.default_rng(SEED)
    lo, hi = surface.min(axis=0), surface.max(axis=0)
    size = np.linalg.norm(hi - lo)
    field = np.full(p.shape[:-1], np.inf)
    for _ in range(PATCHES):
        centre = surface[rng.integers(len(surface))]
        radius = size * (0.05 + 0.06 * rng.random())
        stretch = 0.7 + 0.6 * rng.random(3)
        d = np.linalg.norm((p - centre) * stretch, axis=-1) / radius
        field = np.minimum(field, d)
    wobble = np.zeros(p.shape[:-1])
    for k in range(5):
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        freq = (6 + 10 * rng.random()) / size
        wobble += 0.06 * np.sin(freq * (p @ direction) + 6.3 * rng.random())
    # Antialiased edge: one texel is about size / SIZE / 0.5 in field units.
    edge = 2.0 / SIZE / 0.12
    return np.clip((1.0 + wobble - field) / edge + 0.5, 0.0, 1.0)


def fill_gaps(img, covered, rings=6):
    """Covered texels' colours spread into the uncovered ones, ring by ring."""
    img, covered = img.copy(), covered.copy()
    for _ in range(rings):
        total = np.zeros_like(img)
        count = np.zeros(covered.shape)
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                c = np.roll(np.roll(covered, dy, 0), dx, 1)
                total += np.roll(np.roll(img * covered[..., None], dy, 0), dx, 1)
                count += c
        grow = ~covered & (count > 0)
        img[grow] = total[grow] / count[grow][:, None]
        covered = covered | grow
    img[~covered] = HIDE
    return img


def write_png(path, rgb):
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[j].tobytes() for j in range(h))

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff))

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        f.write(chunk(b"IEND", b""))


def main():
    v, vt, fv, ft = read_obj(os.path.join(HERE, "spot.obj"))
    pos = bake_positions(v, vt, fv, ft)
    covered = ~np.isnan(pos[..., 0])
    patch = np.zeros(covered.shape)
    patch[covered] = cow_pattern(pos[covered], v)
    img = HIDE * (1 - patch[..., None]) + PATCH * patch[..., None]
    img = fill_gaps(img, covered)
    out = os.path.join(HERE, "spot-texture.png")
    write_png(out, np.round(255 * img).astype(np.uint8))
    print("wrote %s (%d x %d, %.0f %% of the texels on the surface)" %
          (out, SIZE, SIZE, 100.0 * covered.mean()))


if __name__ == "__main__":
    main()
