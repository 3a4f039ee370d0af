// The channel maths on hand-made counts, against values worked out by hand.
#include "itaoChannel.h"
#include "itaoViewHistogram.h"
#include "itaoMath.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <utility>

namespace
{
itao::ViewHistogram Hist(std::vector<uint32_t> cells, std::vector<double> areas)
{
  itao::ViewHistogram h;
  h.Cells = std::move(cells);
  h.Areas = std::move(areas);
  for (double a : h.Areas)
  {
    h.Total += a;
  }
  return h;
}

/*
 * Two views, four cells (cell 3 never seen), plus a third view that sees nothing.
 *   view 0: a = (2, 2, 0, 0)  -> p(O|v0) = (1/2, 1/2, 0, 0), a(v0) = 4
 *   view 1: a = (0, 1, 3, 0)  -> p(O|v1) = (0, 1/4, 3/4, 0), a(v1) = 4
 *   view 2: a = 0            -> p(v2) = 0
 * Projected area: p(v) = (1/2, 1/2, 0); p(o) = (1/4, 3/8, 3/8, 0).
 *   PMI(0) = 1 * log2(1 / (1/2)) = 1            (seen only from v0)
 *   PMI(1) = 2/3 log2(4/3) + 1/3 log2(2/3)      (p(V|o1) = (2/3, 1/3))
 *   PMI(2) = 1                                   (seen only from v1)
 *   PMI(3) = NaN                                 (p(o) = 0)
 *   VMI(v0) = 1/2 log2(2) + 1/2 log2(4/3)
 *   VMI(v1) = 1/4 log2(2/3) + 3/4 log2(2)
 *   H(v0) = 1, H(v1) = 2 - 3/4 log2(3)
 */
const std::vector<itao::ViewHistogram> Views = { Hist({ 0, 1 }, { 2, 2 }),
  Hist({ 1, 2 }, { 1, 3 }), Hist({}, {}) };

/// A linear congruential generator of doubles in [0, 1), for reproducible random views.
struct Random
{
  uint64_t State;
  double operator()()
  {
    this->State = this->State * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(this->State >> 11) / 9007199254740992.0;
  }
};

/// `nv` views of `nc` cells, each cell seen with probability `density`,
/// with areas spread over `decades` powers of ten.
std::vector<itao::ViewHistogram> RandomViews(
  Random& next, std::size_t nc, std::size_t nv, double density, double decades)
{
  std::vector<itao::ViewHistogram> views(nv);
  for (std::size_t v = 0; v < nv; ++v)
  {
    std::vector<uint32_t> cells;
    std::vector<double> areas;
    for (uint32_t o = 0; o < nc; ++o)
    {
      if (next() < density)
      {
        cells.push_back(o);
        areas.push_back(std::pow(10.0, -decades * next()));
      }
    }
    views[v] = Hist(cells, areas);
  }
  return views;
}

itao::InformationChannel Build(const std::vector<double>& weights, double q = 1.0)
{
  itao::InformationChannel c;
  c.Initialize(4, 3, q);
  for (std::size_t v = 0; v < Views.size(); ++v)
  {
    c.AddView(v, weights[v], Views[v]);
  }
  c.FinishCells();
  return c;
}
}

