// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_TESSELLATION_H
#define CGAL_MANIFOLD_SPLINES_TESSELLATION_H

/// \file Tessellation.h
/// Uniform tessellation of a spline over its domain triangles, with shared vertices along domain
/// edges (no cracks, no duplicates) and per-vertex attributes.

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/IO/PLY_writer.h>

#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// The samples of a uniform tessellation: every domain triangle is split into `density`² triangles;
/// lattice points on shared edges and vertices are shared.
struct Tessellation_samples
{
  /// (domain triangle, barycentric coordinates) of every tessellation vertex
  std::vector<std::pair<std::size_t, std::array<double, 3>>> samples;
  /// triangles of the tessellation (indices into `samples`), counter-clockwise like their domain triangle
  std::vector<std::array<std::uint32_t, 3>> triangles;
  /// domain triangle of every tessellation triangle
  std::vector<std::int32_t> triangle_domain_face;
};

/// \ingroup PkgManifoldSplinesRef
/// The default bound on the size of a tessellation (`uniform_tessellation_samples()`): \f$2^{22}\f$
/// triangles, about 2.1 million vertices. The samples and triangles take about 64 bytes per vertex,
/// and the callers' evaluated vertices and written meshes as much again: a few hundred MB in all
/// (`manifold_splines planar-demo`, `fit`, `build`: measured in the user manual).
constexpr std::size_t max_tessellation_triangles = std::size_t(1) << 22;

/// \ingroup PkgManifoldSplinesRef
/// The number of triangles of a uniform tessellation of `domain_triangles` triangles at `density`
/// subdivisions per edge, \f$F\,d^2\f$ (saturated at the largest `std::size_t`).
inline std::size_t tessellation_triangles(std::size_t domain_triangles, int density)
{
  const double t = double(domain_triangles) * double(density) * double(density);
  return t >= double((std::numeric_limits<std::size_t>::max)()) ? (std::numeric_limits<std::size_t>::max)()
                                                                 : domain_triangles * std::size_t(density) * std::size_t(density);
}

/// \ingroup PkgManifoldSplinesRef
/// Throws `Invalid_input` when a tessellation of `domain_triangles` triangles at `density` would have
/// more than `max_triangles` triangles; the message starts with `what` (the caller, or the options
/// to lower) and gives the size and the limit. Lets a caller refuse before the work that precedes
/// the tessellation.
inline void require_tessellation_size(std::size_t domain_triangles, int density, const std::string& what,
                                      std::size_t max_triangles = max_tessellation_triangles)
{
  const std::size_t n = tessellation_triangles(domain_triangles, density);
  if(n > max_triangles)
    throw Invalid_input(what + ": the tessellation of " + std::to_string(domain_triangles) + " domain triangles at " +
                        std::to_string(density) + " subdivisions per edge would have " + std::to_string(n) +
                        " triangles, above the limit of " + std::to_string(max_triangles) +
                        " (memory: about 100 bytes per triangle)");
}

