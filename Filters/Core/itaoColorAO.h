// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoColorAO.h
 * @brief Normalisation of the colour information I_a(o) (InformationChannel::
 *        SetViewColors) to a colour ambient occlusion in [0, 1]^3.
 *
 * One common scale for the three channels, so that the hue is kept: with
 * lo_a, hi_a the `clipPercent` and 100 - `clipPercent` percentiles of channel
 * a over the visible cells (exactly as NormalizeToAmbientOcclusion takes them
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

#include <vector>

namespace itao
{

/// `info` and the result hold 3 values per cell (R, G, B).
std::vector<float> NormalizeColorToAmbientOcclusion(
  const std::vector<double>& info, double clipPercent, double minimumRange = 1.0);

} // namespace itao

#endif
