// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_TRIANGULAR_BSPLINE_2_H
#define CGAL_MANIFOLD_SPLINES_TRIANGULAR_BSPLINE_2_H

/// \file Triangular_bspline_2.h
/// Planar triangular B-splines (Dahmen-Micchelli-Seidel simplex splines with knot clouds) over an
/// arbitrary planar triangulation: the spline engine that the manifold and polycube splines evaluate
/// chart by chart.

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/internal/Convex_clipping.h>
#include <CGAL/Manifold_splines/internal/Exact_predicates_2.h>
#include <CGAL/Manifold_splines/internal/Multi_indices.h>
#include <CGAL/Manifold_splines/internal/Simplex_spline.h>

#include <CGAL/Exact_rational.h>
#include <CGAL/number_utils.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// Options of the automatic, deterministic knot-cloud placement of `Triangular_bspline_2`.
///
/// The extra knots \f$t_{i,1..n}\f$ of vertex \f$v_i\f$ are placed at uniformly random angles and at
/// radii uniform in \f$[\,\texttt{min\_radius\_fraction}\cdot\rho_i,\ \rho_i]\f$, with
/// \f$\rho_i = \texttt{radius\_factor}\f$ times the smallest inradius of the triangles incident to
/// \f$v_i\f$. Clouds of triangles whose configuration fails the conditions are resampled.
struct Knot_cloud_options
{
  /// cloud radius relative to the smallest incident inradius
  double radius_factor = 0.1;
  /// smallest knot radius relative to the cloud radius
  double min_radius_fraction = 0.3;
  /// seed of the (platform-independent) pseudo-random generator
  std::uint64_t seed = 1;
  /// number of resampling rounds before giving up with `Invalid_knot_configuration`
  int max_attempts = 100;
  /// Also require the strong form of the edge condition (ALGORITHMS.md 4.3 (III)): for *all*
  /// \f$r, s \le n\f$ the line through \f$t_{i,r}, t_{j,s}\f$ separates the inner regions of the two
  /// triangles of an interior edge. Its restriction to \f$r + s \le n\f$ follows from (I)-(II); the
  /// strong form is not necessary for partition of unity (the worked example of 4.7 violates it), so
  /// it is off by default.
  bool strict_edge_condition = false;
};

} // namespace Manifold_splines

/// \ingroup PkgManifoldSplinesRef
///
/// A triangular B-spline (DMS spline) of degree \f$n\f$, \f$1 \le n \le 5\f$, over a planar
/// triangulation, with values in \f$\mathbb{R}^d\f$:
/// \f[ F(x) = \sum_I \sum_{|\beta| = n} c_{I,\beta}\, N^I_\beta(x), \qquad
///     N^I_\beta = |\det \Delta^I_\beta|\; M(x \mid V^I_\beta), \f]
/// where every vertex \f$v_i\f$ carries a knot cloud \f$t_{i,0} = v_i, t_{i,1}, \dots, t_{i,n}\f$,
/// \f$V^I_\beta\f$ collects the first \f$\beta_m + 1\f$ knots of the cloud of the m-th vertex of
/// \f$I\f$ and \f$\Delta^I_\beta\f$ is the triangle of their last knots (ALGORITHMS.md 4.2).
///
/// Evaluation uses the B-patch recurrence (a de Casteljau scheme with varying triangles) wherever
/// the point lies in the inner region \f$\Omega_I = \bigcap_{|\beta| \le n} \Delta^I_\beta\f$ of its
/// triangle, and the memoised simplex-spline recurrence elsewhere. Point location and the base case
/// of the recurrence use exact predicates and a fixed half-open rule, so every point of the domain
/// belongs to exactly one triangle. Arithmetic is done in a local frame per triangle, so the result
/// is invariant under translations of the whole configuration to ~1e-12.
///
/// \tparam GeomTraits a model of `Kernel` (its `Point_2` and `FT` are used at the interface;
///         the engine computes in `double`)
/// \tparam Dimension the dimension \f$d\f$ of the values (1 for functions, 3 for surfaces)
///
/// Thread safety: const member functions may be called concurrently (scratch memory is thread local).
template <class GeomTraits, int Dimension = 1>
class Triangular_bspline_2
{
public:
  /// \name Types
  /// @{
  typedef GeomTraits Geom_traits;
  typedef typename GeomTraits::FT FT;
  typedef typename GeomTraits::Point_2 Point_2;
  /// a value of the spline
  typedef Eigen::Matrix<double, Dimension, 1> Value;
  /// a domain triangle: three counter-clockwise vertex indices
  typedef std::array<std::size_t, 3> Triangle;
  /// a multi-index \f$\beta\f$; entry m refers to the m-th vertex of the triangle
  typedef std::array<int, 3> Multi_index;
  /// value and derivatives; entries beyond the requested order are zero
  struct Jet
  {
    Value value = Value::Zero(), dx = Value::Zero(), dy = Value::Zero();
    Value dxx = Value::Zero(), dxy = Value::Zero(), dyy = Value::Zero();
  };
  /// a non-zero basis function \f$N^I_\beta\f$ at a point, with derivatives
  struct Basis_value
  {
    std::size_t index;
    double value, dx, dy, dxx, dxy, dyy;
  };
  /// @}

  static constexpr int dimension = Dimension;
  static constexpr int max_degree = 5;

  /// \name Construction
  /// @{

  /// builds the spline space with automatic, deterministic knot clouds that satisfy the
  /// configuration conditions; control points are zero.
  /// \throws Manifold_splines::Invalid_input for a bad triangulation or degree,
  ///         Manifold_splines::Invalid_knot_configuration if no valid clouds are found
  Triangular_bspline_2(const std::vector<Point_2>& vertices, const std::vector<Triangle>& triangles, int degree,
                       const Manifold_splines::Knot_cloud_options& options = Manifold_splines::Knot_cloud_options())
  {
    init_domain(vertices, triangles, degree);
    place_clouds(options);
    finish();
  }

