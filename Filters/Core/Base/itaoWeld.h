// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoWeld.h
 * @brief Points at the same position treated as one point: the seams of a mesh
 *        whose faces carry their own copies of their corners (an OBJ with
 *        texture coordinates or normals, a mesh split at every cell).
 *
 * Used by the point interpolation of the filter's cell arrays and by the
 * cell adjacency of the saliency, so that a mesh and the same mesh with split
 * points give the same point values and the same neighbours. It is written
 * here rather than taken from vtkStaticPointLocator::MergePoints because the
 * saliency is VTK-free code (Filters/Core) and both must weld the same way.
 */
#ifndef itaoWeld_h
#define itaoWeld_h

#include <cstdint>
#include <vector>

namespace itao
{

/// The default weld tolerance, relative to the diagonal of the points' bounding box.
constexpr double DefaultWeldTolerance = 1e-6;

/**
 * For every point of `xyz` (3 values each), the smallest index of the points
 * welded to it: two points are welded when they are at most `relativeTolerance`
 * (>= 0) times the diagonal of the bounding box of the finite points apart,
 * and welding is transitive (a chain of close points is one point). With a
 * tolerance of 0 (or points that all coincide) only identical coordinates
 * weld. Points with a non-finite coordinate are welded to nothing. Time
 * O(n log n), memory about 70 bytes per point at the peak.
 */
std::vector<uint32_t> WeldPoints(
  const std::vector<double>& xyz, double relativeTolerance = DefaultWeldTolerance);

/// The same for float coordinates (a normalised Scene's points).
std::vector<uint32_t> WeldPoints(
  const std::vector<float>& xyz, double relativeTolerance = DefaultWeldTolerance);

} // namespace itao

#endif
