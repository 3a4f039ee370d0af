// SPDX-License-Identifier: BSD-3-Clause
#include "itaoShading.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>

namespace itao
{

namespace
{

#include "itaoColorMapTables.inc"

/// A colour table: n entries at t = i / (n - 1).
struct Table
{
  const float (*Colors)[3];
  int Size;
  const float* NaN;
};

Table TableOf(ColorMap map)
{
  switch (map)
  {
    case ColorMap::Viridis:
      return { ViridisTable, 256, ViridisNaN };
    case ColorMap::Inferno:
      return { InfernoTable, 256, InfernoNaN };
    case ColorMap::Grayscale:
      return { nullptr, 0, GrayscaleNaN };
    default:
      return { CoolToWarmTable, 257, CoolToWarmNaN };
  }
}

std::string Squeeze(const std::string& name)
{
  std::string s;
  for (unsigned char c : name)
  {
    if (c != ' ' && c != '-' && c != '_')
    {
      s += static_cast<char>(std::tolower(c));
    }
  }
  return s;
}

} // namespace

const char* ColorMapName(ColorMap map)
{
  switch (map)
  {
    case ColorMap::Viridis:
      return "Viridis";
    case ColorMap::Inferno:
      return "Inferno";
    case ColorMap::Grayscale:
      return "Grayscale";
    default:
      return "Cool to Warm";
  }
}

bool ColorMapFromName(const std::string& name, ColorMap& map)
{
  const std::string s = Squeeze(name);
  if (s == "cooltowarm")
    map = ColorMap::CoolToWarm;
  else if (s == "viridis")
    map = ColorMap::Viridis;
  else if (s == "inferno")
    map = ColorMap::Inferno;
  else if (s == "grayscale" || s == "greyscale")
    map = ColorMap::Grayscale;
  else
    return false;
  return true;
}

void NaNColor(ColorMap map, double rgb[3])
{
  const float* nan = TableOf(map).NaN;
  rgb[0] = nan[0], rgb[1] = nan[1], rgb[2] = nan[2];
}

void MapColor(ColorMap map, double t, double rgb[3])
{
  if (!std::isfinite(t))
  {
    NaNColor(map, rgb);
    return;
  }
  t = std::min(std::max(t, 0.0), 1.0);
  const Table table = TableOf(map);
  if (!table.Colors)
  {
    rgb[0] = rgb[1] = rgb[2] = t; // Grayscale
    return;
  }
  const double x = t * (table.Size - 1);
  const int i = std::min(static_cast<int>(x), table.Size - 2);
  const double f = x - i;
  for (int k = 0; k < 3; ++k)
  {
    rgb[k] = (1.0 - f) * table.Colors[i][k] + f * table.Colors[i + 1][k];
  }
}

bool FiniteRange(const std::vector<double>& values, double& lo, double& hi)
{
  bool any = false;
  double a = 0.0, b = 0.0;
  for (double v : values)
  {
    if (!std::isfinite(v))
    {
      continue;
    }
    a = any ? std::min(a, v) : v;
    b = any ? std::max(b, v) : v;
    any = true;
  }
  if (any)
  {
    lo = a;
    hi = b;
  }
  return any;
}

std::vector<double> MapScalars(
  const std::vector<double>& values, ColorMap map, double lo, double hi)
{
  const bool ranged = std::isfinite(lo) && std::isfinite(hi) && hi > lo;
  std::vector<double> rgb(3 * values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    const double v = values[i];
    const double t = !std::isfinite(v) ? v : ranged ? (v - lo) / (hi - lo) : 0.5;
    MapColor(map, t, &rgb[3 * i]);
  }
  return rgb;
}

std::vector<unsigned char> ShadeColors(const std::vector<double>& rgb, const std::vector<float>& ao)
{
  std::vector<unsigned char> out(3 * ao.size(), 0);
  for (std::size_t i = 0; i < ao.size(); ++i)
  {
    const double a = std::isfinite(ao[i]) ? std::min(std::max(double(ao[i]), 0.0), 1.0) : 0.0;
    for (std::size_t k = 3 * i; k < 3 * i + 3 && k < rgb.size(); ++k)
    {
      const double c = std::isfinite(rgb[k]) ? rgb[k] * a : 0.0;
      out[k] = static_cast<unsigned char>(std::lround(255.0 * std::min(std::max(c, 0.0), 1.0)));
    }
  }
  return out;
}

std::vector<unsigned char> ShadeScalars(const std::vector<double>& values,
  const std::vector<float>& ao, ColorMap map, double lo, double hi)
{
  return ShadeColors(MapScalars(values, map, lo, hi), ao);
}

void SampleImage(int width, int height, const std::vector<float>& image, double u, double v,
  double rgb[3])
{
  rgb[0] = rgb[1] = rgb[2] = 0.0;
  if (width <= 0 || height <= 0 ||
    image.size() < 3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height) ||
    !std::isfinite(u) || !std::isfinite(v))
  {
    return;
  }
  // Continuous pixel coordinates: x from the left, y from the top row, pixel
  // centres at integers.
  const double x = (u - std::floor(u)) * width - 0.5;
  const double y = (1.0 - (v - std::floor(v))) * height - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  auto wrap = [](long i, int n) { return static_cast<int>(((i % n) + n) % n); };
  const int i0 = wrap(static_cast<long>(fx), width), i1 = wrap(static_cast<long>(fx) + 1, width);
  const int j0 = wrap(static_cast<long>(fy), height), j1 = wrap(static_cast<long>(fy) + 1, height);
  auto texel = [&](int i, int j, int k) {
    return static_cast<double>(image[(static_cast<std::size_t>(j) * width + i) * 3 + k]);
  };
  for (int k = 0; k < 3; ++k)
  {
    rgb[k] = (1 - ty) * ((1 - tx) * texel(i0, j0, k) + tx * texel(i1, j0, k)) +
      ty * ((1 - tx) * texel(i0, j1, k) + tx * texel(i1, j1, k));
  }
}

} // namespace itao
