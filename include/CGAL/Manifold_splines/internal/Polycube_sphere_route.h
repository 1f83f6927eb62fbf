// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later
//
// The genus-0 route of Wang, Jin, He, Gu, Qin, "User-controllable polycube map for manifold spline
// construction" (SPM 2008) and of the polycube-splines paper: M and a given polycube P are both mapped
// conformally onto the unit sphere, the two spheres are aligned by the Möbius map the landmarks fix,
// and every face of M takes the axis label of the face of P that the composed map sends it into. The
// polycube map itself is then built from these labels like the automatic route's, so that every
// triangle of M lies in one face chart and the same bijectivity checks apply.

#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_POLYCUBE_SPHERE_ROUTE_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_POLYCUBE_SPHERE_ROUTE_H

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>
#include <CGAL/Manifold_splines/internal/Spherical_conformal_map.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

/// A given polycube P, triangulated: one axis label (0..5 = +X −X +Y −Y +Z −Z) per triangle; the
/// vertices of the input polygons keep their indices.
struct Triangulated_polycube
{
  Indexed_mesh mesh;
  std::vector<int> labels;
};

/// Validates the polygons of P (triangles or convex quadrilaterals, each in a plane orthogonal to an
/// axis) and triangulates them. Throws `Invalid_input` naming the first bad face.
inline Triangulated_polycube triangulate_given_polycube(const std::vector<std::array<double, 3>>& points,
                                                        const std::vector<std::vector<std::size_t>>& polygons)
{
  if(points.size() < 4 || polygons.size() < 4)
    throw Invalid_input("polycube P: " + std::to_string(points.size()) + " vertices and " +
                        std::to_string(polygons.size()) + " faces do not make a closed surface");
  double extent = 0;
  for(const auto& p : points)
    for(int d = 0; d < 3; ++d) extent = (std::max)(extent, std::abs(p[d] - points.front()[d]));
  Triangulated_polycube P;
  std::vector<std::array<int, 3>> tris;
  for(std::size_t f = 0; f < polygons.size(); ++f) {
    const auto& F = polygons[f];
    const std::string where = "polycube P: face " + std::to_string(f);
    if(F.size() != 3 && F.size() != 4) throw Invalid_input(where + " has " + std::to_string(F.size()) +
                                                           " vertices (triangles and quadrilaterals only)");
    for(std::size_t i : F)
      if(i >= points.size()) throw Invalid_input(where + " refers to vertex " + std::to_string(i) + ", not in the file");
    double n[3] = {0, 0, 0};  // Newell's normal
    for(std::size_t k = 0; k < F.size(); ++k) {
      const auto& a = points[F[k]];
      const auto& b = points[F[(k + 1) % F.size()]];
      n[0] += (a[1] - b[1]) * (a[2] + b[2]);
      n[1] += (a[2] - b[2]) * (a[0] + b[0]);
      n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    int axis = 0;
    for(int d = 1; d < 3; ++d)
      if(std::abs(n[d]) > std::abs(n[axis])) axis = d;
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if(!(len > 0)) throw Invalid_input(where + " has zero area");
    bool aligned = std::abs(n[(axis + 1) % 3]) <= 1e-9 * len && std::abs(n[(axis + 2) % 3]) <= 1e-9 * len;
    for(std::size_t i : F) aligned = aligned && std::abs(points[i][axis] - points[F[0]][axis]) <= 1e-9 * extent;
    if(!aligned) throw Invalid_input(where + " is not in a plane orthogonal to an axis");
    const int label = 2 * axis + (n[axis] < 0 ? 1 : 0);
    for(std::size_t k = 1; k + 1 < F.size(); ++k) {
      const std::array<int, 3> t{int(F[0]), int(F[k]), int(F[k + 1])};
      const auto &a = points[t[0]], &b = points[t[1]], &c = points[t[2]];
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const double area = (b[u] - a[u]) * (c[v] - a[v]) - (b[v] - a[v]) * (c[u] - a[u]);
      if(!(area * n[axis] > 0)) throw Invalid_input(where + " is not a convex polygon");
      tris.push_back(t);
      P.labels.push_back(label);
    }
  }
  build_indexed_mesh(P.mesh, int(points.size()), tris);
  P.mesh.point = points;
  return P;
}

/// Splits every triangle into four at its edge midpoints until P has at least `min_faces` faces; the
/// labels and the existing vertex indices are kept. The conformal map of P needs a sampling of the
/// same order as M's, not P's few large squares.
inline void refine_polycube(Triangulated_polycube& P, int min_faces)
{
  while(P.mesh.nf < min_faces) {
    std::vector<std::array<double, 3>> points = P.mesh.point;
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      auto it = midpoint.find(key);
      if(it != midpoint.end()) return it->second;
      const auto &p = points[a], &q = points[b];
      points.push_back({0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2])});
      return midpoint[key] = int(points.size()) - 1;
    };
    std::vector<std::array<int, 3>> tris;
    std::vector<int> labels;
    for(int f = 0; f < P.mesh.nf; ++f) {
      const int a = P.mesh.face_vertex(f, 0), b = P.mesh.face_vertex(f, 1), c = P.mesh.face_vertex(f, 2);
      const int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      for(const std::array<int, 3>& t : {std::array<int, 3>{a, ab, ca}, std::array<int, 3>{ab, b, bc},
                                         std::array<int, 3>{ca, bc, c}, std::array<int, 3>{ab, bc, ca}}) {
        tris.push_back(t);
        labels.push_back(P.labels[f]);
      }
    }
    build_indexed_mesh(P.mesh, int(points.size()), tris);
    P.mesh.point = std::move(points);
    P.labels = std::move(labels);
  }
}

/// The landmarks (vertex of M in the order of `vertices(tm)`, vertex of P) as (local vertex of
/// `index`, vertex of P); throws `Invalid_input` naming the first one out of range.
template <class TriangleMesh, class Index>
std::vector<std::pair<int, int>> local_landmarks(const TriangleMesh& tm, const Index& index,
                                                 const std::vector<std::pair<std::size_t, std::size_t>>& landmarks,
                                                 std::size_t polycube_vertices)
{
  const std::vector<typename boost::graph_traits<TriangleMesh>::vertex_descriptor> vertex_list(vertices(tm).begin(),
                                                                                               vertices(tm).end());
  std::vector<std::pair<int, int>> local;
  for(std::size_t k = 0; k < landmarks.size(); ++k) {
    const auto& l = landmarks[k];
    if(l.first >= vertex_list.size() || l.second >= polycube_vertices)
      throw Invalid_input("landmark " + std::to_string(k) + " (" + std::to_string(l.first) + ", " +
                          std::to_string(l.second) + ") is out of range: the mesh has " +
                          std::to_string(vertex_list.size()) + " vertices, P " + std::to_string(polycube_vertices));
    local.emplace_back(index.index(vertex_list[l.first]), int(l.second));
  }
  return local;
}

// det[a, b, p]: positive when p is left of the great circle from a to b, seen from outside
inline double sphere_orientation(const std::array<double, 3>& a, const std::array<double, 3>& b,
                                 const std::array<double, 3>& p)
{
  return scm_detail::dot(scm_detail::cross(a, b), p);
}

/// The face of the sphere triangulation (`m`, `x`) that holds the unit vector `p`, found by walking
/// from face `start` across the edges that separate it from `p`; a full search if the walk stalls.
inline int locate_on_sphere(const Indexed_mesh& m, const std::vector<std::array<double, 3>>& x,
                            const std::array<double, 3>& p, int start)
{
  int f = start;
  for(int step = 0; step < m.nf; ++step) {
    int exit = -1;
    for(int k = 0; k < 3 && exit < 0; ++k)
      if(sphere_orientation(x[m.face_vertex(f, k)], x[m.face_vertex(f, (k + 1) % 3)], p) < 0) exit = k;
    if(exit < 0) return f;
    f = m.face(m.face_he[f][exit] ^ 1);
  }
  int best = 0;
  double best_value = -1e300;
  for(int g = 0; g < m.nf; ++g) {
    double worst = 1e300;
    for(int k = 0; k < 3; ++k)
      worst = (std::min)(worst, sphere_orientation(x[m.face_vertex(g, k)], x[m.face_vertex(g, (k + 1) % 3)], p));
    if(worst > best_value) { best_value = worst; best = g; }
  }
  return best;
}

/// What the sphere route gives M: a label per face and the image on P of every vertex.
struct Sphere_route_result
{
  std::vector<int> labels;
  std::vector<std::array<double, 3>> positions;
  int flipped_on_sphere = 0;  // faces of M and P inverted by their sphere maps
};

