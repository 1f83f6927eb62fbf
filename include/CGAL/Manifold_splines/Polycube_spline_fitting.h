// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_POLYCUBE_SPLINE_FITTING_H
#define CGAL_MANIFOLD_SPLINES_POLYCUBE_SPLINE_FITTING_H

/// \file Polycube_spline_fitting.h
/// `fit_polycube_spline()`: a triangle mesh M and a polycube map f: M → P in, a
/// `Polycube_spline_3` out. M's vertices and face centroids are samples at their images on P; the
/// whole surface, spline and corner patches, is one least-squares problem with thin-plate fairness;
/// the spline is refined hierarchically (the squares with the largest errors get the functions of
/// the next finer knot level) while the error exceeds the tolerance and the budget allows; the
/// result is tessellated and measured both ways (input to surface and surface to input), with its
/// folds and its smoothness across every boundary of the corner disks.

#include <CGAL/Manifold_splines/Coordinate_normalization.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Polycube_spline.h>
#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>
#include <CGAL/Manifold_splines/internal/Surface_distance.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/properties.h>
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesPolycube
/// Options of `fit_polycube_spline()`.
struct Polycube_spline_fit_options
{
  /// the largest error allowed, both ways, relative to the input's bounding-box diagonal
  double tolerance = 5e-3;
  /// the budget: spline control points plus corner-patch coefficients
  std::size_t max_control_points = 6000;
  /// knot intervals per lattice unit of P at the start (≥ 4); halved while the error is too large
  int initial_subdivisions = 4;
  /// weight of the thin-plate energy against the data (scaled by data count over quadrature points)
  double fairness = 1e-2;
  /// total degree of the corner polynomials G
  int corner_degree = 4;
  /// weight of G's thin-plate energy on the disk |ζ| < 1, per sample in the disk
  double corner_smoothing = 1e-4;
  /// weight of ∫ |G − S|² over the blend rings of the corner disks, relative to the data (scaled like
  /// the fairness): where G and S part, the step β folds the blend F = β G + (1 − β) S
  double corner_agreement = 1;
  /// tessellation vertices per knot interval of the finest level (at most 32 per lattice unit)
  int tessellation_density = 2;
  /// the centroid of every face is a sample too (with the vertices), so that between the vertices
  /// of a coarse input the surface follows its faces
  bool face_samples = true;
  /// hierarchical refinement rounds at most
  int max_refinements = 6;
};

/// \ingroup PkgManifoldSplinesPolycube
/// What `fit_polycube_spline()` measured. Errors are relative to the input's bounding-box diagonal.
struct Polycube_spline_fit_report
{
  double diagonal = 0;                      ///< of the input's bounding box, in its units
  double rms_error = 0;                     ///< RMS distance of M's vertices to the tessellated surface
  double input_to_surface_max_error = 0;    ///< M's vertices to the tessellated surface
  double surface_to_input_max_error = 0;    ///< the tessellation's vertices to M
  double max_error = 0;                     ///< the larger of the two directions
  bool tolerance_met = false;               ///< `max_error` ≤ the tolerance
  std::size_t control_points = 0;           ///< spline control points + corner coefficients
  std::size_t spline_control_points = 0;    ///< control points of the point-based spline
  std::size_t corner_coefficients = 0;      ///< coefficients of the corner patches G
  std::size_t dropped_functions = 0;        ///< knots with no function (next to corners)
  int corner_patches = 0;                   ///< corner patches (extraordinary corners of P)
  int subdivisions = 0;                     ///< knot intervals per lattice unit
  /// tessellation triangles anywhere on the surface whose normal is opposite to a neighbour's or to
  /// the input's closest face (the test of `Fit_surface_quality`, applied to every triangle)
  std::size_t fold_triangles = 0;
  std::size_t corner_fold_triangles = 0;    ///< those of `fold_triangles` with a vertex in a corner disk
  /// the largest normal angle (degrees) and position gap (relative) across the boundaries of the
  /// corner disks: the square edges through a corner, the core circle and the outer circle
  double hole_normal_deviation_max_deg = 0;
  double hole_position_gap_max = 0;         ///< the largest position gap across those boundaries (relative)
  std::vector<std::pair<std::size_t, double>> error_history;  ///< (control points, max error) per level
  std::map<std::string, double> timings_s;  ///< seconds per stage (`parameters`, `least squares`, `tessellation`, …)
};

/// \ingroup PkgManifoldSplinesPolycube
/// The fitted surface's tessellation: welded (watertight, of M's genus), in the input's coordinates.
struct Polycube_spline_tessellation
{
  std::vector<std::array<double, 3>> points;           ///< the vertices
  std::vector<std::array<std::uint32_t, 3>> triangles; ///< the triangles, as indices into `points`
  std::vector<std::int32_t> region;   ///< per point: the corner patch whose disk holds it, or −1
  std::vector<double> error;          ///< per point: distance to M, relative to the diagonal
};

/// \ingroup PkgManifoldSplinesPolycube
/// The result of `fit_polycube_spline()`: the spline (in the input's coordinates), the report and
/// the tessellation.
struct Polycube_spline_fit
{
  std::shared_ptr<Polycube_spline_3> spline;  ///< the fitted spline
  Polycube_spline_fit_report report;          ///< what the fit measured
  Polycube_spline_tessellation tessellation;  ///< the tessellation of the fitted surface
};

