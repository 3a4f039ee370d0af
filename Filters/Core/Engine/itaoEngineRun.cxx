// SPDX-License-Identifier: BSD-3-Clause
#include "itaoEngineRun.h"

#include "itaoColorAO.h"
#include "itaoImportance.h"
#include "itaoSaliency.h"
#include "itaoStatistics.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <limits>
#include <utility>

namespace itao
{
namespace
{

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

/// Triangles from which the estimator's samples are placed on a thread of
/// their own while the backends take the scene (StartEstimator).
constexpr std::size_t ConcurrentEstimatorTriangles = std::size_t(1) << 17;

/// The views of a run of the stored pass 2 go out in runs of this many, in
/// order, to whichever thread is free.
constexpr std::size_t RunOfViews = 32;

} // namespace

EngineRun::EngineRun(const SurfaceInput& input, const Options& options,
  const EngineServices& services, Result& result, std::string& error)
  : Given(input)
  , Opt(options)
  , Services(services)
  , Primary(result)
  , Error(error)
  , Start(Clock::now())
  , Pool(services.NumberOfThreads, ThreadPool::StartFailure::RunWithFewer)
{
}

EngineRun::~EngineRun() = default;

double EngineRun::Since(Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

bool EngineRun::Execute()
{
  if (!this->SetUp() || !(this->CanReuseChannel() ? this->ReuseChannel() : this->ComputeChannel()))
  {
    return false;
  }
  this->RestoreOrder();
  this->CrossCheck();
  this->KeepVisibility();
  return true;
}

/// The passes over the views, into each track's result (in the engine's cell order).
bool EngineRun::ComputeChannel()
{
  if (!this->AccumulateViews())
  {
    return false;
  }
  this->SumAcrossProcesses();
  if (!this->MeasureAllViews() || !this->ComputeSaliency() || !this->SelectViews())
  {
    return false;
  }
  this->CollectResults();
  this->KeepChannel();
  return true;
}

/// Whether the channel of the cache's entry can stand for this run's (VisibilityCache).
bool EngineRun::CanReuseChannel() const
{
  return this->Reusing && this->Entry && this->Entry->Channel && !this->Split &&
    this->Tracks.size() == 1 && SameChannelOptions(this->Entry->ChannelOptions, this->Opt);
}

/**
 * The result from the kept channel (CanReuseChannel), with the AO normalised
 * again (this run's NormalizationClip); false when the progress callback
 * asks to stop.
 */
bool EngineRun::ReuseChannel()
{
  Result& r = *this->Tracks[0].Out;
  r = *this->Entry->Channel;
  r.VisibilityReused = true;
  r.ChannelReused = true;
  // the same options: colours where the kept run had them (CheckOptions)
  this->NormalizeResult(r,
    CellAreas(this->Input->Triangles, this->Input->TriangleCell, this->NumberOfCells),
    !this->Opt.ViewColors.empty());
  r.SetupSeconds = this->SetupSeconds;
  r.VisibilitySeconds = this->VisibilitySeconds;
  r.ChannelSeconds = Since(this->Start) - this->SetupSeconds - this->VisibilitySeconds;
  return this->Report(1.0);
}

/// A copy of the first track's result, without its AO, into the cache's entry (ReuseChannel).
void EngineRun::KeepChannel()
{
  if (!this->Entry || this->Split || this->Tracks.size() != 1)
  {
    return;
  }
  auto kept = std::make_unique<Result>(*this->Tracks[0].Out);
  kept->AmbientOcclusion = std::vector<float>();
  kept->ColorAmbientOcclusion = std::vector<float>();
  kept->ChannelReused = false;
  this->Entry->Channel = std::move(kept);
  this->Entry->ChannelOptions = this->Opt;
  this->Entry->ChannelOptions.SumAcrossProcesses = nullptr;
}

// ---------------------------------------------------------------- set-up

bool EngineRun::SetUp()
{
  if (this->Services.Secondary && !this->Services.SecondaryResult)
  {
    this->Error = "a cross-check (a second backend) needs a result for it";
    return false;
  }
  this->TakeVisibility();
  this->Primary.VisibilityReused = this->Reusing;
  if (!this->Services.Primary && !this->Reusing)
  {
    this->Error = "no visibility backend";
    return false;
  }
  const int level = options::ViewpointSubdivision.Clamp(this->Opt.ViewpointSubdivision);
  this->Resolution = options::Resolution.Clamp(this->Opt.Resolution);
  this->Pixels = static_cast<std::size_t>(this->Resolution) * this->Resolution;
  std::vector<double> dirs;
  MakeIcosphere(level, dirs, this->SphereTriangles);
  this->NumberOfViews = dirs.size() / 3;
  this->Cameras =
    ViewCameras(std::move(dirs), this->Opt.DistanceFactor, this->Opt.Proj, this->Resolution);
  if (!this->CheckOptions())
  {
    return false;
  }
  // The run works on the cells and triangles in a spatial order (see
  // ReorderSpatially); RestoreOrder puts the per-cell results back.
  const bool isReordered = ReorderSpatially(this->Given, this->Reordered, this->OldCell);
  if (!isReordered)
  {
    this->OldCell.clear();
  }
  this->Input = isReordered ? &this->Reordered : &this->Given;
  this->NumberOfCells = this->Input->NumberOfCells;
  this->MakeTracks();
  this->Analytic = this->Opt.Estimator == AreaEstimator::Analytic;
  // The estimator's samples are placed while the backends take the scene
  // (Embree builds its BVH): neither reads what the other writes.
  std::future<void> estimator = this->StartEstimator();
  const bool uploaded = this->SetUpBackends();
  estimator.get();
  if (!uploaded)
  {
    return false;
  }
  this->SetUpViewSplit();
  this->SetUpEstimator();
  for (Track& t : this->Tracks)
  {
    this->InitializeChannel(t);
  }
  return true;
}

bool EngineRun::CheckOptions()
{
  const std::size_t nv = this->NumberOfViews;
  if (this->Opt.Importance == ImportanceMode::Custom &&
    !CheckCustomWeights(this->Opt.CustomWeights, nv, this->Error))
  {
    return false;
  }
  if (this->Opt.Importance == ImportanceMode::Custom)
  {
    this->CustomMax =
      *std::max_element(this->Opt.CustomWeights.begin(), this->Opt.CustomWeights.end());
  }
  if (!this->Opt.ViewColors.empty() && this->Opt.ViewColors.size() != 3 * nv)
  {
    this->Error = "Colour AO needs " + std::to_string(3 * nv) +
      " colour values (RGB per viewpoint), got " + std::to_string(this->Opt.ViewColors.size());
    return false;
  }
  return true;
}

/**
 * Takes the VisibilityCache's entry for this run when it holds one (the run
 * then renders nothing), else makes a new one keyed for it; none without a
 * cache or with a cross-check. The cache is empty afterwards either way: a
 * run that fails leaves nothing behind.
 */
void EngineRun::TakeVisibility()
{
  VisibilityCache* cache = this->Services.Secondary ? nullptr : this->Services.Cache;
  if (!cache)
  {
    return;
  }
  std::string name = this->Services.BackendName;
  if (name.empty() && this->Services.Primary)
  {
    name = this->Services.Primary->GetName();
  }
  VisibilityKey key = MakeVisibilityKey(this->Given, this->Opt, name);
  this->Entry = cache->Take(key);
  cache->Release();
  this->Reusing = this->Entry != nullptr;
  if (!this->Entry)
  {
    this->Entry = std::make_unique<VisibilityCache::Entry>();
    this->Entry->Key = std::move(key);
  }
}

void EngineRun::MakeTracks()
{
  this->Tracks.resize(this->Services.Secondary ? 2 : 1);
  this->Tracks[0].Backend = this->Services.Primary;
  this->Tracks[0].Out = &this->Primary;
  if (this->Services.Secondary)
  {
    this->Tracks[1].Index = 1;
    this->Tracks[1].Backend = this->Services.Secondary;
    this->Tracks[1].Out = this->Services.SecondaryResult;
  }
}

/// Gives the backends the scene and sizes their images (nothing to do in a replay).
bool EngineRun::SetUpBackends()
{
  for (Track& t : this->Tracks)
  {
    if (this->Reusing)
    {
      break;
    }
    const auto t0 = Clock::now();
    const bool uploaded =
      t.Backend->SetScene(this->Input->Triangles, this->Opt.CullBackFaces, this->Error);
    this->SetupSeconds += Since(t0);
    if (!uploaded)
    {
      this->Error = std::string(t.Backend->GetName()) + ": " + this->Error;
      return false;
    }
    t.Image.assign(this->Pixels, 0);
    if (this->Analytic && t.Backend->ProvidesDepth())
    {
      t.Depth.assign(this->Pixels, 0.0f);
    }
  }
  return true;
}

/**
 * The area estimator: the kept one when reusing, else a new one, whose
 * samples (with the analytic estimator) are placed on a thread of its own
 * from ConcurrentEstimatorTriangles triangles on, otherwise (or where no
 * thread can be started) at the future's get.
 */
std::future<void> EngineRun::StartEstimator()
{
  this->Estimator = this->Reusing && this->Entry->Estimator
    ? std::move(this->Entry->Estimator)
    : std::make_unique<AnalyticAreaEstimator>();
  if (!this->Analytic || this->Reusing)
  {
    std::promise<void> none;
    none.set_value();
    return none.get_future();
  }
  auto place = [this] {
    const SurfaceInput& in = *this->Input;
    this->Estimator->Initialize(in.Triangles, in.TriangleCell, this->NumberOfCells,
      this->Cameras(0), this->Opt.SolidAngleWeighting, this->Opt.CullBackFaces);
  };
  // A thread costs more than placing the samples of a small surface.
  return RunBeside(
    place, this->Input->Triangles.GetNumberOfTriangles() >= ConcurrentEstimatorTriangles);
}

/// The pixels' weights (the pixel estimator) and the ViewStore.
void EngineRun::SetUpEstimator()
{
  const SurfaceInput& in = *this->Input;
  if (!this->Analytic)
  {
    this->PixelWeights = itao::PixelWeights(this->Cameras(0), this->Opt.SolidAngleWeighting);
  }
  this->Scratch.assign(this->NumberOfCells, 0.0);
  ViewStore::Layout layout;
  layout.Tracks = this->Tracks.size();
  layout.LimitBytes = this->Opt.CacheLimitBytes;
  layout.Estimator = this->Analytic ? this->Estimator.get() : nullptr;
  layout.UseBits = this->Analytic &&
    this->Estimator->GetNumberOfSamples() <= 2 * in.Triangles.GetNumberOfTriangles();
  layout.OwnedViews = this->NumberOwned;
  this->Store = this->Reusing ? std::make_unique<ViewStore>(layout, this->Cameras, *this->Entry)
                              : std::make_unique<ViewStore>(layout, this->Cameras);
}

/// The views this process renders, and the progress's work units.
void EngineRun::SetUpViewSplit()
{
  this->NeedsSelection = this->Opt.Importance == ImportanceMode::BestViews ||
    this->Opt.Importance == ImportanceMode::SalientViews;
  // Distributed: this process takes every NumberOfProcesses-th view (see Options).
  this->Split = this->Opt.NumberOfProcesses > 1 && this->Opt.SumAcrossProcesses &&
    !this->NeedsSelection && !this->Opt.ComputeSaliency;
  const std::size_t np = this->Split ? static_cast<std::size_t>(this->Opt.NumberOfProcesses) : 1;
  const std::size_t rank = this->Split ? static_cast<std::size_t>(this->Opt.ProcessIndex) % np : 0;
  this->Owned.assign(this->NumberOfViews, 0);
  this->NumberOwned = 0;
  for (std::size_t v = 0; v < this->NumberOfViews; ++v)
  {
    this->Owned[v] = v % np == rank;
    this->NumberOwned += this->Owned[v];
  }
  // Work units: pass 1 renders, pass 2 per-view measures (and two more
  // passes when a view selection reshapes p(V)).
  this->TotalUnits = static_cast<double>(this->NumberOwned) * (this->NeedsSelection ? 4 : 2);
  this->DoneUnits = 0.0;
}

void EngineRun::InitializeChannel(Track& t)
{
  t.Channel.Initialize(this->NumberOfCells, this->NumberOfViews, this->Opt.EntropicIndex);
  if (!this->Opt.ViewColors.empty())
  {
    t.Channel.SetViewColors(this->Opt.ViewColors);
  }
}

// ---------------------------------------------------------------- small helpers

bool EngineRun::Step()
{
  this->DoneUnits += 1;
  return this->Report(std::min(1.0, this->DoneUnits / this->TotalUnits));
}

bool EngineRun::Report(double fraction)
{
  const ProgressCallback& progress = this->Services.Progress;
  if (progress && !progress(fraction))
  {
    this->Aborted = true;
    this->Error = "aborted";
    return false;
  }
  return true;
}

double EngineRun::BaseWeight(std::size_t v, const ViewHistogram& h) const
{
  switch (this->Opt.Importance)
  {
    case ImportanceMode::Uniform:
      return 1.0;
    case ImportanceMode::Custom:
      // Scaled to a maximum of 1: equal weights give exactly Uniform's numbers.
      return this->Opt.CustomWeights[v] / this->CustomMax;
    default:
      return h.Total; // ProjectedArea, and the first pass of a selection
  }
}

std::size_t EngineRun::FirstOwned() const
{
  return this->NumberOfViews > 0 && this->Owns(0) ? 0 : this->NextOwned(0);
}

std::size_t EngineRun::NextOwned(std::size_t v) const
{
  for (++v; v < this->NumberOfViews && !this->Owns(v); ++v)
  {
  }
  return v;
}

// ---------------------------------------------------------------- rendering

/// Renders view v into t.Image (and t.Depth); `side`, when not empty, runs
/// meanwhile on the backend's threads (SharesThreads).
bool EngineRun::Render(
  Track& t, std::size_t v, const std::function<void()>& side, const uint8_t* blocks)
{
  const auto t0 = Clock::now();
  // (the interface's defaults make this Render without a depth image, a
  // job or blocks)
  float* depth = t.Depth.empty() ? nullptr : t.Depth.data();
  const bool ok = t.Backend->RenderWithDepthAndJob(
    this->Cameras(v), t.Image.data(), depth, side, blocks, this->Error);
  this->VisibilitySeconds += Since(t0);
  if (!ok)
  {
    this->Error = std::string(t.Backend->GetName()) + ": " + this->Error;
    return false;
  }
  return true;
}

/// a(o,v) of view v from its id image (with the analytic estimator also
/// into `bits` and `singles` when not null).
void EngineRun::Histogram(std::size_t v, const uint32_t* image, const std::vector<float>& depth,
  ViewHistogram& out, uint64_t* bits, uint64_t* singles)
{
  if (this->Analytic)
  {
    this->Estimator->Build(this->Cameras(v), image, depth.empty() ? nullptr : depth.data(),
      this->Scratch, out, bits, this->JobPixels, singles);
  }
  else
  {
    BuildHistogram(
      image, this->Pixels, this->PixelWeights, this->Input->TriangleCell, this->Scratch, out);
  }
}

/// A histogram for the later passes: from the ViewStore, or rendered again (null: failed).
const ViewHistogram* EngineRun::Fetch(Track& t, std::size_t v, ViewHistogram& out)
{
  if (this->Store->Fetch(t.Index, v, this->Scratch, out))
  {
    return &out;
  }
  if (!this->Render(t, v, nullptr, nullptr))
  {
    return nullptr;
  }
  this->Histogram(v, t.Image.data(), t.Depth, out, nullptr, nullptr);
  return &out;
}

HistogramSource EngineRun::SourceOf(Track& t)
{
  return [this, &t](std::size_t v) { return this->Fetch(t, v, this->Current); };
}

/**
 * Renders the owned views of `ts` in order; job(v) runs with each track's
 * Pending (and PendingDepth) holding view v while view v + 1 renders.
 * Returns false on a render error or an abort, with every job finished
 * either way and the second buffers released.
 */
bool EngineRun::Pipeline(const std::vector<Track*>& ts, const ViewJob& job, bool reportsProgress)
{
  for (Track* t : ts)
  {
    t->Pending.assign(this->Pixels, 0);
    t->PendingDepth.assign(t->Depth.size(), 0.0f);
  }
  // A single backend that renders on threads of its own (SharesThreads:
  // Embree) runs job(v) among its tiles, so that the per-view work and the
  // rendering share the cores rather than oversubscribe them.
  const bool shared = ts.size() == 1 && ts[0]->Backend->SharesThreads();
  const bool ok = shared ? this->PipelineShared(*ts[0], job, reportsProgress)
                         : this->PipelineOverlapped(ts, job, reportsProgress);
  for (Track* t : ts)
  {
    std::vector<uint32_t>().swap(t->Pending);
    std::vector<float>().swap(t->PendingDepth);
  }
  return ok;
}

/// Pipeline with job(v) on a thread of the engine's pool while the calling
/// thread renders view v + 1 (alone on the calling thread with one thread).
bool EngineRun::PipelineOverlapped(
  const std::vector<Track*>& ts, const ViewJob& job, bool reportsProgress)
{
  bool ok = true;
  bool pending = false; // job(pendingView) is still to run
  std::size_t pendingView = 0;
  for (std::size_t v = this->FirstOwned(); v < this->NumberOfViews && ok; v = this->NextOwned(v))
  {
    auto render = [this, &ts, &ok, v]() {
      for (std::size_t k = 0; k < ts.size() && ok; ++k)
      {
        ok = this->Render(*ts[k], v, nullptr, nullptr);
      }
    };
    auto previous = [&job, pending, pendingView]() {
      if (pending)
      {
        job(pendingView);
      }
    };
    ParallelInvoke(this->Pool, render, previous);
    pending = false;
    if (!ok)
    {
      break;
    }
    for (Track* t : ts)
    {
      t->Image.swap(t->Pending);
      t->Depth.swap(t->PendingDepth);
    }
    pending = true;
    pendingView = v;
    ok = !reportsProgress || this->Step();
  }
  if (ok && pending)
  {
    job(pendingView);
  }
  return ok;
}

void EngineRun::RunJob(const ViewJob& job, std::size_t v, const std::vector<uint32_t>& found)
{
  this->JobPixels = found.empty() ? nullptr : found.data();
  job(v);
  this->JobPixels = nullptr;
}

/**
 * What runs among the tiles of a shared backend's render: the pending
 * view's job, then the marking of the next view's blocks (the analytic
 * estimator reads the pixels of its samples only: a backend that can leave
 * blocks of pixels out renders just the blocks that hold one).
 */
std::function<void()> EngineRun::SideJob(
  const ViewJob& job, bool pending, std::size_t pendingView, std::size_t next)
{
  const bool marks = this->Marks.BlockSize > 0 && next < this->NumberOfViews;
  if (!pending && !marks)
  {
    return nullptr;
  }
  return [this, &job, pending, pendingView, marks, next]() {
    BlockMarks& m = this->Marks;
    if (pending)
    {
      this->RunJob(job, pendingView, m.NextPixels); // the pending view's (swapped there)
    }
    if (marks)
    {
      this->Estimator->MarkBlocks(this->Cameras(next), m.BlockSize, m.NextBlocks, &m.NextPixels);
    }
  };
}

/// Pipeline on a SharesThreads backend: job(v) runs among the tiles of view v + 1.
bool EngineRun::PipelineShared(Track& t, const ViewJob& job, bool reportsProgress)
{
  this->Marks = BlockMarks();
  BlockMarks& m = this->Marks;
  m.BlockSize = this->Analytic ? t.Backend->GetBlockSize() : 0;
  if (m.BlockSize > 0)
  {
    const std::size_t first = this->FirstOwned();
    if (first < this->NumberOfViews)
    {
      this->Estimator->MarkBlocks(this->Cameras(first), m.BlockSize, m.Blocks, &m.Pixels);
    }
  }
  bool ok = true;
  bool pending = false; // job(pendingView) is still to run
  std::size_t pendingView = 0;
  for (std::size_t v = this->FirstOwned(); v < this->NumberOfViews && ok; v = this->NextOwned(v))
  {
    const std::function<void()> side = this->SideJob(job, pending, pendingView, this->NextOwned(v));
    ok = this->Render(t, v, side, m.BlockSize > 0 ? m.Blocks.data() : nullptr);
    m.Blocks.swap(m.NextBlocks);
    m.Pixels.swap(m.NextPixels);
    pending = false;
    if (!ok)
    {
      break;
    }
    t.Image.swap(t.Pending);
    t.Depth.swap(t.PendingDepth);
    pending = true;
    pendingView = v;
    ok = !reportsProgress || this->Step();
  }
  if (ok && pending)
  {
    this->RunJob(job, pendingView, m.NextPixels);
  }
  return ok;
}

// ---------------------------------------------------------------- pass 1

bool EngineRun::AccumulateViews()
{
  if (this->Reusing)
  {
    return this->ReplayViews();
  }
  std::vector<Track*> all;
  for (Track& t : this->Tracks)
  {
    all.push_back(&t);
  }
  return this->Pipeline(all, [this](std::size_t v) { this->AccumulateView(v); }, true);
}

/// Pass 1's job: view v's histogram (from each track's Pending) into the
/// track's channel and the ViewStore.
void EngineRun::AccumulateView(std::size_t v)
{
  this->CountAgreement();
  for (Track& t : this->Tracks)
  {
    uint64_t* singles = this->Store->GetSinglesOf(t.Index);
    this->Histogram(
      v, t.Pending.data(), t.PendingDepth, this->Current, this->Store->GetBitsOf(t.Index, v), singles);
    t.Channel.AddView(v, this->BaseWeight(v, this->Current), this->Current);
    this->Store->Add(t.Index, v, this->Current, singles);
  }
}

/// A cross-check's pixel counts of the pending view: covered in either image, and the same in both.
void EngineRun::CountAgreement()
{
  if (this->Tracks.size() != 2)
  {
    return;
  }
  const uint32_t* a = this->Tracks[0].Pending.data();
  const uint32_t* b = this->Tracks[1].Pending.data();
  for (std::size_t p = 0; p < this->Pixels; ++p)
  {
    if (a[p] | b[p])
    {
      ++this->Union;
      this->Agreeing += (a[p] == b[p]);
    }
  }
}

/**
 * Pass 1 of a run on the visibility of the last one: the stored histograms
 * in the same order into the same channel, view v's into the channel while a
 * thread of the pool reads back the next one.
 */
bool EngineRun::ReplayViews()
{
  Track& t = this->Tracks[0];
  ViewHistogram next;
  std::size_t v = this->FirstOwned();
  if (v < this->NumberOfViews)
  {
    this->Fetch(t, v, this->Current);
  }
  while (v < this->NumberOfViews)
  {
    const std::size_t w = this->NextOwned(v);
    bool going = true;
    auto add = [this, &t, &going, v]() {
      t.Channel.AddView(v, this->BaseWeight(v, this->Current), this->Current);
      going = this->Step();
    };
    auto read = [this, &t, &next, w]() {
      if (w < this->NumberOfViews)
      {
        this->Fetch(t, w, next);
      }
    };
    ParallelInvoke(this->Pool, add, read);
    if (!going)
    {
      return false;
    }
    std::swap(this->Current, next);
    v = w;
  }
  return true;
}

/// Distributed: every per-cell and per-view sum, and the cross-check's counts, over all processes.
void EngineRun::SumAcrossProcesses()
{
  if (!this->Split)
  {
    return;
  }
  for (Track& t : this->Tracks)
  {
    t.Channel.SumAcrossProcesses(this->Opt.SumAcrossProcesses);
  }
  double counts[2] = { static_cast<double>(this->Union), static_cast<double>(this->Agreeing) };
  this->Opt.SumAcrossProcesses(counts, 2);
  this->Union = static_cast<std::size_t>(counts[0]);
  this->Agreeing = static_cast<std::size_t>(counts[1]);
}

// ---------------------------------------------------------------- pass 2 and after

/// Ends pass 1 on every track and measures its views.
bool EngineRun::MeasureAllViews()
{
  for (Track& t : this->Tracks)
  {
    t.Channel.FinishCells();
    if (!this->MeasureViews(t))
    {
      return false;
    }
    t.Out->BestViewRank.assign(this->NumberOfViews, 0);
    if (!this->CheckCustomImportance(t))
    {
      return false;
    }
  }
  return true;
}

bool EngineRun::CheckCustomImportance(const Track& t)
{
  if (this->Opt.Importance != ImportanceMode::Custom)
  {
    return true;
  }
  double sum = 0.0;
  for (double p : t.Channel.GetViewProbabilities())
  {
    sum += p;
  }
  if (!(sum > 0.0))
  {
    this->Error = "Custom importance: every viewpoint with a non-zero weight sees nothing of the mesh";
    return false;
  }
  return true;
}

/// Pass 2: VMI, H(v) and Iq(v) of every owned view of `t` into its result.
bool EngineRun::MeasureViews(Track& t)
{
  Result& r = *t.Out;
  r.VMI.assign(this->NumberOfViews, 0.0);
  r.ViewEntropy.assign(this->NumberOfViews, 0.0);
  r.GeneralizedVMI.assign(this->NumberOfViews, 0.0);
  const bool ok = this->Store->HoldsViews() ? this->MeasureStoredViews(t)
                                           : this->MeasureRenderedViews(t);
  if (ok)
  {
    this->CombineMeasures(r);
  }
  return ok;
}

/// Distributed: each process measured its own views (the others are 0).
void EngineRun::CombineMeasures(Result& r) const
{
  if (!this->Split)
  {
    return;
  }
  for (std::vector<double>* a : { &r.VMI, &r.ViewEntropy, &r.GeneralizedVMI })
  {
    this->Opt.SumAcrossProcesses(a->data(), a->size());
  }
}

/// Pass 2 read-only over the ViewStore: runs of views on the pool's threads.
bool EngineRun::MeasureStoredViews(Track& t)
{
  // When nothing reads the histograms after this pass, the threads free
  // the store's memory as they are done with it.
  const bool lastRead = !this->NeedsSelection && !this->Opt.ComputeSaliency && !this->Entry;
  this->Store->PrepareMeasures(t.Index, t.Channel.GetLog2CellProbabilities().data(), lastRead);
  std::vector<ViewMeasures> measures(this->NumberOfViews);
  // Each thread its own histogram and (zeroed) scratch.
  std::vector<ViewHistogram> work(this->Pool.GetNumberOfThreads());
  std::vector<std::vector<double>> scratch(this->Pool.GetNumberOfThreads());
  ParallelFor(this->Pool, this->NumberOfViews, RunOfViews,
    [this, &t, &measures, &work, &scratch](std::size_t first, std::size_t last, int p) {
      if (scratch[p].empty() && this->Store->MeasuresNeedScratch())
      {
        scratch[p].assign(this->NumberOfCells, 0.0);
      }
      this->Store->MeasureViews(
        t.Index, first, last, this->Owned, t.Channel, scratch[p], work[p], measures);
    });
  Result& r = *t.Out;
  for (std::size_t v = 0; v < this->NumberOfViews; ++v)
  {
    if (this->Owns(v))
    {
      r.VMI[v] = measures[v].VMI;
      r.ViewEntropy[v] = measures[v].Entropy;
      r.GeneralizedVMI[v] = measures[v].GeneralizedMI;
    }
  }
  const bool reportsProgress = t.Index == 0;
  for (std::size_t v = 0; v < this->NumberOwned && reportsProgress; ++v)
  {
    if (!this->Step())
    {
      return false;
    }
  }
  return true;
}

/// Pass 2 past the ViewStore: the views rendered again, each one's histogram
/// and measures beside the next one's rendering (as in pass 1).
bool EngineRun::MeasureRenderedViews(Track& t)
{
  Result& r = *t.Out;
  ViewHistogram h;
  auto job = [this, &t, &r, &h](std::size_t v) {
    this->Histogram(v, t.Pending.data(), t.PendingDepth, h, nullptr, nullptr);
    const ViewMeasures m = t.Channel.ComputeViewMeasures(v, h);
    r.VMI[v] = m.VMI;
    r.ViewEntropy[v] = m.Entropy;
    r.GeneralizedVMI[v] = m.GeneralizedMI;
  };
  return this->Pipeline({ &t }, job, t.Index == 0);
}

/// Polygonal saliency on the first channel (it drives SalientViews).
bool EngineRun::ComputeSaliency()
{
  if (!this->Opt.ComputeSaliency && this->Opt.Importance != ImportanceMode::SalientViews)
  {
    return true;
  }
  CellAdjacency adjacency;
  BuildCellAdjacency(
    this->Input->Triangles, this->Input->TriangleCell, this->NumberOfCells, adjacency);
  for (Track& t : this->Tracks)
  {
    if (!itao::ComputeSaliency(
          t.Channel, this->SourceOf(t), adjacency, t.Out->Saliency, this->Error, &this->Pool))
    {
      return false;
    }
  }
  return true;
}

bool EngineRun::SelectViews()
{
  if (!this->NeedsSelection)
  {
    return true;
  }
  for (Track& t : this->Tracks)
  {
    if (!this->SelectViews(t))
    {
      return false;
    }
  }
  return true;
}

/// BestViews/SalientViews on `t`: the selection's p(V), the channel again on
/// it, and its measures.
bool EngineRun::SelectViews(Track& t)
{
  Result& r = *t.Out;
  std::vector<double> weights;
  if (!SelectViewImportance(this->Opt, t.Channel, r.VMI, this->SourceOf(t),
        r.Saliency.empty() ? nullptr : &r.Saliency, weights, r.BestViewRank, this->Error))
  {
    return false;
  }
  this->InitializeChannel(t);
  for (std::size_t v = 0; v < this->NumberOfViews; ++v)
  {
    const ViewHistogram* hv = this->Fetch(t, v, this->Current);
    if (!hv)
    {
      return false;
    }
    t.Channel.AddView(v, weights[v], *hv);
    if (t.Index == 0 && !this->Step())
    {
      return false;
    }
  }
  t.Channel.FinishCells();
  return this->MeasureViews(t);
}

// ---------------------------------------------------------------- results

void EngineRun::CollectResults()
{
  const std::vector<double> cellArea =
    CellAreas(this->Input->Triangles, this->Input->TriangleCell, this->NumberOfCells);
  for (Track& t : this->Tracks)
  {
    this->CollectResult(t, cellArea);
  }
}

/// The channel's per-cell and per-view arrays, the AO, the best view and the timings of `t`.
void EngineRun::CollectResult(Track& t, const std::vector<double>& cellArea)
{
  Result& r = *t.Out;
  const InformationChannel& c = t.Channel;
  InformationChannel::CellResults cells = t.Channel.TakeCellResults();
  r.PMI = std::move(cells.PMI);
  r.GeneralizedPMI = std::move(cells.GeneralizedPMI);
  r.VisibleArea = std::move(cells.VisibleArea);
  r.CellProbability = std::move(cells.CellProbability);
  r.ViewDirections = this->Cameras.GetDirections();
  r.ViewTriangles = this->SphereTriangles;
  r.ViewProbability = c.GetViewProbabilities();
  r.ProjectedArea = c.GetViewAreas();
  r.MutualInformation = c.GetMutualInformation();
  r.GeneralizedMutualInformation = c.GetGeneralizedMutualInformation();
  r.HistogramsCached = this->Store->HoldsViews();
  r.SetupSeconds = this->SetupSeconds;
  r.VisibilitySeconds = this->VisibilitySeconds;
  r.ChannelSeconds = Since(this->Start) - this->SetupSeconds - this->VisibilitySeconds;
  if (c.HasViewColors())
  {
    r.ColorInformation = std::move(cells.ColorInformation);
    r.ViewColors = this->Opt.ViewColors;
  }
  this->NormalizeResult(r, cellArea, c.HasViewColors());
  r.BestViewpoint = -1;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < this->NumberOfViews; ++v)
  {
    if (r.ProjectedArea[v] > 0.0 && r.VMI[v] < best)
    {
      best = r.VMI[v];
      r.BestViewpoint = static_cast<int>(v);
    }
  }
}

/**
 * The AO of `r` from its PMI (and with `colors` its colour AO from its colour
 * information), cells weighed by `cellArea`.
 */
void EngineRun::NormalizeResult(Result& r, const std::vector<double>& cellArea, bool colors) const
{
  r.AmbientOcclusion = NormalizeToAmbientOcclusion(
    this->Opt.EntropicIndex == 1.0 ? r.PMI : r.GeneralizedPMI, this->Opt.NormalizationClip, cellArea);
  if (colors)
  {
    r.ColorAmbientOcclusion =
      NormalizeColorToAmbientOcclusion(r.ColorInformation, this->Opt.NormalizationClip, cellArea);
  }
}

/// The per-cell results in the input's cell order.
void EngineRun::RestoreOrder()
{
  if (this->OldCell.empty())
  {
    return;
  }
  const std::vector<uint32_t>& oldCell = this->OldCell;
  for (Track& t : this->Tracks)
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

/// Two backends: how their images and PMI agree.
void EngineRun::CrossCheck()
{
  CrossCheckStats* stats = this->Services.Stats;
  if (this->Tracks.size() != 2 || !stats)
  {
    return;
  }
  const Result& a = this->Primary;
  const Result& b = *this->Services.SecondaryResult;
  stats->Pixels = this->Union;
  stats->Agreeing = this->Agreeing;
  stats->PixelAgreement = this->Union ? static_cast<double>(this->Agreeing) / this->Union : 1.0;
  double maxDiff = 0.0;
  for (std::size_t o = 0; o < this->NumberOfCells; ++o)
  {
    if (std::isfinite(a.PMI[o]) && std::isfinite(b.PMI[o]))
    {
      maxDiff = std::max(maxDiff, std::fabs(a.PMI[o] - b.PMI[o]));
    }
  }
  stats->MaxPMIDifference = maxDiff;
  stats->PMICorrelation = PearsonCorrelation(a.PMI, b.PMI);
}

/// Leaves this run's visibility (histograms or bits, and the estimator) in the VisibilityCache.
void EngineRun::KeepVisibility()
{
  if (!this->Entry)
  {
    return;
  }
  this->Store->MoveInto(*this->Entry);
  this->Entry->Estimator = this->Analytic ? std::move(this->Estimator) : nullptr;
  this->Services.Cache->Keep(std::move(this->Entry));
}

} // namespace itao
