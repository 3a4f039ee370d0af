#!/usr/bin/env python3
"""Splits every triangle of an OBJ into N x N triangles (each edge into N
segments) and writes the result as an OBJ of v and f lines.

Usage: split_mesh.py INPUT.obj N OUTPUT.obj

Points at identical positions are welded first, and the points along an edge
are computed once from its two end points in a fixed order, so that a closed
mesh stays closed and a triangle's orientation is kept. Polygons are split
into fans first. N = 1 writes the welded mesh.
"""
import sys


def read_obj(path):
    """The welded points and the triangles (fans of the faces) of an OBJ."""
    points, index, remap, triangles = [], {}, [], []
    for line in open(path):
        fields = line.split()
        if not fields:
            continue
        if fields[0] == 'v':
            p = tuple(float(x) for x in fields[1:4])
            if p not in index:
                index[p] = len(points)
                points.append(p)
            remap.append(index[p])
        elif fields[0] == 'f':
            ids = [int(t.split('/')[0]) for t in fields[1:]]
            ids = [remap[i - 1] if i > 0 else remap[i] for i in ids]
            for k in range(1, len(ids) - 1):
                triangles.append((ids[0], ids[k], ids[k + 1]))
    return points, triangles


def lerp(p, q, t):
    return tuple(a + (b - a) * t for a, b in zip(p, q))


def split(points, triangles, n):
    """Each triangle (a, b, c) as the n^2 triangles of its barycentric grid."""
    edge_points = {}
    out = []

    def on_edge(u, v, k):
        # The point k/n of the way from u to v, keyed from the smaller end.
        if k == 0:
            return u
        if k == n:
            return v
        key = (u, v, k) if u < v else (v, u, n - k)
        if key not in edge_points:
            edge_points[key] = len(points)
            points.append(lerp(points[key[0]], points[key[1]], key[2] / n))
        return edge_points[key]

    for a, b, c in triangles:
        grid = {}
        for i in range(n + 1):
            for j in range(n + 1 - i):
                if j == 0:
                    grid[i, j] = on_edge(a, b, i)
                elif i == 0:
                    grid[i, j] = on_edge(a, c, j)
                elif i + j == n:
                    grid[i, j] = on_edge(b, c, j)
                else:
                    grid[i, j] = len(points)
                    pa, pb, pc = points[a], points[b], points[c]
                    points.append(tuple(x + (y - x) * i / n + (z - x) * j / n
                                        for x, y, z in zip(pa, pb, pc)))
        for i in range(n):
            for j in range(n - i):
                out.append((grid[i, j], grid[i + 1, j], grid[i, j + 1]))
                if i + j < n - 1:
                    out.append((grid[i + 1, j], grid[i + 1, j + 1], grid[i, j + 1]))
    return out


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    points, triangles = read_obj(sys.argv[1])
    triangles = split(points, triangles, int(sys.argv[2]))
    with open(sys.argv[3], 'w') as out:
        out.writelines('v %.17g %.17g %.17g\n' % p for p in points)
        out.writelines('f %d %d %d\n' % (a + 1, b + 1, c + 1) for a, b, c in triangles)
    print('%s: %d points, %d triangles' % (sys.argv[3], len(points), len(triangles)))


if __name__ == '__main__':
    main()
