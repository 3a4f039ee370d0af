// A box made of grids of quads, without VTK: for the filter tests (vtkPolyData,
// ITAOTestUtilities.h) and the core tests (itao::Scene) alike.
#ifndef ITAOTestBoxGrid_h
#define ITAOTestBoxGrid_h

#include <cstddef>

namespace itaotest
{

/**
 * The faces of the axis-aligned box [lo, hi]^3 as n x n grids of quads, each
 * facing outward. `point(x)` is called for every grid point in turn (x: 3
 * values of type Real), and `quad(q)` for every quad of a face after its
 * points, with q its 4 corners counter-clockwise seen from outside, as point
 * indices counted from `first` (the number of points already there).
 * `openTop` leaves out the +Z face (a cup).
 */
template <typename Real, typename Point, typename Quad>
void BoxFaceGrids(const Real lo[3], const Real hi[3], int n, bool openTop, std::size_t first,
  Point point, Quad quad)
{
  std::size_t next = first;
  for (int axis = 0; axis < 3; ++axis)
  {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side)
    {
      if (openTop && axis == 2 && side == 1)
      {
        continue;
      }
      const std::size_t base = next;
      for (int j = 0; j <= n; ++j)
      {
        for (int i = 0; i <= n; ++i)
        {
          Real x[3];
          x[axis] = side ? hi[axis] : lo[axis];
          x[u] = lo[u] + (hi[u] - lo[u]) * i / n;
          x[v] = lo[v] + (hi[v] - lo[v]) * j / n;
          point(x);
          ++next;
        }
      }
      for (int j = 0; j < n; ++j)
      {
        for (int i = 0; i < n; ++i)
        {
          const std::size_t a = base + j * (n + 1) + i, b = a + 1, c = b + n + 1, d = a + n + 1;
          // u x v = +axis: (a, b, c, d) faces +axis; reversed on the low side.
          const std::size_t up[4] = { a, b, c, d };
          const std::size_t down[4] = { a, d, c, b };
          quad(side ? up : down);
        }
      }
    }
  }
}

} // namespace itaotest

#endif
