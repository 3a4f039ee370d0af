// vtkInformationAmbientOcclusion on meshes whose answer is known: a box hidden
// in a box, a cup, a sphere, cell types, and the identities of the channel.
// Every test runs with both visibility backends.
#include "ITAOTestUtilities.h"

#include "itaoTypes.h"

#include "vtkCellArray.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkPolyData.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

using itaotest::CellArray;
using itaotest::FieldValue;
using itaotest::PointArray;

namespace
{

class Backends : public ::testing::TestWithParam<int>
{
protected:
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
    EXPECT_NE(out->GetCellData()->GetArray("PMI"), nullptr) << "the filter computed nothing";
    return out;
  }
};

} // namespace

// Test 2: sum_v p(v) VMI(v) = sum_o p(o) PMI(o) = I(V,O) to 1e-9 relative, on a real mesh.
TEST_P(Backends, MutualInformationIdentityOnSpot)
{
  auto spot = itaotest::ReadOBJ("spot.obj");
  ASSERT_GT(spot->GetNumberOfCells(), 5000);
  auto f = this->Make(3, 256);
  vtkPolyData* out = this->Run(f, spot);
  vtkPolyData* views = f->GetOutput(1);
  const auto pv = PointArray(views, "ViewpointProbability");
  const auto vmi = PointArray(views, "VMI");
  const auto pa = PointArray(views, "ProjectedArea");
  ASSERT_EQ(pv.size(), 642u);
  double viaViews = 0.0, sumPv = 0.0, sumPa = 0.0;
  for (std::size_t v = 0; v < pv.size(); ++v)
  {
    viaViews += pv[v] * vmi[v];
    sumPv += pv[v];
    sumPa += pa[v];
  }
  // Projected-area importance: p(v) = a(v) / sum a, and p(o) = VisibleArea(o) / sum a.
  EXPECT_NEAR(sumPv, 1.0, 1e-12);
  for (std::size_t v = 0; v < pv.size(); v += 37)
  {
    EXPECT_NEAR(pv[v], pa[v] / sumPa, 1e-12);
  }
  const auto pmi = CellArray(out, "PMI");
  const auto va = CellArray(out, "VisibleArea");
  double viaCells = 0.0;
  for (std::size_t o = 0; o < pmi.size(); ++o)
  {
    if (va[o] > 0)
    {
      ASSERT_TRUE(std::isfinite(pmi[o]));
      viaCells += va[o] / sumPa * pmi[o];
    }
    else
    {
      ASSERT_TRUE(std::isnan(pmi[o]));
    }
  }
  const double mi = FieldValue(out, "MutualInformation");
  EXPECT_GT(mi, 0.5);
  EXPECT_NEAR(viaViews / mi, 1.0, 1e-9);
  EXPECT_NEAR(viaCells / mi, 1.0, 1e-9);
  // The best viewpoint is the one of lowest VMI.
  const int best = static_cast<int>(FieldValue(out, "BestViewpoint"));
  EXPECT_EQ(best, std::min_element(vmi.begin(), vmi.end()) - vmi.begin());
}

