// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_TRIANGULAR_BSPLINE_3_H
#define CGAL_MANIFOLD_SPLINES_TRIANGULAR_BSPLINE_3_H

/// \file Triangular_bspline_3.h
/// Manifold triangular B-splines: DMS splines whose domain is a triangle mesh minus its singular
/// neighbourhoods, whose knots live on the manifold, and which are evaluated through the charts of
/// an affine atlas with the same result in every chart (Gu, He and Qin, *Manifold splines*).

#include <CGAL/Manifold_splines/Affine_atlas_traits.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Triangular_bspline_2.h> // Knot_cloud_options
#include <CGAL/Manifold_splines/internal/Dms_triangle_set.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <boost/graph/graph_traits.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// How control points are attached to the basis functions of a `Triangular_bspline_3`.
enum class Control_point_layout
{
  /// The control net of the manifold-spline paper: \f$c_{I,\beta} = c_{J,\beta'}\f$ whenever their
  /// blossom arguments are the same knots, i.e. one control point per vertex, \f$n-1\f$ per edge and
  /// \f$(n-1)(n-2)/2\f$ per triangle (\f$V + 2E + F\f$ for cubics). About half the unknowns of the full
  /// set, same polynomial reproduction and smoothness.
  SHARED_CONTROL_NET,
  /// One control point per triangle and multi-index, \f$F(n+1)(n+2)/2\f$ in all (the full DMS space).
  FULL
};

namespace internal {
} // namespace internal

} // namespace Manifold_splines

/// \ingroup PkgManifoldSplinesRef
///
/// A manifold triangular B-spline of degree \f$n\f$ with values in \f$\mathbb{R}^d\f$.
///
/// The domain triangles are the faces of the atlas' mesh outside its singular neighbourhoods. Every
/// vertex carries a knot cloud, stored as offsets in the chart of the vertex; every domain triangle
/// \f$J\f$ has a *home chart* that contains the star of \f$J\f$ (the faces sharing a vertex with it),
/// where its knots are developed and its configuration is validated (exactly). A point \f$p\f$ of face
/// \f$f\f$ is evaluated in a chart \f$c \ni f\f$: its chart coordinates are mapped through the
/// transitions into the home chart of every triangle of the star of \f$f\f$, and the DMS basis
/// functions are summed. Transitions are affine and DMS splines are affine invariant, so the value
/// does not depend on \f$c\f$ (measured to round-off by `chart_independence()`).
///
/// \tparam TriangleMesh a model of `FaceListGraph`
/// \tparam AffineAtlas an instance of `CGAL::Affine_atlas` over `TriangleMesh`
/// \tparam Dimension the dimension of the values (3 for surfaces)
///
/// \cgalModels `ManifoldSpline`
template <class TriangleMesh, class AffineAtlas, int Dimension = 3>
class Triangular_bspline_3
{
public:
  /// \name Types
  /// @{

  /// the affine atlas type `AffineAtlas`
  typedef AffineAtlas Atlas;
  /// the mesh type `TriangleMesh`
  typedef TriangleMesh Mesh;
  /// the dimension of the values
  static constexpr int dimension = Dimension;
  /// a vertex of the mesh
  typedef typename boost::graph_traits<TriangleMesh>::vertex_descriptor vertex_descriptor;
  /// a halfedge of the mesh
  typedef typename boost::graph_traits<TriangleMesh>::halfedge_descriptor halfedge_descriptor;
  /// a face of the mesh
  typedef typename boost::graph_traits<TriangleMesh>::face_descriptor face_descriptor;
  /// a point of a chart of the atlas
  typedef typename Atlas::Point_2 Chart_point;
  /// barycentric coordinates relative to the face's vertices in `halfedge(f)` order
  typedef std::array<double, 3> Barycentric_coordinates;
  /// a value of the spline
  typedef Eigen::Matrix<double, Dimension, 1> Value;
  /// value and derivatives with respect to the coordinates of the evaluation chart
  struct Jet
  {
    /// \var Value value
    /// the value
    /// \var Value dx
    /// \f$\partial/\partial x\f$ in the evaluation chart
    /// \var Value dy
    /// \f$\partial/\partial y\f$ in the evaluation chart
    /// \var Value dxx
    /// \f$\partial^2/\partial x^2\f$
    /// \var Value dxy
    /// \f$\partial^2/\partial x\partial y\f$
    /// \var Value dyy
    /// \f$\partial^2/\partial y^2\f$
    Value value = Value::Zero(), dx = Value::Zero(), dy = Value::Zero();
    Value dxx = Value::Zero(), dxy = Value::Zero(), dyy = Value::Zero();
  };
  /// a non-zero basis function (summed over the DMS functions sharing its control point)
  struct Basis_value
  {
    std::size_t control_point; ///< the index of its control point
    /// \var double value
    /// the value of the function
    /// \var double dx
    /// \f$\partial/\partial x\f$ in the evaluation chart
    /// \var double dy
    /// \f$\partial/\partial y\f$ in the evaluation chart
    /// \var double dxx
    /// \f$\partial^2/\partial x^2\f$
    /// \var double dxy
    /// \f$\partial^2/\partial x\partial y\f$
    /// \var double dyy
    /// \f$\partial^2/\partial y^2\f$
    double value, dx, dy, dxx, dxy, dyy;
  };
  /// @}

