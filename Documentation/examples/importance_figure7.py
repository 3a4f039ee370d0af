# SPDX-License-Identifier: BSD-3-Clause
"""Figure 7 of the paper with ITAO: ambient occlusion as the viewpoint importance
moves from the best view alone to the best 2, 3, 4 views, then to all views equal,
with the best views chosen by geometry (BestViews, top row) and by mesh saliency
(SalientViews, bottom row). Every panel is seen from the same viewpoint (the best
view of the default, projected-area, channel) and the strip is written as one PNG.

    pvpython Documentation/examples/importance_figure7.py [options]

By default the script drives the `itao` program (--itao, default build/bin/itao)
and assembles the strip with VTK's image classes, so it needs nothing but a build
of ITAO and pvpython. With --paraview it computes the same panels in ParaView
with the plugin's `InformationAmbientOcclusion` filter (--plugin: the plugin
library) and renders them with ParaView.

Options: --mesh (default Data/bunny.obj), --output (default
Documentation/images/importance-figure7.png), --subdivision (3: 642 viewpoints), --resolution
(256), --size (panel side, 360).
"""
import argparse
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))

# Columns: (label, importance mode for the selection rows, number of best views).
COLUMNS = [("best 1", 1), ("best 2", 2), ("best 3", 3), ("best 4", 4), ("all", None)]
ROWS = [("geometry", "best-views", "BestViews"), ("saliency", "salient-views", "SalientViews")]


def parse():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--mesh", default=os.path.join(ROOT, "Data", "bunny.obj"))
    p.add_argument("--output", default=os.path.join(ROOT, "Documentation", "images",
                                                    "importance-figure7.png"))
    p.add_argument("--itao", default=os.path.join(ROOT, "build", "bin", "itao"))
    p.add_argument("--paraview", action="store_true",
                   help="use the ParaView plugin instead of the itao program")
    p.add_argument("--plugin", default=None, help="the plugin library (with --paraview)")
    p.add_argument("--subdivision", type=int, default=3)
    p.add_argument("--resolution", type=int, default=256)
    p.add_argument("--size", type=int, default=360)
    return p.parse_args()


def field_value(vtp, name):
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    r = vtkXMLPolyDataReader()
    r.SetFileName(vtp)
    r.Update()
    return r.GetOutput().GetFieldData().GetArray(name).GetValue(0)


