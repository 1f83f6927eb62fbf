// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_IO_POLYCUBE_SPLINE_FILE_H
#define CGAL_MANIFOLD_SPLINES_IO_POLYCUBE_SPLINE_FILE_H

/// \file Polycube_spline_file.h
/// A documented, versioned text format for polycube splines (`.psp`), with a validating reader.
///
/// The file stores what rebuilds a `Polycube_spline_3` exactly: the unit squares of P (integer
/// lattice coordinates), the knot intervals per lattice unit, the squares of every refinement step
/// (replayed in order, they give the same functions in the same order), the control points and the
/// corner patches. Numbers are written with 17 significant digits, so a round trip reproduces every
/// stored number bit for bit and the surface read back evaluates to the same values.
///
/// \code
/// POLYCUBE_SPLINE 1
/// subdivisions <n>
/// squares <Q>          then Q lines: x y z of the 4 corners, counterclockwise seen from outside
/// refinements <R>      then R lines: m s_1 .. s_m   (the squares of one refine() call)
/// control_points <N>   then N lines: x y z
/// corner_patches <C>   then C lines: vertex k radius core_ratio degree radial_exponent m  c_1 .. c_m
///                      (m = 0 or (degree + 1)(degree + 2)/2 coefficients of G, 3 numbers each)
/// end
/// \endcode
/// Corner patches follow the spline's order: the extraordinary lattice vertices in the order of
/// the square complex, which the reader rebuilds from the squares.

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Polycube_spline.h>
#include <CGAL/Manifold_splines/internal/Line_reader.h>

#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace IO {

/// \ingroup PkgManifoldSplinesIO
/// Writes `spline` to `filename` (format: see the file documentation).
/// \throws Error if the file cannot be written
inline void write_polycube_spline(const std::string& filename, const Polycube_spline_3& spline)
{
  std::ofstream os(filename);
  if(!os) throw Error("write_polycube_spline: cannot open '" + filename + "'");
  const auto& P = spline.square_complex();
  os << "POLYCUBE_SPLINE 1\nsubdivisions " << spline.subdivisions() << "\nsquares " << P.number_of_squares() << "\n";
  for(int s = 0; s < P.number_of_squares(); ++s) {
    const auto& q = P.square(s);
    for(int c = 0; c < 4; ++c) os << (c ? " " : "") << q[c][0] << ' ' << q[c][1] << ' ' << q[c][2];
    os << '\n';
  }
  os << "refinements " << spline.refinements().size() << "\n";
  for(const auto& step : spline.refinements()) {
    os << step.size();
    for(int s : step) os << ' ' << s;
    os << '\n';
  }
  auto point = [&](const std::array<double, 3>& p) {
    internal::write_number(os, p[0]); os << ' ';
    internal::write_number(os, p[1]); os << ' ';
    internal::write_number(os, p[2]);
  };
  os << "control_points " << spline.number_of_control_points() << "\n";
  for(const auto& p : spline.control_points()) { point(p); os << '\n'; }
  os << "corner_patches " << spline.corner_patches().size() << "\n";
  for(const auto& cp : spline.corner_patches()) {
    os << cp.vertex << ' ' << cp.k << ' ';
    internal::write_number(os, cp.radius); os << ' ';
    internal::write_number(os, cp.core_ratio); os << ' ' << cp.degree << ' ';
    internal::write_number(os, cp.radial_exponent); os << ' ' << cp.coefficients.size();
    for(const auto& c : cp.coefficients) { os << ' '; point(c); }
    os << '\n';
  }
  os << "end\n";
  if(!os.flush()) throw Error("write_polycube_spline: cannot write '" + filename + "'");
}

