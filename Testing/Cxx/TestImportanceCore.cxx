// The view-selection and saliency maths of itaoImportance/itaoSaliency against
// direct (dense, brute-force) evaluations on synthetic channels, and the
// engine's identity sum_v p(v) VMI(v) = sum_o p(o) PMI(o) in every importance
// mode on a rendered concave scene.
#include "ITAOTestBoxGrid.h"

#include "itaoChannel.h"
#include "itaoEngine.h"
#include "itaoImportance.h"
#include "itaoParallel.h"
#include "itaoSaliency.h"
#include "itaoVisibility.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <utility>
#include <limits>
#include <memory>
#include <set>

using namespace itao;

namespace
{

/// A grid of nx x ny squares, each split in two triangles (one cell each), in z = 0.
Scene Grid(int nx, int ny, bool splitPoints)
{
  Scene s;
  auto point = [&](int i, int j) {
    s.Points.push_back(static_cast<float>(i) / nx - 0.5f);
    s.Points.push_back(static_cast<float>(j) / ny - 0.5f);
    s.Points.push_back(0.0f);
    return static_cast<uint32_t>(s.Points.size() / 3 - 1);
  };
  std::vector<uint32_t> shared;
  if (!splitPoints)
  {
    for (int j = 0; j <= ny; ++j)
    {
      for (int i = 0; i <= nx; ++i)
      {
        shared.push_back(point(i, j));
      }
    }
  }
  auto id = [&](int i, int j) { return splitPoints ? point(i, j) : shared[j * (nx + 1) + i]; };
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      const uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1);
      const uint32_t a2 = splitPoints ? id(i, j) : a, c2 = splitPoints ? id(i + 1, j + 1) : c,
                     d = id(i, j + 1);
      s.Triangles.insert(s.Triangles.end(), { a, b, c, a2, c2, d });
    }
  }
  return s;
}

/// Random sparse histograms: each view sees a random subset of the cells.
std::vector<ViewHistogram> RandomHistograms(
  std::size_t nc, std::size_t nv, unsigned seed, double density)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<ViewHistogram> hs(nv);
  for (std::size_t v = 0; v < nv; ++v)
  {
    for (std::size_t o = 0; o < nc; ++o)
    {
      if (u(rng) < density)
      {
        hs[v].Cells.push_back(static_cast<uint32_t>(o));
        hs[v].Areas.push_back(0.05 + u(rng));
        hs[v].Total += hs[v].Areas.back();
      }
    }
  }
  return hs;
}

/// The adjacency of the scene's triangles, each one a cell of its own.
CellAdjacency TriangleAdjacency(const Scene& s)
{
  const std::size_t nc = s.GetNumberOfTriangles();
  std::vector<uint32_t> triCell(nc);
  for (uint32_t t = 0; t < nc; ++t)
  {
    triCell[t] = t;
  }
  CellAdjacency adj;
  BuildCellAdjacency(s, triCell, nc, adj);
  return adj;
}

InformationChannel Channel(const std::vector<ViewHistogram>& hs, std::size_t nc)
{
  InformationChannel c;
  c.Initialize(nc, hs.size());
  for (std::size_t v = 0; v < hs.size(); ++v)
  {
    c.AddView(v, hs[v].Total, hs[v]);
  }
  c.FinishCells();
  return c;
}

double Entropy(const std::vector<double>& p)
{
  double h = 0.0;
  for (double x : p)
  {
    h -= x > 0.0 ? x * std::log2(x) : 0.0;
  }
  return h;
}

} // namespace

