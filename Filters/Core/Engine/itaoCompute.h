// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoCompute.h
 * @brief The one VTK-free entry point of ITAO: a triangulated surface in,
 *        the information channel's per-cell and per-viewpoint results out.
 *
 * Compute does, in order:
 *  1. scene normalisation: the bounding sphere of the triangles' points (in
 *     double), the points mapped to the unit sphere and stored as float
 *     (PrepareSurface);
 *  2. the viewpoint colours from a texture (ComputeOptions::ColorTexture);
 *  3. the backends through itaoBackendFactory.h, unless the visibility cache
 *     (Services::Cache) holds this run's visibility;
 *  4. the engine (itaoEngine.h), with the cross-check when two backends run;
 *  5. classic AO (ComputeOptions::ClassicAO);
 *  6. the picture viewpoint (itao::PictureViewpoint about ViewUp) and, when
 *     the surface gives its cells' points, the point values.
 *
 * Front-ends (the VTK filter, the command line, the Python binding) turn
 * their data into a Surface and ComputeOptions, and the ComputeResult into
 * their outputs. A front-end that needs the bounding sphere before the run
 * (to turn viewpoint positions into directions) calls PrepareSurface, then
 * Compute on the PreparedSurface.
 */
#ifndef itaoCompute_h
#define itaoCompute_h

