// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_SPHERICAL_CONFORMAL_MAP_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_SPHERICAL_CONFORMAL_MAP_H

/// \file Spherical_conformal_map.h
/// Discrete conformal map of a closed genus-0 triangle mesh onto the unit sphere, its Möbius
/// normalization and landmark alignment by Möbius maps.
///
/// The map is the linear method of Choi, Lam and Lui, "FLASH: fast landmark aligned spherical
/// harmonic parameterization for genus-0 closed brain surfaces", SIAM J. Imaging Sci. 8(1), 2015:
/// a planar harmonic map with one "big" triangle as the boundary, an inverse stereographic
/// projection, a rescaling that shares the distortion between the two poles, and a quasi-conformal
/// correction of the cap around the big triangle with the Linear Beltrami Solver in the chart
/// centred at it. Every stage is a sparse symmetric positive definite solve.
///
/// The centring (the Möbius map, modulo rotations, that puts the weighted centre of mass of the
/// vertices at the origin) follows Baden, Crane and Kazhdan, "Möbius registration", SGP 2018:
/// Gauss–Newton over the hyperbolic translations of the unit ball.
///
/// Conventions: stereographic coordinates `z = (x + i y)/(1 − x_3)` (projection from the north pole
/// +z, the south pole goes to 0); the "south chart" `w = (x + i y)/(1 + x_3)` = `1/conj(z)` sends
/// the north pole to 0 and preserves the orientation of the outward-oriented sphere.

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

// ----------------------------------------------------------------------------------------------
// Small vector helpers
// ----------------------------------------------------------------------------------------------

namespace scm_detail {

using P3 = std::array<double, 3>;
inline P3 sub(const P3& a, const P3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double dot(const P3& a, const P3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline P3 cross(const P3& a, const P3& b)
{ return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
inline double norm(const P3& a) { return std::sqrt(dot(a, a)); }
inline P3 normalized(const P3& a) { const double n = norm(a); return {a[0] / n, a[1] / n, a[2] / n}; }
inline bool finite(const P3& a) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }

} // namespace scm_detail

// ----------------------------------------------------------------------------------------------
// Stereographic charts
// ----------------------------------------------------------------------------------------------

/// Stereographic projection from the north pole (+z): the south pole goes to 0, the north pole to ∞.
inline std::complex<double> to_plane(const std::array<double, 3>& x)
{ return std::complex<double>(x[0], x[1]) / (1. - x[2]); }

/// Inverse of `to_plane`: `(2 Re z, 2 Im z, |z|² − 1)/(1 + |z|²)`.
inline std::array<double, 3> to_sphere(std::complex<double> z)
{
  const double r2 = std::norm(z), s = 1. + r2;
  return {2. * z.real() / s, 2. * z.imag() / s, (r2 - 1.) / s};
}

/// Chart centred at the north pole, `w = (x + i y)/(1 + x_3) = 1/conj(to_plane(x))`; it preserves
/// the orientation of the outward-oriented sphere (`to_plane` reverses it).
inline std::complex<double> to_south_chart(const std::array<double, 3>& x)
{ return std::complex<double>(x[0], x[1]) / (1. + x[2]); }

/// Inverse of `to_south_chart`.
inline std::array<double, 3> from_south_chart(std::complex<double> w)
{
  const double r2 = std::norm(w), s = 1. + r2;
  return {2. * w.real() / s, 2. * w.imag() / s, (1. - r2) / s};
}

// ----------------------------------------------------------------------------------------------
// Stiffness matrices
// ----------------------------------------------------------------------------------------------

/// Cotan Laplacian `L_ij = −½(cot α_ij + cot β_ij)`, `L_ii = −Σ_j L_ij` (positive semi-definite) of
/// the triangulation `m` with vertex positions `p` (a planar one has `p[v][2] = 0`). Throws
/// `Invalid_input` on a face of zero area, whose cotangents are infinite.
inline Eigen::SparseMatrix<double> cotan_laplacian(const Indexed_mesh& m, const std::vector<std::array<double, 3>>& p)
{
  using namespace scm_detail;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(std::size_t(m.nf) * 12);
  for(int f = 0; f < m.nf; ++f)
    for(int k = 0; k < 3; ++k)
    {
      // the angle at corner k weighs the opposite edge (k+1, k+2)
      const int a = m.face_vertex(f, k), b = m.face_vertex(f, (k + 1) % 3), c = m.face_vertex(f, (k + 2) % 3);
      const P3 u = sub(p[b], p[a]), v = sub(p[c], p[a]);
      const double n = norm(cross(u, v));
      if(!(n > 0.)) throw Invalid_input("face " + std::to_string(f) + " has zero area (cotan Laplacian)");
      const double w = 0.5 * dot(u, v) / n;
      t.emplace_back(b, c, -w);
      t.emplace_back(c, b, -w);
      t.emplace_back(b, b, w);
      t.emplace_back(c, c, w);
    }
  Eigen::SparseMatrix<double> L(m.nv, m.nv);
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

/// Stiffness matrix of the Linear Beltrami Solver (Lui et al.; used by FLASH, Choi–Lam–Lui 2015) on
/// the planar triangulation `uv`: `K_jk = Σ_f |f| ∇φ_jᵀ A_f ∇φ_k` with
/// `A_f = [[α, β], [β, γ]]`, `α = (1 − 2Re μ + |μ|²)/(1 − |μ|²)`, `β = −2 Im μ/(1 − |μ|²)`,
/// `γ = (1 + 2Re μ + |μ|²)/(1 − |μ|²)`. Both coordinates of a map with Beltrami coefficient μ are
/// in its kernel on the free vertices. `∇φ_j` is the edge opposite to j rotated by +90°, divided by
/// twice the signed area, so `K` is the FEM integral and, for μ = 0, exactly the (positive
/// semi-definite) cotan Laplacian of `uv`; `det A_f = 1`, so `K` stays symmetric positive
/// semi-definite for any |μ| < 1, even on faces that `uv` flips.
/// Throws `Numerical_failure` on a face of zero area or with |μ| ≥ 1 (the caller's map is degenerate).
inline Eigen::SparseMatrix<double> linear_beltrami_matrix(const Indexed_mesh& m,
                                                          const std::vector<std::array<double, 2>>& uv,
                                                          const std::vector<std::complex<double>>& mu)
{
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(std::size_t(m.nf) * 9);
  for(int f = 0; f < m.nf; ++f)
  {
    const std::array<int, 3> v = {m.face_vertex(f, 0), m.face_vertex(f, 1), m.face_vertex(f, 2)};
    const double m2 = std::norm(mu[f]);
    if(!(m2 < 1.)) throw Numerical_failure("Beltrami coefficient of modulus >= 1 on face " + std::to_string(f));
    const double s = 1. - m2, al = (1. - 2. * mu[f].real() + m2) / s, be = -2. * mu[f].imag() / s,
                 ga = (1. + 2. * mu[f].real() + m2) / s;
    std::array<std::array<double, 2>, 3> g; // rotated opposite edges (2·signed area·∇φ)
    for(int k = 0; k < 3; ++k)
    {
      const auto& p = uv[v[(k + 1) % 3]];
      const auto& q = uv[v[(k + 2) % 3]];
      g[k] = {-(q[1] - p[1]), q[0] - p[0]};
    }
    const double area2 = std::abs(g[1][0] * g[2][1] - g[1][1] * g[2][0]); // twice the area
    if(!(area2 > 0.)) throw Numerical_failure("planar face " + std::to_string(f) + " has zero area (Beltrami solver)");
    for(int j = 0; j < 3; ++j)
      for(int k = 0; k < 3; ++k)
      {
        const double Ag0 = al * g[k][0] + be * g[k][1], Ag1 = be * g[k][0] + ga * g[k][1];
        t.emplace_back(v[j], v[k], (g[j][0] * Ag0 + g[j][1] * Ag1) / (2. * area2));
      }
  }
  Eigen::SparseMatrix<double> K(m.nv, m.nv);
  K.setFromTriplets(t.begin(), t.end());
  return K;
}

/// Per-face Beltrami coefficient of the piecewise-linear map from the planar triangulation `w` to the
/// triangulation `target` (3D positions): from the P1 gradients `f_x`, `f_y` of the target coordinates,
/// `E = |f_x|²`, `F = f_x·f_y`, `G = |f_y|²` and `μ = (E − G + 2iF)/(E + G + 2√(EG − F²))`. This uses the
/// pulled-back metric only, so it needs no orientation of the target; |μ| < 1 unless the target face is
/// degenerate. A planar face of zero area gives a non-finite value.
inline std::vector<std::complex<double>> beltrami_coefficient(const Indexed_mesh& m,
                                                              const std::vector<std::array<double, 2>>& w,
                                                              const std::vector<std::array<double, 3>>& target)
{
  std::vector<std::complex<double>> mu(m.nf);
  for(int f = 0; f < m.nf; ++f)
  {
    const int i = m.face_vertex(f, 0), j = m.face_vertex(f, 1), k = m.face_vertex(f, 2);
    const double xj = w[j][0] - w[i][0], yj = w[j][1] - w[i][1], xk = w[k][0] - w[i][0], yk = w[k][1] - w[i][1];
    const double D = xj * yk - xk * yj;
    double E = 0, F = 0, G = 0;
    for(int c = 0; c < 3; ++c)
    {
      const double dj = target[j][c] - target[i][c], dk = target[k][c] - target[i][c];
      const double fx = (dj * yk - dk * yj) / D, fy = (dk * xj - dj * xk) / D;
      E += fx * fx;
      F += fx * fy;
      G += fy * fy;
    }
    mu[f] = std::complex<double>(E - G, 2. * F) / (E + G + 2. * std::sqrt(std::max(0., E * G - F * F)));
  }
  return mu;
}

/// Solves `K x = 0` on the free vertices with `x = values` on the fixed ones (one column per
/// coordinate). The known columns go to the right-hand side instead of replacing rows, so the reduced
/// matrix stays symmetric positive definite and one LDLᵀ factorization serves every column.
/// Throws `Numerical_failure` if the factorization or the solve fails.
inline Eigen::MatrixXd solve_dirichlet(const Eigen::SparseMatrix<double>& K, const std::vector<char>& fixed,
                                       const Eigen::MatrixXd& values)
{
  const int n = static_cast<int>(K.rows());
  std::vector<int> row(n, -1);
  int nfree = 0;
  for(int v = 0; v < n; ++v)
    if(!fixed[v]) row[v] = nfree++;
  Eigen::MatrixXd x = values;
  if(nfree == 0) return x;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nfree, values.cols());
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(std::size_t(K.nonZeros()));
  for(int j = 0; j < K.outerSize(); ++j)
    for(Eigen::SparseMatrix<double>::InnerIterator it(K, j); it; ++it)
    {
      const int i = static_cast<int>(it.row());
      if(row[i] < 0) continue;
      if(row[j] >= 0) t.emplace_back(row[i], row[j], it.value());
      else rhs.row(row[i]) -= it.value() * values.row(j);
    }
  Eigen::SparseMatrix<double> A(nfree, nfree);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  if(ldlt.info() != Eigen::Success) throw Numerical_failure("sparse LDLT factorization failed (spherical map)");
  const Eigen::MatrixXd y = ldlt.solve(rhs);
  if(ldlt.info() != Eigen::Success) throw Numerical_failure("sparse LDLT solve failed (spherical map)");
  for(int v = 0; v < n; ++v)
    if(row[v] >= 0) x.row(v) = y.row(row[v]);
  return x;
}

// ----------------------------------------------------------------------------------------------
// Möbius centring (Baden–Crane–Kazhdan 2018)
// ----------------------------------------------------------------------------------------------

/// Puts every point exactly on the unit sphere (the projections are exact up to rounding only).
inline void renormalize(std::vector<std::array<double, 3>>& x)
{
  for(auto& p : x) p = scm_detail::normalized(p);
}

/// Barycentric vertex areas (a third of the area of each incident face) of `m` at the positions `p`:
/// the weights that make `mobius_center` independent of how the surface was sampled.
inline std::vector<double> barycentric_vertex_areas(const Indexed_mesh& m, const std::vector<std::array<double, 3>>& p)
{
  using namespace scm_detail;
  std::vector<double> a(m.nv, 0.);
  for(int f = 0; f < m.nf; ++f)
  {
    const int i = m.face_vertex(f, 0), j = m.face_vertex(f, 1), k = m.face_vertex(f, 2);
    const double s = norm(cross(sub(p[j], p[i]), sub(p[k], p[i]))) / 6.;
    a[i] += s;
    a[j] += s;
    a[k] += s;
  }
  return a;
}

/// Orientation-preserving isometry of the unit ball ("Möbius addition") sending 0 to `a` (|a| < 1):
/// `φ_a(x) = ((1 + 2⟨a,x⟩ + |x|²) a + (1 − |a|²) x)/(1 + 2⟨a,x⟩ + |a|²|x|²)`. It maps the sphere onto
/// itself as a Möbius transformation, so conformality and face orientation are kept.
inline std::array<double, 3> ball_translation(const std::array<double, 3>& a, const std::array<double, 3>& x)
{
  using scm_detail::dot;
  const double ax = dot(a, x), a2 = dot(a, a), x2 = dot(x, x);
  const double p = 1. + 2. * ax + x2, q = 1. - a2, d = 1. + 2. * ax + a2 * x2;
  return {(p * a[0] + q * x[0]) / d, (p * a[1] + q * x[1]) / d, (p * a[2] + q * x[2]) / d};
}

/// Weighted centre of mass `Σ m_v x_v / Σ m_v`.
inline Eigen::Vector3d weighted_centroid(const std::vector<std::array<double, 3>>& x, const std::vector<double>& w)
{
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double s = 0;
  for(std::size_t v = 0; v < x.size(); ++v)
  {
    c += w[v] * Eigen::Vector3d(x[v][0], x[v][1], x[v][2]);
    s += w[v];
  }
  return c / s;
}

/// Applies the Möbius map (modulo rotations) that moves the weighted centre of mass of the points `x`
/// (on the unit sphere) to the origin, which removes the 3 non-rotational degrees of freedom of a
/// conformal sphere map. Gauss–Newton over the ball translations: at the identity the centroid moves
/// by `2 J a` with `J = I − Σ m_v x_v x_vᵀ/Σ m_v`, so the step is `a = −½ J⁻¹ c`, damped to length
/// `tanh(min(|a|, 0.8))` so that every step stays well inside the ball. Stops at `|c| < tolerance` or
/// after `max_iterations`; the points are put back exactly on the sphere at the end.
inline void mobius_center(std::vector<std::array<double, 3>>& x, const std::vector<double>& weights,
                          double tolerance = 5e-5, int max_iterations = 100)
{
  if(weights.size() != x.size()) throw Invalid_input("mobius_center: one weight per point is needed");
  for(int it = 0; it < max_iterations; ++it)
  {
    const Eigen::Vector3d c = weighted_centroid(x, weights);
    if(!(c.norm() >= tolerance)) break; // also stops on NaN
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    double s = 0;
    for(std::size_t v = 0; v < x.size(); ++v)
    {
      const Eigen::Vector3d p(x[v][0], x[v][1], x[v][2]);
      M += weights[v] * p * p.transpose();
      s += weights[v];
    }
    const Eigen::Matrix3d J = Eigen::Matrix3d::Identity() - M / s;
    Eigen::Vector3d a = -0.5 * J.fullPivLu().solve(c);
    if(!a.allFinite()) a = -0.5 * c; // mass on a line: fall back to a gradient step
    const double len = a.norm();
    if(!(len > 0.)) break;
    a *= std::tanh(std::min(len, 0.8)) / len;
    const std::array<double, 3> aa = {a[0], a[1], a[2]};
    for(auto& p : x) p = ball_translation(aa, p);
  }
  renormalize(x);
}

// ----------------------------------------------------------------------------------------------
// Spherical conformal map (Choi–Lam–Lui 2015)
// ----------------------------------------------------------------------------------------------

/// Throws `Invalid_input` unless `m` is one closed connected surface of Euler characteristic 2 with
/// no isolated vertex: only then does a conformal map onto the sphere exist.
inline void require_closed_genus_zero(const Indexed_mesh& m)
{
  for(int h = 0; h < 2 * m.ne; ++h)
    if(m.is_border(h)) throw Invalid_input("spherical map: the mesh has a boundary (it must be closed)");
  for(int v = 0; v < m.nv; ++v)
    if(m.vertex_out[v] < 0) throw Invalid_input("spherical map: vertex " + std::to_string(v) + " is isolated");
  if(m.number_of_components != 1)
    throw Invalid_input("spherical map: the mesh has " + std::to_string(m.number_of_components) + " components");
  const int chi = m.nv - m.ne + m.nf;
  if(chi != 2)
    throw Invalid_input("spherical map: Euler characteristic " + std::to_string(chi) + " (genus 0 needs 2)");
}

/// The face whose edge lengths are closest to equal (smallest `Σ_i |l_i/(l_1+l_2+l_3) − 1/3|`): a
/// well-shaped big triangle keeps the harmonic map away from degenerate corners.
inline int most_regular_face(const Indexed_mesh& m)
{
  int best = 0;
  double best_score = std::numeric_limits<double>::infinity();
  for(int f = 0; f < m.nf; ++f)
  {
    std::array<double, 3> l;
    for(int k = 0; k < 3; ++k) l[k] = m.edge_length(Indexed_mesh::edge(m.face_he[f][k]));
    const double s = l[0] + l[1] + l[2];
    const double score = std::abs(l[0] / s - 1. / 3) + std::abs(l[1] / s - 1. / 3) + std::abs(l[2] / s - 1. / 3);
    if(score < best_score) { best_score = score; best = f; }
  }
  return best;
}

/// Harmonic map of the mesh minus the face `big` into the plane, with the corners of `big` fixed at a
/// triangle similar to it (0, 1 and its third corner above the real axis, so that the final sphere is
/// positively oriented); the result is centred (`z − mean z`).
inline std::vector<std::complex<double>> planar_harmonic_map(const Indexed_mesh& m, int big)
{
  using namespace scm_detail;
  const int a = m.face_vertex(big, 0), b = m.face_vertex(big, 1), c = m.face_vertex(big, 2);
  const P3 ab = sub(m.point[b], m.point[a]), ac = sub(m.point[c], m.point[a]);
  const double angle = std::atan2(norm(cross(ab, ac)), dot(ab, ac));
  const std::complex<double> zc = std::polar(norm(ac) / norm(ab), angle);
  std::vector<char> fixed(m.nv, 0);
  Eigen::MatrixXd values = Eigen::MatrixXd::Zero(m.nv, 2);
  fixed[a] = fixed[b] = fixed[c] = 1;
  values(b, 0) = 1.;
  values(c, 0) = zc.real();
  values(c, 1) = zc.imag();
  const Eigen::MatrixXd x = solve_dirichlet(cotan_laplacian(m, m.point), fixed, values);
  const Eigen::RowVector2d mean = x.colwise().mean();
  std::vector<std::complex<double>> z(m.nv);
  for(int v = 0; v < m.nv; ++v) z[v] = std::complex<double>(x(v, 0) - mean[0], x(v, 1) - mean[1]);
  return z;
}

/// Rescales the planar map so that the big triangle in the `z` chart and the innermost face (the one
/// nearest z = 0) in the south chart `w = 1/conj(z)` get the same size: this shares the distortion of
/// the inverse stereographic projection evenly between the two poles.
inline void balance_pole_scales(const Indexed_mesh& m, int big, std::vector<std::complex<double>>& z)
{
  auto mean_edge = [&](int f, auto chart) {
    double s = 0;
    for(int k = 0; k < 3; ++k) s += std::abs(chart(m.face_vertex(f, k)) - chart(m.face_vertex(f, (k + 1) % 3)));
    return s / 3.;
  };
  int inner = -1;
  double best = std::numeric_limits<double>::infinity();
  for(int f = 0; f < m.nf; ++f)
  {
    const double r = std::abs(z[m.face_vertex(f, 0)]) + std::abs(z[m.face_vertex(f, 1)]) + std::abs(z[m.face_vertex(f, 2)]);
    if(f != big && r < best) { best = r; inner = f; }
  }
  const double north = mean_edge(big, [&](int v) { return z[v]; });
  const double south = mean_edge(inner, [&](int v) { return to_south_chart(to_sphere(z[v])); });
  const double scale = std::sqrt(north * south) / north;
  if(!std::isfinite(scale) || !(scale > 0.)) return; // degenerate measurement: keep the map as it is
  for(auto& q : z) q *= scale;
}

/// Number of faces `f` with `det[x_i, x_j, x_k] ≤ 0` (flipped or degenerate on the sphere). The
/// determinant is evaluated as `det[x_i, x_j − x_i, x_k − x_i]`: the same value, but without the
/// cancellation that makes the sign of the plain triple product noise on the tiny faces of a crowded
/// region (edges below ~1e-8).
inline int count_flipped_faces(const Indexed_mesh& m, const std::vector<std::array<double, 3>>& x)
{
  using namespace scm_detail;
  int n = 0;
  for(int f = 0; f < m.nf; ++f)
  {
    const P3& a = x[m.face_vertex(f, 0)];
    if(!(dot(a, cross(sub(x[m.face_vertex(f, 1)], a), sub(x[m.face_vertex(f, 2)], a))) > 0.)) ++n;
  }
  return n;
}

/// One Beltrami correction of the cap around the big triangle (north pole) with `fixnum` vertices of
/// lowest z pinned at their south-chart positions: the map w → surface has coefficient μ, the LBS map
/// g with the same μ makes surface → g conformal. Returns false if the result is not finite or the
/// solve failed.
inline bool south_pole_correction(const Indexed_mesh& m, const std::vector<std::array<double, 3>>& sphere,
                                  int fixnum, std::vector<std::array<double, 3>>& out)
{
  std::vector<int> order(m.nv);
  std::iota(order.begin(), order.end(), 0);
  fixnum = std::min(fixnum, m.nv);
  std::nth_element(order.begin(), order.begin() + (fixnum - 1), order.end(),
                   [&](int u, int v) { return sphere[u][2] < sphere[v][2]; });
  std::vector<char> fixed(m.nv, 0);
  for(int i = 0; i < fixnum; ++i) fixed[order[i]] = 1;
  std::vector<std::array<double, 2>> w(m.nv);
  Eigen::MatrixXd values(m.nv, 2);
  for(int v = 0; v < m.nv; ++v)
  {
    const std::complex<double> q = to_south_chart(sphere[v]);
    w[v] = {q.real(), q.imag()};
    values(v, 0) = q.real();
    values(v, 1) = q.imag();
  }
  Eigen::MatrixXd g;
  try {
    g = solve_dirichlet(linear_beltrami_matrix(m, w, beltrami_coefficient(m, w, m.point)), fixed, values);
  } catch(const Numerical_failure&) {
    return false;
  }
  if(!g.allFinite()) return false;
  out.resize(m.nv);
  for(int v = 0; v < m.nv; ++v) out[v] = from_south_chart(std::complex<double>(g(v, 0), g(v, 1)));
  return true;
}

/// Steps 3–6 of Choi–Lam–Lui with the big triangle `big`: planar harmonic map, pole balancing,
/// inverse stereographic projection, south-pole Beltrami correction. The correction pins the
/// round(n/10) (at least 3) lowest vertices, then 5 times more if that attempt fails; an attempt is
/// kept only if it is finite and flips no more faces than the uncorrected map, otherwise the
/// uncorrected (step-5) map is returned.
inline std::vector<std::array<double, 3>> spherical_map_with_big_triangle(const Indexed_mesh& m, int big)
{
  std::vector<std::complex<double>> z = planar_harmonic_map(m, big);
  balance_pole_scales(m, big, z);
  std::vector<std::array<double, 3>> sphere(m.nv);
  for(int v = 0; v < m.nv; ++v) sphere[v] = to_sphere(z[v]);
  for(const auto& p : sphere)
    if(!scm_detail::finite(p)) throw Numerical_failure("spherical map: the planar harmonic map is not finite");
  renormalize(sphere);
  const int fix0 = std::max(static_cast<int>(std::lround(m.nv / 10.)), 3);
  std::vector<std::array<double, 3>> corrected;
  for(int fixnum : {fix0, 5 * fix0})
  {
    if(!south_pole_correction(m, sphere, fixnum, corrected)) continue;
    renormalize(corrected);
    if(count_flipped_faces(m, corrected) <= count_flipped_faces(m, sphere)) return corrected;
  }
  return sphere;
}

/// A big triangle for a second attempt: the face where the centred map `x` is the least compressed
/// (largest ratio of image area to surface area), weighted by its shape quality. Elongated shapes
/// crowd the region far from the big triangle exponentially in its distance; starting from the least
/// compressed region shortens the longest such distance, which keeps the far end further above the
/// rounding level (a heuristic: it helps on moderately crowded inputs, not on extreme ones).
inline int least_compressed_face(const Indexed_mesh& m, const std::vector<std::array<double, 3>>& x)
{
  using namespace scm_detail;
  int best = 0;
  double best_score = -1;
  for(int f = 0; f < m.nf; ++f)
  {
    const int i = m.face_vertex(f, 0), j = m.face_vertex(f, 1), k = m.face_vertex(f, 2);
    const double a = norm(cross(sub(m.point[j], m.point[i]), sub(m.point[k], m.point[i])));
    const double b = norm(cross(sub(x[j], x[i]), sub(x[k], x[i])));
    double l2 = 0;
    for(int e = 0; e < 3; ++e) l2 += std::pow(m.edge_length(Indexed_mesh::edge(m.face_he[f][e])), 2);
    const double quality = 2. * std::sqrt(3.) * a / l2; // 1 for an equilateral triangle
    const double score = quality * b / a;
    if(score > best_score) { best_score = score; best = f; }
  }
  return best;
}

/// Conformal map of the closed genus-0 mesh `m` onto the unit sphere (Choi–Lam–Lui 2015), one point
/// per vertex, `|x| = 1`, faces positively oriented (`det[x_i, x_j, x_k] > 0`) for a good mesh. The
/// result is defined up to a Möbius map; see `mobius_center`. The big triangle is the most regular
/// face; if the result flips faces (typically crowding on an elongated shape), a second big triangle
/// is taken where the first map is least compressed, and the map with fewer flipped faces is
/// returned. Callers needing a bijection must still check `count_flipped_faces`.
/// Throws `Invalid_input` if `m` is not closed genus 0 (or has a face of zero area),
/// `Numerical_failure` if the harmonic map's factorization fails or gives non-finite values.
inline std::vector<std::array<double, 3>> spherical_conformal_map(const Indexed_mesh& m)
{
  require_closed_genus_zero(m);
  const int big = most_regular_face(m);
  std::vector<std::array<double, 3>> x = spherical_map_with_big_triangle(m, big);
  const int flipped = count_flipped_faces(m, x);
  if(flipped == 0) return x;
  std::vector<std::array<double, 3>> centred = x;
  mobius_center(centred, barycentric_vertex_areas(m, m.point));
  const int big2 = least_compressed_face(m, centred);
  if(big2 == big) return x;
  try {
    std::vector<std::array<double, 3>> y = spherical_map_with_big_triangle(m, big2);
    return count_flipped_faces(m, y) < flipped ? y : x;
  } catch(const Numerical_failure&) {
    return x; // the first attempt stands
  }
}

// ----------------------------------------------------------------------------------------------
// Möbius maps of the extended plane and landmark alignment
// ----------------------------------------------------------------------------------------------

/// The Möbius map `z ↦ (a z + b)/(c z + d)` of the extended complex plane (normalized `ad − bc = 1`
/// by the constructors below).
struct Mobius_transform
{
  std::complex<double> a{1.}, b{0.}, c{0.}, d{1.};
  /// the image of a finite `z` (∞ if `c z + d = 0`)
  std::complex<double> operator()(std::complex<double> z) const { return (a * z + b) / (c * z + d); }
  /// the inverse map (the adjugate matrix; same determinant)
  Mobius_transform inverse() const { return {d, -b, -c, a}; }
};

/// Composition `s ∘ t` (the product of the 2×2 matrices).
inline Mobius_transform operator*(const Mobius_transform& s, const Mobius_transform& t)
{ return {s.a * t.a + s.b * t.c, s.a * t.b + s.b * t.d, s.c * t.a + s.d * t.c, s.c * t.b + s.d * t.d}; }

/// Scales the coefficients to `ad − bc = 1`; throws `Invalid_input` on a singular (constant) map.
inline Mobius_transform unit_determinant(Mobius_transform t)
{
  const std::complex<double> det = t.a * t.d - t.b * t.c;
  if(!(std::abs(det) > 0.) || !std::isfinite(std::abs(det)))
    throw Invalid_input("Möbius map: singular coefficients (coincident or infinite landmarks)");
  const std::complex<double> s = std::sqrt(det);
  return {t.a / s, t.b / s, t.c / s, t.d / s};
}

/// The map sending p1, p2, p3 to 0, 1, ∞ (cross ratio): `((z − p1)(p2 − p3))/((z − p3)(p2 − p1))`.
inline Mobius_transform cross_ratio_map(const std::array<std::complex<double>, 3>& p)
{ return {p[1] - p[2], -p[0] * (p[1] - p[2]), p[1] - p[0], -p[2] * (p[1] - p[0])}; }

/// The unique Möbius map sending `p[k]` to `q[k]` (k = 0, 1, 2), `C_q⁻¹ ∘ C_p` with the cross-ratio
/// maps; throws `Invalid_input` if two points of `p` or of `q` coincide.
inline Mobius_transform mobius_from_three(const std::array<std::complex<double>, 3>& p,
                                          const std::array<std::complex<double>, 3>& q)
{ return unit_determinant(unit_determinant(cross_ratio_map(q)).inverse() * unit_determinant(cross_ratio_map(p))); }

/// Least-squares Möbius map with `T(p_k) ≈ q_k` for K ≥ 3 pairs: `(a p + b) − q (c p + d) = 0` is linear
/// in `(a, b, c, d) ∈ ℂ⁴`; the right singular vector of the smallest singular value of the K×4 system
/// (rows scaled to unit length, points first centred and scaled so that the system is well conditioned)
/// minimizes the algebraic residual, and is exact on exact Möbius data. Normalized to `ad − bc = 1`.
inline Mobius_transform mobius_least_squares(const std::vector<std::complex<double>>& p,
                                             const std::vector<std::complex<double>>& q)
{
  const std::size_t K = p.size();
  if(K < 3 || q.size() != K) throw Invalid_input("Möbius least squares: at least 3 pairs of points are needed");
  // similarity normalization N(z) = (z − centre)/scale of each point set
  auto normalizer = [K](const std::vector<std::complex<double>>& z) {
    std::complex<double> m = 0.;
    for(const auto& v : z) m += v;
    m /= double(K);
    double s = 0;
    for(const auto& v : z) s += std::abs(v - m);
    s = s > 0. ? s / double(K) : 1.;
    return Mobius_transform{1., -m, 0., s};
  };
  const Mobius_transform Np = normalizer(p), Nq = normalizer(q);
  Eigen::MatrixXcd A(K, 4);
  for(std::size_t k = 0; k < K; ++k)
  {
    const std::complex<double> x = Np(p[k]), y = Nq(q[k]);
    A.row(k) << x, 1., -y * x, -y;
    A.row(k) /= A.row(k).norm();
  }
  if(!A.allFinite()) throw Invalid_input("Möbius least squares: a landmark is not finite");
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXcd h = svd.matrixV().col(3);
  return unit_determinant(Nq.inverse() * Mobius_transform{h[0], h[1], h[2], h[3]} * Np);
}

/// Applies `t` to a point of the unit sphere through homogeneous coordinates `[u0 : u1]` of its
/// stereographic coordinate, so that points at or near the north pole (z = ∞) need no special case.
inline std::array<double, 3> apply_on_sphere(const Mobius_transform& t, const std::array<double, 3>& x)
{
  // z = (x + iy)/(1 − x3) = (1 + x3)/(x − iy): take the better conditioned quotient
  const std::complex<double> u0 = x[2] <= 0. ? std::complex<double>(x[0], x[1]) : std::complex<double>(1. + x[2], 0.);
  const std::complex<double> u1 = x[2] <= 0. ? std::complex<double>(1. - x[2], 0.) : std::complex<double>(x[0], -x[1]);
  const std::complex<double> U0 = t.a * u0 + t.b * u1, U1 = t.c * u0 + t.d * u1;
  const std::complex<double> r = U0 * std::conj(U1);
  const double n0 = std::norm(U0), n1 = std::norm(U1), s = n0 + n1;
  return {2. * r.real() / s, 2. * r.imag() / s, (n0 - n1) / s};
}

/// A rotation that sends the direction farthest from all the `points` (among the antipode of their
/// centroid, the six axis directions and the antipodes of the points) to the north pole, so that no
/// landmark lands near z = ∞ in the stereographic plane.
inline Eigen::Matrix3d rotation_away_from(const std::vector<std::array<double, 3>>& points)
{
  std::vector<Eigen::Vector3d> candidates;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for(const auto& p : points) c += Eigen::Vector3d(p[0], p[1], p[2]);
  if(c.norm() > 1e-9 * double(points.size())) candidates.push_back(-c.normalized());
  for(int i = 0; i < 3; ++i)
  {
    candidates.push_back(Eigen::Vector3d::Unit(i));
    candidates.push_back(-Eigen::Vector3d::Unit(i));
  }
  for(const auto& p : points) candidates.push_back(-Eigen::Vector3d(p[0], p[1], p[2]).normalized());
  Eigen::Vector3d best = candidates.front();
  double best_gap = -1;
  for(const auto& n : candidates)
  {
    double gap = std::numeric_limits<double>::infinity();
    for(const auto& p : points) gap = std::min(gap, (n - Eigen::Vector3d(p[0], p[1], p[2])).norm());
    if(gap > best_gap + 1e-12) { best_gap = gap; best = n; }
  }
  return Eigen::Quaterniond::FromTwoVectors(best, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

/// Moves the sphere points `x` by the Möbius map that sends the landmarks `x[landmarks[k]]` onto
/// `targets[k]` (exactly for 3 landmarks, in the least-squares sense for more). Both sets are first
/// rotated so that the north pole is far from every landmark (ideally their centroid sits at the
/// south pole): the fit then works on finite, well-scaled stereographic coordinates. The returned
/// points are on the unit sphere. Throws `Invalid_input` on fewer than 3 landmarks or mismatched sizes.
inline std::vector<std::array<double, 3>> align_sphere_landmarks(const std::vector<std::array<double, 3>>& x,
                                                                 const std::vector<int>& landmarks,
                                                                 const std::vector<std::array<double, 3>>& targets)
{
  const std::size_t K = landmarks.size();
  if(K < 3 || targets.size() != K) throw Invalid_input("landmark alignment: at least 3 landmarks, one target each");
  std::vector<std::array<double, 3>> all(targets);
  for(int i : landmarks)
  {
    if(i < 0 || std::size_t(i) >= x.size()) throw Invalid_input("landmark alignment: landmark index out of range");
    all.push_back(x[i]);
  }
  const Eigen::Matrix3d R = rotation_away_from(all);
  auto rotate = [](const Eigen::Matrix3d& M, const std::array<double, 3>& p) {
    const Eigen::Vector3d r = M * Eigen::Vector3d(p[0], p[1], p[2]);
    return std::array<double, 3>{r[0], r[1], r[2]};
  };
  std::vector<std::complex<double>> p(K), q(K);
  for(std::size_t k = 0; k < K; ++k)
  {
    p[k] = to_plane(rotate(R, x[landmarks[k]]));
    q[k] = to_plane(rotate(R, targets[k]));
  }
  const Mobius_transform T =
    K == 3 ? mobius_from_three({p[0], p[1], p[2]}, {q[0], q[1], q[2]}) : mobius_least_squares(p, q);
  const Eigen::Matrix3d Rt = R.transpose();
  std::vector<std::array<double, 3>> y(x.size());
  for(std::size_t v = 0; v < x.size(); ++v) y[v] = rotate(Rt, apply_on_sphere(T, rotate(R, x[v])));
  renormalize(y);
  return y;
}

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_SPHERICAL_CONFORMAL_MAP_H
