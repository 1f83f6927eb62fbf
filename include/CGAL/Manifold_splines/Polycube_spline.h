// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_POLYCUBE_SPLINE_H
#define CGAL_MANIFOLD_SPLINES_POLYCUBE_SPLINE_H

/// \file Polycube_spline.h
/// `CGAL::Manifold_splines::Polycube_spline_3`: bicubic splines over the quarter-turn atlas of a
/// polycube P, blended as a point-based spline, with a cone-chart patch at every extraordinary
/// corner (Wang, He, Li, Gu, Qin, "Polycube splines", Computer-Aided Design 40(6), 2008, §4).
///
/// The knots are the points of P's lattice refined `n` times (n = 2^L), the same on every face, so
/// knot lines run straight across P's edges. Each knot carries one uniform bicubic B-spline whose
/// support, a 4 × 4 block of knot intervals, is unfolded into one plane (a face chart, an edge
/// chart, or the vertex chart of a regular corner of k = 4 squares). A function whose support
/// holds an extraordinary corner (k = 3, 5, 6, ...) or does not unfold single-valued is dropped;
/// the point-based form S = Σ P_i B_i / Σ B_i restores the partition of unity.
///
/// Next to an extraordinary corner w of k squares S is not smooth (Σ B_i → 0 at w). There the
/// surface is a polynomial G in the cone coordinate ζ = ρ^α e^{i 4φ/k}, where z = ρ R e^{iφ} is the
/// developed coordinate around w (the k quadrants laid side by side, φ ∈ [0, kπ/2)) and R the corner
/// disk's radius: ζ turns the neighbourhood of w into a flat disk and is a smooth function of z away
/// from w (α = 1 by default; α = 4/k gives the conformal ζ = (z/R)^(4/k)). The surface is
/// F = β G + (1 − β) S with a C² step β(ρ) that is 1 inside the core ρ ≤ ρ₁ and 0 outside ρ ≥ 1, so
/// F is as smooth as G and S, with no constraint to
/// sample. The manual's section "Polycube splines" shows the construction.

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/internal/Polycube_square_complex.h>

#include <array>
#include <cmath>
#include <complex>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesPolycube
/// The surface around one extraordinary corner of P: F = β G + (1 − β) S on the corner disk.
struct Polycube_corner_patch
{
  int vertex = -1;            ///< the lattice vertex of P (index in the square complex)
  int k = 0;                  ///< squares around it
  double radius = 0.5;        ///< R: the disk's radius, in lattice units (≤ 1/2: corner disks are disjoint)
  double core_ratio = 0.8;    ///< ρ₁: inside |z| ≤ ρ₁ R the surface is G alone
  int degree = 4;             ///< total degree of G in (Re ζ, Im ζ)
  /// α of the cone coordinate ζ = ρ^α e^{i 4φ/k}, with z = ρ R e^{iφ} (φ ∈ [0, kπ/2)): 4/k makes
  /// ζ = (z/R)^(4/k) conformal; 1 keeps the distance to the corner, which matches a piecewise-linear
  /// map of the input onto P (|x − x(w)| ∝ |z|). Either is a smooth chart of the punctured disk.
  double radial_exponent = 1;
  /// G's coefficients of s^i t^j, i + j ≤ degree, ordered by total degree then by j
  std::vector<std::array<double, 3>> coefficients;
};

/// \ingroup PkgManifoldSplinesPolycube
/// A bicubic point-based spline surface over a polycube's atlas, with cone-chart corner patches.
/// Points of P are given as (square, a, b): a unit square of P and local coordinates in [0, 1]².
class Polycube_spline_3
{
public:
  /// a point of the surface (or a control point), `(x, y, z)`
  using Point = std::array<double, 3>;
  /// P as a complex of unit lattice squares with their adjacency (built from the squares of a
  /// polycube map, see `fit_polycube_spline()`)
  using Square_complex = internal::Polycube_square_complex;

