// Execution reliability of vtkInformationAmbientOcclusion (issue 6): abort
// from a progress observer, monotone progress, two instances in two threads,
// and 100 runs in one process without memory growth.
#include "ITAOTestUtilities.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

using itaotest::CellArray;

namespace
{

class Execution : public ::testing::TestWithParam<int>
{
protected:
  vtkSmartPointer<vtkInformationAmbientOcclusion> Make(int subdivision, int resolution)
  {
    auto f = itaotest::MakeFilter(this->GetParam(), subdivision, resolution);
    f->SetNumberOfThreads(1);
    return f;
  }
};


vtkSmartPointer<vtkPolyData> Scene()
{
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 0 };
  const double slo[3] = { -0.3, -0.3, 0 }, shi[3] = { 0.3, 0.3, 0.8 };
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> quads;
  itaotest::AddBoxQuads(pts, quads, lo, hi, 4);
  itaotest::AddBoxQuads(pts, quads, slo, shi, 2);
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(pts);
  pd->SetPolys(quads);
  return pd;
}

struct ProgressLog
{
  std::vector<double> Values;
  std::vector<double> Times; ///< seconds since the first event
  double AbortAt = 2.0;      ///< request abort once progress reaches this
  vtkAlgorithm* Filter = nullptr;
  std::chrono::steady_clock::time_point Start;
};

void OnProgress(vtkObject*, unsigned long, void* cd, void* data)
{
  auto* log = static_cast<ProgressLog*>(cd);
  const double p = *static_cast<double*>(data);
  if (log->Values.empty())
  {
    log->Start = std::chrono::steady_clock::now();
  }
  log->Values.push_back(p);
  log->Times.push_back(
    std::chrono::duration<double>(std::chrono::steady_clock::now() - log->Start).count());
  if (p >= log->AbortAt)
  {
    log->Filter->SetAbortExecute(1);
  }
}

/// Resident set size in bytes, from /proc/self/statm.
long ResidentBytes()
{
  long pages = 0, resident = 0;
  FILE* f = std::fopen("/proc/self/statm", "r");
  if (f)
  {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2)
    {
      resident = 0;
    }
    std::fclose(f);
  }
  return resident * sysconf(_SC_PAGESIZE);
}

/// Open file descriptors and threads of this process (GL contexts, Embree
/// devices and their threads would show up here if they leaked).
int CountEntries(const char* dir)
{
  int n = 0;
  const std::string cmd = std::string("ls ") + dir + " | wc -l";
  FILE* p = popen(cmd.c_str(), "r");
  if (p)
  {
    if (std::fscanf(p, "%d", &n) != 1)
    {
      n = -1;
    }
    pclose(p);
  }
  return n;
}

} // namespace

// Progress is monotone from 0 to 1 (the last event is exactly 1).
TEST_P(Execution, ProgressIsMonotoneFromZeroToOne)
{
  auto f = this->Make(1, 64);
  ProgressLog log;
  log.Filter = f;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetCallback(OnProgress);
  cb->SetClientData(&log);
  f->AddObserver(vtkCommand::ProgressEvent, cb);
  f->SetInputData(Scene());
  f->Update();
  ASSERT_GE(log.Values.size(), 42u) << "at least one event per view";
  EXPECT_EQ(log.Values.front(), 0.0);
  EXPECT_EQ(log.Values.back(), 1.0);
  for (std::size_t i = 1; i < log.Values.size(); ++i)
  {
    EXPECT_GE(log.Values[i], log.Values[i - 1]) << i;
  }
  EXPECT_NE(f->GetOutput(0)->GetCellData()->GetArray("PMI"), nullptr);
}

