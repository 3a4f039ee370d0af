// SPDX-License-Identifier: BSD-3-Clause
#include "itaoCellArrays.h"

#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkIdTypeArray.h"
#include "vtkAbstractArray.h"
#include "vtkCellData.h"
#include "vtkDataSetAttributes.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkRectilinearGrid.h"
#include "vtkStructuredGrid.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <string>

namespace itao
{

namespace
{

/// Offsets that start at 0, never decrease and end at the connectivity's size.
bool CheckOffsets(vtkCellArray* cells, const char* what, std::string& error)
{
  if (!cells)
  {
    return true;
  }
  vtkDataArray* off = cells->GetOffsetsArray();
  vtkDataArray* conn = cells->GetConnectivityArray();
  const vtkIdType n = off ? off->GetNumberOfValues() : 0;
  const vtkIdType size = conn ? conn->GetNumberOfValues() : 0;
  if (n == 0)
  {
    if (size == 0)
      return true;
    error = std::string("the ") + what + " have connectivity but no offsets";
    return false;
  }
  double previous = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double o = off->GetComponent(i, 0);
    if ((i == 0 && o != 0) || o < previous || o > size)
    {
      error = std::string("the ") + what + " have broken offsets (cell " + std::to_string(i) +
        " at " + std::to_string(static_cast<long long>(o)) + " of " + std::to_string(size) + ")";
      return false;
    }
    previous = o;
  }
  if (previous != size)
  {
    error = std::string("the ") + what + " have broken offsets (they end at " +
      std::to_string(static_cast<long long>(previous)) + ", the connectivity at " +
      std::to_string(size) + ")";
    return false;
  }
  return true;
}

/// Points of a cell of fixed size, 0 for the cells of any size (or higher order), -1 unknown.
int FixedPoints(int type)
{
  switch (type)
  {
    case VTK_EMPTY_CELL: return -1;
    case VTK_VERTEX: return 1;
    case VTK_LINE: return 2;
    case VTK_TRIANGLE: return 3;
    case VTK_PIXEL:
    case VTK_QUAD:
    case VTK_TETRA: return 4;
    case VTK_VOXEL:
    case VTK_HEXAHEDRON: return 8;
    case VTK_WEDGE: return 6;
    case VTK_PYRAMID: return 5;
    case VTK_PENTAGONAL_PRISM: return 10;
    case VTK_HEXAGONAL_PRISM: return 12;
    case VTK_QUADRATIC_EDGE: return 3;
    case VTK_QUADRATIC_TRIANGLE: return 6;
    case VTK_QUADRATIC_QUAD: return 8;
    case VTK_QUADRATIC_TETRA: return 10;
    case VTK_QUADRATIC_HEXAHEDRON: return 20;
    case VTK_QUADRATIC_WEDGE: return 15;
    case VTK_QUADRATIC_PYRAMID: return 13;
    case VTK_BIQUADRATIC_QUAD: return 9;
    case VTK_TRIQUADRATIC_HEXAHEDRON: return 27;
    case VTK_QUADRATIC_LINEAR_QUAD: return 6;
    case VTK_QUADRATIC_LINEAR_WEDGE: return 12;
    case VTK_BIQUADRATIC_QUADRATIC_WEDGE: return 18;
    case VTK_BIQUADRATIC_QUADRATIC_HEXAHEDRON: return 24;
    case VTK_BIQUADRATIC_TRIANGLE: return 7;
    case VTK_CUBIC_LINE: return 4;
    case VTK_QUADRATIC_POLYGON:
    case VTK_POLY_VERTEX:
    case VTK_POLY_LINE:
    case VTK_TRIANGLE_STRIP:
    case VTK_POLYGON:
    case VTK_POLYHEDRON:
      return 0;
    default:
      return type >= VTK_LAGRANGE_CURVE && type < VTK_NUMBER_OF_CELL_TYPES ? 0 : -1;
  }
}

/// Whether the face stream of polyhedron `c` of `ug` (number of faces, then
/// for each its size and point ids) is whole and refers to the np points.
bool CheckPolyhedronFaces(vtkUnstructuredGrid* ug, vtkIdType c, vtkIdType np, std::string& error)
{
  vtkIdTypeArray* faces = ug->GetFaces();
  vtkIdTypeArray* locations = ug->GetFaceLocations();
  const vtkIdType nf = faces ? faces->GetNumberOfValues() : 0;
  const vtkIdType at = locations && locations->GetNumberOfValues() > c ? locations->GetValue(c) : -1;
  if (at < 0 || at >= nf)
  {
    error = "polyhedron " + std::to_string(c) + " has no faces";
    return false;
  }
  vtkIdType pos = at;
  const vtkIdType count = faces->GetValue(pos++);
  for (vtkIdType f = 0; f < count; ++f)
  {
    const vtkIdType m = pos < nf ? faces->GetValue(pos++) : -1;
    if (m < 0 || m > nf - pos)
    {
      error = "polyhedron " + std::to_string(c) + " has broken faces";
      return false;
    }
    for (vtkIdType k = 0; k < m; ++k, ++pos)
    {
      if (faces->GetValue(pos) < 0 || faces->GetValue(pos) >= np)
      {
        error = "polyhedron " + std::to_string(c) + " has a face with a point out of range";
        return false;
      }
    }
  }
  if (count < 0)
  {
    error = "polyhedron " + std::to_string(c) + " has broken faces";
    return false;
  }
  return true;
}

bool CheckGridCells(vtkUnstructuredGrid* ug, std::string& error)
{
  vtkCellArray* cells = ug->GetCells();
  if (!CheckOffsets(cells, "cells", error))
  {
    return false;
  }
  const vtkIdType nc = cells ? cells->GetNumberOfCells() : 0;
  vtkUnsignedCharArray* types = ug->GetCellTypesArray();
  if (nc > 0 && (!types || types->GetNumberOfValues() != nc))
  {
    error = "the cell types do not match the cells";
    return false;
  }
  const vtkIdType np = ug->GetNumberOfPoints();
  for (vtkIdType c = 0; c < nc; ++c)
  {
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    cells->GetCellAtId(c, n, ids);
    for (vtkIdType k = 0; k < n; ++k)
    {
      if (ids[k] < 0 || ids[k] >= np)
      {
        error = "cell " + std::to_string(c) + " refers to point " + std::to_string(ids[k]) +
          " of " + std::to_string(np);
        return false;
      }
    }
    const int type = types->GetValue(c);
    const int fixed = FixedPoints(type);
    if (fixed < 0 || (fixed > 0 && n != fixed))
    {
      error = "cell " + std::to_string(c) + " of type " + std::to_string(type) + " has " +
        std::to_string(n) + " points";
      return false;
    }
    if (type == VTK_POLYHEDRON && !CheckPolyhedronFaces(ug, c, np, error))
    {
      return false;
    }
  }
  return true;
}

} // namespace