TEST(Channel, HandWorkedProjectedArea)
{
  const auto c = Build({ 4, 4, 0 });
  const auto& pv = c.GetViewProbabilities();
  EXPECT_DOUBLE_EQ(pv[0], 0.5);
  EXPECT_DOUBLE_EQ(pv[1], 0.5);
  EXPECT_DOUBLE_EQ(pv[2], 0.0);
  const auto& po = c.GetCellProbabilities();
  EXPECT_DOUBLE_EQ(po[0], 0.25);
  EXPECT_DOUBLE_EQ(po[1], 0.375);
  EXPECT_DOUBLE_EQ(po[2], 0.375);
  EXPECT_DOUBLE_EQ(po[3], 0.0);
  const auto& pmi = c.GetPMI();
  EXPECT_NEAR(pmi[0], 1.0, 1e-14);
  EXPECT_NEAR(pmi[1], 2.0 / 3 * std::log2(4.0 / 3) + 1.0 / 3 * std::log2(2.0 / 3), 1e-14);
  EXPECT_NEAR(pmi[2], 1.0, 1e-14);
  EXPECT_TRUE(std::isnan(pmi[3]));
  EXPECT_DOUBLE_EQ(c.GetVisibleArea()[1], 3.0);
  EXPECT_DOUBLE_EQ(c.GetVisibleArea()[3], 0.0);

  const auto m0 = c.ComputeViewMeasures(Views[0]);
  const auto m1 = c.ComputeViewMeasures(Views[1]);
  const auto m2 = c.ComputeViewMeasures(Views[2]);
  const double vmi0 = 0.5 + 0.5 * std::log2(4.0 / 3);
  const double vmi1 = 0.25 * std::log2(2.0 / 3) + 0.75;
  EXPECT_NEAR(m0.VMI, vmi0, 1e-14);
  EXPECT_NEAR(m1.VMI, vmi1, 1e-14);
  EXPECT_EQ(m2.VMI, 0.0);
  EXPECT_NEAR(m0.Entropy, 1.0, 1e-14);
  EXPECT_NEAR(m1.Entropy, 2.0 - 0.75 * std::log2(3.0), 1e-14);
  // I(V,O) both ways.
  EXPECT_NEAR(c.GetMutualInformation(), 0.5 * vmi0 + 0.5 * vmi1, 1e-14);
  // Hand value: 5/8 + 1/4 log2(4/3) + 1/8 log2(2/3).
  EXPECT_NEAR(c.GetMutualInformation(),
    0.625 + 0.25 * std::log2(4.0 / 3) + 0.125 * std::log2(2.0 / 3), 1e-14);
}

// The per-view measures from AddView's sum p log2 p (ComputeViewMeasures(v, h))
// against the ones with a logarithm per cell, on the hand-worked channel and
// on random views of 2000 cells (more than one block of the fused sums),
// with views of zero importance (they fall back) among them.
TEST(Channel, ViewMeasuresFromPass1)
{
  for (const auto& weights : { std::vector<double>{ 1, 1, 1 }, std::vector<double>{ 0, 3, 0 } })
  {
    const auto c = Build(weights);
    for (std::size_t v = 0; v < Views.size(); ++v)
    {
      const auto a = c.ComputeViewMeasures(Views[v]);
      const auto b = c.ComputeViewMeasures(v, Views[v]);
      EXPECT_NEAR(a.VMI, b.VMI, 1e-14) << v;
      EXPECT_NEAR(a.Entropy, b.Entropy, 1e-14) << v;
      EXPECT_NEAR(a.GeneralizedMI, b.GeneralizedMI, 1e-14) << v;
    }
  }
  const std::size_t nc = 2000, nv = 12;
  Random next{ 12345 };
  const std::vector<itao::ViewHistogram> views = RandomViews(next, nc, nv, 0.6, 6.0);
  itao::InformationChannel c;
  c.Initialize(nc, nv);
  for (std::size_t v = 0; v < nv; ++v)
  {
    c.AddView(v, v % 4 == 3 ? 0.0 : 0.5 + next(), views[v]);
  }
  c.FinishCells();
  double viaViews = 0.0;
  for (std::size_t v = 0; v < nv; ++v)
  {
    const auto a = c.ComputeViewMeasures(views[v]);
    const auto b = c.ComputeViewMeasures(v, views[v]);
    EXPECT_NEAR(a.VMI, b.VMI, 1e-12 * std::max(1.0, a.VMI)) << v;
    EXPECT_NEAR(a.Entropy, b.Entropy, 1e-12 * a.Entropy) << v;
    EXPECT_GT(b.Entropy, 5.0);
    viaViews += c.GetViewProbabilities()[v] * b.VMI;
  }
  EXPECT_NEAR(viaViews, c.GetMutualInformation(), 1e-12);
}

