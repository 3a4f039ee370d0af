// SPDX-License-Identifier: BSD-3-Clause
// Tests of the Embree visibility backend against analytic pixel counts and a
// double-precision reference ray caster.
#include "itaoEmbreeScene.h"
#include "itaoVisibility.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace
{
using itao::Camera;
using itao::Projection;
using itao::Scene;

std::unique_ptr<itao::VisibilityBackend> MakeBackend(int threads, const Scene& scene, bool cull)
{
  std::string error;
  auto backend = itao::CreateEmbreeBackend(threads, error);
  EXPECT_TRUE(backend) << error;
  if (backend)
  {
    EXPECT_STREQ(backend->GetName(), "Embree");
    EXPECT_TRUE(backend->SetScene(scene, cull, error)) << error;
  }
  return backend;
}

std::vector<uint32_t> Render(itao::VisibilityBackend& backend, const Camera& cam)
{
  std::vector<uint32_t> image(static_cast<std::size_t>(cam.Resolution) * cam.Resolution, 0xDEADBEEF);
  std::string error;
  EXPECT_TRUE(backend.Render(cam, image.data(), error)) << error;
  return image;
}

/// A camera on +Z looking at the origin (Right = +X, Up = +Y).
Camera FrontCamera(Projection proj, double halfExtent, int resolution)
{
  Camera cam;
  cam.Eye[0] = 0;
  cam.Eye[1] = 0;
  cam.Eye[2] = 3;
  cam.Near = 1;
  cam.Far = 5;
  cam.HalfExtent = halfExtent;
  cam.Proj = proj;
  cam.Resolution = resolution;
  return cam;
}

void AddPoint(Scene& s, double x, double y, double z)
{
  s.Points.push_back(static_cast<float>(x));
  s.Points.push_back(static_cast<float>(y));
  s.Points.push_back(static_cast<float>(z));
}

/// An axis-aligned square in the plane z, two triangles, counter-clockwise
/// seen from +Z unless `clockwise`.
void AddSquare(Scene& s, double half, double z, bool clockwise = false)
{
  const uint32_t p = static_cast<uint32_t>(s.GetNumberOfPoints());
  AddPoint(s, -half, -half, z);
  AddPoint(s, half, -half, z);
  AddPoint(s, half, half, z);
  AddPoint(s, -half, half, z);
  const uint32_t ccw[6] = { p, p + 1, p + 2, p, p + 2, p + 3 };
  const uint32_t cw[6] = { p, p + 2, p + 1, p, p + 3, p + 2 };
  s.Triangles.insert(s.Triangles.end(), clockwise ? cw : ccw, (clockwise ? cw : ccw) + 6);
}

std::map<uint32_t, std::size_t> Histogram(const std::vector<uint32_t>& image)
{
  std::map<uint32_t, std::size_t> h;
  for (const uint32_t v : image)
  {
    ++h[v];
  }
  return h;
}

/// NDC coordinate of pixel centre i, as in itaoTypes.h.
double Ndc(int i, int R)
{
  return 2.0 * (i + 0.5) / R - 1.0;
}

/**
 * Double-precision reference: the id pixel (i, j) must have, or
 * `Ambiguous` when the ray passes within a tolerance of an edge or of the
 * near/far planes of a triangle that could matter.
 */
constexpr uint32_t Ambiguous = std::numeric_limits<uint32_t>::max();

uint32_t ReferencePixel(const Scene& s, bool cull, const Camera& cam, int i, int j)
{
  const double x = Ndc(i, cam.Resolution), y = Ndc(j, cam.Resolution);
  double o[3], d[3];
  for (int k = 0; k < 3; ++k)
  {
    const double off = x * cam.HalfExtent * cam.Right[k] + y * cam.HalfExtent * cam.Up[k];
    const bool ortho = cam.Proj == Projection::Orthographic;
    o[k] = ortho ? cam.Eye[k] + off : cam.Eye[k];
    d[k] = ortho ? cam.Forward[k] : cam.Forward[k] + off;
  }
  const double eps = 1e-6;
  double bestT = std::numeric_limits<double>::infinity();
  uint32_t best = 0;
  bool ambiguousCloser = false;
  std::vector<double> ambiguousT;
  for (std::size_t t = 0; t < s.GetNumberOfTriangles(); ++t)
  {
    double v[3][3];
    for (int c = 0; c < 3; ++c)
    {
      for (int k = 0; k < 3; ++k)
      {
        v[c][k] = s.Points[3 * s.Triangles[3 * t + c] + k];
      }
    }
    double e1[3], e2[3], n[3];
    for (int k = 0; k < 3; ++k)
    {
      e1[k] = v[1][k] - v[0][k];
      e2[k] = v[2][k] - v[0][k];
    }
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    const double nd = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
    if (nd == 0.0 || (cull && nd > 0.0))
    {
      continue;
    }
    // Barycentrics by signed volumes; scale-free tolerance.
    double w[3];
    for (int c = 0; c < 3; ++c)
    {
      const double* a = v[(c + 1) % 3];
      const double* b = v[(c + 2) % 3];
      double oa[3], ob[3];
      for (int k = 0; k < 3; ++k)
      {
        oa[k] = a[k] - o[k];
        ob[k] = b[k] - o[k];
      }
      // (oa x ob) . d
      w[c] = (oa[1] * ob[2] - oa[2] * ob[1]) * d[0] + (oa[2] * ob[0] - oa[0] * ob[2]) * d[1] +
        (oa[0] * ob[1] - oa[1] * ob[0]) * d[2];
      w[c] /= nd;
    }
    double p0[3];
    for (int k = 0; k < 3; ++k)
    {
      p0[k] = v[0][k] - o[k];
    }
    const double tHit = (n[0] * p0[0] + n[1] * p0[1] + n[2] * p0[2]) / nd;
    const double minW = std::min({ w[0], w[1], w[2] });
    if (minW < -eps)
    {
      continue;
    }
    const bool nearEdge = minW < eps;
    const bool nearPlanes = std::fabs(tHit - cam.Near) < 1e-6 || std::fabs(tHit - cam.Far) < 1e-6;
    if (tHit < cam.Near - 1e-6 || tHit > cam.Far + 1e-6)
    {
      continue;
    }
    if (nearEdge || nearPlanes)
    {
      ambiguousT.push_back(tHit);
      continue;
    }
    if (tHit < bestT)
    {
      bestT = tHit;
      best = static_cast<uint32_t>(t + 1);
    }
  }
  for (const double t : ambiguousT)
  {
    ambiguousCloser = ambiguousCloser || t <= bestT + 1e-6;
  }
  return ambiguousCloser ? Ambiguous : best;
}

/// Compares an image with the reference; returns the number of ambiguous
/// pixels and reports every mismatch.
std::size_t ExpectMatchesReference(
  const std::vector<uint32_t>& image, const Scene& s, bool cull, const Camera& cam)
{
  std::size_t ambiguous = 0, mismatches = 0;
  const int R = cam.Resolution;
  for (int j = 0; j < R; ++j)
  {
    for (int i = 0; i < R; ++i)
    {
      const uint32_t expected = ReferencePixel(s, cull, cam, i, j);
      const uint32_t got = image[static_cast<std::size_t>(j) * R + i];
      if (expected == Ambiguous)
      {
        ++ambiguous;
        EXPECT_LE(got, s.GetNumberOfTriangles()) << "pixel " << i << "," << j;
        continue;
      }
      if (got != expected && ++mismatches <= 10)
      {
        ADD_FAILURE() << "pixel (" << i << ", " << j << "): got " << got << ", expected "
                      << expected;
      }
    }
  }
  EXPECT_EQ(mismatches, 0u);
  return ambiguous;
}

/// A non-convex closed mesh (a bumpy torus) inside the unit sphere.
Scene BumpyTorus(int nu, int nv)
{
  Scene s;
  const double pi = 3.14159265358979323846;
  for (int a = 0; a < nu; ++a)
  {
    for (int b = 0; b < nv; ++b)
    {
      const double u = 2 * pi * a / nu, v = 2 * pi * b / nv;
      const double r = 0.28 * (1 + 0.15 * std::sin(7 * u) * std::sin(5 * v));
      AddPoint(s, (0.68 + r * std::cos(v)) * std::cos(u), (0.68 + r * std::cos(v)) * std::sin(u),
        r * std::sin(v));
    }
  }
  for (int a = 0; a < nu; ++a)
  {
    for (int b = 0; b < nv; ++b)
    {
      const uint32_t p00 = a * nv + b, p10 = ((a + 1) % nu) * nv + b;
      const uint32_t p01 = a * nv + (b + 1) % nv, p11 = ((a + 1) % nu) * nv + (b + 1) % nv;
      const uint32_t t[6] = { p00, p10, p11, p00, p11, p01 };
      s.Triangles.insert(s.Triangles.end(), t, t + 6);
    }
  }
  return s;
}

Scene UnitIcosphere(int level)
{
  Scene s;
  std::vector<double> p;
  itao::MakeIcosphere(level, p, s.Triangles);
  s.Points.assign(p.begin(), p.end());
  return s;
}

} // namespace