namespace internal {

struct Polycube_sample
{
  int square = -1;
  double a = 0, b = 0;
};

// (a, b) of the point at (x, y) from corner c of a square, along its two edges counterclockwise
inline std::array<double, 2> corner_local(int c, double x, double y)
{
  const auto r = quarter_turn<double>(c, {x, y});
  return {r[0] + (c == 1 || c == 2 ? 1. : 0.), r[1] + (c >= 2 ? 1. : 0.)};
}

// The thin-plate energy ∫_{|ζ|<1} G_ss² + 2 G_st² + G_tt² of G's monomials, as a Gram matrix.
inline Eigen::MatrixXd corner_thin_plate(int degree)
{
  const Eigen::Index nb = Eigen::Index(Polycube_spline_3::corner_polynomial_size(degree));
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(nb, nb);
  auto mono = [](double s0, double t0, int a, int b) { return (a < 0 || b < 0) ? 0.0 : std::pow(s0, a) * std::pow(t0, b); };
  for(int ir = 0; ir < 8; ++ir)
    for(int ia = 0; ia < 32; ++ia) {
      const double r = (ir + 0.5) / 8, phi = 2 * 3.14159265358979323846 * (ia + 0.5) / 32;
      const double s0 = r * std::cos(phi), t0 = r * std::sin(phi), dA = r / (8.0 * 32.0);
      Eigen::VectorXd hss(nb), hst(nb), htt(nb);
      Eigen::Index col = 0;
      for(int d = 0; d <= degree; ++d)
        for(int j = 0; j <= d; ++j, ++col) {
          const int i = d - j;
          hss(col) = i * (i - 1) * mono(s0, t0, i - 2, j);
          hst(col) = i * j * mono(s0, t0, i - 1, j - 1);
          htt(col) = j * (j - 1) * mono(s0, t0, i, j - 2);
        }
      T += dA * (hss * hss.transpose() + 2 * hst * hst.transpose() + htt * htt.transpose());
    }
  return T;
}

// The unknowns F depends on at (s, a, b), with their weights: the spline's control points (weight
// (1 − β) R_i) and the coefficients of the corner polynomial (weight β ζ^(i, j)), numbered after the
// control points, `nb` per corner patch.
inline void surface_terms(const Polycube_spline_3& S, int s, double a, double b, std::size_t nb,
                          std::vector<std::pair<Eigen::Index, double>>& out)
{
  thread_local std::vector<Polycube_spline_3::Basis_term> terms;
  out.clear();
  const auto cc = S.cone_coordinates(s, a, b);
  double beta = 0;
  if(cc.patch >= 0) beta = Polycube_spline_3::blend(cc.rho, S.corner_patches()[cc.patch].core_ratio).first;
  if(beta < 1 && S.basis(s, a, b, terms) > 0)
    for(const auto& t : terms) out.push_back({Eigen::Index(t.index), (1 - beta) * t.value});
  if(beta > 0) {
    const Eigen::Index base = Eigen::Index(S.number_of_control_points() + std::size_t(cc.patch) * nb);
    Eigen::Index col = 0;
    const int degree = S.corner_patches()[cc.patch].degree;
    for(int d = 0; d <= degree; ++d)
      for(int j = 0; j <= d; ++j)
        out.push_back({base + col++, beta * std::pow(cc.zeta.real(), d - j) * std::pow(cc.zeta.imag(), j)});
  }
}

// The rows of a sparse least-squares problem with three right-hand sides.
struct Least_squares_rows
{
  std::vector<Eigen::Triplet<double>> entries;
  std::vector<std::array<double, 3>> rhs;
  int rows = 0;

