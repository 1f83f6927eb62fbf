// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_SPLINE_DOMAIN_H
#define CGAL_MANIFOLD_SPLINES_SPLINE_DOMAIN_H

/// \file Spline_domain.h
/// The spline domain of a mesh (a coarse copy of the same topology, by simplification) and the
/// control points of a surface spline fitted to the domain's own geometry.

#include <CGAL/Manifold_splines/Coordinate_normalization.h>
#include <CGAL/Manifold_splines/Evaluation_stencils.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Tessellation.h>

#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <Eigen/SparseCholesky>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

// Replaces every vertex position `p` of `tm` by `f(p)` (coordinates as `std::array<double, 3>`).
template <class Point_3, class F>
void map_points(CGAL::Surface_mesh<Point_3>& tm, const F& f)
{
  for(auto v : vertices(tm)) {
    const std::array<double, 3> q = f(coordinates_of(tm.point(v)));
    tm.point(v) = Point_3(q[0], q[1], q[2]);
  }
}

} // namespace internal

/// \ingroup PkgManifoldSplinesRef
/// A spline domain for `input`: a copy simplified by topology-preserving edge collapses (CGAL's
/// `Surface_mesh_simplification`, Lindstrom-Turk cost and placement) down to about `target_faces`
/// faces, with contiguous indices. A `target_faces` of 0, or one not below the input's face count,
/// keeps the input as it is. The simplification runs in the unit box (`Coordinate_normalization`):
/// the Lindstrom-Turk cost is of degree 4 in the coordinates and would overflow or underflow
/// otherwise; the result is mapped back to the input's coordinates.
/// \throws Invalid_input for a coordinate above `max_coordinate_magnitude`
template <class Point_3>
void make_spline_domain(const CGAL::Surface_mesh<Point_3>& input, std::size_t target_faces,
                        CGAL::Surface_mesh<Point_3>& domain)
{
  domain = input;
  if(target_faces == 0 || target_faces >= num_faces(domain)) {
    domain.collect_garbage();
    return;
  }
  if(target_faces < 4) throw Invalid_input("make_spline_domain: at least 4 faces are needed, " +
                                           std::to_string(target_faces) + " requested");
  domain.collect_garbage();
  require_coordinates_within_limit(domain.points(), "make_spline_domain");
  const Coordinate_normalization unit = coordinate_normalization(domain.points());
  internal::map_points(domain, [&](const std::array<double, 3>& p) { return unit.to_unit(p); });
  // a closed triangle mesh has E = 3F/2 edges
  namespace SMS = CGAL::Surface_mesh_simplification;
  SMS::Count_stop_predicate<CGAL::Surface_mesh<Point_3>> stop(target_faces * 3 / 2);
  SMS::edge_collapse(domain, stop);
  domain.collect_garbage();
  internal::map_points(domain, [&](const std::array<double, 3>& p) { return unit.from_unit(p); });
}

/// \ingroup PkgManifoldSplinesRef
/// What `fit_control_points_to_domain()` measured.
struct Domain_fit_report
{
  std::size_t samples = 0;            ///< lattice samples on the domain triangles
  std::size_t complete_samples = 0;   ///< samples where the basis is complete (used by the fit)
  double rms_error = 0;               ///< RMS distance spline - domain at the complete samples
  double max_error = 0;               ///< max distance at the complete samples
  /// max distance at the other samples, next to the surface boundary and the singular
  /// neighbourhoods, where the basis functions do not sum to one (the user manual): there the
  /// spline is extrapolated from the fitted control points; hole filling replaces it
  double incomplete_max_error = 0;
  double weights_per_sample = 0;      ///< stencil weights per sample
};