// 1a. One triangle facing the camera: pixel count against the projected area,
// ids exactly 1, and every unambiguous pixel right.
TEST(EmbreeBackend, SingleTriangleArea)
{
  Scene s;
  AddPoint(s, -0.5, -0.5, 0);
  AddPoint(s, 0.5, -0.5, 0);
  AddPoint(s, -0.5, 0.5, 0);
  s.Triangles = { 0, 1, 2 };
  auto backend = MakeBackend(2, s, true);
  ASSERT_TRUE(backend);
  const int R = 256;
  // HalfExtent 1/3 at depth 3: NDC = world x, y in the plane z = 0.
  const Camera cam = FrontCamera(Projection::Perspective, 1.0 / 3.0, R);
  const auto image = Render(*backend, cam);
  const auto h = Histogram(image);
  ASSERT_EQ(h.size(), 2u);
  const double pixelSide = 2.0 / R;
  const double expected = 0.5 / (pixelSide * pixelSide); // R^2 / 8
  const double boundary = (2.0 + std::sqrt(2.0)) / pixelSide;
  EXPECT_NEAR(static_cast<double>(h.at(1)), expected, boundary);
  EXPECT_EQ(h.at(0), static_cast<std::size_t>(R) * R - h.at(1));
  ExpectMatchesReference(image, s, true, cam);
}

