// Any data set in (issue 20, item 1): the filter extracts the outer surface of
// a data set that is not polydata and computes on it. A grid gives exactly
// what its surface, extracted beforehand, gives as polydata; composites mix
// polydata and grid leaves; polydata input is not touched; empty and
// degenerate grids give a warning and a valid output.
#include "ITAOTestCupGrid.h"
#include "ITAOTestUtilities.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkGeometryFilter.h"
#include "vtkImageData.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkOverlappingAMR.h"
#include "vtkUniformGrid.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

using itaotest::CellArray;
using itaotest::PointArray;

namespace
{

using itaotest::CupBlock;
using itaotest::CupBoundaryFaces;
using itaotest::CupGrid;
using itaotest::NX;
using itaotest::NY;
using itaotest::NZ;

vtkSmartPointer<vtkPolyData> SurfaceOf(vtkDataSet* ds)
{
  vtkNew<vtkGeometryFilter> g;
  g->SetInputData(ds);
  g->Update();
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->ShallowCopy(g->GetOutput());
  return pd;
}

/// Runs a fresh filter on `input`; the output survives the filter.
vtkSmartPointer<vtkDataObject> RunFilter(int backend, vtkDataObject* input)
{
  auto f = itaotest::MakeFilter(backend, 1, 96);
  f->SetInputData(input);
  f->Update();
  vtkSmartPointer<vtkDataObject> out;
  out.TakeReference(f->GetOutputDataObject(0)->NewInstance());
  out->ShallowCopy(f->GetOutputDataObject(0));
  return out;
}

/// Every array of `a` exists in `b` with the same type and the same bits.
void ExpectSameArrays(vtkFieldData* a, vtkFieldData* b, const std::string& what)
{
  ASSERT_EQ(a->GetNumberOfArrays(), b->GetNumberOfArrays()) << what;
  for (int k = 0; k < a->GetNumberOfArrays(); ++k)
  {
    vtkDataArray* x = vtkDataArray::SafeDownCast(a->GetAbstractArray(k));
    if (!x)
    {
      continue; // the Backend string
    }
    const std::string name = x->GetName();
    if (name == "ExecutionSeconds" || name == "VisibilityReused" || name == "VisibilityCacheBytes")
    {
      continue; // what the execution cost, not what it computed
    }
    vtkDataArray* y = vtkDataArray::SafeDownCast(b->GetAbstractArray(x->GetName()));
    ASSERT_NE(y, nullptr) << what << " " << x->GetName();
    ASSERT_EQ(x->GetDataType(), y->GetDataType()) << what << " " << x->GetName();
    ASSERT_EQ(x->GetNumberOfTuples(), y->GetNumberOfTuples()) << what << " " << x->GetName();
    ASSERT_EQ(x->GetNumberOfComponents(), y->GetNumberOfComponents())
      << what << " " << x->GetName();
    const std::size_t bytes =
      static_cast<std::size_t>(x->GetNumberOfValues()) * x->GetDataTypeSize();
    EXPECT_EQ(std::memcmp(x->GetVoidPointer(0), y->GetVoidPointer(0), bytes), 0)
      << what << " " << x->GetName() << " differs";
  }
}

/// RunFilter for polydata output.
vtkSmartPointer<vtkPolyData> RunPoly(int backend, vtkDataObject* input)
{
  return vtkPolyData::SafeDownCast(RunFilter(backend, input));
}

/// `a` and `b` are the same surface with the same arrays, bit for bit.
void ExpectSameOutput(vtkPolyData* a, vtkPolyData* b)
{
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->GetNumberOfCells(), b->GetNumberOfCells());
  ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints());
  for (vtkIdType p = 0; p < a->GetNumberOfPoints(); ++p)
  {
    double x[3], y[3];
    a->GetPoint(p, x);
    b->GetPoint(p, y);
    ASSERT_TRUE(x[0] == y[0] && x[1] == y[1] && x[2] == y[2]) << "point " << p;
  }
  ExpectSameArrays(a->GetCellData(), b->GetCellData(), "cell");
  ExpectSameArrays(a->GetPointData(), b->GetPointData(), "point");
  ExpectSameArrays(a->GetFieldData(), b->GetFieldData(), "field");
}