bool CheckCellArrays(vtkDataSet* data, std::string& error)
{
  bool cellsOk = true;
  if (auto* pd = vtkPolyData::SafeDownCast(data))
  {
    cellsOk = CheckOffsets(pd->GetVerts(), "vertices", error) &&
      CheckOffsets(pd->GetLines(), "lines", error) &&
      CheckOffsets(pd->GetPolys(), "polygons", error) &&
      CheckOffsets(pd->GetStrips(), "strips", error);
  }
  else if (auto* ug = vtkUnstructuredGrid::SafeDownCast(data))
  {
    cellsOk = CheckGridCells(ug, error);
  }
  else if (auto* sg = vtkStructuredGrid::SafeDownCast(data))
  {
    int d[3];
    sg->GetDimensions(d);
    const long long want = static_cast<long long>(d[0]) * d[1] * d[2];
    if (d[0] < 0 || d[1] < 0 || d[2] < 0 || want != sg->GetNumberOfPoints())
    {
      error = "the structured grid's dimensions (" + std::to_string(d[0]) + " x " +
        std::to_string(d[1]) + " x " + std::to_string(d[2]) + ") do not match its " +
        std::to_string(sg->GetNumberOfPoints()) + " points";
      return false;
    }
  }
  else if (auto* rg = vtkRectilinearGrid::SafeDownCast(data))
  {
    int d[3];
    rg->GetDimensions(d);
    vtkDataArray* c[3] = { rg->GetXCoordinates(), rg->GetYCoordinates(), rg->GetZCoordinates() };
    for (int k = 0; k < 3; ++k)
    {
      if (d[k] < 0 || !c[k] || c[k]->GetNumberOfTuples() != d[k])
      {
        error = "the rectilinear grid's coordinates do not match its dimensions";
        return false;
      }
    }
  }
  if (!cellsOk)
  {
    return false;
  }
  // Attribute arrays sized to the points and cells: a shorter one would be
  // read past its end wherever point or cell data are copied.
  const vtkIdType np = data->GetNumberOfPoints(), nc = data->GetNumberOfCells();
  for (int pass = 0; pass < 2; ++pass)
  {
    vtkDataSetAttributes* attributes =
      pass ? static_cast<vtkDataSetAttributes*>(data->GetCellData()) : data->GetPointData();
    const vtkIdType want = pass ? nc : np;
    for (int i = 0; i < attributes->GetNumberOfArrays(); ++i)
    {
      vtkAbstractArray* a = attributes->GetAbstractArray(i);
      if (a && a->GetNumberOfTuples() != want)
      {
        error = std::string(pass ? "cell" : "point") + " array '" +
          (a->GetName() ? a->GetName() : "") + "' has " + std::to_string(a->GetNumberOfTuples()) +
          " tuples for " + std::to_string(want) + (pass ? " cells" : " points");
        return false;
      }
    }
  }
  return true;
}

} // namespace itao