  /// builds the spline space with user-given knot clouds: `knot_clouds[v]` has `degree + 1` points
  /// and `knot_clouds[v][0]` equals `vertices[v]`.
  /// \throws Manifold_splines::Invalid_knot_configuration naming the triangle and multi-index that
  ///         fail the conditions of ALGORITHMS.md 4.3
  Triangular_bspline_2(const std::vector<Point_2>& vertices, const std::vector<Triangle>& triangles, int degree,
                       const std::vector<std::vector<Point_2>>& knot_clouds)
  {
    init_domain(vertices, triangles, degree);
    if(knot_clouds.size() != vertices.size())
      throw Manifold_splines::Invalid_input("Triangular_bspline_2: " + std::to_string(knot_clouds.size()) +
                                            " knot clouds given for " + std::to_string(vertices.size()) + " vertices");
    clouds_.assign(vertices.size(), {});
    for(std::size_t v = 0; v < vertices.size(); ++v) {
      if(int(knot_clouds[v].size()) != n_ + 1)
        throw Manifold_splines::Invalid_input("Triangular_bspline_2: knot cloud of vertex " + std::to_string(v) + " has " +
                                              std::to_string(knot_clouds[v].size()) + " knots, expected degree+1 = " +
                                              std::to_string(n_ + 1));
      for(int r = 0; r <= n_; ++r) {
        const Point2d p = to_point2d(knot_clouds[v][r], "knot " + std::to_string(r) + " of vertex " + std::to_string(v));
        clouds_[v].push_back(p);
      }
      if(clouds_[v][0].x != verts_[v].x || clouds_[v][0].y != verts_[v].y)
        throw Manifold_splines::Invalid_input("Triangular_bspline_2: the first knot of the cloud of vertex " +
                                              std::to_string(v) + " must be the vertex itself");
    }
    build_triangle_data();
    for(std::size_t t = 0; t < tris_.size(); ++t) {
      Failure f = check_triangle(t);
      if(f.failed) throw Manifold_splines::Invalid_knot_configuration(f.message, t, f.beta);
    }
    finish();
  }
  /// @}

  /// \name Access
  /// @{
  int degree() const { return n_; }
  std::size_t number_of_vertices() const { return verts_.size(); }
  std::size_t number_of_triangles() const { return tris_.size(); }
  const std::vector<Point_2>& vertices() const { return user_vertices_; }
  const std::vector<Triangle>& triangles() const { return tris_; }
  /// the knot cloud of vertex `v` (`degree() + 1` points, the vertex first)
  std::vector<Point_2> knot_cloud(std::size_t v) const
  {
    std::vector<Point_2> out;
    for(const Point2d& p : clouds_.at(v)) out.push_back(Point_2(FT(p.x), FT(p.y)));
    return out;
  }
  /// number of basis functions \f$F\,(n+1)(n+2)/2\f$
  std::size_t number_of_basis_functions() const { return tris_.size() * nb_; }
  /// number of basis functions per triangle \f$(n+1)(n+2)/2\f$
  std::size_t basis_functions_per_triangle() const { return nb_; }
  /// global index of \f$N^I_\beta\f$ (and of its control point)
  std::size_t basis_index(std::size_t triangle, const Multi_index& beta) const
  {
    if(triangle >= tris_.size() || beta[0] < 0 || beta[1] < 0 || beta[2] < 0 || beta[0] + beta[1] + beta[2] != n_)
      throw Manifold_splines::Invalid_input("Triangular_bspline_2::basis_index: no basis function (triangle " +
                                            std::to_string(triangle) + ", beta " + to_string(beta) + ")");
    return triangle * nb_ + Manifold_splines::internal::multi_index_rank(beta);
  }
  /// inverse of `basis_index()`
  std::pair<std::size_t, Multi_index> basis_function_of(std::size_t index) const
  {
    if(index >= number_of_basis_functions())
      throw Manifold_splines::Invalid_input("Triangular_bspline_2: basis index " + std::to_string(index) + " out of range");
    return {index / nb_, betas_[index % nb_]};
  }
  /// Whether a vertex of `triangle` lies on the boundary of the triangulation. The basis is complete
  /// (partition of unity, polynomial reproduction) on triangles that do not touch the boundary; near
  /// the boundary the supports of the missing outside triangles are absent (ALGORITHMS.md 4.6), so
  /// a spline meant to cover a region needs one ring of extra triangles around it.
  bool touches_boundary(std::size_t triangle) const
  {
    check_triangle_index(triangle);
    for(int m = 0; m < 3; ++m)
      if(boundary_vertex_[tris_[triangle][m]]) return true;
    return false;
  }
  /// the multi-indices of order `degree()` in local order
  const std::vector<Multi_index>& multi_indices() const { return betas_; }
  /// @}

  /// \name Control points
  /// @{
  void set_control_points(const std::vector<Value>& c)
  {
    if(c.size() != number_of_basis_functions())
      throw Manifold_splines::Invalid_input("Triangular_bspline_2::set_control_points: " + std::to_string(c.size()) +
                                            " control points given, " + std::to_string(number_of_basis_functions()) +
                                            " expected");
    for(std::size_t i = 0; i < c.size(); ++i)
      if(!c[i].allFinite())
        throw Manifold_splines::Invalid_input("Triangular_bspline_2::set_control_points: control point " +
                                              std::to_string(i) + " is not finite");
    cps_ = c;
  }
  const std::vector<Value>& control_points() const { return cps_; }
  Value& control_point(std::size_t triangle, const Multi_index& beta) { return cps_[basis_index(triangle, beta)]; }

  /// the blossom arguments \f$U^I_\beta = \{t_{i,0..\beta_0-1}, t_{j,0..\beta_1-1}, t_{k,0..\beta_2-1}\}\f$
  /// (n knots) of the control point \f$c_{I,\beta}\f$
  std::vector<Point_2> blossom_arguments(std::size_t triangle, const Multi_index& beta) const
  {
    basis_index(triangle, beta); // validates
    std::vector<Point_2> out;
    for(int m = 0; m < 3; ++m)
      for(int r = 0; r < beta[m]; ++r) {
        const Point2d& p = clouds_[tris_[triangle][m]][r];
        out.push_back(Point_2(FT(p.x), FT(p.y)));
      }
    return out;
  }

  /// Sets \f$c_{I,\beta} = P(U^I_\beta)\f$ for a symmetric multi-affine blossom `P` of a polynomial
  /// \f$p\f$ of degree \f$\le n\f$; the spline then reproduces \f$p\f$ exactly (ALGORITHMS.md 4.4).
  /// \tparam Blossom callable as `P(const std::vector<Point_2>&)` (n arguments), returning `Value`
  ///         (or `double` when `Dimension == 1`)
  template <class Blossom>
  void set_control_points_from_blossom(const Blossom& P)
  {
    std::vector<Value> c(number_of_basis_functions());
    for(std::size_t t = 0; t < tris_.size(); ++t)
      for(std::size_t b = 0; b < nb_; ++b) {
        Value v;
        assign_value(v, P(blossom_arguments(t, betas_[b])));
        c[t * nb_ + b] = v;
      }
    set_control_points(c);
  }
  /// @}

  /// \name Location
  /// @{
  /// the triangle whose half-open region contains `x` (exact), or nothing outside the domain
  std::optional<std::size_t> locate(const Point_2& x) const { return locate_d(to_point2d(x, "query point")); }

  /// whether `x` lies in the inner region \f$\Omega_I\f$ of `triangle` (with a tiny safety margin:
  /// points within 1e-12 of its boundary count as outside and use the full recurrence)
  bool in_inner_region(std::size_t triangle, const Point_2& x) const
  {
    check_triangle_index(triangle);
    const Point2d p = to_point2d(x, "query point");
    return in_omega(triangle, p - origins_[triangle]);
  }
  /// the inner region \f$\Omega_I\f$ of `triangle` as a convex polygon (ccw vertices, approximate)
  std::vector<Point_2> inner_region(std::size_t triangle) const
  {
    check_triangle_index(triangle);
    std::vector<Point_2> out;
    for(const Point2d& p : omega_vertices_[triangle])
      out.push_back(Point_2(FT(p.x + origins_[triangle].x), FT(p.y + origins_[triangle].y)));
    return out;
  }
  /// @}

