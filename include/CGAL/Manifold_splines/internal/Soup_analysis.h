// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_SOUP_ANALYSIS_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_SOUP_ANALYSIS_H

/// \file Soup_analysis.h
/// Combinatorial and geometric checks of an indexed polygon soup; shared by
/// `validate_polygon_soup()` and `validate_mesh()` (a FaceGraph is turned into an index soup first, so
/// both answer the same way). Every decision is exact: integer combinatorics plus `CGAL::collinear`
/// on `Exact_predicates_inexact_constructions_kernel` points, except the optional area tolerance,
/// which is relative to the bounding box and evaluated in the unit box (`Coordinate_normalization`).

#include <CGAL/Manifold_splines/Coordinate_normalization.h>
#include <CGAL/Manifold_splines/internal/Union_find.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <queue>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

/// What the soup analysis found, as raw lists (the caller turns them into `Mesh_issue`s).
struct Soup_findings
{
  std::size_t number_of_vertices = 0;
  std::size_t number_of_faces = 0;
  std::size_t number_of_components = 0;
  std::size_t number_of_boundary_edges = 0;
  std::vector<std::size_t> non_triangle_faces;
  std::vector<std::size_t> bad_index_faces;
  std::vector<std::size_t> non_finite_vertices;
  std::vector<std::size_t> out_of_range_vertices;  // finite, above `max_coordinate_magnitude`
  std::array<double, 3> first_out_of_range_point{{0., 0., 0.}};
  std::vector<std::size_t> repeated_index_faces;
  std::vector<std::size_t> collinear_faces;
  std::vector<std::size_t> small_area_faces;   // positive area below the tolerance
  std::vector<std::size_t> needle_faces;       // an angle whose sine is below the limit (not collinear)
  double smallest_angle_sine = 1;              // over the needle faces
  std::size_t smallest_angle_face = 0;
  std::vector<std::size_t> non_manifold_edges;  // flattened endpoint pairs (u0, v0, u1, v1, ...)
  std::size_t non_manifold_edge_count = 0;
  std::vector<std::size_t> non_manifold_vertices;
  std::vector<std::size_t> non_orientable_faces;  // one face per non-orientable edge-connected part
  std::size_t non_orientable_parts = 0;
  std::vector<std::size_t> inconsistent_faces;    // faces on an edge whose two faces agree in direction
  std::size_t inconsistent_edge_count = 0;
  std::vector<std::size_t> component_first_faces;  // first face of every component
  std::vector<std::size_t> duplicate_position_vertices;  // every vertex that repeats an earlier position
  std::vector<std::size_t> unreferenced_vertices;
};

// The smallest sine of the three angles of the triangle (a, b, c), 0 for a repeated corner.
inline double smallest_angle_sine(const std::array<double, 3>& a, const std::array<double, 3>& b,
                                  const std::array<double, 3>& c)
{
  const std::array<const std::array<double, 3>*, 3> p{{&a, &b, &c}};
  double m = 1;
  for(int k = 0; k < 3; ++k) {
    const auto& o = *p[k];
    const auto& q = *p[(k + 1) % 3];
    const auto& r = *p[(k + 2) % 3];
    const double u[3] = {q[0] - o[0], q[1] - o[1], q[2] - o[2]}, v[3] = {r[0] - o[0], r[1] - o[1], r[2] - o[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2], vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if(!(uu > 0 && vv > 0)) return 0;
    m = (std::min)(m, std::sqrt((n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) / (uu * vv)));
  }
  return m;
}

// The faces of a soup as one flat array of vertex lists (face g: fverts[fstart[g] .. fstart[g+1])).
struct Soup_faces
{
  std::vector<std::size_t> fstart, fverts;
  std::vector<char> usable;     // >= 3 valid indices: enters the topological checks
  std::vector<char> referenced; // per vertex: used by a face
  std::size_t nf = 0;
};

// One record per (usable face, side), for the edge checks.
struct Soup_edge_record
{
  std::size_t a, b, face;
  bool forward;  // the face runs a -> b (a < b)
};

// Two faces on a manifold edge, and whether they run it in the same direction.
struct Soup_adjacency
{
  std::size_t f1, f2;
  bool same;
};

// the vertices usable for geometry (`finite`: finite and within the coordinate limit, the others
// reported), and the coordinates of those in `in_range`
inline void classify_soup_vertices(const std::vector<std::array<double, 3> >& points, Soup_findings& r,
                                   std::vector<char>& finite, std::vector<std::array<double, 3> >& in_range)
{
  const std::size_t nv = points.size();
  finite.assign(nv, 1);
  in_range.reserve(nv);
  for(std::size_t i = 0; i < nv; ++i) {
    const auto& p = points[i];
    if(!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) {
      finite[i] = 0;
      r.non_finite_vertices.push_back(i);
      continue;
    }
    if((std::max)({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])}) > max_coordinate_magnitude) {
      finite[i] = 0;
      if(r.out_of_range_vertices.empty()) r.first_out_of_range_point = p;
      r.out_of_range_vertices.push_back(i);
      continue;
    }
    in_range.push_back(p);
  }
}

