// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_SIMPLEX_SPLINE_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_SIMPLEX_SPLINE_H

// Bivariate simplex splines M(x | S) by the memoised Micchelli recurrence (the user manual E1).
//
// The knots of one DMS triangle (its three clouds, 3(n+1) knots) are numbered
// `cloud * (n+1) + r`; a knot subset is a bit mask. Values are memoised per evaluation point in a
// small open-addressing table keyed by mask, so the ~n^3 distinct subsets a triangle needs are
// computed once. The recurrence uses the "one knot per cloud" choice of W, which keeps W
// well shaped; barycentric coordinates are computed in a local frame (knots relative to the triangle
// centroid) so translations do not cost digits, while half-open membership in the base case is
// decided exactly on the global coordinates.

#include <CGAL/Manifold_splines/internal/Exact_predicates_2.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

/// value and derivatives of a simplex spline at one point
struct Simplex_jet
{
  double v = 0, dx = 0, dy = 0, dxx = 0, dxy = 0, dyy = 0;
};

/// Evaluates simplex splines over subsets of a fixed knot array of at most 32 knots.
class Simplex_spline_evaluator
{
public:
  /// `global` are the knot coordinates used for exact decisions, `local` the same knots in the
  /// local frame used for arithmetic; `knots_per_cloud` = n+1 (clouds are consecutive blocks).
  void reset(const Point2d* global, const Point2d* local, int number_of_knots, int knots_per_cloud,
             const Point2d& x_global, const Point2d& x_local, int order)
  {
    global_ = global;
    local_ = local;
    nk_ = number_of_knots;
    kpc_ = knots_per_cloud;
    xg_ = x_global;
    xl_ = x_local;
    order_ = order;
    count_ = 0;
    // knots strictly left/right/below/above x: a subset lying entirely on one side has x outside
    // its bounding box, hence outside its support (four bit tests instead of a loop per subset)
    left_ = right_ = below_ = above_ = 0;
    for(int k = 0; k < nk_; ++k) {
      if(global_[k].x < xg_.x) left_ |= 1u << k;
      if(global_[k].x > xg_.x) right_ |= 1u << k;
      if(global_[k].y < xg_.y) below_ |= 1u << k;
      if(global_[k].y > xg_.y) above_ |= 1u << k;
    }
    if(++stamp_ == 0) { // wrapped: clear the table once every 2^32 evaluations
      for(Entry& e : table_) e.stamp = 0;
      for(Value_entry& e : values_) e.stamp = 0;
      stamp_ = 1;
    }
  }

  /// M(x | S) and its derivatives up to `order` (0, 1 or 2)
  Simplex_jet evaluate(std::uint32_t mask)
  {
    if(order_ == 0) {
      Simplex_jet j;
      j.v = double(value<long double>(mask));
      return j;
    }
    return eval(mask, order_);
  }

  /// number of distinct subsets evaluated since the last reset (for cost measurements)
  int evaluations() const { return count_; }

private:
  struct Entry
  {
    std::uint32_t mask = 0;
    std::uint32_t stamp = 0;
    int order = -1;
    Simplex_jet jet;
  };
  // value-only memo (the hot path of evaluation): 16-byte entries keep the table in L1
  struct Value_entry
  {
    std::uint32_t mask = 0;
    std::uint32_t stamp = 0;
    long double v = 0;
  };
  static constexpr int table_bits = 10;
  static constexpr std::uint32_t table_size = 1u << table_bits;

  Entry& slot(std::uint32_t mask)
  {
    std::uint32_t h = (mask * 2654435761u) >> (32 - table_bits);
    for(;;) {
      Entry& e = table_[h];
      if(e.stamp != stamp_ || e.mask == mask) return e;
      h = (h + 1) & (table_size - 1);
    }
  }

