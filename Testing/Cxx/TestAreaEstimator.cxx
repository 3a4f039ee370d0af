// SPDX-License-Identifier: BSD-3-Clause
// Tests of the analytic area estimator (itaoAreaEstimator.h) against exact
// solid angles, against pixel counting at a high resolution, and of the
// Embree backend's depth image that feeds it.
#include "itaoAreaEstimator.h"
#include "itaoViewHistogram.h"
#include "itaoMath.h"
#include "itaoVisibility.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

namespace
{
using itao::AnalyticAreaEstimator;
using itao::Camera;
using itao::Projection;
using itao::Scene;
using itao::ViewHistogram;

constexpr double Pi = 3.14159265358979323846;

std::unique_ptr<itao::VisibilityBackend> Embree(const Scene& scene, bool cull)
{
  std::string error;
  auto backend = itao::CreateEmbreeBackend(0, error);
  EXPECT_TRUE(backend) << error;
  if (backend)
  {
    EXPECT_TRUE(backend->SetScene(scene, cull, error)) << error;
  }
  return backend;
}

/// The icosphere of radius r (triangles counter-clockwise from outside).
Scene Sphere(int level, double r)
{
  std::vector<double> pts;
  std::vector<uint32_t> tris;
  itao::MakeIcosphere(level, pts, tris);
  Scene s;
  for (double p : pts)
  {
    s.Points.push_back(static_cast<float>(r * p));
  }
  s.Triangles = tris;
  return s;
}

void AddQuad(Scene& s, const double a[3], const double b[3], const double c[3], const double d[3])
{
  const uint32_t base = static_cast<uint32_t>(s.GetNumberOfPoints());
  for (const double* p : { a, b, c, d })
  {
    for (int k = 0; k < 3; ++k)
    {
      s.Points.push_back(static_cast<float>(p[k]));
    }
  }
  for (uint32_t i : { 0u, 1u, 2u, 0u, 2u, 3u })
  {
    s.Triangles.push_back(base + i);
  }
}

std::vector<uint32_t> Identity(std::size_t n)
{
  std::vector<uint32_t> cells(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    cells[i] = static_cast<uint32_t>(i);
  }
  return cells;
}

/// Two consecutive triangles per cell.
std::vector<uint32_t> Pairs(std::size_t n)
{
  std::vector<uint32_t> cells(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    cells[i] = static_cast<uint32_t>(i / 2);
  }
  return cells;
}

/// Allows the vector paths up to `widest` (0: SSE2 only, 1: AVX2, 2:
/// AVX-512 with 256-bit vectors, 3: AVX-512 with 512-bit vectors) while it
/// lives, and restores the previous settings when it goes out of scope (also
/// when an assertion returns early).
class VectorSetting
{
public:
  explicit VectorSetting(int widest)
    : PreviousAVX2(itao::SetAVX2Allowed(widest >= 1))
    , PreviousAVX512(itao::SetAVX512Allowed(widest >= 2))
    , PreviousWide(itao::SetWideVectors(widest >= 3 ? 1 : 0))
  {
  }
  ~VectorSetting()
  {
    itao::SetAVX2Allowed(this->PreviousAVX2);
    itao::SetAVX512Allowed(this->PreviousAVX512);
    itao::SetWideVectors(this->PreviousWide);
  }
  VectorSetting(const VectorSetting&) = delete;
  VectorSetting& operator=(const VectorSetting&) = delete;

private:
  bool PreviousAVX2, PreviousAVX512;
  int PreviousWide;
};

/// The widest VectorSetting.
constexpr int WidestPath = 3;

/// Calls body(cells, numberOfCells) with one cell per triangle and with two
/// triangles per cell (Pairs), each on every vector path (AVX-512, AVX2, SSE2).
template <typename Body>
void ForEachMappingAndPath(std::size_t nt, Body body)
{
  const std::vector<uint32_t> identity = Identity(nt), pairs = Pairs(nt);
  for (const bool one : { true, false })
  {
    for (const int widest : { 3, 2, 1, 0 })
    {
      VectorSetting setting(widest);
      body(one ? identity : pairs, one ? nt : (nt + 1) / 2);
    }
  }
}

/// An icosphere of radius r over a square floor at z = -0.75 that it
/// shadows, whose two triangles are larger than a pixel (several samples).
Scene SphereOverFloor(double r)
{
  Scene scene = Sphere(4, r);
  const double a[3] = { -0.9, -0.9, -0.75 }, b[3] = { 0.9, -0.9, -0.75 }, c[3] = { 0.9, 0.9, -0.75 },
               d[3] = { -0.9, 0.9, -0.75 };
  AddQuad(scene, a, b, c, d);
  return scene;
}

/// `h` as a dense vector over `nc` cells: entry k's area at slot[h.Cells[k]],
/// or at h.Cells[k] itself where `slot` is empty.
std::vector<double> Dense(
  const ViewHistogram& h, std::size_t nc, const std::vector<uint32_t>& slot = {})
{
  std::vector<double> dense(nc, 0.0);
  for (std::size_t k = 0; k < h.Cells.size(); ++k)
  {
    const uint32_t c = h.Cells[k];
    EXPECT_LT(c, nc);
    if (c < nc)
    {
      dense[slot.empty() ? c : slot[c]] = h.Areas[k];
    }
  }
  return dense;
}

/// a(o,v) of one view by the analytic estimator, as a dense vector over cells.
std::vector<double> Analytic(itao::VisibilityBackend& backend, const Scene& scene,
  const std::vector<uint32_t>& cells, std::size_t nc, const Camera& cam, bool solidAngle,
  bool cull, bool backendDepth, double* total = nullptr)
{
  const std::size_t pixels = static_cast<std::size_t>(cam.Resolution) * cam.Resolution;
  std::vector<uint32_t> image(pixels);
  std::vector<float> depth(pixels);
  std::string error;
  EXPECT_TRUE(backend.RenderWithDepth(cam, image.data(), depth.data(), error)) << error;
  AnalyticAreaEstimator estimator;
  estimator.Initialize(scene, cells, nc, cam, solidAngle, cull);
  std::vector<double> scratch(nc, 0.0);
  ViewHistogram h;
  estimator.Build(cam, image.data(), backendDepth ? depth.data() : nullptr, scratch, h);
  for (double v : scratch)
  {
    EXPECT_EQ(v, 0.0); // left zeroed
  }
  std::vector<double> dense(nc, 0.0);
  double sum = 0.0;
  for (std::size_t k = 0; k < h.Cells.size(); ++k)
  {
    EXPECT_LT(h.Cells[k], nc);
    EXPECT_GT(h.Areas[k], 0.0);
    EXPECT_EQ(dense[h.Cells[k]], 0.0) << "cell listed twice";
    dense[h.Cells[k]] = h.Areas[k];
    sum += h.Areas[k];
  }
  EXPECT_NEAR(h.Total, sum, 1e-12 * sum);
  if (total)
  {
    *total = h.Total;
  }
  return dense;
}

/// a(o,v) by counting pixels (BuildHistogram), dense.
std::vector<double> Pixels(itao::VisibilityBackend& backend, const std::vector<uint32_t>& cells,
  std::size_t nc, const Camera& cam, bool solidAngle)
{
  const std::size_t pixels = static_cast<std::size_t>(cam.Resolution) * cam.Resolution;
  std::vector<uint32_t> image(pixels);
  std::string error;
  EXPECT_TRUE(backend.Render(cam, image.data(), error)) << error;
  std::vector<double> scratch(nc, 0.0);
  ViewHistogram h;
  itao::BuildHistogram(image.data(), pixels, itao::PixelWeights(cam, solidAngle), cells, scratch, h);
  return Dense(h, nc);
}

double Sum(const std::vector<double>& v)
{
  double s = 0.0;
  for (double x : v)
  {
    s += x;
  }
  return s;
}

// A sphere whose triangles are far smaller than a pixel: every front-facing
// triangle gets its own solid angle (|N . r| / |r|^3) in full, every
// back-facing one nothing, and the total is the sphere's solid angle
// 2 pi (1 - sqrt(1 - (r/d)^2)). Pixel counting at this resolution gets the
// total right but the single triangles wrong by a factor of several.
TEST(AnalyticAreaEstimator, SubPixelTrianglesGetTheirExactArea)
{
  const double r = 1.0, d = 3.0;
  const Scene scene = Sphere(5, r); // 20480 triangles
  const std::size_t nt = scene.GetNumberOfTriangles();
  const auto cells = Identity(nt);
  auto backend = Embree(scene, false);
  ASSERT_TRUE(backend);
  const double dir[3] = { 0.3, -0.5, 0.81 };
  const Camera cam = itao::MakeCamera(dir, d, Projection::Perspective, 64);
  double total = 0.0;
  const auto a = Analytic(*backend, scene, cells, nt, cam, true, false, true, &total);
  const double sphere = 2.0 * Pi * (1.0 - std::sqrt(1.0 - (r / d) * (r / d)));
  EXPECT_NEAR(total, sphere, 2e-3 * sphere);

  std::size_t front = 0, exact = 0, backSeen = 0;
  for (std::size_t t = 0; t < nt; ++t)
  {
    double c[3], n[3], e1[3], e2[3];
    const uint32_t* tri = &scene.Triangles[3 * t];
    for (int k = 0; k < 3; ++k)
    {
      const double p0 = scene.Points[3 * tri[0] + k], p1 = scene.Points[3 * tri[1] + k],
                   p2 = scene.Points[3 * tri[2] + k];
      c[k] = (p0 + p1 + p2) / 3.0 - cam.Eye[k];
      e1[k] = p1 - p0;
      e2[k] = p2 - p0;
    }
    n[0] = 0.5 * (e1[1] * e2[2] - e1[2] * e2[1]);
    n[1] = 0.5 * (e1[2] * e2[0] - e1[0] * e2[2]);
    n[2] = 0.5 * (e1[0] * e2[1] - e1[1] * e2[0]);
    const double nr = n[0] * c[0] + n[1] * c[1] + n[2] * c[2];
    const double len = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    const double nlen = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    const double cosine = -nr / (nlen * len);
    if (cosine > 0.2)
    {
      ++front;
      const double omega = -nr / (len * len * len);
      exact += std::fabs(a[t] - omega) <= 1e-4 * omega;
    }
    else if (cosine < -0.05)
    {
      backSeen += a[t] > 0.0;
    }
  }
  EXPECT_GT(front, nt / 5);
  EXPECT_EQ(exact, front) << "front-facing triangles with their exact solid angle";
  EXPECT_EQ(backSeen, 0u) << "back-facing triangles counted as visible";

  // Pixel counting: the same total, but a single triangle is off by a lot.
  const auto p = Pixels(*backend, cells, nt, cam, true);
  EXPECT_NEAR(Sum(p), sphere, 2e-2 * sphere);
  std::size_t off = 0;
  for (std::size_t t = 0; t < nt; ++t)
  {
    off += a[t] > 0.0 && std::fabs(p[t] - a[t]) > 0.5 * a[t];
  }
  EXPECT_GT(off, front / 2) << "pixel counts of sub-pixel triangles are far from their areas";
}

// A large quad half hidden behind a smaller one in front: the estimator's
// visible areas match pixel counting at 16x the resolution, in all three
// units (solid angle, orthographic area, pixels), with the backend's depth
// image and with the depths computed from the planes.
TEST(AnalyticAreaEstimator, PartialOcclusionMatchesFinePixelCounts)
{
  Scene scene;
  const double a[3] = { -0.6, -0.6, -0.2 }, b[3] = { 0.6, -0.6, -0.2 }, c[3] = { 0.6, 0.6, -0.2 },
               d[3] = { -0.6, 0.6, -0.2 };
  AddQuad(scene, a, b, c, d); // cell 0 (two triangles), facing +Z
  const double e[3] = { -0.1, -0.5, 0.3 }, f[3] = { 0.5, -0.5, 0.3 }, g[3] = { 0.5, 0.3, 0.3 },
               h[3] = { -0.1, 0.3, 0.3 };
  AddQuad(scene, e, f, g, h); // cell 1, in front
  const std::vector<uint32_t> cells = { 0, 0, 1, 1 };
  auto backend = Embree(scene, false);
  ASSERT_TRUE(backend);
  for (Projection proj : { Projection::Perspective, Projection::Orthographic })
  {
    for (bool solidAngle : { true, false })
    {
      const double dir[3] = { 0.1, 0.15, 1.0 };
      const Camera low = itao::MakeCamera(dir, 3.0, proj, 64);
      const Camera high = itao::MakeCamera(dir, 3.0, proj, 1024);
      auto fine = Pixels(*backend, cells, 2, high, solidAngle);
      if (!solidAngle)
      {
        for (double& x : fine)
        {
          x /= 256.0; // 1024^2 pixels of the fine image per 64^2
        }
      }
      for (bool backendDepth : { true, false })
      {
        const auto est = Analytic(*backend, scene, cells, 2, low, solidAngle, false, backendDepth);
        for (int o = 0; o < 2; ++o)
        {
          EXPECT_NEAR(est[o], fine[o], 0.02 * fine[o])
            << "cell " << o << " projection " << int(proj) << " solid angle " << solidAngle
            << " backend depth " << backendDepth;
        }
      }
    }
  }
}

// With culling, back faces weigh nothing; without it, the inside of an open
// half-sphere seen from above counts (the same sheet facing away).
TEST(AnalyticAreaEstimator, BackFacesAndCulling)
{
  Scene bowl;
  const Scene sphere = Sphere(4, 0.8);
  bowl.Points = sphere.Points;
  for (std::size_t t = 0; t < sphere.GetNumberOfTriangles(); ++t)
  {
    const uint32_t* tri = &sphere.Triangles[3 * t];
    const float z = (sphere.Points[3 * tri[0] + 2] + sphere.Points[3 * tri[1] + 2] +
                      sphere.Points[3 * tri[2] + 2]) / 3.0f;
    if (z < 0.0f) // the lower half: seen from above, its inside faces away
    {
      bowl.Triangles.insert(bowl.Triangles.end(), tri, tri + 3);
    }
  }
  const std::size_t nt = bowl.GetNumberOfTriangles();
  const auto cells = Identity(nt);
  const double up[3] = { 0.0, 0.05, 1.0 };
  const Camera cam = itao::MakeCamera(up, 3.0, Projection::Perspective, 96);
  auto twoSided = Embree(bowl, false);
  auto culled = Embree(bowl, true);
  ASSERT_TRUE(twoSided && culled);
  const auto seen = Analytic(*twoSided, bowl, cells, nt, cam, true, false, true);
  const auto none = Analytic(*culled, bowl, cells, nt, cam, true, true, true);
  const Camera high = itao::MakeCamera(up, 3.0, Projection::Perspective, 1536);
  const double fine = Sum(Pixels(*twoSided, cells, nt, high, true));
  EXPECT_NEAR(Sum(seen), fine, 0.01 * fine);
  EXPECT_EQ(Sum(none), 0.0);
}

// The box with a hidden box inside: nothing of the inner box is visible from
// any of 162 views, and every outer face is seen.
TEST(AnalyticAreaEstimator, HiddenInnerBoxIsNeverSeen)
{
  Scene scene;
  auto box = [&scene](double s) {
    const double p[8][3] = { { -s, -s, -s }, { s, -s, -s }, { s, s, -s }, { -s, s, -s },
      { -s, -s, s }, { s, -s, s }, { s, s, s }, { -s, s, s } };
    const int faces[6][4] = { { 0, 3, 2, 1 }, { 4, 5, 6, 7 }, { 0, 1, 5, 4 }, { 2, 3, 7, 6 },
      { 1, 2, 6, 5 }, { 0, 4, 7, 3 } };
    for (const auto& f : faces)
    {
      AddQuad(scene, p[f[0]], p[f[1]], p[f[2]], p[f[3]]);
    }
  };
  box(0.55);
  box(0.25);
  const std::size_t nt = scene.GetNumberOfTriangles();
  const auto cells = Identity(nt);
  auto backend = Embree(scene, false);
  ASSERT_TRUE(backend);
  std::vector<double> dirs;
  std::vector<uint32_t> tris;
  itao::MakeIcosphere(2, dirs, tris);
  std::vector<double> seen(nt, 0.0);
  for (std::size_t v = 0; v < dirs.size() / 3; ++v)
  {
    const Camera cam = itao::MakeCamera(&dirs[3 * v], 3.0, Projection::Perspective, 48);
    const auto a = Analytic(*backend, scene, cells, nt, cam, true, false, v % 2 == 0);
    for (std::size_t t = 0; t < nt; ++t)
    {
      seen[t] += a[t];
    }
  }
  for (std::size_t t = 0; t < 12; ++t)
  {
    EXPECT_GT(seen[t], 0.0) << "outer triangle " << t;
  }
  for (std::size_t t = 12; t < nt; ++t)
  {
    EXPECT_EQ(seen[t], 0.0) << "inner triangle " << t;
  }
}

// Embree's depth image: the depth along Forward of a plane facing the
// camera, negated for the same plane turned around.
TEST(EmbreeDepth, SignedDepthOfAPlane)
{
  for (bool flip : { false, true })
  {
    Scene scene;
    const double a[3] = { -0.7, -0.7, 0.25 }, b[3] = { 0.7, -0.7, 0.25 }, c[3] = { 0.7, 0.7, 0.25 },
                 d[3] = { -0.7, 0.7, 0.25 };
    if (flip)
    {
      AddQuad(scene, a, d, c, b);
    }
    else
    {
      AddQuad(scene, a, b, c, d);
    }
    auto backend = Embree(scene, false);
    ASSERT_TRUE(backend);
    EXPECT_TRUE(backend->ProvidesDepth());
    for (Projection proj : { Projection::Perspective, Projection::Orthographic })
    {
      const double dir[3] = { 0, 0, 1 };
      const Camera cam = itao::MakeCamera(dir, 3.0, proj, 32);
      std::vector<uint32_t> image(32 * 32);
      std::vector<float> depth(32 * 32);
      std::string error;
      ASSERT_TRUE(backend->RenderWithDepth(cam, image.data(), depth.data(), error)) << error;
      std::size_t hits = 0;
      for (std::size_t p = 0; p < image.size(); ++p)
      {
        if (image[p])
        {
          ++hits;
          EXPECT_NEAR(depth[p], flip ? -2.75f : 2.75f, 1e-5f);
        }
      }
      EXPECT_GT(hits, 100u);
    }
  }
}

// The AVX-512 (512- and 256-bit vectors), AVX2 and SSE2 code paths give the
// same bits, for every projection, unit and cell mapping (on a CPU without
// AVX-512 or AVX2 some runs take the same path).
TEST(AnalyticAreaEstimator, VectorPathsAgreeBitForBit)
{
  const Scene scene = SphereOverFloor(0.7);
  const std::size_t nt = scene.GetNumberOfTriangles();
  const std::vector<uint32_t> pairs = Pairs(nt);
  auto backend = Embree(scene, false);
  ASSERT_TRUE(backend);
  std::printf("AVX2 %s, AVX-512 %s, 512-bit vectors %s by default\n",
    itao::UseAVX2() ? "available" : "not available",
    itao::UseAVX512() ? "available" : "not available", itao::UseWideVectors() ? "on" : "off");
  for (Projection proj : { Projection::Perspective, Projection::Orthographic })
  {
    for (bool solidAngle : { true, false })
    {
      for (bool identity : { true, false })
      {
        const auto cells = identity ? Identity(nt) : pairs;
        const std::size_t nc = identity ? nt : (nt + 1) / 2;
        const double dir[3] = { 0.2, -0.4, 0.9 };
        const Camera cam = itao::MakeCamera(dir, 3.0, proj, 80);
        std::vector<double> runs[WidestPath + 1];
        double totals[WidestPath + 1];
        for (int k = 0; k <= WidestPath; ++k)
        {
          VectorSetting setting(k);
          runs[k] = Analytic(*backend, scene, cells, nc, cam, solidAngle, false, true, &totals[k]);
        }
        for (int k = 1; k <= WidestPath; ++k)
        {
          EXPECT_EQ(runs[k], runs[0]) << "path " << k << " projection " << int(proj)
                                      << " solid angle " << solidAngle << " identity " << identity;
          EXPECT_EQ(totals[k], totals[0]);
        }
        EXPECT_GT(Sum(runs[0]), 0.0);
      }
    }
  }
}

// MarkBlocks: an image rendered only in the blocks it marks gives the same
// areas to the bit as the full image, on both vector paths, while most of the
// image's blocks are left out (the background around the silhouette).
TEST(AnalyticAreaEstimator, MarkedBlocksGiveTheFullImagesAreas)
{
  const Scene floorScene = SphereOverFloor(0.5);
  const Scene fine = Sphere(5, 0.6); // 20480 triangles, most under a pixel at 64^2
  std::vector<double> dirs;
  std::vector<uint32_t> unused;
  itao::MakeIcosphere(1, dirs, unused);
  for (const Scene* scene : { &floorScene, &fine })
  {
    const std::size_t nt = scene->GetNumberOfTriangles();
    auto backend = Embree(*scene, false);
    ASSERT_TRUE(backend);
    const int bs = backend->GetBlockSize();
    ASSERT_GT(bs, 0);
    for (std::size_t v = 0; v < dirs.size() / 3; v += 5)
    {
      const Projection proj = v % 2 ? Projection::Orthographic : Projection::Perspective;
      const int R = scene == &fine ? 64 : 90; // at most 8 samples per pixel
      const Camera cam = itao::MakeCamera(&dirs[3 * v], 3.0, proj, R);
      const std::size_t n = static_cast<std::size_t>(R) * R;
      std::vector<uint32_t> full(n), part(n);
      std::vector<float> dfull(n), dpart(n);
      std::string error;
      ASSERT_TRUE(backend->RenderWithDepth(cam, full.data(), dfull.data(), error)) << error;
      ForEachMappingAndPath(nt, [&](const std::vector<uint32_t>& cells, std::size_t nc) {
        AnalyticAreaEstimator estimator;
        estimator.Initialize(*scene, cells, nc, cam, v % 3 != 0, false);
        std::vector<uint8_t> blocks, again;
        std::vector<uint32_t> pixels;
        estimator.MarkBlocks(cam, bs, blocks, &pixels);
        estimator.MarkBlocks(cam, bs, again);
        EXPECT_EQ(blocks, again);
        ASSERT_EQ(pixels.size(), estimator.GetNumberOfSamples());
        const int perRow = (R + bs - 1) / bs;
        ASSERT_EQ(blocks.size(), static_cast<std::size_t>(perRow) * perRow);
        std::size_t set = 0;
        for (uint8_t m : blocks)
        {
          set += m != 0;
        }
        EXPECT_LT(set, scene == &fine ? blocks.size() / 2 : blocks.size());
        EXPECT_GT(set, 0u);
        ASSERT_TRUE(backend->RenderWithDepthAndJob(
          cam, part.data(), dpart.data(), nullptr, blocks.data(), error)) << error;
        std::vector<double> scratch(nc, 0.0);
        ViewHistogram hFull, hPart;
        estimator.Build(cam, full.data(), dfull.data(), scratch, hFull);
        estimator.Build(cam, part.data(), dpart.data(), scratch, hPart);
        EXPECT_EQ(hFull.Cells, hPart.Cells) << v;
        EXPECT_EQ(hFull.Areas, hPart.Areas) << v;
        EXPECT_EQ(hFull.Total, hPart.Total) << v;
        // With the marking's pixels Build does not project the samples
        // again: the same histogram and visibility bits to the bit.
        ViewHistogram hGiven;
        const std::size_t words = estimator.GetNumberOfVisibilityWords();
        std::vector<uint64_t> bitsFull(words), bitsGiven(words);
        estimator.Build(cam, full.data(), dfull.data(), scratch, hFull, bitsFull.data());
        estimator.Build(
          cam, part.data(), dpart.data(), scratch, hGiven, bitsGiven.data(), pixels.data());
        EXPECT_EQ(hFull.Cells, hGiven.Cells) << v;
        EXPECT_EQ(hFull.Areas, hGiven.Areas) << v;
        EXPECT_EQ(hFull.Total, hGiven.Total) << v;
        EXPECT_EQ(bitsFull, bitsGiven) << v;
        EXPECT_GT(hFull.Total, 0.0);
      });
    }
    // Block sizes that are not powers of two mark every block.
    const Camera cam = itao::MakeCamera(&dirs[0], 3.0, Projection::Perspective, 30);
    AnalyticAreaEstimator estimator;
    estimator.Initialize(*scene, Identity(nt), nt, cam, true, false);
    std::vector<uint8_t> blocks;
    std::vector<uint32_t> pixels(5, 7u);
    estimator.MarkBlocks(cam, 3, blocks, &pixels);
    EXPECT_EQ(blocks, std::vector<uint8_t>(100, 1));
    EXPECT_TRUE(pixels.empty()) << "no pixels where nothing was projected";
  }
  // More than eight samples per pixel (20480 triangles at 32^2 = 1024
  // pixels): every block, nothing projected.
  const Camera cam = itao::MakeCamera(&dirs[0], 3.0, Projection::Perspective, 32);
  AnalyticAreaEstimator estimator;
  estimator.Initialize(fine, Identity(fine.GetNumberOfTriangles()),
    fine.GetNumberOfTriangles(), cam, true, false);
  ASSERT_GT(estimator.GetNumberOfSamples(), 8u * 32 * 32);
  std::vector<uint8_t> blocks;
  std::vector<uint32_t> pixels(5, 7u);
  estimator.MarkBlocks(cam, 4, blocks, &pixels);
  EXPECT_EQ(blocks, std::vector<uint8_t>(64, 1));
  EXPECT_TRUE(pixels.empty());
}

// Rebuild from the visibility bits that Build kept gives Build's histogram
// to the bit, in every weighting, projection, culling and cell mapping, on
// both vector paths, with the depths from the backend or from the planes.
TEST(AnalyticAreaEstimator, RebuildFromBitsGivesBuildsHistogram)
{
  const Scene scene = SphereOverFloor(0.5);
  const std::size_t nt = scene.GetNumberOfTriangles();
  std::vector<double> dirs;
  std::vector<uint32_t> unused;
  itao::MakeIcosphere(1, dirs, unused);
  for (const bool cull : { false, true })
  {
    auto backend = Embree(scene, cull);
    ASSERT_TRUE(backend);
    for (std::size_t v = 0; v < dirs.size() / 3; v += 7)
    {
      const Projection proj = v % 2 ? Projection::Orthographic : Projection::Perspective;
      const Camera cam = itao::MakeCamera(&dirs[3 * v], 3.0, proj, 72);
      const std::size_t n = 72 * 72;
      std::vector<uint32_t> image(n);
      std::vector<float> depth(n);
      std::string error;
      ASSERT_TRUE(backend->RenderWithDepth(cam, image.data(), depth.data(), error)) << error;
      ForEachMappingAndPath(nt, [&](const std::vector<uint32_t>& cells, std::size_t nc) {
        for (const bool solidAngle : { true, false })
        {
          AnalyticAreaEstimator estimator;
          estimator.Initialize(scene, cells, nc, cam, solidAngle, cull);
          const std::size_t words = estimator.GetNumberOfVisibilityWords();
          ASSERT_EQ(words, (estimator.GetNumberOfSamples() + 63) / 64);
          std::vector<uint64_t> bits(words, 0xA5A5A5A5A5A5A5A5ull);
          std::vector<double> scratch(nc, 0.0);
          ViewHistogram built, rebuilt;
          estimator.Build(cam, image.data(), (v / 7) % 2 ? nullptr : depth.data(), scratch, built,
            bits.data());
          estimator.Rebuild(cam, bits.data(), scratch, rebuilt);
          EXPECT_EQ(built.Cells, rebuilt.Cells) << v;
          EXPECT_EQ(built.Areas, rebuilt.Areas) << v;
          EXPECT_EQ(built.Total, rebuilt.Total) << v;
          std::size_t set = 0;
          for (uint64_t w : bits)
          {
            set += static_cast<std::size_t>(__builtin_popcountll(w));
          }
          EXPECT_GT(set, 0u);
          EXPECT_LT(set, estimator.GetNumberOfSamples()); // the far side is hidden
          for (double x : scratch)
          {
            ASSERT_EQ(x, 0.0);
          }
        }
      });
    }
  }
}

/// View v of the directions `dirs` at 64^2 pixels (orthographic for odd v,
/// else perspective): its camera, and its id and depth images rendered by
/// `backend`; false (with a failure recorded) when the rendering fails.
bool RenderView64(itao::VisibilityBackend& backend, const std::vector<double>& dirs,
  std::size_t v, Camera& cam, std::vector<uint32_t>& image, std::vector<float>& depth)
{
  const Projection proj = v % 2 ? Projection::Orthographic : Projection::Perspective;
  const int R = 64;
  cam = itao::MakeCamera(&dirs[3 * v], 3.0, proj, R);
  image.assign(R * R, 0u);
  depth.assign(R * R, 0.0f);
  std::string error;
  const bool ok = backend.RenderWithDepth(cam, image.data(), depth.data(), error);
  EXPECT_TRUE(ok) << error;
  return ok;
}

// With one cell per triangle Build appends the singles' entries as the
// sample loop goes, chunk by chunk; with the same triangles as cells in
// another order it sums every sample into its cell instead. Both give the
// same area to every triangle, to the bit, and a total that is their sum,
// on every vector path, in both projections, with and without the marking's
// pixels, for a number of singles that ends inside a chunk and inside a
// group of eight.
TEST(AnalyticAreaEstimator, AppendedSinglesMatchTheSummedCells)
{
  Scene scene = Sphere(5, 0.6);
  scene.Triangles.resize(scene.Triangles.size() - 3 * 5); // 20475 triangles
  const double a[3] = { -0.9, -0.9, -0.75 }, b[3] = { 0.9, -0.9, -0.75 }, c[3] = { 0.9, 0.9, -0.75 },
               d[3] = { -0.9, 0.9, -0.75 };
  AddQuad(scene, a, b, c, d); // two triangles of several samples
  const std::size_t nt = scene.GetNumberOfTriangles();
  std::vector<uint32_t> reversed(nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    reversed[t] = static_cast<uint32_t>(nt - 1 - t);
  }
  auto backend = Embree(scene, false);
  ASSERT_TRUE(backend);
  std::vector<double> dirs;
  std::vector<uint32_t> unused;
  itao::MakeIcosphere(1, dirs, unused);
  std::size_t lastSeen = 0;
  for (std::size_t v = 0; v < dirs.size() / 3; v += 3)
  {
    Camera cam;
    std::vector<uint32_t> image;
    std::vector<float> depth;
    ASSERT_TRUE(RenderView64(*backend, dirs, v, cam, image, depth));
    for (const int widest : { 3, 2, 1, 0 })
    {
      VectorSetting setting(widest);
      AnalyticAreaEstimator identity, summed;
      identity.Initialize(scene, Identity(nt), nt, cam, true, false);
      summed.Initialize(scene, reversed, nt, cam, true, false);
      const std::size_t singles = identity.GetNumberOfSingles();
      ASSERT_EQ(singles, nt - 2);
      ASSERT_NE(singles % 256, 0u);
      ASSERT_NE(singles % 8, 0u);
      ASSERT_EQ(summed.GetNumberOfSingles(), 0u);
      std::vector<uint8_t> blocks;
      std::vector<uint32_t> pixels;
      identity.MarkBlocks(cam, backend->GetBlockSize(), blocks, &pixels);
      for (const bool given : { false, true })
      {
        std::vector<double> scratch(nt, 0.0);
        ViewHistogram h1, h2;
        identity.Build(cam, image.data(), depth.data(), scratch, h1, nullptr,
          given ? pixels.data() : nullptr);
        summed.Build(cam, image.data(), depth.data(), scratch, h2, nullptr,
          given ? pixels.data() : nullptr);
        const std::vector<double> dense1 = Dense(h1, nt), dense2 = Dense(h2, nt, reversed);
        const double sum1 = std::accumulate(h1.Areas.begin(), h1.Areas.end(), 0.0);
        ASSERT_EQ(h1.Cells.size(), h2.Cells.size()) << v;
        EXPECT_EQ(dense1, dense2) << "view " << v << " path " << widest << " given " << given;
        EXPECT_NEAR(h1.Total, sum1, 1e-12 * sum1) << v;
        EXPECT_NEAR(h1.Total, h2.Total, 1e-12 * sum1) << v;
        if (dense1[singles - 1] > 0.0)
        {
          ++lastSeen;
        }
      }
    }
  }
  // the last single (the tail of its chunk's last group of eight) was in
  // some of the views
  EXPECT_GT(lastSeen, 0u);
}

// Where the one-sample triangles are 0, 1, 2, ... the sample loop does not
// read their triangle indices (SequentialSamples). Two triangles of several
// samples moved to the front, or into the second chunk, end that run there:
// every triangle still gets the area it gets with them last, to the bit, on
// every vector path, with and without the marking's pixels.
TEST(AnalyticAreaEstimator, TrianglesInAnyOrderGetTheSameAreas)
{
  Scene last = Sphere(5, 0.6);
  const double a[3] = { -0.9, -0.9, -0.75 }, b[3] = { 0.9, -0.9, -0.75 }, c[3] = { 0.9, 0.9, -0.75 },
               d[3] = { -0.9, 0.9, -0.75 };
  AddQuad(last, a, b, c, d); // two triangles of several samples, last
  const std::size_t nt = last.GetNumberOfTriangles();
  auto backend = Embree(last, false);
  ASSERT_TRUE(backend);
  std::vector<double> dirs;
  std::vector<uint32_t> unused;
  itao::MakeIcosphere(1, dirs, unused);
  for (const std::size_t at : { std::size_t(0), std::size_t(300) })
  {
    // the same triangles with the quad's two at `at`: triangle k of `moved`
    // is triangle original[k] of `last`
    Scene moved = last;
    std::vector<uint32_t> original(nt);
    for (std::size_t k = 0, from = 0; k < nt; ++k)
    {
      original[k] = static_cast<uint32_t>(
        k >= at && k < at + 2 ? nt - 2 + (k - at) : from++);
      std::copy_n(&last.Triangles[3 * original[k]], 3, &moved.Triangles[3 * k]);
    }
    for (std::size_t v = 0; v < dirs.size() / 3; v += 7)
    {
      Camera cam;
      std::vector<uint32_t> image, imageMoved;
      std::vector<float> depth;
      ASSERT_TRUE(RenderView64(*backend, dirs, v, cam, image, depth));
      // the ids of `moved`'s triangles in the same image
      std::vector<uint32_t> idOf(nt);
      for (std::size_t k = 0; k < nt; ++k)
      {
        idOf[original[k]] = static_cast<uint32_t>(k);
      }
      imageMoved = image;
      for (uint32_t& id : imageMoved)
      {
        id = id == 0 ? 0 : idOf[id - 1] + 1;
      }
      for (const int widest : { 3, 2, 1, 0 })
      {
        VectorSetting setting(widest);
        AnalyticAreaEstimator inOrder, reordered;
        inOrder.Initialize(last, Identity(nt), nt, cam, true, false);
        reordered.Initialize(moved, Identity(nt), nt, cam, true, false);
        ASSERT_EQ(inOrder.GetNumberOfSingles(), nt - 2);
        ASSERT_EQ(reordered.GetNumberOfSingles(), nt - 2);
        std::vector<uint8_t> blocks, blocksMoved;
        std::vector<uint32_t> pixels, pixelsMoved;
        inOrder.MarkBlocks(cam, backend->GetBlockSize(), blocks, &pixels);
        reordered.MarkBlocks(cam, backend->GetBlockSize(), blocksMoved, &pixelsMoved);
        for (const bool given : { false, true })
        {
          std::vector<double> scratch(nt, 0.0);
          ViewHistogram h1, h2;
          inOrder.Build(cam, image.data(), depth.data(), scratch, h1, nullptr,
            given ? pixels.data() : nullptr);
          reordered.Build(cam, imageMoved.data(), depth.data(), scratch, h2, nullptr,
            given ? pixelsMoved.data() : nullptr);
          const std::vector<double> dense1 = Dense(h1, nt), dense2 = Dense(h2, nt, original);
          ASSERT_EQ(h1.Cells.size(), h2.Cells.size()) << v;
          EXPECT_GT(h1.Cells.size(), 100u) << v;
          EXPECT_EQ(dense1, dense2) << "at " << at << " view " << v << " path " << widest
                                    << " given " << given;
          EXPECT_NEAR(h1.Total, h2.Total, 1e-12 * h1.Total) << v;
        }
      }
    }
  }
}

// The singles' bits (Build's `singles`) give back the histogram's first
// entries to the bit (ExpandSingles), and their sum of area x weight
// (DotSingles) to rounding, in every weighting, projection and culling, on
// both vector paths, with and without the marking's pixels; with cells that
// are not the triangles there are no singles.
TEST(AnalyticAreaEstimator, SingleBitsGiveBuildsFirstEntries)
{
  const Scene floorScene = SphereOverFloor(0.5); // sphere triangles: singles at 64^2
  const Scene fine = Sphere(5, 0.6);
  std::vector<double> dirs;
  std::vector<uint32_t> unused;
  itao::MakeIcosphere(1, dirs, unused);
  for (const Scene* scene : { &floorScene, &fine })
  for (const bool cull : { false, true })
  {
    const std::size_t nt = scene->GetNumberOfTriangles();
    auto backend = Embree(*scene, cull);
    ASSERT_TRUE(backend);
    for (std::size_t v = 0; v < dirs.size() / 3; v += 6)
    {
      Camera cam;
      std::vector<uint32_t> image;
      std::vector<float> depth;
      ASSERT_TRUE(RenderView64(*backend, dirs, v, cam, image, depth));
      ForEachMappingAndPath(nt, [&](const std::vector<uint32_t>& cells, std::size_t nc) {
        const bool identity = nc == nt;
        AnalyticAreaEstimator estimator;
        estimator.Initialize(*scene, cells, nc, cam, v % 3 != 0, cull);
        const std::size_t singles = estimator.GetNumberOfSingles();
        if (!identity)
        {
          EXPECT_EQ(singles, 0u);
          EXPECT_EQ(estimator.GetNumberOfSingleWords(), 0u);
          return;
        }
        ASSERT_GT(singles, nt / 2);
        ASSERT_LT(singles, estimator.GetNumberOfSamples() + 1);
        std::vector<uint8_t> blocks;
        std::vector<uint32_t> pixels;
        estimator.MarkBlocks(cam, backend->GetBlockSize(), blocks, &pixels);
        std::vector<double> scratch(nc, 0.0);
        for (const bool given : { false, true })
        {
          const std::size_t words = estimator.GetNumberOfSingleWords();
          ASSERT_EQ(words, (singles + 63) / 64);
          std::vector<uint64_t> bits(words, 0xA5A5A5A5A5A5A5A5ull);
          ViewHistogram h;
          estimator.Build(cam, image.data(), depth.data(), scratch, h, nullptr,
            given ? pixels.data() : nullptr, bits.data());
          std::size_t k = 0;
          for (uint64_t w : bits)
          {
            k += static_cast<std::size_t>(__builtin_popcountll(w));
          }
          ASSERT_GT(k, 0u);
          ASSERT_LE(k, h.Cells.size());
          if (singles % 64)
          {
            EXPECT_EQ(bits.back() >> (singles % 64), 0u) << "no bits past the singles";
          }
          // The first k entries are the singles of the set bits, in order;
          // the others are triangles of several samples.
          std::vector<uint32_t> cellsBack(k + 1, 0u);
          std::vector<double> areasBack(k + 1, -1.0);
          ASSERT_EQ(estimator.ExpandSingles(cam, bits.data(), cellsBack.data(), areasBack.data()), k);
          for (std::size_t e = 0; e < k; ++e)
          {
            ASSERT_EQ(cellsBack[e], h.Cells[e]) << e;
            ASSERT_EQ(areasBack[e], h.Areas[e]) << e;
            ASSERT_GT(h.Areas[e], 0.0);
          }
          EXPECT_EQ(areasBack[k], -1.0) << "nothing written past the singles";
          std::vector<bool> isSingle(nt, false);
          for (std::size_t s = 0; s < singles; ++s)
          {
            isSingle[estimator.GetSingleCell(s)] = true;
          }
          for (std::size_t e = k; e < h.Cells.size(); ++e)
          {
            ASSERT_FALSE(isSingle[h.Cells[e]]) << e;
          }
          // The dot product against arbitrary weights of the cells.
          std::vector<double> perCell(nc), perSingle;
          for (std::size_t o = 0; o < nc; ++o)
          {
            perCell[o] = std::sin(0.37 * static_cast<double>(o)) - 0.2;
          }
          estimator.GatherSingles(perCell.data(), perSingle);
          ASSERT_EQ(perSingle.size(), singles);
          double expected = 0.0, scale = 0.0;
          for (std::size_t e = 0; e < k; ++e)
          {
            expected += h.Areas[e] * perCell[h.Cells[e]];
            scale += std::fabs(h.Areas[e] * perCell[h.Cells[e]]);
          }
          EXPECT_NEAR(
            estimator.DotSingles(cam, bits.data(), perSingle.data()), expected, 1e-13 * scale);
        }
      });
    }
  }
}

} // namespace

