// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_DMS_TRIANGLE_SET_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_DMS_TRIANGLE_SET_H

// The geometry of a set of DMS triangles (the user manual), independent of how the triangles
// are arranged: a planar triangulation (Triangular_bspline_2) or triangles living in the charts of
// an affine atlas (the manifold spline). Per triangle: its 3(n+1) knots in reference coordinates
// (used for exact decisions) and in a local frame around an anchor point (used for arithmetic),
// |det| of the beta-triangles, the affine maps of the B-patch recurrence, and the inner region
// Omega_I as half-planes. Everything here is invariant under translating a triangle's knots, which is
// what lets the manifold spline evaluate a triangle in any chart.

#include <CGAL/Manifold_splines/internal/Convex_clipping.h>
#include <CGAL/Manifold_splines/internal/Exact_predicates_2.h>
#include <CGAL/Manifold_splines/internal/Multi_indices.h>
#include <CGAL/Manifold_splines/internal/Simplex_spline.h>

#include <CGAL/Exact_rational.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

/// a failed configuration check: message and multi-index ({-1,-1,-1} when not tied to one)
struct Dms_failure
{
  bool failed = false;
  std::string message;
  Multi_index_3 beta{{-1, -1, -1}};
};

/// Index tables of a DMS triangle of degree n (no geometry).
struct Dms_layout
{
  int n = 0;
  int K = 0;            // knots per triangle, 3(n+1); knot of cloud m, index r: m(n+1)+r
  std::size_t nb = 0;   // basis functions per triangle
  std::size_t nmaps = 0; // B-patch maps (multi-indices with |beta| < n)
  std::vector<Multi_index_3> betas;      // |beta| = n, in rank order
  std::vector<std::uint32_t> masks;      // V^I_beta as knot bit masks
  std::vector<std::size_t> level_offset; // first map of level s = |beta|
  std::vector<Multi_index_3> map_betas;  // beta of every map
  std::vector<int> children;             // ranks of beta + e_m in level s+1, 3 per map

  explicit Dms_layout(int degree = 1) : n(degree), K(3 * (degree + 1)), nb(number_of_multi_indices(degree))
  {
    betas = multi_indices(n);
    for(const Multi_index_3& b : betas) {
      std::uint32_t mask = 0;
      for(int m = 0; m < 3; ++m)
        for(int r = 0; r <= b[m]; ++r) mask |= 1u << (m * (n + 1) + r);
      masks.push_back(mask);
    }
    level_offset.assign(n + 1, 0);
    for(int s = 0; s < n; ++s) {
      level_offset[s] = map_betas.size();
      for(const Multi_index_3& b : multi_indices(s)) {
        map_betas.push_back(b);
        for(int m = 0; m < 3; ++m) {
          Multi_index_3 c = b;
          ++c[m];
          children.push_back(int(multi_index_rank(c)));
        }
      }
    }
    level_offset[n] = map_betas.size();
    nmaps = map_betas.size();
  }
};

/// DMS triangles in local frames; see the file comment.
class Dms_triangle_set
{
public:
  static constexpr int max_degree = 5;

  explicit Dms_triangle_set(int degree = 1) : L_(degree) {}

  const Dms_layout& layout() const { return L_; }
  int degree() const { return L_.n; }
  std::size_t size() const { return anchors_.size(); }

  /// removes all triangles
  void clear()
  {
    anchors_.clear(); ref_.clear(); local_.clear(); dbeta_.clear(); maps_.clear();
    omega_offset_.assign(1, 0); omega_lines_.clear(); omega_vertices_.clear(); diam_.clear(); bbox_.clear();
  }