  // W, one knot per cloud: the highest-index knot of every cloud present. With three clouds these
  // three form a well-shaped triangle (for the sets V^I_beta it is the beta-triangle itself).
  // Otherwise the top knots are completed by the remaining knot of largest |det|: a thin W (two
  // close knots of one cloud and a far one, nearly aligned) amplifies round-off by its aspect ratio
  // at every level. Ratios of determinants are affine invariant, so this choice (unlike a shape
  // measure) is the same after any affine map of the knots.
  bool choose_W(std::uint32_t mask, int W[3])
  {
    const int nc = (nk_ + kpc_ - 1) / kpc_;
    const std::uint32_t cloud_bits = (1u << kpc_) - 1u;
    int tops[3];
    int present = 0;
    for(int c = 0; c < nc; ++c) {
      const std::uint32_t bits = (mask >> (c * kpc_)) & cloud_bits;
      if(bits) tops[present++] = c * kpc_ + 31 - __builtin_clz(bits);
    }
    if(present == 3) {
      W[0] = tops[0];
      W[1] = tops[1];
      W[2] = tops[2];
      // the clouds are in generic position (validated), so this W is a proper triangle
      if(det3(local_[W[0]], local_[W[1]], local_[W[2]]) != 0) return true;
    }
    double best_det = 0;
    auto consider = [&](int a, int b, int c) {
      const double d = std::abs(det3(local_[a], local_[b], local_[c]));
      if(d > best_det) { best_det = d; W[0] = a; W[1] = b; W[2] = c; }
    };
    if(present == 2) {
      const std::uint32_t rest = mask & ~((1u << tops[0]) | (1u << tops[1]));
      for(std::uint32_t bits = rest; bits; bits &= bits - 1) consider(tops[0], tops[1], __builtin_ctz(bits));
    } else {
      int ids[32], m = 0;
      for(std::uint32_t bits = mask; bits; bits &= bits - 1) ids[m++] = __builtin_ctz(bits);
      for(int a = 0; a < m; ++a)
        for(int b = a + 1; b < m; ++b)
          for(int c = b + 1; c < m; ++c) consider(ids[a], ids[b], ids[c]);
    }
    if(best_det > 0 && orientation(global_[W[0]], global_[W[1]], global_[W[2]]) != 0) return true;
    // no triple that is non-degenerate in floating point: any exactly non-degenerate one is correct
    int ids[32], m = 0;
    for(std::uint32_t bits = mask; bits; bits &= bits - 1) ids[m++] = __builtin_ctz(bits);
    for(int a = 0; a < m; ++a)
      for(int b = a + 1; b < m; ++b)
        for(int c = b + 1; c < m; ++c)
          if(orientation(global_[ids[a]], global_[ids[b]], global_[ids[c]]) != 0) {
            W[0] = ids[a]; W[1] = ids[b]; W[2] = ids[c];
            return true;
          }
    return false; // all knots collinear: a line measure, zero off that line
  }

  // bounding-box rejection and base case shared by both recursions; returns true when `out` is final
  bool leaf_or_outside(std::uint32_t mask, long double& out)
  {
    out = 0;
    // the support is conv(S): strictly outside its bounding box the value is zero
    if((mask & ~left_) == 0 || (mask & ~right_) == 0 || (mask & ~below_) == 0 || (mask & ~above_) == 0) return true;
    // exactly three knots? (clear the two lowest bits; one bit must remain)
    const std::uint32_t r2 = mask & (mask - 1) & ((mask & (mask - 1)) - 1);
    if(r2 == 0 || (r2 & (r2 - 1)) != 0) return false;
    int ids[3];
    std::uint32_t bits = mask;
    for(int i = 0; i < 3; ++i, bits &= bits - 1) ids[i] = __builtin_ctz(bits);
    const Point2d &a = global_[ids[0]], &b = global_[ids[1]], &c = global_[ids[2]];
    const int o = orientation(a, b, c);
    if(o != 0) {
      const bool in = (o > 0) ? in_half_open_triangle(xg_, a, b, c) : in_half_open_triangle(xg_, a, c, b);
      if(in) out = 1 / std::abs(det3_extended(local_[ids[0]], local_[ids[1]], local_[ids[2]]));
    }
    return true;
  }

  // A knot triangle may be thin (a knot close to the line through two others: exact orientation
  // nonzero, yet |det| ~1e-6 of its edge products), and then a tiny barycentric coordinate times
  // its huge 1/|det| carries the whole value of the parent. In double its |det| is only good to
  // eps / sin(largest angle) (7e-12 relative measured); in extended precision the differences of
  // the double coordinates are exact and only the two products round.
  static long double det3_extended(const Point2d& a, const Point2d& b, const Point2d& c)
  {
    const long double ux = (long double)(b.x) - a.x, uy = (long double)(b.y) - a.y;
    const long double vx = (long double)(c.x) - a.x, vy = (long double)(c.y) - a.y;
    return ux * vy - uy * vx;
  }

