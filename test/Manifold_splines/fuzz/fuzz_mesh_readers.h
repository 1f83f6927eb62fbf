// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef MANIFOLD_SPLINES_FUZZ_MESH_READERS_H
#define MANIFOLD_SPLINES_FUZZ_MESH_READERS_H

// Harnesses of the mesh readers: the bytes as an OFF, PLY, OBJ or STL file through
// `read_triangle_mesh()` (reader, soup validation, repairs, mesh construction, mesh validation).
// An odd-sized input also asks for the repairs, so both paths are fuzzed.

#include "fuzz_support.h"

#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Surface_mesh.h>

namespace ms_fuzz {

inline int fuzz_mesh_file(const std::uint8_t* data, std::size_t size, const char* extension)
{
  namespace MS = CGAL::Manifold_splines;
  Temp_file file(data, size, extension);
  MS::Mesh_reading_options o;
  o.orient_if_possible = o.split_non_manifold_vertices = o.allow_several_components = (size % 2 == 1);
  refusal_is_fine([&] {
    CGAL::Surface_mesh<CGAL::Epick::Point_3> m;
    const MS::Mesh_validation_report r = MS::read_triangle_mesh(file.name(), m, o);
    // an accepted mesh is a valid one
    if(!r.is_valid() || num_faces(m) == 0) __builtin_trap();
  });
  return 0;
}

inline int fuzz_off(const std::uint8_t* data, std::size_t size) { return fuzz_mesh_file(data, size, ".off"); }
inline int fuzz_ply(const std::uint8_t* data, std::size_t size) { return fuzz_mesh_file(data, size, ".ply"); }
inline int fuzz_obj(const std::uint8_t* data, std::size_t size) { return fuzz_mesh_file(data, size, ".obj"); }
inline int fuzz_stl(const std::uint8_t* data, std::size_t size) { return fuzz_mesh_file(data, size, ".stl"); }

} // namespace ms_fuzz

#endif // MANIFOLD_SPLINES_FUZZ_MESH_READERS_H
