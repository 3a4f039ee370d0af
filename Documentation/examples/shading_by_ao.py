# SPDX-License-Identifier: BSD-3-Clause
"""Colours shaded by the information AO, with pvpython: a scalar, and a model's texture.

    Testing/Python/run_under_xvfb.sh pvpython Documentation/examples/shading_by_ao.py \
        [--output-dir Documentation/images] [--subdivision S] [--resolution R] [--size N]

Two uses of the filter's shading (Documentation/UserGuide.md, "Colour a scalar,
shaded by the AO"):

1. A scalar on a surface, the way a simulation result is shown: the Utah
   teapot (Data/teapot.obj) gets a synthetic Temperature computed from its
   coordinates with a Calculator (hot at the base, where it sits on the
   stove), the filter maps it through Cool to Warm and multiplies by the point
   InformationAO into ShadedScalar, and the picture shows those colours as
   they are (Map Scalars off, no lighting: the AO is the shading), with a
   colour legend of the map itself.
   -> teapot-temperature-ao.png
2. A model's own texture times the AO, as in Figure 5 of the paper: Spot
   (Data/spot.obj) with its cow-patch texture (Data/spot-texture.png, made by
   Data/make_spot_texture.py) sampled at its texture coordinates, beside the
   same texture drawn by ParaView without the AO.
   -> spot-texture.png (texture alone), spot-texture-ao.png (ShadedTexture)

The teapot is seen from its PictureViewpoint (the lowest-VMI view above the
horizon of the filter's ViewUp, +Y), Spot from the viewpoint nearest a
three-quarter view of its face; both upright along ViewUp. The plugin is found as in
ambient_occlusion.py: ITAO_PLUGIN, PV_PLUGIN_PATH, or the build folder build/.
It prints what it wrote and checks what it computed (it exits with an error
when ShadedScalar or ShadedTexture is missing or not the shaded colours).
"""
import argparse
import math
import os
import sys

from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))

p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
p.add_argument("--output-dir", default=os.path.join(root, "Documentation", "images"))
p.add_argument("--subdivision", type=int, default=3, help="viewpoint icosphere level (3: 642)")
p.add_argument("--resolution", type=int, default=256, help="image side per viewpoint")
p.add_argument("--size", type=int, default=400, help="picture side in pixels")
args = p.parse_args()


def load_itao():
    if os.environ.get("ITAO_PLUGIN"):
        LoadPlugin(os.environ["ITAO_PLUGIN"], remote=False, ns=globals())
    elif os.environ.get("PV_PLUGIN_PATH"):
        LoadDistributedPlugin("ITAO", remote=False, ns=globals())
    if "InformationAmbientOcclusion" not in globals():
        built = os.path.join(root, "build", "lib", "paraview-5.11", "plugins", "ITAO", "ITAO.so")
        LoadPlugin(built, remote=False, ns=globals())


load_itao()
if "InformationAmbientOcclusion" not in globals():
    sys.exit("ITAO plugin not found: set PV_PLUGIN_PATH or ITAO_PLUGIN")
os.makedirs(args.output_dir, exist_ok=True)


def ambient_occlusion(source):
    ao = InformationAmbientOcclusion(Input=source)
    ao.ViewpointSubdivision = args.subdivision
    ao.Resolution = args.resolution
    return ao


def nearest_viewpoint(views, direction):
    """The viewpoint whose direction from the sphere's centre is nearest `direction`."""
    n = views.GetNumberOfPoints()
    c = [sum(views.GetPoint(i)[k] for i in range(n)) / n for k in range(3)]
    norm = math.sqrt(sum(x * x for x in direction))

    def cosine(i):
        d = [views.GetPoint(i)[k] - c[k] for k in range(3)]
        return sum(d[k] * direction[k] for k in range(3)) / (norm * math.sqrt(sum(x * x for x in d)))
    return max(range(n), key=cosine)


def picture_view(ao, width, direction=None):
    """A white render view whose camera looks from the filter's PictureViewpoint
    (or from the viewpoint nearest `direction`), up along the filter's ViewUp."""
    out = sm.Fetch(ao, idx=0)
    views = sm.Fetch(ao, idx=1)
    fd = out.GetFieldData()
    pv = int(fd.GetArray("PictureViewpoint").GetValue(0))
    if direction is not None:
        pv = nearest_viewpoint(views, direction)
    up = [fd.GetArray("ViewUp").GetComponent(0, k) for k in range(3)]
    view = CreateView("RenderView")
    view.ViewSize = [width, args.size]
    view.OrientationAxesVisibility = 0
    view.Background = [1.0, 1.0, 1.0]
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    b = out.GetBounds()
    view.CameraFocalPoint = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
    view.CameraPosition = list(views.GetPoint(pv))
    view.CameraViewUp = up
    return view, out


def show_colours(ao, view, array):
    """The mesh coloured by an RGB point array as it is, unlit."""
    rep = Show(OutputPort(ao, 0), view)
    ColorBy(rep, ("POINTS", array))
    rep.MapScalars = 0
    rep.Ambient, rep.Diffuse, rep.Specular = 1.0, 0.0, 0.0
    HideScalarBarIfNotNeeded(GetColorTransferFunction(array), view)
    return rep


