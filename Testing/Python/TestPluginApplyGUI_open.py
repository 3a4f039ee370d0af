# SPDX-License-Identifier: BSD-3-Clause
"""TestPluginApplyGUI, first step (in the GUI's Python shell): loads the plugin by path
(ITAO_PLUGIN), opens Data/bunny.obj, shows it with the camera on it, and selects it, so that the
Filters menu applies the filter to it."""
import os

from paraview import simple

simple.LoadPlugin(os.environ["ITAO_PLUGIN"], remote=False, ns=vars(simple))
mesh = simple.OpenDataFile(os.path.join(os.environ["ITAO_DATA"], "bunny.obj"))
view = simple.GetActiveViewOrCreate("RenderView")
simple.Show(mesh, view)
simple.ResetCamera(view)
simple.Render(view)
simple.SetActiveSource(mesh)
