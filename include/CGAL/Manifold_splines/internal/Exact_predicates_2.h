// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_EXACT_PREDICATES_2_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_EXACT_PREDICATES_2_H

// Exact planar predicates on double coordinates. Every combinatorial decision of the planar
// spline engine (point location, half-open membership, knot-configuration validity) goes
// through these, whatever kernel the user chose: they use the filtered predicates of
// Exact_predicates_inexact_constructions_kernel, which are exact for double input.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Interval_nt.h>

#include <cmath>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

/// A planar point in double precision (the engine's internal storage).
struct Point2d
{
  double x = 0, y = 0;
};

inline Point2d operator-(const Point2d& a, const Point2d& b) { return {a.x - b.x, a.y - b.y}; }
inline double cross(const Point2d& a, const Point2d& b) { return a.x * b.y - a.y * b.x; }
/// twice the signed area of (a,b,c), inexact
inline double det3(const Point2d& a, const Point2d& b, const Point2d& c) { return cross(b - a, c - a); }

/// exact orientation of (a,b,c) by the filtered predicate of Epick (no static filter)
inline int orientation_epick(const Point2d& a, const Point2d& b, const Point2d& c)
{
  typedef CGAL::Exact_predicates_inexact_constructions_kernel Epick;
  static const Epick::Orientation_2 orient = Epick().orientation_2_object();
  return static_cast<int>(orient(Epick::Point_2(a.x, a.y), Epick::Point_2(b.x, b.y), Epick::Point_2(c.x, c.y)));
}

/// Exact orientation of (a,b,c): +1 ccw, -1 cw, 0 collinear.
/// A semi-static floating-point filter (Shewchuk's first-stage error bound for orient2d) decides
/// almost every case without changing the rounding mode; the rest goes to Epick's exact predicate.
inline int orientation(const Point2d& a, const Point2d& b, const Point2d& c)
{
  const double l = (a.x - c.x) * (b.y - c.y);
  const double r = (a.y - c.y) * (b.x - c.x);
  const double det = l - r;
  // 3.3306690738754716e-16 = (3 + 16 eps) eps with eps = 2^-53 (ccwerrboundA)
  const double bound = 3.3306690738754716e-16 * (std::abs(l) + std::abs(r));
  if(det > bound) return 1;
  if(-det > bound) return -1;
  return orientation_epick(a, b, c);
}

/// The fixed generic direction of the half-open rule: a point on an edge belongs to the side into
/// which it moves along this direction. The same direction is used everywhere, so half-open
/// triangles of any triangulation partition the plane.
inline Point2d half_open_direction() { return {0.7548776662466927, 0.5698402909980532}; }
/// second direction, only used when an edge is exactly parallel to the first one
inline Point2d half_open_direction_2() { return {-0.3090169943749474, 0.9510565162951535}; }

/// exact sign of cross(q - p, d)
inline int sign_cross_direction(const Point2d& p, const Point2d& q, const Point2d& d)
{
  typedef CGAL::Interval_nt<false> I;
  {
    CGAL::Protect_FPU_rounding<true> guard;
    const I v = (I(q.x) - I(p.x)) * I(d.y) - (I(q.y) - I(p.y)) * I(d.x);
    if(v.inf() > 0) return 1;
    if(v.sup() < 0) return -1;
  }
  typedef CGAL::Exact_rational Q;
  const Q v = (Q(q.x) - Q(p.x)) * Q(d.y) - (Q(q.y) - Q(p.y)) * Q(d.x);
  return CGAL::sign(v);
}

/// Does `x` belong to the half-open triangle [a,b,c) (exact)? (a,b,c) must be ccw (orientation > 0).
/// `x` belongs iff x + eps*d lies in the open triangle for all small eps > 0.
inline bool in_half_open_triangle(const Point2d& x, const Point2d& a, const Point2d& b, const Point2d& c)
{
  const Point2d* v[3] = {&a, &b, &c};
  for(int m = 0; m < 3; ++m) {
    const Point2d& p = *v[m];
    const Point2d& q = *v[(m + 1) % 3];
    const int o = orientation(p, q, x);
    if(o < 0) return false;
    if(o == 0) {
      // on the line pq: x belongs iff the direction points to the left of pq
      int s = sign_cross_direction(p, q, half_open_direction());
      if(s == 0) s = sign_cross_direction(p, q, half_open_direction_2());
      if(s <= 0) return false;
    }
  }
  return true;
}

inline bool is_finite(const Point2d& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif
