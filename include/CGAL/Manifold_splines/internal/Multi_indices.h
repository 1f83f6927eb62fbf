// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_MULTI_INDICES_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_MULTI_INDICES_H

// Multi-indices beta = (b0,b1,b2), |beta| = s, of triangular schemes, in the fixed order
// b0 descending, then b1 descending: (s,0,0), (s-1,1,0), (s-1,0,1), (s-2,2,0), ...

#include <array>
#include <cstddef>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

typedef std::array<int, 3> Multi_index_3;

inline std::size_t number_of_multi_indices(int s) { return std::size_t(s + 1) * std::size_t(s + 2) / 2; }

/// position of beta among the multi-indices of its order |beta|
inline std::size_t multi_index_rank(const Multi_index_3& beta)
{
  const int s = beta[0] + beta[1] + beta[2];
  const int k = s - beta[0]; // number of entries with b0 > current b0
  return std::size_t(k) * std::size_t(k + 1) / 2 + std::size_t(beta[2]);
}

inline std::vector<Multi_index_3> multi_indices(int s)
{
  std::vector<Multi_index_3> out;
  for(int b0 = s; b0 >= 0; --b0)
    for(int b1 = s - b0; b1 >= 0; --b1) out.push_back({b0, b1, s - b0 - b1});
  return out;
}

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif
