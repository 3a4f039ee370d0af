// The OSMesa visibility backend (itaoVisibility.h): id images against
// analytic areas and a double-precision reference ray caster that follows the
// pixel/ray conventions of itaoTypes.h.
#include "itaoCullingCheck.h"
#include "itaoVisibility.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <thread>

namespace
{
using itao::Camera;
using itao::Projection;
using itao::Scene;

std::vector<uint32_t> Render(itao::VisibilityBackend& backend, const Camera& cam)
{
  std::vector<uint32_t> image(static_cast<std::size_t>(cam.Resolution) * cam.Resolution, 0xdeadbeef);
  std::string error;
  EXPECT_TRUE(backend.Render(cam, image.data(), error)) << error;
  return image;
}

std::unique_ptr<itao::VisibilityBackend> MakeBackend(const Scene& scene, bool cull)
{
  std::string error;
  auto backend = itao::CreateOSMesaBackend(error);
  EXPECT_TRUE(backend) << error;
  if (backend)
  {
    EXPECT_STREQ(backend->GetName(), "OSMesa");
    EXPECT_TRUE(backend->SetScene(scene, cull, error)) << error;
  }
  return backend;
}

/// Appends the triangle (a, b, c) as its own three points.
void AddTriangle(Scene& scene, const double a[3], const double b[3], const double c[3])
{
  const uint32_t base = static_cast<uint32_t>(scene.GetNumberOfPoints());
  for (const double* p : { a, b, c })
  {
    scene.Points.insert(scene.Points.end(),
      { static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]) });
  }
  scene.Triangles.insert(scene.Triangles.end(), { base, base + 1, base + 2 });
}

/// Square [-s, s]^2 in the plane z, counter-clockwise seen from +z (two
/// triangles split along the (-s,-s)-(s,s) diagonal), or clockwise.
void AddSquare(Scene& scene, double s, double z, bool ccw = true)
{
  const double p0[3] = { -s, -s, z }, p1[3] = { s, -s, z }, p2[3] = { s, s, z },
               p3[3] = { -s, s, z };
  if (ccw)
  {
    AddTriangle(scene, p0, p1, p2);
    AddTriangle(scene, p0, p2, p3);
  }
  else
  {
    AddTriangle(scene, p0, p2, p1);
    AddTriangle(scene, p0, p3, p2);
  }
}

Scene Icosphere(int level, double radius, const double centre[3])
{
  std::vector<double> p;
  Scene scene;
  itao::MakeIcosphere(level, p, scene.Triangles);
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    scene.Points.push_back(static_cast<float>(radius * p[i] + centre[i % 3]));
  }
  return scene;
}

/// Camera on +z at distance 3 looking at the origin (the default Camera).
Camera FrontCamera(int resolution, Projection proj = Projection::Perspective, double half = 1.0)
{
  Camera cam;
  cam.Resolution = resolution;
  cam.Proj = proj;
  cam.HalfExtent = half;
  return cam;
}

/// Number of pixel centres 2 (i + 0.5) / R - 1 strictly inside (-a, a).
int CentresInside(double a, int R)
{
  int n = 0;
  for (int i = 0; i < R; ++i)
  {
    n += std::fabs(2.0 * (i + 0.5) / R - 1.0) < a ? 1 : 0;
  }
  return n;
}

std::map<uint32_t, long> Histogram(const std::vector<uint32_t>& image)
{
  std::map<uint32_t, long> h;
  for (uint32_t id : image)
  {
    ++h[id];
  }
  return h;
}

double Dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/**
 * Reference id image by ray casting in double precision (itaoTypes.h rays),
 * and a mask of the pixels whose centre lies within `eps` pixels of an edge of
 * a triangle that the ray might hit (where rasterisation tie rules and
 * snapping legitimately decide either way).
 */
