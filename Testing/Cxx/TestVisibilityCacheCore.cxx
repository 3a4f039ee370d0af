// itao::VisibilityCache (issue 21): a run on the visibility a previous run
// kept renders nothing and gives every result of a fresh run bit for bit,
// whichever form the visibility was kept in (the histograms, or the analytic
// estimator's visibility bits when the histograms do not fit the pass-2
// budget, or plain histograms with the pixel estimator), and reads no view
// when only NormalizationClip changed (the kept channel); a key differs with
// the geometry and the visibility settings; nothing is kept past a budget
// or an aborted run.
#include "itaoAreaEstimator.h"
#include "itaoEngine.h"
#include "itaoVisibility.h"
#include "itaoVisibilityCache.h"

#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace
{

/// Two icospheres of `level` (one per triangle a cell), the second one
/// smaller and beside the first (occlusion between them).
itao::SurfaceInput Spheres(int level)
{
  itao::SurfaceInput in;
  std::vector<double> pts;
  std::vector<uint32_t> tris;
  itao::MakeIcosphere(level, pts, tris);
  const double centre[2][3] = { { -0.3, 0.0, 0.0 }, { 0.45, 0.1, 0.0 } };
  const double radius[2] = { 0.5, 0.3 };
  for (int s = 0; s < 2; ++s)
  {
    const uint32_t first = static_cast<uint32_t>(in.Triangles.Points.size() / 3);
    for (std::size_t p = 0; p < pts.size(); ++p)
    {
      in.Triangles.Points.push_back(static_cast<float>(centre[s][p % 3] + radius[s] * pts[p]));
    }
    for (const uint32_t t : tris)
    {
      in.Triangles.Triangles.push_back(first + t);
    }
  }
  for (std::size_t t = 0; t < in.Triangles.Triangles.size() / 3; ++t)
  {
    in.TriangleCell.push_back(static_cast<uint32_t>(t));
  }
  in.NumberOfCells = in.TriangleCell.size();
  return in;
}

template <typename T>
void ExpectSameBits(const std::vector<T>& a, const std::vector<T>& b, const std::string& what)
{
  ASSERT_EQ(a.size(), b.size()) << what;
  if (!a.empty()) // memcmp of an empty vector's null data is undefined
  {
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(T)), 0) << what << " differs";
  }
}

void ExpectSameResults(const itao::Result& a, const itao::Result& b, const std::string& what)
{
  ExpectSameBits(a.PMI, b.PMI, what + ": PMI");
  ExpectSameBits(a.GeneralizedPMI, b.GeneralizedPMI, what + ": GeneralizedPMI");
  ExpectSameBits(a.VisibleArea, b.VisibleArea, what + ": VisibleArea");
  ExpectSameBits(a.AmbientOcclusion, b.AmbientOcclusion, what + ": AmbientOcclusion");
  ExpectSameBits(a.CellProbability, b.CellProbability, what + ": CellProbability");
  ExpectSameBits(a.Saliency, b.Saliency, what + ": Saliency");
  ExpectSameBits(a.ViewDirections, b.ViewDirections, what + ": ViewDirections");
  ExpectSameBits(a.VMI, b.VMI, what + ": VMI");
  ExpectSameBits(a.ViewProbability, b.ViewProbability, what + ": ViewProbability");
  ExpectSameBits(a.ViewEntropy, b.ViewEntropy, what + ": ViewEntropy");
  ExpectSameBits(a.ProjectedArea, b.ProjectedArea, what + ": ProjectedArea");
  ExpectSameBits(a.GeneralizedVMI, b.GeneralizedVMI, what + ": GeneralizedVMI");
  ExpectSameBits(a.BestViewRank, b.BestViewRank, what + ": BestViewRank");
  ExpectSameBits(a.ColorInformation, b.ColorInformation, what + ": ColorInformation");
  ExpectSameBits(a.ColorAmbientOcclusion, b.ColorAmbientOcclusion, what + ": ColorAO");
  EXPECT_EQ(std::memcmp(&a.MutualInformation, &b.MutualInformation, sizeof(double)), 0) << what;
  EXPECT_EQ(std::memcmp(&a.GeneralizedMutualInformation, &b.GeneralizedMutualInformation,
              sizeof(double)),
    0)
    << what;
  EXPECT_EQ(a.BestViewpoint, b.BestViewpoint) << what;
}

