// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_SPLINE_FITTING_H
#define CGAL_MANIFOLD_SPLINES_SPLINE_FITTING_H

/// \file Spline_fitting.h
/// Least-squares fitting of a manifold spline to data with thin-plate fairness and parameter
/// correction (the user manual), assembled through evaluation stencils.

#include <CGAL/Manifold_splines/Evaluation_stencils.h>
#include <CGAL/Manifold_splines/Exceptions.h>

#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/number_utils.h>
#include <boost/graph/graph_traits.hpp>

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>
#include <Eigen/Sparse>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// A data point's parameter on the spline domain: a face and barycentric coordinates.
template <class FaceDescriptor>
using Surface_parameter = std::pair<FaceDescriptor, std::array<double, 3>>;

/// \ingroup PkgManifoldSplinesRef
/// Flags the domain triangles of `spline` (a `Triangular_bspline_3`, indexed like
/// `spline.triangle_face()`) on which the basis is complete: the basis functions sum to one within
/// 1e-9 at the lattice points of `density` subdivisions per edge. The other faces (singular
/// neighbourhoods and the triangles next to them, where the supports of the removed triangles are
/// missing, the user manual) form the holes that hole filling covers.
template <class Spline>
std::vector<char> complete_basis_triangles(const Spline& spline, int density = 3)
{
  std::vector<char> out;
  std::vector<typename Spline::Basis_value> row;
  for(std::size_t t = 0; t < spline.number_of_triangles(); ++t) {
    const auto f = spline.triangle_face(t);
    char ok = 1;
    for(int i = 0; ok && i <= density; ++i)
      for(int j = 0; ok && j <= density - i; ++j) {
        const std::array<double, 3> b{{double(i) / density, double(j) / density, double(density - i - j) / density}};
        spline.basis_functions(f, b, spline.atlas().preferred_chart(f), row, 0);
        double s = 0;
        for(const auto& v : row) s += v.value;
        if(std::abs(s - 1) > 1e-9) ok = 0;
      }
    out.push_back(ok);
  }
  return out;
}

namespace internal {
template <class Point>
double xy_coordinate(const Point& p, int k)
{
  return CGAL::to_double(k == 0 ? p.x() : p.y());
}
inline double xy_coordinate(const std::array<double, 2>& p, int k) { return p[std::size_t(k)]; }
// the corners of a face in the package's order: corner m is the source of the m-th halfedge from
// `halfedge(f)` (CGAL's `vertices_around_face()` starts at the target instead)
template <class TriangleMesh>
std::array<typename boost::graph_traits<TriangleMesh>::vertex_descriptor, 3>
face_corners(typename boost::graph_traits<TriangleMesh>::face_descriptor f, const TriangleMesh& tm)
{
  const auto h = halfedge(f, tm);
  return {{source(h, tm), source(next(h, tm), tm), source(next(next(h, tm), tm), tm)}};
}
template <class TriangleMesh>
double face_area_3(const TriangleMesh& tm, typename boost::graph_traits<TriangleMesh>::face_descriptor f)
{
  auto h = halfedge(f, tm);
  const auto& a = get(CGAL::vertex_point, tm, source(h, tm));
  const auto& b = get(CGAL::vertex_point, tm, target(h, tm));
  const auto& c = get(CGAL::vertex_point, tm, target(next(h, tm), tm));
  const double ux = CGAL::to_double(b.x()) - CGAL::to_double(a.x()), uy = CGAL::to_double(b.y()) - CGAL::to_double(a.y()),
               uz = CGAL::to_double(b.z()) - CGAL::to_double(a.z());
  const double vx = CGAL::to_double(c.x()) - CGAL::to_double(a.x()), vy = CGAL::to_double(c.y()) - CGAL::to_double(a.y()),
               vz = CGAL::to_double(c.z()) - CGAL::to_double(a.z());
  const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
  return 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
}
template <class P>
double signed_area_2(const P& a, const P& b, const P& c)
{
  return 0.5 * ((xy_coordinate(b, 0) - xy_coordinate(a, 0)) * (xy_coordinate(c, 1) - xy_coordinate(a, 1)) -
                (xy_coordinate(b, 1) - xy_coordinate(a, 1)) * (xy_coordinate(c, 0) - xy_coordinate(a, 0)));
}
} // namespace internal