/// \ingroup PkgManifoldSplinesRef
/// Control points of a surface spline (`Triangular_bspline_3`, `Dimension == 3`) that best fit
/// the piecewise-linear domain itself in least squares, at the lattice samples of `density`
/// subdivisions per domain edge where the basis is complete (the basis functions sum to one within
/// 1e-9): \f$\min \|B C - P\|^2 + \lambda \|C - \bar C\|^2\f$, with \f$\lambda\f$ = `regularization`
/// times the mean diagonal of \f$B^T B\f$ and \f$\bar C\f$ the centroid of the domain (this keeps
/// the control points that no complete sample sees, around the singular holes, finite and near the
/// surface). Samples with an incomplete basis are left out: fitting them would pull the control
/// points they share with the rest. The fit to dense scan data with fairness is the subject of the
/// fitting layer.
template <class Spline>
Domain_fit_report fit_control_points_to_domain(Spline& spline, int density = 4, double regularization = 1e-8)
{
  const auto& tm = spline.mesh();
  const Tessellation_samples ts = manifold_tessellation_samples(spline, density);
  std::vector<std::pair<typename Spline::face_descriptor, std::array<double, 3>>> samples;
  Eigen::MatrixXd P(Eigen::Index(ts.samples.size()), 3);
  Eigen::Index row = 0;
  for(const auto& s : ts.samples) {
    const auto f = spline.triangle_face(s.first);
    samples.push_back({f, s.second});
    auto h = halfedge(f, tm);
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for(int m = 0; m < 3; ++m, h = next(h, tm)) {
      const auto& q = get(CGAL::vertex_point, tm, source(h, tm));
      p += s.second[m] * Eigen::Vector3d(CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z()));
    }
    P.row(row++) = p.transpose();
  }
  const Evaluation_stencils st(spline, samples);
  const Evaluation_stencils::Matrix& B_all = st.values();
  // keep the rows whose weights sum to one
  std::vector<Eigen::Index> complete;
  for(Eigen::Index i = 0; i < B_all.rows(); ++i) {
    double sum = 0;
    for(Evaluation_stencils::Matrix::InnerIterator it(B_all, i); it; ++it) sum += it.value();
    if(std::abs(sum - 1) <= 1e-9) complete.push_back(i);
  }
  if(complete.empty()) throw Numerical_failure("fit_control_points_to_domain: no sample has a complete basis");
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::MatrixXd Pc(Eigen::Index(complete.size()), 3);
  for(std::size_t k = 0; k < complete.size(); ++k) {
    for(Evaluation_stencils::Matrix::InnerIterator it(B_all, complete[k]); it; ++it)
      trip.emplace_back(Eigen::Index(k), it.col(), it.value());
    Pc.row(Eigen::Index(k)) = P.row(complete[k]);
  }
  Eigen::SparseMatrix<double> B(Eigen::Index(complete.size()), B_all.cols());
  B.setFromTriplets(trip.begin(), trip.end());
  Eigen::SparseMatrix<double> A = B.transpose() * B;
  double mean_diag = 0;
  for(Eigen::Index i = 0; i < A.rows(); ++i) mean_diag += A.coeff(i, i);
  mean_diag /= double((std::max)(Eigen::Index(1), A.rows()));
  const double lambda = regularization * mean_diag;
  Eigen::SparseMatrix<double> I(A.rows(), A.cols());
  I.setIdentity();
  A += lambda * I;
  const Eigen::RowVector3d centroid = P.colwise().mean();
  Eigen::MatrixXd rhs = B.transpose() * Pc;
  rhs.rowwise() += lambda * centroid;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if(solver.info() != Eigen::Success)
    throw Numerical_failure("fit_control_points_to_domain: the normal equations could not be factored");
  const Eigen::MatrixXd C = solver.solve(rhs);
  std::vector<typename Spline::Value> cps(std::size_t(C.rows()));
  for(Eigen::Index i = 0; i < C.rows(); ++i) cps[std::size_t(i)] = C.row(i).transpose();
  spline.set_control_points(cps);
  const Eigen::MatrixXd E = st.apply(C) - P;
  Domain_fit_report r;
  r.samples = samples.size();
  r.complete_samples = complete.size();
  r.weights_per_sample = st.weights_per_sample();
  std::vector<char> is_complete(samples.size(), 0);
  for(Eigen::Index i : complete) is_complete[std::size_t(i)] = 1;
  double sq = 0;
  for(Eigen::Index i = 0; i < E.rows(); ++i) {
    const double e = E.row(i).norm();
    if(is_complete[std::size_t(i)]) {
      sq += e * e;
      r.max_error = (std::max)(r.max_error, e);
    } else
      r.incomplete_max_error = (std::max)(r.incomplete_max_error, e);
  }
  r.rms_error = std::sqrt(sq / double(complete.size()));
  return r;
}

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_SPLINE_DOMAIN_H
