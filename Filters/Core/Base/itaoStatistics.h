// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoStatistics.h
 * @brief Statistics of per-cell arrays (VTK-free).
 */
#ifndef itaoStatistics_h
#define itaoStatistics_h

#include <cmath>
#include <cstddef>
#include <vector>

namespace itao
{

/**
 * Pearson's correlation of a and b (the same size) over the indices where
 * both are finite: 1 with fewer than two such indices or when neither
 * varies, 0 when only one of them varies.
 */
inline double PearsonCorrelation(const std::vector<double>& a, const std::vector<double>& b)
{
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    if (std::isfinite(a[i]) && std::isfinite(b[i]))
    {
      sa += a[i];
      sb += b[i];
      saa += a[i] * a[i];
      sbb += b[i] * b[i];
      sab += a[i] * b[i];
      ++n;
    }
  }
  if (n < 2)
  {
    return 1.0;
  }
  const double cov = sab - sa * sb / n;
  const double va = saa - sa * sa / n;
  const double vb = sbb - sb * sb / n;
  if (va <= 0 || vb <= 0)
  {
    return va == vb ? 1.0 : 0.0;
  }
  return cov / std::sqrt(va * vb);
}

} // namespace itao

#endif
