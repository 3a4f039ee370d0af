# SPDX-License-Identifier: BSD-3-Clause
"""Helpers shared by the pvpython/pvbatch tests of the ITAO plugin.

Every test is run by ctest as `pvpython|pvbatch SCRIPT --plugin ITAO.so
--data DIR [--reference REF.vtp] [--output DIR] [--baseline PNG]`.
A failed check raises AssertionError, which makes the interpreter exit non-zero.
"""
import argparse
import math
import os
import sys


def parse_args(argv=None):
    p = argparse.ArgumentParser()
    p.add_argument("--plugin", required=True, help="path of ITAO.so")
    p.add_argument("--data", required=True, help="the Data/ folder")
    p.add_argument("--reference", help="the itao program's .vtp on the same input")
    p.add_argument("--output", default=".", help="folder for images and files")
    p.add_argument("--baseline", help="baseline PNG of the screenshot test")
    p.add_argument("--write-baseline", action="store_true",
                   help="write the screenshot to --baseline instead of comparing")
    return p.parse_args(sys.argv[1:] if argv is None else argv)


def load_plugin(path, ns):
    """Loads the plugin by path (no PV_PLUGIN_PATH) into the namespace ns."""
    from paraview import simple
    assert os.path.isfile(path), "plugin not found: %s" % path
    simple.LoadPlugin(path, remote=False, ns=ns)
    assert "InformationAmbientOcclusion" in ns, \
        "the plugin did not define InformationAmbientOcclusion"


def check(cond, message):
    if not cond:
        raise AssertionError(message)


def check_close(actual, expected, rtol, what):
    check(math.isfinite(actual) and math.isfinite(expected),
          "%s: not finite (%r vs %r)" % (what, actual, expected))
    err = abs(actual - expected) / max(abs(expected), 1e-300)
    check(err <= rtol, "%s: %.17g vs %.17g (relative %.3g > %.3g)"
          % (what, actual, expected, err, rtol))
    print("ok %s = %.12g (relative difference %.2g)" % (what, actual, err))


def array_names(attributes):
    return sorted(attributes.GetArrayName(i) for i in range(attributes.GetNumberOfArrays()))


def to_numpy(array):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    check(array is not None, "missing array")
    return vtk_to_numpy(array)


def read_vtp(path):
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    out = r.GetOutput()
    check(out.GetNumberOfCells() > 0, "cannot read %s" % path)
    return out


def read_png(path):
    """The PNG as a (height, width, channels) uint8 numpy array."""
    from vtkmodules.vtkIOImage import vtkPNGReader
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    w, h, _ = img.GetDimensions()
    check(w > 0 and h > 0, "cannot read %s" % path)
    a = to_numpy(img.GetPointData().GetScalars())
    return a.reshape(h, w, -1)