/// \ingroup PkgManifoldSplinesRef
/// Lattice samples of the triangles `domain` (vertex index triples) at `density` subdivisions per edge.
/// \throws Invalid_input when `density` is not in [1, 1024] or the tessellation would have more than
///         `max_triangles` triangles (`require_tessellation_size()`)
template <class TriangleRange>
Tessellation_samples uniform_tessellation_samples(const TriangleRange& domain, int density,
                                                  std::size_t max_triangles = max_tessellation_triangles)
{
  if(density < 1 || density > 1024) throw Invalid_input("uniform_tessellation_samples: density must be in [1, 1024]");
  const std::size_t nt = std::size_t(std::distance(std::begin(domain), std::end(domain)));
  require_tessellation_size(nt, density, "uniform_tessellation_samples", max_triangles);
  Tessellation_samples out;
  const std::size_t d = std::size_t(density);
  out.triangles.reserve(nt * d * d);
  out.triangle_domain_face.reserve(nt * d * d);
  out.samples.reserve(nt * d * d / 2 + nt * d + 3); // F d^2/2 + O(F d) on a surface
  // Only the lattice points on the domain's vertices and edges are shared (looked up); the interior
  // ones are new in every triangle. Samples are numbered in order of first appearance.
  const std::uint32_t none = (std::numeric_limits<std::uint32_t>::max)();
  std::unordered_map<std::size_t, std::uint32_t> at_vertex;
  struct Edge_hash
  {
    std::size_t operator()(const std::pair<std::size_t, std::size_t>& e) const
    {
      return std::hash<std::size_t>()(e.first) ^ (std::hash<std::size_t>()(e.second) * 0x9e3779b97f4a7c15ull);
    }
  };
  std::unordered_map<std::pair<std::size_t, std::size_t>, std::size_t, Edge_hash> edge_slots; // -> first of d-1 slots
  std::vector<std::uint32_t> slots; // per edge, its interior points by the weight of its smaller vertex
  std::vector<std::uint32_t> local;
  std::size_t t = 0;
  for(const auto& T : domain) {
    local.clear();
    for(int i = density; i >= 0; --i)
      for(int j = density - i; j >= 0; --j) {
        const int k = density - i - j;
        const std::array<std::pair<std::size_t, int>, 3> w{{{T[0], i}, {T[1], j}, {T[2], k}}};
        const int zeros = (i == 0) + (j == 0) + (k == 0);
        std::uint32_t* slot = nullptr;
        std::uint32_t fresh = none;
        if(zeros == 2) { // a domain vertex
          for(const auto& x : w)
            if(x.second == density) slot = &at_vertex.emplace(x.first, none).first->second;
        } else if(zeros == 1) { // a point inside a domain edge
          std::pair<std::size_t, int> a{0, 0}, b{0, 0};
          bool first = true;
          for(const auto& x : w)
            if(x.second > 0) {
              (first ? a : b) = x;
              first = false;
            }
          if(b.first < a.first) std::swap(a, b);
          auto e = edge_slots.emplace(std::make_pair(a.first, b.first), slots.size());
          if(e.second) slots.resize(slots.size() + d - 1, none);
          slot = &slots[e.first->second + std::size_t(a.second - 1)];
        } else {
          slot = &fresh; // interior: never shared
        }
        if(*slot == none) {
          *slot = std::uint32_t(out.samples.size());
          out.samples.push_back({t, {{double(i) / density, double(j) / density, double(k) / density}}});
        }
        local.push_back(*slot);
      }
    // local numbering: row r = density - i, position j within the row
    auto at = [&](int i, int j) {
      const int r = density - i;
      return local[std::size_t(r) * std::size_t(r + 1) / 2 + std::size_t(r - j)];
    };
    for(int i = density; i > 0; --i)
      for(int j = density - i; j >= 0; --j) {
        // upward triangle (i,j,k) -> (i-1,j+1,k) -> (i-1,j,k+1)
        out.triangles.push_back({at(i, j), at(i - 1, j + 1), at(i - 1, j)});
        out.triangle_domain_face.push_back(std::int32_t(t));
        if(j > 0) {
          out.triangles.push_back({at(i, j), at(i - 1, j), at(i, j - 1)});
          out.triangle_domain_face.push_back(std::int32_t(t));
        }
      }
    ++t;
  }
  return out;
}

/// \ingroup PkgManifoldSplinesRef
/// The samples of a uniform tessellation of the domain triangles of a `Triangular_bspline_3`, as
/// `(face, barycentric)` pairs (the `first` of each sample is the domain triangle index, converted
/// by the caller with `spline.triangle_face()`).
template <class ManifoldSpline>
Tessellation_samples manifold_tessellation_samples(const ManifoldSpline& spline, int density)
{
  std::vector<std::array<std::size_t, 3>> tris;
  for(std::size_t t = 0; t < spline.number_of_triangles(); ++t) tris.push_back(spline.triangle_vertices(t));
  return uniform_tessellation_samples(tris, density);
}

