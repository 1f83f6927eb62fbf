// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef MANIFOLD_SPLINES_FUZZ_PIPELINE_H
#define MANIFOLD_SPLINES_FUZZ_PIPELINE_H

// Harness of the whole `fit` pipeline on tiny meshes: the bytes become a small OFF file (at most 40
// vertices), which goes through `read_triangle_mesh()` and, when accepted, through
// `fit_manifold_spline()` with a small budget, the complete tessellation and a `.msp` round trip
// (a file the package writes must read back). Random soups are seldom valid surfaces, so the first
// byte chooses between a raw soup and a closed or open template mesh (torus, octahedron, grid)
// whose vertices the bytes move and whose faces they may remove.
//
// Layout: byte 0 mode (mod 4: soup, torus, octahedron, grid) and degree (bit 2: 2 or 3);
// soup: byte 1 vertex count, then 3 bytes per vertex (int8 coordinates), 3 bytes per face (indices mod
// the count) until the bytes run out (at most 80 faces); template: 3 bytes per vertex (offsets of up to
// 0.3 of an edge), then each further byte removes the face of that index (at most 3).

#include "fuzz_support.h"

#include <CGAL/Manifold_splines/IO/Manifold_spline_file.h>
#include <CGAL/Manifold_splines/Manifold_spline_fitting.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <cmath>
#include <sstream>
#include <vector>

namespace ms_fuzz {

struct Small_soup
{
  std::vector<std::array<double, 3> > points;
  std::vector<std::array<std::size_t, 3> > faces;
};

// A torus of 6 x 4 vertices, an octahedron or a 5 x 5 grid.
inline Small_soup template_soup(int kind)
{
  Small_soup s;
  if(kind == 1) {
    const int n = 6, m = 4;
    for(int j = 0; j < m; ++j)
      for(int i = 0; i < n; ++i) {
        const double u = 2 * CGAL_PI * i / n, w = 2 * CGAL_PI * j / m;
        s.points.push_back({{(2 + 0.8 * std::cos(w)) * std::cos(u), (2 + 0.8 * std::cos(w)) * std::sin(u), 0.8 * std::sin(w)}});
      }
    auto id = [&](int i, int j) { return std::size_t(((j + m) % m) * n + (i + n) % n); };
    for(int j = 0; j < m; ++j)
      for(int i = 0; i < n; ++i) {
        s.faces.push_back({{id(i, j), id(i + 1, j), id(i + 1, j + 1)}});
        s.faces.push_back({{id(i, j), id(i + 1, j + 1), id(i, j + 1)}});
      }
  } else if(kind == 2) {
    s.points = {{{1, 0, 0}}, {{-1, 0, 0}}, {{0, 1, 0}}, {{0, -1, 0}}, {{0, 0, 1}}, {{0, 0, -1}}};
    s.faces = {{{0, 2, 4}}, {{2, 1, 4}}, {{1, 3, 4}}, {{3, 0, 4}}, {{2, 0, 5}}, {{1, 2, 5}}, {{3, 1, 5}}, {{0, 3, 5}}};
  } else {
    const int n = 5;
    for(int j = 0; j < n; ++j)
      for(int i = 0; i < n; ++i) s.points.push_back({{double(i), double(j), 0.0}});
    for(int j = 0; j + 1 < n; ++j)
      for(int i = 0; i + 1 < n; ++i) {
        const std::size_t a = std::size_t(j * n + i);
        s.faces.push_back({{a, a + 1, a + n + 1}});
        s.faces.push_back({{a, a + n + 1, a + n}});
      }
  }
  return s;
}

inline Small_soup soup_from_bytes(const std::uint8_t* data, std::size_t size)
{
  std::size_t k = 1;
  auto byte = [&]() -> int { return k < size ? data[k++] : 0; };
  const int mode = size > 0 ? data[0] % 4 : 0;
  Small_soup s;
  if(mode == 0) {
    const std::size_t nv = 3 + std::size_t(byte()) % 38;
    for(std::size_t i = 0; i < nv; ++i) {
      std::array<double, 3> p;
      for(double& c : p) c = double(static_cast<std::int8_t>(byte())) / 16;
      s.points.push_back(p);
    }
    while(k + 3 <= size && s.faces.size() < 80) {
      std::array<std::size_t, 3> f;
      for(std::size_t& v : f) v = std::size_t(byte()) % nv;
      s.faces.push_back(f);
    }
    return s;
  }
  s = template_soup(mode);
  const double step = mode == 3 ? 1.0 : 0.7;  // about one edge
  for(auto& p : s.points)
    for(double& c : p) c += 0.3 * step * double(static_cast<std::int8_t>(byte())) / 128;
  for(int r = 0; r < 3 && k < size; ++r) {
    const std::size_t f = std::size_t(byte()) % s.faces.size();
    s.faces.erase(s.faces.begin() + std::ptrdiff_t(f));
  }
  return s;
}

inline std::string to_off_text(const Small_soup& s)
{
  std::ostringstream os;
  os.precision(17);
  os << "OFF\n" << s.points.size() << ' ' << s.faces.size() << " 0\n";
  for(const auto& p : s.points) os << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  for(const auto& f : s.faces) os << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
  return os.str();
}

inline int fuzz_pipeline(const std::uint8_t* data, std::size_t size)
{
  namespace MS = CGAL::Manifold_splines;
  typedef CGAL::Surface_mesh<CGAL::Epick::Point_3> Mesh;
  const std::string off = to_off_text(soup_from_bytes(data, size));
  Temp_file file(reinterpret_cast<const std::uint8_t*>(off.data()), off.size(), ".off");
  refusal_is_fine([&] {
    Mesh input;
    MS::read_triangle_mesh(file.name(), input);
    Eigen::MatrixXd P(Eigen::Index(num_vertices(input)), 3);
    Eigen::Index i = 0;
    for(auto v : vertices(input)) {
      const auto& p = input.point(v);
      P.row(i++) << p.x(), p.y(), p.z();
    }
    MS::Manifold_spline_fitting_options o;
    o.degree = (size > 0 && (data[0] & 4)) ? 3 : 2;
    o.tolerance = 1e-2;
    o.domain_faces = 24;
    o.max_control_points = 400;
    o.max_refinements = 1;
    o.parameter_corrections = 1;
    o.domain_retries = 1;
    o.handle_refinement_rounds = 1;
    o.hole_fairness_choices = {1e-7};
    const auto fit = MS::fit_manifold_spline<3>(input, P, o);
    const MS::Complete_tessellation<3> tess = MS::tessellate_complete(*fit, 2);
    if(!tess.values.allFinite()) __builtin_trap();
    // the tool's spline.msp, read back
    Temp_file msp(nullptr, 0, ".msp");
    MS::One_form_atlas_options ao;
    MS::IO::write_manifold_spline(msp.name(), *fit->spline, fit->form, fit->form.clusters, ao, fit->ghost);
    MS::IO::Manifold_spline_bundle<CGAL::Epick::Point_3, 3> back;
    try {
      MS::IO::read_manifold_spline(msp.name(), back);
    } catch(const MS::Error&) {
      __builtin_trap();  // a file the package wrote must read back
    }
    if(back.spline->number_of_control_points() != fit->spline->number_of_control_points()) __builtin_trap();
  });
  return 0;
}

} // namespace ms_fuzz

#endif // MANIFOLD_SPLINES_FUZZ_PIPELINE_H
