# SPDX-License-Identifier: BSD-3-Clause
"""NaN properties in pvpython (issue 24): the filter refuses them and keeps
its value, so the result is the default run's, bit for bit, instead of NaN
cameras (DistanceFactor), NaN PMI (ImportanceFloor with BestViews) or
ClassicAO = 1 (ClassicAOMaxDistance). The wrapped setters are the ones that
vtkITAOSetClampMacro defines (the client-server wrapper expands the macro).
"""
import math

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

import itao_pvtest as t

args = t.parse_args()
t.load_plugin(args.plugin, globals())

source = Sphere(ThetaResolution=16, PhiResolution=8)
cases = [("DistanceFactor", {}), ("ImportanceFloor", {"ImportanceMode": "BestViews"}),
         ("ClassicAOMaxDistance", {"ComputeClassicAO": 1, "ClassicAOSamples": 16})]
for name, extra in cases:
    results = []
    for value in (None, float("nan")):
        f = InformationAmbientOcclusion(Input=source, ViewpointSubdivision=1, Resolution=32,
                                        Backend="Embree", **extra)
        if value is not None:
            setattr(f, name, value)
        f.UpdatePipeline()
        mesh = sm.Fetch(f, idx=0)
        views = sm.Fetch(f, idx=1)
        pmi = t.to_numpy(mesh.GetCellData().GetArray("PMI"))
        xyz = t.to_numpy(views.GetPoints().GetData())
        t.check(all(math.isfinite(v) for v in xyz.ravel()), "%s=nan: non-finite cameras" % name)
        t.check(all(math.isfinite(v) for v in pmi), "%s=nan: NaN PMI" % name)
        arrays = [pmi.tolist(), xyz.ravel().tolist()]
        if "ComputeClassicAO" in extra:
            arrays.append(t.to_numpy(mesh.GetCellData().GetArray("ClassicAO")).tolist())
        results.append(arrays)
        Delete(f)
    t.check(results[0] == results[1], "%s=nan changed the result" % name)
    print("ok %s = nan refused, the default kept" % name)