  /// Appends a triangle: `ref` holds its K knots in reference coordinates (knot r of the cloud of
  /// its m-th vertex at m(n+1)+r; the three t_{.,0} are the triangle's vertices, ccw) and `anchor`
  /// the origin of its local frame. Only geometry is stored; validity is checked by check().
  std::size_t add(const Point2d* ref, const Point2d& anchor)
  {
    if(omega_offset_.empty()) omega_offset_.assign(1, 0);
    const std::size_t t = anchors_.size();
    anchors_.push_back(anchor);
    for(int k = 0; k < L_.K; ++k) {
      ref_.push_back(ref[k]);
      local_.push_back(ref[k] - anchor);
    }
    double d = 0;
    for(int m = 0; m < 3; ++m) {
      const Point2d& a = knot_l(t, m, 0);
      const Point2d& b = knot_l(t, (m + 1) % 3, 0);
      d = (std::max)(d, std::hypot(b.x - a.x, b.y - a.y));
    }
    diam_.push_back(d);
    double bb[4] = {1e300, -1e300, 1e300, -1e300};
    for(int k = 0; k < L_.K; ++k) {
      const Point2d& p = local_[t * L_.K + k];
      bb[0] = (std::min)(bb[0], p.x); bb[1] = (std::max)(bb[1], p.x);
      bb[2] = (std::min)(bb[2], p.y); bb[3] = (std::max)(bb[3], p.y);
    }
    bbox_.insert(bbox_.end(), bb, bb + 4);
    for(const Multi_index_3& b : L_.betas)
      dbeta_.push_back(std::abs(det3(knot_l(t, 0, b[0]), knot_l(t, 1, b[1]), knot_l(t, 2, b[2]))));
    // lambda_m(x) = A[3m] x + A[3m+1] y + A[3m+2] w.r.t. Delta_beta: sub-triangle area opposite p_m over det
    for(const Multi_index_3& b : L_.map_betas) {
      const Point2d* P[3] = {&knot_l(t, 0, b[0]), &knot_l(t, 1, b[1]), &knot_l(t, 2, b[2])};
      const double det = det3(*P[0], *P[1], *P[2]);
      for(int m = 0; m < 3; ++m) {
        const Point2d& a = *P[(m + 1) % 3];
        const Point2d& c = *P[(m + 2) % 3];
        maps_.push_back((a.y - c.y) / det);
        maps_.push_back((c.x - a.x) / det);
        maps_.push_back((a.x * c.y - a.y * c.x) / det);
      }
    }
    // inner region as normalised half-planes in the local frame, shrunk by a tiny margin so that
    // points within ~1e-12 of its boundary take the full path
    const Convex_polygon<double> poly = omega_double(t);
    const double margin = 1e-12 * d;
    for(const auto& h : poly.lines()) {
      const double len = std::hypot(h.a, h.b);
      omega_lines_.push_back(h.a / len);
      omega_lines_.push_back(h.b / len);
      omega_lines_.push_back(h.c / len - margin);
    }
    omega_offset_.push_back(omega_lines_.size() / 3);
    std::vector<Point2d> vs;
    for(const auto& v : poly.vertices()) vs.push_back(Point2d{v.x, v.y});
    omega_vertices_.push_back(vs);
    return t;
  }

  const Point2d& anchor(std::size_t t) const { return anchors_[t]; }
  const Point2d* reference_knots(std::size_t t) const { return &ref_[t * L_.K]; }
  const Point2d* local_knots(std::size_t t) const { return &local_[t * L_.K]; }
  const Point2d& knot_l(std::size_t t, int m, int r) const { return local_[t * L_.K + m * (L_.n + 1) + r]; }
  const Point2d& knot_g(std::size_t t, int m, int r) const { return ref_[t * L_.K + m * (L_.n + 1) + r]; }
  double diameter(std::size_t t) const { return diam_[t]; }
  /// |det Delta^t_beta| for the basis function of local index b
  double beta_determinant(std::size_t t, std::size_t b) const { return dbeta_[t * L_.nb + b]; }
  /// bounding box of the knots in the local frame: xmin, xmax, ymin, ymax
  const double* local_knot_bbox(std::size_t t) const { return &bbox_[4 * t]; }
  /// the affine maps of the B-patch recurrence of t, 9 doubles per multi-index |beta| < n in the
  /// order of `layout().map_betas`: lambda_m(x) = A[3m] x + A[3m+1] y + A[3m+2] (local frame)
  /// w.r.t. Delta_beta; the first map (beta = 0) gives the barycentric coordinates in t
  const double* b_patch_maps(std::size_t t) const { return &maps_[t * L_.nmaps * 9]; }
  /// the half-planes of in_inner_region(t) (a, b, c per line: inside when a x + b y + c > 0)
  std::vector<double> inner_region_lines(std::size_t t) const
  {
    return std::vector<double>(omega_lines_.begin() + 3 * omega_offset_[t], omega_lines_.begin() + 3 * omega_offset_[t + 1]);
  }
  /// vertices of the (approximate) inner region in the local frame
  const std::vector<Point2d>& inner_region_vertices(std::size_t t) const { return omega_vertices_[t]; }

  /// is `xl` (local frame) inside the inner region with a safety margin?
  bool in_inner_region(std::size_t t, const Point2d& xl) const
  {
    if(omega_offset_[t] == omega_offset_[t + 1]) return false; // no polygon: never claim the fast path
    const double* h = &omega_lines_[3 * omega_offset_[t]];
    const double* end = &omega_lines_[0] + 3 * omega_offset_[t + 1];
    for(; h != end; h += 3)
      if(!(h[0] * xl.x + h[1] * xl.y + h[2] > 0)) return false;
    return true;
  }

  /// Checks condition (I), non-emptiness of Omega (II) and general position exactly on the
  /// reference knots. `name(k)` names knot k in messages; `triangle_name` the triangle.
  template <class Knot_name>
  Dms_failure check(std::size_t t, const std::string& triangle_name, const Knot_name& name) const
  {
    Dms_failure f;
    const int n = L_.n;
    for(int s = 0; s <= n; ++s)
      for(const Multi_index_3& b : multi_indices(s)) {
        const int o = orientation(knot_g(t, 0, b[0]), knot_g(t, 1, b[1]), knot_g(t, 2, b[2]));
        if(o <= 0) {
          f.failed = true;
          f.beta = b;
          f.message = "knot configuration: the beta-triangle of " + triangle_name + " for multi-index (" +
                      std::to_string(b[0]) + "," + std::to_string(b[1]) + "," + std::to_string(b[2]) + ") is " +
                      (o == 0 ? "degenerate (collinear knots)" : "negatively oriented");
          return f;
        }
      }
    // generic position: no three knots of the triangle's clouds collinear (includes coincident knots)
    const Point2d* g = reference_knots(t);
    for(int a = 0; a < L_.K; ++a)
      for(int b = a + 1; b < L_.K; ++b)
        for(int c = b + 1; c < L_.K; ++c)
          if(orientation(g[a], g[b], g[c]) == 0) {
            f.failed = true;
            f.message = "knot configuration: knots (" + name(a) + "), (" + name(b) + "), (" + name(c) + ") of " +
                        triangle_name + " are collinear or coincident";
            return f;
          }
    // Omega non-empty: certify with an interior point of the approximate polygon, else decide exactly
    if(!omega_certified(t)) {
      const auto exact = omega_exact(t);
      bool nonempty = !exact.empty();
      if(nonempty) {
        const auto c = exact.vertex_centroid();
        for(const auto& h : exact.lines())
          if(!(h(c) > 0)) nonempty = false;
      }
      if(!nonempty) {
        f.failed = true;
        f.message = "knot configuration: the inner region (intersection of all beta-triangles) of " + triangle_name +
                    " is empty";
      }
    }
    return f;
  }

  /// How far from collinear the knots of t are: the smallest, over all knot triples, sine of the
  /// largest angle of their triangle, |det| / (product of its two shortest edges) (scale invariant;
  /// 0 for collinear knots). Clouds make needles (two close knots and a far one) but not flat
  /// triples; a flat one (a knot within a tiny angle of the line through two others) passes the exact
  /// generic-position check, yet near that knot line the recurrence cancels a huge 1/|det| and loses
  /// digits in proportion to 1/sine. `worst` receives the triple.
  double knot_triple_sine(std::size_t t, std::array<int, 3>& worst) const
  {
    const Point2d* l = local_knots(t);
    double best = 1;
    worst = {0, 1, 2};
    for(int a = 0; a < L_.K; ++a)
      for(int b = a + 1; b < L_.K; ++b)
        for(int c = b + 1; c < L_.K; ++c) {
          const double s = flatness(l[a], l[b], l[c]);
          if(s < best) { best = s; worst = {a, b, c}; }
        }
    return best;
  }

