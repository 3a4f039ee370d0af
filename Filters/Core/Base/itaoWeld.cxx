// SPDX-License-Identifier: BSD-3-Clause
#include "itaoWeld.h"
#include "itaoDisjointSets.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <unordered_map>

namespace itao
{
namespace
{

bool IsFinitePoint(const double* p)
{
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

/// The diagonal of the bounding box of the finite points, and its corner.
double BoundingDiagonal(const std::vector<double>& xyz, double low[3])
{
  double high[3];
  low[0] = low[1] = low[2] = INFINITY;
  high[0] = high[1] = high[2] = -INFINITY;
  for (std::size_t p = 0; p + 2 < xyz.size(); p += 3)
  {
    if (IsFinitePoint(&xyz[p]))
    {
      for (int k = 0; k < 3; ++k)
      {
        low[k] = std::min(low[k], xyz[p + k]);
        high[k] = std::max(high[k], xyz[p + k]);
      }
    }
  }
  if (!(low[0] <= high[0]))
  {
    return 0.0;
  }
  return std::sqrt((high[0] - low[0]) * (high[0] - low[0]) +
    (high[1] - low[1]) * (high[1] - low[1]) + (high[2] - low[2]) * (high[2] - low[2]));
}

/// Welds the points with identical coordinates.
void WeldIdentical(const std::vector<double>& xyz, DisjointSets& sets)
{
  const std::size_t n = xyz.size() / 3;
  std::vector<uint32_t> order;
  order.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    if (IsFinitePoint(&xyz[3 * i]))
    {
      order.push_back(static_cast<uint32_t>(i));
    }
  }
  const double* p = xyz.data();
  std::sort(order.begin(), order.end(), [p](uint32_t a, uint32_t b) {
    return std::lexicographical_compare(p + 3 * a, p + 3 * a + 3, p + 3 * b, p + 3 * b + 3);
  });
  for (std::size_t k = 1; k < order.size(); ++k)
  {
    if (std::equal(p + 3 * order[k], p + 3 * order[k] + 3, p + 3 * order[k - 1]))
    {
      sets.Unite(order[k], order[k - 1]);
    }
  }
}

struct GridKey
{
  int64_t X, Y, Z;
  bool operator==(const GridKey& o) const { return X == o.X && Y == o.Y && Z == o.Z; }
  bool operator<(const GridKey& o) const
  {
    return X != o.X ? X < o.X : Y != o.Y ? Y < o.Y : Z < o.Z;
  }
};

struct GridKeyHash
{
  std::size_t operator()(const GridKey& k) const
  {
    return static_cast<std::size_t>(k.X * 73856093LL ^ k.Y * 19349663LL ^ k.Z * 83492791LL);
  }
};

/// The points in grid cells of side `tolerance`, sorted by cell.
struct PointGrid
{
  std::vector<uint32_t> Order;          ///< point ids, grouped by cell
  std::vector<std::size_t> CellStart;   ///< cell c holds Order[CellStart[c], CellStart[c+1])
  std::vector<GridKey> CellKey;
  std::unordered_map<GridKey, std::size_t, GridKeyHash> CellOfKey;
};

PointGrid BucketPoints(const std::vector<double>& xyz, const double low[3], double tolerance)
{
  PointGrid g;
  const std::size_t n = xyz.size() / 3;
  std::vector<GridKey> key(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    if (IsFinitePoint(&xyz[3 * i]))
    {
      key[i] = { static_cast<int64_t>(std::floor((xyz[3 * i] - low[0]) / tolerance)),
        static_cast<int64_t>(std::floor((xyz[3 * i + 1] - low[1]) / tolerance)),
        static_cast<int64_t>(std::floor((xyz[3 * i + 2] - low[2]) / tolerance)) };
      g.Order.push_back(static_cast<uint32_t>(i));
    }
  }
  std::sort(g.Order.begin(), g.Order.end(),
    [&key](uint32_t a, uint32_t b) { return key[a] < key[b] || (key[a] == key[b] && a < b); });
  for (std::size_t k = 0; k < g.Order.size(); ++k)
  {
    if (k == 0 || !(key[g.Order[k]] == key[g.Order[k - 1]]))
    {
      g.CellOfKey.emplace(key[g.Order[k]], g.CellStart.size());
      g.CellStart.push_back(k);
      g.CellKey.push_back(key[g.Order[k]]);
    }
  }
  g.CellStart.push_back(g.Order.size());
  return g;
}

/// Welds the points closer than `tolerance`: each grid cell against itself
/// and the 13 neighbour cells after it, so that every pair is tested once.
void WeldClose(const std::vector<double>& xyz, const double low[3], double tolerance,
  DisjointSets& sets)
{
  const PointGrid g = BucketPoints(xyz, low, tolerance);
  const double tol2 = tolerance * tolerance;
  auto close = [&xyz, tol2](uint32_t a, uint32_t b) {
    const double dx = xyz[3 * a] - xyz[3 * b], dy = xyz[3 * a + 1] - xyz[3 * b + 1],
                 dz = xyz[3 * a + 2] - xyz[3 * b + 2];
    return dx * dx + dy * dy + dz * dz <= tol2;
  };
  for (std::size_t c = 0; c + 1 < g.CellStart.size(); ++c)
  {
    for (int d = 13; d < 27; ++d) // offsets (dx, dy, dz) >= (0, 0, 0) lexicographically
    {
      const GridKey nk = { g.CellKey[c].X + d / 9 - 1, g.CellKey[c].Y + (d / 3) % 3 - 1,
        g.CellKey[c].Z + d % 3 - 1 };
      const auto found = g.CellOfKey.find(nk);
      if (found == g.CellOfKey.end())
      {
        continue;
      }
      const std::size_t o = found->second;
      for (std::size_t i = g.CellStart[c]; i < g.CellStart[c + 1]; ++i)
      {
        for (std::size_t j = o == c ? i + 1 : g.CellStart[o]; j < g.CellStart[o + 1]; ++j)
        {
          if (close(g.Order[i], g.Order[j]))
          {
            sets.Unite(g.Order[i], g.Order[j]);
          }
        }
      }
    }
  }
}

} // namespace

std::vector<uint32_t> WeldPoints(const std::vector<double>& xyz, double relativeTolerance)
{
  DisjointSets sets(xyz.size() / 3);
  double low[3];
  const double tolerance = std::max(relativeTolerance, 0.0) * BoundingDiagonal(xyz, low);
  if (tolerance > 0.0 && std::isfinite(tolerance))
  {
    WeldClose(xyz, low, tolerance, sets);
  }
  else
  {
    WeldIdentical(xyz, sets);
  }
  return sets.Roots();
}

std::vector<uint32_t> WeldPoints(const std::vector<float>& xyz, double relativeTolerance)
{
  return WeldPoints(std::vector<double>(xyz.begin(), xyz.end()), relativeTolerance);
}

} // namespace itao