  void add(const std::vector<std::pair<Eigen::Index, double>>& terms, double w, const std::array<double, 3>& y)
  {
    for(const auto& [c, v] : terms) entries.emplace_back(rows, c, w * v);
    rhs.push_back({w * y[0], w * y[1], w * y[2]});
    ++rows;
  }
};

// The thin plate |F_aa|² + 2|F_ab|² + |F_bb|² at (s, a, b) as three rows of weight w (in knot-interval
// units through d2): analytic on S outside the corner disks, second differences of F (step h, inside
// the square) in the blend rings; nothing in the cores, where G's thin plate in ζ stands instead.
inline void add_thin_plate_rows(const Polycube_spline_3& S, int s, double a, double b, double h, double w, double d2,
                                std::size_t nb, Least_squares_rows& L)
{
  thread_local std::vector<Polycube_spline_3::Basis_term> terms;
  thread_local std::vector<std::pair<Eigen::Index, double>> stencil[9], row[3];
  const auto cc = S.cone_coordinates(s, a, b);
  const double beta = cc.patch < 0 ? 0 : Polycube_spline_3::blend(cc.rho, S.corner_patches()[cc.patch].core_ratio).first;
  if(beta >= 1) return;
  for(auto& r : row) r.clear();
  if(beta == 0) {
    if(S.basis(s, a, b, terms) <= 0) return;
    for(const auto& t : terms) {
      row[0].push_back({t.index, t.d_aa});
      row[1].push_back({t.index, std::sqrt(2.) * t.d_ab});
      row[2].push_back({t.index, t.d_bb});
    }
  } else {
    if(a - h < 0 || a + h > 1 || b - h < 0 || b + h > 1) return;
    for(int k = 0; k < 9; ++k) surface_terms(S, s, a + (k % 3 - 1) * h, b + (k / 3 - 1) * h, nb, stencil[k]);
    const double e = 1 / (h * h), c2[3] = {1, -2, 1};  // F_aa: k = 3, 4, 5; F_bb: k = 1, 4, 7
    for(int q = 0; q < 3; ++q) {
      for(const auto& [c, v] : stencil[3 + q]) row[0].push_back({c, e * c2[q] * v});
      for(const auto& [c, v] : stencil[1 + 3 * q]) row[2].push_back({c, e * c2[q] * v});
    }
    const int ab[4] = {8, 6, 2, 0};  // F_ab from the four diagonal neighbours
    const double cab[4] = {0.25, -0.25, -0.25, 0.25};
    for(int q = 0; q < 4; ++q)
      for(const auto& [c, v] : stencil[ab[q]]) row[1].push_back({c, e * std::sqrt(2.) * cab[q] * v});
  }
  for(auto& r : row) L.add(r, w * d2, {0, 0, 0});
}

// G − S at (s, a, b) in a blend ring: +ζ^(i, j) on the patch's coefficients, −R_i on the control points.
inline bool agreement_terms(const Polycube_spline_3& S, int s, double a, double b, std::size_t nb,
                            std::vector<std::pair<Eigen::Index, double>>& out)
{
  thread_local std::vector<Polycube_spline_3::Basis_term> terms;
  out.clear();
  const auto cc = S.cone_coordinates(s, a, b);
  if(cc.patch < 0 || cc.rho <= S.corner_patches()[cc.patch].core_ratio || S.basis(s, a, b, terms) <= 0) return false;
  for(const auto& t : terms) out.push_back({Eigen::Index(t.index), -t.value});
  const Eigen::Index base = Eigen::Index(S.number_of_control_points() + std::size_t(cc.patch) * nb);
  Eigen::Index col = 0;
  const int degree = S.corner_patches()[cc.patch].degree;
  for(int d = 0; d <= degree; ++d)
    for(int j = 0; j <= d; ++j) out.push_back({base + col++, std::pow(cc.zeta.real(), d - j) * std::pow(cc.zeta.imag(), j)});
  return true;
}

// ∫ |G − S|² over every blend ring, at 8 × 8 points of the R × R corner of each square around the
// corner, weighted by area (`scale` per unit area of P, like the thin plate).
inline void add_agreement_rows(const Polycube_spline_3& S, std::size_t nb, double scale, Least_squares_rows& L)
{
  std::vector<std::pair<Eigen::Index, double>> terms;
  for(std::size_t p = 0; p < S.corner_patches().size(); ++p) {
    const double R = S.corner_patches()[p].radius, w = std::sqrt(scale * R * R / 64);
    for(const auto& [sq, c] : S.corner_fan(int(p)))
      for(int i = 0; i < 8; ++i)
        for(int j = 0; j < 8; ++j) {
          const auto ab = corner_local(c, (i + 0.5) / 8 * R, (j + 0.5) / 8 * R);
          if(agreement_terms(S, sq, ab[0], ab[1], nb, terms)) L.add(terms, w, {0, 0, 0});
        }
  }
}

// Solves the rows plus G's thin plate in ζ for every corner patch (weighted by the samples of its disk)
// and a tiny Tikhonov term (the functions that no sample or quadrature point reaches).
inline Eigen::MatrixXd solve_rows(const Least_squares_rows& L, Eigen::Index unknowns, std::size_t first_corner_unknown,
                                  std::size_t nb, int degree, const std::vector<double>& corner_weight)
{
  using Triplet = Eigen::Triplet<double>;
  Eigen::SparseMatrix<double> M(L.rows, unknowns);
  M.setFromTriplets(L.entries.begin(), L.entries.end());
  Eigen::MatrixXd B(L.rows, 3);
  for(int r = 0; r < L.rows; ++r) B.row(r) << L.rhs[std::size_t(r)][0], L.rhs[std::size_t(r)][1], L.rhs[std::size_t(r)][2];
  Eigen::SparseMatrix<double> N = M.transpose() * M;
  const Eigen::MatrixXd T = corner_thin_plate(degree);
  std::vector<Triplet> extra;
  for(std::size_t p = 0; p < corner_weight.size(); ++p) {
    const Eigen::Index base = Eigen::Index(first_corner_unknown + p * nb);
    for(Eigen::Index r = 0; r < T.rows(); ++r)
      for(Eigen::Index c = 0; c < T.cols(); ++c)
        if(T(r, c) != 0) extra.emplace_back(base + r, base + c, corner_weight[p] * T(r, c));
  }
  double trace = 0;
  for(Eigen::Index i = 0; i < unknowns; ++i) trace += N.coeff(i, i);
  for(Eigen::Index i = 0; i < unknowns; ++i) extra.emplace_back(i, i, 1e-10 * trace / double(std::max<Eigen::Index>(unknowns, 1)));
  Eigen::SparseMatrix<double> E(unknowns, unknowns);
  E.setFromTriplets(extra.begin(), extra.end());
  N += E;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(N);
  if(ldlt.info() != Eigen::Success) throw Numerical_failure("polycube spline fit: the normal equations are singular");
  return ldlt.solve(M.transpose() * B);
}

// One least-squares problem for the whole surface F = β G + (1 − β) S: every sample at its parameter,
// the thin plate of `add_thin_plate_rows` at 2 × 2 Gauss points of every knot cell (weighted by area,
// so that λ depends neither on the sample counts nor on the refinement), and G's thin plate in ζ.
inline void fit_surface_jointly(Polycube_spline_3& S, const std::vector<Polycube_sample>& at,
                                const std::vector<std::array<double, 3>>& x, double fairness, int degree,
                                double corner_smoothing, double corner_agreement)
{
  const auto& P = S.square_complex();
  const std::size_t nb = Polycube_spline_3::corner_polynomial_size(degree);
  for(auto& cp : S.corner_patches()) {
    cp.degree = degree;
    cp.coefficients.assign(nb, {0, 0, 0});
  }
  const std::size_t nc = S.number_of_control_points();
  Least_squares_rows L;
  std::vector<std::pair<Eigen::Index, double>> f;
  std::vector<double> corner_weight(S.corner_patches().size(), 0);
  for(std::size_t v = 0; v < at.size(); ++v) {
    surface_terms(S, at[v].square, at[v].a, at[v].b, nb, f);
    if(f.empty()) continue;
    L.add(f, 1, x[v]);
    const auto cc = S.cone_coordinates(at[v].square, at[v].a, at[v].b);
    if(cc.patch >= 0) corner_weight[std::size_t(cc.patch)] += 1;
  }
  const double g[2] = {0.5 - 0.5 / std::sqrt(3.), 0.5 + 0.5 / std::sqrt(3.)};
  const double d2 = 1.0 / (double(S.subdivisions()) * S.subdivisions());
  const double per_area = double(std::max(L.rows, 1)) / double(P.number_of_squares());  // samples per unit area of P
  const double scale = fairness * per_area;
  for(int s = 0; s < P.number_of_squares(); ++s) {
    const int m = S.finest_level(s);
    const double w = std::sqrt(scale / (4.0 * m * m));
    for(int i = 0; i < m; ++i)
      for(int j = 0; j < m; ++j)
        for(double gi : g)
          for(double gj : g) add_thin_plate_rows(S, s, (i + gi) / m, (j + gj) / m, 0.2 / m, w, d2, nb, L);
  }
  add_agreement_rows(S, nb, corner_agreement * per_area, L);
  for(double& w : corner_weight) w = corner_smoothing * std::max(1.0, w);
  const Eigen::MatrixXd X =
    solve_rows(L, Eigen::Index(nc + nb * S.corner_patches().size()), nc, nb, degree, corner_weight);
  for(std::size_t i = 0; i < nc; ++i)
    S.control_points()[i] = {X(Eigen::Index(i), 0), X(Eigen::Index(i), 1), X(Eigen::Index(i), 2)};
  for(std::size_t p = 0; p < S.corner_patches().size(); ++p)
    for(std::size_t j = 0; j < nb; ++j) {
      const Eigen::Index r = Eigen::Index(nc + p * nb + j);
      S.corner_patches()[p].coefficients[j] = {X(r, 0), X(r, 1), X(r, 2)};
    }
}

inline double normal_angle_deg(const std::array<double, 3>& u, const std::array<double, 3>& v)
{
  const double d = std::clamp(u[0] * v[0] + u[1] * v[1] + u[2] * v[2], -1.0, 1.0);
  return std::acos(d) * 180.0 / 3.14159265358979323846;
}

// The squares to refine: those holding a datum (outside the corner cores) farther than the tolerance
// from the surface at its parameter, the worst first, as many as the remaining budget allows.
inline std::vector<int> squares_to_refine(const Polycube_spline_3& S, const std::vector<Polycube_sample>& at,
                                          const std::vector<std::array<double, 3>>& x, double diagonal, double tolerance,
                                          std::size_t budget)
{
  std::map<int, double> worst;
  for(std::size_t v = 0; v < at.size(); ++v) {
    const auto cc = S.cone_coordinates(at[v].square, at[v].a, at[v].b);
    if(cc.patch >= 0 && cc.rho <= S.corner_patches()[cc.patch].core_ratio) continue;
    const auto e = S.evaluate(at[v].square, at[v].a, at[v].b).value;
    const double d = std::sqrt((e[0] - x[v][0]) * (e[0] - x[v][0]) + (e[1] - x[v][1]) * (e[1] - x[v][1]) +
                               (e[2] - x[v][2]) * (e[2] - x[v][2])) / diagonal;
    if(d > tolerance) worst[at[v].square] = std::max(worst[at[v].square], d);
  }
  std::vector<std::pair<double, int>> order;
  for(const auto& [s, d] : worst) order.push_back({-d, s});
  std::sort(order.begin(), order.end());
  std::vector<int> marked;
  std::size_t used = 0;
  for(const auto& [d, s] : order) {
    if(used + S.refinement_size(s) > budget) continue;
    used += S.refinement_size(s);
    marked.push_back(s);
  }
  return marked;
}

// Smoothness across the boundaries of the corner disks: the square edges through the corner
// (one point seen from its two squares) and the circles ρ = ρ₁ and ρ = 1 (two points 1e-6 apart,
// the gap beyond the first-order change), 64 samples each.
inline void measure_corner_smoothness(const Polycube_spline_3& S, double diagonal, double& angle_max, double& gap_max)
{
  angle_max = gap_max = 0;
  const int m = 64;
  const double delta = 1e-6;
  for(int p = 0; p < int(S.corner_patches().size()); ++p) {
    const auto& cp = S.corner_patches()[p];
    const auto& fan = S.corner_fan(p);
    for(std::size_t i = 0; i < fan.size(); ++i) {
      const auto [s, c] = fan[i];
      const auto [r, rc] = fan[(i + 1) % fan.size()];
      for(int t = 1; t <= m; ++t) {  // the edge along s's y-axis is r's x-axis
        const double y = cp.radius * t / (m + 1);
        const auto ab = corner_local(c, 0, y), ab2 = corner_local(rc, y, 0);
        const auto e1 = S.evaluate(s, ab[0], ab[1]), e2 = S.evaluate(r, ab2[0], ab2[1]);
        double g = 0;
        for(int k = 0; k < 3; ++k) g += (e1.value[k] - e2.value[k]) * (e1.value[k] - e2.value[k]);
        gap_max = std::max(gap_max, std::sqrt(g) / diagonal);
        angle_max = std::max(angle_max, normal_angle_deg(e1.normal, e2.normal));
      }
      for(double rho : {cp.core_ratio, 1.0})
        for(int t = 0; t < m; ++t) {
          const double phi = (3.14159265358979323846 / 2) * (t + 0.5) / m;
          const double r0 = rho * cp.radius - delta, r1 = rho * cp.radius + delta;
          const auto a0 = corner_local(c, r0 * std::cos(phi), r0 * std::sin(phi));
          const auto a1 = corner_local(c, r1 * std::cos(phi), r1 * std::sin(phi));
          const auto e0 = S.evaluate(s, a0[0], a0[1]), e1 = S.evaluate(s, a1[0], a1[1]);
          double g = 0;
          for(int k = 0; k < 3; ++k) {
            const double lin = e0.d_a[k] * (a1[0] - a0[0]) + e0.d_b[k] * (a1[1] - a0[1]);
            g += (e1.value[k] - e0.value[k] - lin) * (e1.value[k] - e0.value[k] - lin);
          }
          gap_max = std::max(gap_max, std::sqrt(g) / diagonal);
          angle_max = std::max(angle_max, normal_angle_deg(e0.normal, e1.normal));
        }
    }
  }
}

// The surface sampled on every square at `m` vertices per lattice unit, welded along P's edges.
inline Polycube_spline_tessellation tessellate_polycube_spline(const Polycube_spline_3& S, int m)
{
  Polycube_spline_tessellation T;
  const auto& P = S.square_complex();
  std::map<Lattice_point_3, std::uint32_t> index;
  for(int s = 0; s < P.number_of_squares(); ++s) {
    const auto& q = P.square(s);
    std::vector<std::uint32_t> id(std::size_t((m + 1) * (m + 1)));
    for(int i = 0; i <= m; ++i)
      for(int j = 0; j <= m; ++j) {
        Lattice_point_3 key;
        for(int d = 0; d < 3; ++d) key[d] = m * q[0][d] + i * (q[1][d] - q[0][d]) + j * (q[3][d] - q[0][d]);
        const auto [it, fresh] = index.emplace(key, std::uint32_t(T.points.size()));
        if(fresh) {
          const auto e = S.evaluate(s, double(i) / m, double(j) / m);
          T.points.push_back(e.value);
          T.region.push_back(e.corner_patch);
        }
        id[std::size_t(j * (m + 1) + i)] = it->second;
      }
    for(int i = 0; i < m; ++i)
      for(int j = 0; j < m; ++j) {
        const std::uint32_t a = id[std::size_t(j * (m + 1) + i)], b = id[std::size_t(j * (m + 1) + i + 1)],
                            c = id[std::size_t((j + 1) * (m + 1) + i + 1)], d = id[std::size_t((j + 1) * (m + 1) + i)];
        T.triangles.push_back({a, b, c});
        T.triangles.push_back({a, c, d});
      }
  }
  return T;
}

// Both error directions and the folds, in the unit box of the input.
template <class TriangleMesh, class VertexPointMap>
void measure_polycube_fit(const TriangleMesh& tm, VertexPointMap vpm, const Coordinate_normalization& unit,
                          Polycube_spline_tessellation& T, Polycube_spline_fit_report& rep)
{
  const Unit_mesh input = unit_copy(tm, vpm, unit);
  Unit_tree tree(faces(input).first, faces(input).second, input);
  tree.accelerate_distance_queries();
  Unit_mesh surface;
  std::vector<Unit_mesh::Point> p;
  for(const auto& u : T.points) {  // in the unit box
    p.emplace_back(u[0], u[1], u[2]);
    surface.add_vertex(p.back());
  }
  for(const auto& t : T.triangles)
    surface.add_face(Unit_mesh::Vertex_index(t[0]), Unit_mesh::Vertex_index(t[1]), Unit_mesh::Vertex_index(t[2]));
  const double diag = rep.diagonal / unit.scale;
  T.error.resize(p.size());
  rep.surface_to_input_max_error = 0;
  for(std::size_t i = 0; i < p.size(); ++i) {
    T.error[i] = std::sqrt(tree.squared_distance(p[i])) / diag;
    rep.surface_to_input_max_error = std::max(rep.surface_to_input_max_error, T.error[i]);
  }
  Unit_tree stree(faces(surface).first, faces(surface).second, surface);
  stree.accelerate_distance_queries();
  rep.input_to_surface_max_error = 0;
  double sum = 0;
  for(auto v : vertices(input)) {
    const double d = std::sqrt(stree.squared_distance(input.point(v))) / diag;
    rep.input_to_surface_max_error = std::max(rep.input_to_surface_max_error, d);
    sum += d * d;
  }
  rep.rms_error = std::sqrt(sum / double(std::max<std::size_t>(num_vertices(input), 1)));
  rep.max_error = std::max(rep.input_to_surface_max_error, rep.surface_to_input_max_error);
  rep.corner_fold_triangles = count_fold_triangles(T.triangles, T.region, p, input, tree);
  rep.fold_triangles = count_fold_triangles(T.triangles, std::vector<std::int32_t>(T.region.size(), 0), p, input, tree);
}

// The centroid of every face of M as one more sample, at the centroid of its image (the map is
// affine on each face): between a coarse input's vertices the surface then follows its faces.
template <class TriangleMesh, class PolycubeMap>
void add_face_samples(const TriangleMesh& tm, const PolycubeMap& map, const Polycube_square_complex& P,
                      std::vector<std::array<double, 3>>& x, std::vector<Polycube_sample>& at)
{
  const auto vimap = CGAL::get_initialized_vertex_index_map(tm);
  std::vector<std::size_t> order;
  std::size_t i = 0;
  for(auto v : vertices(tm)) {
    const std::size_t k = std::size_t(get(vimap, v));
    if(order.size() <= k) order.resize(k + 1);
    order[k] = i++;
  }
  for(auto f : faces(tm)) {
    std::array<double, 3> c{0, 0, 0}, q{0, 0, 0};
    for(auto v : vertices_around_face(halfedge(f, tm), tm)) {
      const auto img = map.image(v);
      const auto& y = x[order[std::size_t(get(vimap, v))]];
      for(int d = 0; d < 3; ++d) { c[d] += y[d] / 3; q[d] += img[d] / 3; }
    }
    const auto loc = P.locate(map.label(f), q, 1e-6);
    if(!loc) continue;  // cannot happen for a bijective map; a missing sample only weakens the fit
    x.push_back(c);
    at.push_back({loc->first, loc->second[0], loc->second[1]});
  }
}

} // namespace internal

