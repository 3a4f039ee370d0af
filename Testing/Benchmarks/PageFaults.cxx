// SPDX-License-Identifier: BSD-3-Clause
// What the first touch of fresh memory costs on this machine, beside what
// writing the same bytes again costs (Testing/Benchmarks/RESULTS.md: the
// filter's page faults):
//   itao_page_faults [MIB] [ROUNDS] [HUGE]
// maps MIB MiB of anonymous memory ROUNDS times; each round writes one byte
// per 4 KiB page (the faults), then the whole range (memset, no faults), and
// unmaps it, printing both times and the cost per 4 KiB page. HUGE = 1 asks
// for transparent huge pages on the range (madvise MADV_HUGEPAGE), as
// glibc's `glibc.malloc.hugetlb=1` tunable does for malloc. Defaults: 1024
// MiB, 3 rounds, no huge pages. mmap and madvise directly instead of a
// library: it measures the kernel and the hypervisor, not an allocator.
#include <sys/mman.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace
{
long Argument(int argc, char* argv[], int k, long fallback)
{
  const long v = argc > k ? std::strtol(argv[k], nullptr, 10) : fallback;
  return v >= 0 ? v : fallback;
}

double Seconds(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
} // namespace

int main(int argc, char* argv[])
{
  const std::size_t bytes = static_cast<std::size_t>(Argument(argc, argv, 1, 1024)) << 20;
  const long rounds = Argument(argc, argv, 2, 3);
  const bool huge = Argument(argc, argv, 3, 0) != 0;
  constexpr std::size_t Page = 4096;
  if (bytes == 0)
  {
    std::fprintf(stderr, "itao_page_faults: MIB must be at least 1\n");
    return 1;
  }
  for (long r = 0; r < rounds; ++r)
  {
    const auto t0 = std::chrono::steady_clock::now();
    void* map = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (map == MAP_FAILED)
    {
      std::perror("itao_page_faults: mmap");
      return 1;
    }
    if (huge && madvise(map, bytes, MADV_HUGEPAGE) != 0)
    {
      std::perror("itao_page_faults: madvise");
    }
    volatile char* p = static_cast<char*>(map);
    for (std::size_t i = 0; i < bytes; i += Page)
    {
      p[i] = 1;
    }
    const double touch = Seconds(t0);
    const auto t1 = std::chrono::steady_clock::now();
    std::memset(map, 2, bytes);
    const double write = Seconds(t1);
    munmap(map, bytes);
    std::printf("page_faults huge=%d mib=%zu first_touch=%.3f s (%.2f us per 4 KiB page) "
                "memset_after=%.3f s\n",
      huge ? 1 : 0, bytes >> 20, touch, 1e6 * touch / static_cast<double>(bytes / Page), write);
  }
  return 0;
}
