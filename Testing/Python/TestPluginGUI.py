# SPDX-License-Identifier: BSD-3-Clause
"""The plugin in the ParaView GUI: `xvfb-run -a paraview --script=TestPluginGUI.py`.

Loads the plugin by path, applies the filter to a mesh, shows it in the GUI's
render view, renders, runs the filter again after a property change (the
OSMesa context lives on its own thread, so ParaView's own GL must be unharmed)
and renders again. Asserts on the output's numbers and on the GUI's picture,
then leaves the application with the test's exit code (ITAO_PLUGIN, ITAO_DATA,
ITAO_OUTPUT come from ctest's environment).
"""
import os
import sys
import traceback


def main():
    from paraview import simple
    import itao_pvtest as t
    plugin, data, out = (os.environ[k] for k in ("ITAO_PLUGIN", "ITAO_DATA", "ITAO_OUTPUT"))
    os.makedirs(out, exist_ok=True)
    # In the GUI the proxy definitions reach paraview.simple itself.
    simple.LoadPlugin(plugin, remote=False, ns=vars(simple))
    t.check(hasattr(simple, "InformationAmbientOcclusion"), "the plugin did not load in the GUI")
    mesh = simple.OpenDataFile(os.path.join(data, "cup.obj"))
    ao = simple.InformationAmbientOcclusion(Input=mesh)
    ao.ViewpointSubdivision = 2
    ao.Resolution = 128
    ao.Backend = "OSMesa"
    view = simple.GetActiveViewOrCreate("RenderView")
    display = simple.Show(ao, view)
    simple.ColorBy(display, ("POINTS", "InformationAO"))
    view.ViewSize = [320, 320]
    simple.ResetCamera(view)
    simple.Render(view)
    first = os.path.join(out, "gui-1.png")
    simple.SaveScreenshot(first, view, ImageResolution=[320, 320])

    from paraview import servermanager as sm
    result = sm.Fetch(ao)
    t.check(result.GetNumberOfCells() == 6144, "cells: %d" % result.GetNumberOfCells())
    pmi = t.to_numpy(result.GetCellData().GetArray("PMI"))
    t.check(pmi.min() > 1.0 and pmi.max() < 6.0, "PMI range %g..%g" % (pmi.min(), pmi.max()))
    mi = result.GetFieldData().GetArray("MutualInformation").GetValue(0)
    t.check(2.0 < mi < 2.2, "MutualInformation %g" % mi)

    ao.Resolution = 96  # runs the filter again, between two GUI renders
    simple.Render(view)
    second = os.path.join(out, "gui-2.png")
    simple.SaveScreenshot(second, view, ImageResolution=[320, 320])

    import numpy
    from vtkmodules.vtkIOImage import vtkPNGReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    for png in (first, second):
        r = vtkPNGReader()
        r.SetFileName(png)
        r.Update()
        img = vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).astype(float)
        background = img[0]
        covered = numpy.abs(img[:, :3] - background[:3]).sum(axis=1) > 30
        t.check(0.05 < covered.mean() < 0.9, "%s: mesh covers %.3f of the picture" % (png, covered.mean()))
        t.check(img[covered, :3].std() > 5, "%s: the mesh is one flat colour" % png)
        print("ok %s: mesh covers %.3f, std %.1f" % (png, covered.mean(), img[covered, :3].std()))


# The GUI keeps Python's output in its own window: copy it to the terminal.
try:
    main()
    code, text = 0, "TestPluginGUI: passed\n"
except Exception:
    code, text = 1, "TestPluginGUI: FAILED\n" + traceback.format_exc()
os.write(2, text.encode())
os._exit(code)