// Projected-area importance (w(v) = a(v)) takes a shortcut: S0 is the visible
// area until a view with another weight comes. Against the definitions,
// computed directly, with such a view first, in the middle, or none.
TEST(Channel, AreaWeightedViewsMatchTheDefinition)
{
  const std::size_t nc = 700, nv = 9;
  Random next{ 777 };
  const std::vector<itao::ViewHistogram> views = RandomViews(next, nc, nv, 0.5, 4.0);
  for (int other = -1; other < static_cast<int>(nv); other += 4) // none, views 3 and 7
  {
    for (const double factor : { 0.0, 0.5 })
    {
      std::vector<double> w(nv);
      for (std::size_t v = 0; v < nv; ++v)
      {
        w[v] = static_cast<int>(v) == other ? factor * views[v].Total : views[v].Total;
      }
      itao::InformationChannel c;
      c.Initialize(nc, nv);
      for (std::size_t v = 0; v < nv; ++v)
      {
        c.AddView(v, w[v], views[v]);
      }
      c.FinishCells();
      // p(v) = w/W; p(o) = sum_v p(v) p(o|v); PMI = sum_v p(v|o) log2(p(v|o)/p(v)).
      double W = 0.0;
      for (double x : w)
      {
        W += x;
      }
      std::vector<double> po(nc, 0.0), va(nc, 0.0), pmi(nc, 0.0);
      for (std::size_t v = 0; v < nv; ++v)
      {
        for (std::size_t k = 0; k < views[v].Cells.size(); ++k)
        {
          const uint32_t o = views[v].Cells[k];
          po[o] += w[v] / W * views[v].Areas[k] / views[v].Total;
          va[o] += views[v].Areas[k];
        }
      }
      for (std::size_t v = 0; v < nv; ++v)
      {
        for (std::size_t k = 0; k < views[v].Cells.size() && w[v] > 0.0; ++k)
        {
          const uint32_t o = views[v].Cells[k];
          const double pvo = w[v] / W * views[v].Areas[k] / views[v].Total / po[o];
          pmi[o] += pvo * std::log2(pvo / (w[v] / W));
        }
      }
      for (std::size_t o = 0; o < nc; ++o)
      {
        EXPECT_NEAR(c.GetVisibleArea()[o], va[o], 1e-13 * va[o]) << o;
        if (po[o] > 0.0)
        {
          EXPECT_NEAR(c.GetCellProbabilities()[o], po[o], 1e-12 * po[o]) << other << " " << o;
          EXPECT_NEAR(c.GetPMI()[o], pmi[o], 1e-11) << other << " " << factor << " " << o;
        }
      }
    }
  }
}

TEST(Channel, UniformIgnoresViewArea)
{
  // Uniform importance with view 1's areas doubled: p(O|v) and p(v) are unchanged.
  itao::InformationChannel c;
  c.Initialize(4, 3);
  c.AddView(0, 1.0, Views[0]);
  c.AddView(1, 1.0, Hist({ 1, 2 }, { 2, 6 }));
  c.AddView(2, 1.0, Views[2]); // sees nothing: p(v) = 0 despite its weight
  c.FinishCells();
  EXPECT_DOUBLE_EQ(c.GetViewProbabilities()[0], 0.5);
  EXPECT_DOUBLE_EQ(c.GetViewProbabilities()[2], 0.0);
  EXPECT_NEAR(c.GetPMI()[1], 2.0 / 3 * std::log2(4.0 / 3) + 1.0 / 3 * std::log2(2.0 / 3), 1e-14);
}