// Test 3: a closed box inside a closed box: the inner box is never seen.
TEST_P(Backends, HiddenInnerBox)
{
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> polys;
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  const double ilo[3] = { -0.5, -0.4, -0.3 }, ihi[3] = { 0.5, 0.4, 0.3 };
  itaotest::AddBoxQuads(pts, polys, lo, hi, 4);
  const vtkIdType outer = polys->GetNumberOfCells();
  itaotest::AddBoxQuads(pts, polys, ilo, ihi, 3);
  vtkNew<vtkPolyData> boxes;
  boxes->SetPoints(pts);
  boxes->SetPolys(polys);
  auto f = this->Make(2, 128);
  vtkPolyData* out = this->Run(f, boxes);
  const auto va = CellArray(out, "VisibleArea");
  const auto ao = CellArray(out, "InformationAO");
  const auto pmi = CellArray(out, "PMI");
  ASSERT_EQ(va.size(), static_cast<std::size_t>(boxes->GetNumberOfCells()));
  for (vtkIdType c = 0; c < boxes->GetNumberOfCells(); ++c)
  {
    if (c < outer)
    {
      EXPECT_GT(va[c], 0.0) << c;
      EXPECT_GT(ao[c], 0.0) << c;
    }
    else
    {
      EXPECT_EQ(va[c], 0.0) << c;
      EXPECT_EQ(ao[c], 0.0f) << c;
      EXPECT_TRUE(std::isnan(pmi[c])) << c;
    }
  }
  // The points of the inner box touch no visible cell.
  const auto pao = PointArray(out, "InformationAO");
  const auto ppmi = PointArray(out, "PMI");
  ASSERT_EQ(pao.size(), static_cast<std::size_t>(boxes->GetNumberOfPoints()));
  EXPECT_EQ(pao.back(), 0.0);
  EXPECT_TRUE(std::isnan(ppmi.back()));
}

// Test 4: the lathed cup: the inner bottom is more occluded than the outer wall.
TEST_P(Backends, CupInnerBottomDarkerThanOuterWall)
{
  auto cup = itaotest::ReadOBJ("cup.obj");
  ASSERT_EQ(cup->GetNumberOfCells(), 6144);
  auto f = this->Make(3, 256);
  vtkPolyData* out = this->Run(f, cup);
  const auto ao = CellArray(out, "InformationAO");
  const itaotest::CupRegions regions = itaotest::CupRegionMeans(cup, ao);
  ASSERT_GT(regions.InnerBottomCells, 100);
  ASSERT_GT(regions.OuterWallCells, 500);
  const double bottom = regions.InnerBottom, wall = regions.OuterWall;
  std::cout << "cup mean InformationAO: inner bottom " << bottom << ", outer wall " << wall << "\n";
  // Measured (642 views, 256 px): bottom 0.26, wall 0.71.
  EXPECT_LT(bottom, wall - 0.3);
}

// Test 5: a finely tessellated sphere has nearly uniform InformationAO.
// Bound measured: every cell within 0.1 of 1 (the PMI of a convex surface
// varies by hundredths of a bit, well under the 1-bit normalisation floor).
TEST_P(Backends, SphereIsUniform)
{
  auto sphere = itaotest::Icosphere(5, 2.5); // 20480 triangles
  auto f = this->Make(3, 512);
  vtkPolyData* out = this->Run(f, sphere);
  const auto ao = CellArray(out, "InformationAO");
  const auto pmi = CellArray(out, "PMI");
  const auto lo = std::min_element(ao.begin(), ao.end());
  const double mean = std::accumulate(ao.begin(), ao.end(), 0.0) / ao.size();
  double var = 0.0;
  for (double a : ao)
  {
    var += (a - mean) * (a - mean) / ao.size();
  }
  const auto pmiRange = std::minmax_element(pmi.begin(), pmi.end());
  std::cout << "sphere: InformationAO min " << *lo << " mean " << mean << " std "
            << std::sqrt(var) << "; PMI range " << *pmiRange.first << ".." << *pmiRange.second
            << " bits\n";
  EXPECT_GT(*lo, 0.9);
  EXPECT_LT(std::sqrt(var), 0.02);
  EXPECT_LT(*pmiRange.second - *pmiRange.first, 0.1);
}

