// SPDX-License-Identifier: BSD-3-Clause
#include "itaoTypes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace itao
{

namespace
{
void Normalize(double v[3])
{
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (n > 0)
  {
    v[0] /= n;
    v[1] /= n;
    v[2] /= n;
  }
}

void Cross(const double a[3], const double b[3], double c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
} // namespace

Camera MakeCamera(const double dir[3], double distance, Projection proj, int resolution)
{
  // Up hint: +Z unless the view is (nearly) along Z, then +Y (the
  // visibility cameras; their image orientation changes no measure).
  const double zUp[3] = { 0, 0, 1 };
  return MakeCamera(dir, distance, proj, resolution, zUp);
}

Camera MakeCamera(
  const double dir[3], double distance, Projection proj, int resolution, const double upHint[3])
{
  Camera cam;
  double d[3] = { dir[0], dir[1], dir[2] };
  Normalize(d);
  if (!(distance > 1.0))
  {
    distance = 1.0 + 1e-6;
  }
  for (int k = 0; k < 3; ++k)
  {
    cam.Eye[k] = distance * d[k];
    cam.Forward[k] = -d[k];
  }
  double hint[3] = { upHint[0], upHint[1], upHint[2] };
  Normalize(hint);
  if (!(std::fabs(hint[0] * d[0] + hint[1] * d[1] + hint[2] * d[2]) <= 0.999))
  {
    // Looking along the hint (or no hint): +Y, or +Z when looking along Y.
    const bool alongY = std::fabs(d[1]) > 0.999;
    hint[0] = 0.0;
    hint[1] = alongY ? 0.0 : 1.0;
    hint[2] = alongY ? 1.0 : 0.0;
  }
  Cross(cam.Forward, hint, cam.Right);
  Normalize(cam.Right);
  Cross(cam.Right, cam.Forward, cam.Up);
  Normalize(cam.Up);

  cam.Proj = proj;
  cam.Resolution = resolution;
  // The unit sphere spans [distance - 1, distance + 1] along Forward. Keep a
  // small margin so that no surface point is clipped by the near/far planes.
  const double margin = 1e-3;
  cam.Near = std::max(distance - 1.0 - margin, 1e-4 * distance);
  cam.Far = distance + 1.0 + margin;
  if (proj == Projection::Perspective)
  {
    // The cone from the eye tangent to the unit sphere has sin(half) = 1/d.
    cam.HalfExtent = 1.0 / std::sqrt(distance * distance - 1.0);
  }
  else
  {
    cam.HalfExtent = 1.0;
  }
  return cam;
}

bool ValidateScene(const Scene& scene, const std::string& prefix, std::string& error)
{
  if (scene.Points.size() % 3 != 0 || scene.Triangles.size() % 3 != 0)
  {
    error = prefix + "the scene's point or triangle array length is not a multiple of 3";
    return false;
  }
  const std::size_t numPoints = scene.GetNumberOfPoints();
  if (scene.GetNumberOfTriangles() >= std::numeric_limits<uint32_t>::max() ||
    numPoints >= std::numeric_limits<uint32_t>::max())
  {
    error = prefix + "the scene has too many triangles or points";
    return false;
  }
  for (const uint32_t index : scene.Triangles)
  {
    if (index >= numPoints)
    {
      error = prefix + "triangle point index " + std::to_string(index) + " out of range (" +
        std::to_string(numPoints) + " points)";
      return false;
    }
  }
  return true;
}

std::vector<double> PixelWeights(const Camera& cam, bool solidAngle)
{
  const int R = cam.Resolution;
  std::vector<double> w(static_cast<std::size_t>(R) * R, 1.0);
  if (!solidAngle)
  {
    return w;
  }
  const double pix = 2.0 * cam.HalfExtent / R; // pixel side on the image plane at distance 1
  if (cam.Proj == Projection::Orthographic)
  {
    std::fill(w.begin(), w.end(), pix * pix);
    return w;
  }
  // Solid angle of a pixel: the exact value for the rectangle [x0,x1]x[y0,y1] on the
  // plane at distance 1 is F(x1,y1) - F(x0,y1) - F(x1,y0) + F(x0,y0) with
  // F(x,y) = atan(x y / sqrt(1 + x^2 + y^2)).
  auto F = [](double x, double y) { return std::atan(x * y / std::sqrt(1.0 + x * x + y * y)); };
  std::vector<double> edges(R + 1);
  for (int i = 0; i <= R; ++i)
  {
    edges[i] = (2.0 * i / R - 1.0) * cam.HalfExtent;
  }
  for (int j = 0; j < R; ++j)
  {
    for (int i = 0; i < R; ++i)
    {
      const double x0 = edges[i], x1 = edges[i + 1], y0 = edges[j], y1 = edges[j + 1];
      w[static_cast<std::size_t>(j) * R + i] = F(x1, y1) - F(x0, y1) - F(x1, y0) + F(x0, y0);
    }
  }
  return w;
}

std::size_t IcosphereSize(int level)
{
  std::size_t n = 10;
  for (int i = 0; i < level; ++i)
  {
    n *= 4;
  }
  return n + 2;
}

std::size_t NearestDirection(const std::vector<double>& directions, const double d[3])
{
  std::size_t best = 0;
  double bestDot = -std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; 3 * v + 2 < directions.size(); ++v)
  {
    const double dot =
      directions[3 * v] * d[0] + directions[3 * v + 1] * d[1] + directions[3 * v + 2] * d[2];
    if (dot > bestDot)
    {
      bestDot = dot;
      best = v;
    }
  }
  return best;
}

namespace
{
/// The lowest finite `vmi` among the directions whose sine of elevation
/// (direction . unit up) is in [lo, hi]; -1 when there is none.
int LowestVMIInBand(const std::vector<double>& directions, const std::vector<double>& vmi,
  const double unitUp[3], double lo, double hi)
{
  int best = -1;
  for (std::size_t v = 0; 3 * v + 2 < directions.size() && v < vmi.size(); ++v)
  {
    const double s = directions[3 * v] * unitUp[0] + directions[3 * v + 1] * unitUp[1] +
      directions[3 * v + 2] * unitUp[2];
    if (s >= lo && s <= hi && std::isfinite(vmi[v]) && (best < 0 || vmi[v] < vmi[best]))
    {
      best = static_cast<int>(v);
    }
  }
  return best;
}
} // namespace

int PictureViewpoint(const std::vector<double>& directions, const std::vector<double>& vmi,
  const double up[3], double minElevation, double maxElevation)
{
  const double length = std::sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
  if (!(length > 0.0) || !std::isfinite(length))
  {
    return -1;
  }
  const double unitUp[3] = { up[0] / length, up[1] / length, up[2] / length };
  const double degree = std::acos(-1.0) / 180.0;
  int best = LowestVMIInBand(directions, vmi, unitUp, std::sin(minElevation * degree) - 1e-12,
    std::sin(maxElevation * degree) + 1e-12);
  if (best < 0)
  {
    best = LowestVMIInBand(directions, vmi, unitUp, 0.0, 1.0);
  }
  if (best < 0)
  {
    best = LowestVMIInBand(directions, vmi, unitUp, -1.0, 1.0);
  }
  return best;
}

void MakeIcosphere(int level, std::vector<double>& points, std::vector<uint32_t>& triangles)
{
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  points = { -1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, 0, 0, -1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, t, 0,
    -1, t, 0, 1, -t, 0, -1, -t, 0, 1 };
  triangles = { 0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7,
    6, 7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9,
    8, 1 };
  auto normalizeAll = [&points]() {
    for (std::size_t i = 0; i < points.size(); i += 3)
    {
      Normalize(&points[i]);
    }
  };
  normalizeAll();
  level = std::max(0, std::min(level, 8));
  for (int l = 0; l < level; ++l)
  {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoints;
    auto mid = [&](uint32_t a, uint32_t b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = midpoints.find(key);
      if (it != midpoints.end())
      {
        return it->second;
      }
      double m[3];
      for (int k = 0; k < 3; ++k)
      {
        m[k] = 0.5 * (points[3 * a + k] + points[3 * b + k]);
      }
      Normalize(m);
      const uint32_t id = static_cast<uint32_t>(points.size() / 3);
      points.insert(points.end(), m, m + 3);
      midpoints.emplace(key, id);
      return id;
    };
    std::vector<uint32_t> next;
    next.reserve(triangles.size() * 4);
    for (std::size_t i = 0; i < triangles.size(); i += 3)
    {
      const uint32_t a = triangles[i], b = triangles[i + 1], c = triangles[i + 2];
      const uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      const uint32_t tri[12] = { a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca };
      next.insert(next.end(), tri, tri + 12);
    }
    triangles.swap(next);
  }
}

} // namespace itao