/// Counts the warnings and errors of an object.
struct Messages
{
  int Errors = 0, Warnings = 0;
  std::string Text;
  vtkNew<vtkCallbackCommand> Callback;
  explicit Messages(vtkObject* o)
  {
    this->Callback->SetClientData(this);
    this->Callback->SetCallback([](vtkObject*, unsigned long event, void* cd, void* data) {
      auto* self = static_cast<Messages*>(cd);
      ++(event == vtkCommand::ErrorEvent ? self->Errors : self->Warnings);
      self->Text += data ? static_cast<const char*>(data) : "";
    });
    o->AddObserver(vtkCommand::ErrorEvent, this->Callback);
    o->AddObserver(vtkCommand::WarningEvent, this->Callback);
  }
};

class AnyDataSet : public ::testing::TestWithParam<int>
{
};

} // namespace

// A grid of hexahedra gives, array by array and bit by bit, what its surface
// extracted beforehand gives; the surface is the cup's boundary (every face
// not shared by two voxels) with the grid's point and cell arrays; the
// cavity's floor is more occluded than the outer walls.
TEST_P(AnyDataSet, UnstructuredGridEqualsItsSurface)
{
  auto grid = CupGrid();
  ASSERT_EQ(grid->GetNumberOfCells(), NX * NY * NZ - 4 * 4 * 3);
  auto fromGrid = RunPoly(this->GetParam(), grid);
  auto fromSurface = RunPoly(this->GetParam(), SurfaceOf(grid));
  ASSERT_TRUE(fromGrid) << "the output of a grid is its surface, vtkPolyData";
  EXPECT_EQ(fromGrid->GetNumberOfCells(), CupBoundaryFaces());
  EXPECT_EQ(fromGrid->GetNumberOfPolys(), fromGrid->GetNumberOfCells());
  ExpectSameOutput(fromGrid, fromSurface);
  ASSERT_NE(fromGrid->GetCellData()->GetArray("CellTemperature"), nullptr);
  ASSERT_NE(fromGrid->GetPointData()->GetArray("PointTemperature"), nullptr);

  // Passed-through point data belongs to the surface's points.
  const auto pointT = PointArray(fromGrid, "PointTemperature");
  for (vtkIdType p = 0; p < fromGrid->GetNumberOfPoints(); ++p)
  {
    double x[3];
    fromGrid->GetPoint(p, x);
    EXPECT_FLOAT_EQ(pointT[p], static_cast<float>(x[0] + 2 * x[1] + 3 * x[2]));
  }
  // The floor of the cavity (z = -0.5, inside) against the outer walls.
  const auto ao = CellArray(fromGrid, "InformationAO");
  double floorAO = 0, wallAO = 0;
  int floorCells = 0, wallCells = 0;
  for (vtkIdType c = 0; c < fromGrid->GetNumberOfCells(); ++c)
  {
    double x[3];
    itaotest::CellCentroid(fromGrid, c, x);
    if (std::abs(x[2] + 0.5) < 1e-9 && std::abs(x[0]) < 1 && std::abs(x[1]) < 1)
    {
      floorAO += ao[c];
      ++floorCells;
    }
    else if (std::abs(std::abs(x[0]) - 1.5) < 1e-9)
    {
      wallAO += ao[c];
      ++wallCells;
    }
  }
  ASSERT_EQ(floorCells, 16);
  ASSERT_EQ(wallCells, 2 * 6 * 4);
  EXPECT_LT(floorAO / floorCells + 0.1, wallAO / wallCells);
}

// vtkImageData in: its box surface, connected at the box's edges (one point
// per corner: 2 (ab + bc + ca) faces on (a+1)(b+1)(c+1) - (a-1)(b-1)(c-1)
// points), the same arrays as its surface given as polydata.
TEST_P(AnyDataSet, ImageDataEqualsItsSurface)
{
  auto image = CupBlock();
  auto fromImage = RunPoly(this->GetParam(), image);
  ASSERT_TRUE(fromImage);
  EXPECT_EQ(fromImage->GetNumberOfCells(), 2 * (NX * NY + NY * NZ + NZ * NX));
  EXPECT_EQ(fromImage->GetNumberOfPoints(),
    (NX + 1) * (NY + 1) * (NZ + 1) - (NX - 1) * (NY - 1) * (NZ - 1));
  ExpectSameOutput(fromImage, RunPoly(this->GetParam(), SurfaceOf(image)));
  for (double p : CellArray(fromImage, "PMI"))
  {
    EXPECT_TRUE(std::isfinite(p)) << "every face of a convex box is seen";
  }
}

