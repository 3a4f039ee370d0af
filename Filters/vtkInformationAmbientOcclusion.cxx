// SPDX-License-Identifier: BSD-3-Clause
#include "vtkInformationAmbientOcclusion.h"

#include "itaoCellArrays.h"

#include "itaoBackendFactory.h"
#include "itaoCompute.h"
#include "itaoEngine.h"
#include "itaoImportance.h"
#include "itaoParallel.h"
#include "itaoPointValues.h"
#include "itaoSceneNormalization.h"
#include "itaoShading.h"
#include "itaoStrip.h"
#include "itaoTexture.h"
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
#include <future>
#include <limits>
#include <memory>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkInformationAmbientOcclusion);

namespace
{

//------------------------------------------------------------------------------
// The filter's enum properties as the core's enums.

itao::Projection ToProjection(int projection)
{
  switch (projection)
  {
    case vtkInformationAmbientOcclusion::ORTHOGRAPHIC:
      return itao::Projection::Orthographic;
    case vtkInformationAmbientOcclusion::PERSPECTIVE:
    default:
      return itao::Projection::Perspective;
  }
}

itao::AreaEstimator ToAreaEstimator(int estimator)
{
  switch (estimator)
  {
    case vtkInformationAmbientOcclusion::PIXELS:
      return itao::AreaEstimator::Pixels;
    case vtkInformationAmbientOcclusion::ANALYTIC:
    default:
      return itao::AreaEstimator::Analytic;
  }
}

itao::ImportanceMode ToImportanceMode(int mode)
{
  switch (mode)
  {
    case vtkInformationAmbientOcclusion::UNIFORM:
      return itao::ImportanceMode::Uniform;
    case vtkInformationAmbientOcclusion::BEST_VIEWS:
      return itao::ImportanceMode::BestViews;
    case vtkInformationAmbientOcclusion::SALIENT_VIEWS:
      return itao::ImportanceMode::SalientViews;
    case vtkInformationAmbientOcclusion::CUSTOM:
      return itao::ImportanceMode::Custom;
    case vtkInformationAmbientOcclusion::PROJECTED_AREA:
    default:
      return itao::ImportanceMode::ProjectedArea;
  }
}

itao::TextureMapping ToTextureMapping(int mapping)
{
  switch (mapping)
  {
    case vtkInformationAmbientOcclusion::CUBE_MAP:
      return itao::TextureMapping::CubeMap;
    case vtkInformationAmbientOcclusion::EQUIRECTANGULAR:
    default:
      return itao::TextureMapping::Equirectangular;
  }
}

itao::ColorMap ToColorMap(int map)
{
  switch (map)
  {
    case vtkInformationAmbientOcclusion::VIRIDIS:
      return itao::ColorMap::Viridis;
    case vtkInformationAmbientOcclusion::INFERNO:
      return itao::ColorMap::Inferno;
    case vtkInformationAmbientOcclusion::GRAYSCALE:
      return itao::ColorMap::Grayscale;
    case vtkInformationAmbientOcclusion::COOL_TO_WARM:
    default:
      return itao::ColorMap::CoolToWarm;
  }
}

//------------------------------------------------------------------------------
// Triangulation of the blocks.

/// Triangles of one block in its own (double) coordinates, before normalisation.
struct SurfaceBuilder
{
  std::vector<double> Points;       ///< the input's points, x, y, z each
  std::vector<vtkIdType> Tris;      ///< point ids, 3 per triangle
  std::vector<uint32_t> TriCell;    ///< cell of each triangle
  std::vector<double> CellArea;     ///< geometric area per cell
  /// Per point, the smallest id of the points at its position
  /// (itao::WeldPoints); only the point values read it, after the run (WeldLater).
  std::shared_future<std::vector<uint32_t>> PointWeld;
  vtkIdType SkippedCells = 0;       ///< cells with a non-finite coordinate
  vtkIdType InvalidCells = 0;       ///< cells with a point id out of range
  vtkIdType SurfaceCells = 0;       ///< polygonal cells
};

/// The points of `pts` as doubles, 3 per point (read once: GetPoint per
/// corner of every triangle would cost more than the conversion).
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
 * Triangulates the polygonal cells of one block (polys: triangles, quads,
 * pixels, polygons; strips) into a SurfaceBuilder, recording for each
 * triangle the cell it came from. Vertices and lines contribute no triangle;
 * zero-area triangles are dropped (itao::KeepTriangle).
 */
class Triangulator
{
public:
  Triangulator(vtkPoints* points, SurfaceBuilder& surface);
  /// Adds the triangles of one cell (the arguments of ForEachSurfaceCell's f).
  void AddCell(vtkIdType cell, int type, vtkIdType n, const vtkIdType* ids);

private:
  /// Whether the cell is a polygon with every point id in range and every
  /// point finite; counts the surface, invalid and skipped cells.
  bool Usable(int type, vtkIdType n, const vtkIdType* ids);
  void AddTriangle(vtkIdType cell, vtkIdType a, vtkIdType b, vtkIdType c);
  void AddStrip(vtkIdType cell, vtkIdType n, const vtkIdType* ids);
  void AddPolygon(vtkIdType cell, vtkIdType n, const vtkIdType* ids);

