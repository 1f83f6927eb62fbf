// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef MANIFOLD_SPLINES_FUZZ_PSP_H
#define MANIFOLD_SPLINES_FUZZ_PSP_H

// Harness of the `.psp` reader: the bytes through `read_polycube_spline()`; a spline that is read is
// evaluated at the centre of every square of P (values must be finite).

#include "fuzz_support.h"

#include <CGAL/Manifold_splines/IO/Polycube_spline_file.h>

#include <cmath>

namespace ms_fuzz {

inline int fuzz_psp(const std::uint8_t* data, std::size_t size)
{
  namespace MS = CGAL::Manifold_splines;
  Temp_file file(data, size, ".psp");
  refusal_is_fine([&] {
    const auto spline = MS::IO::read_polycube_spline(file.name());
    for(int s = 0; s < spline->square_complex().number_of_squares(); ++s) {
      const auto v = spline->evaluate(s, 0.5, 0.5).value;  // a centre is never a corner
      if(!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]))) __builtin_trap();
    }
  });
  return 0;
}

} // namespace ms_fuzz

#endif // MANIFOLD_SPLINES_FUZZ_PSP_H