/// \ingroup PkgManifoldSplinesPolycube
/// Fits a polycube spline to the triangle mesh `tm` through the polycube map `map` of `tm`
/// (a model of `PolycubeMap`, e.g. `Polycube_map<TriangleMesh>`; used: `polycube_squares()`,
/// `label(f)`, `image(v)`): every vertex v is a sample at its image f(v) on P, every face centroid at
/// the centroid of its image. Named parameters: `vertex_point_map` of `tm` (the one the map was
/// built with).
/// \throws Invalid_input (bad options, a budget below the coarsest spline, a mesh with no extent);
///         Unsupported_configuration when P's squares do not form a closed embedded surface;
///         Numerical_failure when a vertex's image is not on P
template <class TriangleMesh, class PolycubeMap, class NamedParameters = parameters::Default_named_parameters>
Polycube_spline_fit fit_polycube_spline(const TriangleMesh& tm, const PolycubeMap& map,
                                        const Polycube_spline_fit_options& options = {},
                                        const NamedParameters& np = parameters::default_values())
{
  auto t = std::chrono::steady_clock::now();
  Polycube_spline_fit fit;
  auto lap = [&](const char* stage) {
    const auto now = std::chrono::steady_clock::now();
    fit.report.timings_s[stage] += std::chrono::duration<double>(now - t).count();
    t = now;
  };
  if(!(options.tolerance > 0)) throw Invalid_input("polycube spline fit: the tolerance must be > 0");
  if(!(options.fairness >= 0) || !(options.corner_smoothing >= 0) || !(options.corner_agreement >= 0))
    throw Invalid_input("polycube spline fit: the fairness, corner smoothing and corner agreement weights must be >= 0");
  if(options.max_refinements < 0) throw Invalid_input("polycube spline fit: max_refinements must be >= 0");
  if(options.corner_degree < 1 || options.corner_degree > 8)
    throw Invalid_input("polycube spline fit: corner degree " + std::to_string(options.corner_degree) + " is not in 1..8");
  const auto vpm = internal::vertex_point_map_of(tm, np);
  auto P = std::make_shared<internal::Polycube_square_complex>(map.polycube_squares());
  // the data: every vertex in the unit box, at its image on P
  std::vector<std::array<double, 3>> x;
  std::vector<internal::Polycube_sample> at;
  for(auto v : vertices(tm)) {
    const auto& q = get(vpm, v);
    x.push_back({double(q.x()), double(q.y()), double(q.z())});
  }
  const Coordinate_normalization unit = coordinate_normalization(x);
  std::array<double, 3> lo = x.front(), hi = x.front();
  for(auto& y : x) {
    for(int d = 0; d < 3; ++d) { lo[d] = std::min(lo[d], y[d]); hi[d] = std::max(hi[d], y[d]); }
    y = unit.to_unit(y);
  }
  fit.report.diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                  (hi[2] - lo[2]) * (hi[2] - lo[2]));
  if(!(fit.report.diagonal > 0)) throw Invalid_input("polycube spline fit: the mesh has no extent");
  const double diag_unit = fit.report.diagonal / unit.scale;
  std::size_t vi = 0;
  for(auto v : vertices(tm)) {
    std::optional<std::pair<int, std::array<double, 2>>> loc;
    for(auto h : halfedges_around_target(halfedge(v, tm), tm)) {
      if(is_border(h, tm)) continue;
      if((loc = P->locate(map.label(face(h, tm)), map.image(v), 1e-6))) break;
    }
    if(!loc) throw Numerical_failure("polycube spline fit: the image of vertex " + std::to_string(vi) + " is not on P");
    at.push_back({loc->first, loc->second[0], loc->second[1]});
    ++vi;
  }
  if(options.face_samples) add_face_samples(tm, map, *P, x, at);
  lap("parameters");
  // hierarchical refinement: while the error (both ways) is above the tolerance, the squares whose
  // data are farthest get the next finer level of functions, as long as the budget allows
  const int n0 = std::max(4, options.initial_subdivisions);
  auto spline = std::make_shared<Polycube_spline_3>(P, n0);
  const std::size_t corner = spline->corner_patches().size() * Polycube_spline_3::corner_polynomial_size(options.corner_degree);
  if(spline->number_of_control_points() + corner > options.max_control_points)
    throw Invalid_input("polycube spline fit: the coarsest spline (" + std::to_string(n0) +
                        " knot intervals per lattice unit) has " + std::to_string(spline->number_of_control_points() + corner) +
                        " control points, above the budget of " + std::to_string(options.max_control_points) +
                        "; raise the budget or map onto a coarser polycube");
  fit.spline = spline;
  fit.report.subdivisions = n0;
  for(int round = 0;; ++round) {
    internal::fit_surface_jointly(*spline, at, x, options.fairness, options.corner_degree, options.corner_smoothing,
                                  options.corner_agreement);
    lap("least squares");
    int finest = n0;
    for(int s = 0; s < P->number_of_squares(); ++s) finest = std::max(finest, spline->finest_level(s));
    fit.report.spline_control_points = spline->number_of_control_points();
    fit.report.corner_coefficients = corner;
    fit.report.control_points = spline->number_of_control_points() + corner;
    fit.tessellation = internal::tessellate_polycube_spline(*spline, std::min(32, std::max(2, options.tessellation_density) * finest));
    lap("tessellation");
    internal::measure_polycube_fit(tm, vpm, unit, fit.tessellation, fit.report);
    fit.report.error_history.push_back({fit.report.control_points, fit.report.max_error});
    lap("measures");
    if(fit.report.max_error <= options.tolerance || round >= options.max_refinements) break;
    const std::vector<int> marked = internal::squares_to_refine(*spline, at, x, diag_unit, options.tolerance,
                                                                options.max_control_points - fit.report.control_points);
    if(marked.empty()) break;
    spline->refine(marked);
    lap("refinement");
  }
  Polycube_spline_3& S = *fit.spline;
  // back to the input's coordinates: G's constant term moves, the others scale
  for(auto& c : S.control_points()) c = unit.from_unit(c);
  for(auto& cp : S.corner_patches()) {
    for(std::size_t i = 1; i < cp.coefficients.size(); ++i)
      for(double& c : cp.coefficients[i]) c *= unit.scale;
    if(!cp.coefficients.empty()) cp.coefficients[0] = unit.from_unit(cp.coefficients[0]);
  }
  for(auto& p : fit.tessellation.points) p = unit.from_unit(p);
  fit.report.corner_patches = int(S.corner_patches().size());
  fit.report.dropped_functions = S.number_of_dropped_functions();
  internal::measure_corner_smoothness(S, fit.report.diagonal, fit.report.hole_normal_deviation_max_deg,
                                      fit.report.hole_position_gap_max);
  fit.report.tolerance_met = fit.report.max_error <= options.tolerance;
  lap("measures");
  return fit;
}

