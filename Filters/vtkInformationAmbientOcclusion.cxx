// SPDX-License-Identifier: BSD-3-Clause
#include "vtkInformationAmbientOcclusion.h"

#include "itaoCellArrays.h"

#include "itaoClassicAO.h"
#include "itaoColorAO.h"
#include "itaoEngine.h"
#include "itaoTexture.h"
#include "itaoImportance.h"
#include "itaoShading.h"
#include "itaoVisibility.h"
#include "itaoVisibilityCache.h"
#include "itaoWeld.h"

#include "vtkAbstractArray.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataSet.h"
#include "vtkDataSetAttributes.h"
#include "vtkDemandDrivenPipeline.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkGeometryFilter.h"
#include "vtkIdList.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkCommunicator.h"
#include "vtkMultiProcessController.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolygon.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkUniformGridAMR.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkInformationAmbientOcclusion);

namespace
{

/**
 * Calls `step` (which returns false with `error` set on failure); a
 * std::bad_alloc thrown inside it becomes false with `error` saying that
 * `what` ran out of memory, instead of ending the application.
 */
template <typename Step>
bool WithoutBadAlloc(const char* what, std::string& error, Step&& step)
{
  try
  {
    return step();
  }
  catch (const std::bad_alloc&)
  {
    error = std::string(what) + " ran out of memory";
    return false;
  }
}

/// Triangles of the input in original (double) coordinates, before normalisation.
struct SurfaceBuilder
{
  std::vector<double> Points;       ///< the input's points, x, y, z each
  std::vector<vtkIdType> Tris;      ///< point ids, 3 per triangle
  std::vector<uint32_t> TriCell;    ///< cell of each triangle
  std::vector<double> CellArea;     ///< geometric area per cell
  /// Per point, the smallest id of the points at its position (itao::WeldPoints).
  std::vector<uint32_t> PointWeld;
  vtkIdType SkippedCells = 0;       ///< cells with a non-finite coordinate
  vtkIdType InvalidCells = 0;       ///< cells with a point id out of range
  vtkIdType SurfaceCells = 0;       ///< polygonal cells
};

/// The points of `pts` as doubles, 3 per point (read once: GetPoint per
/// corner of every triangle was most of the conversion's time).
void ReadPoints(vtkPoints* pts, std::vector<double>& out)
{
  const vtkIdType n = pts ? pts->GetNumberOfPoints() : 0;
  out.resize(3 * static_cast<std::size_t>(n));
  if (n == 0)
  {
    return;
  }
  vtkDataArray* data = pts->GetData();
  if (vtkFloatArray* f = vtkFloatArray::FastDownCast(data))
  {
    const float* x = f->GetPointer(0);
    std::copy(x, x + 3 * n, out.begin());
  }
  else if (vtkDoubleArray* d = vtkDoubleArray::FastDownCast(data))
  {
    const double* x = d->GetPointer(0);
    std::copy(x, x + 3 * n, out.begin());
  }
  else
  {
    for (vtkIdType i = 0; i < n; ++i)
    {
      pts->GetPoint(i, &out[3 * static_cast<std::size_t>(i)]);
    }
  }
}

/**
 * Calls f(cell, type, n, ids) for every polygon and triangle strip of `pd`,
 * in cell-id order (polydata numbers its verts, lines, polys, then strips),
 * straight from the cell arrays: vtkPolyData::GetCellType and
 * GetCellPoints would build the cell map first and look every cell up in it.
 * Where the map exists already, its type is used, so that cells marked
 * deleted (DeleteCell) stay out.
 */
template <class F>
void ForEachSurfaceCell(vtkPolyData* pd, F&& f)
{
  const bool haveTypes = !pd->NeedToBuildCells();
  vtkIdType cell = pd->GetNumberOfVerts() + pd->GetNumberOfLines();
  for (int strips = 0; strips < 2; ++strips)
  {
    vtkCellArray* cells = strips ? pd->GetStrips() : pd->GetPolys();
    if (!cells)
    {
      continue;
    }
    vtkSmartPointer<vtkCellArrayIterator> it;
    it.TakeReference(cells->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++cell)
    {
      vtkIdType n = 0;
      const vtkIdType* ids = nullptr;
      it->GetCurrentCell(n, ids);
      int type = strips ? VTK_TRIANGLE_STRIP
        : n == 3         ? VTK_TRIANGLE
        : n == 4         ? VTK_QUAD
                         : VTK_POLYGON;
      if (haveTypes)
      {
        type = pd->GetCellType(cell);
      }
      f(cell, type, n, ids);
    }
  }
}

/**
 * Triangulates the polygonal cells of `pd` (polys: triangles, quads,
 * polygons; strips), recording for each triangle the cell it came from.
 * Vertices and lines contribute no triangle.
 */
void Triangulate(vtkPolyData* pd, SurfaceBuilder& s)
{
  const vtkIdType nc = pd->GetNumberOfCells();
  s.CellArea.assign(nc, 0.0);
  vtkPoints* pts = pd->GetPoints();
  ReadPoints(pts, s.Points);
  s.PointWeld = itao::WeldPoints(s.Points);
  if (!pts || nc == 0)
  {
    return;
  }
  const double* x = s.Points.data();
  const vtkIdType np = pts->GetNumberOfPoints();
  std::vector<char> finitePoint(np);
  for (vtkIdType p = 0; p < np; ++p)
  {
    finitePoint[p] =
      std::isfinite(x[3 * p]) && std::isfinite(x[3 * p + 1]) && std::isfinite(x[3 * p + 2]);
  }
  vtkNew<vtkIdList> local;
  vtkNew<vtkPolygon> polygon;
  auto addTri = [&](vtkIdType cell, vtkIdType a, vtkIdType b, vtkIdType c) {
    // Zero-area triangles (repeated or collinear points) are dropped: once
    // normalised to float and projected, the rasteriser may give such a
    // sliver a few pixels, stealing them from the real surface.
    const double* p = x + 3 * a;
    const double* q = x + 3 * b;
    const double* r = x + 3 * c;
    const double u[3] = { q[0] - p[0], q[1] - p[1], q[2] - p[2] };
    const double v[3] = { r[0] - p[0], r[1] - p[1], r[2] - p[2] };
    const double n[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
      u[0] * v[1] - u[1] * v[0] };
    const double area = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    double e2 = 0.0;
    const double* corner[3] = { p, q, r };
    for (int k = 0; k < 3; ++k)
    {
      const double* e = corner[k];
      const double* f = corner[(k + 1) % 3];
      e2 = std::max(e2, (e[0] - f[0]) * (e[0] - f[0]) + (e[1] - f[1]) * (e[1] - f[1]) +
          (e[2] - f[2]) * (e[2] - f[2]));
    }
    if (!(area > 1e-12 * e2))
    {
      return;
    }
    s.Tris.push_back(a);
    s.Tris.push_back(b);
    s.Tris.push_back(c);
    s.TriCell.push_back(static_cast<uint32_t>(cell));
    s.CellArea[cell] += area;
  };
  ForEachSurfaceCell(pd, [&](vtkIdType cell, int type, vtkIdType n, const vtkIdType* ids) {
    if (type != VTK_TRIANGLE && type != VTK_QUAD && type != VTK_POLYGON &&
      type != VTK_TRIANGLE_STRIP && type != VTK_PIXEL)
    {
      return;
    }
    if (n < 3)
    {
      return;
    }
    ++s.SurfaceCells;
    bool inRange = true;
    for (vtkIdType k = 0; k < n && inRange; ++k)
    {
      inRange = ids[k] >= 0 && ids[k] < np;
    }
    if (!inRange)
    {
      ++s.InvalidCells;
      return;
    }
    bool finite = true;
    for (vtkIdType k = 0; k < n && finite; ++k)
    {
      finite = finitePoint[ids[k]] != 0;
    }
    if (!finite)
    {
      ++s.SkippedCells;
      return;
    }
    switch (type)
    {
      case VTK_TRIANGLE:
        addTri(cell, ids[0], ids[1], ids[2]);
        break;
      case VTK_QUAD:
        addTri(cell, ids[0], ids[1], ids[2]);
        addTri(cell, ids[0], ids[2], ids[3]);
        break;
      case VTK_PIXEL: // 0 1 3 2 around
        addTri(cell, ids[0], ids[1], ids[3]);
        addTri(cell, ids[0], ids[3], ids[2]);
        break;
      case VTK_TRIANGLE_STRIP:
        for (vtkIdType k = 0; k + 2 < n; ++k)
        {
          // Alternate the winding so every triangle keeps the strip's orientation.
          if (k % 2 == 0)
          {
            addTri(cell, ids[k], ids[k + 1], ids[k + 2]);
          }
          else
          {
            addTri(cell, ids[k + 1], ids[k], ids[k + 2]);
          }
        }
        break;
      default: // VTK_POLYGON
        if (n == 3)
        {
          addTri(cell, ids[0], ids[1], ids[2]);
          break;
        }
        polygon->Initialize(static_cast<int>(n), ids, pts);
        local->Reset();
        if (polygon->Triangulate(local) && local->GetNumberOfIds() == 3 * (n - 2))
        {
          for (vtkIdType k = 0; k + 2 < local->GetNumberOfIds(); k += 3)
          {
            addTri(cell, ids[local->GetId(k)], ids[local->GetId(k + 1)], ids[local->GetId(k + 2)]);
          }
        }
        else
        {
          // Degenerate polygon: a fan covers whatever area it has.
          for (vtkIdType k = 1; k + 1 < n; ++k)
          {
            addTri(cell, ids[0], ids[k], ids[k + 1]);
          }
        }
        break;
    }
  });
}

/// One dataset leaf of the input (the whole input when it is a dataset) and its output.
struct Block
{
  vtkPolyData* Input = nullptr;           ///< the leaf itself, or Extracted
  vtkSmartPointer<vtkPolyData> Extracted; ///< the outer surface of a leaf that is not polydata
  vtkSmartPointer<vtkPolyData> Output;
  SurfaceBuilder Surface;
  vtkIdType CellOffset = 0;  ///< first cell of this block in the scene's cell numbering
  vtkIdType PointOffset = 0; ///< first point of this block in the scene's point numbering
};

/**
 * Bounding sphere of the triangles of the scene (`points`: x, y, z per point;
 * `tris`: three point indices per triangle): centre of the bounding box of
 * their points, radius to the farthest.
 */
bool BoundingSphere(
  const std::vector<double>& points, const std::vector<vtkIdType>& tris, double c[3], double& r)
{
  if (tris.empty())
  {
    return false;
  }
  double lo[3] = { std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
    std::numeric_limits<double>::max() };
  double hi[3] = { -lo[0], -lo[1], -lo[2] };
  for (vtkIdType id : tris)
  {
    const double* x = &points[3 * id];
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], x[k]);
      hi[k] = std::max(hi[k], x[k]);
    }
  }
  for (int k = 0; k < 3; ++k)
  {
    c[k] = 0.5 * (lo[k] + hi[k]);
  }
  double r2 = 0.0;
  for (vtkIdType id : tris)
  {
    const double* x = &points[3 * id];
    r2 = std::max(r2, (x[0] - c[0]) * (x[0] - c[0]) + (x[1] - c[1]) * (x[1] - c[1]) +
        (x[2] - c[2]) * (x[2] - c[2]));
  }
  r = std::sqrt(r2);
  return r > 0.0 && std::isfinite(r);
}

