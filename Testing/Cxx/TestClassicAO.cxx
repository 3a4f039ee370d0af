// Classic (ray-traced) ambient occlusion, ComputeClassicAO: the sampling set,
// analytic scenes (a plane alone, a plate in a closed box, a floor under a
// square roof against the point-to-rectangle form factor, the roof beyond the
// maximum distance), the cup, determinism, cell types and properties.
#include "ITAOTestUtilities.h"

#include "itaoClassicAO.h"

#include "vtkCellArray.h"
#include "vtkPolyData.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

using itaotest::CellArray;
using itaotest::PointArray;

namespace
{

const double Pi = 3.14159265358979323846;

/// Classic AO only matters here; the cheapest channel settings.
vtkSmartPointer<vtkInformationAmbientOcclusion> Make(int samples = 256, double maxDistance = 0.0)
{
  auto f = vtkSmartPointer<vtkInformationAmbientOcclusion>::New();
  f->SetBackendToEmbree();
  f->SetViewpointSubdivision(0);
  f->SetResolution(32);
  f->ComputeClassicAOOn();
  f->SetClassicAOSamples(samples);
  f->SetClassicAOMaxDistance(maxDistance);
  return f;
}

vtkPolyData* RunFilter(vtkInformationAmbientOcclusion* f, vtkPolyData* input)
{
  f->SetInputData(input);
  f->Update();
  vtkPolyData* out = f->GetOutput(0);
  EXPECT_NE(out->GetCellData()->GetArray("ClassicAO"), nullptr) << "no ClassicAO";
  return out;
}

/// An n x n grid of quads on z = z0 over [lo, hi]^2, normals +Z (or -Z when `down`).
void AddPlane(vtkPoints* pts, vtkCellArray* polys, double lo, double hi, double z0, int n, bool down)
{
  const vtkIdType base = pts->GetNumberOfPoints();
  for (int j = 0; j <= n; ++j)
  {
    for (int i = 0; i <= n; ++i)
    {
      pts->InsertNextPoint(lo + (hi - lo) * i / n, lo + (hi - lo) * j / n, z0);
    }
  }
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      const vtkIdType a = base + j * (n + 1) + i, b = a + 1, c = b + n + 1, d = a + n + 1;
      const vtkIdType up[4] = { a, b, c, d }, dn[4] = { a, d, c, b };
      polys->InsertNextCell(4, down ? dn : up);
    }
  }
}

vtkSmartPointer<vtkPolyData> MakePoly(vtkPoints* pts, vtkCellArray* polys)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(pts);
  pd->SetPolys(polys);
  return pd;
}

/**
 * Form factor from a point (facing +Z) to the parallel rectangle
 * [x1, x2] x [y1, y2] at height h above it (coordinates relative to the
 * point): the corner formula F(X, Y) = 1/(2 pi) (X/sqrt(1+X^2) atan(Y/sqrt(1+X^2))
 * + Y/sqrt(1+Y^2) atan(X/sqrt(1+Y^2))) for a rectangle with one corner above
 * the point, combined by inclusion-exclusion with signs.
 */
double RectangleFormFactor(double x1, double x2, double y1, double y2, double h)
{
  auto corner = [h](double x, double y) {
    const double X = std::fabs(x) / h, Y = std::fabs(y) / h;
    const double sx = std::sqrt(1 + X * X), sy = std::sqrt(1 + Y * Y);
    const double f = (X / sx * std::atan(Y / sx) + Y / sy * std::atan(X / sy)) / (2 * Pi);
    return (x < 0 ? -1 : 1) * (y < 0 ? -1 : 1) * f;
  };
  return corner(x2, y2) - corner(x1, y2) - corner(x2, y1) + corner(x1, y1);
}

/// The floor: the top of a closed slab [-1,1]^2 x [-0.2, 0] with n x n quads per
/// face; the roof: a square sheet [-a, a]^2 at z = h (10 x 10 quads).
vtkSmartPointer<vtkPolyData> FloorUnderRoof(int n, double a, double h)
{
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> polys;
  const double lo[3] = { -1, -1, -0.2 }, hi[3] = { 1, 1, 0 };
  itaotest::AddBoxQuads(pts, polys, lo, hi, n);
  AddPlane(pts, polys, -a, a, h, 10, true);
  return MakePoly(pts, polys);
}

