// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoEngine.h
 * @brief The VTK-free driver: viewpoints -> id images -> histograms -> channel.
 *
 * `RunEngine` renders every viewpoint of the icosphere with one
 * backend (or two, for the cross-check), turns each id image into the
 * per-cell visible areas a(o,v) of that view, streams them through an
 * InformationChannel (pass 1) and computes the per-view measures (pass 2)
 * from what the ViewStore kept of the histograms (itaoViewStore.h) or, past
 * the cache budget, by rendering the views again. The run's passes are the
 * methods of EngineRun (itaoEngineRun.h).
 */
#ifndef itaoEngine_h
#define itaoEngine_h

#include "itaoAreaEstimator.h"
#include "itaoChannel.h"
#include "itaoOptions.h"
#include "itaoTypes.h"
#include "itaoVisibility.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace itao
{

/// Everything the filter outputs, per cell and per viewpoint.
struct Result
{
  // per cell (size = number of cells)
  std::vector<double> PMI;          ///< NaN where never seen
  std::vector<double> GeneralizedPMI;
  std::vector<double> VisibleArea;
  /// NormalizeToAmbientOcclusion of PMI (of GeneralizedPMI when the
  /// entropic index is not 1), cells weighed by their area.
  std::vector<float> AmbientOcclusion;
  std::vector<double> CellProbability;
  /// Polygonal saliency (itaoSaliency.h) on the first channel (p(V) of the mode,
  /// projected area for BestViews/SalientViews); empty unless computed.
  std::vector<double> Saliency;
  // per viewpoint (size = number of viewpoints)
  std::vector<double> ViewDirections; ///< xyz, unit
  std::vector<uint32_t> ViewTriangles; ///< icosphere connectivity
  std::vector<double> VMI, ViewProbability, ViewEntropy, ProjectedArea, GeneralizedVMI;
  std::vector<int> BestViewRank; ///< 1..N for selected views (BestViews/SalientViews), else 0
  double MutualInformation = 0.0;
  double GeneralizedMutualInformation = 0.0;
  int BestViewpoint = -1;
  bool HistogramsCached = true; ///< false when pass 2 re-rendered
  /// True when the run rendered nothing: it read a VisibilityCache's histograms.
  bool VisibilityReused = false;
  /**
   * True when the run did not read the views either: the VisibilityCache
   * held the channel of a run whose options differed at most in
   * NormalizationClip (SameChannelOptions), and only the AO was normalised
   * again.
   */
  bool ChannelReused = false;
  // Wall-clock split of RunEngine (seconds).
  double SetupSeconds = 0.0;      ///< backends' SetScene
  /// Backends' Render calls, wall time. A backend that shares its threads
  /// (Embree) runs the previous view's histogram and channel sums among its
  /// tiles, so that time is in here.
  double VisibilitySeconds = 0.0;
  double ChannelSeconds = 0.0; ///< everything else: histograms (GL backends) and the maths
  // colour AO (only with Options::ViewColors): 3 per cell / per viewpoint
  std::vector<double> ColorInformation;     ///< I_a(o) in bits, NaN where never seen
  std::vector<float> ColorAmbientOcclusion; ///< in [0,1] (NormalizeColorToAmbientOcclusion)
  std::vector<double> ViewColors;           ///< c(v) used
};

/// Cross-check statistics (two backends).
struct CrossCheckStats
{
  std::size_t Pixels = 0;      ///< pixels non-background in at least one backend
  std::size_t Agreeing = 0;    ///< of those, pixels with the same id in both
  double PixelAgreement = 1.0; ///< Agreeing / Pixels
  double MaxPMIDifference = 0.0;
  double PMICorrelation = 1.0; ///< Pearson, over cells seen by both
};

/// The input surface: triangles over normalised points, each mapped to a cell.
struct SurfaceInput
{
  Scene Triangles;
  std::vector<uint32_t> TriangleCell; ///< size = number of triangles
  std::size_t NumberOfCells = 0;
};

/// Progress in [0,1]; return false to abort.
using ProgressCallback = std::function<bool(double)>;

/**
 * `in` with its cells numbered along a Morton (Z-order) curve through their
 * first triangles' centroids (over the cube [-1, 1]^3 that holds a
 * normalised Scene), and its triangles in the order of their new
 * cells (each cell's in their own order); the points are `in`'s.
 * oldCell[c] is new cell c's number in `in`. Cells without a triangle come
 * last. One cell per triangle stays one cell per triangle (t = cell).
 *
 * Neighbours on the surface then have nearby numbers: the analytic
 * estimator's samples, in triangle order, fall on nearby pixels of every
 * view, and the channel's per-cell sums run through memory in order. The
 * meshes' own orders can be about as scattered as random ones (the bunny's
 * is): in them the filter took 1-5 % longer on the bunny and 10-25 % longer
 * on the bunny refined to 1.1M triangles (Testing/Benchmarks/RESULTS.md).
 *
 * RunEngine works in this order and gives its per-cell results
 * in `in`'s. Returns false (and leaves `out` alone) when a triangle's cell
 * is out of range or an array's length is not a multiple of 3: the input
 * goes on as it is.
 */
bool ReorderSpatially(const SurfaceInput& in, SurfaceInput& out, std::vector<uint32_t>& oldCell);

class VisibilityCache;

/**
 * What a run uses besides its input and options, and what it reports
 * besides its Result. Every pointer may be null unless said otherwise.
 */
struct EngineServices
{
  /// Renders the views. Required, unless `Cache` holds this run's visibility.
  VisibilityBackend* Primary = nullptr;
  /// A second backend renders every view too: a cross-check (needs SecondaryResult).
  VisibilityBackend* Secondary = nullptr;
  /// With Secondary: the results on it (required then).
  Result* SecondaryResult = nullptr;
  /// With Secondary: how the two backends agree.
  CrossCheckStats* Stats = nullptr;
  /**
   * The visibility of the last run (itaoVisibilityCache.h), not used with
   * Secondary. When it holds the visibility of a run of the same surface
   * with the same visibility settings on the backend named BackendName,
   * nothing is rendered and Result::VisibilityReused is set; the results are
   * those of a fresh run, to the bit. A run that succeeds leaves its
   * visibility here when it fits the cache's budget; one that fails or is
   * aborted leaves it empty.
   */
  VisibilityCache* Cache = nullptr;
  /// The Primary's VisibilityBackend::GetName(), the Cache's key (empty: Primary's name).
  std::string BackendName;
  /// Called on the calling thread with the progress in [0,1]; returning false aborts.
  ProgressCallback Progress;
  /**
   * The threads of the engine's own passes (the histograms beside the
   * rendering, the per-view measures); 0 (default): the hardware threads.
   * Fewer when some cannot be started. A backend's threads are its own
   * (CreateEmbreeBackend). The results do not depend on it.
   */
  int NumberOfThreads = 0;
  /// Set to true when the run was aborted by Progress, else to false.
  bool* Aborted = nullptr;
};

/**
 * Computes every output of `input` with `options` (the core's entry point).
 * Renders every viewpoint with services.Primary (and services.Secondary),
 * streams the views' histograms through an InformationChannel (pass 1),
 * computes the per-view measures (pass 2), the saliency and a view selection
 * when asked, and the per-cell results in `input`'s cell order (the run
 * itself works in ReorderSpatially's). Returns false with `error` set on
 * failure or abort (then *services.Aborted is true); `result` is then
 * incomplete.
 */
bool RunEngine(const SurfaceInput& input, const Options& options, const EngineServices& services,
  Result& result, std::string& error);

} // namespace itao

#endif