  /// a nonzero rational basis function R_i = B_i / Σ B_j at a point, with its derivatives in the
  /// square's local coordinates (a, b)
  struct Basis_term
  {
    int index; ///< the function (index of its knot and control point)
    /// \var double value
    /// R_i
    /// \var double d_a
    /// ∂R_i/∂a
    /// \var double d_b
    /// ∂R_i/∂b
    /// \var double d_aa
    /// ∂²R_i/∂a²
    /// \var double d_ab
    /// ∂²R_i/∂a∂b
    /// \var double d_bb
    /// ∂²R_i/∂b²
    double value, d_a, d_b, d_aa, d_ab, d_bb;
  };

  /// the surface at a point of P
  struct Evaluation
  {
    Point value{0, 0, 0};              ///< the point F of the surface
    /// \var Point d_a
    /// ∂F/∂a (outside the corner cores)
    /// \var Point d_b
    /// ∂F/∂b (outside the corner cores)
    Point d_a{0, 0, 0}, d_b{0, 0, 0};
    Point normal{0, 0, 0};             ///< unit normal, oriented as P's outward normal
    int corner_patch = -1;             ///< the corner disk that holds the point, if any
    double blend = 0;                  ///< β: 1 in a core, 0 outside the corner disks
  };

  /// where a point of P lies with respect to a corner disk
  struct Cone_coordinates
  {
    int patch = -1;                              ///< the corner disk (index in `corner_patches()`), -1: none
    double rho = 0;                              ///< |z| / R
    std::complex<double> zeta{0, 0};             ///< ζ = ρ^α e^{i 4φ/k} (`radial_exponent` α; (z / R)^(4/k) when α = 4/k)
    /// \var std::complex<double> zeta_a
    /// ∂ζ/∂a
    /// \var std::complex<double> zeta_b
    /// ∂ζ/∂b
    std::complex<double> zeta_a{0, 0}, zeta_b{0, 0};
    /// \var double rho_a
    /// ∂ρ/∂a
    /// \var double rho_b
    /// ∂ρ/∂b
    double rho_a = 0, rho_b = 0;
  };

  /// Builds the basis at `subdivisions` knot intervals per lattice unit (≥ 4, so that a support
  /// spans at most one lattice unit and the corner disks fit between the corners).
  Polycube_spline_3(std::shared_ptr<const Square_complex> P, int subdivisions) : P_(std::move(P)), n_(subdivisions)
  {
    if(n_ < 4) throw Invalid_input("polycube spline: " + std::to_string(n_) + " knot intervals per lattice unit; at least 4");
    build_basis();
    build_corner_disks();
  }

  /// the polycube P the spline is defined over
  const Square_complex& square_complex() const { return *P_; }
  /// knot intervals per lattice unit
  int subdivisions() const { return n_; }
  /// number of basis functions (of knots, of control points)
  std::size_t number_of_control_points() const { return anchors_.size(); }
  /// the knots that kept their function: points of P, in lattice coordinates
  const std::vector<Point>& knots() const { return anchors_; }
  /// knots whose function was dropped (support around an extraordinary corner), at every level
  std::size_t number_of_dropped_functions() const { return dropped_; }
  /// the control points, one per function (in the order of `knots()`)
  std::vector<Point>& control_points() { return control_; }
  /// the control points, one per function (in the order of `knots()`)
  const std::vector<Point>& control_points() const { return control_; }
  /// the surfaces around the extraordinary corners of P, one per corner disk
  std::vector<Polycube_corner_patch>& corner_patches() { return patches_; }
  /// the surfaces around the extraordinary corners of P, one per corner disk
  const std::vector<Polycube_corner_patch>& corner_patches() const { return patches_; }
  /// knot intervals per lattice unit of each function (the base level, or a finer one added by `refine()`)
  const std::vector<int>& function_levels() const { return levels_; }
  /// the finest level of the functions on square `s`
  int finest_level(int s) const { return finest_[s]; }
  /// Adds the functions of the next finer level (twice the finest on the square) at the knots of
  /// each square in `squares`, next to the ones there: the point-based form keeps the partition of
  /// unity (hierarchical refinement of the point-based spline; the new control points are 0 until
  /// the next fit). Returns how many functions were added.
  std::size_t refine(const std::vector<int>& squares)
  {
    const std::size_t before = anchors_.size();
    std::vector<int> level(squares.size());
    for(std::size_t i = 0; i < squares.size(); ++i) level[i] = 2 * finest_[squares[i]];
    for(std::size_t i = 0; i < squares.size(); ++i) {
      add_knots(squares[i], level[i]);
      finest_[squares[i]] = std::max(finest_[squares[i]], level[i]);
    }
    refinements_.push_back(squares);
    return anchors_.size() - before;
  }
  /// the arguments of every `refine()` call so far, in order: replaying them on a spline built with
  /// the same square complex and subdivisions gives the same functions in the same order
  const std::vector<std::vector<int>>& refinements() const { return refinements_; }
  /// the number of functions `refine({s})` would add at most
  std::size_t refinement_size(int s) const { return std::size_t(2 * finest_[s] + 1) * std::size_t(2 * finest_[s] + 1); }
  /// the knot-grid neighbours (i, j) of the control net: knots one interval apart on P
  const std::vector<std::pair<int, int>>& control_net_edges() const { return net_edges_; }

