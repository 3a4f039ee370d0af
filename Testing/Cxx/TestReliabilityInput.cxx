// Bad and awkward input for vtkInformationAmbientOcclusion (issue 6): empty
// and surface-less meshes, mixed cell types, degenerate and non-finite cells,
// coincident faces, huge and tiny coordinates, composite input, property
// extremes, a missing OSMesa library. Each test asserts its outcome, on both
// backends where the backend matters.
#include "ITAOTestUtilities.h"

#include "itaoTypes.h"

#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCommand.h"
#include "vtkImageData.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkPartitionedDataSet.h"
#include "vtkPartitionedDataSetCollection.h"
#include "vtkPolyData.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numeric>

using itaotest::CellArray;
using itaotest::FieldValue;
using itaotest::PointArray;

namespace
{

/// Counts the errors and warnings of an object, and keeps their texts.
struct Messages
{
  int Errors = 0, Warnings = 0;
  std::string Text;
  vtkNew<vtkCallbackCommand> Error, Warning;
  explicit Messages(vtkObject* o)
  {
    this->Error->SetClientData(this);
    this->Warning->SetClientData(this);
    this->Error->SetCallback([](vtkObject*, unsigned long, void* cd, void* data) {
      auto* self = static_cast<Messages*>(cd);
      ++self->Errors;
      self->Text += data ? static_cast<const char*>(data) : "";
    });
    this->Warning->SetCallback([](vtkObject*, unsigned long, void* cd, void* data) {
      auto* self = static_cast<Messages*>(cd);
      ++self->Warnings;
      self->Text += data ? static_cast<const char*>(data) : "";
    });
    o->AddObserver(vtkCommand::ErrorEvent, this->Error);
    o->AddObserver(vtkCommand::WarningEvent, this->Warning);
  }
};

class ScopedEnv
{
public:
  ScopedEnv(const char* name, const char* value)
    : Name(name)
  {
    const char* old = std::getenv(name);
    this->Had = old != nullptr;
    if (old)
    {
      this->Old = old;
    }
    setenv(name, value, 1);
  }
  ~ScopedEnv()
  {
    if (this->Had)
    {
      setenv(this->Name.c_str(), this->Old.c_str(), 1);
    }
    else
    {
      unsetenv(this->Name.c_str());
    }
  }

private:
  std::string Name, Old;
  bool Had = false;
};

class Reliability : public ::testing::TestWithParam<int>
{
protected:
  vtkSmartPointer<vtkInformationAmbientOcclusion> Make(int subdivision = 1, int resolution = 96)
  {
    auto f = itaotest::MakeFilter(this->GetParam(), subdivision, resolution);
    return f;
  }
  /// Runs `f` on `input`; the output is a copy that survives the filter.
  vtkSmartPointer<vtkPolyData> Run(vtkInformationAmbientOcclusion* f, vtkDataObject* input)
  {
    f->SetInputData(input);
    f->Update();
    auto out = vtkSmartPointer<vtkPolyData>::New();
    out->ShallowCopy(f->GetOutput(0));
    return out;
  }
};


vtkSmartPointer<vtkPolyData> UnitBox(int n = 2)
{
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  return itaotest::Box(lo, hi, n);
}

/// An open-top box (no +z face) with a small box standing inside: a scene
/// with a real AO gradient, in double coordinates.
vtkSmartPointer<vtkPolyData> OpenBoxScene()
{
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkCellArray> polys;
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  itaotest::AddBoxQuads(pts, polys, lo, hi, 3);
  const double slo[3] = { -0.3, -0.3, -1 }, shi[3] = { 0.3, 0.3, 0.2 };
  itaotest::AddBoxQuads(pts, polys, slo, shi, 2);
  // Drop the outer box's +z face (cells 9*5 .. 9*6-1: axis 2, side 1).
  vtkNew<vtkCellArray> kept;
  vtkNew<vtkIdList> ids;
  polys->InitTraversal();
  for (vtkIdType c = 0; polys->GetNextCell(ids); ++c)
  {
    if (c < 45 || c >= 54)
    {
      kept->InsertNextCell(ids);
    }
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(pts);
  pd->SetPolys(kept);
  return pd;
}

void ExpectValidArrays(vtkPolyData* out, vtkIdType nc, vtkIdType np)
{
  ASSERT_NE(out->GetCellData()->GetArray("PMI"), nullptr);
  EXPECT_EQ(CellArray(out, "PMI").size(), static_cast<std::size_t>(nc));
  EXPECT_EQ(CellArray(out, "InformationAO").size(), static_cast<std::size_t>(nc));
  EXPECT_EQ(CellArray(out, "VisibleArea").size(), static_cast<std::size_t>(nc));
  EXPECT_EQ(PointArray(out, "PMI").size(), static_cast<std::size_t>(np));
  EXPECT_EQ(PointArray(out, "InformationAO").size(), static_cast<std::size_t>(np));
  for (double a : CellArray(out, "InformationAO"))
  {
    EXPECT_GE(a, 0.0);
    EXPECT_LE(a, 1.0);
  }
}

} // namespace

// Empty polydata, points without cells, only vertices, only lines: arrays
// sized to the input, no error, a warning except for the truly empty input.
TEST_P(Reliability, EmptyAndSurfacelessInputs)
{
  vtkNew<vtkPoints> pts;
  for (int i = 0; i < 5; ++i)
  {
    pts->InsertNextPoint(i, i * i, 1.0 - i);
  }
  vtkNew<vtkPolyData> empty, pointsOnly, vertsOnly, linesOnly;
  pointsOnly->SetPoints(pts);
  vertsOnly->SetPoints(pts);
  linesOnly->SetPoints(pts);
  vtkNew<vtkCellArray> verts, lines;
  for (vtkIdType i = 0; i < 5; ++i)
  {
    verts->InsertNextCell(1, &i);
  }
  const vtkIdType line[5] = { 0, 1, 2, 3, 4 };
  lines->InsertNextCell(5, line);
  lines->InsertNextCell(2, line);
  vertsOnly->SetVerts(verts);
  linesOnly->SetLines(lines);

  struct Case
  {
    vtkPolyData* In;
    bool Warns;
  } cases[] = { { empty, false }, { pointsOnly, true }, { vertsOnly, true }, { linesOnly, true } };
  for (const Case& c : cases)
  {
    auto f = this->Make();
    Messages m(f);
    auto out = this->Run(f, c.In);
    EXPECT_EQ(m.Errors, 0) << m.Text;
    EXPECT_EQ(m.Warnings, c.Warns ? 1 : 0) << m.Text;
    if (c.Warns)
    {
      EXPECT_NE(m.Text.find("nothing to occlude"), std::string::npos) << m.Text;
    }
    ExpectValidArrays(out, c.In->GetNumberOfCells(), c.In->GetNumberOfPoints());
    for (double v : CellArray(out, "PMI"))
    {
      EXPECT_TRUE(std::isnan(v));
    }
    EXPECT_EQ(FieldValue(out, "BestViewpoint"), -1.0);
    EXPECT_EQ(f->GetOutput(1)->GetNumberOfPoints(), 0);
  }
}

// Vertices, lines, a triangle, quads, a concave polygon and a triangle strip
// in one mesh: the surface cells are computed, the concave polygon covers its
// own region (the same visible area as its explicit triangles).
TEST_P(Reliability, MixedCellsWithAConcavePolygon)
{
  auto build = [](bool polygon) {
    auto pd = UnitBox(2);
    vtkPoints* pts = pd->GetPoints();
    // An L-shaped (concave) hexagon floating above the box at z = 1.5.
    const double L[6][2] = { { -0.8, -0.8 }, { 0.8, -0.8 }, { 0.8, -0.2 }, { -0.2, -0.2 },
      { -0.2, 0.8 }, { -0.8, 0.8 } };
    vtkIdType ids[6];
    for (int k = 0; k < 6; ++k)
    {
      ids[k] = pts->InsertNextPoint(L[k][0], L[k][1], 1.5);
    }
    vtkCellArray* polys = pd->GetPolys();
    if (polygon)
    {
      polys->InsertNextCell(6, ids);
    }
    else
    {
      const vtkIdType t[4][3] = { { ids[0], ids[1], ids[2] }, { ids[0], ids[2], ids[3] },
        { ids[0], ids[3], ids[4] }, { ids[0], ids[4], ids[5] } };
      for (const auto& tri : t)
      {
        polys->InsertNextCell(3, tri);
      }
    }
    // A triangle below the box, a strip beside it, vertices and a line.
    const vtkIdType a = pts->InsertNextPoint(-0.5, -0.5, -1.6), b = pts->InsertNextPoint(0.5, -0.5, -1.6),
                    c = pts->InsertNextPoint(0.0, 0.5, -1.6);
    const vtkIdType tri[3] = { a, c, b };
    polys->InsertNextCell(3, tri);
    vtkNew<vtkCellArray> strips, verts, lines;
    vtkIdType s[5];
    for (int k = 0; k < 5; ++k)
    {
      s[k] = pts->InsertNextPoint(1.6, -0.8 + 0.4 * k, k % 2 ? 0.5 : -0.5);
    }
    strips->InsertNextCell(5, s);
    const vtkIdType v[2] = { a, b };
    verts->InsertNextCell(2, v);
    lines->InsertNextCell(2, v);
    pd->SetStrips(strips);
    pd->SetVerts(verts);
    pd->SetLines(lines);
    return pd;
  };
  auto withPolygon = build(true), withTriangles = build(false);
  ASSERT_EQ(withPolygon->GetCellType(2 + 24), VTK_POLYGON);
  auto o1 = this->Run(this->Make(2, 160), withPolygon);
  auto o2 = this->Run(this->Make(2, 160), withTriangles);
  const vtkIdType nc = withPolygon->GetNumberOfCells();
  ExpectValidArrays(o1, nc, withPolygon->GetNumberOfPoints());
  const auto va1 = CellArray(o1, "VisibleArea"), va2 = CellArray(o2, "VisibleArea");
  const auto pmi1 = CellArray(o1, "PMI");
  // verts (1 cell), lines (1), polys: 24 box quads + polygon + triangle, strips (1).
  ASSERT_EQ(nc, 1 + 1 + 24 + 1 + 1 + 1);
  for (int c = 0; c < 2; ++c)
  {
    EXPECT_TRUE(std::isnan(pmi1[c]));
    EXPECT_EQ(va1[c], 0.0);
  }
  for (vtkIdType c = 2; c < nc; ++c)
  {
    EXPECT_TRUE(std::isfinite(pmi1[c])) << c;
    EXPECT_GT(va1[c], 0.0) << c;
  }
  const double polygonArea = va1[26];
  const double trianglesArea = va2[26] + va2[27] + va2[28] + va2[29];
  std::printf("concave polygon visible area %.6g, as 4 triangles %.6g\n", polygonArea, trianglesArea);
  EXPECT_NEAR(polygonArea, trianglesArea, 0.02 * trianglesArea);
}

// Zero-area and repeated-point triangles are never seen; cells with NaN or
// infinite coordinates are skipped and counted in a warning; the rest is
// exactly what it is without them.
TEST_P(Reliability, DegenerateAndNonFiniteCells)
{
  auto box = UnitBox(2);
  auto ref = this->Run(this->Make(), box);
  const auto pmiRef = CellArray(ref, "PMI");

  auto bad = vtkSmartPointer<vtkPolyData>::New();
  bad->DeepCopy(box);
  vtkPoints* pts = bad->GetPoints();
  const double inf = std::numeric_limits<double>::infinity();
  const vtkIdType pn = pts->InsertNextPoint(std::nan(""), 0.0, 0.0);
  const vtkIdType pi = pts->InsertNextPoint(0.0, inf, 0.0);
  const vtkIdType pm = pts->InsertNextPoint(0.0, 0.0, -inf);
  vtkCellArray* polys = bad->GetPolys();
  const vtkIdType repeated[3] = { 0, 0, 1 }, collinear[3] = { 0, 1, 2 }; // points 0,1,2: one grid row
  const vtkIdType withNaN[3] = { 0, 1, pn }, withInf[3] = { 3, pi, 4 }, quadInf[4] = { 0, 1, pm, 3 };
  polys->InsertNextCell(3, repeated);
  polys->InsertNextCell(3, collinear);
  polys->InsertNextCell(3, withNaN);
  polys->InsertNextCell(3, withInf);
  polys->InsertNextCell(4, quadInf);
  bad->DeleteCells(); // DeepCopy copied the cell map: rebuild it with the new cells
  ASSERT_EQ(bad->GetCellType(bad->GetNumberOfCells() - 1), VTK_QUAD);
  auto f = this->Make();
  Messages m(f);
  auto out = this->Run(f, bad);
  EXPECT_EQ(m.Errors, 0) << m.Text;
  EXPECT_NE(m.Text.find("3 cell(s) with a non-finite coordinate"), std::string::npos) << m.Text;
  const auto pmi = CellArray(out, "PMI"), va = CellArray(out, "VisibleArea");
  ASSERT_EQ(pmi.size(), pmiRef.size() + 5);
  for (std::size_t c = 0; c < pmiRef.size(); ++c)
  {
    EXPECT_NEAR(pmi[c], pmiRef[c], 1e-12) << c;
  }
  for (std::size_t c = pmiRef.size(); c < pmi.size(); ++c)
  {
    EXPECT_TRUE(std::isnan(pmi[c])) << c;
    EXPECT_EQ(va[c], 0.0) << c;
  }
  // The non-finite points get no value either.
  const auto pao = PointArray(out, "InformationAO");
  EXPECT_EQ(pao[pn], 0.0);
  EXPECT_TRUE(std::isnan(PointArray(out, "PMI")[pi]));
}

// Every face twice (once with the same winding, once reversed: coincident and
// double-sided geometry): the same arrays on every run; the pair's total
// visible area is that of the single face.
TEST_P(Reliability, CoincidentFacesAreDeterministic)
{
  auto box = UnitBox(2);
  const vtkIdType n = box->GetNumberOfCells();
  auto doubled = vtkSmartPointer<vtkPolyData>::New();
  doubled->DeepCopy(box);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < n; ++c)
  {
    box->GetCellPoints(c, ids);
    if (c % 2)
    {
      std::reverse(ids->GetPointer(0), ids->GetPointer(0) + ids->GetNumberOfIds());
    }
    doubled->GetPolys()->InsertNextCell(ids);
  }
  doubled->DeleteCells(); // DeepCopy copied the cell map: rebuild it with the new cells
  ASSERT_EQ(doubled->GetCellType(2 * n - 1), VTK_QUAD);
  auto make = [this](int estimator) {
    auto f = this->Make();
    f->SetAreaEstimator(estimator);
    return f;
  };
  for (int estimator : { vtkInformationAmbientOcclusion::PIXELS,
         vtkInformationAmbientOcclusion::ANALYTIC })
  {
  // The single box is closed: rendered two-sided, as the doubled one is.
  setenv("ITAO_GL_CULL_CLOSED", "0", 1);
  auto single = this->Run(make(estimator), box);
  unsetenv("ITAO_GL_CULL_CLOSED");
  std::vector<double> first;
  for (int run = 0; run < 3; ++run)
  {
    auto out = this->Run(make(estimator), doubled);
    const auto pmi = CellArray(out, "PMI");
    const auto va = CellArray(out, "VisibleArea");
    ASSERT_EQ(pmi.size(), static_cast<std::size_t>(2 * n));
    if (run == 0)
    {
      first = va;
      const auto vaSingle = CellArray(single, "VisibleArea");
      for (vtkIdType c = 0; c < n; ++c)
      {
        if (estimator == vtkInformationAmbientOcclusion::PIXELS)
        {
          // Each pixel shows one of the two copies.
          EXPECT_NEAR(va[c] + va[n + c], vaSingle[c], 1e-9 * vaSingle[c]) << c;
        }
        else
        {
          // The first copy is as visible as the single face (a copy in the
          // same plane does not hide it), and so is the second where it
          // faces the same way; a reversed copy is a back face wherever the
          // first copy is seen, visible where it wins the pixel. Up to
          // grazing views: where the reversed copy of a face wins a pixel at
          // a silhouette edge, the back faces behind that edge see a back
          // face as one sheet with them (measured: at most 1.6 % more).
          EXPECT_NEAR(va[c], vaSingle[c], 0.025 * vaSingle[c]) << c;
          if (c % 2 == 0)
          {
            EXPECT_NEAR(va[n + c], vaSingle[c], 0.025 * vaSingle[c]) << c;
          }
          else
          {
            EXPECT_LE(va[n + c], vaSingle[c] * 1.025) << c;
          }
        }
      }
    }
    else
    {
      for (std::size_t c = 0; c < va.size(); ++c)
      {
        EXPECT_EQ(va[c], first[c]) << "run " << run << " cell " << c;
      }
    }
  }
  }
}

