# SPDX-License-Identifier: BSD-3-Clause
"""Time the filter in parallel ParaView on a mesh (on demand, not in CI):

    mpirun --oversubscribe -np N pvbatch Testing/Benchmarks/distributed_benchmark.py \\
        PLUGIN.so MESH [BACKEND]

The mesh is split across the N ranks by RedistributeDataSet; prints the wall
seconds of the filter alone (the pieces are ready before the clock starts).
"""
import sys
import time

from paraview.simple import *  # noqa: F401,F403
from vtkmodules.vtkParallelCore import vtkMultiProcessController

plugin, mesh_file = sys.argv[1], sys.argv[2]
backend = sys.argv[3] if len(sys.argv) > 3 else "Embree"
LoadPlugin(plugin, remote=False, ns=globals())
ranks = vtkMultiProcessController.GetGlobalController().GetNumberOfProcesses()
mesh = OpenDataFile(mesh_file)
surface = ExtractSurface(Input=RedistributeDataSet(Input=mesh)) if ranks > 1 else mesh
surface.UpdatePipeline()
ao = InformationAmbientOcclusion(Input=surface)
ao.Backend = backend
t = time.time()
ao.UpdatePipeline()
print("distributed ranks=%d backend=%s cells=%d: %.2f s"
      % (ranks, backend, ao.GetDataInformation().GetNumberOfCells(), time.time() - t))