/**
 * The whole scene as flat arrays: this process's blocks, or, under MPI, the
 * blocks of every rank in rank order (the same scene on every rank).
 */
struct FlatScene
{
  std::vector<double> Points;      ///< x, y, z per point
  std::vector<vtkIdType> Tris;     ///< three point indices per triangle
  std::vector<vtkIdType> TriCell;  ///< scene cell of each triangle
  vtkIdType NumberOfCells = 0;
  vtkIdType LocalCellOffset = 0;   ///< first cell of this rank's blocks
};

template <class T>
void GatherV(vtkMultiProcessController* c, const std::vector<T>& mine, std::vector<T>& all,
  std::vector<vtkIdType>* counts = nullptr)
{
  const int n = c->GetNumberOfProcesses();
  std::vector<vtkIdType> lengths(n), offsets(n, 0);
  const vtkIdType length = static_cast<vtkIdType>(mine.size());
  c->AllGather(&length, lengths.data(), 1);
  for (int r = 1; r < n; ++r)
  {
    offsets[r] = offsets[r - 1] + lengths[r - 1];
  }
  all.resize(static_cast<std::size_t>(offsets[n - 1] + lengths[n - 1]));
  c->AllGatherV(mine.data(), all.data(), length, lengths.data(), offsets.data());
  if (counts)
  {
    *counts = lengths;
  }
}

/**
 * The outer surface of a data set that is not polydata, its point and cell
 * data passed through: vtkGeometryFilter, as ParaView 5.11's own geometry
 * filter (vtkPVGeometryFilter) uses for data sets. Chosen over
 * vtkDataSetSurfaceFilter because it keeps the surface connected (one point
 * where faces meet, also along the edges of a structured block, which
 * vtkDataSetSurfaceFilter splits: the point arrays are interpolated across
 * them), keeps only the points the surface uses (Merging), leaves out ghost
 * cells and the faces between a cell and its ghost, runs threaded, and hands
 * nonlinear cells to vtkDataSetSurfaceFilter itself.
 */
vtkSmartPointer<vtkPolyData> OuterSurface(vtkDataSet* ds)
{
  vtkNew<vtkGeometryFilter> geometry;
  geometry->SetInputData(ds);
  geometry->MergingOn();
  geometry->Update();
  auto surface = vtkSmartPointer<vtkPolyData>::New();
  surface->ShallowCopy(geometry->GetOutput());
  return surface;
}

/// A key of a polygon that does not depend on its first point or its
/// orientation: a hash of its points' coordinates, sorted.
vtkIdType FaceKey(vtkPoints* pts, vtkIdType n, const vtkIdType* ids)
{
  std::vector<std::array<double, 3>> x(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    pts->GetPoint(ids[i], x[i].data());
  }
  std::sort(x.begin(), x.end());
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  for (const auto& p : x)
  {
    for (double d : p)
    {
      std::uint64_t bits = 0;
      const double v = d == 0.0 ? 0.0 : d; // -0 and +0 alike
      std::memcpy(&bits, &v, sizeof bits);
      h ^= bits + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      h *= 0xBF58476D1CE4E5B9ull;
    }
  }
  return static_cast<vtkIdType>(h);
}

/// Calls f(cell, key) for every polygon (triangle, quad, polygon) of `pd`.
template <class F>
void ForEachPolygonKey(vtkPolyData* pd, F&& f)
{
  vtkPoints* pts = pd->GetPoints();
  if (!pts)
  {
    return;
  }
  vtkIdType n = 0;
  const vtkIdType* ids = nullptr;
  for (vtkIdType c = 0; c < pd->GetNumberOfCells(); ++c)
  {
    const int type = pd->GetCellType(c);
    if (type == VTK_TRIANGLE || type == VTK_QUAD || type == VTK_POLYGON)
    {
      pd->GetCellPoints(c, n, ids);
      f(c, FaceKey(pts, n, ids));
    }
  }
}

/**
 * Under MPI: the faces that the extracted surfaces of two ranks share. They
 * are the interfaces between the pieces of a grid split across the ranks
 * without ghost cells (RedistributeDataSet), which vtkGeometryFilter cannot
 * tell from outer faces; they lie inside the volume, and are removed so that
 * the surface is the serial one. Collective: every rank calls it. Returns the
 * number of faces removed on this rank.
 */
vtkIdType RemovePartitionInterfaces(vtkMultiProcessController* c, std::vector<Block>& blocks)
{
  std::vector<vtkIdType> mine, all, counts;
  for (const Block& b : blocks)
  {
    if (b.Extracted)
    {
      ForEachPolygonKey(b.Extracted, [&](vtkIdType, vtkIdType key) { mine.push_back(key); });
    }
  }
  GatherV(c, mine, all, &counts);
  std::unordered_set<vtkIdType> others;
  for (int r = 0, offset = 0; r < c->GetNumberOfProcesses(); offset += counts[r++])
  {
    if (r != c->GetLocalProcessId())
    {
      others.insert(all.begin() + offset, all.begin() + offset + counts[r]);
    }
  }
  vtkIdType removed = 0;
  for (Block& b : blocks)
  {
    if (!b.Extracted || others.empty())
    {
      continue;
    }
    vtkIdType before = removed;
    ForEachPolygonKey(b.Extracted, [&](vtkIdType cell, vtkIdType key) {
      if (others.count(key))
      {
        b.Extracted->DeleteCell(cell);
        ++removed;
      }
    });
    if (removed > before)
    {
      b.Extracted->RemoveDeletedCells();
    }
  }
  return removed;
}

/// A warning for a data set whose surface holds nothing to compute on.
void WarnIfSurfaceEmpty(vtkAlgorithm* self, vtkDataSet* ds, vtkPolyData* surface)
{
  if (ds->GetNumberOfCells() == 0)
  {
    vtkWarningWithObjectMacro(self, << "The input " << ds->GetClassName() << " has no cells ("
                                    << ds->GetNumberOfPoints()
                                    << " points): its surface is empty, nothing to occlude.");
  }
  else if (surface->GetNumberOfCells() == 0)
  {
    vtkWarningWithObjectMacro(self, << "The outer surface of the input " << ds->GetClassName()
                                    << " (" << ds->GetNumberOfCells()
                                    << " cells) is empty (are they all ghost cells?): nothing "
                                       "to occlude.");
  }
  else if (!(surface->GetLength() > 0.0))
  {
    vtkWarningWithObjectMacro(self, << "The outer surface of the input " << ds->GetClassName()
                                    << " has no extent (all its points coincide): nothing to "
                                       "occlude.");
  }
}

/**
 * Under MPI: whether every rank's input is `valid` (collective). A rank whose
 * own input is valid says why it stops too, so that no rank waits alone in
 * a later collective for one that refused its input.
 */
bool AllRanksValid(vtkAlgorithm* self, vtkMultiProcessController* c, bool valid)
{
  int mine = valid ? 1 : 0, all = 0;
  c->AllReduce(&mine, &all, 1, vtkCommunicator::MIN_OP);
  if (valid && !all)
  {
    vtkErrorWithObjectMacro(self, << "The input of another rank is invalid: nothing is computed.");
  }
  return all != 0;
}

/**
 * The blocks of the scene: the input itself, or every data set leaf of a
 * composite input (they occlude each other: one scene, one channel), each
 * with its output (`outputObject`, or the leaf put in its place in the output
 * composite). Polydata are taken as they are; any other data set is replaced
 * by its outer surface (OuterSurface), in the output too. False, with an
 * error, for an input that the output cannot follow. Collective under MPI.
 */
bool CollectBlocks(vtkAlgorithm* self, vtkDataObject* inputObject, vtkDataObject* outputObject,
  std::vector<Block>& blocks)
{
  bool valid = true;
  auto add = [&blocks, &valid, self](vtkDataSet* ds, vtkPolyData* output) {
    // Broken offsets would make every cell traversal read out of bounds:
    // the whole input is refused (ids out of range are skipped per cell).
    std::string why;
    if (!itao::CheckCellArrays(ds, why))
    {
      vtkErrorWithObjectMacro(self, << "Invalid input " << ds->GetClassName() << ": " << why << ".");
      valid = false;
      return;
    }
    Block b;
    if (vtkPolyData* pd = vtkPolyData::SafeDownCast(ds))
    {
      b.Input = pd;
    }
    else
    {
      b.Extracted = OuterSurface(ds);
      b.Input = b.Extracted;
    }
    b.Output = output;
    blocks.push_back(std::move(b));
  };
  std::vector<vtkDataSet*> sources; // the data set of each block
  vtkCompositeDataSet* inputComposite = vtkCompositeDataSet::SafeDownCast(inputObject);
  vtkCompositeDataSet* outputComposite = vtkCompositeDataSet::SafeDownCast(outputObject);
  vtkDataSet* inputDataSet = vtkDataSet::SafeDownCast(inputObject);
  if (vtkUniformGridAMR::SafeDownCast(inputComposite))
  {
    vtkErrorWithObjectMacro(self, << "AMR input (" << inputObject->GetClassName()
                                  << ") is not supported: its blocks cannot hold surfaces. "
                                     "Extract its surface first.");
    return false;
  }
  if (inputComposite && outputComposite)
  {
    outputComposite->CopyStructure(inputComposite);
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(inputComposite->NewIterator());
    int others = 0;
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      vtkDataObject* leaf = it->GetCurrentDataObject();
      if (vtkDataSet* ds = vtkDataSet::SafeDownCast(leaf))
      {
        auto output = vtkSmartPointer<vtkPolyData>::New();
        outputComposite->SetDataSet(it, output);
        add(ds, output);
        sources.push_back(ds);
      }
      else if (leaf)
      {
        outputComposite->SetDataSet(it, leaf);
        ++others;
      }
    }
    if (others > 0)
    {
      vtkWarningWithObjectMacro(self, << others
                                      << " block(s) are not data sets: passed through, not part "
                                         "of the scene.");
    }
  }
  else if (inputDataSet && vtkPolyData::SafeDownCast(outputObject))
  {
    add(inputDataSet, vtkPolyData::SafeDownCast(outputObject));
    sources.push_back(inputDataSet);
  }
  else
  {
    vtkErrorWithObjectMacro(self, << "Unsupported input " << inputObject->GetClassName()
                                  << " for output " << outputObject->GetClassName() << ".");
    return false;
  }

  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (controller && controller->GetNumberOfProcesses() > 1 && !AllRanksValid(self, controller, valid))
  {
    valid = false;
  }
  if (!valid)
  {
    blocks.clear();
    return false;
  }
  if (controller && controller->GetNumberOfProcesses() > 1)
  {
    if (vtkIdType removed = RemovePartitionInterfaces(controller, blocks))
    {
      vtkDebugWithObjectMacro(self, << removed << " faces shared with other ranks removed.");
    }
  }
  for (std::size_t k = 0; k < blocks.size(); ++k)
  {
    if (blocks[k].Extracted)
    {
      WarnIfSurfaceEmpty(self, sources[k], blocks[k].Extracted);
    }
    blocks[k].Output->ShallowCopy(blocks[k].Input);
  }
  return true;
}