TEST(Adjacency, GridEdgesAndWelding)
{
  // 3 x 2 squares = 12 triangles. Interior edges: each square's diagonal (6),
  // plus the 1 x 3 horizontal and 2 x 2 vertical interior grid edges: 6 + 3 + 4 = 13.
  for (bool split : { false, true })
  {
    const Scene s = Grid(3, 2, split);
    std::vector<uint32_t> triCell(12);
    for (uint32_t t = 0; t < 12; ++t)
    {
      triCell[t] = t;
    }
    CellAdjacency adj;
    BuildCellAdjacency(s, triCell, 12, adj);
    EXPECT_EQ(adj.NumberOfEdges, 13u) << "split points: " << split;
    ASSERT_EQ(adj.Offsets.back(), 26u);
    // Reference: two triangles are neighbours when they share two corner positions.
    for (uint32_t a = 0; a < 12; ++a)
    {
      std::set<uint32_t> expected, got;
      for (uint32_t b = 0; b < 12; ++b)
      {
        int shared = 0;
        for (int i = 0; i < 3; ++i)
        {
          for (int j = 0; j < 3; ++j)
          {
            const float* p = &s.Points[3 * s.Triangles[3 * a + i]];
            const float* q = &s.Points[3 * s.Triangles[3 * b + j]];
            shared += p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
          }
        }
        if (a != b && shared == 2)
        {
          expected.insert(b);
        }
      }
      for (uint64_t n = adj.Offsets[a]; n < adj.Offsets[a + 1]; ++n)
      {
        got.insert(adj.Neighbors[n]);
      }
      EXPECT_EQ(got, expected) << "cell " << a;
    }
  }
  // Two triangles of one cell (a quad): its diagonal is not an adjacency.
  const Scene s = Grid(2, 1, false);
  CellAdjacency adj;
  BuildCellAdjacency(s, { 0, 0, 1, 1 }, 2, adj);
  EXPECT_EQ(adj.NumberOfEdges, 1u);
}

TEST(Saliency, MatchesDenseJensenShannon)
{
  const Scene s = Grid(4, 3, false);
  const std::size_t nc = 24, nv = 9;
  const CellAdjacency adj = TriangleAdjacency(s);
  auto hs = RandomHistograms(nc, nv, 7, 0.6);
  hs[3].Cells.clear(); // one cell (3) never seen: it must get NaN and drop out of the means
  for (auto& h : hs)
  {
    for (std::size_t k = 0; k < h.Cells.size(); ++k)
    {
      if (h.Cells[k] == 3)
      {
        h.Total -= h.Areas[k];
        h.Cells.erase(h.Cells.begin() + k);
        h.Areas.erase(h.Areas.begin() + k);
        break;
      }
    }
  }
  const InformationChannel c = Channel(hs, nc);
  std::vector<double> sal;
  std::string error;
  ASSERT_TRUE(ComputeSaliency(
    c, [&](std::size_t v) { return &hs[v]; }, adj, sal, error))
    << error;

  // Dense p(v|o).
  const auto& pv = c.GetViewProbabilities();
  const auto& po = c.GetCellProbabilities();
  std::vector<std::vector<double>> pvo(nc, std::vector<double>(nv, 0.0));
  for (std::size_t v = 0; v < nv; ++v)
  {
    for (std::size_t k = 0; k < hs[v].Cells.size(); ++k)
    {
      const uint32_t o = hs[v].Cells[k];
      pvo[o][v] = pv[v] * hs[v].Areas[k] / hs[v].Total / po[o];
    }
  }
  double maxSal = 0.0;
  for (std::size_t i = 0; i < nc; ++i)
  {
    if (!(po[i] > 0))
    {
      EXPECT_TRUE(std::isnan(sal[i]));
      continue;
    }
    double sum = 0.0;
    int n = 0;
    for (uint64_t e = adj.Offsets[i]; e < adj.Offsets[i + 1]; ++e)
    {
      const uint32_t j = adj.Neighbors[e];
      if (!(po[j] > 0))
      {
        continue;
      }
      const double a = po[i] / (po[i] + po[j]), b = 1.0 - a;
      std::vector<double> mix(nv);
      for (std::size_t v = 0; v < nv; ++v)
      {
        mix[v] = a * pvo[i][v] + b * pvo[j][v];
      }
      sum += Entropy(mix) - a * Entropy(pvo[i]) - b * Entropy(pvo[j]);
      ++n;
    }
    ASSERT_GT(n, 0);
    EXPECT_NEAR(sal[i], sum / n, 1e-12) << "cell " << i;
    maxSal = std::max(maxSal, sal[i]);
  }
  EXPECT_GT(maxSal, 0.05); // random channels differ: the comparison is not 0 == 0
}

