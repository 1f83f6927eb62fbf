// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_IO_PLY_WRITER_H
#define CGAL_MANIFOLD_SPLINES_IO_PLY_WRITER_H

/// \file PLY_writer.h
/// Binary little-endian PLY output of triangle meshes and point sets with named per-vertex and
/// per-face attributes (tessellations, control nets, singular points), including per-face lists of
/// floats such as the per-corner texture coordinates `texcoord` read by MeshLab.

#include <CGAL/Manifold_splines/Exceptions.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace IO {

/// \ingroup PkgManifoldSplinesIO
/// A named per-face list of floats with the same number of values on every face, written as the
/// PLY face property `property list uchar float <name>`. With the name `texcoord` and six values
/// per triangle (`u0 v0 u1 v1 u2 v2`, in the order of the face's corners) it holds per-corner
/// ("wedge") texture coordinates, the convention MeshLab reads.
struct Face_float_list_attribute
{
  std::string name;                 ///< PLY property name
  std::size_t values_per_face = 0;  ///< list length, at most 255
  std::vector<double> values;       ///< `values_per_face` values per face, face after face
  /// written as `double` instead of `float`: for values beyond the range of `float` (a mesh in
  /// units of 1e100 has texture coordinates of that size; see `fits_in_float()`)
  bool double_precision = false;
};

/// \ingroup PkgManifoldSplinesIO
/// `true` when every value is 0 or has a magnitude within the normal range of `float`.
inline bool fits_in_float(const std::vector<double>& values)
{
  for(double v : values)
    if(v != 0 && !(std::abs(v) >= double((std::numeric_limits<float>::min)()) &&
                   std::abs(v) <= double((std::numeric_limits<float>::max)())))
      return false;
  return true;
}

/// \ingroup PkgManifoldSplinesIO
/// A triangle mesh (or a point set when `faces` is empty) with named scalar attributes, ready to be
/// written as binary PLY. Attribute names become PLY property names.
struct Attributed_mesh
{
  std::vector<std::array<double, 3>> points;        ///< vertex positions (PLY `double x, y, z`)
  std::vector<std::array<std::uint32_t, 3>> faces;  ///< triangles as indices into `points`
  /// per-vertex attributes: (name, one value per point), written as `float`
  std::vector<std::pair<std::string, std::vector<double>>> vertex_attributes;
  /// per-vertex integer attributes, written as `int`
  std::vector<std::pair<std::string, std::vector<std::int32_t>>> vertex_int_attributes;
  /// per-face integer attributes, written as `int`
  std::vector<std::pair<std::string, std::vector<std::int32_t>>> face_int_attributes;
  /// per-face lists of floats (e.g. `texcoord`), written after the integer face attributes
  std::vector<Face_float_list_attribute> face_float_list_attributes;
};

/// \cond INTERNAL
namespace internal {
template <class T>
void write_le(std::ostream& os, T v)
{
  // PLY binary_little_endian; this package targets little-endian machines (x86_64, aarch64)
  os.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
} // namespace internal
/// \endcond

/// \ingroup PkgManifoldSplinesIO
/// Writes `m` to `filename` as binary little-endian PLY.
/// \throws Invalid_input if the attribute sizes do not match, Error if the file cannot be written
inline void write_PLY(const std::string& filename, const Attributed_mesh& m)
{
  for(const auto& a : m.vertex_attributes)
    if(a.second.size() != m.points.size()) throw Invalid_input("write_PLY: vertex attribute '" + a.first + "' has the wrong size");
  for(const auto& a : m.vertex_int_attributes)
    if(a.second.size() != m.points.size()) throw Invalid_input("write_PLY: vertex attribute '" + a.first + "' has the wrong size");
  for(const auto& a : m.face_int_attributes)
    if(a.second.size() != m.faces.size()) throw Invalid_input("write_PLY: face attribute '" + a.first + "' has the wrong size");
  for(const auto& a : m.face_float_list_attributes)
    if(a.values_per_face > 255 || a.values.size() != a.values_per_face * m.faces.size())
      throw Invalid_input("write_PLY: face list attribute '" + a.name + "' has the wrong size");
  for(const auto& f : m.faces)
    for(std::uint32_t i : f)
      if(i >= m.points.size()) throw Invalid_input("write_PLY: face refers to vertex " + std::to_string(i) + " out of range");
  std::ofstream os(filename, std::ios::binary);
  if(!os) throw Error("write_PLY: cannot open '" + filename + "' for writing");
  os << "ply\nformat binary_little_endian 1.0\ncomment written by CGAL Manifold_splines\n";
  os << "element vertex " << m.points.size() << "\nproperty double x\nproperty double y\nproperty double z\n";
  for(const auto& a : m.vertex_attributes) os << "property float " << a.first << "\n";
  for(const auto& a : m.vertex_int_attributes) os << "property int " << a.first << "\n";
  if(!m.faces.empty()) {
    os << "element face " << m.faces.size() << "\nproperty list uchar int vertex_indices\n";
    for(const auto& a : m.face_int_attributes) os << "property int " << a.first << "\n";
    for(const auto& a : m.face_float_list_attributes)
      os << "property list uchar " << (a.double_precision ? "double " : "float ") << a.name << "\n";
  }
  os << "end_header\n";
  for(std::size_t i = 0; i < m.points.size(); ++i) {
    for(double c : m.points[i]) internal::write_le(os, c);
    for(const auto& a : m.vertex_attributes) internal::write_le(os, float(a.second[i]));
    for(const auto& a : m.vertex_int_attributes) internal::write_le(os, a.second[i]);
  }
  for(std::size_t f = 0; f < m.faces.size(); ++f) {
    internal::write_le(os, std::uint8_t(3));
    for(std::uint32_t i : m.faces[f]) internal::write_le(os, std::int32_t(i));
    for(const auto& a : m.face_int_attributes) internal::write_le(os, a.second[f]);
    for(const auto& a : m.face_float_list_attributes)
    {
      internal::write_le(os, std::uint8_t(a.values_per_face));
      for(std::size_t i = 0; i < a.values_per_face; ++i) {
        const double v = a.values[f * a.values_per_face + i];
        if(a.double_precision) internal::write_le(os, v);
        else internal::write_le(os, float(v));
      }
    }
  }
  os.flush();
  if(!os) throw Error("write_PLY: writing '" + filename + "' failed");
}

} // namespace IO
} // namespace Manifold_splines
} // namespace CGAL

#endif
