// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_POLYCUBE_FRAMES_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_POLYCUBE_FRAMES_H

/// \file Polycube_frames.h
/// Rotated frames for the automatic polycube labeling. The labels, and so whether the labeling rules
/// can be met, depend on how the surface sits against the axes: a tube whose boundaries turn in one
/// frame may label cleanly in another. The candidates are spread uniformly over the rotations and
/// tried most axis-aligned first, measured by the area-weighted L1 norm of the face normals (the
/// orientation criterion of Huang, Jiang, Shi, Tong, Bao, Desbrun, "ℓ1-based construction of polycube
/// maps from complex shapes", ACM TOG 33(3), 2014).

#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

/// A rotation; its rows are the frame's axes in the input's coordinates.
using Rotation_3 = std::array<std::array<double, 3>, 3>;

inline Rotation_3 identity_rotation() { return {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}; }

/// The rotation of the unit quaternion Shoemake ("Uniform random rotations", Graphics Gems III, 1992)
/// builds from three numbers in [0, 1): uniform points of the cube give uniform rotations.
inline Rotation_3 rotation_from_unit_cube(double u1, double u2, double u3)
{
  const double pi = 3.14159265358979323846;
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  const double w = a * std::sin(2 * pi * u2), x = a * std::cos(2 * pi * u2);
  const double y = b * std::sin(2 * pi * u3), z = b * std::cos(2 * pi * u3);
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
           {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
           {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
}

/// The `i`-th point (i ≥ 1) of the van der Corput sequence in base `b`: with bases 2, 3, 5 the
/// Halton points fill the cube evenly and are the same on every platform.
inline double radical_inverse(unsigned i, unsigned b)
{
  double f = 1, r = 0;
  for(; i > 0; i /= b) {
    f /= b;
    r += f * double(i % b);
  }
  return r;
}

inline std::array<double, 3> rotate(const Rotation_3& R, const std::array<double, 3>& p)
{
  return {R[0][0] * p[0] + R[0][1] * p[1] + R[0][2] * p[2], R[1][0] * p[0] + R[1][1] * p[1] + R[1][2] * p[2],
          R[2][0] * p[0] + R[2][1] * p[1] + R[2][2] * p[2]};
}

/// The area-weighted mean of |n_x| + |n_y| + |n_z| in the frame `R`: 1 when every face is orthogonal
/// to an axis, up to √3.
inline double axis_alignment_energy(const std::vector<std::array<double, 3>>& area_normals, const Rotation_3& R)
{
  double e = 0, total = 0;
  for(const auto& an : area_normals) {
    const std::array<double, 3> r = rotate(R, an);
    e += std::abs(r[0]) + std::abs(r[1]) + std::abs(r[2]);
    total += std::sqrt(an[0] * an[0] + an[1] * an[1] + an[2] * an[2]);
  }
  return total > 0 ? e / total : 1.;
}

/// `count` rotations among `pool` Halton-spread ones, the most axis-aligned for `m` first.
inline std::vector<Rotation_3> polycube_frame_candidates(const Indexed_mesh& m, int count, int pool = 256)
{
  std::vector<std::array<double, 3>> area_normals(m.nf);
  for(int f = 0; f < m.nf; ++f) {
    const auto& a = m.point[m.face_vertex(f, 0)];
    const auto& b = m.point[m.face_vertex(f, 1)];
    const auto& c = m.point[m.face_vertex(f, 2)];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    area_normals[f] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  }
  std::vector<Rotation_3> R(std::size_t((std::max)(pool, 0)));
  std::vector<double> energy(R.size());
  for(std::size_t i = 0; i < R.size(); ++i) {
    R[i] = rotation_from_unit_cube(radical_inverse(unsigned(i + 1), 2), radical_inverse(unsigned(i + 1), 3),
                                   radical_inverse(unsigned(i + 1), 5));
    energy[i] = axis_alignment_energy(area_normals, R[i]);
  }
  std::vector<std::size_t> order(R.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return energy[i] < energy[j]; });
  std::vector<Rotation_3> out;
  for(std::size_t i = 0; i < order.size() && int(out.size()) < count; ++i) out.push_back(R[order[i]]);
  return out;
}

/// `m` with its points in the frame `R`.
inline Indexed_mesh rotated_mesh(const Indexed_mesh& m, const Rotation_3& R)
{
  Indexed_mesh r = m;
  for(auto& p : r.point) p = rotate(R, p);
  return r;
}

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_POLYCUBE_FRAMES_H