  // The value recursion runs in extended precision (x87 long double on x86-64: 64-bit mantissa):
  // sets with knots of only one or two clouds have thin W triangles whose barycentric coordinates
  // reach ~edge/cloud radius; in double precision degree 4 loses ~1e-12 (affine-map drift 1.4e-12
  // vs 1.3e-14 extended) and cubic manifold splines on real charts miss partition of unity at 1e-12.
  // Double would be ~15 % faster on the full path.
  template <class Real>
  Real value(std::uint32_t mask)
  {
    std::uint32_t h = (mask * 2654435761u) >> (32 - table_bits);
    for(;; h = (h + 1) & (table_size - 1)) {
      const Value_entry& e = values_[h];
      if(e.stamp != stamp_) break;
      if(e.mask == mask) return e.v;
    }
    ++count_;
    long double leaf;
    Real r = 0;
    if(leaf_or_outside(mask, leaf))
      r = leaf;
    else {
      int W[3];
      if(choose_W(mask, W)) {
        const Point2d& w0 = local_[W[0]];
        const Real e1x = Real(local_[W[1]].x) - w0.x, e1y = Real(local_[W[1]].y) - w0.y;
        const Real e2x = Real(local_[W[2]].x) - w0.x, e2y = Real(local_[W[2]].y) - w0.y;
        const Real xrx = Real(xl_.x) - w0.x, xry = Real(xl_.y) - w0.y;
        const Real det = e1x * e2y - e1y * e2x;
        const Real l1 = (xrx * e2y - xry * e2x) / det, l2 = (e1x * xry - e1y * xrx) / det;
        const Real l0 = 1 - l1 - l2;
        r = l0 * value<Real>(mask & ~(1u << W[0])) + l1 * value<Real>(mask & ~(1u << W[1])) +
            l2 * value<Real>(mask & ~(1u << W[2]));
      }
    }
    // insert after the recursion (which may have filled the slot found before)
    for(;; h = (h + 1) & (table_size - 1)) {
      Value_entry& e = values_[h];
      if(e.stamp != stamp_) { e.stamp = stamp_; e.mask = mask; e.v = r; break; }
    }
    return r;
  }


  // The jet recursion takes every value, its own and its children's, from the extended-precision
  // value recursion: computing them in double here lost up to ~1e-9 (planar-demo, linear precision)
  // at points on a triangle edge, where a child over a thin knot triangle (a knot close to the edge
  // line) is ~1e9 and cancels against a well-shaped sibling. First derivatives combine those
  // values in extended precision as well; second derivatives combine the children's double jets.
  const Simplex_jet& eval(std::uint32_t mask, int order)
  {
    Entry& e = slot(mask);
    if(e.stamp == stamp_ && e.mask == mask && e.order >= order) return e.jet;
    Simplex_jet r;
    ++count_;
    long double leaf;
    if(leaf_or_outside(mask, leaf))
      r.v = double(leaf);
    else {
      r.v = double(value<long double>(mask));
      int W[3];
      {
        if(choose_W(mask, W)) {
          const Point2d& w0 = local_[W[0]];
          const Point2d e1 = local_[W[1]] - w0, e2 = local_[W[2]] - w0;
          const double det = cross(e1, e2);
          // barycentric coordinates of the unit vectors (they sum to zero)
          double mx[3], my[3];
          mx[1] = e2.y / det; mx[2] = -e1.y / det; mx[0] = -mx[1] - mx[2];
          my[1] = -e2.x / det; my[2] = e1.x / det; my[0] = -my[1] - my[2];
          const double deg = double(__builtin_popcount(mask) - 3);
          long double dx = 0, dy = 0;
          for(int j = 0; j < 3; ++j) {
            const std::uint32_t child = mask & ~(1u << W[j]);
            const long double cv = value<long double>(child);
            dx += deg * mx[j] * cv;
            dy += deg * my[j] * cv;
            if(order >= 2) {
              const Simplex_jet c = eval(child, 1); // copy: the table may be reused
              r.dxx += deg * mx[j] * c.dx;
              r.dxy += deg * mx[j] * c.dy;
              r.dyy += deg * my[j] * c.dy;
            }
          }
          r.dx = double(dx);
          r.dy = double(dy);
        }
      }
    }
    Entry& f = slot(mask); // re-find: recursion does not move entries, but be explicit
    f.mask = mask;
    f.stamp = stamp_;
    f.order = order;
    f.jet = r;
    return f.jet;
  }

  const Point2d* global_ = nullptr;
  const Point2d* local_ = nullptr;
  int nk_ = 0, kpc_ = 1, order_ = 0;
  Point2d xg_, xl_;
  std::uint32_t stamp_ = 0;
  std::uint32_t left_ = 0, right_ = 0, below_ = 0, above_ = 0;
  int count_ = 0;
  std::array<Entry, table_size> table_{};
  std::array<Value_entry, table_size> values_{};
};

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif
