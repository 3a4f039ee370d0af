// SPDX-License-Identifier: BSD-3-Clause
#include "itaoClassicAO.h"
#include "itaoEmbreeScene.h"
#include "itaoParallel.h"
#include "itaoEmbreeUtilities.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace itao
{
namespace
{

const double Pi = 3.14159265358979323846;

uint64_t SplitMix64(uint64_t x)
{
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double RadicalInverse2(uint32_t i)
{
  i = (i << 16) | (i >> 16);
  i = ((i & 0x00FF00FFu) << 8) | ((i & 0xFF00FF00u) >> 8);
  i = ((i & 0x0F0F0F0Fu) << 4) | ((i & 0xF0F0F0F0u) >> 4);
  i = ((i & 0x33333333u) << 2) | ((i & 0xCCCCCCCCu) >> 2);
  i = ((i & 0x55555555u) << 1) | ((i & 0xAAAAAAAAu) >> 1);
  return i * (1.0 / 4294967296.0);
}

/// Orthonormal basis (t, b, n) around the unit vector n (Duff et al. 2017).
void Basis(const double n[3], double t[3], double b[3])
{
  const double sign = std::copysign(1.0, n[2]);
  const double a = -1.0 / (sign + n[2]);
  const double c = n[0] * n[1] * a;
  t[0] = 1.0 + sign * n[0] * n[0] * a;
  t[1] = sign * c;
  t[2] = -sign * n[0];
  b[0] = c;
  b[1] = sign + n[1] * n[1] * a;
  b[2] = -n[1];
}

struct CellFrame
{
  double Centroid[3] = { 0, 0, 0 };
  double Normal[3] = { 0, 0, 0 };
  bool Valid = false;
};

/// Checks the scene and that `triangleCell` maps each triangle to a cell.
bool ValidateInput(const Scene& scene, const std::vector<uint32_t>& triangleCell,
  std::size_t numberOfCells, std::string& error)
{
  if (triangleCell.size() != scene.GetNumberOfTriangles() || scene.Points.size() % 3 ||
    scene.Triangles.size() % 3)
  {
    error = "ClassicAO: the triangle-to-cell map does not match the scene";
    return false;
  }
  if (!ValidateScene(scene, "ClassicAO: ", error))
  {
    return false;
  }
  for (uint32_t c : triangleCell)
  {
    if (c >= numberOfCells)
    {
      error = "ClassicAO: triangle cell index out of range";
      return false;
    }
  }
  return true;
}

/// Half the diagonal of the box of the triangles' corners. Only those: a
/// point that no triangle uses may be non-finite or huge (the filter skips its
/// cells), and an infinite radius would put every ray's origin at infinity
/// (Embree asserts on it).
double TriangleBoxRadius(const Scene& scene)
{
  double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
  for (std::size_t i = 0; i < scene.Triangles.size(); ++i)
  {
    const std::size_t p = scene.Triangles[i];
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], double(scene.Points[3 * p + k]));
      hi[k] = std::max(hi[k], double(scene.Points[3 * p + k]));
    }
  }
  return 0.5 *
    std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
      (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

/// Per cell: the area-weighted centroid and the unit normal of its
/// triangles; not Valid where the cell has no area or no normal.
std::vector<CellFrame> CellFrames(
  const Scene& scene, const std::vector<uint32_t>& triangleCell, std::size_t numberOfCells)
{
  std::vector<CellFrame> frames(numberOfCells);
  std::vector<double> area(numberOfCells, 0.0);
  for (std::size_t t = 0; t < scene.GetNumberOfTriangles(); ++t)
  {
    const float* a = &scene.Points[3 * scene.Triangles[3 * t]];
    const float* b = &scene.Points[3 * scene.Triangles[3 * t + 1]];
    const float* c = &scene.Points[3 * scene.Triangles[3 * t + 2]];
    double n[3];
    scene.TriangleCross(t, n);
    const double w = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    CellFrame& f = frames[triangleCell[t]];
    for (int k = 0; k < 3; ++k)
    {
      f.Centroid[k] += w * (double(a[k]) + b[k] + c[k]) / 3.0;
      f.Normal[k] += n[k];
    }
    area[triangleCell[t]] += w;
  }
  for (std::size_t o = 0; o < numberOfCells; ++o)
  {
    CellFrame& f = frames[o];
    const double len =
      std::sqrt(f.Normal[0] * f.Normal[0] + f.Normal[1] * f.Normal[1] + f.Normal[2] * f.Normal[2]);
    if (!(area[o] > 0.0) || !(len > 0.0) || !std::isfinite(len))
    {
      continue; // NaN: no surface to stand on
    }
    for (int k = 0; k < 3; ++k)
    {
      f.Centroid[k] /= area[o];
      f.Normal[k] /= len;
    }
    f.Valid = true;
  }
  return frames;
}

} // namespace

void ClassicAODirections(int samples, double r1, double r2, std::vector<double>& dirs)
{
  const int n = std::max(1, samples);
  dirs.resize(3 * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
  {
    double u1 = (i + 0.5) / n + r1;
    double u2 = RadicalInverse2(static_cast<uint32_t>(i)) + r2;
    u1 -= std::floor(u1);
    u2 -= std::floor(u2);
    // Malley: uniform on the unit disc, lifted to the hemisphere.
    const double r = std::sqrt(u1);
    const double phi = 2.0 * Pi * u2;
    dirs[3 * i] = r * std::cos(phi);
    dirs[3 * i + 1] = r * std::sin(phi);
    dirs[3 * i + 2] = std::sqrt(std::max(0.0, 1.0 - u1));
  }
}

namespace
{

/// Traces the hemisphere rays of the cells of one scene.
class HemisphereTracer
{
public:
  HemisphereTracer(RTCScene scene, const ClassicAOOptions& options, double radius)
    : Scene(scene)
    , Samples(std::max(1, options.Samples))
    , TFar(options.MaxDistance > 0.0 ? static_cast<float>(options.MaxDistance)
                                     : std::numeric_limits<float>::infinity())
    , Offset(options.RayOffset * (radius > 0.0 ? radius : 1.0))
    , Seed(options.Seed)
  {
  }

  /// Classic AO of cell `o` with frame `f`: the open fraction of the
  /// hemisphere around the normal, or of the one around its opposite where
  /// that is larger. `local` is scratch space for the directions.
  double CellAO(std::size_t o, const CellFrame& f, std::vector<double>& local,
    RTCIntersectContext& context) const
  {
    const uint64_t h1 = SplitMix64(this->Seed ^ (0xD1B54A32D192ED03ull * (o + 1)));
    const uint64_t h2 = SplitMix64(h1);
    ClassicAODirections(this->Samples, (h1 >> 11) * (1.0 / 9007199254740992.0),
      (h2 >> 11) * (1.0 / 9007199254740992.0), local);
    double a = this->OpenFraction(f, 1.0, local, context);
    if (a < 1.0)
    {
      a = std::max(a, this->OpenFraction(f, -1.0, local, context));
    }
    return a;
  }

private:
  /// Fraction of the rays from `f`'s hemisphere around side * normal that escape.
  double OpenFraction(const CellFrame& f, double side, const std::vector<double>& local,
    RTCIntersectContext& context) const
  {
    const double n[3] = { side * f.Normal[0], side * f.Normal[1], side * f.Normal[2] };
    double t[3], b[3];
    Basis(n, t, b);
    const float org[3] = { static_cast<float>(f.Centroid[0] + this->Offset * n[0]),
      static_cast<float>(f.Centroid[1] + this->Offset * n[1]),
      static_cast<float>(f.Centroid[2] + this->Offset * n[2]) };
    int open = 0;
    RTCRay16 rays;
    int valid[16];
    for (int start = 0; start < this->Samples; start += 16)
    {
      const int count = std::min(16, this->Samples - start);
      for (int k = 0; k < 16; ++k)
      {
        valid[k] = k < count ? -1 : 0;
        const double* d = &local[3 * static_cast<std::size_t>(k < count ? start + k : start)];
        rays.org_x[k] = org[0];
        rays.org_y[k] = org[1];
        rays.org_z[k] = org[2];
        rays.dir_x[k] = static_cast<float>(d[0] * t[0] + d[1] * b[0] + d[2] * n[0]);
        rays.dir_y[k] = static_cast<float>(d[0] * t[1] + d[1] * b[1] + d[2] * n[1]);
        rays.dir_z[k] = static_cast<float>(d[0] * t[2] + d[1] * b[2] + d[2] * n[2]);
        rays.tnear[k] = 0.0f;
        rays.tfar[k] = this->TFar;
        rays.time[k] = 0.0f;
        rays.mask[k] = 0xFFFFFFFFu;
        rays.id[k] = static_cast<unsigned>(k);
        rays.flags[k] = 0;
      }
      rtcOccluded16(valid, this->Scene, &context, &rays);
      for (int k = 0; k < count; ++k)
      {
        // An occluded ray comes back with tfar = -inf.
        open += rays.tfar[k] >= 0.0f ? 1 : 0;
      }
    }
    return static_cast<double>(open) / this->Samples;
  }

  RTCScene Scene;
  int Samples;
  float TFar;
  double Offset;
  uint64_t Seed;
};

/**
 * ao[o] = tracer.CellAO of every valid frame, in chunks of cells shared out
 * over `numberOfThreads` threads; the calling thread reports `progress`
 * after each of its chunks. Returns false when `progress` asked to stop.
 */
bool TraceCells(const HemisphereTracer& tracer, const std::vector<CellFrame>& frames,
  int numberOfThreads, const std::function<bool(double)>& progress, std::vector<double>& ao)
{
  constexpr std::size_t Chunk = 64;
  const std::size_t numberOfCells = frames.size();
  const int threads = static_cast<int>(std::min<std::size_t>(
    ResolveThreadCount(numberOfThreads), std::max<std::size_t>(1, numberOfCells / Chunk + 1)));
  // Fewer threads than asked when some cannot start: the work is shared by those that did.
  ThreadPool pool(threads, ThreadPool::StartFailure::RunWithFewer);
  std::vector<std::vector<double>> local(pool.GetNumberOfThreads());
  std::atomic<bool> abort{ false };
  ParallelFor(pool, numberOfCells, Chunk, [&](std::size_t begin, std::size_t end, int participant) {
    if (abort.load(std::memory_order_relaxed))
    {
      return;
    }
    ScopedDenormalsOff denormals;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    for (std::size_t o = begin; o < end; ++o)
    {
      if (frames[o].Valid)
      {
        ao[o] = tracer.CellAO(o, frames[o], local[participant], context);
      }
    }
    if (participant == 0 && progress && !progress(std::min(1.0, double(end) / numberOfCells)))
    {
      abort = true;
    }
  });
  return !abort;
}

} // namespace

bool ComputeClassicAO(const Scene& scene, const std::vector<uint32_t>& triangleCell,
  std::size_t numberOfCells, const ClassicAOOptions& options, std::vector<double>& ao,
  std::string& error, const std::function<bool(double)>& progress)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ao.assign(numberOfCells, nan);
  if (!ValidateInput(scene, triangleCell, numberOfCells, error))
  {
    return false;
  }
  if (scene.GetNumberOfTriangles() == 0 || numberOfCells == 0)
  {
    return true;
  }
  const std::vector<CellFrame> frames = CellFrames(scene, triangleCell, numberOfCells);
  EmbreeScene embree("ClassicAO: Embree ");
  if (!embree.CreateDevice(error) || !embree.Build(scene, nullptr, error))
  {
    return false;
  }
  const HemisphereTracer tracer(embree.GetScene(), options, TriangleBoxRadius(scene));
  if (!TraceCells(tracer, frames, options.NumberOfThreads, progress, ao))
  {
    ao.assign(numberOfCells, nan);
    error = "aborted";
    return false;
  }
  return true;
}

} // namespace itao
