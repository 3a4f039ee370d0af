"""The package gives the itao program's PMI and InformationAO (1e-9) on the bundled meshes,
with the same backend and options."""

import numpy as np
import pytest
import pyvista as pv

import itao
from conftest import DATA, bundled_meshes

TOLERANCE = 1e-9


def assert_same(result, reference):
    for data, ref in ((result.cell_data, reference.cell_data), (result.point_data, reference.point_data)):
        for name in ("PMI", "InformationAO"):
            a, b = np.asarray(data[name], np.float64), np.asarray(ref[name], np.float64)
            assert a.shape == b.shape, name
            np.testing.assert_array_equal(np.isnan(a), np.isnan(b), err_msg=name)
            seen = ~np.isnan(a)
            assert np.max(np.abs(a[seen] - b[seen]), initial=0.0) <= TOLERANCE, name
    np.testing.assert_allclose(result.cell_data["VisibleArea"], reference.cell_data["VisibleArea"],
                               rtol=0, atol=TOLERANCE)
    assert abs(result.field_data["MutualInformation"][0] - reference.field_data["MutualInformation"][0]) <= TOLERANCE
    assert result.field_data["BestViewpoint"][0] == reference.field_data["BestViewpoint"][0]
    assert result.field_data["PictureViewpoint"][0] == reference.field_data["PictureViewpoint"][0]


@pytest.mark.parametrize("mesh", bundled_meshes(), ids=lambda p: f"{p.parent.name}/{p.name}")
def test_bundled_mesh_embree(mesh, run_cli):
    flags = ("--backend", "embree", "--subdivision", "2", "--resolution", "128")
    reference = run_cli(mesh, *flags)
    surface = pv.read(mesh)  # PyPI VTK's vtkOBJReader
    np.testing.assert_array_equal(surface.faces, reference.faces)
    if not np.array_equal(surface.points, reference.points):
        # A mesh with texture coordinates (spot.obj): ParaView 5.11's VTK reads its
        # points as float, PyPI VTK 9.7 as double; itao follows the former.
        np.testing.assert_allclose(surface.points, reference.points, rtol=0, atol=1e-6)
        surface.points = np.asarray(reference.points)
    result = surface.itao.ambient_occlusion(backend="embree", viewpoint_subdivision=2, resolution=128)
    assert_same(result, reference)


@pytest.mark.parametrize("backend", ["embree", "osmesa"])
def test_bunny_default_options(backend, run_cli):
    reference = run_cli(DATA / "bunny.obj", "--backend", backend)
    points = np.asarray(reference.points)
    faces = reference.regular_faces  # a NumPy pair: the itao output's own geometry
    result = itao.compute(points, faces, backend=backend)
    mesh = pv.PolyData(points, reference.faces)
    for name in ("PMI", "InformationAO"):
        mesh.cell_data[name] = result.cell_data[name]
        mesh.point_data[name] = result.point_data[name]
    mesh.cell_data["VisibleArea"] = result.cell_data["VisibleArea"]
    for name in ("MutualInformation", "BestViewpoint", "PictureViewpoint"):
        mesh.field_data[name] = [result.field_data[name]]
    assert_same(mesh, reference)
    assert result.field_data["Backend"] == {"embree": "Embree", "osmesa": "OSMesa"}[backend]


def test_cup_other_options(run_cli):
    flags = ("--backend", "embree", "--subdivision", "2", "--resolution", "96",
             "--importance", "best-views", "--best-views", "3", "--entropic-index", "1.5",
             "--clip", "2", "--area-estimator", "pixels", "--up", "0,0,1")
    reference = run_cli(DATA / "cup.obj", *flags)
    result = pv.read(DATA / "cup.obj").itao.ambient_occlusion(
        backend="embree", viewpoint_subdivision=2, resolution=96, importance_mode="best-views",
        number_of_best_views=3, entropic_index=1.5, normalization_clip=2,
        area_estimator="pixels", view_up=(0, 0, 1))
    assert_same(result, reference)
    np.testing.assert_allclose(result.cell_data["GeneralizedPMI"], reference.cell_data["GeneralizedPMI"],
                               rtol=0, atol=TOLERANCE)


def _polygons_and_strips():
    """A cylinder (12-gon caps, quads) above a sphere made of triangle strips, one polydata."""
    cylinder = pv.Cylinder(resolution=12, capping=True).translate((0, 0, 1.2))
    strips = pv.Sphere(theta_resolution=16, phi_resolution=10).strip()
    assert strips.n_strips > 0 and cylinder.n_cells > 0
    return cylinder, strips


@pytest.mark.parametrize("which", ["polygons", "strips"])
def test_polygons_and_strips_as_the_filter(which, run_cli, tmp_path):
    cylinder, strips = _polygons_and_strips()
    mesh = cylinder if which == "polygons" else strips
    path = tmp_path / f"{which}.vtp"
    mesh.save(path)
    flags = ("--backend", "embree", "--subdivision", "2", "--resolution", "96")
    reference = run_cli(path, *flags)
    result = mesh.itao.ambient_occlusion(backend="embree", viewpoint_subdivision=2, resolution=96)
    assert result.n_cells == reference.n_cells
    assert_same(result, reference)
