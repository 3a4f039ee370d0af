// SPDX-License-Identifier: BSD-3-Clause
#include "itaoVisibilityCache.h"

#include "itaoAreaEstimator.h"
#include "itaoHistogramCache.h"

#include <algorithm>
#include <cstring>

namespace itao
{

namespace
{

/**
 * A hash of `n` bytes, continuing from `h`: FNV-1a's step over eight bytes
 * at a time, with a shift that folds the high bits back, then FNV-1a over
 * the last bytes. The key of a 2M-triangle surface is 44 MB, which FNV-1a a
 * byte at a time took 0.04 s to hash. Only a quick first comparison of two
 * keys in memory: any mix of every byte would do.
 */
uint64_t HashBytes(uint64_t h, const void* data, std::size_t n)
{
  const unsigned char* p = static_cast<const unsigned char*>(data);
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8)
  {
    uint64_t word;
    std::memcpy(&word, p + i, 8);
    h = (h ^ word) * 0x100000001B3ull;
    h ^= h >> 29;
  }
  for (; i < n; ++i)
  {
    h = (h ^ p[i]) * 0x100000001B3ull;
  }
  return h;
}

template <typename T>
uint64_t HashValue(uint64_t h, const T& value)
{
  return HashBytes(h, &value, sizeof(T));
}

template <typename T>
uint64_t HashVector(uint64_t h, const std::vector<T>& v)
{
  h = HashValue(h, v.size());
  return HashBytes(h, v.data(), v.size() * sizeof(T));
}

uint64_t HashKey(const VisibilityKey& k)
{
  uint64_t h = 0xCBF29CE484222325ull;
  h = HashBytes(h, k.Backend.data(), k.Backend.size());
  h = HashValue(h, k.Level);
  h = HashValue(h, k.Resolution);
  h = HashValue(h, k.DistanceFactor);
  h = HashValue(h, static_cast<int>(k.Proj));
  h = HashValue(h, k.SolidAngleWeighting);
  h = HashValue(h, static_cast<int>(k.Estimator));
  h = HashValue(h, k.CullBackFaces);
  h = HashValue(h, k.CacheLimitBytes);
  h = HashValue(h, k.Processes);
  h = HashValue(h, k.Rank);
  h = HashValue(h, k.NumberOfCells);
  h = HashVector(h, k.Points);
  h = HashVector(h, k.Triangles);
  return HashVector(h, k.TriangleCell);
}

template <typename T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b)
{
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

} // namespace

bool VisibilityKey::operator==(const VisibilityKey& o) const
{
  return this->Hash == o.Hash && this->Backend == o.Backend && this->Level == o.Level &&
    this->Resolution == o.Resolution &&
    std::memcmp(&this->DistanceFactor, &o.DistanceFactor, sizeof(double)) == 0 &&
    this->Proj == o.Proj && this->SolidAngleWeighting == o.SolidAngleWeighting &&
    this->Estimator == o.Estimator && this->CullBackFaces == o.CullBackFaces &&
    this->CacheLimitBytes == o.CacheLimitBytes && this->Processes == o.Processes &&
    this->Rank == o.Rank && this->NumberOfCells == o.NumberOfCells &&
    SameBits(this->Points, o.Points) && SameBits(this->Triangles, o.Triangles) &&
    SameBits(this->TriangleCell, o.TriangleCell);
}

std::size_t VisibilityKey::GetMemoryBytes() const
{
  return sizeof(float) * this->Points.size() +
    sizeof(uint32_t) * (this->Triangles.size() + this->TriangleCell.size());
}

bool SplitsViews(const Options& opt)
{
  const bool needsSelection =
    opt.Importance == ImportanceMode::BestViews || opt.Importance == ImportanceMode::SalientViews;
  return opt.NumberOfProcesses > 1 && opt.SumAcrossProcesses && !needsSelection &&
    !opt.ComputeSaliency;
}

VisibilityKey MakeVisibilityKey(
  const SurfaceInput& input, const Options& opt, const std::string& backend)
{
  VisibilityKey k;
  k.Backend = backend;
  k.Level = options::ViewpointSubdivision.Clamp(opt.ViewpointSubdivision);
  k.Resolution = options::Resolution.Clamp(opt.Resolution);
  k.DistanceFactor = opt.DistanceFactor;
  k.Proj = opt.Proj;
  k.SolidAngleWeighting = opt.SolidAngleWeighting;
  k.Estimator = opt.Estimator;
  k.CullBackFaces = opt.CullBackFaces;
  k.CacheLimitBytes = opt.CacheLimitBytes;
  if (SplitsViews(opt))
  {
    k.Processes = static_cast<std::size_t>(opt.NumberOfProcesses);
    k.Rank = static_cast<std::size_t>(opt.ProcessIndex) % k.Processes;
  }
  k.NumberOfCells = input.NumberOfCells;
  k.Points = input.Triangles.Points;
  k.Triangles = input.Triangles.Triangles;
  k.TriangleCell = input.TriangleCell;
  k.Hash = HashKey(k);
  return k;
}

