"""Compares the cell InformationAO and PMI of two itao outputs (.vtp).

Usage: pvpython compare_outputs.py A.vtp B.vtp MAX_RMS MIN_PMI_R

Prints the RMS and largest difference of InformationAO, and the Pearson
correlation of PMI, over the cells where both are finite; exits 1 when the
RMS exceeds MAX_RMS or the correlation is below MIN_PMI_R, or when the
meshes differ in their number of cells.
"""
import math
import os
import sys

from vtkmodules.vtkIOXML import vtkXMLPolyDataReader


def read(path):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    data = reader.GetOutput()
    cells = data.GetCellData()
    backend = data.GetFieldData().GetAbstractArray('Backend')
    arrays = {}
    for name in ('InformationAO', 'PMI'):
        a = cells.GetArray(name)
        arrays[name] = [a.GetValue(i) for i in range(a.GetNumberOfTuples())]
    name = backend.GetValue(0) if backend is not None else '?'
    return arrays, name


def main():
    a_path, b_path, max_rms, min_r = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
    a, a_name = read(a_path)
    b, b_name = read(b_path)
    label = '%s (%s) vs %s (%s)' % (os.path.basename(a_path), a_name, os.path.basename(b_path), b_name)
    if len(a['PMI']) != len(b['PMI']):
        print('   %s: %d and %d cells' % (label, len(a['PMI']), len(b['PMI'])))
        return 1
    pairs = [(x, y) for x, y in zip(a['InformationAO'], b['InformationAO'])
             if math.isfinite(x) and math.isfinite(y)]
    rms = math.sqrt(sum((x - y) ** 2 for x, y in pairs) / max(len(pairs), 1))
    worst = max((abs(x - y) for x, y in pairs), default=0.0)
    pmi = [(x, y) for x, y in zip(a['PMI'], b['PMI']) if math.isfinite(x) and math.isfinite(y)]
    n = max(len(pmi), 1)
    mx = sum(x for x, _ in pmi) / n
    my = sum(y for _, y in pmi) / n
    sxy = sum((x - mx) * (y - my) for x, y in pmi)
    sxx = sum((x - mx) ** 2 for x, _ in pmi)
    syy = sum((y - my) ** 2 for _, y in pmi)
    r = sxy / math.sqrt(sxx * syy) if sxx > 0 and syy > 0 else (1.0 if sxx == syy else 0.0)
    ok = rms <= max_rms and r >= min_r
    print('   %s: InformationAO RMS %.5f, max %.5f; PMI r %.6f over %d cells: %s'
          % (label, rms, worst, r, len(pmi), 'agree' if ok else 'DISAGREE'))
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