// 1b. A unit square of two triangles whose diagonal runs exactly through
// pixel centres: no pixel of the square is lost (watertight), counts exact.
TEST(EmbreeBackend, SquareTwoTrianglesWatertight)
{
  Scene s;
  AddSquare(s, 0.5, 0.0);
  auto backend = MakeBackend(1, s, false);
  ASSERT_TRUE(backend);
  const int R = 256;
  const Camera cam = FrontCamera(Projection::Perspective, 1.0 / 3.0, R);
  const auto image = Render(*backend, cam);
  const auto h = Histogram(image);
  // Pixel centres with |x|, |y| < 0.5: i in [R/4, 3R/4), n = R/2 per side.
  const std::size_t n = R / 2;
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h.at(1) + h.at(2), n * n);
  EXPECT_EQ(h.at(0), static_cast<std::size_t>(R) * R - n * n);
  // n centres lie on the diagonal; each triangle has the (n^2 - n) / 2 below
  // or above it and a share of those.
  for (const uint32_t id : { 1u, 2u })
  {
    EXPECT_GE(h.at(id), (n * n - n) / 2);
    EXPECT_LE(h.at(id), (n * n + n) / 2);
  }
  // Triangle 0 is (-,-) (+,-) (+,+): below the diagonal (y < x).
  for (int j = 0; j < R; ++j)
  {
    for (int i = 0; i < R; ++i)
    {
      const uint32_t v = image[static_cast<std::size_t>(j) * R + i];
      if (v != 0 && i != j)
      {
        ASSERT_EQ(v, j < i ? 1u : 2u) << i << "," << j;
      }
    }
  }
  ExpectMatchesReference(image, s, false, cam);
}

// Robust (watertight) traversal: a closed convex mesh seen with culling has
// no pin holes, i.e. no background pixel whose four neighbours all hit it.
// (Embree's default, non-robust intersector leaves about 50 here.)
TEST(EmbreeBackend, ClosedMeshHasNoPinHoles)
{
  const Scene s = UnitIcosphere(6);
  auto backend = MakeBackend(0, s, true);
  ASSERT_TRUE(backend);
  std::vector<double> dirs;
  std::vector<uint32_t> unused;
  itao::MakeIcosphere(1, dirs, unused);
  const int R = 512;
  std::size_t holes = 0;
  for (std::size_t v = 0; v < dirs.size(); v += 3)
  {
    for (const auto proj : { Projection::Perspective, Projection::Orthographic })
    {
      const auto image =
        Render(*backend, itao::MakeCamera(&dirs[v], 2.0 + 0.37 * (v % 7), proj, R));
      for (int j = 1; j < R - 1; ++j)
      {
        for (int i = 1; i < R - 1; ++i)
        {
          const std::size_t p = static_cast<std::size_t>(j) * R + i;
          holes += image[p] == 0 && image[p - 1] && image[p + 1] && image[p - R] && image[p + R];
        }
      }
    }
  }
  EXPECT_EQ(holes, 0u);
}

