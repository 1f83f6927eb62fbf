// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_DMS_BAND_EDGES_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_DMS_BAND_EDGES_H

/// \file Dms_band_edges.h
/// The edges of the triangulation as the evaluation fast path of `Triangular_bspline_2` needs them
/// for the band terms (see Dms_fast_evaluation.h): per edge, the DAG of the simplex splines
/// M(x | E_pq) over its two knot clouds and the sliver that contains their support; per triangle,
/// the slivers that may reach it. Evaluation of an edge's DAG is here too; the terms that
/// combine it with the B-patches are in Dms_fast_evaluation.h.

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/internal/Dms_grid_frame.h>
#include <CGAL/Manifold_splines/internal/Exact_predicates_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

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

/// the buffers of one edge DAG's evaluation, per thread and reused between points
struct Dms_edge_scratch
{
  std::vector<long double> v;   // values of the edge DAG nodes
  std::vector<long double> zeros; // as many 0.0L, copied over v per edge
  std::vector<double> d;        // their derivatives, 5 per node
  std::vector<std::uint64_t> alive;
};

/// The edges of the triangulation with their DAGs and slivers (see the file comment). `build()`
/// takes the geometry of the spline; the arrays are laid out so that one edge's data is fetched
/// in few cache lines (`prefetch()`).
class Dms_band_edges
{
public:
  typedef std::array<std::size_t, 3> Triangle;
  static constexpr int max_degree = 5;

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

  /// the edges of `tris` for degree n; returns the edge opposite vertex m of triangle t at 3 t + m
  std::vector<std::size_t> build(int n, const std::vector<Point2d>& verts, const std::vector<Triangle>& tris,
                                 const std::vector<std::vector<Point2d>>& clouds, const Dms_grid_frame& grid)
  {
    n_ = n;
    grid_ = grid;
    std::vector<std::size_t> own_edges;
    build_band_edges(verts, tris, clouds, own_edges);
    build_edge_grid();
    build_triangle_edge_lists(verts, tris);
    boxes_ = {}; // needed only above
    bboxes_ = {};
    return own_edges;
  }

  std::size_t size() const { return edges_.size(); }
  const Band_edge& edge(std::size_t e) const { return edges_[e]; }
  /// the largest number of DAG nodes of an edge (the size of the scratch buffers)
  std::size_t stride() const { return edge_stride_; }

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
  void prefetch(std::size_t e) const
  {
    const std::size_t K2n = std::size_t(K2());
    const char* head = reinterpret_cast<const char*>(&edges_[e]);
    prefetch_range(head, std::size_t(reinterpret_cast<const char*>(edges_[e].knots + 2 * K2n) - head));
    prefetch_range(edges_[e].roots, roots_per_edge());
    prefetch_range(&nodes_[e * edge_stride_], edge_stride_);
  }
  // the edge boxes of t
  void prefetch_boxes(std::size_t t) const
  {
    prefetch_range(&tri_edge_boxes_[tri_edge_offset_[t]], tri_edge_offset_[t + 1] - tri_edge_offset_[t]);
  }
  /// the boxes of the edges that may reach triangle t, as [first, last)
  const Edge_box* boxes_begin(std::size_t t) const { return tri_edge_boxes_.data() + tri_edge_offset_[t]; }
  const Edge_box* boxes_end(std::size_t t) const { return tri_edge_boxes_.data() + tri_edge_offset_[t + 1]; }
  /// the edges that may reach a point x outside every triangle; null outside the grid
  const std::vector<std::uint32_t>* edges_at(const Point2d& x) const
  {
    return grid_.contains(x) ? &edge_grid_[grid_.cell(x)] : nullptr;
  }

  // The double sliver test of an edge (x in the frame of the edge), then M(x | S) with derivatives up
  // to `order` for every node of its DAG, into S.v / S.d; false when x is outside (all zero).
  bool edge_splines(const Edge_view& ev, const Point2d& xg, int order, Dms_edge_scratch& S) const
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

private:
  int K2() const { return 2 * (n_ + 1); }
  std::size_t roots_per_edge() const { return std::size_t(n_ + 1) * std::size_t(n_ + 1); }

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
                        const std::vector<std::vector<Point2d>>& clouds, std::vector<std::size_t>& own_edges)
  {
    collect_edges(tris, own_edges);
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

  int n_ = 0;
  Dms_grid_frame grid_;
  // per edge (typed arrays, fixed strides; see Edge_view)
  std::vector<Band_edge> edges_;
  std::vector<Edge_node> nodes_;     // edge_stride_ per edge
  std::vector<long double> inv_;     // edge_stride_ per edge
  std::size_t edge_stride_ = 0;
  std::vector<Edge_box> boxes_;               // construction only: the float box of every edge,
  std::vector<std::array<double, 4>> bboxes_; // and the bounding box of its knots
  std::vector<std::vector<std::uint32_t>> edge_grid_;
  std::vector<std::size_t> tri_edge_offset_;
  std::vector<Edge_box> tri_edge_boxes_; // per triangle, the edges that may reach it
};

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_DMS_BAND_EDGES_H
