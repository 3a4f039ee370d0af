// Viewpoint importance through the filter (paper section 4): best views on a
// cube and a plate, Custom weights (list and input port 1), saliency on a
// cube's creases, the identity in every mode, and bad custom weights.
// Every test runs with both visibility backends.
#include "ITAOTestUtilities.h"

#include "itaoTypes.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkIntArray.h"
#include "vtkTriangleFilter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using itaotest::CellArray;
using itaotest::FieldValue;
using itaotest::PointArray;

namespace
{

class Importance : public ::testing::TestWithParam<int>
{
protected:
  bool Computed = false;
  vtkSmartPointer<vtkInformationAmbientOcclusion> Make(int subdivision, int resolution)
  {
    auto f = itaotest::MakeFilter(this->GetParam(), subdivision, resolution);
    return f;
  }
  vtkPolyData* Run(vtkInformationAmbientOcclusion* f, vtkPolyData* input)
  {
    f->SetInputData(input);
    f->Update();
    vtkPolyData* out = f->GetOutput(0);
    this->Computed = out->GetCellData()->GetArray("PMI") != nullptr &&
      f->GetOutput(1)->GetNumberOfPoints() > 0;
    EXPECT_TRUE(this->Computed) << "the filter computed nothing";
    return out;
  }
};


vtkSmartPointer<vtkPolyData> Triangulated(vtkPolyData* pd)
{
  vtkNew<vtkTriangleFilter> t;
  t->SetInputData(pd);
  t->Update();
  vtkSmartPointer<vtkPolyData> out = t->GetOutput();
  return out;
}

/// Unit direction of viewpoint v from the viewpoint output (centre = mean of the points).
void ViewDirection(vtkPolyData* views, vtkIdType v, double d[3])
{
  double c[3] = { 0, 0, 0 }, x[3];
  const vtkIdType n = views->GetNumberOfPoints();
  for (vtkIdType i = 0; i < n; ++i)
  {
    views->GetPoint(i, x);
    for (int k = 0; k < 3; ++k)
    {
      c[k] += x[k] / n;
    }
  }
  views->GetPoint(v, x);
  const double dx[3] = { x[0] - c[0], x[1] - c[1], x[2] - c[2] };
  const double len = std::sqrt(dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]);
  for (int k = 0; k < 3; ++k)
  {
    d[k] = dx[k] / len;
  }
}

/// Counts the filter's error events.
struct ErrorCounter
{
  int Count = 0;
  vtkNew<vtkCallbackCommand> Command;
  explicit ErrorCounter(vtkObject* o)
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback(
      [](vtkObject*, unsigned long, void* cd, void*) { ++static_cast<ErrorCounter*>(cd)->Count; });
    o->AddObserver(vtkCommand::ErrorEvent, this->Command);
  }
};

/// Bitwise-equal arrays, NaN equal to NaN (never-seen cells).
bool Same(const std::vector<double>& a, const std::vector<double>& b)
{
  if (a.size() != b.size() || a.empty())
  {
    return false;
  }
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    if (!(a[i] == b[i]) && !(std::isnan(a[i]) && std::isnan(b[i])))
    {
      return false;
    }
  }
  return true;
}

std::vector<int> Ranks(vtkPolyData* views)
{
  std::vector<int> r;
  vtkIntArray* a = vtkIntArray::SafeDownCast(views->GetPointData()->GetArray("BestViewRank"));
  for (vtkIdType i = 0; a && i < a->GetNumberOfTuples(); ++i)
  {
    r.push_back(a->GetValue(i));
  }
  return r;
}

} // namespace