  /// The nonzero rational basis functions at (s, a, b); returns Σ B_j (0 only at an
  /// extraordinary corner).
  double basis(int s, double a, double b, std::vector<Basis_term>& out) const
  {
    out.clear();
    double W = 0, Wa = 0, Wb = 0, Waa = 0, Wab = 0, Wbb = 0;
    for(const Support& sp : support_[s]) {
      const auto& pl = sp.placement;
      const auto X = pl.map(a, b, sp.n);
      if(!(std::abs(X[0]) < 2 && std::abs(X[1]) < 2)) continue;
      const int i = sp.function;
      const auto ea = internal::quarter_turn<double>(pl.rotation, {double(sp.n), 0.});
      const auto eb = internal::quarter_turn<double>(pl.rotation, {0., double(sp.n)});
      double N0[3], N1[3];
      cubic(X[0], N0);
      cubic(X[1], N1);
      // B(X(a, b)) with X affine: first and second derivatives through the constant Jacobian
      const double gx = N0[1] * N1[0], gy = N0[0] * N1[1];
      const double hxx = N0[2] * N1[0], hxy = N0[1] * N1[1], hyy = N0[0] * N1[2];
      Basis_term t;
      t.index = i;
      t.value = N0[0] * N1[0];
      t.d_a = gx * ea[0] + gy * ea[1];
      t.d_b = gx * eb[0] + gy * eb[1];
      t.d_aa = hxx * ea[0] * ea[0] + 2 * hxy * ea[0] * ea[1] + hyy * ea[1] * ea[1];
      t.d_ab = hxx * ea[0] * eb[0] + hxy * (ea[0] * eb[1] + ea[1] * eb[0]) + hyy * ea[1] * eb[1];
      t.d_bb = hxx * eb[0] * eb[0] + 2 * hxy * eb[0] * eb[1] + hyy * eb[1] * eb[1];
      W += t.value; Wa += t.d_a; Wb += t.d_b; Waa += t.d_aa; Wab += t.d_ab; Wbb += t.d_bb;
      out.push_back(t);
    }
    if(W <= 0) return 0;
    for(auto& t : out) {  // R = B / W, differentiated through B = R W
      const double R = t.value / W;
      const double Ra = (t.d_a - R * Wa) / W, Rb = (t.d_b - R * Wb) / W;
      t.d_aa = (t.d_aa - 2 * Ra * Wa - R * Waa) / W;
      t.d_ab = (t.d_ab - Ra * Wb - Rb * Wa - R * Wab) / W;
      t.d_bb = (t.d_bb - 2 * Rb * Wb - R * Wbb) / W;
      t.value = R;
      t.d_a = Ra;
      t.d_b = Rb;
    }
    return W;
  }

