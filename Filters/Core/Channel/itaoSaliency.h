// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoSaliency.h
 * @brief Polygonal saliency of Feixas, Sbert and González, "A Unified
 *        Information-Theoretic Framework for Viewpoint Selection and Mesh
 *        Saliency" (ACM TAP 2009), streamed view by view.
 *
 * S(o_i) = mean over the neighbours o_j of o_i (cells sharing an edge) of
 *   JS(pi_i, pi_j; p(V|o_i), p(V|o_j)),  pi_i = p(o_i) / (p(o_i) + p(o_j)),
 *   JS(pi1, pi2; P1, P2) = H(pi1 P1 + pi2 P2) - pi1 H(P1) - pi2 H(P2).
 * The mixture is pi_i p(v|o_i) + pi_j p(v|o_j) = p(v) (p(o_i|v) + p(o_j|v)) / (p(o_i) + p(o_j)),
 * so H of every mixture and H(V|o) of every cell are sums over the views of
 * terms that need only that view's histogram: one pass over the views, each
 * costing O(visible cells x neighbours). Given a ThreadPool, each view's
 * entries are shared out among its threads: a view adds to each cell's and
 * each pair's sum at most once, and the views are added in order, so the
 * sums and the saliency are the same to the bit on any number of threads.
 *
 * Memory (per million triangle cells of a closed mesh, 1.5 million edges):
 * the adjacency, 8 bytes per cell (offsets) + 2 x 4 bytes per neighbour entry
 * (neighbour id, edge id) = 32 MB; the per-edge mixture entropy 12 MB; the
 * per-cell entropy and a dense per-view p(o|v) 16 MB: about 60 MB. While the
 * adjacency is built, 16 bytes per triangle edge (48 MB) are used and freed.
 */
#ifndef itaoSaliency_h
#define itaoSaliency_h

#include "itaoChannel.h"
#include "itaoTypes.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace itao
{

class ThreadPool;

/**
 * Cells that share an edge. Points at the same position are welded first
 * (WeldPoints, itaoWeld.h, with its default tolerance), so a mesh whose faces carry their own copies of the corner
 * points (an OBJ with split normals, a box made of six separate faces) is
 * still connected. Edges inside one cell (the diagonal of a quad) do not count;
 * a non-manifold edge makes every pair of its cells neighbours.
 */
struct CellAdjacency
{
  std::vector<uint64_t> Offsets;   ///< size = cells + 1; neighbours of c: [Offsets[c], Offsets[c+1])
  std::vector<uint32_t> Neighbors; ///< neighbour cell per entry
  std::vector<uint32_t> Edges;     ///< edge id per entry (both entries of a pair share it)
  std::size_t NumberOfEdges = 0;   ///< distinct neighbour pairs
};

/// Builds the adjacency of `numberOfCells` cells from triangles mapped to cells.
void BuildCellAdjacency(const Scene& scene, const std::vector<uint32_t>& triangleCell,
  std::size_t numberOfCells, CellAdjacency& adjacency);

/// Gives the histogram of view v (from a cache or rendered again); null on failure.
using SaliencyHistogramSource = std::function<const ViewHistogram*(std::size_t)>;

/**
 * Polygonal saliency of every cell (bits, in [0, 1]) for the channel
 * `channel` (after FinishCells): NaN for never-seen cells, 0 for a seen cell
 * without seen neighbours. Returns false with `error` when a histogram cannot
 * be obtained. `pool` (optional) shares each view's terms out among its
 * threads; `source` is called on the calling thread only.
 */
bool ComputeSaliency(const InformationChannel& channel, const SaliencyHistogramSource& source,
  const CellAdjacency& adjacency, std::vector<double>& saliency, std::string& error,
  ThreadPool* pool = nullptr);

} // namespace itao

#endif
