// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_AFFINE_ATLAS_TRAITS_H
#define CGAL_MANIFOLD_SPLINES_AFFINE_ATLAS_TRAITS_H

/// \file Affine_atlas_traits.h
/// The transition groups of affine atlases (see the user manual): translations
/// `x ↦ x + t` (atlases given by a holomorphic 1-form) and translations composed with quarter
/// turns `x ↦ R^q x + t` (polycube atlases). Both are models of the concept `AffineAtlasTraits`.
/// Chart coordinates are doubles; the orientation predicate is exact on them whatever kernel
/// the mesh uses (filtered predicates of `Exact_predicates_inexact_constructions_kernel`).

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/enum.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <type_traits>
#include <utility>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

using Atlas_point = std::array<double, 2>;

/// exact orientation of three double points (Epick's filtered predicate)
inline CGAL::Orientation atlas_orientation(const Atlas_point& p, const Atlas_point& q, const Atlas_point& r)
{
  typedef CGAL::Exact_predicates_inexact_constructions_kernel Epick;
  static const Epick::Orientation_2 orient = Epick().orientation_2_object();
  return orient(Epick::Point_2(p[0], p[1]), Epick::Point_2(q[0], q[1]), Epick::Point_2(r[0], r[1]));
}

/// `R^q x`, `R` the counterclockwise rotation by 90° (exact on doubles: only swaps and negations)
inline Atlas_point quarter_turn(int q, const Atlas_point& x)
{
  switch(((q % 4) + 4) % 4)
  {
    case 0: return x;
    case 1: return {-x[1], x[0]};
    case 2: return {-x[0], -x[1]};
    default: return {x[1], -x[0]};
  }
}

/// the scale against which a relative tolerance on point pairs is measured: the largest
/// coordinate magnitude among the pairs, at least the smallest normal double
template <class InputIterator>
double pair_scale(InputIterator first, InputIterator beyond)
{
  double s = 0;
  for(; first != beyond; ++first)
    for(int k = 0; k < 2; ++k)
      s = (std::max)({s, std::abs(first->first[k]), std::abs(first->second[k])});
  return (std::max)(s, 1e-300);
}

// Whether every transition of `Traits` is a translation: its optional `Translations_only` type
// (the AffineAtlasTraits concept). Knot offsets are then the same in every chart, so a triangle can
// be developed directly in any chart that contains its vertices.
template <class Traits, class = void>
struct Is_translation_traits : std::false_type
{};
template <class Traits>
struct Is_translation_traits<Traits, std::void_t<typename Traits::Translations_only>>
    : std::bool_constant<Traits::Translations_only::value>
{};

} // namespace internal
} // namespace Manifold_splines

/// \ingroup PkgManifoldSplinesConcepts
/// The translation group: transitions `x ↦ x + t`. This is the transition group of an affine
/// atlas made by integrating a holomorphic 1-form (`d φ_a = d φ_b = ω`, the user manual).
///
/// \tparam K a CGAL kernel; it is only used to name the kernel of the input mesh (`Kernel`). Chart
///         coordinates are always `double` (they are developed values of a double-valued form) and
///         the orientation predicate is exact on them through
///         `Exact_predicates_inexact_constructions_kernel`, independently of `K`.
///
/// \cgalModels `AffineAtlasTraits`
template <class K = CGAL::Exact_predicates_inexact_constructions_kernel>
class Affine_atlas_traits
{
public:
  /// the kernel of the input mesh
  typedef K Kernel;
  /// number type of chart coordinates
  typedef double FT;
  /// a point of a chart
  typedef std::array<double, 2> Point_2;
  /// every transition is a translation (`Triangular_bspline_3` evaluates a triangle in any chart
  /// that contains its vertices)
  typedef std::true_type Translations_only;
  /// a translation `x ↦ x + t`
  struct Transition
  {
    Point_2 t{{0., 0.}}; ///< translation vector
  };

