# SPDX-License-Identifier: BSD-3-Clause
"""The filter through ParaView's pipeline (run by pvpython and by pvbatch).

Applies Information Ambient Occlusion to Data/cup.obj (ViewpointSubdivision 2,
Resolution 128), fetches both output ports and checks the arrays (names,
sizes, ranges), the channel identities (p(v) sums to 1, the best viewpoint
has the lowest VMI, I(V,O) = sum_v p(v) VMI(v)) and that MutualInformation and
the per-cell PMI equal the itao program's result on the same input
(--reference) to 1e-9 relative.
"""
import math

import numpy as np
from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403

import itao_pvtest as t

args = t.parse_args()
t.load_plugin(args.plugin, globals())

mesh = OpenDataFile(args.data + "/cup.obj")
ao = InformationAmbientOcclusion(Input=mesh)
ao.ViewpointSubdivision = 2
ao.Resolution = 128
ao.Backend = "OSMesa"
ao.UpdatePipeline()

src = sm.Fetch(mesh)
out = sm.Fetch(ao, idx=0)
views = sm.Fetch(ao, idx=1)
ncells, npoints = src.GetNumberOfCells(), src.GetNumberOfPoints()
t.check(ncells == 6144 and npoints == 3074, "cup.obj read as %d cells, %d points" % (ncells, npoints))
t.check(out.GetNumberOfCells() == ncells and out.GetNumberOfPoints() == npoints,
        "output %d cells, %d points" % (out.GetNumberOfCells(), out.GetNumberOfPoints()))

cd, pd, fd = out.GetCellData(), out.GetPointData(), out.GetFieldData()
for needed, have, where in ((["InformationAO", "PMI", "VisibleArea"], t.array_names(cd), "cell"),
                            (["InformationAO", "PMI"], t.array_names(pd), "point"),
                            (["Backend", "BestViewpoint", "MutualInformation"], t.array_names(fd), "field")):
    for name in needed:
        t.check(name in have, "no %s array %s (have %r)" % (where, name, have))
t.check(pd.GetScalars() is not None and pd.GetScalars().GetName() == "InformationAO",
        "the active point scalars are not InformationAO")
t.check(fd.GetAbstractArray("Backend").GetValue(0) == "OSMesa", "Backend field")

cell_ao = t.to_numpy(cd.GetArray("InformationAO"))
point_ao = t.to_numpy(pd.GetArray("InformationAO"))
pmi = t.to_numpy(cd.GetArray("PMI"))
area = t.to_numpy(cd.GetArray("VisibleArea"))
for a, n, what in ((cell_ao, ncells, "cell AO"), (pmi, ncells, "cell PMI"), (area, ncells, "area"),
                   (point_ao, npoints, "point AO")):
    t.check(len(a) == n, "%s has %d values, not %d" % (what, len(a), n))
seen = area > 0
t.check(seen.sum() > 0.9 * ncells, "only %d of %d cells seen" % (seen.sum(), ncells))
t.check(np.all(np.isfinite(pmi[seen])) and np.all(np.isnan(pmi[~seen])),
        "PMI must be finite exactly where a cell is seen")
t.check(pmi[seen].min() >= -1e-12, "negative PMI %g" % pmi[seen].min())
t.check(np.all((cell_ao >= 0) & (cell_ao <= 1)) and np.all((point_ao >= 0) & (point_ao <= 1)),
        "InformationAO outside [0, 1]")
# min-max normalisation over the seen cells (the cup's PMI spans > 1 bit)
t.check(pmi[seen].max() - pmi[seen].min() > 1.0, "PMI span %g" % np.ptp(pmi[seen]))
t.check(abs(cell_ao[seen].min()) < 1e-6 and abs(cell_ao[seen].max() - 1) < 1e-6,
        "cell AO range [%g, %g]" % (cell_ao[seen].min(), cell_ao[seen].max()))
t.check(np.ptp(point_ao) > 0.5, "point AO range %g" % np.ptp(point_ao))
print("ok %d cells (%d seen), PMI in [%.4f, %.4f] bits, point AO in [%.3f, %.3f]" % (
    ncells, seen.sum(), pmi[seen].min(), pmi[seen].max(), point_ao.min(), point_ao.max()))

# port 1: the 162 viewpoints of an icosphere of level 2
t.check(views.GetNumberOfPoints() == 162, "%d viewpoints" % views.GetNumberOfPoints())
t.check(views.GetNumberOfCells() == 320, "%d viewpoint triangles" % views.GetNumberOfCells())
vpd = views.GetPointData()
for name in ("VMI", "ViewpointProbability", "ViewpointEntropy", "ProjectedArea"):
    t.check(vpd.GetArray(name) is not None and vpd.GetArray(name).GetNumberOfTuples() == 162,
            "viewpoint array %s" % name)
