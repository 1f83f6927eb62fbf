// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_DMS_FAST_EVALUATION_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_DMS_FAST_EVALUATION_H

/// \file Dms_fast_evaluation.h
/// The evaluation fast path of `Triangular_bspline_2::evaluate()`: the Bezier form of the B-patches
/// on the inner regions, and outside them the full recurrence split into the B-patch plus per-edge
/// terms over the two knot clouds of the edge. Kept apart from Triangular_bspline_2.h because it is
/// an optimisation with its own precomputed data; the spline class only forwards to it. The edges
/// with their simplex spline DAGs and slivers are in Dms_band_edges.h.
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

#include <CGAL/Manifold_splines/internal/Dms_band_edges.h>
#include <CGAL/Manifold_splines/internal/Dms_grid_frame.h>
#include <CGAL/Manifold_splines/internal/Dms_triangle_set.h>
#include <CGAL/Manifold_splines/internal/Exact_predicates_2.h>
#include <CGAL/Manifold_splines/internal/Multi_indices.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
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

/// The fast path of `Triangular_bspline_2::evaluate()` (see the file comment). `build()` takes the
/// geometry, `set_control_points()` the Bezier form and the edge polynomials; without them
/// (`invalidate()`) the same split runs on the B-patch recurrence. `Jet` is the spline's jet type.
template <int Dimension, class Jet>
class Dms_fast_evaluation
{
public:
  typedef Eigen::Matrix<double, Dimension, 1> Value;
  typedef std::array<std::size_t, 3> Triangle;
  static constexpr int max_degree = Dms_band_edges::max_degree;

  void build(const Dms_triangle_set& dms, const std::vector<Point2d>& verts, const std::vector<Triangle>& tris,
             const std::vector<std::vector<Point2d>>& clouds, const Dms_grid_frame& grid)
  {
    n_ = dms.layout().n;
    nb_ = dms.layout().nb;
    build_records(dms, verts, tris, band_.build(n_, verts, tris, clouds, grid));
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
  typedef Dms_band_edges::Band_edge Band_edge;
  typedef Dms_band_edges::Edge_view Edge_view;
  typedef Dms_band_edges::Edge_box Edge_box;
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
  struct Scratch : Dms_edge_scratch // per thread, reused between points
  {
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
  std::size_t levels_size() const { return std::size_t(n_ + 1) * std::size_t(n_ + 2) * std::size_t(n_ + 3) / 6; }
  static std::size_t level_start(int s) { return std::size_t(s) * std::size_t(s + 1) * std::size_t(s + 2) / 6; }
  static std::size_t monomials(int d) { return std::size_t(d + 1) * std::size_t(d + 2) / 2; }

  // the data of edge e for the band terms: its DAG and, with the Bezier form, its polynomials
  void prefetch_edge(std::size_t e) const
  {
    band_.prefetch(e);
    if(bez_valid_) prefetch_range(&edge_poly_[e * poly_stride_], poly_stride_);
  }
  // the own edges of t (most band points lie near one of them) and the edge boxes of t
  void prefetch_band_data(std::size_t t) const
  {
    if(bez_valid_)
      for(int m = 0; m < 3; ++m) prefetch_edge(records_[t].own_edge[m]);
    band_.prefetch_boxes(t);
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

  // own_edges[3 t + m]: the edge opposite vertex m of t
  void build_records(const Dms_triangle_set& dms, const std::vector<Point2d>& verts, const std::vector<Triangle>& tris,
                     const std::vector<std::size_t>& own_edges)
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
        R.own_edge[m] = std::uint32_t(own_edges[3 * t + m]);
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
    edge_poly_.assign(band_.size() * poly_stride_, 0.0);
    std::vector<std::vector<Poly>> level(n_ + 1);
    for(std::size_t e = 0; e < band_.size(); ++e) {
      const Band_edge& E = band_.edge(e);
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
    const Edge_view ev = band_.edge_view(e);
    if(!band_.edge_splines(ev, x, order, S)) return;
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
    for(const Edge_box* box = band_.boxes_begin(t); box != band_.boxes_end(t); ++box) {
      const Edge_box& b = *box;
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
    const std::size_t stride = band_.stride();
    if(S.v.size() < stride) {
      S.v.resize(stride);
      S.zeros.assign(stride, 0.0L);
      S.d.resize(5 * stride);
      S.alive.resize((stride + 63) / 64);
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
      const std::vector<std::uint32_t>* near = band_.edges_at(x);
      if(!near) return out;
      for(std::uint32_t e : *near) add_edge(dms, cps, e, x, order, S, out);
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
  // per edge
  Dms_band_edges band_;
  std::vector<double> edge_poly_; // poly_stride_ per edge: the polynomials G_pq
  std::size_t poly_stride_ = 0;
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
