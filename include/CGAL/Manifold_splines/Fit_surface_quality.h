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

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <utility>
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

namespace internal {

using Unit_mesh = CGAL::Surface_mesh<CGAL::Epick::Point_3>;
using Unit_tree = CGAL::AABB_tree<CGAL::AABB_traits<CGAL::Epick, CGAL::AABB_face_graph_triangle_primitive<Unit_mesh>>>;

// A copy of the triangle mesh `tm` in the unit box `unit`: distances to triangles square areas,
// which over- or underflow in the input's units.
template <class TriangleMesh, class VertexPointMap>
Unit_mesh unit_copy(const TriangleMesh& tm, VertexPointMap vpm, const Coordinate_normalization& unit)
{
  Unit_mesh out;
  std::map<typename boost::graph_traits<TriangleMesh>::vertex_descriptor, Unit_mesh::Vertex_index> index;
  for(auto v : vertices(tm)) {
    const auto& p = get(vpm, v);
    const std::array<double, 3> q = unit.to_unit({{double(p.x()), double(p.y()), double(p.z())}});
    index.emplace(v, out.add_vertex(Unit_mesh::Point(q[0], q[1], q[2])));
  }
  for(auto f : faces(tm)) {
    std::vector<Unit_mesh::Vertex_index> vs;
    for(auto v : vertices_around_face(halfedge(f, tm), tm)) vs.push_back(index.at(v));
    out.add_face(vs);
  }
  return out;
}

// Fold triangles (see Fit_surface_quality::fold_triangles) of the tessellation's points `p`.
inline std::size_t count_fold_triangles(const std::vector<std::array<std::uint32_t, 3>>& T,
                                        const std::vector<std::int32_t>& region,
                                        const std::vector<Unit_mesh::Point>& p, const Unit_mesh& input,
                                        const Unit_tree& tree)
{
  typedef CGAL::Epick::Vector_3 Vector;
  std::vector<Vector> normal(T.size());
  std::vector<char> in_hole(T.size(), 0), folds(T.size(), 0);
  for(std::size_t t = 0; t < T.size(); ++t) {
    normal[t] = CGAL::cross_product(p[T[t][1]] - p[T[t][0]], p[T[t][2]] - p[T[t][0]]);
    for(int k = 0; k < 3; ++k) in_hole[t] = in_hole[t] || region[T[t][k]] >= 0;
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> edge_owner;
  for(std::size_t t = 0; t < T.size(); ++t)
    for(int k = 0; k < 3; ++k) {
      const std::uint32_t a = T[t][k], b = T[t][(k + 1) % 3];
      const auto key = std::make_pair((std::min)(a, b), (std::max)(a, b));
      const auto it = edge_owner.find(key);
      if(it == edge_owner.end()) { edge_owner.emplace(key, t); continue; }
      const std::size_t u = it->second;
      if((in_hole[t] || in_hole[u]) && normal[t] * normal[u] < 0) folds[t] = folds[u] = 1;
    }
  std::size_t n = 0;
  for(std::size_t t = 0; t < T.size(); ++t) {
    if(!in_hole[t]) continue;
    if(!folds[t] && normal[t] != CGAL::NULL_VECTOR) {
      const auto f = tree.closest_point_and_primitive(CGAL::centroid(p[T[t][0]], p[T[t][1]], p[T[t][2]])).second;
      const auto h = halfedge(f, input);
      const auto& a = input.point(source(h, input));
      const auto& b = input.point(target(h, input));
      const auto& c = input.point(target(next(h, input), input));
      folds[t] = normal[t] * CGAL::cross_product(b - a, c - a) < 0;
    }
    n += folds[t] != 0;
  }
  return n;
}

} // namespace internal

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