// DotSinglesBatch over several views (perspective and orthographic, in
// every weighting, with and without culling) gives each view's DotSingles
// to the bit, and the sum over Build's entries to rounding; a batch of none
// writes nothing.
TEST(AnalyticAreaEstimator, BatchedDotsAreEachViewsDot)
{
  const Scene scene = Sphere(5, 0.6); // 20480 triangles: singles in many chunks
  std::vector<double> dirs;
  std::vector<uint32_t> unused;
  itao::MakeIcosphere(1, dirs, unused);
  const std::size_t nt = scene.GetNumberOfTriangles();
  std::vector<double> perCell(nt), perSingle;
  for (std::size_t o = 0; o < nt; ++o)
  {
    perCell[o] = std::cos(0.61 * static_cast<double>(o)) - 0.3;
  }
  for (const bool cull : { false, true })
  for (const bool solidAngle : { false, true })
  {
    auto backend = Embree(scene, cull);
    ASSERT_TRUE(backend);
    const int R = 64;
    AnalyticAreaEstimator estimator;
    estimator.Initialize(scene, Identity(nt), nt,
      itao::MakeCamera(&dirs[0], 3.0, Projection::Perspective, R), solidAngle, cull);
    ASSERT_GT(estimator.GetNumberOfSingles(), 2048u) << "several chunks of singles";
    estimator.GatherSingles(perCell.data(), perSingle);
    std::vector<Camera> cams;
    std::vector<std::vector<uint64_t>> bits;
    std::vector<double> expected, scale;
    for (std::size_t v = 0; v < dirs.size() / 3; v += 5)
    {
      const Projection proj = v % 2 ? Projection::Orthographic : Projection::Perspective;
      cams.push_back(itao::MakeCamera(&dirs[3 * v], 3.0, proj, R));
      std::vector<uint32_t> image(R * R);
      std::vector<float> depth(R * R);
      std::string error;
      ASSERT_TRUE(backend->RenderWithDepth(cams.back(), image.data(), depth.data(), error))
        << error;
      std::vector<double> scratch(nt, 0.0);
      ViewHistogram h;
      bits.emplace_back(estimator.GetNumberOfSingleWords(), 0);
      estimator.Build(
        cams.back(), image.data(), depth.data(), scratch, h, nullptr, nullptr, bits.back().data());
      std::size_t k = 0;
      for (uint64_t w : bits.back())
      {
        k += static_cast<std::size_t>(__builtin_popcountll(w));
      }
      ASSERT_GT(k, 0u);
      double sum = 0.0, abs = 0.0;
      for (std::size_t e = 0; e < k; ++e)
      {
        sum += h.Areas[e] * perCell[h.Cells[e]];
        abs += std::fabs(h.Areas[e] * perCell[h.Cells[e]]);
      }
      expected.push_back(sum);
      scale.push_back(abs);
    }
    const std::size_t n = cams.size();
    ASSERT_GE(n, 8u);
    std::vector<const uint64_t*> pointers;
    for (const auto& b : bits)
    {
      pointers.push_back(b.data());
    }
    std::vector<double> dots(n + 1, -7.0);
    estimator.DotSinglesBatch(n, cams.data(), pointers.data(), perSingle.data(), dots.data());
    for (std::size_t k = 0; k < n; ++k)
    {
      EXPECT_EQ(dots[k], estimator.DotSingles(cams[k], pointers[k], perSingle.data())) << k;
      EXPECT_NEAR(dots[k], expected[k], 1e-13 * scale[k]) << k;
    }
    EXPECT_EQ(dots[n], -7.0) << "nothing written past the batch";
    // A batch of the last three views alone: the same dots.
    std::vector<double> tail(3, 0.0);
    estimator.DotSinglesBatch(3, cams.data() + n - 3, pointers.data() + n - 3, perSingle.data(),
      tail.data());
    for (std::size_t k = 0; k < 3; ++k)
    {
      EXPECT_EQ(tail[k], dots[n - 3 + k]) << k;
    }
    estimator.DotSinglesBatch(0, nullptr, nullptr, perSingle.data(), nullptr);
  }
}