TEST(Saliency, DisjointViewsGiveOneBitIdenticalGiveZero)
{
  // Two triangles sharing an edge. Views 0 and 1 see one cell each, equal
  // areas: p(V|o0) and p(V|o1) are disjoint with pi = 1/2, JS = H(1/2) = 1 bit.
  const Scene s = Grid(1, 1, false);
  CellAdjacency adj;
  BuildCellAdjacency(s, { 0, 1 }, 2, adj);
  ASSERT_EQ(adj.NumberOfEdges, 1u);
  std::vector<ViewHistogram> hs(2);
  hs[0].Cells = { 0 };
  hs[0].Areas = { 1.0 };
  hs[0].Total = 1.0;
  hs[1].Cells = { 1 };
  hs[1].Areas = { 1.0 };
  hs[1].Total = 1.0;
  std::vector<double> sal;
  std::string error;
  auto src = [&](std::size_t v) { return &hs[v]; };
  ASSERT_TRUE(ComputeSaliency(Channel(hs, 2), src, adj, sal, error));
  EXPECT_NEAR(sal[0], 1.0, 1e-12);
  EXPECT_NEAR(sal[1], 1.0, 1e-12);
  // Both views see both cells in the same proportions: p(V|o0) = p(V|o1), JS = 0.
  for (auto& h : hs)
  {
    h.Cells = { 0, 1 };
    h.Areas = { 1.0, 3.0 };
    h.Total = 4.0;
  }
  hs[1].Areas = { 2.0, 6.0 };
  hs[1].Total = 8.0;
  ASSERT_TRUE(ComputeSaliency(Channel(hs, 2), src, adj, sal, error));
  EXPECT_NEAR(sal[0], 0.0, 1e-12);
  EXPECT_NEAR(sal[1], 0.0, 1e-12);
}

// On a pool's threads (each view's entries shared out) the saliency is the
// single-threaded one to the bit, also with a view that has an entry of zero
// area (added on one thread) and on a grid large enough for several ranges
// of entries per view.
TEST(Saliency, ThreadsGiveTheSameBits)
{
  const Scene s = Grid(120, 100, false);
  const std::size_t nc = 2 * 120 * 100, nv = 12;
  const CellAdjacency adj = TriangleAdjacency(s);
  auto hs = RandomHistograms(nc, nv, 5, 0.6);
  ASSERT_GT(hs[0].Cells.size(), 3 * 4096u) << "several ranges of entries in a view";
  hs[4].Total -= hs[4].Areas[17];
  hs[4].Areas[17] = 0.0;
  const InformationChannel c = Channel(hs, nc);
  auto src = [&](std::size_t v) { return &hs[v]; };
  std::vector<double> alone;
  std::string error;
  ASSERT_TRUE(ComputeSaliency(c, src, adj, alone, error)) << error;
  double maxSal = 0.0;
  for (double x : alone)
  {
    maxSal = std::max(maxSal, x);
  }
  EXPECT_GT(maxSal, 0.05);
  for (const int threads : { 2, 3 })
  {
    itao::ThreadPool pool(threads);
    std::vector<double> shared;
    ASSERT_TRUE(ComputeSaliency(c, src, adj, shared, error, &pool)) << error;
    ASSERT_EQ(shared.size(), alone.size());
    EXPECT_EQ(std::memcmp(shared.data(), alone.data(), alone.size() * sizeof(double)), 0)
      << threads << " threads";
  }
}