void ReferenceImage(const Scene& scene, const Camera& cam, bool cull, std::vector<uint32_t>& ids,
  std::vector<char>& ambiguous, double eps = 0.02)
{
  const int R = cam.Resolution;
  ids.assign(static_cast<std::size_t>(R) * R, 0);
  ambiguous.assign(ids.size(), 0);
  std::vector<double> depth(ids.size(), std::numeric_limits<double>::infinity());
  const double pixelNdc = 2.0 / R;
  for (std::size_t t = 0; t < scene.GetNumberOfTriangles(); ++t)
  {
    // Triangle in camera coordinates (right, up, forward distance).
    double v[3][3], scr[3][2];
    for (int k = 0; k < 3; ++k)
    {
      const float* p = &scene.Points[3 * scene.Triangles[3 * t + k]];
      const double d[3] = { p[0] - cam.Eye[0], p[1] - cam.Eye[1], p[2] - cam.Eye[2] };
      v[k][0] = Dot(d, cam.Right);
      v[k][1] = Dot(d, cam.Up);
      v[k][2] = Dot(d, cam.Forward);
      const double w = cam.Proj == Projection::Perspective ? v[k][2] : 1.0;
      scr[k][0] = v[k][0] / (w * cam.HalfExtent) / pixelNdc; // NDC in pixel units
      scr[k][1] = v[k][1] / (w * cam.HalfExtent) / pixelNdc;
    }
    // Screen-space signed area > 0: counter-clockwise, i.e. front-facing.
    const double area2 = (scr[1][0] - scr[0][0]) * (scr[2][1] - scr[0][1]) -
      (scr[2][0] - scr[0][0]) * (scr[1][1] - scr[0][1]);
    if (area2 == 0 || (cull && area2 < 0))
    {
      continue;
    }
    const double sign = area2 > 0 ? 1.0 : -1.0;
    // Pixel (i, j) has its centre at (i + 0.5 - R / 2, j + 0.5 - R / 2) in
    // these units: visit the triangle's bounding box only.
    int lo[2], hi[2];
    for (int a = 0; a < 2; ++a)
    {
      const double mn = std::min({ scr[0][a], scr[1][a], scr[2][a] }) - eps - 0.5 + R / 2.0;
      const double mx = std::max({ scr[0][a], scr[1][a], scr[2][a] }) + eps - 0.5 + R / 2.0;
      lo[a] = static_cast<int>(std::max(0.0, std::floor(mn)));
      hi[a] = static_cast<int>(std::min(R - 1.0, std::ceil(mx)));
    }
    for (int j = lo[1]; j <= hi[1]; ++j)
    {
      for (int i = lo[0]; i <= hi[0]; ++i)
      {
        const double x = 2.0 * (i + 0.5) / R - 1.0, y = 2.0 * (j + 0.5) / R - 1.0;
        const double px = x / pixelNdc, py = y / pixelNdc;
        double minDist = std::numeric_limits<double>::infinity();
        double b[3];
        for (int e = 0; e < 3; ++e)
        {
          const double* a = scr[(e + 1) % 3];
          const double* c = scr[(e + 2) % 3];
          const double ex = c[0] - a[0], ey = c[1] - a[1];
          const double edge = sign * (ex * (py - a[1]) - ey * (px - a[0]));
          b[e] = edge; // proportional to the barycentric coordinate of vertex e
          minDist = std::min(minDist, edge / std::hypot(ex, ey));
        }
        const std::size_t pix = static_cast<std::size_t>(j) * R + i;
        if (std::fabs(minDist) < eps)
        {
          ambiguous[pix] = 1;
        }
        if (minDist <= 0)
        {
          continue;
        }
        // Depth along Forward, interpolated perspective-correctly.
        const double sum = b[0] + b[1] + b[2];
        double z;
        if (cam.Proj == Projection::Perspective)
        {
          z = sum / (b[0] / v[0][2] + b[1] / v[1][2] + b[2] / v[2][2]);
        }
        else
        {
          z = (b[0] * v[0][2] + b[1] * v[1][2] + b[2] * v[2][2]) / sum;
        }
        if (z >= cam.Near && z <= cam.Far && z < depth[pix])
        {
          depth[pix] = z;
          ids[pix] = static_cast<uint32_t>(t + 1);
        }
      }
    }
  }
}

/// Pixels where `image` and the reference disagree, ambiguous ones excepted.
long Mismatches(const Scene& scene, const Camera& cam, bool cull, const std::vector<uint32_t>& image,
  long* numAmbiguous = nullptr)
{
  std::vector<uint32_t> ref;
  std::vector<char> ambiguous;
  ReferenceImage(scene, cam, cull, ref, ambiguous);
  long bad = 0, amb = 0;
  for (std::size_t p = 0; p < ref.size(); ++p)
  {
    amb += ambiguous[p];
    bad += !ambiguous[p] && ref[p] != image[p] ? 1 : 0;
  }
  if (numAmbiguous)
  {
    *numAmbiguous = amb;
  }
  return bad;
}