// 2. Occlusion: of two parallel squares along the view axis only the nearer
// one appears where they overlap.
TEST(EmbreeBackend, Occlusion)
{
  Scene s;
  AddSquare(s, 0.8, -0.5); // far, ids 1, 2
  AddSquare(s, 0.4, 0.5);  // near, ids 3, 4
  auto backend = MakeBackend(2, s, false);
  ASSERT_TRUE(backend);
  const int R = 200;
  const Camera cam = FrontCamera(Projection::Perspective, 0.4, R);
  const auto image = Render(*backend, cam);
  std::size_t nearCount = 0, farCount = 0;
  for (int j = 0; j < R; ++j)
  {
    for (int i = 0; i < R; ++i)
    {
      // World position of the ray in each plane: NDC * HalfExtent * depth.
      const double x = Ndc(i, R) * 0.4, y = Ndc(j, R) * 0.4;
      const bool inNear = std::fabs(x * 2.5) < 0.4 && std::fabs(y * 2.5) < 0.4;
      const bool inFar = std::fabs(x * 3.5) < 0.8 && std::fabs(y * 3.5) < 0.8;
      const uint32_t v = image[static_cast<std::size_t>(j) * R + i];
      if (inNear)
      {
        ASSERT_TRUE(v == 3 || v == 4) << i << "," << j << ": " << v;
        ++nearCount;
      }
      else if (inFar)
      {
        ASSERT_TRUE(v == 1 || v == 2) << i << "," << j << ": " << v;
        ++farCount;
      }
      else
      {
        ASSERT_EQ(v, 0u) << i << "," << j;
      }
    }
  }
  EXPECT_GT(nearCount, 0u);
  EXPECT_GT(farCount, 0u);
  ExpectMatchesReference(image, s, false, cam);
}

// 3. Back-face culling: a square wound clockwise as seen from the camera
// vanishes with culling (the square behind shows through) and hides the
// square behind without.
TEST(EmbreeBackend, BackFaceCulling)
{
  Scene s;
  AddSquare(s, 0.8, -0.5);      // behind, front-facing, ids 1, 2
  AddSquare(s, 0.4, 0.5, true); // in front, back-facing, ids 3, 4
  const int R = 160;
  const Camera cam = FrontCamera(Projection::Perspective, 0.4, R);
  for (const bool cull : { true, false })
  {
    auto backend = MakeBackend(2, s, cull);
    ASSERT_TRUE(backend);
    const auto image = Render(*backend, cam);
    const auto h = Histogram(image);
    const std::size_t back = (h.count(3) ? h.at(3) : 0) + (h.count(4) ? h.at(4) : 0);
    const std::size_t behind = (h.count(1) ? h.at(1) : 0) + (h.count(2) ? h.at(2) : 0);
    if (cull)
    {
      EXPECT_EQ(back, 0u);
    }
    else
    {
      EXPECT_GT(back, 0u);
    }
    // Culling reveals the surface behind: every pixel of the far square.
    const Camera& c = cam;
    std::size_t expectedBehind = 0;
    for (int j = 0; j < R; ++j)
    {
      for (int i = 0; i < R; ++i)
      {
        const double x = Ndc(i, R) * c.HalfExtent, y = Ndc(j, R) * c.HalfExtent;
        const bool inFar = std::fabs(x * 3.5) < 0.8 && std::fabs(y * 3.5) < 0.8;
        const bool inNear = std::fabs(x * 2.5) < 0.4 && std::fabs(y * 2.5) < 0.4;
        expectedBehind += inFar && (cull || !inNear);
      }
    }
    EXPECT_EQ(behind, expectedBehind) << "cull " << cull;
    ExpectMatchesReference(image, s, cull, cam);
  }
}

// Seen from the other side the same square is front-facing.
TEST(EmbreeBackend, BackFaceCullingFromBehind)
{
  Scene s;
  AddSquare(s, 0.4, 0.0); // counter-clockwise from +Z, clockwise from -Z
  auto backend = MakeBackend(1, s, true);
  ASSERT_TRUE(backend);
  const double dirs[2][3] = { { 0, 0, 1 }, { 0, 0, -1 } };
  const auto front = Render(*backend, itao::MakeCamera(dirs[0], 3, Projection::Perspective, 64));
  const auto back = Render(*backend, itao::MakeCamera(dirs[1], 3, Projection::Perspective, 64));
  EXPECT_GT(Histogram(front).size(), 1u);
  EXPECT_EQ(Histogram(back).size(), 1u);
}

