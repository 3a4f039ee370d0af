# SPDX-License-Identifier: BSD-3-Clause
"""The installed plugin, found the way the README says: PV_PLUGIN_PATH names
<prefix>/lib/paraview-5.11/plugins/ITAO and LoadDistributedPlugin("ITAO")
loads it by name. Its result equals the installed C++ example's output
(--reference, the .vtp that Documentation/examples/cxx wrote) to 1e-9.
"""
import os

import numpy as np
from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403

import itao_pvtest as t

p = __import__("argparse").ArgumentParser()
p.add_argument("--data", required=True)
p.add_argument("--reference", required=True)
args = p.parse_args()

t.check("PV_PLUGIN_PATH" in os.environ, "PV_PLUGIN_PATH is not set")
LoadDistributedPlugin("ITAO", remote=False, ns=globals())
t.check("InformationAmbientOcclusion" in globals(), "LoadDistributedPlugin('ITAO') failed")
import itao  # noqa: E402  (the plugin's Python module, embedded in the installed ITAO.so)
t.check(callable(getattr(itao, "camera_at_viewpoint", None)), "itao.camera_at_viewpoint is missing")

ao = InformationAmbientOcclusion(Input=OpenDataFile(args.data + "/cup.obj"),
                                 ViewpointSubdivision=2, Resolution=128)
out = sm.Fetch(ao)
ref = t.read_vtp(args.reference)
t.check_close(out.GetFieldData().GetArray("MutualInformation").GetValue(0),
              ref.GetFieldData().GetArray("MutualInformation").GetValue(0), 1e-9,
              "MutualInformation of the installed plugin against the C++ example")
a = t.to_numpy(out.GetPointData().GetArray("InformationAO"))
b = t.to_numpy(ref.GetPointData().GetArray("InformationAO"))
t.check(a.shape == b.shape and np.abs(a - b).max() <= 1e-6,
        "point InformationAO differs from the C++ example's")
print("TestInstalledPlugin: passed")
