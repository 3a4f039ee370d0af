# SPDX-License-Identifier: BSD-3-Clause
"""The filter in parallel ParaView: `mpirun -np N pvbatch TestDistributed.py ...`.

Data/cup.obj gets a cell index (GenerateIds), is split into pieces across the
ranks by RedistributeDataSet (--partitions P; with P > N the pieces are
unequal), turned back into polydata (ExtractSurface) and given to Information
Ambient Occlusion. Every rank's arrays must equal the serial result of the
itao program on the whole mesh (--reference, --reference-views) to 1e-9
relative: PMI, VisibleArea and InformationAO per cell (matched through the
cell index), and on every rank MutualInformation and the viewpoint output
(VMI, p(v)).

Then an unstructured grid (a voxel cup of hexahedra, written as .vtu) goes
reader -> RedistributeDataSet -> the filter, with no surface extraction in
between: the filter extracts each rank's surface and leaves out the faces
between the pieces. The pieces' surfaces together must be the serial
surface (the itao program on the .vtu, --itao), face for face (matched by
centroid), with the same PMI, VisibleArea and InformationAO.
"""
import os
import subprocess
import sys

import numpy as np
from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.vtkParallelCore import vtkMultiProcessController

import itao_pvtest as t

extra = sys.argv[1:]
views_ref = extra[extra.index("--reference-views") + 1]
partitions = int(extra[extra.index("--partitions") + 1])
itao = extra[extra.index("--itao") + 1]
for flag in ("--reference-views", "--partitions", "--itao"):
    i = extra.index(flag)
    del extra[i:i + 2]
args = t.parse_args(extra)
t.load_plugin(args.plugin, globals())

ranks = vtkMultiProcessController.GetGlobalController().GetNumberOfProcesses()
t.check(ranks > 1, "run under mpirun with more than one rank (got %d)" % ranks)

mesh = OpenDataFile(args.data + "/cup.obj")
ids = GenerateIds(Input=mesh, GeneratePointIds=0, GenerateCellIds=1, CellIdsArrayName="CellIndex")
pieces = RedistributeDataSet(Input=ids, BoundaryMode="Assign to one region",
                             NumberOfPartitions=partitions)
surface = ExtractSurface(Input=pieces)
ao = InformationAmbientOcclusion(Input=surface)
ao.ViewpointSubdivision = 2
ao.Resolution = 128
ao.Backend = "OSMesa"
ao.UpdatePipeline()

counts = [sm.Fetch(surface, r).GetNumberOfCells() for r in range(ranks)]
print("cells per rank:", counts)
t.check(sum(counts) == 6144, "the pieces hold %d cells, not 6144" % sum(counts))
t.check(all(c > 0 for c in counts), "a rank has no piece: %r" % counts)
if partitions > ranks:
    t.check(len(set(counts)) > 1, "the pieces should be unequal: %r" % counts)

ref = t.read_vtp(args.reference)
ref_views = t.read_vtp(views_ref)
ref_mi = ref.GetFieldData().GetArray("MutualInformation").GetValue(0)

