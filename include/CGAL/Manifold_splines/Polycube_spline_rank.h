// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_POLYCUBE_SPLINE_RANK_H
#define CGAL_MANIFOLD_SPLINES_POLYCUBE_SPLINE_RANK_H

/// \file Polycube_spline_rank.h
/// `polycube_spline_collocation_rank()`: the collocation rank test of a polycube spline's basis.
/// The functions are evaluated at 4 × 4 points of every knot cell of the finest level that reaches
/// each square of P; on such a cell every function is one bicubic polynomial, which 4 × 4 distinct
/// points determine, so the functions are linearly independent exactly when the collocation matrix
/// has full column rank.

#include <CGAL/Manifold_splines/Polycube_spline.h>

#include <Eigen/OrderingMethods>
#include <Eigen/Sparse>
#include <Eigen/SparseQR>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesPolycube
/// What `polycube_spline_collocation_rank()` measured.
struct Polycube_spline_rank_report
{
  std::size_t functions = 0;            ///< the spline's basis functions (control points)
  std::size_t collocation_points = 0;   ///< rows of the collocation matrix
  std::size_t rank = 0;                 ///< its numerical rank
  /// the functions are linearly independent (`rank == functions`)
  bool independent() const { return rank == functions; }
};

/// \ingroup PkgManifoldSplinesPolycube
/// The collocation rank test of the basis of `spline` (the rational functions R_i = B_i / Σ B_j,
/// which have the rank of the B_i: dividing a row by Σ B_j does not change it). The numerical rank
/// is that of a sparse QR factorization with column pivoting, with threshold `tolerance` relative
/// to the largest column norm. Points where Σ B_j = 0 (the extraordinary corners) are skipped.
/// A basis of one knot level is independent; `refine()` adds a finer level next to the coarser one,
/// and a coarse function that is a combination of the finer ones added makes it dependent.
inline Polycube_spline_rank_report polycube_spline_collocation_rank(const Polycube_spline_3& spline,
                                                                    double tolerance = 1e-10)
{
  using Triplet = Eigen::Triplet<double>;
  Polycube_spline_rank_report r;
  r.functions = spline.number_of_control_points();
  std::vector<Triplet> entries;
  std::vector<Polycube_spline_3::Basis_term> terms;
  Eigen::Index row = 0;
  const auto& P = spline.square_complex();
  for(int s = 0; s < P.number_of_squares(); ++s) {
    // the finest level of a function that reaches s: its knot is on s or on a square sharing a
    // vertex with s (a support spans at most 4/n ≤ 1 lattice unit); 4 points per interval of it
    int finest = spline.finest_level(s);
    for(int k = 0; k < 4; ++k)
      for(const auto& around : P.vertices()[std::size_t(P.vertex(s, k))].fan)
        finest = std::max(finest, spline.finest_level(around.first));
    const int m = 4 * finest;
    for(int i = 0; i < m; ++i)
      for(int j = 0; j < m; ++j) {
        // off the knot lines, at distinct positions in each cell
        const double a = (i + 0.5) / m, b = (j + 0.5) / m;
        if(spline.basis(s, a, b, terms) <= 0) continue;
        for(const auto& t : terms)
          if(t.value != 0) entries.emplace_back(row, Eigen::Index(t.index), t.value);
        ++row;
      }
  }
  r.collocation_points = std::size_t(row);
  if(row == 0 || r.functions == 0) return r;
  Eigen::SparseMatrix<double> A(row, Eigen::Index(r.functions));
  A.setFromTriplets(entries.begin(), entries.end());
  A.makeCompressed();
  Eigen::SparseQR<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> qr;
  double largest = 0;
  for(Eigen::Index c = 0; c < A.cols(); ++c) largest = std::max(largest, A.col(c).norm());
  qr.setPivotThreshold(tolerance * largest);
  qr.compute(A);
  r.rank = std::size_t(qr.rank());
  return r;
}

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_POLYCUBE_SPLINE_RANK_H
