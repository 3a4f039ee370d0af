// What a user sees: seams that do not split the point AO, contrast that a
// small hidden object cannot wash out, importance "almost all on the best
// view", and the view up / picture viewpoint of the cameras built for a person.
#include "ITAOTestUtilities.h"

#include "vtkDoubleArray.h"
#include "vtkIntArray.h"

#include <numeric>

namespace
{

using itaotest::CellArray;
using itaotest::PointArray;

/// `pd` with every cell given its own copies of its corner points.
vtkSmartPointer<vtkPolyData> SplitPoints(vtkPolyData* pd)
{
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < pd->GetNumberOfCells(); ++c)
  {
    pd->GetCellPoints(c, ids);
    std::vector<vtkIdType> split;
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      split.push_back(pts->InsertNextPoint(pd->GetPoint(ids->GetId(k))));
    }
    polys->InsertNextCell(static_cast<vtkIdType>(split.size()), split.data());
  }
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->SetPoints(pts);
  out->SetPolys(polys);
  return out;
}

vtkPolyData* RunOn(vtkInformationAmbientOcclusion* f, vtkPolyData* in)
{
  f->SetInputData(in);
  f->Update();
  return f->GetOutput();
}

/// The `lo` and `hi` (0..100) percentiles of `x` over the cells [0, n), each
/// weighing its `w` (cells with w = 0 are left out): hi minus lo.
double WeightedSpread(
  const std::vector<double>& x, const std::vector<double>& w, std::size_t n, double lo, double hi)
{
  std::vector<std::size_t> order;
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (w[i] > 0.0 && std::isfinite(x[i]))
    {
      order.push_back(i);
      total += w[i];
    }
  }
  std::sort(order.begin(), order.end(), [&x](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  auto at = [&](double pct) {
    double sum = 0.0;
    for (std::size_t i : order)
    {
      sum += w[i];
      if (sum >= pct / 100.0 * total)
      {
        return x[i];
      }
    }
    return x[order.back()];
  };
  return at(hi) - at(lo);
}

/// Data/cup.obj beside a narrow, deep well (an open-topped box 0.1 wide and
/// 1.2 deep), and with `hidden` a small box at the bottom of the well.
vtkSmartPointer<vtkPolyData> CupAndWell(bool hidden)
{
  vtkNew<vtkAppendPolyData> append;
  append->AddInputData(itaotest::ReadOBJ("cup.obj"));
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> polys;
  const double lo[3] = { 1.5, -0.05, 0.0 }, hi[3] = { 1.6, 0.05, 1.2 };
  itaotest::BoxFaceGrids(
    lo, hi, 6, true, 0, [&pts](const double* x) { pts->InsertNextPoint(x); },
    [&polys](const std::size_t* q) {
      const vtkIdType ids[4] = { vtkIdType(q[0]), vtkIdType(q[1]), vtkIdType(q[2]),
        vtkIdType(q[3]) };
      polys->InsertNextCell(4, ids);
    });
  auto well = vtkSmartPointer<vtkPolyData>::New();
  well->SetPoints(pts);
  well->SetPolys(polys);
  append->AddInputData(well);
  if (hidden)
  {
    const double blo[3] = { 1.53, -0.02, 0.0 }, bhi[3] = { 1.57, 0.02, 0.04 };
    append->AddInputData(itaotest::Box(blo, bhi, 2));
  }
  append->Update();
  return append->GetOutput();
}

} // namespace

