// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoOptions.h
 * @brief The settings of one run of the engine (itaoEngine.h), with the
 *        defaults and ranges of the option table (itaoOptionTable.h).
 */
#ifndef itaoOptions_h
#define itaoOptions_h

#include "itaoAreaEstimator.h"
#include "itaoChannel.h"
#include "itaoOptionTable.h"
#include "itaoTypes.h"

#include <cstddef>
#include <functional>
#include <vector>

namespace itao
{

/// How the viewpoints' importance p(v) is chosen (options::ImportanceMode).
enum class ImportanceMode
{
  ProjectedArea = 0, ///< p(v) = a(v) / sum a
  Uniform = 1,       ///< equal p(v) for every view that sees something
  BestViews = 2,
  SalientViews = 3,
  Custom = 4 ///< user weights, one per viewpoint
};

// The enums' values are the numbers of the table's choices.
static_assert(static_cast<int>(ImportanceMode::Custom) + 1 ==
    static_cast<int>(options::ImportanceMode.NumberOfChoices),
  "ImportanceMode and options::ImportanceModeChoices differ");
static_assert(static_cast<int>(Projection::Orthographic) == 1 &&
    options::Projection.NumberOfChoices == 2,
  "Projection and options::ProjectionChoices differ");
static_assert(static_cast<int>(AreaEstimator::Analytic) == 1 &&
    static_cast<int>(AreaEstimator::Pixels) == 0 && options::AreaEstimator.NumberOfChoices == 2,
  "AreaEstimator and options::AreaEstimatorChoices differ");
static_assert(DefaultNormalizationClip == options::NormalizationClip.Default,
  "DefaultNormalizationClip and options::NormalizationClip differ");

struct Options
{
  /// options::ViewpointSubdivision
  int ViewpointSubdivision = options::ViewpointSubdivision.DefaultAs<int>();
  /// options::DistanceFactor: camera distance in bounding-sphere radii
  double DistanceFactor = options::DistanceFactor.Default;
  Projection Proj = static_cast<Projection>(options::Projection.DefaultAs<int>());
  int Resolution = options::Resolution.DefaultAs<int>(); ///< options::Resolution
  /// options::PixelWeighting; false: every pixel counts 1
  bool SolidAngleWeighting = options::PixelWeighting.DefaultAs<int>() == 0;
  /// How an id image becomes a(o,v) (itaoAreaEstimator.h).
  AreaEstimator Estimator = static_cast<AreaEstimator>(options::AreaEstimator.DefaultAs<int>());
  bool CullBackFaces = options::CullBackFaces.DefaultAs<bool>();
  ImportanceMode Importance =
    static_cast<ImportanceMode>(options::ImportanceMode.DefaultAs<int>());
  std::vector<double> CustomWeights; ///< Custom: one per viewpoint
  int NumberOfBestViews = options::NumberOfBestViews.DefaultAs<int>();
  /// BestViews/SalientViews: the share of p(V) of the views not selected, 0..1.
  double ImportanceFloor = options::ImportanceFloor.Default;
  /// BestViews/SalientViews: stop the selection once I(v_hat,O) <= this x
  /// I(V,O), 0..1 (0: always NumberOfBestViews views).
  double ViewSelectionThreshold = options::ViewSelectionThreshold.Default;
  /// polygonal saliency (always on for SalientViews)
  bool ComputeSaliency = options::ComputeSaliency.DefaultAs<bool>();
  /// percent of the area, options::NormalizationClip
  double NormalizationClip = options::NormalizationClip.Default;
  double EntropicIndex = options::EntropicIndex.Default; ///< options::EntropicIndex
  /// pass-2 histogram cache budget (options::VisibilityCacheSize MiB)
  std::size_t CacheLimitBytes = options::VisibilityCacheSize.DefaultAs<std::size_t>() << 20;
  /// Colour AO: c(v) in [0,1], 3 per viewpoint (icosphere order), or empty (off).
  std::vector<double> ViewColors;
  /**
   * Distributed runs (every process holds the whole surface): with
   * NumberOfProcesses > 1 and SumAcrossProcesses set, this process renders
   * only the views v with v % NumberOfProcesses == ProcessIndex, and the
   * per-cell and per-view sums are combined with SumAcrossProcesses, which
   * must replace an array by its element-wise sum over all processes (an
   * all-reduce). Every process then holds the same result. BestViews,
   * SalientViews and saliency need every view's histogram: with them every
   * process renders every view (the same result, no speed-up).
   */
  int ProcessIndex = 0;
  int NumberOfProcesses = 1;
  std::function<void(double*, std::size_t)> SumAcrossProcesses;
};

} // namespace itao

#endif