for r in range(ranks):
    piece = sm.Fetch(ao, r)
    t.check(piece.GetNumberOfCells() == counts[r], "rank %d output has %d cells, its piece %d"
            % (r, piece.GetNumberOfCells(), counts[r]))
    index = t.to_numpy(piece.GetCellData().GetArray("CellIndex")).astype(int)
    for name, rtol in (("PMI", 1e-9), ("VisibleArea", 1e-9), ("InformationAO", 1e-6)):
        # (InformationAO is float32: compared to 1e-6 relative, or absolute near 0)
        mine = t.to_numpy(piece.GetCellData().GetArray(name)).astype(float)
        serial = t.to_numpy(ref.GetCellData().GetArray(name)).astype(float)[index]
        seen = np.isfinite(serial)
        t.check(np.array_equal(seen, np.isfinite(mine)), "rank %d %s: NaN cells differ" % (r, name))
        err = np.abs(mine[seen] - serial[seen]) / np.maximum(np.abs(serial[seen]),
                                                            1.0 if name == "InformationAO" else 1e-300)
        t.check(err.max() <= rtol, "rank %d %s: relative difference %g" % (r, name, err.max()))
        print("ok rank %d %s: %d cells, max relative difference %.2g" % (r, name, len(mine), err.max()))
    t.check_close(piece.GetFieldData().GetArray("MutualInformation").GetValue(0), ref_mi, 1e-9,
                  "rank %d MutualInformation" % r)
    views = sm.Fetch(ao, r, None, 1)
    for name in ("VMI", "ViewpointProbability", "ViewpointEntropy"):
        mine = t.to_numpy(views.GetPointData().GetArray(name))
        serial = t.to_numpy(ref_views.GetPointData().GetArray(name))
        err = np.abs(mine - serial) / np.maximum(np.abs(serial), 1e-300)
        t.check(len(mine) == 162 and err.max() <= 1e-9,
                "rank %d %s: %d values, relative difference %g" % (r, name, len(mine), err.max()))
    print("ok rank %d viewpoints: VMI, p(v), H(v) equal the serial ones" % r)


# Kept visibility under MPI (issue 21): a downstream change renders nothing on
# any rank (each keeps its own views) and gives a fresh proxy's arrays exactly.
ao.NormalizationClip = 3.0
ao.UpdatePipeline()
fresh = InformationAmbientOcclusion(Input=surface, ViewpointSubdivision=2, Resolution=128,
                                    Backend="OSMesa", NormalizationClip=3.0)
fresh.UpdatePipeline()
for r in range(ranks):
    kept, new = sm.Fetch(ao, r), sm.Fetch(fresh, r)
    t.check(kept.GetFieldData().GetArray("VisibilityReused").GetValue(0) == 1,
            "rank %d rendered again after a NormalizationClip change" % r)
    t.check(new.GetFieldData().GetArray("VisibilityReused").GetValue(0) == 0, "rank %d: a new proxy reused" % r)
    for name in ("InformationAO", "PMI"):
        t.check(np.array_equal(t.to_numpy(kept.GetCellData().GetArray(name)),
                               t.to_numpy(new.GetCellData().GetArray(name)), equal_nan=True),
                "rank %d %s on kept visibility differs from a fresh run's" % (r, name))
print("ok every rank: a NormalizationClip change on kept visibility, the fresh run's arrays")
# --- An unstructured grid: reader -> RedistributeDataSet -> the filter. ---

def cup_grid(path):
    """A 16 x 16 x 10 block of voxels without its 12 x 12 x 8 top centre, as a
    grid of hexahedra with a cell and a point array, written to `path`."""
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkFiltersCore import vtkThreshold
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter
    from vtkmodules.util.numpy_support import numpy_to_vtk
    n = (16, 16, 10)
    image = vtkImageData()
    image.SetDimensions(n[0] + 1, n[1] + 1, n[2] + 1)
    image.SetOrigin(-1.6, -1.6, -1.0)
    image.SetSpacing(0.2, 0.2, 0.2)
    k, j, i = np.meshgrid(range(n[2]), range(n[1]), range(n[0]), indexing="ij")
    hole = (i >= 2) & (i < 14) & (j >= 2) & (j < 14) & (k >= 2)
    inside = numpy_to_vtk((~hole).ravel().astype(np.float64), deep=1)
    inside.SetName("Inside")
    image.GetCellData().AddArray(inside)
    temperature = numpy_to_vtk((i + 3.0 * j + 7.0 * k).ravel().astype(np.float64), deep=1)
    temperature.SetName("Temperature")
    image.GetCellData().AddArray(temperature)
    threshold = vtkThreshold()
    threshold.SetInputData(image)
    threshold.SetInputArrayToProcess(0, 0, 0, 1, "Inside")  # cells
    threshold.SetLowerThreshold(0.5)
    threshold.SetUpperThreshold(1.5)
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetInputConnection(threshold.GetOutputPort())
    writer.SetFileName(path)
    t.check(writer.Write() == 1, "cannot write %s" % path)