// Test 7: quads, polygons and strips give the per-cell results of their triangles.
TEST_P(Backends, CellTypesMapBackToCells)
{
  // A box of quads with a smaller box of quads standing on its top face.
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 0 };
  const double slo[3] = { -0.3, -0.3, 0 }, shi[3] = { 0.3, 0.3, 0.8 };
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> quads;
  itaotest::AddBoxQuads(pts, quads, lo, hi, 4);
  itaotest::AddBoxQuads(pts, quads, slo, shi, 2);
  const vtkIdType nq = quads->GetNumberOfCells();

  // The same surface as triangles (0,1,2), (0,2,3), as 4-point polygons, and as 2-triangle strips.
  vtkNew<vtkCellArray> tris, strips;
  std::vector<vtkIdType> cellIds;
  vtkNew<vtkPolyData> asQuads, asTris, asPolygons, asStrips;
  asQuads->SetPoints(pts);
  asQuads->SetPolys(quads);
  vtkNew<vtkIdList> q;
  for (vtkIdType c = 0; c < nq; ++c)
  {
    asQuads->GetCellPoints(c, q);
    const vtkIdType a = q->GetId(0), b = q->GetId(1), cc = q->GetId(2), d = q->GetId(3);
    const vtkIdType t1[3] = { a, b, cc }, t2[3] = { a, cc, d };
    tris->InsertNextCell(3, t1);
    tris->InsertNextCell(3, t2);
    const vtkIdType s[4] = { b, cc, a, d }; // strip b c a d: (b,c,a), (a,c,d)
    strips->InsertNextCell(4, s);
  }
  asTris->SetPoints(pts);
  asTris->SetPolys(tris);
  asStrips->SetPoints(pts);
  asStrips->SetStrips(strips);
  // Polygons: each quad with the midpoint of its first edge added (5 points,
  // so VTK types it VTK_POLYGON); the region, hence the pixels, is the quad's.
  vtkNew<vtkPoints> ppts;
  ppts->DeepCopy(pts);
  vtkNew<vtkCellArray> polygons;
  for (vtkIdType c = 0; c < nq; ++c)
  {
    asQuads->GetCellPoints(c, q);
    double a[3], b[3];
    ppts->GetPoint(q->GetId(0), a);
    ppts->GetPoint(q->GetId(1), b);
    const vtkIdType m = ppts->InsertNextPoint(0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2]));
    const vtkIdType poly[5] = { q->GetId(0), m, q->GetId(1), q->GetId(2), q->GetId(3) };
    polygons->InsertNextCell(5, poly);
  }
  asPolygons->SetPoints(ppts);
  asPolygons->SetPolys(polygons);
  ASSERT_EQ(asPolygons->GetCellType(0), VTK_POLYGON);

  auto run = [this](vtkPolyData* pd, int estimator = vtkInformationAmbientOcclusion::ANALYTIC) {
    auto f = this->Make(2, 192);
    f->SetAreaEstimator(estimator);
    f->SetInputData(pd);
    f->Update();
    vtkSmartPointer<vtkPolyData> out = vtkSmartPointer<vtkPolyData>::New();
    out->ShallowCopy(f->GetOutput(0));
    return out;
  };
  auto oq = run(asQuads), ot = run(asTris), os = run(asStrips);
  // A polygon is split into other triangles than the quad: the same pixels,
  // but other sample points for the analytic estimator. Compare the two
  // by the pixels they cover.
  auto op = run(asPolygons, vtkInformationAmbientOcclusion::PIXELS);
  auto oqPixels = run(asQuads, vtkInformationAmbientOcclusion::PIXELS);
  const auto vaP = CellArray(op, "VisibleArea"), pmiP = CellArray(op, "PMI");
  const auto vaQP = CellArray(oqPixels, "VisibleArea"), pmiQP = CellArray(oqPixels, "PMI");
  ASSERT_EQ(vaP.size(), static_cast<std::size_t>(nq));
  const auto vaQ = CellArray(oq, "VisibleArea"), vaT = CellArray(ot, "VisibleArea"),
             vaS = CellArray(os, "VisibleArea");
  const auto pmiQ = CellArray(oq, "PMI"), pmiT = CellArray(ot, "PMI"), pmiS = CellArray(os, "PMI");
  ASSERT_EQ(vaQ.size(), static_cast<std::size_t>(nq));
  ASSERT_EQ(vaT.size(), static_cast<std::size_t>(2 * nq));
  ASSERT_EQ(vaS.size(), static_cast<std::size_t>(nq));
  int occludedSeen = 0;
  for (vtkIdType c = 0; c < nq; ++c)
  {
    const double sum = vaT[2 * c] + vaT[2 * c + 1];
    EXPECT_NEAR(vaQ[c], sum, 1e-12 * std::max(1.0, sum)) << c;
    EXPECT_NEAR(vaS[c], vaQ[c], 1e-7 * sum) << c; // float sample points: rounding
    // A polygon's triangles may split the region differently, but they cover
    // the same pixels: equal up to the pixels on the region's own edges.
    EXPECT_NEAR(vaP[c], vaQP[c], 0.02 * vaQP[c] + 1e-12) << c;
    if (std::isfinite(pmiQ[c]))
    {
      EXPECT_NEAR(pmiS[c], pmiQ[c], 1e-9) << c;
      if (std::isfinite(pmiQP[c]))
      {
        EXPECT_NEAR(pmiP[c], pmiQP[c], 0.02) << c;
      }
      // p(V|quad) mixes p(V|t1) and p(V|t2) with weights p(t)/p(quad) =
      // VisibleArea(t)/VisibleArea(quad); KL is convex, so PMI(quad) is at most
      // the weighted mean of the triangles' PMI.
      double mix = 0.0;
      for (int k = 0; k < 2; ++k)
      {
        if (vaT[2 * c + k] > 0)
        {
          mix += vaT[2 * c + k] / sum * pmiT[2 * c + k];
        }
      }
      EXPECT_LE(pmiQ[c], mix + 1e-9) << c;
      occludedSeen += pmiQ[c] > 1.2;
    }
  }
  EXPECT_GT(occludedSeen, 0) << "the scene should have occluded cells";
  // Strips list the same triangles with another first vertex: the analytic
  // areas agree to rounding.
  EXPECT_NEAR(FieldValue(os, "MutualInformation"), FieldValue(oq, "MutualInformation"), 1e-9);
}