// A cube of 6 faces x 2 triangles: the best view (min VMI) sees three faces
// evenly, from a corner direction (+-1, +-1, +-1)/sqrt(3). No icosphere vertex
// lies exactly on a corner direction (the subdivided icosahedron never has a
// vertex at its faces' centres, which is where the corner directions are), so
// the test asserts that the best view is nearer a corner direction than any
// axis direction and that all three of its components are substantial: an
// axis view sees one face, an edge view two, both have a higher VMI.
TEST_P(Importance, CubeBestViewIsACornerDirection)
{
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  auto cube = Triangulated(itaotest::Box(lo, hi, 1));
  ASSERT_EQ(cube->GetNumberOfCells(), 12);
  for (int level : { 1, 2 })
  {
    auto f = this->Make(level, 128);
    this->Run(f, cube);
    ASSERT_TRUE(this->Computed);
    vtkPolyData* views = f->GetOutput(1);
    const int best = static_cast<int>(FieldValue(f->GetOutput(0), "BestViewpoint"));
    ASSERT_GE(best, 0);
    double d[3];
    ViewDirection(views, best, d);
    const double ax = std::fabs(d[0]), ay = std::fabs(d[1]), az = std::fabs(d[2]);
    const double cornerCos = (ax + ay + az) / std::sqrt(3.0);
    const double axisCos = std::max({ ax, ay, az });
    std::printf("level %d: best view %d direction (%.3f, %.3f, %.3f), cos to corner %.3f, to "
                "axis %.3f\n",
      level, best, d[0], d[1], d[2], cornerCos, axisCos);
    EXPECT_GT(cornerCos, axisCos);
    EXPECT_GT(std::min({ ax, ay, az }), 0.25);
    // And an axis-nearest view has a higher VMI than the best.
    const auto vmi = PointArray(views, "VMI");
    for (vtkIdType v = 0; v < views->GetNumberOfPoints(); ++v)
    {
      double e[3];
      ViewDirection(views, v, e);
      if (std::max({ std::fabs(e[0]), std::fabs(e[1]), std::fabs(e[2]) }) > 0.99)
      {
        EXPECT_GT(vmi[v], vmi[best] + 0.1) << "axis view " << v;
      }
    }
  }
}

// BestViews with N = 2 on a thin square plate: the second view completes the
// first one with the other large face, so the two are on opposite sides.
TEST_P(Importance, PlateBestTwoViewsAreOnOppositeSides)
{
  const double lo[3] = { -1, -1, -0.02 }, hi[3] = { 1, 1, 0.02 };
  auto plate = itaotest::Box(lo, hi, 2);
  auto f = this->Make(2, 128);
  f->SetImportanceMode(vtkInformationAmbientOcclusion::BEST_VIEWS);
  f->SetNumberOfBestViews(2);
  this->Run(f, plate);
  ASSERT_TRUE(this->Computed);
  vtkPolyData* views = f->GetOutput(1);
  const auto rank = Ranks(views);
  ASSERT_EQ(rank.size(), 162u);
  int first = -1, second = -1, others = 0;
  for (int v = 0; v < 162; ++v)
  {
    first = rank[v] == 1 ? v : first;
    second = rank[v] == 2 ? v : second;
    others += rank[v] > 2;
  }
  ASSERT_GE(first, 0);
  ASSERT_GE(second, 0);
  EXPECT_EQ(others, 0);
  double d1[3], d2[3];
  ViewDirection(views, first, d1);
  ViewDirection(views, second, d2);
  std::printf("plate: views %d (z = %.3f) and %d (z = %.3f)\n", first, d1[2], second, d2[2]);
  EXPECT_LT(d1[2] * d2[2], 0.0);
  // Importance: the two selected views share 0.99, the 160 others the
  // default floor of 0.01 (a share of the total).
  const auto imp = PointArray(views, "Importance");
  const auto pv = PointArray(views, "ViewpointProbability");
  EXPECT_NEAR(imp[first], 0.99 / 2, 1e-12);
  EXPECT_NEAR(imp[second], 0.99 / 2, 1e-12);
  EXPECT_NEAR(imp[(first + 1 == second ? second + 1 : first + 1) % 162], 0.01 / 160, 1e-12);
  EXPECT_EQ(imp, pv);
}