/// \ingroup PkgManifoldSplinesRef
/// The thin-plate (bending) energy matrix of the control points of `spline`:
/// \f$K_{JL} = \int (B_{J,uu}B_{L,uu} + 2B_{J,uv}B_{L,uv} + B_{J,vv}B_{L,vv})\, s^2\, du\,dv\f$ over the
/// domain triangles flagged in `triangles_to_integrate` (see `complete_basis_triangles()`), each integrated in its preferred chart
/// by the 3-point rule of degree 2, with the per-face conformal factor
/// \f$s^2 = |f|_{\mathrm{chart}} / |f|_{\mathbb{R}^3}\f$. The atlas is conformal (it comes from a
/// holomorphic 1-form), so this is the intrinsic energy \f$\int_M \|\mathrm{Hess}\,F\|^2 dA\f$: it does
/// not depend on the scale of the form, and it is chart independent because the thin-plate integrand
/// is invariant under translations and rotations of \f$(u,v)\f$.
template <class Spline>
Eigen::SparseMatrix<double> thin_plate_matrix(const Spline& spline, const std::vector<char>& triangles_to_integrate)
{
  const auto& tm = spline.mesh();
  const auto& atlas = spline.atlas();
  std::vector<Eigen::Triplet<double>> trip;
  std::vector<typename Spline::Basis_value> row;
  static const double q[3][3] = {{2.0 / 3, 1.0 / 6, 1.0 / 6}, {1.0 / 6, 2.0 / 3, 1.0 / 6}, {1.0 / 6, 1.0 / 6, 2.0 / 3}};
  for(std::size_t t = 0; t < spline.number_of_triangles(); ++t) {
    if(!triangles_to_integrate[t]) continue;
    const auto f = spline.triangle_face(t);
    const std::size_t c = atlas.preferred_chart(f);
    const auto p = atlas.chart_points(c, f);
    const double ac = std::abs(internal::signed_area_2(p[0], p[1], p[2]));
    const double a3 = internal::face_area_3(tm, f);
    if(!(ac > 0) || !(a3 > 0)) continue;
    const double w = ac * ac / a3 / 3.0; // quadrature weight x conformal factor
    for(const auto& b : q) {
      spline.basis_functions(f, {{b[0], b[1], b[2]}}, c, row, 2);
      for(const auto& x : row)
        for(const auto& y : row)
          trip.emplace_back(Eigen::Index(x.control_point), Eigen::Index(y.control_point),
                            w * (x.dxx * y.dxx + 2 * x.dxy * y.dxy + x.dyy * y.dyy));
    }
  }
  const Eigen::Index n = Eigen::Index(spline.number_of_control_points());
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(trip.begin(), trip.end());
  return K;
}

/// \ingroup PkgManifoldSplinesRef
/// Options of `fit_spline_least_squares()`.
struct Least_squares_options
{
  /// \f$\hat\lambda\f$ of the objective (see `fit_spline_least_squares()`); dimensionless
  double fairness = 1e-9;
  /// area of the surface (\f$A\f$ in the objective); the fairness term is scaled by it
  double surface_area = 1;
  /// Gauss-Newton parameter corrections after the first solve (the user manual); surfaces only
  int parameter_corrections = 3;
  /// stop correcting when the RMS error decreases by less than this fraction
  double minimum_rms_decrease = 0.01;
  /// weight, relative to the mean diagonal of the data term \f$B^TB\f$, of the pull towards the current
  /// control points that keeps control points seen by few data points determined
  double tikhonov = 1e-10;
  /// steps of iterative refinement of each solve (residual of the normal equations, same factorization)
  int refinement_steps = 3;
  /// weight of every sample in the data term (empty: all 1); \f$N\f$ of the objective is then their sum
  std::vector<double> weights;
};

