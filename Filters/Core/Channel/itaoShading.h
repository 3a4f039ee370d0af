// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoShading.h
 * @brief Colours shaded by the ambient occlusion: a scalar through a colour
 *        map, or a model texture sampled at texture coordinates, multiplied
 *        by the AO into 8-bit RGB (VTK-free).
 *
 * Colour maps are ParaView 5.11's presets of the same names, as tables
 * (itaoColorMapTables.inc, written by make_colormap_tables.py):
 * - CoolToWarm (default, ParaView's default map): Moreland's diverging map,
 *   control points (0.231373, 0.298039, 0.752941) at 0, (0.865, 0.865, 0.865)
 *   at 0.5, (0.705882, 0.015686, 0.149020) at 1, sampled at 257 values of t
 *   in ParaView's Msh interpolation;
 * - Viridis and Inferno: matplotlib's 256 published control points at
 *   t = i / 255;
 * - Grayscale: black (t = 0) to white (t = 1), linear.
 * Between table entries colours are interpolated linearly in RGB (ParaView
 * itself draws through a 256-entry table). A colour is RGB in [0, 1].
 *
 * NaN. A non-finite scalar gets the preset's NaN colour (as in ParaView):
 * CoolToWarm yellow (1, 1, 0), Viridis red (1, 0, 0), Inferno green
 * (0, 1, 0), Grayscale red (1, 0, 0); it is shaded by the AO like any other
 * colour.
 *
 * Shading. A point's 8-bit colour is round(255 * clamp(c * ao, 0, 1)) per
 * channel, with c the colour in [0, 1] and ao the point's AO in [0, 1]
 * (clamped; a non-finite ao counts as 0): ao = 1 gives the colour itself,
 * ao = 0 black.
 */
#ifndef itaoShading_h
#define itaoShading_h

#include <string>
#include <vector>

namespace itao
{

/// The colour maps (values are the filter's ShadeColorMap property values).
enum class ColorMap
{
  CoolToWarm = 0,
  Viridis = 1,
  Inferno = 2,
  Grayscale = 3
};

/// ParaView's preset name of a map: "Cool to Warm", "Viridis", "Inferno", "Grayscale".
const char* ColorMapName(ColorMap map);

/**
 * The map named `name`, case-insensitive, spaces, '-' and '_' ignored
 * ("cool-to-warm", "CoolToWarm", "viridis", "inferno", "grayscale" or
 * "greyscale"). Returns false (and leaves `map`) for any other name.
 */
bool ColorMapFromName(const std::string& name, ColorMap& map);

/// The map's colour at `t` (clamped to [0, 1]); the NaN colour for a non-finite `t`.
void MapColor(ColorMap map, double t, double rgb[3]);

/// The colour a non-finite scalar gets (see the file's documentation).
void NaNColor(ColorMap map, double rgb[3]);

/**
 * The smallest and largest finite value of `values`. Returns false (lo, hi
 * untouched) when there is none.
 */
bool FiniteRange(const std::vector<double>& values, double& lo, double& hi);

/**
 * The colour of every value through `map` with `lo` mapped to t = 0 and `hi`
 * to t = 1 (t = (v - lo) / (hi - lo), clamped: values beyond the range get
 * the end colours). When the range is empty or not finite (hi <= lo, e.g. a
 * constant array) every finite value gets the middle colour, t = 0.5.
 * Returns 3 values per value, RGB in [0, 1].
 */
std::vector<double> MapScalars(
  const std::vector<double>& values, ColorMap map, double lo, double hi);

/**
 * 8-bit RGB, 3 per point: colour `rgb` (3 per point, in [0, 1]) times `ao`
 * (one per point), rounded as in the file's documentation. `rgb` must hold
 * 3 * ao.size() values; missing ones count as black.
 */
std::vector<unsigned char> ShadeColors(const std::vector<double>& rgb, const std::vector<float>& ao);

/// ShadeColors(MapScalars(values, map, lo, hi), ao).
std::vector<unsigned char> ShadeScalars(const std::vector<double>& values,
  const std::vector<float>& ao, ColorMap map, double lo, double hi);

/**
 * The colour of an image (width x height, 3 values in [0, 1] per pixel, row 0
 * at the top, as itao::ReadImage gives) at texture coordinates (u, v), the
 * OBJ / OpenGL convention: u from the left edge (0) to the right (1), v from
 * the bottom row (0) to the top (1). Pixel (i, j) (column i, row j from the
 * top) has its centre at u = (i + 0.5) / width, v = 1 - (j + 0.5) / height.
 * Bilinear, and repeating (coordinates outside [0, 1] wrap round, as
 * vtkTexture's default). Non-finite coordinates give black.
 */
void SampleImage(int width, int height, const std::vector<float>& image, double u, double v,
  double rgb[3]);

} // namespace itao

#endif
