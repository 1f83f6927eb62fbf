// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
//
// The libFuzzer entry point of one harness, chosen at compile time: MS_FUZZ_FUNCTION names one of the
// entry functions of fuzz_harnesses.cpp (compiled once for all the fuzzers, see CMakeLists.txt).

#include <cstddef>
#include <cstdint>

int MS_FUZZ_FUNCTION(const std::uint8_t* data, std::size_t size);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  return MS_FUZZ_FUNCTION(data, size);
}