/// \ingroup PkgManifoldSplinesRef
/// What `fit_spline_least_squares()` measured (errors are absolute distances).
struct Least_squares_report
{
  /// \var double rms_error
  /// RMS distance over the samples, final parameters and control points
  /// \var double max_error
  /// largest distance over the samples, final parameters and control points
  double rms_error = 0, max_error = 0;
  int parameter_corrections = 0;        ///< corrections done
  std::vector<double> rms_history;      ///< RMS error after each solve
  std::vector<double> errors;           ///< distance at every sample, final parameters and control points
  double weights_per_sample = 0;        ///< average number of non-zero basis weights per sample
  double mean_parameter_shift = 0;      ///< mean chart distance moved by the corrections
};

namespace internal {
// Gauss-Newton step of one parameter, walking across faces of the evaluation chart; faces outside
// `allowed` (domain triangles) or outside the chart stop the walk at their edge.
template <class Spline>
double correct_parameter(const Spline& spline, const std::vector<char>& allowed,
                         Surface_parameter<typename Spline::face_descriptor>& s, const Eigen::Vector3d& value,
                         const Eigen::Vector3d& du, const Eigen::Vector3d& dv, const Eigen::Vector3d& target)
{
  const auto& tm = spline.mesh();
  const auto& atlas = spline.atlas();
  Eigen::Matrix<double, 3, 2> J;
  J.col(0) = du;
  J.col(1) = dv;
  const Eigen::Matrix2d JtJ = J.transpose() * J;
  if(!(std::abs(JtJ.determinant()) > 1e-30 * JtJ.squaredNorm())) return 0;
  Eigen::Vector2d step = JtJ.ldlt().solve(J.transpose() * (target - value));
  const std::size_t c = atlas.preferred_chart(s.first);
  auto pts = atlas.chart_points(c, s.first);
  // clamp to half the size of the face
  const double h = std::sqrt(std::abs(signed_area_2(pts[0], pts[1], pts[2])));
  if(!std::isfinite(step.norm())) return 0;
  if(step.norm() > 0.5 * h) step *= 0.5 * h / step.norm();
  double x = 0, y = 0;
  for(int k = 0; k < 3; ++k) {
    x += s.second[k] * xy_coordinate(pts[k], 0);
    y += s.second[k] * xy_coordinate(pts[k], 1);
  }
  x += step(0);
  y += step(1);
  auto f = s.first;
  for(int walk = 0; walk < 8; ++walk) {
    pts = atlas.chart_points(c, f);
    const double A = signed_area_2(pts[0], pts[1], pts[2]);
    std::array<double, 3> b;
    for(int k = 0; k < 3; ++k) {
      const auto& p1 = pts[(k + 1) % 3];
      const auto& p2 = pts[(k + 2) % 3];
      b[k] = 0.5 * ((xy_coordinate(p1, 0) - x) * (xy_coordinate(p2, 1) - y) - (xy_coordinate(p1, 1) - y) * (xy_coordinate(p2, 0) - x)) / A;
    }
    const int k = int(std::min_element(b.begin(), b.end()) - b.begin());
    if(b[k] >= 0) {
      s = {f, b};
      return step.norm();
    }
    // the edge opposite corner k is the halfedge leaving corner k+1
    auto hk = halfedge(f, tm);
    for(int m = 0; m < (k + 1) % 3; ++m) hk = next(hk, tm);
    const auto g = face(opposite(hk, tm), tm);
    bool can_cross = g != boost::graph_traits<typename Spline::Mesh>::null_face() && spline.domain_triangle(g) >= 0 &&
                     allowed[std::size_t(spline.domain_triangle(g))];
    if(can_cross) {
      const auto& cf = atlas.charts_of_face(g);
      can_cross = std::find(cf.begin(), cf.end(), c) != cf.end();
    }
    if(!can_cross || walk == 7) {
      // stay in f: clamp onto it
      double sum = 0;
      for(double& t : b) sum += (t = (std::max)(0.0, t));
      for(double& t : b) t /= sum;
      s = {f, b};
      return step.norm();
    }
    f = g;
  }
  return step.norm();
}
} // namespace internal

