// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_TRIANGULAR_BSPLINE_2_H
#define CGAL_MANIFOLD_SPLINES_TRIANGULAR_BSPLINE_2_H

/// \file Triangular_bspline_2.h
/// Planar triangular B-splines (Dahmen-Micchelli-Seidel simplex splines with knot clouds) over an
/// arbitrary planar triangulation: the spline engine that the manifold and polycube splines evaluate
/// chart by chart.

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/internal/Dms_fast_evaluation.h>
#include <CGAL/Manifold_splines/internal/Dms_grid_frame.h>
#include <CGAL/Manifold_splines/internal/Dms_triangle_set.h>
#include <CGAL/Manifold_splines/internal/Exact_predicates_2.h>
#include <CGAL/Manifold_splines/internal/Multi_indices.h>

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
  /// Clouds of a triangle are also resampled when three of its knots are nearly collinear: when the
  /// sine of the largest angle of some knot triple (`|det|` over the product of its two shortest
  /// edges) is below this bound. The exact predicates accept such a triple, but evaluation near
  /// the knot lines through it loses digits in proportion to 1/sine (planar-demo at resolution 60
  /// missed linear precision by 3e-9 at a sine of 4e-5 before evaluation moved to extended
  /// precision). About 1 % of the triangles of a jittered grid fall below 1e-4. 0 disables.
  double min_knot_triple_sine = 1e-4;
  /// Also require the strong form of the edge condition (the user manual (III)): for *all*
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
/// \f$I\f$ and \f$\Delta^I_\beta\f$ is the triangle of their last knots (the user manual).
///
/// `evaluate()` uses the B-patch \f$b_I\f$ (in Bezier form, extracted once per triangle from the
/// control points) wherever the point lies in the inner region
/// \f$\Omega_I = \bigcap_{|\beta| \le n} \Delta^I_\beta\f$ of its triangle, and elsewhere the
/// simplex-spline recurrence split into \f$b_I\f$ plus, per nearby edge, polynomials times simplex
/// splines over the two knot clouds of the edge (precomputed per edge; see
/// internal/Dms_fast_evaluation.h). `evaluate_full()` is the plain memoised recurrence (algorithm E1). Point location and the base case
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

  /// the kernel `GeomTraits`
  typedef GeomTraits Geom_traits;
  /// the number type of the kernel (coordinates at the interface)
  typedef typename GeomTraits::FT FT;
  /// a point of the plane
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
    /// \var Value value
    /// \f$F(x)\f$
    /// \var Value dx
    /// \f$\partial F/\partial x\f$
    /// \var Value dy
    /// \f$\partial F/\partial y\f$
    /// \var Value dxx
    /// \f$\partial^2 F/\partial x^2\f$
    /// \var Value dxy
    /// \f$\partial^2 F/\partial x\partial y\f$
    /// \var Value dyy
    /// \f$\partial^2 F/\partial y^2\f$
    Value value = Value::Zero(), dx = Value::Zero(), dy = Value::Zero();
    Value dxx = Value::Zero(), dxy = Value::Zero(), dyy = Value::Zero();
  };
  /// a non-zero basis function \f$N^I_\beta\f$ at a point, with derivatives
  struct Basis_value
  {
    std::size_t index; ///< global index of the function (`basis_index()`)
    /// \var double value
    /// \f$N^I_\beta(x)\f$
    /// \var double dx
    /// \f$\partial N^I_\beta/\partial x\f$
    /// \var double dy
    /// \f$\partial N^I_\beta/\partial y\f$
    /// \var double dxx
    /// \f$\partial^2 N^I_\beta/\partial x^2\f$
    /// \var double dxy
    /// \f$\partial^2 N^I_\beta/\partial x\partial y\f$
    /// \var double dyy
    /// \f$\partial^2 N^I_\beta/\partial y^2\f$
    double value, dx, dy, dxx, dxy, dyy;
  };
  /// @}

  /// the dimension \f$d\f$ of the values
  static constexpr int dimension = Dimension;
  /// the largest supported degree \f$n\f$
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
  ///         fail the conditions of the user manual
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

  /// the degree \f$n\f$
  int degree() const { return n_; }
  /// number of vertices of the triangulation
  std::size_t number_of_vertices() const { return verts_.size(); }
  /// number of domain triangles
  std::size_t number_of_triangles() const { return tris_.size(); }
  /// the vertices of the triangulation, as given
  const std::vector<Point_2>& vertices() const { return user_vertices_; }
  /// the domain triangles, as given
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
  /// the boundary the supports of the missing outside triangles are absent (the user manual), so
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

  /// Sets all control points, in the order of `basis_index()` (`number_of_basis_functions()` of them).
  /// \throws Manifold_splines::Invalid_input for a wrong number of control points or a non-finite one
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
    fast_.set_control_points(dms_, cps_);
  }
  /// the control points, in the order of `basis_index()`
  const std::vector<Value>& control_points() const { return cps_; }
  /// Writable access to one control point. The Bezier form of the B-patches that `evaluate()` uses on
  /// the inner regions is only rebuilt by `set_control_points()`; after this call `evaluate()`
  /// runs the (slower, equal) B-patch recurrence there until the next `set_control_points()`.
  Value& control_point(std::size_t triangle, const Multi_index& beta)
  {
    const std::size_t i = basis_index(triangle, beta);
    fast_.invalidate();
    return cps_[i];
  }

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
  /// \f$p\f$ of degree \f$\le n\f$; the spline then reproduces \f$p\f$ exactly (the user manual).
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
    return in_omega(triangle, p - origin(triangle));
  }
  /// the inner region \f$\Omega_I\f$ of `triangle` as a convex polygon (ccw vertices, approximate)
  std::vector<Point_2> inner_region(std::size_t triangle) const
  {
    check_triangle_index(triangle);
    std::vector<Point_2> out;
    for(const Point2d& p : dms_.inner_region_vertices(triangle))
      out.push_back(Point_2(FT(p.x + origin(triangle).x), FT(p.y + origin(triangle).y)));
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
    const std::size_t t = require_in_domain(p, "evaluate");
    return fast_.evaluate(dms_, cps_, t, p, derivative_order);
  }

  /// value and derivatives at the point of barycentric coordinates `barycentric` in `triangle`
  /// (coordinates must be finite, \f$\ge -10^{-12}\f$, and sum to 1)
  Jet evaluate(std::size_t triangle, const std::array<double, 3>& barycentric, int derivative_order = 0) const
  {
    check_order(derivative_order);
    check_triangle_index(triangle);
    check_barycentric(barycentric);
    // normalised (they may sum to 1 +- 1e-12): the point is sum_m u_m v_m on both paths
    const double sum = barycentric[0] + barycentric[1] + barycentric[2];
    double u[3] = {barycentric[0], barycentric[1], barycentric[2]};
    if(sum != 1.0)
      for(double& w : u) w /= sum;
    return fast_.evaluate_barycentric(dms_, cps_, triangle, u, derivative_order,
                                      [this](const Point2d& p) { return locate_d(p); });
  }

  /// always the full simplex-spline recurrence (algorithm E1), for tests and benchmarks
  /// \throws Manifold_splines::Out_of_domain if `x` is outside every domain triangle
  Jet evaluate_full(const Point_2& x, int derivative_order = 0) const
  {
    check_order(derivative_order);
    const Point2d p = to_point2d(x, "query point");
    require_in_domain(p, "evaluate_full");
    return full(p, derivative_order);
  }

  /// the B-patch \f$b_I\f$ of `triangle` at `x`: a polynomial that equals the spline on \f$\Omega_I\f$
  Jet evaluate_b_patch(std::size_t triangle, const Point_2& x, int derivative_order = 0) const
  {
    check_order(derivative_order);
    check_triangle_index(triangle);
    const Point2d p = to_point2d(x, "query point");
    return b_patch(triangle, p - origin(triangle), derivative_order);
  }

  /// all basis functions that do not vanish at `x`, by the full recurrence; defined at every point
  /// of the plane (supports reach slightly beyond the domain, where the basis is incomplete)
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
    const std::size_t t = tb.first;
    return dms_.basis_function(t, index % nb_, dms_.reference_knots(t), p, p - origin(t));
  }
  /// @}