// The point of P's face g (flat triangle) whose direction on P's sphere is p: barycentric coordinates
// from the triple products det[p, x_j, x_k] of the spherical triangle.
inline std::array<double, 3> point_on_polycube(const Triangulated_polycube& P, const std::vector<std::array<double, 3>>& x,
                                               int g, const std::array<double, 3>& p)
{
  double b[3], sum = 0;
  for(int k = 0; k < 3; ++k) {
    b[k] = (std::max)(0., scm_detail::dot(p, scm_detail::cross(x[P.mesh.face_vertex(g, (k + 1) % 3)],
                                                                x[P.mesh.face_vertex(g, (k + 2) % 3)])));
    sum += b[k];
  }
  std::array<double, 3> q{0, 0, 0};
  for(int k = 0; k < 3; ++k)
    for(int d = 0; d < 3; ++d)
      q[d] += (sum > 0 ? b[k] / sum : 1. / 3) * P.mesh.point[P.mesh.face_vertex(g, k)][d];
  return q;
}

/// Carries P over to the closed genus-0 mesh `m` through the sphere: conformal maps of M and of P,
/// the Möbius map sending the landmarks of M (local vertex indices) onto those of P (vertex indices of
/// P's polygons); each face of M takes the label of the face of P holding the image of its centroid,
/// each vertex its image on P. Throws `Invalid_input` (not genus 0, fewer than 3 landmarks) or
/// `Numerical_failure` (a conformal map that flips more than 1% of the faces).
inline Sphere_route_result polycube_labels_through_sphere(const Indexed_mesh& m, const Triangulated_polycube& P,
                                                       const std::vector<std::pair<int, int>>& landmarks)
{
  require_closed_genus_zero(m);
  require_closed_genus_zero(P.mesh);
  if(landmarks.size() < 3)
    throw Invalid_input("polycube map: the sphere route needs at least 3 landmarks, " +
                        std::to_string(landmarks.size()) + " given");
  const std::vector<std::array<double, 3>> xm = spherical_conformal_map(m), xp = spherical_conformal_map(P.mesh);
  // A few inverted faces on the sphere (crowding on elongated shapes) only blur the transfer of the
  // labels, which the map built from them is checked without; many mean the correspondence is lost.
  const int flipped_m = count_flipped_faces(m, xm), flipped_p = count_flipped_faces(P.mesh, xp);
  if(flipped_m > m.nf / 100)
    throw Numerical_failure("polycube map: the conformal map of M onto the sphere flips " + std::to_string(flipped_m) +
                            " faces");
  if(flipped_p > P.mesh.nf / 100)
    throw Numerical_failure("polycube map: the conformal map of P onto the sphere flips " + std::to_string(flipped_p) +
                            " faces");
  std::vector<int> from;
  std::vector<std::array<double, 3>> to;
  for(const auto& l : landmarks) {
    from.push_back(l.first);
    to.push_back(xp[l.second]);
  }
  const std::vector<std::array<double, 3>> y = align_sphere_landmarks(xm, from, to);
  // faces in breadth-first order, so that each walk starts next to the previous answer
  Sphere_route_result r;
  r.flipped_on_sphere = flipped_m + flipped_p;
  r.positions.assign(m.nv, {0., 0., 0.});
  std::vector<char> placed(m.nv, 0);
  std::vector<int>& labels = r.labels;
  labels.assign(m.nf, -1);
  std::vector<int> located(m.nf, -1), queue{0};
  located[0] = 0;
  std::vector<char> seen(m.nf, 0);
  seen[0] = 1;
  for(std::size_t i = 0; i < queue.size(); ++i) {
    const int f = queue[i];
    scm_detail::P3 c{0, 0, 0};
    for(int k = 0; k < 3; ++k)
      for(int d = 0; d < 3; ++d) c[d] += y[m.face_vertex(f, k)][d];
    const int g = locate_on_sphere(P.mesh, xp, scm_detail::normalized(c), located[f]);
    labels[f] = P.labels[g];
    for(int k = 0; k < 3; ++k) {
      const int v = m.face_vertex(f, k);
      if(placed[v]) continue;
      placed[v] = 1;
      r.positions[v] = point_on_polycube(P, xp, locate_on_sphere(P.mesh, xp, y[v], g), y[v]);
    }
    for(int k = 0; k < 3; ++k) {
      const int n = m.face(m.face_he[f][k] ^ 1);
      if(n >= 0 && !seen[n]) { seen[n] = 1; located[n] = g; queue.push_back(n); }
    }
  }
  return r;
}

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_POLYCUBE_SPHERE_ROUTE_H
