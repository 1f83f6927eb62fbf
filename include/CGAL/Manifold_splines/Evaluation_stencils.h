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
  /// a sparse matrix, one row per sample and one column per control point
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
    values_.setFromTriplets(v.begin(), v.end()); // compressed: apply_into walks the raw arrays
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
  /// the basis values at the samples
  const Matrix& values() const { return values_; }
  /// the x-derivatives of the basis at the samples (empty unless built with `derivatives`)
  const Matrix& dx() const { return dx_; }
  /// the y-derivatives of the basis at the samples (empty unless built with `derivatives`)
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

  /// Same product into `out` (resized to samples x columns of `C`), without allocating when `out`
  /// already has that size: one pass over each compressed row (this is the fast path, ~3x the
  /// Eigen expression, which reads the sparse matrix once per column of `C`).
  /// \tparam RowMajorMatrix a row-major dense `Eigen::Matrix` of doubles (e.g. N x 3 or N x Dynamic)
  template <class RowMajorMatrixC, class RowMajorMatrixOut>
  void apply_into(const RowMajorMatrixC& C, RowMajorMatrixOut& out) const
  {
    product_into(values_, C, out);
  }
  /// `values() * C`, `dx() * C` and `dy() * C` for three-dimensional control points (`C` has 3
  /// columns) in one pass: the three matrices share their sparsity pattern (built from the same
  /// rows), so the index arrays are read once, as OpenSubdiv's derivative stencils do.
  /// \throws Invalid_input if the stencils were built without derivatives or `C` is not N x 3
  template <class RowMajorMatrixC, class RowMajorMatrixOut>
  void apply_with_derivatives_into(const RowMajorMatrixC& C, RowMajorMatrixOut& out, RowMajorMatrixOut& out_dx,
                                   RowMajorMatrixOut& out_dy) const
  {
    static_assert(RowMajorMatrixC::IsRowMajor && RowMajorMatrixOut::IsRowMajor, "row-major matrices expected");
    if(dx_.nonZeros() != values_.nonZeros() || C.cols() != 3 || C.rows() != values_.cols())
      throw Invalid_input("Evaluation_stencils::apply_with_derivatives_into: needs stencils built with derivatives and "
                          "an N x 3 matrix of control points");
    const Eigen::Index n = values_.rows();
    for(auto* o : {&out, &out_dx, &out_dy})
      if(o->rows() != n || o->cols() != 3) o->resize(n, 3);
    const int* outer = values_.outerIndexPtr();
    const int* inner = values_.innerIndexPtr();
    const double *w = values_.valuePtr(), *wx = dx_.valuePtr(), *wy = dy_.valuePtr();
    const double* c = C.data();
    double *o = out.data(), *ox = out_dx.data(), *oy = out_dy.data();
    for(Eigen::Index i = 0; i < n; ++i) {
      double v[3] = {0, 0, 0}, x[3] = {0, 0, 0}, y[3] = {0, 0, 0};
      for(int k = outer[i]; k < outer[i + 1]; ++k) {
        const double* p = c + 3 * std::size_t(inner[k]);
        for(int j = 0; j < 3; ++j) {
          v[j] += w[k] * p[j];
          x[j] += wx[k] * p[j];
          y[j] += wy[k] * p[j];
        }
      }
      for(int j = 0; j < 3; ++j) { o[3 * i + j] = v[j]; ox[3 * i + j] = x[j]; oy[3 * i + j] = y[j]; }
    }
  }

private:
  template <class RowMajorMatrixC, class Out>
  static void product_into(const Matrix& M, const RowMajorMatrixC& C, Out& out)
  {
    static_assert(RowMajorMatrixC::IsRowMajor && Out::IsRowMajor, "row-major matrices expected");
    if(C.rows() != M.cols())
      throw Invalid_input("Evaluation_stencils::apply_into: " + std::to_string(C.rows()) + " control points given, " +
                          std::to_string(M.cols()) + " expected");
    const Eigen::Index d = C.cols();
    if(out.rows() != M.rows() || out.cols() != d) out.resize(M.rows(), d);
    const int* outer = M.outerIndexPtr();
    const int* inner = M.innerIndexPtr();
    const double* w = M.valuePtr();
    const double* c = C.data();
    double* o = out.data();
    if(d == 3) {
      for(Eigen::Index i = 0; i < M.rows(); ++i) {
        double x = 0, y = 0, z = 0;
        for(int k = outer[i]; k < outer[i + 1]; ++k) {
          const double* p = c + 3 * std::size_t(inner[k]);
          x += w[k] * p[0];
          y += w[k] * p[1];
          z += w[k] * p[2];
        }
        o[3 * i] = x;
        o[3 * i + 1] = y;
        o[3 * i + 2] = z;
      }
      return;
    }
    for(Eigen::Index i = 0; i < M.rows(); ++i)
      for(Eigen::Index j = 0; j < d; ++j) {
        double s = 0;
        for(int k = outer[i]; k < outer[i + 1]; ++k) s += w[k] * c[std::size_t(inner[k]) * std::size_t(d) + std::size_t(j)];
        o[i * d + j] = s;
      }
  }

  Matrix values_, dx_, dy_;
};

} // namespace Manifold_splines
} // namespace CGAL

#endif
