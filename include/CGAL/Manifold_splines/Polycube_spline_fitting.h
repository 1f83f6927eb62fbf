// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_POLYCUBE_SPLINE_FITTING_H
#define CGAL_MANIFOLD_SPLINES_POLYCUBE_SPLINE_FITTING_H

/// \file Polycube_spline_fitting.h
/// `fit_polycube_spline()`: a triangle mesh M and a polycube map f: M → P in, a
/// `Polycube_spline_3` out, fitted to M's vertices at their images f(v) by least squares with
/// thin-plate fairness; the corner patches fitted to the spline around them and to the data
/// inside; the spline refined hierarchically (the squares with the largest errors get the functions
/// of the next finer knot level) while the error exceeds the tolerance and the budget allows; the result tessellated and measured both ways (input to
/// surface and surface to input), with its folds and its smoothness across every boundary of the
/// corner disks.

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
  /// weight of G's thin-plate energy on the disk |ζ| < 1 against its samples
  double corner_smoothing = 1e-4;
  /// parameter-correction rounds of the corner fits (the data's ζ moved to the closest point of G)
  int corner_corrections = 3;
  /// tessellation vertices per knot interval of the finest level (at most 32 per lattice unit)
  int tessellation_density = 2;
  /// the centroid of every face is a sample too (with the vertices), so that between the vertices
  /// of a coarse input the surface follows its faces
  bool face_samples = true;
  /// fit S and the corner polynomials in one least-squares problem (see `fit_surface_jointly`)
  bool joint_fit = true;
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
  std::size_t spline_control_points = 0;
  std::size_t corner_coefficients = 0;
  std::size_t dropped_functions = 0;        ///< knots with no function (next to corners)
  int corner_patches = 0;
  int subdivisions = 0;                     ///< knot intervals per lattice unit
  std::size_t fold_triangles = 0;           ///< in the corner disks (see `Fit_surface_quality`)
  /// the largest normal angle (degrees) and position gap (relative) across the boundaries of the
  /// corner disks: the square edges through a corner, the core circle and the outer circle
  double hole_normal_deviation_max_deg = 0;
  double hole_position_gap_max = 0;
  std::vector<std::pair<std::size_t, double>> error_history;  ///< (control points, max error) per level
  std::map<std::string, double> timings_s;
};

/// \ingroup PkgManifoldSplinesPolycube
/// The fitted surface's tessellation: welded (watertight, of M's genus), in the input's coordinates.
struct Polycube_spline_tessellation
{
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::int32_t> region;   ///< per point: the corner patch whose disk holds it, or −1
  std::vector<double> error;          ///< per point: distance to M, relative to the diagonal
};

