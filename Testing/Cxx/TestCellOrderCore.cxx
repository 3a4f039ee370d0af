// The engine renumbers the cells and triangles along a space-filling curve
// for speed and puts every per-cell result back in the given order: the same
// surface with its cells and triangles shuffled must give the same numbers,
// cell for cell, as the surface in its own order.
#include "ITAOTestBoxGrid.h"

#include "ITAOTestEngine.h"
#include "itaoEngine.h"
#include "itaoVisibility.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

namespace
{

/**
 * A cup (a box without its top, 4 x 4 quads a face) with a closed block on
 * its floor (occlusion), one cell per quad (two triangles) or per triangle,
 * and `unused` cells without a triangle after the first 20 cells.
 */
itao::SurfaceInput Box(bool cellPerTriangle, std::size_t unused)
{
  itao::SurfaceInput in;
  auto point = [&](const float* x) {
    in.Triangles.Points.insert(in.Triangles.Points.end(), x, x + 3);
  };
  auto quad = [&](const std::size_t* q) {
    const uint32_t tris[6] = { uint32_t(q[0]), uint32_t(q[1]), uint32_t(q[2]), uint32_t(q[0]),
      uint32_t(q[2]), uint32_t(q[3]) };
    in.Triangles.Triangles.insert(in.Triangles.Triangles.end(), tris, tris + 6);
    for (int k = 0; k < 2; ++k)
    {
      if (in.NumberOfCells == 20)
      {
        in.NumberOfCells += unused;
      }
      in.TriangleCell.push_back(static_cast<uint32_t>(in.NumberOfCells));
      if (cellPerTriangle || k == 1)
      {
        ++in.NumberOfCells;
      }
    }
  };
  const float lo[3] = { -0.5f, -0.5f, -0.4f }, hi[3] = { 0.5f, 0.5f, 0.4f };
  itaotest::BoxFaceGrids(lo, hi, 4, true, 0, point, quad);
  const float blockLo[3] = { -0.1f, -0.1f, -0.4f }, blockHi[3] = { 0.1f, 0.1f, -0.2f };
  itaotest::BoxFaceGrids(blockLo, blockHi, 1, false, in.Triangles.GetNumberOfPoints(), point, quad);
  return in;
}

/// `in` with its cells renumbered by a random permutation (newOf[old] = new)
/// and its triangles in a random order.
itao::SurfaceInput Shuffle(const itao::SurfaceInput& in, std::vector<uint32_t>& newOf)
{
  std::mt19937 random(7);
  newOf.resize(in.NumberOfCells);
  std::iota(newOf.begin(), newOf.end(), 0u);
  std::shuffle(newOf.begin(), newOf.end(), random);
  const std::size_t nt = in.TriangleCell.size();
  std::vector<std::size_t> order(nt);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::shuffle(order.begin(), order.end(), random);
  itao::SurfaceInput out;
  out.Triangles.Points = in.Triangles.Points;
  out.NumberOfCells = in.NumberOfCells;
  for (const std::size_t t : order)
  {
    for (int k = 0; k < 3; ++k)
    {
      out.Triangles.Triangles.push_back(in.Triangles.Triangles[3 * t + k]);
    }
    out.TriangleCell.push_back(newOf[in.TriangleCell[t]]);
  }
  return out;
}

using itaotest::RunEngine;

/// b (in the shuffled numbering) against a, `components` values per cell.
template <typename T>
void ExpectSamePerCell(const std::vector<T>& a, const std::vector<T>& b,
  const std::vector<uint32_t>& newOf, std::size_t components, double tolerance, const char* what)
{
  ASSERT_EQ(a.size(), newOf.size() * components) << what;
  ASSERT_EQ(b.size(), a.size()) << what;
  std::size_t finite = 0;
  for (std::size_t c = 0; c < newOf.size(); ++c)
  {
    for (std::size_t k = 0; k < components; ++k)
    {
      const double x = a[c * components + k], y = b[newOf[c] * components + k];
      if (std::isnan(x))
      {
        EXPECT_TRUE(std::isnan(y)) << what << " cell " << c;
        continue;
      }
      ++finite;
      EXPECT_NEAR(y, x, tolerance * std::max(1.0, std::fabs(x))) << what << " cell " << c;
    }
  }
  EXPECT_GT(finite, 0u) << what; // something was compared
}

void ExpectSamePerView(
  const std::vector<double>& a, const std::vector<double>& b, const char* what)
{
  ASSERT_EQ(a.size(), b.size()) << what;
  ASSERT_FALSE(a.empty()) << what;
  for (std::size_t v = 0; v < a.size(); ++v)
  {
    EXPECT_NEAR(b[v], a[v], 1e-9 * std::max(1.0, std::fabs(a[v]))) << what << " view " << v;
  }
}

} // namespace

