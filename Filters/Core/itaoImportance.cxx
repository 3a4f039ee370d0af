// SPDX-License-Identifier: BSD-3-Clause
#include "itaoImportance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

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

bool SelectViewImportance(const Options& opt, const InformationChannel& base,
  const std::vector<double>& vmi, const HistogramSource& source,
  const std::vector<double>* saliency, std::vector<double>& weights, std::vector<int>& rank,
  std::string& error)
{
  const std::size_t nc = base.GetNumberOfCells();
  const std::size_t nv = base.GetNumberOfViews();
  const std::vector<double>& pv = base.GetViewProbabilities();
  const std::vector<double>& po = base.GetCellProbabilities();
  const bool salient = opt.Importance == ImportanceMode::SalientViews;
  weights.assign(nv, 0.0);
  rank.assign(nv, 0);
  if (po.size() != nc || pv.size() != nv || vmi.size() != nv)
  {
    error = "view selection: the base channel is not finished";
    return false;
  }
  if (salient && (!saliency || saliency->size() != nc))
  {
    error = "SalientViews needs the saliency of every cell";
    return false;
  }

  // Target distribution t(O), kept as log2 t.
  std::vector<double> logT(nc, 0.0);
  {
    std::vector<double> t(po);
    if (salient)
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
    for (std::size_t o = 0; o < nc; ++o)
    {
      logT[o] = t[o] > 0.0 ? std::log2(t[o]) : -std::numeric_limits<double>::infinity();
    }
  }

  std::size_t candidates = 0;
  for (std::size_t v = 0; v < nv; ++v)
  {
    candidates += pv[v] > 0.0;
  }
  if (candidates == 0)
  {
    error = "view selection: no viewpoint sees the mesh";
    return false;
  }
  const std::size_t n =
    std::min<std::size_t>(static_cast<std::size_t>(std::max(1, opt.NumberOfBestViews)), candidates);

  std::vector<double> acc(nc, 0.0); // A(o) = sum over the selected s of p(s) p(o|s)
  double f = 0.0, p = 0.0;          // F and P (see the header)
  // Change of F when view h with probability w joins the selection.
  auto deltaF = [&](const ViewHistogram& h, double w) {
    double d = 0.0;
    const double inv = w / h.Total;
    for (std::size_t k = 0; k < h.Cells.size(); ++k)
    {
      const uint32_t o = h.Cells[k];
      const double a = acc[o], b = a + h.Areas[k] * inv;
      d += b * (std::log2(b) - logT[o]);
      if (a > 0.0)
      {
        d -= a * (std::log2(a) - logT[o]);
      }
    }
    return d;
  };
  for (std::size_t step = 0; step < n; ++step)
  {
    int best = -1;
    double bestScore = std::numeric_limits<double>::infinity(), bestDelta = 0.0;
    for (std::size_t v = 0; v < nv; ++v)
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
        const ViewHistogram* h = source(v);
        if (!h)
        {
          if (error.empty())
          {
            error = "view selection: cannot obtain the histogram of view " + std::to_string(v);
          }
          return false;
        }
        if (!(h->Total > 0.0))
        {
          continue;
        }
        d = deltaF(*h, pv[v]);
        const double pp = p + pv[v];
        score = (f + d) / pp - std::log2(pp);
      }
      if (score < bestScore)
      {
        bestScore = score;
        best = static_cast<int>(v);
        bestDelta = d;
      }
    }
    if (best < 0)
    {
      break;
    }
    const ViewHistogram* h = source(static_cast<std::size_t>(best));
    if (!h)
    {
      if (error.empty())
      {
        error = "view selection: cannot obtain the histogram of view " + std::to_string(best);
      }
      return false;
    }
    if (step == 0 && !salient)
    {
      bestDelta = deltaF(*h, pv[best]);
    }
    const double inv = pv[best] / h->Total;
    for (std::size_t k = 0; k < h->Cells.size(); ++k)
    {
      acc[h->Cells[k]] += h->Areas[k] * inv;
    }
    f += bestDelta;
    p += pv[best];
    rank[best] = static_cast<int>(step + 1);
    if (ReachedSelectionThreshold(opt.ViewSelectionThreshold, bestScore, base))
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