  /// \name Construction
  /// @{

  /// Builds the spline space of degree `degree` over `tm` minus the singular neighbourhoods of
  /// `atlas`, with automatic, deterministic knot clouds (`options`) validated in the home chart of
  /// every triangle. Control points are zero. `tm` and `atlas` must outlive the spline.
  /// \throws Manifold_splines::Invalid_input for a bad degree or a domain triangle without a home chart,
  ///         Manifold_splines::Invalid_knot_configuration if no valid clouds are found
  Triangular_bspline_3(const TriangleMesh& tm, const Atlas& atlas, int degree,
                       Manifold_splines::Control_point_layout layout = Manifold_splines::Control_point_layout::SHARED_CONTROL_NET,
                       const Manifold_splines::Knot_cloud_options& options = Manifold_splines::Knot_cloud_options())
    : tm_(tm), atlas_(atlas), n_(degree), layout_(layout), dms_(degree < 1 ? 1 : (degree > 5 ? 5 : degree))
  {
    prepare_domain();
    place_clouds(options);
    build_control_layout();
    cps_.assign(number_of_control_points(), Value::Zero());
  }
  /// Same with user-given knot clouds: `offsets[v][r]` (r = 0..degree, `offsets[v][0] == {0,0}`) is
  /// \f$t_{v,r} - v\f$ in the chart of vertex `v` (see `knot_offsets()`), for every vertex in
  /// `vertices(tm)` order; as written by `write_manifold_spline()`.
  /// \throws Manifold_splines::Invalid_knot_configuration naming the face and multi-index that fail
  Triangular_bspline_3(const TriangleMesh& tm, const Atlas& atlas, int degree, Manifold_splines::Control_point_layout layout,
                       const std::vector<std::vector<std::array<double, 2>>>& offsets)
    : tm_(tm), atlas_(atlas), n_(degree), layout_(layout), dms_(degree < 1 ? 1 : (degree > 5 ? 5 : degree))
  {
    using Manifold_splines::Invalid_input;
    prepare_domain();
    if(offsets.size() != verts_.size())
      throw Invalid_input("Triangular_bspline_3: " + std::to_string(offsets.size()) + " knot clouds for " +
                          std::to_string(verts_.size()) + " vertices");
    for(std::size_t v = 0; v < offsets.size(); ++v) {
      if(int(offsets[v].size()) != n_ + 1)
        throw Invalid_input("Triangular_bspline_3: knot cloud of vertex " + std::to_string(v) + " has " +
                            std::to_string(offsets[v].size()) + " knots, expected degree + 1");
      for(const auto& d : offsets[v])
        if(!std::isfinite(d[0]) || !std::isfinite(d[1]))
          throw Invalid_input("Triangular_bspline_3: knot cloud of vertex " + std::to_string(v) + " is not finite");
      if(offsets[v][0][0] != 0 || offsets[v][0][1] != 0)
        throw Invalid_input("Triangular_bspline_3: the first knot of vertex " + std::to_string(v) + " must be the vertex");
    }
    offsets_ = offsets;
    build_triangles();
    for(std::size_t t = 0; t < faces_.size(); ++t) {
      const Manifold_splines::internal::Dms_failure f = check_triangle(t);
      if(f.failed) throw Manifold_splines::Invalid_knot_configuration(f.message, t, f.beta);
    }
    build_control_layout();
    cps_.assign(number_of_control_points(), Value::Zero());
  }
  /// @}

  /// \name Access
  /// @{