/// \ingroup PkgManifoldSplinesPolycube
/// The result of `fit_polycube_spline()`: the spline (in the input's coordinates), the report and
/// the tessellation.
struct Polycube_spline_fit
{
  std::shared_ptr<Polycube_spline_3> spline;
  Polycube_spline_fit_report report;
  Polycube_spline_tessellation tessellation;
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

// Least squares for the spline's control points: data outside the corner cores, thin plate over P.
inline void fit_spline_part(Polycube_spline_3& S, const std::vector<Polycube_sample>& at,
                            const std::vector<std::array<double, 3>>& x, double fairness)
{
  using Triplet = Eigen::Triplet<double>;
  const auto& P = S.square_complex();
  const int n = S.subdivisions();
  std::vector<Triplet> A;
  std::vector<std::array<double, 3>> rhs;
  std::vector<Polycube_spline_3::Basis_term> terms;
  auto in_core = [&](int s, double a, double b) {
    const auto cc = S.cone_coordinates(s, a, b);
    return cc.patch >= 0 && cc.rho <= S.corner_patches()[cc.patch].core_ratio;
  };
  int row = 0;
  for(std::size_t v = 0; v < at.size(); ++v) {
    if(in_core(at[v].square, at[v].a, at[v].b) || S.basis(at[v].square, at[v].a, at[v].b, terms) <= 0) continue;
    for(const auto& t : terms) A.emplace_back(row, t.index, t.value);
    rhs.push_back(x[v]);
    ++row;
  }
  const int data_rows = row;
  // thin plate over P in knot-interval units of the base level, 2 × 2 Gauss points per knot cell of
  // each square's finest level, weighted by area so that λ depends neither on the sample counts nor
  // on the refinement
  const double g[2] = {0.5 - 0.5 / std::sqrt(3.), 0.5 + 0.5 / std::sqrt(3.)};
  const double d2 = 1.0 / (double(n) * n);
  const double scale = fairness * double(std::max(data_rows, 1)) / double(P.number_of_squares());
  for(int s = 0; s < P.number_of_squares(); ++s) {
    const int m = S.finest_level(s);
    const double w = std::sqrt(scale / (4.0 * m * m));
    for(int i = 0; i < m; ++i)
      for(int j = 0; j < m; ++j)
        for(double gi : g)
          for(double gj : g) {
            const double a = (i + gi) / m, b = (j + gj) / m;
            if(in_core(s, a, b) || S.basis(s, a, b, terms) <= 0) continue;
            for(const auto& t : terms) {
              A.emplace_back(row, t.index, w * d2 * t.d_aa);
              A.emplace_back(row + 1, t.index, w * d2 * std::sqrt(2.) * t.d_ab);
              A.emplace_back(row + 2, t.index, w * d2 * t.d_bb);
            }
            for(int k = 0; k < 3; ++k) rhs.push_back({0, 0, 0});
            row += 3;
          }
  }
  const Eigen::Index nc = Eigen::Index(S.number_of_control_points());
  Eigen::SparseMatrix<double> M(row, nc);
  M.setFromTriplets(A.begin(), A.end());
  Eigen::MatrixXd B(row, 3);
  for(int r = 0; r < row; ++r) B.row(r) << rhs[r][0], rhs[r][1], rhs[r][2];
  Eigen::SparseMatrix<double> N = M.transpose() * M;
  double trace = 0;
  for(Eigen::Index i = 0; i < nc; ++i) trace += N.coeff(i, i);
  Eigen::SparseMatrix<double> I(nc, nc);
  I.setIdentity();
  N += (1e-10 * trace / double(std::max<Eigen::Index>(nc, 1))) * I;  // knots no sample reaches
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(N);
  if(ldlt.info() != Eigen::Success) throw Numerical_failure("polycube spline fit: the normal equations are singular");
  const Eigen::MatrixXd X = ldlt.solve(M.transpose() * B);
  for(Eigen::Index i = 0; i < nc; ++i) S.control_points()[std::size_t(i)] = {X(i, 0), X(i, 1), X(i, 2)};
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

// G from weighted samples (ζ, y): least squares plus `smoothing` × (total weight) × thin plate.
inline void solve_corner_polynomial(Polycube_corner_patch& cp, const std::vector<std::complex<double>>& zs,
                                    const std::vector<std::array<double, 3>>& ys, const std::vector<double>& ws,
                                    const Eigen::MatrixXd& T, double smoothing)
{
  const Eigen::Index nb = T.rows();
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(nb, nb), R = Eigen::MatrixXd::Zero(nb, 3);
  Eigen::VectorXd row(nb);
  double total = 0;
  for(std::size_t r = 0; r < zs.size(); ++r) {
    Eigen::Index col = 0;
    for(int d = 0; d <= cp.degree; ++d)
      for(int j = 0; j <= d; ++j) row(col++) = std::pow(zs[r].real(), d - j) * std::pow(zs[r].imag(), j);
    N += ws[r] * row * row.transpose();
    for(int k = 0; k < 3; ++k) R.col(k) += ws[r] * ys[r][k] * row;
    total += ws[r];
  }
  N += smoothing * total * T;
  N.diagonal().array() += 1e-12 * N.diagonal().mean();
  const Eigen::MatrixXd C = N.ldlt().solve(R);
  cp.coefficients.clear();
  for(Eigen::Index i = 0; i < nb; ++i) cp.coefficients.push_back({C(i, 0), C(i, 1), C(i, 2)});
}

// G of corner patch p: the spline on the blend ring and the data inside the disk, with parameter
// correction of the data (their ζ moved to the closest point of G, inside the disk).
inline void fit_corner_patch(Polycube_spline_3& S, int p, const std::vector<Polycube_sample>& at,
                             const std::vector<std::array<double, 3>>& x, int degree, double smoothing, int corrections,
                             double ring_weight = 10)
{
  Polycube_corner_patch& cp = S.corner_patches()[p];
  cp.degree = degree;
  std::vector<std::complex<double>> zs;
  std::vector<std::array<double, 3>> ys;
  std::vector<double> ws;
  for(std::size_t v = 0; v < at.size(); ++v) {  // the data of the core: S holds the others
    const auto cc = S.cone_coordinates(at[v].square, at[v].a, at[v].b);
    if(cc.patch != p || cc.rho > cp.core_ratio) continue;
    zs.push_back(cc.zeta);
    ys.push_back(x[v]);
    ws.push_back(1);
  }
  const std::size_t data = zs.size();
  const int m = 12;
  for(const auto& [s, c] : S.corner_fan(p))
    for(int i = 0; i <= m; ++i)
      for(int j = 0; j <= m; ++j) {
        const double px = cp.radius * i / m, py = cp.radius * j / m, rho = std::hypot(px, py) / cp.radius;
        if(rho < cp.core_ratio || rho >= 1) continue;
        const auto ab = corner_local(c, px, py);
        std::array<double, 3> y, ya, yb;
        if(!S.evaluate_spline(s, ab[0], ab[1], y, ya, yb)) continue;
        zs.push_back(S.cone_coordinates(s, ab[0], ab[1]).zeta);
        ys.push_back(y);
        ws.push_back(0);
      }
  // G must agree with S on the blend ring, or β' (G − S) folds the blend: the ring weighs
  // `ring_weight` times the core's data (at least one sample's worth each)
  const double ring = std::max(1.0, ring_weight * double(data) / double(std::max<std::size_t>(zs.size() - data, 1)));
  for(std::size_t r = data; r < zs.size(); ++r) ws[r] = ring;
  const Eigen::MatrixXd T = corner_thin_plate(degree);
  solve_corner_polynomial(cp, zs, ys, ws, T, smoothing);
  for(int round = 0; round < corrections; ++round) {
    for(std::size_t r = 0; r < data; ++r) {  // one Gauss–Newton step per datum
      Polycube_spline_3::Point G, Gs, Gt;
      Polycube_spline_3::corner_polynomial(cp, zs[r], G, Gs, Gt);
      double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
      for(int k = 0; k < 3; ++k) {
        const double e = ys[r][k] - G[k];
        a11 += Gs[k] * Gs[k]; a12 += Gs[k] * Gt[k]; a22 += Gt[k] * Gt[k];
        b1 += Gs[k] * e; b2 += Gt[k] * e;
      }
      const double det = a11 * a22 - a12 * a12;
      if(!(det > 1e-14 * (a11 * a22 + 1e-300))) continue;
      std::complex<double> z = zs[r] + std::complex<double>((a22 * b1 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det);
      if(std::abs(z) > 0.999) z *= 0.999 / std::abs(z);
      zs[r] = z;
    }
    solve_corner_polynomial(cp, zs, ys, ws, T, smoothing);
  }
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

// One least-squares problem for the whole surface F = β G + (1 − β) S: every vertex at its parameter;
// thin plate on S outside the corner disks (analytic second derivatives), on F in the blend rings
// (second differences, so that a mismatch of G and S there is penalized like any other bending), and
// on G in ζ inside the cores.
inline void fit_surface_jointly(Polycube_spline_3& S, const std::vector<Polycube_sample>& at,
                                const std::vector<std::array<double, 3>>& x, double fairness, int degree,
                                double corner_smoothing)
{
  using Triplet = Eigen::Triplet<double>;
  const auto& P = S.square_complex();
  const int n = S.subdivisions();
  const std::size_t nb = Polycube_spline_3::corner_polynomial_size(degree);
  for(auto& cp : S.corner_patches()) {
    cp.degree = degree;
    cp.coefficients.assign(nb, {0, 0, 0});
  }
  const std::size_t nc = S.number_of_control_points();
  const Eigen::Index unknowns = Eigen::Index(nc + nb * S.corner_patches().size());
  std::vector<Triplet> A;
  std::vector<std::array<double, 3>> rhs;
  std::vector<std::pair<Eigen::Index, double>> f;
  std::vector<double> disk_data(S.corner_patches().size(), 0);
  int row = 0;
  for(std::size_t v = 0; v < at.size(); ++v) {
    surface_terms(S, at[v].square, at[v].a, at[v].b, nb, f);
    if(f.empty()) continue;
    for(const auto& [c, w] : f) A.emplace_back(row, c, w);
    rhs.push_back(x[v]);
    ++row;
    const auto cc = S.cone_coordinates(at[v].square, at[v].a, at[v].b);
    if(cc.patch >= 0) disk_data[std::size_t(cc.patch)] += 1;
  }
  const int data_rows = row;
  const double g[2] = {0.5 - 0.5 / std::sqrt(3.), 0.5 + 0.5 / std::sqrt(3.)};
  const double d2 = 1.0 / (double(n) * n);
  const double scale = fairness * double(std::max(data_rows, 1)) / double(P.number_of_squares());
  std::vector<Polycube_spline_3::Basis_term> terms;
  std::vector<std::pair<Eigen::Index, double>> stencil[9];
  for(int s = 0; s < P.number_of_squares(); ++s) {
    const int m = S.finest_level(s);
    const double w = std::sqrt(scale / (4.0 * m * m));
    const double h = 0.2 / m;  // second differences inside the square
    for(int i = 0; i < m; ++i)
      for(int j = 0; j < m; ++j)
        for(double gi : g)
          for(double gj : g) {
            const double a = (i + gi) / m, b = (j + gj) / m;
            const auto cc = S.cone_coordinates(s, a, b);
            const double beta =
              cc.patch < 0 ? 0 : Polycube_spline_3::blend(cc.rho, S.corner_patches()[cc.patch].core_ratio).first;
            if(beta >= 1) continue;  // the core: G's thin plate in ζ below
            if(beta == 0) {
              if(S.basis(s, a, b, terms) <= 0) continue;
              for(const auto& t : terms) {
                A.emplace_back(row, t.index, w * d2 * t.d_aa);
                A.emplace_back(row + 1, t.index, w * d2 * std::sqrt(2.) * t.d_ab);
                A.emplace_back(row + 2, t.index, w * d2 * t.d_bb);
              }
            } else {
              if(a - h < 0 || a + h > 1 || b - h < 0 || b + h > 1) continue;
              for(int k = 0; k < 9; ++k) surface_terms(S, s, a + (k % 3 - 1) * h, b + (k / 3 - 1) * h, nb, stencil[k]);
              const double e = w * d2 / (h * h);
              // F_aa: k = 3, 4, 5; F_bb: k = 1, 4, 7; F_ab: corners 0, 2, 6, 8
              const int aa[3] = {3, 4, 5}, bb[3] = {1, 4, 7};
              const double c2[3] = {1, -2, 1};
              for(int q = 0; q < 3; ++q) {
                for(const auto& [c, v] : stencil[aa[q]]) A.emplace_back(row, c, e * c2[q] * v);
                for(const auto& [c, v] : stencil[bb[q]]) A.emplace_back(row + 2, c, e * c2[q] * v);
              }
              const int ab[4] = {8, 6, 2, 0};
              const double cab[4] = {0.25, -0.25, -0.25, 0.25};
              for(int q = 0; q < 4; ++q)
                for(const auto& [c, v] : stencil[ab[q]]) A.emplace_back(row + 1, c, e * std::sqrt(2.) * cab[q] * v);
            }
            for(int k = 0; k < 3; ++k) rhs.push_back({0, 0, 0});
            row += 3;
          }
  }
  Eigen::SparseMatrix<double> M(row, unknowns);
  M.setFromTriplets(A.begin(), A.end());
  Eigen::MatrixXd B(row, 3);
  for(int r = 0; r < row; ++r) B.row(r) << rhs[std::size_t(r)][0], rhs[std::size_t(r)][1], rhs[std::size_t(r)][2];
  Eigen::SparseMatrix<double> N = M.transpose() * M;
  // G's thin plate on the ζ-disk, weighted by the data of its disk
  const Eigen::MatrixXd T = corner_thin_plate(degree);
  std::vector<Triplet> tp;
  for(std::size_t p = 0; p < S.corner_patches().size(); ++p) {
    const double wt = corner_smoothing * std::max(1.0, disk_data[p]);
    const Eigen::Index base = Eigen::Index(nc + p * nb);
    for(Eigen::Index r = 0; r < T.rows(); ++r)
      for(Eigen::Index c = 0; c < T.cols(); ++c)
        if(T(r, c) != 0) tp.emplace_back(base + r, base + c, wt * T(r, c));
  }
  double trace = 0;
  for(Eigen::Index i = 0; i < unknowns; ++i) trace += N.coeff(i, i);
  for(Eigen::Index i = 0; i < unknowns; ++i) tp.emplace_back(i, i, 1e-10 * trace / double(std::max<Eigen::Index>(unknowns, 1)));
  Eigen::SparseMatrix<double> E(unknowns, unknowns);
  E.setFromTriplets(tp.begin(), tp.end());
  N += E;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(N);
  if(ldlt.info() != Eigen::Success) throw Numerical_failure("polycube spline fit: the normal equations are singular");
  const Eigen::MatrixXd X = ldlt.solve(M.transpose() * B);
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
  rep.fold_triangles = count_fold_triangles(T.triangles, T.region, p, input, tree);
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
/// (a model of `PolycubeMap`, e.g. `Polycube_map<TriangleMesh>`): every vertex v is a sample at its
/// image f(v) on P. Named parameters: `vertex_point_map` of `tm` (the one the map was built with).
/// \throws Unsupported_configuration when P's squares do not form a closed embedded surface;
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
    if(options.joint_fit) {
      internal::fit_surface_jointly(*spline, at, x, options.fairness, options.corner_degree, options.corner_smoothing);
    } else {
      internal::fit_spline_part(*spline, at, x, options.fairness);
      for(int p = 0; p < int(spline->corner_patches().size()); ++p)
        internal::fit_corner_patch(*spline, p, at, x, options.corner_degree, options.corner_smoothing, options.corner_corrections);
    }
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

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_POLYCUBE_SPLINE_FITTING_H
