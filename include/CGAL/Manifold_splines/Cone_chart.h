// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_CONE_CHART_H
#define CGAL_MANIFOLD_SPLINES_CONE_CHART_H

/// \file Cone_chart.h
/// The cone chart of a singular point: one flat disk coordinate \f$\zeta\f$ over a singular
/// neighbourhood and the ring of faces around it, in which the flat metric of the ring (a cone of
/// angle \f$\alpha\f$ around the neighbourhood) becomes the plane (the user manual, "Hole regions").

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/internal/Exact_predicates_2.h>
#include <CGAL/Manifold_splines/internal/Foldover_free_untangling.h>

#include <Eigen/SparseLU>

#include <CGAL/boost/graph/properties.h>
#include <boost/graph/graph_traits.hpp>
#include <CGAL/boost/graph/iterator.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// What a `Cone_chart` found.
struct Cone_chart_report
{
  /// total angle of the flat metric around the inner region, radians: \f$2\pi(m+1)\f$ at a zero of
  /// multiplicity \f$m\f$ of a 1-form, \f$k\pi/2\f$ at a polycube corner of \f$k\f$ squares, 0 at a
  /// pole (a cylindrical end, `exponential`)
  double cone_angle = 0;
  bool exponential = false;              ///< \f$\zeta = \exp(\kappa (z - c))\f$ instead of \f$(z - c)^{2\pi/\alpha}\f$
  /// \var std::size_t faces
  /// faces of the region
  std::size_t faces = 0, ring_faces = 0; ///< faces of the region outside the inner region
  std::size_t developed_faces = 0;       ///< faces where the metric is used (the analytic chart)
  std::size_t inner_vertices = 0;        ///< vertices placed by the harmonic extension (not on a developed face)
  bool untangled = false;                ///< the harmonic extension folded and was untangled
  /// largest difference of \f$\zeta\f$ at a vertex between two ring faces, relative to the chart's radius
  double consistency_max = 0;
  std::size_t inverted_faces = 0;        ///< faces whose \f$\zeta\f$ triangle is not counterclockwise (exact)
};

/// \ingroup PkgManifoldSplinesRef
/// The cone chart \f$\zeta\f$ of a singular point (Grimm–Hughes 1995, Ying–Zorin 2004).
///
/// The input is a region of faces of `tm` that is a topological disk, an inner region (a disk
/// inside it, not touching its boundary: the singular neighbourhood) and a flat metric on the ring
/// between them, given by the vector of every halfedge in a chart of its face (a 1-form's value, or
/// the difference of two chart coordinates); on a shared edge the two vectors may differ by a
/// rotation (a quarter turn between polycube charts, none for a 1-form). The ring is developed
/// into the plane (coordinate \f$z\f$); its total angle \f$\alpha\f$ around the inner region is
/// \f$\sum (\theta_v - \pi)\f$ over the visits \f$v\f$ of the inner boundary (\f$\theta_v\f$ the ring's
/// angle there, Gauss–Bonnet), and
/// - \f$\zeta = (z - c)^{2\pi/\alpha}\f$ (the branch followed from face to face) when \f$\alpha > 0\f$,
///   with \f$c\f$ the fixed point of the development's rotation around the region, or the mean of
///   the inner boundary when that rotation is the identity (\f$\alpha\f$ a multiple of \f$2\pi\f$:
///   a zero of a 1-form, where \f$z - c\f$ is \f$\zeta^{m+1}\f$ up to a smooth change of \f$\zeta\f$);
/// - \f$\zeta = \exp(\pm 2\pi i (z - c) / P)\f$ when \f$\alpha = 0\f$ (a pole: the development is
///   periodic with period \f$P\f$), the sign taking the inner region to the centre.
///
/// Both are single-valued and holomorphic in \f$z\f$ on the ring (checked at every shared vertex),
/// so a function smooth in the chart coordinates of the ring is smooth in \f$\zeta\f$ there. On the
/// inner faces, whose metric is not used (zeros, flipped faces), \f$\zeta\f$ is the harmonic
/// extension of its values on the inner boundary (untangled by `untangle_triangulation_2()` when it
/// folds), corrected on the edges shared with the ring to follow the analytic \f$\zeta\f$ there, so
/// that the chart is continuous. \f$\zeta\f$ is scaled to the unit disk (largest \f$|\zeta|\f$ at a
/// vertex of the region is 1). Every face's \f$\zeta\f$ triangle must be counterclockwise (exact
/// predicate), else the construction throws.
///
/// \tparam TriangleMesh a model of `FaceGraph`
template <class TriangleMesh>
class Cone_chart
{
public:
  /// the graph traits of `TriangleMesh`
  typedef boost::graph_traits<TriangleMesh> GT;
  /// a face of the mesh
  typedef typename GT::face_descriptor face_descriptor;
  /// a halfedge of the mesh
  typedef typename GT::halfedge_descriptor halfedge_descriptor;
  /// a vertex of the mesh
  typedef typename GT::vertex_descriptor vertex_descriptor;
  /// a complex number: a value of \f$\zeta\f$ or of the developed coordinate \f$z\f$
  typedef std::complex<double> Complex;
  typedef std::array<double, 3> Barycentric_coordinates; ///< corner `m`: source of the `m`-th halfedge from `halfedge(f)`

