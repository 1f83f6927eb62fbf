// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_STRICT_OBJ_STL_READER_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_STRICT_OBJ_STL_READER_H

/// \file Strict_obj_stl_reader.h
/// Strict readers for OBJ and STL (ASCII and binary) that name the offending line. CGAL's readers are
/// lenient in ways that hurt here: its STL reader keys a `std::map` on the coordinates, which a NaN
/// read from a binary file breaks, falls back from ASCII to binary (and back) on a failure, and accepts
/// a binary file longer or shorter than its triangle count; its OBJ reader truncates a face at an index
/// that does not fit an `int`. These readers produce the same soups (an STL soup has three corners per
/// triangle, welded later) or a message.

#include <CGAL/Manifold_splines/internal/Strict_off_reader.h>
#include <CGAL/Manifold_splines/internal/Text_tokens.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

// An OBJ vertex reference `i`, `i/j`, `i//k` or `i/j/k`: the position index `i` (non-zero, negative
// for a reference relative to the end) and digits-only texture and normal indices.
inline bool obj_parse_reference(const std::string& t, long long& i)
{
  const std::size_t slash = t.find('/');
  const std::string head = t.substr(0, slash);
  std::size_t k = (!head.empty() && head[0] == '-') ? 1 : 0;
  if(head.size() == k || head.size() > k + 12) return false;
  for(std::size_t m = k; m < head.size(); ++m)
    if(head[m] < '0' || head[m] > '9') return false;
  i = std::stoll(head);
  if(i == 0) return false;
  if(slash == std::string::npos) return true;
  std::size_t slashes = 0;
  for(std::size_t m = slash; m < t.size(); ++m) {
    if(t[m] == '/') {
      if(++slashes > 2) return false;
    } else if(t[m] < '0' || t[m] > '9' || m - slash > 24) {
      return false;
    }
  }
  return true;
}

// OBJ statements that carry no geometry for a polygon soup (CGAL's reader ignores the same ones).
inline bool obj_ignored_statement(const std::string& s)
{
  static const char* const ignored[] = {
      "vt", "vn", "vp", "bevel", "lod", "ctech", "c_interp", "usemap", "usemtl", "stech", "d_interp", "mtllib",
      "shadow_obj", "trace_obj", "o", "g", "s", "p", "cstype", "deg", "step", "bmat", "con", "curv", "curv2",
      "surf", "parm", "trim", "hole", "scrv", "sp", "end", "surf_1", "q0_1", "q1_1", "curv2d_1", "surf_2", "q0_2",
      "q1_2", "curv2d_2", "bsp", "bzp", "cdc", "cdp", "res"};
  for(const char* k : ignored)
    if(s == k) return true;
  return false;
}