std::unique_ptr<itao::VisibilityBackend> Embree()
{
  std::string error;
  auto b = itao::CreateEmbreeBackend(1, error);
  EXPECT_TRUE(b) << error;
  return b;
}

/// A run with the cache; `backend` may be null (then the cache must hold the visibility).
itao::Result RunCached(const itao::SurfaceInput& in, const itao::Options& opt,
  itao::VisibilityBackend* backend, itao::VisibilityCache& cache)
{
  itao::Result r;
  itao::EngineServices services;
  services.Primary = backend;
  services.Cache = &cache;
  services.BackendName = "Embree";
  std::string error;
  EXPECT_TRUE(itao::RunEngine(in, opt, services, r, error)) << error;
  return r;
}

itao::Result RunFresh(const itao::SurfaceInput& in, const itao::Options& opt)
{
  auto backend = Embree();
  itao::Result r;
  itao::EngineServices services;
  services.Primary = backend.get();
  std::string error;
  EXPECT_TRUE(itao::RunEngine(in, opt, services, r, error)) << error;
  return r;
}

using Change = std::pair<const char*, std::function<void(itao::Options&)>>;

std::vector<Change> DownstreamChanges(std::size_t nv)
{
  return {
    { "base", [](itao::Options&) {} },
    { "NormalizationClip", [](itao::Options& o) { o.NormalizationClip = 7.0; } },
    { "Uniform", [](itao::Options& o) { o.Importance = itao::ImportanceMode::Uniform; } },
    { "BestViews",
      [](itao::Options& o) {
        o.Importance = itao::ImportanceMode::BestViews;
        o.NumberOfBestViews = 3;
      } },
    { "SalientViews", [](itao::Options& o) { o.Importance = itao::ImportanceMode::SalientViews; } },
    { "EntropicIndex", [](itao::Options& o) { o.EntropicIndex = 0.5; } },
    { "ViewColors",
      [nv](itao::Options& o) {
        for (std::size_t k = 0; k < 3 * nv; ++k)
        {
          o.ViewColors.push_back(static_cast<double>((k * 7) % 11) / 10.0);
        }
      } },
  };
}

/// The bytes of the analytic estimator's visibility bits for `opt` (every view).
std::size_t BitsBytes(const itao::SurfaceInput& in, const itao::Options& opt, std::size_t nv)
{
  itao::AnalyticAreaEstimator e;
  const double dir[3] = { 0.0, 0.0, 1.0 };
  e.Initialize(in.Triangles, in.TriangleCell, in.NumberOfCells,
    itao::MakeCamera(dir, opt.DistanceFactor, opt.Proj, opt.Resolution), opt.SolidAngleWeighting,
    opt.CullBackFaces);
  EXPECT_LE(e.GetNumberOfSamples(), 2 * in.TriangleCell.size()) << "a mesh fine enough for bits";
  return nv * e.GetNumberOfVisibilityWords() * sizeof(uint64_t);
}

struct Form
{
  const char* Name;
  itao::AreaEstimator Estimator;
  bool BitsOnly; ///< a pass-2 budget that holds the bits but not the histograms
  bool Histograms;
};

class Kept : public ::testing::TestWithParam<Form>
{
};

} // namespace

