// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoEngineRun.h
 * @brief One run of the engine (RunEngine, itaoEngine.h) as an object whose
 *        passes are its methods (internal to Filters/Core).
 *
 * Execute runs, in order:
 * 1. SetUp: the viewpoints, the spatial order (ReorderSpatially), the
 *    backends' scenes, the area estimator, the ViewStore, the channels;
 * 2. AccumulateViews (pass 1): every view rendered (or replayed from a
 *    VisibilityCache), its histogram added to each track's channel and kept
 *    in the ViewStore;
 * 3. MeasureAllViews (pass 2): the per-view measures;
 * 4. ComputeSaliency and SelectViews, when asked: the saliency, and a view
 *    selection with the channel accumulated again and measured again;
 * 5. CollectResults, RestoreOrder (the input's cell order), CrossCheck
 *    (two backends) and KeepVisibility (the VisibilityCache).
 * A track is one backend with its channel and result (two for a cross-check).
 */
#ifndef itaoEngineRun_h
#define itaoEngineRun_h

#include "itaoAreaEstimator.h"
#include "itaoChannel.h"
#include "itaoEngine.h"
#include "itaoImportance.h"
#include "itaoParallel.h"
#include "itaoViewStore.h"
#include "itaoVisibilityCache.h"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <string>
#include <vector>

namespace itao
{

class EngineRun
{
public:
  EngineRun(const SurfaceInput& input, const Options& options, const EngineServices& services,
    Result& result, std::string& error);
  ~EngineRun();
  EngineRun(const EngineRun&) = delete;
  EngineRun& operator=(const EngineRun&) = delete;

  /// The whole run; false with the error set on failure or abort.
  bool Execute();
  /// True when the run was aborted by the progress callback.
  bool WasAborted() const { return this->Aborted; }

private:
  using Clock = std::chrono::steady_clock;
  /// What runs on a view's buffers (Track::Pending) beside the next view's rendering.
  using ViewJob = std::function<void(std::size_t)>;

  /// One backend's state through the passes.
  struct Track
  {
    std::size_t Index = 0;
    VisibilityBackend* Backend = nullptr;
    Result* Out = nullptr;
    std::vector<uint32_t> Image;   ///< the render target
    std::vector<uint32_t> Pending; ///< the previous view's image, being histogrammed
    /// The backend's depth images (analytic estimator, backends with ProvidesDepth).
    std::vector<float> Depth, PendingDepth;
    InformationChannel Channel;
  };

  /// The pixel blocks a backend renders (analytic estimator on a SharesThreads backend).
  struct BlockMarks
  {
    int BlockSize = 0; ///< 0: every pixel
    std::vector<uint8_t> Blocks, NextBlocks;
    /// The samples' pixels that the marking found, for Build.
    std::vector<uint32_t> Pixels, NextPixels;
  };

  // set-up
  bool SetUp();
  bool CheckOptions();
  void TakeVisibility();
  void MakeTracks();
  bool SetUpBackends();
  std::future<void> StartEstimator();
  void SetUpEstimator();
  void SetUpViewSplit();
  void InitializeChannel(Track& t);

  // the channel, computed or reused
  bool ComputeChannel();
  bool CanReuseChannel() const;
  bool ReuseChannel();
  void KeepChannel();

  // pass 1
  bool AccumulateViews();
  void AccumulateView(std::size_t v);
  void CountAgreement();
  bool ReplayViews();
  void SumAcrossProcesses();

  // pass 2 and after
  bool MeasureAllViews();
  bool MeasureViews(Track& t);
  bool MeasureStoredViews(Track& t);
  bool MeasureRenderedViews(Track& t);
  void CombineMeasures(Result& r) const;
  bool CheckCustomImportance(const Track& t);
  bool ComputeSaliency();
  bool SelectViews();
  bool SelectViews(Track& t);
  void CollectResults();
  void CollectResult(Track& t, const std::vector<double>& cellArea);
  void NormalizeResult(Result& r, const std::vector<double>& cellArea, bool colors) const;
  void RestoreOrder();
  void CrossCheck();
  void KeepVisibility();

  // rendering
  bool Pipeline(const std::vector<Track*>& ts, const ViewJob& job, bool reportsProgress);
  bool PipelineShared(Track& t, const ViewJob& job, bool reportsProgress);
  bool PipelineOverlapped(const std::vector<Track*>& ts, const ViewJob& job, bool reportsProgress);
  std::function<void()> SideJob(const ViewJob& job, bool pending, std::size_t pendingView,
    std::size_t next);
  void RunJob(const ViewJob& job, std::size_t v, const std::vector<uint32_t>& found);
  bool Render(Track& t, std::size_t v, const std::function<void()>& side, const uint8_t* blocks);
  void Histogram(std::size_t v, const uint32_t* image, const std::vector<float>& depth,
    ViewHistogram& out, uint64_t* bits, uint64_t* singles);
  const ViewHistogram* Fetch(Track& t, std::size_t v, ViewHistogram& out);
  HistogramSource SourceOf(Track& t);

  // small helpers
  /// One unit of the run done (progress); false when the callback asks to stop.
  bool Step();
  /// Reports `fraction` of the run done; false (aborted) when the callback asks to stop.
  bool Report(double fraction);
  double BaseWeight(std::size_t v, const ViewHistogram& h) const;
  bool Owns(std::size_t v) const { return this->Owned[v] != 0; }
  /// The first view this process renders, or NumberOfViews.
  std::size_t FirstOwned() const;
  /// The next view after v that this process renders, or NumberOfViews.
  std::size_t NextOwned(std::size_t v) const;
  static double Since(Clock::time_point t0);

  const SurfaceInput& Given;
  const Options& Opt;
  const EngineServices& Services;
  Result& Primary;
  std::string& Error;
  const Clock::time_point Start;

  // the run's shape
  int Resolution = 0;
  std::size_t Pixels = 0;
  std::size_t NumberOfViews = 0;
  std::vector<uint32_t> SphereTriangles;
  ViewCameras Cameras;
  SurfaceInput Reordered;
  std::vector<uint32_t> OldCell; ///< empty: the input's own order
  const SurfaceInput* Input = nullptr;
  std::size_t NumberOfCells = 0;
  bool Analytic = false;
  bool NeedsSelection = false;
  double CustomMax = 1.0; ///< the largest custom weight

  // the views this process renders (Options: distributed runs)
  bool Split = false;
  std::vector<char> Owned;
  std::size_t NumberOwned = 0;

  // the run's state
  std::unique_ptr<VisibilityCache::Entry> Entry; ///< null: no VisibilityCache
  bool Reusing = false;
  std::unique_ptr<AnalyticAreaEstimator> Estimator;
  std::vector<double> PixelWeights;
  std::unique_ptr<ViewStore> Store;
  std::vector<Track> Tracks;
  ThreadPool Pool;
  BlockMarks Marks;
  std::vector<double> Scratch;      ///< zeroed, one per cell
  ViewHistogram Current;            ///< the view being added or fetched
  const uint32_t* JobPixels = nullptr; ///< the running job's view's sample pixels, or null
  std::size_t Agreeing = 0, Union = 0;
  double DoneUnits = 0.0, TotalUnits = 1.0;
  double SetupSeconds = 0.0, VisibilitySeconds = 0.0;
  bool Aborted = false;
};

} // namespace itao

#endif