  /// builds the chart of `region` around `inner`; `edge_vector(h)` is the vector of halfedge `h`
  /// (target minus source) in a chart of `face(h)`, called for the halfedges of the ring's faces.
  /// \throws Numerical_failure if the regions are not disks as described, the metric has no
  /// consistent cone angle or the chart is not an embedding
  template <class EdgeVector>
  Cone_chart(const TriangleMesh& tm, const std::vector<face_descriptor>& region, const std::vector<face_descriptor>& inner,
             const EdgeVector& edge_vector)
      : Cone_chart(tm, region, inner, inner, edge_vector)
  {}
  /// the same, with the metric used on every face of the region: the singular point is the vertex
  /// `cone_vertex` (a zero of a 1-form at a single vertex, a polycube corner), the centre \f$c\f$ its
  /// developed position and \f$\alpha\f$ the angle sum there
  template <class EdgeVector>
  Cone_chart(const TriangleMesh& tm, const std::vector<face_descriptor>& region, const std::vector<face_descriptor>& inner,
             vertex_descriptor cone_vertex, const EdgeVector& edge_vector)
      : tm_(tm), cone_vertex_(cone_vertex), has_cone_vertex_(true)
  {
    set_roles(region, inner, {});
    for(halfedge_descriptor h : halfedges_around_target(halfedge(cone_vertex, tm_), tm_))
      if(!is_developed(face(h, tm_))) fail("a face around the cone vertex is not an inner face");
    develop(edge_vector);
    report_.cone_angle = 0;
    for(halfedge_descriptor h : halfedges_around_target(halfedge(cone_vertex, tm_), tm_)) {
      const halfedge_descriptor g = next(h, tm_); // from the cone vertex
      report_.cone_angle += corner_angle(g, edge_vector);
    }
    choose_map();
    lift_and_check();
    extend_inside({});
    normalize_and_check();
  }
  /// the same, with the metric used on the inner faces too except on `core` (a disk of inner faces
  /// around the singular point: the faces of a zero, or flipped faces), where \f$\zeta\f$ is the
  /// harmonic extension
  template <class EdgeVector>
  Cone_chart(const TriangleMesh& tm, const std::vector<face_descriptor>& region, const std::vector<face_descriptor>& inner,
             const std::vector<face_descriptor>& core, const EdgeVector& edge_vector)
      : tm_(tm)
  {
    set_roles(region, inner, core);
    if(euler(core) != 1) fail("the core is not a disk (Euler characteristic " + std::to_string(euler(core)) + ")");
    develop(edge_vector);
    report_.cone_angle = measure_cone_angle(edge_vector);
    choose_map();
    lift_and_check();
    extend_inside(core);
    normalize_and_check();
  }

