// SPDX-License-Identifier: BSD-3-Clause
// What a plain streaming read of the analytic estimator's samples costs on
// this machine, for comparison with Build (Testing/Benchmarks/RESULTS.md):
//   itao_stream_read [SAMPLES] [PASSES] [THREADS]
// reads SAMPLES x 32 bytes (eight 4-byte values per sample, like the estimator's streams)
// PASSES times on each of THREADS threads, each thread its own copy, and
// prints the bytes, the time and the rate. Defaults: the 1.1M bunny's
// 1,111,216 samples, 411 passes (642 views x 64 % live blocks), 1 thread.
// A hand-written loop (an integer sum, which the compiler may vectorise and
// reorder freely) instead of a library: it measures the machine, not a
// library's choice of loop.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

namespace
{
uint32_t Sum(const std::vector<uint32_t>& a, int passes)
{
  uint32_t s = 0;
  for (int p = 0; p < passes; ++p)
  {
    for (const uint32_t x : a)
    {
      s += x;
    }
  }
  return s;
}

long Argument(int argc, char* argv[], int k, long fallback)
{
  const long v = argc > k ? std::strtol(argv[k], nullptr, 10) : fallback;
  return v > 0 ? v : fallback;
}
} // namespace

int main(int argc, char* argv[])
{
  const std::size_t samples = static_cast<std::size_t>(Argument(argc, argv, 1, 1111216));
  const int passes = static_cast<int>(Argument(argc, argv, 2, 411));
  const int threads = static_cast<int>(Argument(argc, argv, 3, 1));
  std::vector<std::vector<uint32_t>> data(threads, std::vector<uint32_t>(8 * samples));
  for (auto& d : data)
  {
    for (std::size_t i = 0; i < d.size(); ++i)
    {
      d[i] = static_cast<uint32_t>(i % 1000);
    }
  }
  std::vector<uint32_t> sums(threads, 0u);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t)
  {
    workers.emplace_back([&, t]() { sums[t] = Sum(data[t], passes); });
  }
  for (std::thread& w : workers)
  {
    w.join();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double gb = static_cast<double>(threads) * 32.0 * samples * passes / 1e9;
  std::printf("stream_read threads=%d bytes=%.1f GB seconds=%.3f rate=%.1f GB/s (sum %u)\n",
    threads, gb, seconds, gb / seconds, static_cast<unsigned>(sums[0]));
  return 0;
}