  vtkPoints* Points;
  SurfaceBuilder& Surface;
  std::vector<char> FinitePoint; ///< per point: its coordinates are finite
  vtkNew<vtkIdList> Local;
  vtkNew<vtkPolygon> Polygon;
};

Triangulator::Triangulator(vtkPoints* points, SurfaceBuilder& surface)
  : Points(points)
  , Surface(surface)
  , FinitePoint(surface.Points.size() / 3)
{
  const double* x = surface.Points.data();
  for (std::size_t p = 0; p < this->FinitePoint.size(); ++p)
  {
    this->FinitePoint[p] =
      std::isfinite(x[3 * p]) && std::isfinite(x[3 * p + 1]) && std::isfinite(x[3 * p + 2]);
  }
}

bool Triangulator::Usable(int type, vtkIdType n, const vtkIdType* ids)
{
  if (type != VTK_TRIANGLE && type != VTK_QUAD && type != VTK_POLYGON &&
    type != VTK_TRIANGLE_STRIP && type != VTK_PIXEL)
  {
    return false;
  }
  if (n < 3)
  {
    return false;
  }
  ++this->Surface.SurfaceCells;
  const vtkIdType np = static_cast<vtkIdType>(this->FinitePoint.size());
  for (vtkIdType k = 0; k < n; ++k)
  {
    if (ids[k] < 0 || ids[k] >= np)
    {
      ++this->Surface.InvalidCells;
      return false;
    }
  }
  for (vtkIdType k = 0; k < n; ++k)
  {
    if (!this->FinitePoint[ids[k]])
    {
      ++this->Surface.SkippedCells;
      return false;
    }
  }
  return true;
}

void Triangulator::AddTriangle(vtkIdType cell, vtkIdType a, vtkIdType b, vtkIdType c)
{
  const double* x = this->Surface.Points.data();
  double area = 0.0;
  if (!itao::KeepTriangle(x + 3 * a, x + 3 * b, x + 3 * c, area))
  {
    return;
  }
  this->Surface.Tris.push_back(a);
  this->Surface.Tris.push_back(b);
  this->Surface.Tris.push_back(c);
  this->Surface.TriCell.push_back(static_cast<uint32_t>(cell));
  this->Surface.CellArea[cell] += area;
}

void Triangulator::AddStrip(vtkIdType cell, vtkIdType n, const vtkIdType* ids)
{
  itao::ForEachStripTriangle(n, ids, [this, cell](vtkIdType a, vtkIdType b, vtkIdType c) {
    this->AddTriangle(cell, a, b, c);
  });
}

void Triangulator::AddPolygon(vtkIdType cell, vtkIdType n, const vtkIdType* ids)
{
  if (n == 3)
  {
    this->AddTriangle(cell, ids[0], ids[1], ids[2]);
    return;
  }
  this->Polygon->Initialize(static_cast<int>(n), ids, this->Points);
  this->Local->Reset();
  if (this->Polygon->Triangulate(this->Local) && this->Local->GetNumberOfIds() == 3 * (n - 2))
  {
    for (vtkIdType k = 0; k + 2 < this->Local->GetNumberOfIds(); k += 3)
    {
      this->AddTriangle(cell, ids[this->Local->GetId(k)], ids[this->Local->GetId(k + 1)],
        ids[this->Local->GetId(k + 2)]);
    }
    return;
  }
  // Degenerate polygon: a fan covers whatever area it has.
  for (vtkIdType k = 1; k + 1 < n; ++k)
  {
    this->AddTriangle(cell, ids[0], ids[k], ids[k + 1]);
  }
}

void Triangulator::AddCell(vtkIdType cell, int type, vtkIdType n, const vtkIdType* ids)
{
  if (!this->Usable(type, n, ids))
  {
    return;
  }
  switch (type)
  {
    case VTK_TRIANGLE:
      this->AddTriangle(cell, ids[0], ids[1], ids[2]);
      break;
    case VTK_QUAD:
      this->AddTriangle(cell, ids[0], ids[1], ids[2]);
      this->AddTriangle(cell, ids[0], ids[2], ids[3]);
      break;
    case VTK_PIXEL: // 0 1 3 2 around
      this->AddTriangle(cell, ids[0], ids[1], ids[3]);
      this->AddTriangle(cell, ids[0], ids[3], ids[2]);
      break;
    case VTK_TRIANGLE_STRIP:
      this->AddStrip(cell, n, ids);
      break;
    default: // VTK_POLYGON
      this->AddPolygon(cell, n, ids);
      break;
  }
}

/// Points from which a single block's weld runs on a thread of its own (WeldLater).
constexpr vtkIdType ConcurrentWeldPoints = vtkIdType(1) << 17;

/**
 * The weld of `points` (itao::WeldPoints): with `concurrent`, from a copy of
 * the points, beside the scene's set-up and the views' rendering (RunBeside;
 * 0.19 s at 1M points, beside single-threaded set-up steps); otherwise here
 * and now.
 */
std::shared_future<std::vector<uint32_t>> WeldLater(
  const std::vector<double>& points, bool concurrent)
{
  if (concurrent)
  {
    auto copy = std::make_shared<const std::vector<double>>(points);
    return itao::RunBeside([copy] { return itao::WeldPoints(*copy); }).share();
  }
  std::promise<std::vector<uint32_t>> now;
  now.set_value(itao::WeldPoints(points));
  return now.get_future().share();
}

/// The triangles of `pd` into `s` (Triangulator), with its points, their
/// weld (WeldLater, `concurrentWeld`) and the area of every cell.
void Triangulate(vtkPolyData* pd, SurfaceBuilder& s, bool concurrentWeld)
{
  const vtkIdType nc = pd->GetNumberOfCells();
  s.CellArea.assign(nc, 0.0);
  vtkPoints* pts = pd->GetPoints();
  ReadPoints(pts, s.Points);
  s.PointWeld = WeldLater(s.Points, concurrentWeld);
  if (!pts || nc == 0)
  {
    return;
  }
  // a triangle per polygon or strip at least, exactly as many on a triangle
  // mesh: growing by doubling would touch about twice the memory
  const std::size_t surfaceCells =
    static_cast<std::size_t>(pd->GetNumberOfPolys() + pd->GetNumberOfStrips());
  s.Tris.reserve(3 * surfaceCells);
  s.TriCell.reserve(surfaceCells);
  Triangulator triangulator(pts, s);
  ForEachSurfaceCell(pd, [&triangulator](vtkIdType cell, int type, vtkIdType n,
                           const vtkIdType* ids) { triangulator.AddCell(cell, type, n, ids); });
}

//------------------------------------------------------------------------------
// The blocks of the scene, across the ranks.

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
 * Adds the block of data set `ds` (its output `output`) to `blocks`:
 * polydata as it is, any other data set by its outer surface. False, with an
 * error, when its cell arrays are broken (their offsets would make every
 * cell traversal read out of bounds; ids out of range are skipped per cell).
 */
bool AddBlock(vtkAlgorithm* self, vtkDataSet* ds, vtkPolyData* output, std::vector<Block>& blocks)
{
  std::string why;
  if (!itao::CheckCellArrays(ds, why))
  {
    vtkErrorWithObjectMacro(self, << "Invalid input " << ds->GetClassName() << ": " << why << ".");
    return false;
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
  return true;
}

/**
 * The blocks of the data set leaves of a composite input, each with a new
 * polydata in its place in the output composite (`sources`: the leaf of each
 * block); other leaves pass through, with a warning. False when a leaf is
 * invalid (every leaf is still looked at).
 */
bool CollectLeaves(vtkAlgorithm* self, vtkCompositeDataSet* input, vtkCompositeDataSet* output,
  std::vector<Block>& blocks, std::vector<vtkDataSet*>& sources)
{
  output->CopyStructure(input);
  vtkSmartPointer<vtkCompositeDataIterator> it;
  it.TakeReference(input->NewIterator());
  int others = 0;
  bool valid = true;
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    vtkDataObject* leaf = it->GetCurrentDataObject();
    if (vtkDataSet* ds = vtkDataSet::SafeDownCast(leaf))
    {
      auto polydata = vtkSmartPointer<vtkPolyData>::New();
      output->SetDataSet(it, polydata);
      valid = AddBlock(self, ds, polydata, blocks) && valid;
      sources.push_back(ds);
    }
    else if (leaf)
    {
      output->SetDataSet(it, leaf);
      ++others;
    }
  }
  if (others > 0)
  {
    vtkWarningWithObjectMacro(self, << others
                                    << " block(s) are not data sets: passed through, not part "
                                       "of the scene.");
  }
  return valid;
}

/**
 * The blocks of `inputObject` (a data set, or a composite of them) with
 * their outputs. False, with an error, for an input that the output cannot
 * follow (then `blocks` is left alone). `valid` is false when a block is
 * invalid.
 */
bool CollectInputBlocks(vtkAlgorithm* self, vtkDataObject* inputObject,
  vtkDataObject* outputObject, std::vector<Block>& blocks, std::vector<vtkDataSet*>& sources,
  bool& valid)
{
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
    valid = CollectLeaves(self, inputComposite, outputComposite, blocks, sources);
    return true;
  }
  if (inputDataSet && vtkPolyData::SafeDownCast(outputObject))
  {
    valid = AddBlock(self, inputDataSet, vtkPolyData::SafeDownCast(outputObject), blocks);
    sources.push_back(inputDataSet);
    return true;
  }
  vtkErrorWithObjectMacro(self, << "Unsupported input " << inputObject->GetClassName()
                                << " for output " << outputObject->GetClassName() << ".");
  return false;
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
  std::vector<vtkDataSet*> sources; // the data set of each block
  if (!CollectInputBlocks(self, inputObject, outputObject, blocks, sources, valid))
  {
    return false;
  }
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const bool distributed = controller && controller->GetNumberOfProcesses() > 1;
  if (distributed && !AllRanksValid(self, controller, valid))
  {
    valid = false;
  }
  if (!valid)
  {
    blocks.clear();
    return false;
  }
  if (distributed)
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

//------------------------------------------------------------------------------
// Arrays.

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

/// Point values of one block (itao::CellToPointValues over its polygons and
/// strips, across its welded points). Verts and lines have no area: they add
/// nothing.
std::vector<double> CellToPoint(
  vtkPolyData* pd, const std::vector<double>& cellValues, const SurfaceBuilder& surface)
{
  auto forEachCell = [pd](auto&& f) {
    ForEachSurfaceCell(pd, [&f](vtkIdType cell, int, vtkIdType n, const vtkIdType* ids) {
      f(static_cast<std::size_t>(cell), static_cast<std::size_t>(n), ids);
    });
  };
  // Every block was triangulated (MakeScene) before any output is written.
  return itao::CellToPointValues(static_cast<std::size_t>(pd->GetNumberOfPoints()),
    surface.PointWeld.get(), surface.CellArea, cellValues, forEachCell);
}

//------------------------------------------------------------------------------
// The viewpoint input (port 1).

/// The points of `ps`, 3 doubles each.
std::vector<double> PointPositions(vtkPointSet* ps)
{
  const vtkIdType n = ps->GetNumberOfPoints();
  std::vector<double> x(3 * static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    ps->GetPoint(i, &x[3 * static_cast<std::size_t>(i)]);
  }
  return x;
}

/**
 * Custom importance from points with a point array `Importance`
 * (itao::CustomWeightsFromPoints): positions about `centre` when `absolute`,
 * else directions.
 */
bool CustomWeightsFromInput(vtkPointSet* ps, const double centre[3], bool absolute, int level,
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
  if (!itao::CustomWeightsFromPoints(
        PointPositions(ps), values, absolute ? centre : nullptr, level, weights, error))
  {
    error = "Custom importance: " + error;
    return false;
  }
  return true;
}

/**
 * c(v) from the viewpoint input's point array `Color` (itao::ViewColorsFromPositions):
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
  return itao::ViewColorsFromPositions(
    PointPositions(ps), rgb, absolute ? centre : nullptr, level, viewColors, error);
}

//------------------------------------------------------------------------------
// Shading by the AO.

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
  const itao::ColorMap map = ToColorMap(this->Self->GetShadeColorMap());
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


//------------------------------------------------------------------------------
// The steps of RequestData.

/// Scene-wide counts of the blocks' triangulation.
struct SceneCounts
{
  vtkIdType Cells = 0;
  vtkIdType Points = 0;
  vtkIdType Skipped = 0; ///< cells with a non-finite coordinate
  vtkIdType Invalid = 0; ///< cells with a point id out of range
  vtkIdType Surface = 0; ///< polygonal cells
};

/// More cells or points than the core's 32-bit indices hold.
bool TooLarge(vtkAlgorithm* self, vtkIdType cells, std::size_t points)
{
  if (static_cast<unsigned long long>(cells) > 0xFFFFFFFEull ||
    static_cast<unsigned long long>(points) > 0xFFFFFFFFull)
  {
    vtkErrorWithObjectMacro(self, "More than 2^32 - 2 cells or 2^32 points are not supported.");
    return true;
  }
  return false;
}

/**
 * Triangulates every block and numbers the scene's cells and points block
 * after block; warns about the cells left out.
 */
SceneCounts TriangulateBlocks(vtkAlgorithm* self, std::vector<Block>& blocks)
{
  SceneCounts n;
  for (Block& b : blocks)
  {
    b.CellOffset = n.Cells;
    b.PointOffset = n.Points;
    n.Cells += b.Input->GetNumberOfCells();
    n.Points += b.Input->GetNumberOfPoints();
    // One large block (the usual large input) welds its points beside the
    // run; each of several, or a small one, at once (a thread costs more
    // than a small weld).
    Triangulate(b.Input, b.Surface,
      blocks.size() == 1 && b.Input->GetNumberOfPoints() >= ConcurrentWeldPoints);
    n.Skipped += b.Surface.SkippedCells;
    n.Invalid += b.Surface.InvalidCells;
    n.Surface += b.Surface.SurfaceCells;
  }
  if (n.Skipped > 0)
  {
    vtkWarningWithObjectMacro(self, << n.Skipped
                    << " cell(s) with a non-finite coordinate were skipped (they get NaN PMI).");
  }
  if (n.Invalid > 0)
  {
    vtkWarningWithObjectMacro(self, << n.Invalid
                    << " cell(s) with a point id out of range were skipped (they get NaN PMI).");
  }
  if ((n.Cells > 0 || n.Points > 0) && n.Surface == 0)
  {
    vtkWarningWithObjectMacro(self, "The input has no polygons: nothing to occlude.");
  }
  return n;
}

/// This rank's blocks as one flat scene, block after block (the blocks'
/// points and triangles are released).
FlatScene FlattenBlocks(std::vector<Block>& blocks, vtkIdType numberOfCells)
{
  FlatScene scene;
  scene.NumberOfCells = numberOfCells;
  if (blocks.size() == 1 && blocks[0].PointOffset == 0 && blocks[0].CellOffset == 0)
  {
    scene.Points = std::move(blocks[0].Surface.Points);
    scene.Tris = std::move(blocks[0].Surface.Tris);
    scene.TriCell.assign(blocks[0].Surface.TriCell.begin(), blocks[0].Surface.TriCell.end());
    return scene;
  }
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
  return scene;
}

/**
 * Parallel ParaView (pvbatch or pvserver under MPI): visibility needs the
 * whole surface on every rank. Every rank's triangles, rank after rank (the
 * same scene and cell numbering everywhere); the viewpoints are split across
 * the ranks by the engine, and each rank outputs its own cells. Collective.
 */
FlatScene GatherScene(vtkMultiProcessController* controller, const FlatScene& scene)
{
  const int ranks = controller->GetNumberOfProcesses();
  const int rank = controller->GetLocalProcessId();
  FlatScene all;
  std::vector<vtkIdType> pointCounts, triCounts, cellCounts(ranks);
  GatherV(controller, scene.Points, all.Points, &pointCounts);
  GatherV(controller, scene.Tris, all.Tris, &triCounts);
  GatherV(controller, scene.TriCell, all.TriCell);
  controller->AllGather(&scene.NumberOfCells, cellCounts.data(), 1);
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
  return all;
}

/// The global controller when it runs more than one process, else null.
vtkMultiProcessController* DistributedController()
{
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  return controller && controller->GetNumberOfProcesses() > 1 ? controller : nullptr;
}

/**
 * The scene of the blocks: triangulated (TriangulateBlocks), flat
 * (FlattenBlocks) and, under MPI (`controller` not null), gathered from
 * every rank (GatherScene). False, with an error, when it is too large.
 */
bool MakeScene(vtkAlgorithm* self, std::vector<Block>& blocks,
  vtkMultiProcessController* controller, SceneCounts& counts, FlatScene& scene)
{
  counts = TriangulateBlocks(self, blocks);
  if (TooLarge(self, counts.Cells, static_cast<std::size_t>(counts.Points)))
  {
    return false;
  }
  scene = FlattenBlocks(blocks, counts.Cells);
  if (controller)
  {
    scene = GatherScene(controller, scene);
    if (TooLarge(self, scene.NumberOfCells, scene.Points.size() / 3))
    {
      return false;
    }
  }
  if (counts.Surface > 0 && scene.TriCell.empty())
  {
    vtkWarningWithObjectMacro(self, "Every polygon has zero area (collinear or coincident points, "
                                    "or coordinates too large for an area): nothing to occlude.");
  }
  return true;
}

/// The scene as the core's surface (its points moved there, its triangles released).
itao::Surface ToSurface(FlatScene& scene)
{
  itao::Surface s;
  s.Points = std::move(scene.Points);
  s.Triangles.assign(scene.Tris.begin(), scene.Tris.end());
  s.TriangleCell.assign(scene.TriCell.begin(), scene.TriCell.end());
  s.NumberOfCells = static_cast<std::size_t>(scene.NumberOfCells);
  std::vector<vtkIdType>().swap(scene.Tris);
  std::vector<vtkIdType>().swap(scene.TriCell);
  return s;
}

/// The filter's properties as the core's options (the enums by switch).
itao::ComputeOptions MakeOptions(vtkInformationAmbientOcclusion* self, bool& backendKnown)
{
  itao::ComputeOptions o;
  itao::Options& e = o.Engine;
  e.ViewpointSubdivision = self->GetViewpointSubdivision();
  e.DistanceFactor = self->GetDistanceFactor();
  e.Proj = ToProjection(self->GetProjection());
  e.Resolution = self->GetResolution();
  e.SolidAngleWeighting = self->GetPixelWeighting() == vtkInformationAmbientOcclusion::SOLID_ANGLE;
  e.Estimator = ToAreaEstimator(self->GetAreaEstimator());
  e.CullBackFaces = self->GetCullBackFaces();
  e.Importance = ToImportanceMode(self->GetImportanceMode());
  e.NumberOfBestViews = self->GetNumberOfBestViews();
  e.ImportanceFloor = self->GetImportanceFloor();
  e.ViewSelectionThreshold = self->GetViewSelectionThreshold();
  e.ComputeSaliency = self->GetComputeSaliency();
  e.NormalizationClip = self->GetNormalizationClip();
  e.EntropicIndex = self->GetEntropicIndex();
  e.CacheLimitBytes = static_cast<std::size_t>(self->GetVisibilityCacheSize()) << 20;
  backendKnown = itao::BackendKindFromInt(self->GetBackend(), o.Backend);
  o.NumberOfThreads = self->GetNumberOfThreads();
  o.Preview = self->GetPreview();
  o.ReuseVisibility = self->GetVisibilityReuseMemory() > 0;
  o.ClassicAO.Enabled = self->GetComputeClassicAO();
  o.ClassicAO.Samples = self->GetClassicAOSamples();
  o.ClassicAO.MaxDistance = self->GetClassicAOMaxDistance();
  o.ColorTexture.FileName = self->GetColorTextureFileName();
  o.ColorTexture.Mapping = ToTextureMapping(self->GetTextureMapping());
  o.ColorTexture.UpAxis = self->GetTextureUpAxis();
  self->GetViewUp(o.ViewUp);
  return o;
}

/// Under MPI: this process's share of the views and the all-reduce of the sums.
void DistributeViews(vtkMultiProcessController* controller, itao::Options& opt)
{
  opt.ProcessIndex = controller->GetLocalProcessId();
  opt.NumberOfProcesses = controller->GetNumberOfProcesses();
  opt.SumAcrossProcesses = [controller](double* data, std::size_t n) {
    std::vector<double> mine(data, data + n);
    controller->AllReduce(mine.data(), data, static_cast<vtkIdType>(n), vtkCommunicator::SUM_OP);
  };
}

/**
 * Custom weights (from the viewpoint input's `Importance`, or the
 * ViewpointWeights) and viewpoint colours (from its `Color`, in place of the
 * colour texture), which need the scene's centre. False, with an error, when
 * the run cannot go on.
 */
bool AddViewpointInput(vtkInformationAmbientOcclusion* self, vtkPointSet* viewpoints,
  const std::vector<double>& viewpointWeights, const double centre[3], itao::ComputeOptions& o)
{
  const int level = itao::EngineOptions(o).ViewpointSubdivision;
  const bool absolute = self->GetCustomViewpointPositionsAbsolute();
  std::string why;
  if (o.Engine.Importance == itao::ImportanceMode::Custom)
  {
    if (viewpoints)
    {
      if (!CustomWeightsFromInput(viewpoints, centre, absolute, level, o.Engine.CustomWeights, why))
      {
        vtkErrorWithObjectMacro(self, << why);
        return false;
      }
    }
    else if (viewpointWeights.empty())
    {
      vtkErrorWithObjectMacro(self, "ImportanceMode is Custom but there are no weights: connect "
                                    "points with an 'Importance' array to input port 1, or set "
                                    "ViewpointWeights.");
      return false;
    }
    else
    {
      o.Engine.CustomWeights = viewpointWeights;
    }
  }
  vtkDataArray* color = viewpoints ? viewpoints->GetPointData()->GetArray("Color") : nullptr;
  if (!color)
  {
    return true;
  }
  if (!o.ColorTexture.FileName.empty())
  {
    vtkWarningWithObjectMacro(self, << "ColorTextureFileName " << o.ColorTexture.FileName
                    << " is not used: the viewpoint input's point array 'Color' gives the "
                       "viewpoint colours.");
    o.ColorTexture.FileName.clear();
  }
  if (!ViewColorsFromInput(viewpoints, color, centre, absolute, level, o.Engine.ViewColors, why))
  {
    vtkErrorWithObjectMacro(self, << "The viewpoint input's point array 'Color' (port 1): " << why
                                  << " (no colour AO; the other arrays are computed).");
    o.Engine.ViewColors.clear();
  }
  return true;
}

/// The core's callbacks: the filter's progress and abort, its warnings and errors.
itao::Services MakeServices(
  vtkInformationAmbientOcclusion* self, bool distributed, itao::VisibilityCache* cache)
{
  itao::Services s;
  s.Progress = [self, distributed](double p) {
    self->UpdateProgress(p);
    // Under MPI every rank must reach every all-reduce: no abort mid-run.
    return distributed || !self->CheckAbort();
  };
  s.ShouldAbort = [self] { return self->CheckAbort(); };
  s.Cache = cache;
  s.Warning = [self](const std::string& text) { vtkWarningWithObjectMacro(self, << text); };
  s.Error = [self](const std::string& text) { vtkErrorWithObjectMacro(self, << text); };
  return s;
}

/// Per-cell results of a scene with nothing to occlude: PMI NaN, AO 0.
void SetNotComputed(itao::ComputeResult& r, vtkIdType nc)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.Channel.PMI.assign(nc, nan);
  r.Channel.GeneralizedPMI.assign(nc, nan);
  r.Channel.VisibleArea.assign(nc, 0.0);
  r.Channel.AmbientOcclusion.assign(nc, 0.0f);
}

