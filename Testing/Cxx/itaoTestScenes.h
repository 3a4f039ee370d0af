// Scenes shared by the tests of itaoTopology and of the GL backends' culling
// of closed surfaces: boxes (closed, open, inside out), split points, and
// the bundled meshes read as Scenes.
#ifndef itaoTestScenes_h
#define itaoTestScenes_h

#include "itaoMeshReader.h"
#include "itaoTypes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace itao
{
namespace testing
{

/// The box [-s, s]^3 of 8 shared points and 12 triangles, counter-clockwise
/// seen from outside; `skipFace` (0..5) leaves out one side's two triangles.
inline Scene Box(double s, int skipFace = -1)
{
  Scene scene;
  for (int i = 0; i < 8; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      scene.Points.push_back(static_cast<float>((i >> k & 1) ? s : -s));
    }
  }
  // Each side: four corners in counter-clockwise order seen from outside.
  const uint32_t sides[6][4] = { { 0, 2, 3, 1 }, { 4, 5, 7, 6 }, { 0, 1, 5, 4 }, { 2, 6, 7, 3 },
    { 0, 4, 6, 2 }, { 1, 3, 7, 5 } };
  for (int f = 0; f < 6; ++f)
  {
    if (f == skipFace)
    {
      continue;
    }
    const uint32_t* q = sides[f];
    scene.Triangles.insert(scene.Triangles.end(), { q[0], q[1], q[2], q[0], q[2], q[3] });
  }
  return scene;
}

/// Every triangle reversed.
inline Scene InsideOut(Scene scene)
{
  for (std::size_t t = 0; t < scene.GetNumberOfTriangles(); ++t)
  {
    std::swap(scene.Triangles[3 * t + 1], scene.Triangles[3 * t + 2]);
  }
  return scene;
}

/// Each triangle with its own three copies of its points (an OBJ split at its seams).
inline Scene Split(const Scene& in)
{
  Scene out;
  for (const uint32_t p : in.Triangles)
  {
    out.Points.insert(out.Points.end(), { in.Points[3 * p], in.Points[3 * p + 1], in.Points[3 * p + 2] });
    out.Triangles.push_back(static_cast<uint32_t>(out.Triangles.size()));
  }
  return out;
}

/// `b`'s triangles and points appended to `a`'s, shifted by `dx` in x.
inline Scene Join(Scene a, const Scene& b, float dx)
{
  const uint32_t base = static_cast<uint32_t>(a.GetNumberOfPoints());
  for (std::size_t i = 0; i < b.Points.size(); ++i)
  {
    a.Points.push_back(b.Points[i] + (i % 3 == 0 ? dx : 0.0f));
  }
  for (const uint32_t p : b.Triangles)
  {
    a.Triangles.push_back(base + p);
  }
  return a;
}

/// An OBJ mesh as a Scene (polygons as fans; coordinates as they are).
inline Scene ReadScene(const std::string& file)
{
  itao::MeshData mesh;
  std::string why;
  const auto status = itao::ReadMeshFile(itao::MeshFormat::OBJ, file, itao::InputMemoryLimit(), mesh, why);
  EXPECT_EQ(status, itao::MeshReadStatus::Read) << file << ": " << why;
  Scene scene;
  scene.Points.assign(mesh.Points.begin(), mesh.Points.end());
  for (std::size_t c = 0; c < mesh.NumberOfPolygons(); ++c)
  {
    for (int64_t k = mesh.Offsets[c] + 2; k < mesh.Offsets[c + 1]; ++k)
    {
      scene.Triangles.insert(scene.Triangles.end(), { static_cast<uint32_t>(mesh.Connectivity[mesh.Offsets[c]]),
        static_cast<uint32_t>(mesh.Connectivity[k - 1]), static_cast<uint32_t>(mesh.Connectivity[k]) });
    }
  }
  return scene;
}
/// `scene` moved and scaled into the unit sphere (the normalisation of a Scene).
inline Scene Normalised(Scene scene)
{
  double low[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, high[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
  for (std::size_t i = 0; i < scene.Points.size(); ++i)
  {
    low[i % 3] = std::min(low[i % 3], double(scene.Points[i]));
    high[i % 3] = std::max(high[i % 3], double(scene.Points[i]));
  }
  const double c[3] = { 0.5 * (low[0] + high[0]), 0.5 * (low[1] + high[1]), 0.5 * (low[2] + high[2]) };
  double r2 = 0.0;
  for (std::size_t p = 0; p < scene.GetNumberOfPoints(); ++p)
  {
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      d2 += (scene.Points[3 * p + k] - c[k]) * (scene.Points[3 * p + k] - c[k]);
    }
    r2 = std::max(r2, d2);
  }
  const double scale = 1.0 / std::sqrt(r2);
  for (std::size_t i = 0; i < scene.Points.size(); ++i)
  {
    scene.Points[i] = static_cast<float>((scene.Points[i] - c[i % 3]) * scale);
  }
  return scene;
}

} // namespace testing
} // namespace itao

#endif
