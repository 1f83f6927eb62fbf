// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later
//
// Untangling of a planar triangulation with a fixed outline: the free vertices move until every
// triangle is positively oriented, by minimizing a regularized barrier energy with a decreasing
// regularization (Garanzha, Kaporin, Kudryavtseva, Protais, Ray, Sokolov, "Foldover-free maps in 50
// lines of code", ACM TOG 40(4), 2021). Unlike Tutte's embedding it does not need a convex outline.

#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_FOLDOVER_FREE_UNTANGLING_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_FOLDOVER_FREE_UNTANGLING_H

#include <Eigen/Core>
#include <Eigen/LU> // determinant() and inverse() of the 2x2 Jacobians

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

/// A planar triangulation to untangle: triangles over local vertex indices, each with the 2D shape it
/// should keep (any congruent copy, counterclockwise), and the vertices that may not move.
struct Untangling_problem
{
  std::vector<std::array<int, 3>> triangles;
  std::vector<std::array<std::array<double, 2>, 3>> reference;  // per triangle
  std::vector<std::array<double, 2>> position;                   // per vertex, updated in place
  std::vector<char> fixed;                                       // per vertex
};

namespace untangling_detail {

// χ(D, ε) = (D + √(ε² + D²)) / 2: a smooth positive stand-in for max(D, 0) (the paper's regularization)
inline double chi(double D, double eps) { return 0.5 * (D + std::sqrt(eps * eps + D * D)); }
inline double chi_derivative(double D, double eps) { return 0.5 * (1. + D / std::sqrt(eps * eps + D * D)); }

class Energy
{
public:
  explicit Energy(const Untangling_problem& p) : p_(p)
  {
    double total = 0;
    for(const auto& r : p.reference)
      total += 0.5 * std::abs((r[1][0] - r[0][0]) * (r[2][1] - r[0][1]) - (r[1][1] - r[0][1]) * (r[2][0] - r[0][0]));
    for(const auto& r : p.reference) {
      Eigen::Matrix2d S;
      S << r[1][0] - r[0][0], r[2][0] - r[0][0], r[1][1] - r[0][1], r[2][1] - r[0][1];
      const double a = 0.5 * std::abs(S.determinant());
      inverse_.push_back(a > 0 ? Eigen::Matrix2d(S.inverse()) : Eigen::Matrix2d::Identity());
      weight_.push_back(total > 0 ? a / total : 1.);
    }
    variable_.assign(p.position.size(), -1);
    for(std::size_t v = 0; v < p.position.size(); ++v)
      if(!p.fixed[v]) { variable_[v] = n_; n_ += 2; }
  }

  int size() const { return n_; }
  Eigen::VectorXd variables(const std::vector<std::array<double, 2>>& x) const
  {
    Eigen::VectorXd z(n_);
    for(std::size_t v = 0; v < x.size(); ++v)
      if(variable_[v] >= 0) { z[variable_[v]] = x[v][0]; z[variable_[v] + 1] = x[v][1]; }
    return z;
  }
  void scatter(const Eigen::VectorXd& z, std::vector<std::array<double, 2>>& x) const
  {
    for(std::size_t v = 0; v < x.size(); ++v)
      if(variable_[v] >= 0) x[v] = {z[variable_[v]], z[variable_[v] + 1]};
  }
  Eigen::Vector2d point(const Eigen::VectorXd& z, int v) const
  {
    return variable_[v] >= 0 ? Eigen::Vector2d(z[variable_[v]], z[variable_[v] + 1])
                             : Eigen::Vector2d(p_.position[v][0], p_.position[v][1]);
  }
  Eigen::Matrix2d jacobian(const Eigen::VectorXd& z, int t) const
  {
    const auto& T = p_.triangles[t];
    const Eigen::Vector2d a = point(z, T[0]), b = point(z, T[1]), c = point(z, T[2]);
    Eigen::Matrix2d P;
    P.col(0) = b - a;
    P.col(1) = c - a;
    return P * inverse_[t];
  }
  double min_determinant(const Eigen::VectorXd& z) const
  {
    double m = 1e300;
    for(std::size_t t = 0; t < p_.triangles.size(); ++t) m = (std::min)(m, jacobian(z, int(t)).determinant());
    return m;
  }

