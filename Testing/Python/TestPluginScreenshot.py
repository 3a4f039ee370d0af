# SPDX-License-Identifier: BSD-3-Clause
"""A ParaView screenshot after the filter ran in the same process (run under Xvfb: run_under_xvfb.sh).

ParaView renders first (its own OpenGL context), then the filter runs (OSMesa
on a thread of its own) and ParaView renders again: the picture must show the
mesh, shaded by InformationAO in grey (not blank, not black), be the same as
before the filter re-ran, and match the baseline image within a tolerance.
"""
import os
import shutil

import numpy as np
from paraview.simple import *  # noqa: F401,F403

import itao_pvtest as t

args = t.parse_args()
t.load_plugin(args.plugin, globals())
os.makedirs(args.output, exist_ok=True)
SIZE = [300, 300]
BACKGROUND = [1.0, 1.0, 1.0]

mesh = OpenDataFile(args.data + "/spot.obj")
ao = InformationAmbientOcclusion(Input=mesh, ViewpointSubdivision=2, Resolution=128,
                                 Backend="OSMesa")
view = CreateView("RenderView")
view.ViewSize = SIZE
view.OrientationAxesVisibility = 0
view.Background = BACKGROUND
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0

# The representation hints: the mesh as a surface coloured by point
# InformationAO, the viewpoints as points.
mesh_rep = Show(OutputPort(ao, 0), view)
view_rep = Show(OutputPort(ao, 1), view)
t.check(mesh_rep.Representation == "Surface", "mesh shown as %s" % mesh_rep.Representation)
t.check(list(mesh_rep.ColorArrayName) == ["POINTS", "InformationAO"],
        "mesh coloured by %r" % list(mesh_rep.ColorArrayName))
t.check(view_rep.Representation == "Points", "viewpoints shown as %s" % view_rep.Representation)
Hide(OutputPort(ao, 1), view)
lut = GetColorTransferFunction("InformationAO")
lut.ApplyPreset("Grayscale", True)
lut.RescaleTransferFunction(0.0, 1.0)
view.CameraPosition = [2.2, 1.2, 2.6]
view.CameraFocalPoint = [0.0, 0.0, 0.0]
view.CameraViewUp = [0.0, 1.0, 0.0]
view.ResetCamera()


def shoot(name):
    path = os.path.join(args.output, name)
    SaveScreenshot(path, view, ImageResolution=SIZE, TransparentBackground=0)
    return t.read_png(path)[::-1, :, :3].astype(float), path  # VTK rows run bottom-up


first, _ = shoot("screenshot-first.png")
# Run the filter again (a new resolution) between two ParaView renders.
ao.Resolution = 160
Render(view)
ao.Resolution = 128
image, path = shoot("screenshot.png")

t.check(image.shape[:2] == (SIZE[1], SIZE[0]), "image %r" % (image.shape,))
background = np.all(np.abs(image - 255.0 * np.array(BACKGROUND)) < 3, axis=2)
fraction = 1.0 - background.mean()
t.check(0.1 < fraction < 0.9, "the mesh covers %.1f%% of the image" % (100 * fraction))
mesh_pixels = image[~background]
grey = mesh_pixels.mean(axis=1)
# grey up to the warm/cool tint of ParaView's light kit
tint = np.abs(mesh_pixels - grey[:, None]).max()
t.check(tint < 16, "the mesh is not grey (a channel %g from the grey)" % tint)
t.check(grey.mean() > 40, "the mesh is black (mean grey %.1f)" % grey.mean())
t.check(grey.std() > 20, "the mesh has no shading (grey std %.1f)" % grey.std())
print("ok mesh on %.1f%% of the image, grey mean %.1f, std %.1f" % (
    100 * fraction, grey.mean(), grey.std()))
same = np.abs(image - first).max()
t.check(same <= 2, "rendering changed after the filter ran again (max difference %g)" % same)
print("ok identical before and after the filter ran again (max difference %g)" % same)

if args.write_baseline:
    shutil.copyfile(path, args.baseline)
    print("wrote the baseline %s" % args.baseline)
else:
    base = t.read_png(args.baseline)[::-1, :, :3].astype(float)
    t.check(base.shape == image.shape, "baseline %r vs image %r" % (base.shape, image.shape))
    diff = np.abs(image - base).max(axis=2)
    # tolerance: a few grey levels on average, and few pixels off by much
    # (rasterisation and antialiasing differences between Mesa versions)
    mean_diff, far = diff.mean(), (diff > 40).mean()
    t.check(mean_diff < 3.0 and far < 0.01,
            "differs from the baseline: mean %.2f grey levels, %.2f%% pixels off by > 40"
            % (mean_diff, 100 * far))
    print("ok matches the baseline: mean difference %.3f, %.3f%% pixels off by > 40"
          % (mean_diff, 100 * far))
print("TestPluginScreenshot: passed")