def centroid_keys(pd):
    """Each cell's centroid, rounded to 1e-6, as a tuple (voxel faces: unique)."""
    from vtkmodules.vtkFiltersCore import vtkCellCenters
    centres = vtkCellCenters()
    centres.SetInputData(pd)
    centres.VertexCellsOff()
    centres.Update()
    c = t.to_numpy(centres.GetOutput().GetPoints().GetData())
    return [tuple(x) for x in np.round(c, 6)]


os.makedirs(args.output, exist_ok=True)
grid_file = os.path.join(args.output, "cup-grid.vtu")
grid_ref_file = os.path.join(args.output, "cup-grid-serial.vtp")
cup_grid(grid_file)
subprocess.run([itao, grid_file, "-o", grid_ref_file, "--backend", "osmesa", "--subdivision", "2",
                "--resolution", "128", "-q"], check=True)
grid_ref = t.read_vtp(grid_ref_file)
grid_ref_index = {key: c for c, key in enumerate(centroid_keys(grid_ref))}
t.check(len(grid_ref_index) == grid_ref.GetNumberOfCells(), "serial face centroids are not unique")

grid = XMLUnstructuredGridReader(FileName=[grid_file])
grid_pieces = RedistributeDataSet(Input=grid, BoundaryMode="Assign to one region",
                                  NumberOfPartitions=partitions)
grid_ao = InformationAmbientOcclusion(Input=grid_pieces)
grid_ao.ViewpointSubdivision = 2
grid_ao.Resolution = 128
grid_ao.Backend = "OSMesa"
grid_ao.UpdatePipeline()

volume_counts = [sm.Fetch(grid_pieces, r).GetNumberOfCells() for r in range(ranks)]
print("grid cells per rank:", volume_counts)
t.check(all(c > 0 for c in volume_counts), "a rank has no piece of the grid: %r" % volume_counts)
matched = set()
grid_ref_mi = grid_ref.GetFieldData().GetArray("MutualInformation").GetValue(0)
for r in range(ranks):
    piece = sm.Fetch(grid_ao, r)
    t.check(piece.IsA("vtkPolyData"), "rank %d output is a %s" % (r, piece.GetClassName()))
    t.check(piece.GetCellData().GetArray("Temperature") is not None,
            "rank %d: the grid's cell array is not passed through" % r)
    keys = centroid_keys(piece)
    t.check(all(k in grid_ref_index for k in keys),
            "rank %d: %d faces are not in the serial surface (interfaces between the pieces?)"
            % (r, sum(k not in grid_ref_index for k in keys)))
    index = np.array([grid_ref_index[k] for k in keys], dtype=int)
    t.check(not matched.intersection(index), "rank %d repeats faces of another rank" % r)
    matched.update(index)
    for name, rtol in (("PMI", 1e-9), ("VisibleArea", 1e-9), ("InformationAO", 1e-6)):
        mine = t.to_numpy(piece.GetCellData().GetArray(name)).astype(float)
        serial = t.to_numpy(grid_ref.GetCellData().GetArray(name)).astype(float)[index]
        seen = np.isfinite(serial)
        t.check(np.array_equal(seen, np.isfinite(mine)), "rank %d grid %s: NaN cells differ" % (r, name))
        err = np.abs(mine[seen] - serial[seen]) / np.maximum(np.abs(serial[seen]),
                                                            1.0 if name == "InformationAO" else 1e-300)
        t.check(err.max() <= rtol, "rank %d grid %s: relative difference %g" % (r, name, err.max()))
        print("ok rank %d grid %s: %d faces, max relative difference %.2g" % (r, name, len(mine), err.max()))
    t.check_close(piece.GetFieldData().GetArray("MutualInformation").GetValue(0), grid_ref_mi, 1e-9,
                  "rank %d grid MutualInformation" % r)
t.check(len(matched) == grid_ref.GetNumberOfCells(),
        "the ranks' surfaces hold %d of the %d serial faces" % (len(matched), grid_ref.GetNumberOfCells()))
print("ok the pieces' surfaces are the serial surface: %d faces" % len(matched))