  /// Side of the open inner region of t w.r.t. the line a->b (reference coordinates), exactly:
  /// +1 left, -1 right, 0 crossing or touching.
  int side_of_inner_region(std::size_t t, const Point2d& a, const Point2d& b) const
  {
    bool pos = false, neg = false, close = false;
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    for(const Point2d& vl : omega_vertices_[t]) {
      const Point2d v{vl.x + anchors_[t].x, vl.y + anchors_[t].y};
      // rounded vertices within this band of the line cannot be trusted: decide exactly
      if(std::abs(det3(a, b, v)) <= 1e-9 * diam_[t] * len) { close = true; continue; }
      (orientation(a, b, v) > 0 ? pos : neg) = true;
    }
    if(!close) return (pos && neg) || (!pos && !neg) ? 0 : (pos ? 1 : -1);
    const auto ex = omega_exact(t);
    const Half_plane<CGAL::Exact_rational> h(a, b);
    pos = neg = false;
    for(const auto& v : ex.vertices()) {
      const int o = CGAL::sign(h(v));
      if(o > 0) pos = true;
      if(o < 0) neg = true;
    }
    return (pos && neg) || (!pos && !neg) ? 0 : (pos ? 1 : -1);
  }

  /// value-only B-patch of t at `xl` (local frame); `cps` are the nb control points of t
  template <class Value>
  Value b_patch_value(std::size_t t, const Value* cps, const Point2d& xl) const
  {
    switch(L_.n) {
      case 1: return b_patch_value_n<1>(t, cps, xl);
      case 2: return b_patch_value_n<2>(t, cps, xl);
      case 3: return b_patch_value_n<3>(t, cps, xl);
      case 4: return b_patch_value_n<4>(t, cps, xl);
      default: return b_patch_value_n<5>(t, cps, xl);
    }
  }

