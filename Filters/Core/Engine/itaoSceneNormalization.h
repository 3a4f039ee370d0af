// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoSceneNormalization.h
 * @brief A surface in its own frame (double coordinates) to the engine's
 *        normalised scene: bounding sphere, unit sphere, floats.
 */
#ifndef itaoSceneNormalization_h
#define itaoSceneNormalization_h

#include "itaoEngine.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace itao
{

/**
 * The area of triangle (p, q, r) (3 doubles each) in `area`, and whether the
 * triangle is kept: false for a zero-area triangle (repeated or collinear
 * points), area <= 1e-12 x its longest edge squared (or NaN). Once normalised
 * to float and projected, the rasteriser may give such a sliver a few pixels,
 * stealing them from the real surface.
 */
bool KeepTriangle(const double* p, const double* q, const double* r, double& area);

/**
 * Bounding sphere of the triangles (`points`: x, y, z per point; `triangles`:
 * three point indices per triangle, each in range): the centre of the
 * bounding box of their points, the radius to the farthest. Returns false
 * when there is no triangle or the radius is 0 or not finite.
 */
bool BoundingSphere(const std::vector<double>& points, const std::vector<uint32_t>& triangles,
  double centre[3], double& radius);

/**
 * The points mapped to the unit sphere, x' = (x - centre) / radius, computed
 * in double and stored as float (so that huge offsets and scales keep full
 * float precision); a coordinate that is not finite becomes 0.
 */
std::vector<float> NormalizePoints(
  const std::vector<double>& points, const double centre[3], double radius);

} // namespace itao

#endif
