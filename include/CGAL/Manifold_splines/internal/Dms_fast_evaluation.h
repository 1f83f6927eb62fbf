// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_DMS_FAST_EVALUATION_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_DMS_FAST_EVALUATION_H

/// \file Dms_fast_evaluation.h
/// The evaluation fast path of `Triangular_bspline_2::evaluate()`: the Bezier form of the B-patches
/// on the inner regions, and outside them the full recurrence split into the B-patch plus per-edge
/// terms over the two knot clouds of the edge. Kept apart from Triangular_bspline_2.h because it is
/// an optimisation with its own precomputed data; the spline class only forwards to it.
///
/// The split (the user manual, algorithm E1). For triangle I the recurrence of
/// N^I_beta = |d_beta| M(x | V_beta) with W = Delta_beta (choose_W's choice for three clouds)
/// removes the last knot of one cloud. Summed with the control points, the terms that keep all
/// three clouds are the B-patch recurrence (|d_beta| lambda_m(x | Delta_beta) =
/// |d_{beta-e_m}| lambda_m(x | Delta_{beta-e_m}): both are det(x, P_{m+1}, P_{m+2})); they end in
/// b_I(x) [x in I]. The terms that remove t_{m,0} (beta_m = 0) leave simplex splines over the two
/// clouds of the edge opposite m:
///   F(x) = b_{I(x)}(x) + sum_{edges e = (a,b)} sum_{1 <= p+q <= n} D_pq(x) M(x | E_pq)
///                                                 * sum_{I at e} s_I C^I_{beta(p,q)}(x),
/// E_pq = {t_{a,0..p}, t_{b,0..q}}, D_pq(x) = det(x, t_{a,p}, t_{b,q}), C^I_beta the B-patch
/// intermediate of I at level |beta| = p+q (the control point at level n), beta_m = 0,
/// beta = p at a and q at b, s_I = +1 if I runs a -> b and -1 otherwise. Algebraically this is the
/// reference recurrence; M(x | E_pq) is computed as there (same W, same leaves, extended
/// precision) from a per-edge DAG built once, and vanishes outside a sliver along the edge. On the
/// inner regions b_I is evaluated from its Bezier form (blossom values at the triangle's vertices),
/// and the sums G_pq = sum_I s_I C^I_beta are precomputed per edge as polynomials.
///
/// Evaluation is random access over ~10k triangles, so it is memory-bound: the data one point needs
/// is kept in few cache lines (typed arrays with fixed per-edge strides, so that every address is
/// known before the first load and can be prefetched).

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/internal/Dms_triangle_set.h>
#include <CGAL/Manifold_splines/internal/Exact_predicates_2.h>
#include <CGAL/Manifold_splines/internal/Multi_indices.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <new>
#include <optional>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

/// allocator of cache-line (64-byte) aligned storage, so that a per-triangle record starts on a line
template <class T>
struct Cache_aligned_allocator
{
  typedef T value_type;
  Cache_aligned_allocator() = default;
  template <class U>
  Cache_aligned_allocator(const Cache_aligned_allocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64))); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(64)); }
  template <class U>
  bool operator==(const Cache_aligned_allocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const Cache_aligned_allocator<U>&) const { return false; }
};

/// the uniform grid of `Triangular_bspline_2` over the knots (bounds, cell sizes, counts)
struct Dms_grid_frame
{
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0, cellw = 1, cellh = 1;
  std::size_t nx = 1, ny = 1;

  static std::size_t index(double v, double v0, double cw, std::size_t n)
  {
    const double f = std::floor((v - v0) / cw);
    if(f <= 0) return 0;
    return (std::min)(n - 1, std::size_t(f));
  }
  std::size_t ix(double x) const { return index(x, x0, cellw, nx); }
  std::size_t iy(double y) const { return index(y, y0, cellh, ny); }
  bool contains(const Point2d& p) const { return !(p.x < x0 || p.x > x1 || p.y < y0 || p.y > y1); }
  std::size_t cell(const Point2d& p) const { return iy(p.y) * nx + ix(p.x); }
};

/// hints the cache about `count` objects from `first` (all inside one array)
template <class T>
inline void prefetch_range(const T* first, std::size_t count)
{
#if defined(__GNUC__)
  const char* p = reinterpret_cast<const char*>(first);
  for(std::size_t o = 0; o < count * sizeof(T); o += 64) __builtin_prefetch(p + o);
#else
  (void)first;
  (void)count;
#endif
}