// A composite of a polydata leaf (a slab) and a grid leaf (the cup above
// it): the grid leaf becomes its surface, the polydata leaf stays itself, and
// both equal the all-polydata composite bit for bit; the leaves occlude each
// other (one scene).
TEST_P(AnyDataSet, CompositeOfPolyDataAndGrid)
{
  const double lo[3] = { -3, -3, -3 }, hi[3] = { 3, 3, -1.25 };
  auto plate = itaotest::Box(lo, hi, 3); // a slab below the cup
  auto grid = CupGrid();
  vtkNew<vtkMultiBlockDataSet> mixed, polys;
  mixed->SetBlock(0, plate);
  mixed->SetBlock(1, grid);
  polys->SetBlock(0, plate);
  polys->SetBlock(1, SurfaceOf(grid));

  vtkSmartPointer<vtkMultiBlockDataSet> a =
    vtkMultiBlockDataSet::SafeDownCast(RunFilter(this->GetParam(), mixed));
  vtkSmartPointer<vtkMultiBlockDataSet> b =
    vtkMultiBlockDataSet::SafeDownCast(RunFilter(this->GetParam(), polys));
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->GetNumberOfBlocks(), 2u);
  auto* a0 = vtkPolyData::SafeDownCast(a->GetBlock(0));
  auto* a1 = vtkPolyData::SafeDownCast(a->GetBlock(1));
  ASSERT_TRUE(a0 && a1) << "both leaves are polydata in the output";
  EXPECT_EQ(a0->GetPoints(), plate->GetPoints()) << "the polydata leaf is not re-extracted";
  EXPECT_EQ(a1->GetNumberOfCells(), CupBoundaryFaces());
  ExpectSameOutput(a0, vtkPolyData::SafeDownCast(b->GetBlock(0)));
  ExpectSameOutput(a1, vtkPolyData::SafeDownCast(b->GetBlock(1)));

  // One scene: the cup shades the slab's top under it, which alone is as
  // visible as the slab's other top cells.
  auto alone = RunPoly(this->GetParam(), plate);
  auto centreOverCorner = [](vtkPolyData* pd) {
    const auto area = CellArray(pd, "VisibleArea");
    double centre = -1, corner = -1;
    for (vtkIdType c = 0; c < pd->GetNumberOfCells(); ++c)
    {
      double x[3];
      itaotest::CellCentroid(pd, c, x);
      if (std::abs(x[2] + 1.25) < 1e-9 && std::abs(x[0]) < 1e-9 && std::abs(x[1]) < 1e-9)
      {
        centre = area[c];
      }
      if (std::abs(x[2] + 1.25) < 1e-9 && std::abs(x[0] - 2) < 1e-9 && std::abs(x[1] - 2) < 1e-9)
      {
        corner = area[c];
      }
    }
    EXPECT_GT(centre, -1);
    EXPECT_GT(corner, 0);
    return centre / corner;
  };
  EXPECT_GT(centreOverCorner(alone), 0.9);
  EXPECT_LT(centreOverCorner(a0), 0.3);
}

// Polydata in: the output shares the input's points and cells (no surface
// extraction, no copy) and carries the input's arrays plus the filter's.
TEST_P(AnyDataSet, PolyDataIsNotExtracted)
{
  auto surface = SurfaceOf(CupGrid());
  auto out = RunPoly(this->GetParam(), surface);
  ASSERT_TRUE(out);
  EXPECT_EQ(out->GetPoints(), surface->GetPoints());
  EXPECT_EQ(out->GetPolys(), surface->GetPolys());
  EXPECT_EQ(
    out->GetCellData()->GetNumberOfArrays(), surface->GetCellData()->GetNumberOfArrays() + 3);
  EXPECT_EQ(
    out->GetPointData()->GetNumberOfArrays(), surface->GetPointData()->GetNumberOfArrays() + 2);
}