/// \ingroup PkgManifoldSplinesPolycube
/// The surface `spline` (fitted through `map`, a model of `PolycubeMap` of `tm`) at the point of face
/// `f` of `tm` with barycentric coordinates `barycentric` (with respect to the sources of the
/// halfedges of `f` from `halfedge(f, tm)`): the same barycentric combination of the corners' images,
/// which lie on one face of P, then `Polycube_spline_3::evaluate()` there. A point on an edge of P
/// gives the same value from the faces of either side (to round-off).
/// \throws Invalid_input when the coordinates are not finite, non-negative and of sum 1 (to 1e-9);
///         Numerical_failure when the image is not on P (not for the map the spline was fitted with);
///         Out_of_domain at an extraordinary corner with no patch
template <class TriangleMesh, class PolycubeMap>
Polycube_spline_3::Evaluation
evaluate_polycube_spline(const Polycube_spline_3& spline, const TriangleMesh& tm, const PolycubeMap& map,
                         typename boost::graph_traits<TriangleMesh>::face_descriptor f,
                         const std::array<double, 3>& barycentric)
{
  double sum = 0;
  for(double b : barycentric) {
    if(!(b >= 0 && b <= 1)) throw Invalid_input("evaluate_polycube_spline: barycentric coordinate " + std::to_string(b) + " is not in [0, 1]");
    sum += b;
  }
  if(std::abs(sum - 1) > 1e-9) throw Invalid_input("evaluate_polycube_spline: barycentric coordinates of sum " + std::to_string(sum));
  std::array<double, 3> q{0, 0, 0};
  int k = 0;
  for(auto v : vertices_around_face(halfedge(f, tm), tm)) {
    const auto img = map.image(v);
    for(int d = 0; d < 3; ++d) q[d] += barycentric[k] * double(img[d]);
    ++k;
  }
  const auto at = spline.square_complex().locate(map.label(f), q, 1e-9);
  if(!at) throw Numerical_failure("evaluate_polycube_spline: the image of the point is not on the spline's polycube");
  return spline.evaluate(at->first, at->second[0], at->second[1]);
}