// the squared bounding-box diagonal of `in_range` in the unit box of `unit`
inline double unit_box_squared_diagonal(const Coordinate_normalization& unit,
                                        const std::vector<std::array<double, 3> >& in_range)
{
  double diag2 = 0;
  std::array<double, 3> lo{{0., 0., 0.}}, hi{{0., 0., 0.}};
  for(std::size_t i = 0; i < in_range.size(); ++i) {
    const std::array<double, 3> q = unit.to_unit(in_range[i]);
    for(int k = 0; k < 3; ++k) {
      lo[k] = i ? (std::min)(lo[k], q[k]) : q[k];
      hi[k] = i ? (std::max)(hi[k], q[k]) : q[k];
    }
  }
  for(int k = 0; k < 3; ++k) diag2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
  return diag2;
}

// the degeneracy of the triangle `f` (a, b, c, all usable for geometry): collinear (exact), small
// area, or a needle (an angle whose sine is below `min_angle_sine`)
inline void classify_soup_triangle(std::size_t f, const std::array<double, 3>& a, const std::array<double, 3>& b,
                                   const std::array<double, 3>& c, const Coordinate_normalization& unit, double diag2,
                                   double area_tolerance, double min_angle_sine, Soup_findings& r)
{
  typedef CGAL::Exact_predicates_inexact_constructions_kernel EK;
  // Exact decision: collinear on the double coordinates through a filtered exact predicate.
  if(CGAL::collinear(EK::Point_3(a[0], a[1], a[2]), EK::Point_3(b[0], b[1], b[2]),
                     EK::Point_3(c[0], c[1], c[2])))
    r.collinear_faces.push_back(f);
  else {
    const std::array<double, 3> ua = unit.to_unit(a), ub = unit.to_unit(b), uc = unit.to_unit(c);
    const double u[3] = {ub[0] - ua[0], ub[1] - ua[1], ub[2] - ua[2]};
    const double v[3] = {uc[0] - ua[0], uc[1] - ua[1], uc[2] - ua[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double area = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    const double sine = min_angle_sine > 0 ? smallest_angle_sine(ua, ub, uc) : 1.;
    if(area_tolerance > 0 && area <= area_tolerance * diag2) r.small_area_faces.push_back(f);
    else if(sine < min_angle_sine) {
      if(r.needle_faces.empty() || sine < r.smallest_angle_sine) {
        r.smallest_angle_sine = sine;
        r.smallest_angle_face = f;
      }
      r.needle_faces.push_back(f);
    }
  }
}

// Face vertex lists in one flat array; `usable` faces (>= 3 valid indices) enter the topological
// checks, the others are reported and ignored there. A face with a repeated index is degenerate but
// still glues its other edges (its loop edges are skipped), so it can make an edge non-manifold.
template <class PolygonRange>
Soup_faces scan_soup_faces(const std::vector<std::array<double, 3> >& points, const PolygonRange& polygons,
                           const std::vector<char>& finite, const Coordinate_normalization& unit, double diag2,
                           double area_tolerance, double min_angle_sine, Soup_findings& r)
{
  const std::size_t nv = points.size();
  Soup_faces sf;
  std::vector<std::size_t>& fstart = sf.fstart;
  std::vector<std::size_t>& fverts = sf.fverts;
  fstart.reserve(r.number_of_faces + 1);
  fstart.push_back(0);
  sf.referenced.assign(nv, 0);
  std::vector<std::size_t> sorted_ids;
  std::size_t f = 0;
  for(const auto& poly : polygons) {
    bool ok = true;
    std::size_t k = 0;
    for(auto id : poly) {
      const std::size_t i = static_cast<std::size_t>(id);
      fverts.push_back(i);
      ++k;
      if(i >= nv) ok = false;
      else sf.referenced[i] = 1;
    }
    fstart.push_back(fverts.size());
    if(k != 3) r.non_triangle_faces.push_back(f);
    if(!ok) {
      r.bad_index_faces.push_back(f);
    } else if(k < 3) {
      ok = false;  // a face with fewer than 3 vertices has no edges worth checking
    } else {
      sorted_ids.assign(fverts.begin() + fstart[f], fverts.end());
      std::sort(sorted_ids.begin(), sorted_ids.end());
      if(std::adjacent_find(sorted_ids.begin(), sorted_ids.end()) != sorted_ids.end()) {
        r.repeated_index_faces.push_back(f);
      } else if(k == 3) {
        const auto& a = points[fverts[fstart[f]]];
        const auto& b = points[fverts[fstart[f] + 1]];
        const auto& c = points[fverts[fstart[f] + 2]];
        if(finite[fverts[fstart[f]]] && finite[fverts[fstart[f] + 1]] && finite[fverts[fstart[f] + 2]])
          classify_soup_triangle(f, a, b, c, unit, diag2, area_tolerance, min_angle_sine, r);
      }
    }
    sf.usable.push_back(ok ? 1 : 0);
    ++f;
  }
  sf.nf = f;
  return sf;
}

// the edge records sorted by undirected edge: bucketed by the smaller endpoint (a counting sort:
// linear, where a comparison sort of all the records was a fifth of the analysis), each bucket then
// ordered by (b, face) by insertion, faces entering in increasing order
inline std::vector<Soup_edge_record> sorted_soup_edges(const Soup_faces& sf, std::size_t nv)
{
  auto for_each_side = [&](auto&& fn) {
    for(std::size_t g = 0; g < sf.nf; ++g) {
      if(!sf.usable[g]) continue;
      const std::size_t s = sf.fstart[g], e = sf.fstart[g + 1];
      for(std::size_t j = s; j < e; ++j) {
        const std::size_t u = sf.fverts[j], w = sf.fverts[j + 1 == e ? s : j + 1];
        if(u != w) fn(u, w, g); // a loop edge of a face with a repeated index is skipped
      }
    }
  };
  std::vector<std::size_t> estart(nv + 1, 0);
  for_each_side([&](std::size_t u, std::size_t w, std::size_t) { ++estart[(std::min)(u, w) + 1]; });
  std::partial_sum(estart.begin(), estart.end(), estart.begin());
  std::vector<Soup_edge_record> edges(estart[nv]);
  {
    std::vector<std::size_t> pos(estart.begin(), estart.end() - 1);
    for_each_side([&](std::size_t u, std::size_t w, std::size_t g) {
      edges[pos[(std::min)(u, w)]++] = u < w ? Soup_edge_record{u, w, g, true} : Soup_edge_record{w, u, g, false};
    });
  }
  for(std::size_t v = 0; v < nv; ++v)
    for(std::size_t i = estart[v] + 1; i < estart[v + 1]; ++i)
      for(std::size_t k = i; k > estart[v] && edges[k].b < edges[k - 1].b; --k) std::swap(edges[k], edges[k - 1]);
  return edges;
}

// the boundary and non-manifold edges (reported), and the face pairs of the manifold edges
inline std::vector<Soup_adjacency> soup_face_adjacency(const std::vector<Soup_edge_record>& edges, Soup_findings& r)
{
  std::vector<Soup_adjacency> adj;
  for(std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while(j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    const std::size_t m = j - i;
    if(m == 1) {
      ++r.number_of_boundary_edges;
    } else if(m == 2) {
      adj.push_back(Soup_adjacency{edges[i].face, edges[i + 1].face, edges[i].forward == edges[i + 1].forward});
    } else {
      ++r.non_manifold_edge_count;
      if(r.non_manifold_edges.size() < 2 * 64) {
        r.non_manifold_edges.push_back(edges[i].a);
        r.non_manifold_edges.push_back(edges[i].b);
      }
    }
    i = j;
  }
  return adj;
}

// orientation: BFS over manifold-edge adjacency; flip[g] says whether g must be reversed.
// Two faces agreeing in direction on their edge need opposite flips; a contradiction means the
// edge-connected part is non-orientable; otherwise disagreeing edges are mere inconsistency.
inline void check_soup_orientation(const Soup_faces& sf, const std::vector<Soup_adjacency>& adj, Soup_findings& r)
{
  const std::size_t nf = sf.nf;
  std::vector<std::size_t> adj_count(nf + 1, 0);
  for(const Soup_adjacency& a : adj) {
    ++adj_count[a.f1 + 1];
    ++adj_count[a.f2 + 1];
  }
  std::partial_sum(adj_count.begin(), adj_count.end(), adj_count.begin());
  std::vector<std::pair<std::size_t, char> > nbr(adj_count[nf]);
  {
    std::vector<std::size_t> pos(adj_count.begin(), adj_count.end() - 1);
    for(const Soup_adjacency& a : adj) {
      nbr[pos[a.f1]++] = std::make_pair(a.f2, char(a.same));
      nbr[pos[a.f2]++] = std::make_pair(a.f1, char(a.same));
    }
  }
  std::vector<signed char> flip(nf, -1);
  std::vector<std::size_t> part(nf, std::size_t(-1));
  std::vector<char> part_bad;
  std::vector<std::size_t> queue;
  for(std::size_t s = 0; s < nf; ++s) {
    if(!sf.usable[s] || flip[s] != -1) continue;
    const std::size_t pid = part_bad.size();
    part_bad.push_back(0);
    flip[s] = 0;
    part[s] = pid;
    queue.assign(1, s);
    for(std::size_t q = 0; q < queue.size(); ++q) {
      const std::size_t g = queue[q];
      for(std::size_t k = adj_count[g]; k < adj_count[g + 1]; ++k) {
        const std::size_t h = nbr[k].first;
        const signed char want = nbr[k].second ? static_cast<signed char>(1 - flip[g]) : flip[g];
        if(flip[h] == -1) {
          flip[h] = want;
          part[h] = pid;
          queue.push_back(h);
        } else if(flip[h] != want && !part_bad[pid]) {
          part_bad[pid] = 1;
          ++r.non_orientable_parts;
          r.non_orientable_faces.push_back(h);
        }
      }
    }
  }
  for(const Soup_adjacency& a : adj) {
    if(a.same && !part_bad[part[a.f1]]) {
      ++r.inconsistent_edge_count;
      if(r.inconsistent_faces.size() < 64) r.inconsistent_faces.push_back(a.f1);
    }
  }
}

// vertex manifoldness: the faces around v must form one fan, i.e. be connected through edges
// (v, w). Faces on a non-manifold edge count as connected, so such an edge is reported only once.
inline void find_soup_non_manifold_vertices(const Soup_faces& sf, std::size_t nv, Soup_findings& r)
{
  const std::size_t nf = sf.nf;
  const std::vector<std::size_t>& fstart = sf.fstart;
  const std::vector<std::size_t>& fverts = sf.fverts;
  std::vector<std::size_t> vstart(nv + 1, 0);
  for(std::size_t g = 0; g < nf; ++g)
    if(sf.usable[g])
      for(std::size_t j = fstart[g]; j < fstart[g + 1]; ++j) ++vstart[fverts[j] + 1];
  std::partial_sum(vstart.begin(), vstart.end(), vstart.begin());
  std::vector<std::size_t> vface(vstart[nv]), vslot(vstart[nv]);  // face, position in that face
  {
    std::vector<std::size_t> pos(vstart.begin(), vstart.end() - 1);
    for(std::size_t g = 0; g < nf; ++g)
      if(sf.usable[g])
        for(std::size_t j = fstart[g]; j < fstart[g + 1]; ++j) {
          vface[pos[fverts[j]]] = g;
          vslot[pos[fverts[j]]++] = j;
        }
  }
  std::vector<std::pair<std::size_t, std::size_t> > ring;  // (other vertex w, local face id)
  std::vector<std::size_t> local;
  for(std::size_t v = 0; v < nv; ++v) {
    const std::size_t deg = vstart[v + 1] - vstart[v];
    if(deg < 2) continue;
    ring.clear();
    local.resize(deg);
    std::iota(local.begin(), local.end(), std::size_t(0));
    auto root = [&](std::size_t x) {
      while(local[x] != x) x = local[x] = local[local[x]];
      return x;
    };
    std::size_t fans = deg;
    for(std::size_t k = 0; k < deg; ++k) {
      const std::size_t g = vface[vstart[v] + k], j = vslot[vstart[v] + k];
      const std::size_t s = fstart[g], e = fstart[g + 1];
      const std::size_t w1 = fverts[j + 1 == e ? s : j + 1], w2 = fverts[j == s ? e - 1 : j - 1];
      if(w1 != v) ring.emplace_back(w1, k);
      if(w2 != v) ring.emplace_back(w2, k);
      // a face through v twice (repeated index) has consecutive slots: one fan member
      if(k > 0 && vface[vstart[v] + k - 1] == g) {
        local[k] = k - 1;
        --fans;
      }
    }
    std::sort(ring.begin(), ring.end());
    for(std::size_t k = 1; k < ring.size(); ++k)
      if(ring[k].first == ring[k - 1].first) {
        const std::size_t x = root(ring[k].second), y = root(ring[k - 1].second);
        if(x != y) {
          local[std::max(x, y)] = std::min(x, y);
          --fans;
        }
      }
    if(fans > 1) r.non_manifold_vertices.push_back(v);
  }
}

// connected components through shared vertices (two spheres pinched at a vertex are one
// component, with a non-manifold vertex)
inline void count_soup_components(const Soup_faces& sf, std::size_t nv, Soup_findings& r)
{
  Union_find uf(nv);
  for(std::size_t g = 0; g < sf.nf; ++g)
    if(sf.usable[g])
      for(std::size_t j = sf.fstart[g] + 1; j < sf.fstart[g + 1]; ++j) uf.unite(sf.fverts[sf.fstart[g]], sf.fverts[j]);
  std::vector<char> seen(nv, 0);
  for(std::size_t g = 0; g < sf.nf; ++g) {
    if(!sf.usable[g]) continue;
    const std::size_t root = uf.find(sf.fverts[sf.fstart[g]]);
    if(!seen[root]) {
      seen[root] = 1;
      r.component_first_faces.push_back(g);
    }
  }
  r.number_of_components = r.component_first_faces.size();
}

// duplicate positions (exact equality of the coordinates), referenced vertices only
inline void find_soup_duplicate_positions(const std::vector<std::array<double, 3> >& points,
                                          const std::vector<char>& referenced, const std::vector<char>& finite,
                                          Soup_findings& r)
{
  const std::size_t nv = points.size();
  std::vector<std::size_t> order;
  order.reserve(nv);
  for(std::size_t i = 0; i < nv; ++i)
    if(referenced[i] && finite[i]) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return points[x] != points[y] ? points[x] < points[y] : x < y;
  });
  for(std::size_t k = 1; k < order.size(); ++k)
    if(points[order[k]] == points[order[k - 1]]) r.duplicate_position_vertices.push_back(order[k]);
  std::sort(r.duplicate_position_vertices.begin(), r.duplicate_position_vertices.end());
}

/// Runs every soup check. `points` are double coordinates, `polygons` a range of ranges of indices,
/// `area_tolerance` is relative to the squared bounding-box diagonal (0 = exact collinearity only),
/// `min_angle_sine` the smallest sine of an angle of a triangle that is not degenerate (0 = no limit).
template <class PolygonRange>
Soup_findings analyze_soup(const std::vector<std::array<double, 3> >& points, const PolygonRange& polygons,
                           double area_tolerance, double min_angle_sine = 0)
{
  Soup_findings r;
  const std::size_t nv = points.size();
  r.number_of_vertices = nv;
  r.number_of_faces = static_cast<std::size_t>(std::distance(std::begin(polygons), std::end(polygons)));
  std::vector<char> finite;
  std::vector<std::array<double, 3> > in_range;
  classify_soup_vertices(points, r, finite, in_range);
  // the area tolerance is relative: evaluated in the unit box, where neither the squared diagonal
  // nor the squared cross products can overflow or underflow
  const Coordinate_normalization unit = coordinate_normalization(in_range);
  const double diag2 = unit_box_squared_diagonal(unit, in_range);
  const Soup_faces sf = scan_soup_faces(points, polygons, finite, unit, diag2, area_tolerance, min_angle_sine, r);
  for(std::size_t i = 0; i < nv; ++i)
    if(!sf.referenced[i]) r.unreferenced_vertices.push_back(i);
  const std::vector<Soup_adjacency> adj = soup_face_adjacency(sorted_soup_edges(sf, nv), r);
  check_soup_orientation(sf, adj, r);
  find_soup_non_manifold_vertices(sf, nv, r);
  count_soup_components(sf, nv, r);
  find_soup_duplicate_positions(points, sf.referenced, finite, r);
  return r;
}

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_SOUP_ANALYSIS_H
