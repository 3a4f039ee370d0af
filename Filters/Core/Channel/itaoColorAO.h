// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoColorAO.h
 * @brief Normalisation of the colour information I_a(o) (InformationChannel::
 *        SetViewColors) to a colour ambient occlusion in [0, 1]^3, and the
 *        viewpoint colours c(v) from colours given at points.
 *
 * One common scale for the three channels, so that the hue is kept: with
 * lo_a, hi_a the `clipPercent` and 100 - `clipPercent` area-weighted
 * percentiles of channel a over the visible cells (exactly as NormalizeToAmbientOcclusion takes them
 * for the grey PMI),
 *   lo = min_a lo_a,  hi = max_a hi_a,  range = max(hi - lo, minimumRange),
 *   ColorAO_a(o) = 1 - clamp((I_a(o) - lo) / range, 0, 1),
 * i.e. one affine map, the smallest interval that holds every channel's
 * clipped range. In the grey case (c = 0 everywhere) I_R = I_G = I_B = PMI, so
 * lo, hi and range are InformationAO's and every channel equals InformationAO.
 * A channel with c_a = 1 everywhere has I_a = 0 and comes out flat. Cells
 * never seen (NaN) get 0.
 */
#ifndef itaoColorAO_h
#define itaoColorAO_h

#include "itaoChannel.h"

#include <string>
#include <vector>

namespace itao
{

/**
 * c(v) from colours given at points around the mesh (the filter's viewpoint
 * input, port 1, with a point array Color). `directions`: 3 values per point,
 * its direction from the bounding-sphere centre (any length above 0); `rgb`: 3
 * values per point in [0, 1]; `viewDirections`: the unit viewpoint directions,
 * 3 per viewpoint. Each point goes to its nearest viewpoint (the largest
 * cosine; a tie to the lower index), whose colour is the mean of the colours
 * it receives; a viewpoint that receives none takes the colour of the point
 * nearest to its direction (the points' colours cover the sphere like the
 * cells of their Voronoi diagram). `viewColors` gets 3 values per viewpoint.
 * Returns false, with `viewColors` empty and `error` naming the point, when
 * there is no point, the array sizes do not match, a direction is 0 or not
 * finite, or a colour is outside [0, 1] or NaN.
 */
bool ViewColorsFromPoints(const std::vector<double>& viewDirections,
  const std::vector<double>& directions, const std::vector<double>& rgb,
  std::vector<double>& viewColors, std::string& error);

/**
 * `info` and the result hold 3 values per cell (R, G, B); `cellArea` weighs
 * each cell in the percentiles (empty: every cell weighs 1), and
 * the range floor is NormalizeToAmbientOcclusion's.
 */
std::vector<float> NormalizeColorToAmbientOcclusion(const std::vector<double>& info,
  double clipPercent, const std::vector<double>& cellArea = {},
  double minimumRange = DefaultMinimumNormalizationRange);

} // namespace itao

#endif
