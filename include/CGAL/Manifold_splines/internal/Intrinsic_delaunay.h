// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_INTRINSIC_DELAUNAY_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_INTRINSIC_DELAUNAY_H

/// \file Intrinsic_delaunay.h
/// Intrinsic Delaunay triangulation by edge flips (Bobenko–Springborn): same vertices and the same
/// flat cone metric as the input, edges flipped until every interior edge has `cot α + cot β ≥ 0`,
/// so the cotan Laplacian has non-negative weights (discrete maximum principle). Closed 1-forms are
/// carried along every flip (the new diagonal gets the sum along two quad edges), so a cocycle of
/// the input is exactly a cocycle of the intrinsic triangulation and vice versa.

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>

#include <Eigen/Core>

#include <cmath>
#include <deque>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

struct Intrinsic_delaunay
{
  Indexed_mesh t;            // connectivity of the intrinsic triangulation (same vertex and edge count)
  std::vector<double> len;   // intrinsic edge lengths
  Eigen::MatrixXd forms;     // ne × k values of the carried closed forms (canonical orientation of t)
  std::size_t flips = 0;

  /// cot of the angle opposite the edge of length c in a triangle of lengths a, b, c
  static double cot_opposite(double a, double b, double c)
  {
    // 4A by the numerically stable Heron formula
    double x = a, y = b, z = c;
    if(x < y) std::swap(x, y);
    if(y < z) std::swap(y, z);
    if(x < y) std::swap(x, y);
    const double p = (x + (y + z)) * (z - (x - y)) * (z + (x - y)) * (x + (y - z));
    const double four_area = p > 0 ? std::sqrt(p) : 0.;
    return (a * a + b * b - c * c) / four_area;
  }

  double halfedge_cot(int h) const // cot of the angle opposite h in face(h)
  {
    const int h1 = t.next(h), h2 = t.next(h1);
    return cot_opposite(len[h1 >> 1], len[h2 >> 1], len[h >> 1]);
  }

  double weight(int e) const
  {
    double w = 0;
    if(t.face(2 * e) >= 0) w += 0.5 * halfedge_cot(2 * e);
    if(t.face(2 * e + 1) >= 0) w += 0.5 * halfedge_cot(2 * e + 1);
    return w;
  }

  std::vector<double> weights() const
  {
    std::vector<double> w(t.ne);
    for(int e = 0; e < t.ne; ++e) w[e] = weight(e);
    return w;
  }

  double value(int k, int h) const { return (h & 1) ? -forms(h >> 1, k) : forms(h >> 1, k); }

  void flip(int e)
  {
    const int h = 2 * e, o = 2 * e + 1;
    const int f0 = t.face(h), f1 = t.face(o);
    const int h1 = t.next(h), h2 = t.next(h1); // b→c, c→a
    const int o1 = t.next(o), o2 = t.next(o1); // a→d, d→b
    const int a = t.source(h), b = t.target(h), c = t.target(h1), d = t.target(o1);
    // new length |cd| in the quad unfolded along ab
    const double lab = len[e], lbc = len[h1 >> 1], lca = len[h2 >> 1], lad = len[o1 >> 1], ldb = len[o2 >> 1];
    const double cx = (lab * lab + lca * lca - lbc * lbc) / (2 * lab);
    const double cy = std::sqrt(std::max(0., lca * lca - cx * cx));
    const double dx = (lab * lab + lad * lad - ldb * ldb) / (2 * lab);
    const double dy = -std::sqrt(std::max(0., lad * lad - dx * dx));
    const double lcd = std::sqrt((cx - dx) * (cx - dx) + (cy - dy) * (cy - dy));
    // carried forms: h becomes d→c, its value −(ω(c→a) + ω(a→d))
    for(int k = 0; k < forms.cols(); ++k) forms(e, k) = -(value(k, h2) + value(k, o1));
    len[e] = lcd;
    t.he_target[h] = c;
    t.he_target[o] = d;
    t.he_next[h2] = o1; t.he_next[o1] = h; t.he_next[h] = h2;
    t.he_next[o2] = h1; t.he_next[h1] = o; t.he_next[o] = o2;
    t.he_face[h2] = f0; t.he_face[o1] = f0; t.he_face[h] = f0;
    t.he_face[o2] = f1; t.he_face[h1] = f1; t.he_face[o] = f1;
    t.face_he[f0] = {h2, o1, h};
    t.face_he[f1] = {o2, h1, o};
    if(t.vertex_out[a] == h) t.vertex_out[a] = o1;
    if(t.vertex_out[b] == o) t.vertex_out[b] = h1;
    ++flips;
  }

  /// Flips `mesh` (with forms `x`, ne × k) to the intrinsic Delaunay triangulation of its metric, or,
  /// with `mollification = δ > 0`, of the mollified metric `l_e + δ·mean(l)` (Sharp–Crane intrinsic
  /// mollification: every triangle moves towards equilateral, so sliver and spike triangles lose
  /// their extreme angles while the connectivity and the closed forms stay those of the mesh).
  void compute(const Indexed_mesh& mesh, const Eigen::MatrixXd& x, double mollification = 0)
  {
    t = mesh;
    forms = x;
    len.resize(t.ne);
    for(int e = 0; e < t.ne; ++e) len[e] = mesh.edge_length(e);
    if(mollification > 0 && t.ne > 0)
    {
      double mean = 0;
      for(double l : len) mean += l;
      mean /= double(t.ne);
      for(double& l : len) l += mollification * mean;
    }
    std::deque<int> q;
    std::vector<char> queued(t.ne, 1);
    for(int e = 0; e < t.ne; ++e) q.push_back(e);
    const std::size_t cap = 100 * std::size_t(t.ne) + 1000;
    while(!q.empty())
    {
      const int e = q.front();
      q.pop_front();
      queued[e] = 0;
      if(t.is_border_edge(e) || t.face(2 * e) == t.face(2 * e + 1)) continue;
      // non-Delaunay (beyond round-off): the two opposite angles sum to more than π
      if(!(halfedge_cot(2 * e) + halfedge_cot(2 * e + 1) < -1e-12)) continue;
      if(flips > cap) throw Numerical_failure("intrinsic Delaunay flips do not terminate");
      const int quad[4] = {t.next(2 * e) >> 1, t.next(t.next(2 * e)) >> 1, t.next(2 * e + 1) >> 1,
                           t.next(t.next(2 * e + 1)) >> 1};
      flip(e);
      for(int g : quad)
        if(!queued[g]) { queued[g] = 1; q.push_back(g); }
    }
  }
};

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_INTRINSIC_DELAUNAY_H