  /// B-patch with derivatives up to `order` (forward mode: every level combines the previous one
  /// with barycentric coordinates w.r.t. the varying triangles Delta_beta, which are affine in x)
  template <class Jet, class Value>
  Jet b_patch(std::size_t t, const Value* cps, const Point2d& xl, int order) const
  {
    Jet out;
    if(order == 0) {
      out.value = b_patch_value(t, cps, xl);
      return out;
    }
    constexpr int cap = (max_degree + 1) * (max_degree + 2) / 2;
    Jet J[2][cap];
    for(std::size_t b = 0; b < L_.nb; ++b) J[0][b].value = cps[b];
    int cur = 0;
    for(int s = L_.n - 1; s >= 0; --s) {
      const double* A = &maps_[(t * L_.nmaps + L_.level_offset[s]) * 9];
      const int* ch = &L_.children[L_.level_offset[s] * 3];
      const std::size_t cnt = number_of_multi_indices(s);
      for(std::size_t q = 0; q < cnt; ++q, A += 9, ch += 3) {
        Jet r;
        for(int m = 0; m < 3; ++m) {
          const double lx = A[3 * m], ly = A[3 * m + 1];
          const double l = lx * xl.x + ly * xl.y + A[3 * m + 2];
          const Jet& c = J[cur][ch[m]];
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

  /// Full recurrence: calls f(b, jet of N^t_b) for every basis function of t not vanishing at the
  /// point, given in reference coordinates `x_ref` (exact decisions; the knots' reference
  /// coordinates are `ref`, K points) and in the local frame `xl` (arithmetic).
  template <class Fn>
  void for_each_basis_function(std::size_t t, const Point2d* ref, const Point2d& x_ref, const Point2d& xl, int order,
                               Fn&& f) const
  {
    const double* bb = local_knot_bbox(t);
    if(xl.x < bb[0] || xl.x > bb[1] || xl.y < bb[2] || xl.y > bb[3]) return;
    Simplex_spline_evaluator& ev = evaluator();
    ev.reset(ref, local_knots(t), L_.K, L_.n + 1, x_ref, xl, order);
    for(std::size_t b = 0; b < L_.nb; ++b) {
      Simplex_jet j = ev.evaluate(L_.masks[b]);
      if(j.v == 0 && j.dx == 0 && j.dy == 0 && j.dxx == 0 && j.dxy == 0 && j.dyy == 0) continue;
      const double d = dbeta_[t * L_.nb + b];
      j.v *= d; j.dx *= d; j.dy *= d; j.dxx *= d; j.dxy *= d; j.dyy *= d;
      f(b, j);
    }
  }

  /// one basis function N^t_b at the point (as in for_each_basis_function)
  double basis_function(std::size_t t, std::size_t b, const Point2d* ref, const Point2d& x_ref, const Point2d& xl) const
  {
    Simplex_spline_evaluator& ev = evaluator();
    ev.reset(ref, local_knots(t), L_.K, L_.n + 1, x_ref, xl, 0);
    return dbeta_[t * L_.nb + b] * ev.evaluate(L_.masks[b]).v;
  }

private:
  // sine of the largest angle of (a,b,c): the angle between its two shortest edges
  static double flatness(const Point2d& a, const Point2d& b, const Point2d& c)
  {
    const Point2d u = b - a, v = c - b, w = a - c;
    const double q[3] = {u.x * u.x + u.y * u.y, v.x * v.x + v.y * v.y, w.x * w.x + w.y * w.y};
    const int l = q[0] >= q[1] ? (q[0] >= q[2] ? 0 : 2) : (q[1] >= q[2] ? 1 : 2); // longest edge
    const double shorter = std::sqrt(q[(l + 1) % 3]) * std::sqrt(q[(l + 2) % 3]); // no over/underflow
    if(!(shorter > 0)) return 0;
    return (std::min)(1.0, std::abs(cross(u, v)) / shorter);
  }

  static Simplex_spline_evaluator& evaluator()
  {
    thread_local Simplex_spline_evaluator ev;
    return ev;
  }

  template <int N, class Value>
  Value b_patch_value_n(std::size_t t, const Value* cps, const Point2d& xl) const
  {
    constexpr int nb = (N + 1) * (N + 2) / 2;
    Value a[nb], b[nb];
    for(int i = 0; i < nb; ++i) a[i] = cps[i];
    Value* in = a;
    Value* o = b;
    for(int s = N - 1; s >= 0; --s) {
      const double* A = &maps_[(t * L_.nmaps + L_.level_offset[s]) * 9];
      const int* ch = &L_.children[L_.level_offset[s] * 3];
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

  // Inner region in the local frame, approximately (double).
  Convex_polygon<double> omega_double(std::size_t t) const
  {
    const int n = L_.n;
    Convex_polygon<double> poly(knot_l(t, 0, 0), knot_l(t, 1, 0), knot_l(t, 2, 0), 1e-13 * diam_[t]);
    for(int s = 1; s <= n; ++s)
      for(const Multi_index_3& b : multi_indices(s)) {
        const Point2d &p0 = knot_l(t, 0, b[0]), &p1 = knot_l(t, 1, b[1]), &p2 = knot_l(t, 2, b[2]);
        poly.clip(Half_plane<double>(p0, p1));
        poly.clip(Half_plane<double>(p1, p2));
        poly.clip(Half_plane<double>(p2, p0));
      }
    if(omega_double_is_valid(t, poly)) return poly;
    // Clipping in double is not robust: lines that coincide up to rounding leave sliver edges, and
    // intersecting nearly parallel lines then gives garbage vertices or an empty polygon (whose
    // in_inner_region() would accept every point). Rare: clip exactly and round the final lines.
    typedef CGAL::Exact_rational Q;
    const auto exact = omega_exact(t);
    const Point2d& o = anchors_[t];
    std::vector<Half_plane<double>> lines;
    for(const auto& h : exact.lines()) {
      Half_plane<double> d;
      d.a = CGAL::to_double(h.a);
      d.b = CGAL::to_double(h.b);
      d.c = CGAL::to_double(h.c + h.a * Q(o.x) + h.b * Q(o.y)); // a (x + o.x) + b (y + o.y) + c
      lines.push_back(d);
    }
    return Convex_polygon<double>(std::move(lines));
  }

  // Are the vertices of the double polygon well defined and inside every beta-triangle (up to a tiny
  // tolerance)? The polygon's lines are beta-triangle edges, so it is then the inner region.
  bool omega_double_is_valid(std::size_t t, const Convex_polygon<double>& poly) const
  {
    if(poly.empty()) return false;
    const double tol = 1e-11 * diam_[t];
    std::vector<Point2d> vs;
    for(std::size_t i = 0; i < poly.lines().size(); ++i) {
      bool ok = false;
      const auto v = poly.vertex(i, ok);
      if(!ok || !std::isfinite(v.x) || !std::isfinite(v.y)) return false;
      vs.push_back(Point2d{v.x, v.y});
    }
    for(int s = 0; s <= L_.n; ++s)
      for(const Multi_index_3& b : multi_indices(s)) {
        const Point2d* P[3] = {&knot_l(t, 0, b[0]), &knot_l(t, 1, b[1]), &knot_l(t, 2, b[2])};
        for(int m = 0; m < 3; ++m) {
          const Half_plane<double> h(*P[m], *P[(m + 1) % 3]);
          const double len = std::hypot(h.a, h.b);
          for(const Point2d& v : vs)
            if(h(v) < -tol * len) return false;
        }
      }
    return true;
  }

  // Inner region in reference coordinates, exactly.
  Convex_polygon<CGAL::Exact_rational> omega_exact(std::size_t t) const
  {
    typedef Half_plane<CGAL::Exact_rational> H;
    Convex_polygon<CGAL::Exact_rational> poly(knot_g(t, 0, 0), knot_g(t, 1, 0), knot_g(t, 2, 0));
    for(int s = 1; s <= L_.n; ++s)
      for(const Multi_index_3& b : multi_indices(s)) {
        const Point2d &p0 = knot_g(t, 0, b[0]), &p1 = knot_g(t, 1, b[1]), &p2 = knot_g(t, 2, b[2]);
        poly.clip(H(p0, p1));
        poly.clip(H(p1, p2));
        poly.clip(H(p2, p0));
      }
    return poly;
  }

  // An interior point of the double polygon, checked exactly against every beta-triangle, proves
  // that Omega is non-empty.
  bool omega_certified(std::size_t t) const
  {
    const std::vector<Point2d>& vs = omega_vertices_[t];
    if(vs.size() < 3) return false;
    Point2d c{0, 0};
    for(const Point2d& v : vs) { c.x += v.x; c.y += v.y; }
    const Point2d cg{c.x / double(vs.size()) + anchors_[t].x, c.y / double(vs.size()) + anchors_[t].y};
    for(int s = 0; s <= L_.n; ++s)
      for(const Multi_index_3& b : multi_indices(s)) {
        const Point2d &p0 = knot_g(t, 0, b[0]), &p1 = knot_g(t, 1, b[1]), &p2 = knot_g(t, 2, b[2]);
        if(orientation(p0, p1, cg) <= 0 || orientation(p1, p2, cg) <= 0 || orientation(p2, p0, cg) <= 0) return false;
      }
    return true;
  }

  Dms_layout L_;
  std::vector<Point2d> anchors_, ref_, local_;
  std::vector<double> dbeta_, maps_, diam_, bbox_;
  std::vector<std::size_t> omega_offset_{0};
  std::vector<double> omega_lines_;
  std::vector<std::vector<Point2d>> omega_vertices_;
};

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif
