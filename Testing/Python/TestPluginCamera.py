# SPDX-License-Identifier: BSD-3-Clause
"""The pvpython helper itao.camera_at_viewpoint (the plugin's Python module; under Xvfb).

For a cone pointing up (+Y with the default ViewUp, then +Z with ViewUp 0 0 1):
* `import itao` works once the plugin is loaded;
* which="best" is the lowest VMI of port 1, which="picture" the field PictureViewpoint (10 to
  50 degrees above the horizon of ViewUp), an index is that viewpoint;
* the camera is at that point of port 1, looks at a point that is equally far from every
  viewpoint (the sphere's centre), its up is unit, orthogonal to the viewing direction and
  on ViewUp's side (unless the view looks along ViewUp), and its view angle is the filter's frustum, 2 asin(1 / DistanceFactor);
* the picture is upright: ViewUp projects upwards on the screen, and on the screenshot the
  cone's silhouette is narrow at the top (the apex) and wide at the bottom (the base).
"""
import math
import os

import numpy as np
from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403

import itao_pvtest as t

args = t.parse_args()
t.load_plugin(args.plugin, globals())
import itao  # noqa: E402  (the plugin's Python module, there once the plugin is loaded)

os.makedirs(args.output, exist_ok=True)
SIZE = [240, 240]
view = CreateView("RenderView")
view.ViewSize = SIZE
view.OrientationAxesVisibility = 0
view.Background = [1.0, 1.0, 1.0]
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0


def check_camera(ao, which, up_axis, name):
    v = itao.camera_at_viewpoint(ao, view, which=which)
    sphere = sm.Fetch(ao, idx=1)
    fd = sm.Fetch(ao, idx=0).GetFieldData()
    vmi = t.to_numpy(sphere.GetPointData().GetArray("VMI"))
    points = t.to_numpy(sphere.GetPoints().GetData()).astype(float)
    if which == "best":
        t.check(v == int(np.argmin(vmi)), "best: viewpoint %d, lowest VMI at %d" % (v, np.argmin(vmi)))
    elif which == "picture":
        t.check(v == fd.GetArray("PictureViewpoint").GetValue(0), "picture: viewpoint %d" % v)
    else:
        t.check(v == which, "asked for viewpoint %r, got %d" % (which, v))
    position = np.array(view.CameraPosition)
    focal = np.array(view.CameraFocalPoint)
    up = np.array(view.CameraViewUp)
    t.check(np.array_equal(position, points[v]), "%s: camera at %r, viewpoint %d at %r"
            % (name, position.tolist(), v, points[v].tolist()))
    distances = np.linalg.norm(points - focal, axis=1)
    t.check(distances.std() < 1e-9 * distances.mean(),
            "%s: the focal point is not the sphere's centre (distances %g..%g)"
            % (name, distances.min(), distances.max()))
    forward = (focal - position) / np.linalg.norm(focal - position)
    t.check(abs(np.linalg.norm(up) - 1) < 1e-9 and abs(up @ forward) < 1e-9,
            "%s: view up %r not unit and orthogonal to the view" % (name, up.tolist()))
    field_up = np.array([fd.GetArray("ViewUp").GetComponent(0, c) for c in range(3)])
    t.check(np.allclose(field_up, up_axis), "the field ViewUp is %r" % field_up.tolist())
    along_up = abs(forward @ field_up) > 0.999  # looking straight down or up: no upright
    t.check(along_up or up @ field_up > 0, "%s: view up %r, ViewUp %r"
            % (name, up.tolist(), field_up.tolist()))
    elevation = math.degrees(math.asin(-forward @ field_up))
    factor = ao.DistanceFactor
    t.check(abs(view.CameraViewAngle - math.degrees(2 * math.asin(1 / factor))) < 1e-9,
            "%s: view angle %g" % (name, view.CameraViewAngle))
    # Upright on the screen: the centre plus ViewUp projects above the centre.
    camera = view.GetActiveCamera()
    m = camera.GetCompositeProjectionTransformMatrix(1.0, -1.0, 1.0)

    def screen_y(p):
        h = [sum(m.GetElement(r, c) * x for c, x in enumerate(list(p) + [1.0])) for r in range(4)]
        return h[1] / h[3]
    t.check(along_up or screen_y(focal + 0.5 * distances.mean() / factor * field_up)
            > screen_y(focal), "%s: ViewUp points down on the screen" % name)
    print("ok %s: viewpoint %d at %.1f degrees above the horizon, up %s"
          % (name, v, elevation, np.round(up, 3).tolist()))
    return v, elevation


def silhouette_widths(name):
    path = os.path.join(args.output, name + ".png")
    SaveScreenshot(path, view, ImageResolution=SIZE, TransparentBackground=0)
    image = t.read_png(path)[::-1, :, :3].astype(float)  # top row first
    mesh = np.abs(image - 255.0).max(axis=2) > 10
    rows = np.nonzero(mesh.any(axis=1))[0]
    t.check(len(rows) > 20, "%s: the cone is not in the picture" % path)
    top, bottom = rows.min(), rows.max()

    def width(fraction):
        row = mesh[int(top + fraction * (bottom - top))]
        cols = np.nonzero(row)[0]
        return cols.max() - cols.min() + 1 if len(cols) else 0
    return width(0.2), width(0.8), path


for axis, direction in (("Y", [0.0, 1.0, 0.0]), ("Z", [0.0, 0.0, 1.0])):
    cone = Cone(Direction=direction, Resolution=48, Height=2.0, Radius=0.8, Capping=1)
    ao = InformationAmbientOcclusion(Input=cone, ViewpointSubdivision=2, Resolution=96,
                                     ViewUp=direction)
    Show(ao, view)
    for which in ("picture", "best", 7):
        v, elevation = check_camera(ao, which, direction, "up %s, %r" % (axis, which))
        if which == "picture":
            t.check(10 - 1e-6 <= elevation <= 50 + 1e-6, "picture view %.1f degrees above the "
                    "horizon" % elevation)
            narrow, wide, path = silhouette_widths("cone-up%s-picture" % axis)
            t.check(narrow < 0.7 * wide, "%s: the cone is not upright (widths %d near the top, "
                    "%d near the bottom)" % (path, narrow, wide))
            print("ok %s: upright, silhouette %d px wide near the top, %d near the bottom"
                  % (path, narrow, wide))
    Hide(ao, view)

try:
    itao.camera_at_viewpoint(cone, view)
    t.check(False, "camera_at_viewpoint accepted a Cone source")
except ValueError as e:
    print("ok refuses a source that is not the filter: %s" % e)
print("TestPluginCamera: passed")