/// \ingroup PkgManifoldSplinesRef
/// Fits the control points of `spline` (a `Triangular_bspline_3` of dimension \f$d\f$) to the data
/// `P` (one row per sample, \f$d\f$ columns) at the parameters `samples`:
/// \f[ \min_C\ \frac1N \sum_i |F(u_i) - p_i|^2 + \hat\lambda\, A \int_M \|\mathrm{Hess}\,F\|^2 dA
///     \quad\Longrightarrow\quad (B^TB + \hat\lambda N A\, K)\, C = B^T P, \f]
/// with `K` from `thin_plate_matrix()`, \f$A\f$ = `options.surface_area` and \f$\hat\lambda\f$ =
/// `options.fairness`. Both terms scale like a squared length, so \f$\hat\lambda\f$ is independent of
/// the size of the model and of the number of samples. A small Tikhonov term (`options.tikhonov` of the
/// mean diagonal of \f$B^TB\f$) towards the current control points keeps control points that neither data nor
/// fairness see determined. One sparse Cholesky factorization per solve, all columns at once.
///
/// For surfaces (\f$d = 3\f$) the parameters are then corrected by Gauss-Newton
/// (`options.parameter_corrections` rounds, fewer when the RMS error decreases by less than
/// `options.minimum_rms_decrease`): every parameter moves (at most half its face's size) towards the
/// foot point of its data point, walking across the domain triangles flagged in `allowed`, and the
/// fit is redone.
/// \throws Invalid_input for mismatched sizes or a negative fairness, Numerical_failure if the
///         normal equations cannot be factored
template <class Spline>
Least_squares_report fit_spline_least_squares(Spline& spline,
                                              std::vector<Surface_parameter<typename Spline::face_descriptor>>& samples,
                                              const Eigen::MatrixXd& P, const Eigen::SparseMatrix<double>& K,
                                              const std::vector<char>& allowed,
                                              const Least_squares_options& options = Least_squares_options())
{
  constexpr int d = Spline::dimension;
  if(P.rows() != Eigen::Index(samples.size()) || P.cols() != d)
    throw Invalid_input("fit_spline_least_squares: " + std::to_string(P.rows()) + "x" + std::to_string(P.cols()) +
                        " data for " + std::to_string(samples.size()) + " samples of dimension " + std::to_string(d));
  if(!(options.fairness >= 0)) throw Invalid_input("fit_spline_least_squares: the fairness weight must be >= 0");
  if(samples.empty()) throw Invalid_input("fit_spline_least_squares: no samples");
  if(!options.weights.empty() && options.weights.size() != samples.size())
    throw Invalid_input("fit_spline_least_squares: " + std::to_string(options.weights.size()) + " weights for " +
                        std::to_string(samples.size()) + " samples");
  Eigen::VectorXd w = Eigen::VectorXd::Ones(Eigen::Index(samples.size()));
  for(std::size_t i = 0; i < options.weights.size(); ++i) {
    if(!(options.weights[i] >= 0) || !std::isfinite(options.weights[i]))
      throw Invalid_input("fit_spline_least_squares: weight " + std::to_string(i) + " is negative or not finite");
    w(Eigen::Index(i)) = options.weights[i];
  }
  const Eigen::Index n = Eigen::Index(spline.number_of_control_points());
  Least_squares_report r;
  Eigen::MatrixXd C(n, d);
  {
    const Eigen::RowVectorXd mean = P.colwise().mean();
    const auto& cps = spline.control_points();
    bool any = false;
    for(const auto& c : cps) any = any || c.norm() > 0;
    for(Eigen::Index i = 0; i < n; ++i) C.row(i) = any ? Eigen::RowVectorXd(cps[std::size_t(i)].transpose()) : mean;
  }
  double previous_rms = std::numeric_limits<double>::infinity();
  double shift_sum = 0;
  std::size_t shifts = 0;
  for(int round = 0;; ++round) {
    const bool derivatives = d == 3 && round < options.parameter_corrections;
    const Evaluation_stencils st(spline, samples, derivatives);
    const Evaluation_stencils::Matrix& B = st.values();
    r.weights_per_sample = st.weights_per_sample();
    const Eigen::SparseMatrix<double> BtW = Eigen::SparseMatrix<double>(B.transpose()) * w.asDiagonal();
    Eigen::SparseMatrix<double> M = BtW * B;
    // the Tikhonov weight is relative to the data term only: relative to the whole matrix, a large
    // fairness weight would make it large enough to bias the data fit (an affine function, which
    // has no bending energy, would no longer be reproduced)
    double mean_diag = 0;
    for(Eigen::Index i = 0; i < n; ++i) mean_diag += M.coeff(i, i);
    mean_diag /= double((std::max)(Eigen::Index(1), n));
    const double lambda = options.fairness * w.sum() * options.surface_area;
    if(lambda > 0) M += lambda * K;
    const double mu = options.tikhonov * (mean_diag > 0 ? mean_diag : 1.0);
    Eigen::SparseMatrix<double> I(n, n);
    I.setIdentity();
    M += mu * I;
    const Eigen::MatrixXd rhs = BtW * P + mu * C;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(M);
    if(solver.info() != Eigen::Success)
      throw Numerical_failure("fit_spline_least_squares: the normal equations could not be factored");
    C = solver.solve(rhs);
    // Iterative refinement with the same factorization: with a large fairness weight the data term
    // is a tiny perturbation of a matrix whose null space (the affine functions) it alone fixes, and
    // one solve loses most of the digits there (measured on a planar disk at fairness 1: max error
    // 3.4e-2 of the diagonal with one solve and the pull scaled by the whole matrix, 2.1e-6 now).
    for(int refine = 0; refine < options.refinement_steps && C.allFinite(); ++refine) {
      const Eigen::MatrixXd res = rhs - M * C;
      const double before = res.norm();
      if(!(before > 1e-15 * rhs.norm())) break;
      const Eigen::MatrixXd dC = solver.solve(res);
      if(!dC.allFinite() || !((rhs - M * (C + dC)).norm() < before)) break;
      C += dC;
    }
    if(!C.allFinite()) throw Numerical_failure("fit_spline_least_squares: the solve produced non-finite control points");
    std::vector<typename Spline::Value> cps(static_cast<std::size_t>(n));
    for(Eigen::Index i = 0; i < n; ++i) cps[std::size_t(i)] = C.row(i).transpose();
    spline.set_control_points(cps);
    const Eigen::MatrixXd E = B * C - P;
    double sq = 0, mx = 0;
    r.errors.resize(std::size_t(E.rows()));
    for(Eigen::Index i = 0; i < E.rows(); ++i) {
      const double e = E.row(i).squaredNorm();
      r.errors[std::size_t(i)] = std::sqrt(e);
      sq += e;
      mx = (std::max)(mx, e);
    }
    r.rms_error = std::sqrt(sq / double(E.rows()));
    r.max_error = std::sqrt(mx);
    r.rms_history.push_back(r.rms_error);
    if(!derivatives || previous_rms - r.rms_error < options.minimum_rms_decrease * previous_rms) break;
    previous_rms = r.rms_error;
    // Gauss-Newton on every parameter
    const Eigen::MatrixXd V = B * C, Du = st.dx() * C, Dv = st.dy() * C;
    for(std::size_t i = 0; i < samples.size(); ++i) {
      const Eigen::Index k = Eigen::Index(i);
      shift_sum += internal::correct_parameter(spline, allowed, samples[i], Eigen::Vector3d(V.row(k).transpose()),
                                               Eigen::Vector3d(Du.row(k).transpose()), Eigen::Vector3d(Dv.row(k).transpose()),
                                               Eigen::Vector3d(P.row(k).transpose()));
      ++shifts;
    }
    ++r.parameter_corrections;
  }
  r.mean_parameter_shift = shifts ? shift_sum / double(shifts) : 0.0;
  return r;
}

} // namespace Manifold_splines
} // namespace CGAL

#endif