  /// The corner disk that holds (s, a, b), if any, and the cone coordinate there.
  Cone_coordinates cone_coordinates(int s, double a, double b) const
  {
    Cone_coordinates cc;
    for(int c = 0; c < 4; ++c) {
      const int patch = corner_patch_[s][c];
      if(patch < 0) continue;
      const Polycube_corner_patch& cp = patches_[patch];
      // (x, y): distances along the square's two edges from corner c, counterclockwise
      const std::array<double, 2> from = {a - (c == 1 || c == 2 ? 1. : 0.), b - (c >= 2 ? 1. : 0.)};
      const auto xy = internal::quarter_turn<double>(-c, from);
      const auto xa = internal::quarter_turn<double>(-c, {1., 0.}), xb = internal::quarter_turn<double>(-c, {0., 1.});
      const double r = std::hypot(xy[0], xy[1]) / cp.radius;
      if(r >= 1) continue;
      const double pi = 3.14159265358979323846, e = 4.0 / cp.k;
      const std::complex<double> turn = std::polar(1.0, sector_[s][c] * pi / 2);
      const std::complex<double> z = turn * std::complex<double>(xy[0], xy[1]) / cp.radius;
      const std::complex<double> z_a = turn * std::complex<double>(xa[0], xa[1]) / cp.radius;
      const std::complex<double> z_b = turn * std::complex<double>(xb[0], xb[1]) / cp.radius;
      cc.patch = patch;
      cc.rho = r;
      const double angle = sector_[s][c] * pi / 2 + std::atan2(xy[1], xy[0]), al = cp.radial_exponent;
      cc.zeta = std::polar(std::pow(r, al), e * angle);
      if(r > 0) {  // ζ = ρ^α e^{i ψ}, ψ = (4/k) φ: through ρ and φ of z
        cc.rho_a = (std::conj(z) * z_a).real() / r;
        cc.rho_b = (std::conj(z) * z_b).real() / r;
        const double phi_a = (std::conj(z) * z_a).imag() / (r * r), phi_b = (std::conj(z) * z_b).imag() / (r * r);
        const std::complex<double> u = std::polar(1.0, e * angle);
        const double ra = al * std::pow(r, al - 1), rp = std::pow(r, al) * e;
        cc.zeta_a = u * std::complex<double>(ra * cc.rho_a, rp * phi_a);
        cc.zeta_b = u * std::complex<double>(ra * cc.rho_b, rp * phi_b);
      }
      return cc;
    }
    return cc;
  }

  /// G of a corner patch at ζ, with its derivatives in s = Re ζ and t = Im ζ
  static void corner_polynomial(const Polycube_corner_patch& cp, std::complex<double> zeta, Point& G, Point& Gs, Point& Gt)
  {
    G = Gs = Gt = Point{0, 0, 0};
    std::size_t m = 0;
    for(int d = 0; d <= cp.degree; ++d)
      for(int j = 0; j <= d; ++j, ++m) {
        const int i = d - j;
        const double v = ipow(zeta.real(), i) * ipow(zeta.imag(), j);
        const double vs = i ? i * ipow(zeta.real(), i - 1) * ipow(zeta.imag(), j) : 0;
        const double vt = j ? j * ipow(zeta.real(), i) * ipow(zeta.imag(), j - 1) : 0;
        for(int x = 0; x < 3; ++x) {
          G[x] += cp.coefficients[m][x] * v;
          Gs[x] += cp.coefficients[m][x] * vs;
          Gt[x] += cp.coefficients[m][x] * vt;
        }
      }
  }
  /// the number of coefficients of G at total degree `degree`
  static std::size_t corner_polynomial_size(int degree) { return std::size_t((degree + 1) * (degree + 2) / 2); }

  /// the C² step β(ρ): 1 for ρ ≤ ρ₁, 0 for ρ ≥ 1, and its derivative
  static std::pair<double, double> blend(double rho, double core)
  {
    if(rho <= core) return {1., 0.};
    if(rho >= 1) return {0., 0.};
    const double t = (rho - core) / (1 - core);
    const double s = t * t * t * (10 - 15 * t + 6 * t * t), ds = 30 * t * t * (1 - t) * (1 - t);
    return {1 - s, -ds / (1 - core)};
  }