namespace
{
/// `scene` with every triangle turned over (inside out).
Scene Reversed(Scene scene)
{
  for (std::size_t t = 0; t < scene.GetNumberOfTriangles(); ++t)
  {
    std::swap(scene.Triangles[3 * t + 1], scene.Triangles[3 * t + 2]);
  }
  return scene;
}

/// `a` and `b` as one scene.
Scene Joined(const Scene& a, const Scene& b)
{
  Scene s = a;
  const uint32_t base = static_cast<uint32_t>(a.GetNumberOfPoints());
  s.Points.insert(s.Points.end(), b.Points.begin(), b.Points.end());
  for (uint32_t i : b.Triangles)
  {
    s.Triangles.push_back(base + i);
  }
  return s;
}
} // namespace

namespace
{
/// A perspective view of a scene (its ids and depths from a backend) and
/// two estimators of it: one that skips blocks of samples (the default) and
/// one that computes every sample (SetChunkCulling(false)).
struct SkippingCase
{
  Camera Cam;
  std::vector<uint32_t> Image;
  std::vector<float> Depth;
  AnalyticAreaEstimator Skipping, Computing;

  bool Make(itao::VisibilityBackend& backend, const Scene& scene, const double* dir,
    int resolution)
  {
    this->Cam = itao::MakeCamera(dir, 3.0, Projection::Perspective, resolution);
    const std::size_t n = static_cast<std::size_t>(resolution) * resolution;
    this->Image.assign(n, 0u);
    this->Depth.assign(n, 0.0f);
    std::string error;
    if (!backend.RenderWithDepth(this->Cam, this->Image.data(), this->Depth.data(), error))
    {
      ADD_FAILURE() << error;
      return false;
    }
    const std::size_t nt = scene.GetNumberOfTriangles();
    this->Skipping.Initialize(scene, Identity(nt), nt, this->Cam, true, false);
    this->Computing.Initialize(scene, Identity(nt), nt, this->Cam, true, false);
    this->Computing.SetChunkCulling(false);
    return true;
  }

