# SPDX-License-Identifier: BSD-3-Clause
"""What the ParaView GUI shows after Apply, untouched (the last step of TestPluginApplyGUI.xml).

The playback has opened a mesh (TestPluginApplyGUI_open.py) and applied the filter to it with the
Filters menu and the properties panel's Apply, with no settings (pqApplyBehavior shows each port
in its preferred view). Checks:

* the viewpoint sphere (port 1) is not shown, the mesh is a surface coloured by the point
  InformationAO through a grey map, lit by Ambient 0.6 / Diffuse 0.4 / Specular 0, and one
  scalar bar at most is visible;
* on the GUI's own screenshot, the pixels the mesh covers (those that change when the mesh is
  hidden) are grey (no channel far from the pixel's mean: Cool to Warm would be blue to red) and
  shaded (not one flat grey);
* after Reset Camera (what a user clicks next), which frames what is visible, the mesh's pixels
  span more than half the picture's width or height: the camera frames the mesh, not a sphere
  three radii wide;
* `import itao` works in the GUI's shell and itao.camera_at_viewpoint moves the camera there.
Ends the application with the test's status (ITAO_OUTPUT comes from ctest's environment).
"""
import os
import traceback


def say(text):
    """The GUI keeps print()'s output in its own window: write to the terminal."""
    os.write(2, (text + "\n").encode())


def main():
    import numpy
    from paraview import simple
    from paraview import servermanager as sm
    import itao_pvtest as t
    out = os.environ["ITAO_OUTPUT"]
    os.makedirs(out, exist_ok=True)
    view = simple.GetActiveView()
    ao = simple.FindSource("InformationAmbientOcclusion1")
    t.check(ao is not None, "the filter was not created from the Filters menu")
    t.check(view.SMProxy.FindRepresentation(ao.SMProxy, 0) is not None,
            "Apply did not show the filter's mesh")
    t.check(simple.GetDisplayProperties(ao.Input, view).Visibility == 0,
            "Apply did not hide the input mesh")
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

    def mesh_pixels(name):
        """The screenshot, and the pixels that change when the mesh is hidden."""
        shot = os.path.join(out, name + ".png")
        simple.SaveScreenshot(shot, view, TransparentBackground=0)  # what the user sees
        rep.Visibility = 0
        bare = os.path.join(out, name + "-without-mesh.png")
        simple.SaveScreenshot(bare, view, TransparentBackground=0)
        rep.Visibility = 1
        image = t.read_png(shot)[:, :, :3].astype(float)
        without = t.read_png(bare)[:, :, :3].astype(float)
        t.check(image.shape == without.shape, "two screenshots of different sizes")
        covered = numpy.abs(image - without).sum(axis=2) > 30
        t.check(covered.mean() > 0.02, "%s: the mesh covers %.3f of the picture" % (shot, covered.mean()))
        return image, covered, shot

    image, covered, shot = mesh_pixels("apply")
    colours = image[covered]
    tint = numpy.abs(colours - colours.mean(axis=1, keepdims=True)).max(axis=1)
    # grey up to the warm/cool tint of ParaView's light kit (Cool to Warm: > 60)
    t.check(numpy.percentile(tint, 99) < 16, "the mesh is not grey: 99th percentile of a channel's "
            "distance from the pixel's grey %.1f" % numpy.percentile(tint, 99))
    t.check(colours.mean(axis=1).std() > 8, "the mesh is one flat grey (std %.1f)"
            % colours.mean(axis=1).std())
    say("ok %s (%dx%d): mesh on %.3f, tint p99 %.1f, grey std %.1f" % (
        shot, image.shape[1], image.shape[0], covered.mean(), numpy.percentile(tint, 99),
        colours.mean(axis=1).std()))

    simple.ResetCamera(view)  # the toolbar's Reset Camera: frames the visible representations
    simple.Render(view)
    image, covered, shot = mesh_pixels("apply-reset-camera")
    rows, cols = numpy.nonzero(covered)
    h, w = covered.shape
    span_w, span_h = (cols.max() - cols.min() + 1) / w, (rows.max() - rows.min() + 1) / h
    t.check(max(span_w, span_h) > 0.5, "the mesh spans only %.2f of the width and %.2f of the "
            "height" % (span_w, span_h))
    say("ok %s (%dx%d): the mesh spans %.2f x %.2f" % (shot, w, h, span_w, span_h))

    # The plugin's Python module in the GUI's shell: the camera at the picture viewpoint.
    import itao
    v = itao.camera_at_viewpoint(ao, view)
    sphere = sm.Fetch(ao, idx=1)
    t.check(list(view.CameraPosition) == list(sphere.GetPoint(v)),
            "itao.camera_at_viewpoint: camera at %r, viewpoint %d at %r"
            % (list(view.CameraPosition), v, sphere.GetPoint(v)))
    simple.SaveScreenshot(os.path.join(out, "apply-picture-view.png"), view, TransparentBackground=0)
    say("ok import itao in the GUI: camera at the picture viewpoint %d" % v)


try:
    main()
    code, text = 0, "TestPluginApplyGUI: passed"
except Exception:
    code, text = 1, "TestPluginApplyGUI: FAILED\n" + traceback.format_exc()
say(text)
os._exit(code)
