// SPDX-License-Identifier: BSD-3-Clause
#include "itaoWeld.h"
#include "itaoDisjointSets.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <utility>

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

/// The points in grid cells of side `tolerance`, sorted by cell.
struct PointGrid
{
  std::vector<uint32_t> Order;        ///< point ids, grouped by cell
  std::vector<std::size_t> CellStart; ///< cell c holds Order[CellStart[c], CellStart[c+1])
  std::vector<GridKey> CellKey;       ///< increasing
};

PointGrid BucketPoints(const std::vector<double>& xyz, const double low[3], double tolerance)
{
  PointGrid g;
  const std::size_t n = xyz.size() / 3;
  std::vector<std::pair<GridKey, uint32_t>> keyed;
  keyed.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    if (IsFinitePoint(&xyz[3 * i]))
    {
      keyed.push_back({ { static_cast<int64_t>(std::floor((xyz[3 * i] - low[0]) / tolerance)),
                          static_cast<int64_t>(std::floor((xyz[3 * i + 1] - low[1]) / tolerance)),
                          static_cast<int64_t>(std::floor((xyz[3 * i + 2] - low[2]) / tolerance)) },
        static_cast<uint32_t>(i) });
    }
  }
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && a.second < b.second);
  });
  g.Order.resize(keyed.size());
  for (std::size_t k = 0; k < keyed.size(); ++k)
  {
    g.Order[k] = keyed[k].second;
    if (k == 0 || !(keyed[k].first == keyed[k - 1].first))
    {
      g.CellStart.push_back(k);
      g.CellKey.push_back(keyed[k].first);
    }
  }
  g.CellStart.push_back(g.Order.size());
  return g;
}

/// Unites the points of grid cells c and o closer than sqrt(tol2) (each pair
/// of the cell with itself once).
void WeldCells(const std::vector<double>& xyz, const PointGrid& g, std::size_t c, std::size_t o,
  double tol2, DisjointSets& sets)
{
  for (std::size_t i = g.CellStart[c]; i < g.CellStart[c + 1]; ++i)
  {
    const double* a = &xyz[3 * std::size_t(g.Order[i])];
    for (std::size_t j = o == c ? i + 1 : g.CellStart[o]; j < g.CellStart[o + 1]; ++j)
    {
      const double* b = &xyz[3 * std::size_t(g.Order[j])];
      const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
      if (dx * dx + dy * dy + dz * dz <= tol2)
      {
        sets.Unite(g.Order[i], g.Order[j]);
      }
    }
  }
}

/// Welds the points closer than `tolerance`: each grid cell against itself
/// and the 13 neighbour cells after it (offsets (dx, dy, dz) > 0
/// lexicographically), so that every pair is tested once. The neighbours
/// with one (dx, dy) form a run of the sorted cells that only moves forward
/// as the cell does, so each run is found by a cursor instead of a look-up.
void WeldClose(const std::vector<double>& xyz, const double low[3], double tolerance,
  DisjointSets& sets)
{
  const PointGrid g = BucketPoints(xyz, low, tolerance);
  const double tol2 = tolerance * tolerance;
  const std::size_t cells = g.CellKey.size();
  constexpr int Rows = 4;
  const int64_t rowOffset[Rows][2] = { { 0, 1 }, { 1, -1 }, { 1, 0 }, { 1, 1 } };
  std::size_t cursor[Rows] = { 0, 0, 0, 0 };
  for (std::size_t c = 0; c < cells; ++c)
  {
    const GridKey& k = g.CellKey[c];
    WeldCells(xyz, g, c, c, tol2, sets);
    if (c + 1 < cells && g.CellKey[c + 1] == GridKey{ k.X, k.Y, k.Z + 1 })
    {
      WeldCells(xyz, g, c, c + 1, tol2, sets);
    }
    for (int r = 0; r < Rows; ++r)
    {
      const GridKey first{ k.X + rowOffset[r][0], k.Y + rowOffset[r][1], k.Z - 1 };
      std::size_t& o = cursor[r];
      while (o < cells && g.CellKey[o] < first)
      {
        ++o;
      }
      for (std::size_t q = o; q < cells && g.CellKey[q].X == first.X &&
           g.CellKey[q].Y == first.Y && g.CellKey[q].Z <= k.Z + 1;
           ++q)
      {
        WeldCells(xyz, g, c, q, tol2, sets);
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