/// Index of the slab's top cell (z = 0) whose centroid is nearest to (0, 0).
vtkIdType CentreFloorCell(vtkPolyData* pd, double c[3])
{
  vtkIdType best = -1;
  double bestR = 1e300;
  for (vtkIdType cell = 0; cell < pd->GetNumberOfCells(); ++cell)
  {
    double x[3];
    itaotest::CellCentroid(pd, cell, x);
    if (std::fabs(x[2]) < 1e-12 && std::hypot(x[0], x[1]) < bestR)
    {
      bestR = std::hypot(x[0], x[1]);
      best = cell;
      std::copy(x, x + 3, c);
    }
  }
  return best;
}

} // namespace

// The sampling set: unit directions in the upper hemisphere with density
// cos(theta)/pi, so E[cos theta] = 2/3 and E[cos^2 theta] = 1/2; stratified,
// so a set of 256 gets both within 2e-3 (i.i.d. samples: about 0.015).
TEST(ClassicAO, DirectionsAreCosineDistributedAndStratified)
{
  for (const double r : { 0.0, 0.3141, 0.9 })
  {
    std::vector<double> d;
    itao::ClassicAODirections(256, r, 1.0 - r, d);
    ASSERT_EQ(d.size(), 3u * 256);
    double m1 = 0, m2 = 0, mx = 0, my = 0;
    for (std::size_t i = 0; i < d.size(); i += 3)
    {
      EXPECT_NEAR(d[i] * d[i] + d[i + 1] * d[i + 1] + d[i + 2] * d[i + 2], 1.0, 1e-12);
      EXPECT_GE(d[i + 2], 0.0);
      m1 += d[i + 2] / 256;
      m2 += d[i + 2] * d[i + 2] / 256;
      mx += d[i] / 256;
      my += d[i + 1] / 256;
    }
    EXPECT_NEAR(m1, 2.0 / 3.0, 2e-3);
    EXPECT_NEAR(m2, 0.5, 2e-3);
    EXPECT_NEAR(mx, 0.0, 2e-3);
    EXPECT_NEAR(my, 0.0, 2e-3);
  }
}

// A plane alone: no ray from above it (or below) can hit it, so every cell and
// point is exactly 1: the sampling error is 0 since V = 1 for every direction.
TEST(ClassicAO, PlaneAloneIsUnoccluded)
{
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> polys;
  AddPlane(pts, polys, -1, 1, 0, 8, false);
  auto plane = MakePoly(pts, polys);
  auto f = Make();
  vtkPolyData* out = RunFilter(f, plane);
  for (double a : CellArray(out, "ClassicAO"))
  {
    EXPECT_EQ(a, 1.0);
  }
  const auto p = PointArray(out, "ClassicAO");
  ASSERT_EQ(p.size(), 81u);
  for (double a : p)
  {
    EXPECT_EQ(a, 1.0);
  }
}

// A plate floating inside a closed box sees the box whichever side it looks
// from: 0. The box's own faces see nothing outward (a convex box): 1.
TEST(ClassicAO, InsideAClosedBoxIsZero)
{
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> polys;
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  itaotest::AddBoxQuads(pts, polys, lo, hi, 3); // 54 quads
  AddPlane(pts, polys, -0.3, 0.3, 0.1, 2, false); // 4 quads inside
  auto scene = MakePoly(pts, polys);
  auto f = Make();
  const auto ao = CellArray(RunFilter(f, scene), "ClassicAO");
  ASSERT_EQ(ao.size(), 58u);
  for (std::size_t c = 0; c < 54; ++c)
  {
    EXPECT_EQ(ao[c], 1.0) << "box face " << c;
  }
  for (std::size_t c = 54; c < 58; ++c)
  {
    EXPECT_EQ(ao[c], 0.0) << "inner plate cell " << c;
  }
}

// The top of a slab under a square roof of half-side 1.5 at height 1: at the
// centre cell the occluded fraction is the form factor F to the roof, so
// ClassicAO = 1 - F (0.2648 here). The error of stratified sampling of such a
// visibility edge falls like N^-3/4 (about 0.016 at 256 rays, 0.006 at 1024);
// measured with the fixed seed: 0.0125 at 256 rays, 0.0011 at 1024. Bounds:
// 0.03 and 0.01.
TEST(ClassicAO, FloorUnderRoofMatchesTheFormFactor)
{
  const double a = 1.5, h = 1.0;
  auto scene = FloorUnderRoof(21, a, h);
  double c[3];
  const vtkIdType cell = CentreFloorCell(scene, c);
  ASSERT_GE(cell, 0);
  const double expected = 1.0 - RectangleFormFactor(-a - c[0], a - c[0], -a - c[1], a - c[1], h);
  for (const int samples : { 256, 1024 })
  {
    auto f = Make(samples);
    const auto ao = CellArray(RunFilter(f, scene), "ClassicAO");
    std::cout << samples << " rays: ClassicAO " << ao[cell] << ", 1 - F = " << expected << "\n";
    EXPECT_NEAR(ao[cell], expected, samples == 1024 ? 0.01 : 0.03);
  }
}

// Max distance (obscurances), in the input's units: the roof at height 1 is
// beyond a maximum distance of 0.8, so the floor is open (exactly 1); at 0
// (infinite) it is occluded as above; a maximum distance past the roof's
// farthest point (1.5 * sqrt(2) + 1) changes nothing. Scaling the scene
// and the distance together gives the same values.
TEST(ClassicAO, MaxDistanceGivesObscurances)
{
  const double a = 1.5, h = 1.0;
  auto scene = FloorUnderRoof(21, a, h);
  double c[3];
  const vtkIdType cell = CentreFloorCell(scene, c);
  auto near = Make(256, 0.8);
  const auto open = CellArray(RunFilter(near, scene), "ClassicAO");
  EXPECT_EQ(open[cell], 1.0);
  auto inf = Make(256, 0.0);
  const auto occluded = CellArray(RunFilter(inf, scene), "ClassicAO");
  EXPECT_LT(occluded[cell], 0.5);
  auto far = Make(256, 10.0);
  EXPECT_EQ(CellArray(RunFilter(far, scene), "ClassicAO"), occluded);

  vtkNew<vtkPoints> scaled;
  for (vtkIdType p = 0; p < scene->GetNumberOfPoints(); ++p)
  {
    double x[3];
    scene->GetPoint(p, x);
    scaled->InsertNextPoint(100 * x[0], 100 * x[1], 100 * x[2]);
  }
  auto big = vtkSmartPointer<vtkPolyData>::New();
  big->DeepCopy(scene);
  big->SetPoints(scaled);
  auto nearBig = Make(256, 80.0);
  EXPECT_EQ(CellArray(RunFilter(nearBig, big), "ClassicAO")[cell], 1.0);
}

// The cup (closed, lathed): the inner bottom (z = 0.08, r < 0.9) is darker than
// the outer wall (r > 0.99, 0 < z < 1.2). Measured (64 rays): bottom 0.34, wall 1.00.
TEST(ClassicAO, CupInnerBottomDarkerThanOuterWall)
{
  auto cup = itaotest::ReadOBJ("cup.obj");
  ASSERT_EQ(cup->GetNumberOfCells(), 6144);
  auto f = Make(64);
  const auto ao = CellArray(RunFilter(f, cup), "ClassicAO");
  const itaotest::CupRegions regions = itaotest::CupRegionMeans(cup, ao);
  ASSERT_GT(regions.InnerBottomCells, 100);
  ASSERT_GT(regions.OuterWallCells, 500);
  const double bottom = regions.InnerBottom, wall = regions.OuterWall;
  std::cout << "cup mean ClassicAO: inner bottom " << bottom << ", outer wall " << wall << "\n";
  EXPECT_LT(bottom, 0.5);
  EXPECT_GT(wall, 0.9);
  for (double a : ao)
  {
    EXPECT_GE(a, 0.0);
    EXPECT_LE(a, 1.0);
  }
}

