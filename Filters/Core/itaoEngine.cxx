// SPDX-License-Identifier: BSD-3-Clause
#include "itaoEngine.h"

#include "itaoColorAO.h"
#include "itaoHistogramCache.h"
#include "itaoImportance.h"
#include "itaoSaliency.h"
#include "itaoVisibilityCache.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <limits>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <memory>
#include <new>
#include <numeric>

namespace itao
{

void BuildHistogram(const uint32_t* image, std::size_t pixels, const std::vector<double>& weights,
  const std::vector<uint32_t>& triangleCell, std::vector<double>& scratch, ViewHistogram& h)
{
  h.Total = 0.0;
  const std::size_t nt = triangleCell.size();
  // At most one new cell per pixel: size the list once, then append without
  // branching (a cell is new when its slot is still 0; about every second
  // covered pixel starts a new cell on fine meshes, so a branch there would
  // be mispredicted half the time).
  h.Cells.resize(std::min(pixels, scratch.size()) + 1);
  uint32_t* cells = h.Cells.data();
  std::size_t n = 0;
  for (std::size_t p = 0; p < pixels; ++p)
  {
    const uint32_t id = image[p];
    if (id == 0 || id > nt)
    {
      continue;
    }
    const uint32_t cell = triangleCell[id - 1];
    double& slot = scratch[cell];
    cells[n] = cell;
    n += (slot == 0.0);
    slot += weights[p];
  }
  h.Cells.resize(n);
  // Cells in first-seen pixel order: deterministic for a given image.
  h.Areas.resize(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    double& slot = scratch[cells[k]];
    h.Areas[k] = slot;
    h.Total += slot;
    slot = 0.0;
  }
}

namespace
{


/// One backend's state through the passes.
struct Track
{
  VisibilityBackend* Backend = nullptr;
  Result* Out = nullptr;
  std::vector<uint32_t> Image;   ///< the render target
  std::vector<uint32_t> Pending; ///< the previous view's image, being histogrammed
  /// The backend's depth images (analytic estimator, backends with ProvidesDepth).
  std::vector<float> Depth, PendingDepth;
  std::unique_ptr<HistogramCache> Cache;
  std::vector<uint64_t> SingleBits; ///< Build's bits of the view being histogrammed
  /// Analytic estimator: each view's visibility bits (AnalyticAreaEstimator::
  /// Rebuild), in place of the histograms, when they fit the cache budget.
  /// Not zeroed: Build writes every word of the views it records, and the
  /// pages of the others are never touched (on the bunny the bits stop
  /// after eight views: see `process`).
  std::unique_ptr<uint64_t[]> Visibility;
  InformationChannel Channel;
};

/// One thread that runs one job at a time (the histograms of view v - 1
/// while view v renders), kept for the whole run instead of a thread per view.
class SerialWorker
{
public:
  SerialWorker() = default;
  SerialWorker(const SerialWorker&) = delete;
  SerialWorker& operator=(const SerialWorker&) = delete;
  ~SerialWorker()
  {
    if (this->Thread.joinable())
    {
      {
        std::lock_guard<std::mutex> lock(this->Mutex);
        this->Stop = true;
      }
      this->Changed.notify_all();
      this->Thread.join();
    }
  }
  /// Starts `job` (the previous one must have finished: call Wait first).
  void Submit(std::function<void()> job)
  {
    if (!this->Thread.joinable())
    {
      this->Thread = std::thread([this]() { this->Loop(); });
    }
    {
      std::lock_guard<std::mutex> lock(this->Mutex);
      this->Job = std::move(job);
      this->Busy = true;
    }
    this->Changed.notify_all();
  }
  /// Waits for the current job, if any, dropping what it threw (for unwinding).
  void WaitQuietly() noexcept
  {
    std::unique_lock<std::mutex> lock(this->Mutex);
    this->Changed.wait(lock, [this]() { return !this->Busy; });
    this->Failure = nullptr;
  }
  /// Waits for the current job, if any; rethrows what it threw.
  void Wait()
  {
    std::unique_lock<std::mutex> lock(this->Mutex);
    this->Changed.wait(lock, [this]() { return !this->Busy; });
    if (this->Failure)
    {
      std::exception_ptr failure = this->Failure;
      this->Failure = nullptr;
      std::rethrow_exception(failure);
    }
  }

private:
  void Loop()
  {
    std::unique_lock<std::mutex> lock(this->Mutex);
    for (;;)
    {
      this->Changed.wait(lock, [this]() { return this->Busy || this->Stop; });
      if (this->Busy)
      {
        std::function<void()> job = std::move(this->Job);
        lock.unlock();
        std::exception_ptr failure;
        try
        {
          job();
        }
        catch (...)
        {
          failure = std::current_exception();
        }
        lock.lock();
        this->Failure = failure;
        this->Busy = false;
        this->Changed.notify_all();
      }
      else
      {
        return; // Stop, nothing pending
      }
    }
  }
  std::thread Thread;
  std::mutex Mutex;
  std::condition_variable Changed;
  std::function<void()> Job;
  std::exception_ptr Failure;
  bool Busy = false;
  bool Stop = false;
};

double Pearson(const std::vector<double>& a, const std::vector<double>& b)
{
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    if (std::isfinite(a[i]) && std::isfinite(b[i]))
    {
      sa += a[i];
      sb += b[i];
      saa += a[i] * a[i];
      sbb += b[i] * b[i];
      sab += a[i] * b[i];
      ++n;
    }
  }
  if (n < 2)
  {
    return 1.0;
  }
  const double cov = sab - sa * sb / n;
  const double va = saa - sa * sa / n;
  const double vb = sbb - sb * sb / n;
  if (va <= 0 || vb <= 0)
  {
    return va == vb ? 1.0 : 0.0;
  }
  return cov / std::sqrt(va * vb);
}

/// The low 21 bits of x, spread to every third bit (of 63).
uint64_t SpreadBits(uint64_t x)
{
  x &= 0x1FFFFFu;
  x = (x | x << 32) & 0x1F00000000FFFFull;
  x = (x | x << 16) & 0x1F0000FF0000FFull;
  x = (x | x << 8) & 0x100F00F00F00F00Full;
  x = (x | x << 4) & 0x10C30C30C30C30C3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

/// Puts per-cell values (`components` per cell) back in the input's cell
/// order: a[oldCell[c]] = reordered a[c]. Arrays of another size are left.
template <typename T>
void RestoreCellOrder(
  std::vector<T>& a, const std::vector<uint32_t>& oldCell, std::size_t components = 1)
{
  if (a.size() != oldCell.size() * components)
  {
    return;
  }
  std::vector<T> b(a.size());
  for (std::size_t c = 0; c < oldCell.size(); ++c)
  {
    std::copy(&a[c * components], &a[c * components] + components, &b[oldCell[c] * components]);
  }
  a.swap(b);
}

} // namespace

bool ReorderSpatially(const SurfaceInput& in, SurfaceInput& out, std::vector<uint32_t>& oldCell)
{
  const Scene& scene = in.Triangles;
  const std::size_t nt = scene.GetNumberOfTriangles();
  const std::size_t np = scene.GetNumberOfPoints();
  const std::size_t nc = in.NumberOfCells;
  if (scene.Points.size() % 3 != 0 || scene.Triangles.size() % 3 != 0 ||
    in.TriangleCell.size() != nt || nc > std::numeric_limits<uint32_t>::max())
  {
    return false; // (the backends report what is wrong with the arrays)
  }
  for (const uint32_t c : in.TriangleCell)
  {
    if (c >= nc)
    {
      return false;
    }
  }
  const float* pts = scene.Points.data();
  // Each cell's key, from the centroid of its first triangle in the cube
  // [-1, 1]^3 around the scene's unit sphere (points outside it, which a
  // normalised scene has none of, are clamped to its faces), on a grid of
  // 1024^3 (finer than the triangles of a few million); cells without a
  // triangle get the largest key (and so come last).
  constexpr int Bits = 10;
  constexpr uint32_t NoTriangle = uint32_t(1) << (3 * Bits);
  std::vector<uint32_t> key(nc, NoTriangle);
  for (std::size_t t = 0; t < nt; ++t)
  {
    const uint32_t cell = in.TriangleCell[t];
    if (key[cell] != NoTriangle)
    {
      continue;
    }
    const uint32_t* tri = &scene.Triangles[3 * t];
    uint64_t code = 0;
    for (int k = 0; k < 3; ++k)
    {
      double c = 0.0;
      for (int q = 0; q < 3; ++q)
      {
        c += tri[q] < np ? pts[3 * tri[q] + k] : 0.0f;
      }
      double u = 0.5 * (c / 3.0 + 1.0);
      u = std::isfinite(u) ? std::min(1.0, std::max(0.0, u)) : 0.0;
      code |= SpreadBits(static_cast<uint64_t>(u * ((1 << Bits) - 1))) << k;
    }
    key[cell] = static_cast<uint32_t>(code);
  }
  // The cells by key, ties in their old order (deterministic): a stable
  // radix sort, three digits of 11 bits (the 31 bits of the keys).
  oldCell.resize(nc);
  std::iota(oldCell.begin(), oldCell.end(), 0u);
  {
    constexpr int Digit = 11;
    constexpr std::size_t Buckets = std::size_t(1) << Digit;
    std::vector<uint32_t> from(nc);
    std::vector<std::size_t> count(Buckets);
    for (int shift = 0; shift < 3 * Bits + 1; shift += Digit)
    {
      from.swap(oldCell);
      std::fill(count.begin(), count.end(), std::size_t(0));
      for (const uint32_t c : from)
      {
        ++count[(key[c] >> shift) & (Buckets - 1)];
      }
      std::size_t sum = 0;
      for (std::size_t& x : count)
      {
        const std::size_t n = x;
        x = sum;
        sum += n;
      }
      for (const uint32_t c : from)
      {
        oldCell[count[(key[c] >> shift) & (Buckets - 1)]++] = c;
      }
    }
  }
  std::vector<uint32_t>().swap(key);
  std::vector<uint32_t> newCell(nc);
  for (std::size_t c = 0; c < nc; ++c)
  {
    newCell[oldCell[c]] = static_cast<uint32_t>(c);
  }
  // The triangles by new cell, each cell's in their old order (a counting sort).
  std::vector<std::size_t> first(nc + 1, 0);
  for (const uint32_t c : in.TriangleCell)
  {
    ++first[newCell[c] + 1];
  }
  for (std::size_t c = 0; c < nc; ++c)
  {
    first[c + 1] += first[c];
  }
  out.Triangles.Points = scene.Points;
  out.Triangles.Triangles.resize(scene.Triangles.size());
  out.TriangleCell.resize(nt);
  out.NumberOfCells = nc;
  for (std::size_t t = 0; t < nt; ++t)
  {
    const uint32_t c = newCell[in.TriangleCell[t]];
    const std::size_t to = first[c]++;
    std::copy(&scene.Triangles[3 * t], &scene.Triangles[3 * t] + 3, &out.Triangles.Triangles[3 * to]);
    out.TriangleCell[to] = c;
  }
  return true;
}


namespace
{

/// Where a run keeps its visibility for the next one (the RunAmbientOcclusion
/// overload with a VisibilityCache), or nothing.
struct Reuse
{
  VisibilityCache* Cache = nullptr;
  std::string BackendName;
};

/**
 * The entry of `reuse` for this run when it holds one (the run then renders
 * nothing), else a new one keyed for it; null without a cache. The cache is
 * empty afterwards either way: a run that fails leaves nothing behind.
 */
std::unique_ptr<VisibilityCache::Entry> TakeEntry(
  const Reuse& reuse, const SurfaceInput& given, const Options& opt, bool& reusing)
{
  reusing = false;
  if (!reuse.Cache)
  {
    return nullptr;
  }
  VisibilityKey key = MakeVisibilityKey(given, opt, reuse.BackendName);
  std::unique_ptr<VisibilityCache::Entry> entry = reuse.Cache->Take(key);
  reuse.Cache->Release();
  reusing = entry != nullptr;
  if (!entry)
  {
    entry = std::make_unique<VisibilityCache::Entry>();
    entry->Key = std::move(key);
  }
  return entry;
}

/// Moves a finished run's histograms, bits and estimator into `entry` and keeps it in `cache`.
void KeepEntry(VisibilityCache& cache, std::unique_ptr<VisibilityCache::Entry> entry,
  Track& track, std::unique_ptr<AnalyticAreaEstimator> estimator, bool histogramsCached,
  bool bitsCached, std::size_t bitsBytes)
{
  entry->HistogramsKept = histogramsCached;
  entry->BitsKept = bitsCached;
  entry->Histograms = histogramsCached ? std::move(track.Cache) : nullptr;
  entry->Bits = bitsCached ? std::move(track.Visibility) : nullptr;
  entry->BitsBytes = bitsCached ? bitsBytes : 0;
  entry->Estimator = std::move(estimator);
  cache.Keep(std::move(entry));
}

bool Run(const SurfaceInput& given, const Options& opt, VisibilityBackend* primary,
  VisibilityBackend* secondary, const ProgressCallback& progress, Result& result,
  Result* secondaryResult, CrossCheckStats* stats, bool& aborted, std::string& error,
  const Reuse& reuse)
{
  aborted = false;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto since = [](Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  double setupSeconds = 0.0, visibilitySeconds = 0.0;
  bool reusing = false;
  std::unique_ptr<VisibilityCache::Entry> entry =
    TakeEntry(secondary ? Reuse() : reuse, given, opt, reusing);
  result.VisibilityReused = reusing;
  if (!primary && !reusing)
  {
    error = "no visibility backend";
    return false;
  }
  const int level = std::max(options::ViewpointSubdivision.MinAs<int>(),
    std::min(opt.ViewpointSubdivision, options::ViewpointSubdivision.MaxAs<int>()));
  const int R = std::max(options::Resolution.MinAs<int>(),
    std::min(opt.Resolution, options::Resolution.MaxAs<int>()));
  const std::size_t pixels = static_cast<std::size_t>(R) * R;

  std::vector<double> dirs;
  std::vector<uint32_t> sphereTris;
  MakeIcosphere(level, dirs, sphereTris);
  const std::size_t nv = dirs.size() / 3;

  if (opt.Importance == ImportanceMode::Custom && !CheckCustomWeights(opt.CustomWeights, nv, error))
  {
    return false;
  }
  if (!opt.ViewColors.empty() && opt.ViewColors.size() != 3 * nv)
  {
    error = "Colour AO needs " + std::to_string(3 * nv) + " colour values (RGB per viewpoint), got " +
      std::to_string(opt.ViewColors.size());
    return false;
  }

  // The run works on the cells and triangles in a spatial order (see
  // ReorderSpatially); the per-cell results go back to the given order.
  SurfaceInput reordered;
  std::vector<uint32_t> oldCell;
  const bool isReordered = ReorderSpatially(given, reordered, oldCell);
  const SurfaceInput& input = isReordered ? reordered : given;
  const std::size_t nc = input.NumberOfCells;

  std::vector<Track> tracks(secondary ? 2 : 1);
  tracks[0].Backend = primary;
  tracks[0].Out = &result;
  if (secondary)
  {
    tracks[1].Backend = secondary;
    tracks[1].Out = secondaryResult;
  }
  for (auto& t : tracks)
  {
    if (reusing)
    {
      break; // nothing to render
    }
    const auto t0 = Clock::now();
    const bool uploaded = t.Backend->SetScene(input.Triangles, opt.CullBackFaces, error);
    setupSeconds += since(t0);
    if (!uploaded)
    {
      error = std::string(t.Backend->GetName()) + ": " + error;
      return false;
    }
    t.Image.assign(pixels, 0);
    if (opt.Estimator == AreaEstimator::Analytic && t.Backend->ProvidesDepth())
    {
      t.Depth.assign(pixels, 0.0f);
    }
  }

  auto camera = [&](std::size_t v) {
    return MakeCamera(&dirs[3 * v], opt.DistanceFactor, opt.Proj, R);
  };
  const bool analytic = opt.Estimator == AreaEstimator::Analytic;
  const std::vector<double> pixelWeights =
    analytic ? std::vector<double>() : PixelWeights(camera(0), opt.SolidAngleWeighting);
  std::unique_ptr<AnalyticAreaEstimator> ownEstimator = reusing && entry->Estimator
    ? std::move(entry->Estimator)
    : std::make_unique<AnalyticAreaEstimator>();
  AnalyticAreaEstimator& estimator = *ownEstimator;
  if (analytic && !reusing)
  {
    estimator.Initialize(
      input.Triangles, input.TriangleCell, nc, camera(0), opt.SolidAngleWeighting, opt.CullBackFaces);
  }
  std::vector<double> scratch(nc, 0.0);
  for (auto& t : tracks)
  {
    t.Cache = reusing && entry->Histograms
      ? std::move(entry->Histograms)
      : std::make_unique<HistogramCache>(nv, analytic ? &estimator : nullptr, camera);
    t.Cache->SetCamera(camera);
    // Build's bits of the singles, for the cache (see HistogramCache).
    t.SingleBits.assign(analytic ? estimator.GetNumberOfSingleWords() : 0, 0);
  }
  // The later passes' histograms, in order of preference while they fit
  // VisibilityCacheSize: the histograms themselves (HistogramCache: one bit
  // per one-sample triangle, 12 bytes per other visible cell; 11 KB a view
  // on the bunny, 139 KB for 1.1M triangles); with the analytic estimator on
  // a fine mesh each view's visibility bits (one per sample), from which
  // Rebuild gives the same histogram again, kept from the start and used
  // once the histograms outgrow the budget; past both, the views are
  // rendered again. On coarse meshes (several samples per triangle)
  // rebuilding would cost more than rendering.
  const bool useBits =
    analytic && estimator.GetNumberOfSamples() <= 2 * input.Triangles.GetNumberOfTriangles();
  const std::size_t visibilityWords = useBits ? estimator.GetNumberOfVisibilityWords() : 0;
  const std::size_t bitsBytes = tracks.size() * nv * visibilityWords * sizeof(uint64_t);
  // (dropped once the histograms are sure to fit: see `process`)
  bool bitsCached = reusing ? entry->BitsKept : useBits && bitsBytes <= opt.CacheLimitBytes;
  // what the histograms may take besides the bits
  const std::size_t histogramBudget = opt.CacheLimitBytes - (bitsCached ? bitsBytes : 0);
  std::size_t cacheBytes = 0, histogramsKept = 0;
  bool histogramsCached = reusing ? entry->HistogramsKept : true;
  for (auto& t : tracks)
  {
    t.Visibility.reset(reusing ? entry->Bits.release()
        : bitsCached           ? new uint64_t[nv * visibilityWords]
                               : nullptr);
  }
  auto visibilityOf = [&](Track& t, std::size_t v) -> uint64_t* {
    return bitsCached ? t.Visibility.get() + v * visibilityWords : nullptr;
  };
  // a(o,v) of view v from its id image (with the analytic estimator also
  // into `bits` when not null).
  // The samples' pixels of the view the running job builds, when the block
  // marking found them (see `pipeline`); null otherwise.
  const uint32_t* jobPixels = nullptr;
  auto histogram = [&](std::size_t v, const uint32_t* image, const std::vector<float>& depth,
                     ViewHistogram& out, uint64_t* bits, uint64_t* singles) {
    if (analytic)
    {
      estimator.Build(camera(v), image, depth.empty() ? nullptr : depth.data(), scratch, out, bits,
        jobPixels, singles);
    }
    else
    {
      BuildHistogram(image, pixels, pixelWeights, input.TriangleCell, scratch, out);
    }
  };

  const bool needsSelection =
    opt.Importance == ImportanceMode::BestViews || opt.Importance == ImportanceMode::SalientViews;
  // Distributed: this process takes every NumberOfProcesses-th view (see Options).
  const bool split = opt.NumberOfProcesses > 1 && opt.SumAcrossProcesses && !needsSelection &&
    !opt.ComputeSaliency;
  const std::size_t np = split ? static_cast<std::size_t>(opt.NumberOfProcesses) : 1;
  const std::size_t rank = split ? static_cast<std::size_t>(opt.ProcessIndex) % np : 0;
  auto owns = [np, rank](std::size_t v) { return v % np == rank; };
  std::size_t owned = 0;
  for (std::size_t v = 0; v < nv; ++v)
  {
    owned += owns(v);
  }
  // Work units for progress: pass 1 renders, pass 2 per-view measures (and
  // two more passes when a view selection reshapes p(V)).
  const double totalUnits = static_cast<double>(owned) * (needsSelection ? 4 : 2);
  double doneUnits = 0;
  auto step = [&]() {
    doneUnits += 1;
    if (progress && !progress(std::min(1.0, doneUnits / totalUnits)))
    {
      aborted = true;
      error = "aborted";
      return false;
    }
    return true;
  };

  std::size_t agreeing = 0, union_ = 0;

  // Renders view v into t.Image (and t.Depth); `side`, when not empty, runs
  // meanwhile on the backend's threads (SharesThreads).
  auto render = [&](Track& t, std::size_t v, const std::function<void()>& side,
                  const uint8_t* blocks) {
    const auto t0 = Clock::now();
    // (the interface's defaults make this Render without a depth image, a
    // job or blocks)
    float* depth = t.Depth.empty() ? nullptr : t.Depth.data();
    const bool ok =
      t.Backend->RenderWithDepthAndJob(camera(v), t.Image.data(), depth, side, blocks, error);
    visibilitySeconds += since(t0);
    if (!ok)
    {
      error = std::string(t.Backend->GetName()) + ": " + error;
      return false;
    }
    return true;
  };

  // Pass 1: render every view, histogram it, add it to the channel.
  const double customMax = opt.Importance == ImportanceMode::Custom
    ? *std::max_element(opt.CustomWeights.begin(), opt.CustomWeights.end())
    : 1.0;
  auto baseWeight = [&](std::size_t v, const ViewHistogram& h) {
    switch (opt.Importance)
    {
      case ImportanceMode::Uniform:
        return 1.0;
      case ImportanceMode::Custom:
        // Scaled to a maximum of 1: equal weights give exactly Uniform's numbers.
        return opt.CustomWeights[v] / customMax;
      default:
        return h.Total; // ProjectedArea, and the first pass of a selection
    }
  };
  for (auto& t : tracks)
  {
    t.Channel.Initialize(nc, nv, opt.EntropicIndex);
    if (!opt.ViewColors.empty())
    {
      t.Channel.SetViewColors(opt.ViewColors);
    }
  }
  ViewHistogram h;
  // Histograms and channel sums of view v-1 (on a second thread) overlap the
  // rendering of view v; only this thread renders and reports progress.
  auto process = [&](std::size_t v) {
    if (tracks.size() == 2)
    {
      const uint32_t* a = tracks[0].Pending.data();
      const uint32_t* b = tracks[1].Pending.data();
      for (std::size_t p = 0; p < pixels; ++p)
      {
        if (a[p] | b[p])
        {
          ++union_;
          agreeing += (a[p] == b[p]);
        }
      }
    }
    for (auto& t : tracks)
    {
      uint64_t* singles =
        histogramsCached && !t.SingleBits.empty() ? t.SingleBits.data() : nullptr;
      histogram(v, t.Pending.data(), t.PendingDepth, h, visibilityOf(t, v), singles);
      t.Channel.AddView(v, baseWeight(v, h), h);
      if (histogramsCached)
      {
        cacheBytes += t.Cache->Add(v, h, singles);
        ++histogramsKept;
        // With the bits to fall back on, the histograms stop as soon as
        // their first views say that all of them would not fit: filling the
        // budget only to drop it costs the memory and its page faults.
        const std::size_t expected = cacheBytes / histogramsKept * owned * tracks.size();
        if (cacheBytes > histogramBudget ||
          (bitsCached && histogramsKept >= 8 && expected > histogramBudget))
        {
          histogramsCached = false;
          for (auto& u : tracks)
          {
            u.Cache->Clear();
          }
        }
        else if (bitsCached && histogramsKept == 8 && expected <= histogramBudget / 10 * 7)
        {
          // Conversely, when the first views say that the histograms fit
          // with room to spare, the bits stop: recording them costs Build
          // about 5 %, for nothing. Should the histograms still outgrow the
          // budget, the later passes render the views again.
          bitsCached = false;
          for (auto& u : tracks)
          {
            u.Visibility.reset();
          }
        }
      }
    }
  };
  SerialWorker processing;
  auto finishProcessing = [&processing]() { processing.Wait(); };
  // Renders the owned views of `ts` in order; job(v) runs on the worker with
  // each track's Pending (and PendingDepth) holding view v while view v + 1
  // renders. Returns false on a render error or an abort, with the worker
  // finished either way and the second buffers released.
  //
  // A single backend that renders on threads of its own (SharesThreads: Embree)
  // runs job(v) among its tiles instead, so that the per-view work and the
  // rendering share the cores rather than oversubscribe them.
  auto pipeline = [&](const std::vector<Track*>& ts, const std::function<void(std::size_t)>& job,
                    bool reportsProgress) {
    for (Track* t : ts)
    {
      t->Pending.assign(pixels, 0);
      t->PendingDepth.assign(t->Depth.size(), 0.0f);
    }
    const bool shared = ts.size() == 1 && ts[0]->Backend->SharesThreads();
    // The analytic estimator reads the pixels of its samples only: a backend
    // that can leave blocks of pixels out renders just the blocks that hold
    // one (the mask of view v is made while view v - 1 renders).
    const int blockSize = shared && analytic ? ts[0]->Backend->GetBlockSize() : 0;
    std::vector<uint8_t> blocks, nextBlocks;
    // The samples' pixels that the marking found, for Build (which then does
    // not project the samples again): those of view v go with its blocks.
    std::vector<uint32_t> pixels, nextPixels;
    auto runJob = [&](std::size_t v, const std::vector<uint32_t>& found) {
      jobPixels = found.empty() ? nullptr : found.data();
      job(v);
      jobPixels = nullptr;
    };
    auto nextOwned = [&](std::size_t v) {
      for (++v; v < nv && !owns(v); ++v)
      {
      }
      return v;
    };
    if (blockSize > 0)
    {
      const std::size_t first = owns(0) ? 0 : nextOwned(0);
      if (first < nv)
      {
        estimator.MarkBlocks(camera(first), blockSize, blocks, &pixels);
      }
    }
    // An exception leaving here (std::bad_alloc, or thrown by a progress
    // observer) first waits for the worker's job, which reads the buffers above.
    struct WaitOnUnwind
    {
      SerialWorker& Worker;
      ~WaitOnUnwind()
      {
        if (std::uncaught_exceptions() > 0)
        {
          this->Worker.WaitQuietly();
        }
      }
    } waitOnUnwind{ processing };
    bool ok = true;
    bool pending = false; // shared: job(pendingView) is still to run
    std::size_t pendingView = 0;
    for (std::size_t v = 0; v < nv && ok; ++v)
    {
      if (!owns(v))
      {
        continue;
      }
      if (shared)
      {
        const std::size_t next = nextOwned(v);
        const bool marks = blockSize > 0 && next < nv;
        std::function<void()> side;
        if (pending || marks)
        {
          side = [&, pending, pendingView, marks, next]() {
            if (pending)
            {
              runJob(pendingView, nextPixels); // the pending view's (swapped there)
            }
            if (marks)
            {
              estimator.MarkBlocks(camera(next), blockSize, nextBlocks, &nextPixels);
            }
          };
        }
        ok = render(*ts[0], v, side, blockSize > 0 ? blocks.data() : nullptr);
        blocks.swap(nextBlocks);
        pixels.swap(nextPixels);
        pending = false;
      }
      else
      {
        for (std::size_t k = 0; k < ts.size() && ok; ++k)
        {
          ok = render(*ts[k], v, nullptr, nullptr);
        }
      }
      if (!ok)
      {
        break;
      }
      if (!shared)
      {
        finishProcessing();
      }
      for (Track* t : ts)
      {
        t->Image.swap(t->Pending);
        t->Depth.swap(t->PendingDepth);
      }
      if (shared)
      {
        pending = true;
        pendingView = v;
      }
      else
      {
        processing.Submit([&job, v]() { job(v); });
      }
      ok = !reportsProgress || step();
    }
    if (ok && pending)
    {
      runJob(pendingView, nextPixels);
    }
    finishProcessing();
    for (Track* t : ts)
    {
      std::vector<uint32_t>().swap(t->Pending);
      std::vector<float>().swap(t->PendingDepth);
    }
    return ok;
  };
  std::vector<Track*> allTracks;
  for (auto& t : tracks)
  {
    allTracks.push_back(&t);
  }
  // A histogram for later passes: from the cache, or rendered again.
  auto fetch = [&](Track& t, std::size_t v, ViewHistogram& out) -> const ViewHistogram* {
    if (!histogramsCached && bitsCached)
    {
      estimator.Rebuild(camera(v), visibilityOf(t, v), scratch, out);
      return &out;
    }
    if (histogramsCached)
    {
      t.Cache->Get(v, out);
      return &out;
    }
    if (!render(t, v, nullptr, nullptr))
    {
      return nullptr;
    }
    histogram(v, t.Image.data(), t.Depth, out, nullptr, nullptr);
    return &out;
  };

  // A run on the visibility of the last one (TakeEntry) reads its histograms
  // back instead of rendering, in the same order into the same channel: view
  // v's into the channel while the worker reads back the next one.
  auto replay = [&]() {
    Track& t = tracks[0];
    ViewHistogram current, next;
    std::size_t v = 0;
    for (; v < nv && !owns(v); ++v)
    {
    }
    if (v < nv)
    {
      fetch(t, v, current);
    }
    while (v < nv)
    {
      std::size_t w = v + 1;
      for (; w < nv && !owns(w); ++w)
      {
      }
      if (w < nv)
      {
        processing.Submit([&, w]() { fetch(t, w, next); });
      }
      t.Channel.AddView(v, baseWeight(v, current), current);
      const bool going = step();
      finishProcessing();
      if (!going)
      {
        return false;
      }
      std::swap(current, next);
      v = w;
    }
    return true;
  };
  if (!(reusing ? replay() : pipeline(allTracks, process, true)))
  {
    return false;
  }
  if (split)
  {
    for (auto& t : tracks)
    {
      t.Channel.SumAcrossProcesses(opt.SumAcrossProcesses);
    }
    double counts[2] = { static_cast<double>(union_), static_cast<double>(agreeing) };
    opt.SumAcrossProcesses(counts, 2);
    union_ = static_cast<std::size_t>(counts[0]);
    agreeing = static_cast<std::size_t>(counts[1]);
  }

  auto viewPass = [&](Track& t) {
    Result& r = *t.Out;
    r.VMI.assign(nv, 0.0);
    r.ViewEntropy.assign(nv, 0.0);
    r.GeneralizedVMI.assign(nv, 0.0);
    auto store = [&](std::size_t v, const ViewMeasures& m) {
      r.VMI[v] = m.VMI;
      r.ViewEntropy[v] = m.Entropy;
      r.GeneralizedVMI[v] = m.GeneralizedMI;
    };
    auto measure = [&](std::size_t v, const ViewHistogram& hv) {
      store(v, t.Channel.ComputeViewMeasures(v, hv));
    };
    // Distributed: each process measured its own views (the others are 0).
    auto combine = [&]() {
      if (split)
      {
        for (std::vector<double>* a : { &r.VMI, &r.ViewEntropy, &r.GeneralizedVMI })
        {
          opt.SumAcrossProcesses(a->data(), a->size());
        }
      }
    };
    const bool reportsProgress = &t == &tracks[0];
    if (histogramsCached || bitsCached)
    {
      // Read-only over the cache: split the views across the hardware threads.
      const std::size_t nt =
        std::max<std::size_t>(1, std::min<std::size_t>(std::thread::hardware_concurrency(), nv));
      // When nothing reads the histograms after this pass, the threads free
      // the cache's blocks as they are done with them.
      const bool lastRead =
        histogramsCached && !needsSelection && !opt.ComputeSaliency && !entry;
      if (histogramsCached)
      {
        t.Cache->PrepareDot(t.Channel.GetLog2CellProbabilities().data());
      }
      if (lastRead)
      {
        t.Cache->PrepareLastRead();
      }
      // The views go out in runs of eight, in order, to whichever thread is
      // free: on a shared machine one thread can stall for a while, and
      // fixed halves left the other one waiting at the end.
      constexpr std::size_t RunOfViews = 8;
      std::atomic<std::size_t> nextView(0);
      std::vector<std::thread> workers;
      for (std::size_t k = 0; k < nt; ++k)
      {
        workers.emplace_back([&]() {
          // Each thread its own histogram and (zeroed) scratch for Rebuild.
          ViewHistogram rebuilt;
          std::vector<double> own(histogramsCached ? 0 : nc, 0.0);
          for (std::size_t first = nextView.fetch_add(RunOfViews); first < nv;
               first = nextView.fetch_add(RunOfViews))
          {
            const std::size_t last = std::min(nv, first + RunOfViews);
            // The run's views whose measures come from a dot product, all
            // dotted in one sweep over the samples.
            std::size_t dotted[RunOfViews];
            double dots[RunOfViews];
            std::size_t nd = 0;
            for (std::size_t v = first; v < last; ++v)
            {
              if (owns(v) && !histogramsCached)
              {
                estimator.Rebuild(camera(v), visibilityOf(t, v), own, rebuilt);
                measure(v, rebuilt);
              }
              else if (owns(v))
              {
                if (t.Channel.MeasuresFromDot(v, t.Cache->Get(v).Total))
                {
                  dotted[nd++] = v;
                }
                else
                {
                  t.Cache->Get(v, rebuilt);
                  measure(v, rebuilt);
                }
              }
            }
            if (nd > 0)
            {
              t.Cache->DotBatch(dotted, nd, dots);
              for (std::size_t k = 0; k < nd; ++k)
              {
                const std::size_t v = dotted[k];
                store(v, t.Channel.ComputeViewMeasuresFromDot(v, dots[k], t.Cache->Get(v).Total));
              }
            }
            for (std::size_t v = first; v < last && lastRead; ++v)
            {
              t.Cache->FinishedReading(v);
            }
          }
        });
      }
      for (auto& w : workers)
      {
        w.join();
      }
      for (std::size_t v = 0; v < owned && reportsProgress; ++v)
      {
        if (!step())
        {
          return false;
        }
      }
      combine();
      return true;
    }
    // Past the cache: render the views again, each one's histogram and
    // measures on the worker while the next one renders (as in pass 1).
    ViewHistogram hw;
    auto job = [&t, &hw, &histogram, &measure](std::size_t v) {
      histogram(v, t.Pending.data(), t.PendingDepth, hw, nullptr, nullptr);
      measure(v, hw);
    };
    if (!pipeline({ &t }, job, reportsProgress))
    {
      return false;
    }
    combine();
    return true;
  };


  for (auto& t : tracks)
  {
    t.Channel.FinishCells();
    if (!viewPass(t))
    {
      return false;
    }
    t.Out->BestViewRank.assign(nv, 0);
    if (opt.Importance == ImportanceMode::Custom)
    {
      double sum = 0.0;
      for (double p : t.Channel.GetViewProbabilities())
      {
        sum += p;
      }
      if (!(sum > 0.0))
      {
        error = "Custom importance: every viewpoint with a non-zero weight sees nothing of the mesh";
        return false;
      }
    }
  }

  // Polygonal saliency on the first channel (it drives SalientViews).
  if (opt.ComputeSaliency || opt.Importance == ImportanceMode::SalientViews)
  {
    CellAdjacency adjacency;
    BuildCellAdjacency(input.Triangles, input.TriangleCell, nc, adjacency);
    for (auto& t : tracks)
    {
      auto source = [&](std::size_t v) { return fetch(t, v, h); };
      if (!ComputeSaliency(t.Channel, source, adjacency, t.Out->Saliency, error))
      {
        return false;
      }
    }
  }

  if (needsSelection)
  {
    for (auto& t : tracks)
    {
      Result& r = *t.Out;
      std::vector<double> weights;
      auto source = [&](std::size_t v) { return fetch(t, v, h); };
      if (!SelectViewImportance(opt, t.Channel, r.VMI, source,
            r.Saliency.empty() ? nullptr : &r.Saliency, weights, r.BestViewRank, error))
      {
        return false;
      }
      t.Channel.Initialize(nc, nv, opt.EntropicIndex);
      if (!opt.ViewColors.empty())
      {
        t.Channel.SetViewColors(opt.ViewColors); // Initialize dropped them
      }
      for (std::size_t v = 0; v < nv; ++v)
      {
        const ViewHistogram* hv = fetch(t, v, h);
        if (!hv)
        {
          return false;
        }
        t.Channel.AddView(v, weights[v], *hv);
        if (&t == &tracks[0] && !step())
        {
          return false;
        }
      }
      t.Channel.FinishCells();
      if (!viewPass(t))
      {
        return false;
      }
    }
  }

  const std::vector<double> cellArea =
    CellAreas(input.Triangles, input.TriangleCell, input.NumberOfCells);
  for (auto& t : tracks)
  {
    Result& r = *t.Out;
    const InformationChannel& c = t.Channel;
    r.PMI = c.GetPMI();
    r.GeneralizedPMI = c.GetGeneralizedPMI();
    r.VisibleArea = c.GetVisibleArea();
    r.CellProbability = c.GetCellProbabilities();
    r.AmbientOcclusion = NormalizeToAmbientOcclusion(
      opt.EntropicIndex == 1.0 ? r.PMI : r.GeneralizedPMI, opt.NormalizationClip, cellArea);
    r.ViewDirections = dirs;
    r.ViewTriangles = sphereTris;
    r.ViewProbability = c.GetViewProbabilities();
    r.ProjectedArea = c.GetViewAreas();
    r.MutualInformation = c.GetMutualInformation();
    r.GeneralizedMutualInformation = c.GetGeneralizedMutualInformation();
    r.HistogramsCached = histogramsCached || bitsCached;
    r.SetupSeconds = setupSeconds;
    r.VisibilitySeconds = visibilitySeconds;
    r.ChannelSeconds = since(start) - setupSeconds - visibilitySeconds;
    if (c.HasViewColors())
    {
      r.ColorInformation = c.GetColorInformation();
      r.ColorAmbientOcclusion =
        NormalizeColorToAmbientOcclusion(r.ColorInformation, opt.NormalizationClip, cellArea);
      r.ViewColors = opt.ViewColors;
    }
    r.BestViewpoint = -1;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t v = 0; v < nv; ++v)
    {
      if (r.ProjectedArea[v] > 0.0 && r.VMI[v] < best)
      {
        best = r.VMI[v];
        r.BestViewpoint = static_cast<int>(v);
      }
    }
  }

  if (isReordered)
  {
    for (auto& t : tracks)
    {
      Result& r = *t.Out;
      RestoreCellOrder(r.PMI, oldCell);
      RestoreCellOrder(r.GeneralizedPMI, oldCell);
      RestoreCellOrder(r.VisibleArea, oldCell);
      RestoreCellOrder(r.AmbientOcclusion, oldCell);
      RestoreCellOrder(r.CellProbability, oldCell);
      RestoreCellOrder(r.Saliency, oldCell);
      RestoreCellOrder(r.ColorInformation, oldCell, 3);
      RestoreCellOrder(r.ColorAmbientOcclusion, oldCell, 3);
    }
  }

  if (secondary && stats)
  {
    stats->Pixels = union_;
    stats->Agreeing = agreeing;
    stats->PixelAgreement = union_ ? static_cast<double>(agreeing) / union_ : 1.0;
    double maxDiff = 0.0;
    for (std::size_t o = 0; o < nc; ++o)
    {
      const double a = result.PMI[o], b = secondaryResult->PMI[o];
      if (std::isfinite(a) && std::isfinite(b))
      {
        maxDiff = std::max(maxDiff, std::fabs(a - b));
      }
    }
    stats->MaxPMIDifference = maxDiff;
    stats->PMICorrelation = Pearson(result.PMI, secondaryResult->PMI);
  }
  if (entry)
  {
    KeepEntry(*reuse.Cache, std::move(entry), tracks[0], analytic ? std::move(ownEstimator) : nullptr,
      histogramsCached, bitsCached, bitsBytes);
  }
  return true;
}

} // namespace

bool RunAmbientOcclusion(const SurfaceInput& input, const Options& options,
  VisibilityBackend* primary, VisibilityBackend* secondary, const ProgressCallback& progress,
  Result& result, Result* secondaryResult, CrossCheckStats* stats, bool& aborted,
  std::string& error)
{
  return Run(input, options, primary, secondary, progress, result, secondaryResult, stats, aborted,
    error, Reuse());
}

bool RunAmbientOcclusion(const SurfaceInput& input, const Options& options,
  const std::string& backendName, VisibilityBackend* primary, VisibilityCache& cache,
  const ProgressCallback& progress, Result& result, bool& aborted, std::string& error)
{
  Reuse reuse;
  reuse.Cache = &cache;
  reuse.BackendName = backendName;
  return Run(input, options, primary, nullptr, progress, result, nullptr, nullptr, aborted, error,
    reuse);
}

} // namespace itao