  /// The spline part S alone at (s, a, b) (no corner patch); false where Σ B_j = 0.
  bool evaluate_spline(int s, double a, double b, Point& S, Point& Sa, Point& Sb) const
  {
    thread_local std::vector<Basis_term> terms;
    S = Sa = Sb = Point{0, 0, 0};
    if(basis(s, a, b, terms) <= 0) return false;
    for(const auto& t : terms)
      for(int x = 0; x < 3; ++x) {
        S[x] += t.value * control_[t.index][x];
        Sa[x] += t.d_a * control_[t.index][x];
        Sb[x] += t.d_b * control_[t.index][x];
      }
    return true;
  }

  /// The surface F at (s, a, b).
  /// \throws Out_of_domain at an extraordinary corner whose patch is not set
  Evaluation evaluate(int s, double a, double b) const
  {
    Evaluation ev;
    const Cone_coordinates cc = cone_coordinates(s, a, b);
    Point S{0, 0, 0}, Sa{0, 0, 0}, Sb{0, 0, 0};
    double beta = 0, dbeta = 0;
    if(cc.patch >= 0 && !patches_[cc.patch].coefficients.empty())
      std::tie(beta, dbeta) = blend(cc.rho, patches_[cc.patch].core_ratio);
    if(beta < 1 && !evaluate_spline(s, a, b, S, Sa, Sb))
      throw Out_of_domain("polycube spline: the point (" + std::to_string(a) + ", " + std::to_string(b) +
                          ") of square " + std::to_string(s) + " is an extraordinary corner with no patch");
    ev.value = S;
    ev.d_a = Sa;
    ev.d_b = Sb;
    if(beta > 0) {
      ev.corner_patch = cc.patch;
      ev.blend = beta;
      Point G, Gs, Gt;
      corner_polynomial(patches_[cc.patch], cc.zeta, G, Gs, Gt);
      for(int x = 0; x < 3; ++x) {
        const double Ga = Gs[x] * cc.zeta_a.real() + Gt[x] * cc.zeta_a.imag();
        const double Gb = Gs[x] * cc.zeta_b.real() + Gt[x] * cc.zeta_b.imag();
        ev.value[x] = beta * G[x] + (1 - beta) * S[x];
        ev.d_a[x] = dbeta * cc.rho_a * (G[x] - S[x]) + beta * Ga + (1 - beta) * Sa[x];
        ev.d_b[x] = dbeta * cc.rho_b * (G[x] - S[x]) + beta * Gb + (1 - beta) * Sb[x];
      }
      if(beta == 1) {  // in the core the smooth parameter is ζ: (a, b) → ζ is singular at w
        ev.normal = cross(Gs, Gt);
        normalize(ev.normal);
        return ev;
      }
    }
    ev.normal = cross(ev.d_a, ev.d_b);
    normalize(ev.normal);
    return ev;
  }

  /// the squares around the corner of patch `p`, counterclockwise: (square, corner index)
  const std::vector<std::pair<int, int>>& corner_fan(int p) const { return P_->vertices()[patches_[p].vertex].fan; }

private:
  static double ipow(double x, int e)
  {
    double r = 1;
    for(int i = 0; i < e; ++i) r *= x;
    return r;
  }
  static Point cross(const Point& u, const Point& v)
  {
    return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  }
  static void normalize(Point& v)
  {
    const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if(l > 0) for(double& x : v) x /= l;
  }
  // the centred uniform cubic B-spline on knots −2..2: value, first and second derivative
  static void cubic(double t, double N[3])
  {
    const double u = std::abs(t), sg = t < 0 ? -1 : 1;
    if(u < 1) {
      N[0] = (4 - 6 * u * u + 3 * u * u * u) / 6;
      N[1] = sg * (-2 * u + 1.5 * u * u);
      N[2] = -2 + 3 * u;
    } else if(u < 2) {
      const double w = 2 - u;
      N[0] = w * w * w / 6;
      N[1] = -sg * w * w / 2;
      N[2] = w;
    } else {
      N[0] = N[1] = N[2] = 0;
    }
  }