/// Sets an environment variable for the lifetime of the object.
class ScopedEnv
{
public:
  ScopedEnv(const char* name, const char* value)
    : Name(name)
  {
    setenv(name, value, 1);
  }
  ~ScopedEnv() { unsetenv(this->Name); }

private:
  const char* Name;
};
} // namespace

TEST(OSMesaBackend, SingleTriangleCoversItsProjectedArea)
{
  // A triangle in the plane z = 0, seen from distance 3: NDC = world / 3.
  const double a[3] = { -0.8, -0.7, 0 }, b[3] = { 0.9, -0.5, 0 }, c[3] = { 0.1, 0.85, 0 };
  Scene scene;
  AddTriangle(scene, a, b, c);
  const int R = 256;
  const Camera cam = FrontCamera(R);
  auto backend = MakeBackend(scene, true);
  ASSERT_TRUE(backend);
  const auto image = Render(*backend, cam);
  const auto hist = Histogram(image);
  ASSERT_EQ(hist.size(), 2u); // background and id 1 only

  // Analytic area and perimeter in pixels: a pixel is (2/R)^2 in NDC.
  const double px = R / 2.0 / 3.0; // world units -> pixels
  const double area = 0.5 *
    std::fabs((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])) * px * px;
  const double perimeter = (std::hypot(b[0] - a[0], b[1] - a[1]) +
                             std::hypot(c[0] - b[0], c[1] - b[1]) + std::hypot(a[0] - c[0], a[1] - c[1])) *
    px;
  std::printf("triangle: %ld pixels, analytic area %.1f, perimeter %.1f\n", hist.at(1), area,
    perimeter);
  EXPECT_NEAR(static_cast<double>(hist.at(1)), area, perimeter / 2);
  EXPECT_EQ(hist.at(0), static_cast<long>(R) * R - hist.at(1));
  // Pixel by pixel against the ray convention.
  long ambiguous = 0;
  EXPECT_EQ(Mismatches(scene, cam, true, image, &ambiguous), 0);
  EXPECT_LT(ambiguous, perimeter / 4);
}

TEST(OSMesaBackend, UnitSquareOfTwoTriangles)
{
  // The unit square at z = 0 spans NDC (-1/6, 1/6): exactly 20 x 20 pixels at
  // R = 120. Its diagonal runs through 20 pixel centres, which the
  // rasteriser's tie rule gives to exactly one of the two triangles.
  Scene scene;
  AddSquare(scene, 0.5, 0.0);
  const int R = 120;
  auto backend = MakeBackend(scene, false);
  ASSERT_TRUE(backend);
  const auto hist = Histogram(Render(*backend, FrontCamera(R)));
  ASSERT_EQ(hist.size(), 3u);
  EXPECT_EQ(hist.at(0), R * R - 400);
  EXPECT_EQ(hist.at(1) + hist.at(2), 400);
  EXPECT_GE(hist.at(1), 190);
  EXPECT_LE(hist.at(1), 210);
  EXPECT_GE(hist.at(2), 190);
  EXPECT_LE(hist.at(2), 210);
}

TEST(OSMesaBackend, NearerSquareOccludes)
{
  // Near square (half-size 0.3 at z = 0.5: NDC 0.3 / 2.5 = 0.12) in front of
  // a far one (half-size 0.6 at z = -0.5: NDC 0.6 / 3.5). Both draw orders.
  const int R = 200;
  const Camera cam = FrontCamera(R);
  const int nearSide = CentresInside(0.3 / 2.5, R), farSide = CentresInside(0.6 / 3.5, R);
  for (bool nearFirst : { true, false })
  {
    Scene scene;
    if (nearFirst)
    {
      AddSquare(scene, 0.3, 0.5);
      AddSquare(scene, 0.6, -0.5);
    }
    else
    {
      AddSquare(scene, 0.6, -0.5);
      AddSquare(scene, 0.3, 0.5);
    }
    const uint32_t nearIds[2] = { nearFirst ? 1u : 3u, nearFirst ? 2u : 4u };
    const uint32_t farIds[2] = { nearFirst ? 3u : 1u, nearFirst ? 4u : 2u };
    auto backend = MakeBackend(scene, true);
    ASSERT_TRUE(backend);
    const auto image = Render(*backend, cam);
    const auto hist = Histogram(image);
    EXPECT_EQ(hist.at(nearIds[0]) + hist.at(nearIds[1]), nearSide * nearSide);
    EXPECT_EQ(hist.at(farIds[0]) + hist.at(farIds[1]), farSide * farSide - nearSide * nearSide);
    EXPECT_EQ(hist.at(0), R * R - farSide * farSide);
    // Where the near square's footprint is, only its ids.
    for (int j = 0; j < R; ++j)
    {
      for (int i = 0; i < R; ++i)
      {
        const double x = 2.0 * (i + 0.5) / R - 1.0, y = 2.0 * (j + 0.5) / R - 1.0;
        if (std::fabs(x) < 0.12 && std::fabs(y) < 0.12)
        {
          const uint32_t id = image[static_cast<std::size_t>(j) * R + i];
          ASSERT_TRUE(id == nearIds[0] || id == nearIds[1]) << i << "," << j << ": " << id;
        }
      }
    }
    EXPECT_EQ(Mismatches(scene, cam, true, image), 0);
  }
}

TEST(OSMesaBackend, BackFaceCulling)
{
  Scene scene;
  AddSquare(scene, 0.5, 0.0, /*ccw=*/false); // clockwise seen from the camera
  const int R = 120;
  auto culled = MakeBackend(scene, true);
  auto both = MakeBackend(scene, false);
  ASSERT_TRUE(culled && both);
  EXPECT_EQ(Histogram(Render(*culled, FrontCamera(R))).at(0), R * R);
  const auto hist = Histogram(Render(*both, FrontCamera(R)));
  EXPECT_EQ(hist.at(0), R * R - 400);
  EXPECT_EQ(hist.at(1) + hist.at(2), 400);

  // A closed outward-facing sphere looks the same with or without culling,
  // and with culling its inside shows nothing from within.
  const double origin[3] = { 0, 0, 0 };
  const Scene sphere = Icosphere(3, 0.8, origin);
  auto sphereCulled = MakeBackend(sphere, true);
  auto sphereBoth = MakeBackend(sphere, false);
  ASSERT_TRUE(sphereCulled && sphereBoth);
  const Camera cam = FrontCamera(128);
  EXPECT_EQ(Render(*sphereCulled, cam), Render(*sphereBoth, cam));
  Camera inside = FrontCamera(64);
  inside.Eye[2] = 0.0;
  inside.Near = 0.01;
  inside.Far = 2.0;
  EXPECT_EQ(Histogram(Render(*sphereCulled, inside)).at(0), 64 * 64);
  EXPECT_EQ(Histogram(Render(*sphereBoth, inside)).count(0), 0u);
}

TEST(OSMesaBackend, OrthographicHasNoPerspective)
{
  // Orthographic, HalfExtent 1.25: a square of half-size 0.5 spans
  // 0.5 / 1.25 * R / 2 = 20 pixels per half-side at R = 100, at any depth.
  const int R = 100;
  const Camera ortho = FrontCamera(R, Projection::Orthographic, 1.25);
  for (double z : { 0.0, 0.7, -0.9 })
  {
    Scene scene;
    AddSquare(scene, 0.5, z);
    auto backend = MakeBackend(scene, true);
    ASSERT_TRUE(backend);
    const auto hist = Histogram(Render(*backend, ortho));
    EXPECT_EQ(hist.at(1) + hist.at(2), 40 * 40) << "z = " << z;
    // Perspective (tan half-angle 1.25 / 3) scales it by 3 / (3 - z).
    const Camera persp = FrontCamera(R, Projection::Perspective, 1.25 / 3.0);
    const int side = CentresInside(0.5 / (3.0 - z) * 3.0 / 1.25, R);
    const auto histP = Histogram(Render(*backend, persp));
    EXPECT_EQ(histP.at(1) + histP.at(2), side * side) << "z = " << z;
  }
}

TEST(OSMesaBackend, RowZeroIsBottomColumnZeroIsLeft)
{
  const int R = 128;
  const Camera cam = FrontCamera(R);
  // Triangles of 0.4 world units^2, i.e. 0.4 (R / 6)^2 = 182 pixels: one in
  // the upper half (Up = +y), then one in the right half (+x).
  const double u0[3] = { -0.5, 0.1, 0 }, u1[3] = { 0.5, 0.1, 0 }, u2[3] = { 0, 0.9, 0 };
  const double r0[3] = { 0.1, -0.5, 0 }, r1[3] = { 0.9, 0, 0 }, r2[3] = { 0.1, 0.5, 0 };
  for (int which = 0; which < 2; ++which)
  {
    Scene scene;
    if (which == 0)
    {
      AddTriangle(scene, u0, u1, u2);
    }
    else
    {
      AddTriangle(scene, r0, r1, r2);
    }
    auto backend = MakeBackend(scene, true);
    ASSERT_TRUE(backend);
    const auto image = Render(*backend, cam);
    long covered = 0, wrongSide = 0;
    for (int j = 0; j < R; ++j)
    {
      for (int i = 0; i < R; ++i)
      {
        if (image[static_cast<std::size_t>(j) * R + i] != 0)
        {
          ++covered;
          wrongSide += (which == 0 ? j : i) < R / 2 ? 1 : 0;
        }
      }
    }
    EXPECT_NEAR(covered, 182, 20);
    EXPECT_EQ(wrongSide, 0);
  }
}

