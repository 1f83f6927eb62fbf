// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_LEAST_SQUARES_CONFORMAL_MAP_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_LEAST_SQUARES_CONFORMAL_MAP_H

/// \file Least_squares_conformal_map.h
/// The least-squares conformal map of a topological disk, solved directly (internal).

#include <CGAL/Manifold_splines/Coordinate_normalization.h>
#include <CGAL/Manifold_splines/Exceptions.h>

#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>
#include <boost/graph/graph_traits.hpp>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <cmath>
#include <complex>
#include <map>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

// Least-squares conformal map (Lévy et al. 2002) of a topological disk, solved directly (sparse
// LDLT of the normal equations, two boundary vertices pinned): the residual of a face is
// sum_k W_k z_k with W_k the opposite edge of its flattened triangle over sqrt(2 area), zero exactly
// for holomorphic maps, so a planar disk is mapped by an exact similarity. (CGAL's
// LSCM_parameterizer_3 solves the same system iteratively, which leaves a residual of ~1e-7.)
template <class TriangleMesh>
std::map<typename boost::graph_traits<TriangleMesh>::vertex_descriptor, std::complex<double>>
least_squares_conformal_map(const TriangleMesh& tm)
{
  typedef boost::graph_traits<TriangleMesh> GT;
  typedef typename GT::vertex_descriptor vertex_descriptor;
  const auto vpm = get(CGAL::vertex_point, tm);
  std::map<vertex_descriptor, int> id;
  std::vector<Eigen::Vector3d> pos;
  std::vector<std::array<double, 3>> input;
  for(vertex_descriptor v : vertices(tm)) {
    id.emplace(v, int(input.size()));
    input.push_back(coordinates_of(get(vpm, v)));
  }
  // in the unit box, like the other routes: areas neither overflow nor underflow
  require_coordinates_within_limit(input, "least_squares_conformal_map");
  const Coordinate_normalization unit = coordinate_normalization(input);
  for(const auto& p : input) {
    const std::array<double, 3> q = unit.to_unit(p);
    pos.emplace_back(q[0], q[1], q[2]);
  }
  // pins: a boundary vertex and the boundary vertex farthest from it
  int p0 = -1, p1 = -1;
  std::vector<int> border;
  for(auto h : halfedges(tm))
    if(is_border(h, tm)) border.push_back(id.at(target(h, tm)));
  if(border.size() < 2) throw Invalid_input("least_squares_conformal_map: the mesh has no boundary");
  p0 = border.front();
  double far = -1;
  for(int v : border)
    if((pos[std::size_t(v)] - pos[std::size_t(p0)]).norm() > far) {
      far = (pos[std::size_t(v)] - pos[std::size_t(p0)]).norm();
      p1 = v;
    }
  const int n = int(pos.size());
  std::vector<int> unknown(std::size_t(n), -1);
  int nu = 0;
  for(int v = 0; v < n; ++v)
    if(v != p0 && v != p1) unknown[std::size_t(v)] = nu++;
  const std::complex<double> z0(0, 0), z1(far, 0);
  std::vector<Eigen::Triplet<double>> trip;
  std::vector<double> rhs;
  int row = 0;
  for(auto f : faces(tm)) {
    std::array<int, 3> c;
    int m = 0;
    for(auto v : CGAL::vertices_around_face(halfedge(f, tm), tm)) c[std::size_t(m++)] = id.at(v);
    const Eigen::Vector3d a = pos[std::size_t(c[1])] - pos[std::size_t(c[0])], b = pos[std::size_t(c[2])] - pos[std::size_t(c[0])];
    const double la = a.norm(), area2 = a.cross(b).norm();
    if(!(la > 0) || !(area2 > 0)) continue; // validated input has no degenerate face
    const Eigen::Vector3d e1 = a / la, e2 = (a.cross(b)).cross(a).normalized();
    const std::array<std::complex<double>, 3> zeta{{{0, 0}, {la, 0}, {b.dot(e1), b.dot(e2)}}};
    const double s = 1 / std::sqrt(area2);
    std::array<std::complex<double>, 3> W;
    for(int k = 0; k < 3; ++k) W[std::size_t(k)] = s * (zeta[std::size_t((k + 2) % 3)] - zeta[std::size_t((k + 1) % 3)]);
    // real and imaginary rows of sum_k W_k (u_k + i v_k)
    double r_re = 0, r_im = 0;
    for(int k = 0; k < 3; ++k) {
      const int v = c[std::size_t(k)];
      const double wr = W[std::size_t(k)].real(), wi = W[std::size_t(k)].imag();
      if(unknown[std::size_t(v)] >= 0) {
        const int j = unknown[std::size_t(v)];
        trip.emplace_back(row, 2 * j, wr);
        trip.emplace_back(row, 2 * j + 1, -wi);
        trip.emplace_back(row + 1, 2 * j, wi);
        trip.emplace_back(row + 1, 2 * j + 1, wr);
      } else {
        const std::complex<double> z = v == p0 ? z0 : z1;
        const std::complex<double> wz = W[std::size_t(k)] * z;
        r_re -= wz.real();
        r_im -= wz.imag();
      }
    }
    rhs.push_back(r_re);
    rhs.push_back(r_im);
    row += 2;
  }
  Eigen::SparseMatrix<double> A(row, 2 * nu);
  A.setFromTriplets(trip.begin(), trip.end());
  const Eigen::SparseMatrix<double> N = Eigen::SparseMatrix<double>(A.transpose()) * A;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(N);
  if(ldlt.info() != Eigen::Success) throw Numerical_failure("least_squares_conformal_map: the normal equations could not be factored");
  const Eigen::VectorXd x = ldlt.solve(Eigen::SparseMatrix<double>(A.transpose()) * Eigen::Map<const Eigen::VectorXd>(rhs.data(), row));
  if(!x.allFinite()) throw Numerical_failure("least_squares_conformal_map: the solve produced non-finite coordinates");
  std::map<vertex_descriptor, std::complex<double>> out;
  for(const auto& kv : id) {
    const int v = kv.second;
    out[kv.first] = v == p0 ? z0 : v == p1 ? z1 : std::complex<double>(x(2 * unknown[std::size_t(v)]), x(2 * unknown[std::size_t(v)] + 1));
  }
  return out;
}

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_LEAST_SQUARES_CONFORMAL_MAP_H