// Uniform and Custom with all-equal weights give identical arrays, whether the
// weights are a list or points with an `Importance` array on input port 1
// (absolute positions: the filter's own viewpoint output; or directions).
TEST_P(Importance, UniformEqualsCustomWithEqualWeights)
{
  auto cup = itaotest::ReadOBJ("cup.obj");
  ASSERT_GT(cup->GetNumberOfCells(), 100);
  auto uniform = this->Make(1, 64);
  uniform->SetImportanceMode(vtkInformationAmbientOcclusion::UNIFORM);
  vtkPolyData* u = this->Run(uniform, cup);
  ASSERT_TRUE(this->Computed);
  vtkPolyData* uViews = uniform->GetOutput(1);

  auto list = this->Make(1, 64);
  list->SetImportanceMode(vtkInformationAmbientOcclusion::CUSTOM);
  list->SetNumberOfViewpointWeights(42);
  for (int v = 0; v < 42; ++v)
  {
    list->SetViewpointWeight(v, 3.0);
  }
  // Points at the viewpoint positions, importance 2 (a power of two: the
  // scaled sums round exactly like the unit ones).
  vtkNew<vtkPolyData> absolute;
  absolute->SetPoints(uViews->GetPoints());
  vtkNew<vtkDoubleArray> two;
  two->SetName("Importance");
  two->SetNumberOfTuples(42);
  two->Fill(2.0);
  absolute->GetPointData()->AddArray(two);
  auto viaPositions = this->Make(1, 64);
  viaPositions->SetImportanceMode(vtkInformationAmbientOcclusion::CUSTOM);
  viaPositions->CustomViewpointPositionsAbsoluteOn();
  viaPositions->SetViewpointImportanceData(absolute);
  // Directions (unit icosphere, reversed order): the nearest-viewpoint mapping.
  std::vector<double> dirs;
  std::vector<uint32_t> tris;
  itao::MakeIcosphere(1, dirs, tris);
  vtkNew<vtkPoints> dp;
  for (int v = 41; v >= 0; --v)
  {
    dp->InsertNextPoint(5 * dirs[3 * v], 5 * dirs[3 * v + 1], 5 * dirs[3 * v + 2]);
  }
  vtkNew<vtkPolyData> directions;
  directions->SetPoints(dp);
  directions->GetPointData()->AddArray(two);
  auto viaDirections = this->Make(1, 64);
  viaDirections->SetImportanceMode(vtkInformationAmbientOcclusion::CUSTOM);
  viaDirections->SetViewpointImportanceData(directions);

  for (vtkInformationAmbientOcclusion* f : { list.Get(), viaPositions.Get(), viaDirections.Get() })
  {
    vtkPolyData* c = this->Run(f, cup);
    ASSERT_TRUE(this->Computed);
    vtkPolyData* cViews = f->GetOutput(1);
    for (const char* name : { "PMI", "InformationAO", "VisibleArea" })
    {
      EXPECT_TRUE(Same(CellArray(c, name), CellArray(u, name))) << name;
    }
    EXPECT_TRUE(Same(PointArray(c, "InformationAO"), PointArray(u, "InformationAO")));
    EXPECT_TRUE(Same(PointArray(c, "PMI"), PointArray(u, "PMI")));
    for (const char* name : { "VMI", "ViewpointProbability", "Importance", "ViewpointEntropy" })
    {
      EXPECT_TRUE(Same(PointArray(cViews, name), PointArray(uViews, name))) << name;
    }
    EXPECT_EQ(FieldValue(c, "MutualInformation"), FieldValue(u, "MutualInformation"));
  }
  EXPECT_NEAR(PointArray(uViews, "Importance")[7], 1.0 / 42, 1e-15);
}

// All the importance on one view: the cells it cannot see get InformationAO 0
// (p(o) = 0), the cells it sees are fully bright (p(v|o) = p(v) = 1, PMI 0).
TEST_P(Importance, CustomOnOneViewLightsWhatItSees)
{
  const double lo[3] = { -0.5, -0.5, -0.5 }, hi[3] = { 0.5, 0.5, 0.5 };
  auto cube = itaotest::Box(lo, hi, 4);
  auto f = this->Make(1, 128);
  f->SetImportanceMode(vtkInformationAmbientOcclusion::CUSTOM);
  const int chosen = 9;
  f->SetNumberOfViewpointWeights(42);
  f->SetViewpointWeight(chosen, 1.0);
  vtkPolyData* out = this->Run(f, cube);
  ASSERT_TRUE(this->Computed);
  vtkPolyData* views = f->GetOutput(1);
  double d[3];
  ViewDirection(views, chosen, d);
  // A face with outward normal n is in front of the eye (distance 3 x the
  // bounding radius sqrt(3)/2) when 3 (sqrt(3)/2) d.n > 1/2. Cells touching a
  // face border are left out: their edges are shared with other faces.
  const auto ao = CellArray(out, "InformationAO");
  const auto pmi = CellArray(out, "PMI");
  int lit = 0, dark = 0;
  for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
  {
    double x[3];
    itaotest::CellCentroid(out, c, x);
    int axis = 0;
    for (int k = 1; k < 3; ++k)
    {
      axis = std::fabs(x[k]) > std::fabs(x[axis]) ? k : axis;
    }
    bool border = false;
    for (int k = 0; k < 3; ++k)
    {
      border = border || (k != axis && std::fabs(x[k]) > 0.3);
    }
    if (border)
    {
      continue;
    }
    const double facing = d[axis] * (x[axis] > 0 ? 1 : -1) * 3 * std::sqrt(3.0) / 2;
    if (facing > 0.5 + 0.2)
    {
      EXPECT_FLOAT_EQ(ao[c], 1.0f) << "cell " << c;
      EXPECT_NEAR(pmi[c], 0.0, 1e-12);
      ++lit;
    }
    else if (facing < 0.5 - 0.2)
    {
      EXPECT_EQ(ao[c], 0.0) << "cell " << c;
      EXPECT_TRUE(std::isnan(pmi[c]));
      ++dark;
    }
  }
  std::printf("view %d (%.3f, %.3f, %.3f): %d lit and %d dark interior cells\n", chosen, d[0],
    d[1], d[2], lit, dark);
  EXPECT_GE(lit, 4);
  EXPECT_GE(dark, 12);
  const auto pv = PointArray(views, "Importance");
  EXPECT_EQ(pv[chosen], 1.0);
}

