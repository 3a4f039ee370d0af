// The distributed algebra of the engine without MPI: the views are split
// across "processes" (threads here) and the sums combined with an
// all-reduce; the result must equal the serial one.
#include "ITAOTestEngine.h"
#include "itaoEngine.h"
#include "itaoVisibility.h"

#include <gtest/gtest.h>

#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace
{

/// An all-reduce (sum) between `n` threads.
class ThreadAllReduce
{
public:
  explicit ThreadAllReduce(int n)
    : N(n)
  {
  }
  void Sum(double* data, std::size_t len)
  {
    std::unique_lock<std::mutex> lock(this->Mutex);
    const int generation = this->Generation;
    if (this->Arrived == 0)
    {
      this->Accumulator.assign(len, 0.0);
    }
    for (std::size_t i = 0; i < len; ++i)
    {
      this->Accumulator[i] += data[i];
    }
    if (++this->Arrived == this->N)
    {
      this->Arrived = 0;
      this->Total.swap(this->Accumulator);
      ++this->Generation;
      this->Done.notify_all();
    }
    else
    {
      this->Done.wait(lock, [&] { return this->Generation != generation; });
    }
    std::copy(this->Total.begin(), this->Total.begin() + len, data);
  }

private:
  const int N;
  std::mutex Mutex;
  std::condition_variable Done;
  int Arrived = 0, Generation = 0;
  std::vector<double> Accumulator, Total;
};

/// A box with a smaller box inside an opening: occlusion, unseen cells.
itao::SurfaceInput Scene()
{
  itao::SurfaceInput in;
  std::vector<double> p;
  std::vector<uint32_t> t;
  auto addQuad = [&](double x0, double y0, double z0, double ux, double uy, double uz, double vx,
                   double vy, double vz) {
    const uint32_t b = static_cast<uint32_t>(in.Triangles.Points.size() / 3);
    const double c[4][3] = { { x0, y0, z0 }, { x0 + ux, y0 + uy, z0 + uz },
      { x0 + ux + vx, y0 + uy + vy, z0 + uz + vz }, { x0 + vx, y0 + vy, z0 + vz } };
    for (const auto& q : c)
    {
      for (double x : q)
      {
        in.Triangles.Points.push_back(static_cast<float>(x));
      }
    }
    const uint32_t cell = static_cast<uint32_t>(in.NumberOfCells++);
    const uint32_t tris[6] = { b, b + 1, b + 2, b, b + 2, b + 3 };
    in.Triangles.Triangles.insert(in.Triangles.Triangles.end(), tris, tris + 6);
    in.TriangleCell.push_back(cell);
    in.TriangleCell.push_back(cell);
  };
  // A 4x4 floor and three walls of a half-open box, plus a small block on the floor.
  for (int i = 0; i < 4; ++i)
  {
    for (int j = 0; j < 4; ++j)
    {
      addQuad(-0.5 + 0.25 * i, -0.5 + 0.25 * j, -0.4, 0.25, 0, 0, 0, 0.25, 0);
      addQuad(-0.5 + 0.25 * i, -0.5, -0.4 + 0.2 * j, 0.25, 0, 0, 0, 0, 0.2);
      addQuad(-0.5, -0.5 + 0.25 * i, -0.4 + 0.2 * j, 0, 0, 0.2, 0, 0.25, 0);
    }
  }
  addQuad(-0.1, -0.1, -0.2, 0.2, 0, 0, 0, 0.2, 0);
  addQuad(-0.1, -0.1, -0.4, 0, 0, 0.2, 0.2, 0, 0);
  addQuad(-0.1, -0.1, -0.4, 0, 0.2, 0, 0, 0, 0.2);
  return in;
}

using itaotest::RunEngine;

void ExpectSame(const std::vector<double>& a, const std::vector<double>& b, const char* what)
{
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    if (std::isnan(a[i]))
    {
      EXPECT_TRUE(std::isnan(b[i])) << what << " " << i;
    }
    else
    {
      EXPECT_NEAR(b[i], a[i], 1e-9 * std::max(1.0, std::fabs(a[i]))) << what << " " << i;
    }
  }
}

} // namespace

class Distributed : public ::testing::TestWithParam<int>
{
};

TEST_P(Distributed, SplitViewsEqualSerial)
{
  const int processes = this->GetParam();
  const itao::SurfaceInput in = Scene();
  itao::Options opt;
  opt.ViewpointSubdivision = 2;
  opt.Resolution = 96;
  opt.EntropicIndex = 1.5; // the generalised sums are combined too
  const itao::Result serial = RunEngine(in, opt);
  ASSERT_GT(serial.MutualInformation, 0.1);

  ThreadAllReduce reduce(processes);
  std::vector<itao::Result> parts(processes);
  std::vector<std::thread> threads;
  for (int rank = 0; rank < processes; ++rank)
  {
    threads.emplace_back([&, rank]() {
      itao::Options o = opt;
      o.ProcessIndex = rank;
      o.NumberOfProcesses = processes;
      o.SumAcrossProcesses = [&reduce](double* d, std::size_t n) { reduce.Sum(d, n); };
      parts[rank] = RunEngine(in, o);
    });
  }
  for (auto& t : threads)
  {
    t.join();
  }
  for (const auto& r : parts)
  {
    EXPECT_NEAR(r.MutualInformation, serial.MutualInformation, 1e-12);
    EXPECT_NEAR(
      r.GeneralizedMutualInformation, serial.GeneralizedMutualInformation, 1e-12);
    EXPECT_EQ(r.BestViewpoint, serial.BestViewpoint);
    ExpectSame(serial.PMI, r.PMI, "PMI");
    ExpectSame(serial.GeneralizedPMI, r.GeneralizedPMI, "GeneralizedPMI");
    ExpectSame(serial.VisibleArea, r.VisibleArea, "VisibleArea");
    ExpectSame(serial.VMI, r.VMI, "VMI");
    ExpectSame(serial.ViewProbability, r.ViewProbability, "p(v)");
    ExpectSame(serial.ViewEntropy, r.ViewEntropy, "H(v)");
    ASSERT_EQ(r.AmbientOcclusion.size(), serial.AmbientOcclusion.size());
    for (std::size_t i = 0; i < r.AmbientOcclusion.size(); ++i)
    {
      EXPECT_NEAR(r.AmbientOcclusion[i], serial.AmbientOcclusion[i], 1e-6);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(ITAO, Distributed, ::testing::Values(2, 3));
