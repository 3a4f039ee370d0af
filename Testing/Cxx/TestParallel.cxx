// The thread pool (itaoParallel.h) and the engine's passes on it: every
// index once, exceptions back on the caller, and results that do not depend
// on the number of threads.
#include "itaoEngine.h"
#include "itaoMeshReader.h"
#include "itaoParallel.h"
#include "itaoVisibility.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace
{

TEST(ThreadPool, ParallelForCoversEveryIndexOnceInIncreasingRanges)
{
  for (int threads : { 1, 2, 5 })
  {
    itao::ThreadPool pool(threads);
    EXPECT_EQ(pool.GetNumberOfThreads(), threads);
    for (std::size_t count : { std::size_t(0), std::size_t(1), std::size_t(7), std::size_t(1000) })
    {
      std::vector<std::atomic<int>> seen(count);
      std::vector<std::size_t> lastBegin(threads, 0);
      std::vector<char> ordered(threads, 1);
      itao::ParallelFor(pool, count, 8, [&](std::size_t begin, std::size_t end, int p) {
        ASSERT_GE(p, 0);
        ASSERT_LT(p, threads);
        EXPECT_LE(end - begin, 8u);
        ordered[p] = ordered[p] && begin >= lastBegin[p];
        lastBegin[p] = begin;
        for (std::size_t i = begin; i < end; ++i)
        {
          ++seen[i];
        }
      });
      for (std::size_t i = 0; i < count; ++i)
      {
        EXPECT_EQ(seen[i].load(), 1) << "index " << i << ", " << threads << " threads";
      }
      for (int p = 0; p < threads; ++p)
      {
        EXPECT_TRUE(ordered[p]);
      }
    }
  }
}

TEST(ThreadPool, RunUsesTheParticipantsAskedForWithTheCallerFirst)
{
  itao::ThreadPool pool(4);
  std::atomic<int> calls(0), mask(0);
  bool callerIsZero = false;
  const std::thread::id caller = std::this_thread::get_id();
  pool.Run(
    [&](int p) {
      ++calls;
      mask |= 1 << p;
      if (p == 0)
      {
        callerIsZero = std::this_thread::get_id() == caller;
      }
    },
    3);
  EXPECT_EQ(calls.load(), 3);
  EXPECT_EQ(mask.load(), 7);
  EXPECT_TRUE(callerIsZero);
  calls = 0;
  pool.Run([&](int) { ++calls; });
  EXPECT_EQ(calls.load(), 4);
}

TEST(ThreadPool, ExceptionsComeBackToTheCaller)
{
  itao::ThreadPool pool(3);
  EXPECT_THROW(pool.Run([](int p) {
    if (p == 2)
    {
      throw std::runtime_error("worker");
    }
  }),
    std::runtime_error);
  EXPECT_THROW(itao::ParallelInvoke(
                 pool, []() {}, []() { throw std::runtime_error("other"); }),
    std::runtime_error);
  // The pool still works afterwards.
  std::atomic<int> calls(0);
  pool.Run([&](int) { ++calls; });
  EXPECT_EQ(calls.load(), 3);
}

TEST(ThreadPool, ParallelInvokeRunsBothWithOrWithoutAWorker)
{
  for (int threads : { 1, 2, 3 })
  {
    itao::ThreadPool pool(threads);
    bool a = false, b = false;
    bool aOnCaller = false;
    const std::thread::id caller = std::this_thread::get_id();
    itao::ParallelInvoke(
      pool,
      [&]() {
        a = true;
        aOnCaller = std::this_thread::get_id() == caller;
      },
      [&]() { b = true; });
    EXPECT_TRUE(a && b && aOnCaller) << threads << " threads";
  }
  EXPECT_GE(itao::ResolveThreadCount(0), 1);
  EXPECT_EQ(itao::ResolveThreadCount(3), 3);
}

TEST(ThreadPool, RunBesideRunsOnAThreadOfItsOwnOrAtTheGet)
{
  const std::thread::id caller = std::this_thread::get_id();
  // Concurrent: another thread, already under way before the get.
  std::atomic<bool> started{ false };
  auto beside = itao::RunBeside([&] {
    started = true;
    return std::this_thread::get_id();
  });
  const std::thread::id ran = beside.get();
  EXPECT_TRUE(started);
  EXPECT_NE(ran, caller);
  // Not concurrent: nothing runs until the get, which runs it on its thread.
  bool run = false;
  auto later = itao::RunBeside(
    [&] {
      run = true;
      return std::this_thread::get_id();
    },
    false);
  EXPECT_FALSE(run);
  EXPECT_EQ(later.get(), caller);
  EXPECT_TRUE(run);
  // What the task throws comes back at the get, either way.
  for (bool concurrent : { true, false })
  {
    auto failing = itao::RunBeside([]() -> int { throw std::runtime_error("task"); }, concurrent);
    EXPECT_THROW(failing.get(), std::runtime_error) << "concurrent " << concurrent;
  }
}

/// The cup of Data/cup.obj in a sphere of radius 1/3 at the origin (fewer
/// than two analytic samples per triangle: the visibility bits are worth
/// keeping), one cell per polygon.
itao::SurfaceInput Cup()
{
  itao::MeshData m;
  std::string why;
  EXPECT_EQ(itao::ReadMeshFile(itao::MeshFormat::OBJ, ITAO_DATA_DIR "/cup.obj",
              std::size_t(1) << 30, m, why),
    itao::MeshReadStatus::Read)
    << why;
  itao::SurfaceInput in;
  const std::size_t np = m.NumberOfPoints();
  double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
  for (std::size_t i = 0; i < np; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], m.Points[3 * i + k]);
      hi[k] = std::max(hi[k], m.Points[3 * i + k]);
    }
  }
  const double half = 0.5 * std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) +
    (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
  for (std::size_t i = 0; i < np; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      in.Triangles.Points.push_back(
        static_cast<float>((m.Points[3 * i + k] - 0.5 * (lo[k] + hi[k])) / (3.0 * half)));
    }
  }
  for (std::size_t p = 0; p < m.NumberOfPolygons(); ++p)
  {
    for (int64_t j = m.Offsets[p] + 1; j + 1 < m.Offsets[p + 1]; ++j)
    {
      for (int64_t q : { m.Offsets[p], j, j + 1 })
      {
        in.Triangles.Triangles.push_back(static_cast<uint32_t>(m.Connectivity[q]));
      }
      in.TriangleCell.push_back(static_cast<uint32_t>(p));
    }
  }
  in.NumberOfCells = m.NumberOfPolygons();
  return in;
}

