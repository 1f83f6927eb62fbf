// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_STRICT_OFF_READER_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_STRICT_OFF_READER_H

/// \file Strict_off_reader.h
/// A strict reader for ASCII OFF files that names the offending line. CGAL's OFF reader accepts some
/// malformed files silently (a face record whose vertex count disagrees with its indices is read with
/// a colour value taken as an index), so OFF input is parsed here instead.

#include <array>
#include <cctype>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

/// Result of `read_off_strict()`: either the soup, or an error message (with its line number, 0 if
/// not tied to a line). `binary` means the file is a binary OFF, which this reader leaves to CGAL.
struct Off_read_result
{
  bool ok = false;
  bool binary = false;
  bool empty_file = false;
  std::string error;
  std::size_t line = 0;
  std::vector<std::array<double, 3> > points;
  std::vector<std::vector<std::size_t> > polygons;
};

// Splits a line into whitespace-separated tokens after removing a '#' comment.
inline void off_tokenize(const std::string& line, std::vector<std::string>& tokens)
{
  tokens.clear();
  const std::size_t end = line.find('#');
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

// A whole token parsed as a double ("nan"/"inf" accepted: they are reported later as non-finite).
inline bool off_parse_double(const std::string& t, double& v)
{
  const char* b = t.c_str();
  char* e = nullptr;
  errno = 0;
  v = std::strtod(b, &e);
  return e != b && *e == '\0';
}

// A whole token parsed as a non-negative integer: digits only, so "1.000" is not an index.
inline bool off_parse_index(const std::string& t, std::size_t& v)
{
  if(t.empty() || t.size() > 18) return false;
  v = 0;
  for(char c : t) {
    if(c < '0' || c > '9') return false;
    v = 10 * v + static_cast<std::size_t>(c - '0');
  }
  return true;
}

/// Reads an ASCII OFF file (header `OFF` with the optional `ST`, `C`, `N`, `4`, `n` prefixes of the
/// Geomview format; the counts may follow the header on the same line). Each vertex record holds at
/// least three numbers (extra numbers: normal, colour, texture); each face record is one line
/// `k i_1 ... i_k` optionally followed by a colour (1, 3 or 4 numbers). Anything else is an error that
/// names the line.
inline Off_read_result read_off_strict(const std::string& filename)
{
  Off_read_result r;
  std::ifstream in(filename, std::ios::binary);
  if(!in) {
    r.error = "cannot open file";
    return r;
  }
  std::string line;
  std::vector<std::string> tok;
  std::size_t lineno = 0;
  auto fail = [&](const std::string& msg) {
    r.ok = false;
    r.error = msg;
    r.line = lineno;
    return r;
  };
  // Next non-empty (after comment removal) line, or false at end of file.
  auto next = [&]() -> bool {
    while(std::getline(in, line)) {
      ++lineno;
      if(!line.empty() && line.back() == '\r') line.pop_back();
      off_tokenize(line, tok);
      if(!tok.empty()) return true;
    }
    return false;
  };

  if(!next()) {
    r.empty_file = true;
    return fail("file is empty");
  }
  const std::string header = tok[0];
  {
    std::string h = header;
    if(h.size() < 3 || h.compare(h.size() - 3, 3, "OFF") != 0)
      return fail("missing OFF header (found '" + header + "')");
    std::string prefix = h.substr(0, h.size() - 3);
    if(prefix.compare(0, 2, "ST") == 0) prefix.erase(0, 2);
    for(char c : prefix)
      if(c != 'C' && c != 'N')
        return fail("unsupported OFF variant '" + header + "' (only 3D OFF, COFF, NOFF, STOFF are read)");
  }
  std::size_t first = 1;
  if(tok.size() > 1 && tok[1] == "BINARY") {
    r.binary = true;
    return r;
  }
  if(tok.size() == first) {
    if(!next()) return fail("unexpected end of file: missing the counts line 'nv nf ne'");
    first = 0;
  }
  std::size_t nv = 0, nf = 0, ne = 0;
  if(tok.size() - first < 2 || tok.size() - first > 3 || !off_parse_index(tok[first], nv) ||
     !off_parse_index(tok[first + 1], nf) || (tok.size() - first == 3 && !off_parse_index(tok[first + 2], ne)))
    return fail("malformed counts line: expected 'nv nf ne' (non-negative integers)");

  r.points.reserve(nv);
  for(std::size_t i = 0; i < nv; ++i) {
    if(!next())
      return fail("unexpected end of file: " + std::to_string(nv) + " vertices announced, " +
                  std::to_string(i) + " found");
    if(tok.size() < 3)
      return fail("vertex record " + std::to_string(i) + " has " + std::to_string(tok.size()) +
                  " values, at least 3 coordinates expected");
    std::array<double, 3> p;
    for(std::size_t k = 0; k < tok.size(); ++k) {
      double v;
      if(!off_parse_double(tok[k], v))
        return fail("vertex record " + std::to_string(i) + ": '" + tok[k] + "' is not a number");
      if(k < 3) p[k] = v;
    }
    r.points.push_back(p);
  }

  r.polygons.reserve(nf);
  for(std::size_t f = 0; f < nf; ++f) {
    if(!next())
      return fail("unexpected end of file: " + std::to_string(nf) + " faces announced, " +
                  std::to_string(f) + " found");
    std::size_t k = 0;
    if(!off_parse_index(tok[0], k) || k == 0)
      return fail("face record " + std::to_string(f) + ": '" + tok[0] +
                  "' is not a vertex count (positive integer)");
    if(tok.size() < k + 1)
      return fail("face record " + std::to_string(f) + " announces " + std::to_string(k) +
                  " vertices but lists " + std::to_string(tok.size() - 1) + " values");
    std::vector<std::size_t> poly(k);
    for(std::size_t j = 0; j < k; ++j) {
      if(!off_parse_index(tok[j + 1], poly[j]))
        return fail("face record " + std::to_string(f) + " announces " + std::to_string(k) +
                    " vertices but value " + std::to_string(j + 1) + " ('" + tok[j + 1] +
                    "') is not a vertex index");
      if(poly[j] >= nv)
        return fail("face record " + std::to_string(f) + ": vertex index " + std::to_string(poly[j]) +
                    " out of range (" + std::to_string(nv) + " vertices)");
    }
    // Optional colour: an index into a colour map, RGB or RGBA.
    const std::size_t extra = tok.size() - 1 - k;
    if(extra != 0 && extra != 1 && extra != 3 && extra != 4)
      return fail("face record " + std::to_string(f) + " announces " + std::to_string(k) +
                  " vertices but is followed by " + std::to_string(extra) +
                  " extra values (a colour has 1, 3 or 4)");
    for(std::size_t j = k + 1; j < tok.size(); ++j) {
      double v;
      if(!off_parse_double(tok[j], v))
        return fail("face record " + std::to_string(f) + ": colour value '" + tok[j] + "' is not a number");
    }
    r.polygons.push_back(std::move(poly));
  }
  // A wrong face count usually shows up as leftover records.
  if(next())
    return fail("unexpected content after the " + std::to_string(nf) + " announced faces");
  r.ok = true;
  r.line = 0;
  return r;
}

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_STRICT_OFF_READER_H
