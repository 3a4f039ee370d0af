# SPDX-License-Identifier: BSD-3-Clause
"""The pictures and numbers of Documentation/GeneralizedAndClassicAO.md.

    pvpython Documentation/examples/generalized_and_classic_ao.py [--itao build/bin/itao]

1. Figure 3 of the paper on the bundled cup and bunny: wireframe, InformationAO
   per cell (normalised PMI, flat), InformationAO at the vertices, ClassicAO
   at the vertices; one strip per mesh, and the Spearman rank correlation
   between the cell arrays InformationAO and ClassicAO (printed).
2. The entropic index: InformationAO of the cup for q = 0.5, 1, 2, 3, with the
   default normalisation (1 % of the area clipped at each end, one strip) and
   with 5 % (--clip 5, a second strip), and percentiles of the generalised PMI
   (printed).

It drives the `itao` program (Embree backend, so no OpenGL is needed for the
channel; the pictures use OSMesa) and assembles the strips with VTK's image
classes: it needs a build of ITAO and pvpython (for vtkmodules), nothing else.
Options: --subdivision (2), --resolution (256), --size (panel side, 260),
--output-dir (Documentation/images).
"""
import argparse
import os
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))

# mesh, the direction the pictures are taken from (nearest viewpoint), its up
MESHES = [("cup", "0.45,-0.7,0.9", "0,0,1"), ("bunny", "0.35,0.3,1", "0,1,0")]
QS = [0.5, 1.0, 2.0, 3.0]


def parse():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--itao", default=os.path.join(ROOT, "build", "bin", "itao"))
    p.add_argument("--subdivision", type=int, default=2)
    p.add_argument("--resolution", type=int, default=256)
    p.add_argument("--size", type=int, default=260)
    p.add_argument("--output-dir", default=os.path.join(ROOT, "Documentation", "images"))
    return p.parse_args()


def itao(args, mesh, out, png, extra):
    cmd = [args.itao, os.path.join(ROOT, "Data", mesh + ".obj"), "-o", out, "-q",
           "--backend", "embree", "--subdivision", str(args.subdivision),
           "--resolution", str(args.resolution), "--png", png,
           "--png-size", str(args.size)] + extra
    subprocess.run(cmd, check=True)


def cell_array(vtp, name):
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    r = vtkXMLPolyDataReader()
    r.SetFileName(vtp)
    r.Update()
    a = r.GetOutput().GetCellData().GetArray(name)
    return [a.GetValue(i) for i in range(a.GetNumberOfTuples())]


def ranks(x):
    """Average ranks (ties share the mean of their positions), 1-based."""
    order = sorted(range(len(x)), key=lambda i: x[i])
    r = [0.0] * len(x)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and x[order[j + 1]] == x[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = (i + j) / 2.0 + 1.0
        i = j + 1
    return r


def spearman(a, b):
    """Pearson correlation of the ranks, over the entries finite in both."""
    pairs = [(x, y) for x, y in zip(a, b) if x == x and y == y]
    ra = ranks([p[0] for p in pairs])
    rb = ranks([p[1] for p in pairs])
    n = len(pairs)
    ma, mb = sum(ra) / n, sum(rb) / n
    cov = sum((x - ma) * (y - mb) for x, y in zip(ra, rb))
    va = sum((x - ma) ** 2 for x in ra)
    vb = sum((y - mb) ** 2 for y in rb)
    return cov / (va * vb) ** 0.5, n


def strip(pngs, output):
    from vtkmodules.vtkFiltersCore import vtkImageAppend
    from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter
    line = vtkImageAppend()
    line.SetAppendAxis(0)
    for f in pngs:
        r = vtkPNGReader()
        r.SetFileName(f)
        r.Update()
        line.AddInputData(r.GetOutput())
    line.Update()
    w = vtkPNGWriter()
    w.SetFileName(output)
    w.SetInputData(line.GetOutput())
    w.Write()
    print("wrote", output)


def main():
    args = parse()
    os.makedirs(args.output_dir, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        for mesh, direction, up in MESHES:
            vtp = os.path.join(tmp, mesh + ".vtp")
            view = ["--png-direction", direction, "--up", up]
            panels = []
            for name, extra in [("wire", ["--png-wireframe"]), ("cells", ["--png-cells"]),
                                ("points", []), ("classic", ["--png-array", "ClassicAO"])]:
                png = os.path.join(tmp, "%s-%s.png" % (mesh, name))
                itao(args, mesh, vtp, png, ["--classic-ao"] + view + extra)
                panels.append(png)
            strip(panels, os.path.join(args.output_dir, "figure3-%s.png" % mesh))
            rho, n = spearman(cell_array(vtp, "InformationAO"), cell_array(vtp, "ClassicAO"))
            print("%s: Spearman rho(InformationAO, ClassicAO) = %.3f over %d cells" % (mesh, rho, n))
        for clip, suffix in [(1, ""), (5, "-clip5")]:
            panels = []
            for q in QS:
                png = os.path.join(tmp, "cup-q%g%s.png" % (q, suffix))
                vtp = os.path.join(tmp, "cup-q%g%s.vtp" % (q, suffix))
                itao(args, "cup", vtp, png, ["--entropic-index", str(q), "--clip", str(clip),
                                             "--png-direction", MESHES[0][1],
                                             "--up", MESHES[0][2]])
                panels.append(png)
                measure = cell_array(vtp, "PMI" if q == 1.0 else "GeneralizedPMI")
                ao = cell_array(vtp, "InformationAO")
                finite = sorted(x for x in measure if x == x)
                pct = lambda p: finite[int(p * (len(finite) - 1) + 0.5)]
                print("clip %d, q = %g: measure min/5%%/50%%/95%%/max = %.3f / %.3f / %.3f / %.3f"
                      " / %.3f bits, mean InformationAO %.3f"
                      % (clip, q, finite[0], pct(0.05), pct(0.5), pct(0.95), finite[-1],
                         sum(ao) / len(ao)))
            strip(panels, os.path.join(args.output_dir, "entropic-index-cup%s.png" % suffix))

if __name__ == "__main__":
    main()