  /// what the construction found
  const Cone_chart_report& report() const { return report_; }
  /// whether `f` is a face of the region
  bool contains(face_descriptor f) const { return role_.count(f) > 0; }
  /// whether `f` is a face of the inner region
  bool is_inner(face_descriptor f) const
  {
    auto it = role_.find(f);
    return it != role_.end() && it->second != Ring;
  }
  /// \f$\zeta\f$ of a vertex of the region
  Complex vertex_coordinate(vertex_descriptor v) const { return zeta_.at(v); }
  /// \f$\zeta\f$ at the point of face `f` of the region with barycentric coordinates `b`
  Complex operator()(face_descriptor f, const Barycentric_coordinates& b) const
  {
    auto it = ring_.find(f);
    if(it != ring_.end()) return scale_ * analytic(it->second, b);
    const auto c = corners(f);
    Complex z = 0;
    for(int k = 0; k < 3; ++k) z += b[std::size_t(k)] * zeta_.at(c[std::size_t(k)]);
    // on an edge shared with the ring, follow the ring's analytic chart (side-vertex correction:
    // exact on that edge, zero at the opposite corner and on the other edges)
    auto e = edge_corrections_.find(f);
    if(e == edge_corrections_.end()) return z;
    for(int k = 0; k < 3; ++k) {
      const auto& g = e->second[std::size_t(k)];
      if(!g.used) continue;
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      const double s = b[std::size_t(i)] + b[std::size_t(j)];
      if(s <= 0) continue;
      const double t = b[std::size_t(j)] / s; // 0 at corner i, 1 at corner j
      Barycentric_coordinates bg{{0, 0, 0}};
      bg[std::size_t(g.corner_of[i])] = 1 - t;
      bg[std::size_t(g.corner_of[j])] = t;
      const Complex on_edge = scale_ * analytic(ring_.at(g.ring_face), bg);
      const Complex linear = (1 - t) * zeta_.at(c[std::size_t(i)]) + t * zeta_.at(c[std::size_t(j)]);
      z += s * (on_edge - linear);
    }
    return z;
  }
  /// \f$\zeta\f$ at the vertices of the inner region (its boundary included)
  std::vector<Complex> inner_points() const
  {
    std::vector<Complex> out;
    std::map<vertex_descriptor, int> seen;
    for(const auto& p : role_)
      if(p.second != Ring)
        for(vertex_descriptor v : corners(p.first))
          if(seen.emplace(v, 0).second) out.push_back(zeta_.at(v));
    return out;
  }
  /// \f$\zeta\f$ at 17 points of every boundary edge of the region
  std::vector<Complex> outer_points() const { return outer_points_; }
  /// largest \f$|\zeta|\f$ at a vertex of the inner region
  double inner_radius() const { return inner_radius_; }
  /// smallest \f$|\zeta|\f$ along the boundary of the region (16 points per edge)
  double outer_radius() const { return outer_radius_; }

private:
  enum Role { Ring, Inner, Core }; // developed with b < 1 possible, developed with b = 1, not developed
  struct Ring_face
  {
    std::array<Complex, 3> z;  // developed corners
    double angle0 = 0;         // lifted arg(z[ref] - c)
    int ref = 0;               // a corner that is not the centre
  };
  struct Edge_correction
  {
    bool used = false;
    face_descriptor ring_face;
    std::array<int, 3> corner_of{{0, 0, 0}}; // corner of this face -> corner of the ring face (for the edge's two)
  };

  [[noreturn]] static void fail(const std::string& why) { throw Numerical_failure("Cone_chart: " + why); }

  std::array<vertex_descriptor, 3> corners(face_descriptor f) const
  {
    const halfedge_descriptor h = halfedge(f, tm_);
    return {{source(h, tm_), source(next(h, tm_), tm_), source(next(next(h, tm_), tm_), tm_)}};
  }
  std::array<halfedge_descriptor, 3> sides(face_descriptor f) const
  {
    const halfedge_descriptor h = halfedge(f, tm_);
    return {{h, next(h, tm_), next(next(h, tm_), tm_)}};
  }
  bool is_developed(face_descriptor f) const
  {
    auto it = role_.find(f);
    return it != role_.end() && it->second != Core;
  }
  bool in_region(face_descriptor f) const { return f != GT::null_face() && role_.count(f) > 0; }

  void set_roles(const std::vector<face_descriptor>& region, const std::vector<face_descriptor>& inner,
                 const std::vector<face_descriptor>& core)
  {
    for(face_descriptor f : region) role_[f] = Ring;
    for(face_descriptor f : inner) {
      if(!role_.count(f)) fail("an inner face is not in the region");
      role_[f] = Inner;
    }
    for(face_descriptor f : core) {
      auto it = role_.find(f);
      if(it == role_.end() || it->second == Ring) fail("a core face is not an inner face");
      it->second = Core;
    }
    report_.faces = region.size();
    report_.ring_faces = region.size() - inner.size();
    developed_faces_ = region.size() - core.size();
    check_topology(region, inner);
  }
  // the angle of face(g) at source(g), in the flat metric
  template <class EdgeVector>
  double corner_angle(halfedge_descriptor g, const EdgeVector& ev) const
  {
    return std::abs(std::arg(ev(g) / -ev(prev(g, tm_))));
  }

