"""NumPy, PyVista and PyPI-VTK inputs give the same arrays; the outputs have the filter's shape."""

import numpy as np
import pytest
import pyvista as pv
from vtkmodules.vtkCommonDataModel import vtkPolyData, vtkUnstructuredGrid
from vtkmodules.vtkFiltersGeometry import vtkGeometryFilter
from vtkmodules.vtkFiltersSources import vtkSphereSource
from vtkmodules.util.numpy_support import vtk_to_numpy

import itao
from conftest import FAST


def test_numpy_pair_forms_agree(sphere_mesh):
    points, tris = sphere_mesh
    reference = itao.compute(points, tris, **FAST)
    flat = np.hstack([np.full((len(tris), 1), 3), tris]).ravel()
    offsets = np.arange(len(tris) + 1) * 3
    for faces in (flat, (offsets, tris.ravel()), tris.tolist(), tris.astype(np.uint32)):
        r = itao.compute(points.astype(np.float32).astype(np.float64), faces, **FAST)
        np.testing.assert_array_equal(r.cell_data["PMI"], reference.cell_data["PMI"])
        np.testing.assert_array_equal(r.point_data["InformationAO"], reference.point_data["InformationAO"])
    assert reference.cell_data["PMI"].shape == (len(tris),)
    assert reference.cell_data["InformationAO"].dtype == np.float32
    assert reference.point_data["PMI"].shape == (len(points),)
    assert np.all(np.isfinite(reference.cell_data["PMI"]))
    assert 0.0 <= reference.cell_data["InformationAO"].min() <= reference.cell_data["InformationAO"].max() <= 1.0
    n_views = 42  # subdivision 1
    vp = reference.viewpoints
    assert vp["points"].shape == (n_views, 3) and vp["VMI"].shape == (n_views,)
    assert abs(vp["ViewpointProbability"].sum() - 1.0) < 1e-12
    assert reference.best_viewpoint == int(np.nanargmin(vp["VMI"]))
    assert reference.mutual_information > 0.0
    assert reference.field_data["Backend"] == "Embree"


def test_quads_are_split_as_the_filter_does():
    plane = pv.Plane(i_resolution=6, j_resolution=5)  # quads
    box = pv.Box(quads=True)
    mesh = (plane.translate((0, 0, -0.6)) + box).clean()
    quads = mesh.regular_faces if hasattr(mesh, "regular_faces") else mesh.faces.reshape(-1, 5)[:, 1:]
    r4 = itao.compute(mesh.points, quads, **FAST)
    tris = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]], axis=1).reshape(-1, 3)
    r3 = itao.compute(mesh.points, tris, **FAST)
    # a quad's visible area is the sum of its two triangles'
    np.testing.assert_allclose(r4.cell_data["VisibleArea"],
                               r3.cell_data["VisibleArea"].reshape(-1, 2).sum(axis=1), rtol=1e-9, atol=1e-15)


def test_pyvista_and_vtk_give_the_numpy_result(sphere_mesh):
    points, tris = sphere_mesh
    reference = itao.compute(points, tris, **FAST)
    mesh = pv.PolyData(points, np.hstack([np.full((len(tris), 1), 3), tris]).ravel())
    out = mesh.itao.ambient_occlusion(**FAST)
    assert isinstance(out, pv.PolyData)
    assert out is not mesh and "PMI" not in mesh.cell_data
    np.testing.assert_array_equal(out.cell_data["PMI"], reference.cell_data["PMI"])
    np.testing.assert_array_equal(out.point_data["InformationAO"], reference.point_data["InformationAO"])
    assert out.point_data.active_scalars_name == "InformationAO"
    assert out.field_data["Backend"][0] == "Embree"
    raw = vtkPolyData()
    raw.DeepCopy(mesh)
    vtk_out = itao.ambient_occlusion(raw, **FAST)
    assert type(vtk_out) is vtkPolyData
    np.testing.assert_array_equal(vtk_to_numpy(vtk_out.GetCellData().GetArray("PMI")), reference.cell_data["PMI"])


def test_vtk_source_and_algorithm():
    source = vtkSphereSource()
    source.SetThetaResolution(20)
    source.SetPhiResolution(12)
    source.Update()
    direct = itao.ambient_occlusion(source.GetOutput(), **FAST)
    alg = itao.InformationAmbientOcclusion(**FAST)
    alg.SetInputConnection(source.GetOutputPort())
    alg.SetResolution(64)
    assert alg.GetResolution() == 64
    alg.Update()
    out = alg.GetOutput()
    np.testing.assert_array_equal(vtk_to_numpy(out.GetCellData().GetArray("PMI")),
                                  vtk_to_numpy(direct.GetCellData().GetArray("PMI")))
    sphere = alg.GetOutput(1)
    assert sphere.GetNumberOfPoints() == 42
    assert sphere.GetNumberOfCells() == 80
    vmi = vtk_to_numpy(sphere.GetPointData().GetArray("VMI"))
    best = out.GetFieldData().GetArray("BestViewpoint").GetValue(0)
    assert best == int(np.nanargmin(vmi))
    with pytest.raises(ValueError):
        alg.SetBackend("no-such-backend")


