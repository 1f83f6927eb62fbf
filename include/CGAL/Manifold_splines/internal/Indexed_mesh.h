// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_INDEXED_MESH_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_INDEXED_MESH_H

/// \file Indexed_mesh.h
/// Contiguous-index copy of the connectivity of a triangle FaceGraph (halfedge `h = 2e` is the
/// canonical orientation of edge `e`, `2e+1` its opposite), so that every numerical stage works on
/// flat arrays whatever the user's mesh type is. Descriptors are kept to translate results back.
/// The positions of a `Face_graph_index` are normalized into [-1,1]^3 (`Coordinate_normalization`),
/// so that lengths, areas and cotangents neither overflow nor underflow whatever the input's units.

#include <CGAL/Manifold_splines/Coordinate_normalization.h>
#include <CGAL/Manifold_splines/Exceptions.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/number_utils.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

/// Flat halfedge structure of an oriented triangle 2-manifold (possibly with boundary).
struct Indexed_mesh
{
  int nv = 0, ne = 0, nf = 0;
  std::vector<int> he_target;              // 2ne
  std::vector<int> he_next;                // 2ne; for a border halfedge: the next border halfedge
  std::vector<int> he_face;                // 2ne; -1 on the border
  std::vector<std::array<int, 3>> face_he; // face_he[f][k] goes from corner k to corner k+1
  std::vector<int> vertex_out;             // an outgoing halfedge, the border one on the boundary; -1 if isolated
  std::vector<std::array<double, 3>> point;  // normalized: `normalization.from_unit()` gives the input's
  Coordinate_normalization normalization;     // identity unless built by `Face_graph_index`
  std::vector<int> vertex_component, face_component; // -1 for isolated vertices
  int number_of_components = 0;

  static int opposite(int h) { return h ^ 1; }
  static int edge(int h) { return h >> 1; }
  static double sign(int h) { return (h & 1) ? -1. : 1.; }
  int target(int h) const { return he_target[h]; }
  int source(int h) const { return he_target[h ^ 1]; }
  int next(int h) const { return he_next[h]; }
  int prev(int h) const { return he_next[he_next[h]]; } // interior (triangle) halfedges only
  int face(int h) const { return he_face[h]; }
  bool is_border(int h) const { return he_face[h] < 0; }
  bool is_border_edge(int e) const { return he_face[2 * e] < 0 || he_face[2 * e + 1] < 0; }
  bool is_border_vertex(int v) const { return vertex_out[v] >= 0 && he_face[vertex_out[v]] < 0; }
  int face_vertex(int f, int k) const { return source(face_he[f][k]); }
  /// next outgoing halfedge of `source(g)` in clockwise order (works on the border as well)
  int rotate_cw(int g) const { return he_next[g ^ 1]; }
  /// next outgoing halfedge of `source(g)` in counterclockwise order; `g` must not be a border halfedge
  int rotate_ccw(int g) const { return prev(g) ^ 1; }

  /// the position of `v` in the input's coordinates
  std::array<double, 3> input_point(int v) const { return normalization.from_unit(point[v]); }

  double edge_length(int e) const
  {
    const auto& a = point[he_target[2 * e]];
    const auto& b = point[he_target[2 * e + 1]];
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                     (a[2] - b[2]) * (a[2] - b[2]));
  }
};

/// Builds the structure from a triangle list; throws `Invalid_input` on a non-manifold or
/// inconsistently oriented configuration (input validation should have caught it before).
/// One breadth-first ring: replaces `front` by the neighbours of its vertices not yet `visited`
/// (marked on the way). Isolated vertices (no outgoing halfedge) have no neighbours.
inline void grow_vertex_front(const Indexed_mesh& m, std::vector<int>& front, std::vector<char>& visited)
{
  std::vector<int> next;
  for(int v : front)
  {
    int g = m.vertex_out[v];
    if(g < 0) continue;
    do {
      const int u = m.target(g);
      if(!visited[u]) { visited[u] = 1; next.push_back(u); }
      g = m.rotate_cw(g);
    } while(g != m.vertex_out[v]);
  }
  front.swap(next);
}

