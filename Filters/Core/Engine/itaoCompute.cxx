// SPDX-License-Identifier: BSD-3-Clause
#include "itaoCompute.h"

#include "itaoClassicAO.h"
#include "itaoColorAO.h"
#include "itaoImportance.h"
#include "itaoPointValues.h"
#include "itaoSceneNormalization.h"
#include "itaoTypes.h"
#include "itaoVisibilityCache.h"
#include "itaoWeld.h"

#include <algorithm>
#include <cmath>
#include <new>
#include <numeric>
#include <sstream>
#include <utility>

namespace itao
{
namespace
{

/**
 * Calls `step` (which returns false with `error` set on failure); a
 * std::bad_alloc thrown inside it becomes false with `error` saying that
 * `what` ran out of memory.
 */
template <typename Step>
bool WithoutBadAlloc(const char* what, std::string& error, Step&& step)
{
  try
  {
    return step();
  }
  catch (const std::bad_alloc&)
  {
    error = std::string(what) + " ran out of memory";
    return false;
  }
}

void Tell(const std::function<void(const std::string&)>& sink, const std::string& text)
{
  if (sink)
  {
    sink(text);
  }
}

/// The directions of `points` (3 per point): from `centre` when given, else
/// the points themselves. False with `error` set when a point has none.
bool Directions(const std::vector<double>& points, const double* centre,
  std::vector<double>& directions, std::string& error)
{
  directions = points;
  for (std::size_t i = 0; i + 2 < directions.size(); i += 3)
  {
    double* x = &directions[i];
    if (centre)
    {
      for (int k = 0; k < 3; ++k)
      {
        x[k] -= centre[k];
      }
    }
    const double len = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    if (!(len > 0.0) || !std::isfinite(len))
    {
      error = "point " + std::to_string(i / 3) +
        " of the viewpoint input has no direction (at the centre, or not finite)";
      return false;
    }
  }
  return true;
}

/// Checks the lengths and index ranges of `s`; false with `error` set.
bool CheckSurface(const Surface& s, std::string& error)
{
  const std::size_t np = s.Points.size() / 3;
  const std::size_t nt = s.Triangles.size() / 3;
  const std::size_t nc = s.NumberOfCells ? s.NumberOfCells : nt;
  if (s.Points.size() % 3 || s.Triangles.size() % 3)
  {
    error = "Surface: the length of Points or Triangles is not a multiple of 3";
  }
  else if (!s.TriangleCell.empty() && s.TriangleCell.size() != nt)
  {
    error = "Surface: TriangleCell has " + std::to_string(s.TriangleCell.size()) +
      " values for " + std::to_string(nt) + " triangles";
  }
  else if (nc > 0xFFFFFFFEull || np > 0xFFFFFFFFull)
  {
    error = "More than 2^32 - 2 cells or 2^32 points are not supported.";
  }
  else if (std::any_of(s.Triangles.begin(), s.Triangles.end(), [np](uint32_t p) { return p >= np; }))
  {
    error = "Surface: a triangle's point index is out of range (" + std::to_string(np) + " points)";
  }
  else if (std::any_of(
             s.TriangleCell.begin(), s.TriangleCell.end(), [nc](uint32_t c) { return c >= nc; }))
  {
    error = "Surface: a triangle's cell is out of range (" + std::to_string(nc) + " cells)";
  }
  else if (!s.CellOffsets.empty() &&
    (s.CellOffsets.size() != nc + 1 || s.CellOffsets.front() != 0 ||
      !std::is_sorted(s.CellOffsets.begin(), s.CellOffsets.end()) ||
      s.CellOffsets.back() != s.CellConnectivity.size() ||
      std::any_of(s.CellConnectivity.begin(), s.CellConnectivity.end(),
        [np](uint32_t p) { return p >= np; })))
  {
    error = "Surface: CellOffsets must hold NumberOfCells + 1 increasing offsets from 0 to the "
            "length of CellConnectivity, whose point indices must be in range";
  }
  else
  {
    return true;
  }
  return false;
}

/// The area of each cell: the sum of its triangles' areas, in triangle order.
std::vector<double> CellAreas(const Surface& s, const std::vector<uint32_t>& triangleCell,
  std::size_t numberOfCells)
{
  std::vector<double> area(numberOfCells, 0.0);
  const double* x = s.Points.data();
  for (std::size_t t = 0; t < triangleCell.size(); ++t)
  {
    const uint32_t* ids = &s.Triangles[3 * t];
    double a = 0.0;
    KeepTriangle(x + 3 * std::size_t(ids[0]), x + 3 * std::size_t(ids[1]),
      x + 3 * std::size_t(ids[2]), a);
    area[triangleCell[t]] += a;
  }
  return area;
}

/// Colour AO from ComputeOptions::ColorTexture, when no colours are given.
void SampleTextureColors(const ComputeOptions& options, const Services& services, Options& opt)
{
  const ColorTextureSettings& t = options.ColorTexture;
  if (t.FileName.empty() || !opt.ViewColors.empty())
  {
    return;
  }
  EnvironmentTexture texture;
  std::string error;
  if (!WithoutBadAlloc("loading the texture", error,
        [&] { return texture.Load(t.FileName, t.Mapping, t.UpAxis, error); }))
  {
    Tell(services.Error,
      "ColorTextureFileName: " + error + " (no colour AO; the other arrays are computed).");
    return;
  }
  std::vector<double> dirs;
  std::vector<uint32_t> sphereTris;
  MakeIcosphere(opt.ViewpointSubdivision, dirs, sphereTris);
  opt.ViewColors = texture.SampleDirections(dirs);
}

/**
 * The engine on the backends of `options` (or on the visibility that the
 * cache holds). Returns false with `error` set, or result.Aborted.
 */
bool RunChannel(const PreparedSurface& surface, const ComputeOptions& options, const Options& opt,
  const Services& services, ComputeResult& result, std::string& error)
{
  VisibilityCache* cache = services.Cache;
  const BackendKind kind = ResolveBackendKind(options.Backend);
  const bool keeps = cache && options.ReuseVisibility && kind != BackendKind::CrossCheck;
  const std::string backendName = BackendKindName(kind);
  if (cache && !keeps)
  {
    cache->Release();
  }
  Backends backends;
  std::vector<std::string> errors;
  if (!(keeps && cache->Holds(surface.Normalized, opt, backendName)) &&
    !CreateBackends(kind, options.NumberOfThreads, backends, errors))
  {
    for (std::size_t i = 0; i + 1 < errors.size(); ++i)
    {
      Tell(services.Error, errors[i]);
    }
    error = errors.empty() ? "no backend" : errors.back();
    return false;
  }
  VisibilityBackend* primary = backends.Primary.get();
  VisibilityBackend* secondary = backends.Secondary.get();
  Result second;
  bool aborted = false;
  EngineServices engine;
  engine.Primary = primary;
  engine.Secondary = secondary;
  engine.SecondaryResult = secondary ? &second : nullptr;
  engine.Stats = secondary ? &result.CrossCheck : nullptr;
  engine.Cache = keeps ? cache : nullptr;
  engine.BackendName = backendName;
  engine.Progress = services.Progress;
  engine.NumberOfThreads = options.NumberOfThreads;
  engine.Aborted = &aborted;
  const bool ran = WithoutBadAlloc("The visibility and information computation", error,
    [&] { return itao::RunEngine(surface.Normalized, opt, engine, result.Channel, error); });
  result.Aborted = !ran && aborted;
  result.CrossChecked = ran && secondary;
  return ran;
}

/// ComputeResult::ClassicAO; false (result.Aborted) only on an abort.
bool RunClassicAO(const PreparedSurface& surface, const ComputeOptions& options,
  const Services& services, ComputeResult& result)
{
  ClassicAOOptions classic;
  classic.Samples = options.ClassicAO.Samples;
  classic.MaxDistance = options.ClassicAO.MaxDistance / surface.Radius;
  classic.NumberOfThreads = options.NumberOfThreads;
  const auto shouldAbort = [&services] { return services.ShouldAbort && services.ShouldAbort(); };
  const SurfaceInput& in = surface.Normalized;
  std::string error;
  if (WithoutBadAlloc("ClassicAO", error, [&] {
        return ComputeClassicAO(in.Triangles, in.TriangleCell, in.NumberOfCells, classic,
          result.ClassicAO, error, [&](double) { return !shouldAbort(); });
      }))
  {
    return true;
  }
  result.ClassicAO.clear();
  if (shouldAbort())
  {
    result.Aborted = true;
    return false;
  }
  Tell(services.Error, error + " (no ClassicAO; the other arrays are computed).");
  return true;
}

/// The warnings about a finished run: nothing seen, backends that disagree.
void WarnAboutResult(const ComputeResult& result, const Services& services)
{
  const std::vector<double>& seen = result.Channel.VisibleArea;
  if (std::none_of(seen.begin(), seen.end(), [](double a) { return a > 0.0; }))
  {
    Tell(services.Warning, "No viewpoint sees any cell of the mesh: PMI is NaN everywhere.");
  }
}

void WarnAboutCrossCheck(const ComputeResult& result, const Services& services)
{
  if (result.CrossChecked && result.CrossCheck.PixelAgreement < 0.99)
  {
    std::ostringstream text;
    text << "OSMesa and Embree agree on only " << 100.0 * result.CrossCheck.PixelAgreement
         << "% of the covered pixels (expected >= 99%).";
    Tell(services.Warning, text.str());
  }
}

/// ComputeResult::PointPMI and PointInformationAO from the surface's cells.
void ComputePointValues(const PreparedSurface& surface, ComputeResult& result)
{
  const Surface& s = *surface.Source;
  const std::vector<uint32_t> weld = WeldPoints(s.Points);
  const std::size_t np = s.Points.size() / 3;
  auto forEachCell = [&s](auto&& f) {
    for (std::size_t c = 0; c + 1 < s.CellOffsets.size(); ++c)
    {
      f(c, std::size_t(s.CellOffsets[c + 1] - s.CellOffsets[c]),
        s.CellConnectivity.data() + s.CellOffsets[c]);
    }
  };
  const Result& r = result.Channel;
  std::vector<double> ao(r.AmbientOcclusion.begin(), r.AmbientOcclusion.end());
  for (std::size_t i = 0; i < ao.size(); ++i)
  {
    if (!std::isfinite(r.PMI[i]))
    {
      ao[i] = std::numeric_limits<double>::quiet_NaN(); // excluded from the average
    }
  }
  result.PointPMI = CellToPointValues(np, weld, surface.CellArea, r.PMI, forEachCell);
  result.PointInformationAO =
    FiniteOrZero(CellToPointValues(np, weld, surface.CellArea, ao, forEachCell));
}

} // namespace

Options EngineOptions(const ComputeOptions& options)
{
  Options opt = options.Engine;
  if (options.Preview)
  {
    if (opt.Importance != ImportanceMode::Custom)
    {
      opt.ViewpointSubdivision = std::min(opt.ViewpointSubdivision, 2);
    }
    opt.Resolution = std::min(opt.Resolution, 128);
  }
  return opt;
}

bool PrepareSurface(
  const Surface& surface, const Services& services, PreparedSurface& prepared, std::string& error)
{
  prepared = PreparedSurface();
  prepared.Source = &surface;
  if (!CheckSurface(surface, error))
  {
    return false;
  }
  if (surface.Triangles.empty())
  {
    return true;
  }
  if (!BoundingSphere(surface.Points, surface.Triangles, prepared.Centre, prepared.Radius))
  {
    Tell(services.Warning, "The polygons have no extent (all points coincide): nothing to occlude.");
    prepared.Centre[0] = prepared.Centre[1] = prepared.Centre[2] = 0.0;
    prepared.Radius = 1.0;
    return true;
  }
  SurfaceInput& in = prepared.Normalized;
  const std::size_t nt = surface.Triangles.size() / 3;
  in.NumberOfCells = surface.NumberOfCells ? surface.NumberOfCells : nt;
  in.Triangles.Points = NormalizePoints(surface.Points, prepared.Centre, prepared.Radius);
  in.Triangles.Triangles = surface.Triangles;
  in.TriangleCell = surface.TriangleCell;
  if (in.TriangleCell.empty())
  {
    in.TriangleCell.resize(nt);
    std::iota(in.TriangleCell.begin(), in.TriangleCell.end(), 0u);
  }
  if (!surface.CellOffsets.empty())
  {
    prepared.CellArea = CellAreas(surface, in.TriangleCell, in.NumberOfCells);
  }
  prepared.HasSurface = true;
  return true;
}

bool Compute(const PreparedSurface& surface, const ComputeOptions& options,
  const Services& services, ComputeResult& result, std::string& error)
{
  result = ComputeResult();
  std::copy(surface.Centre, surface.Centre + 3, result.Centre);
  result.Radius = surface.Radius;
  result.BackendName = BackendKindName(options.Backend);
  if (!surface.HasSurface)
  {
    return true;
  }
  result.BackendName = BackendKindName(ResolveBackendKind(options.Backend));
  Options opt = EngineOptions(options);
  if (opt.Importance == ImportanceMode::Custom && opt.CustomWeights.empty())
  {
    error = "ImportanceMode is Custom but there are no weights (one per viewpoint).";
    return false;
  }
  SampleTextureColors(options, services, opt);
  if (!RunChannel(surface, options, opt, services, result, error))
  {
    return false;
  }
  result.Computed = true;
  WarnAboutResult(result, services);
  if (options.ClassicAO.Enabled && !RunClassicAO(surface, options, services, result))
  {
    error = "aborted";
    return false;
  }
  WarnAboutCrossCheck(result, services);
  result.PictureViewpoint =
    PictureViewpoint(result.Channel.ViewDirections, result.Channel.VMI, options.ViewUp);
  if (surface.Source && !surface.Source->CellOffsets.empty())
  {
    ComputePointValues(surface, result);
  }
  return true;
}

bool Compute(const Surface& surface, const ComputeOptions& options, const Services& services,
  ComputeResult& result, std::string& error)
{
  PreparedSurface prepared;
  result = ComputeResult();
  return PrepareSurface(surface, services, prepared, error) &&
    Compute(prepared, options, services, result, error);
}

bool CustomWeightsFromPoints(const std::vector<double>& points,
  const std::vector<double>& importance, const double* centre, int level,
  std::vector<double>& weights, std::string& error)
{
  const std::size_t n = points.size() / 3;
  std::vector<double> directions;
  if (!CheckCustomWeights(importance, n, error) || !Directions(points, centre, directions, error))
  {
    return false;
  }
  std::vector<double> dirs;
  std::vector<uint32_t> tris;
  MakeIcosphere(level, dirs, tris);
  weights.assign(dirs.size() / 3, 0.0);
  for (std::size_t i = 0; i < n; ++i)
  {
    weights[NearestDirection(dirs, &directions[3 * i])] += importance[i];
  }
  return true;
}

bool ViewColorsFromPositions(const std::vector<double>& points, const std::vector<double>& rgb,
  const double* centre, int level, std::vector<double>& viewColors, std::string& error)
{
  std::vector<double> directions, dirs;
  std::vector<uint32_t> tris;
  if (!Directions(points, centre, directions, error))
  {
    return false;
  }
  MakeIcosphere(level, dirs, tris);
  return ViewColorsFromPoints(dirs, directions, rgb, viewColors, error);
}

} // namespace itao