TEST(Channel, UnequalImportance)
{
  // p(v) = (1/4, 3/4): p(o) = (1/8, 1/8 + 3/16, 9/16, 0) = (1/8, 5/16, 9/16, 0).
  // p(V|o1) = (1/8 / (5/16), 3/16 / (5/16)) = (2/5, 3/5).
  const auto c = Build({ 1, 3, 0 });
  EXPECT_DOUBLE_EQ(c.GetCellProbabilities()[1], 5.0 / 16);
  EXPECT_NEAR(c.GetPMI()[1], 0.4 * std::log2(0.4 / 0.25) + 0.6 * std::log2(0.6 / 0.75), 1e-14);
  EXPECT_NEAR(c.GetPMI()[0], std::log2(4.0), 1e-14);
  EXPECT_NEAR(c.GetPMI()[2], std::log2(4.0 / 3), 1e-14);
}

TEST(Channel, GeneralizedTendsToShannonAndMatchesJoint)
{
  const auto shannon = Build({ 1, 3, 0 });
  for (double q : { 1.0 - 1e-6, 1.0 + 1e-6 })
  {
    const auto c = Build({ 1, 3, 0 }, q);
    for (int o = 0; o < 3; ++o)
    {
      EXPECT_NEAR(c.GetGeneralizedPMI()[o], shannon.GetPMI()[o], 1e-5);
    }
  }
  // sum_o p(o) Iq(o) = (sum_{v,o} p(v,o)^q (p(v) p(o))^(1-q) - 1) / (q - 1), in bits (/ ln 2).
  for (double q : { 0.5, 2.0, 3.0 })
  {
    const auto c = Build({ 1, 3, 0 }, q);
    const auto& pv = c.GetViewProbabilities();
    const auto& po = c.GetCellProbabilities();
    double s = 0.0;
    for (std::size_t v = 0; v < Views.size(); ++v)
    {
      for (std::size_t k = 0; k < Views[v].Cells.size(); ++k)
      {
        const uint32_t o = Views[v].Cells[k];
        const double pvo = pv[v] * Views[v].Areas[k] / Views[v].Total;
        s += std::pow(pvo, q) * std::pow(pv[v] * po[o], 1.0 - q);
      }
    }
    EXPECT_NEAR(c.GetGeneralizedMutualInformation(), (s - 1.0) / ((q - 1.0) * std::log(2.0)), 1e-12);
    double viaViews = 0.0;
    for (std::size_t v = 0; v < Views.size(); ++v)
    {
      viaViews += pv[v] * c.ComputeViewMeasures(Views[v]).GeneralizedMI;
    }
    EXPECT_NEAR(viaViews, (s - 1.0) / ((q - 1.0) * std::log(2.0)), 1e-12);
  }
}

TEST(Channel, TakeCellResultsMovesWhatTheGettersHeld)
{
  itao::InformationChannel c;
  c.Initialize(4, 3, 2.0);
  ASSERT_TRUE(c.SetViewColors({ 0.1, 0.2, 0.3, 0.9, 0.8, 0.7, 0.5, 0.5, 0.5 }));
  for (std::size_t v = 0; v < Views.size(); ++v)
  {
    c.AddView(v, 1.0, Views[v]);
  }
  c.FinishCells();
  const std::vector<double> pmi = c.GetPMI(), iq = c.GetGeneralizedPMI(),
                            area = c.GetVisibleArea(), po = c.GetCellProbabilities(),
                            color = c.GetColorInformation();
  ASSERT_EQ(pmi.size(), 4u);
  ASSERT_EQ(color.size(), 12u);
  EXPECT_NE(iq[1], pmi[1]); // q = 2: two different arrays
  itao::InformationChannel::CellResults r = c.TakeCellResults();
  const auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() &&
      std::equal(a.begin(), a.end(), b.begin(),
        [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); });
  };
  EXPECT_TRUE(same(r.PMI, pmi));
  EXPECT_TRUE(same(r.GeneralizedPMI, iq));
  EXPECT_TRUE(same(r.VisibleArea, area));
  EXPECT_TRUE(same(r.CellProbability, po));
  EXPECT_TRUE(same(r.ColorInformation, color));
  EXPECT_EQ(r.VisibleArea[3], 0.0); // cell 3 is never seen
  EXPECT_EQ(r.CellProbability[1], 3.0 / 8.0);
  EXPECT_TRUE(c.GetPMI().empty());
  EXPECT_TRUE(c.GetGeneralizedPMI().empty());
  EXPECT_TRUE(c.GetVisibleArea().empty());
  EXPECT_TRUE(c.GetCellProbabilities().empty());
  EXPECT_TRUE(c.GetColorInformation().empty());
}