// Scaled by 1e-6 and 1e6, translated by 1e7 (double points): the same
// InformationAO as the unit-scale scene.
TEST_P(Reliability, HugeAndTinyCoordinates)
{
  auto unit = OpenBoxScene();
  auto ref = this->Run(this->Make(1, 128), unit);
  const auto aoRef = CellArray(ref, "InformationAO");
  ASSERT_FALSE(aoRef.empty());
  const double aoSpan = *std::max_element(aoRef.begin(), aoRef.end()) -
    *std::min_element(aoRef.begin(), aoRef.end());
  EXPECT_GT(aoSpan, 0.3) << "the scene should have an AO gradient";
  struct T
  {
    double Scale, Shift;
  } transforms[] = { { 1e-6, 0.0 }, { 1e6, 0.0 }, { 1.0, 1e7 }, { 1e6, 1e7 } };
  for (const T& t : transforms)
  {
    auto moved = vtkSmartPointer<vtkPolyData>::New();
    moved->DeepCopy(unit);
    vtkPoints* pts = moved->GetPoints();
    for (vtkIdType p = 0; p < pts->GetNumberOfPoints(); ++p)
    {
      double x[3];
      pts->GetPoint(p, x);
      pts->SetPoint(p, t.Scale * x[0] + t.Shift, t.Scale * x[1] - t.Shift, t.Scale * x[2] + t.Shift);
    }
    auto out = this->Run(this->Make(1, 128), moved);
    const auto ao = CellArray(out, "InformationAO");
    ASSERT_EQ(ao.size(), aoRef.size());
    double maxDiff = 0.0;
    for (std::size_t c = 0; c < ao.size(); ++c)
    {
      maxDiff = std::max(maxDiff, std::fabs(ao[c] - aoRef[c]));
    }
    std::printf("scale %g shift %g: max |InformationAO - unit| = %.3g\n", t.Scale, t.Shift, maxDiff);
    EXPECT_LE(maxDiff, 1e-3) << "scale " << t.Scale << " shift " << t.Shift;
  }
}