  // Euler characteristic of a face set (closed vertex/edge stars)
  long euler(const std::vector<face_descriptor>& fs) const
  {
    std::map<vertex_descriptor, int> vs;
    std::map<typename GT::edge_descriptor, int> es;
    for(face_descriptor f : fs)
      for(halfedge_descriptor h : sides(f)) {
        vs[source(h, tm_)] = 1;
        es[edge(h, tm_)] = 1;
      }
    return long(vs.size()) - long(es.size()) + long(fs.size());
  }
  void check_topology(const std::vector<face_descriptor>& region, const std::vector<face_descriptor>& inner) const
  {
    if(inner.empty() || region.size() == inner.size()) fail("empty inner region or ring");
    if(euler(region) != 1) fail("the region is not a disk (Euler characteristic " + std::to_string(euler(region)) + ")");
    if(euler(inner) != 1) fail("the inner region is not a disk (Euler characteristic " + std::to_string(euler(inner)) + ")");
    // the inner region does not touch the region's boundary
    for(face_descriptor f : inner)
      for(vertex_descriptor v : corners(f))
        for(halfedge_descriptor h : halfedges_around_target(halfedge(v, tm_), tm_))
          if(!in_region(face(h, tm_)) || !in_region(face(opposite(h, tm_), tm_)))
            fail("the inner region touches the region's boundary");
  }

  // place face g so that its side opposite to `h` (h in a placed face) matches the placed edge
  template <class EdgeVector>
  void place(face_descriptor g, halfedge_descriptor h, const Ring_face& from, int side_of_h, const EdgeVector& ev)
  {
    const auto sg = sides(g);
    std::array<Complex, 3> l;
    l[0] = 0;
    l[1] = ev(sg[0]);
    l[2] = l[1] + ev(sg[1]);
    int j = 0;
    while(sg[std::size_t(j)] != opposite(h, tm_)) ++j;
    // opposite(h) runs from target(h) (corner j of g) to source(h) (corner j+1 of g)
    const Complex ps = from.z[std::size_t(side_of_h)], pt = from.z[std::size_t((side_of_h + 1) % 3)];
    Complex a = (ps - pt) / (l[std::size_t((j + 1) % 3)] - l[std::size_t(j)]);
    if(!(std::abs(a) > 0) || !std::isfinite(std::abs(a))) fail("degenerate edge in the ring's metric");
    a /= std::abs(a);
    const Complex b = pt - a * l[std::size_t(j)];
    Ring_face r;
    for(int k = 0; k < 3; ++k) r.z[std::size_t(k)] = a * l[std::size_t(k)] + b;
    ring_[g] = r;
  }

  // breadth-first development of the ring; `parent_` keeps the tree for the angle lifting
  template <class EdgeVector>
  void develop(const EdgeVector& ev)
  {
    face_descriptor root = GT::null_face();
    for(const auto& p : role_)
      if(p.second != Core) {
        root = p.first;
        break;
      }
    Ring_face r;
    const auto s = sides(root);
    r.z[0] = 0;
    r.z[1] = ev(s[0]);
    r.z[2] = r.z[1] + ev(s[1]);
    ring_[root] = r;
    order_.assign(1, root);
    for(std::size_t i = 0; i < order_.size(); ++i) {
      const face_descriptor f = order_[i];
      const auto sf = sides(f);
      for(int k = 0; k < 3; ++k) {
        const face_descriptor g = face(opposite(sf[std::size_t(k)], tm_), tm_);
        if(g == GT::null_face() || !is_developed(g) || ring_.count(g)) continue;
        place(g, sf[std::size_t(k)], ring_.at(f), k, ev);
        parent_[g] = f;
        order_.push_back(g);
      }
    }
    report_.developed_faces = developed_faces_;
    if(order_.size() != developed_faces_) fail("the faces around the core are not connected across edges");
    // scale of the development, for relative tolerances
    double ext = 0;
    for(const auto& p : ring_)
      for(const Complex& z : p.second.z) ext = (std::max)(ext, std::abs(z - ring_.at(root).z[0]));
    extent_ = ext;
  }

  // α = Σ (θ_v − π) over the visits of the inner boundary, θ_v the ring's angle at the visit
  template <class EdgeVector>
  double measure_cone_angle(const EdgeVector& ev) const
  {
    double alpha = 0;
    std::size_t visits = 0;
    for(const auto& p : role_) {
      if(p.second != Core) continue;
      for(halfedge_descriptor h : sides(p.first)) {
        if(!is_developed(face(opposite(h, tm_), tm_))) continue;
        // rotate around target(h) through the ring faces, from the one across h
        double theta = 0;
        halfedge_descriptor g = opposite(h, tm_); // source(g) = target(h)
        for(int guard = 0; is_developed(face(g, tm_)); ++guard) {
          if(guard > 1000) fail("vertex star too large");
          const halfedge_descriptor pg = prev(g, tm_);
          theta += corner_angle(g, ev);
          g = opposite(pg, tm_);
        }
        alpha += theta - CGAL_PI;
        ++visits;
      }
    }
    if(visits == 0) fail("the inner region has no boundary next to the ring");
    return alpha;
  }

