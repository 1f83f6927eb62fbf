// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef MANIFOLD_SPLINES_FUZZ_SUPPORT_H
#define MANIFOLD_SPLINES_FUZZ_SUPPORT_H

// What every fuzz harness shares. A harness is a function `int fuzz_<name>(const std::uint8_t*,
// std::size_t)` in its own header; it passes the bytes to one reader (through a temporary file: the
// readers take file names) and catches the package's typed exceptions, which are the expected
// refusal of a bad input. Anything else escapes: a crash, a sanitizer report, `std::bad_alloc`, any
// other exception (libFuzzer reports it as a crash, the replay test fails), or a hang (a timeout).

#include <CGAL/Manifold_splines/Exceptions.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

namespace ms_fuzz {

/// The bytes in a file of this process under /tmp (removed by the destructor); `extension` selects
/// the reader of a function that dispatches on it.
class Temp_file
{
public:
  Temp_file(const std::uint8_t* data, std::size_t size, const std::string& extension)
  {
    static unsigned long counter = 0;
    name_ = "/tmp/ms_fuzz_" + std::to_string(static_cast<long>(::getpid())) + "_" + std::to_string(counter++) + extension;
    std::ofstream os(name_, std::ios::binary | std::ios::trunc);
    os.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  ~Temp_file() { std::remove(name_.c_str()); }
  Temp_file(const Temp_file&) = delete;
  Temp_file& operator=(const Temp_file&) = delete;
  const std::string& name() const { return name_; }

private:
  std::string name_;
};

/// The message of the first refusal since the last `clear()`, for the replay's expectations.
inline std::string& first_refusal()
{
  static std::string s;
  return s;
}

/// Runs `f()`; a package exception is an accepted refusal (its message must name something).
template <class F>
void refusal_is_fine(F f)
{
  try {
    f();
  } catch(const CGAL::Manifold_splines::Error& e) {
    const std::string what = e.what();
    if(what.empty()) __builtin_trap();  // a refusal must say why
    if(first_refusal().empty()) first_refusal() = what;
  }
}

} // namespace ms_fuzz

#endif // MANIFOLD_SPLINES_FUZZ_SUPPORT_H
