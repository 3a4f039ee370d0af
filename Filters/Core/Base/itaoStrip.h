// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoStrip.h
 * @brief The triangles of a triangle strip, in the strip's orientation.
 */
#ifndef itaoStrip_h
#define itaoStrip_h

namespace itao
{

/**
 * Calls triangle(a, b, c) for each triangle k = 0 .. n - 3 of the strip of
 * point ids ids[0 .. n): (ids[k], ids[k+1], ids[k+2]) for even k and
 * (ids[k+1], ids[k], ids[k+2]) for odd k, so that every triangle keeps the
 * orientation of the first. Nothing for n < 3.
 */
template <typename Id, typename F>
void ForEachStripTriangle(Id n, const Id* ids, F&& triangle)
{
  for (Id k = 0; k + 2 < n; ++k)
  {
    if (k % 2 == 0)
    {
      triangle(ids[k], ids[k + 1], ids[k + 2]);
    }
    else
    {
      triangle(ids[k + 1], ids[k], ids[k + 2]);
    }
  }
}

} // namespace itao

#endif
