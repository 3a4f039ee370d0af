// SPDX-License-Identifier: BSD-3-Clause
#include "itaoChannel.h"

#include "itaoMath.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace itao
{

namespace
{
// The generalised measures are divided by ln 2 so that, like the Shannon ones,
// they are in bits and tend to PMI/VMI as q -> 1.
const double Ln2 = 0.69314718055994530942;

/// p(o|v) = a(o,v) * inv and its log2 for every entry of a view, in buffers
/// of the calling thread (valid until its next call).
void ConditionalProbabilities(
  const ViewHistogram& h, double inv, const double*& pov, const double*& lpov)
{
  thread_local std::vector<double> p, lp;
  const std::size_t n = h.Cells.size();
  p.resize(n);
  lp.resize(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    p[k] = h.Areas[k] * inv;
  }
  Log2(p.data(), lp.data(), n);
  pov = p.data();
  lpov = lp.data();
}

/// Entries per block of the fused Shannon sums (their p and log2 p stay in L1).
constexpr std::size_t Block = 512;
}

void InformationChannel::Initialize(std::size_t numberOfCells, std::size_t numberOfViews, double q)
{
  this->Q = q > 0 ? q : 1.0;
  this->Weights.assign(numberOfViews, 0.0);
  this->ViewArea.assign(numberOfViews, 0.0);
  this->PV.assign(numberOfViews, 0.0);
  this->ViewPLogP.assign(numberOfViews, 0.0);
  this->HasViewPLogP.assign(numberOfViews, 0);
  this->S0.assign(numberOfCells, 0.0);
  this->S0IsVisibleArea = true;
  this->S1.assign(numberOfCells, 0.0);
  this->TQ.assign(this->Q == 1.0 ? 0 : numberOfCells, 0.0);
  this->VisibleArea.assign(numberOfCells, 0.0);
  this->PO.clear();
  this->LPO.clear();
  this->PMI.clear();
  this->IQ.clear();
  this->W = this->MI = this->MIQ = 0.0;
  this->Colors.clear();
  this->C0.clear();
  this->C1.clear();
  this->ColorInfo.clear();
}

InformationChannel::CellResults InformationChannel::TakeCellResults()
{
  CellResults r;
  r.PMI = std::move(this->PMI);
  r.GeneralizedPMI = std::move(this->IQ);
  r.VisibleArea = std::move(this->VisibleArea);
  r.CellProbability = std::move(this->PO);
  r.ColorInformation = std::move(this->ColorInfo);
  this->PMI.clear();
  this->IQ.clear();
  this->VisibleArea.clear();
  this->PO.clear();
  this->ColorInfo.clear();
  return r;
}

bool InformationChannel::SetViewColors(const std::vector<double>& rgb)
{
  if (rgb.size() != 3 * this->Weights.size())
  {
    return false;
  }
  this->Colors = rgb;
  this->C0.assign(3 * this->S0.size(), 0.0);
  this->C1.assign(3 * this->S0.size(), 0.0);
  return true;
}

void InformationChannel::AddView(std::size_t v, double weight, const ViewHistogram& h)
{
  this->ViewArea[v] = h.Total;
  this->HasViewPLogP[v] = 0;
  this->ViewPLogP[v] = 0.0;
  if (!(h.Total > 0.0))
  {
    this->Weights[v] = 0.0;
    return;
  }
  this->Weights[v] = weight > 0.0 ? weight : 0.0;
  const double w = this->Weights[v];
  const double inv = 1.0 / h.Total;
  const bool generalized = !this->TQ.empty();
  const std::size_t n = h.Cells.size();
  // With w(v) = a(v) (ProjectedArea importance) q(o,v) = a(o,v) in every
  // path, so that all give the same S0 and S1 to the bit; then S0 is the
  // visible area, and the common case adds to one of the two only.
  const bool areaWeighted = w == h.Total;
  if (!areaWeighted || generalized || !this->Colors.empty())
  {
    this->SeparateS0();
  }
  if (!(w > 0.0))
  {
    for (std::size_t k = 0; k < n; ++k)
    {
      this->VisibleArea[h.Cells[k]] += h.Areas[k];
    }
    return;
  }
  if (!generalized && this->Colors.empty())
  {
    this->AddShannonView(v, w, inv, areaWeighted, h);
  }
  else
  {
    this->AddGeneralView(v, w, inv, areaWeighted, h);
  }
}

void InformationChannel::AddShannonView(
  std::size_t v, double w, double inv, bool areaWeighted, const ViewHistogram& h)
{
  alignas(64) double p[Block], lp[Block];
  const std::size_t n = h.Cells.size();
  const uint32_t* cells = h.Cells.data();
  const double* areas = h.Areas.data();
  double* va = this->VisibleArea.data();
  double* s0 = this->S0.data();
  double* s1 = this->S1.data();
  double plogp = 0.0;
  for (std::size_t k0 = 0; k0 < n; k0 += Block)
  {
    const std::size_t m = std::min(Block, n - k0);
    for (std::size_t k = 0; k < m; ++k)
    {
      p[k] = areas[k0 + k] * inv;
    }
    Log2(p, lp, m);
    if (this->S0IsVisibleArea) // then areaWeighted
    {
      for (std::size_t k = 0; k < m; ++k)
      {
        const uint32_t o = cells[k0 + k];
        const double a = areas[k0 + k];
        va[o] += a;
        s1[o] += a * lp[k];
      }
    }
    else
    {
      for (std::size_t k = 0; k < m; ++k)
      {
        const uint32_t o = cells[k0 + k];
        va[o] += areas[k0 + k];
        const double qov = areaWeighted ? areas[k0 + k] : w * p[k];
        s0[o] += qov;
        s1[o] += qov * lp[k];
      }
    }
    // In four partial sums: one accumulator would make every addition
    // wait for the one before.
    double q[4] = { 0.0, 0.0, 0.0, 0.0 };
    std::size_t k = 0;
    for (; k + 4 <= m; k += 4)
    {
      q[0] += p[k] * lp[k];
      q[1] += p[k + 1] * lp[k + 1];
      q[2] += p[k + 2] * lp[k + 2];
      q[3] += p[k + 3] * lp[k + 3];
    }
    for (; k < m; ++k)
    {
      q[0] += p[k] * lp[k];
    }
    plogp += (q[0] + q[1]) + (q[2] + q[3]);
  }
  this->ViewPLogP[v] = plogp;
  this->HasViewPLogP[v] = 1;
}

void InformationChannel::AddGeneralView(
  std::size_t v, double w, double inv, bool areaWeighted, const ViewHistogram& h)
{
  const bool generalized = !this->TQ.empty();
  const std::size_t n = h.Cells.size();
  const double* pov = nullptr;
  const double* lpov = nullptr;
  ConditionalProbabilities(h, inv, pov, lpov);
  for (std::size_t k = 0; k < n; ++k)
  {
    const uint32_t o = h.Cells[k];
    this->VisibleArea[o] += h.Areas[k];
    const double qov = areaWeighted ? h.Areas[k] : w * pov[k];
    this->S0[o] += qov;
    this->S1[o] += qov * lpov[k];
  }
  if (generalized)
  {
    for (std::size_t k = 0; k < n; ++k)
    {
      this->TQ[h.Cells[k]] += w * std::pow(pov[k], this->Q);
    }
  }
  if (!this->Colors.empty())
  {
    for (std::size_t k = 0; k < n; ++k)
    {
      const uint32_t o = h.Cells[k];
      const double qov = areaWeighted ? h.Areas[k] : w * pov[k];
      for (int c = 0; c < 3; ++c)
      {
        const double qc = qov * (1.0 - this->Colors[3 * v + c]);
        this->C0[3 * o + c] += qc;
        this->C1[3 * o + c] += qc * lpov[k];
      }
    }
  }
}

void InformationChannel::SeparateS0()
{
  if (this->S0IsVisibleArea)
  {
    this->S0 = this->VisibleArea;
    this->S0IsVisibleArea = false;
  }
}

void InformationChannel::SumAcrossProcesses(
  const std::function<void(double*, std::size_t)>& sum)
{
  // Every process sums the same arrays, whatever its views' weights were.
  this->SeparateS0();
  for (std::vector<double>* a :
    { &this->Weights, &this->ViewArea, &this->S0, &this->S1, &this->TQ, &this->VisibleArea,
      &this->C0, &this->C1 })
  {
    if (!a->empty())
    {
      sum(a->data(), a->size());
    }
  }
}

void InformationChannel::FinishCells()
{
  this->SeparateS0();
  const std::size_t nv = this->Weights.size();
  const std::size_t nc = this->S0.size();
  this->W = 0.0;
  for (std::size_t v = 0; v < nv; ++v)
  {
    this->W += this->Weights[v];
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    this->PV[v] = this->W > 0.0 ? this->Weights[v] / this->W : 0.0;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  this->PO.assign(nc, 0.0);
  this->LPO.assign(nc, 0.0);
  this->PMI.assign(nc, nan);
  this->IQ.assign(nc, nan);
  this->MI = this->MIQ = 0.0;
  this->ColorInfo.assign(this->Colors.empty() ? 0 : 3 * nc, nan);
  if (!(this->W > 0.0))
  {
    return;
  }
  const bool generalized = !this->TQ.empty();
  for (std::size_t o = 0; o < nc; ++o)
  {
    const double s0 = this->S0[o];
    if (!(s0 > 0.0))
    {
      continue;
    }
    const double po = s0 / this->W;
    this->PO[o] = po;
    this->LPO[o] = std::log2(po);
    // KL divergence: non-negative; clamp the rounding error of the difference.
    const double pmi = std::max(0.0, this->S1[o] / s0 - this->LPO[o]);
    this->PMI[o] = pmi;
    this->MI += po * pmi;
    if (!this->Colors.empty())
    {
      // Not clamped: with colours the sum of the (signed) terms I(o,v) can be negative.
      const double lpo = std::log2(po);
      for (int c = 0; c < 3; ++c)
      {
        this->ColorInfo[3 * o + c] = this->C1[3 * o + c] / s0 - lpo * (this->C0[3 * o + c] / s0);
      }
    }
    if (generalized)
    {
      const double iq = (this->TQ[o] / (this->W * std::pow(po, this->Q)) - 1.0) / ((this->Q - 1.0) * Ln2);
      this->IQ[o] = iq;
      this->MIQ += po * iq;
    }
    else
    {
      this->IQ[o] = pmi;
    }
  }
  if (!generalized)
  {
    this->MIQ = this->MI;
  }
}

namespace
{
/// VMI and H of a view from its sum p log2 p (a view with w(v) > 0 raises p(o)
/// above 0 for every cell it shows).
ViewMeasures FromPLogPAndDot(double plogp, double dot, double total)
{
  ViewMeasures m;
  m.Entropy = -plogp;
  m.VMI = plogp - dot / total;
  m.GeneralizedMI = m.VMI;
  return m;
}

ViewMeasures MeasuresFromPLogP(double plogp, const uint32_t* cells, const double* areas,
  std::size_t n, double total, const double* lpo)
{
  double dot = 0.0;
  for (std::size_t k = 0; k < n; ++k)
  {
    dot += areas[k] * lpo[cells[k]];
  }
  return FromPLogPAndDot(plogp, dot, total);
}
}

ViewMeasures InformationChannel::ComputeViewMeasuresFromDot(
  std::size_t v, double dot, double total) const
{
  return FromPLogPAndDot(this->ViewPLogP[v], dot, total);
}

bool InformationChannel::MeasuresFromDot(std::size_t v, double total) const
{
  return v < this->HasViewPLogP.size() && this->HasViewPLogP[v] && this->TQ.empty() &&
    total > 0.0 && !this->PO.empty();
}

ViewMeasures InformationChannel::ComputeViewMeasures(std::size_t v, const ViewHistogram& h) const
{
  if (!this->MeasuresFromDot(v, h.Total))
  {
    return this->ComputeViewMeasures(h);
  }
  return MeasuresFromPLogP(
    this->ViewPLogP[v], h.Cells.data(), h.Areas.data(), h.Cells.size(), h.Total, this->LPO.data());
}

ViewMeasures InformationChannel::ComputeViewMeasures(std::size_t v, const uint32_t* cells,
  const double* areas, std::size_t n, double total) const
{
  if (!this->MeasuresFromDot(v, total))
  {
    thread_local ViewHistogram h;
    h.Cells.assign(cells, cells + n);
    h.Areas.assign(areas, areas + n);
    h.Total = total;
    return this->ComputeViewMeasures(h);
  }
  return MeasuresFromPLogP(this->ViewPLogP[v], cells, areas, n, total, this->LPO.data());
}

ViewMeasures InformationChannel::ComputeViewMeasures(const ViewHistogram& h) const
{
  ViewMeasures m;
  if (!(h.Total > 0.0) || this->PO.empty())
  {
    return m;
  }
  const double inv = 1.0 / h.Total;
  const bool generalized = !this->TQ.empty();
  const std::size_t n = h.Cells.size();
  const double* pov = nullptr;
  const double* lpov = nullptr;
  ConditionalProbabilities(h, inv, pov, lpov);
  double tq = 0.0;
  for (std::size_t k = 0; k < n; ++k)
  {
    const uint32_t o = h.Cells[k];
    const double po = this->PO[o];
    m.Entropy -= pov[k] * lpov[k];
    if (po > 0.0)
    {
      m.VMI += pov[k] * (lpov[k] - this->LPO[o]);
      if (generalized)
      {
        tq += std::pow(pov[k], this->Q) * std::pow(po, 1.0 - this->Q);
      }
    }
  }
  m.GeneralizedMI = generalized ? (tq - 1.0) / ((this->Q - 1.0) * Ln2) : m.VMI;
  return m;
}

namespace
{

using WeightedValue = std::pair<double, double>; // (value, weight)

/// Values beyond twice an end's share that WeightedPercentileRange puts in order first.
constexpr std::size_t PercentileGuess = 1024;

/**
 * The index, counted along the `n` pairs from `begin` on, of the first pair
 * at which their weights summed in that order reach `share`, or n - 1;
 * false when that needs more than the first `k` pairs (the only ones known
 * to be in order). Walked from the front of an ascending order it gives the
 * lower percentile's index, from the back (reverse iterators) the upper
 * one's counted from the back: the same additions in the same order as over
 * the whole order, so the same index to the bit.
 */
template <class Iterator>
bool ReachShare(Iterator begin, std::size_t n, std::size_t k, double share, std::size_t& index)
{
  std::size_t i = 0;
  double sum = begin[0].second;
  while (sum < share && i + 1 < n)
  {
    if (i + 1 >= k)
    {
      return false;
    }
    sum += begin[++i].second;
  }
  index = i;
  return true;
}

} // namespace

bool WeightedPercentileRange(const std::vector<double>& values, const std::vector<double>& weights,
  double clipPercent, double& lo, double& hi, std::size_t stride, std::size_t offset)
{
  const std::size_t count = values.size() > offset ? (values.size() - offset - 1) / stride + 1 : 0;
  // reserved: growing by doubling would touch about twice the memory, and
  // fresh pages cost more than the values (Testing/Benchmarks/RESULTS.md)
  std::vector<WeightedValue> finite;
  finite.reserve(count);
  double total = 0.0;
  for (std::size_t i = 0; i < count; ++i)
  {
    const double x = values[stride * i + offset];
    if (std::isfinite(x))
    {
      const double w = i < weights.size() && weights[i] > 0.0 ? weights[i] : 0.0;
      finite.emplace_back(x, w);
      total += w;
    }
  }
  if (finite.empty())
  {
    return false;
  }
  if (!(total > 0.0) || !std::isfinite(total))
  {
    for (auto& f : finite)
    {
      f.second = 1.0;
    }
    total = static_cast<double>(finite.size());
  }
  const double share = std::min(std::max(clipPercent, 0.0), 49.0) / 100.0 * total;
  // Only the ends of the order matter: each end is put in order alone, a
  // guess of twice its share of the values (and PercentileGuess more) at a
  // time, instead of sorting every value (a fifth of a second at 2M cells).
  // The lower end first, then the upper one among the rest: the two ends do
  // not overlap while they hold under half of the values; beyond that, or
  // when a guess falls short, the whole order.
  const std::size_t n = finite.size();
  const double fraction = share / total;
  const std::size_t guess = std::min(n,
    static_cast<std::size_t>(2.0 * fraction * double(n)) + PercentileGuess);
  std::size_t first = 0, fromBack = 0;
  bool found = false;
  if (2 * guess < n)
  {
    // The `guess` smallest pairs in order at the front, the `guess` largest
    // in order at the back (from the others), the middle in any order.
    const auto front = finite.begin() + static_cast<std::ptrdiff_t>(guess);
    const auto back = finite.end() - static_cast<std::ptrdiff_t>(guess);
    std::nth_element(finite.begin(), front, finite.end());
    std::sort(finite.begin(), front);
    std::nth_element(front, back, finite.end());
    std::sort(back, finite.end());
    found = ReachShare(finite.begin(), n, guess, share, first) &&
      ReachShare(finite.rbegin(), n, guess, share, fromBack);
  }
  if (!found)
  {
    std::sort(finite.begin(), finite.end());
    ReachShare(finite.begin(), n, n, share, first);
    ReachShare(finite.rbegin(), n, n, share, fromBack);
  }
  const std::size_t last = n - 1 - fromBack;
  lo = finite[std::min(first, last)].first;
  hi = finite[std::max(first, last)].first;
  return true;
}

std::vector<float> NormalizeToAmbientOcclusion(const std::vector<double>& pmi, double clipPercent,
  const std::vector<double>& cellArea, double minimumRange)
{
  double lo = 0.0, hi = 0.0;
  if (!WeightedPercentileRange(pmi, cellArea, clipPercent, lo, hi))
  {
    return std::vector<float>(pmi.size(), 0.0f);
  }
  return AmbientOcclusionInRange(pmi, lo, hi, minimumRange);
}

std::vector<float> AmbientOcclusionInRange(
  const std::vector<double>& values, double lo, double hi, double minimumRange)
{
  std::vector<float> ao(values.size(), 0.0f);
  const double range = std::max(hi - lo, minimumRange);
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    if (std::isfinite(values[i]))
    {
      const double t = std::min(std::max((values[i] - lo) / range, 0.0), 1.0);
      ao[i] = static_cast<float>(1.0 - t);
    }
  }
  return ao;
}

std::vector<double> CellAreas(
  const Scene& scene, const std::vector<uint32_t>& triangleCell, std::size_t numberOfCells)
{
  std::vector<double> area(numberOfCells, 0.0);
  for (std::size_t t = 0; t < triangleCell.size() && t < scene.GetNumberOfTriangles(); ++t)
  {
    if (triangleCell[t] < numberOfCells)
    {
      double n[3];
      scene.TriangleCross(t, n);
      area[triangleCell[t]] += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    }
  }
  return area;
}

} // namespace itao
