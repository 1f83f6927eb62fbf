// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later

/// \file Polycube_torus_route.h
/// The genus-1 route of the polycube-splines paper through a given polycube P: a holomorphic 1-form
/// on M and one on P develop both onto the plane, where they are tori ℂ/Λ_M and ℂ/Λ_P; the real-linear
/// map sending the period lattice Λ_M onto Λ_P, translated so that a landmark of M goes to its
/// landmark of P, composes into a map M → P. As on the sphere route, each face of M takes the label
/// of the face of P holding the image of its centroid, each vertex its image on P, and
/// `CGAL::Manifold_splines::Polycube_map` builds the map from them. A separate header, since it needs the 1-form stage
/// of the package.

#ifndef CGAL_MANIFOLD_SPLINES_POLYCUBE_TORUS_ROUTE_H
#define CGAL_MANIFOLD_SPLINES_POLYCUBE_TORUS_ROUTE_H

#include <CGAL/Manifold_splines/Holomorphic_one_form.h>
#include <CGAL/Manifold_splines/Polycube_map.h>
#include <CGAL/Manifold_splines/internal/Polycube_sphere_route.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

using Cplx = std::complex<double>;

/// A torus developed onto the plane: every face's corners in one chart of the universal cover, the
/// shift from a face's chart to its neighbour's across each halfedge, and a reduced basis of the
/// period lattice (counterclockwise, |ω1| ≤ |ω2|).
struct Developed_torus
{
  std::vector<std::array<Cplx, 3>> corner;  // per face
  std::vector<Cplx> shift;                   // per halfedge h: chart of face(h^1) minus chart of face(h)
  Cplx omega1, omega2;
};

inline double cross2(Cplx a, Cplx b) { return a.real() * b.imag() - a.imag() * b.real(); }

// The nearest lattice point to z in the basis (w1, w2).
inline Cplx nearest_lattice_point(Cplx z, Cplx w1, Cplx w2)
{
  const double det = cross2(w1, w2);
  const double a = std::round(cross2(z, w2) / det), b = std::round(cross2(w1, z) / det);
  return a * w1 + b * w2;
}

/// Develops the closed genus-1 mesh `m` with the edge values `w` of a closed 1-form (on halfedge 2e):
/// faces in breadth-first order, each laid out from its parent across their common edge. The shifts
/// across the edges left out of that tree generate the period lattice, reduced by Gauss's algorithm.
inline Developed_torus develop_torus(const Indexed_mesh& m, const Eigen::VectorXcd& w)
{
  auto form = [&](int h) { return (h & 1) ? -w[h >> 1] : w[h >> 1]; };
  Developed_torus T;
  T.corner.assign(m.nf, {Cplx(), Cplx(), Cplx()});
  T.shift.assign(2 * m.ne, Cplx());
  std::vector<char> done(m.nf, 0);
  std::vector<int> queue{0};
  done[0] = 1;
  T.corner[0][1] = form(m.face_he[0][0]);
  T.corner[0][2] = T.corner[0][1] + form(m.face_he[0][1]);
  for(std::size_t i = 0; i < queue.size(); ++i) {
    const int f = queue[i];
    for(int k = 0; k < 3; ++k) {
      const int h = m.face_he[f][k], g = m.face(h ^ 1);
      if(g < 0 || done[g]) continue;
      done[g] = 1;
      queue.push_back(g);
      int j = 0;  // the corner of g where h^1 starts (= target of h)
      while(m.face_he[g][j] != (h ^ 1)) ++j;
      T.corner[g][j] = T.corner[f][(k + 1) % 3];
      T.corner[g][(j + 1) % 3] = T.corner[f][k];
      T.corner[g][(j + 2) % 3] = T.corner[g][(j + 1) % 3] + form(m.face_he[g][(j + 1) % 3]);
    }
  }
  std::vector<Cplx> periods;
  for(int f = 0; f < m.nf; ++f)
    for(int k = 0; k < 3; ++k) {
      const int h = m.face_he[f][k], g = m.face(h ^ 1);
      int j = 0;
      while(m.face_he[g][j] != (h ^ 1)) ++j;
      T.shift[h] = T.corner[g][(j + 1) % 3] - T.corner[f][k];  // the source of h, in both charts
      if(std::abs(T.shift[h]) > 1e-9 * std::abs(T.corner[f][1] - T.corner[f][0])) periods.push_back(T.shift[h]);
    }
  if(periods.empty()) throw Numerical_failure("torus route: the 1-form has no periods (it is exact)");
  // a basis: the shortest period, then the shortest one independent of it, then Gauss reduction
  Cplx a = periods.front();
  for(Cplx p : periods)
    if(std::abs(p) < std::abs(a)) a = p;
  Cplx b = 0;
  for(Cplx p : periods)
    if(std::abs(cross2(a, p)) > 1e-6 * std::norm(a) && (b == Cplx(0) || std::abs(p) < std::abs(b))) b = p;
  if(b == Cplx(0)) throw Numerical_failure("torus route: the periods of the 1-form span a line, not a lattice");
  for(int it = 0; it < 100; ++it) {
    if(std::abs(b) < std::abs(a)) std::swap(a, b);
    const double t = std::round((a.real() * b.real() + a.imag() * b.imag()) / std::norm(a));
    if(t == 0) break;
    b -= t * a;
  }
  if(cross2(a, b) < 0) b = -b;
  T.omega1 = a;
  T.omega2 = b;
  return T;
}

