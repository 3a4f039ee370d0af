// The EGL visibility backend (itaoVisibility.h): the OSMesa backend's GL
// renderer in an EGL context. Under Mesa's software EGL (llvmpipe, as on CI
// without a GPU) it must give the very same id images as OSMesa, which runs
// the same rasteriser; on a GPU (another rasteriser) the images may differ
// only at a few edge pixels.
#include "itaoCullingCheck.h"
#include "itaoVisibility.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace
{
using itao::Camera;
using itao::Projection;
using itao::Scene;

/// Sets (or, with nullptr, unsets) an environment variable for the lifetime of the object.
class ScopedEnv
{
public:
  ScopedEnv(const char* name, const char* value)
    : Name(name)
  {
    if (const char* old = std::getenv(name))
    {
      this->Old = old;
      this->HadOld = true;
    }
    if (value)
    {
      setenv(name, value, 1);
    }
    else
    {
      unsetenv(name);
    }
  }
  ~ScopedEnv()
  {
    if (this->HadOld)
    {
      setenv(this->Name, this->Old.c_str(), 1);
    }
    else
    {
      unsetenv(this->Name);
    }
  }

private:
  const char* Name;
  std::string Old;
  bool HadOld = false;
};

std::vector<uint32_t> Render(itao::VisibilityBackend& backend, const Camera& cam)
{
  std::vector<uint32_t> image(static_cast<std::size_t>(cam.Resolution) * cam.Resolution, 0xdeadbeef);
  std::string error;
  EXPECT_TRUE(backend.Render(cam, image.data(), error)) << backend.GetName() << ": " << error;
  return image;
}

std::unique_ptr<itao::VisibilityBackend> MakeEGL()
{
  std::string error;
  auto backend = itao::CreateEGLBackend(error);
  EXPECT_TRUE(backend) << error;
  if (backend)
  {
    EXPECT_STREQ(backend->GetName(), "EGL");
    std::printf("EGL backend: %s\n", backend->GetDescription().c_str());
  }
  return backend;
}

/// Mesa's software EGL: the surfaceless platform, never a GPU driver.
std::unique_ptr<itao::VisibilityBackend> MakeSoftwareEGL()
{
  ScopedEnv platform("ITAO_EGL_PLATFORM", "surfaceless");
  ScopedEnv software("LIBGL_ALWAYS_SOFTWARE", "1");
  return MakeEGL();
}

bool IsLlvmpipe(const itao::VisibilityBackend& backend)
{
  return backend.GetDescription().find("llvmpipe") != std::string::npos;
}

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

/// An icosphere (level 3, radius 0.6 at (0.15, -0.1, 0.1)) and behind it a
/// square of half-size 0.8 at z = -0.4, counter-clockwise seen from +z.
Scene SphereAndSquare()
{
  std::vector<double> p;
  Scene scene;
  itao::MakeIcosphere(3, p, scene.Triangles);
  const double centre[3] = { 0.15, -0.1, 0.1 };
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    scene.Points.push_back(static_cast<float>(0.6 * p[i] + centre[i % 3]));
  }
  const double s = 0.8, z = -0.4;
  const double p0[3] = { -s, -s, z }, p1[3] = { s, -s, z }, p2[3] = { s, s, z },
               p3[3] = { -s, s, z };
  AddTriangle(scene, p0, p1, p2);
  AddTriangle(scene, p0, p2, p3);
  return scene;
}

/**
 * Data/cup.obj (triangles only) mapped to the unit sphere the way the filter
 * does it: centre of the bounding box, radius to the farthest point, the
 * division done in double.
 */
