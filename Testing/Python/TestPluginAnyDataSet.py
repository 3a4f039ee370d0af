# SPDX-License-Identifier: BSD-3-Clause
"""The plugin takes any data set (issue 20): `pvpython TestPluginAnyDataSet.py ...`.

The Input property's domain accepts what the GUI offers after Clip and
Threshold (unstructured grids), image data, a multiblock of a grid and a
polydata, and polydata; so the GUI does not grey the filter out. The filter
on a Threshold of the Wavelet gives that grid's outer surface (as Extract
Surface gives it) with the same PMI as the filter on Extract Surface's
output, and the Threshold's cell array passed through.
"""
import numpy as np
from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403

import itao_pvtest as t

args = t.parse_args()
t.load_plugin(args.plugin, globals())

wavelet = Wavelet(WholeExtent=[-6, 6, -6, 6, -6, 6])
grid = Threshold(Input=wavelet, Scalars=["POINTS", "RTData"], LowerThreshold=150,
                 UpperThreshold=300)
clip = Clip(Input=wavelet)
group = GroupDatasets(Input=[grid, Sphere()])
ao = InformationAmbientOcclusion(Input=grid)
ao.ViewpointSubdivision = 1
ao.Resolution = 96
ao.Backend = "Embree"
domain = ao.GetProperty("Input").SMProperty.GetDomain("input_type")
for name, source, kind in (("Threshold", grid, "vtkUnstructuredGrid"),
                           ("Clip", clip, "vtkUnstructuredGrid"),
                           ("Wavelet", wavelet, "vtkImageData"),
                           ("GroupDatasets", group, "vtkMultiBlockDataSet"),
                           ("Sphere", Sphere(), "vtkPolyData")):
    source.UpdatePipeline()
    t.check(source.GetDataInformation().GetDataSetTypeAsString() == kind,
            "%s gives %s" % (name, source.GetDataInformation().GetDataSetTypeAsString()))
    t.check(domain.IsInDomain(source.SMProxy, 0) == 1,
            "the Input domain refuses %s (%s): the GUI greys the filter out" % (name, kind))
    print("ok the Input domain accepts %s (%s)" % (name, kind))

ao.UpdatePipeline()
out = sm.Fetch(ao)
volume = sm.Fetch(grid)
t.check(out.IsA("vtkPolyData"), "the output is a %s" % out.GetClassName())
t.check(volume.GetNumberOfCells() > 0 and out.GetNumberOfCells() > 0, "empty grid or output")

surface = ExtractSurface(Input=grid)
ao_surface = InformationAmbientOcclusion(Input=surface)
ao_surface.ViewpointSubdivision = 1
ao_surface.Resolution = 96
ao_surface.Backend = "Embree"
ao_surface.UpdatePipeline()
ref = sm.Fetch(ao_surface)
t.check(out.GetNumberOfCells() == ref.GetNumberOfCells(),
        "%d faces, Extract Surface gives %d" % (out.GetNumberOfCells(), ref.GetNumberOfCells()))
t.check(out.GetPointData().GetArray("RTData") is not None, "the grid's point array is not passed")
mine = t.to_numpy(out.GetCellData().GetArray("PMI"))
theirs = t.to_numpy(ref.GetCellData().GetArray("PMI"))
t.check(np.isfinite(mine).sum() > 0.5 * len(mine), "most faces are seen")
t.check(np.array_equal(mine, theirs, equal_nan=True),
        "PMI differs from the filter on Extract Surface's output (max %g)"
        % np.nanmax(np.abs(mine - theirs)))
print("ok the filter on a Threshold (%d cells) gives its surface (%d faces), PMI as on Extract "
      "Surface's output" % (volume.GetNumberOfCells(), out.GetNumberOfCells()))