  /// \name Evaluation
  /// @{

  /// value and derivatives up to `derivative_order` (0, 1 or 2) at `x`
  /// \throws Manifold_splines::Out_of_domain if `x` is outside every domain triangle
  Jet evaluate(const Point_2& x, int derivative_order = 0) const
  {
    check_order(derivative_order);
    const Point2d p = to_point2d(x, "query point");
    const std::optional<std::size_t> t = locate_d(p);
    if(!t) throw Manifold_splines::Out_of_domain("Triangular_bspline_2::evaluate: point (" + to_string(p) +
                                                 ") lies outside the domain triangulation");
    const Point2d xl = p - origins_[*t];
    if(in_omega(*t, xl)) return b_patch(*t, xl, derivative_order);
    return full(p, derivative_order);
  }

  /// value and derivatives at the point of barycentric coordinates `barycentric` in `triangle`
  /// (coordinates must be finite, \f$\ge -10^{-12}\f$, and sum to 1)
  Jet evaluate(std::size_t triangle, const std::array<double, 3>& barycentric, int derivative_order = 0) const
  {
    check_order(derivative_order);
    check_triangle_index(triangle);
    check_barycentric(barycentric);
    const Triangle& T = tris_[triangle];
    const Point2d& o = origins_[triangle];
    Point2d xl{0, 0};
    for(int m = 0; m < 3; ++m) {
      xl.x += barycentric[m] * (verts_[T[m]].x - o.x);
      xl.y += barycentric[m] * (verts_[T[m]].y - o.y);
    }
    if(in_omega(triangle, xl)) return b_patch(triangle, xl, derivative_order);
    return full(Point2d{xl.x + o.x, xl.y + o.y}, derivative_order);
  }

  /// always the full simplex-spline recurrence (algorithm E1), for tests and benchmarks
  Jet evaluate_full(const Point_2& x, int derivative_order = 0) const
  {
    check_order(derivative_order);
    return full(to_point2d(x, "query point"), derivative_order);
  }

  /// the B-patch \f$b_I\f$ of `triangle` at `x`: a polynomial that equals the spline on \f$\Omega_I\f$
  Jet evaluate_b_patch(std::size_t triangle, const Point_2& x, int derivative_order = 0) const
  {
    check_order(derivative_order);
    check_triangle_index(triangle);
    const Point2d p = to_point2d(x, "query point");
    return b_patch(triangle, p - origins_[triangle], derivative_order);
  }

  /// all basis functions that do not vanish at `x`, by the full recurrence
  void basis_functions(const Point_2& x, std::vector<Basis_value>& out, int derivative_order = 0) const
  {
    check_order(derivative_order);
    out.clear();
    const Point2d p = to_point2d(x, "query point");
    for_each_basis_function(p, derivative_order, [&](std::size_t index, const Manifold_splines::internal::Simplex_jet& j) {
      out.push_back(Basis_value{index, j.v, j.dx, j.dy, j.dxx, j.dxy, j.dyy});
    });
  }

  /// one basis function \f$N^I_\beta(x)\f$ (index as given by `basis_index()`)
  double basis_function(std::size_t index, const Point_2& x) const
  {
    const std::pair<std::size_t, Multi_index> tb = basis_function_of(index);
    const Point2d p = to_point2d(x, "query point");
    Evaluator& ev = evaluator();
    const std::size_t t = tb.first;
    const Point2d xl = p - origins_[t];
    ev.reset(&kg_[t * K_], &kl_[t * K_], K_, n_ + 1, p, xl, 0);
    const std::size_t b = index % nb_;
    return dbeta_[index] * ev.evaluate(masks_[b]).v;
  }
  /// @}

private:
  typedef Manifold_splines::internal::Point2d Point2d;
  typedef Manifold_splines::internal::Simplex_spline_evaluator Evaluator;

  struct Failure
  {
    bool failed = false;
    std::string message;
    Multi_index beta{{-1, -1, -1}};
  };
  struct Interior_edge
  {
    std::size_t t0, t1; // triangles on both sides
    int m0u, m0w;       // positions of the edge's vertices u, w in t0
    int m1u, m1w;       // and in t1
  };

  // ---------------------------------------------------------------- input checks
  static std::string to_string(const Multi_index& b)
  {
    return "(" + std::to_string(b[0]) + "," + std::to_string(b[1]) + "," + std::to_string(b[2]) + ")";
  }
  static std::string to_string(const Point2d& p)
  {
    std::ostringstream s;
    s.precision(17);
    s << p.x << ", " << p.y;
    return s.str();
  }
  static Point2d to_point2d(const Point_2& p, const std::string& what)
  {
    const Point2d q{CGAL::to_double(p.x()), CGAL::to_double(p.y())};
    if(!Manifold_splines::internal::is_finite(q))
      throw Manifold_splines::Invalid_input("Triangular_bspline_2: " + what + " has a non-finite coordinate");
    return q;
  }
  static void check_order(int order)
  {
    if(order < 0 || order > 2)
      throw Manifold_splines::Invalid_input("Triangular_bspline_2: derivative order " + std::to_string(order) +
                                            " not in {0, 1, 2}");
  }
  void check_triangle_index(std::size_t t) const
  {
    if(t >= tris_.size())
      throw Manifold_splines::Invalid_input("Triangular_bspline_2: triangle index " + std::to_string(t) +
                                            " out of range (" + std::to_string(tris_.size()) + " triangles)");
  }
  static void check_barycentric(const std::array<double, 3>& b)
  {
    const double s = b[0] + b[1] + b[2];
    if(!(std::isfinite(s) && std::abs(s - 1.0) <= 1e-12 && b[0] >= -1e-12 && b[1] >= -1e-12 && b[2] >= -1e-12))
      throw Manifold_splines::Out_of_domain("Triangular_bspline_2::evaluate: barycentric coordinates (" +
                                            std::to_string(b[0]) + ", " + std::to_string(b[1]) + ", " +
                                            std::to_string(b[2]) + ") do not describe a point of the triangle");
  }
  static void assign_value(Value& v, const Value& w) { v = w; }
  template <class T>
  static void assign_value(Value& v, const T& w, std::enable_if_t<std::is_arithmetic<T>::value, int> = 0)
  {
    static_assert(Dimension == 1, "a scalar blossom needs Dimension == 1");
    v(0) = double(w);
  }

  void init_domain(const std::vector<Point_2>& vertices, const std::vector<Triangle>& triangles, int degree)
  {
    using Manifold_splines::Invalid_input;
    if(degree < 1 || degree > max_degree)
      throw Invalid_input("Triangular_bspline_2: degree " + std::to_string(degree) + " out of range [1, " +
                          std::to_string(max_degree) + "]");
    if(triangles.empty()) throw Invalid_input("Triangular_bspline_2: the triangulation has no triangle");
    n_ = degree;
    nb_ = Manifold_splines::internal::number_of_multi_indices(n_);
    K_ = 3 * (n_ + 1);
    user_vertices_ = vertices;
    tris_ = triangles;
    verts_.clear();
    for(std::size_t v = 0; v < vertices.size(); ++v) verts_.push_back(to_point2d(vertices[v], "vertex " + std::to_string(v)));
    std::map<std::pair<std::size_t, std::size_t>, std::pair<std::size_t, int>> directed; // edge -> (triangle, position)
    for(std::size_t t = 0; t < tris_.size(); ++t) {
      const Triangle& T = tris_[t];
      for(int m = 0; m < 3; ++m)
        if(T[m] >= verts_.size())
          throw Invalid_input("Triangular_bspline_2: triangle " + std::to_string(t) + " refers to vertex " +
                              std::to_string(T[m]) + " but there are " + std::to_string(verts_.size()) + " vertices");
      if(T[0] == T[1] || T[1] == T[2] || T[0] == T[2])
        throw Invalid_input("Triangular_bspline_2: triangle " + std::to_string(t) + " repeats a vertex");
      const int o = Manifold_splines::internal::orientation(verts_[T[0]], verts_[T[1]], verts_[T[2]]);
      if(o == 0)
        throw Invalid_input("Triangular_bspline_2: triangle " + std::to_string(t) + " (vertices " + std::to_string(T[0]) +
                            ", " + std::to_string(T[1]) + ", " + std::to_string(T[2]) + ") is degenerate (collinear)");
      if(o < 0)
        throw Invalid_input("Triangular_bspline_2: triangle " + std::to_string(t) + " (vertices " + std::to_string(T[0]) +
                            ", " + std::to_string(T[1]) + ", " + std::to_string(T[2]) +
                            ") is inverted (clockwise); triangles must be counter-clockwise");
      for(int m = 0; m < 3; ++m) {
        const std::pair<std::size_t, std::size_t> e(T[m], T[(m + 1) % 3]);
        if(!directed.emplace(e, std::make_pair(t, m)).second)
          throw Invalid_input("Triangular_bspline_2: edge (" + std::to_string(e.first) + "," + std::to_string(e.second) +
                              ") is used twice in the same direction (triangles " +
                              std::to_string(directed[e].first) + " and " + std::to_string(t) +
                              "): overlapping or inconsistently oriented triangles");
      }
    }
    interior_edges_.clear();
    boundary_vertex_.assign(verts_.size(), 0);
    for(const auto& d : directed)
      if(directed.find({d.first.second, d.first.first}) == directed.end())
        boundary_vertex_[d.first.first] = boundary_vertex_[d.first.second] = 1;
    for(const auto& d : directed) {
      const std::size_t u = d.first.first, w = d.first.second;
      if(u > w) continue;
      auto it = directed.find({w, u});
      if(it == directed.end()) continue;
      const std::size_t t0 = d.second.first, t1 = it->second.first;
      const int m0 = d.second.second, m1 = it->second.second;
      // in t0 the edge runs u (pos m0) -> w (pos m0+1); in t1 it runs w (pos m1) -> u (pos m1+1)
      interior_edges_.push_back(Interior_edge{t0, t1, m0, (m0 + 1) % 3, (m1 + 1) % 3, m1});
    }
    betas_ = Manifold_splines::internal::multi_indices(n_);
  }

  // ---------------------------------------------------------------- knot clouds
  static double uniform01(std::mt19937_64& g) { return double(g() >> 11) * (1.0 / 9007199254740992.0); }

  void place_clouds(const Manifold_splines::Knot_cloud_options& opt)
  {
    using Manifold_splines::Invalid_input;
    if(!(opt.radius_factor > 0 && opt.radius_factor <= 0.5 && opt.min_radius_fraction >= 0 &&
         opt.min_radius_fraction <= 1 && opt.max_attempts >= 1))
      throw Invalid_input("Knot_cloud_options: radius_factor must be in (0, 0.5], min_radius_fraction in [0, 1], "
                          "max_attempts >= 1");
    std::vector<double> rho(verts_.size(), std::numeric_limits<double>::infinity());
    double global_min = std::numeric_limits<double>::infinity();
    for(const Triangle& T : tris_) {
      const Point2d &a = verts_[T[0]], &b = verts_[T[1]], &c = verts_[T[2]];
      const double area2 = std::abs(Manifold_splines::internal::det3(a, b, c));
      const double per = std::hypot(b.x - a.x, b.y - a.y) + std::hypot(c.x - b.x, c.y - b.y) + std::hypot(a.x - c.x, a.y - c.y);
      const double inradius = area2 / per;
      for(int m = 0; m < 3; ++m) rho[T[m]] = (std::min)(rho[T[m]], inradius);
      global_min = (std::min)(global_min, inradius);
    }
    for(double& r : rho) r = opt.radius_factor * (std::isfinite(r) ? r : global_min);
    std::mt19937_64 gen(opt.seed);
    clouds_.assign(verts_.size(), {});
    auto sample = [&](std::size_t v) {
      clouds_[v].assign(1, verts_[v]);
      for(int r = 1; r <= n_; ++r) {
        const double ang = 2 * M_PI * uniform01(gen);
        const double rad = rho[v] * (opt.min_radius_fraction + (1 - opt.min_radius_fraction) * uniform01(gen));
        clouds_[v].push_back(Point2d{verts_[v].x + rad * std::cos(ang), verts_[v].y + rad * std::sin(ang)});
      }
    };
    for(std::size_t v = 0; v < verts_.size(); ++v) sample(v);
    std::vector<char> dirty_triangle(tris_.size(), 1);
    Failure last;
    std::size_t last_triangle = 0;
    for(int attempt = 0; attempt < opt.max_attempts; ++attempt) {
      build_triangle_data();
      std::set<std::size_t> resample;
      for(std::size_t t = 0; t < tris_.size(); ++t) {
        if(!dirty_triangle[t]) continue;
        Failure f = check_triangle(t);
        if(f.failed) {
          // resample one vertex of the triangle (rotating with the attempt), not all three
          resample.insert(tris_[t][attempt % 3]);
          last = f;
          last_triangle = t;
        }
      }
      for(const Interior_edge& e : interior_edges_) {
        if(!opt.strict_edge_condition) break;
        if(!dirty_triangle[e.t0] && !dirty_triangle[e.t1]) continue;
        if(resample.count(tris_[e.t0][0]) || resample.count(tris_[e.t0][1]) || resample.count(tris_[e.t0][2])) continue;
        Failure f = check_edge(e);
        if(f.failed) {
          resample.insert(tris_[e.t0][(attempt % 2) ? e.m0u : e.m0w]);
          last = f;
          last_triangle = e.t0;
        }
      }
      if(resample.empty()) {
        stats_resampled_rounds_ = attempt;
        return;
      }
      std::fill(dirty_triangle.begin(), dirty_triangle.end(), 0);
      for(std::size_t v : resample) sample(v);
      for(std::size_t t = 0; t < tris_.size(); ++t)
        for(int m = 0; m < 3; ++m)
          if(resample.count(tris_[t][m])) dirty_triangle[t] = 1;
      // the edge check involves the neighbours' inner regions too
      for(const Interior_edge& e : interior_edges_)
        if(dirty_triangle[e.t0] || dirty_triangle[e.t1]) dirty_triangle[e.t0] = dirty_triangle[e.t1] = 2;
      for(char& d : dirty_triangle) d = d ? 1 : 0;
    }
    throw Manifold_splines::Invalid_knot_configuration(
      "Triangular_bspline_2: no valid knot clouds found after " + std::to_string(opt.max_attempts) +
        " resampling rounds; last failure: " + last.message,
      last_triangle, last.beta);
  }

public:
  /// number of resampling rounds the automatic placement needed (0 if the first draw was valid)
  int knot_resampling_rounds() const { return stats_resampled_rounds_; }

private:
  // Per-triangle data: knots (global and local frame), |det| of beta-triangles, B-patch maps.
  void build_triangle_data()
  {
    const std::size_t F = tris_.size();
    origins_.assign(F, Point2d{});
    kg_.assign(F * K_, Point2d{});
    kl_.assign(F * K_, Point2d{});
    for(std::size_t t = 0; t < F; ++t) {
      const Triangle& T = tris_[t];
      Point2d o{(verts_[T[0]].x + verts_[T[1]].x + verts_[T[2]].x) / 3, (verts_[T[0]].y + verts_[T[1]].y + verts_[T[2]].y) / 3};
      origins_[t] = o;
      for(int m = 0; m < 3; ++m)
        for(int r = 0; r <= n_; ++r) {
          const Point2d& p = clouds_[T[m]][r];
          kg_[t * K_ + m * (n_ + 1) + r] = p;
          kl_[t * K_ + m * (n_ + 1) + r] = p - o;
        }
    }
  }