template <class T>
std::vector<T> Slice(const std::vector<T>& v, vtkIdType offset, vtkIdType n)
{
  return std::vector<T>(v.begin() + offset, v.begin() + offset + n);
}

template <class ArrayT, class T>
vtkSmartPointer<ArrayT> MakeArray(const char* name, const std::vector<T>& values)
{
  auto a = vtkSmartPointer<ArrayT>::New();
  a->SetName(name);
  a->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    a->SetValue(static_cast<vtkIdType>(i), values[i]);
  }
  return a;
}

template <class ArrayT>
void AddScalarField(vtkFieldData* fd, const char* name, double value)
{
  vtkNew<ArrayT> a;
  a->SetName(name);
  a->InsertNextValue(value);
  fd->AddArray(a);
}

/// Point values: area-weighted average of the cells with a finite value
/// adjacent to the point or to a point at the same position (the welded
/// points of `surface`: seams do not split the average). Only polygons and
/// strips have an area: verts and lines add nothing.
std::vector<double> CellToPoint(
  vtkPolyData* pd, const std::vector<double>& cellValues, const SurfaceBuilder& surface)
{
  const vtkIdType np = pd->GetNumberOfPoints();
  const std::vector<uint32_t>& weld = surface.PointWeld;
  std::vector<double> sum(np, 0.0), wsum(np, 0.0);
  ForEachSurfaceCell(pd, [&](vtkIdType cell, int, vtkIdType n, const vtkIdType* ids) {
    const double v = cellValues[cell];
    const double w = surface.CellArea[cell];
    if (!std::isfinite(v) || !(w > 0.0))
    {
      return;
    }
    for (vtkIdType k = 0; k < n; ++k)
    {
      sum[weld[ids[k]]] += w * v;
      wsum[weld[ids[k]]] += w;
    }
  });
  std::vector<double> out(np, std::numeric_limits<double>::quiet_NaN());
  for (vtkIdType p = 0; p < np; ++p)
  {
    if (wsum[weld[p]] > 0.0)
    {
      out[p] = sum[weld[p]] / wsum[weld[p]];
    }
  }
  return out;
}

/**
 * The directions of the viewpoint input's points: from the bounding-sphere
 * centre when `absolute`, else the positions themselves (3 per point).
 * Returns false with `error` set when a point has none.
 */
bool PointDirections(vtkPointSet* ps, const double centre[3], bool absolute,
  std::vector<double>& directions, std::string& error)
{
  const vtkIdType n = ps->GetNumberOfPoints();
  directions.assign(3 * static_cast<std::size_t>(n), 0.0);
  for (vtkIdType i = 0; i < n; ++i)
  {
    double* x = &directions[3 * static_cast<std::size_t>(i)];
    ps->GetPoint(i, x);
    if (absolute)
    {
      for (int k = 0; k < 3; ++k)
      {
        x[k] -= centre[k];
      }
    }
    const double len = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    if (!(len > 0.0) || !std::isfinite(len))
    {
      error = "point " + std::to_string(i) +
        " of the viewpoint input has no direction (at the centre, or not finite)";
      return false;
    }
  }
  return true;
}

/**
 * Custom importance from points with a point array `Importance`: each point's
 * direction (PointDirections) goes to its nearest viewpoint, whose weight
 * sums the importances.
 */
bool CustomWeightsFromPoints(vtkPointSet* ps, const double centre[3], bool absolute, int level,
  std::vector<double>& weights, std::string& error)
{
  vtkDataArray* imp = ps->GetPointData()->GetArray("Importance");
  const vtkIdType n = ps->GetNumberOfPoints();
  if (!imp || imp->GetNumberOfComponents() != 1)
  {
    error = "Custom importance: the viewpoint input (port 1) has no one-component point array "
            "'Importance'";
    return false;
  }
  if (imp->GetNumberOfTuples() != n)
  {
    error = "Custom importance: the viewpoint input's (port 1) point array 'Importance' has " +
      std::to_string(imp->GetNumberOfTuples()) + " values for " + std::to_string(n) + " points";
    return false;
  }
  std::vector<double> values(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    values[i] = imp->GetComponent(i, 0);
  }
  if (!itao::CheckCustomWeights(values, static_cast<std::size_t>(n), error))
  {
    error += " (viewpoint input, port 1)";
    return false;
  }
  std::vector<double> directions;
  if (!PointDirections(ps, centre, absolute, directions, error))
  {
    error = "Custom importance: " + error;
    return false;
  }
  std::vector<double> dirs;
  std::vector<uint32_t> tris;
  itao::MakeIcosphere(level, dirs, tris);
  weights.assign(dirs.size() / 3, 0.0);
  for (vtkIdType i = 0; i < n; ++i)
  {
    weights[itao::NearestDirection(dirs, &directions[3 * static_cast<std::size_t>(i)])] +=
      values[i];
  }
  return true;
}

/**
 * c(v) from the viewpoint input's point array `Color` (itao::ViewColorsFromPoints):
 * 3 or 4 components (alpha ignored), unsigned char 0..255, unsigned short
 * 0..65535, or float/double in [0, 1]. Returns false with `error` set.
 */
bool ViewColorsFromInput(vtkPointSet* ps, vtkDataArray* color, const double centre[3],
  bool absolute, int level, std::vector<double>& viewColors, std::string& error)
{
  const int nc = color->GetNumberOfComponents();
  double scale = 1.0;
  switch (color->GetDataType())
  {
    case VTK_UNSIGNED_CHAR:
      scale = 1.0 / 255.0;
      break;
    case VTK_UNSIGNED_SHORT:
      scale = 1.0 / 65535.0;
      break;
    case VTK_FLOAT:
    case VTK_DOUBLE:
      break;
    default:
      error = std::string("its type is ") + color->GetDataTypeAsString() +
        " (unsigned char 0..255, unsigned short 0..65535 or float/double 0..1)";
      return false;
  }
  if (nc != 3 && nc != 4)
  {
    error = "it has " + std::to_string(nc) + " components (3: RGB, or 4: RGBA, alpha ignored)";
    return false;
  }
  const vtkIdType n = ps->GetNumberOfPoints();
  if (color->GetNumberOfTuples() != n)
  {
    error = "it has " + std::to_string(color->GetNumberOfTuples()) + " tuples for " +
      std::to_string(n) + " points";
    return false;
  }
  std::vector<double> rgb(3 * static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      rgb[3 * static_cast<std::size_t>(i) + k] = color->GetComponent(i, k) * scale;
    }
  }
  std::vector<double> directions, dirs;
  std::vector<uint32_t> tris;
  if (!PointDirections(ps, centre, absolute, directions, error))
  {
    return false;
  }
  itao::MakeIcosphere(level, dirs, tris);
  return itao::ViewColorsFromPoints(dirs, directions, rgb, viewColors, error);
}

/**
 * Shading by the AO (ShadeArray / ModelTextureFileName): the point arrays
 * `ShadedScalar` and `ShadedTexture` of every block, from the blocks' point
 * InformationAO. Called once, after the AO arrays are written.
 */
class ShadingWriter
{
public:
  ShadingWriter(vtkInformationAmbientOcclusion* self, std::vector<Block>& blocks)
    : Self(self)
    , Blocks(blocks)
  {
  }

  void AddShadedScalar(vtkInformation* arrayInfo);
  void AddShadedTexture(const std::string& fileName);

private:
  /**
   * Point values of the shade array on block `b` (see the header), and the
   * finite range of the array's own values (`finite`: it has one). False with
   * `error` set.
   */
  bool PointValues(const Block& b, const std::string& name, int association,
    std::vector<double>& values, double range[2], bool& finite, std::string& error) const;
  /// The point InformationAO of a block's output (0 where it has none).
  static std::vector<float> PointAO(vtkPolyData* output);
  /// The finite range over every MPI rank (all ranks call it, whatever their state).
  static bool GlobalRange(bool any, double range[2]);
  void Error(const std::string& text) const
  {
    vtkErrorWithObjectMacro(this->Self, << text);
  }
  static void AddColors(vtkPolyData* output, const char* name, const std::vector<unsigned char>& rgb);

  vtkInformationAmbientOcclusion* Self;
  std::vector<Block>& Blocks;
};

std::vector<float> ShadingWriter::PointAO(vtkPolyData* output)
{
  std::vector<float> ao(static_cast<std::size_t>(output->GetNumberOfPoints()), 0.0f);
  vtkDataArray* a = output->GetPointData()->GetArray("InformationAO");
  for (std::size_t p = 0; a && p < ao.size(); ++p)
  {
    ao[p] = static_cast<float>(a->GetComponent(static_cast<vtkIdType>(p), 0));
  }
  return ao;
}

void ShadingWriter::AddColors(
  vtkPolyData* output, const char* name, const std::vector<unsigned char>& rgb)
{
  vtkNew<vtkUnsignedCharArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(static_cast<vtkIdType>(rgb.size() / 3));
  std::copy(rgb.begin(), rgb.end(), a->GetPointer(0));
  output->GetPointData()->AddArray(a);
}

bool ShadingWriter::PointValues(const Block& b, const std::string& name, int association,
  std::vector<double>& values, double range[2], bool& finite, std::string& error) const
{
  const bool cells = association == vtkDataObject::FIELD_ASSOCIATION_CELLS ||
    (association == vtkDataObject::FIELD_ASSOCIATION_POINTS_THEN_CELLS &&
      !b.Input->GetPointData()->GetAbstractArray(name.c_str()) &&
      b.Input->GetCellData()->GetAbstractArray(name.c_str()));
  vtkDataSetAttributes* attributes =
    cells ? static_cast<vtkDataSetAttributes*>(b.Input->GetCellData()) : b.Input->GetPointData();
  vtkAbstractArray* abstract = attributes->GetAbstractArray(name.c_str());
  vtkDataArray* array = vtkDataArray::SafeDownCast(abstract);
  if (!array)
  {
    error = "ShadeArray '" + name + "': " +
      (abstract ? "not a numeric array" : std::string("no ") + (cells ? "cell" : "point") +
          " array of that name in the input");
    return false;
  }
  const int nc = array->GetNumberOfComponents();
  std::vector<double> raw(static_cast<std::size_t>(array->GetNumberOfTuples()));
  for (vtkIdType i = 0; i < array->GetNumberOfTuples(); ++i)
  {
    double sum = 0.0;
    for (int k = 0; k < nc; ++k)
    {
      const double x = array->GetComponent(i, k);
      sum += x * x;
    }
    raw[i] = nc == 1 ? array->GetComponent(i, 0) : std::sqrt(sum);
  }
  finite = itao::FiniteRange(raw, range[0], range[1]);
  values = cells ? CellToPoint(b.Input, raw, b.Surface) : std::move(raw);
  return true;
}

bool ShadingWriter::GlobalRange(bool any, double range[2])
{
  vtkMultiProcessController* c = vtkMultiProcessController::GetGlobalController();
  if (!c || c->GetNumberOfProcesses() < 2)
  {
    return any;
  }
  const double big = std::numeric_limits<double>::max();
  double mine[2] = { any ? range[0] : big, any ? -range[1] : big }, all[2];
  c->AllReduce(mine, all, 2, vtkCommunicator::MIN_OP);
  range[0] = all[0];
  range[1] = -all[1];
  return all[0] < big;
}

void ShadingWriter::AddShadedScalar(vtkInformation* info)
{
  const std::string name =
    info && info->Has(vtkDataObject::FIELD_NAME()) ? info->Get(vtkDataObject::FIELD_NAME()) : "";
  if (name.empty() || name == "None")
  {
    return;
  }
  const int association = info->Has(vtkDataObject::FIELD_ASSOCIATION())
    ? info->Get(vtkDataObject::FIELD_ASSOCIATION())
    : vtkDataObject::FIELD_ASSOCIATION_POINTS;
  std::vector<std::vector<double>> values(this->Blocks.size());
  double range[2] = { 0.0, 0.0 };
  bool any = false, ok = true;
  std::string error;
  for (std::size_t i = 0; i < this->Blocks.size() && ok; ++i)
  {
    double r[2] = { 0.0, 0.0 };
    bool finite = false;
    ok = this->PointValues(this->Blocks[i], name, association, values[i], r, finite, error);
    if (ok && finite)
    {
      range[0] = any ? std::min(range[0], r[0]) : r[0];
      range[1] = any ? std::max(range[1], r[1]) : r[1];
      any = true;
    }
  }
  any = GlobalRange(ok && any, range);
  if (!ok)
  {
    this->Error(error + " (no ShadedScalar; the other arrays are computed).");
    return;
  }
  if (this->Self->GetUseShadeRange())
  {
    const double* r = this->Self->GetShadeRange();
    if (!(std::isfinite(r[0]) && std::isfinite(r[1]) && r[0] < r[1]))
    {
      this->Error("ShadeRange (" + std::to_string(r[0]) + ", " + std::to_string(r[1]) +
        ") must be finite with lo < hi (no ShadedScalar; the other arrays are computed).");
      return;
    }
    range[0] = r[0];
    range[1] = r[1];
  }
  const auto map = static_cast<itao::ColorMap>(this->Self->GetShadeColorMap());
  for (std::size_t i = 0; i < this->Blocks.size(); ++i)
  {
    vtkPolyData* output = this->Blocks[i].Output;
    AddColors(output, "ShadedScalar",
      itao::ShadeScalars(values[i], PointAO(output), map, range[0], range[1]));
  }
}

void ShadingWriter::AddShadedTexture(const std::string& fileName)
{
  if (fileName.empty())
  {
    return;
  }
  int width = 0, height = 0;
  std::vector<float> image;
  std::string error;
  if (!itao::ReadImage(fileName, width, height, image, error))
  {
    this->Error("ModelTextureFileName: " + error +
      " (no ShadedTexture; the other arrays are computed).");
    return;
  }
  for (const Block& b : this->Blocks)
  {
    vtkDataArray* tc = b.Input->GetPointData()->GetTCoords();
    if (!tc || tc->GetNumberOfComponents() < 2)
    {
      this->Error(std::string("ModelTextureFileName: the input has ") +
        (tc ? "1-component" : "no") +
        " texture coordinates (an active TCoords point array with u, v is needed; no "
        "ShadedTexture; the other arrays are computed).");
      return;
    }
  }
  for (const Block& b : this->Blocks)
  {
    vtkDataArray* tc = b.Input->GetPointData()->GetTCoords();
    const vtkIdType np = b.Input->GetNumberOfPoints();
    std::vector<double> rgb(3 * static_cast<std::size_t>(np));
    for (vtkIdType p = 0; p < np; ++p)
    {
      itao::SampleImage(width, height, image, tc->GetComponent(p, 0), tc->GetComponent(p, 1),
        &rgb[3 * static_cast<std::size_t>(p)]);
    }
    AddColors(b.Output, "ShadedTexture", itao::ShadeColors(rgb, PointAO(b.Output)));
  }
}

} // namespace

//------------------------------------------------------------------------------
namespace
{

/// Preview: at most 162 viewpoints (not with Custom weights, which are per viewpoint), R <= 128.
void ApplyPreview(itao::Options& opt)
{
  if (opt.Importance != itao::ImportanceMode::Custom)
  {
    opt.ViewpointSubdivision = std::min(opt.ViewpointSubdivision, 2);
  }
  opt.Resolution = std::min(opt.Resolution, 128);
}

/**
 * The backends of `backend` (the filter's enum) into `gl` (OSMesa, EGL) and
 * `rt` (Embree); false (with the error reported on `self`) when one is
 * unavailable.
 */
bool CreateBackends(vtkInformationAmbientOcclusion* self, int backend, int threads,
  std::unique_ptr<itao::VisibilityBackend>& gl, std::unique_ptr<itao::VisibilityBackend>& rt)
{
  using Self = vtkInformationAmbientOcclusion;
  std::string error;
  if (backend == Self::OSMESA || backend == Self::CROSS_CHECK)
  {
    gl = itao::CreateOSMesaBackend(error);
    if (!gl)
    {
      vtkErrorWithObjectMacro(self, << "OSMesa backend unavailable: " << error
                      << " (the Embree backend works without it: Backend = Embree).");
    }
  }
  if (backend == Self::EGL)
  {
    gl = itao::CreateEGLBackend(error);
    if (!gl)
    {
      vtkErrorWithObjectMacro(self, << "EGL backend unavailable: " << error
                      << " (the other backends work without it).");
    }
  }
  if (backend == Self::EMBREE || backend == Self::CROSS_CHECK)
  {
    rt = itao::CreateEmbreeBackend(threads, error);
    if (!rt)
    {
      vtkErrorWithObjectMacro(self, << "Embree backend unavailable: " << error);
    }
  }
  return backend == Self::OSMESA || backend == Self::EGL ? bool(gl)
    : backend == Self::EMBREE                            ? bool(rt)
                                                         : (gl && rt);
}

} // namespace

//------------------------------------------------------------------------------
// The setters of the clamped options (vtkITAOSetClampMacro): the ranges are
// the option table's.
#define vtkITAODefineClampMacro(name, type, spec)                                                  \
  void vtkInformationAmbientOcclusion::Set##name(type _arg)                                        \
  {                                                                                                \
    const type lo = (spec).MinAs<type>(), hi = (spec).MaxAs<type>();                               \
    if (std::isnan(static_cast<double>(_arg)))                                                     \
    {                                                                                              \
      vtkErrorMacro(<< #name " must be a number in " << lo << ".." << hi                           \
                    << ", got NaN; it stays " << this->name << ".");                               \
      return;                                                                                      \
    }                                                                                              \
    const type _value = _arg < lo ? lo : (_arg > hi ? hi : _arg);                                  \
    if (_value != _arg)                                                                            \
    {                                                                                              \
      vtkWarningMacro(<< #name " " << _arg << " is outside " << lo << ".." << hi                   \
                      << ": clamped to " << _value << ".");                                        \
    }                                                                                              \
    if (this->name != _value)                                                                      \
    {                                                                                              \
      this->name = _value;                                                                         \
      this->Modified();                                                                            \
    }                                                                                              \
  }                                                                                                \
  type vtkInformationAmbientOcclusion::Get##name##MinValue()                                       \
  {                                                                                                \
    return (spec).MinAs<type>();                                                                   \
  }                                                                                                \
  type vtkInformationAmbientOcclusion::Get##name##MaxValue()                                       \
  {                                                                                                \
    return (spec).MaxAs<type>();                                                                   \
  }

namespace
{
namespace opt = itao::options;
/// Whether the filter's enum ends at `last` where the table's choices of `spec` end.
constexpr bool EndsAt(const itao::OptionSpec& spec, int last)
{
  return spec.Type == itao::OptionType::Choice && spec.NumberOfChoices == std::size_t(last) + 1;
}
}

// The filter's enums number the table's choices.
static_assert(EndsAt(opt::Projection, vtkInformationAmbientOcclusion::ORTHOGRAPHIC), "Projection");
static_assert(EndsAt(opt::PixelWeighting, vtkInformationAmbientOcclusion::PIXEL_COUNT), "PixelWeighting");
static_assert(EndsAt(opt::AreaEstimator, vtkInformationAmbientOcclusion::ANALYTIC), "AreaEstimator");
static_assert(EndsAt(opt::ImportanceMode, vtkInformationAmbientOcclusion::CUSTOM), "ImportanceMode");
static_assert(EndsAt(opt::Backend, vtkInformationAmbientOcclusion::EGL), "Backend");
static_assert(EndsAt(opt::TextureMapping, vtkInformationAmbientOcclusion::CUBE_MAP), "TextureMapping");
static_assert(EndsAt(opt::TextureUpAxis, vtkInformationAmbientOcclusion::MINUS_Z), "TextureUpAxis");
static_assert(EndsAt(opt::ShadeColorMap, vtkInformationAmbientOcclusion::GRAYSCALE), "ShadeColorMap");
static_assert(int(itao::ImportanceMode::Custom) == vtkInformationAmbientOcclusion::CUSTOM &&
    int(itao::ImportanceMode::SalientViews) == vtkInformationAmbientOcclusion::SALIENT_VIEWS &&
    int(itao::ImportanceMode::BestViews) == vtkInformationAmbientOcclusion::BEST_VIEWS &&
    int(itao::ImportanceMode::Uniform) == vtkInformationAmbientOcclusion::UNIFORM,
  "the filter's and the engine's importance modes");
