// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_PLY_SCANNER_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_PLY_SCANNER_H

/// \file Ply_scanner.h
/// A strict scanner of PLY files: parses the header (magic line, format line, elements and their
/// properties in a valid order, end_header), checks the announced counts against the file size, then
/// walks the whole body (ASCII records one per line, binary list counts against the bytes left) and
/// optionally captures the values of one scalar property. CGAL's PLY reader trusts the file: a
/// `property` line before any `element` line dereferences an empty vector, and a list count read from
/// the body is handed to `std::vector::resize()` unchecked. A file this scanner accepts is safe for it.

#include <CGAL/Manifold_splines/internal/Text_tokens.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

enum class Ply_type { none, int8, uint8, int16, uint16, int32, uint32, float32, float64 };

inline Ply_type ply_type_from_name(const std::string& s)
{
  if(s == "char" || s == "int8") return Ply_type::int8;
  if(s == "uchar" || s == "uint8") return Ply_type::uint8;
  if(s == "short" || s == "int16") return Ply_type::int16;
  if(s == "ushort" || s == "uint16") return Ply_type::uint16;
  if(s == "int" || s == "int32") return Ply_type::int32;
  if(s == "uint" || s == "uint32") return Ply_type::uint32;
  if(s == "float" || s == "float32") return Ply_type::float32;
  if(s == "double" || s == "float64") return Ply_type::float64;
  return Ply_type::none;
}

inline std::size_t ply_type_size(Ply_type t)
{
  switch(t) {
    case Ply_type::int8: case Ply_type::uint8: return 1;
    case Ply_type::int16: case Ply_type::uint16: return 2;
    case Ply_type::int32: case Ply_type::uint32: case Ply_type::float32: return 4;
    case Ply_type::float64: return 8;
    case Ply_type::none: break;
  }
  return 0;
}

inline bool ply_type_is_integral(Ply_type t)
{
  return t != Ply_type::none && t != Ply_type::float32 && t != Ply_type::float64;
}

struct Ply_property
{
  std::string name;
  Ply_type type = Ply_type::none;        // the scalar type, or the item type of a list
  Ply_type count_type = Ply_type::none;  // the type of a list's count; `none` for a scalar
  std::size_t line = 0;                  // header line
  bool is_list() const { return count_type != Ply_type::none; }
};

struct Ply_element
{
  std::string name;
  std::size_t count = 0;
  std::size_t line = 0;  // header line
  std::vector<Ply_property> properties;
};

enum class Ply_format { ascii, binary_little_endian, binary_big_endian };

/// What `scan_ply()` found: the header, the captured values, or the first problem (`line` is the
/// line of the header or of the ASCII body; 0 for a problem not tied to a line, e.g. in a binary body).
struct Ply_scan_result
{
  bool ok = false;
  std::string error;
  std::size_t line = 0;
  Ply_format format = Ply_format::ascii;
  std::vector<Ply_element> elements;
  std::vector<double> values;  // the captured property, one value per record
};

/// Which scalar property `scan_ply()` should capture (indices into the header; the default captures nothing).
struct Ply_capture
{
  std::size_t element = std::size_t(-1);
  std::size_t property = std::size_t(-1);
};