// 4. Orthographic: a square of half-size s covers s / HalfExtent * R / 2
// pixels per half-side.
TEST(EmbreeBackend, OrthographicSquare)
{
  const int R = 256;
  for (const double half : { 0.5, 0.3 })
  {
    Scene s;
    AddSquare(s, half, 0.0);
    auto backend = MakeBackend(2, s, true);
    ASSERT_TRUE(backend);
    const double H = 0.8;
    const Camera cam = FrontCamera(Projection::Orthographic, H, R);
    const auto image = Render(*backend, cam);
    std::size_t n = 0; // pixel centres per side inside the square
    for (int i = 0; i < R; ++i)
    {
      n += std::fabs(Ndc(i, R) * H) < half;
    }
    EXPECT_NEAR(static_cast<double>(n), 2.0 * half / H * R / 2, 1.0);
    const auto h = Histogram(image);
    EXPECT_EQ(h.at(1) + h.at(2), n * n) << half;
    EXPECT_EQ(h.at(0), static_cast<std::size_t>(R) * R - n * n);
    ExpectMatchesReference(image, s, true, cam);
  }
}

// 5. Row 0 is the bottom row, column 0 the left column.
TEST(EmbreeBackend, RowAndColumnConvention)
{
  Scene up, right;
  AddPoint(up, -0.3, 0.1, 0);
  AddPoint(up, 0.3, 0.1, 0);
  AddPoint(up, 0.0, 0.6, 0);
  up.Triangles = { 0, 1, 2 };
  AddPoint(right, 0.1, -0.3, 0);
  AddPoint(right, 0.6, 0.0, 0);
  AddPoint(right, 0.1, 0.3, 0);
  right.Triangles = { 0, 1, 2 };
  const int R = 64;
  const double dir[3] = { 0, 0, 1 };
  const Camera cam = itao::MakeCamera(dir, 3, Projection::Perspective, R);
  for (const bool isUp : { true, false })
  {
    auto backend = MakeBackend(1, isUp ? up : right, true);
    ASSERT_TRUE(backend);
    const auto image = Render(*backend, cam);
    std::size_t count = 0;
    for (int j = 0; j < R; ++j)
    {
      for (int i = 0; i < R; ++i)
      {
        if (image[static_cast<std::size_t>(j) * R + i] != 0)
        {
          ++count;
          EXPECT_GE(isUp ? j : i, R / 2) << i << "," << j;
        }
      }
    }
    EXPECT_GT(count, 20u);
  }
  // Seen from +X (MakeCamera: Right = +Y, Up = +Z), a triangle at z > 0 is in
  // the upper rows.
  Scene high;
  AddPoint(high, 0, -0.3, 0.1);
  AddPoint(high, 0, 0.3, 0.1);
  AddPoint(high, 0, 0.0, 0.6);
  high.Triangles = { 0, 1, 2 };
  auto backend = MakeBackend(1, high, false);
  ASSERT_TRUE(backend);
  const double side[3] = { 1, 0, 0 };
  const auto image = Render(*backend, itao::MakeCamera(side, 3, Projection::Perspective, R));
  std::size_t count = 0;
  for (int j = 0; j < R; ++j)
  {
    for (int i = 0; i < R; ++i)
    {
      if (image[static_cast<std::size_t>(j) * R + i] != 0)
      {
        ++count;
        EXPECT_GE(j, R / 2);
      }
    }
  }
  EXPECT_GT(count, 20u);
}

// The unit sphere touches the image circle: the skipped rays outside the
// projected bounding sphere lose nothing, at any resolution (partial packets
// and tiles included), in both projections.
TEST(EmbreeBackend, SphereSilhouetteMatchesReference)
{
  const Scene s = UnitIcosphere(2);
  auto backend = MakeBackend(2, s, true);
  ASSERT_TRUE(backend);
  const double dirs[3][3] = { { 1, 2, 3 }, { 0, 0, -1 }, { -0.3, 1, 0.1 } };
  for (const int R : { 37, 64 })
  {
    for (const auto proj : { Projection::Perspective, Projection::Orthographic })
    {
      for (const auto& dir : dirs)
      {
        const Camera cam = itao::MakeCamera(dir, 2.5, proj, R);
        const auto image = Render(*backend, cam);
        ExpectMatchesReference(image, s, true, cam);
        // Outside the inscribed circle of the image nothing is seen.
        for (int j = 0; j < R; ++j)
        {
          for (int i = 0; i < R; ++i)
          {
            const double x = Ndc(i, R), y = Ndc(j, R);
            if (x * x + y * y > 1.0 + 1e-3)
            {
              ASSERT_EQ(image[static_cast<std::size_t>(j) * R + i], 0u);
            }
          }
        }
      }
    }
  }
}

// A non-convex mesh with self-occlusion, with and without culling, from an
// eye inside the bounding sphere too (no skipping there).
TEST(EmbreeBackend, TorusMatchesReference)
{
  const Scene s = BumpyTorus(24, 12);
  const double dir[3] = { 0.4, -0.2, 1 };
  for (const bool cull : { true, false })
  {
    auto backend = MakeBackend(2, s, cull);
    ASSERT_TRUE(backend);
    Camera cam = itao::MakeCamera(dir, 3, Projection::Perspective, 48);
    const std::size_t ambiguous = ExpectMatchesReference(Render(*backend, cam), s, cull, cam);
    EXPECT_LT(ambiguous, 48u * 48u / 10);
    // Eye at the centre of the torus hole, looking along +X.
    cam.Eye[0] = cam.Eye[1] = cam.Eye[2] = 0;
    const double f[3] = { 1, 0, 0 }, r[3] = { 0, 1, 0 }, u[3] = { 0, 0, 1 };
    std::copy(f, f + 3, cam.Forward);
    std::copy(r, r + 3, cam.Right);
    std::copy(u, u + 3, cam.Up);
    cam.Near = 0.01;
    cam.Far = 3;
    cam.HalfExtent = 1.5;
    ExpectMatchesReference(Render(*backend, cam), s, cull, cam);
  }
}

// Near and far clip by depth along Forward (t of the un-normalised direction).
TEST(EmbreeBackend, NearFarClipByDepth)
{
  Scene s;
  AddSquare(s, 0.3, 0.5);  // depth 2.5, ids 1, 2
  AddSquare(s, 0.6, -0.5); // depth 3.5, ids 3, 4
  auto backend = MakeBackend(1, s, false);
  ASSERT_TRUE(backend);
  Camera cam = FrontCamera(Projection::Perspective, 0.5, 64);
  cam.Near = 2.6; // clips the near square everywhere, even at the corners
  auto h = Histogram(Render(*backend, cam));
  EXPECT_EQ(h.count(1) + h.count(2), 0u);
  EXPECT_GT(h[3] + h[4], 0u);
  cam.Near = 1;
  cam.Far = 3.4; // clips the far square
  h = Histogram(Render(*backend, cam));
  EXPECT_EQ(h.count(3) + h.count(4), 0u);
  EXPECT_GT(h[1] + h[2], 0u);
}

// 6. One and two threads give identical images.
TEST(EmbreeBackend, ThreadsGiveIdenticalImages)
{
  const Scene s = BumpyTorus(120, 60);
  std::vector<double> dirs;
  std::vector<uint32_t> unused;
  itao::MakeIcosphere(1, dirs, unused);
  for (const bool cull : { true, false })
  {
    auto one = MakeBackend(1, s, cull);
    auto two = MakeBackend(2, s, cull);
    auto all = MakeBackend(0, s, cull);
    ASSERT_TRUE(one && two && all);
    for (std::size_t v = 0; v < dirs.size(); v += 3)
    {
      const auto proj = (v / 3) % 2 ? Projection::Orthographic : Projection::Perspective;
      const Camera cam = itao::MakeCamera(&dirs[v], 2.5, proj, 150);
      const auto a = Render(*one, cam);
      EXPECT_EQ(a, Render(*two, cam));
      EXPECT_EQ(a, Render(*all, cam));
      EXPECT_GT(Histogram(a).size(), 100u);
    }
  }
}

// 7. Two backend objects rendering concurrently in two threads give the
// images of a sequential run.
TEST(EmbreeBackend, ConcurrentBackends)
{
  const Scene s1 = BumpyTorus(100, 50);
  const Scene s2 = UnitIcosphere(4);
  std::vector<double> dirs;
  std::vector<uint32_t> unused;
  itao::MakeIcosphere(1, dirs, unused);
  const int R = 128;
  auto renderAll = [&](const Scene& s, bool cull, std::vector<std::vector<uint32_t>>& out) {
    std::string error;
    auto backend = itao::CreateEmbreeBackend(2, error);
    if (!backend || !backend->SetScene(s, cull, error))
    {
      return;
    }
    for (std::size_t v = 0; v < dirs.size(); v += 3)
    {
      const Camera cam = itao::MakeCamera(&dirs[v], 3, Projection::Perspective, R);
      std::vector<uint32_t> image(R * R);
      if (!backend->Render(cam, image.data(), error))
      {
        return;
      }
      out.push_back(std::move(image));
    }
  };
  std::vector<std::vector<uint32_t>> seq1, seq2, par1, par2;
  renderAll(s1, true, seq1);
  renderAll(s2, false, seq2);
  std::thread t1([&]() { renderAll(s1, true, par1); });
  std::thread t2([&]() { renderAll(s2, false, par2); });
  t1.join();
  t2.join();
  ASSERT_EQ(seq1.size(), dirs.size() / 3);
  ASSERT_EQ(seq2.size(), dirs.size() / 3);
  EXPECT_EQ(seq1, par1);
  EXPECT_EQ(seq2, par2);
}

// 8. RenderWithDepthAndJob: the images of RenderWithDepth, the job run once
// per call on one of the backend's threads in the caller's floating-point
// mode (not the tracing threads' flush-to-zero), its exception rethrown after
// the image is complete, and run too when the rendering fails.
TEST(EmbreeBackend, RenderWithJob)
{
  const Scene s = BumpyTorus(80, 40);
  std::vector<double> dirs;
  std::vector<uint32_t> unused;
  itao::MakeIcosphere(1, dirs, unused);
  for (const int threads : { 1, 2, 3 })
  {
    auto backend = MakeBackend(threads, s, false);
    ASSERT_TRUE(backend);
    EXPECT_TRUE(backend->SharesThreads());
    for (std::size_t v = 0; v < dirs.size(); v += 9)
    {
      const Camera cam = itao::MakeCamera(&dirs[v], 2.5, Projection::Perspective, 96);
      const std::size_t n = 96 * 96;
      std::vector<uint32_t> a(n), b(n, 7u);
      std::vector<float> da(n), db(n);
      std::string error;
      ASSERT_TRUE(backend->RenderWithDepth(cam, a.data(), da.data(), error)) << error;
      int runs = 0;
      float tiny = 0.0f;
      const std::function<void()> job = [&]() {
        ++runs;
        volatile float x = 1e-30f;
        tiny = x * 1e-10f; // a denormal: flushed to 0 under flush-to-zero
      };
      ASSERT_TRUE(backend->RenderWithDepthAndJob(cam, b.data(), db.data(), job, nullptr, error)) << error;
      EXPECT_EQ(runs, 1);
      EXPECT_GT(tiny, 0.0f) << "the job ran with flush-to-zero";
      EXPECT_EQ(a, b);
      for (std::size_t p = 0; p < n; ++p)
      {
        if (a[p])
        {
          ASSERT_EQ(da[p], db[p]) << p;
        }
      }
      // An exception from the job reaches the caller, after a complete image.
      std::fill(b.begin(), b.end(), 7u);
      const std::function<void()> throwing = []() { throw std::runtime_error("job failed"); };
      EXPECT_THROW(backend->RenderWithDepthAndJob(cam, b.data(), nullptr, throwing, nullptr, error),
        std::runtime_error);
      EXPECT_EQ(a, b);
    }
    // A failing render still runs the job, and reports the failure.
    Camera bad = itao::MakeCamera(&dirs[0], 2.5, Projection::Perspective, 16);
    bad.HalfExtent = 0.0;
    std::vector<uint32_t> image(16 * 16);
    int runs = 0;
    std::string error;
    EXPECT_FALSE(backend->RenderWithDepthAndJob(
      bad, image.data(), nullptr, [&]() { ++runs; }, nullptr, error));
    EXPECT_EQ(runs, 1);
    EXPECT_FALSE(error.empty());
  }
}

// 9. A block mask: the blocks that are set match the full image (ids and
// depths), the others are background; any block size other than 4 is wrong.
TEST(EmbreeBackend, RenderBlocks)
{
  const Scene s = BumpyTorus(80, 40);
  auto backend = MakeBackend(2, s, false);
  ASSERT_TRUE(backend);
  ASSERT_EQ(backend->GetBlockSize(), 4);
  std::vector<double> dirs;
  std::vector<uint32_t> unused;
  itao::MakeIcosphere(1, dirs, unused);
  for (const int R : { 64, 90 }) // 90: the last block column and row are partial
  {
    const int perRow = (R + 3) / 4;
    const Camera cam = itao::MakeCamera(&dirs[6], 2.5, Projection::Perspective, R);
    const std::size_t n = static_cast<std::size_t>(R) * R;
    std::vector<uint32_t> full(n), part(n, 7u);
    std::vector<float> dfull(n), dpart(n);
    std::string error;
    ASSERT_TRUE(backend->RenderWithDepth(cam, full.data(), dfull.data(), error)) << error;
    std::vector<uint8_t> blocks(static_cast<std::size_t>(perRow) * perRow);
    for (std::size_t b = 0; b < blocks.size(); ++b)
    {
      blocks[b] = (b * 7919) % 3 == 0;
    }
    ASSERT_TRUE(backend->RenderWithDepthAndJob(
      cam, part.data(), dpart.data(), nullptr, blocks.data(), error)) << error;
    std::size_t kept = 0, dropped = 0;
    for (int j = 0; j < R; ++j)
    {
      for (int i = 0; i < R; ++i)
      {
        const std::size_t p = static_cast<std::size_t>(j) * R + i;
        if (blocks[(j / 4) * perRow + i / 4])
        {
          ASSERT_EQ(part[p], full[p]) << i << " " << j;
          if (full[p])
          {
            ASSERT_EQ(dpart[p], dfull[p]);
          }
          kept += full[p] != 0;
        }
        else
        {
          ASSERT_EQ(part[p], 0u) << i << " " << j;
          dropped += full[p] != 0;
        }
      }
    }
    EXPECT_GT(kept, 100u);
    EXPECT_GT(dropped, 100u);
  }
}

