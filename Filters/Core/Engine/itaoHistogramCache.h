// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoHistogramCache.h
 * @brief The engine's compact store of every view's histogram (internal to Filters/Core).
 */
#ifndef itaoHistogramCache_h
#define itaoHistogramCache_h

#include "itaoAreaEstimator.h"
#include "itaoChannel.h"
#include "itaoTypes.h"

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <new>
#include <vector>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace itao
{

/**
 * The histograms of pass 1 for the later passes, packed into blocks of 4 MiB
 * or more rather than two vectors per view (each of which the allocator
 * mapped and unmapped on its own), mapped with their pages at once on Linux
 * (in 4 KiB pages: no transparent huge pages, whose zeroing costs the
 * kernel more than the page faults they save).
 *
 * Each view is stored in two parts, and read back exactly as it was given:
 * - with the analytic estimator's one-sample triangles ("singles", most
 *   entries on fine meshes: AnalyticAreaEstimator::GetNumberOfSingles), its
 *   first entries are kept as one bit per single, the bitmap Build gave: the
 *   camera and the geometry give their cells and areas again, to the bit
 *   (AnalyticAreaEstimator::ExpandSingles, DotSingles);
 * - the rest (sums of several samples or pixels): 4-byte cells, 8-byte areas.
 * On the bunny that is about 11 KB a view instead of 300 KB as plain
 * entries (7 MB for its 642 views): fewer pages to map, fault and free (the
 * kernel's share of a run), to write in pass 1 and to read in the later
 * passes, for the singles' areas computed again in the second pass (their
 * arithmetic without the look-ups, vectorised).
 */
class HistogramCache
{
public:
  struct View
  {
    std::size_t Size = 0;        ///< entries
    std::size_t Singles = 0;     ///< the first ones, from the bitmap
    const uint64_t* SingleBits = nullptr;
    const uint32_t* Cells = nullptr; ///< the rest's
    const double* Areas = nullptr;   ///< the rest's
    double Total = 0.0;
    std::size_t Block = NoBlock; ///< the block that holds it (none: an empty view)
  };
  static constexpr std::size_t NoBlock = std::numeric_limits<std::size_t>::max();

  /// With `estimator` (not null), views may come with singles' bits; `camera(v)`
  /// is view v's camera.
  HistogramCache(std::size_t numberOfViews, const AnalyticAreaEstimator* estimator,
    std::function<Camera(std::size_t)> camera)
    : Views(numberOfViews)
    , Estimator(estimator)
    , CameraOf(std::move(camera))
  {
  }
  HistogramCache(const HistogramCache&) = delete;
  HistogramCache& operator=(const HistogramCache&) = delete;
  ~HistogramCache() { this->Clear(); }

  /**
   * Stores view v (once); returns the bytes it takes. `singles`, when not
   * null, are the bits Build set for h's singles (its first entries).
   */
  std::size_t Add(std::size_t v, const ViewHistogram& h, const uint64_t* singles)
  {
    const std::size_t n = h.Cells.size();
    const std::size_t words =
      singles && this->Estimator ? this->Estimator->GetNumberOfSingleWords() : 0;
    std::size_t k = 0;
    for (std::size_t w = 0; w < words; ++w)
    {
      k += static_cast<std::size_t>(__builtin_popcountll(singles[w]));
    }
    const std::size_t rest = n - k;
    // 8-byte parts first, so that every part is aligned
    const std::size_t need =
      rest * sizeof(double) + words * sizeof(uint64_t) + rest * sizeof(uint32_t);
    const std::size_t used = (need + 7) / 8 * 8;
    if (used > this->Left)
    {
      this->NewBlock(used);
    }
    unsigned char* p = this->Next;
    View& view = this->Views[v];
    view = View();
    // (no block yet: an empty view, which takes no room)
    view.Block = this->Blocks.empty() ? NoBlock : this->Blocks.size() - 1;
    view.Size = n;
    view.Singles = k;
    view.Total = h.Total;
    double* restAreas = reinterpret_cast<double*>(p);
    std::copy(h.Areas.data() + k, h.Areas.data() + n, restAreas);
    p += rest * sizeof(double);
    if (words > 0)
    {
      uint64_t* bits = reinterpret_cast<uint64_t*>(p);
      std::copy(singles, singles + words, bits);
      view.SingleBits = bits;
      p += words * sizeof(uint64_t);
    }
    uint32_t* restCells = reinterpret_cast<uint32_t*>(p);
    std::copy(h.Cells.data() + k, h.Cells.data() + n, restCells);
    view.Cells = restCells;
    view.Areas = restAreas;
    this->Next += used;
    this->Left -= used;
    return used;
  }

  /// Before DotBatch: the weights of the cells that it sums (kept, not copied).
  void PrepareDot(const double* perCell)
  {
    this->PerCell = perCell;
    if (this->Estimator)
    {
      this->Estimator->GatherSingles(perCell, this->PerSingle);
    }
  }

  /**
   * For each of the `n` views `views`: the sum over its entries of area x
   * perCell[cell] (PrepareDot's perCell), into `dots`: the singles' in eight
   * partial sums, all the views' in one sweep over the samples
   * (DotSinglesBatch), then the rest's in order. Thread-safe.
   */
  void DotBatch(const std::size_t* views, std::size_t n, double* dots) const
  {
    thread_local std::vector<Camera> cams;
    thread_local std::vector<const uint64_t*> bits;
    thread_local std::vector<std::size_t> which;
    cams.clear();
    bits.clear();
    which.clear();
    for (std::size_t k = 0; k < n; ++k)
    {
      dots[k] = 0.0;
      const View& view = this->Views[views[k]];
      if (view.SingleBits)
      {
        cams.push_back(this->CameraOf(views[k]));
        bits.push_back(view.SingleBits);
        which.push_back(k);
      }
    }
    if (!which.empty())
    {
      thread_local std::vector<double> singles;
      singles.resize(which.size());
      this->Estimator->DotSinglesBatch(
        which.size(), cams.data(), bits.data(), this->PerSingle.data(), singles.data());
      for (std::size_t i = 0; i < which.size(); ++i)
      {
        dots[which[i]] = singles[i];
      }
    }
    const double* perCell = this->PerCell;
    for (std::size_t k = 0; k < n; ++k)
    {
      const View& view = this->Views[views[k]];
      double dot = dots[k];
      for (std::size_t e = 0; e < view.Size - view.Singles; ++e)
      {
        dot += view.Areas[e] * perCell[view.Cells[e]];
      }
      dots[k] = dot;
    }
  }

  const View& Get(std::size_t v) const { return this->Views[v]; }

  /// Rebinds view v's camera (a cache kept past the run that filled it).
  void SetCamera(std::function<Camera(std::size_t)> camera) { this->CameraOf = std::move(camera); }

  /// The bytes the blocks hold (those not freed yet).
  std::size_t GetMemoryBytes() const
  {
    std::size_t bytes = this->Views.size() * sizeof(View);
    for (std::size_t b = 0; b < this->Blocks.size(); ++b)
    {
      bytes += this->Blocks[b] ? this->Sizes[b] : 0;
    }
    return bytes;
  }

  /// View v as a ViewHistogram (in `out`): the one Add was given, to the bit.
  void Get(std::size_t v, ViewHistogram& out) const
  {
    const View& view = this->Views[v];
    out.Cells.resize(view.Size);
    out.Areas.resize(view.Size);
    std::size_t k = 0;
    if (view.SingleBits)
    {
      k = this->Estimator->ExpandSingles(
        this->CameraOf(v), view.SingleBits, out.Cells.data(), out.Areas.data());
    }
    std::copy(view.Cells, view.Cells + (view.Size - k), out.Cells.data() + k);
    std::copy(view.Areas, view.Areas + (view.Size - k), out.Areas.data() + k);
    out.Total = view.Total;
  }

  /**
   * Before the last read of the views (which may then run on several
   * threads): counts each block's views, for FinishedReading.
   */
  void PrepareLastRead()
  {
    this->Unread.reset(new std::atomic<std::size_t>[this->Blocks.size()]);
    for (std::size_t b = 0; b < this->Blocks.size(); ++b)
    {
      this->Unread[b].store(0, std::memory_order_relaxed);
    }
    for (const View& view : this->Views)
    {
      if (view.Block != NoBlock)
      {
        this->Unread[view.Block].fetch_add(1, std::memory_order_relaxed);
      }
    }
  }

  /**
   * View v has been read for the last time (after PrepareLastRead): the
   * block that holds it is freed when it was the block's last view. Thread-
   * safe for distinct views. Unmapping takes the kernel longer than most of
   * what the last pass does, so the pass's threads do it as they go.
   */
  void FinishedReading(std::size_t v)
  {
    const std::size_t b = this->Views[v].Block;
    if (b != NoBlock && this->Unread[b].fetch_sub(1, std::memory_order_acq_rel) == 1)
    {
      this->Free(b);
    }
  }

  /// Frees everything.
  void Clear()
  {
    for (std::size_t b = 0; b < this->Blocks.size(); ++b)
    {
      if (this->Blocks[b])
      {
        this->Free(b);
      }
    }
    this->Blocks.clear();
    this->Sizes.clear();
    this->Unread.reset();
    this->Views.assign(this->Views.size(), View());
    this->Next = nullptr;
    this->Left = 0;
  }

private:
  void Free(std::size_t b)
  {
#if defined(__linux__)
    munmap(this->Blocks[b], this->Sizes[b]);
#else
    std::free(this->Blocks[b]);
#endif
    this->Blocks[b] = nullptr;
  }

  void NewBlock(std::size_t need)
  {
    constexpr std::size_t Page = 4096;
    const std::size_t size = (std::max(need, std::size_t(4) << 20) + Page - 1) / Page * Page;
#if defined(__linux__)
    // Mapped with its pages: one call instead of a page fault per 4 KiB.
    void* block = mmap(nullptr, size, PROT_READ | PROT_WRITE,
      MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
    if (block == MAP_FAILED)
    {
      throw std::bad_alloc();
    }
#else
    void* block = std::aligned_alloc(Page, size);
    if (!block)
    {
      throw std::bad_alloc();
    }
#endif
    this->Sizes.push_back(size);
    this->Blocks.push_back(block);
    this->Next = static_cast<unsigned char*>(block);
    this->Left = size;
  }

  std::vector<View> Views;
  const AnalyticAreaEstimator* Estimator;
  std::function<Camera(std::size_t)> CameraOf;
  const double* PerCell = nullptr;
  std::vector<double> PerSingle;
  std::vector<void*> Blocks;
  std::vector<std::size_t> Sizes;
  std::unique_ptr<std::atomic<std::size_t>[]> Unread; ///< per block (PrepareLastRead)
  unsigned char* Next = nullptr;
  std::size_t Left = 0;
};

} // namespace itao

#endif
