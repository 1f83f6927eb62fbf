// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_STRICT_OFF_READER_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_STRICT_OFF_READER_H

/// \file Strict_off_reader.h
/// A strict reader for OFF files (ASCII and binary) that names the offending line. CGAL's OFF reader
/// accepts some malformed files silently (a face record whose vertex count disagrees with its indices
/// is read with a colour value taken as an index) and resizes its arrays to the announced counts before
/// reading anything (a header announcing 2e9 vertices is a `std::bad_alloc`), so OFF input is parsed
/// here instead, with every announced count checked against the file size first.

#include <CGAL/Manifold_splines/internal/Text_tokens.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

/// Result of `read_off_strict()`: either the soup, or an error message (with its line number, 0 if
/// not tied to a line). `binary` means the file is a binary OFF.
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

// Big-endian 32-bit word at `p` (binary OFF stores every number so).
inline std::uint32_t off_be32(const unsigned char* p)
{
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | std::uint32_t(p[3]);
}

// The body of a binary OFF, from the byte after the header line: int32 counts `nv nf ne`, then per
// vertex `floats_per_vertex` float32 (position first), per face int32 `k`, `k` int32 indices, int32
// `nc` and `nc` float32 colour values (0 to 4); all big-endian.
inline void read_off_binary_body(std::istream& in, std::size_t pos, std::size_t file_size,
                                 std::size_t floats_per_vertex, Off_read_result& r)
{
  unsigned char b[16];
  auto fail = [&](const std::string& msg) {
    r.ok = false;
    r.error = msg + " (binary OFF, byte " + std::to_string(pos) + ")";
    r.line = 0;
  };
  auto words = [&](std::size_t n, std::uint32_t* w) -> bool {
    if(file_size - pos < 4 * n || !in.read(reinterpret_cast<char*>(b), std::streamsize(4 * n))) return false;
    for(std::size_t i = 0; i < n; ++i) w[i] = off_be32(b + 4 * i);
    pos += 4 * n;
    return true;
  };
  std::uint32_t c[3];
  if(!words(3, c)) return fail("unexpected end of file: missing the counts 'nv nf ne'");
  const std::size_t nv = c[0], nf = c[1];
  const std::size_t left = file_size - pos;
  if(nv > left / (4 * floats_per_vertex) || nf > (left - nv * 4 * floats_per_vertex) / 12)
    return fail("header announces " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                " faces (at least " + std::to_string(4 * floats_per_vertex) + " and 12 bytes each) but the file has only " +
                std::to_string(left) + " bytes after the counts");
  r.points.reserve(nv);
  for(std::size_t i = 0; i < nv; ++i) {
    std::uint32_t w[4];
    if(!words(3, w)) return fail("unexpected end of file in vertex " + std::to_string(i));
    std::array<double, 3> p;
    for(int k = 0; k < 3; ++k) {
      float f;
      std::memcpy(&f, &w[k], 4);
      p[std::size_t(k)] = f;
    }
    for(std::size_t k = 3; k < floats_per_vertex; ++k)
      if(!words(1, w)) return fail("unexpected end of file in vertex " + std::to_string(i));
    r.points.push_back(p);
  }
  r.polygons.reserve(nf);
  for(std::size_t f = 0; f < nf; ++f) {
    std::uint32_t k;
    if(!words(1, &k)) return fail("unexpected end of file in face " + std::to_string(f));
    if(k == 0 || k > (file_size - pos) / 4)
      return fail("face " + std::to_string(f) + " announces " + std::to_string(k) + " vertices, " +
                  std::to_string((file_size - pos) / 4) + " values are left in the file");
    std::vector<std::size_t> poly(k);
    for(std::size_t j = 0; j < k; ++j) {
      std::uint32_t id = 0;
      if(!words(1, &id)) return fail("unexpected end of file in face " + std::to_string(f));
      if(id >= nv)
        return fail("face " + std::to_string(f) + ": vertex index " + std::to_string(std::int32_t(id)) +
                    " out of range (" + std::to_string(nv) + " vertices)");
      poly[j] = id;
    }
    std::uint32_t nc, w[4];
    if(!words(1, &nc)) return fail("unexpected end of file in face " + std::to_string(f));
    if(nc > 4) return fail("face " + std::to_string(f) + " has " + std::to_string(std::int32_t(nc)) + " colour values (0 to 4)");
    if(nc > 0 && !words(nc, w)) return fail("unexpected end of file in face " + std::to_string(f));
    r.polygons.push_back(std::move(poly));
  }
  if(pos != file_size) return fail(std::to_string(file_size - pos) + " bytes after the " + std::to_string(nf) + " announced faces");
  r.ok = true;
}

/// Reads an OFF file (header `OFF` with the optional `ST`, `C`, `N` prefixes of the Geomview format;
/// the counts may follow the header on the same line). Each vertex record holds at least three numbers
/// (extra numbers: normal, colour, texture); each face record is one line `k i_1 ... i_k` optionally
/// followed by a colour (1, 3 or 4 numbers). A header `OFF BINARY` announces the binary variant (see
/// `read_off_binary_body()`). The announced counts are checked against the file size before anything
/// is reserved. Anything else is an error that names the line.
inline Off_read_result read_off_strict(const std::string& filename)
{
  Off_read_result r;
  std::ifstream in(filename, std::ios::binary);
  if(!in) {
    r.error = "cannot open file";
    return r;
  }
  in.seekg(0, std::ios::end);
  const std::streamoff end = in.tellg();
  in.seekg(0, std::ios::beg);
  if(end < 0) {
    r.error = "cannot determine the file size";
    return r;
  }
  const std::size_t file_size = std::size_t(end);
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
      split_tokens(line, tok, '#');
      if(!tok.empty()) return true;
    }
    return false;
  };

  if(!next()) {
    r.empty_file = true;
    return fail("file is empty");
  }
  const std::string header = tok[0];
  std::size_t floats_per_vertex = 3;  // binary OFF: position, normal, colour (RGBA), texture
  {
    std::string h = header;
    if(h.size() < 3 || h.compare(h.size() - 3, 3, "OFF") != 0)
      return fail("missing OFF header (found '" + header + "')");
    std::string prefix = h.substr(0, h.size() - 3);
    if(prefix.compare(0, 2, "ST") == 0) {
      prefix.erase(0, 2);
      floats_per_vertex += 2;
    }
    for(char c : prefix) {
      if(c != 'C' && c != 'N')
        return fail("unsupported OFF variant '" + header + "' (only 3D OFF, COFF, NOFF, STOFF are read)");
      floats_per_vertex += (c == 'C') ? 4 : 3;
    }
  }
  std::size_t first = 1;
  if(tok.size() > 1 && tok[1] == "BINARY") {
    r.binary = true;
    if(tok.size() > 2) return fail("unexpected values after 'BINARY' on the header line");
    const std::streamoff pos = in.tellg();
    if(pos < 0) return fail("cannot locate the end of the header line");
    read_off_binary_body(in, std::size_t(pos), file_size, floats_per_vertex, r);
    return r;
  }
  if(tok.size() == first) {
    if(!next()) return fail("unexpected end of file: missing the counts line 'nv nf ne'");
    first = 0;
  }
  std::size_t nv = 0, nf = 0, ne = 0;
  if(tok.size() - first < 2 || tok.size() - first > 3 || !parse_digits(tok[first], nv) ||
     !parse_digits(tok[first + 1], nf) || (tok.size() - first == 3 && !parse_digits(tok[first + 2], ne)))
    return fail("malformed counts line: expected 'nv nf ne' (non-negative integers)");
  // An ASCII vertex takes at least 6 bytes ("0 0 0\n"), a face at least 4 ("1 0\n"; the last line
  // may lack its newline): refuse counts the file size cannot explain before reserving anything.
  if(nv > (file_size + 1) / 6 || nf > (file_size + 1) / 4 || 6 * nv + 4 * nf > file_size + 2)
    return fail("header announces " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                " faces (at least 6 and 4 bytes each) but the file has only " + std::to_string(file_size) + " bytes");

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
      if(!parse_whole_double(tok[k], v))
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
    if(!parse_digits(tok[0], k) || k == 0)
      return fail("face record " + std::to_string(f) + ": '" + tok[0] +
                  "' is not a vertex count (positive integer)");
    if(tok.size() < k + 1)
      return fail("face record " + std::to_string(f) + " announces " + std::to_string(k) +
                  " vertices but lists " + std::to_string(tok.size() - 1) + " values");
    std::vector<std::size_t> poly(k);
    for(std::size_t j = 0; j < k; ++j) {
      if(!parse_digits(tok[j + 1], poly[j]))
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
      if(!parse_whole_double(tok[j], v))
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
