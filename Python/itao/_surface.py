"""Polygonal cells -> the core's triangles, as the filter triangulates them.

Triangles as they are, quads (0 1 2)(0 2 3), triangle strips with alternating
winding, polygons of more than four points by VTK's vtkPolygon when the
``vtk`` package is importable (as the filter), else as a fan. The core drops
zero-area triangles (KeepTriangle); cells with a point id out of range or a non-finite
coordinate are skipped (counted in a warning, as the filter does).
"""

import warnings

import numpy as np

from ._errors import ITAOWarning


class Surface:
    """A triangulated surface and what the point averages need.

    ``points`` (n, 3) float64; ``triangles`` (t, 3) uint32 (zero-area ones are left out by
    the core's KeepTriangle); ``triangle_cell`` (t,) uint32; ``number_of_cells``;
    ``cell_offsets``/``cell_connectivity``: every cell's points, VTK-style, for the point
    averages (none for cells that are not polygonal or were skipped).
    """

    def __init__(self, points, number_of_cells):
        self.points = points
        self.number_of_cells = number_of_cells
        self.triangles = np.zeros((0, 3), np.uint32)
        self.triangle_cell = np.zeros(0, np.uint32)
        self.cell_offsets = np.zeros(number_of_cells + 1, np.uint32)
        self.cell_connectivity = np.zeros(0, np.uint32)
        self.surface_cells = 0


def as_points(points):
    p = np.asarray(points)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"points must be an (n, 3) array, got shape {p.shape}.")
    if not np.issubdtype(p.dtype, np.number) or np.issubdtype(p.dtype, np.complexfloating):
        raise TypeError(f"points must be real numbers, got dtype {p.dtype}.")
    return np.ascontiguousarray(p, dtype=np.float64)


def cell_array(faces):
    """(offsets, connectivity) of `faces`: an (m, k) integer array (k >= 3), a
    VTK legacy flat cell array [n0, i.., n1, i.., ...] (PyVista's ``faces``),
    an (offsets, connectivity) pair, or a list of point-id sequences."""
    if isinstance(faces, tuple) and len(faces) == 2:
        offsets = np.asarray(faces[0], dtype=np.int64)
        connectivity = np.asarray(faces[1], dtype=np.int64)
    elif isinstance(faces, list) and faces and not np.isscalar(faces[0]):
        sizes = np.array([len(f) for f in faces], np.int64)
        offsets = np.concatenate([[0], np.cumsum(sizes)])
        connectivity = np.concatenate([np.asarray(f, np.int64) for f in faces])
    else:
        f = np.asarray(faces)
        if f.size and not np.issubdtype(f.dtype, np.integer):
            if np.issubdtype(f.dtype, np.floating) and np.all(f == np.round(f)):
                f = f.astype(np.int64)
            else:
                raise TypeError(f"faces must hold integer point ids, got dtype {f.dtype}.")
        f = f.astype(np.int64, copy=False)
        if f.ndim == 2:
            if f.shape[1] < 3:
                raise ValueError(f"faces must have at least 3 columns, got shape {f.shape}.")
            offsets = np.arange(f.shape[0] + 1, dtype=np.int64) * f.shape[1]
            connectivity = f.ravel()
        elif f.ndim == 1:
            offsets, connectivity = _legacy(f)
        else:
            raise ValueError(f"faces must be (m, k) or a flat VTK cell array, got shape {f.shape}.")
    if (offsets.ndim != 1 or offsets.size == 0 or offsets[0] != 0 or np.any(np.diff(offsets) < 0)
            or offsets[-1] != connectivity.size):
        raise ValueError("faces: the offsets must start at 0, never decrease and end at the "
                         "connectivity's size.")
    return offsets, connectivity


def _legacy(f):
    starts = []
    i, n = 0, f.size
    while i < n:
        if f[i] < 0 or i + 1 + f[i] > n:
            raise ValueError(f"faces: the flat cell array is broken at entry {i} "
                             f"(a count of {int(f[i])} with {n - i - 1} entries left).")
        starts.append(i)
        i += 1 + int(f[i])
    starts = np.asarray(starts, np.int64)
    sizes = f[starts] if starts.size else np.zeros(0, np.int64)
    offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    keep = np.ones(n, bool)
    keep[starts] = False
    return offsets, f[keep]


def _polygon_triangles(points, ids):
    """vtkPolygon's triangulation of one polygon (as the filter), local ids; None: fan."""
    try:
        from vtkmodules.vtkCommonCore import vtkIdList
        from vtkmodules.vtkCommonDataModel import vtkPolygon
    except ImportError:
        return None
    poly = vtkPolygon()
    n = len(ids)
    poly.GetPointIds().SetNumberOfIds(n)
    poly.GetPoints().SetDataTypeToDouble()
    poly.GetPoints().SetNumberOfPoints(n)
    for k in range(n):
        poly.GetPointIds().SetId(k, k)
        poly.GetPoints().SetPoint(k, *points[ids[k]])
    local = vtkIdList()
    # vtkPolygon::Triangulate(vtkIdList*) of the filter's VTK is this ear cut (local ids).
    if not poly.EarCutTriangulation(local) or local.GetNumberOfIds() != 3 * (n - 2):
        return None
    return np.array([local.GetId(k) for k in range(local.GetNumberOfIds())], np.int64)


