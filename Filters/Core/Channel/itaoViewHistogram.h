// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoViewHistogram.h
 * @brief The sparse histogram a(o,v) of one view: what the area estimators
 *        produce and the information channel consumes, and BuildHistogram,
 *        which counts an id image's pixels into one.
 */
#ifndef itaoViewHistogram_h
#define itaoViewHistogram_h

#include <cstddef>
#include <cstdint>
#include <vector>

namespace itao
{

/// The visible cells of one viewpoint and their weighted areas a(o,v) > 0.
struct ViewHistogram
{
  std::vector<uint32_t> Cells;
  std::vector<double> Areas;
  double Total = 0.0; ///< a(v)

  std::size_t MemoryBytes() const
  {
    return this->Cells.capacity() * sizeof(uint32_t) + this->Areas.capacity() * sizeof(double);
  }
};

/**
 * Builds the sparse histogram of one id image: a(o,v) = sum of the weights of
 * the pixels showing a triangle of cell o. `scratch` (size = cells, zeroed)
 * is left zeroed.
 */
void BuildHistogram(const uint32_t* image, std::size_t pixels, const std::vector<double>& weights,
  const std::vector<uint32_t>& triangleCell, std::vector<double>& scratch, ViewHistogram& h);

} // namespace itao

#endif
