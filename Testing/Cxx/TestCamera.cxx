// Camera, icosphere and pixel-weight conventions (itaoTypes.h).
#include "itaoTypes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <string>

namespace
{
double Dot(const double* a, const double* b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
}

TEST(Icosphere, SizesAndUnitLength)
{
  for (int level = 0; level <= 5; ++level)
  {
    std::vector<double> p;
    std::vector<uint32_t> t;
    itao::MakeIcosphere(level, p, t);
    EXPECT_EQ(p.size() / 3, itao::IcosphereSize(level));
    // Euler: V - E + F = 2 with E = 3F/2.
    EXPECT_EQ(t.size() / 3, 2 * (p.size() / 3) - 4);
    for (std::size_t i = 0; i < p.size(); i += 3)
    {
      EXPECT_NEAR(Dot(&p[i], &p[i]), 1.0, 1e-12);
    }
  }
  EXPECT_EQ(itao::IcosphereSize(3), 642u);
}

TEST(Icosphere, TrianglesFaceOutwards)
{
  std::vector<double> p;
  std::vector<uint32_t> t;
  itao::MakeIcosphere(2, p, t);
  for (std::size_t i = 0; i < t.size(); i += 3)
  {
    const double* a = &p[3 * t[i]];
    const double* b = &p[3 * t[i + 1]];
    const double* c = &p[3 * t[i + 2]];
    const double e1[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
    const double e2[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
    const double n[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
      e1[0] * e2[1] - e1[1] * e2[0] };
    EXPECT_GT(Dot(n, a), 0.0);
  }
}

TEST(Camera, OrthonormalFrameAndTangentFrustum)
{
  const double dirs[3][3] = { { 0, 0, 1 }, { 1, 2, 3 }, { 0, 0, -5 } };
  for (const auto& d : dirs)
  {
    const itao::Camera cam = itao::MakeCamera(d, 3.0, itao::Projection::Perspective, 64);
    EXPECT_NEAR(Dot(cam.Forward, cam.Forward), 1.0, 1e-12);
    EXPECT_NEAR(Dot(cam.Right, cam.Up), 0.0, 1e-12);
    EXPECT_NEAR(Dot(cam.Right, cam.Forward), 0.0, 1e-12);
    EXPECT_NEAR(Dot(cam.Eye, cam.Eye), 9.0, 1e-12);
    // Right x Up = -Forward (right-handed, OpenGL eye space).
    const double c[3] = { cam.Right[1] * cam.Up[2] - cam.Right[2] * cam.Up[1],
      cam.Right[2] * cam.Up[0] - cam.Right[0] * cam.Up[2],
      cam.Right[0] * cam.Up[1] - cam.Right[1] * cam.Up[0] };
    EXPECT_NEAR(Dot(c, cam.Forward), -1.0, 1e-12);
    // The frustum is tangent to the unit sphere: tan(half) = 1/sqrt(d^2 - 1).
    EXPECT_NEAR(cam.HalfExtent, 1.0 / std::sqrt(8.0), 1e-12);
    EXPECT_LT(cam.Near, 2.0);
    EXPECT_GT(cam.Far, 4.0);
  }
}

TEST(Camera, PixelSolidAnglesSumToTheFrustum)
{
  const double d[3] = { 0, 1, 0 };
  const itao::Camera cam = itao::MakeCamera(d, 3.0, itao::Projection::Perspective, 128);
  const auto w = itao::PixelWeights(cam, true);
  const double sum = std::accumulate(w.begin(), w.end(), 0.0);
  // Solid angle of a square pyramid with half-side h at distance 1: 4 asin(h^2 / (1 + h^2)).
  const double h = cam.HalfExtent;
  EXPECT_NEAR(sum, 4.0 * std::asin(h * h / (1.0 + h * h)), 1e-12);
  // Corner pixels subtend less than centre ones.
  EXPECT_LT(w[0], w[64 * 128 + 64]);
  const auto ones = itao::PixelWeights(cam, false);
  EXPECT_EQ(std::accumulate(ones.begin(), ones.end(), 0.0), 128.0 * 128.0);
}

// ValidateScene: whole triples, point indices in range, the prefix on every message.
TEST(Scene, Validation)
{
  itao::Scene s;
  s.Points = { 0, 0, 0, 1, 0, 0, 0, 1, 0 };
  s.Triangles = { 0, 1, 2 };
  std::string error;
  EXPECT_TRUE(itao::ValidateScene(s, "X: ", error)) << error;
  EXPECT_TRUE(error.empty());
  EXPECT_TRUE(itao::ValidateScene(itao::Scene(), "X: ", error)) << error;

  s.Triangles = { 0, 1, 3 };
  EXPECT_FALSE(itao::ValidateScene(s, "X: ", error));
  EXPECT_EQ(error, "X: triangle point index 3 out of range (3 points)");

  s.Triangles = { 0, 1 };
  EXPECT_FALSE(itao::ValidateScene(s, "X: ", error));
  EXPECT_EQ(error, "X: the scene's point or triangle array length is not a multiple of 3");

  s.Triangles = { 0, 1, 2 };
  s.Points.pop_back();
  EXPECT_FALSE(itao::ValidateScene(s, "Y: ", error));
  EXPECT_EQ(error, "Y: the scene's point or triangle array length is not a multiple of 3");

  // Points need not be finite.
  s.Points = { 0, 0, 0, 1, 0, 0, 0, std::nanf(""), 0 };
  EXPECT_TRUE(itao::ValidateScene(s, "X: ", error)) << error;
}