def run_itao(args, tmp, name, extra, view=None):
    vtp = os.path.join(tmp, name + ".vtp")
    png = os.path.join(tmp, name + ".png")
    cmd = [args.itao, args.mesh, "-o", vtp, "-q", "--backend", "embree",
           "--subdivision", str(args.subdivision), "--resolution", str(args.resolution)] + extra
    if view is not None:
        cmd += ["--png", png, "--png-size", str(args.size), "--png-view", str(view)]
    print(" ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)
    return vtp, png


def panels_with_itao(args, tmp):
    # The common viewpoint: the best view (lowest VMI) of the projected-area channel,
    # which is also the view BestViews selects first.
    vtp, _ = run_itao(args, tmp, "base", [])
    view = int(field_value(vtp, "BestViewpoint"))
    print("common viewpoint: %d" % view)
    rows = []
    for label, cli_mode, _ in ROWS:
        row = []
        for column, n in COLUMNS:
            extra = (["--importance", "uniform"] if n is None
                     else ["--importance", cli_mode, "--best-views", str(n)])
            _, png = run_itao(args, tmp, "%s-%s" % (label, column.replace(" ", "")), extra, view)
            row.append(png)
        rows.append(row)
    return rows


def panels_with_paraview(args, tmp):
    import math
    from paraview import simple as pv
    if args.plugin:
        pv.LoadPlugin(args.plugin, ns=globals())
    reader = pv.OpenDataFile(args.mesh)
    base = pv.InformationAmbientOcclusion(Input=reader)
    base.ViewpointSubdivision = args.subdivision
    base.Resolution = args.resolution
    base.UpdatePipeline()
    data = pv.servermanager.Fetch(base)
    view_index = data.GetFieldData().GetArray("BestViewpoint").GetValue(0)
    bounds = reader.GetDataInformation().GetBounds()
    centre = [0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
              0.5 * (bounds[4] + bounds[5])]
    # The viewpoint's direction from the viewpoint output (port 1) of the base filter.
    sphere = pv.servermanager.Fetch(pv.OutputPort(base, 1))
    p = sphere.GetPoint(int(view_index))
    direction = [p[k] - centre[k] for k in range(3)]
    length = math.sqrt(sum(d * d for d in direction))
    rv = pv.CreateRenderView()
    rv.ViewSize = [args.size, args.size]
    rv.OrientationAxesVisibility = 0
    rows = []
    for label, _, pv_mode in ROWS:
        row = []
        for column, n in COLUMNS:
            f = pv.InformationAmbientOcclusion(Input=reader)
            f.ViewpointSubdivision = args.subdivision
            f.Resolution = args.resolution
            if n is None:
                f.ImportanceMode = "Uniform"
            else:
                f.ImportanceMode = pv_mode
                f.NumberOfBestViews = n
            d = pv.Show(f, rv)
            pv.ColorBy(d, ("POINTS", "InformationAO"))
            lut = pv.GetColorTransferFunction("InformationAO")
            lut.ApplyPreset("Grayscale", True)
            lut.RescaleTransferFunction(0.0, 1.0)
            d.SetScalarBarVisibility(rv, False)
            rv.CameraFocalPoint = centre
            rv.CameraPosition = list(p)  # the viewpoint itself
            rv.CameraViewUp = [0, 1, 0] if abs(direction[1]) < 0.9 * length else [1, 0, 0]
            pv.ResetCamera(rv)
            png = os.path.join(tmp, "%s-%s.png" % (label, column.replace(" ", "")))
            pv.SaveScreenshot(png, rv, ImageResolution=[args.size, args.size])
            pv.Hide(f, rv)
            pv.Delete(f)
            row.append(png)
        rows.append(row)
    return rows


def assemble(rows, output):
    """Pastes the panels into one image: a row per selection, a 4-pixel white gutter."""
    from vtkmodules.vtkFiltersCore import vtkImageAppend
    from vtkmodules.vtkImagingCore import vtkImageConstantPad
    from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter
    keep = []
    gutter = 4
    stack = vtkImageAppend()
    stack.SetAppendAxis(1)
    for row in reversed(rows):  # VTK images grow upwards: the first row goes last
        line = vtkImageAppend()
        line.SetAppendAxis(0)
        for png in row:
            r = vtkPNGReader()
            r.SetFileName(png)
            r.Update()
            ext = r.GetOutput().GetExtent()
            pad = vtkImageConstantPad()
            pad.SetInputConnection(r.GetOutputPort())
            pad.SetConstant(255)
            pad.SetOutputWholeExtent(ext[0], ext[1] + gutter, ext[2], ext[3] + gutter, 0, 0)
            line.AddInputConnection(pad.GetOutputPort())
            keep += [r, pad]
        stack.AddInputConnection(line.GetOutputPort())
        keep.append(line)
    os.makedirs(os.path.dirname(os.path.abspath(output)), exist_ok=True)
    w = vtkPNGWriter()
    w.SetInputConnection(stack.GetOutputPort())
    w.SetFileName(output)
    w.Write()
    stack.Update()
    e = stack.GetOutput().GetExtent()
    print("wrote %s (%d x %d)" % (output, e[1] - e[0] + 1, e[3] - e[2] + 1))


def main():
    args = parse()
    if not args.paraview and not os.access(args.itao, os.X_OK):
        sys.exit("importance_figure7: no itao program at %s (build ITAO, or give --itao)" % args.itao)
    with tempfile.TemporaryDirectory(prefix="itao-fig7-") as tmp:
        rows = panels_with_paraview(args, tmp) if args.paraview else panels_with_itao(args, tmp)
        assemble(rows, args.output)


if __name__ == "__main__":
    main()
