// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_BOUNDARY_COLLAR_H
#define CGAL_MANIFOLD_SPLINES_BOUNDARY_COLLAR_H

/// \file Boundary_collar.h
/// A collar of ghost faces glued along the boundary of an open spline domain. A DMS spline's basis
/// sums to one on a triangle only when the triangles around it carry basis functions too; along
/// the boundary of an open surface there are none, and the rim of the surface would be left
/// without a complete basis (it is not a disk, so no hole patch can cover it). The collar extends
/// the domain and its atlas 1-form beyond the boundary, so that the basis is complete up to the
/// boundary; the ghost faces carry control points but are never evaluated.

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Atlas_form.h>

#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/iterator.h>

#include <Eigen/Dense>

#include <cmath>
#include <complex>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

namespace internal {
// adds every face of `added` to the cluster one of its vertices touches (a vertex of a cluster
// face or a singular vertex), or to a new cluster; returns how many faces were added
template <class Mesh>
std::size_t add_faces_to_clusters(const Mesh& tm, const std::vector<typename boost::graph_traits<Mesh>::face_descriptor>& added,
                                  std::vector<Singular_cluster<Mesh>>& clusters)
{
  typedef typename boost::graph_traits<Mesh>::vertex_descriptor Vertex_index;
  typedef typename boost::graph_traits<Mesh>::face_descriptor Face_index;
  std::map<Vertex_index, std::size_t> cluster_of_vertex;
  for(std::size_t c = 0; c < clusters.size(); ++c) {
    for(Face_index f : clusters[c].faces)
      for(Vertex_index v : CGAL::vertices_around_face(halfedge(f, tm), tm)) cluster_of_vertex.emplace(v, c);
    for(Vertex_index v : clusters[c].vertices) cluster_of_vertex.emplace(v, c);
  }
  for(Face_index f : added) {
    std::size_t c = std::size_t(-1);
    for(Vertex_index v : CGAL::vertices_around_face(halfedge(f, tm), tm)) {
      const auto it = cluster_of_vertex.find(v);
      if(it != cluster_of_vertex.end()) c = it->second;
    }
    if(c == std::size_t(-1)) {
      c = clusters.size();
      clusters.emplace_back();
    }
    clusters[c].faces.push_back(f);
    for(Vertex_index v : CGAL::vertices_around_face(halfedge(f, tm), tm)) cluster_of_vertex.emplace(v, c);
  }
  return added.size();
}
} // namespace internal

/// \ingroup PkgManifoldSplinesRef
/// What `add_boundary_collar()` did.
struct Boundary_collar_report
{
  int rings = 0;                  ///< rings of ghost faces added
  /// \var std::size_t ghost_faces
  /// ghost faces added
  /// \var std::size_t ghost_vertices
  /// ghost vertices added
  std::size_t ghost_faces = 0, ghost_vertices = 0;
  /// ghost faces whose developed image is not counter-clockwise or nearly flat (next to boundary
  /// zeros, where the boundary turns by about a full turn): they are added to the singular clusters
  std::size_t ghost_faces_in_clusters = 0;
};

