// itao::AnalyseSurface (itaoTopology.h): closed, open, inside-out,
// inconsistent, flat and mixed surfaces, split points, and the bundled meshes.
#include "itaoMeshReader.h"
#include "itaoTopology.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace
{
using itao::AnalyseSurface;
using itao::Scene;
using itao::SurfaceOrientation;

/// The box [-s, s]^3 of 8 shared points and 12 triangles, counter-clockwise
/// seen from outside; `skipFace` (0..5) leaves out one side's two triangles.
Scene Box(double s, int skipFace = -1)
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
Scene InsideOut(Scene scene)
{
  for (std::size_t t = 0; t < scene.GetNumberOfTriangles(); ++t)
  {
    std::swap(scene.Triangles[3 * t + 1], scene.Triangles[3 * t + 2]);
  }
  return scene;
}

/// Each triangle with its own three copies of its points (an OBJ split at its seams).
Scene Split(const Scene& in)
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
Scene Join(Scene a, const Scene& b, float dx)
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

/// An OBJ/PLY mesh as a Scene (polygons as fans; coordinates as they are).
Scene ReadScene(const std::string& file)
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
} // namespace

TEST(Topology, ClosedBoxIsOutward)
{
  const auto topo = AnalyseSurface(Box(0.5));
  EXPECT_EQ(topo.Orientation, SurfaceOrientation::Outward);
  EXPECT_TRUE(topo.IsClosed());
  EXPECT_TRUE(topo.IsConsistentlyOriented());
  EXPECT_EQ(topo.Triangles, 12u);
  EXPECT_EQ(topo.Components, 1u);
  EXPECT_EQ(topo.BoundaryEdges, 0u);
  EXPECT_EQ(topo.NonManifoldEdges, 0u);
  EXPECT_EQ(topo.MisorientedEdges, 0u);
}

TEST(Topology, InsideOutBoxIsInward)
{
  const auto topo = AnalyseSurface(InsideOut(Box(0.5)));
  EXPECT_EQ(topo.Orientation, SurfaceOrientation::Inward);
  EXPECT_TRUE(topo.IsConsistentlyOriented());
}

TEST(Topology, BoxWithoutOneSideIsOpen)
{
  const auto topo = AnalyseSurface(Box(0.5, 3));
  EXPECT_EQ(topo.Orientation, SurfaceOrientation::Open);
  EXPECT_FALSE(topo.IsClosed());
  EXPECT_EQ(topo.Triangles, 10u);
  EXPECT_EQ(topo.BoundaryEdges, 4u); // the missing square's sides
  EXPECT_EQ(topo.Components, 1u);
}

TEST(Topology, OneFlippedTriangleIsInconsistent)
{
  Scene box = Box(0.5);
  std::swap(box.Triangles[7], box.Triangles[8]); // triangle 2 reversed
  const auto topo = AnalyseSurface(box);
  EXPECT_EQ(topo.Orientation, SurfaceOrientation::Inconsistent);
  EXPECT_TRUE(topo.IsClosed());
  EXPECT_FALSE(topo.IsConsistentlyOriented());
  EXPECT_EQ(topo.MisorientedEdges, 3u);
}

TEST(Topology, SplitPointsAreWeldedAndDegenerateTrianglesIgnored)
{
  Scene box = Split(Box(0.5));
  EXPECT_EQ(box.GetNumberOfPoints(), 36u);
  box.Triangles.insert(box.Triangles.end(), { 0, 0, 1 }); // no area: ignored
  const auto topo = AnalyseSurface(box);
  EXPECT_EQ(topo.Orientation, SurfaceOrientation::Outward);
  EXPECT_EQ(topo.Triangles, 12u);
}

TEST(Topology, NearlyCoincidentPointsAreNotWelded)
{
  Scene box = Split(Box(0.5));
  box.Points[0] = std::nextafter(box.Points[0], 0.0f);
  const auto topo = AnalyseSurface(box);
  EXPECT_EQ(topo.Orientation, SurfaceOrientation::Open);
  EXPECT_EQ(topo.BoundaryEdges, 4u); // the two edges from the moved point, on both sides
}

TEST(Topology, TriangleAndItsReverseAreFlat)
{
  Scene sheet;
  sheet.Points = { 0, 0, 0, 0.2f, 0, 0, 0.2f, 0.2f, 0 };
  sheet.Triangles = { 0, 1, 2, 0, 2, 1 };
  const auto topo = AnalyseSurface(sheet);
  EXPECT_EQ(topo.Orientation, SurfaceOrientation::Flat);
  EXPECT_TRUE(topo.IsConsistentlyOriented());
  // A closed box beside it does not make the whole non-flat.
  EXPECT_EQ(AnalyseSurface(Join(Box(0.2), sheet, 0.5f)).Orientation, SurfaceOrientation::Flat);
}

TEST(Topology, ComponentsOfBothOrientationsAreMixed)
{
  const Scene both = Join(Box(0.2), InsideOut(Box(0.2)), 0.6f);
  const auto topo = AnalyseSurface(both);
  EXPECT_EQ(topo.Orientation, SurfaceOrientation::Mixed);
  EXPECT_EQ(topo.Components, 2u);
  // Two outward boxes, even when they overlap, are outward.
  EXPECT_EQ(AnalyseSurface(Join(Box(0.2), Box(0.2), 0.1f)).Orientation, SurfaceOrientation::Outward);
}

TEST(Topology, ThreeTrianglesOnAnEdgeAreNonManifold)
{
  Scene box = Box(0.5);
  box.Points.insert(box.Points.end(), { 0.0f, 0.0f, 2.0f });
  box.Triangles.insert(box.Triangles.end(), { 4, 5, 8 }); // a fin on the edge 4-5
  const auto topo = AnalyseSurface(box);
  EXPECT_EQ(topo.Orientation, SurfaceOrientation::Open);
  EXPECT_EQ(topo.NonManifoldEdges, 1u);
  EXPECT_EQ(topo.BoundaryEdges, 2u);
}

TEST(Topology, EmptySceneIsOpen)
{
  const auto topo = AnalyseSurface(Scene());
  EXPECT_EQ(topo.Orientation, SurfaceOrientation::Open);
  EXPECT_EQ(topo.Components, 0u);
  EXPECT_STREQ(itao::ToString(topo.Orientation), "Open");
}

TEST(Topology, BundledMeshes)
{
  struct Expected
  {
    const char* File;
    SurfaceOrientation Orientation;
  };
  for (const Expected& e : { Expected{ "bunny.obj", SurfaceOrientation::Open },
         Expected{ "spot.obj", SurfaceOrientation::Outward },
         Expected{ "teapot.obj", SurfaceOrientation::Open },
         Expected{ "cup.obj", SurfaceOrientation::Outward } })
  {
    const auto topo = AnalyseSurface(ReadScene(std::string(ITAO_DATA_DIR) + "/" + e.File));
    std::printf("%s: %s, %zu triangles, %zu components, %zu boundary, %zu non-manifold, %zu "
                "misoriented edges\n",
      e.File, itao::ToString(topo.Orientation), topo.Triangles, topo.Components,
      topo.BoundaryEdges, topo.NonManifoldEdges, topo.MisorientedEdges);
    EXPECT_EQ(topo.Orientation, e.Orientation) << e.File;
  }
}