  std::size_t inverted_triangles(const Eigen::VectorXd& z) const
  {
    std::size_t n = 0;
    for(std::size_t t = 0; t < p_.triangles.size(); ++t) n += jacobian(z, int(t)).determinant() <= 0;
    return n;
  }

  // (1 − θ) tr(JᵀJ)/χ(det J) + θ (det²J + 1)/χ(det J), area weighted: shape and area terms. The
  // inner loop of the untangling, written out on scalars (J = P S⁻¹ with P = [b − a, c − a]).
  double operator()(const Eigen::VectorXd& z, double eps, Eigen::VectorXd* gradient) const
  {
    const double theta = 1. / 128;
    double E = 0;
    if(gradient) gradient->setZero(n_);
    for(std::size_t t = 0; t < p_.triangles.size(); ++t) {
      const auto& T = p_.triangles[t];
      double x[3], y[3];
      for(int k = 0; k < 3; ++k) {
        const int i = variable_[T[k]];
        x[k] = i >= 0 ? z[i] : p_.position[T[k]][0];
        y[k] = i >= 0 ? z[i + 1] : p_.position[T[k]][1];
      }
      const Eigen::Matrix2d& M = inverse_[t];
      const double p00 = x[1] - x[0], p01 = x[2] - x[0], p10 = y[1] - y[0], p11 = y[2] - y[0];
      const double j00 = p00 * M(0, 0) + p01 * M(1, 0), j01 = p00 * M(0, 1) + p01 * M(1, 1);
      const double j10 = p10 * M(0, 0) + p11 * M(1, 0), j11 = p10 * M(0, 1) + p11 * M(1, 1);
      const double D = j00 * j11 - j01 * j10, c = chi(D, eps);
      const double trace = j00 * j00 + j01 * j01 + j10 * j10 + j11 * j11;
      E += weight_[t] * ((1 - theta) * trace / c + theta * (D * D + 1.) / c);
      if(!gradient) continue;
      const double dc = chi_derivative(D, eps), w = weight_[t];
      // dE/dJ = w ((1 − θ)(2J/c − tr dc/c² cof) + θ (2D/c − (D² + 1) dc/c²) cof), cof = ∂D/∂J
      const double sj = w * (1 - theta) * 2. / c;
      const double sc = w * ((1 - theta) * (-trace / (c * c) * dc) + theta * (2. * D / c - (D * D + 1.) / (c * c) * dc));
      const double d00 = sj * j00 + sc * j11, d01 = sj * j01 - sc * j10;
      const double d10 = sj * j10 - sc * j01, d11 = sj * j11 + sc * j00;
      // dE/dP = dE/dJ S⁻ᵀ: its columns are the gradients at b and c, and a gets minus their sum
      const double g1x = d00 * M(0, 0) + d01 * M(0, 1), g1y = d10 * M(0, 0) + d11 * M(0, 1);
      const double g2x = d00 * M(1, 0) + d01 * M(1, 1), g2y = d10 * M(1, 0) + d11 * M(1, 1);
      add(*gradient, T[0], Eigen::Vector2d(-g1x - g2x, -g1y - g2y));
      add(*gradient, T[1], Eigen::Vector2d(g1x, g1y));
      add(*gradient, T[2], Eigen::Vector2d(g2x, g2y));
    }
    return E;
  }

private:
  void add(Eigen::VectorXd& g, int v, const Eigen::Vector2d& d) const
  {
    if(variable_[v] < 0) return;
    g[variable_[v]] += d[0];
    g[variable_[v] + 1] += d[1];
  }

  const Untangling_problem& p_;
  std::vector<Eigen::Matrix2d> inverse_;
  std::vector<double> weight_;
  std::vector<int> variable_;
  int n_ = 0;
};

// Limited-memory BFGS with a backtracking (Armijo) line search; returns the final energy.
inline double minimize(const Energy& E, Eigen::VectorXd& z, double eps, int max_iterations)
{
  const int memory = 7;
  std::deque<Eigen::VectorXd> S, Y;
  Eigen::VectorXd g, g_new;
  double e = E(z, eps, &g);
  for(int it = 0; it < max_iterations; ++it) {
    // two-loop recursion
    Eigen::VectorXd q = g;
    std::vector<double> alpha(S.size());
    for(int i = int(S.size()) - 1; i >= 0; --i) {
      alpha[i] = S[i].dot(q) / Y[i].dot(S[i]);
      q -= alpha[i] * Y[i];
    }
    if(!S.empty()) q *= S.back().dot(Y.back()) / Y.back().squaredNorm();
    for(std::size_t i = 0; i < S.size(); ++i) q += S[i] * (alpha[i] - Y[i].dot(q) / Y[i].dot(S[i]));
    Eigen::VectorXd d = -q;
    if(d.dot(g) >= 0) { d = -g; S.clear(); Y.clear(); }
    double step = 1, e_new = e;
    Eigen::VectorXd z_new;
    bool accepted = false;
    for(int k = 0; k < 40 && !accepted; ++k, step *= 0.5) {
      z_new = z + step * d;
      e_new = E(z_new, eps, &g_new);
      accepted = std::isfinite(e_new) && e_new <= e + 1e-4 * step * d.dot(g);
    }
    if(!accepted) break;
    const Eigen::VectorXd s = z_new - z, y = g_new - g;
    if(s.dot(y) > 1e-300) {
      S.push_back(s);
      Y.push_back(y);
      if(int(S.size()) > memory) { S.pop_front(); Y.pop_front(); }
    }
    const double decrease = e - e_new;
    z = z_new;
    g = g_new;
    e = e_new;
    if(decrease <= 1e-12 * std::abs(e)) break;
  }
  return e;
}

} // namespace untangling_detail

/// Untangles `p` in place; true when every triangle has a positive Jacobian determinant at the end
/// (the caller confirms with exact orientation predicates). The regularization ε follows the paper's
/// schedule, driven by the smallest determinant. With `stall_rounds` > 0 it gives up when that many
/// rounds in a row leave as many inverted triangles as before (a problem whose fixed outline admits
/// no untangling stalls instead of converging; the caller then tries a larger one), and with
/// `enough_inverted` > 0 it stops as soon as at most that many triangles are inverted (the last few
/// folds are cheaper to remove in a small problem around them).
inline bool untangle_triangulation_2(Untangling_problem& p, int max_rounds = 60, int iterations_per_round = 200,
                                     int stall_rounds = 0, std::size_t enough_inverted = 0)
{
  untangling_detail::Energy E(p);
  if(E.size() == 0) return false;
  Eigen::VectorXd z = E.variables(p.position);
  double D = E.min_determinant(z);
  double eps = std::sqrt(1e-8 + 0.04 * (std::min)(D, 0.) * (std::min)(D, 0.));
  double e_old = E(z, eps, nullptr);
  bool done = false;
  std::size_t fewest_inverted = E.inverted_triangles(z);
  int stalled = 0;
  for(int r = 0; r < max_rounds && !done; ++r) {
    const double e = untangling_detail::minimize(E, z, eps, iterations_per_round);
    D = E.min_determinant(z);
    if(D > 0 && r > 0) done = true;
    const std::size_t inverted = E.inverted_triangles(z);
    stalled = inverted < fewest_inverted ? 0 : stalled + 1;
    fewest_inverted = (std::min)(fewest_inverted, inverted);
    if(stall_rounds > 0 && stalled >= stall_rounds) break;
    if(!done && inverted <= enough_inverted) break;
    const double sigma = (std::max)(1. - e / e_old, 0.1);
    const double mu = (1. - sigma) * untangling_detail::chi(D, eps);
    eps = D < mu ? 2. * std::sqrt(mu * (mu - D)) : 1e-9;
    e_old = e;
  }
  E.scatter(z, p.position);
  return D > 0;
}

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_FOLDOVER_FREE_UNTANGLING_H