/// The face of the developed torus holding the point z (in the chart of face `start`), walking
/// across edges (the point shifted into each new face's chart); `z` is moved into that face's chart.
inline int locate_on_torus(const Indexed_mesh& m, const Developed_torus& T, Cplx& z, int start)
{
  int f = start;
  const Cplx c = (T.corner[f][0] + T.corner[f][1] + T.corner[f][2]) / 3.;
  z -= nearest_lattice_point(z - c, T.omega1, T.omega2);
  for(int step = 0; step < 4 * m.nf; ++step) {
    int exit = -1;
    for(int k = 0; k < 3 && exit < 0; ++k)
      if(cross2(T.corner[f][(k + 1) % 3] - T.corner[f][k], z - T.corner[f][k]) < 0) exit = k;
    if(exit < 0) return f;
    const int h = m.face_he[f][exit];
    z += T.shift[h];
    f = m.face(h ^ 1);
  }
  throw Numerical_failure("torus route: the point location on P's developed torus did not converge");
}

// The point of P's face g at z (in g's chart), by barycentric coordinates in the developed triangle.
inline std::array<double, 3> point_on_developed_face(const Triangulated_polycube& P, const Developed_torus& T, int g, Cplx z)
{
  const auto& C = T.corner[g];
  const double area = cross2(C[1] - C[0], C[2] - C[0]);
  std::array<double, 3> q{0, 0, 0};
  for(int k = 0; k < 3; ++k) {
    const double b = (std::max)(0., cross2(C[(k + 2) % 3] - C[(k + 1) % 3], z - C[(k + 1) % 3]) / area);
    for(int d = 0; d < 3; ++d) q[d] += b * P.mesh.point[P.mesh.face_vertex(g, k)][d];
  }
  return q;
}

// The real-linear map x ↦ p x + q conj(x) sending u1, u2 to v1, v2.
struct Real_linear_map
{
  Cplx p, q;
  Cplx operator()(Cplx x) const { return p * x + q * std::conj(x); }
};

inline Real_linear_map real_linear_map(Cplx u1, Cplx u2, Cplx v1, Cplx v2)
{
  // p u + q ū = v for the two pairs: a 2x2 complex system
  const Cplx det = u1 * std::conj(u2) - std::conj(u1) * u2;
  return {(v1 * std::conj(u2) - std::conj(u1) * v2) / det, (u1 * v2 - v1 * u2) / det};
}

} // namespace internal