// Vertices and lines get NaN PMI, 0 InformationAO, 0 VisibleArea; arrays sized to the input.
TEST_P(Backends, VerticesAndLinesAreNotSurface)
{
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  auto box = itaotest::Box(lo, hi, 2);
  vtkNew<vtkCellArray> verts, lines;
  const vtkIdType v0 = 0;
  verts->InsertNextCell(1, &v0);
  const vtkIdType l[2] = { 0, 5 };
  lines->InsertNextCell(2, l);
  box->SetVerts(verts);
  box->SetLines(lines);
  auto f = this->Make(1, 64);
  vtkPolyData* out = this->Run(f, box);
  const auto pmi = CellArray(out, "PMI");
  const auto ao = CellArray(out, "InformationAO");
  const auto va = CellArray(out, "VisibleArea");
  ASSERT_EQ(pmi.size(), static_cast<std::size_t>(box->GetNumberOfCells()));
  // VTK orders cells verts, lines, polys, strips.
  for (int c = 0; c < 2; ++c)
  {
    EXPECT_TRUE(std::isnan(pmi[c]));
    EXPECT_EQ(ao[c], 0.0);
    EXPECT_EQ(va[c], 0.0);
  }
  for (std::size_t c = 2; c < pmi.size(); ++c)
  {
    EXPECT_TRUE(std::isfinite(pmi[c]));
    EXPECT_GT(va[c], 0.0);
  }
  EXPECT_EQ(PointArray(out, "InformationAO").size(), static_cast<std::size_t>(box->GetNumberOfPoints()));
}

