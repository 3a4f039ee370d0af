// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoTopology.h
 * @brief Whether a triangle Scene is a closed, consistently oriented surface,
 *        and which way its triangles face (VTK-free).
 *
 * The rasterising backends use it to decide when back-face culling cannot
 * change an id image: a ray that starts outside a closed surface enters it
 * before it leaves it, so the first triangle it meets faces the ray's origin.
 *
 * Definitions used here:
 *  - Points are welded only when their coordinates are identical (tolerance
 *    0): that is what a rasteriser sees, since identical coordinates give
 *    identical window positions.
 *  - Triangles with two welded corners are degenerate (no area, never
 *    rasterised) and ignored. Triangles with three distinct but collinear
 *    corners count.
 *  - The surface is closed when every undirected edge of the remaining
 *    triangles is used by exactly two of them; consistently oriented when
 *    those two use it in opposite directions.
 *  - Components are sets of triangles connected through shared edges (two
 *    shells touching at a single point are two components).
 *  - Each component's signed volume (sum of det(a, b, c) / 6, double
 *    precision) is positive when its counter-clockwise sides (right-hand rule,
 *    Scene::TriangleCross) face outwards. A component is flat when
 *    |volume| <= 1e-9 area^(3/2) (for example a triangle and its reverse:
 *    two sheets with nothing in between).
 *
 * A surface whose components all have positive volume is Outward; all
 * negative, Inward. The culling rule relies on every component bounding its
 * volume once (winding number 0 or +1 for Outward), which holds for any
 * surface without self-intersections and for intersecting shells of the same
 * orientation; a single shell that passes through itself so that part of it
 * is inside out is not detected.
 */
#ifndef itaoTopology_h
#define itaoTopology_h

#include "itaoTypes.h"

#include <cstddef>

namespace itao
{

/// What AnalyseSurface found, from the weakest to the strongest property.
enum class SurfaceOrientation
{
  Open,         ///< an edge used by one triangle or by three or more (or no triangles)
  Inconsistent, ///< closed, but two triangles use an edge in the same direction
  Flat,         ///< closed and consistent, but a component encloses no volume
  Mixed,        ///< components of both orientations
  Outward,      ///< every component's counter-clockwise sides face outwards
  Inward        ///< every component's counter-clockwise sides face inwards
};

/// The edge counts and the verdict of AnalyseSurface.
struct SurfaceTopology
{
  SurfaceOrientation Orientation = SurfaceOrientation::Open;
  std::size_t Triangles = 0;        ///< non-degenerate triangles analysed
  std::size_t Components = 0;       ///< edge-connected components of those
  std::size_t BoundaryEdges = 0;    ///< undirected edges used once
  std::size_t NonManifoldEdges = 0; ///< undirected edges used three times or more
  std::size_t MisorientedEdges = 0; ///< edges used twice in the same direction

  /// Every edge is used by exactly two triangles (and there is a triangle).
  bool IsClosed() const
  {
    return this->Triangles > 0 && this->BoundaryEdges == 0 && this->NonManifoldEdges == 0;
  }
  /// Closed and every edge is used in both directions.
  bool IsConsistentlyOriented() const { return this->IsClosed() && this->MisorientedEdges == 0; }
};

/**
 * Analyses `scene` (whose point indices must be valid) as described in the
 * file comment. Time O(n log n) in the triangles, memory about 100 bytes per
 * triangle while it runs.
 */
SurfaceTopology AnalyseSurface(const Scene& scene);

/**
 * The orientation of a closed, consistently oriented surface (Outward,
 * Inward, Flat or Mixed as AnalyseSurface defines them), or Open where the
 * surface is not one; what the culling of closed surfaces needs, faster:
 *  - a linear-time test of the directed edges rules most others out: on a
 *    closed, consistently oriented surface every directed edge between two
 *    welded points comes with its reverse, so a sum of hashes of the edges
 *    (by their end points' coordinates) equals the sum over the reversed
 *    edges (on an open 2M-triangle mesh 0.02 s, where AnalyseSurface takes
 *    0.3 s);
 *  - where the point indices themselves close the surface consistently,
 *    its orientation from them, without welding (the argument of the
 *    culling holds for any closed, consistently oriented set of triangles;
 *    welding can only join more sheets at a point);
 *  - otherwise AnalyseSurface's orientation (Inconsistent and Open as Open).
 */
SurfaceOrientation ClosedOrientation(const Scene& scene);

/// A sphere that holds every point of a scene.
struct BoundingSphere
{
  double Centre[3] = { 0.0, 0.0, 0.0 };
  double Radius = 0.0;
};

/**
 * The smaller of two spheres that hold every point of `scene`: about the
 * origin (the centre of a normalised scene) or about the middle of its
 * bounding box. Radius 0 for an empty scene.
 */
BoundingSphere BoundScene(const Scene& scene);

/**
 * Whether all of `sphere` lies beyond the near plane of `cam`, with a
 * relative margin of 1e-5 so that single-precision rounding of the near
 * plane clips none of it (false for NaN). Then the eye and every ray's start
 * lie outside any closed surface inside the sphere, so the first hit of every
 * ray on an Outward surface faces the eye: the rule by which the rasterisers
 * and the analytic estimator cull closed surfaces.
 */
bool LiesBeyondNear(const BoundingSphere& sphere, const Camera& cam);

/// The enumerator's name ("Open", "Outward", ...).
const char* ToString(SurfaceOrientation orientation);

} // namespace itao

#endif