  const Point2d& knot_g(std::size_t t, int m, int r) const { return kg_[t * K_ + m * (n_ + 1) + r]; }
  const Point2d& knot_l(std::size_t t, int m, int r) const { return kl_[t * K_ + m * (n_ + 1) + r]; }

  // Inner region of triangle t in its local frame, approximately (double).
  Manifold_splines::internal::Convex_polygon<double> omega_double(std::size_t t) const
  {
    Manifold_splines::internal::Convex_polygon<double> poly(knot_l(t, 0, 0), knot_l(t, 1, 0), knot_l(t, 2, 0),
                                                          1e-13 * diameter(t));
    for(int s = 1; s <= n_; ++s)
      for(const Multi_index& b : Manifold_splines::internal::multi_indices(s)) {
        const Point2d &p0 = knot_l(t, 0, b[0]), &p1 = knot_l(t, 1, b[1]), &p2 = knot_l(t, 2, b[2]);
        typedef Manifold_splines::internal::Half_plane<double> H;
        poly.clip(H(p0, p1));
        poly.clip(H(p1, p2));
        poly.clip(H(p2, p0));
      }
    if(omega_double_is_valid(t, poly)) return poly;
    // Clipping in double is not robust: lines that coincide up to rounding leave sliver edges, and
    // intersecting nearly parallel lines then gives garbage vertices or an empty polygon (whose
    // in_omega() would accept every point). Rare: clip exactly and round the final lines.
    typedef CGAL::Exact_rational Q;
    const auto exact = omega_exact(t);
    const Point2d& o = origins_[t];
    std::vector<Manifold_splines::internal::Half_plane<double>> lines;
    for(const auto& h : exact.lines()) {
      Manifold_splines::internal::Half_plane<double> d;
      d.a = CGAL::to_double(h.a);
      d.b = CGAL::to_double(h.b);
      d.c = CGAL::to_double(h.c + h.a * Q(o.x) + h.b * Q(o.y)); // a (x + o.x) + b (y + o.y) + c
      lines.push_back(d);
    }
    return Manifold_splines::internal::Convex_polygon<double>(std::move(lines));
  }
  // Are the vertices of the double polygon well defined and inside every beta-triangle (up to a tiny
  // tolerance)? The polygon's lines are beta-triangle edges, so it is then the inner region.
  bool omega_double_is_valid(std::size_t t, const Manifold_splines::internal::Convex_polygon<double>& poly) const
  {
    if(poly.empty()) return false;
    const double tol = 1e-11 * diameter(t);
    std::vector<Point2d> vs;
    for(std::size_t i = 0; i < poly.lines().size(); ++i) {
      bool ok = false;
      const auto v = poly.vertex(i, ok);
      if(!ok || !std::isfinite(v.x) || !std::isfinite(v.y)) return false;
      vs.push_back(Point2d{v.x, v.y});
    }
    for(int s = 0; s <= n_; ++s)
      for(const Multi_index& b : Manifold_splines::internal::multi_indices(s)) {
        const Point2d* P[3] = {&knot_l(t, 0, b[0]), &knot_l(t, 1, b[1]), &knot_l(t, 2, b[2])};
        for(int m = 0; m < 3; ++m) {
          const Manifold_splines::internal::Half_plane<double> h(*P[m], *P[(m + 1) % 3]);
          const double len = std::hypot(h.a, h.b);
          for(const Point2d& v : vs)
            if(h(v) < -tol * len) return false;
        }
      }
    return true;
  }
  // Inner region of triangle t in global coordinates, exactly.
  Manifold_splines::internal::Convex_polygon<CGAL::Exact_rational> omega_exact(std::size_t t) const
  {
    typedef Manifold_splines::internal::Half_plane<CGAL::Exact_rational> H;
    Manifold_splines::internal::Convex_polygon<CGAL::Exact_rational> poly(knot_g(t, 0, 0), knot_g(t, 1, 0), knot_g(t, 2, 0));
    for(int s = 1; s <= n_; ++s)
      for(const Multi_index& b : Manifold_splines::internal::multi_indices(s)) {
        const Point2d &p0 = knot_g(t, 0, b[0]), &p1 = knot_g(t, 1, b[1]), &p2 = knot_g(t, 2, b[2]);
        poly.clip(H(p0, p1));
        poly.clip(H(p1, p2));
        poly.clip(H(p2, p0));
      }
    return poly;
  }

