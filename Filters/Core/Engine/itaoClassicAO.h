// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoClassicAO.h
 * @brief Classic (ray-traced) ambient occlusion per cell, as a baseline for
 *        the information-theoretic one (the paper's Figure 3).
 *
 * For a cell with centroid x and unit normal n,
 *   A(x) = (1/pi) * integral over the hemisphere around n of V(x,w) cos(theta) dw,
 * V = 1 when the ray from x in direction w hits nothing (within MaxDistance
 * when that is > 0: obscurances). With directions drawn with density
 * cos(theta)/pi, A is the fraction of unoccluded rays. A = 1: fully open.
 *
 * Directions: a Hammersley set of N points, u_i = ((i + 1/2)/N, radical
 * inverse base 2 of i), shifted modulo 1 by a Cranley-Patterson rotation drawn
 * from a hash of (Seed, cell id), and mapped to the hemisphere by Malley's
 * method (uniform on the disc by r = sqrt(u1), phi = 2 pi u2, lifted to
 * z = sqrt(1 - u1)). The rotation depends only on the seed and the cell, so
 * the result does not depend on the number of threads or the order of work.
 *
 * Two-sided: both hemispheres (around n and around -n) are evaluated and the
 * more open one is kept. For a closed mesh that is the outside whichever way
 * the normals point (the inside of a closed surface sees 0); for an open sheet
 * it is the side that more of a sphere of distant viewers sees (the
 * cosine-weighted fraction of directions that escape is exactly what a viewer
 * far away in those directions can see). The second hemisphere is skipped
 * when the first is fully open.
 *
 * Ray origins: the area-weighted centroid of the cell's triangles, moved by
 * RayOffset x (bounding radius of the scene) along the hemisphere's normal;
 * rays start at t = 0. Cells with no triangle or zero area get NaN.
 *
 * The cells are shared among NumberOfThreads threads in chunks of 64 by
 * itao::ParallelFor; Embree (3) builds one robust (watertight) BVH of the scene.
 */
#ifndef itaoClassicAO_h
#define itaoClassicAO_h

#include "itaoTypes.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace itao
{

struct ClassicAOOptions
{
  int Samples = 256;        ///< directions per hemisphere, >= 1
  double MaxDistance = 0.0; ///< in scene units; 0 (or <= 0) = infinite
  double RayOffset = 1e-4;  ///< relative to the scene's bounding radius (about the origin)
  int NumberOfThreads = 0;  ///< 0 = all hardware threads
  uint64_t Seed = 0x17A0C1A5u; ///< seed of the per-cell rotations (fixed: reproducible)
};

/**
 * Classic AO of every cell: `triangleCell[t]` is the cell of triangle t of
 * `scene` (cells without triangles get NaN). `ao` receives numberOfCells
 * values in [0, 1]. `progress` (may be empty) gets the fraction done, from the
 * calling thread; returning false aborts (then false is returned with
 * `error` = "aborted"). Returns false with `error` set on failure (Embree
 * unavailable, bad indices).
 */
bool ComputeClassicAO(const Scene& scene, const std::vector<uint32_t>& triangleCell,
  std::size_t numberOfCells, const ClassicAOOptions& options, std::vector<double>& ao,
  std::string& error, const std::function<bool(double)>& progress = {});

/// The N cosine-distributed unit directions (x, y, z; z = cos theta about +Z)
/// of one cell before its rotation is applied with (r1, r2) in [0, 1)^2.
void ClassicAODirections(int samples, double r1, double r2, std::vector<double>& dirs);

} // namespace itao

#endif