  // the rotation and translation of the development around the region, from a non-tree edge
  void holonomy(Complex& a, Complex& b) const
  {
    a = 1;
    b = 0;
    double best = -1;
    for(face_descriptor f : order_) {
      const auto sf = sides(f);
      const Ring_face& rf = ring_.at(f);
      for(int k = 0; k < 3; ++k) {
        const face_descriptor g = face(opposite(sf[std::size_t(k)], tm_), tm_);
        if(g == GT::null_face() || !ring_.count(g)) continue;
        const Ring_face& rg = ring_.at(g);
        const auto sg = sides(g);
        int j = 0;
        while(sg[std::size_t(j)] != opposite(sf[std::size_t(k)], tm_)) ++j;
        // the edge's source and target in f and in g
        const Complex p1 = rf.z[std::size_t(k)], p2 = rf.z[std::size_t((k + 1) % 3)];
        const Complex q1 = rg.z[std::size_t((j + 1) % 3)], q2 = rg.z[std::size_t(j)];
        const double mismatch = std::abs(q1 - p1) + std::abs(q2 - p2);
        if(mismatch <= best) continue;
        best = mismatch;
        a = (q2 - q1) / (p2 - p1);
        a /= std::abs(a);
        b = q1 - a * p1;
      }
    }
  }

  void choose_map()
  {
    const double alpha = report_.cone_angle;
    Complex a, b;
    holonomy(a, b);
    // inner boundary points of the development (mean: the centre when the rotation is trivial)
    Complex mean = 0;
    std::size_t n = 0;
    for(const auto& p : ring_) {
      const auto c = corners(p.first);
      for(int k = 0; k < 3; ++k)
        if(on_inner_boundary(c[std::size_t(k)])) {
          mean += p.second.z[std::size_t(k)];
          ++n;
        }
    }
    mean /= double(n == 0 ? 1 : n);
    const double angle_tolerance = 0.05; // radians; metrics are exact up to the form's closedness
    if(std::abs(alpha) < angle_tolerance) {
      if(std::abs(b) < 1e-9 * extent_) fail("zero cone angle without a period");
      report_.exponential = true;
      kappa_ = Complex(0, 2 * CGAL_PI) / b;
      center_ = mean;
      return;
    }
    if(alpha < 0) fail("negative cone angle " + std::to_string(alpha));
    beta_ = 2 * CGAL_PI / alpha;
    if(has_cone_vertex_) {
      for(const auto& p : ring_) {
        const auto c = corners(p.first);
        for(int k = 0; k < 3; ++k)
          if(c[std::size_t(k)] == cone_vertex_) center_ = p.second.z[std::size_t(k)];
      }
      return;
    }
    if(std::abs(a - 1.) > 1e-7) {
      center_ = b / (1. - a);
      return;
    }
    if(std::abs(b) > 1e-7 * extent_) fail("a translation around a cone");
    center_ = central_point(int(std::lround(alpha / (2 * CGAL_PI))), mean);
  }
  // with a trivial rotation the centre is free: the point around which the developed inner
  // boundary winds `w` times, farthest from it (`fallback`, the boundary's mean, and a grid)
  Complex central_point(int w, Complex fallback) const
  {
    std::vector<std::pair<Complex, Complex>> edges; // developed inner boundary edges, oriented with the core
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for(const auto& p : role_) {
      if(p.second == Ring || is_developed(p.first)) continue;
      for(halfedge_descriptor h : sides(p.first)) {
        const face_descriptor g = face(opposite(h, tm_), tm_);
        if(!ring_.count(g)) continue;
        const auto cg = corners(g);
        const Ring_face& r = ring_.at(g);
        Complex zs = 0, zt = 0;
        for(int k = 0; k < 3; ++k) {
          if(cg[std::size_t(k)] == source(h, tm_)) zs = r.z[std::size_t(k)];
          if(cg[std::size_t(k)] == target(h, tm_)) zt = r.z[std::size_t(k)];
        }
        edges.emplace_back(zs, zt);
        for(const Complex& z : {zs, zt}) {
          x0 = (std::min)(x0, z.real());
          x1 = (std::max)(x1, z.real());
          y0 = (std::min)(y0, z.imag());
          y1 = (std::max)(y1, z.imag());
        }
      }
    }
    Complex best = fallback;
    double best_clearance = -1;
    const int n = 24;
    for(int i = -1; i <= n; ++i)
      for(int j = 0; j <= n; ++j) {
        if(i < 0 && j > 0) continue;
        const Complex c = i < 0 ? fallback : Complex(x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * j / n); // the mean first
        double turn = 0, clearance = 1e300;
        for(const auto& e : edges) {
          turn += std::arg((e.second - c) / (e.first - c));
          clearance = (std::min)(clearance, std::abs(e.first - c));
        }
        if(std::lround(turn / (2 * CGAL_PI)) == w && clearance > best_clearance) {
          best_clearance = clearance;
          best = c;
        }
      }
    return best;
  }
  bool on_inner_boundary(vertex_descriptor v) const
  {
    bool developed = false, core = false;
    for(halfedge_descriptor h : halfedges_around_target(halfedge(v, tm_), tm_)) {
      const face_descriptor f = face(h, tm_);
      if(f == GT::null_face() || !role_.count(f)) continue;
      developed = developed || is_developed(f);
      core = core || !is_developed(f);
    }
    return developed && core;
  }

