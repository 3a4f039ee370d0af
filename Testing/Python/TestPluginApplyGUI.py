# SPDX-License-Identifier: BSD-3-Clause
"""What the ParaView GUI shows after Apply, untouched: `paraview --script=TestPluginApplyGUI.py`
(run under run_under_xvfb.sh; ITAO_PLUGIN, ITAO_DATA, ITAO_OUTPUT come from ctest).

A mesh is opened and applied, then the filter is added with no settings and applied the way the
properties panel's Apply does it (ParaView 5.11, pqApplyBehavior::showData: each output port in
its preferred view through vtkSMParaViewPipelineControllerWithRendering::ShowInPreferredView,
the camera reset when the port is the only visible representation, a scalar bar for a port
coloured by an array, the input hidden). Then:

* the viewpoint sphere (port 1) is not shown, the mesh is a surface coloured by the point
  InformationAO through a grey map, lit by Ambient 0.6 / Diffuse 0.4 / Specular 0, and one
  scalar bar at most is visible;
* on the GUI's own screenshot, the pixels the mesh covers (those that change when the mesh is
  hidden) are grey (no channel far from the pixel's mean: Cool to Warm would be blue to red),
  shaded (not one flat grey), and their bounding box spans more than half the picture's width
  or height (the camera frames the mesh, not a sphere three radii wide).
"""
import os
import traceback


def say(text):
    """The GUI keeps print()'s output in its own window: write to the terminal."""
    os.write(2, (text + "\n").encode())


def apply_like_the_gui(simple, source, view):
    """pqApplyBehavior::showData of ParaView 5.11 for a source's first Apply, in its order."""
    from paraview.modules.vtkRemotingViews import (vtkSMParaViewPipelineControllerWithRendering,
                                                   vtkSMPVRepresentationProxy)
    controller = vtkSMParaViewPipelineControllerWithRendering()
    for port in range(source.GetNumberOfOutputPorts()):
        shown_in = controller.ShowInPreferredView(source.SMProxy, port, view.SMProxy)
        if shown_in is None:
            continue
        visible = [r for r in view.Representations
                   if r.GetProperty("Input") is not None and r.Visibility]
        if len(visible) == 1:
            view.ResetCamera()
        if port == 0 and hasattr(source, "Input"):
            simple.Hide(source.Input, view)
        rep = shown_in.FindRepresentation(source.SMProxy, port)
        if vtkSMPVRepresentationProxy.GetUsingScalarColoring(rep):  # the GUI's default bar mode
            vtkSMPVRepresentationProxy.SetScalarBarVisibility(rep, shown_in, True)
    simple.Render(view)


def main():
    import numpy
    from paraview import simple
    from paraview import servermanager as sm
    import itao_pvtest as t
    plugin, data, out = (os.environ[k] for k in ("ITAO_PLUGIN", "ITAO_DATA", "ITAO_OUTPUT"))
    os.makedirs(out, exist_ok=True)
    simple.LoadPlugin(plugin, remote=False, ns=vars(simple))
    view = simple.GetActiveViewOrCreate("RenderView")
    mesh = simple.OpenDataFile(os.path.join(data, "bunny.obj"))
    apply_like_the_gui(simple, mesh, view)
    ao = simple.InformationAmbientOcclusion(Input=mesh)  # no settings
    apply_like_the_gui(simple, ao, view)

    t.check(view.SMProxy.FindRepresentation(ao.SMProxy, 1) is None,
            "the viewpoint sphere (port 1) is shown after Apply")
    rep = simple.GetDisplayProperties(ao, view)
    t.check(rep.Visibility == 1 and rep.Representation == "Surface",
            "the mesh: visibility %r, %s" % (rep.Visibility, rep.Representation))
    t.check(list(rep.ColorArrayName) == ["POINTS", "InformationAO"],
            "the mesh is coloured by %r" % list(rep.ColorArrayName))
    t.check((rep.Ambient, rep.Diffuse, rep.Specular) == (0.6, 0.4, 0.0),
            "lighting: Ambient %g, Diffuse %g, Specular %g" % (rep.Ambient, rep.Diffuse, rep.Specular))
    rgb = numpy.array(rep.LookupTable.RGBPoints).reshape(-1, 4)[:, 1:]
    t.check(len(rgb) >= 2 and numpy.abs(rgb - rgb.mean(axis=1, keepdims=True)).max() < 1e-6
            and rgb[:, 0].min() < 0.1 and rgb[:, 0].max() > 0.9,
            "the colour map is not black to white grey: %r" % rgb.tolist())
    bars = [b for b in sm.ProxyManager().GetProxiesInGroup("scalar_bars").values() if b.Visibility]
    t.check(len(bars) <= 1, "%d scalar bars: %r" % (len(bars), [b.Title for b in bars]))
    say("ok port 1 hidden, point InformationAO in grey, Ambient 0.6 Diffuse 0.4, %d scalar bar(s)"
          % len(bars))

    shot = os.path.join(out, "apply.png")
    simple.SaveScreenshot(shot, view, TransparentBackground=0)  # what the user sees
    rep.Visibility = 0
    bare = os.path.join(out, "apply-without-mesh.png")
    simple.SaveScreenshot(bare, view, TransparentBackground=0)
    rep.Visibility = 1
    image = t.read_png(shot)[:, :, :3].astype(float)
    without = t.read_png(bare)[:, :, :3].astype(float)
    t.check(image.shape == without.shape, "two screenshots of different sizes")
    mesh_pixels = numpy.abs(image - without).sum(axis=2) > 30
    t.check(mesh_pixels.mean() > 0.02, "the mesh covers %.3f of the picture" % mesh_pixels.mean())
    colours = image[mesh_pixels]
    tint = numpy.abs(colours - colours.mean(axis=1, keepdims=True)).max(axis=1)
    # grey up to the warm/cool tint of ParaView's light kit (Cool to Warm: > 60)
    t.check(numpy.percentile(tint, 99) < 16, "the mesh is not grey: 99th percentile of a channel's "
            "distance from the pixel's grey %.1f" % numpy.percentile(tint, 99))
    t.check(colours.mean(axis=1).std() > 8, "the mesh is one flat grey (std %.1f)"
            % colours.mean(axis=1).std())
    rows, cols = numpy.nonzero(mesh_pixels)
    h, w = mesh_pixels.shape
    span_w, span_h = (cols.max() - cols.min() + 1) / w, (rows.max() - rows.min() + 1) / h
    t.check(max(span_w, span_h) > 0.5, "the mesh spans only %.2f of the width and %.2f of the "
            "height" % (span_w, span_h))
    say("ok %s (%dx%d): mesh on %.3f, spans %.2f x %.2f, tint p99 %.1f, grey std %.1f"
          % (shot, w, h, mesh_pixels.mean(), span_w, span_h, numpy.percentile(tint, 99),
             colours.mean(axis=1).std()))


try:
    main()
    code, text = 0, "TestPluginApplyGUI: passed"
except Exception:
    code, text = 1, "TestPluginApplyGUI: FAILED\n" + traceback.format_exc()
say(text)
os._exit(code)
