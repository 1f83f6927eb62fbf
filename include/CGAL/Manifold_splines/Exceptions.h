// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_EXCEPTIONS_H
#define CGAL_MANIFOLD_SPLINES_EXCEPTIONS_H

/// \file Exceptions.h
/// The exception family of the package. Every error a user can cause (bad mesh, bad knots, bad
/// parameters, evaluation outside the domain) is reported by one of these, with a message that names
/// the problem and where it is; `CGAL_assertion` is kept for internal invariants only.

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// Base class of all exceptions thrown by the package.
class Error : public std::runtime_error
{
public:
  /// the exception with message `what` (returned by `what()`)
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// \ingroup PkgManifoldSplinesRef
/// Invalid input or a violated precondition that the caller can fix (bad parameter, NaN
/// coordinates, degenerate triangle, ...).
class Invalid_input : public Error
{
public:
  /// the exception with message `what` (returned by `what()`)
  explicit Invalid_input(const std::string& what) : Error(what) {}
};

/// \ingroup PkgManifoldSplinesRef
/// A knot configuration of a triangular B-spline violates the conditions of Dahmen, Micchelli and
/// Seidel (a degenerate or negatively oriented \f$\beta\f$-triangle, an empty inner region, an
/// edge condition, collinear knots). `triangle()` and `multi_index()` name the failure.
class Invalid_knot_configuration : public Invalid_input
{
public:
  /// `triangle` is the index of the domain triangle, `beta` the offending multi-index
  /// (all entries -1 when the failure is not tied to one multi-index).
  Invalid_knot_configuration(const std::string& what, std::size_t triangle, std::array<int, 3> beta)
    : Invalid_input(what), triangle_(triangle), beta_(beta)
  {}
  /// the domain triangle whose configuration fails
  std::size_t triangle() const { return triangle_; }
  /// the multi-index that fails, or `{-1,-1,-1}`
  std::array<int, 3> multi_index() const { return beta_; }

private:
  std::size_t triangle_;
  std::array<int, 3> beta_;
};

/// \ingroup PkgManifoldSplinesRef
/// A query point lies outside the domain of a spline (outside every domain triangle).
class Out_of_domain : public Error
{
public:
  /// the exception with message `what` (returned by `what()`)
  explicit Out_of_domain(const std::string& what) : Error(what) {}
};

/// \ingroup PkgManifoldSplinesRef
/// A numerical self-check failed (a solver did not converge, a computed invariant is violated).
/// The command-line tool maps it to exit code 3.
class Numerical_failure : public Error
{
public:
  /// the exception with message `what` (returned by `what()`)
  explicit Numerical_failure(const std::string& what) : Error(what) {}
};

/// \ingroup PkgManifoldSplinesRef
/// A valid input on which a construction of the package cannot proceed: a region it must cut out
/// and fill (a singular neighbourhood, a hole with its ring of faces) is not a topological disk at any
/// allowed size. Not a bug and not bad input; the command-line tool maps it to exit code 2 with the
/// message. It derives from `Numerical_failure` so that the retries of the pipeline (another form,
/// another domain) treat it like the other failures of a stage.
class Unsupported_configuration : public Numerical_failure
{
public:
  /// the exception with message `what` (returned by `what()`)
  explicit Unsupported_configuration(const std::string& what) : Numerical_failure(what) {}
};

/// \ingroup PkgManifoldSplinesRef
/// The neighbourhood of a singular cluster is not a topological disk at any allowed radius (typically
/// a zero on or next to a handle much thinner than the rings around it), so it cannot be cut out and
/// filled. `compute_atlas_form()` reacts by choosing another holomorphic form.
class Singular_neighbourhood_failure : public Unsupported_configuration
{
public:
  /// the exception with message `what`, for the cluster of index `cluster`
  Singular_neighbourhood_failure(const std::string& what, std::size_t cluster)
    : Unsupported_configuration(what), cluster_(cluster) {}
  /// index of the cluster (in the list given to the atlas, after merging neighbourhoods that touch)
  std::size_t cluster() const { return cluster_; }

private:
  std::size_t cluster_;
};

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_EXCEPTIONS_H