// Resolution 16 and 4096, ViewpointSubdivision 0 and 5, DistanceFactor at its
// minimum: sensible results; out-of-range values are clamped.
TEST_P(Reliability, PropertyExtremes)
{
  auto f = this->Make();
  f->SetResolution(8);
  EXPECT_EQ(f->GetResolution(), 16);
  f->SetResolution(100000);
  EXPECT_EQ(f->GetResolution(), 4096);
  f->SetViewpointSubdivision(9);
  EXPECT_EQ(f->GetViewpointSubdivision(), 5);
  f->SetDistanceFactor(1.0);
  EXPECT_EQ(f->GetDistanceFactor(), 1.001);

  auto box = UnitBox(1);
  auto total = [](vtkPolyData* out) {
    const auto va = CellArray(out, "VisibleArea");
    return std::accumulate(va.begin(), va.end(), 0.0);
  };
  // Resolution: the total visible area converges (solid-angle weighting).
  auto o16 = this->Run(this->Make(0, 16), box);
  auto o512 = this->Run(this->Make(0, 512), box);
  auto o4096 = this->Run(this->Make(0, 4096), box);
  ExpectValidArrays(o4096, 6, box->GetNumberOfPoints());
  const double a16 = total(o16), a512 = total(o512), a4096 = total(o4096);
  std::printf("box visible area, 12 views: R16 %.6g R512 %.6g R4096 %.6g\n", a16, a512, a4096);
  EXPECT_NEAR(a4096, a512, 0.01 * a4096);
  EXPECT_NEAR(a16, a4096, 0.15 * a4096);

  // Subdivision 5 (10242 views) at the smallest resolution.
  auto g = this->Make(5, 16);
  g->SetInputData(box);
  g->Update();
  ExpectValidArrays(g->GetOutput(0), 6, box->GetNumberOfPoints());
  ASSERT_EQ(g->GetOutput(1)->GetNumberOfPoints(), 10242);
  const auto pv = PointArray(g->GetOutput(1), "ViewpointProbability");
  const auto vmi = PointArray(g->GetOutput(1), "VMI");
  double sum = 0.0, mi = 0.0;
  for (std::size_t v = 0; v < pv.size(); ++v)
  {
    sum += pv[v];
    mi += pv[v] * vmi[v];
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
  EXPECT_NEAR(mi, FieldValue(g->GetOutput(0), "MutualInformation"), 1e-9);

  // DistanceFactor 1.001: cameras on the bounding sphere still see every face.
  auto near = this->Make(1, 64);
  near->SetDistanceFactor(1.001);
  auto on = this->Run(near, box);
  ExpectValidArrays(on, 6, box->GetNumberOfPoints());
  for (double p : CellArray(on, "PMI"))
  {
    EXPECT_TRUE(std::isfinite(p));
  }
}

// Two blocks where one hides the other: one scene. The hidden block gets its
// own (never-seen) arrays; the result equals that of the appended polydata.
// An image block (hidden too) is replaced by its surface and joins the scene.
TEST_P(Reliability, CompositeBlocksOccludeEachOther)
{
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  const double ilo[3] = { -0.4, -0.4, -0.4 }, ihi[3] = { 0.4, 0.4, 0.4 };
  auto outer = itaotest::Box(lo, hi, 2);
  auto inner = itaotest::Box(ilo, ihi, 1);
  vtkNew<vtkAppendPolyData> append;
  append->AddInputData(outer);
  append->AddInputData(inner);
  append->Update();
  auto together = this->Run(this->Make(), append->GetOutput());
  const auto pmiTogether = CellArray(together, "PMI");

  // Alone, the inner box is seen everywhere.
  auto alone = this->Run(this->Make(), inner);
  for (double p : CellArray(alone, "PMI"))
  {
    EXPECT_TRUE(std::isfinite(p));
  }

  vtkNew<vtkMultiBlockDataSet> mb;
  mb->SetBlock(0, outer);
  mb->SetBlock(1, inner);
  vtkNew<vtkImageData> image; // not polydata: replaced by its surface, hidden in the inner box
  image->SetDimensions(2, 2, 2);
  image->SetOrigin(-0.3, -0.3, -0.3);
  image->SetSpacing(0.2, 0.2, 0.2);
  mb->SetBlock(2, image);
  vtkNew<vtkPartitionedDataSetCollection> pdc;
  vtkNew<vtkPartitionedDataSet> p0, p1;
  p0->SetPartition(0, outer);
  p1->SetPartition(0, inner);
  pdc->SetPartitionedDataSet(0, p0);
  pdc->SetPartitionedDataSet(1, p1);

  for (vtkDataObject* input : { static_cast<vtkDataObject*>(mb), static_cast<vtkDataObject*>(pdc) })
  {
    auto f = this->Make();
    Messages m(f);
    f->SetInputData(input);
    f->Update();
    EXPECT_EQ(m.Errors, 0) << m.Text;
    vtkDataObject* out = f->GetOutputDataObject(0);
    ASSERT_TRUE(out->IsA(input->GetClassName())) << out->GetClassName();
    EXPECT_TRUE(vtkPolyData::SafeDownCast(f->GetOutputDataObject(1)));
    vtkPolyData *o0 = nullptr, *o1 = nullptr;
    if (auto* omb = vtkMultiBlockDataSet::SafeDownCast(out))
    {
      ASSERT_EQ(omb->GetNumberOfBlocks(), 3u);
      o0 = vtkPolyData::SafeDownCast(omb->GetBlock(0));
      o1 = vtkPolyData::SafeDownCast(omb->GetBlock(1));
      auto* o2 = vtkPolyData::SafeDownCast(omb->GetBlock(2));
      ASSERT_NE(o2, nullptr) << "the image block is replaced by its surface";
      ExpectValidArrays(o2, 6, 8);
      for (double p : CellArray(o2, "PMI"))
      {
        EXPECT_TRUE(std::isnan(p)) << "the image's surface is hidden in the inner box";
      }
    }
    else
    {
      auto* opdc = vtkPartitionedDataSetCollection::SafeDownCast(out);
      ASSERT_EQ(opdc->GetNumberOfPartitionedDataSets(), 2u);
      o0 = vtkPolyData::SafeDownCast(opdc->GetPartition(0, 0));
      o1 = vtkPolyData::SafeDownCast(opdc->GetPartition(1, 0));
    }
    ASSERT_TRUE(o0 && o1);
    ExpectValidArrays(o0, outer->GetNumberOfCells(), outer->GetNumberOfPoints());
    ExpectValidArrays(o1, inner->GetNumberOfCells(), inner->GetNumberOfPoints());
    const auto pmi0 = CellArray(o0, "PMI"), pmi1 = CellArray(o1, "PMI");
    for (std::size_t c = 0; c < pmi0.size(); ++c)
    {
      EXPECT_EQ(pmi0[c], pmiTogether[c]) << c;
    }
    for (std::size_t c = 0; c < pmi1.size(); ++c)
    {
      EXPECT_TRUE(std::isnan(pmi1[c])) << "the inner box is hidden by the outer block, cell " << c;
      EXPECT_EQ(CellArray(o1, "VisibleArea")[c], 0.0);
    }
    EXPECT_EQ(FieldValue(o1, "MutualInformation"), FieldValue(together, "MutualInformation"));
  }
}

INSTANTIATE_TEST_SUITE_P(ITAO, Reliability,
  ::testing::Values(vtkInformationAmbientOcclusion::OSMESA, vtkInformationAmbientOcclusion::EMBREE),
  itaotest::BackendParamName);

// A missing OSMesa library: a clear error naming the package, the geometry
// passes through without AO arrays; Embree is unaffected; itao says what to
// install.
TEST(MissingOSMesa, ClearErrorEmbreeUnaffectedCliHint)
{
  ScopedEnv env("ITAO_OSMESA_LIBRARY", "/nonexistent/libOSMesa.so");
  auto box = UnitBox(1);
  {
    vtkNew<vtkInformationAmbientOcclusion> f;
    f->SetBackendToOSMesa();
    f->SetViewpointSubdivision(0);
    f->SetResolution(32);
    Messages m(f);
    f->SetInputData(box);
    f->Update();
    EXPECT_EQ(m.Errors, 1) << m.Text;
    EXPECT_NE(m.Text.find("/nonexistent/libOSMesa.so"), std::string::npos) << m.Text;
    EXPECT_NE(m.Text.find("libosmesa6"), std::string::npos) << m.Text;
    EXPECT_NE(m.Text.find("Embree"), std::string::npos) << m.Text;
    EXPECT_EQ(f->GetOutput(0)->GetNumberOfCells(), 6);
    EXPECT_EQ(f->GetOutput(0)->GetCellData()->GetArray("PMI"), nullptr);
  }
  {
    vtkNew<vtkInformationAmbientOcclusion> f;
    f->SetBackendToEmbree();
    f->SetViewpointSubdivision(0);
    f->SetResolution(32);
    Messages m(f);
    f->SetInputData(box);
    f->Update();
    EXPECT_EQ(m.Errors, 0) << m.Text;
    for (double p : CellArray(f->GetOutput(0), "PMI"))
    {
      EXPECT_TRUE(std::isfinite(p));
    }
    EXPECT_EQ(CellArray(f->GetOutput(0), "PMI").size(), 6u);
  }
  {
    const std::string out = std::string(ITAO_TEST_OUTPUT_DIR) + "/missing-osmesa.vtp";
    std::remove(out.c_str());
    const std::string cmd = std::string("\"") + ITAO_EXECUTABLE + "\" \"" +
      itaotest::DataFile("cup.obj") + "\" -q --backend osmesa --subdivision 0 --resolution 32 -o \"" + out +
      "\" 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string text;
    char buf[512];
    while (std::fgets(buf, sizeof buf, p))
    {
      text += buf;
    }
    const int status = pclose(p);
    EXPECT_EQ(WEXITSTATUS(status), 1) << text;
    EXPECT_NE(text.find("apt-get install libosmesa6"), std::string::npos) << text;
    EXPECT_EQ(std::fopen(out.c_str(), "r"), nullptr) << "nothing must be written";
  }
}