  /// `(x, y) ↦ Point_2`
  struct Construct_point_2
  {
    /// the point `(x, y)`
    Point_2 operator()(FT x, FT y) const { return {x, y}; }
  };
  /// `Point_2 ↦ (x, y)`
  struct Compute_coordinates_2
  {
    /// the coordinates `(x, y)` of `p`
    std::array<FT, 2> operator()(const Point_2& p) const { return p; }
  };
  /// `T(p)`
  struct Apply_transition_2
  {
    /// the image `T(p)` of `p`
    Point_2 operator()(const Transition& T, const Point_2& p) const { return {p[0] + T.t[0], p[1] + T.t[1]}; }
  };
  /// `a ∘ b` (first `b`, then `a`)
  struct Compose_transitions_2
  {
    /// the transition `a ∘ b`
    Transition operator()(const Transition& a, const Transition& b) const
    { return Transition{{a.t[0] + b.t[0], a.t[1] + b.t[1]}}; }
  };
  /// `T⁻¹`
  struct Inverse_transition_2
  {
    /// the inverse of `T`
    Transition operator()(const Transition& T) const { return Transition{{-T.t[0], -T.t[1]}}; }
  };
  /// the identity transition
  struct Identity_transition_2
  {
    /// the identity
    Transition operator()() const { return Transition(); }
  };
  /// `max_i |T(p_i) − q_i|` over pairs `(p_i, q_i)`
  struct Transition_residual_2
  {
    /// the largest distance `|T(p_i) − q_i|` over the pairs of `[first, beyond)` (value type
    /// `std::pair<Point_2, Point_2>`); 0 for no pairs
    template <class InputIterator>
    FT operator()(const Transition& T, InputIterator first, InputIterator beyond) const
    {
      FT r = 0;
      for(; first != beyond; ++first)
        r = (std::max)(r, std::hypot(first->first[0] + T.t[0] - first->second[0],
                                     first->first[1] + T.t[1] - first->second[1]));
      return r;
    }
  };
  /// The translation `T` with `T(p_i) = q_i` for all pairs `(p_i, q_i)` (value type
  /// `std::pair<Point_2, Point_2>`), or nothing when the pairs are empty or no translation maps
  /// every `p_i` to `q_i` within `relative_tolerance` times the largest coordinate magnitude.
  /// One pair suffices; with several, `t` is their mean displacement.
  struct Compute_transition_2
  {
    /// the transition fitted to the pairs of `[first, beyond)`, or nothing (see above)
    template <class InputIterator>
    std::optional<Transition> operator()(InputIterator first, InputIterator beyond, FT relative_tolerance) const
    {
      if(first == beyond) return std::nullopt;
      Transition T;
      std::size_t n = 0;
      for(InputIterator it = first; it != beyond; ++it, ++n)
      {
        T.t[0] += it->second[0] - it->first[0];
        T.t[1] += it->second[1] - it->first[1];
      }
      T.t[0] /= double(n);
      T.t[1] /= double(n);
      if(Transition_residual_2()(T, first, beyond) > relative_tolerance * Manifold_splines::internal::pair_scale(first, beyond))
        return std::nullopt;
      return T;
    }
  };
  /// exact orientation of three chart points
  struct Orientation_2
  {
    /// `CGAL::LEFT_TURN`, `CGAL::RIGHT_TURN` or `CGAL::COLLINEAR` for `p, q, r`, exactly
    CGAL::Orientation operator()(const Point_2& p, const Point_2& q, const Point_2& r) const
    { return Manifold_splines::internal::atlas_orientation(p, q, r); }
  };