static_assert(int(itao::AreaEstimator::Pixels) == vtkInformationAmbientOcclusion::PIXELS &&
    int(itao::AreaEstimator::Analytic) == vtkInformationAmbientOcclusion::ANALYTIC,
  "the filter's and the engine's area estimators");
static_assert(int(itao::Projection::Orthographic) == vtkInformationAmbientOcclusion::ORTHOGRAPHIC,
  "the filter's and the engine's projections");
static_assert(int(itao::TextureMapping::CubeMap) == vtkInformationAmbientOcclusion::CUBE_MAP,
  "the filter's and the engine's texture mappings");
static_assert(int(itao::ColorMap::Grayscale) == vtkInformationAmbientOcclusion::GRAYSCALE &&
    int(itao::ColorMap::Viridis) == vtkInformationAmbientOcclusion::VIRIDIS &&
    int(itao::ColorMap::Inferno) == vtkInformationAmbientOcclusion::INFERNO,
  "the filter's and the engine's colour maps");

vtkITAODefineClampMacro(ViewpointSubdivision, int, opt::ViewpointSubdivision)
vtkITAODefineClampMacro(DistanceFactor, double, opt::DistanceFactor)
vtkITAODefineClampMacro(Projection, int, opt::Projection)
vtkITAODefineClampMacro(Resolution, int, opt::Resolution)
vtkITAODefineClampMacro(PixelWeighting, int, opt::PixelWeighting)
vtkITAODefineClampMacro(AreaEstimator, int, opt::AreaEstimator)
vtkITAODefineClampMacro(ImportanceMode, int, opt::ImportanceMode)
vtkITAODefineClampMacro(NumberOfBestViews, int, opt::NumberOfBestViews)
vtkITAODefineClampMacro(ImportanceFloor, double, opt::ImportanceFloor)
vtkITAODefineClampMacro(ViewSelectionThreshold, double, opt::ViewSelectionThreshold)
vtkITAODefineClampMacro(NormalizationClip, double, opt::NormalizationClip)
vtkITAODefineClampMacro(EntropicIndex, double, opt::EntropicIndex)
vtkITAODefineClampMacro(Backend, int, opt::Backend)
vtkITAODefineClampMacro(NumberOfThreads, int, opt::NumberOfThreads)
vtkITAODefineClampMacro(VisibilityCacheSize, int, opt::VisibilityCacheSize)
vtkITAODefineClampMacro(TextureMapping, int, opt::TextureMapping)
vtkITAODefineClampMacro(TextureUpAxis, int, opt::TextureUpAxis)
vtkITAODefineClampMacro(ClassicAOSamples, int, opt::ClassicAOSamples)
vtkITAODefineClampMacro(ClassicAOMaxDistance, double, opt::ClassicAOMaxDistance)
vtkITAODefineClampMacro(ShadeColorMap, int, opt::ShadeColorMap)

//------------------------------------------------------------------------------
void vtkInformationAmbientOcclusion::SetNumberOfViewpointWeights(int n)
{
  n = std::max(0, n);
  if (static_cast<std::size_t>(n) != this->ViewpointWeights.size())
  {
    this->ViewpointWeights.resize(n, 0.0);
    this->Modified();
  }
}

int vtkInformationAmbientOcclusion::GetNumberOfViewpointWeights() const
{
  return static_cast<int>(this->ViewpointWeights.size());
}

void vtkInformationAmbientOcclusion::SetViewpointWeight(int i, double w)
{
  if (i < 0)
  {
    vtkErrorMacro(<< "SetViewpointWeight: negative index " << i);
    return;
  }
  if (static_cast<std::size_t>(i) >= this->ViewpointWeights.size())
  {
    this->ViewpointWeights.resize(i + 1, 0.0);
  }
  if (!(this->ViewpointWeights[i] == w)) // a NaN is kept, and reported by RequestData
  {
    this->ViewpointWeights[i] = w;
    this->Modified();
  }
}

double vtkInformationAmbientOcclusion::GetViewpointWeight(int i) const
{
  return i >= 0 && static_cast<std::size_t>(i) < this->ViewpointWeights.size()
    ? this->ViewpointWeights[i]
    : 0.0;
}

//------------------------------------------------------------------------------
void vtkInformationAmbientOcclusion::SetViewUp(double x, double y, double z)
{
  const double length = std::sqrt(x * x + y * y + z * z);
  if (!(length > 0.0) || !std::isfinite(length))
  {
    vtkErrorMacro(<< "ViewUp (" << x << ", " << y << ", " << z
                  << ") must be a finite, non-zero direction; it stays (" << this->ViewUp[0]
                  << ", " << this->ViewUp[1] << ", " << this->ViewUp[2] << ").");
    return;
  }
  if (x != this->ViewUp[0] || y != this->ViewUp[1] || z != this->ViewUp[2])
  {
    this->ViewUp[0] = x;
    this->ViewUp[1] = y;
    this->ViewUp[2] = z;
    this->Modified();
  }
}

//------------------------------------------------------------------------------
vtkInformationAmbientOcclusion::vtkInformationAmbientOcclusion()
  : ViewpointSubdivision(opt::ViewpointSubdivision.DefaultAs<int>())
  , DistanceFactor(opt::DistanceFactor.Default)
  , Projection(opt::Projection.DefaultAs<int>())
  , Resolution(opt::Resolution.DefaultAs<int>())
  , PixelWeighting(opt::PixelWeighting.DefaultAs<int>())
  , AreaEstimator(opt::AreaEstimator.DefaultAs<int>())
  , CullBackFaces(opt::CullBackFaces.DefaultAs<bool>())
  , ImportanceMode(opt::ImportanceMode.DefaultAs<int>())
  , NumberOfBestViews(opt::NumberOfBestViews.DefaultAs<int>())
  , ImportanceFloor(opt::ImportanceFloor.Default)
  , ViewSelectionThreshold(opt::ViewSelectionThreshold.Default)
  , NormalizationClip(opt::NormalizationClip.Default)
  , EntropicIndex(opt::EntropicIndex.Default)
  , Backend(opt::Backend.DefaultAs<int>())
  , NumberOfThreads(opt::NumberOfThreads.DefaultAs<int>())
  , VisibilityCacheSize(opt::VisibilityCacheSize.DefaultAs<int>())
  , TextureMapping(opt::TextureMapping.DefaultAs<int>())
  , TextureUpAxis(opt::TextureUpAxis.DefaultAs<int>())
  , ComputeSaliency(opt::ComputeSaliency.DefaultAs<bool>())
  , CustomViewpointPositionsAbsolute(opt::CustomViewpointPositionsAbsolute.DefaultAs<bool>())
  , ComputeClassicAO(opt::ComputeClassicAO.DefaultAs<bool>())
  , ClassicAOSamples(opt::ClassicAOSamples.DefaultAs<int>())
  , ClassicAOMaxDistance(opt::ClassicAOMaxDistance.Default)
  , ShadeColorMap(opt::ShadeColorMap.DefaultAs<int>())
  , UseShadeRange(opt::UseShadeRange.DefaultAs<bool>())
  , VisibilityReuseMemory(opt::VisibilityReuseMemory.DefaultAs<int>())
  , Preview(opt::Preview.DefaultAs<bool>())
  , KeptVisibility(std::make_unique<itao::VisibilityCache>())
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(2);
  this->KeptVisibility->SetMemoryLimit(static_cast<std::size_t>(this->VisibilityReuseMemory) << 20);
}

//------------------------------------------------------------------------------
void vtkInformationAmbientOcclusion::SetVisibilityReuseMemory(int mib)
{
  mib = std::max(this->GetVisibilityReuseMemoryMinValue(),
    std::min(mib, this->GetVisibilityReuseMemoryMaxValue()));
  if (mib != this->VisibilityReuseMemory)
  {
    this->VisibilityReuseMemory = mib;
    this->KeptVisibility->SetMemoryLimit(static_cast<std::size_t>(mib) << 20);
    this->Modified();
  }
}

int vtkInformationAmbientOcclusion::GetVisibilityReuseMemoryMinValue()
{
  return opt::VisibilityReuseMemory.MinAs<int>();
}

int vtkInformationAmbientOcclusion::GetVisibilityReuseMemoryMaxValue()
{
  return opt::VisibilityReuseMemory.MaxAs<int>();
}

//------------------------------------------------------------------------------
void vtkInformationAmbientOcclusion::ReleaseVisibility()
{
  // (not Modified: the output stays what it is)
  this->KeptVisibility->Release();
}

//------------------------------------------------------------------------------
double vtkInformationAmbientOcclusion::GetVisibilityReuseBytes() const
{
  return static_cast<double>(this->KeptVisibility->GetMemoryBytes());
}

vtkInformationAmbientOcclusion::~vtkInformationAmbientOcclusion() = default;

//------------------------------------------------------------------------------
const char* vtkInformationAmbientOcclusion::GetBackendName(int backend)
{
  const char* name = opt::Backend.ChoiceName(backend);
  return name ? name : "Unknown";
}

//------------------------------------------------------------------------------
int vtkInformationAmbientOcclusion::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    // Any data set (its outer surface is extracted) or composite of them.
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
    info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
    return 1;
  }
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    return 1;
  }
  return 0;
}

//------------------------------------------------------------------------------
int vtkInformationAmbientOcclusion::FillOutputPortInformation(int port, vtkInformation* info)
{
  // Port 0 is polydata or a composite of the input's type (RequestDataObject).
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 0 ? "vtkDataObject" : "vtkPolyData");
  return 1;
}

//------------------------------------------------------------------------------
vtkTypeBool vtkInformationAmbientOcclusion::ProcessRequest(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_DATA_OBJECT()))
  {
    return this->RequestDataObject(request, inputVector, outputVector);
  }
  return this->Superclass::ProcessRequest(request, inputVector, outputVector);
}