// The floor is a share of p(V): "almost all importance on the best view" at
// any number of views; with nobody else seeing the mesh the selection gets all.
TEST(ViewSelection, TheFloorIsAShareOfTheTotal)
{
  for (std::size_t nv : { 12u, 642u, 10242u })
  {
    std::vector<int> rank(nv, 0);
    std::vector<double> pv(nv, 1.0 / nv);
    rank[3] = 1;
    pv[7] = 0.0;
    const std::vector<double> w = itao::SelectedViewWeights(rank, pv, 0.01);
    double total = 0.0;
    for (double x : w)
    {
      total += x;
    }
    EXPECT_NEAR(total, 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(w[3], 0.99);
    EXPECT_EQ(w[7], 0.0);
    EXPECT_DOUBLE_EQ(w[0], 0.01 / (nv - 2));
  }
  const std::vector<double> alone = itao::SelectedViewWeights({ 1, 0, 2 }, { 0.5, 0.0, 0.5 }, 0.2);
  EXPECT_EQ(alone, (std::vector<double>{ 0.5, 0.0, 0.5 }));
}

// With a threshold the greedy selection stops at the first merged view whose
// divergence is at most that fraction of I(V,O); 0 keeps N views.
TEST(ViewSelection, StopsAtAFractionOfTheMutualInformation)
{
  const std::size_t nc = 40, nv = 15;
  const auto hs = RandomHistograms(nc, nv, 11, 0.35);
  const InformationChannel c = Channel(hs, nc);
  std::vector<double> vmi(nv);
  for (std::size_t v = 0; v < nv; ++v)
  {
    vmi[v] = c.ComputeViewMeasures(hs[v]).VMI;
  }
  auto src = [&](std::size_t v) { return &hs[v]; };
  Options opt;
  opt.Importance = ImportanceMode::BestViews;
  opt.NumberOfBestViews = 8;
  std::vector<double> weights;
  std::vector<int> all, rank;
  std::string error;
  ASSERT_TRUE(SelectViewImportance(opt, c, vmi, src, nullptr, weights, all, error)) << error;
  // The merged divergence after each step of the full selection.
  std::vector<const ViewHistogram*> chosen(8);
  std::vector<double> chosenPv(8), target(c.GetCellProbabilities()), divergence;
  for (std::size_t v = 0; v < nv; ++v)
  {
    if (all[v] > 0)
    {
      chosen[all[v] - 1] = &hs[v];
      chosenPv[all[v] - 1] = c.GetViewProbabilities()[v];
    }
  }
  for (std::size_t k = 1; k <= 8; ++k)
  {
    divergence.push_back(MergedViewDivergence({ chosen.begin(), chosen.begin() + k },
      { chosenPv.begin(), chosenPv.begin() + k }, target));
  }
  const double mi = c.GetMutualInformation();
  // A threshold between the divergences after steps 3 and 2 stops after 3.
  ASSERT_LT(divergence[2], divergence[1]);
  opt.ViewSelectionThreshold = 0.5 * (divergence[1] + divergence[2]) / mi;
  ASSERT_TRUE(SelectViewImportance(opt, c, vmi, src, nullptr, weights, rank, error)) << error;
  int selected = 0;
  for (std::size_t v = 0; v < nv; ++v)
  {
    selected += rank[v] > 0;
    EXPECT_EQ(rank[v], all[v] <= 3 ? all[v] : 0) << "view " << v;
  }
  EXPECT_EQ(selected, 3);
  // Above the first view's VMI / I(V,O): one view.
  opt.ViewSelectionThreshold = std::min(1.0, 1.01 * divergence[0] / mi);
  ASSERT_TRUE(SelectViewImportance(opt, c, vmi, src, nullptr, weights, rank, error)) << error;
  EXPECT_EQ(std::count_if(rank.begin(), rank.end(), [](int r) { return r > 0; }), 1);
}

TEST(ViewSelection, GreedyStepsMinimiseTheMergedViewDivergence)
{
  const std::size_t nc = 40, nv = 15;
  auto hs = RandomHistograms(nc, nv, 11, 0.35);
  hs[5] = ViewHistogram(); // a view that sees nothing: never selected, weight 0
  const InformationChannel c = Channel(hs, nc);
  std::vector<double> vmi(nv);
  for (std::size_t v = 0; v < nv; ++v)
  {
    vmi[v] = c.ComputeViewMeasures(hs[v]).VMI;
  }
  const auto& pv = c.GetViewProbabilities();
  auto src = [&](std::size_t v) { return &hs[v]; };
  for (ImportanceMode mode : { ImportanceMode::BestViews, ImportanceMode::SalientViews })
  {
    Options opt;
    opt.Importance = mode;
    opt.NumberOfBestViews = 5;
    opt.ImportanceFloor = 0.01;
    // Saliency in [0.2, 1]: above the 1e-3 floor, so t(o) = p(o) S(o) / sum p S.
    std::vector<double> sal(nc);
    std::vector<double> target(c.GetCellProbabilities());
    double z = 0.0;
    for (std::size_t o = 0; o < nc; ++o)
    {
      sal[o] = 0.2 + 0.8 * std::fabs(std::sin(1.7 * o + 0.3));
      if (mode == ImportanceMode::SalientViews)
      {
        target[o] *= sal[o];
      }
      z += target[o];
    }
    for (double& t : target)
    {
      t /= z;
    }
    std::vector<double> weights;
    std::vector<int> rank;
    std::string error;
    ASSERT_TRUE(SelectViewImportance(opt, c, vmi, src, &sal, weights, rank, error)) << error;
    std::vector<int> order(5, -1);
    for (std::size_t v = 0; v < nv; ++v)
    {
      if (rank[v] > 0)
      {
        ASSERT_LE(rank[v], 5);
        EXPECT_EQ(order[rank[v] - 1], -1) << "rank given twice";
        order[rank[v] - 1] = static_cast<int>(v);
        EXPECT_DOUBLE_EQ(weights[v], 0.99 / 5); // 5 selected share 1 - floor
      }
      else
      {
        // 9 other views see something and share the floor (0.01) of p(V).
        EXPECT_DOUBLE_EQ(weights[v], v == 5 ? 0.0 : 0.01 / 9);
      }
    }
    EXPECT_EQ(rank[5], 0);
    // Each step's choice minimises KL(mixture || t), evaluated directly.
    std::vector<const ViewHistogram*> chosen;
    std::vector<double> chosenP;
    for (int k = 0; k < 5; ++k)
    {
      ASSERT_GE(order[k], 0);
      double bestKL = std::numeric_limits<double>::infinity();
      for (std::size_t v = 0; v < nv; ++v)
      {
        if (v == 5 || std::find(order.begin(), order.begin() + k, static_cast<int>(v)) !=
            order.begin() + k)
        {
          continue;
        }
        auto views = chosen;
        auto p = chosenP;
        views.push_back(&hs[v]);
        p.push_back(pv[v]);
        bestKL = std::min(bestKL, MergedViewDivergence(views, p, target));
      }
      chosen.push_back(&hs[order[k]]);
      chosenP.push_back(pv[order[k]]);
      const double kl = MergedViewDivergence(chosen, chosenP, target);
      EXPECT_NEAR(kl, bestKL, 1e-12) << "step " << k + 1;
      if (k == 0 && mode == ImportanceMode::BestViews)
      {
        // v1 = argmin VMI(v), and the merged "view" of one view is that view.
        EXPECT_NEAR(kl, vmi[order[0]], 1e-12);
        double minVMI = std::numeric_limits<double>::infinity();
        int argmin = -1;
        for (std::size_t v = 0; v < nv; ++v)
        {
          if (v != 5 && vmi[v] < minVMI)
          {
            minVMI = vmi[v];
            argmin = static_cast<int>(v);
          }
        }
        EXPECT_EQ(order[0], argmin);
      }
    }
  }
}

TEST(ViewSelection, CustomWeightChecks)
{
  std::string error;
  EXPECT_TRUE(CheckCustomWeights({ 0.0, 1.0, 2.5 }, 3, error));
  EXPECT_FALSE(CheckCustomWeights({ 1.0, 1.0 }, 3, error));
  EXPECT_NE(error.find("needs 3 weights"), std::string::npos) << error;
  EXPECT_FALSE(CheckCustomWeights({ 1.0, -1.0, 1.0 }, 3, error));
  EXPECT_NE(error.find("weight 1 is negative"), std::string::npos) << error;
  EXPECT_FALSE(CheckCustomWeights({ 1.0, 1.0, std::nan("") }, 3, error));
  EXPECT_NE(error.find("weight 2 is not a finite number"), std::string::npos) << error;
  EXPECT_FALSE(CheckCustomWeights({ 0.0, 0.0, 0.0 }, 3, error));
  EXPECT_NE(error.find("all weights are zero"), std::string::npos) << error;
}

namespace
{

/// Adds an axis-aligned box [lo, hi] as 12 triangles (one cell each); `open`
/// leaves out the +z face (a cup).
void AddBox(Scene& s, std::vector<uint32_t>& triCell, const float lo[3], const float hi[3],
  bool open)
{
  const uint32_t base = static_cast<uint32_t>(s.GetNumberOfPoints());
  for (int k = 0; k < 8; ++k)
  {
    s.Points.push_back(k & 1 ? hi[0] : lo[0]);
    s.Points.push_back(k & 2 ? hi[1] : lo[1]);
    s.Points.push_back(k & 4 ? hi[2] : lo[2]);
  }
  const int faces[6][4] = { { 0, 2, 3, 1 }, { 4, 5, 7, 6 }, { 0, 1, 5, 4 }, { 2, 6, 7, 3 },
    { 0, 4, 6, 2 }, { 1, 3, 7, 5 } }; // -z, +z, -y, +y, -x, +x, outward
  for (int f = 0; f < 6; ++f)
  {
    if (open && f == 1)
    {
      continue;
    }
    const int* q = faces[f];
    for (int t = 0; t < 2; ++t)
    {
      const uint32_t c = static_cast<uint32_t>(triCell.empty() ? 0 : triCell.back() + 1);
      s.Triangles.insert(s.Triangles.end(),
        { base + q[0], base + q[1 + t], base + q[2 + t] });
      triCell.push_back(c);
    }
  }
}

/// A cup (open box) with a small box inside, in the unit sphere: real occlusion.
SurfaceInput CupScene()
{
  SurfaceInput in;
  const float lo[3] = { -0.5f, -0.5f, -0.5f }, hi[3] = { 0.5f, 0.5f, 0.5f };
  const float lo2[3] = { -0.2f, -0.2f, -0.5f }, hi2[3] = { 0.1f, 0.2f, 0.0f };
  AddBox(in.Triangles, in.TriangleCell, lo, hi, true);
  AddBox(in.Triangles, in.TriangleCell, lo2, hi2, false);
  in.NumberOfCells = in.TriangleCell.back() + 1;
  return in;
}

/// The cup with every face an n x n grid of quads (two triangles each, one
/// cell per quad, or per triangle with `cellPerTriangle`): most triangles are
/// under a pixel at 64^2, so the analytic estimator keeps visibility bits.
SurfaceInput FineCupScene(int n, bool cellPerTriangle)
{
  SurfaceInput in;
  Scene& s = in.Triangles;
  uint32_t cell = 0;
  auto box = [&](const float lo[3], const float hi[3], bool open) {
    itaotest::BoxFaceGrids(
      lo, hi, n, open, s.GetNumberOfPoints(),
      [&s](const float* x) { s.Points.insert(s.Points.end(), { x[0], x[1], x[2] }); },
      [&](const std::size_t* q) {
        const uint32_t a = uint32_t(q[0]), b = uint32_t(q[1]), c = uint32_t(q[2]),
                       d = uint32_t(q[3]);
        s.Triangles.insert(s.Triangles.end(), { a, b, c, a, c, d });
        in.TriangleCell.push_back(cell);
        cell += cellPerTriangle;
        in.TriangleCell.push_back(cell);
        ++cell;
      });
  };
  const float lo[3] = { -0.5f, -0.5f, -0.5f }, hi[3] = { 0.5f, 0.5f, 0.5f };
  const float lo2[3] = { -0.2f, -0.2f, -0.5f }, hi2[3] = { 0.1f, 0.2f, 0.0f };
  box(lo, hi, true);
  box(lo2, hi2, false);
  in.NumberOfCells = cell;
  return in;
}

/// Two runs' per-view measures, to 1e-12, and their best viewpoint.
void ExpectSameViewMeasures(const Result& a, const Result& b)
{
  ASSERT_EQ(a.VMI.size(), b.VMI.size());
  for (std::size_t v = 0; v < a.VMI.size(); ++v)
  {
    EXPECT_NEAR(a.VMI[v], b.VMI[v], 1e-12) << v;
    EXPECT_NEAR(a.ViewEntropy[v], b.ViewEntropy[v], 1e-12) << v;
  }
  EXPECT_EQ(a.BestViewpoint, b.BestViewpoint);
}

class EngineBackends : public ::testing::TestWithParam<int>
{
protected:
  std::unique_ptr<VisibilityBackend> Backend()
  {
    std::string error;
    auto b = this->GetParam() == 0 ? CreateOSMesaBackend(error) : CreateEmbreeBackend(1, error);
    EXPECT_TRUE(b) << error;
    return b;
  }
  Result Run(const SurfaceInput& in, const Options& opt)
  {
    Result r;
    auto b = this->Backend();
    EngineServices services;
    services.Primary = b.get();
    std::string error;
    EXPECT_TRUE(b && RunEngine(in, opt, services, r, error)) << error;
    return r;
  }
  /// `opt` with a cache budget of `budget` bytes, then with none (every later
  /// pass renders the views again).
  std::pair<Result, Result> CachedAndRendered(
    const SurfaceInput& in, Options opt, std::size_t budget)
  {
    opt.CacheLimitBytes = budget;
    Result cached = this->Run(in, opt);
    opt.CacheLimitBytes = 0;
    return { std::move(cached), this->Run(in, opt) };
  }
};

} // namespace

TEST_P(EngineBackends, IdentityInEveryImportanceMode)
{
  const SurfaceInput in = CupScene();
  for (ImportanceMode mode : { ImportanceMode::ProjectedArea, ImportanceMode::Uniform,
         ImportanceMode::BestViews, ImportanceMode::SalientViews, ImportanceMode::Custom })
  {
    Options opt;
    opt.ViewpointSubdivision = 1;
    opt.Resolution = 64;
    opt.Importance = mode;
    opt.NumberOfBestViews = 3;
    opt.ImportanceFloor = 0.05;
    for (std::size_t v = 0; v < 42; ++v)
    {
      opt.CustomWeights.push_back(0.5 + std::fabs(std::cos(0.9 * v)));
    }
    const Result r = this->Run(in, opt);
    ASSERT_EQ(r.VMI.size(), 42u);
    double viaViews = 0.0, viaCells = 0.0, sumPv = 0.0;
    for (std::size_t v = 0; v < 42; ++v)
    {
      viaViews += r.ViewProbability[v] * r.VMI[v];
      sumPv += r.ViewProbability[v];
    }
    for (std::size_t o = 0; o < in.NumberOfCells; ++o)
    {
      if (r.CellProbability[o] > 0)
      {
        viaCells += r.CellProbability[o] * r.PMI[o];
      }
    }
    const int m = static_cast<int>(mode);
    EXPECT_NEAR(sumPv, 1.0, 1e-12) << "mode " << m;
    EXPECT_GT(r.MutualInformation, 0.1) << "mode " << m;
    EXPECT_NEAR(viaViews / r.MutualInformation, 1.0, 1e-9) << "mode " << m;
    EXPECT_NEAR(viaCells / r.MutualInformation, 1.0, 1e-9) << "mode " << m;
    EXPECT_EQ(r.Saliency.empty(), mode != ImportanceMode::SalientViews) << "mode " << m;
    if (mode == ImportanceMode::BestViews || mode == ImportanceMode::SalientViews)
    {
      // Three selected views share 0.95 of the importance equally; the 39
      // others (all see the cup) share the floor, 0.05, equally.
      int selected = 0;
      for (std::size_t v = 0; v < 42; ++v)
      {
        const double expected = r.BestViewRank[v] > 0 ? 0.95 / 3 : 0.05 / 39;
        EXPECT_NEAR(r.ViewProbability[v], expected, 1e-12) << "view " << v;
        selected += r.BestViewRank[v] > 0;
      }
      EXPECT_EQ(selected, 3);
    }
    else if (mode == ImportanceMode::Custom)
    {
      double w = 0.0;
      for (double x : opt.CustomWeights)
      {
        w += x;
      }
      for (std::size_t v = 0; v < 42; ++v)
      {
        EXPECT_NEAR(r.ViewProbability[v], opt.CustomWeights[v] / w, 1e-12);
      }
    }
  }
}

// Past the cache budget the selection and the saliency render the views again:
// the same numbers as from the cache.
TEST_P(EngineBackends, SelectionWithoutCacheMatchesCached)
{
  const SurfaceInput in = CupScene();
  Options opt;
  opt.ViewpointSubdivision = 1;
  opt.Resolution = 64;
  opt.Importance = ImportanceMode::SalientViews;
  opt.NumberOfBestViews = 2;
  const auto runs = this->CachedAndRendered(in, opt, opt.CacheLimitBytes);
  const Result &cached = runs.first, &rendered = runs.second;
  EXPECT_TRUE(cached.HistogramsCached);
  EXPECT_FALSE(rendered.HistogramsCached);
  EXPECT_EQ(cached.BestViewRank, rendered.BestViewRank);
  ASSERT_EQ(cached.Saliency.size(), in.NumberOfCells);
  for (std::size_t o = 0; o < in.NumberOfCells; ++o)
  {
    EXPECT_NEAR(cached.Saliency[o], rendered.Saliency[o], 1e-12);
    EXPECT_NEAR(cached.PMI[o], rendered.PMI[o], 1e-12);
  }
  // The per-view measures of the second pass (rendered again, pipelined).
  for (ImportanceMode mode : { ImportanceMode::SalientViews, ImportanceMode::ProjectedArea })
  {
    opt.Importance = mode;
    const auto modeRuns = this->CachedAndRendered(in, opt, std::size_t(512) << 20);
    ExpectSameViewMeasures(modeRuns.first, modeRuns.second);
  }
}

// On a fine mesh the later passes rebuild the histograms from visibility
// bits: the same numbers as rendering every view again, for the selection,
// the saliency and the per-view measures; and the bits fit a budget of 1 MB
// where the histograms (a few MB here) would not. With the default budget the
// histograms are kept, packed (one-sample triangles: float areas, cells as a
// bitmap): the same numbers again.
TEST_P(EngineBackends, VisibilityBitsMatchRenderingAgain)
{
  for (const std::size_t budget : { std::size_t(1) << 20, std::size_t(512) << 20 })
  for (const bool cellPerTriangle : { true, false })
  {
    const SurfaceInput in = FineCupScene(36, cellPerTriangle);
    ASSERT_GT(in.Triangles.GetNumberOfTriangles(), 20000u);
    Options opt;
    opt.ViewpointSubdivision = 1;
    opt.Resolution = 64;
    opt.NumberOfBestViews = 3;
    for (ImportanceMode mode : { ImportanceMode::SalientViews, ImportanceMode::ProjectedArea })
    {
      opt.Importance = mode;
      const auto runs = this->CachedAndRendered(in, opt, budget);
      const Result &a = runs.first, &b = runs.second;
      EXPECT_TRUE(a.HistogramsCached);
      EXPECT_FALSE(b.HistogramsCached);
      EXPECT_EQ(a.BestViewRank, b.BestViewRank);
      ExpectSameViewMeasures(a, b);
      ASSERT_EQ(a.PMI.size(), in.NumberOfCells);
      std::size_t seen = 0;
      for (std::size_t o = 0; o < in.NumberOfCells; ++o)
      {
        if (std::isfinite(a.PMI[o]))
        {
          ++seen;
          EXPECT_NEAR(a.PMI[o], b.PMI[o], 1e-12) << o;
        }
        if (!a.Saliency.empty())
        {
          EXPECT_EQ(std::isnan(a.Saliency[o]), std::isnan(b.Saliency[o])) << o;
          if (!std::isnan(a.Saliency[o]))
          {
            EXPECT_NEAR(a.Saliency[o], b.Saliency[o], 1e-12) << o;
          }
        }
      }
      EXPECT_GT(seen, in.NumberOfCells / 2);
    }
  }
}

TEST_P(EngineBackends, CustomWeightErrors)
{
  const SurfaceInput in = CupScene();
  Options opt;
  opt.ViewpointSubdivision = 0;
  opt.Resolution = 32;
  opt.Importance = ImportanceMode::Custom;
  auto b = this->Backend();
  ASSERT_TRUE(b);
  for (int k = 0; k < 3; ++k)
  {
    opt.CustomWeights.assign(12, 1.0);
    opt.CustomWeights[4] = k == 0 ? -1.0 : k == 1 ? std::nan("") : 0.0;
    if (k == 2)
    {
      opt.CustomWeights.assign(12, 0.0);
    }
    Result r;
    bool aborted = false;
    EngineServices services;
    services.Primary = b.get();
    services.Aborted = &aborted;
    std::string error;
    EXPECT_FALSE(RunEngine(in, opt, services, r, error));
    EXPECT_FALSE(aborted);
    EXPECT_NE(error.find("Custom importance"), std::string::npos) << error;
  }
}

INSTANTIATE_TEST_SUITE_P(ITAO, EngineBackends, ::testing::Values(0, 1),
  [](const ::testing::TestParamInfo<int>& info) {
    return std::string(info.param == 0 ? "OSMesa" : "Embree");
  });