/// Reads an OBJ file: `v x y z [w ...]` (extra values, a weight or a colour, are ignored), `f` with
/// vertex references (negative ones relative to the vertices read so far), `#` comments and the
/// statements without geometry. Anything else is an error naming the line; indices are checked
/// against the vertex count.
inline Off_read_result read_obj_strict(const std::string& filename)
{
  Off_read_result r;
  std::ifstream in(filename, std::ios::binary);
  if(!in) {
    r.error = "cannot open file";
    return r;
  }
  std::string line;
  std::vector<std::string> tok;
  std::size_t lineno = 0, first_forward_line = 0;
  long long largest = 0;
  auto fail = [&](const std::string& msg) {
    r.ok = false;
    r.error = msg;
    r.line = lineno;
    return r;
  };
  while(std::getline(in, line)) {
    ++lineno;
    if(!line.empty() && line.back() == '\r') line.pop_back();
    split_tokens(line, tok, '#');
    if(tok.empty()) continue;
    const std::string& k = tok[0];
    if(k == "v") {
      if(tok.size() < 4) return fail("vertex record has " + std::to_string(tok.size() - 1) + " values, 3 coordinates expected");
      std::array<double, 3> p;
      for(std::size_t m = 1; m < tok.size(); ++m) {
        double v;
        if(!parse_whole_double(tok[m], v)) return fail("vertex record: '" + tok[m] + "' is not a number");
        if(m <= 3) p[m - 1] = v;
      }
      r.points.push_back(p);
    } else if(k == "f") {
      if(tok.size() < 2) return fail("face record without vertices");
      std::vector<std::size_t> poly;
      poly.reserve(tok.size() - 1);
      for(std::size_t m = 1; m < tok.size(); ++m) {
        long long i = 0;
        if(!obj_parse_reference(tok[m], i)) return fail("face record: '" + tok[m] + "' is not a vertex reference");
        const long long n = static_cast<long long>(r.points.size());
        if(i < 0) {
          if(-i > n) return fail("face record: relative reference " + tok[m] + " before the first vertex");
          i = n + i;
        } else {
          i -= 1;
          if(i >= n && first_forward_line == 0) first_forward_line = lineno;
          largest = std::max(largest, i);
        }
        poly.push_back(static_cast<std::size_t>(i));
      }
      r.polygons.push_back(std::move(poly));
    } else if(!obj_ignored_statement(k)) {
      return fail("unsupported OBJ statement '" + k + "'");
    }
  }
  if(largest >= static_cast<long long>(r.points.size())) {
    lineno = first_forward_line;
    return fail("face record: vertex " + std::to_string(largest + 1) + " out of range (" +
                std::to_string(r.points.size()) + " vertices)");
  }
  if(r.polygons.empty()) {
    lineno = 0;
    return fail("no face record");
  }
  r.ok = true;
  return r;
}

// Little-endian float at `p`.
inline double stl_float(const unsigned char* p)
{
  const std::uint32_t u = std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) | (std::uint32_t(p[2]) << 16) |
                          (std::uint32_t(p[3]) << 24);
  float f;
  std::memcpy(&f, &u, 4);
  return double(f);
}

// A binary STL: 80 header bytes, a triangle count N, N records of 50 bytes; the size must be exact.
inline Off_read_result read_binary_stl(std::ifstream& in, std::size_t file_size)
{
  Off_read_result r;
  unsigned char head[84];
  if(file_size < 84 || !in.read(reinterpret_cast<char*>(head), 84)) {
    r.error = "not an ASCII STL (no 'solid' line) and shorter than the 84 bytes of a binary STL header";
    return r;
  }
  const std::uint64_t n = std::uint64_t(head[80]) | (std::uint64_t(head[81]) << 8) | (std::uint64_t(head[82]) << 16) |
                          (std::uint64_t(head[83]) << 24);
  if(84 + 50 * n != file_size) {
    r.error = "binary STL header announces " + std::to_string(n) + " triangles (84 + 50 x " + std::to_string(n) +
              " = " + std::to_string(84 + 50 * n) + " bytes) but the file has " + std::to_string(file_size) + " bytes";
    return r;
  }
  r.points.reserve(3 * n);
  r.polygons.reserve(n);
  unsigned char rec[50];
  for(std::uint64_t t = 0; t < n; ++t) {
    if(!in.read(reinterpret_cast<char*>(rec), 50)) {
      r.error = "cannot read triangle " + std::to_string(t);
      return r;
    }
    for(int c = 0; c < 3; ++c)  // the normal (bytes 0-11) is ignored
      r.points.push_back({{stl_float(rec + 12 + 12 * c), stl_float(rec + 16 + 12 * c), stl_float(rec + 20 + 12 * c)}});
    r.polygons.push_back({r.points.size() - 3, r.points.size() - 2, r.points.size() - 1});
  }
  r.ok = true;
  return r;
}

