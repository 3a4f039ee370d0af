// SPDX-License-Identifier: BSD-3-Clause
#include "itaoSaliency.h"

#include "itaoParallel.h"
#include "itaoWeld.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace itao
{

namespace
{

/// A triangle edge (welded point ids A < B) and the cell of its triangle.
struct EdgeCell
{
  uint32_t A, B, Cell;
};

/// Every edge of the valid triangles with its cell, sorted by edge then
/// cell, without repeats; edges whose welded ends coincide are left out.
std::vector<EdgeCell> CellEdges(
  const Scene& scene, const std::vector<uint32_t>& triangleCell, std::size_t numberOfCells)
{
  const std::size_t np = scene.GetNumberOfPoints();
  const std::size_t nt = std::min(scene.GetNumberOfTriangles(), triangleCell.size());
  const std::vector<uint32_t> canon = WeldPoints(scene.Points);
  std::vector<EdgeCell> ec;
  ec.reserve(3 * nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    const uint32_t* tri = &scene.Triangles[3 * t];
    for (int k = 0; k < 3; ++k)
    {
      const uint32_t a = tri[k], b = tri[(k + 1) % 3];
      if (a >= np || b >= np || triangleCell[t] >= numberOfCells)
      {
        continue;
      }
      const uint32_t ca = canon[a], cb = canon[b];
      if (ca != cb)
      {
        ec.push_back({ std::min(ca, cb), std::max(ca, cb), triangleCell[t] });
      }
    }
  }
  std::sort(ec.begin(), ec.end(), [](const EdgeCell& x, const EdgeCell& y) {
    return x.A != y.A ? x.A < y.A : x.B != y.B ? x.B < y.B : x.Cell < y.Cell;
  });
  ec.erase(std::unique(ec.begin(), ec.end(),
             [](const EdgeCell& x, const EdgeCell& y) {
               return x.A == y.A && x.B == y.B && x.Cell == y.Cell;
             }),
    ec.end());
  return ec;
}

/// The pairs of cells (first < second) that share an edge, sorted, without repeats.
std::vector<std::pair<uint32_t, uint32_t>> AdjacentCellPairs(const std::vector<EdgeCell>& ec)
{
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  for (std::size_t i = 0; i < ec.size();)
  {
    std::size_t j = i;
    while (j < ec.size() && ec[j].A == ec[i].A && ec[j].B == ec[i].B)
    {
      ++j;
    }
    for (std::size_t a = i; a < j; ++a)
    {
      for (std::size_t b = a + 1; b < j; ++b)
      {
        pairs.emplace_back(ec[a].Cell, ec[b].Cell); // ec sorted by cell: first < second
      }
    }
    i = j;
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

} // namespace

void BuildCellAdjacency(const Scene& scene, const std::vector<uint32_t>& triangleCell,
  std::size_t numberOfCells, CellAdjacency& adj)
{
  adj = CellAdjacency();
  adj.Offsets.assign(numberOfCells + 1, 0);
  const std::vector<std::pair<uint32_t, uint32_t>> pairs =
    AdjacentCellPairs(CellEdges(scene, triangleCell, numberOfCells));
  adj.NumberOfEdges = pairs.size();

  for (const auto& pr : pairs)
  {
    ++adj.Offsets[pr.first + 1];
    ++adj.Offsets[pr.second + 1];
  }
  for (std::size_t c = 0; c < numberOfCells; ++c)
  {
    adj.Offsets[c + 1] += adj.Offsets[c];
  }
  adj.Neighbors.resize(2 * pairs.size());
  adj.Edges.resize(2 * pairs.size());
  std::vector<uint64_t> fill(adj.Offsets.begin(), adj.Offsets.end() - 1);
  for (std::size_t e = 0; e < pairs.size(); ++e)
  {
    const uint32_t a = pairs[e].first, b = pairs[e].second;
    adj.Neighbors[fill[a]] = b;
    adj.Edges[fill[a]++] = static_cast<uint32_t>(e);
    adj.Neighbors[fill[b]] = a;
    adj.Edges[fill[b]++] = static_cast<uint32_t>(e);
  }
}

namespace
{
inline double PlogP(double x)
{
  return x > 0.0 ? x * std::log2(x) : 0.0;
}

/// Entries of a view per range that a thread of the pool takes at a time.
constexpr std::size_t EntriesPerRange = 4096;
/// Cells per range of the final means that a thread of the pool takes at a time.
constexpr std::size_t CellsPerRange = 4096;

/**
 * The terms of view v's entries [k0, k1) (p(v) = pv, histogram h, `pov` its
 * dense p(o|v)): subtracted from H(V|o) of each cell they are and from H of
 * each adjacent pair's mixture, each pair once in the view: from the one
 * cell of it that the view sees, or from the lower one where it sees both.
 */
void SubtractTerms(double pv, const ViewHistogram& h, std::size_t k0, std::size_t k1,
  const std::vector<double>& po, const CellAdjacency& adj, const std::vector<double>& pov,
  std::vector<double>& hCell, std::vector<double>& hEdge)
{
  for (std::size_t k = k0; k < k1; ++k)
  {
    const uint32_t i = h.Cells[k];
    const double pi = pov[i];
    hCell[i] -= PlogP(pv * pi / po[i]);
    for (uint64_t n = adj.Offsets[i]; n < adj.Offsets[i + 1]; ++n)
    {
      const uint32_t j = adj.Neighbors[n];
      const double pj = pov[j];
      if ((pj > 0.0 && j < i) || !(po[j] > 0.0))
      {
        continue; // done from j, or j never seen (not in the mean)
      }
      hEdge[adj.Edges[n]] -= PlogP(pv * (pi + pj) / (po[i] + po[j]));
    }
  }
}

/**
 * View v's terms (SubtractTerms) of all its entries, in ranges shared out
 * among the threads of `pool` (if any): no two entries of a view touch the
 * same sum where each cell has one entry, of a positive area (else the
 * view's terms are added on the calling thread, in order). `pov` is zero on
 * entry and on return.
 */
void AddViewEntropies(double pv, const ViewHistogram& h, const std::vector<double>& po,
  const CellAdjacency& adj, std::vector<double>& pov, std::vector<double>& hCell,
  std::vector<double>& hEdge, ThreadPool* pool)
{
  const double inv = 1.0 / h.Total;
  const std::size_t n = h.Cells.size();
  bool disjoint = true;
  for (std::size_t k = 0; k < n; ++k)
  {
    double& p = pov[h.Cells[k]];
    disjoint = disjoint && p == 0.0;
    p = h.Areas[k] * inv;
    disjoint = disjoint && p > 0.0;
  }
  if (pool && disjoint && n > EntriesPerRange)
  {
    ParallelFor(*pool, n, EntriesPerRange, [&](std::size_t k0, std::size_t k1, int) {
      SubtractTerms(pv, h, k0, k1, po, adj, pov, hCell, hEdge);
    });
  }
  else
  {
    SubtractTerms(pv, h, 0, n, po, adj, pov, hCell, hEdge);
  }
  for (uint32_t c : h.Cells)
  {
    pov[c] = 0.0;
  }
}

/// Cell i's saliency: the mean over its seen neighbours of the Jensen-Shannon
/// divergence of their p(V|o), clamped to [0, 1]; 0 without seen neighbours.
double MeanNeighbourDivergence(std::size_t i, const std::vector<double>& po,
  const CellAdjacency& adj, const std::vector<double>& hCell, const std::vector<double>& hEdge)
{
  double sum = 0.0;
  int count = 0;
  for (uint64_t n = adj.Offsets[i]; n < adj.Offsets[i + 1]; ++n)
  {
    const uint32_t j = adj.Neighbors[n];
    if (!(po[j] > 0.0))
    {
      continue;
    }
    const double wi = po[i] / (po[i] + po[j]), wj = 1.0 - wi;
    const double js = hEdge[adj.Edges[n]] - wi * hCell[i] - wj * hCell[j];
    sum += std::min(std::max(js, 0.0), 1.0);
    ++count;
  }
  return count ? sum / count : 0.0;
}
} // namespace

bool ComputeSaliency(const InformationChannel& channel, const SaliencyHistogramSource& source,
  const CellAdjacency& adj, std::vector<double>& saliency, std::string& error, ThreadPool* pool)
{
  const std::size_t nc = channel.GetNumberOfCells();
  const std::size_t nv = channel.GetNumberOfViews();
  const std::vector<double>& pv = channel.GetViewProbabilities();
  const std::vector<double>& po = channel.GetCellProbabilities();
  saliency.assign(nc, std::numeric_limits<double>::quiet_NaN());
  if (po.size() != nc || adj.Offsets.size() != nc + 1)
  {
    error = "saliency: the channel is not finished or the adjacency does not match it";
    return false;
  }
  std::vector<double> pov(nc, 0.0);         // dense p(o|v) of the current view
  std::vector<double> hCell(nc, 0.0);       // H(V|o)
  std::vector<double> hEdge(adj.NumberOfEdges, 0.0); // H of each pair's mixture
  for (std::size_t v = 0; v < nv; ++v)
  {
    if (!(pv[v] > 0.0))
    {
      continue; // p(v) = 0: no term in any p(v|o)
    }
    const ViewHistogram* h = source(v);
    if (!h)
    {
      if (error.empty())
      {
        error = "saliency: cannot obtain the histogram of view " + std::to_string(v);
      }
      return false;
    }
    if (h->Total > 0.0)
    {
      AddViewEntropies(pv[v], *h, po, adj, pov, hCell, hEdge, pool);
    }
  }
  auto divergences = [&](std::size_t first, std::size_t last, int) {
    for (std::size_t i = first; i < last; ++i)
    {
      if (po[i] > 0.0)
      {
        saliency[i] = MeanNeighbourDivergence(i, po, adj, hCell, hEdge);
      }
    }
  };
  if (pool)
  {
    ParallelFor(*pool, nc, CellsPerRange, divergences);
  }
  else
  {
    divergences(0, nc, 0);
  }
  return true;
}

} // namespace itao