TEST(Channel, NormalisationToAmbientOcclusion)
{
  const double nan = std::nan("");
  // Range 4 bits > 1 bit floor: min-max.
  auto ao = itao::NormalizeToAmbientOcclusion({ 1.0, 3.0, 5.0, nan }, 0.0);
  EXPECT_FLOAT_EQ(ao[0], 1.0f);
  EXPECT_FLOAT_EQ(ao[1], 0.5f);
  EXPECT_FLOAT_EQ(ao[2], 0.0f);
  EXPECT_FLOAT_EQ(ao[3], 0.0f);
  // Range 0.1 bit < the half-bit floor: 1 - (PMI - min) / 0.5.
  ao = itao::NormalizeToAmbientOcclusion({ 1.0, 1.05, 1.1 }, 0.0);
  EXPECT_FLOAT_EQ(ao[0], 1.0f);
  EXPECT_NEAR(ao[2], 0.8f, 1e-6);
  EXPECT_EQ(itao::DefaultMinimumNormalizationRange, 0.5);
  // Percentile clip: 11 values 0..10 bits, 10% clip -> lo = 1, hi = 9.
  std::vector<double> v;
  for (int i = 0; i <= 10; ++i)
  {
    v.push_back(i);
  }
  ao = itao::NormalizeToAmbientOcclusion(v, 10.0);
  EXPECT_FLOAT_EQ(ao[0], 1.0f);
  EXPECT_FLOAT_EQ(ao[1], 1.0f);
  EXPECT_FLOAT_EQ(ao[5], 0.5f);
  EXPECT_FLOAT_EQ(ao[10], 0.0f);
}

// Area-weighted percentiles: a few cells of tiny area do not set the range.
TEST(Channel, AreaWeightedNormalisation)
{
  // 100 cells of area 1 with PMI 1..2, and 3 hidden cells of area 0.2 at 9 bits
  // (0.6 % of the area): at a 1 % clip hi is the visible surface's.
  std::vector<double> pmi, area;
  for (int i = 0; i < 100; ++i)
  {
    pmi.push_back(1.0 + i / 99.0);
    area.push_back(1.0);
  }
  for (int i = 0; i < 3; ++i)
  {
    pmi.push_back(9.0);
    area.push_back(0.2);
  }
  double lo = 0, hi = 0;
  ASSERT_TRUE(itao::WeightedPercentileRange(pmi, area, 1.0, lo, hi));
  // 1 % of the area is 1.006: cells 0 and 1 hold the first 2 of it, the
  // hidden cells (0.6) and cell 99 the last 1.6.
  EXPECT_DOUBLE_EQ(lo, 1.0 + 1 / 99.0);
  EXPECT_DOUBLE_EQ(hi, 2.0);
  ASSERT_TRUE(itao::WeightedPercentileRange(pmi, area, 0.0, lo, hi));
  EXPECT_EQ(lo, 1.0);
  EXPECT_EQ(hi, 9.0);
  // Unweighted, the same 1 % of 103 cells reaches the hidden ones.
  ASSERT_TRUE(itao::WeightedPercentileRange(pmi, {}, 1.0, lo, hi));
  EXPECT_EQ(hi, 9.0);
  const auto ao = itao::NormalizeToAmbientOcclusion(pmi, 1.0, area);
  EXPECT_EQ(ao[0], 1.0f);
  EXPECT_EQ(ao[99], 0.0f);
  EXPECT_EQ(ao[102], 0.0f);
  EXPECT_NEAR(ao[50], 0.5, 1e-6); // (50 - 1) / (99 - 1) of the way
  // Strided (colour) values and no finite value.
  std::vector<double> rgb = { 5, 1, 7, 6, 2, 8 };
  ASSERT_TRUE(itao::WeightedPercentileRange(rgb, {}, 0.0, lo, hi, 3, 1));
  EXPECT_EQ(lo, 1.0);
  EXPECT_EQ(hi, 2.0);
  EXPECT_FALSE(itao::WeightedPercentileRange({ std::nan("") }, {}, 1.0, lo, hi));
}

