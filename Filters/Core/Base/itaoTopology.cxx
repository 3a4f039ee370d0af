// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoTopology.cxx
 * @brief AnalyseSurface: edge use counts after exact welding, edge-connected
 *        components and their signed volumes.
 */
#include "itaoTopology.h"
#include "itaoDisjointSets.h"

#include "itaoWeld.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <vector>

namespace itao
{
namespace
{

/// One use of an undirected edge, in the bucket of its smaller welded point.
struct EdgeUse
{
  uint32_t Larger;   ///< the edge's larger welded point
  uint32_t Triangle; ///< index into the analysed (non-degenerate) triangles
  uint32_t Forward;  ///< 1 when the triangle runs from the smaller point to the larger
};

/// The non-degenerate triangles of `scene`, as welded point triples.
std::vector<uint32_t> WeldedTriangles(const Scene& scene, std::vector<uint32_t>& original)
{
  const std::vector<uint32_t> weld = WeldPoints(scene.Points, 0.0);
  std::vector<uint32_t> welded;
  welded.reserve(scene.Triangles.size());
  for (std::size_t t = 0; t < scene.GetNumberOfTriangles(); ++t)
  {
    const uint32_t a = weld[scene.Triangles[3 * t]];
    const uint32_t b = weld[scene.Triangles[3 * t + 1]];
    const uint32_t c = weld[scene.Triangles[3 * t + 2]];
    if (a != b && b != c && c != a)
    {
      welded.insert(welded.end(), { a, b, c });
      original.push_back(static_cast<uint32_t>(t));
    }
  }
  return welded;
}

/**
 * The three directed edges of every welded triangle, bucketed by their
 * smaller point (a counting sort: `first[p]` is where point p's bucket
 * starts, `first[points]` the end) and sorted by the larger point inside
 * each bucket, so that the uses of an edge are adjacent. A comparison sort
 * of all edges by one 64-bit key took half of AnalyseSurface's time on a
 * 2M-triangle mesh; the buckets hold a few edges each.
 */
std::vector<EdgeUse> SortedEdges(
  const std::vector<uint32_t>& welded, std::size_t points, std::vector<uint32_t>& first)
{
  first.assign(points + 1, 0u);
  auto next = [&](std::size_t i) { return welded[i % 3 == 2 ? i - 2 : i + 1]; };
  for (std::size_t i = 0; i < welded.size(); ++i)
  {
    ++first[std::min(welded[i], next(i)) + 1];
  }
  for (std::size_t p = 0; p < points; ++p)
  {
    first[p + 1] += first[p];
  }
  std::vector<uint32_t> fill(first.begin(), first.end() - 1);
  std::vector<EdgeUse> edges(welded.size());
  for (std::size_t i = 0; i < welded.size(); ++i)
  {
    const uint32_t from = welded[i], to = next(i);
    edges[fill[std::min(from, to)]++] = { std::max(from, to), static_cast<uint32_t>(i / 3),
      from < to ? 1u : 0u };
  }
  for (std::size_t p = 0; p < points; ++p)
  {
    std::sort(edges.begin() + first[p], edges.begin() + first[p + 1],
      [](const EdgeUse& x, const EdgeUse& y) { return x.Larger < y.Larger; });
  }
  return edges;
}

/// Counts the edges used once, three times or more, and twice the same way;
/// joins the two triangles of every edge used twice.
void CountEdges(const std::vector<EdgeUse>& edges, const std::vector<uint32_t>& first,
  SurfaceTopology& topo, DisjointSets& sets)
{
  for (std::size_t p = 0; p + 1 < first.size(); ++p)
  {
    const std::size_t end = first[p + 1];
    for (std::size_t i = first[p]; i < end;)
    {
      std::size_t j = i + 1;
      while (j < end && edges[j].Larger == edges[i].Larger)
      {
        ++j;
      }
      const std::size_t uses = j - i;
      if (uses == 1)
      {
        ++topo.BoundaryEdges;
      }
      else if (uses > 2)
      {
        ++topo.NonManifoldEdges;
      }
      else
      {
        topo.MisorientedEdges += edges[i].Forward == edges[i + 1].Forward ? 1 : 0;
        sets.Unite(edges[i].Triangle, edges[i + 1].Triangle);
      }
      i = j;
    }
  }
}

/// Signed volume and area of every component (indexed by its root triangle).
void ComponentMeasures(const Scene& scene, const std::vector<uint32_t>& original,
  DisjointSets& sets, std::vector<double>& volume, std::vector<double>& area)
{
  volume.assign(original.size(), 0.0);
  area.assign(original.size(), 0.0);
  for (std::size_t i = 0; i < original.size(); ++i)
  {
    const uint32_t* t = &scene.Triangles[3 * static_cast<std::size_t>(original[i])];
    const float* a = &scene.Points[3 * static_cast<std::size_t>(t[0])];
    const float* b = &scene.Points[3 * static_cast<std::size_t>(t[1])];
    const float* c = &scene.Points[3 * static_cast<std::size_t>(t[2])];
    const double det = a[0] * (double(b[1]) * c[2] - double(b[2]) * c[1]) -
      a[1] * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
      a[2] * (double(b[0]) * c[1] - double(b[1]) * c[0]);
    double n[3];
    scene.TriangleCross(original[i], n);
    const uint32_t root = sets.Find(static_cast<uint32_t>(i));
    volume[root] += det / 6.0;
    area[root] += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  }
}

/// The number of sets (triangles that are their own root).
std::size_t CountComponents(DisjointSets& sets, std::size_t n)
{
  std::size_t components = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    components += sets.Find(static_cast<uint32_t>(i)) == i ? 1 : 0;
  }
  return components;
}

/// Outward, Inward, Mixed or Flat from the components' volumes.
SurfaceOrientation Orient(
  const std::vector<double>& volume, const std::vector<double>& area, DisjointSets& sets)
{
  bool outward = false, inward = false, flat = false;
  for (std::size_t i = 0; i < volume.size(); ++i)
  {
    if (sets.Find(static_cast<uint32_t>(i)) != i)
    {
      continue;
    }
    if (!(std::abs(volume[i]) > 1e-9 * std::pow(area[i], 1.5)))
    {
      flat = true;
    }
    (volume[i] > 0.0 ? outward : inward) = true;
  }
  if (flat)
  {
    return SurfaceOrientation::Flat;
  }
  if (outward && inward)
  {
    return SurfaceOrientation::Mixed;
  }
  return outward ? SurfaceOrientation::Outward : SurfaceOrientation::Inward;
}

/// The triangles of `scene` with three distinct point indices, as in
/// WeldedTriangles but without welding.
std::vector<uint32_t> IndexedTriangles(const Scene& scene, std::vector<uint32_t>& original)
{
  std::vector<uint32_t> kept;
  kept.reserve(scene.Triangles.size());
  for (std::size_t t = 0; t < scene.GetNumberOfTriangles(); ++t)
  {
    const uint32_t* tri = &scene.Triangles[3 * t];
    if (tri[0] != tri[1] && tri[1] != tri[2] && tri[2] != tri[0])
    {
      kept.insert(kept.end(), tri, tri + 3);
      original.push_back(static_cast<uint32_t>(t));
    }
  }
  return kept;
}

/// AnalyseSurface over `triangles` (point triples, those of `original`'s triangles).
SurfaceTopology AnalyseTriangles(const Scene& scene, const std::vector<uint32_t>& triangles,
  const std::vector<uint32_t>& original)
{
  SurfaceTopology topo;
  topo.Triangles = original.size();
  DisjointSets sets(original.size());
  std::vector<uint32_t> first;
  const std::vector<EdgeUse> edges = SortedEdges(triangles, scene.GetNumberOfPoints(), first);
  CountEdges(edges, first, topo, sets);
  topo.Components = CountComponents(sets, original.size());
  if (!topo.IsClosed())
  {
    topo.Orientation = SurfaceOrientation::Open;
    return topo;
  }
  std::vector<double> volume, area;
  ComponentMeasures(scene, original, sets, volume, area);
  const SurfaceOrientation orientation = Orient(volume, area, sets);
  topo.Orientation = topo.IsConsistentlyOriented() ? orientation : SurfaceOrientation::Inconsistent;
  return topo;
}

/// A 64-bit mix of x (the finaliser of MurmurHash3).
uint64_t Mix(uint64_t x)
{
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ull;
  x ^= x >> 33;
  return x;
}

/// A hash of a point's coordinates: equal for equal coordinates (-0 as +0).
uint64_t PointHash(const float* p)
{
  uint32_t bits[3];
  for (int k = 0; k < 3; ++k)
  {
    const float x = p[k] + 0.0f; // -0 becomes +0
    std::memcpy(&bits[k], &x, sizeof x);
  }
  return Mix(Mix((uint64_t(bits[0]) << 32 | bits[1]) ^ 0x9e3779b97f4a7c15ull) ^ bits[2]);
}

/// Whether the sum over the directed edges of a hash of (from, to) equals
/// that of (to, from): true on every closed, consistently oriented surface
/// (the two sums run over the same edges) and on others only by a 64-bit
/// coincidence.
bool DirectedEdgesMayPair(const Scene& scene)
{
  const std::size_t np = scene.GetNumberOfPoints();
  std::vector<uint64_t> hash(np);
  for (std::size_t p = 0; p < np; ++p)
  {
    hash[p] = PointHash(&scene.Points[3 * p]);
  }
  auto edge = [](uint64_t from, uint64_t to) { return Mix(from * 0x9e3779b97f4a7c15ull + to); };
  uint64_t balance = 0;
  for (std::size_t t = 0; t < scene.GetNumberOfTriangles(); ++t)
  {
    const uint64_t a = hash[scene.Triangles[3 * t]], b = hash[scene.Triangles[3 * t + 1]],
                   c = hash[scene.Triangles[3 * t + 2]];
    balance += edge(a, b) + edge(b, c) + edge(c, a);
    balance -= edge(b, a) + edge(c, b) + edge(a, c);
  }
  return balance == 0;
}

} // namespace

