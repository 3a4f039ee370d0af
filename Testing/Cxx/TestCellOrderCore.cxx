// The engine renumbers the cells and triangles along a space-filling curve
// for speed and puts every per-cell result back in the given order: the same
// surface with its cells and triangles shuffled must give the same numbers,
// cell for cell, as the surface in its own order.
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
 * A half-open box of quads with a block on its floor (occlusion), one cell
 * per quad (two triangles) or per triangle, and `unused` cells without a
 * triangle after the first 20 cells.
 */
itao::SurfaceInput Box(bool cellPerTriangle, std::size_t unused)
{
  itao::SurfaceInput in;
  auto addQuad = [&](double x0, double y0, double z0, double ux, double uy, double uz, double vx,
                   double vy, double vz) {
    const uint32_t b = static_cast<uint32_t>(in.Triangles.Points.size() / 3);
    const double c[4][3] = { { x0, y0, z0 }, { x0 + ux, y0 + uy, z0 + uz },
      { x0 + ux + vx, y0 + uy + vy, z0 + uz + vz }, { x0 + vx, y0 + vy, z0 + vz } };
    for (const auto& q : c)
    {
      for (double x : q)
      {
        in.Triangles.Points.push_back(static_cast<float>(x));
      }
    }
    const uint32_t tris[6] = { b, b + 1, b + 2, b, b + 2, b + 3 };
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
  for (int i = 0; i < 4; ++i)
  {
    for (int j = 0; j < 4; ++j)
    {
      addQuad(-0.5 + 0.25 * i, -0.5 + 0.25 * j, -0.4, 0.25, 0, 0, 0, 0.25, 0);
      addQuad(-0.5 + 0.25 * i, -0.5, -0.4 + 0.2 * j, 0.25, 0, 0, 0, 0, 0.2);
      addQuad(-0.5, -0.5 + 0.25 * i, -0.4 + 0.2 * j, 0, 0, 0.2, 0, 0.25, 0);
    }
  }
  addQuad(-0.1, -0.1, -0.2, 0.2, 0, 0, 0, 0.2, 0);
  addQuad(-0.1, -0.1, -0.4, 0, 0, 0.2, 0.2, 0, 0);
  addQuad(-0.1, -0.1, -0.4, 0, 0.2, 0, 0, 0, 0.2);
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

itao::Result RunEngine(const itao::SurfaceInput& in, const itao::Options& opt)
{
  std::string error;
  auto backend = itao::CreateEmbreeBackend(1, error);
  EXPECT_TRUE(backend) << error;
  itao::Result r;
  bool aborted = false;
  EXPECT_TRUE(itao::RunAmbientOcclusion(
    in, opt, backend.get(), nullptr, nullptr, r, nullptr, nullptr, aborted, error))
    << error;
  return r;
}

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
  // The block's hidden faces are darker than the open floor's corner.
  EXPECT_LT(a.AmbientOcclusion[in.TriangleCell.back()], a.AmbientOcclusion[0]);
}

INSTANTIATE_TEST_SUITE_P(ITAO, CellOrder,
  ::testing::Values(CellOrderCase{ false, itao::AreaEstimator::Analytic },
    CellOrderCase{ true, itao::AreaEstimator::Analytic },
    CellOrderCase{ true, itao::AreaEstimator::Pixels }),
  [](const ::testing::TestParamInfo<CellOrderCase>& info) {
    return std::string(info.param.CellPerTriangle ? "CellPerTriangle" : "CellPerQuad") +
      (info.param.Estimator == itao::AreaEstimator::Analytic ? "Analytic" : "Pixels");
  });
