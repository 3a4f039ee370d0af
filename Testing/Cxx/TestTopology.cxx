// itao::AnalyseSurface (itaoTopology.h): closed, open, inside-out,
// inconsistent, flat and mixed surfaces, split points, and the bundled meshes.
#include "itaoTestScenes.h"
#include "itaoTopology.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace
{
using itao::AnalyseSurface;
using itao::Scene;
using itao::SurfaceOrientation;
using namespace itao::testing;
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

// ClosedOrientation: AnalyseSurface's orientation on every closed,
// consistently oriented surface (split points, a degenerate triangle, flat,
// mixed and overlapping components included), Open on the others (open,
// inconsistent, non-manifold, nearly coincident points, empty), whose
// directed edges do not pair.
TEST(Topology, ClosedOrientationAgreesWithTheAnalysis)
{
  std::vector<std::pair<const char*, Scene>> scenes;
  scenes.emplace_back("box", Box(0.5));
  scenes.emplace_back("inside out", InsideOut(Box(0.5)));
  scenes.emplace_back("open box", Box(0.5, 3));
  Scene flipped = Box(0.5);
  std::swap(flipped.Triangles[7], flipped.Triangles[8]);
  scenes.emplace_back("flipped triangle", flipped);
  Scene split = Split(Box(0.5));
  split.Triangles.insert(split.Triangles.end(), { 0, 0, 1 });
  scenes.emplace_back("split, degenerate", split);
  Scene moved = Split(Box(0.5));
  moved.Points[0] = std::nextafter(moved.Points[0], 0.0f);
  scenes.emplace_back("moved point", moved);
  Scene sheet;
  sheet.Points = { 0, 0, 0, 0.2f, 0, 0, 0.2f, 0.2f, 0 };
  sheet.Triangles = { 0, 1, 2, 0, 2, 1 };
  scenes.emplace_back("flat", sheet);
  scenes.emplace_back("mixed", Join(Box(0.2), InsideOut(Box(0.2)), 0.6f));
  scenes.emplace_back("overlapping", Join(Box(0.2), Box(0.2), 0.1f));
  Scene fin = Box(0.5);
  fin.Points.insert(fin.Points.end(), { 0.0f, 0.0f, 2.0f });
  fin.Triangles.insert(fin.Triangles.end(), { 4, 5, 8 });
  scenes.emplace_back("fin", fin);
  scenes.emplace_back("empty", Scene());
  for (const char* file : { "bunny.obj", "spot.obj", "teapot.obj", "cup.obj" })
  {
    scenes.emplace_back(file, ReadScene(std::string(ITAO_DATA_DIR) + "/" + file));
  }
  std::size_t closed = 0;
  for (const auto& [name, scene] : scenes)
  {
    const auto topo = AnalyseSurface(scene);
    const bool pairs = topo.IsConsistentlyOriented();
    closed += pairs ? 1 : 0;
    EXPECT_EQ(itao::ClosedOrientation(scene), pairs ? topo.Orientation : SurfaceOrientation::Open)
      << name;
  }
  EXPECT_EQ(closed, 8u); // box, inside out, split, flat, mixed, overlapping, spot, cup
}