  /// the degree \f$n\f$
  int degree() const { return n_; }
  /// the mesh of the domain
  const TriangleMesh& mesh() const { return tm_; }
  /// indices (in `vertices(tm)` order) of the vertices of domain triangle `t`, in `halfedge(f)` order
  const std::array<std::size_t, 3>& triangle_vertices(std::size_t t) const { return tri_verts_[t]; }
  /// the vertex of index `i` (in `vertices(tm)` order)
  vertex_descriptor vertex(std::size_t i) const { return verts_[i]; }
  /// number of vertices of the domain mesh
  std::size_t number_of_vertices() const { return verts_.size(); }
  /// the knot offsets of all vertices (see the constructor taking them)
  const std::vector<std::vector<std::array<double, 2>>>& all_knot_offsets() const { return offsets_; }
  /// how the control points are shared among the DMS basis functions
  Manifold_splines::Control_point_layout layout() const { return layout_; }
  /// the atlas of the domain
  const Atlas& atlas() const { return atlas_; }
  /// number of domain triangles (faces outside the singular neighbourhoods)
  std::size_t number_of_triangles() const { return faces_.size(); }
  /// the face of domain triangle `t`
  face_descriptor triangle_face(std::size_t t) const { return faces_[t]; }
  /// the domain triangle of face `f`, or -1 for a face of a singular neighbourhood
  long domain_triangle(face_descriptor f) const { return tri_of_face_[face_id(f)]; }
  /// number of DMS basis functions \f$F(n+1)(n+2)/2\f$
  std::size_t number_of_basis_functions() const { return faces_.size() * nb_; }
  /// number of control points (depends on the layout)
  std::size_t number_of_control_points() const { return n_control_; }
  /// the control point of \f$N^t_\beta\f$ (local index `b` of `multi_indices()`)
  std::size_t control_point_index(std::size_t t, std::size_t b) const { return control_of_basis_[t * nb_ + b]; }
  /// multi-indices of order `degree()`, in local order; entry m refers to the m-th vertex of the
  /// triangle in `halfedge(f)` order
  const std::vector<std::array<int, 3>>& multi_indices() const { return dms_.layout().betas; }
  /// the home chart of domain triangle `t`
  std::size_t home_chart(std::size_t t) const { return home_[t]; }
  /// knot `r` of the cloud of the `m`-th vertex of triangle `t`, in its home chart
  Chart_point knot(std::size_t t, int m, int r) const
  {
    const Manifold_splines::internal::Point2d& p = dms_.knot_g(t, m, r);
    return Chart_point{p.x, p.y};
  }
  /// offsets \f$\delta_{v,r} = t_{v,r} - v\f$ of the knot cloud of vertex `v` (in the chart of `v`)
  const std::vector<std::array<double, 2>>& knot_offsets(vertex_descriptor v) const { return offsets_[vertex_id(v)]; }
  /// number of resampling rounds the automatic placement needed
  int knot_resampling_rounds() const { return resampling_rounds_; }
  /// @}

  /// \name Control points
  /// @{

  /// Sets all control points, in the order of `control_point_index()` (`number_of_control_points()` of them).
  /// \throws Manifold_splines::Invalid_input for a wrong number of control points or a non-finite one
  void set_control_points(const std::vector<Value>& c)
  {
    if(c.size() != number_of_control_points())
      throw Manifold_splines::Invalid_input("Triangular_bspline_3::set_control_points: " + std::to_string(c.size()) +
                                            " given, " + std::to_string(number_of_control_points()) + " expected");
    for(std::size_t i = 0; i < c.size(); ++i)
      if(!c[i].allFinite())
        throw Manifold_splines::Invalid_input("Triangular_bspline_3::set_control_points: control point " +
                                              std::to_string(i) + " is not finite");
    cps_ = c;
    refresh_basis_controls();
  }
  /// the control points, in the order of `control_point_index()`
  const std::vector<Value>& control_points() const { return cps_; }

  /// The blossom arguments of the control point of \f$N^t_\beta\f$ mapped into chart `c`, or an
  /// empty vector when a knot cannot be mapped there (no transition from the home chart).
  std::vector<Chart_point> blossom_arguments(std::size_t t, std::size_t b, std::size_t c) const
  {
    std::vector<Chart_point> out;
    const std::size_t h = home_[t];
    if(!atlas_.has_transition(h, c)) return out;
    const std::array<int, 3>& be = dms_.layout().betas[b];
    for(int m = 0; m < 3; ++m)
      for(int r = 0; r < be[m]; ++r) out.push_back(atlas_.map_point(h, c, knot(t, m, r)));
    return out;
  }
  /// @}

  /// \name Evaluation
  /// @{