/// Under MPI: this rank's `n` cells, from `offset`, of the scene-wide per-cell results.
void SliceToRank(itao::ComputeResult& result, vtkIdType offset, vtkIdType n)
{
  itao::Result& r = result.Channel;
  r.PMI = Slice(r.PMI, offset, n);
  r.GeneralizedPMI = Slice(r.GeneralizedPMI, offset, n);
  r.VisibleArea = Slice(r.VisibleArea, offset, n);
  r.AmbientOcclusion = Slice(r.AmbientOcclusion, offset, n);
  if (!result.ClassicAO.empty())
  {
    result.ClassicAO = Slice(result.ClassicAO, offset, n);
  }
  if (!r.Saliency.empty())
  {
    r.Saliency = Slice(r.Saliency, offset, n);
  }
  if (!r.ColorAmbientOcclusion.empty())
  {
    r.ColorAmbientOcclusion = Slice(r.ColorAmbientOcclusion, 3 * offset, 3 * n);
    r.ColorInformation = Slice(r.ColorInformation, 3 * offset, 3 * n);
  }
}

/// ColorAO (unsigned char) and ColorAOFloat, clamped to [0, 1], 3 per tuple.
void AddColorArrays(vtkDataSetAttributes* attributes, const std::vector<float>& rgb)
{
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
}

