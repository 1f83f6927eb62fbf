// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef MANIFOLD_SPLINES_FUZZ_FIELD_H
#define MANIFOLD_SPLINES_FUZZ_FIELD_H

// Harness of the per-vertex field reader: the bytes as a PLY file when they start with "ply", as a
// text file otherwise, read for 4 vertices (the seeds' count) and for 10^9 (which must not make the
// reader reserve anything).

#include "fuzz_support.h"

#include <CGAL/Manifold_splines/IO/Vertex_field_file.h>

#include <cmath>
#include <cstring>

namespace ms_fuzz {

inline int fuzz_field(const std::uint8_t* data, std::size_t size)
{
  namespace MS = CGAL::Manifold_splines;
  const bool ply = size >= 3 && std::memcmp(data, "ply", 3) == 0;
  Temp_file file(data, size, ply ? ".ply" : ".txt");
  auto read = [&](std::size_t n) {
    const std::vector<double> v = MS::IO::read_vertex_field(file.name(), n);
    if(v.size() != n) __builtin_trap();
    for(double x : v)
      if(!std::isfinite(x)) __builtin_trap();
  };
  refusal_is_fine([&] { read(4); });
  try {
    read(1000000000);  // always refused (no input is that long); not recorded as the input's refusal
  } catch(const MS::Error&) {
  }
  return 0;
}

} // namespace ms_fuzz

#endif // MANIFOLD_SPLINES_FUZZ_FIELD_H