/// \ingroup PkgManifoldSplinesRef
/// Tessellates a surface spline (`Triangular_bspline_3` with `Dimension == 3`) at `density`
/// subdivisions per domain edge into `out`, with the vertex properties `v:domain_face` (index of the
/// domain face in `faces(tm)` order), `v:chart` (the evaluation chart) and the face property
/// `f:domain_face`. The result has no cracks: lattice points on shared edges are shared.
template <class ManifoldSpline, class Point_3>
void tessellate(const ManifoldSpline& spline, int density, CGAL::Surface_mesh<Point_3>& out)
{
  typedef CGAL::Surface_mesh<Point_3> Mesh;
  out.clear();
  const Tessellation_samples ts = manifold_tessellation_samples(spline, density);
  auto vface = out.template add_property_map<typename Mesh::Vertex_index, int>("v:domain_face", -1).first;
  auto vchart = out.template add_property_map<typename Mesh::Vertex_index, int>("v:chart", -1).first;
  auto fface = out.template add_property_map<typename Mesh::Face_index, int>("f:domain_face", -1).first;
  std::map<typename ManifoldSpline::face_descriptor, int> face_number;
  {
    int i = 0;
    for(auto f : faces(spline.mesh())) face_number[f] = i++;
  }
  std::vector<typename Mesh::Vertex_index> vs;
  for(const auto& s : ts.samples) {
    const auto f = spline.triangle_face(s.first);
    const std::size_t c = spline.atlas().preferred_chart(f);
    const auto j = spline.evaluate(f, s.second, c, 0);
    const typename Mesh::Vertex_index v = out.add_vertex(Point_3(j.value(0), j.value(1), j.value(2)));
    vface[v] = face_number[f];
    vchart[v] = int(c);
    vs.push_back(v);
  }
  for(std::size_t i = 0; i < ts.triangles.size(); ++i) {
    const auto& t = ts.triangles[i];
    const typename Mesh::Face_index f = out.add_face(vs[t[0]], vs[t[1]], vs[t[2]]);
    if(f != Mesh::null_face())
      fface[f] = face_number[spline.triangle_face(std::size_t(ts.triangle_domain_face[i]))];
  }
}

/// \ingroup PkgManifoldSplinesRef
/// The control net of a surface spline as an attributed triangle soup: one point per control point
/// and, per domain triangle, the triangles of its lattice of multi-indices
/// (\f$\beta, \beta - e_0 + e_1, \beta - e_0 + e_2\f$ and the reversed ones). With the shared layout the
/// lattices of adjacent triangles share their boundary points. The points are the control points'
/// first three coordinates, zero beyond the spline's dimension (a scalar spline's net lies on the x axis).
template <class ManifoldSpline>
IO::Attributed_mesh control_net(const ManifoldSpline& spline)
{
  IO::Attributed_mesh m;
  for(const auto& c : spline.control_points()) {
    std::array<double, 3> p{0., 0., 0.};
    for(Eigen::Index k = 0; k < (std::min)(Eigen::Index(3), Eigen::Index(c.size())); ++k) p[std::size_t(k)] = c(k);
    m.points.push_back(p);
  }
  const auto& betas = spline.multi_indices();
  std::map<std::array<int, 3>, std::size_t> local;
  for(std::size_t b = 0; b < betas.size(); ++b) local[betas[b]] = b;
  const int n = spline.degree();
  for(std::size_t t = 0; t < spline.number_of_triangles(); ++t) {
    auto cp = [&](int i, int j) { return std::uint32_t(spline.control_point_index(t, local.at({i, j, n - i - j}))); };
    for(int i = n; i > 0; --i)
      for(int j = n - i; j >= 0; --j) {
        m.faces.push_back({cp(i, j), cp(i - 1, j + 1), cp(i - 1, j)});
        if(j > 0) m.faces.push_back({cp(i, j), cp(i - 1, j), cp(i, j - 1)});
      }
  }
  return m;
}

} // namespace Manifold_splines
} // namespace CGAL

#endif