  // Condition (I) and generic position for one triangle (ALGORITHMS.md 4.3), exact.
  Failure check_triangle(std::size_t t) const
  {
    using Manifold_splines::internal::orientation;
    Failure f;
    const std::string name = "triangle " + std::to_string(t);
    for(int s = 0; s <= n_; ++s)
      for(const Multi_index& b : Manifold_splines::internal::multi_indices(s)) {
        const int o = orientation(knot_g(t, 0, b[0]), knot_g(t, 1, b[1]), knot_g(t, 2, b[2]));
        if(o <= 0) {
          f.failed = true;
          f.beta = b;
          f.message = "knot configuration: the beta-triangle of " + name + " for multi-index " + to_string(b) + " is " +
                      (o == 0 ? "degenerate (collinear knots)" : "negatively oriented");
          return f;
        }
      }
    // generic position: no three knots of the triangle's clouds collinear (this includes coincident knots)
    for(int a = 0; a < K_; ++a)
      for(int b = a + 1; b < K_; ++b)
        for(int c = b + 1; c < K_; ++c)
          if(orientation(kg_[t * K_ + a], kg_[t * K_ + b], kg_[t * K_ + c]) == 0) {
            f.failed = true;
            f.message = "knot configuration: knots (" + knot_name(t, a) + "), (" + knot_name(t, b) + "), (" +
                        knot_name(t, c) + ") of " + name + " are collinear or coincident";
            return f;
          }
    // Omega_I non-empty: certify with the centroid of the approximate polygon, else decide exactly
    const Manifold_splines::internal::Convex_polygon<double> poly = omega_double(t);
    bool certified = false;
    if(!poly.empty()) {
      const Manifold_splines::internal::Point_nt<double> c = poly.vertex_centroid();
      const Point2d cg{c.x + origins_[t].x, c.y + origins_[t].y};
      certified = true;
      for(int s = 0; s <= n_ && certified; ++s)
        for(const Multi_index& b : Manifold_splines::internal::multi_indices(s)) {
          const Point2d &p0 = knot_g(t, 0, b[0]), &p1 = knot_g(t, 1, b[1]), &p2 = knot_g(t, 2, b[2]);
          if(orientation(p0, p1, cg) <= 0 || orientation(p1, p2, cg) <= 0 || orientation(p2, p0, cg) <= 0) {
            certified = false;
            break;
          }
        }
    }
    if(!certified) {
      const auto exact = omega_exact(t);
      bool nonempty = !exact.empty();
      if(nonempty) {
        const auto c = exact.vertex_centroid();
        for(const auto& h : exact.lines())
          if(!(h(c) > 0)) nonempty = false;
      }
      if(!nonempty) {
        f.failed = true;
        f.message = "knot configuration: the inner region (intersection of all beta-triangles) of " + name + " is empty";
        return f;
      }
    }
    return f;
  }

  std::string knot_name(std::size_t t, int k) const
  {
    const int m = k / (n_ + 1), r = k % (n_ + 1);
    return "knot " + std::to_string(r) + " of vertex " + std::to_string(tris_[t][m]);
  }

  // Strong edge condition for one interior edge (u,w): for all r, s <= n the inner regions of both
  // triangles lie strictly on opposite sides of the line through t_{u,r} and t_{w,s}.
  Failure check_edge(const Interior_edge& e) const
  {
    using Manifold_splines::internal::orientation;
    Failure f;
    const auto p0 = omega_double(e.t0), p1 = omega_double(e.t1);
    std::vector<Point2d> v0, v1;
    for(const auto& v : p0.vertices()) v0.push_back(Point2d{v.x + origins_[e.t0].x, v.y + origins_[e.t0].y});
    for(const auto& v : p1.vertices()) v1.push_back(Point2d{v.x + origins_[e.t1].x, v.y + origins_[e.t1].y});
    const double scale = diameter(e.t0);
    std::optional<Manifold_splines::internal::Convex_polygon<CGAL::Exact_rational>> x0, x1;
    for(int r = 0; r <= n_; ++r)
      for(int s = 0; s <= n_; ++s) {
        const Point2d& a = knot_g(e.t0, e.m0u, r);
        const Point2d& b = knot_g(e.t0, e.m0w, s);
        // Side of an open convex region: vertices of its closure may lie on the line, but not on
        // both sides; 0 = the region crosses the line (or is degenerate).
        auto side = [&](const std::vector<Point2d>& vs, std::size_t t,
                        std::optional<Manifold_splines::internal::Convex_polygon<CGAL::Exact_rational>>& ex) {
          bool pos = false, neg = false, close = false;
          const double len = std::hypot(b.x - a.x, b.y - a.y);
          for(const Point2d& v : vs) {
            // rounded vertices within this band of the line cannot be trusted: decide exactly
            if(std::abs(Manifold_splines::internal::det3(a, b, v)) <= 1e-9 * scale * len) { close = true; continue; }
            (orientation(a, b, v) > 0 ? pos : neg) = true;
          }
          if(!close) return (pos && neg) || (!pos && !neg) ? 0 : (pos ? 1 : -1);
          if(!ex) ex = omega_exact(t);
          typedef CGAL::Exact_rational Q;
          const Manifold_splines::internal::Half_plane<Q> h(a, b);
          pos = neg = false;
          for(const auto& v : ex->vertices()) {
            const int o = CGAL::sign(h(v));
            if(o > 0) pos = true;
            if(o < 0) neg = true;
          }
          return (pos && neg) || (!pos && !neg) ? 0 : (pos ? 1 : -1);
        };
        const int s0 = side(v0, e.t0, x0);
        const int s1 = side(v1, e.t1, x1);
        if(s0 == 0 || s1 == 0 || s0 == s1) {
          f.failed = true;
          f.beta = {-1, -1, -1};
          f.beta[e.m0u] = r;
          f.beta[e.m0w] = s;
          f.message = "knot configuration: the line through knot " + std::to_string(r) + " of vertex " +
                      std::to_string(tris_[e.t0][e.m0u]) + " and knot " + std::to_string(s) + " of vertex " +
                      std::to_string(tris_[e.t0][e.m0w]) + " does not separate the inner regions of triangles " +
                      std::to_string(e.t0) + " and " + std::to_string(e.t1) + " (edge condition)";
          return f;
        }
      }
    return f;
  }

  double diameter(std::size_t t) const
  {
    const Triangle& T = tris_[t];
    double d = 0;
    for(int m = 0; m < 3; ++m) {
      const Point2d &a = verts_[T[m]], &b = verts_[T[(m + 1) % 3]];
      d = (std::max)(d, std::hypot(b.x - a.x, b.y - a.y));
    }
    return d;
  }