Scene NormalisedCup()
{
  std::ifstream in(std::string(ITAO_DATA_DIR) + "/cup.obj");
  EXPECT_TRUE(in) << ITAO_DATA_DIR << "/cup.obj";
  std::vector<double> points;
  Scene scene;
  std::string line;
  while (std::getline(in, line))
  {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v")
    {
      double x, y, z;
      ls >> x >> y >> z;
      points.insert(points.end(), { x, y, z });
    }
    else if (tag == "f")
    {
      std::vector<uint32_t> face;
      std::string token;
      while (ls >> token)
      {
        face.push_back(static_cast<uint32_t>(std::stoul(token) - 1)); // "i", "i/t", "i//n"
      }
      for (std::size_t k = 2; k < face.size(); ++k) // fan, as vtkOBJReader + triangulation
      {
        scene.Triangles.insert(scene.Triangles.end(), { face[0], face[k - 1], face[k] });
      }
    }
  }
  double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
  for (uint32_t i : scene.Triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], points[3 * i + k]);
      hi[k] = std::max(hi[k], points[3 * i + k]);
    }
  }
  double c[3], r2 = 0;
  for (int k = 0; k < 3; ++k)
  {
    c[k] = 0.5 * (lo[k] + hi[k]);
  }
  for (uint32_t i : scene.Triangles)
  {
    double d2 = 0;
    for (int k = 0; k < 3; ++k)
    {
      d2 += (points[3 * i + k] - c[k]) * (points[3 * i + k] - c[k]);
    }
    r2 = std::max(r2, d2);
  }
  const double r = std::sqrt(r2);
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    scene.Points.push_back(static_cast<float>((points[i] - c[i % 3]) / r));
  }
  return scene;
}

std::size_t DistinctIds(const std::vector<uint32_t>& image)
{
  std::map<uint32_t, int> ids;
  for (uint32_t id : image)
  {
    ids[id] = 1;
  }
  return ids.size();
}

/// Renders `scene` with both backends from several viewpoints (the
/// filter's camera frames, both projections, with and without culling) and
/// counts the pixels that differ; prints what was compared.
void Compare(const Scene& scene, const char* label, itao::VisibilityBackend& egl, bool identical)
{
  std::string error;
  auto osmesa = itao::CreateOSMesaBackend(error);
  ASSERT_TRUE(osmesa) << error;
  const double dirs[][3] = { { 0, 0, 1 }, { 1, 2, 3 }, { -2, 0.5, -1 }, { 0.3, -1, 0.05 },
    { 0, 0, -1 } };
  for (bool cull : { true, false })
  {
    ASSERT_TRUE(osmesa->SetScene(scene, cull, error)) << error;
    ASSERT_TRUE(egl.SetScene(scene, cull, error)) << error;
    for (Projection proj : { Projection::Perspective, Projection::Orthographic })
    {
      for (const auto& d : dirs)
      {
        for (int R : { 96, 200 })
        {
          const Camera cam = itao::MakeCamera(d, proj == Projection::Perspective ? 3.0 : 2.5, proj, R);
          const auto expected = Render(*osmesa, cam);
          const auto actual = Render(egl, cam);
          long differ = 0;
          for (std::size_t p = 0; p < expected.size(); ++p)
          {
            differ += expected[p] != actual[p] ? 1 : 0;
          }
          const std::size_t ids = DistinctIds(expected);
          std::printf("%s cull %d proj %d dir (%g, %g, %g) R %d: %zu ids, %ld of %d pixels differ\n",
            label, cull, static_cast<int>(proj), d[0], d[1], d[2], R, ids, differ, R * R);
          EXPECT_GT(ids, 50u) << label; // a real image, not an empty one
          if (identical)
          {
            EXPECT_EQ(differ, 0) << label << " cull " << cull << " proj "
                                 << static_cast<int>(proj) << " R " << R;
          }
          else
          {
            // Another rasteriser: tie rules and snapping differ at edges only.
            EXPECT_LE(differ, R * R / 50) << label << " cull " << cull << " R " << R;
          }
        }
      }
    }
  }
}
} // namespace

TEST(EGLBackend, SoftwareEGLGivesOSMesasIds)
{
  auto egl = MakeSoftwareEGL();
  ASSERT_TRUE(egl);
  ASSERT_TRUE(IsLlvmpipe(*egl)) << egl->GetDescription();
  EXPECT_NE(egl->GetDescription().find("EGL_MESA_platform_surfaceless"), std::string::npos)
    << egl->GetDescription();
  Compare(SphereAndSquare(), "sphere+square", *egl, true);
  const Scene cup = NormalisedCup();
  ASSERT_EQ(cup.GetNumberOfTriangles(), 6144u);
  Compare(cup, "cup", *egl, true);
}

