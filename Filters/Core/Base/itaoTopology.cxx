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
#include <numeric>
#include <vector>

namespace itao
{
namespace
{

/// One directed edge of a triangle: its undirected key and its direction.
struct EdgeUse
{
  uint64_t Key;      ///< smaller welded point << 32 | larger welded point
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

/// The three directed edges of every welded triangle, sorted by undirected key.
std::vector<EdgeUse> SortedEdges(const std::vector<uint32_t>& welded)
{
  std::vector<EdgeUse> edges;
  edges.reserve(welded.size());
  for (std::size_t i = 0; i < welded.size(); ++i)
  {
    const uint32_t from = welded[i];
    const uint32_t to = welded[i % 3 == 2 ? i - 2 : i + 1];
    const uint64_t lo = std::min(from, to), hi = std::max(from, to);
    edges.push_back({ lo << 32 | hi, static_cast<uint32_t>(i / 3), from < to ? 1u : 0u });
  }
  std::sort(edges.begin(), edges.end(),
    [](const EdgeUse& x, const EdgeUse& y) { return x.Key < y.Key; });
  return edges;
}

/// Counts the edges used once, three times or more, and twice the same way;
/// joins the two triangles of every edge used twice.
void CountEdges(const std::vector<EdgeUse>& edges, SurfaceTopology& topo, DisjointSets& sets)
{
  for (std::size_t i = 0; i < edges.size();)
  {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].Key == edges[i].Key)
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

} // namespace

SurfaceTopology AnalyseSurface(const Scene& scene)
{
  SurfaceTopology topo;
  std::vector<uint32_t> original;
  const std::vector<uint32_t> welded = WeldedTriangles(scene, original);
  topo.Triangles = original.size();
  DisjointSets sets(original.size());
  CountEdges(SortedEdges(welded), topo, sets);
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