def save(view, name, zoom=1.0):
    view.ResetCamera()
    GetActiveCamera().Zoom(zoom)
    path = os.path.join(args.output_dir, name)
    SaveScreenshot(path, view, ImageResolution=list(view.ViewSize), TransparentBackground=0)
    if not os.path.isfile(path):
        sys.exit("cannot write %s" % path)
    print("wrote %s" % path)


def check_shaded(out, array, colour_of_point):
    """ShadedScalar / ShadedTexture equal colour x InformationAO at every point (to 1/255)."""
    rgb = out.GetPointData().GetArray(array)
    ao = out.GetPointData().GetArray("InformationAO")
    if rgb is None or rgb.GetNumberOfComponents() != 3:
        sys.exit("no RGB point array %s" % array)
    worst = 0
    for i in range(out.GetNumberOfPoints()):
        c = colour_of_point(i)
        if c is None:
            continue
        for k in range(3):
            worst = max(worst, abs(rgb.GetComponent(i, k) - round(255 * c[k] * ao.GetValue(i))))
    if worst > 1:
        sys.exit("%s differs from colour x InformationAO by %d / 255" % (array, worst))
    print("%s = colour x InformationAO at every point (within %d / 255)" % (array, worst))


# 1. A scalar: Temperature on the teapot through Cool to Warm, times the AO.
teapot = OpenDataFile(os.path.join(root, "Data", "teapot.obj"))
heat = Calculator(Input=teapot, ResultArrayName="Temperature",
                  Function="95 - 22*coordsY + 3*coordsX")
ao = ambient_occlusion(heat)
ao.ShadeArray = ["POINTS", "Temperature"]
ao.ShadeColorMap = "CoolToWarm"
ao.UpdatePipeline()
view, out = picture_view(ao, args.size * 5 // 4)
show_colours(ao, view, "ShadedScalar")
t = out.GetPointData().GetArray("Temperature")
lo, hi = t.GetRange()
print("teapot: Temperature in [%.1f, %.1f]" % (lo, hi))
# A legend of the map itself (the picture's colours are the map times the AO).
lut = GetColorTransferFunction("Temperature")
lut.ApplyPreset("Cool to Warm", True)
lut.RescaleTransferFunction(lo, hi)
bar = GetScalarBar(lut, view)
bar.Title = "Temperature"
bar.ComponentTitle = ""
bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
bar.AutomaticLabelFormat = 0
bar.LabelFormat = bar.RangeLabelFormat = "%.0f"
bar.Orientation = "Horizontal"
bar.WindowLocation = "Any Location"
bar.Position = [0.25, 0.03]
bar.ScalarBarLength = 0.5
bar.Visibility = 1
save(view, "teapot-temperature-ao.png", zoom=1.2)
ctf = vtkColorTransferFunction()
ctf.SetColorSpaceToDiverging()  # as ParaView's preset
pts = lut.RGBPoints
for k in range(0, len(pts), 4):
    ctf.AddRGBPoint(*pts[k:k + 4])
check_shaded(out, "ShadedScalar", lambda i: ctf.GetColor(t.GetValue(i)))

# 2. Spot's texture times the AO, beside the texture alone.
texture = os.path.join(root, "Data", "spot-texture.png")
spot = OpenDataFile(os.path.join(root, "Data", "spot.obj"))
ao = ambient_occlusion(spot)
ao.ModelTexture = texture  # the XML property ModelTextureFileName, label "Model Texture"
ao.UpdatePipeline()
front = [0.8, 0.45, -1.0]  # Spot's face is towards -Z: a three-quarter view from above
view, out = picture_view(ao, args.size, front)
rep = Show(OutputPort(ao, 0), view)
ColorBy(rep, None)
rep.AmbientColor = rep.DiffuseColor = [1.0, 1.0, 1.0]
rep.Texture = CreateTexture(texture)
rep.Ambient, rep.Diffuse, rep.Specular = 1.0, 0.0, 0.0
save(view, "spot-texture.png", zoom=1.2)
Hide(OutputPort(ao, 0), view)
view2, _ = picture_view(ao, args.size, front)
show_colours(ao, view2, "ShadedTexture")
save(view2, "spot-texture-ao.png", zoom=1.2)
# The texel at each point's texture coordinates: a dark patch or the hide.
tc = out.GetPointData().GetTCoords()
shaded = out.GetPointData().GetArray("ShadedTexture")
inform = out.GetPointData().GetArray("InformationAO")
dark = sum(1 for i in range(out.GetNumberOfPoints())
           if inform.GetValue(i) > 0.8 and shaded.GetComponent(i, 0) < 60)
light = sum(1 for i in range(out.GetNumberOfPoints())
            if inform.GetValue(i) > 0.8 and shaded.GetComponent(i, 0) > 180)
print("spot: %d points with texture coordinates; well exposed: %d in a patch, %d on the hide"
      % (tc.GetNumberOfTuples(), dark, light))
if dark < 100 or light < 100:
    sys.exit("ShadedTexture does not show the cow patches")
