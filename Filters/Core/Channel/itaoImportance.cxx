// SPDX-License-Identifier: BSD-3-Clause
#include "itaoImportance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace itao
{

bool CheckCustomWeights(
  const std::vector<double>& weights, std::size_t numberOfViews, std::string& error)
{
  if (weights.size() != numberOfViews)
  {
    error = "Custom importance needs " + std::to_string(numberOfViews) +
      " weights (one per viewpoint), got " + std::to_string(weights.size());
    return false;
  }
  double sum = 0.0;
  for (std::size_t v = 0; v < weights.size(); ++v)
  {
    if (!std::isfinite(weights[v]))
    {
      error = "Custom importance: weight " + std::to_string(v) + " is not a finite number";
      return false;
    }
    if (weights[v] < 0.0)
    {
      error = "Custom importance: weight " + std::to_string(v) + " is negative (" +
        std::to_string(weights[v]) + ")";
      return false;
    }
    sum += weights[v];
  }
  if (!(sum > 0.0))
  {
    error = "Custom importance: all weights are zero";
    return false;
  }
  return true;
}

double MergedViewDivergence(const std::vector<const ViewHistogram*>& views,
  const std::vector<double>& pv, const std::vector<double>& target)
{
  std::map<uint32_t, double> mix;
  double p = 0.0;
  for (std::size_t s = 0; s < views.size(); ++s)
  {
    const ViewHistogram& h = *views[s];
    for (std::size_t k = 0; k < h.Cells.size(); ++k)
    {
      mix[h.Cells[k]] += pv[s] * h.Areas[k] / h.Total;
    }
    p += pv[s];
  }
  double kl = 0.0;
  for (const auto& m : mix)
  {
    const double x = m.second / p;
    kl += x * std::log2(x / target[m.first]);
  }
  return kl;
}

namespace
{

/// log2 of the target distribution t(O): p(O), or with `saliency` (not null)
/// p(O) times the saliency, floored at 1e-3 of its p-weighted mean, normalised
/// (p(O) when that mean is not positive). -inf where t is 0.
std::vector<double> LogTarget(const std::vector<double>& po, const std::vector<double>* saliency)
{
  const std::size_t nc = po.size();
  std::vector<double> t(po);
  if (saliency)
  {
    double mean = 0.0, mass = 0.0;
    for (std::size_t o = 0; o < nc; ++o)
    {
      if (po[o] > 0.0 && std::isfinite((*saliency)[o]))
      {
        mean += po[o] * (*saliency)[o];
        mass += po[o];
      }
    }
    mean = mass > 0.0 ? mean / mass : 0.0;
    if (mean > 0.0)
    {
      const double floor = 1e-3 * mean;
      double sum = 0.0;
      for (std::size_t o = 0; o < nc; ++o)
      {
        const double s = std::isfinite((*saliency)[o]) ? (*saliency)[o] : 0.0;
        t[o] = po[o] * std::max(s, floor);
        sum += t[o];
      }
      for (double& x : t)
      {
        x /= sum;
      }
    }
  }
  std::vector<double> logT(nc, 0.0);
  for (std::size_t o = 0; o < nc; ++o)
  {
    logT[o] = t[o] > 0.0 ? std::log2(t[o]) : -std::numeric_limits<double>::infinity();
  }
  return logT;
}

/// The greedy selection so far: A(o) = sum over the selected s of p(s) p(o|s),
/// and F and P (see the header).
struct GreedySelection
{
  explicit GreedySelection(std::vector<double> logT)
    : LogT(std::move(logT))
    , Acc(this->LogT.size(), 0.0)
  {
  }

  /// Change of F when view h with probability w joins the selection.
  double DeltaF(const ViewHistogram& h, double w) const
  {
    double d = 0.0;
    const double inv = w / h.Total;
    for (std::size_t k = 0; k < h.Cells.size(); ++k)
    {
      const uint32_t o = h.Cells[k];
      const double a = this->Acc[o], b = a + h.Areas[k] * inv;
      d += b * (std::log2(b) - this->LogT[o]);
      if (a > 0.0)
      {
        d -= a * (std::log2(a) - this->LogT[o]);
      }
    }
    return d;
  }

  /// Adds view h with probability w, whose DeltaF is `delta`.
  void Add(const ViewHistogram& h, double w, double delta)
  {
    const double inv = w / h.Total;
    for (std::size_t k = 0; k < h.Cells.size(); ++k)
    {
      this->Acc[h.Cells[k]] += h.Areas[k] * inv;
    }
    this->F += delta;
    this->P += w;
  }

  std::vector<double> LogT;
  std::vector<double> Acc;
  double F = 0.0, P = 0.0;
};

/// `source(v)`; null with `error` set (unless the source set it) on failure.
const ViewHistogram* FetchHistogram(
  const HistogramSource& source, std::size_t v, std::string& error)
{
  const ViewHistogram* h = source(v);
  if (!h && error.empty())
  {
    error = "view selection: cannot obtain the histogram of view " + std::to_string(v);
  }
  return h;
}

/// A view that may join the selection: its score and DeltaF.
struct Candidate
{
  int View = -1;
  double Score = std::numeric_limits<double>::infinity();
  double Delta = 0.0;
};

/**
 * The unselected view (rank 0, p(v) > 0) of lowest score: at the first step
 * of a selection without saliency the VMI exactly as the channel reports it
 * (Delta is then left 0), else (F + DeltaF) / P' - log2 P' with P' = P + p(v).
 * View -1 when none is left; false when a histogram cannot be obtained.
 */
bool BestCandidate(std::size_t step, bool salient, const std::vector<double>& pv,
  const std::vector<double>& vmi, const std::vector<int>& rank, const HistogramSource& source,
  const GreedySelection& selection, Candidate& best, std::string& error)
{
  best = Candidate();
  for (std::size_t v = 0; v < pv.size(); ++v)
  {
    if (!(pv[v] > 0.0) || rank[v] != 0)
    {
      continue;
    }
    double score = 0.0, d = 0.0;
    if (step == 0 && !salient)
    {
      score = vmi[v]; // v1 = argmin VMI(v), exactly as the channel reports it
    }
    else
    {
      const ViewHistogram* h = FetchHistogram(source, v, error);
      if (!h)
      {
        return false;
      }
      if (!(h->Total > 0.0))
      {
        continue;
      }
      d = selection.DeltaF(*h, pv[v]);
      const double pp = selection.P + pv[v];
      score = (selection.F + d) / pp - std::log2(pp);
    }
    if (score < best.Score)
    {
      best.Score = score;
      best.View = static_cast<int>(v);
      best.Delta = d;
    }
  }
  return true;
}

/// Checks that `base` is finished and that SalientViews has a saliency per cell.
bool CheckSelectionInput(const Options& opt, const InformationChannel& base,
  const std::vector<double>& vmi, const std::vector<double>* saliency, std::string& error)
{
  const std::size_t nc = base.GetNumberOfCells();
  if (base.GetCellProbabilities().size() != nc ||
    base.GetViewProbabilities().size() != base.GetNumberOfViews() ||
    vmi.size() != base.GetNumberOfViews())
  {
    error = "view selection: the base channel is not finished";
    return false;
  }
  if (opt.Importance == ImportanceMode::SalientViews && (!saliency || saliency->size() != nc))
  {
    error = "SalientViews needs the saliency of every cell";
    return false;
  }
  return true;
}

} // namespace

bool SelectViewImportance(const Options& opt, const InformationChannel& base,
  const std::vector<double>& vmi, const HistogramSource& source,
  const std::vector<double>* saliency, std::vector<double>& weights, std::vector<int>& rank,
  std::string& error)
{
  const std::vector<double>& pv = base.GetViewProbabilities();
  const bool salient = opt.Importance == ImportanceMode::SalientViews;
  weights.assign(base.GetNumberOfViews(), 0.0);
  rank.assign(base.GetNumberOfViews(), 0);
  if (!CheckSelectionInput(opt, base, vmi, saliency, error))
  {
    return false;
  }
  const std::size_t candidates = static_cast<std::size_t>(
    std::count_if(pv.begin(), pv.end(), [](double x) { return x > 0.0; }));
  if (candidates == 0)
  {
    error = "view selection: no viewpoint sees the mesh";
    return false;
  }
  const std::size_t n =
    std::min<std::size_t>(static_cast<std::size_t>(std::max(1, opt.NumberOfBestViews)), candidates);

  GreedySelection selection(LogTarget(base.GetCellProbabilities(), salient ? saliency : nullptr));
  for (std::size_t step = 0; step < n; ++step)
  {
    Candidate best;
    if (!BestCandidate(step, salient, pv, vmi, rank, source, selection, best, error))
    {
      return false;
    }
    if (best.View < 0)
    {
      break;
    }
    const ViewHistogram* h = FetchHistogram(source, static_cast<std::size_t>(best.View), error);
    if (!h)
    {
      return false;
    }
    if (step == 0 && !salient)
    {
      best.Delta = selection.DeltaF(*h, pv[best.View]);
    }
    selection.Add(*h, pv[best.View], best.Delta);
    rank[best.View] = static_cast<int>(step + 1);
    if (ReachedSelectionThreshold(opt.ViewSelectionThreshold, best.Score, base))
    {
      break;
    }
  }
  weights = SelectedViewWeights(rank, pv, opt.ImportanceFloor);
  return true;
}

bool ReachedSelectionThreshold(
  double threshold, double mergedDivergence, const InformationChannel& base)
{
  const double mi = base.GetMutualInformation();
  return threshold > 0.0 && mi > 0.0 && mergedDivergence <= threshold * mi;
}

std::vector<double> SelectedViewWeights(
  const std::vector<int>& rank, const std::vector<double>& pv, double floor)
{
  floor = std::min(std::max(floor, 0.0), 1.0);
  std::size_t selected = 0, others = 0;
  for (std::size_t v = 0; v < rank.size() && v < pv.size(); ++v)
  {
    selected += rank[v] > 0;
    others += rank[v] == 0 && pv[v] > 0.0;
  }
  const double selectedShare = others > 0 ? 1.0 - floor : 1.0;
  std::vector<double> weights(rank.size(), 0.0);
  for (std::size_t v = 0; v < rank.size() && v < pv.size(); ++v)
  {
    if (rank[v] > 0)
    {
      weights[v] = selectedShare / static_cast<double>(selected);
    }
    else if (pv[v] > 0.0)
    {
      weights[v] = floor / static_cast<double>(others);
    }
  }
  return weights;
}

} // namespace itao
