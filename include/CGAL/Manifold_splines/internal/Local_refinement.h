// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_LOCAL_REFINEMENT_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_LOCAL_REFINEMENT_H

/// \file Local_refinement.h
/// Local red–green refinement of a triangle soup (the third repair of spurious zero clusters,
/// see the user manual): marked faces are split 1→4 at their edge midpoints (red), faces with two
/// or three split edges become red as well (closure), faces with one split edge are bisected (green),
/// so the result is conforming. Every face remembers the face of the original soup it lies in and the
/// barycentric coordinates of its corners there, so that a closed 1-form of the original mesh can be
/// carried over exactly (same cohomology class: differences of its piecewise-linear primitive).

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/One_form_zeros.h>
#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

/// Oriented triangle soup with the provenance of every face in the original soup.
struct Refinable_soup
{
  using Bary = std::array<double, 3>;
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<int, 3>> tris;
  std::vector<int> parent;                    // per face: the face of the original soup containing it
  std::vector<std::array<Bary, 3>> bary;      // per face corner: barycentric coordinates in `parent`
  std::size_t original_vertices = 0, original_faces = 0;

  void init(std::vector<std::array<double, 3>> p, std::vector<std::array<int, 3>> t)
  {
    points = std::move(p);
    tris = std::move(t);
    original_vertices = points.size();
    original_faces = tris.size();
    parent.resize(tris.size());
    bary.resize(tris.size());
    for(std::size_t f = 0; f < tris.size(); ++f)
    {
      parent[f] = int(f);
      bary[f] = {{Bary{{1., 0., 0.}}, Bary{{0., 1., 0.}}, Bary{{0., 0., 1.}}}};
    }
  }

  static std::uint64_t key(int a, int b)
  {
    return (std::uint64_t(std::min(a, b)) << 32) | std::uint64_t(std::max(a, b));
  }

  /// Red–green refinement of the marked faces; returns the number of faces split 1→4 (closure included).
  std::size_t refine(const std::vector<char>& marked)
  {
    const std::size_t nf = tris.size();
    std::vector<char> red(nf, 0);
    for(std::size_t f = 0; f < nf && f < marked.size(); ++f) red[f] = marked[f] != 0;
    std::unordered_map<std::uint64_t, std::array<int, 2>> edge_faces;
    edge_faces.reserve(2 * nf);
    for(std::size_t f = 0; f < nf; ++f)
      for(int k = 0; k < 3; ++k)
      {
        auto it = edge_faces.emplace(key(tris[f][k], tris[f][(k + 1) % 3]), std::array<int, 2>{{-1, -1}}).first;
        (it->second[0] < 0 ? it->second[0] : it->second[1]) = int(f);
      }
    auto split_edge = [&](std::size_t f, int k) {
      const auto& fs = edge_faces.at(key(tris[f][k], tris[f][(k + 1) % 3]));
      return (fs[0] >= 0 && red[fs[0]]) || (fs[1] >= 0 && red[fs[1]]);
    };
    // closure: a face with two or three split edges is split 1→4 as well
    for(bool again = true; again;)
    {
      again = false;
      for(std::size_t f = 0; f < nf; ++f)
      {
        if(red[f]) continue;
        int s = 0;
        for(int k = 0; k < 3; ++k) s += split_edge(f, k);
        if(s >= 2) { red[f] = 1; again = true; }
      }
    }
    std::unordered_map<std::uint64_t, int> midpoint;
    auto mid = [&](int a, int b) {
      auto it = midpoint.find(key(a, b));
      if(it != midpoint.end()) return it->second;
      std::array<double, 3> p;
      for(int d = 0; d < 3; ++d) p[d] = 0.5 * (points[a][d] + points[b][d]);
      points.push_back(p);
      const int v = int(points.size()) - 1;
      midpoint.emplace(key(a, b), v);
      return v;
    };
    auto avg = [](const Bary& x, const Bary& y) { return Bary{{0.5 * (x[0] + y[0]), 0.5 * (x[1] + y[1]), 0.5 * (x[2] + y[2])}}; };
    std::vector<std::array<int, 3>> nt;
    std::vector<int> np;
    std::vector<std::array<Bary, 3>> nb;
    nt.reserve(nf + 4 * marked.size());
    auto emit = [&](int f, std::array<int, 3> t, std::array<Bary, 3> b) { nt.push_back(t); np.push_back(parent[f]); nb.push_back(b); };
    std::size_t reds = 0;
    for(std::size_t f = 0; f < nf; ++f)
    {
      const auto t = tris[f];
      const auto b = bary[f];
      if(red[f])
      {
        ++reds;
        const int m01 = mid(t[0], t[1]), m12 = mid(t[1], t[2]), m20 = mid(t[2], t[0]);
        const Bary b01 = avg(b[0], b[1]), b12 = avg(b[1], b[2]), b20 = avg(b[2], b[0]);
        emit(int(f), {{t[0], m01, m20}}, {{b[0], b01, b20}});
        emit(int(f), {{m01, t[1], m12}}, {{b01, b[1], b12}});
        emit(int(f), {{m20, m12, t[2]}}, {{b20, b12, b[2]}});
        emit(int(f), {{m01, m12, m20}}, {{b01, b12, b20}});
        continue;
      }
      int k = -1;
      for(int i = 0; i < 3; ++i) if(split_edge(f, i)) k = i;
      if(k < 0) { emit(int(f), t, b); continue; }
      // green: bisect edge k (corner k → k+1) towards the opposite corner
      const int a = t[k], c = t[(k + 1) % 3], o = t[(k + 2) % 3];
      const Bary ba = b[k], bc = b[(k + 1) % 3], bo = b[(k + 2) % 3];
      const int m = mid(a, c);
      const Bary bm = avg(ba, bc);
      emit(int(f), {{a, m, o}}, {{ba, bm, bo}});
      emit(int(f), {{m, c, o}}, {{bm, bc, bo}});
    }
    tris.swap(nt);
    parent.swap(np);
    bary.swap(nb);
    return reds;
  }
};

/// Faces to refine around the clusters of multiplicity ≤ 0: the faces of the clusters, the faces
/// around their vertices, grown by `rings` further vertex rings. `seed_faces` (one flag per face) and
/// `seed_vertices` are the cluster elements.
inline std::vector<char> neighbourhood_faces(const Indexed_mesh& m, const std::vector<char>& seed_faces,
                                             const std::vector<char>& seed_vertices, int rings)
{
  std::vector<char> vin(m.nv, 0);
  std::vector<int> front;
  for(int v = 0; v < m.nv; ++v) if(v < int(seed_vertices.size()) && seed_vertices[v]) { vin[v] = 1; front.push_back(v); }
  for(int f = 0; f < m.nf; ++f)
    if(f < int(seed_faces.size()) && seed_faces[f])
      for(int k = 0; k < 3; ++k)
      {
        const int v = m.face_vertex(f, k);
        if(!vin[v]) { vin[v] = 1; front.push_back(v); }
      }
  for(int r = 0; r < rings; ++r) grow_vertex_front(m, front, vin);
  std::vector<char> marked(m.nf, 0);
  for(int f = 0; f < m.nf; ++f)
    for(int k = 0; k < 3; ++k)
      if(vin[m.face_vertex(f, k)]) marked[f] = 1;
  return marked;
}

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_LOCAL_REFINEMENT_H
