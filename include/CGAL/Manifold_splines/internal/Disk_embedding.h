// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_DISK_EMBEDDING_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_DISK_EMBEDDING_H

// Convex-combination (Tutte, Floater) embedding of a triangulated disk whose boundary vertices are
// placed already: the weights (mean value, blended with uniform) and the sparse solve for the
// interior vertices. The disk embedding of `Hole_patch`.

#include <CGAL/number_utils.h>
#include <CGAL/squared_distance_3.h>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

// The weights w_ij of vertex i for its neighbour j over the triangles `triangles` of the vertices
// `pos`. Floater's mean value weights are positive, so the embedding into a convex disk is a
// bijection (as Tutte's uniform weights), with much less distortion of the 3-D triangles; they are
// blended with uniform (Tutte) weights: w_ij + beta * S_i / deg_i, S_i the sum of the mean value
// weights of i (any positive weights keep the embedding a bijection; the uniform part bounds how much
// it compresses). A vertex whose mean value weights all vanish gets the uniform weights alone.
template <class Point_3>
std::map<std::pair<std::size_t, std::size_t>, double>
blended_mean_value_weights(const std::vector<Point_3>& pos, const std::vector<std::array<std::size_t, 3>>& triangles,
                           double uniform_blend)
{
  std::map<std::pair<std::size_t, std::size_t>, double> weight;
  auto angle = [&](std::size_t at, std::size_t u, std::size_t v) {
    const auto a = pos[u] - pos[at], b = pos[v] - pos[at];
    const double c = a * b / std::sqrt(a.squared_length() * b.squared_length());
    return std::acos((std::max)(-1.0, (std::min)(1.0, c)));
  };
  for(const auto& tri : triangles) {
    for(int m = 0; m < 3; ++m) {
      const std::size_t i = tri[std::size_t(m)], j = tri[std::size_t((m + 1) % 3)], k = tri[std::size_t((m + 2) % 3)];
      const double t = std::tan(0.5 * angle(i, j, k)); // the angle at i between its two edges
      const double wj = t / std::sqrt(CGAL::squared_distance(pos[i], pos[j]));
      const double wk = t / std::sqrt(CGAL::squared_distance(pos[i], pos[k]));
      // a degenerate face (ghost faces next to a boundary zero) has no usable angle: its
      // edges get only the uniform part below
      weight[{i, j}] += std::isfinite(wj) && wj > 0 ? wj : 0.0;
      weight[{i, k}] += std::isfinite(wk) && wk > 0 ? wk : 0.0;
    }
  }
  std::vector<double> sum(pos.size(), 0);
  std::vector<std::size_t> deg(pos.size(), 0);
  for(const auto& kv : weight) {
    sum[kv.first.first] += kv.second;
    ++deg[kv.first.first];
  }
  for(auto& kv : weight) {
    const std::size_t k = kv.first.first;
    const double base = sum[k] > 0 ? sum[k] / double(deg[k]) : 1.0;
    kv.second += (sum[k] > 0 ? uniform_blend : 1.0) * base;
  }
  return weight;
}

// Places every vertex that is not `fixed` at the convex combination of its neighbours by `weight`
// (the fixed ones stay where `w` has them): one sparse LU solve. Returns false when the system
// could not be factorized.
inline bool solve_convex_combination(const std::map<std::pair<std::size_t, std::size_t>, double>& weight,
                                     const std::vector<char>& fixed, std::vector<std::array<double, 2>>& w)
{
  const std::size_t n = w.size();
  std::vector<std::size_t> unknown(n, std::size_t(-1));
  std::size_t nu = 0;
  for(std::size_t k = 0; k < n; ++k)
    if(!fixed[k]) unknown[k] = nu++;
  if(nu == 0) return true;
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(Eigen::Index(nu), 2);
  for(const auto& kv : weight) {
    const std::size_t k = kv.first.first, j = kv.first.second;
    if(fixed[k]) continue;
    const double wk = kv.second;
    trip.emplace_back(Eigen::Index(unknown[k]), Eigen::Index(unknown[k]), wk);
    if(fixed[j]) {
      rhs(Eigen::Index(unknown[k]), 0) += wk * w[j][0];
      rhs(Eigen::Index(unknown[k]), 1) += wk * w[j][1];
    } else
      trip.emplace_back(Eigen::Index(unknown[k]), Eigen::Index(unknown[j]), -wk);
  }
  Eigen::SparseMatrix<double> L{Eigen::Index(nu), Eigen::Index(nu)};
  L.setFromTriplets(trip.begin(), trip.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(L);
  if(lu.info() != Eigen::Success) return false;
  const Eigen::MatrixXd X = lu.solve(rhs);
  for(std::size_t k = 0; k < n; ++k)
    if(!fixed[k]) w[k] = {X(Eigen::Index(unknown[k]), 0), X(Eigen::Index(unknown[k]), 1)};
  return true;
}

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif
