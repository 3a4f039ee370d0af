# SPDX-License-Identifier: BSD-3-Clause
"""A rank with an invalid input does not leave the others waiting:
`mpirun -np 2 pvbatch TestDistributedInvalid.py --plugin ITAO.so --data DIR`.

Every rank makes a triangle mesh in a Programmable Source; the last rank's cell
array has offsets that run backwards (the broken offsets a damaged legacy file
can produce). The filter refuses it on that rank, the other ranks learn it
from a collective and refuse too, so the run ends (ctest's timeout would
catch a hang) and no rank outputs arrays computed from a partial scene.
"""
from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.vtkParallelCore import vtkMultiProcessController

import itao_pvtest as t

args = t.parse_args()
t.load_plugin(args.plugin, globals())
ranks = vtkMultiProcessController.GetGlobalController().GetNumberOfProcesses()
t.check(ranks > 1, "run under mpirun with more than one rank (got %d)" % ranks)

source = ProgrammableSource(OutputDataSetType="vtkPolyData")
source.Script = """
import numpy as np
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkParallelCore import vtkMultiProcessController
c = vtkMultiProcessController.GetGlobalController()
rank, last = c.GetLocalProcessId(), c.GetNumberOfProcesses() - 1
pts = vtkPoints()
for x, y, z in [(0, 0, rank), (1, 0, rank), (0, 1, rank), (1, 1, rank)]:
    pts.InsertNextPoint(x, y, z)
offsets = np.array([0, 3, 6] if rank != last else [0, 6, 3], dtype=np.int64)
conn = np.array([0, 1, 2, 1, 3, 2], dtype=np.int64)
cells = vtkCellArray()
cells.SetData(numpy_to_vtk(offsets, deep=1), numpy_to_vtk(conn, deep=1))
out = self.GetPolyDataOutput()
out.SetPoints(pts)
out.SetPolys(cells)
"""
ao = InformationAmbientOcclusion(Input=source)
ao.ViewpointSubdivision = 1
ao.Resolution = 32
ao.Backend = "Embree"
ao.UpdatePipeline()
for r in range(ranks):
    out = sm.Fetch(ao, r)
    t.check(out.GetCellData().GetArray("PMI") is None,
            "rank %d output PMI although the last rank's input was invalid" % r)
print("TestDistributedInvalid: %d ranks ended, none computed on a partial scene" % ranks)