  /// Value and derivatives (up to `derivative_order`, with respect to the coordinates of chart `c`)
  /// at the surface point `(f, b)`, evaluated in chart `c` (which must contain `f`).
  /// \throws Manifold_splines::Out_of_domain if `f` belongs to a singular neighbourhood,
  ///         Manifold_splines::Invalid_input if `c` does not contain `f` or `b` is not barycentric
  Jet evaluate(face_descriptor f, const Barycentric_coordinates& b, std::size_t c, int derivative_order = 0) const
  {
    Jet out;
    accumulate(f, b, c, derivative_order, [&](std::size_t t, std::size_t bi, const Manifold_splines::internal::Simplex_jet& j) {
      const Value& cp = basis_cps_[t * nb_ + bi];
      out.value += j.v * cp;
      if(derivative_order >= 1) { out.dx += j.dx * cp; out.dy += j.dy * cp; }
      if(derivative_order >= 2) { out.dxx += j.dxx * cp; out.dxy += j.dxy * cp; out.dyy += j.dyy * cp; }
    }, &out);
    return out;
  }
  /// same, in the preferred chart of `f`
  Jet evaluate(face_descriptor f, const Barycentric_coordinates& b, int derivative_order = 0) const
  {
    return evaluate(f, b, atlas_.preferred_chart(check_face(f)), derivative_order);
  }
  /// unit normal \f$F_x \times F_y / |F_x \times F_y|\f$ (surfaces, `Dimension == 3`); chart independent
  Value normal(face_descriptor f, const Barycentric_coordinates& b) const
  {
    static_assert(Dimension == 3, "normals need Dimension == 3");
    const Jet j = evaluate(f, b, 1);
    Eigen::Vector3d nn = Eigen::Vector3d(j.dx).cross(Eigen::Vector3d(j.dy));
    const double l = nn.norm();
    if(!(l > 0))
      throw Manifold_splines::Numerical_failure("Triangular_bspline_3::normal: degenerate tangent plane");
    return Value(nn / l);
  }
  /// All non-zero basis functions at `(f, b)` in chart `c`, merged by control point: the row of
  /// an evaluation stencil.
  void basis_functions(face_descriptor f, const Barycentric_coordinates& b, std::size_t c, std::vector<Basis_value>& out,
                       int derivative_order = 0) const
  {
    out.clear();
    accumulate(f, b, c, derivative_order, [&](std::size_t t, std::size_t bi, const Manifold_splines::internal::Simplex_jet& j) {
      const std::size_t cp = control_of_basis_[t * nb_ + bi];
      // a few dozen entries at most: a linear search beats a map
      std::size_t k = 0;
      while(k < out.size() && out[k].control_point != cp) ++k;
      if(k == out.size()) out.push_back(Basis_value{cp, 0, 0, 0, 0, 0, 0});
      Basis_value& v = out[k];
      v.value += j.v; v.dx += j.dx; v.dy += j.dy; v.dxx += j.dxx; v.dxy += j.dxy; v.dyy += j.dyy;
    }, nullptr);
  }
  /// Largest difference of the value at `(f, b)` over all charts containing `f`, relative to
  /// the largest control point norm (0 when only one chart contains `f`).
  double chart_independence(face_descriptor f, const Barycentric_coordinates& b) const
  {
    const std::vector<std::size_t>& charts = atlas_.charts_of_face(check_face(f));
    double scale = 0;
    for(const Value& c : cps_) scale = (std::max)(scale, c.norm());
    if(charts.size() < 2 || scale == 0) return 0;
    const Value v0 = evaluate(f, b, charts[0], 0).value;
    double worst = 0;
    for(std::size_t i = 1; i < charts.size(); ++i)
      worst = (std::max)(worst, (evaluate(f, b, charts[i], 0).value - v0).norm() / scale);
    return worst;
  }
  /// @}

private:
  typedef Manifold_splines::internal::Point2d Point2d;

  // ---------------------------------------------------------------- indexing
  // degree check, mesh indexing and home charts: what both constructors do before the knots
  void prepare_domain()
  {
    if(n_ < 1 || n_ > Manifold_splines::internal::Dms_triangle_set::max_degree)
      throw Manifold_splines::Invalid_input("Triangular_bspline_3: degree " + std::to_string(n_) + " out of range [1, 5]");
    nb_ = Manifold_splines::internal::number_of_multi_indices(n_);
    K_ = 3 * (n_ + 1);
    index_mesh();
    choose_charts();
  }

  std::size_t vertex_id(vertex_descriptor v) const { return get(vid_, v); }
  std::size_t face_id(face_descriptor f) const { return get(fid_, f); }
  face_descriptor check_face(face_descriptor f) const
  {
    if(tri_of_face_[face_id(f)] < 0)
      throw Manifold_splines::Out_of_domain("Triangular_bspline_3: face " + std::to_string(face_id(f)) +
                                            " lies in a removed singular neighbourhood");
    return f;
  }

  void index_mesh()
  {
    vid_ = get(CGAL::dynamic_vertex_property_t<std::size_t>(), tm_);
    fid_ = get(CGAL::dynamic_face_property_t<std::size_t>(), tm_);
    std::size_t i = 0;
    for(vertex_descriptor v : vertices(tm_)) { put(vid_, v, i++); verts_.push_back(v); }
    i = 0;
    for(face_descriptor f : faces(tm_)) put(fid_, f, i++);
    tri_of_face_.assign(i, -1);
    for(face_descriptor f : faces(tm_)) {
      if(atlas_.is_singular(f)) continue;
      tri_of_face_[face_id(f)] = long(faces_.size());
      faces_.push_back(f);
      const halfedge_descriptor h = halfedge(f, tm_);
      tri_verts_.push_back({vertex_id(source(h, tm_)), vertex_id(target(h, tm_)), vertex_id(target(next(h, tm_), tm_))});
    }
    if(faces_.empty()) throw Manifold_splines::Invalid_input("Triangular_bspline_3: the domain has no triangle");
    // star of every domain triangle: the domain triangles sharing a vertex with it
    std::vector<std::vector<std::size_t>> tris_of_vertex(verts_.size());
    for(std::size_t t = 0; t < faces_.size(); ++t)
      for(std::size_t v : tri_verts_[t]) tris_of_vertex[v].push_back(t);
    star_.assign(faces_.size(), {});
    for(std::size_t t = 0; t < faces_.size(); ++t) {
      std::set<std::size_t> s;
      for(std::size_t v : tri_verts_[t]) s.insert(tris_of_vertex[v].begin(), tris_of_vertex[v].end());
      star_[t].assign(s.begin(), s.end());
    }
    tris_of_vertex_ = std::move(tris_of_vertex);
  }