TEST(OSMesaBackend, MatchesReferenceRayCaster)
{
  // Two overlapping spheres seen from oblique viewpoints (MakeCamera frames).
  const double c1[3] = { -0.3, 0.1, 0.0 }, c2[3] = { 0.35, -0.2, 0.25 };
  Scene scene = Icosphere(2, 0.6, c1);
  const Scene second = Icosphere(2, 0.45, c2);
  const uint32_t offset = static_cast<uint32_t>(scene.GetNumberOfPoints());
  scene.Points.insert(scene.Points.end(), second.Points.begin(), second.Points.end());
  for (uint32_t index : second.Triangles)
  {
    scene.Triangles.push_back(index + offset);
  }
  const double dirs[3][3] = { { 1, 2, 3 }, { -2, 0.5, -1 }, { 0, 0, -1 } };
  for (bool cull : { true, false })
  {
    auto backend = MakeBackend(scene, cull);
    ASSERT_TRUE(backend);
    for (const auto& d : dirs)
    {
      for (Projection proj : { Projection::Perspective, Projection::Orthographic })
      {
        const Camera cam = itao::MakeCamera(d, 2.5, proj, 96);
        long ambiguous = 0;
        EXPECT_EQ(Mismatches(scene, cam, cull, Render(*backend, cam), &ambiguous), 0)
          << "cull " << cull << " proj " << static_cast<int>(proj);
        EXPECT_LT(ambiguous, 96 * 96 / 10);
      }
    }
  }
}

TEST(OSMesaBackend, TilingMatchesUntiled)
{
  // Tiles of 64: at R = 200 a 4 x 4 grid whose last row/column is 8 wide, at
  // R = 130 3 x 3 with 2-pixel leftovers.
  const double centre[3] = { 0.1, -0.05, 0.0 };
  Scene sphere = Icosphere(3, 0.9, centre);
  AddSquare(sphere, 0.7, -0.2);
  Scene squares;
  AddSquare(squares, 0.3, 0.5);
  AddSquare(squares, 0.6, -0.5);
  const double oblique[3] = { 1, -2, 2.5 }, front[3] = { 0, 0, 1 };
  for (const Scene* scene : { &squares, &sphere })
  {
    auto whole = MakeBackend(*scene, false);
    std::unique_ptr<itao::VisibilityBackend> tiled;
    {
      ScopedEnv env("ITAO_GL_MAX_TILE", "64");
      tiled = MakeBackend(*scene, false);
    }
    ASSERT_TRUE(whole && tiled);
    for (Projection proj : { Projection::Perspective, Projection::Orthographic })
    {
      for (int R : { 200, 130 })
      {
        const Camera cam = itao::MakeCamera(scene == &squares ? front : oblique, 3.0, proj, R);
        const auto expected = Render(*whole, cam);
        const auto actual = Render(*tiled, cam);
        if (scene == &squares)
        {
          // Edges far from pixel centres: bit-identical.
          EXPECT_EQ(actual, expected) << "R " << R << " proj " << static_cast<int>(proj);
          continue;
        }
        // llvmpipe snaps window coordinates, computed in float, to 1/256
        // pixel; the tile transform rounds differently, so a pixel centre
        // closer than that to an edge may go either way. Nowhere else.
        std::vector<uint32_t> ref;
        std::vector<char> nearEdge;
        ReferenceImage(*scene, cam, false, ref, nearEdge, 1.0 / 256);
        long differing = 0, unexplained = 0;
        for (std::size_t p = 0; p < expected.size(); ++p)
        {
          differing += expected[p] != actual[p] ? 1 : 0;
          unexplained += expected[p] != actual[p] && !nearEdge[p] ? 1 : 0;
        }
        std::printf("tiled vs untiled, R %d proj %d: %ld of %d pixels differ\n", R,
          static_cast<int>(proj), differing, R * R);
        EXPECT_EQ(unexplained, 0) << "R " << R << " proj " << static_cast<int>(proj);
        EXPECT_LE(differing, R * R / 5000) << "R " << R << " proj " << static_cast<int>(proj);
        EXPECT_GT(Histogram(actual).size(), 300u); // many triangles visible
      }
    }
  }
}

