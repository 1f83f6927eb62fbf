// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef MANIFOLD_SPLINES_FUZZ_MSP_H
#define MANIFOLD_SPLINES_FUZZ_MSP_H

// Harness of the `.msp` reader: the bytes through `read_manifold_spline()`; a spline that is read is
// evaluated at the centre of every domain face that is not a ghost face (values must be finite).

#include "fuzz_support.h"

#include <CGAL/Manifold_splines/IO/Manifold_spline_file.h>

namespace ms_fuzz {

inline int fuzz_msp(const std::uint8_t* data, std::size_t size)
{
  namespace MS = CGAL::Manifold_splines;
  Temp_file file(data, size, ".msp");
  refusal_is_fine([&] {
    MS::IO::Manifold_spline_bundle<CGAL::Epick::Point_3, 3> b;
    MS::IO::read_manifold_spline(file.name(), b);
    for(auto f : faces(b.mesh)) {
      if(b.ghost[std::size_t(f)]) continue;
      refusal_is_fine([&] {  // a face of a singular neighbourhood is out of the domain
        const auto v = b.spline->evaluate(f, {{1.0 / 3, 1.0 / 3, 1.0 / 3}}).value;
        if(!v.allFinite()) __builtin_trap();  // finite control points and knots give finite values
      });
    }
  });
  return 0;
}

} // namespace ms_fuzz

#endif // MANIFOLD_SPLINES_FUZZ_MSP_H
