// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoDisjointSets.h
 * @brief Disjoint sets of the indices 0 .. n - 1 (union-find with path
 *        halving) whose root is the smallest index of its set.
 */
#ifndef itaoDisjointSets_h
#define itaoDisjointSets_h

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace itao
{

class DisjointSets
{
public:
  /// n sets of one index each.
  explicit DisjointSets(std::size_t n)
    : Parent(n)
  {
    std::iota(this->Parent.begin(), this->Parent.end(), 0u);
  }

  /// The smallest index of the set of i.
  uint32_t Find(uint32_t i)
  {
    while (this->Parent[i] != i)
    {
      this->Parent[i] = this->Parent[this->Parent[i]];
      i = this->Parent[i];
    }
    return i;
  }

  /// Joins the sets of a and b.
  void Unite(uint32_t a, uint32_t b)
  {
    a = this->Find(a);
    b = this->Find(b);
    if (a != b)
    {
      this->Parent[std::max(a, b)] = std::min(a, b);
    }
  }

  /// Find(i) of every index i.
  std::vector<uint32_t> Roots()
  {
    std::vector<uint32_t> root(this->Parent.size());
    for (std::size_t i = 0; i < root.size(); ++i)
    {
      root[i] = this->Find(static_cast<uint32_t>(i));
    }
    return root;
  }

private:
  std::vector<uint32_t> Parent;
};

} // namespace itao

#endif
