// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_POLYCUBE_DEFORMATION_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_POLYCUBE_DEFORMATION_H

// The deformation of a labeled mesh into its polycube, connectivity fixed: every face's coordinate
// along its label axis is one variable per chart (union–find over (vertex, axis) pairs, so charts are
// exactly planar and boundaries exactly axis-parallel); the other coordinates keep the input's edge
// vectors in the least-squares sense, one sparse system per axis. The chart planes are then quantized
// to the integer lattice (order kept, gap at least one), corners are lattice points, every boundary
// is laid out monotonically between its two corners, and each chart's interior is re-solved with its
// outline fixed (shape-preserving first, a Tutte embedding where that folds, then vertices still
// folding a triangle moved into the kernel of their link).

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Polycube_labeling.h>
#include <CGAL/Manifold_splines/internal/Convex_clipping.h>
#include <CGAL/Manifold_splines/internal/Exact_predicates_2.h>
#include <CGAL/Manifold_splines/internal/Foldover_free_untangling.h>
#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>
#include <CGAL/Manifold_splines/internal/Union_find.h>

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <queue>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

/// The two chart coordinates of a point `p` of a face with label `l`: the two axes other than the
/// label's, in the order that makes (u, v, outward normal) right-handed.
inline std::array<double, 2> polycube_chart_coordinates(int l, const std::array<double, 3>& p)
{
  const int a = polycube_label_axis(l), b = (a + 1) % 3, c = (a + 2) % 3;
  return polycube_label_sign(l) > 0 ? std::array<double, 2>{p[b], p[c]} : std::array<double, 2>{p[c], p[b]};
}

/// Options of the deformation.
struct Polycube_deformation_options
{
  /// lattice units across the largest extent of the unquantized polycube
  int lattice_resolution = 16;
  /// rounds of the rotation-driven deformation that turns every face toward its label's direction
  /// before the snap (0: snap the input directly)
  int alignment_iterations = 20;
};

/// The polycube positions of the vertices of a labeled closed mesh, in lattice units.
class Polycube_deformation
{
public:
  Polycube_deformation(const Indexed_mesh& m, const Polycube_label_graph& G,
                       const Polycube_deformation_options& o = {})
    : m_(m), G_(G), uf_(3 * m.nv), ref_(m.point), pos_(m.nv, {0., 0., 0.})
  {
    align_faces_to_labels(o.alignment_iterations);
    merge_chart_planes();
    std::array<std::vector<double>, 3> x;
    for(int d = 0; d < 3; ++d) x[d] = solve_axis(d, {}, {});
    quantize_planes(x, o.lattice_resolution);
    std::array<std::vector<char>, 3> fixed;
    for(int d = 0; d < 3; ++d) {
      fixed[d].assign(3 * m.nv, 0);
      for(int v = 0; v < m.nv; ++v)
        if(is_plane_[3 * v + d]) fixed[d][root(v, d)] = 1;
    }
    for(int d = 0; d < 3; ++d) x[d] = solve_axis(d, fixed[d], x[d]);  // planes fixed at the lattice
    lay_out_boundaries(x, fixed);
    for(int d = 0; d < 3; ++d) x[d] = solve_axis(d, fixed[d], x[d]);  // outlines fixed as well
    for(int v = 0; v < m.nv; ++v)
      for(int d = 0; d < 3; ++d) pos_[v][d] = x[d][root(v, d)];
    untangle_folded_charts();
  }

  /// position of vertex `v` on the polycube (lattice units; exact integers on chart planes)
  const std::array<double, 3>& position(int v) const { return pos_[v]; }
  const std::vector<std::array<double, 3>>& positions() const { return pos_; }
  /// the chart coordinates of corner `k` of face `f`
  std::array<double, 2> chart_point(int f, int k) const
  {
    return polycube_chart_coordinates(G_.labels()[f], pos_[m_.face_vertex(f, k)]);
  }
  /// exact orientation of face `f` in its chart (+1 positive)
  int face_orientation(int f) const
  {
    const auto a = chart_point(f, 0), b = chart_point(f, 1), c = chart_point(f, 2);
    return orientation(Point2d{a[0], a[1]}, Point2d{b[0], b[1]}, Point2d{c[0], c[1]});
  }
  /// the number of charts re-embedded by Tutte's method because the shape-preserving layout folded
  int number_of_untangled_charts() const { return untangled_; }

private:
  int root(int v, int d) { return int(uf_.find(std::size_t(3 * v + d))); }