  /// Both estimators' Build with `depths` (null: the planes'), expected to
  /// give the same cells, areas, total and bits; the skipping one's
  /// histogram and bits.
  ViewHistogram Compare(const float* depths, std::vector<uint64_t>& bits, std::size_t v)
  {
    const std::size_t words = this->Skipping.GetNumberOfVisibilityWords();
    bits.assign(words, ~0ull);
    std::vector<uint64_t> allBits(words, 0ull);
    std::vector<double> scratch(this->Skipping.GetNumberOfSamples() + 1, 0.0);
    ViewHistogram skipped, computed;
    this->Skipping.Build(this->Cam, this->Image.data(), depths, scratch, skipped, bits.data());
    this->Computing.Build(this->Cam, this->Image.data(), depths, scratch, computed, allBits.data());
    EXPECT_EQ(skipped.Cells, computed.Cells) << v;
    EXPECT_EQ(skipped.Areas, computed.Areas) << v;
    EXPECT_EQ(skipped.Total, computed.Total) << v;
    EXPECT_EQ(bits, allBits) << v;
    return skipped;
  }
};

/// N . (a - eye) of triangle t (> 0: it faces away from the eye).
double Facing(const Scene& scene, uint32_t t, const double eye[3])
{
  double normal[3], facing = 0.0;
  scene.TriangleCross(t, normal);
  for (int k = 0; k < 3; ++k)
  {
    facing += normal[k] * (scene.Points[3 * scene.Triangles[3 * t] + k] - eye[k]);
  }
  return facing;
}

/// |a|^2 of the first corner a of triangle t.
double CornerRadius2(const Scene& scene, uint32_t t)
{
  const float* a = &scene.Points[3 * scene.Triangles[3 * t]];
  return double(a[0]) * a[0] + double(a[1]) * a[1] + double(a[2]) * a[2];
}
} // namespace

