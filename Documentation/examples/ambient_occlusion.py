# SPDX-License-Identifier: BSD-3-Clause
"""Information-theoretic ambient occlusion of a mesh with pvpython.

    xvfb-run -a pvpython Documentation/examples/ambient_occlusion.py \
        [MESH] [OUTPUT.vtp] [PICTURE.png] [--subdivision S] [--resolution R] [--clip P]

Defaults: Data/spot.obj, spot-ao.vtp, spot-ao.png. Applies the filter
Information Ambient Occlusion, prints a summary, saves the result as VTP and a
screenshot of the mesh coloured by the point InformationAO (grey), upright and
seen from its PictureViewpoint (the lowest-VMI view above the horizon). The screenshot needs an X display
(Debian's ParaView renders through X; xvfb-run gives one); without one, pass
--no-picture (pvbatch works too).

The plugin is found through PV_PLUGIN_PATH (the folder of ITAO.so), or
ITAO_PLUGIN (the path of ITAO.so), or in the build folder build/.
"""
import argparse
import os
import sys

from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))

p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
p.add_argument("mesh", nargs="?", default=os.path.join(root, "Data", "spot.obj"))
p.add_argument("output", nargs="?", default="spot-ao.vtp")
p.add_argument("picture", nargs="?", default="spot-ao.png")
p.add_argument("--subdivision", type=int, default=3, help="viewpoint icosphere level (3: 642)")
p.add_argument("--resolution", type=int, default=256, help="image side per viewpoint")
p.add_argument("--clip", type=float, default=0.0,
               help="NormalizationClip: percentile clipped at both ends of the PMI")
p.add_argument("--size", type=int, default=400, help="picture side in pixels")
p.add_argument("--no-picture", action="store_true")
args = p.parse_args()


def load_itao():
    """Loads the ITAO plugin; returns where it came from."""
    if os.environ.get("ITAO_PLUGIN"):
        LoadPlugin(os.environ["ITAO_PLUGIN"], remote=False, ns=globals())
        return os.environ["ITAO_PLUGIN"]
    if os.environ.get("PV_PLUGIN_PATH"):
        LoadDistributedPlugin("ITAO", remote=False, ns=globals())
        if "InformationAmbientOcclusion" in globals():
            return "PV_PLUGIN_PATH"
    built = os.path.join(root, "build", "lib", "paraview-5.11", "plugins", "ITAO", "ITAO.so")
    LoadPlugin(built, remote=False, ns=globals())
    return built


where = load_itao()
if "InformationAmbientOcclusion" not in globals():
    sys.exit("ITAO plugin not found: set PV_PLUGIN_PATH or ITAO_PLUGIN")

mesh = OpenDataFile(args.mesh)
ao = InformationAmbientOcclusion(Input=mesh)
ao.ViewpointSubdivision = args.subdivision
ao.Resolution = args.resolution
ao.NormalizationClip = args.clip
ao.UpdatePipeline()

# The summary, from the two output ports.
out = sm.Fetch(ao, idx=0)
views = sm.Fetch(ao, idx=1)
fd = out.GetFieldData()
mi = fd.GetArray("MutualInformation").GetValue(0)
best = int(fd.GetArray("BestViewpoint").GetValue(0))
picture = int(fd.GetArray("PictureViewpoint").GetValue(0))
lo, hi = out.GetPointData().GetArray("InformationAO").GetRange()
vmi = views.GetPointData().GetArray("VMI")
print("%s: %d cells, %d viewpoints, %s, I(V,O) = %.6f bits" % (
    os.path.basename(args.mesh), out.GetNumberOfCells(), views.GetNumberOfPoints(),
    fd.GetAbstractArray("Backend").GetValue(0), mi))
print("point InformationAO in [%.3f, %.3f]; best viewpoint %d (VMI %.4f bits), picture from %d" % (
    lo, hi, best, vmi.GetValue(best), picture))
print("plugin: %s" % where)

for f in (args.output, args.picture):
    if os.path.dirname(f):
        os.makedirs(os.path.dirname(f), exist_ok=True)
if not SaveData(args.output, proxy=OutputPort(ao, 0)) and not os.path.isfile(args.output):
    sys.exit("cannot write %s" % args.output)
print("wrote %s" % args.output)

if not args.no_picture:
    view = CreateView("RenderView")
    view.ViewSize = [args.size, args.size]
    view.OrientationAxesVisibility = 0
    view.Background = [1.0, 1.0, 1.0]
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    Show(OutputPort(ao, 0), view)  # grey point InformationAO, mostly ambient light (the plugin's defaults)
    # The camera at the picture viewpoint: the lowest-VMI view above the
    # horizon of ViewUp, upright (the plugin's Python module).
    import itao
    itao.camera_at_viewpoint(ao, view, which="picture")
    SaveScreenshot(args.picture, view, ImageResolution=[args.size, args.size],
                   TransparentBackground=0)
    if not os.path.isfile(args.picture):
        sys.exit("cannot write %s" % args.picture)
    print("wrote %s" % args.picture)
