// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
//
// Every harness behind one non-inline entry function, so that the package's readers and pipeline are
// compiled once for all the fuzzers (each fuzzer is this object plus a two-line fuzz_target.cpp).

#include "fuzz_field.h"
#include "fuzz_mesh_readers.h"
#include "fuzz_msp.h"
#include "fuzz_pipeline.h"
#include "fuzz_psp.h"

int ms_fuzz_off(const std::uint8_t* d, std::size_t s) { return ms_fuzz::fuzz_off(d, s); }
int ms_fuzz_ply(const std::uint8_t* d, std::size_t s) { return ms_fuzz::fuzz_ply(d, s); }
int ms_fuzz_obj(const std::uint8_t* d, std::size_t s) { return ms_fuzz::fuzz_obj(d, s); }
int ms_fuzz_stl(const std::uint8_t* d, std::size_t s) { return ms_fuzz::fuzz_stl(d, s); }
int ms_fuzz_field(const std::uint8_t* d, std::size_t s) { return ms_fuzz::fuzz_field(d, s); }
int ms_fuzz_msp(const std::uint8_t* d, std::size_t s) { return ms_fuzz::fuzz_msp(d, s); }
int ms_fuzz_psp(const std::uint8_t* d, std::size_t s) { return ms_fuzz::fuzz_psp(d, s); }
int ms_fuzz_pipeline(const std::uint8_t* d, std::size_t s) { return ms_fuzz::fuzz_pipeline(d, s); }