TEST_P(Kept, RunsOnKeptVisibilityGiveTheFreshResults)
{
  const Form form = GetParam();
  const itao::SurfaceInput in = Spheres(4); // 2 x 5120 triangles
  itao::Options opt;
  opt.ViewpointSubdivision = 1; // 42 views
  opt.Resolution = 64;
  opt.Estimator = form.Estimator;
  const std::size_t nv = 42;
  if (form.BitsOnly)
  {
    opt.CacheLimitBytes = BitsBytes(in, opt, nv) + 64;
  }
  itao::VisibilityCache cache;
  auto backend = Embree();
  const itao::Result first = RunCached(in, opt, backend.get(), cache);
  EXPECT_FALSE(first.VisibilityReused);
  const itao::VisibilityCache::Entry* entry = cache.GetEntry();
  ASSERT_NE(entry, nullptr);
  EXPECT_EQ(entry->HistogramsKept, form.Histograms) << form.Name;
  EXPECT_EQ(entry->BitsKept, form.BitsOnly) << form.Name;
  EXPECT_GT(cache.GetMemoryBytes(), 0u);
  ExpectSameResults(first, RunFresh(in, opt), std::string(form.Name) + ", the filling run");
  for (const Change& change : DownstreamChanges(nv))
  {
    itao::Options changed = opt;
    change.second(changed);
    ASSERT_TRUE(cache.Holds(in, changed, "Embree")) << change.first;
    // no backend at all: nothing can be rendered
    const itao::Result reused = RunCached(in, changed, nullptr, cache);
    EXPECT_TRUE(reused.VisibilityReused) << change.first;
    // the previous run's channel stands for the same options but the clip
    const std::string name = change.first;
    EXPECT_EQ(reused.ChannelReused, name == "base" || name == "NormalizationClip") << name;
    EXPECT_EQ(reused.VisibilitySeconds, 0.0) << change.first;
    ExpectSameResults(reused, RunFresh(in, changed), std::string(form.Name) + ", " + change.first);
  }
}

INSTANTIATE_TEST_SUITE_P(Forms, Kept,
  ::testing::Values(Form{ "Histograms", itao::AreaEstimator::Analytic, false, true },
    Form{ "VisibilityBits", itao::AreaEstimator::Analytic, true, false },
    Form{ "PixelHistograms", itao::AreaEstimator::Pixels, false, true }),
  [](const ::testing::TestParamInfo<Form>& info) { return std::string(info.param.Name); });

