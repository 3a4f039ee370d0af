// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoPythonCompute.h
 * @brief The one call the Python extension makes into the VTK-free core: a
 *        triangulated surface in the input's own frame and the filter's
 *        options in, every result of the filter (per cell, per viewpoint,
 *        scalars) out.
 */
#ifndef itaoPythonCompute_h
#define itaoPythonCompute_h

#include "itaoEngine.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace itao
{
namespace python
{

/// A triangulated surface: points in any frame, triangles mapped to cells.
struct PythonSurface
{
  const double* Points = nullptr; ///< x, y, z per point
  std::size_t NumberOfPoints = 0;
  const uint32_t* Triangles = nullptr; ///< three point ids per triangle
  std::size_t NumberOfTriangles = 0;
  const uint32_t* TriangleCell = nullptr; ///< the cell of each triangle
  std::size_t NumberOfCells = 0;
};

/// The filter's options, its enums as the filter numbers them.
struct PythonOptions
{
  Options Engine;
  int Backend = 0; ///< 0 OSMesa, 1 Embree, 2 CrossCheck, 3 EGL
  int NumberOfThreads = 0;
  bool Preview = false;
  bool ComputeClassicAO = false;
  int ClassicAOSamples = 256;
  double ClassicAOMaxDistance = 0.0; ///< in the input's units, 0 = infinite
  double ViewUp[3] = { 0.0, 1.0, 0.0 };
  std::string ColorTextureFileName;
  int TextureMapping = 0;
  int TextureUpAxis = 4;
};

struct PythonResult
{
  Result Channel;
  std::vector<double> ClassicAO; ///< per cell, empty unless computed
  std::string ClassicAOError;    ///< why ClassicAO is empty although asked for
  std::string ColorError;        ///< why the colour AO is off although asked for
  double Centre[3] = { 0.0, 0.0, 0.0 };
  double Radius = 1.0;
  int PictureViewpoint = -1;
  std::string BackendName;
  bool CrossChecked = false;
  CrossCheckStats Stats;
};

/**
 * Runs the filter's computation on `surface`. Returns false with `error`
 * set on failure, and with `aborted` set too when `progress` returned false.
 */
bool Compute(const PythonSurface& surface, const PythonOptions& options,
  const ProgressCallback& progress, PythonResult& result, bool& aborted, std::string& error);

} // namespace python
} // namespace itao

#endif