TEST(OSMesaBackend, MissingLibraryIsReported)
{
  ScopedEnv env("ITAO_OSMESA_LIBRARY", "/nonexistent/libOSMesa.so");
  std::string error;
  EXPECT_EQ(itao::CreateOSMesaBackend(error), nullptr);
  EXPECT_NE(error.find("/nonexistent/libOSMesa.so"), std::string::npos) << error;
  EXPECT_NE(error.find("libosmesa6"), std::string::npos) << error;
}

TEST(OSMesaBackend, SceneReplacementAndResolutionChange)
{
  Scene square;
  AddSquare(square, 0.5, 0.0);
  std::string error;
  auto backend = itao::CreateOSMesaBackend(error);
  ASSERT_TRUE(backend) << error;
  // No scene yet: background only.
  EXPECT_EQ(Histogram(Render(*backend, FrontCamera(32))).at(0), 32 * 32);
  ASSERT_TRUE(backend->SetScene(square, true, error)) << error;
  EXPECT_EQ(Histogram(Render(*backend, FrontCamera(120))).at(0), 120 * 120 - 400);
  EXPECT_EQ(Histogram(Render(*backend, FrontCamera(60))).at(0), 60 * 60 - 100);
  Scene bigger;
  AddSquare(bigger, 1.0, 0.0);
  ASSERT_TRUE(backend->SetScene(bigger, true, error)) << error;
  EXPECT_EQ(Histogram(Render(*backend, FrontCamera(120))).at(0), 120 * 120 - 1600);
  Scene broken = square;
  broken.Triangles[4] = 99;
  EXPECT_FALSE(backend->SetScene(broken, true, error));
  EXPECT_NE(error.find("out of range"), std::string::npos) << error;
}

TEST(OSMesaBackend, ConcurrentBackendsMatchSequential)
{
  const double origin[3] = { 0, 0, 0 };
  const Scene scene = Icosphere(4, 1.0, origin);
  std::vector<Camera> cams;
  for (int k = 0; k < 8; ++k)
  {
    const double d[3] = { std::cos(0.8 * k), std::sin(0.8 * k), 0.3 * k - 1.0 };
    cams.push_back(itao::MakeCamera(d, 2.0 + 0.2 * k, Projection::Perspective, 128));
  }
  auto reference = MakeBackend(scene, true);
  ASSERT_TRUE(reference);
  std::vector<std::vector<uint32_t>> expected;
  for (const Camera& cam : cams)
  {
    expected.push_back(Render(*reference, cam));
  }
  reference.reset();

  std::vector<std::vector<uint32_t>> results[2];
  auto worker = [&](int w) {
    auto backend = MakeBackend(scene, true);
    if (!backend)
    {
      return;
    }
    for (int repeat = 0; repeat < 3; ++repeat)
    {
      for (std::size_t k = 0; k < cams.size(); ++k)
      {
        // The two threads walk the cameras in opposite orders.
        const std::size_t c = w == 0 ? k : cams.size() - 1 - k;
        results[w].push_back(Render(*backend, cams[c]));
      }
    }
  };
  std::thread t0(worker, 0), t1(worker, 1);
  t0.join();
  t1.join();
  for (int w = 0; w < 2; ++w)
  {
    ASSERT_EQ(results[w].size(), 3 * cams.size());
    for (std::size_t n = 0; n < results[w].size(); ++n)
    {
      const std::size_t k = n % cams.size();
      const std::size_t c = w == 0 ? k : cams.size() - 1 - k;
      EXPECT_EQ(results[w][n], expected[c]) << "thread " << w << " camera " << c;
    }
  }
}

TEST(OSMesaBackend, ClosedBoxesCullOnlyWhereExact)
{
  itao::testing::CheckBoxes([](std::string& error) { return itao::CreateOSMesaBackend(error); });
}

TEST(OSMesaBackend, ClosedMeshesCulledEqualTwoSided)
{
  itao::testing::CheckClosedMeshes(
    [](std::string& error) { return itao::CreateOSMesaBackend(error); });
}