bool SameChannelOptions(const Options& a, const Options& b)
{
  return a.ViewpointSubdivision == b.ViewpointSubdivision &&
    a.DistanceFactor == b.DistanceFactor && a.Proj == b.Proj && a.Resolution == b.Resolution &&
    a.SolidAngleWeighting == b.SolidAngleWeighting && a.Estimator == b.Estimator &&
    a.CullBackFaces == b.CullBackFaces && a.Importance == b.Importance &&
    a.CustomWeights == b.CustomWeights && a.NumberOfBestViews == b.NumberOfBestViews &&
    a.ImportanceFloor == b.ImportanceFloor &&
    a.ViewSelectionThreshold == b.ViewSelectionThreshold &&
    a.ComputeSaliency == b.ComputeSaliency && a.EntropicIndex == b.EntropicIndex &&
    a.CacheLimitBytes == b.CacheLimitBytes && a.ViewColors == b.ViewColors &&
    a.ProcessIndex == b.ProcessIndex && a.NumberOfProcesses == b.NumberOfProcesses;
}

namespace
{
/// The bytes of a Result's arrays.
std::size_t ResultBytes(const Result& r)
{
  return sizeof(Result) + 8 * (r.PMI.size() + r.GeneralizedPMI.size() + r.VisibleArea.size() +
    r.CellProbability.size() + r.Saliency.size() + r.ViewDirections.size() + r.VMI.size() +
    r.ViewProbability.size() + r.ViewEntropy.size() + r.ProjectedArea.size() +
    r.GeneralizedVMI.size() + r.ColorInformation.size() + r.ViewColors.size()) +
    4 * (r.AmbientOcclusion.size() + r.ViewTriangles.size() + r.BestViewRank.size() +
      r.ColorAmbientOcclusion.size());
}
} // namespace

VisibilityCache::Entry::Entry() = default;
VisibilityCache::Entry::~Entry() = default;

std::size_t VisibilityCache::Entry::GetMemoryBytes() const
{
  return this->Key.GetMemoryBytes() + (this->Estimator ? this->Estimator->GetMemoryBytes() : 0) +
    (this->Histograms ? this->Histograms->GetMemoryBytes() : 0) + (this->Bits ? this->BitsBytes : 0) +
    (this->Channel ? ResultBytes(*this->Channel) + 8 * this->ChannelOptions.CustomWeights.size() +
          8 * this->ChannelOptions.ViewColors.size()
                   : 0);
}

VisibilityCache::VisibilityCache() = default;
VisibilityCache::~VisibilityCache() = default;

void VisibilityCache::SetMemoryLimit(std::size_t bytes)
{
  this->MemoryLimit = bytes;
  if (this->GetMemoryBytes() > bytes)
  {
    this->Release();
  }
}

bool VisibilityCache::Holds(const VisibilityKey& key) const
{
  return this->Stored && this->Stored->Key == key;
}

bool VisibilityCache::Holds(
  const SurfaceInput& input, const Options& options, const std::string& backend) const
{
  return this->Stored && this->Holds(MakeVisibilityKey(input, options, backend));
}

void VisibilityCache::Release()
{
  this->Stored.reset();
}

std::size_t VisibilityCache::GetMemoryBytes() const
{
  return this->Stored ? this->Stored->GetMemoryBytes() : 0;
}

std::unique_ptr<VisibilityCache::Entry> VisibilityCache::Take(const VisibilityKey& key)
{
  if (!this->Holds(key))
  {
    return nullptr;
  }
  return std::move(this->Stored);
}

void VisibilityCache::Keep(std::unique_ptr<Entry> entry)
{
  this->Stored.reset();
  if (entry && entry->Channel && entry->GetMemoryBytes() > this->MemoryLimit)
  {
    entry->Channel.reset(); // the visibility is worth more than the channel
  }
  if (entry && (entry->HistogramsKept || entry->BitsKept) &&
    entry->GetMemoryBytes() <= this->MemoryLimit)
  {
    this->Stored = std::move(entry);
  }
}

} // namespace itao
