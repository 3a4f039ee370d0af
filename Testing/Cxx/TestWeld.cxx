// WeldPoints: points at the same position (within the tolerance relative to
// the bounding box) become one, transitively, the smallest id representing them.
#include "itaoWeld.h"
#include "itaoDisjointSets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace
{

// A 4x4 grid of points in the unit square, each written `copies` times, the
// copies moved by `jitter` (relative to the diagonal, sqrt(2) here).
std::vector<double> SplitGrid(int copies, double jitter)
{
  std::vector<double> xyz;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int c = 0; c < copies; ++c)
  {
    for (int i = 0; i < 16; ++i)
    {
      const double d = c == 0 ? 0.0 : jitter * std::sqrt(2.0) / std::sqrt(3.0);
      xyz.insert(xyz.end(), { (i % 4) / 3.0 + d * u(rng), (i / 4) / 3.0 + d * u(rng), d * u(rng) });
    }
  }
  return xyz;
}

} // namespace

TEST(Weld, IdenticalCopiesBecomeTheirFirstPoint)
{
  const std::vector<double> xyz = SplitGrid(3, 0.0);
  for (double tolerance : { 0.0, 1e-6 })
  {
    const std::vector<uint32_t> weld = itao::WeldPoints(xyz, tolerance);
    ASSERT_EQ(weld.size(), 48u);
    for (uint32_t p = 0; p < 48; ++p)
    {
      EXPECT_EQ(weld[p], p % 16) << "point " << p << " tolerance " << tolerance;
    }
  }
}

TEST(Weld, CopiesWithinTheToleranceWeldAndOthersDoNot)
{
  // Copies moved by at most 0.5e-6 of the diagonal weld at 1e-6, not at 1e-8.
  const std::vector<double> xyz = SplitGrid(2, 0.5e-6);
  const std::vector<uint32_t> weld = itao::WeldPoints(xyz, 1e-6);
  const std::vector<uint32_t> exact = itao::WeldPoints(xyz, 1e-8);
  for (uint32_t p = 0; p < 32; ++p)
  {
    EXPECT_EQ(weld[p], p % 16);
    EXPECT_EQ(exact[p], p);
  }
}

TEST(Weld, AChainOfClosePointsIsOnePoint)
{
  // Bounding diagonal 1 (x from 0 to 1); points 0.4e-6 apart chain at 1e-6.
  std::vector<double> xyz = { 0, 0, 0, 1, 0, 0 };
  for (int k = 1; k <= 5; ++k)
  {
    xyz.insert(xyz.end(), { 0.5 + 0.4e-6 * k, 0, 0 });
  }
  xyz.insert(xyz.end(), { 0.5, 0, 0 });
  const std::vector<uint32_t> weld = itao::WeldPoints(xyz, 1e-6);
  const std::vector<uint32_t> expected = { 0, 1, 2, 2, 2, 2, 2, 2 };
  EXPECT_EQ(weld, expected);
}

TEST(Weld, NonFinitePointsStayAlone)
{
  const double nan = std::nan("");
  const std::vector<double> xyz = { 0, 0, 0, nan, 0, 0, 1, 1, 1, nan, 0, 0, 0, 0, 0 };
  const std::vector<uint32_t> expected = { 0, 1, 2, 3, 0 };
  EXPECT_EQ(itao::WeldPoints(xyz, 1e-6), expected);
  EXPECT_EQ(itao::WeldPoints(xyz, 0.0), expected);
  const std::vector<float> f(xyz.begin(), xyz.end());
  EXPECT_EQ(itao::WeldPoints(f), expected);
}

TEST(Weld, AllPointsCoincide)
{
  const std::vector<double> xyz = { 2, 2, 2, 2, 2, 2, 2, 2, 2 };
  const std::vector<uint32_t> expected = { 0, 0, 0 };
  EXPECT_EQ(itao::WeldPoints(xyz), expected);
  EXPECT_TRUE(itao::WeldPoints(std::vector<double>()).empty());
}

// Every pair tested by brute force (O(n^2)) and welded transitively gives the
// same roots as the grid's neighbour runs, on clusters of points spread across
// grid-cell boundaries in every direction.
TEST(Weld, GridNeighboursEqualBruteForce)
{
  std::mt19937 random(7);
  std::uniform_real_distribution<double> box(0.0, 1.0), jitter(-2e-6, 2e-6);
  std::vector<double> xyz;
  for (int cluster = 0; cluster < 300; ++cluster)
  {
    const double c[3] = { box(random), box(random), box(random) };
    for (int k = 0; k < 5; ++k)
    {
      for (int d = 0; d < 3; ++d)
      {
        xyz.push_back(c[d] + jitter(random));
      }
    }
  }
  const double tolerance = 1e-6;
  double diagonal2 = 0.0;
  for (int d = 0; d < 3; ++d)
  {
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t p = d; p < xyz.size(); p += 3)
    {
      lo = std::min(lo, xyz[p]);
      hi = std::max(hi, xyz[p]);
    }
    diagonal2 += (hi - lo) * (hi - lo);
  }
  const double tol2 = tolerance * tolerance * diagonal2;
  const std::size_t n = xyz.size() / 3;
  itao::DisjointSets sets(n);
  std::size_t closePairs = 0, crossAxis = 0;
  for (std::size_t a = 0; a < n; ++a)
  {
    for (std::size_t b = a + 1; b < n; ++b)
    {
      double d2 = 0.0;
      for (int d = 0; d < 3; ++d)
      {
        d2 += (xyz[3 * a + d] - xyz[3 * b + d]) * (xyz[3 * a + d] - xyz[3 * b + d]);
      }
      if (d2 <= tol2)
      {
        sets.Unite(static_cast<uint32_t>(a), static_cast<uint32_t>(b));
        ++closePairs;
      }
      crossAxis += d2 <= 4.0 * tol2;
    }
  }
  EXPECT_GT(closePairs, 300u); // the clusters weld in part
  EXPECT_GT(crossAxis, closePairs); // and some pairs just miss
  EXPECT_EQ(itao::WeldPoints(xyz, tolerance), sets.Roots());
}
