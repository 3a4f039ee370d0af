// SPDX-License-Identifier: BSD-3-Clause
#include "itaoColorAO.h"

#include "itaoTypes.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace itao
{

std::vector<float> NormalizeColorToAmbientOcclusion(const std::vector<double>& info,
  double clipPercent, const std::vector<double>& cellArea, double minimumRange)
{
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (std::size_t c = 0; c < 3; ++c)
  {
    double channelLo = 0.0, channelHi = 0.0;
    if (WeightedPercentileRange(info, cellArea, clipPercent, channelLo, channelHi, 3, c))
    {
      lo = std::min(lo, channelLo);
      hi = std::max(hi, channelHi);
    }
  }
  if (!(lo <= hi))
  {
    return std::vector<float>(info.size(), 0.0f); // nothing visible
  }
  return AmbientOcclusionInRange(info, lo, hi, minimumRange);
}

bool ViewColorsFromPoints(const std::vector<double>& viewDirections,
  const std::vector<double>& directions, const std::vector<double>& rgb,
  std::vector<double>& viewColors, std::string& error)
{
  viewColors.clear();
  const std::size_t nv = viewDirections.size() / 3;
  const std::size_t n = directions.size() / 3;
  if (n == 0 || directions.size() != 3 * n || rgb.size() != 3 * n || nv == 0)
  {
    error = "no points, or not one colour of 3 components per point";
    return false;
  }
  // The points' unit directions, checked.
  std::vector<double> unit(3 * n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const double* d = &directions[3 * i];
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(len > 0.0) || !std::isfinite(len))
    {
      error = "point " + std::to_string(i) + " has no direction (at the centre, or not finite)";
      return false;
    }
    for (int k = 0; k < 3; ++k)
    {
      unit[3 * i + k] = d[k] / len;
      const double c = rgb[3 * i + k];
      if (!(c >= 0.0 && c <= 1.0))
      {
        error = "the colour of point " + std::to_string(i) + " is not in [0, 1]";
        return false;
      }
    }
  }
  std::vector<double> sum(3 * nv, 0.0);
  std::vector<std::size_t> count(nv, 0);
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::size_t v = NearestDirection(viewDirections, &unit[3 * i]);
    for (int k = 0; k < 3; ++k)
    {
      sum[3 * v + k] += rgb[3 * i + k];
    }
    ++count[v];
  }
  viewColors.assign(3 * nv, 0.0);
  for (std::size_t v = 0; v < nv; ++v)
  {
    if (count[v] > 0)
    {
      for (int k = 0; k < 3; ++k)
      {
        viewColors[3 * v + k] = sum[3 * v + k] / double(count[v]);
      }
    }
    else
    {
      const std::size_t i = NearestDirection(unit, &viewDirections[3 * v]);
      for (int k = 0; k < 3; ++k)
      {
        viewColors[3 * v + k] = rgb[3 * i + k];
      }
    }
  }
  return true;
}

} // namespace itao
