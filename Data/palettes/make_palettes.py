#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Writes the palette textures of Data/palettes/ (python3, standard library only).

Every palette is an equirectangular environment, 256 x 128 pixels, 8-bit RGB
PNG: longitude along the width, latitude along the height, the texture's up
axis (ITAO's TextureUpAxis, default +Z) at the top row. The colours depend on
latitude only, so they need no care about longitude:

  gradient-sky.png      smooth two-colour gradient, pale yellow (up) to blue (down)
  gradient-sunset.png   smooth three-colour gradient, yellow (up), red (horizon), violet (down)
  coloroid-bands.png    seven flat bands in the spirit of a Coloroid palette: one hue
                        family (warm reds to yellows), lightness rising and
                        saturation falling towards the top, as Coloroid's
                        harmonic scales of constant hue do
  red-blue.png          red upper hemisphere, blue lower one (the sharp case of
                        the tests, for the user guide)

Run it from anywhere: python3 Data/palettes/make_palettes.py
"""
import colorsys
import os
import struct
import zlib

WIDTH, HEIGHT = 256, 128
HERE = os.path.dirname(os.path.abspath(__file__))


def write_png(path, width, height, pixel):
    """pixel(i, j) -> (r, g, b) floats in [0, 1]; row j = 0 is the top."""
    raw = bytearray()
    for j in range(height):
        raw.append(0)  # filter: none
        for i in range(width):
            for c in pixel(i, j):
                raw.append(max(0, min(255, int(round(c * 255)))))

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n"
    png += chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(bytes(raw), 9))
    png += chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def lerp(a, b, t):
    return tuple(x + (y - x) * t for x, y in zip(a, b))


def smoothstep(t):
    t = max(0.0, min(1.0, t))
    return t * t * (3 - 2 * t)


def height_of(j):
    """Row j -> h in [0, 1]: 1 at the top (up), 0 at the bottom, by latitude."""
    return 1.0 - (j + 0.5) / HEIGHT


def gradient_sky(i, j):
    return lerp((0.15, 0.30, 0.85), (1.00, 0.95, 0.70), smoothstep(height_of(j)))


def gradient_sunset(i, j):
    h = height_of(j)
    up, horizon, down = (1.00, 0.90, 0.35), (0.90, 0.25, 0.20), (0.35, 0.15, 0.55)
    if h >= 0.5:
        return lerp(horizon, up, smoothstep((h - 0.5) * 2))
    return lerp(down, horizon, smoothstep(h * 2))


BANDS = 7


def coloroid_bands(i, j):
    k = min(BANDS - 1, int(height_of(j) * BANDS))  # 0 bottom .. 6 top
    t = k / (BANDS - 1)
    hue = (0.98 + 0.16 * t) % 1.0       # red -> orange -> yellow
    lightness = 0.25 + 0.60 * t
    saturation = 0.85 - 0.45 * t
    return colorsys.hls_to_rgb(hue, lightness, saturation)


def red_blue(i, j):
    return (1.0, 0.0, 0.0) if j < HEIGHT // 2 else (0.0, 0.0, 1.0)


if __name__ == "__main__":
    for name, f in [("gradient-sky.png", gradient_sky), ("gradient-sunset.png", gradient_sunset),
                    ("coloroid-bands.png", coloroid_bands), ("red-blue.png", red_blue)]:
        write_png(os.path.join(HERE, name), WIDTH, HEIGHT, f)
        print(os.path.join(HERE, name))