// An ASCII STL: one or more solids `solid [name]`, facets `facet normal nx ny nz / outer loop /
// vertex x y z (3 times) / endloop / endfacet`, `endsolid [name]`; tokens may be split across lines.
inline Off_read_result read_ascii_stl(std::ifstream& in)
{
  Off_read_result r;
  std::string line;
  std::vector<std::string> tok;
  std::size_t lineno = 0, t = 0;
  bool eof = false;
  auto fail = [&](const std::string& msg) {
    r.ok = false;
    r.error = msg;
    r.line = lineno;
    return r;
  };
  // the next token, or "" at end of file (a '#' has no special meaning in STL)
  auto next = [&]() -> std::string {
    while(t >= tok.size()) {
      if(eof || !std::getline(in, line)) {
        eof = true;
        return std::string();
      }
      ++lineno;
      t = 0;
      split_tokens(line, tok);
    }
    return tok[t++];
  };
  auto expect = [&](const char* word) -> bool { return next() == word; };
  auto number = [&](double& v) -> bool { return parse_whole_double(next(), v); };
  if(!expect("solid")) return fail("missing 'solid'");
  tok.clear();  // the rest of the 'solid' line is the name
  while(true) {
    const std::string k = next();
    if(k == "endsolid") {
      tok.clear();  // the rest of the 'endsolid' line is the name
      const std::string s = next();
      if(s.empty()) break;
      if(s != "solid") return fail("unexpected content after 'endsolid'");
      tok.clear();  // another solid follows (several in one file)
      continue;
    }
    if(k.empty()) return fail("unexpected end of file: missing 'endsolid'");
    if(k != "facet") return fail("expected 'facet' or 'endsolid', found '" + k + "'");
    double v;
    if(!expect("normal") || !number(v) || !number(v) || !number(v))
      return fail("malformed facet: expected 'facet normal nx ny nz'");
    if(!expect("outer") || !expect("loop")) return fail("malformed facet: expected 'outer loop'");
    for(int c = 0; c < 3; ++c) {
      std::array<double, 3> p;
      if(!expect("vertex") || !number(p[0]) || !number(p[1]) || !number(p[2]))
        return fail("malformed facet: expected 'vertex x y z' (3 per facet)");
      r.points.push_back(p);
    }
    if(!expect("endloop") || !expect("endfacet")) return fail("malformed facet: expected 'endloop endfacet' after 3 vertices");
    r.polygons.push_back({r.points.size() - 3, r.points.size() - 2, r.points.size() - 1});
  }
  r.ok = true;
  r.line = 0;
  return r;
}

/// Reads an STL file of `file_size` bytes: ASCII when it starts with `solid` and a separator (after
/// white space) and is not a binary STL of exactly the right size (binary headers may start with
/// `solid` too), binary otherwise.
inline Off_read_result read_stl_strict(const std::string& filename, std::size_t file_size)
{
  std::ifstream in(filename, std::ios::binary);
  if(!in) {
    Off_read_result r;
    r.error = "cannot open file";
    return r;
  }
  char head[84] = {};
  in.read(head, 84);
  const std::size_t got = std::size_t(in.gcount());
  std::size_t i = 0;
  while(i < got && std::isspace(static_cast<unsigned char>(head[i]))) ++i;
  const bool solid = got >= i + 6 && std::strncmp(head + i, "solid", 5) == 0 &&
                     std::isspace(static_cast<unsigned char>(head[i + 5]));
  bool binary_size = false;
  if(got == 84) {
    const std::uint64_t n = std::uint64_t(static_cast<unsigned char>(head[80])) |
                            (std::uint64_t(static_cast<unsigned char>(head[81])) << 8) |
                            (std::uint64_t(static_cast<unsigned char>(head[82])) << 16) |
                            (std::uint64_t(static_cast<unsigned char>(head[83])) << 24);
    binary_size = 84 + 50 * n == file_size;
  }
  in.clear();
  in.seekg(0);
  return (solid && !binary_size) ? read_ascii_stl(in) : read_binary_stl(in, file_size);
}

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_STRICT_OBJ_STL_READER_H
