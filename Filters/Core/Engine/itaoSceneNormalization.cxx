// SPDX-License-Identifier: BSD-3-Clause
#include "itaoSceneNormalization.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace itao
{

bool KeepTriangle(const double* p, const double* q, const double* r, double& area)
{
  const double u[3] = { q[0] - p[0], q[1] - p[1], q[2] - p[2] };
  const double v[3] = { r[0] - p[0], r[1] - p[1], r[2] - p[2] };
  const double n[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
    u[0] * v[1] - u[1] * v[0] };
  area = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  double e2 = 0.0;
  const double* corner[3] = { p, q, r };
  for (int k = 0; k < 3; ++k)
  {
    const double* e = corner[k];
    const double* f = corner[(k + 1) % 3];
    e2 = std::max(e2, (e[0] - f[0]) * (e[0] - f[0]) + (e[1] - f[1]) * (e[1] - f[1]) +
        (e[2] - f[2]) * (e[2] - f[2]));
  }
  return area > 1e-12 * e2;
}

bool BoundingSphere(const std::vector<double>& points, const std::vector<uint32_t>& triangles,
  double centre[3], double& radius)
{
  if (triangles.empty())
  {
    return false;
  }
  double lo[3] = { std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
    std::numeric_limits<double>::max() };
  double hi[3] = { -lo[0], -lo[1], -lo[2] };
  for (uint32_t id : triangles)
  {
    const double* x = &points[3 * static_cast<std::size_t>(id)];
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], x[k]);
      hi[k] = std::max(hi[k], x[k]);
    }
  }
  for (int k = 0; k < 3; ++k)
  {
    centre[k] = 0.5 * (lo[k] + hi[k]);
  }
  double r2 = 0.0;
  for (uint32_t id : triangles)
  {
    const double* x = &points[3 * static_cast<std::size_t>(id)];
    r2 = std::max(r2, (x[0] - centre[0]) * (x[0] - centre[0]) +
        (x[1] - centre[1]) * (x[1] - centre[1]) + (x[2] - centre[2]) * (x[2] - centre[2]));
  }
  radius = std::sqrt(r2);
  return radius > 0.0 && std::isfinite(radius);
}

std::vector<float> NormalizePoints(
  const std::vector<double>& points, const double centre[3], double radius)
{
  std::vector<float> normalised(points.size());
  for (std::size_t p = 0; p + 2 < points.size(); p += 3)
  {
    for (int k = 0; k < 3; ++k)
    {
      const double t = (points[p + k] - centre[k]) / radius;
      normalised[p + k] = std::isfinite(t) ? static_cast<float>(t) : 0.0f;
    }
  }
  return normalised;
}

} // namespace itao