// Re-uploading a scene replaces the old one; an empty scene is background.
TEST(EmbreeBackend, SceneReplacementAndEmptyScene)
{
  Scene a, b;
  AddSquare(a, 0.5, 0.0);
  AddSquare(b, 0.5, 0.0);
  AddSquare(b, 0.2, 0.5);
  auto backend = MakeBackend(2, b, false);
  ASSERT_TRUE(backend);
  const Camera cam = FrontCamera(Projection::Perspective, 0.5, 32);
  EXPECT_GT(Histogram(Render(*backend, cam)).count(3), 0u);
  std::string error;
  ASSERT_TRUE(backend->SetScene(a, false, error)) << error;
  EXPECT_EQ(Histogram(Render(*backend, cam)).count(3), 0u);
  ASSERT_TRUE(backend->SetScene(Scene(), false, error)) << error;
  const auto h = Histogram(Render(*backend, cam));
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h.begin()->first, 0u);
}

// EmbreeScene: a device and a scene built from a Scene, replaced by the next
// Build, none after a failed one; messages carry the prefix.
TEST(EmbreeScene, BuildReplaceAndFail)
{
  itao::EmbreeScene embree("T: ");
  std::string error;
  Scene square;
  AddSquare(square, 0.5, 0.0);
  EXPECT_FALSE(embree.Build(square, nullptr, error));
  EXPECT_EQ(error, "T: no device");
  ASSERT_TRUE(embree.CreateDevice(error)) << error;
  ASSERT_TRUE(embree.Build(square, nullptr, error)) << error;
  EXPECT_NE(embree.GetScene(), nullptr);
  ASSERT_TRUE(embree.Build(Scene(), nullptr, error)) << error;
  EXPECT_NE(embree.GetScene(), nullptr);

  Scene bad = square;
  bad.Triangles.back() = 99;
  error.clear();
  EXPECT_FALSE(embree.Build(bad, nullptr, error));
  EXPECT_EQ(embree.GetScene(), nullptr);
  EXPECT_EQ(error.rfind("T: triangle point index 99 out of range", 0), 0u) << error;
  ASSERT_TRUE(embree.Build(square, nullptr, error)) << error;
  embree.ReleaseScene();
  EXPECT_EQ(embree.GetScene(), nullptr);
}

TEST(EmbreeBackend, Errors)
{
  std::string error;
  auto backend = itao::CreateEmbreeBackend(1, error);
  ASSERT_TRUE(backend) << error;
  std::vector<uint32_t> image(16);
  Camera cam;
  cam.Resolution = 4;
  error.clear();
  EXPECT_FALSE(backend->Render(cam, image.data(), error));
  EXPECT_FALSE(error.empty());

  Scene bad;
  AddPoint(bad, 0, 0, 0);
  bad.Triangles = { 0, 0, 1 };
  error.clear();
  EXPECT_FALSE(backend->SetScene(bad, false, error));
  EXPECT_NE(error.find("out of range"), std::string::npos) << error;
  bad.Triangles = { 0, 0 };
  error.clear();
  EXPECT_FALSE(backend->SetScene(bad, false, error));
  EXPECT_FALSE(error.empty());

  Scene good;
  AddSquare(good, 0.5, 0);
  ASSERT_TRUE(backend->SetScene(good, false, error)) << error;
  cam.Resolution = 0;
  error.clear();
  EXPECT_FALSE(backend->Render(cam, image.data(), error));
  EXPECT_FALSE(error.empty());
  cam.Resolution = 4;
  EXPECT_FALSE(backend->Render(cam, nullptr, error));

  error.clear();
  EXPECT_FALSE(itao::CreateEmbreeBackend(-1, error));
  EXPECT_FALSE(error.empty());
}