/// \ingroup PkgManifoldSplinesPolycube
/// Prepares the genus-1 route through a given polycube: for the closed genus-1 mesh `tm` and the
/// genus-1 polycube P in `options.polycube_points` / `polycube_faces` with at least one landmark,
/// fills `options.labels` and `options.guide_points` so that `CGAL::Manifold_splines::Polycube_map(tm, options)` builds
/// the map (its report's route is `torus`). Among the lattice maps Λ_M → Λ_P (a reduced basis of Λ_M
/// onto `γ` applied to one of Λ_P, `γ` in SL(2, ℤ) with entries in −2..2) the one that puts the
/// landmarks closest to their targets is taken (with one landmark, the one closest to conformal).
/// Named parameters: `vertex_point_map`.
/// \throws Invalid_input (bad P or landmarks, genus not 1), Numerical_failure (a 1-form stage failed)
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
void prepare_polycube_torus_route(const TriangleMesh& tm, Polycube_map_options& options,
                                  const NamedParameters& np = parameters::default_values())
{
  using namespace internal;
  Triangulated_polycube P = triangulate_given_polycube(options.polycube_points, options.polycube_faces);
  if(P.mesh.nv - P.mesh.ne + P.mesh.nf != 0)
    throw Invalid_input("torus route: the given polycube P has Euler characteristic " +
                        std::to_string(P.mesh.nv - P.mesh.ne + P.mesh.nf) + ", not 0 (genus 1)");
  if(options.landmarks.empty()) throw Invalid_input("torus route: at least one landmark is needed");
  refine_polycube(P, (std::max)(2000, (std::min)(int(num_faces(tm)), 50000)));
  using Polycube_mesh = CGAL::Surface_mesh<CGAL::Epick::Point_3>;
  Polycube_mesh pm;
  for(const auto& p : P.mesh.point) pm.add_vertex(CGAL::Epick::Point_3(p[0], p[1], p[2]));
  for(int f = 0; f < P.mesh.nf; ++f)
    pm.add_face(typename Polycube_mesh::Vertex_index(P.mesh.face_vertex(f, 0)),
                typename Polycube_mesh::Vertex_index(P.mesh.face_vertex(f, 1)),
                typename Polycube_mesh::Vertex_index(P.mesh.face_vertex(f, 2)));
  Holomorphic_one_form_options fo;
  fo.throw_on_failed_zero_check = false;  // genus 1: no zeros to check
  fo.intrinsic_delaunay_repair = false;   // the developed faces must be the mesh's own
  const CGAL::Holomorphic_one_form<TriangleMesh> form_m(tm, fo, np);
  const CGAL::Holomorphic_one_form<Polycube_mesh> form_p(pm, fo);
  const Indexed_mesh& m = form_m.shared_index()->mesh;
  const Indexed_mesh& q = form_p.shared_index()->mesh;
  const Developed_torus TM = develop_torus(m, form_m.omega_values()), TP = develop_torus(q, form_p.omega_values());
  // M's developed position of every vertex, from the first face that holds it
  std::vector<Cplx> zm(m.nv);
  for(int f = m.nf - 1; f >= 0; --f)
    for(int k = 0; k < 3; ++k) zm[m.face_vertex(f, k)] = TM.corner[f][k];
  // (local vertex of M, vertex of P)
  const std::vector<std::pair<int, int>> marks =
    local_landmarks(tm, *form_m.shared_index(), options.landmarks, options.polycube_points.size());
  std::vector<Cplx> zp(q.nv);
  for(int f = q.nf - 1; f >= 0; --f)
    for(int k = 0; k < 3; ++k) zp[q.face_vertex(f, k)] = TP.corner[f][k];
  // the lattice map that fits the landmarks best
  Real_linear_map best{};
  double best_score = std::numeric_limits<double>::infinity();
  for(int a = -2; a <= 2; ++a)
    for(int b = -2; b <= 2; ++b)
      for(int c = -2; c <= 2; ++c)
        for(int d = -2; d <= 2; ++d) {
          if(a * d - b * c != 1) continue;
          const Real_linear_map A = real_linear_map(TM.omega1, TM.omega2, double(a) * TP.omega1 + double(c) * TP.omega2,
                                                    double(b) * TP.omega1 + double(d) * TP.omega2);
          double score = 0;
          const Cplx shift = zp[marks[0].second] - A(zm[marks[0].first]);
          for(std::size_t k = 1; k < marks.size(); ++k) {
            const Cplx r = A(zm[marks[k].first]) + shift - zp[marks[k].second];
            score += std::norm(r - nearest_lattice_point(r, TP.omega1, TP.omega2));
          }
          // ties (one landmark) go to the map closest to conformal: smallest |q| / |p|
          score = score / std::norm(TP.omega1) + 1e-6 * std::abs(A.q) / std::abs(A.p);
          if(std::abs(A.q) >= std::abs(A.p)) continue;  // orientation reversing
          if(score < best_score) { best_score = score; best = A; }
        }
  if(!std::isfinite(best_score)) throw Numerical_failure("torus route: no orientation-preserving lattice map");
  const Cplx shift = zp[marks[0].second] - best(zm[marks[0].first]);
  // labels of the faces of M and positions of its vertices on P, faces in breadth-first order
  options.labels.assign(m.nf, 0);
  options.guide_points.assign(m.nv, {0., 0., 0.});
  std::vector<char> placed(m.nv, 0), seen(m.nf, 0);
  std::vector<int> queue{0}, start(m.nf, 0);
  seen[0] = 1;
  for(std::size_t i = 0; i < queue.size(); ++i) {
    const int f = queue[i];
    Cplx z = best((TM.corner[f][0] + TM.corner[f][1] + TM.corner[f][2]) / 3.) + shift;
    const int g = locate_on_torus(q, TP, z, start[f]);
    options.labels[f] = P.labels[g];
    for(int k = 0; k < 3; ++k) {
      const int v = m.face_vertex(f, k);
      if(placed[v]) continue;
      placed[v] = 1;
      Cplx w = best(TM.corner[f][k]) + shift;
      const int h = locate_on_torus(q, TP, w, g);
      options.guide_points[v] = point_on_developed_face(P, TP, h, w);
    }
    for(int k = 0; k < 3; ++k) {
      const int n = m.face(m.face_he[f][k] ^ 1);
      if(n >= 0 && !seen[n]) { seen[n] = 1; start[n] = g; queue.push_back(n); }
    }
  }
}

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_POLYCUBE_TORUS_ROUTE_H