  /// \name Function objects
  /// @{
  Construct_point_2 construct_point_2_object() const { return {}; } ///< an instance of `Construct_point_2`
  Compute_coordinates_2 compute_coordinates_2_object() const { return {}; } ///< an instance of `Compute_coordinates_2`
  Apply_transition_2 apply_transition_2_object() const { return {}; } ///< an instance of `Apply_transition_2`
  Compose_transitions_2 compose_transitions_2_object() const { return {}; } ///< an instance of `Compose_transitions_2`
  Inverse_transition_2 inverse_transition_2_object() const { return {}; } ///< an instance of `Inverse_transition_2`
  Identity_transition_2 identity_transition_2_object() const { return {}; } ///< an instance of `Identity_transition_2`
  Transition_residual_2 transition_residual_2_object() const { return {}; } ///< an instance of `Transition_residual_2`
  Compute_transition_2 compute_transition_2_object() const { return {}; } ///< an instance of `Compute_transition_2`
  Orientation_2 orientation_2_object() const { return {}; } ///< an instance of `Orientation_2`
  /// @}
};

/// \ingroup PkgManifoldSplinesConcepts
/// Translations composed with quarter turns: transitions `x ↦ R^q x + t`, `R` the
/// counterclockwise rotation by 90°, `q ∈ ℤ/4` (the polycube atlas, the user manual).
/// Rotations by quarter turns are exact on doubles (swaps and negations).
///
/// \tparam K a CGAL kernel (see `Affine_atlas_traits`)
///
/// \cgalModels `AffineAtlasTraits`
template <class K = CGAL::Exact_predicates_inexact_constructions_kernel>
class Quarter_turn_affine_atlas_traits
{
public:
  /// the kernel of the input mesh
  typedef K Kernel;
  /// number type of chart coordinates
  typedef double FT;
  /// a point of a chart
  typedef std::array<double, 2> Point_2;
  /// transitions rotate: knot offsets differ between charts
  typedef std::false_type Translations_only;
  /// `x ↦ R^q x + t`
  struct Transition
  {
    int q = 0;           ///< number of counterclockwise quarter turns, in {0,1,2,3}
    Point_2 t{{0., 0.}}; ///< translation applied after the rotation
  };