// Saliency on a subdivided cube: the cells along the creases (one neighbour
// across a 90-degree edge, seen by a different set of views) against the face
// interiors (all neighbours coplanar, nearly the same p(V|o)).
TEST_P(Importance, SaliencyIsHigherOnCreases)
{
  const double lo[3] = { -0.5, -0.5, -0.5 }, hi[3] = { 0.5, 0.5, 0.5 };
  for (bool triangles : { false, true })
  {
    auto box = itaotest::Box(lo, hi, 6);
    auto mesh = triangles ? Triangulated(box) : box;
    auto f = this->Make(2, 128);
    f->ComputeSaliencyOn();
    vtkPolyData* out = this->Run(f, mesh);
    ASSERT_TRUE(this->Computed);
    const auto sal = CellArray(out, "Saliency");
    ASSERT_EQ(sal.size(), static_cast<std::size_t>(mesh->GetNumberOfCells()));
    EXPECT_EQ(PointArray(out, "Saliency").size(), static_cast<std::size_t>(mesh->GetNumberOfPoints()));
    double creaseMin = 1e9, interiorMax = 0, creaseSum = 0, interiorSum = 0;
    int nCrease = 0, nInterior = 0;
    for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
    {
      ASSERT_TRUE(std::isfinite(sal[c]));
      double x[3];
      itaotest::CellCentroid(out, c, x);
      int nearBorder = 0;
      for (int k = 0; k < 3; ++k)
      {
        nearBorder += std::fabs(x[k]) > 0.5 - 1.0 / 6;
      }
      // nearBorder == 1: the centroid is at least one cell away from every
      // crease (a face interior cell).
      // A cell touches a crease when one of its edges lies on one: the edge's
      // midpoint has two extreme coordinates.
      vtkNew<vtkIdList> ids;
      out->GetCellPoints(c, ids);
      bool touches = false;
      for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
      {
        double p[3], q[3];
        out->GetPoint(ids->GetId(k), p);
        out->GetPoint(ids->GetId((k + 1) % ids->GetNumberOfIds()), q);
        int extremes = 0;
        for (int j = 0; j < 3; ++j)
        {
          extremes += std::fabs(std::fabs(0.5 * (p[j] + q[j])) - 0.5) < 1e-9;
        }
        touches = touches || extremes >= 2;
      }
      if (touches)
      {
        creaseMin = std::min(creaseMin, sal[c]);
        creaseSum += sal[c];
        ++nCrease;
      }
      else if (nearBorder == 1)
      {
        interiorMax = std::max(interiorMax, sal[c]);
        interiorSum += sal[c];
        ++nInterior;
      }
    }
    std::printf("%s: crease cells %d (mean %.4f, min %.4f), interior cells %d (mean %.5f, max "
                "%.5f)\n",
      triangles ? "triangles" : "quads", nCrease, creaseSum / nCrease, creaseMin, nInterior,
      interiorSum / nInterior, interiorMax);
    EXPECT_GT(nCrease, 0);
    EXPECT_GT(nInterior, 0);
    EXPECT_GT(creaseMin, interiorMax);
    EXPECT_GT(creaseSum / nCrease, 5 * interiorSum / nInterior);
  }
}