// Verts, lines, polys and strips in one polydata: the filter reads the cell
// arrays directly (not the cell map), so the arrays must land on VTK's cell
// ids either way; with the map built, cells marked deleted are not surface.
TEST_P(Backends, MixedCellArraysKeepTheirIds)
{
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 0 };
  const double slo[3] = { -0.3, -0.3, 0 }, shi[3] = { 0.3, 0.3, 0.8 };
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> quads, small, strips, verts, lines;
  itaotest::AddBoxQuads(pts, quads, lo, hi, 3);
  itaotest::AddBoxQuads(pts, small, slo, shi, 2);
  // The small box as strips b c a d: triangles (b,c,a), (a,c,d) of quad a b c d.
  vtkNew<vtkIdList> q;
  for (vtkIdType c = 0; c < small->GetNumberOfCells(); ++c)
  {
    small->GetCellAtId(c, q);
    const vtkIdType s[4] = { q->GetId(1), q->GetId(2), q->GetId(0), q->GetId(3) };
    strips->InsertNextCell(4, s);
  }
  const vtkIdType v0 = 0, l[2] = { 1, 2 };
  verts->InsertNextCell(1, &v0);
  lines->InsertNextCell(2, l);
  auto make = [&]() {
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(pts);
    pd->SetVerts(verts);
    pd->SetLines(lines);
    pd->SetPolys(quads);
    pd->SetStrips(strips);
    return vtkSmartPointer<vtkPolyData>(pd);
  };
  auto run = [this](vtkPolyData* pd) {
    auto f = this->Make(1, 96);
    this->Run(f, pd);
    vtkSmartPointer<vtkPolyData> out = vtkSmartPointer<vtkPolyData>::New();
    out->ShallowCopy(f->GetOutput(0));
    return out;
  };
  auto fresh = make();
  ASSERT_TRUE(fresh->NeedToBuildCells());
  auto withMap = make();
  withMap->BuildCells();
  const auto a = run(fresh), b = run(withMap);
  const auto pmiA = CellArray(a, "PMI"), pmiB = CellArray(b, "PMI");
  const auto vaA = CellArray(a, "VisibleArea"), vaB = CellArray(b, "VisibleArea");
  const vtkIdType nq = quads->GetNumberOfCells(), ns = strips->GetNumberOfCells();
  ASSERT_EQ(pmiA.size(), static_cast<std::size_t>(2 + nq + ns));
  ASSERT_EQ(pmiB.size(), pmiA.size());
  EXPECT_TRUE(std::isnan(pmiA[0]) && std::isnan(pmiA[1])) << "the vert and the line";
  int seenStrips = 0;
  for (std::size_t c = 0; c < pmiA.size(); ++c)
  {
    EXPECT_EQ(vaA[c], vaB[c]) << c;
    EXPECT_TRUE(std::isnan(pmiA[c]) ? std::isnan(pmiB[c]) : pmiA[c] == pmiB[c]) << c;
    seenStrips += c >= static_cast<std::size_t>(2 + nq) && vaA[c] > 0.0;
  }
  EXPECT_GT(seenStrips, ns / 2) << "the strips (the small box, on top) are mostly visible";
  // The point arrays average the same cells.
  const auto pointA = PointArray(a, "InformationAO"), pointB = PointArray(b, "InformationAO");
  ASSERT_EQ(pointA.size(), static_cast<std::size_t>(pts->GetNumberOfPoints()));
  EXPECT_EQ(pointA, pointB);

  // A deleted cell (the big box's last quad, a visible one) is no longer
  // surface: no value, no area.
  const vtkIdType top = 2 + nq - 1;
  ASSERT_GT(vaA[top], 0.0);
  withMap->DeleteCell(top);
  const auto d = run(withMap);
  const auto pmiD = CellArray(d, "PMI"), vaD = CellArray(d, "VisibleArea");
  ASSERT_EQ(pmiD.size(), pmiA.size());
  EXPECT_TRUE(std::isnan(pmiD[top]));
  EXPECT_EQ(vaD[top], 0.0);
  EXPECT_TRUE(std::isfinite(pmiD[top - 1]));
}

INSTANTIATE_TEST_SUITE_P(ITAO, Backends,
  ::testing::Values(vtkInformationAmbientOcclusion::OSMESA, vtkInformationAmbientOcclusion::EMBREE),
  itaotest::BackendParamName);