struct CellOrderCase
{
  bool CellPerTriangle;
  itao::AreaEstimator Estimator;
};

class CellOrder : public ::testing::TestWithParam<CellOrderCase>
{
};

TEST_P(CellOrder, ShuffledInputGivesTheSameResultsPerCell)
{
  const itao::SurfaceInput in = Box(this->GetParam().CellPerTriangle, 3);
  std::vector<uint32_t> newOf;
  const itao::SurfaceInput shuffled = Shuffle(in, newOf);
  itao::Options opt;
  opt.ViewpointSubdivision = 2;
  opt.Resolution = 96;
  opt.Estimator = this->GetParam().Estimator;
  opt.EntropicIndex = 1.5;
  opt.ComputeSaliency = true;
  const std::size_t nv = itao::IcosphereSize(opt.ViewpointSubdivision);
  for (std::size_t v = 0; v < nv; ++v)
  {
    // a colour that varies over the sphere, for the colour AO
    const double s = static_cast<double>(v) / nv;
    opt.ViewColors.insert(opt.ViewColors.end(), { s, 1.0 - s, 0.5 * s });
  }

  const itao::Result a = RunEngine(in, opt);
  const itao::Result b = RunEngine(shuffled, opt);
  ASSERT_GT(a.MutualInformation, 0.1);
  EXPECT_NEAR(b.MutualInformation, a.MutualInformation, 1e-12);
  EXPECT_NEAR(b.GeneralizedMutualInformation, a.GeneralizedMutualInformation, 1e-12);
  EXPECT_EQ(b.BestViewpoint, a.BestViewpoint);
  ExpectSamePerCell(a.PMI, b.PMI, newOf, 1, 1e-9, "PMI");
  ExpectSamePerCell(a.GeneralizedPMI, b.GeneralizedPMI, newOf, 1, 1e-9, "GeneralizedPMI");
  ExpectSamePerCell(a.VisibleArea, b.VisibleArea, newOf, 1, 1e-9, "VisibleArea");
  ExpectSamePerCell(a.CellProbability, b.CellProbability, newOf, 1, 1e-9, "p(o)");
  ExpectSamePerCell(a.AmbientOcclusion, b.AmbientOcclusion, newOf, 1, 1e-6, "AO");
  ExpectSamePerCell(a.Saliency, b.Saliency, newOf, 1, 1e-9, "Saliency");
  ExpectSamePerCell(a.ColorInformation, b.ColorInformation, newOf, 3, 1e-9, "I_a");
  ExpectSamePerCell(a.ColorAmbientOcclusion, b.ColorAmbientOcclusion, newOf, 3, 1e-6, "colour AO");
  ExpectSamePerView(a.VMI, b.VMI, "VMI");
  ExpectSamePerView(a.ProjectedArea, b.ProjectedArea, "projected area");

  // The cells without a triangle are never seen, wherever they are numbered.
  for (uint32_t c = 20; c < 23; ++c)
  {
    EXPECT_TRUE(std::isnan(b.PMI[newOf[c]])) << c;
    EXPECT_EQ(b.VisibleArea[newOf[c]], 0.0) << c;
  }
  // The scene has occlusion to compare: its AO spans much of [0, 1].
  const auto range = std::minmax_element(a.AmbientOcclusion.begin(), a.AmbientOcclusion.end());
  EXPECT_GT(*range.second - *range.first, 0.5f);
}

INSTANTIATE_TEST_SUITE_P(ITAO, CellOrder,
  ::testing::Values(CellOrderCase{ false, itao::AreaEstimator::Analytic },
    CellOrderCase{ true, itao::AreaEstimator::Analytic },
    CellOrderCase{ true, itao::AreaEstimator::Pixels }),
  [](const ::testing::TestParamInfo<CellOrderCase>& info) {
    return std::string(info.param.CellPerTriangle ? "CellPerTriangle" : "CellPerQuad") +
      (info.param.Estimator == itao::AreaEstimator::Analytic ? "Analytic" : "Pixels");
  });
