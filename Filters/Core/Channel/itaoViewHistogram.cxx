// SPDX-License-Identifier: BSD-3-Clause
#include "itaoViewHistogram.h"

#include <algorithm>

namespace itao
{

void BuildHistogram(const uint32_t* image, std::size_t pixels, const std::vector<double>& weights,
  const std::vector<uint32_t>& triangleCell, std::vector<double>& scratch, ViewHistogram& h)
{
  h.Total = 0.0;
  const std::size_t nt = triangleCell.size();
  // At most one new cell per pixel: size the list once, then append without
  // branching (a cell is new when its slot is still 0; about every second
  // covered pixel starts a new cell on fine meshes, so a branch there would
  // be mispredicted half the time).
  h.Cells.resize(std::min(pixels, scratch.size()) + 1);
  uint32_t* cells = h.Cells.data();
  std::size_t n = 0;
  for (std::size_t p = 0; p < pixels; ++p)
  {
    const uint32_t id = image[p];
    if (id == 0 || id > nt)
    {
      continue;
    }
    const uint32_t cell = triangleCell[id - 1];
    double& slot = scratch[cell];
    cells[n] = cell;
    n += (slot == 0.0);
    slot += weights[p];
  }
  h.Cells.resize(n);
  // Cells in first-seen pixel order: deterministic for a given image.
  h.Areas.resize(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    double& slot = scratch[cells[k]];
    h.Areas[k] = slot;
    h.Total += slot;
    slot = 0.0;
  }
}

} // namespace itao