// The kept channel stands for a run only when no option but
// NormalizationClip differs: each other option of Options, changed alone,
// makes the run read the views again, and every run gives a fresh run's
// results to the bit.
TEST(VisibilityCache, ChannelReusedOnlyWhenOnlyTheClipDiffers)
{
  const itao::SurfaceInput in = Spheres(3);
  itao::Options opt;
  opt.ViewpointSubdivision = 1; // 42 views
  opt.Resolution = 64;
  const std::size_t nv = 42;
  using Edit = std::pair<const char*, std::function<void(itao::Options&)>>;
  const std::vector<Edit> others = {
    { "Importance", [](itao::Options& o) { o.Importance = itao::ImportanceMode::Uniform; } },
    { "CustomWeights", [nv](itao::Options& o) { o.CustomWeights.assign(nv, 1.0); } },
    { "NumberOfBestViews", [](itao::Options& o) { o.NumberOfBestViews += 1; } },
    { "ImportanceFloor", [](itao::Options& o) { o.ImportanceFloor *= 0.5; } },
    { "ViewSelectionThreshold", [](itao::Options& o) { o.ViewSelectionThreshold += 0.1; } },
    { "ComputeSaliency", [](itao::Options& o) { o.ComputeSaliency = !o.ComputeSaliency; } },
    { "EntropicIndex", [](itao::Options& o) { o.EntropicIndex = 2.0; } },
    { "ViewColors", [nv](itao::Options& o) { o.ViewColors.assign(3 * nv, 0.25); } },
    { "ProcessIndex", [](itao::Options& o) { o.ProcessIndex = 1; } },
    { "NumberOfProcesses", [](itao::Options& o) { o.NumberOfProcesses = 2; } },
  };
  itao::Options clipped = opt;
  clipped.NormalizationClip = 4.0;
  EXPECT_TRUE(itao::SameChannelOptions(opt, clipped));
  EXPECT_TRUE(itao::SameChannelOptions(opt, opt));
  itao::VisibilityCache cache;
  auto backend = Embree();
  const itao::Result first = RunCached(in, opt, backend.get(), cache);
  EXPECT_FALSE(first.ChannelReused);
  const itao::Result onKept = RunCached(in, clipped, nullptr, cache);
  EXPECT_TRUE(onKept.ChannelReused);
  ExpectSameResults(onKept, RunFresh(in, clipped), "NormalizationClip");
  for (const Edit& edit : others)
  {
    itao::Options changed = opt;
    edit.second(changed);
    EXPECT_FALSE(itao::SameChannelOptions(opt, changed)) << edit.first;
    RunCached(in, opt, nullptr, cache); // the kept channel: opt's
    const itao::Result r = RunCached(in, changed, nullptr, cache);
    EXPECT_TRUE(r.VisibilityReused) << edit.first;
    EXPECT_FALSE(r.ChannelReused) << edit.first;
    ExpectSameResults(r, RunFresh(in, changed), edit.first);
  }
  // the visibility settings are the key's: SameChannelOptions tells them apart too
  const std::vector<Edit> visibility = {
    { "ViewpointSubdivision", [](itao::Options& o) { o.ViewpointSubdivision = 2; } },
    { "DistanceFactor", [](itao::Options& o) { o.DistanceFactor *= 2.0; } },
    { "Proj", [](itao::Options& o) { o.Proj = itao::Projection::Orthographic; } },
    { "Resolution", [](itao::Options& o) { o.Resolution = 32; } },
    { "SolidAngleWeighting", [](itao::Options& o) { o.SolidAngleWeighting = !o.SolidAngleWeighting; } },
    { "Estimator", [](itao::Options& o) { o.Estimator = itao::AreaEstimator::Pixels; } },
    { "CullBackFaces", [](itao::Options& o) { o.CullBackFaces = !o.CullBackFaces; } },
    { "CacheLimitBytes", [](itao::Options& o) { o.CacheLimitBytes /= 2; } },
  };
  for (const Edit& edit : visibility)
  {
    itao::Options changed = opt;
    edit.second(changed);
    EXPECT_FALSE(itao::SameChannelOptions(opt, changed)) << edit.first;
  }
}

// The key changes with every visibility setting and with the geometry.
TEST(VisibilityKey, DiffersWithGeometryAndVisibilitySettings)
{
  const itao::SurfaceInput in = Spheres(2);
  const itao::Options opt;
  const itao::VisibilityKey key = itao::MakeVisibilityKey(in, opt, "Embree");
  EXPECT_TRUE(key == itao::MakeVisibilityKey(in, opt, "Embree"));
  EXPECT_FALSE(key == itao::MakeVisibilityKey(in, opt, "OSMesa"));
  const std::vector<std::function<void(itao::Options&)>> settings = {
    [](itao::Options& o) { o.ViewpointSubdivision = 2; },
    [](itao::Options& o) { o.Resolution = 128; },
    [](itao::Options& o) { o.DistanceFactor = 3.5; },
    [](itao::Options& o) { o.Proj = itao::Projection::Orthographic; },
    [](itao::Options& o) { o.SolidAngleWeighting = false; },
    [](itao::Options& o) { o.Estimator = itao::AreaEstimator::Pixels; },
    [](itao::Options& o) { o.CullBackFaces = true; },
    [](itao::Options& o) { o.CacheLimitBytes = 1 << 20; },
  };
  for (std::size_t k = 0; k < settings.size(); ++k)
  {
    itao::Options o = opt;
    settings[k](o);
    EXPECT_FALSE(key == itao::MakeVisibilityKey(in, o, "Embree")) << "setting " << k;
  }
  itao::SurfaceInput moved = in;
  moved.Triangles.Points[7] += 1e-6f;
  EXPECT_FALSE(key == itao::MakeVisibilityKey(moved, opt, "Embree")) << "a point moved";
  itao::SurfaceInput flipped = in;
  std::swap(flipped.Triangles.Triangles[0], flipped.Triangles.Triangles[1]);
  EXPECT_FALSE(key == itao::MakeVisibilityKey(flipped, opt, "Embree")) << "a triangle flipped";
  itao::SurfaceInput regrouped = in;
  regrouped.TriangleCell[1] = 0;
  EXPECT_FALSE(key == itao::MakeVisibilityKey(regrouped, opt, "Embree")) << "the cells";
}

// Nothing kept: without the budget, when the pass-2 budget holds nothing,
// after an abort (of a fresh run, of a replay of the views, of a run on the
// kept channel); a run without a backend and without kept visibility fails.
TEST(VisibilityCache, KeepsNothingPastTheBudgetOrAnAbort)
{
  const itao::SurfaceInput in = Spheres(3);
  itao::Options opt;
  opt.ViewpointSubdivision = 1;
  opt.Resolution = 64;
  auto backend = Embree();
  itao::VisibilityCache cache;
  cache.SetMemoryLimit(0);
  RunCached(in, opt, backend.get(), cache);
  EXPECT_EQ(cache.GetEntry(), nullptr);
  cache.SetMemoryLimit(std::size_t(64) << 20);
  itao::Options rerender = opt;
  rerender.CacheLimitBytes = 0; // pass 2 renders again: nothing to keep
  RunCached(in, rerender, backend.get(), cache);
  EXPECT_EQ(cache.GetEntry(), nullptr);
  RunCached(in, opt, backend.get(), cache);
  ASSERT_NE(cache.GetEntry(), nullptr);
  const std::size_t bytes = cache.GetMemoryBytes();
  cache.SetMemoryLimit(bytes - 1);
  EXPECT_EQ(cache.GetEntry(), nullptr) << "a budget below the entry";
  cache.SetMemoryLimit(std::size_t(64) << 20);
  RunCached(in, opt, backend.get(), cache);
  ASSERT_NE(cache.GetEntry(), nullptr);
  for (const bool reusing : { false, true })
  {
    // Uniform importance: a replay reads the views again (not the kept channel)
    itao::Options run = opt;
    if (!reusing)
    {
      cache.Release();
    }
    else
    {
      RunCached(in, opt, backend.get(), cache);
      ASSERT_TRUE(cache.Holds(in, opt, "Embree"));
      run.Importance = itao::ImportanceMode::Uniform;
    }
    int calls = 0;
    itao::Result r;
    bool aborted = false;
    itao::EngineServices services;
    services.Primary = backend.get();
    services.Cache = &cache;
    services.BackendName = "Embree";
    services.Progress = [&calls](double) { return ++calls < 10; };
    services.Aborted = &aborted;
    std::string error;
    EXPECT_FALSE(itao::RunEngine(in, run, services, r, error));
    EXPECT_TRUE(aborted);
    EXPECT_EQ(calls, 10) << "stopped at the first refusal";
    EXPECT_EQ(cache.GetEntry(), nullptr) << (reusing ? "aborted reuse" : "aborted fresh run");
  }
  {
    RunCached(in, opt, backend.get(), cache);
    ASSERT_NE(cache.GetEntry(), nullptr);
    ASSERT_NE(cache.GetEntry()->Channel, nullptr);
    itao::Result r;
    bool aborted = false;
    itao::EngineServices services;
    services.Cache = &cache;
    services.BackendName = "Embree";
    services.Progress = [](double) { return false; };
    services.Aborted = &aborted;
    std::string error;
    EXPECT_FALSE(itao::RunEngine(in, opt, services, r, error));
    EXPECT_TRUE(aborted);
    EXPECT_EQ(cache.GetEntry(), nullptr) << "aborted run on the kept channel";
  }
  itao::Result r;
  itao::EngineServices services;
  services.Cache = &cache;
  services.BackendName = "Embree";
  std::string error;
  EXPECT_FALSE(itao::RunEngine(in, opt, services, r, error));
  EXPECT_FALSE(error.empty());
}