// sum_v p(v) VMI(v) = I(V,O) in every mode (the per-cell side of the identity,
// which needs p(o), is checked on the engine in TestImportanceCore).
TEST_P(Importance, IdentityInEveryMode)
{
  auto cup = itaotest::ReadOBJ("cup.obj");
  for (int mode = vtkInformationAmbientOcclusion::PROJECTED_AREA;
       mode <= vtkInformationAmbientOcclusion::CUSTOM; ++mode)
  {
    auto f = this->Make(1, 64);
    f->SetImportanceMode(mode);
    f->SetNumberOfViewpointWeights(42);
    for (int v = 0; v < 42; ++v)
    {
      f->SetViewpointWeight(v, 1.0 + (v % 5));
    }
    vtkPolyData* out = this->Run(f, cup);
    ASSERT_TRUE(this->Computed);
    vtkPolyData* views = f->GetOutput(1);
    const auto pv = PointArray(views, "Importance");
    const auto vmi = PointArray(views, "VMI");
    ASSERT_EQ(pv.size(), 42u);
    double s = 0.0, sp = 0.0;
    for (std::size_t v = 0; v < 42; ++v)
    {
      s += pv[v] * vmi[v];
      sp += pv[v];
    }
    const double mi = FieldValue(out, "MutualInformation");
    EXPECT_NEAR(sp, 1.0, 1e-12) << "mode " << mode;
    EXPECT_GT(mi, 0.1) << "mode " << mode;
    EXPECT_NEAR(s / mi, 1.0, 1e-9) << "mode " << mode;
    const auto rank = Ranks(views);
    const int selected = static_cast<int>(std::count_if(rank.begin(), rank.end(), [](int r) { return r > 0; }));
    const bool selection = mode == vtkInformationAmbientOcclusion::BEST_VIEWS ||
      mode == vtkInformationAmbientOcclusion::SALIENT_VIEWS;
    EXPECT_EQ(selected, selection ? 4 : 0) << "mode " << mode;
    EXPECT_EQ(out->GetCellData()->GetArray("Saliency") != nullptr,
      mode == vtkInformationAmbientOcclusion::SALIENT_VIEWS)
      << "mode " << mode;
  }
}

// Negative, NaN and all-zero weights, a wrong count, no weights at all, a
// port-1 input without `Importance` and one whose `Importance` is shorter than
// its points: an error, and the mesh passes through.
TEST_P(Importance, BadCustomWeightsAreAnError)
{
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  auto cube = itaotest::Box(lo, hi, 1);
  for (int k = 0; k < 7; ++k)
  {
    auto f = this->Make(0, 32);
    f->SetImportanceMode(vtkInformationAmbientOcclusion::CUSTOM);
    if (k < 4)
    {
      f->SetNumberOfViewpointWeights(k == 3 ? 11 : 12);
      for (int v = 0; v < f->GetNumberOfViewpointWeights(); ++v)
      {
        f->SetViewpointWeight(v, k == 2 ? 0.0 : 1.0);
      }
      if (k < 2)
      {
        f->SetViewpointWeight(5, k == 0 ? -0.5 : std::nan(""));
      }
    }
    vtkNew<vtkPolyData> points;
    if (k >= 5)
    {
      points->SetPoints(cube->GetPoints());
      f->SetViewpointImportanceData(points);
    }
    if (k == 6)
    {
      vtkNew<vtkDoubleArray> shorter;
      shorter->SetName("Importance");
      shorter->SetNumberOfTuples(3);
      shorter->Fill(1.0);
      points->GetPointData()->AddArray(shorter);
    }
    ErrorCounter errors(f); // the observer also keeps the message off the terminal
    f->SetInputData(cube);
    f->Update();
    EXPECT_EQ(errors.Count, 1) << "case " << k;
    vtkPolyData* out = f->GetOutput(0);
    EXPECT_EQ(out->GetNumberOfCells(), cube->GetNumberOfCells()) << "case " << k;
    EXPECT_EQ(out->GetNumberOfPoints(), cube->GetNumberOfPoints()) << "case " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(ITAO, Importance,
  ::testing::Values(vtkInformationAmbientOcclusion::OSMESA, vtkInformationAmbientOcclusion::EMBREE),
  itaotest::BackendParamName);