inline void build_indexed_mesh(Indexed_mesh& m, int nv, const std::vector<std::array<int, 3>>& tris)
{
  m.nv = nv;
  m.nf = static_cast<int>(tris.size());
  m.ne = 0;
  m.he_target.clear();
  m.he_face.clear();
  m.face_he.assign(m.nf, {-1, -1, -1});
  std::unordered_map<std::uint64_t, int> edge_of;
  edge_of.reserve(std::size_t(m.nf) * 2);
  m.he_target.reserve(std::size_t(m.nf) * 3 + 8);
  m.he_face.reserve(std::size_t(m.nf) * 3 + 8);
  for(int f = 0; f < m.nf; ++f)
  {
    for(int k = 0; k < 3; ++k)
    {
      const int a = tris[f][k], b = tris[f][(k + 1) % 3];
      if(a == b || a < 0 || b < 0 || a >= nv || b >= nv)
        throw Invalid_input("face " + std::to_string(f) + " has a repeated or out-of-range vertex index");
      const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::uint64_t(std::max(a, b));
      auto it = edge_of.find(key);
      int h;
      if(it == edge_of.end())
      {
        const int e = m.ne++;
        edge_of.emplace(key, e);
        m.he_target.push_back(b); // 2e : a -> b
        m.he_target.push_back(a); // 2e+1 : b -> a
        m.he_face.push_back(f);
        m.he_face.push_back(-1);
        h = 2 * e;
      }
      else
      {
        const int e = it->second;
        if(m.he_target[2 * e] == b) // same direction twice: inconsistent orientation or non-manifold edge
          throw Invalid_input("edge (" + std::to_string(a) + "," + std::to_string(b) +
                              ") is used twice in the same direction (non-manifold or inconsistently oriented)");
        if(m.he_face[2 * e + 1] >= 0)
          throw Invalid_input("edge (" + std::to_string(a) + "," + std::to_string(b) +
                              ") has more than two incident faces (non-manifold)");
        m.he_face[2 * e + 1] = f;
        h = 2 * e + 1;
      }
      m.face_he[f][k] = h;
    }
  }
  m.he_next.assign(2 * std::size_t(m.ne), -1);
  for(int f = 0; f < m.nf; ++f)
    for(int k = 0; k < 3; ++k) m.he_next[m.face_he[f][k]] = m.face_he[f][(k + 1) % 3];
  // border next: rotate around the target until the next border halfedge
  for(int h = 0; h < 2 * m.ne; ++h)
  {
    if(m.he_face[h] >= 0) continue;
    int g = h ^ 1;
    for(int guard = 0;; ++guard)
    {
      if(guard > 2 * m.ne) throw Invalid_input("non-manifold boundary vertex");
      const int c = m.prev(g) ^ 1;
      if(m.he_face[c] < 0) { m.he_next[h] = c; break; }
      g = c;
    }
  }
  m.vertex_out.assign(nv, -1);
  std::vector<int> out_count(nv, 0);
  for(int h = 0; h < 2 * m.ne; ++h)
  {
    const int s = m.source(h);
    ++out_count[s];
    if(m.vertex_out[s] < 0 || m.he_face[h] < 0) m.vertex_out[s] = h;
  }
  // one fan per vertex, otherwise the vertex is non-manifold (two cones glued at a point)
  for(int v = 0; v < nv; ++v)
  {
    if(m.vertex_out[v] < 0) continue;
    int n = 0, g = m.vertex_out[v];
    do { ++n; g = m.rotate_cw(g); } while(g != m.vertex_out[v] && n <= out_count[v]);
    if(n != out_count[v]) throw Invalid_input("vertex " + std::to_string(v) + " is non-manifold");
  }
  // connected components by union-find over edges
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) { while(parent[x] != x) { parent[x] = parent[parent[x]]; x = parent[x]; } return x; };
  for(int e = 0; e < m.ne; ++e)
  {
    const int a = find(m.he_target[2 * e]), b = find(m.he_target[2 * e + 1]);
    if(a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  m.vertex_component.assign(nv, -1);
  std::vector<int> comp_of_root(nv, -1);
  m.number_of_components = 0;
  for(int v = 0; v < nv; ++v)
  {
    if(m.vertex_out[v] < 0) continue;
    const int r = find(v);
    if(comp_of_root[r] < 0) comp_of_root[r] = m.number_of_components++;
    m.vertex_component[v] = comp_of_root[r];
  }
  m.face_component.resize(m.nf);
  for(int f = 0; f < m.nf; ++f) m.face_component[f] = m.vertex_component[m.face_vertex(f, 0)];
}

// unqualified calls, so that the graph's own overloads are found by ADL at instantiation
template <class G> auto graph_vertices(const G& g) { return vertices(g); }
template <class G> auto graph_halfedges(const G& g) { return halfedges(g); }
template <class G> auto graph_faces(const G& g) { return faces(g); }

/// Indexed copy of a user FaceGraph plus the tables that translate indices and descriptors.
template <class TriangleMesh>
struct Face_graph_index
{
  using GT = boost::graph_traits<TriangleMesh>;
  using vertex_descriptor = typename GT::vertex_descriptor;
  using halfedge_descriptor = typename GT::halfedge_descriptor;
  using face_descriptor = typename GT::face_descriptor;
  using Vertex_index_map =
    decltype(CGAL::get_initialized_vertex_index_map(std::declval<const TriangleMesh&>()));
  using Halfedge_index_map =
    decltype(CGAL::get_initialized_halfedge_index_map(std::declval<const TriangleMesh&>()));
  using Face_index_map =
    decltype(CGAL::get_initialized_face_index_map(std::declval<const TriangleMesh&>()));

  const TriangleMesh* tm = nullptr;
  Indexed_mesh mesh;
  std::vector<vertex_descriptor> vertices;
  std::vector<face_descriptor> faces;
  std::vector<halfedge_descriptor> halfedges; // by local halfedge id
  Vertex_index_map vimap;
  Halfedge_index_map himap;
  Face_index_map fimap;
  std::vector<int> local_vertex, local_halfedge, local_face; // by the maps' indices

  template <class VertexPointMap>
  Face_graph_index(const TriangleMesh& g, VertexPointMap vpm)
    : tm(&g),
      vimap(CGAL::get_initialized_vertex_index_map(g)),
      himap(CGAL::get_initialized_halfedge_index_map(g)),
      fimap(CGAL::get_initialized_face_index_map(g))
  {
    // maps may index a mesh with garbage beyond num_vertices(): size the tables by the largest index
    std::size_t vmax = 0, hmax = 0, fmax = 0;
    for(vertex_descriptor v : graph_vertices(g)) vmax = (std::max)(vmax, std::size_t(get(vimap, v)) + 1);
    for(halfedge_descriptor h : graph_halfedges(g)) hmax = (std::max)(hmax, std::size_t(get(himap, h)) + 1);
    for(face_descriptor f : graph_faces(g)) fmax = (std::max)(fmax, std::size_t(get(fimap, f)) + 1);
    local_vertex.assign(vmax, -1);
    for(vertex_descriptor v : graph_vertices(g))
    {
      local_vertex[get(vimap, v)] = static_cast<int>(vertices.size());
      vertices.push_back(v);
    }
    const int nv = static_cast<int>(vertices.size());
    std::vector<std::array<int, 3>> tris;
    tris.reserve(num_faces(g));
    std::vector<std::array<halfedge_descriptor, 3>> fh;
    fh.reserve(num_faces(g));
    local_face.assign(fmax, -1);
    for(face_descriptor f : graph_faces(g))
    {
      const halfedge_descriptor h0 = halfedge(f, g), h1 = next(h0, g), h2 = next(h1, g);
      if(next(h2, g) != h0)
        throw Invalid_input("face " + std::to_string(tris.size()) + " is not a triangle");
      tris.push_back({local_vertex[get(vimap, source(h0, g))], local_vertex[get(vimap, source(h1, g))],
                      local_vertex[get(vimap, source(h2, g))]});
      fh.push_back({h0, h1, h2});
      local_face[get(fimap, f)] = static_cast<int>(faces.size());
      faces.push_back(f);
    }
    build_indexed_mesh(mesh, nv, tris);
    halfedges.assign(2 * std::size_t(mesh.ne), halfedge_descriptor());
    std::vector<char> set(2 * std::size_t(mesh.ne), 0);
    for(int f = 0; f < mesh.nf; ++f)
      for(int k = 0; k < 3; ++k)
      {
        const int h = mesh.face_he[f][k];
        halfedges[h] = fh[f][k];
        set[h] = 1;
      }
    for(int h = 0; h < 2 * mesh.ne; ++h)
      if(!set[h]) halfedges[h] = opposite(halfedges[h ^ 1], g);
    local_halfedge.assign(hmax, -1);
    for(int h = 0; h < 2 * mesh.ne; ++h) local_halfedge[get(himap, halfedges[h])] = h;
    mesh.point.resize(nv);
    for(int v = 0; v < nv; ++v)
    {
      const auto& p = get(vpm, vertices[v]);
      mesh.point[v] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
      if(!std::isfinite(mesh.point[v][0]) || !std::isfinite(mesh.point[v][1]) || !std::isfinite(mesh.point[v][2]))
        throw Invalid_input("vertex " + std::to_string(v) + " has a non-finite coordinate");
    }
    require_coordinates_within_limit(mesh.point, "mesh indexing");
    mesh.normalization = coordinate_normalization(mesh.point);
    for(auto& q : mesh.point) q = mesh.normalization.to_unit(q);
  }

  int index(halfedge_descriptor h) const { return local_halfedge[get(himap, h)]; }
  int index(vertex_descriptor v) const { return local_vertex[get(vimap, v)]; }
  int face_index(face_descriptor f) const { return local_face[get(fimap, f)]; }
};

/// The vertex point map given in `np`, or the internal one.
template <class TriangleMesh, class NamedParameters>
auto vertex_point_map_of(const TriangleMesh& tm, const NamedParameters& np)
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  return choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(CGAL::vertex_point, tm));
}

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_INDEXED_MESH_H
