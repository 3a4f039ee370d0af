// SPDX-License-Identifier: BSD-3-Clause
#include "itaoEngine.h"

#include "itaoEngineRun.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace itao
{

namespace
{

/// The low 21 bits of x, spread to every third bit (of 63).
uint64_t SpreadBits(uint64_t x)
{
  x &= 0x1FFFFFu;
  x = (x | x << 32) & 0x1F00000000FFFFull;
  x = (x | x << 16) & 0x1F0000FF0000FFull;
  x = (x | x << 8) & 0x100F00F00F00F00Full;
  x = (x | x << 4) & 0x10C30C30C30C30C3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

constexpr int KeyBits = 10; ///< per axis
constexpr uint32_t NoTriangle = uint32_t(1) << (3 * KeyBits);

/**
 * Each cell's key, from the centroid of its first triangle in the cube
 * [-1, 1]^3 around the scene's unit sphere (points outside it, which a
 * normalised scene has none of, are clamped to its faces), on a grid of
 * 1024^3 (finer than the triangles of a few million); cells without a
 * triangle get the largest key, NoTriangle (and so come last).
 */
std::vector<uint32_t> CellKeys(const SurfaceInput& in)
{
  const Scene& scene = in.Triangles;
  const std::size_t nt = scene.GetNumberOfTriangles();
  const std::size_t np = scene.GetNumberOfPoints();
  const float* pts = scene.Points.data();
  std::vector<uint32_t> key(in.NumberOfCells, NoTriangle);
  for (std::size_t t = 0; t < nt; ++t)
  {
    const uint32_t cell = in.TriangleCell[t];
    if (key[cell] != NoTriangle)
    {
      continue;
    }
    const uint32_t* tri = &scene.Triangles[3 * t];
    uint64_t code = 0;
    for (int k = 0; k < 3; ++k)
    {
      double c = 0.0;
      for (int q = 0; q < 3; ++q)
      {
        c += tri[q] < np ? pts[3 * tri[q] + k] : 0.0f;
      }
      double u = 0.5 * (c / 3.0 + 1.0);
      u = std::isfinite(u) ? std::min(1.0, std::max(0.0, u)) : 0.0;
      code |= SpreadBits(static_cast<uint64_t>(u * ((1 << KeyBits) - 1))) << k;
    }
    key[cell] = static_cast<uint32_t>(code);
  }
  return key;
}

/// The cells by key, ties in their old order (deterministic): a stable
/// radix sort, three digits of 11 bits (the 31 bits of the keys).
std::vector<uint32_t> SortByKey(const std::vector<uint32_t>& key)
{
  const std::size_t nc = key.size();
  std::vector<uint32_t> order(nc);
  std::iota(order.begin(), order.end(), 0u);
  constexpr int Digit = 11;
  constexpr std::size_t Buckets = std::size_t(1) << Digit;
  std::vector<uint32_t> from(nc);
  std::vector<std::size_t> count(Buckets);
  for (int shift = 0; shift < 3 * KeyBits + 1; shift += Digit)
  {
    from.swap(order);
    std::fill(count.begin(), count.end(), std::size_t(0));
    for (const uint32_t c : from)
    {
      ++count[(key[c] >> shift) & (Buckets - 1)];
    }
    std::size_t sum = 0;
    for (std::size_t& x : count)
    {
      const std::size_t n = x;
      x = sum;
      sum += n;
    }
    for (const uint32_t c : from)
    {
      order[count[(key[c] >> shift) & (Buckets - 1)]++] = c;
    }
  }
  return order;
}

/// `in`'s triangles by new cell, each cell's in their old order (a counting sort), into `out`.
void SortTriangles(
  const SurfaceInput& in, const std::vector<uint32_t>& oldCell, SurfaceInput& out)
{
  const Scene& scene = in.Triangles;
  const std::size_t nt = scene.GetNumberOfTriangles();
  const std::size_t nc = in.NumberOfCells;
  std::vector<uint32_t> newCell(nc);
  for (std::size_t c = 0; c < nc; ++c)
  {
    newCell[oldCell[c]] = static_cast<uint32_t>(c);
  }
  std::vector<std::size_t> first(nc + 1, 0);
  for (const uint32_t c : in.TriangleCell)
  {
    ++first[newCell[c] + 1];
  }
  for (std::size_t c = 0; c < nc; ++c)
  {
    first[c + 1] += first[c];
  }
  out.Triangles.Points = scene.Points;
  out.Triangles.Triangles.resize(scene.Triangles.size());
  out.TriangleCell.resize(nt);
  out.NumberOfCells = nc;
  for (std::size_t t = 0; t < nt; ++t)
  {
    const uint32_t c = newCell[in.TriangleCell[t]];
    const std::size_t to = first[c]++;
    std::copy(&scene.Triangles[3 * t], &scene.Triangles[3 * t] + 3, &out.Triangles.Triangles[3 * to]);
    out.TriangleCell[to] = c;
  }
}

} // namespace

bool ReorderSpatially(const SurfaceInput& in, SurfaceInput& out, std::vector<uint32_t>& oldCell)
{
  const Scene& scene = in.Triangles;
  const std::size_t nc = in.NumberOfCells;
  if (scene.Points.size() % 3 != 0 || scene.Triangles.size() % 3 != 0 ||
    in.TriangleCell.size() != scene.GetNumberOfTriangles() ||
    nc > std::numeric_limits<uint32_t>::max())
  {
    return false; // (the backends report what is wrong with the arrays)
  }
  for (const uint32_t c : in.TriangleCell)
  {
    if (c >= nc)
    {
      return false;
    }
  }
  oldCell = SortByKey(CellKeys(in));
  SortTriangles(in, oldCell, out);
  return true;
}

bool RunEngine(const SurfaceInput& input, const Options& options, const EngineServices& services,
  Result& result, std::string& error)
{
  if (services.Aborted)
  {
    *services.Aborted = false;
  }
  EngineRun run(input, options, services, result, error);
  const bool ok = run.Execute();
  if (services.Aborted)
  {
    *services.Aborted = run.WasAborted();
  }
  return ok;
}

} // namespace itao
