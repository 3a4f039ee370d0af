# SPDX-License-Identifier: BSD-3-Clause
"""The README's picture: the bundled meshes upright, as `itao --png` shows them.

    pvpython Documentation/examples/readme_figure.py [--itao build/bin/itao]

Panels, left to right: the Stanford bunny shaded by InformationAO, the same by
ClassicAO (ray-traced, for comparison), Spot's colour AO from a sunset palette
on the viewpoint sphere, and the teapot coloured by a synthetic Temperature
(the one of shading_by_ao.py, written to a .vtp first) through Cool to Warm and
shaded by InformationAO (`itao --shade`). Every panel comes from the default picture of `itao`
(the lowest-VMI view 10 to 50 degrees above the horizon, +Y up) and the strip
is assembled with VTK's image classes into Documentation/images/readme.png.
Options: --size (panel side, 360), --output.
"""
import argparse
import os
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))


def hot_teapot(tmp):
    """Data/teapot.obj with a point array Temperature = 95 - 22 y + 3 x, as a .vtp."""
    from vtkmodules.vtkIOGeometry import vtkOBJReader
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
    from vtkmodules.vtkCommonCore import vtkDoubleArray
    r = vtkOBJReader()
    r.SetFileName(os.path.join(ROOT, "Data", "teapot.obj"))
    r.Update()
    mesh = r.GetOutput()
    t = vtkDoubleArray()
    t.SetName("Temperature")
    for i in range(mesh.GetNumberOfPoints()):
        x, y, _ = mesh.GetPoint(i)
        t.InsertNextValue(95 - 22 * y + 3 * x)
    mesh.GetPointData().AddArray(t)
    path = os.path.join(tmp, "teapot-temperature-input.vtp")  # not the output's name: itao refuses to overwrite its input
    w = vtkXMLPolyDataWriter()
    w.SetFileName(path)
    w.SetInputData(mesh)
    w.Write()
    return path


def panels(tmp):
    """(name, itao arguments) of each panel."""
    data = os.path.join(ROOT, "Data")
    sunset = os.path.join(data, "palettes", "gradient-sunset.png")
    return [
        ("bunny-information-ao", [os.path.join(data, "bunny.obj"), "--classic-ao"]),
        ("bunny-classic-ao", [os.path.join(data, "bunny.obj"), "--classic-ao",
                              "--png-array", "ClassicAO"]),
        ("spot-color-ao", [os.path.join(data, "spot.obj"), "--texture", sunset,
                           "--texture-up", "+y"]),
        ("teapot-temperature", [hot_teapot(tmp), "--shade", "Temperature",
                                "--colormap", "cool-to-warm"]),
    ]


def render(itao, name, args, size, tmp):
    png = os.path.join(tmp, name + ".png")
    cmd = [itao] + args[:1] + ["-o", os.path.join(tmp, name + ".vtp"), "--png", png,
                              "--png-size", str(size), "--backend", "embree", "-q"] + args[1:]
    subprocess.run(cmd, check=True)
    return png


def strip(pictures, output):
    from vtkmodules.vtkFiltersCore import vtkImageAppend
    from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter
    append = vtkImageAppend()
    append.SetAppendAxis(0)
    readers = []
    for p in pictures:
        r = vtkPNGReader()
        r.SetFileName(p)
        r.Update()
        readers.append(r)
        append.AddInputConnection(r.GetOutputPort())
    w = vtkPNGWriter()
    w.SetFileName(output)
    w.SetInputConnection(append.GetOutputPort())
    w.Write()


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--itao", default=os.path.join(ROOT, "build", "bin", "itao"))
    p.add_argument("--size", type=int, default=300)
    p.add_argument("--output", default=os.path.join(ROOT, "Documentation", "images", "readme.png"))
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        pictures = [render(a.itao, name, args, a.size, tmp) for name, args in panels(tmp)]
        strip(pictures, a.output)
    print("wrote", a.output)


if __name__ == "__main__":
    main()
