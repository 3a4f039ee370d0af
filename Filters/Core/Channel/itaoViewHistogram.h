// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoViewHistogram.h
 * @brief The sparse histogram a(o,v) of one view: what the area estimators
 *        produce and the information channel consumes.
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

} // namespace itao

#endif