//------------------------------------------------------------------------------
int vtkInformationAmbientOcclusion::RequestDataObject(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkDataObject* output = outInfo->Get(vtkDataObject::DATA_OBJECT());
  if (vtkCompositeDataSet::SafeDownCast(input))
  {
    if (!output || !output->IsA(input->GetClassName()))
    {
      vtkSmartPointer<vtkDataObject> o;
      o.TakeReference(input->NewInstance());
      outInfo->Set(vtkDataObject::DATA_OBJECT(), o);
    }
  }
  else if (!vtkPolyData::SafeDownCast(output))
  {
    vtkNew<vtkPolyData> o;
    outInfo->Set(vtkDataObject::DATA_OBJECT(), o);
  }
  // Port 1 (the viewpoint sphere) is always polydata.
  vtkInformation* sphereInfo = outputVector->GetInformationObject(1);
  if (!vtkPolyData::SafeDownCast(sphereInfo->Get(vtkDataObject::DATA_OBJECT())))
  {
    vtkNew<vtkPolyData> o;
    sphereInfo->Set(vtkDataObject::DATA_OBJECT(), o);
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkInformationAmbientOcclusion::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  const auto executeStart = std::chrono::steady_clock::now();
  this->SetupTime = this->VisibilityTime = this->ChannelTime = this->ExecuteTime = 0.0;
  this->VisibilityReused = false;
  struct ExecuteTimer
  {
    vtkInformationAmbientOcclusion* Self;
    std::chrono::steady_clock::time_point Start;
    ~ExecuteTimer()
    {
      this->Self->ExecuteTime =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - this->Start).count();
    }
  } executeTimer{ this, executeStart };
  vtkDataObject* inputObject = vtkDataObject::GetData(inputVector[0], 0);
  vtkDataObject* outputObject = vtkDataObject::GetData(outputVector, 0);
  vtkPolyData* sphere = vtkPolyData::GetData(outputVector, 1);
  if (!inputObject || !outputObject || !sphere)
  {
    vtkErrorMacro("Missing input or output.");
    return 0;
  }
  sphere->Initialize();

  // The blocks of the scene (the input, or the leaves of a composite), data
  // sets other than polydata replaced by their outer surface.
  std::vector<Block> blocks;
  if (!CollectBlocks(this, inputObject, outputObject, blocks))
  {
    return 0;
  }
  vtkCompositeDataSet* outputComposite = vtkCompositeDataSet::SafeDownCast(outputObject);

  // Scene-wide cell and point numbering: block after block.
  vtkIdType nc = 0, np = 0, skippedCells = 0, invalidCells = 0, surfaceCells = 0;
  for (Block& b : blocks)
  {
    b.CellOffset = nc;
    b.PointOffset = np;
    nc += b.Input->GetNumberOfCells();
    np += b.Input->GetNumberOfPoints();
    Triangulate(b.Input, b.Surface);
    skippedCells += b.Surface.SkippedCells;
    invalidCells += b.Surface.InvalidCells;
    surfaceCells += b.Surface.SurfaceCells;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();

  // Arrays sized to the input, filled as "never seen"; overwritten below.
  std::vector<double> pmi(nc, nan), gpmi(nc, nan), visibleArea(nc, 0.0);
  std::vector<float> ao(nc, 0.0f);
  std::vector<double> classicAO; // ComputeClassicAO: one per cell when computed
  itao::Result result;
  bool computed = false;
  std::vector<std::pair<const char*, double>> crossCheckFields;

  if (skippedCells > 0)
  {
    vtkWarningMacro(<< skippedCells
                    << " cell(s) with a non-finite coordinate were skipped (they get NaN PMI).");
  }
  if (invalidCells > 0)
  {
    vtkWarningMacro(<< invalidCells
                    << " cell(s) with a point id out of range were skipped (they get NaN PMI).");
  }
  if ((nc > 0 || np > 0) && surfaceCells == 0)
  {
    vtkWarningMacro("The input has no polygons: nothing to occlude.");
  }
  if (static_cast<unsigned long long>(nc) > 0xFFFFFFFEull ||
    static_cast<unsigned long long>(np) > 0xFFFFFFFFull)
  {
    vtkErrorMacro("More than 2^32 - 2 cells or 2^32 points are not supported.");
    return 1;
  }

  // The scene as flat arrays: this rank's blocks, block after block.
  // (The blocks' points and triangles are not needed after this.)
  FlatScene scene;
  scene.NumberOfCells = nc;
  if (blocks.size() == 1 && blocks[0].PointOffset == 0 && blocks[0].CellOffset == 0)
  {
    scene.Points = std::move(blocks[0].Surface.Points);
    scene.Tris = std::move(blocks[0].Surface.Tris);
    scene.TriCell.assign(blocks[0].Surface.TriCell.begin(), blocks[0].Surface.TriCell.end());
  }
  else
  {
    std::size_t points = 0, triangles = 0;
    for (const Block& b : blocks)
    {
      points += b.Surface.Points.size();
      triangles += b.Surface.TriCell.size();
    }
    scene.Points.reserve(points);
    scene.Tris.reserve(3 * triangles);
    scene.TriCell.reserve(triangles);
    for (Block& b : blocks)
    {
      scene.Points.insert(scene.Points.end(), b.Surface.Points.begin(), b.Surface.Points.end());
      for (vtkIdType id : b.Surface.Tris)
      {
        scene.Tris.push_back(id + b.PointOffset);
      }
      for (uint32_t cell : b.Surface.TriCell)
      {
        scene.TriCell.push_back(cell + b.CellOffset);
      }
      std::vector<double>().swap(b.Surface.Points);
      std::vector<vtkIdType>().swap(b.Surface.Tris);
    }
  }

  // Parallel ParaView (pvbatch or pvserver under MPI): visibility needs the
  // whole surface on every rank. Gather every rank's triangles (rank after
  // rank: the same scene and cell numbering everywhere), split the viewpoints
  // across the ranks and combine the sums with all-reduces; each rank outputs
  // its own cells.
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const int ranks = controller ? controller->GetNumberOfProcesses() : 1;
  const int rank = controller ? controller->GetLocalProcessId() : 0;
  if (ranks > 1)
  {
    FlatScene all;
    std::vector<vtkIdType> pointCounts, triCounts, cellCounts(ranks);
    GatherV(controller, scene.Points, all.Points, &pointCounts);
    GatherV(controller, scene.Tris, all.Tris, &triCounts);
    GatherV(controller, scene.TriCell, all.TriCell);
    controller->AllGather(&nc, cellCounts.data(), 1);
    vtkIdType pointOffset = 0, cellOffset = 0, tri = 0;
    for (int r = 0; r < ranks; ++r)
    {
      const vtkIdType nt = triCounts[r] / 3;
      for (vtkIdType k = 3 * tri; k < 3 * (tri + nt); ++k)
      {
        all.Tris[k] += pointOffset;
      }
      for (vtkIdType k = tri; k < tri + nt; ++k)
      {
        all.TriCell[k] += cellOffset;
      }
      if (r == rank)
      {
        all.LocalCellOffset = cellOffset;
      }
      pointOffset += pointCounts[r] / 3;
      cellOffset += cellCounts[r];
      tri += nt;
    }
    all.NumberOfCells = cellOffset;
    scene = std::move(all);
    if (static_cast<unsigned long long>(scene.NumberOfCells) > 0xFFFFFFFEull ||
      scene.Points.size() / 3 > 0xFFFFFFFFull)
    {
      vtkErrorMacro("More than 2^32 - 2 cells or 2^32 points are not supported.");
      return 1;
    }
  }

  std::size_t numberOfTriangles = scene.TriCell.size();
  if (surfaceCells > 0 && numberOfTriangles == 0)
  {
    vtkWarningMacro("Every polygon has zero area (collinear or coincident points, or coordinates "
                    "too large for an area): nothing to occlude.");
  }
  double centre[3] = { 0, 0, 0 }, radius = 1.0;
  if (numberOfTriangles > 0 && !BoundingSphere(scene.Points, scene.Tris, centre, radius))
  {
    vtkWarningMacro("The polygons have no extent (all points coincide): nothing to occlude.");
    numberOfTriangles = 0;
  }

  if (numberOfTriangles > 0)
  {
    itao::SurfaceInput in;
    in.NumberOfCells = static_cast<std::size_t>(scene.NumberOfCells);
    // Normalise in double (bounding sphere -> unit sphere), then store floats,
    // so that huge offsets and scales keep full float precision.
    in.Triangles.Points.resize(scene.Points.size());
    const double* xyz = scene.Points.data();
    float* normalised = in.Triangles.Points.data();
    for (std::size_t p = 0; p + 2 < scene.Points.size(); p += 3)
    {
      for (int k = 0; k < 3; ++k)
      {
        const double t = (xyz[p + k] - centre[k]) / radius;
        normalised[p + k] = std::isfinite(t) ? static_cast<float>(t) : 0.0f;
      }
    }
    in.Triangles.Triangles.assign(scene.Tris.begin(), scene.Tris.end());
    in.TriangleCell.assign(scene.TriCell.begin(), scene.TriCell.end());

    itao::Options opt;
    opt.ViewpointSubdivision = this->ViewpointSubdivision;
    opt.DistanceFactor = this->DistanceFactor;
    opt.Proj = this->Projection == ORTHOGRAPHIC ? itao::Projection::Orthographic
                                                : itao::Projection::Perspective;
    opt.Resolution = this->Resolution;
    opt.SolidAngleWeighting = this->PixelWeighting == SOLID_ANGLE;
    opt.Estimator =
      this->AreaEstimator == PIXELS ? itao::AreaEstimator::Pixels : itao::AreaEstimator::Analytic;
    opt.CullBackFaces = this->CullBackFaces;
    opt.Importance = static_cast<itao::ImportanceMode>(this->ImportanceMode);
    if (this->Preview)
    {
      ApplyPreview(opt);
    }
    opt.NumberOfBestViews = this->NumberOfBestViews;
    opt.ImportanceFloor = this->ImportanceFloor;
    opt.ViewSelectionThreshold = this->ViewSelectionThreshold;
    opt.ComputeSaliency = this->ComputeSaliency;
    if (this->ImportanceMode == CUSTOM)
    {
      vtkPointSet* custom = inputVector[1]->GetNumberOfInformationObjects() > 0
        ? vtkPointSet::GetData(inputVector[1], 0)
        : nullptr;
      std::string why;
      if (custom)
      {
        if (!CustomWeightsFromPoints(custom, centre, this->CustomViewpointPositionsAbsolute,
              opt.ViewpointSubdivision, opt.CustomWeights, why))
        {
          vtkErrorMacro(<< why);
          return 1;
        }
      }
      else if (this->ViewpointWeights.empty())
      {
        vtkErrorMacro("ImportanceMode is Custom but there are no weights: connect points with an "
                      "'Importance' array to input port 1, or set ViewpointWeights.");
        return 1;
      }
      else
      {
        opt.CustomWeights = this->ViewpointWeights;
      }
    }
    opt.NormalizationClip = this->NormalizationClip;
    opt.EntropicIndex = this->EntropicIndex;
    opt.CacheLimitBytes = static_cast<std::size_t>(this->VisibilityCacheSize) << 20;
    if (ranks > 1)
    {
      opt.ProcessIndex = rank;
      opt.NumberOfProcesses = ranks;
      opt.SumAcrossProcesses = [controller](double* data, std::size_t n) {
        std::vector<double> mine(data, data + n);
        controller->AllReduce(mine.data(), data, static_cast<vtkIdType>(n), vtkCommunicator::SUM_OP);
      };
    }
    vtkPointSet* viewpointInput = inputVector[1]->GetNumberOfInformationObjects() > 0
      ? vtkPointSet::GetData(inputVector[1], 0)
      : nullptr;
    vtkDataArray* viewpointColor =
      viewpointInput ? viewpointInput->GetPointData()->GetArray("Color") : nullptr;
    if (viewpointColor)
    {
      // Colour AO: c(v) from the colours of the viewpoint input's points.
      if (!this->ColorTextureFileName.empty())
      {
        vtkWarningMacro(<< "ColorTextureFileName " << this->ColorTextureFileName
                        << " is not used: the viewpoint input's point array 'Color' gives the "
                           "viewpoint colours.");
      }
      std::string why;
      if (!ViewColorsFromInput(viewpointInput, viewpointColor, centre,
            this->CustomViewpointPositionsAbsolute, opt.ViewpointSubdivision, opt.ViewColors,
            why))
      {
        vtkErrorMacro(<< "The viewpoint input's point array 'Color' (port 1): " << why
                      << " (no colour AO; the other arrays are computed).");
        opt.ViewColors.clear();
      }
    }
    else if (!this->ColorTextureFileName.empty())
    {
      // Colour AO: c(v) from the texture at every viewpoint direction.
      itao::EnvironmentTexture texture;
      std::string textureError;
      if (WithoutBadAlloc("loading the texture", textureError, [&] {
            return texture.Load(this->ColorTextureFileName,
              static_cast<itao::TextureMapping>(this->TextureMapping), this->TextureUpAxis,
              textureError);
          }))
      {
        std::vector<double> dirs;
        std::vector<uint32_t> sphereTris;
        itao::MakeIcosphere(opt.ViewpointSubdivision, dirs, sphereTris);
        opt.ViewColors = texture.SampleDirections(dirs);
      }
      else
      {
        vtkErrorMacro(<< "ColorTextureFileName: " << textureError
                      << " (no colour AO; the other arrays are computed).");
      }
    }

    std::string error;
    std::unique_ptr<itao::VisibilityBackend> gl, rt;
    // The visibility of the last execution, when it is this one's, needs no backend.
    const bool keeps = this->Backend != CROSS_CHECK && this->VisibilityReuseMemory > 0;
    const std::string backendName = GetBackendName(this->Backend);
    if (!keeps)
    {
      this->KeptVisibility->Release();
    }
    if (!(keeps && this->KeptVisibility->Holds(in, opt, backendName)) &&
      !CreateBackends(this, this->Backend, this->NumberOfThreads, gl, rt))
    {
      // The geometry passes through without AO arrays: nothing silently wrong.
      return 1;
    }
    itao::VisibilityBackend* primary = gl ? gl.get() : rt.get();
    itao::VisibilityBackend* secondary = (gl && rt) ? rt.get() : nullptr;
    itao::Result second;
    itao::CrossCheckStats stats;
    bool aborted = false;
    auto progress = [this, ranks](double p) {
      this->UpdateProgress(p);
      // Under MPI every rank must reach every all-reduce: no abort mid-run.
      return ranks > 1 || !this->CheckAbort();
    };
    const bool ran = WithoutBadAlloc("The visibility and information computation", error, [&] {
      return keeps
        ? itao::RunAmbientOcclusion(
            in, opt, backendName, primary, *this->KeptVisibility, progress, result, aborted, error)
        : itao::RunAmbientOcclusion(in, opt, primary, secondary, progress, result,
            secondary ? &second : nullptr, secondary ? &stats : nullptr, aborted, error);
    });
    this->VisibilityReused = ran && result.VisibilityReused;
    if (!ran)
    {
      if (aborted)
      {
        outputObject->Initialize();
        return 1;
      }
      vtkErrorMacro(<< error);
      return 1;
    }
    computed = true;
    if (std::none_of(result.VisibleArea.begin(), result.VisibleArea.end(),
          [](double a) { return a > 0.0; }))
    {
      vtkWarningMacro("No viewpoint sees any cell of the mesh: PMI is NaN everywhere.");
    }
    this->SetupTime = result.SetupSeconds;
    this->VisibilityTime = result.VisibilitySeconds;
    this->ChannelTime = result.ChannelSeconds;
    pmi = result.PMI;
    gpmi = result.GeneralizedPMI;
    visibleArea = result.VisibleArea;
    ao = result.AmbientOcclusion;
    if (this->ComputeClassicAO)
    {
      // Classic AO baseline on the normalised scene (bounding radius 1).
      itao::ClassicAOOptions classic;
      classic.Samples = this->ClassicAOSamples;
      classic.MaxDistance = this->ClassicAOMaxDistance / radius;
      classic.NumberOfThreads = this->NumberOfThreads;
      std::string classicError;
      if (!WithoutBadAlloc("ClassicAO", classicError, [&] {
            return itao::ComputeClassicAO(in.Triangles, in.TriangleCell, in.NumberOfCells,
              classic, classicAO, classicError, [this](double) { return !this->CheckAbort(); });
          }))
      {
        classicAO.clear();
        if (this->CheckAbort())
        {
          outputObject->Initialize();
          return 1;
        }
        vtkErrorMacro(<< classicError << " (no ClassicAO; the other arrays are computed).");
      }
    }

    if (ranks > 1)
    {
      // This rank's cells of the scene-wide arrays.
      const vtkIdType off = scene.LocalCellOffset;
      pmi = Slice(pmi, off, nc);
      gpmi = Slice(gpmi, off, nc);
      visibleArea = Slice(visibleArea, off, nc);
      ao = Slice(ao, off, nc);
      if (!classicAO.empty())
      {
        classicAO = Slice(classicAO, off, nc);
      }
      if (!result.Saliency.empty())
      {
        result.Saliency = Slice(result.Saliency, off, nc);
      }
      if (!result.ColorAmbientOcclusion.empty())
      {
        result.ColorAmbientOcclusion = Slice(result.ColorAmbientOcclusion, 3 * off, 3 * nc);
        result.ColorInformation = Slice(result.ColorInformation, 3 * off, 3 * nc);
      }
    }

    if (secondary)
    {
      crossCheckFields = { { "CrossCheckPixelAgreement", stats.PixelAgreement },
        { "CrossCheckMaxPMIDifference", stats.MaxPMIDifference },
        { "CrossCheckPMICorrelation", stats.PMICorrelation } };
      if (stats.PixelAgreement < 0.99)
      {
        vtkWarningMacro(<< "OSMesa and Embree agree on only " << 100.0 * stats.PixelAgreement
                        << "% of the covered pixels (expected >= 99%).");
      }
    }
  }

  // The scene's field data, on every block (and on a composite output itself).
  auto addFields = [&](vtkFieldData* fd) {
    for (const auto& f : crossCheckFields)
    {
      AddScalarField<vtkDoubleArray>(fd, f.first, f.second);
    }
    AddScalarField<vtkDoubleArray>(fd, "MutualInformation", computed ? result.MutualInformation : 0.0);
    AddScalarField<vtkIntArray>(fd, "BestViewpoint", computed ? result.BestViewpoint : -1);
    AddScalarField<vtkIntArray>(fd, "PictureViewpoint",
      computed ? itao::PictureViewpoint(result.ViewDirections, result.VMI, this->ViewUp) : -1);
    vtkNew<vtkDoubleArray> up;
    up->SetName("ViewUp");
    up->SetNumberOfComponents(3);
    up->InsertNextTuple(this->ViewUp);
    fd->AddArray(up);
    if (this->EntropicIndex != 1.0)
    {
      AddScalarField<vtkDoubleArray>(
        fd, "GeneralizedMutualInformation", computed ? result.GeneralizedMutualInformation : 0.0);
    }
    // What the execution cost (its time up to these arrays) and what it keeps.
    AddScalarField<vtkDoubleArray>(fd, "ExecutionSeconds",
      std::chrono::duration<double>(std::chrono::steady_clock::now() - executeStart).count());
    AddScalarField<vtkIntArray>(fd, "VisibilityReused", this->VisibilityReused ? 1 : 0);
    AddScalarField<vtkDoubleArray>(fd, "VisibilityCacheBytes", this->GetVisibilityReuseBytes());
    AddScalarField<vtkIntArray>(fd, "Preview", this->Preview ? 1 : 0);
    vtkNew<vtkStringArray> backendName;
    backendName->SetName("Backend");
    backendName->InsertNextValue(GetBackendName(this->Backend));
    fd->AddArray(backendName);
  };
  if (outputComposite)
  {
    addFields(outputComposite->GetFieldData());
  }
  // Port 0: cell and point arrays, always sized to each block's input.
  for (const Block& b : blocks)
  {
    vtkPolyData* output = b.Output;
    const vtkIdType bnc = b.Input->GetNumberOfCells();
    const std::vector<double> bpmi = Slice(pmi, b.CellOffset, bnc);
    const std::vector<float> bao = Slice(ao, b.CellOffset, bnc);
    vtkCellData* cd = output->GetCellData();
    cd->AddArray(MakeArray<vtkDoubleArray>("PMI", bpmi));
    cd->AddArray(MakeArray<vtkFloatArray>("InformationAO", bao));
    cd->AddArray(MakeArray<vtkDoubleArray>("VisibleArea", Slice(visibleArea, b.CellOffset, bnc)));
    if (this->EntropicIndex != 1.0)
    {
      cd->AddArray(MakeArray<vtkDoubleArray>("GeneralizedPMI", Slice(gpmi, b.CellOffset, bnc)));
    }
    std::vector<double> aoCell(bao.begin(), bao.end());
    for (std::size_t i = 0; i < aoCell.size(); ++i)
    {
      if (!std::isfinite(bpmi[i]))
      {
        aoCell[i] = nan; // excluded from the point average
      }
    }
    const std::vector<double> pointPMI = CellToPoint(b.Input, bpmi, b.Surface);
    std::vector<double> pointAO = CellToPoint(b.Input, aoCell, b.Surface);
    std::vector<float> pointAOf(pointAO.size());
    for (std::size_t i = 0; i < pointAO.size(); ++i)
    {
      pointAOf[i] = std::isfinite(pointAO[i]) ? static_cast<float>(pointAO[i]) : 0.0f;
    }
    vtkPointData* pdOut = output->GetPointData();
    pdOut->AddArray(MakeArray<vtkDoubleArray>("PMI", pointPMI));
    pdOut->AddArray(MakeArray<vtkFloatArray>("InformationAO", pointAOf));
    pdOut->SetActiveScalars("InformationAO");
    if (computed && result.Saliency.size() == static_cast<std::size_t>(nc))
    {
      const std::vector<double> saliency = Slice(result.Saliency, b.CellOffset, bnc);
      cd->AddArray(MakeArray<vtkDoubleArray>("Saliency", saliency));
      pdOut->AddArray(MakeArray<vtkDoubleArray>(
        "Saliency", CellToPoint(b.Input, saliency, b.Surface)));
    }
    if (classicAO.size() == static_cast<std::size_t>(nc))
    {
      const std::vector<double> cellClassic = Slice(classicAO, b.CellOffset, bnc);
      const std::vector<double> pointClassic = CellToPoint(b.Input, cellClassic, b.Surface);
      cd->AddArray(MakeArray<vtkFloatArray>(
        "ClassicAO", std::vector<float>(cellClassic.begin(), cellClassic.end())));
      pdOut->AddArray(MakeArray<vtkFloatArray>(
        "ClassicAO", std::vector<float>(pointClassic.begin(), pointClassic.end())));
    }
    if (computed && !result.ColorAmbientOcclusion.empty())
    {
      // Colour AO: cell arrays, then the area-weighted point average per channel.
      const std::size_t n = static_cast<std::size_t>(bnc);
      const std::size_t first = 3 * static_cast<std::size_t>(b.CellOffset);
      const std::vector<float> cellColor(result.ColorAmbientOcclusion.begin() + first,
        result.ColorAmbientOcclusion.begin() + first + 3 * n);
      std::vector<std::vector<double>> channel(3, std::vector<double>(n, nan));
      for (std::size_t i = 0; i < n; ++i)
      {
        for (int k = 0; k < 3; ++k)
        {
          if (std::isfinite(result.ColorInformation[first + 3 * i + k]))
          {
            channel[k][i] = cellColor[3 * i + k];
          }
        }
      }
      std::vector<float> pointColor(3 * static_cast<std::size_t>(b.Input->GetNumberOfPoints()), 0.0f);
      for (int k = 0; k < 3; ++k)
      {
        const std::vector<double> pv = CellToPoint(b.Input, channel[k], b.Surface);
        for (std::size_t p = 0; p < pv.size(); ++p)
        {
          pointColor[3 * p + k] = std::isfinite(pv[p]) ? static_cast<float>(pv[p]) : 0.0f;
        }
      }
      auto addColor = [](vtkDataSetAttributes* attributes, const std::vector<float>& rgb) {
        vtkNew<vtkFloatArray> f;
        f->SetName("ColorAOFloat");
        f->SetNumberOfComponents(3);
        f->SetNumberOfTuples(static_cast<vtkIdType>(rgb.size() / 3));
        vtkNew<vtkUnsignedCharArray> u;
        u->SetName("ColorAO");
        u->SetNumberOfComponents(3);
        u->SetNumberOfTuples(static_cast<vtkIdType>(rgb.size() / 3));
        for (std::size_t i = 0; i < rgb.size(); ++i)
        {
          const float c = std::min(std::max(rgb[i], 0.0f), 1.0f);
          f->SetValue(static_cast<vtkIdType>(i), c);
          u->SetValue(static_cast<vtkIdType>(i), static_cast<unsigned char>(std::lround(c * 255.0f)));
        }
        attributes->AddArray(u);
        attributes->AddArray(f);
      };
      addColor(cd, cellColor);
      addColor(pdOut, pointColor);
      vtkNew<vtkDoubleArray> colorPMI;
      colorPMI->SetName("ColorPMI");
      colorPMI->SetNumberOfComponents(3);
      colorPMI->SetNumberOfTuples(bnc);
      for (std::size_t i = 0; i < 3 * n; ++i)
      {
        colorPMI->SetValue(static_cast<vtkIdType>(i), result.ColorInformation[first + i]);
      }
      cd->AddArray(colorPMI);
    }
    addFields(output->GetFieldData());
  }

  if (computed)
  {
    // Shading by the AO: ShadedScalar, ShadedTexture (after the point InformationAO).
    ShadingWriter shading(this, blocks);
    shading.AddShadedScalar(this->GetInputArrayInformation(0));
    shading.AddShadedTexture(this->ModelTextureFileName);
  }

  // Port 1: the viewpoint sphere at the camera positions.
  if (computed)
  {
    const std::size_t nv = result.ViewDirections.size() / 3;
    vtkNew<vtkPoints> vp;
    vp->SetDataTypeToDouble();
    vp->SetNumberOfPoints(static_cast<vtkIdType>(nv));
    const double d = this->DistanceFactor * radius;
    for (std::size_t v = 0; v < nv; ++v)
    {
      vp->SetPoint(static_cast<vtkIdType>(v), centre[0] + d * result.ViewDirections[3 * v],
        centre[1] + d * result.ViewDirections[3 * v + 1],
        centre[2] + d * result.ViewDirections[3 * v + 2]);
    }
    vtkNew<vtkCellArray> tris;
    for (std::size_t t = 0; t + 2 < result.ViewTriangles.size(); t += 3)
    {
      const vtkIdType ids[3] = { result.ViewTriangles[t], result.ViewTriangles[t + 1],
        result.ViewTriangles[t + 2] };
      tris->InsertNextCell(3, ids);
    }
    sphere->SetPoints(vp);
    sphere->SetPolys(tris);
    vtkPointData* spd = sphere->GetPointData();
    spd->AddArray(MakeArray<vtkDoubleArray>("VMI", result.VMI));
    spd->AddArray(MakeArray<vtkDoubleArray>("ViewpointProbability", result.ViewProbability));
    spd->AddArray(MakeArray<vtkDoubleArray>("ViewpointEntropy", result.ViewEntropy));
    spd->AddArray(MakeArray<vtkDoubleArray>("ProjectedArea", result.ProjectedArea));
    spd->AddArray(MakeArray<vtkDoubleArray>("Importance", result.ViewProbability));
    spd->AddArray(MakeArray<vtkIntArray>("BestViewRank", result.BestViewRank));
    if (this->EntropicIndex != 1.0)
    {
      spd->AddArray(MakeArray<vtkDoubleArray>("GeneralizedVMI", result.GeneralizedVMI));
    }
    if (!result.ViewColors.empty())
    {
      vtkNew<vtkDoubleArray> color;
      color->SetName("Color");
      color->SetNumberOfComponents(3);
      color->SetNumberOfTuples(static_cast<vtkIdType>(nv));
      for (std::size_t i = 0; i < result.ViewColors.size(); ++i)
      {
        color->SetValue(static_cast<vtkIdType>(i), result.ViewColors[i]);
      }
      spd->AddArray(color);
    }
    spd->SetActiveScalars("VMI");
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkInformationAmbientOcclusion::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ViewpointSubdivision: " << this->ViewpointSubdivision << "\n";
  os << indent << "DistanceFactor: " << this->DistanceFactor << "\n";
  os << indent << "Projection: " << opt::Projection.ChoiceName(this->Projection) << "\n";
  os << indent << "Resolution: " << this->Resolution << "\n";
  os << indent << "PixelWeighting: " << opt::PixelWeighting.ChoiceName(this->PixelWeighting)
     << "\n";
  os << indent << "AreaEstimator: " << opt::AreaEstimator.ChoiceName(this->AreaEstimator) << "\n";
  os << indent << "CullBackFaces: " << (this->CullBackFaces ? "On" : "Off") << "\n";
  os << indent << "ImportanceMode: " << this->ImportanceMode << "\n";
  os << indent << "NumberOfBestViews: " << this->NumberOfBestViews << "\n";
  os << indent << "ImportanceFloor: " << this->ImportanceFloor << "\n";
  os << indent << "ViewSelectionThreshold: " << this->ViewSelectionThreshold << "\n";
  os << indent << "NormalizationClip: " << this->NormalizationClip << "\n";
  os << indent << "EntropicIndex: " << this->EntropicIndex << "\n";
  os << indent << "Backend: " << GetBackendName(this->Backend) << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "VisibilityCacheSize: " << this->VisibilityCacheSize << " MiB\n";
  os << indent << "VisibilityReuseMemory: " << this->VisibilityReuseMemory << " MiB\n";
  os << indent << "Preview: " << (this->Preview ? "On" : "Off") << "\n";
  os << indent << "SetupTime: " << this->SetupTime << " s\n";
  os << indent << "VisibilityTime: " << this->VisibilityTime << " s\n";
  os << indent << "ChannelTime: " << this->ChannelTime << " s\n";
  os << indent << "ExecuteTime: " << this->ExecuteTime << " s\n";
  os << indent << "ColorTextureFileName: "
     << (this->ColorTextureFileName.empty() ? "(none)" : this->ColorTextureFileName) << "\n";
  os << indent << "TextureMapping: " << opt::TextureMapping.ChoiceName(this->TextureMapping)
     << "\n";
  os << indent << "TextureUpAxis: " << opt::TextureUpAxis.ChoiceName(this->TextureUpAxis) << "\n";
  os << indent << "ComputeSaliency: " << (this->ComputeSaliency ? "On" : "Off") << "\n";
  os << indent << "CustomViewpointPositionsAbsolute: "
     << (this->CustomViewpointPositionsAbsolute ? "On" : "Off") << "\n";
  os << indent << "ComputeClassicAO: " << (this->ComputeClassicAO ? "On" : "Off") << "\n";
  os << indent << "ClassicAOSamples: " << this->ClassicAOSamples << "\n";
  os << indent << "ClassicAOMaxDistance: " << this->ClassicAOMaxDistance
     << (this->ClassicAOMaxDistance > 0.0 ? "\n" : " (infinite)\n");
  os << indent << "ViewUp: (" << this->ViewUp[0] << ", " << this->ViewUp[1] << ", "
     << this->ViewUp[2] << ")\n";
  vtkInformation* shade = this->GetInputArrayInformation(0);
  const std::string shadeArray = shade && shade->Has(vtkDataObject::FIELD_NAME())
    ? shade->Get(vtkDataObject::FIELD_NAME())
    : "";
  os << indent << "ShadeArray: "
     << (shadeArray.empty() || shadeArray == "None" ? "(none)" : shadeArray) << "\n";
  os << indent << "ShadeColorMap: " << opt::ShadeColorMap.ChoiceName(this->ShadeColorMap) << "\n";
  os << indent << "UseShadeRange: " << (this->UseShadeRange ? "On" : "Off") << "\n";
  os << indent << "ShadeRange: (" << this->ShadeRange[0] << ", " << this->ShadeRange[1] << ")\n";
  os << indent << "ModelTextureFileName: "
     << (this->ModelTextureFileName.empty() ? "(none)" : this->ModelTextureFileName) << "\n";
  os << indent << "ViewpointWeights: " << this->ViewpointWeights.size() << " value(s)";
  for (std::size_t i = 0; i < this->ViewpointWeights.size() && i < 8; ++i)
  {
    os << (i ? ", " : ": ") << this->ViewpointWeights[i];
  }
  os << (this->ViewpointWeights.size() > 8 ? ", ...\n" : "\n");
}
