// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_TESSELLATION_H
#define CGAL_MANIFOLD_SPLINES_TESSELLATION_H

/// \file Tessellation.h
/// Uniform tessellation of a spline over its domain triangles, with shared vertices along domain
/// edges (no cracks, no duplicates) and per-vertex attributes.

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/IO/PLY_writer.h>

#include <array>
#include <cstdint>
#include <map>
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
/// Lattice samples of the triangles `domain` (vertex index triples) at `density` subdivisions per edge.
template <class TriangleRange>
Tessellation_samples uniform_tessellation_samples(const TriangleRange& domain, int density)
{
  if(density < 1 || density > 1024) throw Invalid_input("uniform_tessellation_samples: density must be in [1, 1024]");
  Tessellation_samples out;
  // key of a lattice point: its support vertices with integer weights, sorted by vertex id
  typedef std::array<std::pair<std::size_t, int>, 3> Key;
  std::map<Key, std::uint32_t> index;
  std::size_t t = 0;
  for(const auto& T : domain) {
    std::vector<std::uint32_t> local;
    for(int i = density; i >= 0; --i)
      for(int j = density - i; j >= 0; --j) {
        const int k = density - i - j;
        Key key{{{T[0], i}, {T[1], j}, {T[2], k}}};
        for(auto& p : key)
          if(p.second == 0) p.first = std::size_t(-1); // drop vertices of zero weight from the key
        std::sort(key.begin(), key.end());
        auto it = index.emplace(key, std::uint32_t(out.samples.size()));
        if(it.second)
          out.samples.push_back({t, {{double(i) / density, double(j) / density, double(k) / density}}});
        local.push_back(it.first->second);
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

} // namespace Manifold_splines
} // namespace CGAL

#endif