  /// `(x, y) ↦ Point_2`
  struct Construct_point_2
  {
    /// the point `(x, y)`
    Point_2 operator()(FT x, FT y) const { return {x, y}; }
  };
  /// `Point_2 ↦ (x, y)`
  struct Compute_coordinates_2
  {
    /// the coordinates `(x, y)` of `p`
    std::array<FT, 2> operator()(const Point_2& p) const { return p; }
  };
  /// `T(p) = R^q p + t`
  struct Apply_transition_2
  {
    /// the image `T(p)` of `p`
    Point_2 operator()(const Transition& T, const Point_2& p) const
    {
      const Point_2 r = Manifold_splines::internal::quarter_turn(T.q, p);
      return {r[0] + T.t[0], r[1] + T.t[1]};
    }
  };
  /// `a ∘ b`: `x ↦ R^{qa+qb} x + R^{qa} t_b + t_a`
  struct Compose_transitions_2
  {
    /// the transition `a ∘ b`
    Transition operator()(const Transition& a, const Transition& b) const
    {
      const Point_2 r = Manifold_splines::internal::quarter_turn(a.q, b.t);
      Transition T;
      T.q = (a.q + b.q) % 4;
      T.t = {r[0] + a.t[0], r[1] + a.t[1]};
      return T;
    }
  };
  /// `T⁻¹: y ↦ R^{−q} (y − t)`
  struct Inverse_transition_2
  {
    /// the inverse of `T`
    Transition operator()(const Transition& T) const
    {
      Transition I;
      I.q = (4 - T.q % 4) % 4;
      const Point_2 r = Manifold_splines::internal::quarter_turn(I.q, T.t);
      I.t = {-r[0], -r[1]};
      return I;
    }
  };
  /// the identity transition
  struct Identity_transition_2
  {
    /// the identity
    Transition operator()() const { return Transition(); }
  };
  /// `max_i |T(p_i) − q_i|`
  struct Transition_residual_2
  {
    /// the largest distance `|T(p_i) − q_i|` over the pairs of `[first, beyond)` (value type
    /// `std::pair<Point_2, Point_2>`); 0 for no pairs
    template <class InputIterator>
    FT operator()(const Transition& T, InputIterator first, InputIterator beyond) const
    {
      FT r = 0;
      for(; first != beyond; ++first)
      {
        const Point_2 x = Apply_transition_2()(T, first->first);
        r = (std::max)(r, std::hypot(x[0] - first->second[0], x[1] - first->second[1]));
      }
      return r;
    }
  };
  /// The transition `T` with `T(p_i) = q_i` within `relative_tolerance` times the largest
  /// coordinate magnitude, or nothing. The rotation needs a second pair whose `p` is not within
  /// the tolerance of the first one (otherwise every `q` fits and the answer is not unique);
  /// each of the four rotations is tried with the least-squares translation and the one of
  /// smallest residual is kept if it is within the tolerance.
  struct Compute_transition_2
  {
    /// the transition fitted to the pairs of `[first, beyond)`, or nothing (see above)
    template <class InputIterator>
    std::optional<Transition> operator()(InputIterator first, InputIterator beyond, FT relative_tolerance) const
    {
      if(first == beyond) return std::nullopt;
      const double tol = relative_tolerance * Manifold_splines::internal::pair_scale(first, beyond);
      double spread = 0;
      for(InputIterator it = first; it != beyond; ++it)
        spread = (std::max)(spread, std::hypot(it->first[0] - first->first[0], it->first[1] - first->first[1]));
      if(!(spread > 2 * tol)) return std::nullopt; // rotation not determined
      std::optional<Transition> best;
      double best_r = 0;
      for(int q = 0; q < 4; ++q)
      {
        Transition T;
        T.q = q;
        std::size_t n = 0;
        for(InputIterator it = first; it != beyond; ++it, ++n)
        {
          const Point_2 r = Manifold_splines::internal::quarter_turn(q, it->first);
          T.t[0] += it->second[0] - r[0];
          T.t[1] += it->second[1] - r[1];
        }
        T.t[0] /= double(n);
        T.t[1] /= double(n);
        const double res = Transition_residual_2()(T, first, beyond);
        if(!best || res < best_r) { best = T; best_r = res; }
      }
      if(best_r > tol) return std::nullopt;
      return best;
    }
  };
  /// exact orientation of three chart points
  struct Orientation_2
  {
    /// `CGAL::LEFT_TURN`, `CGAL::RIGHT_TURN` or `CGAL::COLLINEAR` for `p, q, r`, exactly
    CGAL::Orientation operator()(const Point_2& p, const Point_2& q, const Point_2& r) const
    { return Manifold_splines::internal::atlas_orientation(p, q, r); }
  };

  /// \name Function objects
  /// @{
  Construct_point_2 construct_point_2_object() const { return {}; } ///< an instance of `Construct_point_2`
  Compute_coordinates_2 compute_coordinates_2_object() const { return {}; } ///< an instance of `Compute_coordinates_2`
  Apply_transition_2 apply_transition_2_object() const { return {}; } ///< an instance of `Apply_transition_2`
  Compose_transitions_2 compose_transitions_2_object() const { return {}; } ///< an instance of `Compose_transitions_2`
  Inverse_transition_2 inverse_transition_2_object() const { return {}; } ///< an instance of `Inverse_transition_2`
  Identity_transition_2 identity_transition_2_object() const { return {}; } ///< an instance of `Identity_transition_2`
  Transition_residual_2 transition_residual_2_object() const { return {}; } ///< an instance of `Transition_residual_2`
  Compute_transition_2 compute_transition_2_object() const { return {}; } ///< an instance of `Compute_transition_2`
  Orientation_2 orientation_2_object() const { return {}; } ///< an instance of `Orientation_2`
  /// @}
};

} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_AFFINE_ATLAS_TRAITS_H