namespace
{
/// The weighted percentiles as WeightedPercentileRange defines them, from one full sort.
void SortedPercentiles(const std::vector<double>& values, const std::vector<double>& weights,
  double clipPercent, double& lo, double& hi)
{
  std::vector<std::pair<double, double>> v;
  double total = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    if (std::isfinite(values[i]))
    {
      v.emplace_back(values[i], weights[i]);
      total += weights[i];
    }
  }
  std::sort(v.begin(), v.end());
  const double share = clipPercent / 100.0 * total;
  std::size_t first = 0, last = v.size() - 1;
  for (double below = v[0].second; below < share && first + 1 < v.size();)
  {
    below += v[++first].second;
  }
  for (double above = v[last].second; above < share && last > 0;)
  {
    above += v[--last].second;
  }
  lo = v[std::min(first, last)].first;
  hi = v[std::max(first, last)].first;
}
} // namespace

TEST(Channel, WeightedPercentilesOfManyCellsAsFromAFullSort)
{
  // Enough cells for WeightedPercentileRange to order only the two ends,
  // with ties, NaNs, and weights that make its first guess of an end fall
  // short (tiny cells at the low end, one huge cell at the top), so that
  // it must fall back to the whole order: every answer as from one sort,
  // to the bit.
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int layout = 0; layout < 4; ++layout)
  {
    const std::size_t n = 50000;
    std::vector<double> values(n), weights(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      const double x = unit(random);
      values[i] = layout == 1 ? std::floor(x * 40.0) : x; // layout 1: many ties
      weights[i] = 0.5 + unit(random);
      if (layout == 2 && x < 0.3)
      {
        weights[i] = 1e-6; // the low end weighs next to nothing
      }
      if (i % 97 == 0)
      {
        values[i] = std::nan("");
      }
    }
    if (layout == 3)
    {
      weights[1] = 1e3 * n; // one cell holds nearly all the weight
      values[1] = 0.5;
    }
    for (double clip : { 0.0, 1.0, 10.0, 49.0 })
    {
      double lo = -1, hi = -1, refLo = -2, refHi = -2;
      ASSERT_TRUE(itao::WeightedPercentileRange(values, weights, clip, lo, hi));
      SortedPercentiles(values, weights, clip, refLo, refHi);
      EXPECT_EQ(lo, refLo) << "layout " << layout << ", clip " << clip;
      EXPECT_EQ(hi, refHi) << "layout " << layout << ", clip " << clip;
    }
  }
}

TEST(Channel, CellAreas)
{
  itao::Scene s;
  s.Points = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0 };
  s.Triangles = { 0, 1, 2, 1, 3, 2, 0, 1, 3 };
  const std::vector<double> area = itao::CellAreas(s, { 0, 0, 2 }, 3);
  ASSERT_EQ(area.size(), 3u);
  EXPECT_DOUBLE_EQ(area[0], 1.0);
  EXPECT_EQ(area[1], 0.0);
  EXPECT_DOUBLE_EQ(area[2], 0.5);
}

