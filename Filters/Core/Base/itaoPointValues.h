// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoPointValues.h
 * @brief Per-cell values to per-point values: the area-weighted average of
 *        the cells around a point, across the seams of welded points.
 */
#ifndef itaoPointValues_h
#define itaoPointValues_h

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace itao
{

/**
 * Point values: for each of `numberOfPoints` points, the average of the
 * finite `cellValues` of the cells with a positive `cellArea` around it,
 * weighed by the cells' areas. The cells around a point are those that use it
 * or a point welded to it (`weld[p]`: the smallest index of the points at p's
 * position, itao::WeldPoints), so that a seam does not split the average.
 * NaN where no such cell has a finite value.
 *
 * `forEachCell(f)` calls f(cell, n, ids) for every cell with an area, in cell
 * order, `ids` its n point indices (any integer type, each < numberOfPoints);
 * the sums run in that order.
 */
template <class ForEachCell>
std::vector<double> CellToPointValues(std::size_t numberOfPoints,
  const std::vector<uint32_t>& weld, const std::vector<double>& cellArea,
  const std::vector<double>& cellValues, ForEachCell&& forEachCell)
{
  std::vector<double> sum(numberOfPoints, 0.0), wsum(numberOfPoints, 0.0);
  forEachCell([&](std::size_t cell, std::size_t n, const auto* ids) {
    const double v = cellValues[cell];
    const double w = cellArea[cell];
    if (!std::isfinite(v) || !(w > 0.0))
    {
      return;
    }
    for (std::size_t k = 0; k < n; ++k)
    {
      sum[weld[ids[k]]] += w * v;
      wsum[weld[ids[k]]] += w;
    }
  });
  std::vector<double> out(numberOfPoints, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t p = 0; p < numberOfPoints; ++p)
  {
    if (wsum[weld[p]] > 0.0)
    {
      out[p] = sum[weld[p]] / wsum[weld[p]];
    }
  }
  return out;
}

/// `values` as floats, 0 where not finite (the point InformationAO).
inline std::vector<float> FiniteOrZero(const std::vector<double>& values)
{
  std::vector<float> out(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    out[i] = std::isfinite(values[i]) ? static_cast<float>(values[i]) : 0.0f;
  }
  return out;
}

} // namespace itao

#endif