// On a closed, outward-oriented surface (a sphere with a hidden sphere
// inside) the perspective views beyond the near plane cull back faces: no
// entry faces away from the eye. Skipping the blocks of samples that face
// away changes no area, bit or total (against computing every sample), and
// skips about half the blocks. Orthographic views, views whose near plane
// cuts the surface, open and inside-out surfaces are not culled.
TEST(AnalyticAreaEstimator, ClosedSurfacesCullBackFacesExactly)
{
  const Scene outer = Sphere(6, 0.8); // 81920 triangles
  const Scene scene = Joined(outer, Sphere(3, 0.3)); // and 1280
  const std::size_t nt = scene.GetNumberOfTriangles();
  const auto cells = Identity(nt);
  auto backend = Embree(scene, false);
  ASSERT_TRUE(backend);
  std::vector<double> dirs;
  std::vector<uint32_t> unused;
  itao::MakeIcosphere(1, dirs, unused);
  for (std::size_t v = 0; v < dirs.size() / 3; v += 5)
  {
    // 64 pixels: one sample per small triangle (singles); 384: several
    // per triangle of the inner sphere
    const int resolution = v % 2 ? 64 : 384;
    SkippingCase c;
    ASSERT_TRUE(c.Make(*backend, scene, &dirs[3 * v], resolution));
    const Camera& cam = c.Cam;
    AnalyticAreaEstimator& skipping = c.Skipping;
    ASSERT_TRUE(skipping.IsClosedOutward());
    ASSERT_TRUE(skipping.CullsView(cam));
    const std::size_t blocks = skipping.GetNumberOfSampleBlocks();
    const std::size_t live = skipping.CountLiveBlocks(cam);
    EXPECT_GT(live, blocks / 4) << v;
    EXPECT_LT(live, 3 * blocks / 4) << v;
    EXPECT_EQ(c.Computing.CountLiveBlocks(cam), blocks);

    std::vector<uint64_t> bits;
    const ViewHistogram skipped = c.Compare(c.Depth.data(), bits, v);
    std::vector<double> scratch(nt, 0.0);
    ViewHistogram rebuilt;
    skipping.Rebuild(cam, bits.data(), scratch, rebuilt);
    EXPECT_EQ(rebuilt.Areas, skipped.Areas) << v;
    EXPECT_EQ(rebuilt.Total, skipped.Total) << v;
    ASSERT_FALSE(skipped.Cells.empty());
    for (uint32_t t : skipped.Cells)
    {
      ASSERT_LT(Facing(scene, t, cam.Eye), 0.0) << "triangle " << t << " faces away, view " << v;
      ASSERT_LT(t, outer.GetNumberOfTriangles()) << "the inner sphere is hidden";
    }

    Camera ortho = itao::MakeCamera(&dirs[3 * v], 3.0, Projection::Orthographic, resolution);
    EXPECT_FALSE(skipping.CullsView(ortho));
    Camera close = cam;
    close.Near = 2.5; // the sphere reaches 2.2 from the eye
    EXPECT_FALSE(skipping.CullsView(close));
    EXPECT_EQ(skipping.CountLiveBlocks(close), blocks);
  }
  const Camera cam = itao::MakeCamera(&dirs[0], 3.0, Projection::Perspective, 64);
  AnalyticAreaEstimator insideOut;
  insideOut.Initialize(Reversed(scene), cells, nt, cam, true, false);
  EXPECT_FALSE(insideOut.IsClosedOutward());
  EXPECT_FALSE(insideOut.CullsView(cam));
  Scene open = scene;
  open.Triangles.resize(3 * (nt - 1)); // one triangle less: a hole
  AnalyticAreaEstimator holed;
  holed.Initialize(open, Identity(nt - 1), nt - 1, cam, true, false);
  EXPECT_FALSE(holed.IsClosedOutward());
  EXPECT_FALSE(holed.CullsView(cam));
  EXPECT_EQ(holed.CountLiveBlocks(cam), holed.GetNumberOfSampleBlocks());
}