// Abort requested at 30% from the observer: an empty, valid output, and no
// more than one view's work after the request.
TEST_P(Execution, AbortFromProgressObserver)
{
  auto f = this->Make(2, 128); // 162 views
  ProgressLog log;
  log.Filter = f;
  log.AbortAt = 0.3;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetCallback(OnProgress);
  cb->SetClientData(&log);
  f->AddObserver(vtkCommand::ProgressEvent, cb);
  f->SetInputData(Scene());
  f->Update();
  vtkPolyData* out = f->GetOutput(0);
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->GetNumberOfCells(), 0);
  EXPECT_EQ(out->GetNumberOfPoints(), 0);
  EXPECT_EQ(out->GetCellData()->GetNumberOfArrays(), 0);
  EXPECT_EQ(f->GetOutput(1)->GetNumberOfPoints(), 0);
  // After the event that asked, no more work: the engine checks the flag
  // after every view, so the only later event is the executive's closing 1.
  std::size_t asked = 0;
  while (asked < log.Values.size() && log.Values[asked] < 0.3)
  {
    ++asked;
  }
  ASSERT_LT(asked, log.Values.size());
  EXPECT_LT(log.Values[asked], 0.3 + 1.0 / (2 * 162)) << "one view's progress past 0.3";
  for (std::size_t i = asked + 1; i < log.Values.size(); ++i)
  {
    EXPECT_EQ(log.Values[i], 1.0) << "work continued after the abort, event " << i;
  }
  EXPECT_LE(log.Values.size() - asked, 2u);
  // The filter runs again normally once the flag is cleared.
  f->SetAbortExecute(0);
  log.AbortAt = 2.0;
  f->Modified();
  f->Update();
  EXPECT_EQ(CellArray(f->GetOutput(0), "PMI").size(), static_cast<std::size_t>(Scene()->GetNumberOfCells()));
}

// Two filter instances in two threads give the same arrays as one after the other.
TEST_P(Execution, TwoInstancesInTwoThreads)
{
  auto scene = Scene();
  auto box = itaotest::ReadOBJ("cup.obj");
  vtkPolyData* inputs[2] = { scene, box };
  std::vector<double> sequential[2], concurrent[2];
  for (int k = 0; k < 2; ++k)
  {
    auto f = this->Make(1, 128);
    f->SetInputData(inputs[k]);
    f->Update();
    sequential[k] = CellArray(f->GetOutput(0), "PMI");
    ASSERT_FALSE(sequential[k].empty());
  }
  auto worker = [&](int k) {
    for (int repeat = 0; repeat < 2; ++repeat)
    {
      auto f = this->Make(1, 128);
      f->SetInputData(inputs[k]);
      f->Update();
      concurrent[k] = CellArray(f->GetOutput(0), "PMI");
    }
  };
  std::thread t0(worker, 0), t1(worker, 1);
  t0.join();
  t1.join();
  for (int k = 0; k < 2; ++k)
  {
    ASSERT_EQ(concurrent[k].size(), sequential[k].size());
    for (std::size_t c = 0; c < sequential[k].size(); ++c)
    {
      ASSERT_TRUE((std::isnan(sequential[k][c]) && std::isnan(concurrent[k][c])) ||
        sequential[k][c] == concurrent[k][c])
        << "input " << k << " cell " << c;
    }
  }
}

// 100 runs of a small mesh in one process: the resident memory after a
// warm-up of 10 runs grows by less than 8 MiB, and no thread or file
// descriptor (GL context, Embree device) is left behind.
TEST_P(Execution, RepeatedRunsDoNotLeak)
{
  auto scene = Scene();
  auto once = [&]() {
    auto f = this->Make(1, 64);
    f->SetInputData(scene);
    f->Update();
    EXPECT_NE(f->GetOutput(0)->GetCellData()->GetArray("PMI"), nullptr);
  };
  for (int i = 0; i < 10; ++i)
  {
    once();
  }
  const long before = ResidentBytes();
  const int threadsBefore = CountEntries("/proc/self/task");
  const int fdsBefore = CountEntries("/proc/self/fd");
  for (int i = 0; i < 100; ++i)
  {
    once();
  }
  const long after = ResidentBytes();
  const int threadsAfter = CountEntries("/proc/self/task");
  const int fdsAfter = CountEntries("/proc/self/fd");
  std::printf("RSS after warm-up %.1f MiB, after 100 runs %.1f MiB (%+.2f MiB); threads %d -> %d, fds %d -> %d\n",
    before / 1048576.0, after / 1048576.0, (after - before) / 1048576.0, threadsBefore,
    threadsAfter, fdsBefore, fdsAfter);
  ASSERT_GT(before, 0);
#ifdef __SANITIZE_ADDRESS__
  // Under ASan freed memory sits in a quarantine (256 MiB by default) before
  // it is reused, so RSS only bounds growth loosely; LeakSanitizer checks
  // every allocation at exit instead.
  const long bound = (256L + 8L) << 20;
#else
  const long bound = 8L << 20;
#endif
  EXPECT_LT(after - before, bound);
  EXPECT_EQ(threadsAfter, threadsBefore);
  EXPECT_EQ(fdsAfter, fdsBefore);
}

INSTANTIATE_TEST_SUITE_P(ITAO, Execution,
  ::testing::Values(vtkInformationAmbientOcclusion::OSMESA, vtkInformationAmbientOcclusion::EMBREE),
  itaotest::BackendParamName);