  // ζ (before scaling) at barycentric b of a ring face
  Complex analytic(const Ring_face& r, const Barycentric_coordinates& b) const
  {
    const Complex z = b[0] * r.z[0] + b[1] * r.z[1] + b[2] * r.z[2];
    if(report_.exponential) return std::exp(kappa_ * (z - center_));
    const Complex d = z - center_, d0 = r.z[std::size_t(r.ref)] - center_;
    const double angle = r.angle0 + std::arg(d / d0);
    return std::pow(std::abs(d), beta_) * std::polar(1., beta_ * angle);
  }

  // lifts arg(z - c) along the development tree, then checks that ζ is single-valued
  void lift_and_check()
  {
    if(!report_.exponential) {
      for(face_descriptor f : order_) {
        Ring_face& r = ring_.at(f);
        const auto cf = corners(f);
        for(int k = 0; k < 3; ++k)
          if(std::abs(r.z[std::size_t(k)] - center_) < 1e-9 * extent_ && !(has_cone_vertex_ && cf[std::size_t(k)] == cone_vertex_))
            fail("the cone's centre lies on a face");
        // the reference corner of the angle: one that is not the centre
        r.ref = 0;
        while(has_cone_vertex_ && cf[std::size_t(r.ref)] == cone_vertex_) ++r.ref;
        auto p = parent_.find(f);
        if(p == parent_.end()) {
          r.angle0 = std::arg(r.z[std::size_t(r.ref)] - center_);
          continue;
        }
        // through a vertex the two faces share (not the centre), one face at a time
        const Ring_face& q = ring_.at(p->second);
        const auto cq = corners(p->second);
        int i = -1, j = -1;
        for(int a = 0; a < 3 && j < 0; ++a)
          for(int k = 0; k < 3; ++k)
            if(cq[std::size_t(a)] == cf[std::size_t(k)] && !(has_cone_vertex_ && cf[std::size_t(k)] == cone_vertex_)) {
              i = a;
              j = k;
            }
        const double at_shared = q.angle0 + std::arg((q.z[std::size_t(i)] - center_) / (q.z[std::size_t(q.ref)] - center_));
        r.angle0 = at_shared + std::arg((r.z[std::size_t(r.ref)] - center_) / (r.z[std::size_t(j)] - center_));
      }
    } else {
      // the sign of κ that takes the inner region to the centre
      double inner = 0, outer = 0;
      for(const auto& p : ring_) {
        const auto c = corners(p.first);
        for(int k = 0; k < 3; ++k) {
          const Barycentric_coordinates e{{k == 0 ? 1. : 0., k == 1 ? 1. : 0., k == 2 ? 1. : 0.}};
          const double m = std::log(std::abs(analytic(p.second, e)));
          (on_inner_boundary(c[std::size_t(k)]) ? inner : outer) += m;
        }
      }
      if(inner > outer) kappa_ = -kappa_;
    }
    // ζ of every ring vertex, and its spread over the faces around it
    std::map<vertex_descriptor, std::vector<Complex>> values;
    for(const auto& p : ring_) {
      const auto c = corners(p.first);
      for(int k = 0; k < 3; ++k) {
        const Barycentric_coordinates e{{k == 0 ? 1. : 0., k == 1 ? 1. : 0., k == 2 ? 1. : 0.}};
        values[c[std::size_t(k)]].push_back(analytic(p.second, e));
      }
    }
    double radius = 0;
    for(const auto& v : values) radius = (std::max)(radius, std::abs(v.second.front()));
    double spread = 0;
    for(const auto& v : values) {
      for(const Complex& z : v.second) spread = (std::max)(spread, std::abs(z - v.second.front()));
      zeta_[v.first] = v.second.front();
    }
    report_.consistency_max = spread / radius;
    if(!(report_.consistency_max < 1e-6))
      fail("the chart is not single-valued on the ring (relative mismatch " + std::to_string(report_.consistency_max) +
           ", cone angle " + std::to_string(report_.cone_angle) + ")");
  }