/**
 * The arrays of one block from the scene's results (this rank's cells):
 * cell arrays, then their area-weighted point averages.
 */
class BlockArrayWriter
{
public:
  BlockArrayWriter(const Block& block, const itao::ComputeResult& result, vtkIdType rankCells,
    bool generalized)
    : B(block)
    , R(result)
    , RankCells(static_cast<std::size_t>(rankCells))
    , Cells(block.Input->GetNumberOfCells())
    , Generalized(generalized)
  {
  }
  void Write() const;

private:
  template <class T>
  std::vector<T> Cut(const std::vector<T>& v) const
  {
    return Slice(v, this->B.CellOffset, this->Cells);
  }
  std::vector<double> ToPoints(const std::vector<double>& cellValues) const
  {
    return CellToPoint(this->B.Input, cellValues, this->B.Surface);
  }
  void WriteAO() const;
  void WriteSaliencyAndClassic() const;
  void WriteColor() const;

  const Block& B;
  const itao::ComputeResult& R;
  std::size_t RankCells;
  vtkIdType Cells;
  bool Generalized;
};

void BlockArrayWriter::WriteAO() const
{
  vtkCellData* cd = this->B.Output->GetCellData();
  const std::vector<double> pmi = this->Cut(this->R.Channel.PMI);
  const std::vector<float> ao = this->Cut(this->R.Channel.AmbientOcclusion);
  cd->AddArray(MakeArray<vtkDoubleArray>("PMI", pmi));
  cd->AddArray(MakeArray<vtkFloatArray>("InformationAO", ao));
  cd->AddArray(MakeArray<vtkDoubleArray>("VisibleArea", this->Cut(this->R.Channel.VisibleArea)));
  if (this->Generalized)
  {
    cd->AddArray(MakeArray<vtkDoubleArray>("GeneralizedPMI", this->Cut(this->R.Channel.GeneralizedPMI)));
  }
  std::vector<double> aoCell(ao.begin(), ao.end());
  for (std::size_t i = 0; i < aoCell.size(); ++i)
  {
    if (!std::isfinite(pmi[i]))
    {
      aoCell[i] = std::numeric_limits<double>::quiet_NaN(); // excluded from the point average
    }
  }
  vtkPointData* pd = this->B.Output->GetPointData();
  pd->AddArray(MakeArray<vtkDoubleArray>("PMI", this->ToPoints(pmi)));
  pd->AddArray(MakeArray<vtkFloatArray>("InformationAO", itao::FiniteOrZero(this->ToPoints(aoCell))));
  pd->SetActiveScalars("InformationAO");
}