vmi = t.to_numpy(vpd.GetArray("VMI"))
pv = t.to_numpy(vpd.GetArray("ViewpointProbability"))
mi = fd.GetArray("MutualInformation").GetValue(0)
best = int(fd.GetArray("BestViewpoint").GetValue(0))
t.check(abs(pv.sum() - 1) < 1e-12, "sum p(v) = %.15g" % pv.sum())
t.check(best == int(np.argmin(vmi)), "BestViewpoint %d, argmin VMI %d" % (best, np.argmin(vmi)))
t.check_close(float(np.dot(pv, vmi)), mi, 1e-9, "sum_v p(v) VMI(v) against I(V,O)")

if args.reference:
    ref = t.read_vtp(args.reference)
    t.check(ref.GetNumberOfCells() == ncells, "reference has %d cells" % ref.GetNumberOfCells())
    t.check_close(mi, ref.GetFieldData().GetArray("MutualInformation").GetValue(0), 1e-9,
                  "MutualInformation against the itao program")
    ref_pmi = t.to_numpy(ref.GetCellData().GetArray("PMI"))
    t.check(np.array_equal(np.isnan(ref_pmi), np.isnan(pmi)), "the seen cells differ")
    rel = np.abs(pmi[seen] - ref_pmi[seen]) / np.maximum(np.abs(ref_pmi[seen]), 1e-12)
    t.check(rel.max() <= 1e-9, "per-cell PMI differs from the itao program by %g" % rel.max())
    print("ok per-cell PMI equals the itao program's (max relative difference %.2g)" % rel.max())

# A property change re-executes the filter: 642 viewpoints, more information.
ao.ViewpointSubdivision = 3
ao.UpdatePipeline()
t.check(sm.Fetch(ao, idx=1).GetNumberOfPoints() == 642, "ViewpointSubdivision 3 did not re-execute")
mi3 = sm.Fetch(ao).GetFieldData().GetArray("MutualInformation").GetValue(0)
t.check(math.isfinite(mi3) and mi3 != mi, "I(V,O) with 642 views %r vs %r" % (mi3, mi))
print("ok I(V,O) = %.6f bits with 162 viewpoints, %.6f with 642" % (mi, mi3))

# Colour AO from a texture, then from the Viewpoint Importance input's Color
# array: the first run's viewpoint output (positions and the c(v) it used),
# fed back with absolute positions, gives the same colours and ColorPMI.
by_texture = InformationAmbientOcclusion(Input=mesh, ViewpointSubdivision=1, Resolution=64,
                                         ColorTexture=args.data + "/palettes/red-blue.png")
by_points = InformationAmbientOcclusion(Input=mesh, ViewpointSubdivision=1, Resolution=64,
                                        ViewpointImportance=OutputPort(by_texture, 1),
                                        CustomViewpointPositionsAbsolute=1)
colours = [t.to_numpy(sm.Fetch(a, idx=1).GetPointData().GetArray("Color"))
           for a in (by_texture, by_points)]
color_pmi = [t.to_numpy(sm.Fetch(a).GetCellData().GetArray("ColorPMI"))
             for a in (by_texture, by_points)]
t.check(colours[0].shape == (42, 3) and np.ptp(colours[0]) > 0.5,
        "texture colours %r" % (colours[0].shape,))
t.check(np.array_equal(colours[0], colours[1]), "the input's colours are not the texture's")
t.check(np.array_equal(color_pmi[0], color_pmi[1], equal_nan=True),
        "ColorPMI from the input's colours differs from the texture's")
print("ok colour AO from the Viewpoint Importance input's Color array equals the texture's")

# Kept visibility (issue 21) through the proxy: a downstream change renders
# nothing and gives a fresh proxy's arrays; Release Visibility (the button's
# command) makes the next Apply render again.
def field(proxy, name):
    return sm.Fetch(proxy).GetFieldData().GetArray(name).GetValue(0)


ao.NormalizationClip = 3.0
ao.UpdatePipeline()
t.check(field(ao, "VisibilityReused") == 1, "a NormalizationClip change rendered again")
t.check(field(ao, "VisibilityCacheBytes") > 0, "nothing kept")
fresh = InformationAmbientOcclusion(Input=mesh, ViewpointSubdivision=3, Resolution=128,
                                    Backend="OSMesa", NormalizationClip=3.0)
fresh.UpdatePipeline()
t.check(field(fresh, "VisibilityReused") == 0, "a new proxy reused")
for name in ("InformationAO", "PMI", "VisibleArea"):
    t.check(np.array_equal(t.to_numpy(sm.Fetch(ao).GetCellData().GetArray(name)),
                           t.to_numpy(sm.Fetch(fresh).GetCellData().GetArray(name)), equal_nan=True),
            "%s on kept visibility differs from a fresh run's" % name)
ao.SMProxy.InvokeCommand("ReleaseVisibility")
ao.NormalizationClip = 2.0
ao.UpdatePipeline()
t.check(field(ao, "VisibilityReused") == 0, "released, yet reused")
print("ok a downstream change on kept visibility: no rendering, the fresh run's arrays")
print("TestPluginPipeline: passed")
