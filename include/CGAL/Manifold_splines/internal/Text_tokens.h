// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_TEXT_TOKENS_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_TEXT_TOKENS_H

/// \file Text_tokens.h
/// The token rules shared by the strict text readers (OFF, OBJ, STL, PLY headers, field files): a
/// line is split at white space, a number must be the whole token, and a count or index is digits
/// only, so that `1,x`, `1.000` or `12abc` are errors rather than the number in front.

#include <cctype>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

/// Splits `line` into white-space separated tokens; with `comment` set, the line ends at its first
/// occurrence.
inline void split_tokens(const std::string& line, std::vector<std::string>& tokens, char comment = '\0')
{
  tokens.clear();
  const std::size_t end = comment ? line.find(comment) : std::string::npos;
  const std::size_t n = (end == std::string::npos) ? line.size() : end;
  std::size_t i = 0;
  while(i < n) {
    while(i < n && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    std::size_t j = i;
    while(j < n && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if(j > i) tokens.emplace_back(line, i, j - i);
    i = j;
  }
}

/// A non-negative integer written with digits only, at most `max_digits` of them (so that it cannot
/// overflow `std::size_t`).
inline bool parse_digits(const std::string& t, std::size_t& v, std::size_t max_digits = 18)
{
  if(t.empty() || t.size() > max_digits) return false;
  v = 0;
  for(char c : t) {
    if(c < '0' || c > '9') return false;
    v = 10 * v + static_cast<std::size_t>(c - '0');
  }
  return true;
}

/// The whole token read as a double ("nan" and "inf" are accepted: callers report them as
/// non-finite with their own context).
inline bool parse_whole_double(const std::string& t, double& v)
{
  const char* b = t.c_str();
  char* e = nullptr;
  errno = 0;
  v = std::strtod(b, &e);
  return e != b && *e == '\0';
}

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_TEXT_TOKENS_H