TEST(EGLBackend, DevicePlatformGivesOSMesasIds)
{
  // The device platform alone (what a headless GPU server uses). Here Mesa
  // lists its software device; on a GPU the images may differ at edges.
  ScopedEnv platform("ITAO_EGL_PLATFORM", "device");
  auto egl = MakeEGL();
  ASSERT_TRUE(egl);
  EXPECT_NE(egl->GetDescription().find("EGL device "), std::string::npos) << egl->GetDescription();
  Compare(SphereAndSquare(), "device sphere+square", *egl, IsLlvmpipe(*egl));
}

TEST(EGLBackend, DefaultOrderNeedsNoEnvironment)
{
  // No variable at all: device platform, then surfaceless, then default.
  ScopedEnv a("ITAO_EGL_PLATFORM", nullptr), b("ITAO_EGL_DEVICE", nullptr),
    c("EGL_PLATFORM", nullptr), d("ITAO_EGL_LIBRARY", nullptr);
  auto egl = MakeEGL();
  ASSERT_TRUE(egl);
  Compare(NormalisedCup(), "default cup", *egl, IsLlvmpipe(*egl));
}

TEST(EGLBackend, TilingMatchesUntiled)
{
  // The shared renderer's tiling under EGL: the two squares' edges are far
  // from pixel centres, so tiles of 64 give bit-identical images.
  Scene squares;
  const double n0[3] = { -0.3, -0.3, 0.5 }, n1[3] = { 0.3, -0.3, 0.5 }, n2[3] = { 0.3, 0.3, 0.5 },
               n3[3] = { -0.3, 0.3, 0.5 };
  AddTriangle(squares, n0, n1, n2);
  AddTriangle(squares, n0, n2, n3);
  const double f0[3] = { -0.6, -0.6, -0.5 }, f1[3] = { 0.6, -0.6, -0.5 }, f2[3] = { 0.6, 0.6, -0.5 },
               f3[3] = { -0.6, 0.6, -0.5 };
  AddTriangle(squares, f0, f1, f2);
  AddTriangle(squares, f0, f2, f3);
  auto whole = MakeSoftwareEGL();
  std::unique_ptr<itao::VisibilityBackend> tiled;
  {
    ScopedEnv tile("ITAO_GL_MAX_TILE", "64");
    tiled = MakeSoftwareEGL();
  }
  ASSERT_TRUE(whole && tiled);
  std::string error;
  ASSERT_TRUE(whole->SetScene(squares, true, error)) << error;
  ASSERT_TRUE(tiled->SetScene(squares, true, error)) << error;
  const double front[3] = { 0, 0, 1 };
  for (int R : { 200, 130 })
  {
    const Camera cam = itao::MakeCamera(front, 3.0, Projection::Perspective, R);
    const auto image = Render(*tiled, cam);
    EXPECT_EQ(image, Render(*whole, cam)) << "R " << R;
    EXPECT_EQ(DistinctIds(image), 5u); // background and four triangles
  }
}

TEST(EGLBackend, ConcurrentWithOSMesa)
{
  // An EGL and an OSMesa backend rendering at the same time on their own
  // threads, in opposite camera orders, give what they give alone.
  const Scene scene = SphereAndSquare();
  std::vector<Camera> cams;
  for (int k = 0; k < 6; ++k)
  {
    const double d[3] = { std::cos(0.9 * k), std::sin(0.9 * k), 0.4 * k - 1.0 };
    cams.push_back(itao::MakeCamera(d, 2.5, Projection::Perspective, 128));
  }
  std::string error;
  auto osmesa = itao::CreateOSMesaBackend(error);
  ASSERT_TRUE(osmesa) << error;
  ASSERT_TRUE(osmesa->SetScene(scene, true, error)) << error;
  std::vector<std::vector<uint32_t>> expected;
  for (const Camera& cam : cams)
  {
    expected.push_back(Render(*osmesa, cam));
  }
  auto egl = MakeSoftwareEGL();
  ASSERT_TRUE(egl);
  ASSERT_TRUE(egl->SetScene(scene, true, error)) << error;
  std::vector<std::vector<uint32_t>> results[2];
  itao::VisibilityBackend* backends[2] = { osmesa.get(), egl.get() };
  auto worker = [&](int w) {
    for (int repeat = 0; repeat < 2; ++repeat)
    {
      for (std::size_t k = 0; k < cams.size(); ++k)
      {
        results[w].push_back(Render(*backends[w], cams[w == 0 ? k : cams.size() - 1 - k]));
      }
    }
  };
  std::thread t0(worker, 0), t1(worker, 1);
  t0.join();
  t1.join();
  for (int w = 0; w < 2; ++w)
  {
    ASSERT_EQ(results[w].size(), 2 * cams.size());
    for (std::size_t n = 0; n < results[w].size(); ++n)
    {
      const std::size_t k = n % cams.size();
      EXPECT_EQ(results[w][n], expected[w == 0 ? k : cams.size() - 1 - k])
        << backends[w]->GetName() << " view " << n;
    }
  }
}