  // harmonic (uniform-weight) extension of ζ into the inner region, untangled if it folds
  void extend_inside(const std::vector<face_descriptor>& inner)
  {
    std::map<vertex_descriptor, int> free;
    for(face_descriptor f : inner)
      for(vertex_descriptor v : corners(f))
        if(!zeta_.count(v)) free.emplace(v, 0);
    int n = 0;
    for(auto& p : free) p.second = n++;
    report_.inner_vertices = std::size_t(n);
    if(n > 0) {
      std::vector<Eigen::Triplet<double>> t;
      Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 2);
      for(const auto& p : free) {
        double deg = 0;
        for(halfedge_descriptor h : halfedges_around_target(halfedge(p.first, tm_), tm_)) {
          const vertex_descriptor w = source(h, tm_);
          const double weight = mean_value_weight(h);
          deg += weight;
          auto it = free.find(w);
          if(it != free.end()) t.emplace_back(p.second, it->second, -weight);
          else {
            const Complex z = zeta_.at(w);
            rhs(p.second, 0) += weight * z.real();
            rhs(p.second, 1) += weight * z.imag();
          }
        }
        t.emplace_back(p.second, p.second, deg);
      }
      Eigen::SparseMatrix<double> L(n, n);
      L.setFromTriplets(t.begin(), t.end());
      L.makeCompressed();
      Eigen::SparseLU<Eigen::SparseMatrix<double>> solver(L);
      if(solver.info() != Eigen::Success) fail("harmonic extension failed");
      const Eigen::MatrixXd x = solver.solve(rhs);
      for(const auto& p : free) zeta_[p.first] = Complex(x(p.second, 0), x(p.second, 1));
    }
    if(count_inverted(inner) > 0) untangle(inner, free);
    prepare_edge_corrections(inner);
  }
  // Floater's mean value weight of the edge of `h` (from source to target) at target(h), on the
  // surface's own geometry: positive, and close to conformal, as the ring's chart is
  double mean_value_weight(halfedge_descriptor h) const
  {
    const auto vp = get(CGAL::vertex_point, tm_);
    auto vec = [&](vertex_descriptor a, vertex_descriptor b) {
      const auto& p = get(vp, a);
      const auto& q = get(vp, b);
      return std::array<double, 3>{{CGAL::to_double(q.x()) - CGAL::to_double(p.x()), CGAL::to_double(q.y()) - CGAL::to_double(p.y()),
                                    CGAL::to_double(q.z()) - CGAL::to_double(p.z())}};
    };
    auto angle = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
      const double c = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
      const double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
      return std::atan2(std::sqrt(x * x + y * y + z * z), c);
    };
    const vertex_descriptor v = target(h, tm_), w = source(h, tm_);
    const auto e = vec(v, w);
    const double len = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    double sum = 0;
    // the other corners of the two faces of the edge
    sum += std::tan(0.5 * angle(e, vec(v, source(prev(h, tm_), tm_))));
    const halfedge_descriptor o = opposite(h, tm_);
    sum += std::tan(0.5 * angle(e, vec(v, target(next(o, tm_), tm_))));
    return len > 0 && std::isfinite(sum) ? sum / len : 1.;
  }
  std::size_t count_inverted(const std::vector<face_descriptor>& fs) const
  {
    std::size_t bad = 0;
    for(face_descriptor f : fs) {
      const auto c = corners(f);
      std::array<internal::Point2d, 3> p;
      for(int k = 0; k < 3; ++k) p[std::size_t(k)] = {zeta_.at(c[std::size_t(k)]).real(), zeta_.at(c[std::size_t(k)]).imag()};
      bad += internal::orientation(p[0], p[1], p[2]) <= 0;
    }
    return bad;
  }
  void untangle(const std::vector<face_descriptor>& inner, const std::map<vertex_descriptor, int>& free)
  {
    internal::Untangling_problem up;
    std::map<vertex_descriptor, int> id;
    double area = 0;
    for(face_descriptor f : inner) {
      std::array<int, 3> tri;
      const auto c = corners(f);
      for(int k = 0; k < 3; ++k) {
        auto it = id.emplace(c[std::size_t(k)], int(id.size())).first;
        tri[std::size_t(k)] = it->second;
      }
      up.triangles.push_back(tri);
    }
    up.position.resize(id.size());
    up.fixed.assign(id.size(), 1);
    for(const auto& p : id) {
      const Complex z = zeta_.at(p.first);
      up.position[std::size_t(p.second)] = {{z.real(), z.imag()}};
      if(free.count(p.first)) up.fixed[std::size_t(p.second)] = 0;
    }
    // reference shapes: equilateral triangles of the mean area (the inner metric is not used)
    for(face_descriptor f : inner) {
      const auto c = corners(f);
      const Complex a = zeta_.at(c[0]), b = zeta_.at(c[1]), d = zeta_.at(c[2]);
      area += std::abs(0.5 * std::imag(std::conj(b - a) * (d - a)));
    }
    const double s = std::sqrt(4 * area / double(inner.size()) / std::sqrt(3.));
    up.reference.assign(inner.size(), {{{{0., 0.}}, {{s, 0.}}, {{0.5 * s, 0.5 * std::sqrt(3.) * s}}}});
    internal::untangle_triangulation_2(up);
    for(const auto& p : id) zeta_[p.first] = Complex(up.position[std::size_t(p.second)][0], up.position[std::size_t(p.second)][1]);
    report_.untangled = true;
  }
  void prepare_edge_corrections(const std::vector<face_descriptor>& inner)
  {
    for(face_descriptor f : inner) {
      const auto s = sides(f);
      for(int k = 0; k < 3; ++k) {
        // side opposite corner k: halfedge from corner k+1 to corner k+2
        const halfedge_descriptor h = s[std::size_t((k + 1) % 3)];
        const face_descriptor g = face(opposite(h, tm_), tm_);
        if(!is_developed(g)) continue;
        Edge_correction& e = edge_corrections_[f][std::size_t(k)];
        e.used = true;
        e.ring_face = g;
        const auto cg = corners(g);
        const auto cf = corners(f);
        for(int i = 1; i <= 2; ++i) {
          const int ci = (k + i) % 3;
          int m = 0;
          while(cg[std::size_t(m)] != cf[std::size_t(ci)]) ++m;
          e.corner_of[std::size_t(ci)] = m;
        }
      }
    }
  }

  void normalize_and_check()
  {
    double r = 0;
    for(const auto& p : zeta_) r = (std::max)(r, std::abs(p.second));
    if(!(r > 0) || !std::isfinite(r)) fail("degenerate chart");
    scale_ = 1 / r;
    for(auto& p : zeta_) p.second *= scale_;
    std::vector<face_descriptor> all;
    for(const auto& p : role_) all.push_back(p.first);
    report_.inverted_faces = count_inverted(all);
    if(report_.inverted_faces > 0)
      fail(std::to_string(report_.inverted_faces) + " faces of the chart are not counterclockwise");
    inner_radius_ = 0;
    outer_radius_ = std::numeric_limits<double>::infinity();
    for(const auto& p : role_) {
      const auto c = corners(p.first);
      if(p.second != Ring)
        for(vertex_descriptor v : c) inner_radius_ = (std::max)(inner_radius_, std::abs(zeta_.at(v)));
      const auto s = sides(p.first);
      for(int k = 0; k < 3; ++k) {
        if(in_region(face(opposite(s[std::size_t(k)], tm_), tm_))) continue;
        for(int i = 0; i <= 16; ++i) {
          Barycentric_coordinates b{{0, 0, 0}};
          b[std::size_t(k)] = 1 - i / 16.;
          b[std::size_t((k + 1) % 3)] = i / 16.;
          outer_points_.push_back((*this)(p.first, b));
          outer_radius_ = (std::min)(outer_radius_, std::abs(outer_points_.back()));
        }
      }
    }
  }

  const TriangleMesh& tm_;
  std::map<face_descriptor, Role> role_;
  std::size_t developed_faces_ = 0;
  vertex_descriptor cone_vertex_{};
  bool has_cone_vertex_ = false;
  std::map<face_descriptor, Ring_face> ring_;
  std::map<face_descriptor, face_descriptor> parent_;
  std::map<face_descriptor, std::array<Edge_correction, 3>> edge_corrections_;
  std::vector<face_descriptor> order_;
  std::map<vertex_descriptor, Complex> zeta_;
  std::vector<Complex> outer_points_;
  Complex center_ = 0, kappa_ = 0;
  double beta_ = 1, extent_ = 1, scale_ = 1;
  double inner_radius_ = 0, outer_radius_ = 0;
  Cone_chart_report report_;
};

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_CONE_CHART_H