void BlockArrayWriter::WriteSaliencyAndClassic() const
{
  vtkCellData* cd = this->B.Output->GetCellData();
  vtkPointData* pd = this->B.Output->GetPointData();
  if (this->R.Computed && this->R.Channel.Saliency.size() == this->RankCells)
  {
    const std::vector<double> saliency = this->Cut(this->R.Channel.Saliency);
    cd->AddArray(MakeArray<vtkDoubleArray>("Saliency", saliency));
    pd->AddArray(MakeArray<vtkDoubleArray>("Saliency", this->ToPoints(saliency)));
  }
  if (this->R.ClassicAO.size() == this->RankCells)
  {
    const std::vector<double> cellClassic = this->Cut(this->R.ClassicAO);
    const std::vector<double> pointClassic = this->ToPoints(cellClassic);
    cd->AddArray(MakeArray<vtkFloatArray>(
      "ClassicAO", std::vector<float>(cellClassic.begin(), cellClassic.end())));
    pd->AddArray(MakeArray<vtkFloatArray>(
      "ClassicAO", std::vector<float>(pointClassic.begin(), pointClassic.end())));
  }
}

/// Colour AO: cell arrays, then the area-weighted point average per channel.
void BlockArrayWriter::WriteColor() const
{
  const itao::Result& r = this->R.Channel;
  const std::size_t n = static_cast<std::size_t>(this->Cells);
  const std::size_t first = 3 * static_cast<std::size_t>(this->B.CellOffset);
  const std::vector<float> cellColor(r.ColorAmbientOcclusion.begin() + first,
    r.ColorAmbientOcclusion.begin() + first + 3 * n);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::vector<double>> channel(3, std::vector<double>(n, nan));
  for (std::size_t i = 0; i < n; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      if (std::isfinite(r.ColorInformation[first + 3 * i + k]))
      {
        channel[k][i] = cellColor[3 * i + k];
      }
    }
  }
  std::vector<float> pointColor(3 * static_cast<std::size_t>(this->B.Input->GetNumberOfPoints()), 0.0f);
  for (int k = 0; k < 3; ++k)
  {
    const std::vector<double> pv = this->ToPoints(channel[k]);
    for (std::size_t p = 0; p < pv.size(); ++p)
    {
      pointColor[3 * p + k] = std::isfinite(pv[p]) ? static_cast<float>(pv[p]) : 0.0f;
    }
  }
  vtkCellData* cd = this->B.Output->GetCellData();
  AddColorArrays(cd, cellColor);
  AddColorArrays(this->B.Output->GetPointData(), pointColor);
  vtkNew<vtkDoubleArray> colorPMI;
  colorPMI->SetName("ColorPMI");
  colorPMI->SetNumberOfComponents(3);
  colorPMI->SetNumberOfTuples(this->Cells);
  for (std::size_t i = 0; i < 3 * n; ++i)
  {
    colorPMI->SetValue(static_cast<vtkIdType>(i), r.ColorInformation[first + i]);
  }
  cd->AddArray(colorPMI);
}

