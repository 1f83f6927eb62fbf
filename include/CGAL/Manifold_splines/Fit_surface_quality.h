// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_FIT_SURFACE_QUALITY_H
#define CGAL_MANIFOLD_SPLINES_FIT_SURFACE_QUALITY_H

/// \file Fit_surface_quality.h
/// A fitted surface measured from its own side: the distance of every vertex of its complete
/// tessellation to the input surface, and the fold triangles of its hole regions. The fit measures
/// the input's points against the surface; a patch that bulges away from the input between the
/// input's points is seen only this way (see the user manual, "The fit command").

#include <CGAL/Manifold_splines/Coordinate_normalization.h>
#include <CGAL/Manifold_splines/Manifold_spline_fitting.h>
#include <CGAL/Manifold_splines/internal/Surface_distance.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// What `measure_fit_surface()` found.
struct Fit_surface_quality
{
  /// per tessellation vertex: its distance to the input surface, relative to the fit's scale
  std::vector<double> vertex_distance;
  /// the largest of them: the error from the surface to the input
  double surface_to_input_max_error = 0;
  /// triangles touching a hole region whose normal is more than 90 degrees from an edge neighbour's
  /// or from the normal of the input face closest to their centroid
  std::size_t fold_triangles = 0;
};


/// \ingroup PkgManifoldSplinesRef
/// Measures the complete tessellation `tess` of the surface `fit` (`tessellate_complete()`) against
/// the triangle mesh `input` it was fitted to: distances relative to `fit.scale`, and fold triangles.
/// Named parameters: `vertex_point_map` of `input`.
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Fit_surface_quality measure_fit_surface(const Manifold_spline_fit<3>& fit, const Complete_tessellation<3>& tess,
                                        const TriangleMesh& input,
                                        const NamedParameters& np = parameters::default_values())
{
  const auto vpm = parameters::choose_parameter(parameters::get_parameter(np, internal_np::vertex_point),
                                                get_const_property_map(CGAL::vertex_point, input));
  std::vector<std::array<double, 3>> points;
  for(auto v : vertices(input)) {
    const auto& q = get(vpm, v);
    points.push_back({{double(q.x()), double(q.y()), double(q.z())}});
  }
  const Coordinate_normalization unit = coordinate_normalization(points);
  const internal::Unit_mesh unit_input = internal::unit_copy(input, vpm, unit);
  internal::Unit_tree tree(faces(unit_input).first, faces(unit_input).second, unit_input);
  tree.accelerate_distance_queries();
  Fit_surface_quality q;
  std::vector<internal::Unit_mesh::Point> p(std::size_t(tess.values.rows()));
  q.vertex_distance.resize(p.size());
  for(std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Index r = Eigen::Index(i);
    const std::array<double, 3> u = unit.to_unit({{tess.values(r, 0), tess.values(r, 1), tess.values(r, 2)}});
    p[i] = internal::Unit_mesh::Point(u[0], u[1], u[2]);
    q.vertex_distance[i] = std::sqrt(tree.squared_distance(p[i])) * unit.scale / fit.scale;
    q.surface_to_input_max_error = (std::max)(q.surface_to_input_max_error, q.vertex_distance[i]);
  }
  q.fold_triangles = internal::count_fold_triangles(tess.lattice.triangles, tess.region, p, unit_input, tree);
  return q;
}

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_FIT_SURFACE_QUALITY_H
