// SPDX-License-Identifier: BSD-3-Clause
#include "itaoPythonCompute.h"

#include "itaoClassicAO.h"
#include "itaoTexture.h"
#include "itaoTypes.h"
#include "itaoVisibility.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace itao
{
namespace python
{
namespace
{

/// Centre of the bounding box of the triangles' points, radius to the farthest.
bool BoundingSphere(const PythonSurface& s, double c[3], double& r)
{
  const std::size_t corners = 3 * s.NumberOfTriangles;
  if (corners == 0)
  {
    return false;
  }
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k)
  {
    lo[k] = std::numeric_limits<double>::max();
    hi[k] = -lo[k];
  }
  for (std::size_t i = 0; i < corners; ++i)
  {
    const double* x = s.Points + 3 * static_cast<std::size_t>(s.Triangles[i]);
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], x[k]);
      hi[k] = std::max(hi[k], x[k]);
    }
  }
  for (int k = 0; k < 3; ++k)
  {
    c[k] = 0.5 * (lo[k] + hi[k]);
  }
  double r2 = 0.0;
  for (std::size_t i = 0; i < corners; ++i)
  {
    const double* x = s.Points + 3 * static_cast<std::size_t>(s.Triangles[i]);
    r2 = std::max(r2,
      (x[0] - c[0]) * (x[0] - c[0]) + (x[1] - c[1]) * (x[1] - c[1]) + (x[2] - c[2]) * (x[2] - c[2]));
  }
  r = std::sqrt(r2);
  return r > 0.0 && std::isfinite(r);
}

/// The surface normalised to the unit bounding sphere, in floats.
SurfaceInput Normalise(const PythonSurface& s, const double c[3], double r)
{
  SurfaceInput in;
  in.NumberOfCells = s.NumberOfCells;
  in.Triangles.Points.resize(3 * s.NumberOfPoints);
  for (std::size_t p = 0; p < 3 * s.NumberOfPoints; p += 3)
  {
    for (int k = 0; k < 3; ++k)
    {
      const double t = (s.Points[p + k] - c[k]) / r;
      in.Triangles.Points[p + k] = std::isfinite(t) ? static_cast<float>(t) : 0.0f;
    }
  }
  in.Triangles.Triangles.assign(s.Triangles, s.Triangles + 3 * s.NumberOfTriangles);
  in.TriangleCell.assign(s.TriangleCell, s.TriangleCell + s.NumberOfTriangles);
  return in;
}

bool CreateBackends(int backend, int threads, std::unique_ptr<VisibilityBackend>& gl,
  std::unique_ptr<VisibilityBackend>& rt, std::string& error)
{
  std::string why;
  if (backend == 0 || backend == 2)
  {
    gl = CreateOSMesaBackend(why);
    if (!gl)
    {
      error = "OSMesa backend unavailable: " + why +
        " (the Embree backend works without it: Backend = Embree).";
      return false;
    }
  }
  if (backend == 3)
  {
    gl = CreateEGLBackend(why);
    if (!gl)
    {
      error = "EGL backend unavailable: " + why + " (the other backends work without it).";
      return false;
    }
  }
  if (backend == 1 || backend == 2)
  {
    rt = CreateEmbreeBackend(threads, why);
    if (!rt)
    {
      error = "Embree backend unavailable: " + why;
      return false;
    }
  }
  return true;
}

void ApplyPreview(Options& opt)
{
  if (opt.Importance != ImportanceMode::Custom)
  {
    opt.ViewpointSubdivision = std::min(opt.ViewpointSubdivision, 2);
  }
  opt.Resolution = std::min(opt.Resolution, 128);
}

} // namespace

bool Compute(const PythonSurface& surface, const PythonOptions& options,
  const ProgressCallback& progress, PythonResult& result, bool& aborted, std::string& error)
{
  static const char* const names[] = { "OSMesa", "Embree", "CrossCheck", "EGL" };
  aborted = false;
  result.BackendName = names[std::min(std::max(options.Backend, 0), 3)];
  if (!BoundingSphere(surface, result.Centre, result.Radius))
  {
    error = "The polygons have no extent (all points coincide): nothing to occlude.";
    return false;
  }
  const SurfaceInput in = Normalise(surface, result.Centre, result.Radius);
  Options opt = options.Engine;
  if (options.Preview)
  {
    ApplyPreview(opt);
  }
  if (!options.ColorTextureFileName.empty() && opt.ViewColors.empty())
  {
    EnvironmentTexture texture;
    if (texture.Load(options.ColorTextureFileName,
          static_cast<TextureMapping>(options.TextureMapping), options.TextureUpAxis,
          result.ColorError))
    {
      std::vector<double> dirs;
      std::vector<uint32_t> sphereTris;
      MakeIcosphere(opt.ViewpointSubdivision, dirs, sphereTris);
      opt.ViewColors = texture.SampleDirections(dirs);
    }
    else
    {
      result.ColorError = "ColorTextureFileName: " + result.ColorError;
    }
  }
  std::unique_ptr<VisibilityBackend> gl, rt;
  if (!CreateBackends(options.Backend, options.NumberOfThreads, gl, rt, error))
  {
    return false;
  }
  VisibilityBackend* primary = gl ? gl.get() : rt.get();
  VisibilityBackend* secondary = (gl && rt) ? rt.get() : nullptr;
  Result second;
  if (!RunAmbientOcclusion(in, opt, primary, secondary, progress, result.Channel,
        secondary ? &second : nullptr, secondary ? &result.Stats : nullptr, aborted, error))
  {
    return false;
  }
  result.CrossChecked = secondary != nullptr;
  result.PictureViewpoint =
    PictureViewpoint(result.Channel.ViewDirections, result.Channel.VMI, options.ViewUp);
  if (options.ComputeClassicAO)
  {
    ClassicAOOptions classic;
    classic.Samples = options.ClassicAOSamples;
    classic.MaxDistance = options.ClassicAOMaxDistance / result.Radius;
    classic.NumberOfThreads = options.NumberOfThreads;
    if (!ComputeClassicAO(in.Triangles, in.TriangleCell, in.NumberOfCells, classic,
          result.ClassicAO, result.ClassicAOError, [&](double) { return progress(1.0); }))
    {
      result.ClassicAO.clear();
      if (!progress(1.0))
      {
        aborted = true;
        error = "aborted";
        return false;
      }
    }
  }
  return true;
}

} // namespace python
} // namespace itao