namespace
{
/// `scene` without the triangles whose centroid lies above z = `cut`: a hole.
Scene Holed(const Scene& scene, double cut)
{
  Scene s;
  s.Points = scene.Points;
  for (std::size_t t = 0; t < scene.GetNumberOfTriangles(); ++t)
  {
    double z = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      z += scene.Points[3 * scene.Triangles[3 * t + k] + 2] / 3.0;
    }
    if (z <= cut)
    {
      s.Triangles.insert(s.Triangles.end(), &scene.Triangles[3 * t], &scene.Triangles[3 * t + 3]);
    }
  }
  return s;
}

/// The triangles of `scene` in cells of a grid of side `side`, cell after
/// cell: consecutive triangles lie together, as the engine orders them.
Scene Gridded(const Scene& scene, double side)
{
  const std::size_t nt = scene.GetNumberOfTriangles();
  std::vector<std::pair<long, uint32_t>> keys(nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    long key = 0;
    for (int k = 0; k < 3; ++k)
    {
      double c = 0.0;
      for (int v = 0; v < 3; ++v)
      {
        c += scene.Points[3 * scene.Triangles[3 * t + v] + k] / 3.0;
      }
      key = 1000 * key + static_cast<long>(std::floor(c / side)) + 500;
    }
    keys[t] = { key, static_cast<uint32_t>(t) };
  }
  std::sort(keys.begin(), keys.end());
  Scene s;
  s.Points = scene.Points;
  for (const auto& k : keys)
  {
    s.Triangles.insert(
      s.Triangles.end(), &scene.Triangles[3 * k.second], &scene.Triangles[3 * k.second + 3]);
  }
  return s;
}
} // namespace