inline float float_below(double v)
{
  float f = float(v);
  if(double(f) > v) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
inline float float_above(double v)
{
  float f = float(v);
  if(double(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

/// The fast path of `Triangular_bspline_2::evaluate()` (see the file comment). `build()` takes the
/// geometry, `set_control_points()` the Bezier form and the edge polynomials; without them
/// (`invalidate()`) the same split runs on the B-patch recurrence. `Jet` is the spline's jet type.
template <int Dimension, class Jet>
class Dms_fast_evaluation
{
public:
  typedef Eigen::Matrix<double, Dimension, 1> Value;
  typedef std::array<std::size_t, 3> Triangle;
  static constexpr int max_degree = 5;

  void build(const Dms_triangle_set& dms, const std::vector<Point2d>& verts, const std::vector<Triangle>& tris,
             const std::vector<std::vector<Point2d>>& clouds, const Dms_grid_frame& grid)
  {
    n_ = dms.layout().n;
    nb_ = dms.layout().nb;
    grid_ = grid;
    build_band_edges(verts, tris, clouds);
    build_edge_grid();
    build_triangle_edge_lists(verts, tris);
    build_records(dms, verts, tris);
    boxes_ = {}; // needed only above
    bboxes_ = {};
    own_edges_ = {};
    bez_valid_ = false;
  }

  /// the Bezier form of every B-patch and the edge polynomials G_pq, from the control points
  void set_control_points(const Dms_triangle_set& dms, const std::vector<Value>& cps)
  {
    build_bezier(dms, cps);
    build_edge_polys(dms, cps);
    bez_valid_ = true;
  }
  /// the control points changed without `set_control_points()`: use the B-patch recurrence
  void invalidate() { bez_valid_ = false; }

  /// the spline at p (reference frame) in its half-open triangle t
  Jet evaluate(const Dms_triangle_set& dms, const std::vector<Value>& cps, std::size_t t, const Point2d& p,
               int order) const
  {
    const Point2d xl = p - dms.anchor(t);
    if(!bez_valid_) {
      if(dms.in_inner_region(t, xl)) return b_patch(dms, cps, t, xl, order);
    } else {
      double u[3];
      barycentric(dms, t, xl, u);
      if(in_omega(dms, t, u, xl)) return bezier_jet(t, u, order);
    }
    return split(dms, cps, p, order, std::optional<std::size_t>(t));
  }

  /// the spline at the point of barycentric coordinates u (summing to 1) in t; `locate(p)` returns
  /// the half-open triangle of p (an optional index) when it is not t
  template <class Locate>
  Jet evaluate_barycentric(const Dms_triangle_set& dms, const std::vector<Value>& cps, std::size_t t,
                           const double* u, int order, Locate&& locate) const
  {
    const Triangle_record& R = records_[t];
    bool tested = false;
    if(bez_valid_ && R.nlines >= 0) {
      tested = true;
      if(lines_test(R.lines, u)) return bezier_jet(t, u, order);
    }
    prefetch_band_data(t);
    const Point2d& o = R.origin;
    Point2d xl{0, 0};
    for(int m = 0; m < 3; ++m) {
      xl.x += u[m] * (R.verts[m].x - o.x);
      xl.y += u[m] * (R.verts[m].y - o.y);
    }
    if(!tested && dms.in_inner_region(t, xl)) return patch(dms, cps, t, xl, order);
    const Point2d p{xl.x + o.x, xl.y + o.y};
    // the half-open triangles partition the plane: if t's contains p, no search is needed
    if(in_half_open_triangle(p, R.verts[0], R.verts[1], R.verts[2]))
      return split(dms, cps, p, order, std::optional<std::size_t>(t), u);
    return split(dms, cps, p, order, locate(p));
  }

private:
  // ---------------------------------------------------------------- data types
  struct Edge_node // a node M(x | mask) of an edge DAG
  {
    std::uint32_t mask = 0;
    std::uint8_t kind = 0;  // 0: identically zero, 1: leaf (three knots), 2: recurrence over W
    std::int8_t orient = 0; // leaf: orientation of w[0], w[1], w[2] (ascending knot indices)
    std::uint8_t w[3] = {0, 0, 0};
    std::uint16_t child[3] = {0, 0, 0}; // node indices (within the edge) of mask minus w[j]
  };
  struct alignas(64) Band_edge
  {
    Point2d anchor, u;            // local frame: origin, unit direction of the edge
    double box[4] = {0, 0, 0, 0}; // knots in the (u, normal) frame: min/max along u, along the normal
    double tol = 0;
    std::size_t a = 0, b = 0;      // vertices, a < b; knot k < n+1 is t_{a,k}, else t_{b,k-n-1}
    std::uint32_t tri[2] = {0, 0}; // adjacent triangles
    std::uint32_t nnodes = 0;
    std::int8_t ntri = 0;
    std::int8_t opp[2] = {0, 0}; // position of the vertex opposite the edge in them
    std::int8_t sgn[2] = {1, 1}; // +1 if the triangle runs a -> b
    // with the header (one region per edge to fetch): 2 (n+1) knots in the edge frame, then in the
    // reference frame; the node of E_pq at p (n+1) + q
    Point2d knots[4 * (max_degree + 1)];
    std::uint16_t roots[(max_degree + 1) * (max_degree + 1)] = {};
  };
  // pointers into the per-edge arrays (nodes and 1/|det|: edge_stride_ per edge)
  struct Edge_view
  {
    const Band_edge* E;
    const Edge_node* nodes;
    const Point2d* local; // knots in the edge frame
    const Point2d* ref;   // knots in the reference frame
    const std::uint16_t* roots; // node of E_pq at p (n+1) + q
    const long double* inv;     // leaves: 1 / |det| (extended precision, as in the reference)
  };
  // the sliver test of an edge, stored with the triangles it may reach (floats, rounded outwards)
  struct Edge_box
  {
    float ax, ay, ux, uy, box[4];
    std::uint32_t id; // edge index
  };
  struct Poly_jet
  {
    Value v, dx, dy, dxx, dxy, dyy;
  };
  // per triangle: the inner-region test in barycentric form (read first), then the band part
  static constexpr int max_lines = 7;
  struct alignas(64) Triangle_record
  {
    int nlines = 0; // -1: more than max_lines half-planes (use Dms_triangle_set::in_inner_region)
    float lines[3 * max_lines] = {}; // a_m per half-plane: inside when sum_m a_m u_m > 0, rounded down
    std::uint32_t own_edge[3] = {0, 0, 0}; // the edge opposite vertex m
    Point2d origin;   // Dms_triangle_set::anchor
    Point2d verts[3]; // reference frame
  };
  struct Scratch // per thread, reused between points
  {
    std::vector<long double> v;   // values of the edge DAG nodes
    std::vector<long double> zeros; // as many 0.0L, copied over v per edge
    std::vector<double> d;        // their derivatives, 5 per node
    std::vector<std::uint64_t> alive;
    std::vector<Poly_jet> levels; // B-patch intermediates, cache_slots triangles
    std::size_t ids[64];
    int count = 0, next = 0;
  };
  static constexpr int cache_slots = 64;

  static Scratch& scratch()
  {
    thread_local Scratch s;
    return s;
  }

  // ---------------------------------------------------------------- sizes and views
  int K2() const { return 2 * (n_ + 1); }
  std::size_t levels_size() const { return std::size_t(n_ + 1) * std::size_t(n_ + 2) * std::size_t(n_ + 3) / 6; }
  static std::size_t level_start(int s) { return std::size_t(s) * std::size_t(s + 1) * std::size_t(s + 2) / 6; }
  static std::size_t monomials(int d) { return std::size_t(d + 1) * std::size_t(d + 2) / 2; }
  std::size_t roots_per_edge() const { return std::size_t(n_ + 1) * std::size_t(n_ + 1); }

  Edge_view edge_view(std::size_t e) const
  {
    const std::size_t K2n = std::size_t(K2());
    Edge_view v;
    v.E = &edges_[e];
    v.nodes = &nodes_[e * edge_stride_];
    v.local = v.E->knots;
    v.ref = v.local + K2n;
    v.roots = v.E->roots;
    v.inv = &inv_[e * edge_stride_];
    return v;
  }
  // header, nodes, knots and roots of edge e (the leaves' 1/|det| are read rarely)
  void prefetch_edge(std::size_t e) const
  {
    const std::size_t K2n = std::size_t(K2());
    const char* head = reinterpret_cast<const char*>(&edges_[e]);
    prefetch_range(head, std::size_t(reinterpret_cast<const char*>(edges_[e].knots + 2 * K2n) - head));
    prefetch_range(edges_[e].roots, roots_per_edge());
    prefetch_range(&nodes_[e * edge_stride_], edge_stride_);
    if(bez_valid_) prefetch_range(&edge_poly_[e * poly_stride_], poly_stride_);
  }
  // the own edges of t (most band points lie near one of them) and the edge boxes of t
  void prefetch_band_data(std::size_t t) const
  {
    if(bez_valid_)
      for(int m = 0; m < 3; ++m) prefetch_edge(records_[t].own_edge[m]);
    prefetch_range(&tri_edge_boxes_[tri_edge_offset_[t]], tri_edge_offset_[t + 1] - tri_edge_offset_[t]);
  }

  // ---------------------------------------------------------------- construction: edges
  // choose_W of Simplex_spline_evaluator for knot sets of the two clouds of an edge
  bool choose_W_edge(const Point2d* g, const Point2d* l, std::uint32_t mask, int W[3]) const
  {
    const int kpc = n_ + 1;
    const std::uint32_t cloud_bits = (1u << kpc) - 1u;
    int tops[2] = {0, 0};
    int present = 0;
    for(int c = 0; c < 2; ++c) {
      const std::uint32_t bits = (mask >> (c * kpc)) & cloud_bits;
      if(bits) tops[present++] = c * kpc + 31 - __builtin_clz(bits);
    }
    double best_det = 0;
    auto consider = [&](int a, int b, int c) {
      const double d = std::abs(det3(l[a], l[b], l[c]));
      if(d > best_det) { best_det = d; W[0] = a; W[1] = b; W[2] = c; }
    };
    int ids[32], m = 0;
    for(std::uint32_t bits = mask; bits; bits &= bits - 1) ids[m++] = __builtin_ctz(bits);
    if(present == 2) {
      const std::uint32_t rest = mask & ~((1u << tops[0]) | (1u << tops[1]));
      for(std::uint32_t bits = rest; bits; bits &= bits - 1) consider(tops[0], tops[1], __builtin_ctz(bits));
    } else {
      for(int a = 0; a < m; ++a)
        for(int b = a + 1; b < m; ++b)
          for(int c = b + 1; c < m; ++c) consider(ids[a], ids[b], ids[c]);
    }
    if(best_det > 0 && orientation(g[W[0]], g[W[1]], g[W[2]]) != 0) return true;
    for(int a = 0; a < m; ++a)
      for(int b = a + 1; b < m; ++b)
        for(int c = b + 1; c < m; ++c)
          if(orientation(g[ids[a]], g[ids[b]], g[ids[c]]) != 0) {
            W[0] = ids[a]; W[1] = ids[b]; W[2] = ids[c];
            return true;
          }
    return false;
  }

  // a leaf node (three knots) with its 1/|det| into `leaf`; kind 0 if the knots are collinear
  static Edge_node leaf_node(const Point2d* g, const Point2d* l, std::uint32_t mask, long double& leaf)
  {
    Edge_node nd;
    nd.mask = mask;
    int ids[3], i = 0;
    for(std::uint32_t bits = mask; bits; bits &= bits - 1) ids[i++] = __builtin_ctz(bits);
    const int o = orientation(g[ids[0]], g[ids[1]], g[ids[2]]);
    if(o == 0) return nd;
    nd.kind = 1;
    nd.orient = std::int8_t(o);
    for(int j = 0; j < 3; ++j) nd.w[j] = std::uint8_t(ids[j]);
    typedef long double Real;
    const Real ux = Real(l[ids[1]].x) - l[ids[0]].x, uy = Real(l[ids[1]].y) - l[ids[0]].y;
    const Real vx = Real(l[ids[2]].x) - l[ids[0]].x, vy = Real(l[ids[2]].y) - l[ids[0]].y;
    leaf = 1 / std::abs(ux * vy - uy * vx);
    return nd;
  }

  // the DAG of the two-cloud recurrence below `mask` (children first), as choose_W and the leaves
  // of Simplex_spline_evaluator would evaluate it
  std::uint16_t build_edge_node(const Point2d* g, const Point2d* l, std::uint32_t mask,
                                std::map<std::uint32_t, std::uint16_t>& memo, std::vector<Edge_node>& nodes,
                                std::vector<long double>& inv) const
  {
    const auto it = memo.find(mask);
    if(it != memo.end()) return it->second;
    Edge_node nd;
    nd.mask = mask;
    long double leaf = 0;
    const int c = __builtin_popcount(mask);
    int W[3];
    if(c == 3)
      nd = leaf_node(g, l, mask, leaf);
    else if(c > 3 && choose_W_edge(g, l, mask, W)) {
      nd.kind = 2;
      for(int j = 0; j < 3; ++j) {
        nd.w[j] = std::uint8_t(W[j]);
        nd.child[j] = build_edge_node(g, l, mask & ~(1u << W[j]), memo, nodes, inv);
      }
    }
    const std::size_t idx = nodes.size();
    if(idx >= 65535) throw Numerical_failure("Triangular_bspline_2: edge recurrence too large");
    nodes.push_back(nd);
    inv.push_back(leaf);
    memo.emplace(mask, std::uint16_t(idx));
    return std::uint16_t(idx);
  }

  // the edges of the triangulation with their adjacent triangles; own_edges[3 t + m] is opposite m
  void collect_edges(const std::vector<Triangle>& tris, std::vector<std::size_t>& own_edges)
  {
    edges_.clear();
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> index;
    own_edges.assign(3 * tris.size(), 0);
    for(std::size_t t = 0; t < tris.size(); ++t)
      for(int m = 0; m < 3; ++m) {
        const std::size_t v1 = tris[t][(m + 1) % 3], v2 = tris[t][(m + 2) % 3];
        const std::pair<std::size_t, std::size_t> key((std::min)(v1, v2), (std::max)(v1, v2));
        auto it = index.find(key);
        if(it == index.end()) {
          it = index.emplace(key, edges_.size()).first;
          Band_edge E;
          E.a = key.first;
          E.b = key.second;
          edges_.push_back(E);
        }
        Band_edge& E = edges_[it->second];
        own_edges[3 * t + m] = it->second;
        if(E.ntri == 2) continue; // cannot happen for a valid triangulation
        if(t > 0xffffffffu) throw Invalid_input("Triangular_bspline_2: too many triangles");
        E.tri[E.ntri] = std::uint32_t(t);
        E.opp[E.ntri] = std::int8_t(m);
        E.sgn[E.ntri] = std::int8_t(v1 == E.a ? 1 : -1);
        ++E.ntri;
      }
    if(edges_.size() > 0xffffffffu) throw Numerical_failure("Triangular_bspline_2: too many edges");
  }

  // frame, sliver box and tolerance of edge E; knots into gl (edge frame) and gr (reference frame)
  void edge_frame(Band_edge& E, const std::vector<Point2d>& verts, const std::vector<std::vector<Point2d>>& clouds,
                  Point2d* gl, Point2d* gr) const
  {
    const int K2n = K2(), np1 = n_ + 1;
    const Point2d &va = verts[E.a], &vb = verts[E.b];
    E.anchor = Point2d{(va.x + vb.x) / 2, (va.y + vb.y) / 2};
    const double len = std::hypot(vb.x - va.x, vb.y - va.y);
    E.u = Point2d{(vb.x - va.x) / len, (vb.y - va.y) / len};
    E.box[0] = E.box[2] = 1e300;
    E.box[1] = E.box[3] = -1e300;
    double big = std::abs(E.anchor.x) + std::abs(E.anchor.y);
    for(int k = 0; k < K2n; ++k) {
      const Point2d& g = k < np1 ? clouds[E.a][k] : clouds[E.b][k - np1];
      gr[k] = g;
      gl[k] = g - E.anchor;
      big = (std::max)(big, std::abs(g.x) + std::abs(g.y));
    }
    for(int k = 0; k < K2n; ++k) { // as in edge_splines
      const double pu = gl[k].x * E.u.x + gl[k].y * E.u.y, pw = gl[k].y * E.u.x - gl[k].x * E.u.y;
      E.box[0] = (std::min)(E.box[0], pu); E.box[1] = (std::max)(E.box[1], pu);
      E.box[2] = (std::min)(E.box[2], pw); E.box[3] = (std::max)(E.box[3], pw);
    }
    // margin for the rounding of the frame (the rejection tests must never reject a point of conv(S))
    E.tol = 1e-9 * len + 1e-14 * big;
  }

  // the DAG of edge E: nodes and 1/|det| of the leaves, and the roots E_pq (0xffff: unused)
  void edge_dag(const Point2d* gr, const Point2d* gl, std::vector<Edge_node>& nodes, std::vector<long double>& inv,
                std::vector<std::uint16_t>& roots) const
  {
    const int np1 = n_ + 1;
    nodes.clear();
    inv.clear();
    roots.clear();
    std::map<std::uint32_t, std::uint16_t> memo;
    for(int p = 0; p <= n_; ++p)
      for(int q = 0; q <= n_; ++q) {
        std::uint16_t r = 0xffff;
        if(p + q >= 1 && p + q <= n_) {
          std::uint32_t mask = 0;
          for(int i = 0; i <= p; ++i) mask |= 1u << i;
          for(int i = 0; i <= q; ++i) mask |= 1u << (np1 + i);
          r = build_edge_node(gr, gl, mask, memo, nodes, inv);
        }
        roots.push_back(r);
      }
  }

  // the float sliver box of edge E (frame rounded to float, knots projected in double, bounds
  // rounded outwards) and the reference-frame bounding box of its knots
  static Edge_box float_box(const Band_edge& E, const Point2d* gr, int K2n, std::array<double, 4>& bb)
  {
    Edge_box b;
    b.ax = float(E.anchor.x); b.ay = float(E.anchor.y); b.ux = float(E.u.x); b.uy = float(E.u.y);
    double fb[4] = {1e300, -1e300, 1e300, -1e300};
    bb = {1e300, -1e300, 1e300, -1e300};
    double big = std::abs(E.anchor.x) + std::abs(E.anchor.y);
    for(int k = 0; k < K2n; ++k) {
      const double ex = gr[k].x - double(b.ax), ey = gr[k].y - double(b.ay);
      const double pu = ex * double(b.ux) + ey * double(b.uy), pw = ey * double(b.ux) - ex * double(b.uy);
      fb[0] = (std::min)(fb[0], pu); fb[1] = (std::max)(fb[1], pu);
      fb[2] = (std::min)(fb[2], pw); fb[3] = (std::max)(fb[3], pw);
      bb[0] = (std::min)(bb[0], gr[k].x); bb[1] = (std::max)(bb[1], gr[k].x);
      bb[2] = (std::min)(bb[2], gr[k].y); bb[3] = (std::max)(bb[3], gr[k].y);
      big = (std::max)(big, std::abs(gr[k].x) + std::abs(gr[k].y));
    }
    const double tb = 2 * E.tol + 1e-14 * big;
    b.box[0] = float_below(fb[0] - tb); b.box[1] = float_above(fb[1] + tb);
    b.box[2] = float_below(fb[2] - tb); b.box[3] = float_above(fb[3] + tb);
    b.id = 0;
    return b;
  }

  // every edge's frame, DAG and boxes, in the typed per-edge arrays
  void build_band_edges(const std::vector<Point2d>& verts, const std::vector<Triangle>& tris,
                        const std::vector<std::vector<Point2d>>& clouds)
  {
    collect_edges(tris, own_edges_);
    const std::size_t ne = edges_.size(), K2n = std::size_t(K2());
    std::vector<std::vector<Edge_node>> nodes(ne);
    std::vector<std::vector<long double>> inv(ne);
    boxes_.assign(ne, Edge_box{});
    bboxes_.assign(ne, {});
    edge_stride_ = 0;
    std::vector<std::uint16_t> roots;
    for(std::size_t e = 0; e < ne; ++e) {
      Band_edge& E = edges_[e];
      Point2d* gl = E.knots;
      Point2d* gr = gl + K2n;
      edge_frame(E, verts, clouds, gl, gr);
      edge_dag(gr, gl, nodes[e], inv[e], roots);
      std::copy(roots.begin(), roots.end(), E.roots);
      E.nnodes = std::uint32_t(nodes[e].size());
      edge_stride_ = (std::max)(edge_stride_, nodes[e].size());
      boxes_[e] = float_box(E, gr, int(K2n), bboxes_[e]);
      boxes_[e].id = std::uint32_t(e);
    }
    nodes_.assign(ne * edge_stride_, Edge_node());
    inv_.assign(ne * edge_stride_, 0.0L);
    for(std::size_t e = 0; e < ne; ++e) {
      std::copy(nodes[e].begin(), nodes[e].end(), nodes_.begin() + std::ptrdiff_t(e * edge_stride_));
      std::copy(inv[e].begin(), inv[e].end(), inv_.begin() + std::ptrdiff_t(e * edge_stride_));
    }
  }

  // grid of the edges (for points outside every triangle), cells as for the triangles
  void build_edge_grid()
  {
    edge_grid_.assign(grid_.nx * grid_.ny, {});
    for(std::size_t e = 0; e < edges_.size(); ++e) {
      const std::array<double, 4>& bb = bboxes_[e];
      const double t = edges_[e].tol;
      const std::size_t i0 = grid_.ix(bb[0] - t), i1 = grid_.ix(bb[1] + t);
      const std::size_t j0 = grid_.iy(bb[2] - t), j1 = grid_.iy(bb[3] + t);
      for(std::size_t j = j0; j <= j1; ++j)
        for(std::size_t i = i0; i <= i1; ++i) edge_grid_[j * grid_.nx + i].push_back(std::uint32_t(e));
    }
  }

  // whether the box of edge e may reach the (closed) triangle T of bounding box tb
  bool edge_may_reach(std::size_t e, const Triangle& T, const std::vector<Point2d>& verts, const double* tb) const
  {
    const std::array<double, 4>& bb = bboxes_[e];
    const double tl = edges_[e].tol;
    if(bb[0] - tl > tb[1] || bb[1] + tl < tb[0] || bb[2] - tl > tb[3] || bb[3] + tl < tb[2]) return false;
    // separating axes u and normal of the edge box (conservative: the box is enlarged)
    const Edge_box& b = boxes_[e];
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for(int m = 0; m < 3; ++m) {
      const Point2d& p = verts[T[m]];
      const double ex = p.x - double(b.ax), ey = p.y - double(b.ay);
      const double pu = ex * double(b.ux) + ey * double(b.uy), pw = ey * double(b.ux) - ex * double(b.uy);
      lo[0] = (std::min)(lo[0], pu); hi[0] = (std::max)(hi[0], pu);
      lo[1] = (std::min)(lo[1], pw); hi[1] = (std::max)(hi[1], pw);
    }
    const double slack = tl + 1e-14 * (std::abs(tb[0]) + std::abs(tb[1]) + std::abs(tb[2]) + std::abs(tb[3]));
    return !(lo[0] > double(b.box[1]) + slack || hi[0] < double(b.box[0]) - slack ||
             lo[1] > double(b.box[3]) + slack || hi[1] < double(b.box[2]) - slack);
  }

  // per triangle, the boxes of the edges that may reach it
  void build_triangle_edge_lists(const std::vector<Point2d>& verts, const std::vector<Triangle>& tris)
  {
    tri_edge_offset_.assign(1, 0);
    tri_edge_boxes_.clear();
    std::vector<std::uint32_t> cand;
    for(std::size_t t = 0; t < tris.size(); ++t) {
      double tb[4] = {1e300, -1e300, 1e300, -1e300};
      for(int m = 0; m < 3; ++m) {
        const Point2d& p = verts[tris[t][m]];
        tb[0] = (std::min)(tb[0], p.x); tb[1] = (std::max)(tb[1], p.x);
        tb[2] = (std::min)(tb[2], p.y); tb[3] = (std::max)(tb[3], p.y);
      }
      cand.clear();
      for(std::size_t j = grid_.iy(tb[2]); j <= grid_.iy(tb[3]); ++j)
        for(std::size_t i = grid_.ix(tb[0]); i <= grid_.ix(tb[1]); ++i)
          for(std::uint32_t e : edge_grid_[j * grid_.nx + i]) cand.push_back(e);
      std::sort(cand.begin(), cand.end());
      cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
      for(std::uint32_t e : cand)
        if(edge_may_reach(e, tris[t], verts, tb)) tri_edge_boxes_.push_back(boxes_[e]);
      tri_edge_offset_.push_back(tri_edge_boxes_.size());
    }
  }

  // ---------------------------------------------------------------- construction: triangles
  // the half-planes of the inner region of t in barycentric form: a x + b y + c at
  // x = sum_m u_m v_m (sum_m u_m = 1) is sum_m u_m (a v_m.x + b v_m.y + c); rounded down, so that
  // (u >= 0) a point passing the float test passes the double one
  void record_lines(const Dms_triangle_set& dms, const std::vector<Point2d>& verts, const Triangle& T,
                    std::size_t t, Triangle_record& R) const
  {
    const std::vector<double> h = dms.inner_region_lines(t);
    if(h.size() > 3 * std::size_t(max_lines)) {
      R.nlines = -1;
      return;
    }
    R.nlines = int(h.size() / 3);
    // unused slots: always true (sum_m u_m = 1), or always false when there is no inner region
    for(float& a : R.lines) a = h.empty() ? -1.0f : 1.0f;
    for(std::size_t i = 0; i < h.size(); i += 3)
      for(int m = 0; m < 3; ++m) {
        const Point2d v = verts[T[m]] - R.origin;
        R.lines[i + m] = float_below(h[i] * v.x + h[i + 1] * v.y + h[i + 2]);
      }
  }

  void build_records(const Dms_triangle_set& dms, const std::vector<Point2d>& verts, const std::vector<Triangle>& tris)
  {
    records_.assign(tris.size(), Triangle_record());
    grad_.assign(tris.size() * 6, 0.0);
    for(std::size_t t = 0; t < tris.size(); ++t) {
      Triangle_record& R = records_[t];
      R.origin = dms.anchor(t);
      const double* A = dms.b_patch_maps(t);
      for(int m = 0; m < 3; ++m) {
        grad_[6 * t + m] = A[3 * m];
        grad_[6 * t + 3 + m] = A[3 * m + 1];
        R.own_edge[m] = std::uint32_t(own_edges_[3 * t + m]);
        R.verts[m] = verts[tris[t][m]];
      }
      record_lines(dms, verts, tris[t], t, R);
    }
    // the Bezier coefficients of a triangle on whole cache lines
    bez_stride_ = (nb_ * Dimension + 7) / 8 * 8;
    bezier_.assign(tris.size() * bez_stride_, 0.0);
  }

  // Bezier form of every B-patch: coefficient alpha = blossom of b_I at (v_0^alpha_0, v_1^alpha_1,
  // v_2^alpha_2), by the B-patch recurrence with one argument per level (the user manual)
  void build_bezier(const Dms_triangle_set& dms, const std::vector<Value>& cps)
  {
    const Dms_layout& lay = dms.layout();
    std::vector<Value> cur(nb_), nxt(nb_);
    for(std::size_t t = 0; t < records_.size(); ++t) {
      const double* maps = dms.b_patch_maps(t);
      for(std::size_t a = 0; a < nb_; ++a) {
        Point2d args[max_degree];
        int k = 0;
        for(int m = 0; m < 3; ++m)
          for(int r = 0; r < lay.betas[a][m]; ++r) args[k++] = dms.knot_l(t, m, 0);
        for(std::size_t b = 0; b < nb_; ++b) cur[b] = cps[t * nb_ + b];
        for(int s = n_ - 1; s >= 0; --s) {
          const Point2d& x = args[n_ - 1 - s];
          const double* A = maps + lay.level_offset[s] * 9;
          const int* ch = &lay.children[lay.level_offset[s] * 3];
          const std::size_t cnt = number_of_multi_indices(s);
          for(std::size_t q = 0; q < cnt; ++q, A += 9, ch += 3)
            nxt[q] = (A[0] * x.x + A[1] * x.y + A[2]) * cur[ch[0]] + (A[3] * x.x + A[4] * x.y + A[5]) * cur[ch[1]] +
                     (A[6] * x.x + A[7] * x.y + A[8]) * cur[ch[2]];
          std::swap(cur, nxt);
        }
        for(int d = 0; d < Dimension; ++d) bezier_[t * bez_stride_ + a * Dimension + d] = cur[0][d];
      }
    }
  }

  // ---------------------------------------------------------------- edge polynomials
  // G_pq(x) = sum_{I at e} s_I C^I_beta(x) of every edge as polynomials of degree n - p - q in the
  // edge's local frame (monomials x^(k-j) y^j by total degree k), in the order p = 0..n,
  // q = 0..n-p, p+q >= 1; the band evaluation then needs no B-patch recurrence.
  typedef std::vector<Value> Poly; // monomial coefficients

  std::size_t poly_size() const
  {
    std::size_t size = 0;
    for(int p = 0; p <= n_; ++p)
      for(int q = 0; p + q <= n_; ++q)
        if(p + q > 0) size += monomials(n_ - p - q) * Dimension;
    return size;
  }
  static Poly times_affine(const Poly& a, int deg, double cx, double cy, double c0) // (cx x + cy y + c0) a
  {
    Poly r(monomials(deg + 1), Value::Zero());
    for(int k = 0; k <= deg; ++k)
      for(int j = 0; j <= k; ++j) {
        const Value& c = a[std::size_t(k) * (k + 1) / 2 + j];
        r[std::size_t(k) * (k + 1) / 2 + j] += c0 * c;
        r[std::size_t(k + 1) * (k + 2) / 2 + j] += cx * c;     // x^(k+1-j) y^j
        r[std::size_t(k + 1) * (k + 2) / 2 + j + 1] += cy * c; // x^(k-j) y^(j+1)
      }
    return r;
  }
  // the B-patch intermediates of t at levels 1..n as polynomials in the frame shifted by `shift`
  void polynomial_levels(const Dms_triangle_set& dms, const std::vector<Value>& cps, std::size_t t,
                         const Point2d& shift, std::vector<std::vector<Poly>>& level) const
  {
    const Dms_layout& lay = dms.layout();
    const double* maps = dms.b_patch_maps(t);
    level[n_].assign(nb_, Poly(1));
    for(std::size_t b = 0; b < nb_; ++b) level[n_][b][0] = cps[t * nb_ + b];
    for(int sl = n_ - 1; sl >= 1; --sl) { // level 0 is not needed
      const std::size_t cnt = number_of_multi_indices(sl);
      level[sl].assign(cnt, Poly(monomials(n_ - sl), Value::Zero()));
      const double* A = maps + lay.level_offset[sl] * 9;
      const int* ch = &lay.children[lay.level_offset[sl] * 3];
      for(std::size_t q = 0; q < cnt; ++q, A += 9, ch += 3)
        for(int m = 0; m < 3; ++m) {
          const double cx = A[3 * m], cy = A[3 * m + 1], c0 = A[3 * m + 2] + cx * shift.x + cy * shift.y;
          const Poly r = times_affine(level[sl + 1][ch[m]], n_ - sl - 1, cx, cy, c0);
          for(std::size_t i = 0; i < r.size(); ++i) level[sl][q][i] += r[i];
        }
    }
  }
  // the multi-index beta(p, q) of the s-th triangle of E
  static Multi_index_3 edge_beta(const Band_edge& E, int s, int p, int q)
  {
    Multi_index_3 beta;
    beta[E.opp[s]] = 0;
    beta[(E.opp[s] + 1) % 3] = E.sgn[s] > 0 ? p : q;
    beta[(E.opp[s] + 2) % 3] = E.sgn[s] > 0 ? q : p;
    return beta;
  }

  void build_edge_polys(const Dms_triangle_set& dms, const std::vector<Value>& cps)
  {
    poly_stride_ = poly_size();
    edge_poly_.assign(edges_.size() * poly_stride_, 0.0);
    std::vector<std::vector<Poly>> level(n_ + 1);
    for(std::size_t e = 0; e < edges_.size(); ++e) {
      const Band_edge& E = edges_[e];
      for(int s = 0; s < E.ntri; ++s) {
        const std::size_t t = E.tri[s];
        polynomial_levels(dms, cps, t, E.anchor - dms.anchor(t), level); // x_local(t) = x_edge + shift
        double* o = &edge_poly_[e * poly_stride_];
        for(int p = 0; p <= n_; ++p)
          for(int q = 0; p + q <= n_; ++q) {
            if(p + q == 0) continue;
            const Poly& c = level[p + q][multi_index_rank(edge_beta(E, s, p, q))];
            for(std::size_t i = 0; i < c.size(); ++i, o += Dimension)
              for(int d = 0; d < Dimension; ++d) o[d] += double(E.sgn[s]) * c[i][d];
          }
      }
    }
  }

  // ---------------------------------------------------------------- evaluation: inner regions
  void barycentric(const Dms_triangle_set& dms, std::size_t t, const Point2d& xl, double* u) const
  {
    const double* A = dms.b_patch_maps(t); // the first map gives the barycentric coordinates in t
    for(int m = 0; m < 3; ++m) u[m] = A[3 * m] * xl.x + A[3 * m + 1] * xl.y + A[3 * m + 2];
  }
  // all max_lines half-planes (padded), without branches
  static bool lines_test(const float* h, const double* u)
  {
    bool in = true;
    for(int i = 0; i < max_lines; ++i, h += 3)
      in &= double(h[0]) * u[0] + double(h[1]) * u[1] + double(h[2]) * u[2] > 0;
    return in;
  }
  // in_inner_region(t, xl) for the point of barycentric coordinates u; the half-planes carry a
  // 1e-12 margin that covers the rounding of the barycentric form (u >= -1e-12)
  bool in_omega(const Dms_triangle_set& dms, std::size_t t, const double* u, const Point2d& xl) const
  {
    const Triangle_record& R = records_[t];
    if(R.nlines < 0) return dms.in_inner_region(t, xl);
    return lines_test(R.lines, u);
  }

  Jet b_patch(const Dms_triangle_set& dms, const std::vector<Value>& cps, std::size_t t, const Point2d& xl,
              int order) const
  {
    return dms.template b_patch<Jet>(t, &cps[t * nb_], xl, order);
  }
  // b_t at xl (local frame of t): Bezier form when valid, else the B-patch recurrence
  Jet patch(const Dms_triangle_set& dms, const std::vector<Value>& cps, std::size_t t, const Point2d& xl,
            int order) const
  {
    if(!bez_valid_) return b_patch(dms, cps, t, xl, order);
    double u[3];
    barycentric(dms, t, xl, u);
    return bezier_jet(t, u, order);
  }
  Jet bezier_jet(std::size_t t, const double* u, int order) const
  {
    switch(n_) {
      case 1: return bezier_n<1>(t, u, order);
      case 2: return bezier_n<2>(t, u, order);
      case 3: return bezier_n<3>(t, u, order);
      case 4: return bezier_n<4>(t, u, order);
      default: return bezier_n<5>(t, u, order);
    }
  }
  template <int N>
  Jet bezier_n(std::size_t t, const double* u, int order) const
  {
    if(order == 0) return bezier<N, 0>(t, u);
    if(order == 1) return bezier<N, 1>(t, u);
    return bezier<N, 2>(t, u);
  }
  // de Casteljau on the Bezier coefficients of t, with derivatives up to Order
  template <int N, int Order>
  Jet bezier(std::size_t t, const double* u) const
  {
    constexpr int nb = (N + 1) * (N + 2) / 2;
    const double u0 = u[0], u1 = u[1], u2 = u[2];
    Value c[nb];
    const double* src = &bezier_[t * bez_stride_];
    for(int i = 0; i < nb; ++i)
      for(int d = 0; d < Dimension; ++d) c[i][d] = src[i * Dimension + d];
    constexpr int stop = Order < N ? Order : N;
    // in place: the children of rank r (k = s - b0, b2) are r, r + k + 1, r + k + 2
    for(int s = N - 1; s >= stop; --s) {
      int r = 0;
      for(int k = 0; k <= s; ++k)
        for(int b2 = 0; b2 <= k; ++b2, ++r) c[r] = u0 * c[r] + u1 * c[r + k + 1] + u2 * c[r + k + 2];
    }
    Jet out;
    if constexpr(stop == 0) {
      out.value = c[0];
      return out;
    }
    const double* gx = &grad_[6 * t];
    const double* gy = gx + 3;
    if constexpr(stop == 2) { // c[0..5]: level 2, ranks of e_m + e_m'
      static const int R[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
      for(int m = 0; m < 3; ++m)
        for(int mm = 0; mm < 3; ++mm) {
          const Value& q = c[R[m][mm]];
          out.dxx += (N * (N - 1) * gx[m] * gx[mm]) * q;
          out.dxy += (N * (N - 1) * gx[m] * gy[mm]) * q;
          out.dyy += (N * (N - 1) * gy[m] * gy[mm]) * q;
        }
      c[0] = u0 * c[0] + u1 * c[1] + u2 * c[2];
      c[1] = u0 * c[1] + u1 * c[3] + u2 * c[4];
      c[2] = u0 * c[2] + u1 * c[4] + u2 * c[5];
    }
    out.value = u0 * c[0] + u1 * c[1] + u2 * c[2];
    out.dx = double(N) * (gx[0] * c[0] + gx[1] * c[1] + gx[2] * c[2]);
    out.dy = double(N) * (gy[0] * c[0] + gy[1] * c[1] + gy[2] * c[2]);
    return out;
  }

  // ---------------------------------------------------------------- evaluation: edge splines
  // the knots strictly on each side of xe (edge frame): a knot set on one side has x outside its hull
  struct Side_masks
  {
    std::uint32_t L = 0, R = 0, B = 0, A = 0;
  };
  Side_masks side_masks(const Edge_view& ev, double xu, double xw, double tol) const
  {
    const Band_edge& E = *ev.E;
    Side_masks s;
    for(int k = 0; k < K2(); ++k) {
      const Point2d& l = ev.local[k];
      const double pu = l.x * E.u.x + l.y * E.u.y, pw = l.y * E.u.x - l.x * E.u.y;
      s.L |= std::uint32_t(pu < xu - tol) << k;
      s.R |= std::uint32_t(pu > xu + tol) << k;
      s.B |= std::uint32_t(pw < xw - tol) << k;
      s.A |= std::uint32_t(pw > xw + tol) << k;
    }
    return s;
  }
  // the bit set of the nodes whose knot set may contain x
  static void alive_nodes(const Edge_view& ev, const Side_masks& s, std::uint64_t* alive)
  {
    const std::size_t nn = ev.E->nnodes;
    for(std::size_t w = 0; w < (nn + 63) / 64; ++w) {
      std::uint64_t word = 0;
      const std::size_t end = (std::min)(nn, 64 * w + 64);
      for(std::size_t i = 64 * w; i < end; ++i) {
        const std::uint32_t m = ev.nodes[i].mask;
        const bool live = (ev.nodes[i].kind != 0) & ((m & ~s.L) != 0) & ((m & ~s.R) != 0) & ((m & ~s.B) != 0) &
                          ((m & ~s.A) != 0);
        word |= std::uint64_t(live) << (i & 63);
      }
      alive[w] = word;
    }
  }
  // the recurrence step of node i (kind 2) at xe (edge frame), with derivatives up to `order`
  static void recurrence_node(const Edge_view& ev, std::size_t i, const Point2d& xe, int order, long double* v,
                              double* d)
  {
    typedef long double Real;
    const Edge_node& q = ev.nodes[i];
    const Point2d* l = ev.local;
    const Point2d& w0 = l[q.w[0]];
    const Real e1x = Real(l[q.w[1]].x) - w0.x, e1y = Real(l[q.w[1]].y) - w0.y;
    const Real e2x = Real(l[q.w[2]].x) - w0.x, e2y = Real(l[q.w[2]].y) - w0.y;
    const Real xrx = Real(xe.x) - w0.x, xry = Real(xe.y) - w0.y;
    const Real idet = 1 / (e1x * e2y - e1y * e2x);
    const Real l1 = (xrx * e2y - xry * e2x) * idet, l2 = (e1x * xry - e1y * xrx) * idet;
    const Real l0 = 1 - l1 - l2;
    const std::uint16_t* ch = q.child;
    v[i] = l0 * v[ch[0]] + l1 * v[ch[1]] + l2 * v[ch[2]];
    if(order < 1) return;
    const Point2d f1 = l[q.w[1]] - w0, f2 = l[q.w[2]] - w0;
    const double dd = cross(f1, f2);
    double mx[3], my[3];
    mx[1] = f2.y / dd; mx[2] = -f1.y / dd; mx[0] = -mx[1] - mx[2];
    my[1] = -f2.x / dd; my[2] = f1.x / dd; my[0] = -my[1] - my[2];
    const double deg = double(__builtin_popcount(q.mask) - 3);
    long double dx = 0, dy = 0;
    double dxx = 0, dxy = 0, dyy = 0;
    for(int j = 0; j < 3; ++j) {
      dx += deg * mx[j] * v[ch[j]];
      dy += deg * my[j] * v[ch[j]];
      if(order >= 2) {
        dxx += deg * mx[j] * d[5 * ch[j]];
        dxy += deg * mx[j] * d[5 * ch[j] + 1];
        dyy += deg * my[j] * d[5 * ch[j] + 1];
      }
    }
    d[5 * i] = double(dx);
    d[5 * i + 1] = double(dy);
    d[5 * i + 2] = dxx;
    d[5 * i + 3] = dxy;
    d[5 * i + 4] = dyy;
  }

  // The double sliver test of an edge (x in the frame of the edge), then M(x | S) with derivatives up
  // to `order` for every node of its DAG, into S.v / S.d; false when x is outside (all zero).
  bool edge_splines(const Edge_view& ev, const Point2d& xg, int order, Scratch& S) const
  {
    const Band_edge& E = *ev.E;
    const Point2d xe = xg - E.anchor;
    const double xu = xe.x * E.u.x + xe.y * E.u.y, xw = xe.y * E.u.x - xe.x * E.u.y;
    const double tol = E.tol + 1e-15 * (std::abs(xg.x) + std::abs(xg.y));
    if(xu < E.box[0] - tol || xu > E.box[1] + tol || xw < E.box[2] - tol || xw > E.box[3] + tol) return false;
    alive_nodes(ev, side_masks(ev, xu, xw, tol), S.alive.data());
    const std::size_t nn = E.nnodes;
    long double* v = S.v.data();
    double* d = S.d.data();
    std::copy(S.zeros.begin(), S.zeros.begin() + std::ptrdiff_t(nn), v); // a memmove, not x87 stores
    if(order >= 1) std::fill(d, d + 5 * nn, 0.0);
    for(std::size_t w = 0; w < (nn + 63) / 64; ++w)
      for(std::uint64_t bits = S.alive[w]; bits; bits &= bits - 1) {
        const std::size_t i = w * 64 + std::size_t(__builtin_ctzll(bits));
        const Edge_node& q = ev.nodes[i];
        if(q.kind == 2) {
          recurrence_node(ev, i, xe, order, v, d);
          continue;
        }
        const Point2d &a = ev.ref[q.w[0]], &b = ev.ref[q.w[1]], &c = ev.ref[q.w[2]];
        const bool in = q.orient > 0 ? in_half_open_triangle(xg, a, b, c) : in_half_open_triangle(xg, a, c, b);
        if(in) v[i] = ev.inv[i];
      }
    return true;
  }

  // ---------------------------------------------------------------- evaluation: band terms
  // out += D_pq(x) G(x) M(x | E_pq) with the product rule; G a jet, M (Mv, Md) from the edge DAG
  static void add_term(const Point2d& xe, const Point2d& P, const Point2d& Q, const Poly_jet& G, double Mv,
                       const double* Md, int order, Jet& out)
  {
    const double D = det3(xe, P, Q), Dx = P.y - Q.y, Dy = Q.x - P.x;
    const Value Hv = D * G.v;
    out.value += Mv * Hv;
    if(order < 1) return;
    const Value Hx = D * G.dx + Dx * G.v, Hy = D * G.dy + Dy * G.v;
    out.dx += Mv * Hx + Md[0] * Hv;
    out.dy += Mv * Hy + Md[1] * Hv;
    if(order < 2) return;
    const Value Hxx = D * G.dxx + 2 * Dx * G.dx, Hxy = D * G.dxy + Dx * G.dy + Dy * G.dx, Hyy = D * G.dyy + 2 * Dy * G.dy;
    out.dxx += Mv * Hxx + 2 * Md[0] * Hx + Md[2] * Hv;
    out.dxy += Mv * Hxy + Md[0] * Hy + Md[1] * Hx + Md[3] * Hv;
    out.dyy += Mv * Hyy + 2 * Md[1] * Hy + Md[4] * Hv;
  }
  static bool vanishes(double Mv, const double* Md, int order)
  {
    return Mv == 0 && (order == 0 || (Md[0] == 0 && Md[1] == 0 && Md[2] == 0 && Md[3] == 0 && Md[4] == 0));
  }
  static void set_zero(Poly_jet& G, int order)
  {
    G.v.setZero();
    if(order >= 1) { G.dx.setZero(); G.dy.setZero(); }
    if(order >= 2) { G.dxx.setZero(); G.dxy.setZero(); G.dyy.setZero(); }
  }

  // G_pq at xe from its monomial coefficients g (degree deg); X, Y the powers of xe.x, xe.y
  static void eval_poly(const double* g, int deg, const double* X, const double* Y, int order, Poly_jet& G)
  {
    G.v.setZero(); G.dx.setZero(); G.dy.setZero(); G.dxx.setZero(); G.dxy.setZero(); G.dyy.setZero();
    for(int k = 0; k <= deg; ++k)
      for(int j = 0; j <= k; ++j, g += Dimension) {
        const int i = k - j; // x^i y^j
        const Eigen::Map<const Value> c(g);
        G.v += (X[i] * Y[j]) * c;
        if(order >= 1) {
          if(i >= 1) G.dx += (i * X[i - 1] * Y[j]) * c;
          if(j >= 1) G.dy += (j * X[i] * Y[j - 1]) * c;
        }
        if(order >= 2) {
          if(i >= 2) G.dxx += (i * (i - 1) * X[i - 2] * Y[j]) * c;
          if(i >= 1 && j >= 1) G.dxy += (i * j * X[i - 1] * Y[j - 1]) * c;
          if(j >= 2) G.dyy += (j * (j - 1) * X[i] * Y[j - 2]) * c;
        }
      }
  }

  // the terms of edge e (its splines in S) from the polynomials G_pq
  void add_edge_polys(const Edge_view& ev, std::size_t e, const Point2d& x, int order, const Scratch& S,
                      Jet& out) const
  {
    const Point2d xe = x - ev.E->anchor;
    const int np1 = n_ + 1;
    double X[max_degree + 1], Y[max_degree + 1];
    X[0] = Y[0] = 1;
    for(int i = 1; i <= n_; ++i) { X[i] = X[i - 1] * xe.x; Y[i] = Y[i - 1] * xe.y; }
    const double* g = &edge_poly_[e * poly_stride_];
    Poly_jet G;
    set_zero(G, 2);  // every member set: the order-dependent updates below leave the others as they are
    for(int p = 0; p <= n_; ++p)
      for(int q = 0; p + q <= n_; ++q) {
        if(p + q == 0) continue;
        const int deg = n_ - p - q;
        const double* gpq = g;
        g += monomials(deg) * Dimension;
        const std::uint16_t r = ev.roots[p * np1 + q];
        if(vanishes(double(S.v[r]), &S.d[5 * r], order)) continue;
        eval_poly(gpq, deg, X, Y, order, G);
        add_term(xe, ev.local[p], ev.local[np1 + q], G, double(S.v[r]), &S.d[5 * r], order, out);
      }
  }

  // all B-patch intermediates of triangle t at x (level s at level_start(s)), cached per point
  const Poly_jet* bpatch_levels(const Dms_triangle_set& dms, const std::vector<Value>& cps, std::size_t t,
                                const Point2d& x, int order, Scratch& S) const
  {
    const std::size_t nl = levels_size();
    for(int i = 0; i < S.count; ++i)
      if(S.ids[i] == t) return &S.levels[i * nl];
    const int slot = S.count < cache_slots ? S.count++ : (S.next++) % cache_slots;
    S.ids[slot] = t;
    Poly_jet* L = &S.levels[slot * nl];
    const Dms_layout& lay = dms.layout();
    const Point2d xl = x - dms.anchor(t);
    const double* maps = dms.b_patch_maps(t);
    Poly_jet* top = L + level_start(n_);
    for(std::size_t b = 0; b < nb_; ++b) {
      set_zero(top[b], order);
      top[b].v = cps[t * nb_ + b];
    }
    for(int s = n_ - 1; s >= 0; --s) {
      const double* A = maps + lay.level_offset[s] * 9;
      const int* ch = &lay.children[lay.level_offset[s] * 3];
      const Poly_jet* in = L + level_start(s + 1);
      Poly_jet* o = L + level_start(s);
      const std::size_t cnt = number_of_multi_indices(s);
      for(std::size_t q = 0; q < cnt; ++q, A += 9, ch += 3) bpatch_step(A, ch, in, xl, order, o[q]);
    }
    return L;
  }
  // one intermediate from its three children, A the maps of its level
  static void bpatch_step(const double* A, const int* ch, const Poly_jet* in, const Point2d& xl, int order,
                          Poly_jet& r)
  {
    double lm[3];
    for(int m = 0; m < 3; ++m) lm[m] = A[3 * m] * xl.x + A[3 * m + 1] * xl.y + A[3 * m + 2];
    r.v = lm[0] * in[ch[0]].v + lm[1] * in[ch[1]].v + lm[2] * in[ch[2]].v;
    if(order >= 1) {
      r.dx = A[0] * in[ch[0]].v + A[3] * in[ch[1]].v + A[6] * in[ch[2]].v + lm[0] * in[ch[0]].dx +
             lm[1] * in[ch[1]].dx + lm[2] * in[ch[2]].dx;
      r.dy = A[1] * in[ch[0]].v + A[4] * in[ch[1]].v + A[7] * in[ch[2]].v + lm[0] * in[ch[0]].dy +
             lm[1] * in[ch[1]].dy + lm[2] * in[ch[2]].dy;
    }
    if(order >= 2) {
      r.dxx.setZero(); r.dxy.setZero(); r.dyy.setZero();
      for(int m = 0; m < 3; ++m) {
        const Poly_jet& c = in[ch[m]];
        const double lx = A[3 * m], ly = A[3 * m + 1];
        r.dxx += 2 * lx * c.dx + lm[m] * c.dxx;
        r.dxy += lx * c.dy + ly * c.dx + lm[m] * c.dxy;
        r.dyy += 2 * ly * c.dy + lm[m] * c.dyy;
      }
    }
  }

  // the terms of edge ev (its splines in S) from the B-patch intermediates of its triangles
  void add_edge_recurrence(const Dms_triangle_set& dms, const std::vector<Value>& cps, const Edge_view& ev,
                           const Point2d& x, int order, Scratch& S, Jet& out) const
  {
    const Band_edge& E = *ev.E;
    const Poly_jet* C[2] = {nullptr, nullptr};
    for(int s = 0; s < E.ntri; ++s) C[s] = bpatch_levels(dms, cps, E.tri[s], x, order, S);
    const Point2d xe = x - E.anchor;
    const int np1 = n_ + 1;
    Poly_jet G;
    set_zero(G, 2);  // every member set: the order-dependent updates below leave the others as they are
    for(int p = 0; p <= n_; ++p)
      for(int q = 0; p + q <= n_; ++q) {
        if(p + q == 0) continue;
        const std::uint16_t r = ev.roots[p * np1 + q];
        if(vanishes(double(S.v[r]), &S.d[5 * r], order)) continue;
        set_zero(G, order); // G = sum over the adjacent triangles of s_I C^I_beta
        for(int s = 0; s < E.ntri; ++s) {
          const Poly_jet& c = C[s][level_start(p + q) + multi_index_rank(edge_beta(E, s, p, q))];
          const double sg = double(E.sgn[s]);
          G.v += sg * c.v;
          if(order >= 1) { G.dx += sg * c.dx; G.dy += sg * c.dy; }
          if(order >= 2) { G.dxx += sg * c.dxx; G.dxy += sg * c.dxy; G.dyy += sg * c.dyy; }
        }
        add_term(xe, ev.local[p], ev.local[np1 + q], G, double(S.v[r]), &S.d[5 * r], order, out);
      }
  }

  void add_edge(const Dms_triangle_set& dms, const std::vector<Value>& cps, std::size_t e, const Point2d& x,
                int order, Scratch& S, Jet& out) const
  {
    const Edge_view ev = edge_view(e);
    if(!edge_splines(ev, x, order, S)) return;
    if(bez_valid_) add_edge_polys(ev, e, x, order, S, out);
    else add_edge_recurrence(dms, cps, ev, x, order, S, out);
  }

  // the edges whose float box contains x among those that may reach triangle t; their data is
  // fetched together before the evaluation
  void add_edges_near(const Dms_triangle_set& dms, const std::vector<Value>& cps, std::size_t t, const Point2d& x,
                      int order, Scratch& S, Jet& out) const
  {
    std::uint32_t hit[64];
    int nhit = 0;
    for(std::size_t i = tri_edge_offset_[t]; i < tri_edge_offset_[t + 1]; ++i) {
      const Edge_box& b = tri_edge_boxes_[i];
      const double ex = x.x - double(b.ax), ey = x.y - double(b.ay);
      const double pu = ex * double(b.ux) + ey * double(b.uy), pw = ey * double(b.ux) - ex * double(b.uy);
      if(pu < double(b.box[0]) || pu > double(b.box[1]) || pw < double(b.box[2]) || pw > double(b.box[3])) continue;
      prefetch_edge(b.id);
      if(nhit < 64) hit[nhit++] = b.id;
      else add_edge(dms, cps, b.id, x, order, S, out); // never for a sane triangulation
    }
    for(int h = 0; h < nhit; ++h) add_edge(dms, cps, hit[h], x, order, S, out);
  }

  Scratch& prepared_scratch() const
  {
    Scratch& S = scratch();
    if(S.v.size() < edge_stride_) {
      S.v.resize(edge_stride_);
      S.zeros.assign(edge_stride_, 0.0L);
      S.d.resize(5 * edge_stride_);
      S.alive.resize((edge_stride_ + 63) / 64);
    }
    if(S.levels.size() < cache_slots * levels_size()) S.levels.resize(cache_slots * levels_size());
    S.count = 0;
    return S;
  }

  // evaluate() outside the inner regions: the split recurrence; `ts` the half-open triangle of x
  // (none outside the domain), `u_ts` the barycentric coordinates of x in it if known
  Jet split(const Dms_triangle_set& dms, const std::vector<Value>& cps, const Point2d& x, int order,
            const std::optional<std::size_t>& ts, const double* u_ts = nullptr) const
  {
    Jet out;
    Scratch& S = prepared_scratch();
    if(!ts) {
      if(!grid_.contains(x)) return out;
      for(std::uint32_t e : edge_grid_[grid_.cell(x)]) add_edge(dms, cps, e, x, order, S, out);
      return out;
    }
    add_edges_near(dms, cps, *ts, x, order, S, out);
    // b_{ts}(x) [x in ts]
    Jet b;
    if(bez_valid_) b = u_ts ? bezier_jet(*ts, u_ts, order) : patch(dms, cps, *ts, x - dms.anchor(*ts), order);
    else {
      const Poly_jet& c = bpatch_levels(dms, cps, *ts, x, order, S)[0];
      b.value = c.v;
      if(order >= 1) { b.dx = c.dx; b.dy = c.dy; }
      if(order >= 2) { b.dxx = c.dxx; b.dxy = c.dxy; b.dyy = c.dyy; }
    }
    out.value += b.value;
    if(order >= 1) { out.dx += b.dx; out.dy += b.dy; }
    if(order >= 2) { out.dxx += b.dxx; out.dxy += b.dxy; out.dyy += b.dyy; }
    return out;
  }

  // ---------------------------------------------------------------- data
  int n_ = 0;
  std::size_t nb_ = 0;
  Dms_grid_frame grid_;
  // per edge (typed arrays, fixed strides; see Edge_view)
  std::vector<Band_edge> edges_;
  std::vector<Edge_node> nodes_;     // edge_stride_ per edge
  std::vector<long double> inv_;     // edge_stride_ per edge
  std::vector<double> edge_poly_;    // poly_stride_ per edge: the polynomials G_pq
  std::size_t edge_stride_ = 0, poly_stride_ = 0;
  std::vector<Edge_box> boxes_;               // construction only: the float box of every edge,
  std::vector<std::array<double, 4>> bboxes_; // the bounding box of its knots,
  std::vector<std::size_t> own_edges_;        // the edge opposite vertex m of t at 3 t + m
  std::vector<std::vector<std::uint32_t>> edge_grid_;
  std::vector<std::size_t> tri_edge_offset_;
  std::vector<Edge_box> tri_edge_boxes_; // per triangle, the edges that may reach it
  // per triangle
  std::vector<Triangle_record> records_;
  std::vector<double, Cache_aligned_allocator<double>> bezier_; // bez_stride_ per triangle
  std::vector<double> grad_; // gradients of the barycentric coordinates, 6 per triangle
  std::size_t bez_stride_ = 0;
  bool bez_valid_ = false;
};

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_DMS_FAST_EVALUATION_H