namespace internal {

// The labeling does not depend on the lattice, and it is most of the time of an automatic map: the
// coarser lattices reuse the labels of the first automatic map in the input's axes, for maps and
// options that expose them (`labels()`, `report().route`, `report().labeling_frame`; `labels`).
template <class Map, class Options, class = void>
struct Has_reusable_labels : std::false_type {};
template <class Map, class Options>
struct Has_reusable_labels<Map, Options,
                           std::void_t<decltype(std::declval<const Map&>().labels()),
                                       decltype(std::declval<const Map&>().report().route),
                                       decltype(std::declval<const Map&>().report().labeling_frame),
                                       decltype(std::declval<Options&>().labels)>> : std::true_type {};

template <class Map, class Options>
std::vector<int> reusable_labels(const Map& map, const Options& options)
{
  if constexpr(Has_reusable_labels<Map, Options>::value) {
    if(options.labels.empty() && map.report().route == "automatic" && map.report().labeling_frame == 0)
      return std::vector<int>(map.labels().begin(), map.labels().end());
  }
  (void)map;
  (void)options;
  return {};
}

// The map with the given labels (called only for maps whose labels are reusable).
template <class Map, class TriangleMesh, class Options>
std::unique_ptr<Map> map_with_labels(const TriangleMesh& tm, Options options, const std::vector<int>& labels)
{
  if constexpr(Has_reusable_labels<Map, Options>::value) options.labels = labels;
  return std::make_unique<Map>(tm, options);
}

} // namespace internal

