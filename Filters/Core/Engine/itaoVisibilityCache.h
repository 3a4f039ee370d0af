// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoVisibilityCache.h
 * @brief The visibility one run measured, kept for the next runs on the same geometry.
 *
 * RunEngine (itaoEngine.h), given a VisibilityCache, leaves in it
 * what its later passes read (the histograms a(o,v) of every view in the
 * engine's compact form, or the analytic estimator's visibility bits, and
 * the estimator itself), keyed by a VisibilityKey: the input surface (its
 * points, triangles and cells, compared exactly) and every setting that
 * shapes a(o,v) (viewpoints, resolution, distance, projection, solid-angle
 * weighting, area estimator, culling, the backend, the pass-2 cache budget
 * and the views this process renders). A later run with the same key renders
 * nothing: it reads the histograms back and recomputes every output from
 * them, to the bit what a fresh run gives (the same histograms through the
 * same passes). Anything else (normalisation, importance, entropic index,
 * view colours) may change between the runs.
 *
 * The entry also keeps the run's channel (every Result but the AO, in the
 * engine's cell order) with the options that gave it: a run whose options
 * differ from those at most in NormalizationClip (SameChannelOptions) does
 * not read the views again, only normalises the AO (what a user changes
 * most while tuning, and what every option of a front-end that the engine
 * does not read costs: ViewUp, the shading).
 *
 * One entry, the last run's. It is kept only when it fits the budget
 * (SetMemoryLimit), emptied when a run fails or is aborted (never half
 * filled), and not kept by cross-checking runs (two backends).
 */
#ifndef itaoVisibilityCache_h
#define itaoVisibilityCache_h

#include "itaoEngine.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace itao
{

class AnalyticAreaEstimator;
class HistogramCache;

/// What a run's visibility depends on (see the file's description).
struct VisibilityKey
{
  std::string Backend;
  int Level = 0;       ///< viewpoint subdivision, clamped as the engine does
  int Resolution = 0;  ///< clamped as the engine does
  double DistanceFactor = 0.0;
  Projection Proj = Projection::Perspective;
  bool SolidAngleWeighting = true;
  AreaEstimator Estimator = AreaEstimator::Analytic;
  bool CullBackFaces = false;
  std::size_t CacheLimitBytes = 0;
  std::size_t Processes = 1; ///< the views rendered here: v % Processes == Rank
  std::size_t Rank = 0;
  std::size_t NumberOfCells = 0;
  std::vector<float> Points;
  std::vector<uint32_t> Triangles;
  std::vector<uint32_t> TriangleCell;
  uint64_t Hash = 0; ///< of all the above: a quick first comparison

  bool operator==(const VisibilityKey& other) const;
  std::size_t GetMemoryBytes() const;
};

/**
 * The key of a run of `input` with `options` on the backend named
 * `backend` (VisibilityBackend::GetName()).
 */
VisibilityKey MakeVisibilityKey(
  const SurfaceInput& input, const Options& options, const std::string& backend);

/// True when a run with `options` renders only some views on this process (Options).
bool SplitsViews(const Options& options);

/**
 * True when runs with `a` and `b` on the same visibility give the same
 * channel: every field of Options is the same but NormalizationClip, which
 * only the AO's normalisation reads, and SumAcrossProcesses, which cannot be
 * compared (distributed runs do not reuse a channel). A field added to
 * Options must be compared here.
 */
bool SameChannelOptions(const Options& a, const Options& b);

class VisibilityCache
{
public:
  VisibilityCache();
  ~VisibilityCache();
  VisibilityCache(const VisibilityCache&) = delete;
  VisibilityCache& operator=(const VisibilityCache&) = delete;

  /// What the engine keeps (filled and read by RunEngine only).
  struct Entry
  {
    VisibilityKey Key;
    std::unique_ptr<AnalyticAreaEstimator> Estimator; ///< null unless analytic
    std::unique_ptr<HistogramCache> Histograms;       ///< with HistogramsKept
    std::unique_ptr<uint64_t[]> Bits;                 ///< with BitsKept
    std::size_t BitsBytes = 0;
    bool HistogramsKept = false;
    bool BitsKept = false;
    /// The run's channel, in the engine's cell order, without its AO (null: none kept).
    std::unique_ptr<Result> Channel;
    Options ChannelOptions; ///< what Channel was computed with
    Entry();
    ~Entry();
    std::size_t GetMemoryBytes() const;
  };

  /// The budget in bytes (default 256 MiB); 0 keeps nothing. Releases an entry larger.
  void SetMemoryLimit(std::size_t bytes);
  std::size_t GetMemoryLimit() const { return this->MemoryLimit; }

  /// True when a run with this key would render nothing.
  bool Holds(const VisibilityKey& key) const;
  /// Holds(MakeVisibilityKey(input, options, backend)).
  bool Holds(const SurfaceInput& input, const Options& options, const std::string& backend) const;

  /// Frees the entry.
  void Release();

  /// The bytes the entry holds (0 when empty).
  std::size_t GetMemoryBytes() const;

  /// The entry kept (null when empty), to inspect.
  const Entry* GetEntry() const { return this->Stored.get(); }

  /// The engine's side: takes the entry out when it has `key` (else null).
  std::unique_ptr<Entry> Take(const VisibilityKey& key);
  /**
   * The engine's side: keeps `entry` when it fits the budget, without its
   * channel where only that does not fit (else frees it).
   */
  void Keep(std::unique_ptr<Entry> entry);

private:
  std::unique_ptr<Entry> Stored;
  std::size_t MemoryLimit = std::size_t(256) << 20;
};

} // namespace itao

#endif
