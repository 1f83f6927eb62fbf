// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_CONVEX_CLIPPING_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_CONVEX_CLIPPING_H

// Intersection of open half-planes as a convex polygon, with any number type.
//
// The polygon is kept as its cyclic list of supporting lines, each line built from two input
// points; a vertex is always the intersection of two *input* lines. With CGAL::Exact_rational this
// keeps the bit length of every vertex bounded (clipping vertex-by-segment would double it at every
// step), so exact emptiness tests of knot inner regions stay cheap.

#include <CGAL/Manifold_splines/internal/Exact_predicates_2.h>

#include <cmath>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

/// the open half-plane a x + b y + c > 0 (left of the directed line p -> q)
template <class NT>
struct Half_plane
{
  NT a, b, c;
  Half_plane() = default;
  Half_plane(const Point2d& p, const Point2d& q)
    : a(NT(p.y) - NT(q.y)), b(NT(q.x) - NT(p.x)), c(NT(p.x) * NT(q.y) - NT(p.y) * NT(q.x))
  {}
  template <class P>
  NT operator()(const P& x) const { return a * x.x + b * x.y + c; }
};

template <class NT>
struct Point_nt
{
  NT x, y;
};

/// Convex polygon = intersection of open half-planes.
template <class NT>
class Convex_polygon
{
public:
  /// the open triangle (p0,p1,p2), which must be ccw. With a floating-point `NT`, vertices within
  /// `tolerance` (a distance) of a clipping line count as inside, so that clipping by a line that
  /// coincides with an edge up to rounding neither empties the polygon nor creates parallel
  /// neighbours; with an exact `NT` use 0 (on the line = outside, the region being open).
  Convex_polygon(const Point2d& p0, const Point2d& p1, const Point2d& p2, double tolerance = 0)
    : lines_{Half_plane<NT>(p0, p1), Half_plane<NT>(p1, p2), Half_plane<NT>(p2, p0)}, tolerance_(tolerance)
  {}

  /// the polygon bounded by `lines` (ccw cyclic order, as returned by `lines()` of another polygon)
  explicit Convex_polygon(std::vector<Half_plane<NT>> lines, double tolerance = 0)
    : lines_(std::move(lines)), tolerance_(tolerance)
  {
    if(lines_.size() < 3) lines_.clear();
  }

  bool empty() const { return lines_.size() < 3; }
  const std::vector<Half_plane<NT>>& lines() const { return lines_; }

  /// vertex i: intersection of lines i-1 and i; `ok` is false when they are parallel
  Point_nt<NT> vertex(std::size_t i, bool& ok) const
  {
    const Half_plane<NT>& l1 = lines_[(i + lines_.size() - 1) % lines_.size()];
    const Half_plane<NT>& l2 = lines_[i];
    const NT d = l1.a * l2.b - l2.a * l1.b;
    ok = !(d == NT(0));
    if(!ok) return {NT(0), NT(0)};
    return {(l1.b * l2.c - l2.b * l1.c) / d, (l2.a * l1.c - l1.a * l2.c) / d};
  }

  std::vector<Point_nt<NT>> vertices() const
  {
    std::vector<Point_nt<NT>> v;
    bool ok = true;
    for(std::size_t i = 0; i < lines_.size(); ++i) v.push_back(vertex(i, ok));
    return v;
  }

  /// keeps the part strictly inside h; an edge whose both ends are outside is dropped
  void clip(const Half_plane<NT>& h)
  {
    if(empty()) return;
    const std::size_t n = lines_.size();
    std::vector<bool> inside(n);
    bool any_in = false, any_out = false;
    for(std::size_t i = 0; i < n; ++i) {
      bool ok;
      const Point_nt<NT> v = vertex(i, ok);
      if(!ok) { lines_.clear(); return; } // degenerate (parallel consecutive lines): treat as empty
      inside[i] = is_inside(h, v);
      (inside[i] ? any_in : any_out) = true;
    }
    if(!any_out) return;
    if(!any_in) { lines_.clear(); return; }
    // edge i runs from vertex i to vertex i+1 along line i
    std::vector<Half_plane<NT>> out;
    for(std::size_t i = 0; i < n; ++i) {
      const bool a = inside[i], b = inside[(i + 1) % n];
      if(a || b) out.push_back(lines_[i]);
      if(a && !b) out.push_back(h);
    }
    lines_.swap(out);
    if(lines_.size() < 3) lines_.clear();
  }

  /// centroid of the vertices (strictly interior when the polygon has positive area)
  Point_nt<NT> vertex_centroid() const
  {
    NT sx(0), sy(0);
    bool ok;
    for(std::size_t i = 0; i < lines_.size(); ++i) {
      const Point_nt<NT> v = vertex(i, ok);
      sx = sx + v.x;
      sy = sy + v.y;
    }
    const NT n(static_cast<int>(lines_.size()));
    return {sx / n, sy / n};
  }

private:
  bool is_inside(const Half_plane<NT>& h, const Point_nt<NT>& v) const
  {
    if constexpr(std::is_floating_point<NT>::value)
      return h(v) > -tolerance_ * std::sqrt(h.a * h.a + h.b * h.b);
    else
      return h(v) > NT(0);
  }

  std::vector<Half_plane<NT>> lines_;
  double tolerance_ = 0;
};

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif
