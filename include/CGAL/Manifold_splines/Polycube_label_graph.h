// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_POLYCUBE_LABEL_GRAPH_H
#define CGAL_MANIFOLD_SPLINES_POLYCUBE_LABEL_GRAPH_H

/// \file Polycube_label_graph.h
/// The six polycube labels `0..5 = +X, −X, +Y, −Y, +Z, −Z` and the graph a labeling of a closed
/// triangle mesh defines: its charts (connected sets of faces with one label, the faces of the
/// polycube to be), the boundaries between them and the corners where three or more meet. The
/// labeling (`Polycube_labeling.h`) checks its rules on this graph, and the polycube map
/// (`Polycube_map.h`) deforms the mesh along it.

#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>

#include <algorithm>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesPolycube
/// The axis (0, 1, 2 for x, y, z) of the polycube label `l` in `0..5`.
inline int polycube_label_axis(int l) { return l / 2; }
/// \ingroup PkgManifoldSplinesPolycube
/// The sign (+1 or −1) of the polycube label `l`: even labels point along `+axis`.
inline int polycube_label_sign(int l) { return (l % 2 == 0) ? 1 : -1; }
/// \ingroup PkgManifoldSplinesPolycube
/// `"+X"`, `"-X"`, ..., `"-Z"`.
inline std::string polycube_label_name(int l)
{
  return std::string(polycube_label_sign(l) > 0 ? "+" : "-") + char('X' + polycube_label_axis(l));
}

/// \ingroup PkgManifoldSplinesPolycube
/// The charts, boundaries and corners of a labeling of a closed triangle mesh.
class Polycube_label_graph
{
public:
  /// a maximal chain of edges between two charts, cut at corners
  struct Boundary
  {
    /// \var int left_chart
    /// the chart on the left of the boundary (the chart of the faces of `halfedges`)
    /// \var int right_chart
    /// the chart on the right of the boundary
    int left_chart = -1, right_chart = -1;
    std::vector<int> halfedges;             ///< in order, each with `left_chart` on its face
    bool closed = false;                    ///< a loop with no corner on it
  };

  Polycube_label_graph() = default;

  /// Builds the graph of `labels` (one per face of `m`, values 0..5).
  Polycube_label_graph(const internal::Indexed_mesh& m, const std::vector<int>& labels) : mesh_(&m), labels_(labels)
  {
    build_charts();
    build_corners();
    build_boundaries();
  }

  /// number of charts (maximal edge-connected sets of faces with the same label)
  int number_of_charts() const { return int(chart_label_.size()); }
  /// the chart of face `f`
  int chart_of_face(int f) const { return face_chart_[f]; }
  /// the label (0..5) of chart `c`
  int chart_label(int c) const { return chart_label_[c]; }
  /// the faces of chart `c`
  const std::vector<int>& chart_faces(int c) const { return chart_faces_[c]; }
  /// the distinct charts adjacent to chart `c`
  const std::set<int>& chart_neighbours(int c) const { return chart_neighbours_[c]; }
  /// the boundaries between charts
  const std::vector<Boundary>& boundaries() const { return boundaries_; }
  /// vertices with three or more chart sectors around them
  const std::vector<int>& corners() const { return corners_; }
  /// whether vertex `v` is a corner
  bool is_corner(int v) const { return is_corner_[v] != 0; }
  /// the charts of the sectors around `v` in counterclockwise order (consecutive faces of one chart
  /// form one sector)
  std::vector<int> vertex_sectors(int v) const
  {
    const internal::Indexed_mesh& m = *mesh_;
    std::vector<int> s;
    const int h0 = m.vertex_out[v];
    int h = h0;
    do {
      const int c = face_chart_[m.face(h)];
      if(s.empty() || s.back() != c) s.push_back(c);
      h = m.rotate_ccw(h);
    } while(h != h0);
    if(s.size() > 1 && s.front() == s.back()) s.pop_back();
    return s;
  }
  /// the labels the graph was built from, one per face
  const std::vector<int>& labels() const { return labels_; }
  /// the mesh the labels refer to
  const internal::Indexed_mesh& mesh() const { return *mesh_; }
  /// the boundary that holds halfedge `h` or its opposite, -1 if none
  int boundary_of_halfedge(int h) const { return boundary_of_[h]; }
  /// the genus of every chart as a surface with boundary, (2 − χ − loops) / 2 from its Euler
  /// characteristic V − E + F and the number of loops of its outline
  std::vector<int> chart_genera() const
  {
    const internal::Indexed_mesh& m = *mesh_;
    const int n = number_of_charts();
    std::vector<int> chi(n, 0), loops(n, 0);
    for(int c = 0; c < n; ++c) chi[c] = int(chart_faces_[c].size());
    for(int e = 0; e < m.ne; ++e) {
      const int f = m.face(2 * e), g = m.face(2 * e + 1);
      if(f >= 0) --chi[face_chart_[f]];
      if(g >= 0 && (f < 0 || face_chart_[g] != face_chart_[f])) --chi[face_chart_[g]];
    }
    for(int v = 0; v < m.nv; ++v) {
      if(m.vertex_out[v] < 0) continue;
      std::vector<int> s = vertex_sectors(v);
      std::sort(s.begin(), s.end());
      s.erase(std::unique(s.begin(), s.end()), s.end());
      for(int c : s) ++chi[c];
    }
    std::vector<char> used(2 * m.ne, 0);
    for(int h0 = 0; h0 < 2 * m.ne; ++h0) {
      if(used[h0] || !is_boundary_halfedge(h0)) continue;
      ++loops[face_chart_[m.face(h0)]];
      for(int h = h0; !used[h]; h = next_boundary_halfedge(h)) used[h] = 1;
    }
    std::vector<int> genus(n);
    for(int c = 0; c < n; ++c) genus[c] = (2 - chi[c] - loops[c]) / 2;
    return genus;
  }

private:
  void build_charts()
  {
    const internal::Indexed_mesh& m = *mesh_;
    face_chart_.assign(m.nf, -1);
    for(int f0 = 0; f0 < m.nf; ++f0) {
      if(face_chart_[f0] >= 0) continue;
      const int c = int(chart_label_.size());
      chart_label_.push_back(labels_[f0]);
      chart_faces_.emplace_back();
      std::vector<int> stack{f0};
      face_chart_[f0] = c;
      while(!stack.empty()) {
        const int f = stack.back();
        stack.pop_back();
        chart_faces_[c].push_back(f);
        for(int k = 0; k < 3; ++k) {
          const int g = m.face(m.face_he[f][k] ^ 1);
          if(g >= 0 && face_chart_[g] < 0 && labels_[g] == labels_[f0]) {
            face_chart_[g] = c;
            stack.push_back(g);
          }
        }
      }
    }
    chart_neighbours_.assign(chart_label_.size(), {});
    for(int e = 0; e < m.ne; ++e) {
      const int f = m.face(2 * e), g = m.face(2 * e + 1);
      if(f < 0 || g < 0 || face_chart_[f] == face_chart_[g]) continue;
      chart_neighbours_[face_chart_[f]].insert(face_chart_[g]);
      chart_neighbours_[face_chart_[g]].insert(face_chart_[f]);
    }
  }

  void build_corners()
  {
    const internal::Indexed_mesh& m = *mesh_;
    is_corner_.assign(m.nv, 0);
    for(int v = 0; v < m.nv; ++v)
      if(m.vertex_out[v] >= 0 && vertex_sectors(v).size() >= 3) {
        is_corner_[v] = 1;
        corners_.push_back(v);
      }
  }

  bool is_boundary_halfedge(int h) const
  {
    const int f = mesh_->face(h), g = mesh_->face(h ^ 1);
    return f >= 0 && g >= 0 && face_chart_[f] != face_chart_[g];
  }

  // the boundary halfedge leaving target(h) with the same chart on its left, continuing h
  int next_boundary_halfedge(int h) const
  {
    const internal::Indexed_mesh& m = *mesh_;
    int g = m.next(h);  // leaves target(h), same face as h
    while(!is_boundary_halfedge(g)) g = m.rotate_cw(g);
    return g;
  }

  void build_boundaries()
  {
    const internal::Indexed_mesh& m = *mesh_;
    std::vector<char> used(2 * m.ne, 0);
    boundary_of_.assign(2 * m.ne, -1);
    auto trace = [&](int h0) {
      Boundary b;
      b.left_chart = face_chart_[m.face(h0)];
      b.right_chart = face_chart_[m.face(h0 ^ 1)];
      int h = h0;
      do {
        used[h] = 1;
        b.halfedges.push_back(h);
        if(is_corner_[m.target(h)]) break;
        h = next_boundary_halfedge(h);
      } while(h != h0);
      b.closed = !is_corner_[m.target(b.halfedges.back())];
      for(int g : b.halfedges) boundary_of_[g] = boundary_of_[g ^ 1] = int(boundaries_.size());
      boundaries_.push_back(std::move(b));
    };
    // chains start at corners; what is left are loops without corners
    for(int v : corners_) {
      const int h0 = m.vertex_out[v];
      int h = h0;
      do {
        if(is_boundary_halfedge(h) && !used[h] && face_chart_[m.face(h)] < face_chart_[m.face(h ^ 1)]) trace(h);
        h = m.rotate_cw(h);
      } while(h != h0);
    }
    for(int h = 0; h < 2 * m.ne; ++h)
      if(is_boundary_halfedge(h) && !used[h] && face_chart_[m.face(h)] < face_chart_[m.face(h ^ 1)]) trace(h);
  }

  const internal::Indexed_mesh* mesh_ = nullptr;
  std::vector<int> labels_;
  std::vector<int> face_chart_, chart_label_;
  std::vector<std::vector<int>> chart_faces_;
  std::vector<std::set<int>> chart_neighbours_;
  std::vector<char> is_corner_;
  std::vector<int> corners_;
  std::vector<Boundary> boundaries_;
  std::vector<int> boundary_of_;
};

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_POLYCUBE_LABEL_GRAPH_H
