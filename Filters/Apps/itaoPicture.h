// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoPicture.h
 * @brief Pictures of a result: the mesh shaded by per-point colours, rendered
 *        headless with OSMesa, written with OpenCV.
 */
#ifndef itaoPicture_h
#define itaoPicture_h

#include "itaoTypes.h"

#include <cstdint>
#include <string>
#include <vector>

namespace itao
{

/**
 * Renders `scene` seen by `cam` with per-point colours `pointRGB` (3 floats in
 * [0,1] per point) interpolated over the triangles (OSMesa, GL 3.3 core, on a
 * thread of its own), over ParaView's default background (0.32, 0.34, 0.43). `rgb` receives
 * cam.Resolution^2 * 3 bytes, top row first. Returns false with `error` set.
 */
bool RenderColoredPicture(const Scene& scene, const std::vector<float>& pointRGB, const Camera& cam,
  std::vector<uint8_t>& rgb, std::string& error);

/**
 * Like RenderColoredPicture, with non-photorealistic cel ("toon") shading:
 * each pixel's colour is `pointRGB` interpolated, times a headlight term
 * quantised to `bands` levels (1..64): with n the interpolated, normalised
 * point normal (area-weighted from the triangles) and l the unit direction
 * from the surface to the eye, the level is (min(bands - 1, floor(|n.l| bands)) + 1) / bands,
 * so bands = 1 is the flat colour (two-sided: |n.l|).
 */
bool RenderToonPicture(const Scene& scene, const std::vector<float>& pointRGB, const Camera& cam,
  int bands, std::vector<uint8_t>& rgb, std::string& error);

/**
 * Encodes an RGB picture (top row first) in memory with OpenCV, in the format
 * of `extension` (".png", ".jpg", ...), for a writer that checks every byte
 * (itao::AtomicFile). Returns false with `error` set.
 */
bool EncodePicture(const std::string& extension, const std::vector<uint8_t>& rgb, int width,
  int height, std::vector<uint8_t>& bytes, std::string& error);

} // namespace itao

#endif
