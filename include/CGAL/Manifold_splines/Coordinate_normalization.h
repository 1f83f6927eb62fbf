// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_COORDINATE_NORMALIZATION_H
#define CGAL_MANIFOLD_SPLINES_COORDINATE_NORMALIZATION_H

/// \file Coordinate_normalization.h
/// Scale-free numerics: every pipeline entry point maps its input into the box \f$[-5,5]^3\f$
/// (an exact translation near the centre of the bounding box, division by a power of two) before
/// computing, and maps positions back afterwards, so that results do not depend on the units of the
/// input: two inputs that differ by a power-of-two factor give bit-identical normalized inputs.
/// Coordinates above `max_coordinate_magnitude` are refused up front.

#include <CGAL/Manifold_splines/Exceptions.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// The largest coordinate magnitude an input may have. Validation and the first stages square and
/// sum coordinate differences before anything is normalized: two points within this limit are at
/// most \f$2\cdot 10^{150}\f$ apart per axis, and \f$3\,(2\cdot 10^{150})^2 \approx 1.2\cdot 10^{301}\f$
/// stays below the largest double (\f$1.8\cdot 10^{308}\f$) with a margin of \f$10^7\f$ for sums over
/// many terms. Larger coordinates are refused with `Invalid_input` (`Mesh_problem::coordinate_out_of_range`
/// in a validation report).
constexpr double max_coordinate_magnitude = 1e150;

/// \ingroup PkgManifoldSplinesRef
/// The similarity \f$x \mapsto (x - c)/s\f$ that maps an input into \f$[-5,5]^3\f$: `scale` is the
/// smallest power of two not below half of the largest extent of the bounding box, and `center` the
/// centre of the box rounded to a multiple of \f$8s\f$ (0 for a box within \f$4s\f$ of the origin).
/// Both make the map exact in floating point: \f$x - c\f$ is exact because \f$c\f$ is a multiple of
/// \f$s\f$ and \f$|x - c| \le 5s\f$, the division by a power of two is exact, so normalizing never
/// rounds the input, and an input near the origin is computed on exactly as before, only scaled. Splines are affine invariant
/// (their basis is a partition of unity), so control points fitted to normalized data map back by
/// `from_unit()`; lengths and errors scale by `scale`, relative errors stay the same.
struct Coordinate_normalization
{
  std::array<double, 3> center{{0., 0., 0.}}; ///< \f$c\f$
  double scale = 1.;                          ///< \f$s\f$, a power of two

  /// \f$(p - c)/s\f$
  std::array<double, 3> to_unit(const std::array<double, 3>& p) const
  {
    return {{(p[0] - center[0]) / scale, (p[1] - center[1]) / scale, (p[2] - center[2]) / scale}};
  }
  /// \f$s\,q + c\f$
  std::array<double, 3> from_unit(const std::array<double, 3>& q) const
  {
    return {{q[0] * scale + center[0], q[1] * scale + center[1], q[2] * scale + center[2]}};
  }
  /// `true` for the identity map
  bool is_identity() const { return scale == 1. && center[0] == 0. && center[1] == 0. && center[2] == 0.; }
};

namespace internal {

template <class Point>
std::array<double, 3> coordinates_of(const Point& p)
{
  return {{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())}};
}
inline std::array<double, 3> coordinates_of(const std::array<double, 3>& p) { return p; }

// "1.2e+155" rather than std::to_string's fixed notation with 155 digits
inline std::string short_number(double x)
{
  std::ostringstream os;
  os.precision(3);
  os << x;
  return os.str();
}

} // namespace internal

/// \ingroup PkgManifoldSplinesRef
/// The message for a point beyond the coordinate limit: the vertex, its largest coordinate, the limit.
inline std::string coordinate_limit_message(std::size_t vertex, const std::array<double, 3>& p)
{
  const double m = (std::max)({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
  return "vertex " + std::to_string(vertex) + " has a coordinate of magnitude " + internal::short_number(m) +
         ", above the limit " + internal::short_number(max_coordinate_magnitude) +
         " (squared distances must stay below the largest double, 1.8e308); rescale the input";
}

/// \ingroup PkgManifoldSplinesRef
/// Throws `Invalid_input` (with `coordinate_limit_message()`, prefixed by `who`) when a point of
/// `points` has a coordinate above `max_coordinate_magnitude`.
template <class PointRange>
void require_coordinates_within_limit(const PointRange& points, const std::string& who)
{
  std::size_t i = 0;
  for(const auto& p : points) {
    const std::array<double, 3> q = internal::coordinates_of(p);
    for(double x : q)
      if(std::isfinite(x) && std::abs(x) > max_coordinate_magnitude)
        throw Invalid_input(who + ": " + coordinate_limit_message(i, q));
    ++i;
  }
}

/// \ingroup PkgManifoldSplinesRef
/// The normalization of `points` (finite coordinates only; the identity for an empty range). A range
/// of identical points gets `scale` 1.
/// \tparam PointRange a range of points with `x()`, `y()`, `z()`, or of `std::array<double, 3>`
template <class PointRange>
Coordinate_normalization coordinate_normalization(const PointRange& points)
{
  Coordinate_normalization n;
  std::array<double, 3> lo{{0., 0., 0.}}, hi{{0., 0., 0.}};
  bool any = false;
  for(const auto& p : points) {
    const std::array<double, 3> q = internal::coordinates_of(p);
    if(!(std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]))) continue;
    for(int k = 0; k < 3; ++k) {
      lo[k] = any ? (std::min)(lo[k], q[k]) : q[k];
      hi[k] = any ? (std::max)(hi[k], q[k]) : q[k];
    }
    any = true;
  }
  if(!any) return n;
  double half = 0;
  for(int k = 0; k < 3; ++k) {
    n.center[k] = 0.5 * lo[k] + 0.5 * hi[k]; // halves first: no overflow near the largest doubles
    half = (std::max)(half, 0.5 * hi[k] - 0.5 * lo[k]);
  }
  if(half > 0) {
    int e = 0;
    const double m = std::frexp(half, &e); // half = m 2^e, 0.5 <= m < 1
    n.scale = std::ldexp(1., m == 0.5 ? e - 1 : e); // a normalized input keeps the identity
  }
  // the translation is a multiple of 8s: exact, and none for a box within 4s of the origin, whose
  // normalized coordinates are then its own scaled by a power of two (bit-identical arithmetic)
  for(int k = 0; k < 3; ++k) n.center[k] = std::round(n.center[k] / (8 * n.scale)) * (8 * n.scale);
  return n;
}

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_COORDINATE_NORMALIZATION_H