  // Local–global iterations (as-rigid-as-possible in spirit): each face's edges are rotated by the
  // smallest rotation taking its current normal to its label's direction, then the positions that fit
  // the rotated edges best are solved for (one factorization, the area-weighted graph Laplacian). The
  // snap then starts from a shape whose chart planes are already ordered as the polycube's, which the
  // input of a curved surface does not give.
  void align_faces_to_labels(int iterations)
  {
    if(iterations <= 0) return;
    std::vector<Eigen::Triplet<double>> T;
    for(int f = 0; f < m_.nf; ++f) {
      const double w = face_area(f);
      for(int k = 0; k < 3; ++k) {
        const int i = m_.face_vertex(f, k), j = m_.face_vertex(f, (k + 1) % 3);
        if(i == 0 || j == 0) { if(i) T.emplace_back(i - 1, i - 1, w); if(j) T.emplace_back(j - 1, j - 1, w); continue; }
        T.emplace_back(i - 1, i - 1, w);
        T.emplace_back(j - 1, j - 1, w);
        T.emplace_back(i - 1, j - 1, -w);
        T.emplace_back(j - 1, i - 1, -w);
      }
    }
    Eigen::SparseMatrix<double> A(m_.nv - 1, m_.nv - 1);  // vertex 0 pinned
    A.setFromTriplets(T.begin(), T.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
    if(solver.info() != Eigen::Success)
      throw Numerical_failure("polycube deformation: the alignment system could not be factorized");
    for(int it = 0; it < iterations; ++it) {
      Eigen::MatrixXd b = Eigen::MatrixXd::Zero(m_.nv - 1, 3);
      for(int f = 0; f < m_.nf; ++f) {
        const double w = face_area(f);
        const auto R = rotation_to_label(f);
        for(int k = 0; k < 3; ++k) {
          const int i = m_.face_vertex(f, k), j = m_.face_vertex(f, (k + 1) % 3);
          Eigen::Vector3d e(ref_[i][0] - ref_[j][0], ref_[i][1] - ref_[j][1], ref_[i][2] - ref_[j][2]);
          const Eigen::Vector3d g = R * e;
          if(i) b.row(i - 1) += w * g.transpose();
          if(j) b.row(j - 1) -= w * g.transpose();
          if(!j && i) b.row(i - 1) += w * Eigen::RowVector3d(ref_[0][0], ref_[0][1], ref_[0][2]);
          if(!i && j) b.row(j - 1) += w * Eigen::RowVector3d(ref_[0][0], ref_[0][1], ref_[0][2]);
        }
      }
      const Eigen::MatrixXd X = solver.solve(b);
      for(int v = 1; v < m_.nv; ++v)
        for(int d = 0; d < 3; ++d) ref_[v][d] = X(v - 1, d);
    }
  }

  // the smallest rotation taking the current normal of face f to its label's direction
  Eigen::Matrix3d rotation_to_label(int f) const
  {
    const auto& a = ref_[m_.face_vertex(f, 0)];
    const auto& b = ref_[m_.face_vertex(f, 1)];
    const auto& c = ref_[m_.face_vertex(f, 2)];
    const Eigen::Vector3d n = (Eigen::Vector3d(b[0] - a[0], b[1] - a[1], b[2] - a[2]))
                                .cross(Eigen::Vector3d(c[0] - a[0], c[1] - a[1], c[2] - a[2]));
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    t[polycube_label_axis(G_.labels()[f])] = polycube_label_sign(G_.labels()[f]);
    if(!(n.norm() > 0)) return Eigen::Matrix3d::Identity();
    return Eigen::Quaterniond::FromTwoVectors(n.normalized(), t).toRotationMatrix();
  }

  void merge_chart_planes()
  {
    is_plane_.assign(3 * m_.nv, 0);
    for(int f = 0; f < m_.nf; ++f) {
      const int a = polycube_label_axis(G_.labels()[f]);
      for(int k = 0; k < 3; ++k) is_plane_[3 * m_.face_vertex(f, k) + a] = 1;
      uf_.unite(3 * m_.face_vertex(f, 0) + a, 3 * m_.face_vertex(f, 1) + a);
      uf_.unite(3 * m_.face_vertex(f, 0) + a, 3 * m_.face_vertex(f, 2) + a);
    }
  }

  // Least squares over the variables (roots) of axis d: per face not of axis d, each edge keeps its
  // input vector, weighted by the square root of the face area. `fixed` variables keep `value`; one
  // variable per otherwise free component is pinned to its input value.
  std::vector<double> solve_axis(int d, const std::vector<char>& fixed, const std::vector<double>& value)
  {
    const int n = 3 * m_.nv;
    std::vector<int> var(n, -1);
    std::vector<double> out = value.empty() ? std::vector<double>(n, 0.) : value;
    std::vector<double> input(n, 0.);
    std::vector<int> count(n, 0);
    for(int v = 0; v < m_.nv; ++v) {
      const int r = root(v, d);
      input[r] += ref_[v][d];
      ++count[r];
    }
    int nvar = 0;
    for(int v = 0; v < m_.nv; ++v) {
      const int r = root(v, d);
      if(var[r] == -1 && !(fixed.size() && fixed[r])) var[r] = nvar++;
      if(count[r]) { input[r] /= count[r] * scale_; count[r] = 0; }
    }
    if(nvar == 0) return out;
    std::vector<Eigen::Triplet<double>> T;
    Eigen::VectorXd b = Eigen::VectorXd::Zero(nvar);
    Union_find comp(nvar);
    for(int f = 0; f < m_.nf; ++f) {
      if(polycube_label_axis(G_.labels()[f]) == d) continue;
      const double w = face_area(f);
      for(int k = 0; k < 3; ++k) {
        const int i = m_.face_vertex(f, k), j = m_.face_vertex(f, (k + 1) % 3);
        const int ri = root(i, d), rj = root(j, d);
        if(ri == rj) continue;
        const double g = (ref_[i][d] - ref_[j][d]) / scale_;  // x_i − x_j should be g
        const int a = var[ri], c = var[rj];
        if(a >= 0) { T.emplace_back(a, a, w); b[a] += w * g; }
        if(c >= 0) { T.emplace_back(c, c, w); b[c] -= w * g; }
        if(a >= 0 && c >= 0) { T.emplace_back(a, c, -w); T.emplace_back(c, a, -w); comp.unite(a, c); }
        if(a >= 0 && c < 0) b[a] += w * out[rj];
        if(c >= 0 && a < 0) b[c] += w * out[ri];
      }
    }
    // a component with no fixed neighbour is pinned at its first variable (translation freedom)
    std::vector<char> anchored(nvar, 0);
    for(int f = 0; f < m_.nf; ++f) {
      if(polycube_label_axis(G_.labels()[f]) == d) continue;
      for(int k = 0; k < 3; ++k) {
        const int ri = root(m_.face_vertex(f, k), d), rj = root(m_.face_vertex(f, (k + 1) % 3), d);
        if(var[ri] >= 0 && var[rj] < 0) anchored[comp.find(var[ri])] = 1;
        if(var[rj] >= 0 && var[ri] < 0) anchored[comp.find(var[rj])] = 1;
      }
    }
    std::vector<int> pinned_root(nvar, -1);
    for(int r = 0; r < n; ++r)
      if(var[r] >= 0 && !anchored[comp.find(var[r])] && pinned_root[comp.find(var[r])] < 0) {
        pinned_root[comp.find(var[r])] = r;
        T.emplace_back(var[r], var[r], 1.0);  // soft pin: x_r ≈ input
        b[var[r]] += input[r];
      }
    Eigen::SparseMatrix<double> A(nvar, nvar);
    A.setFromTriplets(T.begin(), T.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
    if(solver.info() != Eigen::Success)
      throw Numerical_failure("polycube deformation: the least-squares system of axis " + std::to_string(d) +
                              " could not be factorized");
    const Eigen::VectorXd x = solver.solve(b);
    for(int r = 0; r < n; ++r)
      if(var[r] >= 0) out[r] = x[var[r]];
    return out;
  }

  double face_area(int f) const
  {
    const auto& a = m_.point[m_.face_vertex(f, 0)];
    const auto& b = m_.point[m_.face_vertex(f, 1)];
    const auto& c = m_.point[m_.face_vertex(f, 2)];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2], z = u[0] * v[1] - u[1] * v[0];
    return 0.5 * std::sqrt(x * x + y * y + z * z);
  }

  // Plane values to integers, order kept: unit = extent / n for the fewest divisions n that put every
  // plane within 5% of a lattice value and keep apart the planes that must differ (a polycube input
  // comes back exactly), else n = `resolution`; then divided by the common divisor of all the values.
  void quantize_planes(std::array<std::vector<double>, 3>& x, int resolution)
  {
    Plane_order P;
    double extent = 0;
    for(int d = 0; d < 3; ++d) {
      for(int v = 0; v < m_.nv; ++v)
        if(is_plane_[3 * v + d] && root(v, d) == 3 * v + d) P.planes[d].push_back(3 * v + d);
      std::sort(P.planes[d].begin(), P.planes[d].end(), [&](int a, int b) { return x[d][a] < x[d][b]; });
      if(!P.planes[d].empty()) extent = (std::max)(extent, x[d][P.planes[d].back()] - x[d][P.planes[d].front()]);
    }
    if(!(extent > 0)) throw Unsupported_configuration("polycube deformation: all chart planes coincide");
    separation_pairs(x, P);
    resolution = (std::max)(1, resolution);
    std::array<std::vector<long long>, 3> q;
    double unit = extent / resolution;
    for(int n = 1; n <= resolution; ++n) {
      unit = extent / n;
      if(round_planes(x, P, unit, q) || n == resolution) break;
    }
    long long g = 0;
    for(int d = 0; d < 3; ++d)
      for(long long t : q[d]) g = std::gcd(g, t);
    if(g <= 0) g = 1;
    scale_ = unit * double(g);
    for(int d = 0; d < 3; ++d) {
      const double origin = std::round(x[d][P.planes[d].front()] / scale_);
      for(int r = 0; r < 3 * m_.nv; ++r) x[d][r] /= scale_;  // everything in lattice units
      for(std::size_t i = 0; i < P.planes[d].size(); ++i) x[d][P.planes[d][i]] = origin + double(q[d][i] / g);
    }
  }

  struct Plane_order
  {
    std::array<std::vector<int>, 3> planes;              // plane roots per axis, increasing values
    std::array<std::vector<std::vector<int>>, 3> below;  // per axis and plane rank: ranks that must be lower
    std::array<std::vector<int>, 3> order;               // ranks in an order where `below` comes first
  };

  // Along its axis, every boundary runs from one corner to the other in the direction it has on the
  // input (the direction the labeling's corner angles were checked with): the plane through its far
  // corner must be above (or below) the plane through its near one. A cycle of such constraints means
  // no polycube realizes the labeling.
  void separation_pairs(const std::array<std::vector<double>, 3>& x, Plane_order& P)
  {
    std::array<std::vector<int>, 3> rank;
    for(int d = 0; d < 3; ++d) {
      rank[d].assign(3 * m_.nv, -1);
      for(std::size_t i = 0; i < P.planes[d].size(); ++i) rank[d][P.planes[d][i]] = int(i);
      P.below[d].assign(P.planes[d].size(), {});
    }
    for(const auto& B : G_.boundaries()) {
      const int a = polycube_label_axis(G_.chart_label(B.left_chart));
      const int b = polycube_label_axis(G_.chart_label(B.right_chart));
      if(B.closed || a == b) continue;  // reported by the layout
      const int c = 3 - a - b;
      const int p = m_.source(B.halfedges.front()), q = m_.target(B.halfedges.back());
      int i = rank[c][root(p, c)], j = rank[c][root(q, c)];
      if(i < 0 || j < 0 || i == j) continue;  // reported by the layout
      if(m_.point[q][c] < m_.point[p][c]) std::swap(i, j);
      P.below[c][j].push_back(i);
    }
    for(int d = 0; d < 3; ++d) P.order[d] = constraint_order(x, P, d);
  }

  // Kahn's topological order of the ranks of axis d, lowest value first among the ready ones.
  std::vector<int> constraint_order(const std::array<std::vector<double>, 3>& x, const Plane_order& P, int d) const
  {
    const int n = int(P.planes[d].size());
    std::vector<int> indegree(n, 0);
    std::vector<std::vector<int>> above(n);
    for(int j = 0; j < n; ++j)
      for(int i : P.below[d][j]) { ++indegree[j]; above[i].push_back(j); }
    auto later = [&](int a, int b) { return x[d][P.planes[d][a]] > x[d][P.planes[d][b]]; };
    std::priority_queue<int, std::vector<int>, decltype(later)> ready(later);
    for(int i = 0; i < n; ++i)
      if(indegree[i] == 0) ready.push(i);
    std::vector<int> order;
    while(!ready.empty()) {
      const int i = ready.top();
      ready.pop();
      order.push_back(i);
      for(int j : above[i])
        if(--indegree[j] == 0) ready.push(j);
    }
    if(int(order.size()) != n)
      throw Unsupported_configuration("polycube deformation: the directions of the chart boundaries along the " +
                                      std::string(1, char('x' + d)) + " axis contradict each other (no polycube "
                                      "realizes this labeling)");
    return order;
  }

  // Rounds the planes of every axis to multiples of `unit` from the lowest one, raising a plane above
  // those that must be lower; true when no plane had to be raised and every one was within 5%.
  bool round_planes(const std::array<std::vector<double>, 3>& x, const Plane_order& P, double unit,
                    std::array<std::vector<long long>, 3>& q) const
  {
    bool fits = true;
    for(int d = 0; d < 3; ++d) {
      q[d].assign(P.planes[d].size(), 0);
      for(int i : P.order[d]) {
        const double t = (x[d][P.planes[d][i]] - x[d][P.planes[d].front()]) / unit;
        long long r = std::llround(t);
        fits = fits && std::abs(t - double(r)) <= 0.05;
        for(int j : P.below[d][i])
          if(q[d][j] >= r) { r = q[d][j] + 1; fits = false; }
        q[d][i] = r;
      }
    }
    return fits;
  }

  // Every boundary vertex (two plane coordinates) gets its third coordinate by arc length between the
  // two corners of its boundary, so boundaries are monotone and inside their segments.
  void lay_out_boundaries(std::array<std::vector<double>, 3>& x, std::array<std::vector<char>, 3>& fixed)
  {
    for(const auto& B : G_.boundaries()) {
      const int a = polycube_label_axis(G_.chart_label(B.left_chart));
      const int b = polycube_label_axis(G_.chart_label(B.right_chart));
      const int c = 3 - a - b;
      if(B.closed || a == b)
        throw Unsupported_configuration("polycube deformation: a chart boundary without two corners");
      const int p = m_.source(B.halfedges.front()), q = m_.target(B.halfedges.back());
      const double cp = x[c][root(p, c)], cq = x[c][root(q, c)];
      if(cp == cq)
        throw Unsupported_configuration("polycube deformation: a chart boundary collapses to a point at the "
                                        "lattice (its two corners have the same coordinate along its axis)");
      double total = 0;
      for(int h : B.halfedges) total += m_.edge_length(Indexed_mesh::edge(h));
      double run = 0;
      for(std::size_t i = 0; i + 1 < B.halfedges.size(); ++i) {
        run += m_.edge_length(Indexed_mesh::edge(B.halfedges[i]));
        const int v = m_.target(B.halfedges[i]);
        x[c][root(v, c)] = cp + (cq - cp) * (run / total);
        fixed[c][root(v, c)] = 1;
      }
    }
  }

  // Charts with a face of non-positive orientation are re-embedded with uniform (Tutte) weights, the
  // outline kept: bijective when the chart is a convex polygon, and in practice far more robust than
  // the shape-preserving solve near reflex corners; what still folds is untangled. (Mean value
  // weights gave less distorted maps of large meshes but polycube splines with many more folds on
  // coarse ones: 4,097 instead of 37 fold triangles on CGAL's eight.off.)
  void untangle_folded_charts()
  {
    std::vector<int> folded;
    for(int c = 0; c < G_.number_of_charts(); ++c)
      if(chart_is_folded(c)) folded.push_back(c);
    untangled_ = int(folded.size());
    for(int c : folded) tutte_chart(c);
    untangle_vertices(50);
    for(int c : folded)
      if(chart_is_folded(c)) untangle_chart_by_barrier(c);
  }

  // Vertices inside a chart that still fold a triangle move into the kernel of their link (the
  // intersection of the half-planes left of its edges, where every triangle around them is positive),
  // to the centroid of its corners; a few rounds, since a move changes the neighbours' links.
  void untangle_vertices(int rounds)
  {
    for(int r = 0; r < rounds; ++r) {
      std::vector<int> candidates;
      for(int f = 0; f < m_.nf; ++f)
        if(face_orientation(f) <= 0)
          for(int k = 0; k < 3; ++k) candidates.push_back(m_.face_vertex(f, k));
      std::sort(candidates.begin(), candidates.end());
      candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
      bool moved = false;
      for(int v : candidates) moved = move_into_link_kernel(v) || moved;
      if(!moved) return;
    }
  }

  bool move_into_link_kernel(int v)
  {
    const int h0 = m_.vertex_out[v];
    const int c = G_.chart_of_face(m_.face(h0)), l = G_.chart_label(c);
    std::vector<std::pair<Point2d, Point2d>> link;
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    int h = h0;
    do {
      if(G_.chart_of_face(m_.face(h)) != c) return false;  // on the outline: fixed
      const auto a = polycube_chart_coordinates(l, pos_[m_.target(h)]);
      const auto b = polycube_chart_coordinates(l, pos_[m_.target(m_.next(h))]);
      link.push_back({Point2d{a[0], a[1]}, Point2d{b[0], b[1]}});
      for(int d = 0; d < 2; ++d) { lo[d] = (std::min)(lo[d], a[d]); hi[d] = (std::max)(hi[d], a[d]); }
      h = m_.rotate_cw(h);
    } while(h != h0);
    const double w = 10 * (std::max)(hi[0] - lo[0], hi[1] - lo[1]) + 1;
    Convex_polygon<double> K(Point2d{lo[0] - w, lo[1] - w}, Point2d{hi[0] + 2 * w, lo[1] - w},
                             Point2d{lo[0] - w, hi[1] + 2 * w});
    for(const auto& e : link) K.clip(Half_plane<double>(e.first, e.second));
    if(K.empty()) return false;
    const auto p = K.vertex_centroid();
    const int a = polycube_label_axis(l), b = (a + 1) % 3, cc = (a + 2) % 3;
    pos_[v][polycube_label_sign(l) > 0 ? b : cc] = p.x;
    pos_[v][polycube_label_sign(l) > 0 ? cc : b] = p.y;
    return true;
  }

  // all faces around vertex v belong to chart c
  bool inside_chart(int v, int c) const
  {
    int h = m_.vertex_out[v];
    const int h0 = h;
    do {
      if(G_.chart_of_face(m_.face(h)) != c) return false;
      h = m_.rotate_cw(h);
    } while(h != h0);
    return true;
  }

  bool chart_is_folded(int c) const
  {
    for(int f : G_.chart_faces(c))
      if(face_orientation(f) <= 0) return true;
    return false;
  }

  // The chart's inner vertices minimize a barrier energy that keeps each triangle close to its input
  // shape (scaled to the area it covers) and goes to infinity as a triangle degenerates; it does not
  // need the convex outline Tutte's theorem does, so it unfolds charts with reflex corners. Folds are
  // local (next to reflex corners and thin parts), so windows of growing width around them are
  // untangled first, the rest of the chart held fixed: the cost of a round is that of the window,
  // not of the chart. The whole chart is the last window.
  // The whole chart's run is first given up when it stalls too (typically on a last few folds,
  // which the windows of the second pass then remove).
  void untangle_chart_by_barrier(int c)
  {
    for(int pass = 0; pass < 2; ++pass) {
      for(int rings : {4, 12, 36}) {
        std::vector<int> window = folded_window(c, rings);
        if(window.empty()) return;
        if(window.size() * 2 > G_.chart_faces(c).size()) break;
        untangle_window(c, window, true, 0);
      }
      if(chart_is_folded(c)) untangle_window(c, G_.chart_faces(c), pass == 0, pass == 0 ? 10 : 0);
    }
  }

  // the faces of chart c within `rings` vertex rings of its folded faces
  std::vector<int> folded_window(int c, int rings) const
  {
    std::vector<int> window;
    std::vector<char> in(m_.nf, 0), seen(m_.nv, 0);
    for(int f : G_.chart_faces(c))
      if(face_orientation(f) <= 0) { in[f] = 1; window.push_back(f); }
    std::size_t begin = 0;
    for(int r = 0; r < rings && begin < window.size(); ++r) {
      const std::size_t end = window.size();
      for(std::size_t i = begin; i < end; ++i)
        for(int k = 0; k < 3; ++k) {
          const int v = m_.face_vertex(window[i], k);
          if(seen[v]) continue;
          seen[v] = 1;
          const int h0 = m_.vertex_out[v];
          int h = h0;
          do {
            const int f = m_.face(h);
            if(!in[f] && G_.chart_of_face(f) == c) { in[f] = 1; window.push_back(f); }
            h = m_.rotate_cw(h);
          } while(h != h0);
        }
      begin = end;
    }
    return window;
  }

  // every face around vertex v is in the window (`in` marks the window's faces)
  bool inside_window(int v, const std::vector<char>& in) const
  {
    const int h0 = m_.vertex_out[v];
    int h = h0;
    do {
      if(!in[m_.face(h)]) return false;
      h = m_.rotate_cw(h);
    } while(h != h0);
    return true;
  }

  // the barrier untangling of the faces `window` of chart c, vertices on the window's outline fixed;
  // given up when it stalls if `may_stall`, stopped once at most `enough_inverted` are left if > 0
  void untangle_window(int c, const std::vector<int>& window, bool may_stall, std::size_t enough_inverted)
  {
    const int l = G_.chart_label(c);
    Untangling_problem p;
    std::vector<char> in(m_.nf, 0);
    for(int f : window) in[f] = 1;
    std::map<int, int> local;
    std::vector<int> global;
    double input_area = 0, chart_area = 0;
    for(int f : window) {
      std::array<int, 3> t;
      for(int k = 0; k < 3; ++k) {
        const int v = m_.face_vertex(f, k);
        auto it = local.find(v);
        if(it == local.end()) {
          it = local.emplace(v, int(global.size())).first;
          global.push_back(v);
          p.position.push_back(polycube_chart_coordinates(l, pos_[v]));
          p.fixed.push_back(inside_window(v, in) ? 0 : 1);
        }
        t[k] = it->second;
      }
      p.triangles.push_back(t);
      p.reference.push_back(flattened_input_triangle(f));
      const auto& r = p.reference.back();
      input_area += 0.5 * ((r[1][0] - r[0][0]) * (r[2][1] - r[0][1]) - (r[1][1] - r[0][1]) * (r[2][0] - r[0][0]));
      const auto a = chart_point(f, 0), b = chart_point(f, 1), d = chart_point(f, 2);
      chart_area += 0.5 * ((b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]));
    }
    if(!(input_area > 0) || !(chart_area > 0)) return;
    const double s = std::sqrt(chart_area / input_area);
    for(auto& r : p.reference)
      for(auto& q : r) { q[0] *= s; q[1] *= s; }
    // the barrier method needs more rounds on large problems (60 rounds leave ~8% of a 20k-triangle
    // chart folded where 400 unfold all but a few)
    untangle_triangulation_2(p, (std::max)(60, int(p.triangles.size()) / 50), 200, may_stall ? 8 : 0, enough_inverted);
    const int a = polycube_label_axis(l), b = (a + 1) % 3, cc = (a + 2) % 3;
    for(std::size_t i = 0; i < global.size(); ++i) {
      if(p.fixed[i]) continue;
      pos_[global[i]][polycube_label_sign(l) > 0 ? b : cc] = p.position[i][0];
      pos_[global[i]][polycube_label_sign(l) > 0 ? cc : b] = p.position[i][1];
    }
  }