  // ---------------------------------------------------------------- evaluation data
  void finish()
  {
    build_triangle_data();
    const std::size_t F = tris_.size();
    // knot subsets V^I_beta as bit masks over the triangle's 3(n+1) knots
    masks_.assign(nb_, 0);
    for(std::size_t b = 0; b < nb_; ++b)
      for(int m = 0; m < 3; ++m)
        for(int r = 0; r <= betas_[b][m]; ++r) masks_[b] |= 1u << (m * (n_ + 1) + r);
    dbeta_.assign(F * nb_, 0);
    for(std::size_t t = 0; t < F; ++t)
      for(std::size_t b = 0; b < nb_; ++b) {
        const Multi_index& be = betas_[b];
        dbeta_[t * nb_ + b] = std::abs(Manifold_splines::internal::det3(knot_l(t, 0, be[0]), knot_l(t, 1, be[1]), knot_l(t, 2, be[2])));
      }
    // B-patch: for every beta with |beta| < n, the affine map x -> barycentric coords w.r.t. Delta_beta;
    // level s (|beta| = s) combines the values of level s+1 at beta + e_m.
    levels_.assign(n_, {});
    level_offset_.assign(n_ + 1, 0);
    std::size_t off = 0;
    for(int s = 0; s < n_; ++s) {
      level_offset_[s] = off;
      for(const Multi_index& b : Manifold_splines::internal::multi_indices(s)) {
        Level_entry le;
        for(int m = 0; m < 3; ++m) {
          Multi_index c = b;
          ++c[m];
          le.child[m] = int(Manifold_splines::internal::multi_index_rank(c));
        }
        le.beta = b;
        levels_[s].push_back(le);
      }
      off += levels_[s].size();
    }
    nmaps_ = off;
    children_.assign(3 * nmaps_, 0);
    for(int s = 0; s < n_; ++s)
      for(std::size_t q = 0; q < levels_[s].size(); ++q)
        for(int m = 0; m < 3; ++m) children_[3 * (level_offset_[s] + q) + m] = levels_[s][q].child[m];
    maps_.assign(F * nmaps_ * 9, 0);
    for(std::size_t t = 0; t < F; ++t)
      for(int s = 0; s < n_; ++s)
        for(std::size_t q = 0; q < levels_[s].size(); ++q) {
          const Multi_index& b = levels_[s][q].beta;
          const Point2d &p0 = knot_l(t, 0, b[0]), &p1 = knot_l(t, 1, b[1]), &p2 = knot_l(t, 2, b[2]);
          const double det = Manifold_splines::internal::det3(p0, p1, p2);
          double* A = &maps_[(t * nmaps_ + level_offset_[s] + q) * 9];
          // lambda_m(x) = A[3m] x + A[3m+1] y + A[3m+2]: area of the sub-triangle opposite p_m over det
          const Point2d* P[3] = {&p0, &p1, &p2};
          for(int m = 0; m < 3; ++m) {
            const Point2d& a = *P[(m + 1) % 3];
            const Point2d& c = *P[(m + 2) % 3];
            A[3 * m + 0] = (a.y - c.y) / det;
            A[3 * m + 1] = (c.x - a.x) / det;
            A[3 * m + 2] = (a.x * c.y - a.y * c.x) / det;
          }
        }
    // inner regions as normalised half-planes in the local frame, shrunk by a tiny margin
    omega_offset_.assign(F + 1, 0);
    omega_lines_.clear();
    omega_vertices_.assign(F, {});
    for(std::size_t t = 0; t < F; ++t) {
      omega_offset_[t] = omega_lines_.size() / 3;
      const auto poly = omega_double(t);
      const double margin = 1e-12 * diameter(t);
      for(const auto& h : poly.lines()) {
        const double len = std::hypot(h.a, h.b);
        omega_lines_.push_back(h.a / len);
        omega_lines_.push_back(h.b / len);
        omega_lines_.push_back(h.c / len - margin);
      }
      for(const auto& v : poly.vertices()) omega_vertices_[t].push_back(Point2d{v.x, v.y});
    }
    omega_offset_[F] = omega_lines_.size() / 3;
    build_grid();
    cps_.assign(F * nb_, Value::Zero());
  }

  struct Level_entry
  {
    Multi_index beta;
    int child[3];
  };

  bool in_omega(std::size_t t, const Point2d& xl) const
  {
    if(omega_offset_[t] == omega_offset_[t + 1]) return false; // no polygon: never claim the fast path
    const double* h = &omega_lines_[3 * omega_offset_[t]];
    const double* end = &omega_lines_[0] + 3 * omega_offset_[t + 1];
    for(; h != end; h += 3)
      if(!(h[0] * xl.x + h[1] * xl.y + h[2] > 0)) return false;
    return true;
  }

  // The B-patch recurrence with forward-mode derivatives: each level combines the previous
  // level's values with barycentric coordinates w.r.t. the varying triangles Delta_beta.
  Jet b_patch(std::size_t t, const Point2d& xl, int order) const
  {
    constexpr int cap = (max_degree + 1) * (max_degree + 2) / 2;
    const Value* cp = &cps_[t * nb_];
    Jet out;
    if(order == 0) {
      switch(n_) {
        case 1: out.value = b_patch_value<1>(t, xl); break;
        case 2: out.value = b_patch_value<2>(t, xl); break;
        case 3: out.value = b_patch_value<3>(t, xl); break;
        case 4: out.value = b_patch_value<4>(t, xl); break;
        default: out.value = b_patch_value<5>(t, xl); break;
      }
      return out;
    }
    Jet J[2][cap];
    for(std::size_t b = 0; b < nb_; ++b) J[0][b].value = cp[b];
    int cur = 0;
    for(int s = n_ - 1; s >= 0; --s) {
      const double* A = &maps_[(t * nmaps_ + level_offset_[s]) * 9];
      const std::vector<Level_entry>& L = levels_[s];
      for(std::size_t q = 0; q < L.size(); ++q, A += 9) {
        Jet r;
        for(int m = 0; m < 3; ++m) {
          const double lx = A[3 * m], ly = A[3 * m + 1];
          const double l = lx * xl.x + ly * xl.y + A[3 * m + 2];
          const Jet& c = J[cur][L[q].child[m]];
          r.value += l * c.value;
          r.dx += lx * c.value + l * c.dx;
          r.dy += ly * c.value + l * c.dy;
          if(order >= 2) {
            r.dxx += 2 * lx * c.dx + l * c.dxx;
            r.dxy += lx * c.dy + ly * c.dx + l * c.dxy;
            r.dyy += 2 * ly * c.dy + l * c.dyy;
          }
        }
        J[1 - cur][q] = r;
      }
      cur = 1 - cur;
    }
    return J[cur][0];
  }

  // value-only B-patch with the degree known at compile time (the hot path of evaluation)
  template <int N>
  Value b_patch_value(std::size_t t, const Point2d& xl) const
  {
    constexpr int nb = (N + 1) * (N + 2) / 2;
    Value a[nb], b[nb];
    const Value* cp = &cps_[t * nb_];
    for(int i = 0; i < nb; ++i) a[i] = cp[i];
    Value* in = a;
    Value* o = b;
    for(int s = N - 1; s >= 0; --s) {
      const double* A = &maps_[(t * nmaps_ + level_offset_[s]) * 9];
      const int* ch = &children_[level_offset_[s] * 3];
      const int cnt = (s + 1) * (s + 2) / 2;
      for(int q = 0; q < cnt; ++q, A += 9, ch += 3) {
        const double l0 = A[0] * xl.x + A[1] * xl.y + A[2];
        const double l1 = A[3] * xl.x + A[4] * xl.y + A[5];
        const double l2 = A[6] * xl.x + A[7] * xl.y + A[8];
        o[q] = l0 * in[ch[0]] + l1 * in[ch[1]] + l2 * in[ch[2]];
      }
      std::swap(in, o);
    }
    return in[0];
  }

  static Evaluator& evaluator()
  {
    thread_local Evaluator ev;
    return ev;
  }

  // calls f(index, jet of N) for every basis function not vanishing at x
  template <class Fn>
  void for_each_basis_function(const Point2d& x, int order, Fn&& f) const
  {
    Evaluator& ev = evaluator();
    const std::vector<std::uint32_t>* cell = grid_cell(x);
    if(!cell) return;
    for(std::uint32_t t : *cell) {
      const double* bb = &knot_bbox_[4 * t];
      if(x.x < bb[0] || x.x > bb[1] || x.y < bb[2] || x.y > bb[3]) continue;
      ev.reset(&kg_[t * K_], &kl_[t * K_], K_, n_ + 1, x, x - origins_[t], order);
      for(std::size_t b = 0; b < nb_; ++b) {
        Manifold_splines::internal::Simplex_jet j = ev.evaluate(masks_[b]);
        if(j.v == 0 && j.dx == 0 && j.dy == 0 && j.dxx == 0 && j.dxy == 0 && j.dyy == 0) continue;
        const double d = dbeta_[t * nb_ + b];
        j.v *= d; j.dx *= d; j.dy *= d; j.dxx *= d; j.dxy *= d; j.dyy *= d;
        f(t * nb_ + b, j);
      }
    }
  }

  Jet full(const Point2d& x, int order) const
  {
    Jet out;
    for_each_basis_function(x, order, [&](std::size_t i, const Manifold_splines::internal::Simplex_jet& j) {
      const Value& c = cps_[i];
      out.value += j.v * c;
      if(order >= 1) { out.dx += j.dx * c; out.dy += j.dy * c; }
      if(order >= 2) { out.dxx += j.dxx * c; out.dxy += j.dxy * c; out.dyy += j.dyy * c; }
    });
    return out;
  }

  // ---------------------------------------------------------------- spatial grid
  void build_grid()
  {
    const std::size_t F = tris_.size();
    knot_bbox_.assign(4 * F, 0);
    gx0_ = gy0_ = 1e300;
    double gx1 = -1e300, gy1 = -1e300;
    for(std::size_t t = 0; t < F; ++t) {
      double* bb = &knot_bbox_[4 * t];
      bb[0] = bb[2] = 1e300;
      bb[1] = bb[3] = -1e300;
      for(int k = 0; k < K_; ++k) {
        const Point2d& p = kg_[t * K_ + k];
        bb[0] = (std::min)(bb[0], p.x); bb[1] = (std::max)(bb[1], p.x);
        bb[2] = (std::min)(bb[2], p.y); bb[3] = (std::max)(bb[3], p.y);
      }
      gx0_ = (std::min)(gx0_, bb[0]); gx1 = (std::max)(gx1, bb[1]);
      gy0_ = (std::min)(gy0_, bb[2]); gy1 = (std::max)(gy1, bb[3]);
    }
    const double w = (std::max)(gx1 - gx0_, 1e-300), h = (std::max)(gy1 - gy0_, 1e-300);
    const double cells = (std::max)(1.0, double(F));
    cell_ = std::sqrt(w * h / cells);
    if(!(cell_ > 0)) cell_ = (std::max)(w, h);
    nx_ = clamp_cells(w / cell_);
    ny_ = clamp_cells(h / cell_);
    cellw_ = w / double(nx_);
    cellh_ = h / double(ny_);
    grid_.assign(nx_ * ny_, {});
    for(std::size_t t = 0; t < F; ++t) {
      const double* bb = &knot_bbox_[4 * t];
      const std::size_t i0 = cell_index(bb[0], gx0_, cellw_, nx_), i1 = cell_index(bb[1], gx0_, cellw_, nx_);
      const std::size_t j0 = cell_index(bb[2], gy0_, cellh_, ny_), j1 = cell_index(bb[3], gy0_, cellh_, ny_);
      for(std::size_t j = j0; j <= j1; ++j)
        for(std::size_t i = i0; i <= i1; ++i) grid_[j * nx_ + i].push_back(std::uint32_t(t));
    }
    gx1_ = gx1;
    gy1_ = gy1;
  }
  static std::size_t clamp_cells(double c)
  {
    if(!(c < 4095)) return 4096;
    return std::size_t(c) + 1;
  }
  static std::size_t cell_index(double v, double v0, double cw, std::size_t n)
  {
    const double f = std::floor((v - v0) / cw);
    if(f <= 0) return 0;
    return (std::min)(n - 1, std::size_t(f));
  }
  const std::vector<std::uint32_t>* grid_cell(const Point2d& x) const
  {
    if(x.x < gx0_ || x.x > gx1_ || x.y < gy0_ || x.y > gy1_) return nullptr;
    return &grid_[cell_index(x.y, gy0_, cellh_, ny_) * nx_ + cell_index(x.x, gx0_, cellw_, nx_)];
  }

  std::optional<std::size_t> locate_d(const Point2d& x) const
  {
    const std::vector<std::uint32_t>* cell = grid_cell(x);
    if(!cell) return std::nullopt;
    for(std::uint32_t t : *cell) {
      const Triangle& T = tris_[t];
      if(Manifold_splines::internal::in_half_open_triangle(x, verts_[T[0]], verts_[T[1]], verts_[T[2]])) return t;
    }
    return std::nullopt;
  }

  // ---------------------------------------------------------------- data
  int n_ = 0;
  std::size_t nb_ = 0;
  int K_ = 0;
  std::vector<Point_2> user_vertices_;
  std::vector<Point2d> verts_;
  std::vector<Triangle> tris_;
  std::vector<std::vector<Point2d>> clouds_;
  std::vector<Interior_edge> interior_edges_;
  std::vector<char> boundary_vertex_;
  std::vector<Multi_index> betas_;
  std::vector<Point2d> origins_, kg_, kl_;
  std::vector<std::uint32_t> masks_;
  std::vector<double> dbeta_;
  std::vector<std::vector<Level_entry>> levels_;
  std::vector<std::size_t> level_offset_;
  std::size_t nmaps_ = 0;
  std::vector<int> children_;
  std::vector<double> maps_;
  std::vector<std::size_t> omega_offset_;
  std::vector<double> omega_lines_;
  std::vector<std::vector<Point2d>> omega_vertices_;
  std::vector<double> knot_bbox_;
  double gx0_ = 0, gy0_ = 0, gx1_ = 0, gy1_ = 0, cell_ = 1, cellw_ = 1, cellh_ = 1;
  std::size_t nx_ = 1, ny_ = 1;
  std::vector<std::vector<std::uint32_t>> grid_;
  std::vector<Value> cps_;
  int stats_resampled_rounds_ = 0;
};

} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_TRIANGULAR_BSPLINE_2_H
