// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoImportance.h
 * @brief Viewpoint importance that depends on the channel itself: the
 *        greedy best-view selection driven by geometry (BestViews) or by mesh
 *        saliency (SalientViews).
 */
#ifndef itaoImportance_h
#define itaoImportance_h

#include "itaoEngine.h"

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
 * (`rank`, 0 for the others).
 */
bool SelectViewImportance(const Options& options, const InformationChannel& base,
  const std::vector<double>& vmi, const HistogramSource& source, const SurfaceInput& input,
  std::vector<double>& weights, std::vector<int>& rank, std::string& error);

} // namespace itao

#endif