TEST(EGLBackend, ErrorsNameLibraryPackageAndCause)
{
  {
    ScopedEnv env("ITAO_EGL_LIBRARY", "/nonexistent/libEGL.so.1");
    std::string error;
    EXPECT_EQ(itao::CreateEGLBackend(error), nullptr);
    EXPECT_NE(error.find("/nonexistent/libEGL.so.1"), std::string::npos) << error;
    EXPECT_NE(error.find("libegl1"), std::string::npos) << error;
    EXPECT_NE(error.find("libegl-mesa0"), std::string::npos) << error;
  }
  {
    ScopedEnv env("ITAO_EGL_PLATFORM", "wayland");
    std::string error;
    EXPECT_EQ(itao::CreateEGLBackend(error), nullptr);
    EXPECT_NE(error.find("ITAO_EGL_PLATFORM"), std::string::npos) << error;
  }
  {
    // A device index past the last device: no display at all, and the
    // message says so and what was tried.
    ScopedEnv platform("ITAO_EGL_PLATFORM", "device");
    ScopedEnv device("ITAO_EGL_DEVICE", "999");
    std::string error;
    EXPECT_EQ(itao::CreateEGLBackend(error), nullptr);
    EXPECT_NE(error.find("found no EGL display"), std::string::npos) << error;
    EXPECT_NE(error.find("ITAO_EGL_DEVICE=999"), std::string::npos) << error;
    EXPECT_NE(error.find("libegl-mesa0"), std::string::npos) << error;
    std::printf("error: %s\n", error.c_str());
  }
}

TEST(EGLBackend, SceneReplacementAndBadScene)
{
  auto egl = MakeSoftwareEGL();
  ASSERT_TRUE(egl);
  Camera cam; // +z at distance 3, perspective; the unit square covers 20 x 20 pixels at R = 120
  cam.Resolution = 120;
  auto background = [&] {
    long n = 0;
    for (uint32_t id : Render(*egl, cam))
    {
      n += id == 0 ? 1 : 0;
    }
    return n;
  };
  EXPECT_EQ(background(), 120 * 120); // no scene yet
  Scene square;
  const double p0[3] = { -0.5, -0.5, 0 }, p1[3] = { 0.5, -0.5, 0 }, p2[3] = { 0.5, 0.5, 0 },
               p3[3] = { -0.5, 0.5, 0 };
  AddTriangle(square, p0, p1, p2);
  AddTriangle(square, p0, p2, p3);
  std::string error;
  ASSERT_TRUE(egl->SetScene(square, true, error)) << error;
  EXPECT_EQ(background(), 120 * 120 - 400);
  Scene broken = square;
  broken.Triangles[4] = 99;
  EXPECT_FALSE(egl->SetScene(broken, true, error));
  EXPECT_NE(error.find("EGL backend: "), std::string::npos) << error;
  EXPECT_NE(error.find("out of range"), std::string::npos) << error;
}

TEST(EGLBackend, ClosedBoxesCullOnlyWhereExact)
{
  itao::testing::CheckBoxes([](std::string& error) { return itao::CreateEGLBackend(error); });
}

TEST(EGLBackend, ClosedMeshesCulledEqualTwoSided)
{
  itao::testing::CheckClosedMeshes([](std::string& error) { return itao::CreateEGLBackend(error); });
}