def test_unstructured_grid_is_replaced_by_its_surface():
    grid = pv.ImageData(dimensions=(5, 4, 3)).cast_to_unstructured_grid()
    assert isinstance(grid, vtkUnstructuredGrid)
    out = grid.itao.ambient_occlusion(**FAST)
    assert isinstance(out, pv.PolyData)
    # the outer surface: 2 (4x3 + 4x2 + 3x2) = 52 quads
    assert out.n_cells == 52
    assert np.all(np.isfinite(out.cell_data["PMI"]))
    geometry = vtkGeometryFilter()
    geometry.SetInputData(grid)
    geometry.MergingOn()
    geometry.Update()
    np.testing.assert_array_equal(out.points, pv.wrap(geometry.GetOutput()).points)


def test_options_that_add_arrays(sphere_mesh):
    points, tris = sphere_mesh
    r = itao.compute(points, tris, entropic_index=1.5, compute_saliency=True, compute_classic_ao=True,
                     classic_ao_samples=16, viewpoint_colors=np.tile([0.2, 0.4, 0.6], (42, 1)), **FAST)
    n = len(tris)
    assert r.cell_data["GeneralizedPMI"].shape == (n,)
    assert r.cell_data["Saliency"].shape == (n,) and r.point_data["Saliency"].shape == (len(points),)
    assert r.cell_data["ClassicAO"].dtype == np.float32
    assert np.all((r.cell_data["ClassicAO"] >= 0) & (r.cell_data["ClassicAO"] <= 1))
    assert r.cell_data["ColorAO"].shape == (n, 3) and r.cell_data["ColorAO"].dtype == np.uint8
    assert r.point_data["ColorAOFloat"].shape == (len(points), 3)
    assert r.viewpoints["Color"].shape == (42, 3)
    assert "GeneralizedMutualInformation" in r.field_data
    assert "GeneralizedVMI" in r.viewpoints


def test_best_views_and_custom_weights(sphere_mesh):
    points, tris = sphere_mesh
    best = itao.compute(points, tris, importance_mode="BestViews", number_of_best_views=3, **FAST)
    assert sorted(best.viewpoints["BestViewRank"][best.viewpoints["BestViewRank"] > 0]) == [1, 2, 3]
    w = np.zeros(42)
    w[5] = 1.0
    custom = itao.compute(points, tris, importance_mode="custom", viewpoint_weights=w, **FAST)
    np.testing.assert_array_equal(custom.viewpoints["ViewpointProbability"], w)


def test_return_viewpoints(sphere_mesh):
    points, tris = sphere_mesh
    mesh = pv.PolyData(points, np.hstack([np.full((len(tris), 1), 3), tris]).ravel())
    out, sphere = itao.ambient_occlusion(mesh, return_viewpoints=True, **FAST)
    assert isinstance(sphere, pv.PolyData) and sphere.n_points == 42
    assert "VMI" in sphere.point_data and "ViewpointProbability" in sphere.point_data


def test_accessor_without_importing_itao():
    """mesh.itao comes from the package's pyvista.accessors entry point."""
    import subprocess
    import sys

    code = ("import sys, pyvista as pv\n"
            "m = pv.Sphere(theta_resolution=12, phi_resolution=8)\n"
            "assert 'itao' not in sys.modules\n"
            "out = m.itao.ambient_occlusion(backend='embree', viewpoint_subdivision=0, resolution=32)\n"
            "print(out.n_cells, 'PMI' in out.cell_data)\n")
    done = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    assert done.stdout.split()[-1] == "True"


def test_algorithm_abort_and_errors():
    source = vtkSphereSource()
    alg = itao.InformationAmbientOcclusion(**FAST)
    alg.SetInputConnection(source.GetOutputPort())
    fractions = []

    def on_progress(caller, event):
        fractions.append(caller.GetProgress())
        if caller.GetProgress() > 0.3:
            caller.SetAbortExecute(1)

    tag = alg.AddObserver("ProgressEvent", on_progress)
    alg.Update()
    assert fractions and alg.GetOutput().GetNumberOfCells() == 0
    alg.RemoveObserver(tag)
    alg.SetAbortExecute(0)
    alg.SetOption("importance_mode", "custom")
    with pytest.raises(itao.ComputeError, match="ImportanceMode is Custom but there are no weights"):
        alg.Update()
    alg.SetOption("importance_mode", "uniform")
    alg.Update()
    assert alg.GetOutput().GetCellData().GetArray("PMI") is not None