// Bad grids: an empty grid, an image without extent, a grid of 3D cells all
// at one point, a grid of vertices only: a warning that says what, no error,
// a valid polydata output with arrays sized to it.
TEST_P(AnyDataSet, EmptyAndDegenerateGrids)
{
  vtkNew<vtkUnstructuredGrid> empty;
  vtkNew<vtkImageData> noExtent;
  vtkNew<vtkUnstructuredGrid> collapsed, vertices;
  vtkNew<vtkPoints> one, pts;
  for (int k = 0; k < 8; ++k)
  {
    one->InsertNextPoint(0.25, 0.25, 0.25);
    pts->InsertNextPoint(k, k * k, 1 - k);
  }
  collapsed->SetPoints(one);
  vertices->SetPoints(pts);
  const vtkIdType hex[8] = { 0, 1, 2, 3, 4, 5, 6, 7 };
  collapsed->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
  collapsed->InsertNextCell(VTK_TETRA, 4, hex);
  for (vtkIdType k = 0; k < 8; ++k)
  {
    vertices->InsertNextCell(VTK_VERTEX, 1, &k);
  }
  struct Case
  {
    vtkDataSet* In;
    const char* Says;
  } cases[] = { { empty, "has no cells" }, { noExtent, "has no cells" },
    { collapsed, "no extent" }, { vertices, "nothing to occlude" } };
  for (const Case& c : cases)
  {
    auto f = itaotest::MakeFilter(this->GetParam(), 1, 64);
    Messages m(f);
    f->SetInputData(c.In);
    f->Update();
    EXPECT_EQ(m.Errors, 0) << c.In->GetClassName() << ": " << m.Text;
    EXPECT_GE(m.Warnings, 1) << c.In->GetClassName();
    if (c.Says)
    {
      EXPECT_NE(m.Text.find(c.Says), std::string::npos) << m.Text;
    }
    vtkPolyData* out = f->GetOutput();
    ASSERT_NE(out, nullptr) << c.In->GetClassName();
    const vtkIdType nc = out->GetNumberOfCells(), np = out->GetNumberOfPoints();
    ASSERT_NE(out->GetCellData()->GetArray("PMI"), nullptr) << m.Text;
    EXPECT_EQ(CellArray(out, "PMI").size(), static_cast<std::size_t>(nc));
    EXPECT_EQ(CellArray(out, "InformationAO").size(), static_cast<std::size_t>(nc));
    EXPECT_EQ(PointArray(out, "InformationAO").size(), static_cast<std::size_t>(np));
    for (double a : CellArray(out, "InformationAO"))
    {
      EXPECT_TRUE(a >= 0.0 && a <= 1.0);
    }
  }
}

// AMR input: its blocks cannot hold surfaces. A clear error, no crash, and
// the filter runs again afterwards on a grid.
TEST_P(AnyDataSet, AMRIsRefusedClearly)
{
  vtkNew<vtkOverlappingAMR> amr;
  const int blocks[1] = { 1 };
  amr->Initialize(1, blocks);
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  amr->SetOrigin(origin);
  amr->SetSpacing(0, spacing);
  amr->SetGridDescription(VTK_XYZ_GRID);
  vtkNew<vtkUniformGrid> block;
  block->SetDimensions(3, 3, 3);
  block->SetSpacing(spacing);
  amr->SetDataSet(0, 0, block);
  auto f = itaotest::MakeFilter(this->GetParam(), 1, 64);
  Messages m(f);
  f->SetInputData(amr);
  f->Update();
  EXPECT_GE(m.Errors, 1);
  EXPECT_NE(m.Text.find("AMR input"), std::string::npos) << m.Text;
  ASSERT_NE(f->GetOutputDataObject(0), nullptr);

  f->SetInputData(CupGrid());
  f->Update();
  ASSERT_NE(f->GetOutput(), nullptr);
  EXPECT_EQ(f->GetOutput()->GetNumberOfCells(), CupBoundaryFaces());
}

INSTANTIATE_TEST_SUITE_P(ITAO, AnyDataSet,
  ::testing::Values(vtkInformationAmbientOcclusion::OSMESA, vtkInformationAmbientOcclusion::EMBREE),
  itaotest::BackendParamName);