// On an open surface (a sphere with a hole, a smaller sphere inside, seen
// through the hole in some views) no view culls back faces, but Build skips
// the blocks of samples that the view's image and depths prove hidden:
// behind nearer surfaces, or facing away behind front faces. That changes no
// area, bit or total against computing every sample, with the backend's
// depths and with the depths of the planes (the GL backends'), and skips
// more than a tenth of the blocks.
TEST(AnalyticAreaEstimator, HiddenBlocksAreSkippedExactly)
{
  const Scene scene = Gridded(Joined(Holed(Sphere(6, 0.8), 0.55), Sphere(4, 0.35)), 0.05);
  const std::size_t nt = scene.GetNumberOfTriangles();
  auto backend = Embree(scene, false);
  ASSERT_TRUE(backend);
  std::vector<double> dirs;
  std::vector<uint32_t> unused;
  itao::MakeIcosphere(1, dirs, unused);
  std::size_t backFacing = 0, inner = 0, liveBlocks = 0, allBlocks = 0;
  for (std::size_t v = 0; v < dirs.size() / 3; v += 3)
  {
    // 4.6 and 18 samples per pixel (HideBlocks needs 2)
    const int resolution = v % 2 ? 64 : 128;
    SkippingCase c;
    ASSERT_TRUE(c.Make(*backend, scene, &dirs[3 * v], resolution));
    const Camera& cam = c.Cam;
    AnalyticAreaEstimator& skipping = c.Skipping;
    ASSERT_FALSE(skipping.IsClosedOutward());
    ASSERT_FALSE(skipping.CullsView(cam));
    const std::size_t blocks = skipping.GetNumberOfSampleBlocks();
    EXPECT_EQ(skipping.CountLiveBlocks(cam), blocks) << "no image, nothing hidden";
    EXPECT_EQ(c.Computing.CountLiveBlocks(cam, c.Image.data(), c.Depth.data()), blocks);
    for (const float* depths : { static_cast<const float*>(c.Depth.data()), (const float*)nullptr })
    {
      const std::size_t live = skipping.CountLiveBlocks(cam, c.Image.data(), depths);
      EXPECT_GT(live, blocks / 3) << v;
      EXPECT_LE(live, blocks) << v;
      liveBlocks += live;
      allBlocks += blocks;
      std::vector<uint64_t> bits;
      const ViewHistogram skipped = c.Compare(depths, bits, v);
      ASSERT_FALSE(skipped.Cells.empty());
      for (uint32_t t : skipped.Cells)
      {
        backFacing += Facing(scene, t, cam.Eye) > 0.0;
        inner += CornerRadius2(scene, t) < 0.25;
      }
    }
  }
  EXPECT_LT(liveBlocks, 9 * allBlocks / 10) << "a tenth of the blocks or more are hidden";
  EXPECT_GT(backFacing, 100u) << "the inside is seen through the hole";
  EXPECT_GT(inner, 100u) << "and so is the inner sphere";
}