SurfaceOrientation ClosedOrientation(const Scene& scene)
{
  if (scene.GetNumberOfTriangles() == 0 || !DirectedEdgesMayPair(scene))
  {
    return SurfaceOrientation::Open;
  }
  // Where the point indices already close the surface, welding (which can
  // only join more sheets at a point) is not needed.
  std::vector<uint32_t> original;
  const std::vector<uint32_t> indexed = IndexedTriangles(scene, original);
  const SurfaceTopology indexedTopology = AnalyseTriangles(scene, indexed, original);
  if (indexedTopology.IsConsistentlyOriented())
  {
    return indexedTopology.Orientation;
  }
  const SurfaceTopology weldedTopology = AnalyseSurface(scene);
  return weldedTopology.IsConsistentlyOriented() ? weldedTopology.Orientation
                                                 : SurfaceOrientation::Open;
}

SurfaceTopology AnalyseSurface(const Scene& scene)
{
  std::vector<uint32_t> original;
  const std::vector<uint32_t> welded = WeldedTriangles(scene, original);
  return AnalyseTriangles(scene, welded, original);
}

BoundingSphere BoundScene(const Scene& scene)
{
  // Two candidate centres, the origin and the middle of the bounding box;
  // the sphere with the smaller radius is kept.
  double low[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, high[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
  for (std::size_t i = 0; i < scene.Points.size(); ++i)
  {
    low[i % 3] = std::min(low[i % 3], double(scene.Points[i]));
    high[i % 3] = std::max(high[i % 3], double(scene.Points[i]));
  }
  const double middle[3] = { 0.5 * (low[0] + high[0]), 0.5 * (low[1] + high[1]),
    0.5 * (low[2] + high[2]) };
  double origin2 = 0.0, middle2 = 0.0;
  for (std::size_t p = 0; p < scene.GetNumberOfPoints(); ++p)
  {
    double o = 0.0, m = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      const double x = scene.Points[3 * p + k];
      o += x * x;
      m += (x - middle[k]) * (x - middle[k]);
    }
    origin2 = std::max(origin2, o);
    middle2 = std::max(middle2, m);
  }
  const bool useOrigin = !(middle2 < origin2); // also when the box is empty or NaN
  BoundingSphere sphere;
  for (int k = 0; k < 3; ++k)
  {
    sphere.Centre[k] = useOrigin ? 0.0 : middle[k];
  }
  sphere.Radius = std::sqrt(useOrigin ? origin2 : middle2);
  return sphere;
}

bool LiesBeyondNear(const BoundingSphere& sphere, const Camera& cam)
{
  double centreDepth = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    centreDepth += (sphere.Centre[k] - cam.Eye[k]) * cam.Forward[k];
  }
  return centreDepth - sphere.Radius > cam.Near + 1e-5 * (std::abs(cam.Near) + sphere.Radius);
}

const char* ToString(SurfaceOrientation orientation)
{
  switch (orientation)
  {
    case SurfaceOrientation::Open:
      return "Open";
    case SurfaceOrientation::Inconsistent:
      return "Inconsistent";
    case SurfaceOrientation::Flat:
      return "Flat";
    case SurfaceOrientation::Mixed:
      return "Mixed";
    case SurfaceOrientation::Outward:
      return "Outward";
    case SurfaceOrientation::Inward:
      return "Inward";
  }
  return "?";
}

} // namespace itao