  // One function per knot whose 4 × 4 support unfolds single-valued with no extraordinary corner.
  void build_basis()
  {
    const Square_complex& P = *P_;
    support_.assign(std::size_t(P.number_of_squares()), {});
    finest_.assign(std::size_t(P.number_of_squares()), n_);
    for(int s = 0; s < P.number_of_squares(); ++s) add_knots(s, n_);
    for(const auto& [lk, f] : knots_) {
      if(f < 0) continue;
      for(int d = 0; d < 3; ++d) {  // the net's edges along the three axes, when both ends are knots on P
        internal::Lattice_point_3 o = lk.second;
        ++o[d];
        const auto it = knots_.find({n_, o});
        if(it != knots_.end() && it->second >= 0 && on_common_square(lk.second, o)) net_edges_.push_back({f, it->second});
      }
    }
  }

  // the functions of the knots of level n (n intervals per lattice unit) on square s not yet present
  std::size_t add_knots(int s, int n)
  {
    const Square_complex& P = *P_;
    const auto& q = P.square(s);
    std::size_t added = 0;
    for(long long i = 0; i <= n; ++i)
      for(long long j = 0; j <= n; ++j) {
        internal::Lattice_point_3 key;
        for(int d = 0; d < 3; ++d) key[d] = n * q[0][d] + i * (q[1][d] - q[0][d]) + j * (q[3][d] - q[0][d]);
        if(knots_.count({n, key})) continue;
        const auto placed = P.unfold(s, {i, j}, n, 2);
        if(!placed) { knots_.emplace(std::make_pair(n, key), -1); ++dropped_; continue; }
        const int f = int(anchors_.size());
        knots_.emplace(std::make_pair(n, key), f);
        anchors_.push_back(P.point(s, double(i) / n, double(j) / n));
        levels_.push_back(n);
        control_.push_back(Point{0, 0, 0});
        for(const auto& pl : *placed) support_[pl.square].push_back({f, pl, n});
        ++added;
      }
    return added;
  }

  bool on_common_square(const internal::Lattice_point_3& p, const internal::Lattice_point_3& q) const
  {
    // both knots on one square of P: the midpoint of the segment lies on P
    const std::array<double, 3> m = {(p[0] + q[0]) / (2.0 * n_), (p[1] + q[1]) / (2.0 * n_), (p[2] + q[2]) / (2.0 * n_)};
    for(int l = 0; l < 6; ++l)
      if(P_->locate(l, m, 1e-12)) return true;
    return false;
  }

  void build_corner_disks()
  {
    const Square_complex& P = *P_;
    corner_patch_.assign(std::size_t(P.number_of_squares()), {-1, -1, -1, -1});
    sector_.assign(std::size_t(P.number_of_squares()), {0, 0, 0, 0});
    const double radius = std::min(0.5, 2.0 / n_);
    for(int v = 0; v < int(P.vertices().size()); ++v) {
      const auto& vx = P.vertices()[v];
      if(vx.k() == 4) continue;
      Polycube_corner_patch cp;
      cp.vertex = v;
      cp.k = vx.k();
      cp.radius = radius;
      for(int i = 0; i < vx.k(); ++i) {
        corner_patch_[vx.fan[i].first][vx.fan[i].second] = int(patches_.size());
        sector_[vx.fan[i].first][vx.fan[i].second] = i;
      }
      patches_.push_back(cp);
    }
  }

  std::shared_ptr<const Square_complex> P_;
  int n_;
  std::vector<Point> anchors_, control_;
  std::size_t dropped_ = 0;
  struct Support
  {
    int function;
    internal::Square_placement placement;
    int n;  // the function's knot intervals per lattice unit
  };
  std::vector<std::vector<Support>> support_;
  std::map<std::pair<int, internal::Lattice_point_3>, int> knots_;  // (level, n × lattice point) → function or −1
  std::vector<int> levels_, finest_;
  std::vector<std::pair<int, int>> net_edges_;
  std::vector<std::vector<int>> refinements_;
  std::vector<Polycube_corner_patch> patches_;
  std::vector<std::array<int, 4>> corner_patch_, sector_;
};

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_POLYCUBE_SPLINE_H
