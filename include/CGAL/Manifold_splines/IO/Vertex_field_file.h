// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_IO_VERTEX_FIELD_FILE_H
#define CGAL_MANIFOLD_SPLINES_IO_VERTEX_FIELD_FILE_H

/// \file Vertex_field_file.h
/// A strict reader of a scalar field given per vertex of a mesh: a text file with one number per line,
/// or a PLY file (of the mesh) whose vertex element carries a scalar property.

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/internal/Ply_scanner.h>
#include <CGAL/Manifold_splines/internal/Text_tokens.h>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace IO {
namespace internal {

// The properties a PLY vertex element uses for geometry and appearance, never for a field.
inline bool is_vertex_attribute_property(const std::string& n)
{
  static const char* const names[] = {"x", "y", "z", "nx", "ny", "nz", "red", "green", "blue", "alpha", "r", "g", "b", "a"};
  for(const char* k : names)
    if(n == k) return true;
  return false;
}

inline bool has_ply_extension(const std::string& f)
{
  if(f.size() < 4) return false;
  std::string e = f.substr(f.size() - 4);
  for(char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e == ".ply";
}

inline std::vector<double> read_ply_vertex_field(const std::string& filename, std::size_t file_size)
{
  namespace MI = CGAL::Manifold_splines::internal;
  std::string chosen;
  const MI::Ply_scan_result scan = MI::scan_ply(filename, file_size, [&](MI::Ply_scan_result& h) {
    MI::Ply_capture c;
    for(std::size_t e = 0; e < h.elements.size() && c.element == std::size_t(-1); ++e) {
      if(h.elements[e].name != "vertex" && h.elements[e].name != "vertices") continue;
      const auto& props = h.elements[e].properties;
      for(std::size_t p = 0; p < props.size(); ++p)
        if(!props[p].is_list() && !is_vertex_attribute_property(props[p].name) &&
           (props[p].type == MI::Ply_type::float32 || props[p].type == MI::Ply_type::float64)) {
          c.element = e;
          c.property = p;
          chosen = props[p].name;
          break;
        }
    }
    if(c.element == std::size_t(-1)) {
      h.error = "no scalar float or double vertex property besides the coordinates, normals and colours";
      h.line = 0;
    }
    return c;
  });
  if(!scan.ok)
    throw Invalid_input("'" + filename + "'" + (scan.line ? ", line " + std::to_string(scan.line) : std::string()) +
                        ": " + scan.error);
  for(std::size_t i = 0; i < scan.values.size(); ++i)
    if(!std::isfinite(scan.values[i]))
      throw Invalid_input("'" + filename + "': value " + std::to_string(i) + " of vertex property '" + chosen +
                          "' is not finite");
  return scan.values;
}

inline std::vector<double> read_text_vertex_field(const std::string& filename, std::size_t expected_count)
{
  std::ifstream in(filename, std::ios::binary);
  if(!in) throw Invalid_input("cannot open '" + filename + "'");
  std::vector<double> v;
  std::string line;
  std::vector<std::string> tok;
  std::size_t ln = 0;
  while(std::getline(in, line)) {
    ++ln;
    if(!line.empty() && line.back() == '\r') line.pop_back();
    CGAL::Manifold_splines::internal::split_tokens(line, tok);
    if(tok.empty()) continue;
    double x = 0;
    if(tok.size() != 1 || !CGAL::Manifold_splines::internal::parse_whole_double(tok[0], x))
      throw Invalid_input("line " + std::to_string(ln) + " of '" + filename + "' is not one number: '" +
                          (line.size() > 40 ? line.substr(0, 40) + "..." : line) + "'");
    if(!std::isfinite(x))
      throw Invalid_input("line " + std::to_string(ln) + " of '" + filename + "': '" + tok[0] + "' is not finite");
    // A file longer than the mesh is refused without reading (and storing) the rest of it.
    if(v.size() == expected_count)
      throw Invalid_input("more than " + std::to_string(expected_count) + " values for " +
                          std::to_string(expected_count) + " vertices in '" + filename + "' (line " +
                          std::to_string(ln) + ")");
    v.push_back(x);
  }
  return v;
}

} // namespace internal

/// \ingroup PkgManifoldSplinesIO
/// Reads a scalar field given per vertex from `filename`, in the order of the file's vertices:
/// - a PLY file (extension `.ply`, ASCII or binary): the values of the first scalar `float` or `double`
///   property of its `vertex` element other than coordinates, normals and colours (`x y z nx ny nz red
///   green blue alpha`); the header and the whole body are checked first (see `internal::scan_ply()`);
/// - any other file: one number per line (blank lines are skipped); a line with anything else (`1,x`,
///   `1 2`, `1x`) is an error naming the line.
///
/// \param filename the file
/// \param expected_count the number of vertices the field must have
/// \return `expected_count` finite values
/// \throws Invalid_input naming the file (and line) when the file cannot be opened or parsed, a value
///         is not finite, or the number of values is not `expected_count`
inline std::vector<double> read_vertex_field(const std::string& filename, std::size_t expected_count)
{
  std::size_t file_size = 0;
  {
    std::error_code ec;
    if(std::filesystem::is_directory(filename, ec)) throw Invalid_input("'" + filename + "' is a folder, not a field file");
    std::ifstream probe(filename, std::ios::binary | std::ios::ate);
    if(!probe) throw Invalid_input("cannot open '" + filename + "'");
    const std::streamoff size = probe.tellg();
    if(size < 0) throw Invalid_input("cannot read '" + filename + "'");
    file_size = std::size_t(size);
  }
  const std::vector<double> v = internal::has_ply_extension(filename)
                                    ? internal::read_ply_vertex_field(filename, file_size)
                                    : internal::read_text_vertex_field(filename, expected_count);
  if(v.size() != expected_count)
    throw Invalid_input(std::to_string(v.size()) + " values for " + std::to_string(expected_count) + " vertices in '" +
                        filename + "'");
  return v;
}

} // namespace IO
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_IO_VERTEX_FIELD_FILE_H