namespace internal {

inline std::array<double, 3> read_point(Line_reader& in, std::istringstream& s, const char* what)
{
  return {in.number<double>(s, what), in.number<double>(s, what), in.number<double>(s, what)};
}

// The squares of P; lattice coordinates are bounded so that no product with the knot levels overflows.
inline std::vector<Manifold_splines::internal::Polycube_square> read_squares(Line_reader& in)
{
  const std::size_t Q = in.keyword_count("squares", 24);
  if(Q == 0) in.fail("P has no square");
  std::vector<Manifold_splines::internal::Polycube_square> squares(Q);
  const long long bound = 1LL << 20;
  for(auto& q : squares) {
    std::istringstream s = in.next("a square");
    for(auto& corner : q)
      for(long long& x : corner) {
        x = in.number<long long>(s, "lattice coordinate");
        if(x < -bound || x > bound) in.fail("lattice coordinate " + std::to_string(x) + " is beyond ±2^20");
      }
    in.end_of_record(s, "the square's 4 corners");
  }
  return squares;
}

inline std::vector<std::vector<int>> read_refinements(Line_reader& in, std::size_t squares)
{
  std::vector<std::vector<int>> steps(in.keyword_count("refinements", 4));
  for(auto& step : steps) {
    std::istringstream s = in.next("a refinement step");
    const long long m = in.number<long long>(s, "square count");
    if(m < 1) in.fail("a refinement step refines " + std::to_string(m) + " squares");
    for(long long i = 0; i < m; ++i) {
      const long long q = in.number<long long>(s, "square index");
      if(q < 0 || q >= (long long)squares) in.fail("square index " + std::to_string(q) + " is not in [0, " + std::to_string(squares) + ")");
      step.push_back(int(q));
    }
    in.end_of_record(s, "the refinement step");
  }
  return steps;
}

inline void read_corner_patch(Line_reader& in, Polycube_corner_patch& cp)
{
  std::istringstream s = in.next("a corner patch");
  const int vertex = in.number<int>(s, "corner vertex"), k = in.number<int>(s, "corner valence");
  if(vertex != cp.vertex || k != cp.k)
    in.fail("corner patch at vertex " + std::to_string(vertex) + " of " + std::to_string(k) +
            " squares; the squares give vertex " + std::to_string(cp.vertex) + " of " + std::to_string(cp.k));
  cp.radius = in.number<double>(s, "radius");
  cp.core_ratio = in.number<double>(s, "core ratio");
  cp.degree = in.number<int>(s, "degree");
  cp.radial_exponent = in.number<double>(s, "radial exponent");
  if(!(cp.radius > 0 && cp.radius <= 0.5)) in.fail("corner radius " + std::to_string(cp.radius) + " is not in (0, 1/2]");
  if(!(cp.core_ratio > 0 && cp.core_ratio < 1)) in.fail("core ratio " + std::to_string(cp.core_ratio) + " is not in (0, 1)");
  if(cp.degree < 1 || cp.degree > 8) in.fail("corner degree " + std::to_string(cp.degree) + " is not in 1..8");
  if(!(cp.radial_exponent > 0 && cp.radial_exponent <= 8))
    in.fail("radial exponent " + std::to_string(cp.radial_exponent) + " is not in (0, 8]");
  const long long m = in.number<long long>(s, "coefficient count");
  const long long full = (long long)Polycube_spline_3::corner_polynomial_size(cp.degree);
  if(m != 0 && m != full)
    in.fail(std::to_string(m) + " coefficients; degree " + std::to_string(cp.degree) + " has " + std::to_string(full));
  cp.coefficients.clear();
  for(long long i = 0; i < m; ++i) cp.coefficients.push_back(read_point(in, s, "coefficient"));
  in.end_of_record(s, "the corner patch");
}

} // namespace internal

/// \ingroup PkgManifoldSplinesIO
/// Reads a polycube spline written by `write_polycube_spline()`: validates every count (against the
/// file size, before anything is allocated for it), index and number (whole tokens, finite, nothing
/// left over on a line), rebuilds the square complex and the spline, replays the refinement steps,
/// checks that they give as many functions as there are control points, and sets the control points
/// and the corner patches.
/// \throws Invalid_input naming the file and line of the first problem (also for squares that do
///         not form a closed, embedded polycube)
inline std::shared_ptr<Polycube_spline_3> read_polycube_spline(const std::string& filename)
{
  internal::Record_file file(filename, "read_polycube_spline", "POLYCUBE_SPLINE", "polycube spline", 1);
  internal::Line_reader& in = file.reader();
  const int n = in.keyword_value("subdivisions", 4, 1 << 12);
  std::shared_ptr<const Polycube_spline_3::Square_complex> P;
  {
    auto squares = internal::read_squares(in);
    try {
      P = std::make_shared<const Polycube_spline_3::Square_complex>(std::move(squares));
    } catch(const Unsupported_configuration& e) {
      in.fail(std::string("the squares are not a closed, embedded polycube (") + e.what() + ")");
    }
  }
  const auto steps = internal::read_refinements(in, std::size_t(P->number_of_squares()));
  const std::size_t N = in.keyword_count("control_points", 6);
  std::vector<std::array<double, 3>> control(N);
  for(auto& c : control) {
    std::istringstream s = in.next("a control point");
    c = internal::read_point(in, s, "coordinate");
    in.end_of_record(s, "the control point");
  }
  // a square holds (n − 1)² knots of its own; next to a corner of k squares at most 1 + 2k are
  // dropped, so at most 12 per square of P
  const std::size_t Q = std::size_t(P->number_of_squares());
  if(Q * std::size_t(n - 1) * std::size_t(n - 1) > N + 12 * Q)
    in.fail(std::to_string(Q) + " squares at " + std::to_string(n) + " subdivisions need more than the " +
            std::to_string(N) + " control points of the file");
  auto spline = std::make_shared<Polycube_spline_3>(P, n);
  for(const auto& step : steps) {
    spline->refine(step);
    if(spline->number_of_control_points() > N) break;  // checked below; stop before growing further
  }
  if(spline->number_of_control_points() != N)
    in.fail("the squares, subdivisions and refinements give " +
            (spline->number_of_control_points() > N ? "more than " + std::to_string(N)
                                                    : std::to_string(spline->number_of_control_points())) +
            " functions, the file has " + std::to_string(N) + " control points");
  spline->control_points() = std::move(control);
  const std::size_t C = in.keyword_count("corner_patches", 14);
  if(C != spline->corner_patches().size())
    in.fail(std::to_string(C) + " corner patches; the squares have " + std::to_string(spline->corner_patches().size()) +
            " extraordinary corners");
  for(auto& cp : spline->corner_patches()) internal::read_corner_patch(in, cp);
  {
    std::istringstream s = in.next("'end'");
    std::string k;
    s >> k;
    if(k != "end") in.fail("expected 'end', found '" + k + "'");
    in.end_of_record(s, "'end'");
  }
  std::string rest;
  while(std::getline(file.stream(), rest))
    if(rest.find_first_not_of(" \t\r") != std::string::npos) in.fail("content after 'end'");
  return spline;
}

} // namespace IO
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_IO_POLYCUBE_SPLINE_FILE_H