  // face f of the input laid flat, counterclockwise, with its edge lengths
  std::array<std::array<double, 2>, 3> flattened_input_triangle(int f) const
  {
    const auto& A = m_.point[m_.face_vertex(f, 0)];
    const auto& B = m_.point[m_.face_vertex(f, 1)];
    const auto& C = m_.point[m_.face_vertex(f, 2)];
    const double u[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]}, v[3] = {C[0] - A[0], C[1] - A[1], C[2] - A[2]};
    const double lu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    const double dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    const double x = lu > 0 ? dot / lu : 0;
    const double y = lu > 0 ? 2 * face_area(f) / lu : 0;
    return {{{0., 0.}, {lu, 0.}, {x, y}}};
  }

  void tutte_chart(int c)
  {
    const int l = G_.chart_label(c), a = polycube_label_axis(l);
    std::vector<int> local(m_.nv, -1), interior;
    for(int f : G_.chart_faces(c))
      for(int k = 0; k < 3; ++k) {
        const int v = m_.face_vertex(f, k);
        if(local[v] != -1) continue;
        const bool inside = inside_chart(v, c);
        local[v] = inside ? int(interior.size()) : -2;
        if(inside) interior.push_back(v);
      }
    if(interior.empty()) return;
    const int n = int(interior.size());
    std::vector<Eigen::Triplet<double>> T;
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 3);
    for(int i = 0; i < n; ++i) {
      const int v = interior[i];
      int h = m_.vertex_out[v], deg = 0;
      const int h0 = h;
      do {
        const int u = m_.target(h);
        ++deg;
        if(local[u] >= 0) T.emplace_back(i, local[u], -1.);
        else for(int d = 0; d < 3; ++d) rhs(i, d) += pos_[u][d];
        h = m_.rotate_cw(h);
      } while(h != h0);
      T.emplace_back(i, i, double(deg));
    }
    Eigen::SparseMatrix<double> A(n, n);
    A.setFromTriplets(T.begin(), T.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
    if(solver.info() != Eigen::Success) throw Numerical_failure("polycube deformation: Tutte system failed");
    const Eigen::MatrixXd X = solver.solve(rhs);
    for(int i = 0; i < n; ++i)
      for(int d = 0; d < 3; ++d)
        if(d != a) pos_[interior[i]][d] = X(i, d);
  }

  const Indexed_mesh& m_;
  const Polycube_label_graph& G_;
  Union_find uf_;
  std::vector<char> is_plane_;
  std::vector<std::array<double, 3>> ref_;  // the shape the snap starts from
  std::vector<std::array<double, 3>> pos_;
  double scale_ = 1;
  int untangled_ = 0;
};

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_POLYCUBE_DEFORMATION_H
