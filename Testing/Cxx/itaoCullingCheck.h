// The check shared by the OSMesa and EGL backend tests: on closed surfaces
// the GL renderer culls the faces turned away from the eye, and its id images
// equal the two-sided ones (ITAO_GL_CULL_CLOSED=0) pixel for pixel.
#ifndef itaoCullingCheck_h
#define itaoCullingCheck_h

#include "itaoGLRenderer.h"
#include "itaoTestScenes.h"
#include "itaoVisibility.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace itao
{
namespace testing
{

using BackendFactory = std::function<std::unique_ptr<VisibilityBackend>(std::string&)>;

/// A backend made with ITAO_GL_CULL_CLOSED set to `value` (nullptr: unset).
inline std::unique_ptr<VisibilityBackend> MakeWithCullClosed(
  const BackendFactory& make, const char* value)
{
  if (value)
  {
    setenv("ITAO_GL_CULL_CLOSED", value, 1);
  }
  std::string error;
  auto backend = make(error);
  unsetenv("ITAO_GL_CULL_CLOSED");
  EXPECT_TRUE(backend) << error;
  return backend;
}

/// 42 perspective views (icosphere level 1 directions, distance 3) and 12
/// orthographic ones (distance 1.5), `resolution` pixels a side.
inline std::vector<Camera> TestCameras(int resolution)
{
  std::vector<double> dirs;
  std::vector<uint32_t> unused;
  MakeIcosphere(1, dirs, unused);
  std::vector<Camera> cams;
  for (std::size_t v = 0; v < dirs.size() / 3; ++v)
  {
    cams.push_back(MakeCamera(&dirs[3 * v], 3.0, Projection::Perspective, resolution));
    if (v < 12)
    {
      cams.push_back(MakeCamera(&dirs[3 * v], 1.5, Projection::Orthographic, resolution));
    }
  }
  return cams;
}

/// The sign of (ray direction . normal) of triangle id - 1 at pixel i of
/// `cam`'s image: +1 when the triangle faces away from the eye.
inline int Facing(const Scene& scene, const Camera& cam, std::size_t i, uint32_t id)
{
  const int R = cam.Resolution;
  const double x = 2.0 * (static_cast<double>(i % R) + 0.5) / R - 1.0;
  const double y = 2.0 * (static_cast<double>(i / R) + 0.5) / R - 1.0;
  const bool persp = cam.Proj == Projection::Perspective;
  double n[3], dot = 0.0;
  scene.TriangleCross(id - 1, n);
  for (int k = 0; k < 3; ++k)
  {
    const double d = cam.Forward[k] +
      (persp ? (x * cam.Right[k] + y * cam.Up[k]) * cam.HalfExtent : 0.0);
    dot += d * n[k];
  }
  return dot > 0.0 ? 1 : (dot < 0.0 ? -1 : 0);
}

/// Pixels whose ids differ between two images of the same view.
struct Differences
{
  long Pixels = 0;   ///< ids differ
  long BackWon = 0;  ///< of those, the two-sided id faces away from the eye and the culled one does not
  long Covered = 0;  ///< pixels showing a triangle in the two-sided images
};

/**
 * Renders `scene` through `cams` with the closed-surface culling and
 * two-sided; expects every view to cull `expected` (GetGLCulling) and
 * returns the number of pixels whose ids differ over all views.
 */
inline Differences CompareWithTwoSided(const BackendFactory& make, const Scene& scene,
  GLCulling expected, const std::vector<Camera>& cams)
{
  Differences diff;
  auto culled = MakeWithCullClosed(make, nullptr);
  auto twoSided = MakeWithCullClosed(make, "0");
  std::string error;
  if (!culled || !twoSided || !culled->SetScene(scene, false, error) ||
    !twoSided->SetScene(scene, false, error))
  {
    ADD_FAILURE() << error;
    diff.Pixels = -1;
    return diff;
  }
  for (std::size_t c = 0; c < cams.size(); ++c)
  {
    const std::size_t n = static_cast<std::size_t>(cams[c].Resolution) * cams[c].Resolution;
    std::vector<uint32_t> a(n), b(n);
    EXPECT_TRUE(culled->Render(cams[c], a.data(), error)) << error;
    EXPECT_TRUE(twoSided->Render(cams[c], b.data(), error)) << error;
    EXPECT_EQ(GetGLCulling(*culled), expected) << "camera " << c;
    EXPECT_EQ(GetGLCulling(*twoSided), GLCulling::None) << "camera " << c;
    for (std::size_t i = 0; i < n; ++i)
    {
      diff.Covered += b[i] != 0 ? 1 : 0;
      if (a[i] != b[i])
      {
        ++diff.Pixels;
        const bool backWon = b[i] != 0 && Facing(scene, cams[c], i, b[i]) > 0 &&
          (a[i] == 0 || Facing(scene, cams[c], i, a[i]) <= 0);
        diff.BackWon += backWon ? 1 : 0;
      }
    }
  }
  return diff;
}

/// The boxes: closed (culls back faces), one side missing and one triangle
/// flipped (two-sided), inside out (culls front faces); the same ids as
/// two-sided in every view. A view from inside the closed box does not cull;
/// a mirrored camera culls the other side.
inline void CheckBoxes(const BackendFactory& make)
{
  const std::vector<Camera> cams = TestCameras(64);
  Scene flipped = Box(0.5);
  std::swap(flipped.Triangles[7], flipped.Triangles[8]);
  EXPECT_EQ(CompareWithTwoSided(make, Box(0.5), GLCulling::BackFaces, cams).Pixels, 0);
  EXPECT_EQ(CompareWithTwoSided(make, Box(0.5, 3), GLCulling::None, cams).Pixels, 0);
  EXPECT_EQ(CompareWithTwoSided(make, InsideOut(Box(0.5)), GLCulling::FrontFaces, cams).Pixels, 0);
  EXPECT_EQ(CompareWithTwoSided(make, flipped, GLCulling::None, cams).Pixels, 0);
  EXPECT_EQ(CompareWithTwoSided(make, Split(Box(0.5)), GLCulling::BackFaces, cams).Pixels, 0);

  Camera inside = MakeCamera(&cams[0].Eye[0], 3.0, Projection::Perspective, 32);
  for (int k = 0; k < 3; ++k)
  {
    inside.Eye[k] = 0.0;
  }
  inside.Near = 0.01;
  EXPECT_EQ(CompareWithTwoSided(make, Box(0.5), GLCulling::None, { inside }).Pixels, 0);

  // A mirrored camera (Right x Up = Forward) sees the outward box's front
  // faces clockwise: the front is culled.
  std::vector<Camera> mirrored(cams.begin(), cams.begin() + 6);
  for (Camera& cam : mirrored)
  {
    for (double& r : cam.Right)
    {
      r = -r;
    }
  }
  EXPECT_EQ(CompareWithTwoSided(make, Box(0.5), GLCulling::FrontFaces, mirrored).Pixels, 0);
  EXPECT_EQ(CompareWithTwoSided(make, InsideOut(Box(0.5)), GLCulling::BackFaces, mirrored).Pixels, 0);

  // SetScene's cullBackFaces culls back faces in every view, open or closed.
  auto user = MakeWithCullClosed(make, nullptr);
  ASSERT_TRUE(user);
  std::string error;
  EXPECT_EQ(GetGLCulling(*user), GLCulling::None); // before the first Render
  ASSERT_TRUE(user->SetScene(InsideOut(Box(0.5)), true, error)) << error;
  std::vector<uint32_t> image(32 * 32);
  ASSERT_TRUE(user->Render(inside, image.data(), error)) << error;
  EXPECT_EQ(GetGLCulling(*user), GLCulling::BackFaces);
}

/// Spot and the cup (closed, outward after welding) in 54 views at 256 x 256:
/// the ids with culling differ from the two-sided ones only at pixels where
/// the two-sided image shows a triangle facing away from the eye (the depths
/// of the two triangles of a silhouette edge tie there, up to rounding), at
/// most 1 in 10^4 of the covered pixels (23 of 933,687 for Spot and 14 of
/// 2,210,040 for the cup with Mesa 22.3's llvmpipe).
inline void CheckClosedMeshes(const BackendFactory& make)
{
  const std::vector<Camera> cams = TestCameras(256);
  for (const char* file : { "spot.obj", "cup.obj" })
  {
    const Scene scene = Normalised(ReadScene(std::string(ITAO_DATA_DIR) + "/" + file));
    const Differences d = CompareWithTwoSided(make, scene, GLCulling::BackFaces, cams);
    std::printf("%s: %ld of %ld covered pixels differ, %ld where the two-sided image shows a back face\n",
      file, d.Pixels, d.Covered, d.BackWon);
    EXPECT_EQ(d.Pixels, d.BackWon) << file;
    EXPECT_LE(d.Pixels, d.Covered / 10000) << file;
    EXPECT_GT(d.Covered, 900000) << file;
  }
}

} // namespace testing
} // namespace itao

#endif