  // Home chart of every triangle: the chart containing the most of its star (ties: the preferred
  // chart); every vertex develops its cloud in the chart rooted at it, if any.
  void choose_charts()
  {
    home_.assign(faces_.size(), 0);
    for(std::size_t t = 0; t < faces_.size(); ++t) {
      const std::vector<std::size_t>& charts = atlas_.charts_of_face(faces_[t]);
      if(charts.empty())
        throw Manifold_splines::Invalid_input("Triangular_bspline_3: domain face " + std::to_string(face_id(faces_[t])) +
                                              " is in no chart of the atlas");
      std::size_t best = atlas_.preferred_chart(faces_[t]);
      std::size_t best_count = 0;
      for(std::size_t s : star_[t]) best_count += atlas_.chart_contains(best, faces_[s]);
      for(std::size_t c : charts) {
        std::size_t count = 0;
        for(std::size_t s : star_[t]) count += atlas_.chart_contains(c, faces_[s]);
        if(count > best_count) { best = c; best_count = count; }
      }
      home_[t] = best;
    }
    vertex_chart_.assign(verts_.size(), std::size_t(-1));
    for(std::size_t c = 0; c < atlas_.number_of_charts(); ++c) {
      const std::size_t v = vertex_id(atlas_.chart_root(c));
      if(vertex_chart_[v] == std::size_t(-1)) vertex_chart_[v] = c;
    }
    for(std::size_t t = 0; t < faces_.size(); ++t)
      for(std::size_t v : tri_verts_[t])
        if(vertex_chart_[v] == std::size_t(-1)) vertex_chart_[v] = home_[t];
  }

  // Knot t_{v,r} of triangle t developed in its home chart: the vertex's chart position there plus
  // the offset carried by the transition from the vertex's chart (a rotation for quarter turns).
  Point2d developed_knot(std::size_t t, int m, int r) const
  {
    const std::size_t v = tri_verts_[t][m];
    const std::size_t h = home_[t];
    const Chart_point pv = atlas_.chart_point(h, verts_[v]);
    if(r == 0) return Point2d{pv[0], pv[1]};
    const std::array<double, 2>& d = offsets_[v][r];
    const std::size_t cv = vertex_chart_[v];
    if(cv == h || !atlas_.has_transition(cv, h)) return Point2d{pv[0] + d[0], pv[1] + d[1]};
    const Chart_point q = atlas_.chart_point(cv, verts_[v]);
    const Chart_point a = atlas_.map_point(cv, h, q);
    const Chart_point b = atlas_.map_point(cv, h, Chart_point{q[0] + d[0], q[1] + d[1]});
    return Point2d{pv[0] + (b[0] - a[0]), pv[1] + (b[1] - a[1])};
  }

  void build_triangles()
  {
    dms_ = Manifold_splines::internal::Dms_triangle_set(n_);
    std::vector<Point2d> ref(K_);
    for(std::size_t t = 0; t < faces_.size(); ++t) {
      for(int m = 0; m < 3; ++m)
        for(int r = 0; r <= n_; ++r) ref[m * (n_ + 1) + r] = developed_knot(t, m, r);
      dms_.add(ref.data(), ref[0]);
    }
  }