/// \ingroup PkgManifoldSplinesPolycube
/// The size of the spline `fit_polycube_spline()` starts from on the polycube of `map` (a model of
/// `PolycubeMap`): the functions at `options.initial_subdivisions` knot intervals per lattice unit
/// plus the coefficients of every corner polynomial. A fit within `options.max_control_points`
/// needs at least that many.
template <class PolycubeMap>
std::size_t coarsest_polycube_spline_size(const PolycubeMap& map, const Polycube_spline_fit_options& options = {})
{
  const auto P = std::make_shared<const internal::Polycube_square_complex>(map.polycube_squares());
  const Polycube_spline_3 S(P, std::max(4, options.initial_subdivisions));
  return S.number_of_control_points() +
         S.corner_patches().size() * Polycube_spline_3::corner_polynomial_size(options.corner_degree);
}

/// \ingroup PkgManifoldSplinesPolycube
/// A polycube map of `tm` for a fit within `options.max_control_points`: the map at the finest of
/// the lattice resolutions `lattices` (tried in order, finest first) that builds and whose coarsest
/// spline (`coarsest_polycube_spline_size()`) fits the budget (when the map type exposes its labels,
/// the coarser lattices reuse those of the first automatic map, which is most of its time: a lattice
/// where they give no bijective map is skipped); a finer lattice gives more, smaller
/// squares and so a P closer to M, but a larger coarsest spline. `PolycubeMap` is constructible
/// from `(tm, map_options)`, and `map_options.lattice_resolution` is set to each candidate in turn.
/// Returns the map and its lattice resolution.
/// \throws Unsupported_configuration when no candidate works, naming why the last one failed
template <class PolycubeMap, class TriangleMesh, class PolycubeMapOptions>
std::pair<std::unique_ptr<PolycubeMap>, int>
polycube_map_within_budget(const TriangleMesh& tm, PolycubeMapOptions map_options,
                           const Polycube_spline_fit_options& options = {},
                           const std::vector<int>& lattices = {16, 12, 8, 6, 4})
{
  std::string last = "no lattice resolution to try";
  std::vector<int> labels;  // of the first automatic map, for the coarser lattices (see below)
  for(int r : lattices) {
    map_options.lattice_resolution = r;
    try {
      std::unique_ptr<PolycubeMap> map = labels.empty() ? std::make_unique<PolycubeMap>(tm, map_options)
                                                        : internal::map_with_labels<PolycubeMap>(tm, map_options, labels);
      if(labels.empty()) labels = internal::reusable_labels(*map, map_options);
      const std::size_t size = coarsest_polycube_spline_size(*map, options);
      if(size <= options.max_control_points) return {std::move(map), r};
      last = "at lattice " + std::to_string(r) + " the coarsest spline has " + std::to_string(size) + " control points";
    } catch(const Numerical_failure& e) {  // no bijective map at this lattice: try a coarser one
      last = "at lattice " + std::to_string(r) + ": " + e.what();
    }
  }
  throw Unsupported_configuration("polycube map: none within the budget of " + std::to_string(options.max_control_points) +
                                  " control points (" + last + ")");
}

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_POLYCUBE_SPLINE_FITTING_H