void BlockArrayWriter::Write() const
{
  this->WriteAO();
  this->WriteSaliencyAndClassic();
  if (this->R.Computed && !this->R.Channel.ColorAmbientOcclusion.empty())
  {
    this->WriteColor();
  }
}

/// The scene's field data, on every block (and on a composite output itself).
void AddFields(vtkInformationAmbientOcclusion* self, const itao::ComputeResult& r,
  std::chrono::steady_clock::time_point executeStart, vtkFieldData* fd)
{
  if (r.CrossChecked)
  {
    AddScalarField<vtkDoubleArray>(fd, "CrossCheckPixelAgreement", r.CrossCheck.PixelAgreement);
    AddScalarField<vtkDoubleArray>(fd, "CrossCheckMaxPMIDifference", r.CrossCheck.MaxPMIDifference);
    AddScalarField<vtkDoubleArray>(fd, "CrossCheckPMICorrelation", r.CrossCheck.PMICorrelation);
  }
  AddScalarField<vtkDoubleArray>(fd, "MutualInformation", r.Computed ? r.Channel.MutualInformation : 0.0);
  AddScalarField<vtkIntArray>(fd, "BestViewpoint", r.Computed ? r.Channel.BestViewpoint : -1);
  AddScalarField<vtkIntArray>(fd, "PictureViewpoint", r.Computed ? r.PictureViewpoint : -1);
  vtkNew<vtkDoubleArray> up;
  up->SetName("ViewUp");
  up->SetNumberOfComponents(3);
  up->InsertNextTuple(self->GetViewUp());
  fd->AddArray(up);
  if (self->GetEntropicIndex() != 1.0)
  {
    AddScalarField<vtkDoubleArray>(fd, "GeneralizedMutualInformation",
      r.Computed ? r.Channel.GeneralizedMutualInformation : 0.0);
  }
  // What the execution cost (its time up to these arrays) and what it keeps.
  AddScalarField<vtkDoubleArray>(fd, "ExecutionSeconds",
    std::chrono::duration<double>(std::chrono::steady_clock::now() - executeStart).count());
  AddScalarField<vtkIntArray>(fd, "VisibilityReused", self->GetVisibilityReused() ? 1 : 0);
  AddScalarField<vtkDoubleArray>(fd, "VisibilityCacheBytes", self->GetVisibilityReuseBytes());
  AddScalarField<vtkIntArray>(fd, "Preview", self->GetPreview() ? 1 : 0);
  vtkNew<vtkStringArray> backendName;
  backendName->SetName("Backend");
  // The backend that ran (Auto resolved); the property's when nothing ran.
  backendName->InsertNextValue(r.BackendName.empty()
      ? vtkInformationAmbientOcclusion::GetBackendName(self->GetBackend())
      : r.BackendName.c_str());
  fd->AddArray(backendName);
}