  void place_clouds(const Manifold_splines::Knot_cloud_options& opt)
  {
    using Manifold_splines::internal::det3;
    if(!(opt.radius_factor > 0 && opt.radius_factor <= 0.5 && opt.min_radius_fraction >= 0 &&
         opt.min_radius_fraction <= 1 && opt.max_attempts >= 1))
      throw Manifold_splines::Invalid_input("Knot_cloud_options: radius_factor must be in (0, 0.5], "
                                            "min_radius_fraction in [0, 1], max_attempts >= 1");
    // cloud radius: a fraction of the smallest inradius of the incident triangles (chart metric)
    std::vector<double> rho(verts_.size(), std::numeric_limits<double>::infinity());
    for(std::size_t t = 0; t < faces_.size(); ++t) {
      const std::array<Chart_point, 3> p = atlas_.chart_points(home_[t], faces_[t]);
      const Point2d a{p[0][0], p[0][1]}, b{p[1][0], p[1][1]}, c{p[2][0], p[2][1]};
      const double per = std::hypot(b.x - a.x, b.y - a.y) + std::hypot(c.x - b.x, c.y - b.y) + std::hypot(a.x - c.x, a.y - c.y);
      const double inradius = std::abs(det3(a, b, c)) / per;
      for(std::size_t v : tri_verts_[t]) rho[v] = (std::min)(rho[v], inradius);
    }
    std::mt19937_64 gen(opt.seed);
    auto u01 = [&] { return double(gen() >> 11) * (1.0 / 9007199254740992.0); };
    offsets_.assign(verts_.size(), std::vector<std::array<double, 2>>(n_ + 1, std::array<double, 2>{0, 0}));
    auto sample = [&](std::size_t v) {
      if(!std::isfinite(rho[v])) return;
      for(int r = 1; r <= n_; ++r) {
        const double ang = 2 * M_PI * u01();
        const double rad = opt.radius_factor * rho[v] * (opt.min_radius_fraction + (1 - opt.min_radius_fraction) * u01());
        offsets_[v][r] = {rad * std::cos(ang), rad * std::sin(ang)};
      }
    };
    for(std::size_t v = 0; v < verts_.size(); ++v) sample(v);
    Manifold_splines::internal::Dms_failure last;
    std::size_t last_t = 0;
    for(int attempt = 0; attempt < opt.max_attempts; ++attempt) {
      build_triangles();
      std::set<std::size_t> resample;
      for(std::size_t t = 0; t < faces_.size(); ++t) {
        const Manifold_splines::internal::Dms_failure f = check_triangle(t);
        if(f.failed) {
          resample.insert(tri_verts_[t][attempt % 3]);
          last = f;
          last_t = t;
        }
      }
      if(resample.empty()) {
        resampling_rounds_ = attempt;
        return;
      }
      for(std::size_t v : resample) sample(v);
    }
    throw Manifold_splines::Invalid_knot_configuration("Triangular_bspline_3: no valid knot clouds after " +
                                                         std::to_string(opt.max_attempts) + " rounds; last failure: " +
                                                         last.message,
                                                       last_t, last.beta);
  }

  Manifold_splines::internal::Dms_failure check_triangle(std::size_t t) const
  {
    return dms_.check(t, "domain face " + std::to_string(face_id(faces_[t])), [&](int k) {
      return "knot " + std::to_string(k % (n_ + 1)) + " of vertex " + std::to_string(tri_verts_[t][k / (n_ + 1)]);
    });
  }

  // Control point of every DMS basis function, numbered canonically: independently of which corner
  // halfedge(f) starts at, so that a spline written and read back has the same numbering.
  // Shared layout: the blossom arguments of N^t_beta are the first beta_m knots of the cloud of the
  // m-th vertex, so the sorted (vertex, beta_m) pairs name the control point; points are numbered in
  // the order of these names. Full layout: triangle-major, multi-indices taken from the triangle's
  // smallest vertex on.
  void build_control_layout()
  {
    const std::vector<std::array<int, 3>>& betas = dms_.layout().betas;
    control_of_basis_.assign(faces_.size() * nb_, 0);
    if(layout_ == Manifold_splines::Control_point_layout::FULL) {
      for(std::size_t t = 0; t < faces_.size(); ++t) {
        const std::array<std::size_t, 3>& T = tri_verts_[t];
        const int k = int(std::min_element(T.begin(), T.end()) - T.begin());
        for(std::size_t b = 0; b < nb_; ++b) {
          const std::array<int, 3> r{betas[b][k], betas[b][(k + 1) % 3], betas[b][(k + 2) % 3]};
          control_of_basis_[t * nb_ + b] = t * nb_ + Manifold_splines::internal::multi_index_rank(r);
        }
      }
      n_control_ = control_of_basis_.size();
      return;
    }
    typedef std::vector<std::pair<std::size_t, int>> Key;
    std::vector<Key> keys(control_of_basis_.size());
    std::map<Key, std::size_t> key_index;
    for(std::size_t t = 0; t < faces_.size(); ++t)
      for(std::size_t b = 0; b < nb_; ++b) {
        Key& key = keys[t * nb_ + b];
        for(int m = 0; m < 3; ++m)
          if(betas[b][m] > 0) key.push_back({tri_verts_[t][m], betas[b][m]});
        std::sort(key.begin(), key.end());
        key_index.emplace(key, 0);
      }
    std::size_t i = 0;
    for(auto& kv : key_index) kv.second = i++;
    for(std::size_t j = 0; j < keys.size(); ++j) control_of_basis_[j] = key_index[keys[j]];
    n_control_ = key_index.size();
  }

  void refresh_basis_controls()
  {
    basis_cps_.resize(control_of_basis_.size());
    for(std::size_t i = 0; i < control_of_basis_.size(); ++i) basis_cps_[i] = cps_[control_of_basis_[i]];
  }