// Split points give the point arrays of the welded mesh: the seams of an OBJ
// with texture coordinates do not split the AO, nor the saliency's neighbours.
TEST(Appearance, SplitPointsGiveTheSamePointArrays)
{
  auto cup = itaotest::ReadOBJ("cup.obj");
  auto split = SplitPoints(cup);
  ASSERT_EQ(split->GetNumberOfPoints(), 3 * cup->GetNumberOfCells()) << "the cup has triangles";
  auto f = itaotest::MakeFilter(vtkInformationAmbientOcclusion::EMBREE, 2, 128);
  f->ComputeSaliencyOn();
  vtkSmartPointer<vtkPolyData> a = RunOn(f, cup);
  auto g = itaotest::MakeFilter(vtkInformationAmbientOcclusion::EMBREE, 2, 128);
  g->ComputeSaliencyOn();
  vtkPolyData* b = RunOn(g, split);
  const auto cellA = CellArray(a, "PMI"), cellB = CellArray(b, "PMI");
  const auto salA = CellArray(a, "Saliency"), salB = CellArray(b, "Saliency");
  // The backends see the same triangles, over other point buffers (another
  // BVH): a sample on an edge may go to the neighbour, so the cell values
  // agree to about 1e-6 (measured: 1.1e-7 bits of PMI, 1.4e-6 of saliency).
  ASSERT_EQ(cellA.size(), cellB.size());
  for (std::size_t c = 0; c < cellA.size(); ++c)
  {
    ASSERT_NEAR(cellA[c], cellB[c], 1e-5) << "cell " << c;
    ASSERT_NEAR(salA[c], salB[c], 1e-5) << "saliency of cell " << c;
  }
  vtkNew<vtkIdList> ids;
  for (const char* name : { "InformationAO", "PMI", "Saliency" })
  {
    const auto pa = PointArray(a, name), pb = PointArray(b, name);
    double worst = 0.0;
    for (vtkIdType c = 0; c < cup->GetNumberOfCells(); ++c)
    {
      cup->GetCellPoints(c, ids);
      for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
      {
        worst = std::max(worst, std::fabs(pa[ids->GetId(k)] - pb[3 * c + k]));
      }
    }
    EXPECT_LE(worst, 1e-5) << name;
  }
  // Unwelded, the split cup's point AO would equal its cell AO: it does not.
  const auto pointAO = PointArray(b, "InformationAO"), cellAO = CellArray(b, "InformationAO");
  double differs = 0.0;
  for (std::size_t p = 0; p < pointAO.size(); ++p)
  {
    differs = std::max(differs, std::fabs(pointAO[p] - cellAO[p / 3]));
  }
  EXPECT_GT(differs, 0.05);
}

// A small object deep in a narrow cavity is seen only through the opening:
// its PMI is far above the visible surface's. Under the default
// normalisation (1 % of the area clipped) the surface keeps at least 80 % of
// its visible-area-weighted 10-90 % InformationAO spread; under the paper's
// min-max (NormalizationClip 0) the hidden object washes it out.
TEST(Appearance, AHiddenObjectDoesNotWashOutTheContrast)
{
  auto alone = CupAndWell(false), with = CupAndWell(true);
  const std::size_t n = static_cast<std::size_t>(alone->GetNumberOfCells());
  double ratio[2] = { 0, 0 };
  for (int minMax = 0; minMax < 2; ++minMax)
  {
    double spread[2] = { 0, 0 };
    for (int k = 0; k < 2; ++k)
    {
      auto f = itaotest::MakeFilter(vtkInformationAmbientOcclusion::EMBREE, 3, 128);
      if (minMax)
      {
        f->SetNormalizationClip(0.0);
      }
      vtkPolyData* out = RunOn(f, k ? with : alone);
      spread[k] = WeightedSpread(
        CellArray(out, "InformationAO"), CellArray(out, "VisibleArea"), n, 10.0, 90.0);
      if (k == 1)
      {
        const auto pmi = CellArray(out, "PMI");
        const double hiddenMax = *std::max_element(pmi.begin() + n, pmi.end());
        std::printf("hidden box: max PMI %.2f bits, the surface's max %.2f\n", hiddenMax,
          *std::max_element(pmi.begin(), pmi.begin() + n));
      }
    }
    ratio[minMax] = spread[1] / spread[0];
    std::printf("%s: spread %.3f alone, %.3f with the hidden box (%.0f %%)\n",
      minMax ? "min-max" : "default", spread[0], spread[1], 100.0 * ratio[minMax]);
  }
  EXPECT_GE(ratio[0], 0.8);
  EXPECT_LT(ratio[1], 0.8) << "the hidden box should wash out the paper's min-max";
}

