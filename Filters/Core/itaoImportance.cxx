// SPDX-License-Identifier: BSD-3-Clause
#include "itaoImportance.h"

namespace itao
{

bool SelectViewImportance(const Options&, const InformationChannel&, const std::vector<double>&,
  const HistogramSource&, const SurfaceInput&, std::vector<double>&, std::vector<int>&,
  std::string& error)
{
  error = "BestViews and SalientViews importance are not available yet";
  return false;
}

} // namespace itao