  // Calls f(t, b, jet) for every DMS basis function of the star of face f not vanishing at (f, b),
  // evaluated from chart c. With `fast` given, a point inside the inner region of its own triangle
  // is evaluated by the B-patch into *fast instead (order <= 2).
  template <class Fn>
  void accumulate(face_descriptor f, const Barycentric_coordinates& bc, std::size_t c, int order, Fn&& fn, Jet* fast) const
  {
    if(order < 0 || order > 2)
      throw Manifold_splines::Invalid_input("Triangular_bspline_3: derivative order " + std::to_string(order) + " not in {0,1,2}");
    check_face(f);
    const double s = bc[0] + bc[1] + bc[2];
    if(!(std::isfinite(s) && std::abs(s - 1) <= 1e-12 && bc[0] >= -1e-12 && bc[1] >= -1e-12 && bc[2] >= -1e-12))
      throw Manifold_splines::Invalid_input("Triangular_bspline_3: (" + std::to_string(bc[0]) + ", " +
                                            std::to_string(bc[1]) + ", " + std::to_string(bc[2]) +
                                            ") are not barycentric coordinates of a point of the face");
    if(!atlas_.chart_contains(c, f))
      throw Manifold_splines::Invalid_input("Triangular_bspline_3: chart " + std::to_string(c) + " does not contain face " +
                                            std::to_string(face_id(f)));
    if(basis_cps_.size() != control_of_basis_.size()) const_cast<Triangular_bspline_3*>(this)->refresh_basis_controls();
    const std::size_t t0 = std::size_t(tri_of_face_[face_id(f)]);
    const Chart_point xc = atlas_.chart_point(c, f, bc);
    // Triangle t developed in chart c itself (translation atlases): anchor = its first vertex in c,
    // knots = anchor + the chart-independent local knots; exact decisions on these coordinates.
    const Point2d x_c{xc[0], xc[1]};
    // Through any vertex of t that chart cc contains (the local knots are chart independent for
    // translations): anchor = its chart position minus its local position. Triangles of the star
    // of f share a vertex with f, which every chart containing f contains.
    auto develop_anchor = [&](std::size_t cc, std::size_t t, Point2d& anchor) {
      const Point2d* l = dms_.local_knots(t);
      int m = 0;
      while(m < 2 && !atlas_.chart_contains(cc, verts_[tri_verts_[t][m]])) ++m;
      const Chart_point a = atlas_.chart_point(cc, verts_[tri_verts_[t][m]]);
      const Point2d& lm = l[m * (n_ + 1)];
      anchor = Point2d{a[0] - lm.x, a[1] - lm.y};
    };
    auto develop_in = [&](std::size_t cc, std::size_t t, Point2d& anchor, Point2d* ref) {
      develop_anchor(cc, t, anchor);
      const Point2d* l = dms_.local_knots(t);
      for(int k = 0; k < K_; ++k) ref[k] = Point2d{anchor.x + l[k].x, anchor.y + l[k].y};
    };
    auto has_vertices = [&](std::size_t cc, std::size_t t) {
      for(std::size_t v : tri_verts_[t])
        if(atlas_.chart_contains(cc, verts_[v])) return true;
      return false;
    };
    constexpr bool translations = Manifold_splines::internal::Is_translation_traits<typename Atlas::Traits>::value;
    Point2d ref[3 * (Manifold_splines::internal::Dms_triangle_set::max_degree + 1)];
    if(fast && translations) {
      Point2d anchor;
      develop_in(c, t0, anchor, ref); // c contains f, hence its vertices
      const Point2d xl = x_c - anchor;
      if(dms_.in_inner_region(t0, xl)) {
        *fast = dms_.template b_patch<Jet>(t0, &basis_cps_[t0 * nb_], xl, order);
        return;
      }
    }
    for(std::size_t t : star_[t0]) {
      if(translations && has_vertices(c, t)) {
        Point2d anchor;
        develop_anchor(c, t, anchor);
        const Point2d xl = x_c - anchor;
        // reject by the knots' bounding box before developing the knots
        const double* bb = dms_.local_knot_bbox(t);
        if(xl.x < bb[0] || xl.x > bb[1] || xl.y < bb[2] || xl.y > bb[3]) continue;
        develop_in(c, t, anchor, ref);
        dms_.for_each_basis_function(t, ref, x_c, xl, order,
                                     [&](std::size_t b, const Manifold_splines::internal::Simplex_jet& j) { fn(t, b, j); });
        continue;
      }
      const std::size_t h = home_[t];
      if(atlas_.has_transition(c, h)) {
        const Chart_point p = atlas_.map_point(c, h, xc);
        const Point2d x{p[0], p[1]};
        const bool rotated = order > 0 && !is_identity_rotation(h, c);
        dms_.for_each_basis_function(t, dms_.reference_knots(t), x, x - dms_.anchor(t), order,
                                     [&](std::size_t b, const Manifold_splines::internal::Simplex_jet& j) {
                                       if(!rotated) fn(t, b, j);
                                       else fn(t, b, rotate_jet(j, h, c));
                                     });
        continue;
      }
      // another chart holding f and the whole triangle (translations: derivatives unchanged)
      bool done = false;
      if(translations)
        for(std::size_t cc : atlas_.charts_of_face(f))
          if(has_vertices(cc, t)) {
            const Chart_point p = atlas_.chart_point(cc, f, bc);
            const Point2d x{p[0], p[1]};
            Point2d anchor;
            develop_in(cc, t, anchor, ref);
            dms_.for_each_basis_function(t, ref, x, x - anchor, order,
                                         [&](std::size_t b, const Manifold_splines::internal::Simplex_jet& j) { fn(t, b, j); });
            done = true;
            break;
          }
      if(!done)
        throw Manifold_splines::Numerical_failure("Triangular_bspline_3: no chart holds face " + std::to_string(face_id(f)) +
                                                  " together with its neighbour " + std::to_string(face_id(faces_[t])));
    }
  }

