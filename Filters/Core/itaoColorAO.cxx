// SPDX-License-Identifier: BSD-3-Clause
#include "itaoColorAO.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace itao
{

std::vector<float> NormalizeColorToAmbientOcclusion(
  const std::vector<double>& info, double clipPercent, double minimumRange)
{
  std::vector<float> ao(info.size(), 0.0f);
  clipPercent = std::min(std::max(clipPercent, 0.0), 49.0);
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  std::vector<double> finite;
  finite.reserve(info.size() / 3);
  for (int c = 0; c < 3; ++c)
  {
    finite.clear();
    for (std::size_t i = c; i < info.size(); i += 3)
    {
      if (std::isfinite(info[i]))
      {
        finite.push_back(info[i]);
      }
    }
    if (finite.empty())
    {
      continue;
    }
    // The same percentile rule as NormalizeToAmbientOcclusion.
    auto percentile = [&finite](double pct) {
      const std::size_t n = finite.size();
      const std::size_t k = static_cast<std::size_t>(std::floor(pct / 100.0 * (n - 1) + 0.5));
      std::nth_element(finite.begin(), finite.begin() + k, finite.end());
      return finite[k];
    };
    lo = std::min(lo, percentile(clipPercent));
    hi = std::max(hi, percentile(100.0 - clipPercent));
  }
  if (!(lo <= hi))
  {
    return ao; // nothing visible
  }
  const double range = std::max(hi - lo, minimumRange);
  for (std::size_t i = 0; i < info.size(); ++i)
  {
    if (std::isfinite(info[i]))
    {
      const double t = std::min(std::max((info[i] - lo) / range, 0.0), 1.0);
      ao[i] = static_cast<float>(1.0 - t);
    }
  }
  return ao;
}

} // namespace itao
