"""Bad input raises the documented exceptions, with the filter's messages."""

import warnings

import numpy as np
import pytest

import itao
from conftest import FAST


def test_bad_arrays(sphere_mesh):
    points, tris = sphere_mesh
    with pytest.raises(ValueError, match=r"points must be an \(n, 3\) array"):
        itao.compute(points[:, :2], tris)
    with pytest.raises(TypeError, match="points must be real numbers"):
        itao.compute(points.astype(complex), tris)
    with pytest.raises(TypeError, match="faces must hold integer point ids"):
        itao.compute(points, tris + 0.5)
    with pytest.raises(ValueError, match="at least 3 columns"):
        itao.compute(points, tris[:, :2])
    with pytest.raises(ValueError, match="flat cell array is broken"):
        itao.compute(points, np.array([3, 0, 1]))
    with pytest.raises(ValueError, match="offsets must start at 0"):
        itao.compute(points, (np.array([0, 3, 2]), np.arange(3)))
    with pytest.raises(TypeError, match="takes a \\(points, faces\\) pair"):
        itao.ambient_occlusion("bunny.obj")


def test_bad_options(sphere_mesh):
    points, tris = sphere_mesh
    with pytest.raises(TypeError, match="unknown option 'resolutoin'"):
        itao.compute(points, tris, resolutoin=64)
    with pytest.raises(ValueError, match="Resolution must be a number in 16..4096, got NaN."):
        itao.compute(points, tris, resolution=float("nan"))
    with pytest.raises(ValueError, match="DistanceFactor must be a number in 1.001..1000, got NaN."):
        itao.compute(points, tris, distance_factor=float("nan"))
    with pytest.raises(ValueError, match="Backend must be one of OSMesa, Embree, CrossCheck, EGL"):
        itao.compute(points, tris, backend="vulkan")
    with pytest.raises(TypeError, match="option Resolution given twice"):
        itao.compute(points, tris, resolution=64, Resolution=64)
    with pytest.raises(ValueError, match="ViewUp must be three finite numbers"):
        itao.compute(points, tris, view_up=(0, 0, 0))
    with pytest.raises(TypeError, match="CullBackFaces must be True or False"):
        itao.compute(points, tris, cull_back_faces="no")
    with pytest.raises(TypeError, match="progress must be a callable"):
        itao.compute(points, tris, progress=3, **FAST)


def test_out_of_range_is_clamped_with_the_filters_warning(sphere_mesh):
    points, tris = sphere_mesh
    with pytest.warns(itao.ITAOWarning, match=r"^Resolution 8 is outside 16..4096: clamped to 16.$"):
        r = itao.compute(points, tris, backend="embree", viewpoint_subdivision=1, resolution=8)
    assert np.isfinite(r.cell_data["PMI"]).any()
    with pytest.warns(itao.ITAOWarning, match=r"^ViewpointSubdivision 9 is outside 0..5: clamped to 5.$"):
        itao._options.resolve({"viewpoint_subdivision": 9})


def test_core_errors_are_compute_errors(sphere_mesh):
    points, tris = sphere_mesh
    with pytest.raises(itao.ComputeError, match="ImportanceMode is Custom but there are no weights"):
        itao.compute(points, tris, importance_mode="custom", **FAST)
    with pytest.raises(itao.ComputeError):
        itao.compute(points, tris, importance_mode="custom", viewpoint_weights=np.ones(5), **FAST)
    assert issubclass(itao.ComputeError, itao.ITAOError) and issubclass(itao.ITAOError, RuntimeError)


def test_skipped_cells_warn_and_get_nan(sphere_mesh):
    points, tris = sphere_mesh
    bad = tris.copy()
    bad[0] = [0, 1, len(points) + 7]
    with pytest.warns(itao.ITAOWarning, match=r"^1 cell\(s\) with a point id out of range were skipped"):
        r = itao.compute(points, bad, **FAST)
    assert np.isnan(r.cell_data["PMI"][0]) and r.cell_data["VisibleArea"][0] == 0.0
    assert np.isfinite(r.cell_data["PMI"][1:]).all()
    p = points.copy()
    p[tris[3, 0]] = np.nan
    with pytest.warns(itao.ITAOWarning, match="with a non-finite coordinate were skipped"):
        itao.compute(p, tris, **FAST)


def test_nothing_to_occlude():
    with pytest.warns(itao.ITAOWarning, match="Every polygon has zero area"):
        r = itao.compute(np.zeros((3, 3)), [[0, 1, 2]], **FAST)
    assert np.isnan(r.cell_data["PMI"]).all() and r.field_data["BestViewpoint"] == -1
    with pytest.warns(itao.ITAOWarning, match="The input has no polygons"):
        itao.compute(np.eye(3), np.zeros((0, 3), int), **FAST)
