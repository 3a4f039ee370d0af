# SPDX-License-Identifier: BSD-3-Clause
"""ShadedScalar under MPI (mpirun -np N pvbatch): the colour map spans the
scalar's range over every rank, not each rank's own piece.

The cup, cut into one piece per rank by RedistributeDataSet, gets a point
array Temperature = x + y (so that the pieces' ranges differ); with the
Grayscale map every rank's ShadedScalar must be
round(255 * (T - lo) / (hi - lo) * InformationAO) with lo, hi the range over
all ranks.
"""
from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.vtkParallelCore import vtkMultiProcessController

import itao_pvtest as t

args = t.parse_args()
t.load_plugin(args.plugin, globals())
ranks = vtkMultiProcessController.GetGlobalController().GetNumberOfProcesses()
t.check(ranks > 1, "run under mpirun with more than one rank (got %d)" % ranks)

mesh = OpenDataFile(args.data + "/cup.obj")
pieces = RedistributeDataSet(Input=mesh, BoundaryMode="Assign to one region",
                             NumberOfPartitions=ranks)
surface = ExtractSurface(Input=pieces)
heat = Calculator(Input=surface, ResultArrayName="Temperature", Function="coordsX+coordsY")
ao = InformationAmbientOcclusion(Input=heat)
ao.ViewpointSubdivision = 1
ao.Resolution = 64
ao.ShadeArray = ["POINTS", "Temperature"]
ao.ShadeColorMap = "Grayscale"
ao.UpdatePipeline()

local = [sm.Fetch(heat, r).GetPointData().GetArray("Temperature").GetRange() for r in range(ranks)]
lo, hi = min(r[0] for r in local), max(r[1] for r in local)
print("Temperature ranges per rank:", local, "all:", (lo, hi))
t.check(len(set(local)) > 1, "the pieces' ranges should differ: %r" % local)
for r in range(ranks):
    piece = sm.Fetch(ao, r)
    pd = piece.GetPointData()
    rgb, a, temp = pd.GetArray("ShadedScalar"), pd.GetArray("InformationAO"), pd.GetArray("Temperature")
    t.check(rgb is not None and rgb.GetNumberOfTuples() == piece.GetNumberOfPoints(),
            "rank %d: no ShadedScalar for its %d points" % (r, piece.GetNumberOfPoints()))
    worst = max(abs(rgb.GetComponent(i, k) - round(255 * (temp.GetValue(i) - lo) / (hi - lo) * a.GetValue(i)))
                for i in range(piece.GetNumberOfPoints()) for k in range(3))
    t.check(worst <= 1, "rank %d: ShadedScalar is off by %d / 255 from the global range's" % (r, worst))
    print("ok rank %d: %d points, within %d / 255" % (r, piece.GetNumberOfPoints(), worst))