// Fixed seed: two runs give the same values bit for bit, and so do 1 and 2
// threads (each cell's directions depend only on the seed and the cell).
TEST(ClassicAO, DeterministicAcrossRunsAndThreads)
{
  auto cup = itaotest::ReadOBJ("cup.obj");
  auto run = [&](int threads) {
    auto f = Make(32);
    f->SetNumberOfThreads(threads);
    return CellArray(RunFilter(f, cup), "ClassicAO");
  };
  const auto one = run(1);
  EXPECT_EQ(run(1), one);
  EXPECT_EQ(run(2), one);
  EXPECT_EQ(run(3), one);
}

// Vertices and lines get NaN (no surface), polygons a value; the point array
// averages only the polygons; off by default; the properties clamp and print.
TEST(ClassicAO, CellTypesDefaultsAndProperties)
{
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> polys;
  AddPlane(pts, polys, -1, 1, 0, 2, false);
  auto pd = MakePoly(pts, polys);
  vtkNew<vtkCellArray> verts, lines;
  const vtkIdType v[1] = { 0 }, l[2] = { 0, 1 };
  verts->InsertNextCell(1, v);
  lines->InsertNextCell(2, l);
  pd->SetVerts(verts);
  pd->SetLines(lines);
  auto f = Make();
  vtkPolyData* out = RunFilter(f, pd);
  const auto ao = CellArray(out, "ClassicAO");
  ASSERT_EQ(ao.size(), 6u); // verts, lines, then polys
  EXPECT_TRUE(std::isnan(ao[0]));
  EXPECT_TRUE(std::isnan(ao[1]));
  for (std::size_t c = 2; c < 6; ++c)
  {
    EXPECT_EQ(ao[c], 1.0);
  }
  EXPECT_EQ(PointArray(out, "ClassicAO"), std::vector<double>(9, 1.0));

  vtkNew<vtkInformationAmbientOcclusion> d;
  EXPECT_FALSE(d->GetComputeClassicAO());
  EXPECT_EQ(d->GetClassicAOSamples(), 256);
  EXPECT_EQ(d->GetClassicAOMaxDistance(), 0.0);
  d->SetClassicAOSamples(0);
  EXPECT_EQ(d->GetClassicAOSamples(), 1);
  d->SetClassicAOMaxDistance(-3);
  EXPECT_EQ(d->GetClassicAOMaxDistance(), 0.0);
  d->SetBackendToEmbree();
  d->SetViewpointSubdivision(0);
  d->SetResolution(32);
  d->SetInputData(pd);
  d->Update();
  EXPECT_EQ(d->GetOutput()->GetCellData()->GetArray("ClassicAO"), nullptr);
  std::ostringstream os;
  f->Print(os);
  EXPECT_NE(os.str().find("ComputeClassicAO: On"), std::string::npos);
  EXPECT_NE(os.str().find("ClassicAOSamples: 256"), std::string::npos);
  EXPECT_NE(os.str().find("ClassicAOMaxDistance: 0 (infinite)"), std::string::npos);
}

// The core rejects a triangle-to-cell map that does not match the scene.
TEST(ClassicAO, CoreRejectsBadInput)
{
  itao::Scene s;
  s.Points = { 0, 0, 0, 1, 0, 0, 0, 1, 0 };
  s.Triangles = { 0, 1, 2 };
  std::vector<double> ao;
  std::string error;
  EXPECT_FALSE(itao::ComputeClassicAO(s, {}, 1, {}, ao, error));
  EXPECT_NE(error.find("does not match"), std::string::npos);
  EXPECT_FALSE(itao::ComputeClassicAO(s, { 5 }, 1, {}, ao, error));
  s.Triangles = { 0, 1, 7 };
  EXPECT_FALSE(itao::ComputeClassicAO(s, { 0 }, 1, {}, ao, error));
  s.Triangles = { 0, 1, 2 };
  ASSERT_TRUE(itao::ComputeClassicAO(s, { 0 }, 1, {}, ao, error)) << error;
  EXPECT_EQ(ao, std::vector<double>(1, 1.0));
}
