// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoImportance.h
 * @brief Viewpoint importance that depends on the channel itself: the
 *        greedy best-view selection driven by geometry (BestViews) or by mesh
 *        saliency (SalientViews), after Feixas, Sbert and González (ACM TAP
 *        2009), and the checks of user (Custom) weights.
 *
 * Greedy selection, on the channel built with projected-area importance
 * (its p(v), p(o|v), p(o)) and a target distribution t(O) over the polygons:
 * - BestViews: t(o) = p(o);
 * - SalientViews: t(o) = p(o) S'(o) / sum_o p(o) S'(o), S' = max(S, 1e-3 x the
 *   p(o)-weighted mean saliency), so that a view of a perfectly flat patch
 *   (S = 0) keeps a finite measure (all S = 0: t = p(o)).
 * v1 = argmin_v KL(p(O|v) || t) (for BestViews the channel's VMI(v)); then,
 * with the selected set s and the merged viewpoint v_hat = s + v,
 *   p(v_hat) = sum of their p(v), p(O|v_hat) = sum p(v) p(O|v) / p(v_hat),
 * step k adds the view v minimising I(v_hat, O) = KL(p(O|v_hat) || t).
 * With A(o) = sum_{s} p(s) p(o|s) and P = sum_s p(s) the running
 * F = sum_o A(o) log2(A(o)/t(o)), KL = F/P - log2 P; a candidate changes A only
 * on the cells it sees, so it costs O(its visible cells): one step costs one
 * pass over the views' sparse histograms (from the cache, or rendered again
 * past the cache budget). Memory: A and t, 16 bytes per cell (16 MB per
 * million cells) on top of the histogram cache, whose sparse entries take 4
 * to 12 bytes per (view, visible cell) pair.
 * With `ViewSelectionThreshold` r > 0 the selection also stops, before N
 * views, at the first step whose merged viewpoint has
 * I(v_hat, O) <= r I(V, O) (the paper's reference method stops at a fraction
 * of I(V,O); for SalientViews I(v_hat, O) is the divergence from t).
 * The selected views share 1 - `ImportanceFloor` of p(V) equally, every other
 * view that sees something an equal part of `ImportanceFloor` (so "almost
 * all importance on the best view" holds at any number of viewpoints).
 */
#ifndef itaoImportance_h
#define itaoImportance_h

#include "itaoChannel.h"
#include "itaoOptions.h"

#include <functional>
#include <string>
#include <vector>

namespace itao
{

/// Gives the histogram of view v (from a cache or rendered again); null on failure.
using HistogramSource = std::function<const ViewHistogram*(std::size_t)>;

/**
 * From the channel built with projected-area importance (`base`, with its
 * per-view `vmi`), selects the views and returns the new unnormalised
 * importance per view (`weights`) and the rank 1..N of each selected view
 * (`rank`, 0 for the others). `saliency` (per cell) is required for
 * SalientViews and ignored for BestViews.
 */
bool SelectViewImportance(const Options& options, const InformationChannel& base,
  const std::vector<double>& vmi, const HistogramSource& source,
  const std::vector<double>* saliency, std::vector<double>& weights, std::vector<int>& rank,
  std::string& error);

/**
 * The importance of the selection `rank` (1..N selected, 0 not): the
 * selected views share 1 - `floor` (0..1) equally, the other views with
 * pv > 0 share `floor` equally (all of it goes to the selected views when
 * there is no other). Views with pv = 0 get 0. Sums to 1.
 */
std::vector<double> SelectedViewWeights(
  const std::vector<int>& rank, const std::vector<double>& pv, double floor);

/**
 * Whether the greedy selection stops: `threshold` > 0 and the merged
 * viewpoint's `mergedDivergence` <= threshold x I(V,O) of `base` (never when
 * I(V,O) is 0).
 */
bool ReachedSelectionThreshold(
  double threshold, double mergedDivergence, const InformationChannel& base);

/**
 * KL(p(O|v_hat) || t) of the merged viewpoint of `views` (the p(v)-weighted
 * mixture of their p(O|v), with `pv` the views' p(v)), computed directly:
 * the reference for the incremental evaluation of the greedy search.
 */
double MergedViewDivergence(const std::vector<const ViewHistogram*>& views,
  const std::vector<double>& pv, const std::vector<double>& target);

/**
 * Checks Custom weights: `numberOfViews` finite, non-negative values, not all
 * zero. Returns false with `error` saying which.
 */
bool CheckCustomWeights(
  const std::vector<double>& weights, std::size_t numberOfViews, std::string& error);

} // namespace itao

#endif