// One ASCII value of type `t` as a double; integers must be whole and within the type's range,
// floating-point values finite and within the type's range (CGAL's stream extraction fails otherwise).
inline bool ply_parse_ascii(const std::string& tok, Ply_type t, double& v)
{
  const char* b = tok.c_str();
  char* e = nullptr;
  errno = 0;
  if(ply_type_is_integral(t)) {
    const long long x = std::strtoll(b, &e, 10);
    if(e == b || *e != '\0' || errno == ERANGE) return false;
    long long lo = 0, hi = 0;
    switch(t) {
      case Ply_type::int8: lo = -128; hi = 127; break;
      case Ply_type::uint8: hi = 255; break;
      case Ply_type::int16: lo = -32768; hi = 32767; break;
      case Ply_type::uint16: hi = 65535; break;
      case Ply_type::int32: lo = -2147483648LL; hi = 2147483647LL; break;
      default: hi = 4294967295LL; break;
    }
    if(x < lo || x > hi || (lo == 0 && tok[0] == '-')) return false;
    v = double(x);
    return true;
  }
  v = std::strtod(b, &e);
  if(e == b || *e != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
  return t == Ply_type::float64 || std::fabs(v) <= double(std::numeric_limits<float>::max());
}

// One binary value of type `t` (file byte order `big`) as a double.
inline double ply_decode_binary(const unsigned char* p, Ply_type t, bool big)
{
  unsigned char b[8];
  const std::size_t n = ply_type_size(t);
  for(std::size_t i = 0; i < n; ++i) b[i] = big ? p[n - 1 - i] : p[i];  // to little endian
  std::uint64_t u = 0;
  for(std::size_t i = n; i-- > 0;) u = (u << 8) | b[i];
  switch(t) {
    case Ply_type::int8: return double(std::int8_t(std::uint8_t(u)));
    case Ply_type::uint8: return double(std::uint8_t(u));
    case Ply_type::int16: return double(std::int16_t(std::uint16_t(u)));
    case Ply_type::uint16: return double(std::uint16_t(u));
    case Ply_type::int32: return double(std::int32_t(std::uint32_t(u)));
    case Ply_type::uint32: return double(std::uint32_t(u));
    case Ply_type::float32: {
      const std::uint32_t w = std::uint32_t(u);
      float f;
      std::memcpy(&f, &w, 4);
      return double(f);
    }
    case Ply_type::float64: {
      double d;
      std::memcpy(&d, &u, 8);
      return d;
    }
    case Ply_type::none: break;
  }
  return 0;
}

// The fewest bytes one record of `e` can take: binary, the fixed sizes and list counts; ASCII, one
// character and one separator per value (an empty list is its count alone).
inline std::size_t ply_min_record_bytes(const Ply_element& e, Ply_format f)
{
  std::size_t n = 0;
  for(const Ply_property& p : e.properties)
    n += (f == Ply_format::ascii) ? 2 : ply_type_size(p.is_list() ? p.count_type : p.type);
  return n;
}

// Parses the header of `in` (opened in binary mode). On success `r.elements` and `r.format` are set,
// `body_start` is the offset of the first body byte, `header_lines` the number of header lines, and
// true is returned; otherwise `r.error` and `r.line` are set.
inline bool ply_read_header(std::istream& in, std::size_t file_size, Ply_scan_result& r, std::size_t& body_start,
                            std::size_t& header_lines)
{
  std::string line;
  std::vector<std::string> tok;
  std::size_t lineno = 0;
  auto fail = [&](const std::string& msg) {
    r.error = msg;
    r.line = lineno;
    return false;
  };
  auto next = [&]() -> bool {
    if(!std::getline(in, line)) return false;
    ++lineno;
    if(!line.empty() && line.back() == '\r') line.pop_back();
    split_tokens(line, tok);
    return true;
  };
  if(!next() || tok.size() != 1 || tok[0] != "ply") return fail("missing the magic line 'ply'");
  if(!next() || tok.size() != 3 || tok[0] != "format")
    return fail("expected the format line 'format ascii|binary_little_endian|binary_big_endian 1.0'");
  if(tok[1] == "ascii") r.format = Ply_format::ascii;
  else if(tok[1] == "binary_little_endian") r.format = Ply_format::binary_little_endian;
  else if(tok[1] == "binary_big_endian") r.format = Ply_format::binary_big_endian;
  else return fail("unknown PLY format '" + tok[1] + "'");
  if(tok[2] != "1.0") return fail("unsupported PLY version '" + tok[2] + "' (1.0 is read)");
  while(true) {
    if(!next()) return fail("unexpected end of file in the header (no 'end_header' line)");
    if(tok.empty()) return fail("empty line in the header");
    const std::string& k = tok[0];
    if(k == "comment" || k == "obj_info") continue;
    if(k == "end_header") {
      if(tok.size() != 1) return fail("unexpected values after 'end_header'");
      break;
    }
    if(k == "element") {
      Ply_element e;
      if(tok.size() != 3 || !parse_digits(tok[2], e.count, 15))
        return fail("malformed element line: expected 'element <name> <count>'");
      e.name = tok[1];
      e.line = lineno;
      r.elements.push_back(std::move(e));
      continue;
    }
    if(k != "property") return fail("unknown header keyword '" + k + "'");
    if(r.elements.empty()) return fail("'property' line before any 'element' line");
    Ply_property p;
    p.line = lineno;
    if(tok.size() >= 2 && tok[1] == "list") {
      if(tok.size() != 5) return fail("malformed list property: expected 'property list <count type> <item type> <name>'");
      p.count_type = ply_type_from_name(tok[2]);
      p.type = ply_type_from_name(tok[3]);
      p.name = tok[4];
      if(!ply_type_is_integral(p.count_type))
        return fail("list property '" + p.name + "': the count type '" + tok[2] + "' is not an integer type");
      if(p.type == Ply_type::none) return fail("list property '" + p.name + "': unknown item type '" + tok[3] + "'");
    } else {
      if(tok.size() != 3) return fail("malformed property line: expected 'property <type> <name>'");
      p.type = ply_type_from_name(tok[1]);
      p.name = tok[2];
      if(p.type == Ply_type::none) return fail("property '" + p.name + "': unknown type '" + tok[1] + "'");
    }
    r.elements.back().properties.push_back(std::move(p));
  }
  const std::streamoff pos = in.tellg();
  if(pos < 0) return fail("cannot locate the end of the header");
  body_start = std::size_t(pos);
  header_lines = lineno;
  // The counts must be explained by the bytes after the header before anything is read.
  const std::size_t body = file_size > body_start ? file_size - body_start : 0;
  std::size_t needed = 0;
  for(const Ply_element& e : r.elements) {
    lineno = e.line;
    if(e.properties.empty()) {
      if(e.count > 0) return fail("element '" + e.name + "' has no property");
      continue;
    }
    const std::size_t m = ply_min_record_bytes(e, r.format);
    if(e.count > (body + 1) / m || needed + e.count * m > body + 1)
      return fail("header announces " + std::to_string(e.count) + " '" + e.name + "' elements (at least " +
                  std::to_string(m) + " bytes each) but the file has only " + std::to_string(body) +
                  " bytes after the header");
    needed += e.count * m;
  }
  return true;
}

// Walks an ASCII body: one record per line (blank lines skipped), every value parsed.
inline bool ply_walk_ascii(std::istream& in, std::size_t header_lines, const Ply_capture& cap, Ply_scan_result& r)
{
  std::string line;
  std::vector<std::string> tok;
  std::size_t lineno = header_lines;
  auto fail = [&](const std::string& msg) {
    r.error = msg;
    r.line = lineno;
    return false;
  };
  auto next = [&]() -> bool {
    while(std::getline(in, line)) {
      ++lineno;
      split_tokens(line, tok);
      if(!tok.empty()) return true;
    }
    return false;
  };
  for(std::size_t ei = 0; ei < r.elements.size(); ++ei) {
    const Ply_element& e = r.elements[ei];
    for(std::size_t i = 0; i < e.count; ++i) {
      const std::string where = "'" + e.name + "' record " + std::to_string(i);
      if(!next())
        return fail("unexpected end of file: " + std::to_string(e.count) + " '" + e.name + "' records announced, " +
                    std::to_string(i) + " found");
      std::size_t t = 0;
      for(std::size_t pi = 0; pi < e.properties.size(); ++pi) {
        const Ply_property& p = e.properties[pi];
        double v = 0;
        std::size_t items = 1;
        if(p.is_list()) {
          if(t >= tok.size() || !ply_parse_ascii(tok[t], p.count_type, v) || v < 0)
            return fail(where + ": missing or invalid count of list '" + p.name + "'");
          ++t;
          items = std::size_t(v);
        }
        if(items > tok.size() - t)
          return fail(where + " has " + std::to_string(tok.size()) + " values, too few for its properties (at '" +
                      p.name + "')");
        for(std::size_t j = 0; j < items; ++j, ++t)
          if(!ply_parse_ascii(tok[t], p.type, v))
            return fail(where + ": '" + tok[t] + "' is not a valid value of '" + p.name + "'");
        if(ei == cap.element && pi == cap.property) r.values.push_back(v);
      }
      if(t != tok.size())
        return fail(where + " has " + std::to_string(tok.size()) + " values, " + std::to_string(t) +
                    " expected by its properties");
    }
  }
  if(next()) return fail("unexpected content after the last announced record");
  return true;
}

// Walks a binary body: list counts non-negative and within the bytes left, no byte left over.
inline bool ply_walk_binary(std::istream& in, std::size_t body_start, std::size_t file_size, const Ply_capture& cap,
                            Ply_scan_result& r)
{
  const bool big = r.format == Ply_format::binary_big_endian;
  std::size_t pos = body_start;
  unsigned char buf[8];
  auto fail = [&](const std::string& msg) {
    r.error = msg + " (byte " + std::to_string(pos) + ")";
    r.line = 0;
    return false;
  };
  auto read = [&](Ply_type t, double& v) -> bool {
    const std::size_t n = ply_type_size(t);
    if(file_size - pos < n || !in.read(reinterpret_cast<char*>(buf), std::streamsize(n))) return false;
    pos += n;
    v = ply_decode_binary(buf, t, big);
    return true;
  };
  for(std::size_t ei = 0; ei < r.elements.size(); ++ei) {
    const Ply_element& e = r.elements[ei];
    for(std::size_t i = 0; i < e.count; ++i) {
      for(std::size_t pi = 0; pi < e.properties.size(); ++pi) {
        const Ply_property& p = e.properties[pi];
        const std::string where = "'" + e.name + "' record " + std::to_string(i) + ", property '" + p.name + "'";
        double v = 0;
        if(!p.is_list()) {
          if(!read(p.type, v)) return fail("unexpected end of file at " + where);
          if(ei == cap.element && pi == cap.property) r.values.push_back(v);
          continue;
        }
        if(!read(p.count_type, v)) return fail("unexpected end of file at " + where);
        if(v < 0) return fail(where + ": negative list count " + std::to_string(static_cast<long long>(v)));
        const std::size_t bytes = std::size_t(v) * ply_type_size(p.type);
        if(bytes > file_size - pos)
          return fail(where + ": list of " + std::to_string(std::size_t(v)) + " items but only " +
                      std::to_string(file_size - pos) + " bytes are left");
        if(!in.seekg(std::streamoff(bytes), std::ios::cur)) return fail("cannot skip " + where);
        pos += bytes;
      }
    }
  }
  if(pos != file_size) return fail(std::to_string(file_size - pos) + " bytes after the last announced record");
  return true;
}

/// Scans the PLY file `filename` of `file_size` bytes: header, counts against the size, the whole
/// body. `select(r)` is called after the header with `r.elements` filled and may choose the scalar
/// property to capture (it returns the capture, or an empty one), or set `r.error` to refuse the
/// header (then the body is not read).
template <class Select>
Ply_scan_result scan_ply(const std::string& filename, std::size_t file_size, Select select)
{
  Ply_scan_result r;
  std::ifstream in(filename, std::ios::binary);
  if(!in) {
    r.error = "cannot open file";
    return r;
  }
  std::size_t body_start = 0, header_lines = 0;
  if(!ply_read_header(in, file_size, r, body_start, header_lines)) return r;
  const Ply_capture cap = select(r);
  if(!r.error.empty()) return r;
  const bool ok = r.format == Ply_format::ascii ? ply_walk_ascii(in, header_lines, cap, r)
                                                : ply_walk_binary(in, body_start, file_size, cap, r);
  r.ok = ok;
  return r;
}

/// The first property named `name` of element `e`, or `nullptr`.
inline const Ply_property* ply_find_property(const Ply_element& e, const std::string& name)
{
  for(const Ply_property& p : e.properties)
    if(p.name == name) return &p;
  return nullptr;
}

/// Checks the header of a mesh file against what `CGAL::IO::read_polygon_soup()` assumes of it (it
/// asserts, and dereferences a null pointer without assertions, on a property of another type):
/// vertex coordinates `x y z` as float or double, face indices `vertex_indices` (or `vertex_index`)
/// as a list of int or uint, halfedge `source`/`target` as uint. Returns false and sets `r.error`
/// and `r.line` on the first violation.
inline bool ply_check_mesh_header(Ply_scan_result& r)
{
  auto fail = [&](const std::string& msg, std::size_t line) {
    r.error = msg;
    r.line = line;
    return false;
  };
  for(const Ply_element& e : r.elements) {
    if(e.name == "vertex" || e.name == "vertices") {
      for(const char* c : {"x", "y", "z"}) {
        const Ply_property* p = ply_find_property(e, c);
        if(p == nullptr) return fail("element '" + e.name + "' has no property '" + c + "'", e.line);
        if(p->is_list() || (p->type != Ply_type::float32 && p->type != Ply_type::float64))
          return fail("property '" + p->name + "' of '" + e.name + "' must be a float or double scalar", p->line);
      }
    } else if(e.name == "face" || e.name == "faces") {
      const Ply_property* p = ply_find_property(e, "vertex_indices");
      if(p == nullptr) p = ply_find_property(e, "vertex_index");
      if(p == nullptr) return fail("element '" + e.name + "' has no property 'vertex_indices'", e.line);
      if(!p->is_list() || (p->type != Ply_type::int32 && p->type != Ply_type::uint32))
        return fail("property '" + p->name + "' of '" + e.name + "' must be a list of int or uint", p->line);
    } else if(e.name == "halfedge") {
      for(const char* c : {"source", "target"}) {
        const Ply_property* p = ply_find_property(e, c);
        if(p != nullptr && (p->is_list() || p->type != Ply_type::uint32))
          return fail("property '" + p->name + "' of 'halfedge' must be a uint scalar", p->line);
      }
    }
  }
  return true;
}

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_PLY_SCANNER_H
