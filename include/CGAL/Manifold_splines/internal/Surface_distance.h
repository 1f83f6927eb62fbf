// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_SURFACE_DISTANCE_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_SURFACE_DISTANCE_H

// Distances from a fitted surface's tessellation to the input surface, in the unit box, and the
// fold triangles of its hole regions: shared by the manifold-spline and polycube-spline fits.

#include <CGAL/Manifold_splines/Coordinate_normalization.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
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

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_SURFACE_DISTANCE_H