template <typename T>
bool Same(const std::vector<T>& a, const std::vector<T>& b)
{
  return a.size() == b.size() &&
    (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

itao::Result RunWithThreads(const itao::SurfaceInput& in, const itao::Options& opt, int threads)
{
  std::string error;
  auto backend = itao::CreateEmbreeBackend(1, error);
  EXPECT_TRUE(backend) << error;
  itao::EngineServices services;
  services.Primary = backend.get();
  services.NumberOfThreads = threads;
  itao::Result r;
  EXPECT_TRUE(itao::RunEngine(in, opt, services, r, error)) << error;
  return r;
}

TEST(EngineThreads, ResultsDoNotDependOnTheNumberOfThreads)
{
  const itao::SurfaceInput in = Cup();
  // The histograms kept, the visibility bits only (analytic), the views rendered again.
  for (std::size_t budget : { std::size_t(512) << 20, std::size_t(256) << 10, std::size_t(64) << 10 })
  {
    for (auto importance : { itao::ImportanceMode::ProjectedArea, itao::ImportanceMode::BestViews })
    {
      itao::Options opt;
      opt.ViewpointSubdivision = 2;
      opt.Resolution = 128;
      opt.CacheLimitBytes = budget;
      opt.Importance = importance;
      const itao::Result one = RunWithThreads(in, opt, 1);
      EXPECT_EQ(one.HistogramsCached, budget > (64 << 10)) << "budget " << budget;
      for (int threads : { 2, 3 })
      {
        const itao::Result r = RunWithThreads(in, opt, threads);
        const std::string what =
          std::to_string(threads) + " threads, budget " + std::to_string(budget);
        EXPECT_TRUE(Same(r.PMI, one.PMI)) << what;
        EXPECT_TRUE(Same(r.AmbientOcclusion, one.AmbientOcclusion)) << what;
        EXPECT_TRUE(Same(r.VMI, one.VMI)) << what;
        EXPECT_TRUE(Same(r.ViewEntropy, one.ViewEntropy)) << what;
        EXPECT_TRUE(Same(r.ViewProbability, one.ViewProbability)) << what;
        EXPECT_TRUE(Same(r.BestViewRank, one.BestViewRank)) << what;
        EXPECT_EQ(r.HistogramsCached, one.HistogramsCached) << what;
        EXPECT_EQ(r.MutualInformation, one.MutualInformation) << what;
      }
    }
  }
}

} // namespace