TEST(Channel, HistogramOfAnIdImage)
{
  // 2x2 image: ids 1 (cell 0), 2 (cell 1), 3 (cell 1), background.
  const uint32_t image[4] = { 1, 2, 3, 0 };
  const std::vector<double> w = { 0.5, 0.25, 0.125, 1.0 };
  const std::vector<uint32_t> triCell = { 0, 1, 1 };
  std::vector<double> scratch(2, 0.0);
  itao::ViewHistogram h;
  itao::BuildHistogram(image, 4, w, triCell, scratch, h);
  ASSERT_EQ(h.Cells.size(), 2u);
  EXPECT_EQ(h.Cells[0], 0u);
  EXPECT_DOUBLE_EQ(h.Areas[0], 0.5);
  EXPECT_DOUBLE_EQ(h.Areas[1], 0.375);
  EXPECT_DOUBLE_EQ(h.Total, 0.875);
  EXPECT_EQ(scratch[0], 0.0);
  EXPECT_EQ(scratch[1], 0.0);
}

// The vectorised log2 of the channel sums: within 4 ulp of std::log2 over
// the whole normal range (and exactly 0 at 1), std::log2's values for the
// inputs it does not cover, in place as well as out of place.
TEST(Log2, MatchesTheLibrary)
{
  std::vector<double> x;
  double v = 2.2250738585072014e-308; // DBL_MIN
  while (v < 1e307)
  {
    x.push_back(v);
    v *= 1.0137;
  }
  for (int i = -2000; i <= 2000; ++i)
  {
    x.push_back(1.0 + i * 1e-7); // around 1, where log2 is small
  }
  x.push_back(1.0);
  x.push_back(std::sqrt(2.0));
  x.push_back(std::nextafter(std::sqrt(2.0), 0.0));
  std::vector<double> y(x.size());
  itao::Log2(x.data(), y.data(), x.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    const double r = std::log2(x[i]);
    const double ulp = std::fabs(std::nextafter(r, 2.0 * r + 1.0) - r);
    worst = std::max(worst, std::fabs(y[i] - r) / std::max(ulp, 1e-300));
    if (x[i] == 1.0)
    {
      EXPECT_EQ(y[i], 0.0);
    }
  }
  std::printf("Log2: worst %.1f ulp over %zu values\n", worst, x.size());
  EXPECT_LE(worst, 4.0);

  // In place.
  std::vector<double> z = x;
  itao::Log2(z.data(), z.data(), z.size());
  EXPECT_EQ(z, y);

  // The AVX-512 (512- and 256-bit vectors), AVX2 and SSE2 paths: the same
  // bits (y came from the CPU's default).
  const int previousWide = itao::SetWideVectors(1);
  std::vector<double> wide(x.size());
  itao::Log2(x.data(), wide.data(), x.size());
  itao::SetWideVectors(0);
  std::vector<double> narrow(x.size());
  itao::Log2(x.data(), narrow.data(), x.size());
  itao::SetWideVectors(previousWide);
  EXPECT_EQ(wide, y);
  EXPECT_EQ(narrow, y);
  const bool previous512 = itao::SetAVX512Allowed(false);
  std::vector<double> avx2(x.size());
  itao::Log2(x.data(), avx2.data(), x.size());
  const bool previous = itao::SetAVX2Allowed(false);
  std::vector<double> sse(x.size());
  itao::Log2(x.data(), sse.data(), x.size());
  itao::SetAVX2Allowed(previous);
  itao::SetAVX512Allowed(previous512);
  EXPECT_EQ(avx2, y);
  EXPECT_EQ(sse, y);

  // Zero, negative, subnormal, infinite and NaN: as std::log2.
  std::vector<double> special = { 0.0, -1.0, 1e-310, std::numeric_limits<double>::infinity(),
    std::numeric_limits<double>::quiet_NaN(), 0.5 };
  std::vector<double> out(special.size());
  itao::Log2(special.data(), out.data(), special.size());
  for (std::size_t i = 0; i < special.size(); ++i)
  {
    const double r = std::log2(special[i]);
    EXPECT_TRUE(out[i] == r || (std::isnan(out[i]) && std::isnan(r))) << special[i];
  }
}