def _cell_triangles(points, offsets, connectivity, cell_ids, strips):
    """Corner ids (t, 3) and cell of each triangle, in cell order."""
    sizes = np.diff(offsets)
    tris, owner = [], []
    if strips:
        for i in np.nonzero(sizes >= 3)[0]:
            ids = connectivity[offsets[i]:offsets[i + 1]]
            k = np.arange(len(ids) - 2)
            t = np.stack([ids[k], ids[k + 1], ids[k + 2]], axis=1)
            t[1::2, [0, 1]] = t[1::2, [1, 0]]
            tris.append(t)
            owner.append(np.full(len(t), cell_ids[i], np.int64))
    else:
        for n in np.unique(sizes[sizes >= 3]):
            sel = np.nonzero(sizes == n)[0]
            ids = connectivity[offsets[sel][:, None] + np.arange(n)]
            if n == 3:
                t = ids[:, None, :]
            elif n == 4:
                t = ids[:, [[0, 1, 2], [0, 2, 3]]]
            else:
                fan = np.stack([np.zeros(n - 2, np.int64), np.arange(1, n - 1), np.arange(2, n)], 1)
                t = ids[:, fan]
                for row, cell_points in enumerate(ids):
                    local = _polygon_triangles(points, cell_points)
                    if local is not None:
                        t[row] = cell_points[local.reshape(-1, 3)]
            tris.append(t.reshape(-1, 3))
            owner.append(np.repeat(cell_ids[sel], t.shape[1]))
    if not tris:
        return np.zeros((0, 3), np.int64), np.zeros(0, np.int64)
    tris, owner = np.concatenate(tris), np.concatenate(owner)
    order = np.argsort(owner, kind="stable")
    return tris[order], owner[order]


def triangulate(points, groups, number_of_cells):
    """The Surface of `points` and `groups`: a list of (offsets, connectivity,
    first cell id, strips) cell arrays whose cells are numbered from their first
    cell id on (polygons, then strips, as vtkPolyData numbers them)."""
    s = Surface(points, number_of_cells)
    n = len(points)
    finite = np.all(np.isfinite(points), axis=1)
    all_tris, all_cells, used, used_conn = [], [], [], []
    invalid = skipped = 0
    for offsets, connectivity, first, strips in groups:
        sizes = np.diff(offsets)
        cell_ids = first + np.arange(len(sizes), dtype=np.int64)
        polygonal = sizes >= 3
        s.surface_cells += int(np.count_nonzero(polygonal))
        owner = np.repeat(np.arange(len(sizes)), sizes)
        bad_id = (connectivity < 0) | (connectivity >= n)
        bad_cell = np.zeros(len(sizes), bool)
        np.logical_or.at(bad_cell, owner, bad_id)
        nonfinite = np.zeros(len(sizes), bool)
        np.logical_or.at(nonfinite, owner[~bad_id], ~finite[connectivity[~bad_id]])
        nonfinite &= ~bad_cell
        invalid += int(np.count_nonzero(bad_cell & polygonal))
        skipped += int(np.count_nonzero(nonfinite & polygonal))
        use = polygonal & ~bad_cell & ~nonfinite
        sel = np.nonzero(use)[0]
        sub_sizes = sizes[sel]
        sub_off = np.concatenate([[0], np.cumsum(sub_sizes)]).astype(np.int64)
        sub_conn = (connectivity[np.repeat(offsets[sel], sub_sizes) + np.arange(sub_off[-1])
                                 - np.repeat(sub_off[:-1], sub_sizes)]
                    if sel.size else np.zeros(0, np.int64))
        used.append((cell_ids[sel], sub_sizes))
        used_conn.append(sub_conn)
        t, c = _cell_triangles(points, sub_off, sub_conn, cell_ids[sel], strips)
        all_tris.append(t)
        all_cells.append(c)
    if skipped:
        warnings.warn(f"{skipped} cell(s) with a non-finite coordinate were skipped (they get NaN PMI).",
                      ITAOWarning, stacklevel=3)
    if invalid:
        warnings.warn(f"{invalid} cell(s) with a point id out of range were skipped (they get NaN PMI).",
                      ITAOWarning, stacklevel=3)
    tris = np.concatenate(all_tris) if all_tris else np.zeros((0, 3), np.int64)
    tri_cell = np.concatenate(all_cells) if all_cells else np.zeros(0, np.int64)
    s.triangles = np.ascontiguousarray(tris, dtype=np.uint32)
    s.triangle_cell = np.ascontiguousarray(tri_cell, dtype=np.uint32)
    # Every cell's points (the point averages); cells skipped or not polygonal: none.
    sizes = np.zeros(number_of_cells, np.int64)
    for cell_ids, conn_sizes in used:
        sizes[cell_ids] = conn_sizes
    s.cell_offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.uint32)
    s.cell_connectivity = np.ascontiguousarray(np.concatenate(used_conn) if used_conn
                                               else np.zeros(0), dtype=np.uint32)
    return s

