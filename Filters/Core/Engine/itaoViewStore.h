// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoViewStore.h
 * @brief Where the engine's first pass leaves every view's histogram a(o,v)
 *        for the later passes (internal to Filters/Core).
 *
 * The later passes (the per-view measures, saliency, a view selection) read
 * each view's histogram again. A ViewStore holds them, for each track (one
 * backend, or two for a cross-check), in the first of these forms that fits
 * the budget (Options::CacheLimitBytes):
 * - the histograms themselves (HistogramCache: one bit per one-sample
 *   triangle, 12 bytes per other visible cell; about 11 KB a view on the
 *   bunny, 139 KB at 1.1M triangles);
 * - with the analytic estimator on a fine mesh (at most two samples per
 *   triangle), each view's visibility bits, one per sample, from which
 *   AnalyticAreaEstimator::Rebuild gives the same histogram again; they are
 *   recorded from the first view on and used once the histograms outgrow
 *   the budget (on coarse meshes rebuilding costs more than rendering);
 * - nothing: Fetch says so, and the engine renders the view again.
 * A store made from a VisibilityCache entry holds that entry's histograms or
 * bits (a replay: the engine renders nothing).
 *
 * The choice is made while the first pass adds its views (Add): once the
 * first eight views show that all the histograms fit with room to spare
 * (70 % of their budget), the bits stop (recording them costs Build about
 * 5 %); once they show the histograms would not fit and the bits are there,
 * or the histograms pass their budget, the histograms are dropped.
 */
#ifndef itaoViewStore_h
#define itaoViewStore_h

#include "itaoAreaEstimator.h"
#include "itaoChannel.h"
#include "itaoHistogramCache.h"
#include "itaoTypes.h"
#include "itaoViewHistogram.h"
#include "itaoVisibilityCache.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace itao
{

/// The camera of view v of a run (its icosphere, distance, projection, resolution).
class ViewCameras
{
public:
  ViewCameras() = default;
  ViewCameras(std::vector<double> directions, double distance, Projection proj, int resolution)
    : Directions(std::move(directions))
    , Distance(distance)
    , Proj(proj)
    , Resolution(resolution)
  {
  }
  Camera operator()(std::size_t v) const
  {
    return MakeCamera(&this->Directions[3 * v], this->Distance, this->Proj, this->Resolution);
  }
  std::size_t GetNumberOfViews() const { return this->Directions.size() / 3; }
  const std::vector<double>& GetDirections() const { return this->Directions; }

private:
  std::vector<double> Directions;
  double Distance = 0.0;
  Projection Proj = Projection::Perspective;
  int Resolution = 0;
};

class ViewStore
{
public:
  /// What a store is sized for.
  struct Layout
  {
    std::size_t Tracks = 1;
    std::size_t OwnedViews = 0; ///< the views this process renders
    std::size_t LimitBytes = 0; ///< Options::CacheLimitBytes
    /// The run's estimator (analytic runs only; else null), initialised.
    const AnalyticAreaEstimator* Estimator = nullptr;
    /// Whether visibility bits are worth keeping (see the file's description).
    bool UseBits = false;
  };

  /// An empty store for a first pass.
  ViewStore(const Layout& layout, const ViewCameras& cameras);
  /// The store of `entry`'s histograms or bits (one track), taken out of it.
  ViewStore(const Layout& layout, const ViewCameras& cameras, VisibilityCache::Entry& entry);
  ViewStore(const ViewStore&) = delete;
  ViewStore& operator=(const ViewStore&) = delete;
  ~ViewStore();

  /// First pass: where Build writes view v's visibility bits for track k (null: none kept).
  uint64_t* GetBitsOf(std::size_t k, std::size_t v);
  /// First pass: where Build writes the singles' bits of track k (null: none wanted).
  uint64_t* GetSinglesOf(std::size_t k);
  /// First pass: keeps view v's histogram `h` of track k (`singles` as GetSinglesOf gave).
  void Add(std::size_t k, std::size_t v, const ViewHistogram& h, const uint64_t* singles);

  /// True when MeasureViews needs a scratch array (it rebuilds the views from bits).
  bool MeasuresNeedScratch() const { return !this->HoldsHistograms(); }
  /// True when Fetch gives every view without rendering.
  bool HoldsViews() const { return this->HoldsHistograms() || this->HoldsBits(); }
  /**
   * View v's histogram of track k into `out` (`scratch`: zeroed, one per
   * cell, left zeroed); false when the store does not hold it.
   */
  bool Fetch(std::size_t k, std::size_t v, std::vector<double>& scratch, ViewHistogram& out) const;

  /**
   * Before MeasureViews on track k: `log2CellProbabilities` (kept, not
   * copied) is the channel's; with `lastRead`, MeasureViews frees the
   * histograms as it goes (nothing reads them afterwards).
   */
  void PrepareMeasures(std::size_t k, const double* log2CellProbabilities, bool lastRead);
  /**
   * The measures of the views in [first, last) that `owned` marks, of track
   * k, into measures[v]; needs HoldsViews(). Thread-safe for disjoint ranges
   * with distinct `scratch` (zeroed, one per cell when HoldsBits() only) and
   * `work`.
   */
  void MeasureViews(std::size_t k, std::size_t first, std::size_t last,
    const std::vector<char>& owned, const InformationChannel& channel,
    std::vector<double>& scratch, ViewHistogram& work, std::vector<ViewMeasures>& measures);

  /// Moves track 0's histograms and bits into `entry` (for the next run).
  void MoveInto(VisibilityCache::Entry& entry);

private:
  struct TrackStore
  {
    std::unique_ptr<HistogramCache> Histograms; ///< null: not kept
    /// Each view's visibility bits (null: not kept). Not zeroed: Build
    /// writes every word of the views it records, and the pages of the
    /// others are never touched.
    std::unique_ptr<uint64_t[]> Bits;
    std::vector<uint64_t> Singles; ///< Build's bits of the view being added
    bool LastRead = false;
  };
  bool HoldsHistograms() const { return this->Tracks[0].Histograms != nullptr; }
  bool HoldsBits() const { return this->Tracks[0].Bits != nullptr; }
  void DropHistograms();
  void DropBits();
  void MeasureFromHistograms(TrackStore& t, std::size_t first, std::size_t last,
    const std::vector<char>& owned, const InformationChannel& channel, ViewHistogram& work,
    std::vector<ViewMeasures>& measures);
  std::unique_ptr<HistogramCache> NewHistograms() const;

  Layout Sizes;
  ViewCameras Cameras;
  std::size_t BitsWords = 0; ///< visibility words per view (UseBits), else 0
  std::size_t BitsBytes = 0; ///< of every track's bits
  std::size_t HistogramBudget = 0; ///< what the histograms may take besides the bits
  std::size_t HistogramBytes = 0;  ///< added so far, every track
  std::size_t HistogramsAdded = 0; ///< views added so far, every track
  std::vector<TrackStore> Tracks;
};

} // namespace itao

#endif