// A speck smaller than a pixel beside the edge of a nearer wall, in the same
// tile of pixels as the wall, falls on the background: visible (a front face
// on the background is the rim), though it lies behind every surface that
// its tile shows.
TEST(AnalyticAreaEstimator, BlocksOnTheBackgroundAreNotHidden)
{
  Scene wall;
  const int n = 40;
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < n; ++j)
    {
      const double x0 = -1.0 + 1.1 * i / n, x1 = -1.0 + 1.1 * (i + 1) / n;
      const double y0 = -1.0 + 2.0 * j / n, y1 = -1.0 + 2.0 * (j + 1) / n;
      const double a[3] = { x0, y0, 0.0 }, b[3] = { x1, y0, 0.0 }, c[3] = { x1, y1, 0.0 },
                   d[3] = { x0, y1, 0.0 };
      AddQuad(wall, a, b, c, d);
    }
  }
  Scene speck; // a flat square of 8 x 8 quads, 0.001 wide, facing the eye
  for (int i = 0; i < 8; ++i)
  {
    for (int j = 0; j < 8; ++j)
    {
      const double x0 = 0.2 + 0.000125 * i, x1 = x0 + 0.000125, y0 = 0.000125 * j,
                   y1 = y0 + 0.000125;
      const double a[3] = { x0, y0, -0.5 }, b[3] = { x1, y0, -0.5 }, c[3] = { x1, y1, -0.5 },
                   d[3] = { x0, y1, -0.5 };
      AddQuad(speck, a, b, c, d);
    }
  }
  const Scene scene = Gridded(Joined(wall, speck), 0.05);
  const std::size_t nt = scene.GetNumberOfTriangles();
  auto backend = Embree(scene, false);
  ASSERT_TRUE(backend);
  const double up[3] = { 0.0, 0.0, 1.0 };
  // 3.25 samples per pixel (HideBlocks needs 2)
  const Camera cam = itao::MakeCamera(up, 3.0, Projection::Perspective, 32);
  std::vector<uint32_t> image(32 * 32);
  std::vector<float> depth(image.size());
  std::string error;
  ASSERT_TRUE(backend->RenderWithDepth(cam, image.data(), depth.data(), error)) << error;
  const std::size_t onWall = 2 * n * n;
  ASSERT_TRUE(std::all_of(image.begin(), image.end(), [&](uint32_t q) { return q <= onWall; }))
    << "the speck covers no pixel's centre";
  ASSERT_TRUE(std::any_of(image.begin(), image.end(), [&](uint32_t q) { return q > 0; }));
  AnalyticAreaEstimator skipping, computing;
  skipping.Initialize(scene, Identity(nt), nt, cam, true, false);
  computing.Initialize(scene, Identity(nt), nt, cam, true, false);
  computing.SetChunkCulling(false);
  std::vector<double> scratch(nt, 0.0);
  ViewHistogram skipped, computed;
  skipping.Build(cam, image.data(), depth.data(), scratch, skipped);
  computing.Build(cam, image.data(), depth.data(), scratch, computed);
  EXPECT_EQ(skipped.Cells, computed.Cells);
  EXPECT_EQ(skipped.Areas, computed.Areas);
  std::size_t speckSeen = 0;
  for (uint32_t t : computed.Cells)
  {
    speckSeen += scene.Points[3 * scene.Triangles[3 * t] + 2] < -0.25f;
  }
  EXPECT_EQ(speckSeen, 128u) << "the speck faces the eye, beside the wall";
}
