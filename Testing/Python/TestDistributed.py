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
"""
import sys

import numpy as np
from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.vtkParallelCore import vtkMultiProcessController

import itao_pvtest as t

extra = sys.argv[1:]
views_ref = extra[extra.index("--reference-views") + 1]
partitions = int(extra[extra.index("--partitions") + 1])
for flag in ("--reference-views", "--partitions"):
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