  // Derivatives computed in a home chart h are expressed in chart c through the linear part of the
  // transition c -> h (identity for translations, a quarter turn for polycube atlases).
  std::array<double, 4> linear_part(std::size_t c, std::size_t h) const
  {
    if(c == h || !atlas_.has_transition(c, h)) return {1, 0, 0, 1};
    const Chart_point o = atlas_.map_point(c, h, Chart_point{0, 0});
    const Chart_point ex = atlas_.map_point(c, h, Chart_point{1, 0});
    const Chart_point ey = atlas_.map_point(c, h, Chart_point{0, 1});
    return {std::round(ex[0] - o[0]), std::round(ey[0] - o[0]), std::round(ex[1] - o[1]), std::round(ey[1] - o[1])};
  }
  bool is_identity_rotation(std::size_t h, std::size_t c) const
  {
    const std::array<double, 4> A = linear_part(c, h);
    return A[0] == 1 && A[1] == 0 && A[2] == 0 && A[3] == 1;
  }
  // chain rule for x_h = A x_c + t: d/dx_c = A^T d/dx_h
  Manifold_splines::internal::Simplex_jet rotate_jet(const Manifold_splines::internal::Simplex_jet& j, std::size_t h,
                                                     std::size_t c) const
  {
    const std::array<double, 4> A = linear_part(c, h);
    Manifold_splines::internal::Simplex_jet r = j;
    r.dx = A[0] * j.dx + A[2] * j.dy;
    r.dy = A[1] * j.dx + A[3] * j.dy;
    // H_c = A^T H_h A
    const double h00 = j.dxx, h01 = j.dxy, h11 = j.dyy;
    const double b00 = A[0] * h00 + A[2] * h01, b01 = A[0] * h01 + A[2] * h11;
    const double b10 = A[1] * h00 + A[3] * h01, b11 = A[1] * h01 + A[3] * h11;
    r.dxx = b00 * A[0] + b01 * A[2];
    r.dxy = b00 * A[1] + b01 * A[3];
    r.dyy = b10 * A[1] + b11 * A[3];
    return r;
  }
  Jet rotate_to_chart(const Jet& j, std::size_t t, std::size_t c) const
  {
    const std::array<double, 4> A = linear_part(c, home_[t]);
    if(A[0] == 1 && A[1] == 0 && A[2] == 0 && A[3] == 1) return j;
    Jet r = j;
    r.dx = A[0] * j.dx + A[2] * j.dy;
    r.dy = A[1] * j.dx + A[3] * j.dy;
    const Value b00 = A[0] * j.dxx + A[2] * j.dxy, b01 = A[0] * j.dxy + A[2] * j.dyy;
    const Value b10 = A[1] * j.dxx + A[3] * j.dxy, b11 = A[1] * j.dxy + A[3] * j.dyy;
    r.dxx = b00 * A[0] + b01 * A[2];
    r.dxy = b00 * A[1] + b01 * A[3];
    r.dyy = b10 * A[1] + b11 * A[3];
    return r;
  }

  typedef typename boost::property_map<TriangleMesh, CGAL::dynamic_vertex_property_t<std::size_t>>::const_type Vertex_id_map;
  typedef typename boost::property_map<TriangleMesh, CGAL::dynamic_face_property_t<std::size_t>>::const_type Face_id_map;

  const TriangleMesh& tm_;
  const Atlas& atlas_;
  int n_;
  Manifold_splines::Control_point_layout layout_;
  std::size_t nb_ = 0;
  int K_ = 0;
  Vertex_id_map vid_;
  Face_id_map fid_;
  std::vector<vertex_descriptor> verts_;
  std::vector<face_descriptor> faces_;
  std::vector<long> tri_of_face_;
  std::vector<std::array<std::size_t, 3>> tri_verts_;
  std::vector<std::vector<std::size_t>> star_, tris_of_vertex_;
  std::vector<std::size_t> home_, vertex_chart_;
  std::vector<std::vector<std::array<double, 2>>> offsets_;
  Manifold_splines::internal::Dms_triangle_set dms_;
  std::vector<std::size_t> control_of_basis_;
  std::size_t n_control_ = 0;
  std::vector<Value> cps_, basis_cps_;
  int resampling_rounds_ = 0;
};

} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_TRIANGULAR_BSPLINE_3_H