/// \ingroup PkgManifoldSplinesRef
///
/// Glues `rings` rings of ghost faces along every boundary loop of `domain` and extends the atlas
/// form `form` to them, keeping it closed: the ghost vertex of a boundary vertex \f$v\f$ is placed,
/// in the development of the form around \f$v\f$, on the bisector of the exterior angle at the
/// mean distance of its boundary neighbours, and in space by the affine map from the development to
/// \f$\mathbb{R}^3\f$ of the boundary face at \f$v\f$ (so that the conformal factor of a ghost face
/// is about that of its neighbours). Every boundary edge \f$(a,b)\f$ gets the two faces
/// \f$(a,b,g_b)\f$ and \f$(a,g_b,g_a)\f$. Ghost faces whose development is not positively oriented
/// or nearly flat (around boundary zeros, where the boundary angle is close to \f$2\pi\f$) join the singular
/// cluster they touch, or form a new one. The faces and halfedges of `domain` keep their indices;
/// `ghost` gets one flag per face of the result.
/// \throws Invalid_input if `domain` has no boundary or `form` does not match it
template <class Point_3>
Boundary_collar_report add_boundary_collar(CGAL::Surface_mesh<Point_3>& domain,
                                           Atlas_form<CGAL::Surface_mesh<Point_3>>& form, int rings,
                                           std::vector<char>& ghost)
{
  typedef CGAL::Surface_mesh<Point_3> Mesh;
  typedef typename Mesh::Vertex_index Vertex_index;
  typedef typename Mesh::Halfedge_index Halfedge_index;
  typedef typename Mesh::Face_index Face_index;
  typedef std::complex<double> C;
  Boundary_collar_report report;
  if(form.values.size() != num_halfedges(domain))
    throw Invalid_input("add_boundary_collar: the form has " + std::to_string(form.values.size()) + " values for " +
                        std::to_string(num_halfedges(domain)) + " halfedges");
  if(domain.has_garbage()) throw Invalid_input("add_boundary_collar: the domain has garbage; collect it first");
  ghost.assign(num_faces(domain), 0);
  // the form by halfedge index (the domain has no garbage: halfedges(tm) order is index order)
  std::vector<C> w(form.values);
  auto value = [&](Halfedge_index h) { return w[std::size_t(h)]; };
  std::vector<Face_index> bad_ghosts;
  for(int ring = 0; ring < rings; ++ring) {
    std::vector<Halfedge_index> border;
    for(Halfedge_index h : halfedges(domain))
      if(is_border(h, domain)) border.push_back(h);
    if(border.empty()) {
      if(ring == 0) throw Invalid_input("add_boundary_collar: the domain has no boundary");
      break;
    }
    // 1. ghost vertex of every boundary vertex: developed offset and position in space
    std::map<Vertex_index, Vertex_index> ghost_of;
    std::map<Vertex_index, C> offset;
    for(Halfedge_index hb : border) {
      const Vertex_index v = target(hb, domain);
      // walk the faces around v counter-clockwise from the boundary edge (v, source(hb))
      Halfedge_index h = opposite(hb, domain); // v -> p, interior
      // faces with a vanishing form (removed ears of the annulus route) are skipped: the ghost
      // faces next to them are then badly developed and join the clusters (step 4)
      C d0 = 0, d_end = 0;
      double theta = 0;
      Eigen::Matrix<double, 3, 2> J = Eigen::Matrix<double, 3, 2>::Zero();
      int nj = 0;
      Eigen::Vector3d mean_neighbour = Eigen::Vector3d::Zero();
      int nn = 0;
      const Point_3 pv = domain.point(v); // a copy: add_vertex may reallocate the points
      for(std::size_t guard = 0; guard <= num_halfedges(domain); ++guard) {
        const Halfedge_index hp = prev(h, domain);            // x -> v
        const C e1 = value(h), e2 = -value(hp);                // v -> p, v -> x
        const auto E1 = domain.point(target(h, domain)) - pv, E2 = domain.point(source(hp, domain)) - pv;
        mean_neighbour += Eigen::Vector3d(E1.x(), E1.y(), E1.z());
        ++nn;
        Eigen::Matrix2d U;
        U << e1.real(), e2.real(), e1.imag(), e2.imag();
        if(std::abs(e1) > 0 && std::abs(e2) > 0 && std::abs(U.determinant()) > 0) {
          if(nj == 0) d0 = e1;
          theta += std::arg(e2 / e1);
          d_end = e2;
          Eigen::Matrix<double, 3, 2> X;
          X << E1.x(), E2.x(), E1.y(), E2.y(), E1.z(), E2.z();
          // the affine map of the first face next to the boundary only: averaging the maps of
          // a fan that folds in space (a sharp edge) would shrink the ghost faces in space and
          // blow up their conformal factor (the thin-plate weight)
          if(nj == 0) J = X * U.inverse();
          ++nj;
        }
        h = opposite(hp, domain); // v -> x
        if(is_border(h, domain)) {
          const auto E = domain.point(target(h, domain)) - pv;
          mean_neighbour += Eigen::Vector3d(E.x(), E.y(), E.z());
          ++nn;
          break;
        }
      }
      C off = 0;
      Eigen::Vector3d q = -mean_neighbour / double(nn); // away from the neighbours when the form gives nothing
      if(nj > 0) {
        const double len = 0.5 * (std::abs(d0) + std::abs(d_end));
        off = len * d0 / std::abs(d0) * std::polar(1.0, CGAL_PI + 0.5 * theta);
        q = J * Eigen::Vector2d(off.real(), off.imag());
      }
      const Vertex_index g = domain.add_vertex(Point_3(pv.x() + q(0), pv.y() + q(1), pv.z() + q(2)));
      ghost_of[v] = g;
      offset[v] = off;
      ++report.ghost_vertices;
    }
    // 2. two faces per boundary edge; the form on new halfedges from the strip's development
    // z(a) = 0, z(b) = w(a->b), z(g_a) = off(a), z(g_b) = w(a->b) + off(b)
    std::map<std::pair<Vertex_index, Vertex_index>, C> developed; // values of new halfedges
    const std::size_t old_halfedges = w.size();
    std::vector<std::pair<Face_index, std::array<C, 3>>> new_faces;
    // the old border halfedges become halfedges of ghost faces: some forms leave them at 0
    for(Halfedge_index hb : border) w[std::size_t(hb)] = -value(opposite(hb, domain));
    for(Halfedge_index hb : border) {
      const Vertex_index a = source(hb, domain), b = target(hb, domain);
      const Vertex_index ga = ghost_of.at(a), gb = ghost_of.at(b);
      const C ab = -value(opposite(hb, domain));
      const C za = 0, zb = ab, zga = offset.at(a), zgb = ab + offset.at(b);
      auto put = [&](Vertex_index s, C zs, Vertex_index t, C zt) {
        developed[{s, t}] = zt - zs;
        developed[{t, s}] = zs - zt;
      };
      put(a, za, b, zb);
      put(b, zb, gb, zgb);
      put(gb, zgb, a, za);
      put(gb, zgb, ga, zga);
      put(ga, zga, a, za);
      const Face_index f1 = domain.add_face(a, b, gb);
      const Face_index f2 = domain.add_face(a, gb, ga);
      if(f1 == Mesh::null_face() || f2 == Mesh::null_face())
        throw Numerical_failure("add_boundary_collar: a ghost face could not be glued at boundary vertex " +
                                std::to_string(std::size_t(a)));
      new_faces.push_back({f1, {{za, zb, zgb}}});
      new_faces.push_back({f2, {{za, zgb, zga}}});
    }
    // 3. the form on the new halfedges (old border halfedges, now inside, keep their values)
    w.resize(num_halfedges(domain), C(0, 0));
    for(Halfedge_index h : halfedges(domain))
      if(std::size_t(h) >= old_halfedges) w[std::size_t(h)] = developed.at({source(h, domain), target(h, domain)});
    form.values = w;
    ghost.resize(num_faces(domain), 1);
    for(const auto& nf : new_faces) {
      const auto& z = nf.second;
      const C e1 = z[1] - z[0], e2 = z[2] - z[0];
      // not counter-clockwise, or so flat (sine of the angle at the boundary vertex below 0.05) that
      // the knot clouds of its vertices would be nearly collinear
      if(!(e1.real() * e2.imag() - e1.imag() * e2.real() > 0.05 * std::abs(e1) * std::abs(e2))) bad_ghosts.push_back(nf.first);
      ++report.ghost_faces;
    }
    ++report.rings;
  }
  form.halfedge_position.clear();
  std::size_t k = 0;
  for(Halfedge_index h : halfedges(domain)) form.halfedge_position.emplace(h, k++);
  // 4. badly developed ghost faces join the cluster they touch, or form new clusters
  report.ghost_faces_in_clusters = internal::add_faces_to_clusters(domain, bad_ghosts, form.clusters);
  return report;
}

} // namespace Manifold_splines
} // namespace CGAL

#endif