// "Almost all importance on the best view" at 642 viewpoints (the paper's
// Figure 7): the floor is a share of p(V), and the selection can stop at a
// fraction of I(V,O).
TEST(Appearance, TheBestViewHoldsAlmostAllImportance)
{
  auto cup = itaotest::ReadOBJ("cup.obj");
  for (int views : { 1, 3 })
  {
    auto f = itaotest::MakeFilter(vtkInformationAmbientOcclusion::EMBREE, 3, 64);
    f->SetImportanceMode(vtkInformationAmbientOcclusion::BEST_VIEWS);
    f->SetNumberOfBestViews(views);
    f->SetInputData(cup);
    f->Update();
    vtkPolyData* sphere = f->GetOutput(1);
    const auto pv = PointArray(sphere, "ViewpointProbability");
    const auto rank = PointArray(sphere, "BestViewRank");
    ASSERT_EQ(pv.size(), 642u);
    double selected = 0.0;
    int count = 0;
    for (std::size_t v = 0; v < pv.size(); ++v)
    {
      if (rank[v] > 0)
      {
        EXPECT_NEAR(pv[v], 0.99 / views, 1e-12);
        selected += pv[v];
        ++count;
      }
    }
    EXPECT_EQ(count, views);
    EXPECT_NEAR(selected, 0.99, 1e-12);
  }
  // A threshold of 1 stops after the first view (its VMI is below I(V,O)).
  auto f = itaotest::MakeFilter(vtkInformationAmbientOcclusion::EMBREE, 3, 64);
  f->SetImportanceMode(vtkInformationAmbientOcclusion::BEST_VIEWS);
  f->SetNumberOfBestViews(8);
  f->SetViewSelectionThreshold(1.0);
  f->SetInputData(cup);
  f->Update();
  const auto rank = PointArray(f->GetOutput(1), "BestViewRank");
  EXPECT_EQ(std::count_if(rank.begin(), rank.end(), [](double r) { return r > 0; }), 1);
}

// PictureViewpoint is the lowest-VMI view 10 to 50 degrees above the horizon
// of ViewUp; BestViewpoint the lowest-VMI view of all. ViewUp changes no measure.
TEST(Appearance, PictureViewpointIsAboveTheHorizonOfViewUp)
{
  auto cup = itaotest::ReadOBJ("cup.obj"); // its axis is +Z
  std::vector<double> pmi[2];
  for (int zUp = 0; zUp < 2; ++zUp)
  {
    auto f = itaotest::MakeFilter(vtkInformationAmbientOcclusion::EMBREE, 2, 64);
    const double up[3] = { 0, zUp ? 0.0 : 2.0, zUp ? 1.0 : 0.0 };
    f->SetViewUp(up);
    vtkPolyData* out = RunOn(f, cup);
    pmi[zUp] = CellArray(out, "PMI");
    vtkDataArray* fieldUp = out->GetFieldData()->GetArray("ViewUp");
    ASSERT_TRUE(fieldUp && fieldUp->GetNumberOfComponents() == 3);
    EXPECT_EQ(fieldUp->GetComponent(0, 1), up[1]);
    const int picture = static_cast<int>(itaotest::FieldValue(out, "PictureViewpoint"));
    const int best = static_cast<int>(itaotest::FieldValue(out, "BestViewpoint"));
    vtkPolyData* sphere = f->GetOutput(1);
    const auto vmi = PointArray(sphere, "VMI");
    ASSERT_GE(picture, 0);
    EXPECT_EQ(vmi[best], *std::min_element(vmi.begin(), vmi.end()));
    // The sphere's centre is the mean of its points (an icosphere).
    double centre[3] = { 0, 0, 0 }, x[3];
    for (vtkIdType v = 0; v < sphere->GetNumberOfPoints(); ++v)
    {
      sphere->GetPoint(v, x);
      for (int k = 0; k < 3; ++k)
        centre[k] += x[k] / sphere->GetNumberOfPoints();
    }
    auto elevation = [&](vtkIdType v) {
      sphere->GetPoint(v, x);
      const double d[3] = { x[0] - centre[0], x[1] - centre[1], x[2] - centre[2] };
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      return std::asin((d[0] * up[0] + d[1] * up[1] + d[2] * up[2]) / (len * std::sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]))) * 180.0 / std::acos(-1.0);
    };
    EXPECT_GE(elevation(picture), 10.0 - 1e-9);
    EXPECT_LE(elevation(picture), 50.0 + 1e-9);
    for (vtkIdType v = 0; v < sphere->GetNumberOfPoints(); ++v)
    {
      if (elevation(v) >= 10.0 && elevation(v) <= 50.0)
      {
        EXPECT_GE(vmi[v], vmi[picture]) << "view " << v;
      }
    }
  }
  EXPECT_EQ(pmi[0], pmi[1]) << "ViewUp must not change a measure";
  // A zero up is refused with an error and the value kept.
  vtkNew<vtkInformationAmbientOcclusion> f;
  f->GlobalWarningDisplayOff();
  f->SetViewUp(0.0, 0.0, 0.0);
  f->SetViewUp(std::nan(""), 1.0, 0.0);
  EXPECT_EQ(f->GetViewUp()[1], 1.0);
  EXPECT_EQ(f->GetViewUp()[0], 0.0);
}
