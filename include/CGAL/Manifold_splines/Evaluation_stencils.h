// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_EVALUATION_STENCILS_H
#define CGAL_MANIFOLD_SPLINES_EVALUATION_STENCILS_H

/// \file Evaluation_stencils.h
/// Evaluation stencils (the OpenSubdiv idea): for a fixed list of parameter samples, the sparse
/// matrices of basis values and derivatives, so that evaluating the spline after its control points
/// change is a sparse matrix product, with no basis function evaluated again. Tessellation, fitting
/// and error measurement are such products.

#include <CGAL/Manifold_splines/Exceptions.h>

#include <Eigen/Sparse>

#include <array>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// Sparse basis-value matrices of a spline at fixed samples. Row `i` of `values()` holds the basis
/// functions (by control point) at sample `i`; `dx()`, `dy()` their first derivatives with respect to
/// the evaluation chart of the sample (built only when requested).
class Evaluation_stencils
{
public:
  typedef Eigen::SparseMatrix<double, Eigen::RowMajor> Matrix;

  Evaluation_stencils() = default;

  /// Builds the stencils of `spline` (a `Triangular_bspline_3`) at the samples `(face, barycentric)`,
  /// each evaluated in the preferred chart of its face; `derivatives` also builds `dx()` and `dy()`.
  template <class Spline, class SampleRange>
  Evaluation_stencils(const Spline& spline, const SampleRange& samples, bool derivatives = false)
  {
    std::vector<Eigen::Triplet<double>> v, x, y;
    std::vector<typename Spline::Basis_value> row;
    Eigen::Index i = 0;
    for(const auto& s : samples) {
      spline.basis_functions(s.first, s.second, spline.atlas().preferred_chart(s.first), row, derivatives ? 1 : 0);
      for(const auto& b : row) {
        v.emplace_back(i, Eigen::Index(b.control_point), b.value);
        if(derivatives) {
          x.emplace_back(i, Eigen::Index(b.control_point), b.dx);
          y.emplace_back(i, Eigen::Index(b.control_point), b.dy);
        }
      }
      ++i;
    }
    const Eigen::Index cols = Eigen::Index(spline.number_of_control_points());
    values_.resize(i, cols);
    values_.setFromTriplets(v.begin(), v.end());
    if(derivatives) {
      dx_.resize(i, cols);
      dx_.setFromTriplets(x.begin(), x.end());
      dy_.resize(i, cols);
      dy_.setFromTriplets(y.begin(), y.end());
    }
  }

  /// number of samples (rows)
  Eigen::Index number_of_samples() const { return values_.rows(); }
  /// number of control points (columns)
  Eigen::Index number_of_control_points() const { return values_.cols(); }
  /// average number of non-zero weights per sample
  double weights_per_sample() const
  {
    return values_.rows() ? double(values_.nonZeros()) / double(values_.rows()) : 0.0;
  }
  const Matrix& values() const { return values_; }
  const Matrix& dx() const { return dx_; }
  const Matrix& dy() const { return dy_; }

  /// the spline at every sample for control points `C` (one row per control point): `values() * C`
  /// \throws Invalid_input if `C` has the wrong number of rows
  template <class Dense>
  Eigen::MatrixXd apply(const Dense& C) const
  {
    if(C.rows() != values_.cols())
      throw Invalid_input("Evaluation_stencils::apply: " + std::to_string(C.rows()) + " control points given, " +
                          std::to_string(values_.cols()) + " expected");
    return values_ * C;
  }

private:
  Matrix values_, dx_, dy_;
};

} // namespace Manifold_splines
} // namespace CGAL

#endif