private:
  typedef Manifold_splines::internal::Point2d Point2d;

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
         opt.min_radius_fraction <= 1 && opt.max_attempts >= 1 && opt.min_knot_triple_sine >= 0 &&
         opt.min_knot_triple_sine < 0.1))
      throw Invalid_input("Knot_cloud_options: radius_factor must be in (0, 0.5], min_radius_fraction in [0, 1], "
                          "max_attempts >= 1, min_knot_triple_sine in [0, 0.1)");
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
      // After the first round only the triangles around resampled vertices changed: their geometry
      // is rebuilt alone (a full rebuild per round dominated the construction time). The strict
      // edge condition compares the inner regions of neighbours, so it keeps the full rebuild.
      const bool full = attempt == 0 || opt.strict_edge_condition;
      std::vector<std::size_t> todo;
      for(std::size_t t = 0; t < tris_.size(); ++t)
        if(dirty_triangle[t]) todo.push_back(t);
      Manifold_splines::internal::Dms_triangle_set changed(n_);
      if(full)
        build_triangle_data();
      else
        for(std::size_t t : todo) add_triangle(changed, t);
      const Manifold_splines::internal::Dms_triangle_set& set = full ? dms_ : changed;
      std::set<std::size_t> resample;
      for(std::size_t i = 0; i < todo.size(); ++i) {
        const std::size_t t = todo[i], in_set = full ? t : i;
        Failure f = check_triangle(set, in_set, t);
        if(!f.failed) f = check_conditioning(set, in_set, t, opt.min_knot_triple_sine);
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
  // Per-triangle geometry (knots in reference and local frames, B-patch maps, inner regions) lives
  // in a Dms_triangle_set; here the reference frame is the plane and the anchor the centroid.
  void build_triangle_data()
  {
    dms_ = Manifold_splines::internal::Dms_triangle_set(n_);
    for(std::size_t t = 0; t < tris_.size(); ++t) add_triangle(dms_, t);
  }

  // appends the geometry of triangle t to `set`
  void add_triangle(Manifold_splines::internal::Dms_triangle_set& set, std::size_t t) const
  {
    const Triangle& T = tris_[t];
    const Point2d o{(verts_[T[0]].x + verts_[T[1]].x + verts_[T[2]].x) / 3, (verts_[T[0]].y + verts_[T[1]].y + verts_[T[2]].y) / 3};
    Point2d ref[3 * (max_degree + 1)];
    for(int m = 0; m < 3; ++m)
      for(int r = 0; r <= n_; ++r) ref[m * (n_ + 1) + r] = clouds_[T[m]][r];
    set.add(ref, o);
  }

  // Condition (I), non-empty inner region and generic position for one triangle, exact.
  Failure check_triangle(std::size_t t) const { return check_triangle(dms_, t, t); }

  // the same for triangle t stored at index `in_set` of `set`
  Failure check_triangle(const Manifold_splines::internal::Dms_triangle_set& set, std::size_t in_set, std::size_t t) const
  {
    const Manifold_splines::internal::Dms_failure d =
      set.check(in_set, "triangle " + std::to_string(t), [&](int k) { return knot_name(t, k); });
    Failure f;
    f.failed = d.failed;
    f.message = d.message;
    f.beta = d.beta;
    return f;
  }

  // Nearly collinear knot triples (valid, but ill-conditioned for evaluation), for automatic clouds.
  Failure check_conditioning(const Manifold_splines::internal::Dms_triangle_set& set, std::size_t in_set, std::size_t t,
                             double min_sine) const
  {
    Failure f;
    if(min_sine <= 0) return f;
    std::array<int, 3> k;
    const double sine = set.knot_triple_sine(in_set, k);
    if(sine >= min_sine) return f;
    std::ostringstream m;
    m << "knot configuration: knots (" << knot_name(t, k[0]) << "), (" << knot_name(t, k[1]) << "), ("
      << knot_name(t, k[2]) << ") of triangle " << t << " are nearly collinear (sine " << sine << " < "
      << min_sine << ")";
    f.failed = true;
    f.message = m.str();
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
    Failure f;
    for(int r = 0; r <= n_; ++r)
      for(int s = 0; s <= n_; ++s) {
        const Point2d& a = dms_.knot_g(e.t0, e.m0u, r);
        const Point2d& b = dms_.knot_g(e.t0, e.m0w, s);
        const int s0 = dms_.side_of_inner_region(e.t0, a, b);
        const int s1 = dms_.side_of_inner_region(e.t1, a, b);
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

  // ---------------------------------------------------------------- evaluation data
  void finish()
  {
    build_triangle_data();
    build_grid();
    const Manifold_splines::internal::Dms_grid_frame grid{gx0_, gy0_, gx1_, gy1_, cellw_, cellh_, nx_, ny_};
    fast_.build(dms_, verts_, tris_, clouds_, grid);
    cps_.assign(tris_.size() * nb_, Value::Zero());
    fast_.set_control_points(dms_, cps_);
  }

  const Point2d& origin(std::size_t t) const { return dms_.anchor(t); }
  bool in_omega(std::size_t t, const Point2d& xl) const { return dms_.in_inner_region(t, xl); }
  Jet b_patch(std::size_t t, const Point2d& xl, int order) const { return dms_.template b_patch<Jet>(t, &cps_[t * nb_], xl, order); }

  // calls f(index, jet of N) for every basis function not vanishing at x
  template <class Fn>
  void for_each_basis_function(const Point2d& x, int order, Fn&& f) const
  {
    const std::vector<std::uint32_t>* cell = grid_cell(x);
    if(!cell) return;
    for(std::uint32_t t : *cell)
      dms_.for_each_basis_function(t, dms_.reference_knots(t), x, x - origin(t), order,
                                   [&](std::size_t b, const Manifold_splines::internal::Simplex_jet& j) { f(t * nb_ + b, j); });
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
        const Point2d& p = dms_.reference_knots(t)[k];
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
    return Manifold_splines::internal::Dms_grid_frame::index(v, v0, cw, n);
  }
  const std::vector<std::uint32_t>* grid_cell(const Point2d& x) const
  {
    if(x.x < gx0_ || x.x > gx1_ || x.y < gy0_ || x.y > gy1_) return nullptr;
    return &grid_[cell_index(x.y, gy0_, cellh_, ny_) * nx_ + cell_index(x.x, gx0_, cellw_, nx_)];
  }

  std::size_t require_in_domain(const Point2d& p, const char* fn) const
  {
    const std::optional<std::size_t> t = locate_d(p);
    if(!t)
      throw Manifold_splines::Out_of_domain(std::string("Triangular_bspline_2::") + fn + ": point (" + to_string(p) +
                                            ") lies outside the domain triangulation");
    return *t;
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
  Manifold_splines::internal::Dms_triangle_set dms_;
  std::vector<double> knot_bbox_;
  double gx0_ = 0, gy0_ = 0, gx1_ = 0, gy1_ = 0, cell_ = 1, cellw_ = 1, cellh_ = 1;
  std::size_t nx_ = 1, ny_ = 1;
  std::vector<std::vector<std::uint32_t>> grid_;
  std::vector<Value> cps_;
  // the evaluate() fast path (Bezier form, per-edge two-cloud splines)
  Manifold_splines::internal::Dms_fast_evaluation<Dimension, Jet> fast_;
  int stats_resampled_rounds_ = 0;
};

} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_TRIANGULAR_BSPLINE_2_H
