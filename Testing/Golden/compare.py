"""Compares two golden recordings (record.sh): every array of every .vtp.

Usage: pvpython compare.py OLD_DIR NEW_DIR [TOLERANCE]
Prints one line per file; exits 1 if an array differs by more than
TOLERANCE (default 0: bit for bit) or is missing on one side.
"""
import os
import sys
import numpy as np
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
from vtkmodules.util.numpy_support import vtk_to_numpy


def arrays(path):
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    pd = r.GetOutput()
    found = {"points": vtk_to_numpy(pd.GetPoints().GetData()) if pd.GetPoints() else None}
    for kind, data in (("point", pd.GetPointData()), ("cell", pd.GetCellData()),
                       ("field", pd.GetFieldData())):
        for i in range(data.GetNumberOfArrays()):
            a = data.GetAbstractArray(i)
            key = "%s/%s" % (kind, a.GetName())
            if a.IsA("vtkDataArray"):
                found[key] = vtk_to_numpy(a)
            else:
                found[key] = [a.GetVariantValue(j).ToString() for j in range(a.GetNumberOfValues())]
    found["polys"] = vtk_to_numpy(pd.GetPolys().GetConnectivityArray()) \
        if pd.GetPolys().GetNumberOfCells() else None
    return found


def main():
    old, new = sys.argv[1], sys.argv[2]
    tol = float(sys.argv[3]) if len(sys.argv) > 3 else 0.0
    bad = 0
    ignored = {"field/ExecutionSeconds", "field/SetupSeconds", "field/VisibilitySeconds",
               "field/ChannelSeconds"}
    for name in sorted(f for f in os.listdir(old) if f.endswith(".vtp")):
        if not os.path.exists(os.path.join(new, name)):
            print("MISSING", name)
            bad += 1
            continue
        a, b = arrays(os.path.join(old, name)), arrays(os.path.join(new, name))
        notes = []
        for key in sorted(set(a) | set(b)):
            if key in ignored or any(t in key for t in ("Seconds", "Time")):
                continue
            if key not in a or key not in b:
                notes.append("only in %s: %s" % ("old" if key in a else "new", key))
                continue
            x, y = a[key], b[key]
            if isinstance(x, list) or isinstance(y, list):
                if x != y:
                    notes.append("%s: %s vs %s" % (key, x, y))
                continue
            if x is None or y is None:
                if (x is None) != (y is None):
                    notes.append("%s: empty on one side" % key)
                continue
            if x.shape != y.shape:
                notes.append("%s: shape %s vs %s" % (key, x.shape, y.shape))
                continue
            xf, yf = x.astype(np.float64), y.astype(np.float64)
            same_nan = np.array_equal(np.isnan(xf), np.isnan(yf))
            d = np.nanmax(np.abs(xf - yf)) if xf.size and not np.all(np.isnan(xf)) else 0.0
            if not same_nan or d > tol:
                notes.append("%s: max diff %.3g%s" % (key, d, "" if same_nan else ", NaN differ"))
        print(("DIFF " if notes else "same ") + name + ("".join("\n    " + n for n in notes)))
        bad += bool(notes)
    print("%d file(s) differ" % bad)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
