// SPDX-License-Identifier: BSD-3-Clause
#include "itaoViewStore.h"

#include <utility>

namespace itao
{

ViewStore::ViewStore(const Layout& layout, const ViewCameras& cameras)
  : Sizes(layout)
  , Cameras(cameras)
  , Tracks(layout.Tracks)
{
  const std::size_t nv = cameras.GetNumberOfViews();
  this->BitsWords = layout.UseBits ? layout.Estimator->GetNumberOfVisibilityWords() : 0;
  this->BitsBytes = layout.Tracks * nv * this->BitsWords * sizeof(uint64_t);
  const bool bits = layout.UseBits && this->BitsBytes <= layout.LimitBytes;
  this->HistogramBudget = layout.LimitBytes - (bits ? this->BitsBytes : 0);
  for (TrackStore& t : this->Tracks)
  {
    t.Histograms = this->NewHistograms();
    t.Bits.reset(bits ? new uint64_t[nv * this->BitsWords] : nullptr);
    t.Singles.assign(layout.Estimator ? layout.Estimator->GetNumberOfSingleWords() : 0, 0);
  }
}

ViewStore::ViewStore(
  const Layout& layout, const ViewCameras& cameras, VisibilityCache::Entry& entry)
  : Sizes(layout)
  , Cameras(cameras)
  , Tracks(1)
{
  const std::size_t nv = cameras.GetNumberOfViews();
  this->BitsWords = layout.UseBits ? layout.Estimator->GetNumberOfVisibilityWords() : 0;
  this->BitsBytes = nv * this->BitsWords * sizeof(uint64_t);
  TrackStore& t = this->Tracks[0];
  if (entry.HistogramsKept)
  {
    t.Histograms = std::move(entry.Histograms);
    const ViewCameras own = this->Cameras;
    t.Histograms->SetCamera([own](std::size_t v) { return own(v); });
  }
  if (entry.BitsKept)
  {
    t.Bits = std::move(entry.Bits);
  }
  t.Singles.assign(layout.Estimator ? layout.Estimator->GetNumberOfSingleWords() : 0, 0);
}

ViewStore::~ViewStore() = default;

std::unique_ptr<HistogramCache> ViewStore::NewHistograms() const
{
  const ViewCameras own = this->Cameras;
  return std::make_unique<HistogramCache>(
    own.GetNumberOfViews(), this->Sizes.Estimator, [own](std::size_t v) { return own(v); });
}

uint64_t* ViewStore::GetBitsOf(std::size_t k, std::size_t v)
{
  TrackStore& t = this->Tracks[k];
  return t.Bits ? t.Bits.get() + v * this->BitsWords : nullptr;
}

uint64_t* ViewStore::GetSinglesOf(std::size_t k)
{
  TrackStore& t = this->Tracks[k];
  return this->HoldsHistograms() && !t.Singles.empty() ? t.Singles.data() : nullptr;
}

void ViewStore::Add(std::size_t k, std::size_t v, const ViewHistogram& h, const uint64_t* singles)
{
  if (!this->HoldsHistograms())
  {
    return;
  }
  this->HistogramBytes += this->Tracks[k].Histograms->Add(v, h, singles);
  ++this->HistogramsAdded;
  const std::size_t expected =
    this->HistogramBytes / this->HistogramsAdded * this->Sizes.OwnedViews * this->Tracks.size();
  if (this->HistogramBytes > this->HistogramBudget ||
    (this->HoldsBits() && this->HistogramsAdded >= 8 && expected > this->HistogramBudget))
  {
    this->DropHistograms();
  }
  else if (this->HoldsBits() && this->HistogramsAdded == 8 &&
    expected <= this->HistogramBudget / 10 * 7)
  {
    this->DropBits(); // past the histograms' budget after all, the views are rendered again
  }
}

void ViewStore::DropHistograms()
{
  for (TrackStore& t : this->Tracks)
  {
    t.Histograms.reset();
  }
}

void ViewStore::DropBits()
{
  for (TrackStore& t : this->Tracks)
  {
    t.Bits.reset();
  }
}

bool ViewStore::Fetch(
  std::size_t k, std::size_t v, std::vector<double>& scratch, ViewHistogram& out) const
{
  const TrackStore& t = this->Tracks[k];
  if (t.Histograms)
  {
    t.Histograms->Get(v, out);
    return true;
  }
  if (t.Bits)
  {
    this->Sizes.Estimator->Rebuild(
      this->Cameras(v), t.Bits.get() + v * this->BitsWords, scratch, out);
    return true;
  }
  return false;
}

void ViewStore::PrepareMeasures(std::size_t k, const double* log2CellProbabilities, bool lastRead)
{
  TrackStore& t = this->Tracks[k];
  t.LastRead = lastRead && t.Histograms;
  if (t.Histograms)
  {
    t.Histograms->PrepareDot(log2CellProbabilities);
  }
  if (t.LastRead)
  {
    t.Histograms->PrepareLastRead();
  }
}

void ViewStore::MeasureViews(std::size_t k, std::size_t first, std::size_t last,
  const std::vector<char>& owned, const InformationChannel& channel,
  std::vector<double>& scratch, ViewHistogram& work, std::vector<ViewMeasures>& measures)
{
  TrackStore& t = this->Tracks[k];
  if (t.Histograms)
  {
    this->MeasureFromHistograms(t, first, last, owned, channel, work, measures);
    return;
  }
  for (std::size_t v = first; v < last; ++v)
  {
    if (owned[v])
    {
      this->Sizes.Estimator->Rebuild(
        this->Cameras(v), t.Bits.get() + v * this->BitsWords, scratch, work);
      measures[v] = channel.ComputeViewMeasures(v, work);
    }
  }
}

void ViewStore::MeasureFromHistograms(TrackStore& t, std::size_t first, std::size_t last,
  const std::vector<char>& owned, const InformationChannel& channel, ViewHistogram& work,
  std::vector<ViewMeasures>& measures)
{
  // The views whose measures come from a dot product, all dotted in one
  // sweep over the samples.
  constexpr std::size_t Most = 32;
  std::size_t dotted[Most];
  double dots[Most];
  for (std::size_t begin = first; begin < last; begin += Most)
  {
    const std::size_t end = std::min(last, begin + Most);
    std::size_t nd = 0;
    for (std::size_t v = begin; v < end; ++v)
    {
      if (!owned[v])
      {
        continue;
      }
      if (channel.MeasuresFromDot(v, t.Histograms->Get(v).Total))
      {
        dotted[nd++] = v;
      }
      else
      {
        t.Histograms->Get(v, work);
        measures[v] = channel.ComputeViewMeasures(v, work);
      }
    }
    if (nd > 0)
    {
      t.Histograms->DotBatch(dotted, nd, dots);
      for (std::size_t d = 0; d < nd; ++d)
      {
        const std::size_t v = dotted[d];
        measures[v] = channel.ComputeViewMeasuresFromDot(v, dots[d], t.Histograms->Get(v).Total);
      }
    }
    for (std::size_t v = begin; v < end && t.LastRead; ++v)
    {
      t.Histograms->FinishedReading(v);
    }
  }
}

void ViewStore::MoveInto(VisibilityCache::Entry& entry)
{
  TrackStore& t = this->Tracks[0];
  entry.HistogramsKept = t.Histograms != nullptr;
  entry.BitsKept = t.Bits != nullptr;
  entry.BitsBytes = t.Bits ? this->BitsBytes : 0;
  entry.Histograms = std::move(t.Histograms);
  entry.Bits = std::move(t.Bits);
}

} // namespace itao
