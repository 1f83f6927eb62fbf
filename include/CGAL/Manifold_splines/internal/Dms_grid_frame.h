// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_DMS_GRID_FRAME_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_DMS_GRID_FRAME_H

/// \file Dms_grid_frame.h
/// The uniform grid of `Triangular_bspline_2` over its knots, shared by the point location of the
/// spline and the edge grid of its evaluation fast path.

#include <CGAL/Manifold_splines/internal/Exact_predicates_2.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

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

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_DMS_GRID_FRAME_H