#include "itaoBackendFactory.h"
#include "itaoEngine.h"
#include "itaoTexture.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace itao
{

class VisibilityCache;

/// A triangulated surface in any frame (it is normalised inside).
struct Surface
{
  /// x, y, z per point, double; points that no triangle uses are allowed.
  std::vector<double> Points;
  /// Three point indices per triangle (each < number of points). Zero-area
  /// triangles (KeepTriangle, itaoSceneNormalization.h) are best left out.
  std::vector<uint32_t> Triangles;
  /// The cell of each triangle (< NumberOfCells); empty: triangle t is cell t.
  std::vector<uint32_t> TriangleCell;
  /// Number of cells; 0: one cell per triangle. Cells without a triangle
  /// get NaN PMI.
  std::size_t NumberOfCells = 0;
  /**
   * Optional, for point values (ComputeResult::PointPMI and
   * PointInformationAO): the points of each cell, VTK-style, cell c's in
   * CellConnectivity[CellOffsets[c] .. CellOffsets[c + 1]). Empty: no point
   * values. When given, CellOffsets has NumberOfCells + 1 entries.
   */
  std::vector<uint32_t> CellOffsets;
  std::vector<uint32_t> CellConnectivity;
};

/// The surface normalised for the engine (PrepareSurface).
struct PreparedSurface
{
  SurfaceInput Normalized;        ///< points on the unit sphere, as float
  double Centre[3] = { 0, 0, 0 }; ///< bounding-sphere centre, input frame
  double Radius = 1.0;            ///< bounding-sphere radius, input units
  /// False when there is nothing to occlude (no triangle, or no extent).
  bool HasSurface = false;
  /// Area of each cell (the sum of its triangles'); filled only when the
  /// surface gives CellOffsets.
  std::vector<double> CellArea;
  const Surface* Source = nullptr; ///< the surface it was prepared from
};

/// Classic (ray-traced) AO, itaoClassicAO.h.
struct ClassicAOSettings
{
  bool Enabled = false;     ///< compute ComputeResult::ClassicAO
  int Samples = 256;        ///< directions per hemisphere, 1..65536
  double MaxDistance = 0.0; ///< in the input's units; <= 0: infinite
};

/// Viewpoint colours from an environment texture (colour AO), itaoTexture.h.
struct ColorTextureSettings
{
  std::string FileName; ///< empty: none
  TextureMapping Mapping = TextureMapping::Equirectangular;
  int UpAxis = 4; ///< 0..5: +X, -X, +Y, -Y, +Z, -Z (default +Z)
};

/// Everything that chooses what Compute does.
struct ComputeOptions
{
  /// The engine's options (itaoEngine.h: ranges and defaults there). Its
  /// CustomWeights and ViewColors may be filled by the front-end.
  Options Engine;
  BackendKind Backend = DefaultBackendKind; ///< default Auto (ResolveBackendKind)
  int NumberOfThreads = 0; ///< every pass; 0 = every hardware thread
  /// At most 162 viewpoints (subdivision <= 2; not with Custom weights, which
  /// are per viewpoint) and resolution <= 128 (ApplyPreview).
  bool Preview = false;
  /// Keep the visibility in Services::Cache for the next run, and read it
  /// from there when it is this run's (never for CrossCheck).
  bool ReuseVisibility = false;
  ClassicAOSettings ClassicAO;
  /// Used only when Engine.ViewColors is empty.
  ColorTextureSettings ColorTexture;
  /// The up direction of the picture viewpoint (need not be unit; default +Y).
  double ViewUp[3] = { 0.0, 1.0, 0.0 };
};

/// What Compute may call back; every member is optional.
struct Services
{
  /// Progress of the engine in [0, 1]; return false to abort.
  ProgressCallback Progress;
  /// Whether to abort (polled by classic AO); empty: never.
  std::function<bool()> ShouldAbort;
  /// The visibility kept between runs (with ComputeOptions::ReuseVisibility).
  VisibilityCache* Cache = nullptr;
  /// Warnings: the run goes on, its results are valid.
  std::function<void(const std::string&)> Warning;
  /// Errors that leave one output out (ClassicAO, colour AO, a second
  /// unavailable backend) while the run goes on or fails with another error.
  std::function<void(const std::string&)> Error;
};

/// Everything Compute outputs.
struct ComputeResult
{
  /// False when the surface has nothing to occlude: no other member is set.
  bool Computed = false;
  /// The engine's results: per cell (in the surface's cell order) and per
  /// viewpoint (itaoEngine.h).
  Result Channel;
  /// Classic AO per cell in [0, 1], NaN for cells without area; empty unless
  /// computed.
  std::vector<double> ClassicAO;
  /// Area-weighted point averages (itaoPointValues.h) of PMI (NaN where no
  /// cell around is seen) and of InformationAO over the seen cells (0 where
  /// none); empty unless the surface gives its cells' points.
  std::vector<double> PointPMI;
  std::vector<float> PointInformationAO;
  bool CrossChecked = false;   ///< two backends ran
  CrossCheckStats CrossCheck;  ///< when CrossChecked
  /// BackendKindName of the backend(s) that ran (Auto resolved: "Embree" or
  /// "EGL"); with nothing to occlude, of the backend asked for.
  std::string BackendName;
  double Centre[3] = { 0, 0, 0 }; ///< bounding-sphere centre, input frame
  double Radius = 1.0;         ///< bounding-sphere radius, input units
  int PictureViewpoint = -1;   ///< itao::PictureViewpoint about ViewUp
  bool Aborted = false;        ///< the run was aborted (Compute returned false)
};

/// The engine options of `options`: Engine with Preview applied.
Options EngineOptions(const ComputeOptions& options);

/**
 * Checks `surface` (index ranges, array lengths) and normalises it. Returns
 * false with `error` set for an invalid surface; true otherwise, with
 * HasSurface false (and a warning) when it has no extent.
 */
bool PrepareSurface(const Surface& surface, const Services& services, PreparedSurface& prepared,
  std::string& error);

/**
 * Computes the information channel of a prepared surface (steps 2 to 6 of
 * the file's description). Returns false with `error` set (a sentence that
 * a front-end may show as it is) on failure, or with result.Aborted on an
 * abort. With nothing to occlude it returns true with result.Computed false.
 */
bool Compute(const PreparedSurface& surface, const ComputeOptions& options,
  const Services& services, ComputeResult& result, std::string& error);

/// PrepareSurface, then Compute.
bool Compute(const Surface& surface, const ComputeOptions& options, const Services& services,
  ComputeResult& result, std::string& error);

/**
 * Custom importance from points: each point's direction goes to its nearest
 * viewpoint of the icosphere of `level`, whose weight sums the points'
 * `importance`. `points` (3 per point) are directions, or positions when
 * `centre` is given (their directions from it). Returns false with `error`
 * set for a bad weight (CheckCustomWeights) or a point without direction.
 */
bool CustomWeightsFromPoints(const std::vector<double>& points,
  const std::vector<double>& importance, const double* centre, int level,
  std::vector<double>& weights, std::string& error);

/**
 * Viewpoint colours c(v) from coloured points (itao::ViewColorsFromPoints):
 * `points` as in CustomWeightsFromPoints, `rgb` 3 values in [0, 1] per point.
 */
bool ViewColorsFromPositions(const std::vector<double>& points, const std::vector<double>& rgb,
  const double* centre, int level, std::vector<double>& viewColors, std::string& error);

} // namespace itao

#endif