/// Port 1: the viewpoint sphere at the camera positions, with the per-view arrays.
void WriteViewpointSphere(
  const itao::ComputeResult& result, double distanceFactor, bool generalized, vtkPolyData* sphere)
{
  const itao::Result& r = result.Channel;
  const std::size_t nv = r.ViewDirections.size() / 3;
  vtkNew<vtkPoints> vp;
  vp->SetDataTypeToDouble();
  vp->SetNumberOfPoints(static_cast<vtkIdType>(nv));
  const double d = distanceFactor * result.Radius;
  const double* c = result.Centre;
  for (std::size_t v = 0; v < nv; ++v)
  {
    vp->SetPoint(static_cast<vtkIdType>(v), c[0] + d * r.ViewDirections[3 * v],
      c[1] + d * r.ViewDirections[3 * v + 1], c[2] + d * r.ViewDirections[3 * v + 2]);
  }
  vtkNew<vtkCellArray> tris;
  for (std::size_t t = 0; t + 2 < r.ViewTriangles.size(); t += 3)
  {
    const vtkIdType ids[3] = { r.ViewTriangles[t], r.ViewTriangles[t + 1], r.ViewTriangles[t + 2] };
    tris->InsertNextCell(3, ids);
  }
  sphere->SetPoints(vp);
  sphere->SetPolys(tris);
  vtkPointData* spd = sphere->GetPointData();
  spd->AddArray(MakeArray<vtkDoubleArray>("VMI", r.VMI));
  spd->AddArray(MakeArray<vtkDoubleArray>("ViewpointProbability", r.ViewProbability));
  spd->AddArray(MakeArray<vtkDoubleArray>("ViewpointEntropy", r.ViewEntropy));
  spd->AddArray(MakeArray<vtkDoubleArray>("ProjectedArea", r.ProjectedArea));
  spd->AddArray(MakeArray<vtkDoubleArray>("Importance", r.ViewProbability));
  spd->AddArray(MakeArray<vtkIntArray>("BestViewRank", r.BestViewRank));
  if (generalized)
  {
    spd->AddArray(MakeArray<vtkDoubleArray>("GeneralizedVMI", r.GeneralizedVMI));
  }
  if (!r.ViewColors.empty())
  {
    vtkNew<vtkDoubleArray> color;
    color->SetName("Color");
    color->SetNumberOfComponents(3);
    color->SetNumberOfTuples(static_cast<vtkIdType>(nv));
    for (std::size_t i = 0; i < r.ViewColors.size(); ++i)
    {
      color->SetValue(static_cast<vtkIdType>(i), r.ViewColors[i]);
    }
    spd->AddArray(color);
  }
  spd->SetActiveScalars("VMI");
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
static_assert(EndsAt(opt::Backend, vtkInformationAmbientOcclusion::AUTO), "Backend");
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
namespace
{

/// How the core's run ended for the filter.
enum class RunStatus
{
  Done,    ///< results to write (or nothing to occlude)
  Stopped, ///< an error was reported: the geometry passes through without AO arrays
  Aborted  ///< the user aborted: the output is emptied
};

/**
 * The core's run on the scene (itao::PrepareSurface, then itao::Compute),
 * with the filter's options and the viewpoint input (port 1, may be null).
 */
RunStatus RunCore(vtkInformationAmbientOcclusion* self, const itao::Surface& surface,
  vtkPointSet* viewpoints, const std::vector<double>& viewpointWeights,
  itao::VisibilityCache* cache, vtkMultiProcessController* distributed, itao::ComputeResult& result)
{
  const itao::Services services = MakeServices(self, distributed != nullptr, cache);
  itao::PreparedSurface prepared;
  std::string error;
  if (!itao::PrepareSurface(surface, services, prepared, error))
  {
    vtkErrorWithObjectMacro(self, << error);
    return RunStatus::Stopped;
  }
  if (!prepared.HasSurface)
  {
    return RunStatus::Done;
  }
  bool backendKnown = false;
  itao::ComputeOptions options = MakeOptions(self, backendKnown);
  if (!backendKnown)
  {
    vtkErrorWithObjectMacro(self, << "Unknown Backend " << self->GetBackend() << ".");
    return RunStatus::Stopped;
  }
  if (distributed)
  {
    DistributeViews(distributed, options.Engine);
  }
  if (!AddViewpointInput(self, viewpoints, viewpointWeights, prepared.Centre, options))
  {
    return RunStatus::Stopped;
  }
  if (itao::Compute(prepared, options, services, result, error))
  {
    return RunStatus::Done;
  }
  if (result.Aborted)
  {
    return RunStatus::Aborted;
  }
  vtkErrorWithObjectMacro(self, << error);
  return RunStatus::Stopped;
}

/// Port 0: every block's cell and point arrays and field data (and the
/// composite output's field data), each block's sized to its input.
void WriteBlocks(vtkInformationAmbientOcclusion* self, const std::vector<Block>& blocks,
  const itao::ComputeResult& result, vtkIdType rankCells,
  std::chrono::steady_clock::time_point executeStart, vtkCompositeDataSet* outputComposite)
{
  if (outputComposite)
  {
    AddFields(self, result, executeStart, outputComposite->GetFieldData());
  }
  const bool generalized = self->GetEntropicIndex() != 1.0;
  for (const Block& b : blocks)
  {
    BlockArrayWriter(b, result, rankCells, generalized).Write();
    AddFields(self, result, executeStart, b.Output->GetFieldData());
  }
}

} // namespace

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

  std::vector<Block> blocks;
  if (!CollectBlocks(this, inputObject, outputObject, blocks))
  {
    return 0;
  }
  vtkMultiProcessController* controller = DistributedController();
  SceneCounts counts;
  FlatScene scene;
  if (!MakeScene(this, blocks, controller, counts, scene))
  {
    return 1;
  }

  itao::ComputeResult result;
  vtkPointSet* viewpoints = inputVector[1]->GetNumberOfInformationObjects() > 0
    ? vtkPointSet::GetData(inputVector[1], 0)
    : nullptr;
  const RunStatus status = RunCore(this, ToSurface(scene), viewpoints, this->ViewpointWeights,
    this->KeptVisibility.get(), controller, result);
  if (result.Computed)
  {
    this->SetupTime = result.Channel.SetupSeconds;
    this->VisibilityTime = result.Channel.VisibilitySeconds;
    this->ChannelTime = result.Channel.ChannelSeconds;
  }
  this->VisibilityReused = result.Computed && result.Channel.VisibilityReused;
  if (status == RunStatus::Aborted)
  {
    outputObject->Initialize();
  }
  if (status != RunStatus::Done)
  {
    return 1;
  }
  if (!result.Computed)
  {
    SetNotComputed(result, counts.Cells);
  }
  else if (controller)
  {
    SliceToRank(result, scene.LocalCellOffset, counts.Cells);
  }
  WriteBlocks(this, blocks, result, counts.Cells, executeStart,
    vtkCompositeDataSet::SafeDownCast(outputObject));
  if (result.Computed)
  {
    // Shading by the AO: ShadedScalar, ShadedTexture (after the point InformationAO).
    ShadingWriter shading(this, blocks);
    shading.AddShadedScalar(this->GetInputArrayInformation(0));
    shading.AddShadedTexture(this->ModelTextureFileName);
    WriteViewpointSphere(result, this->DistanceFactor, this->EntropicIndex != 1.0, sphere);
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
