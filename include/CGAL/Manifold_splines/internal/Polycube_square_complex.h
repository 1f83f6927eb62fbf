// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_POLYCUBE_SQUARE_COMPLEX_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_POLYCUBE_SQUARE_COMPLEX_H

// The unit squares of a polycube P as a closed square complex: edge adjacency, the fan of squares
// around every lattice vertex (its count k; k != 4 marks an extraordinary corner), point location
// by face label, and the unfolding of the squares around a point into one plane. Unfoldings are
// exact: a square lands in the plane by a quarter turn and an integer translation (in units of
// 1/n of a lattice unit), so the transitions of the atlas are exact on the dyadic lattice.

#include <CGAL/Manifold_splines/Exceptions.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

using Lattice_point_3 = std::array<long long, 3>;
/// the four corners of a unit square of P, counterclockwise seen from outside
using Polycube_square = std::array<Lattice_point_3, 4>;

/// (x, y) turned by q quarter turns counterclockwise
template <class T>
std::array<T, 2> quarter_turn(int q, const std::array<T, 2>& x)
{
  switch(((q % 4) + 4) % 4) {
  case 0: return {x[0], x[1]};
  case 1: return {-x[1], x[0]};
  case 2: return {-x[0], -x[1]};
  default: return {x[1], -x[0]};
  }
}

/// A square placed in the plane of an unfolding: local (a, b) ∈ [0, 1]² goes to
/// origin + R^rotation (a n, b n), in units of 1/n.
struct Square_placement
{
  int square = -1;
  std::array<long long, 2> origin{0, 0};
  int rotation = 0;

  bool operator==(const Square_placement& o) const
  {
    return square == o.square && origin == o.origin && rotation == o.rotation;
  }
  template <class T>
  std::array<double, 2> map(double a, double b, T n) const
  {
    const auto r = quarter_turn<double>(rotation, {a * double(n), b * double(n)});
    return {double(origin[0]) + r[0], double(origin[1]) + r[1]};
  }
};

class Polycube_square_complex
{
public:
  /// a lattice vertex of P and the squares around it, counterclockwise seen from outside, with the
  /// index (0..3) of the vertex among each square's corners
  struct Vertex
  {
    Lattice_point_3 point{0, 0, 0};
    std::vector<std::pair<int, int>> fan;
    int k() const { return int(fan.size()); }
  };

  /// \throws Unsupported_configuration when the squares do not form a closed, embedded, consistently
  /// oriented surface (every directed edge once, its reverse once, every vertex a single fan)
  explicit Polycube_square_complex(std::vector<Polycube_square> squares) : squares_(std::move(squares))
  {
    if(squares_.empty()) throw Unsupported_configuration("polycube squares: P has no square");
    classify_squares();
    link_edges();
    build_fans();
  }

  const std::vector<Polycube_square>& squares() const { return squares_; }
  int number_of_squares() const { return int(squares_.size()); }
  const Polycube_square& square(int s) const { return squares_[s]; }
  /// the label 0..5 (+X −X +Y −Y +Z −Z) of square `s`: its outward normal
  int label(int s) const { return label_[s]; }
  /// the square across edge `k` (corner k to corner k+1) of square `s`, and that edge's index there
  std::pair<int, int> across(int s, int k) const { return across_[s][k]; }
  /// the lattice vertex at corner `k` of square `s`
  int vertex(int s, int k) const { return corner_vertex_[s][k]; }
  const std::vector<Vertex>& vertices() const { return vertices_; }

  /// the point of P at local coordinates (a, b) of square `s`
  std::array<double, 3> point(int s, double a, double b) const
  {
    const auto& q = squares_[s];
    std::array<double, 3> p;
    for(int d = 0; d < 3; ++d)
      p[d] = double(q[0][d]) + a * double(q[1][d] - q[0][d]) + b * double(q[3][d] - q[0][d]);
    return p;
  }

  /// The square of label `l` that holds the point `p` of P (lattice coordinates, on a plane of that
  /// label's axis up to `tol`), with the local coordinates of `p` there.
  std::optional<std::pair<int, std::array<double, 2>>> locate(int l, const std::array<double, 3>& p,
                                                              double tol = 1e-9) const
  {
    const int a = l / 2;
    const long long plane = std::llround(p[a]);
    if(std::abs(p[a] - double(plane)) > tol) return std::nullopt;
    const auto uv = chart_uv(l, p);
    const long long i0 = (long long)std::floor(uv[0]), j0 = (long long)std::floor(uv[1]);
    for(long long i = i0 + 1; i >= i0 - 1; --i)
      for(long long j = j0 + 1; j >= j0 - 1; --j) {
        const double x = uv[0] - double(i), y = uv[1] - double(j);
        if(x < -tol || y < -tol || x > 1 + tol || y > 1 + tol) continue;
        const auto it = by_chart_.find({l, plane, i, j});
        if(it != by_chart_.end())
          return std::make_pair(it->second, std::array<double, 2>{std::clamp(x, 0., 1.), std::clamp(y, 0., 1.)});
      }
    return std::nullopt;
  }

  /// The neighbour of placed square `p` across its edge `k`, placed so that the two share that edge.
  Square_placement unfold_across(const Square_placement& p, int k, long long n) const
  {
    const auto [r, m] = across_[p.square][k];
    Square_placement q;
    q.square = r;
    q.rotation = (p.rotation + k + 2 - m + 8) % 4;
    const auto c = corner_offset(p, (k + 1) % 4, n);           // s's corner k+1 = r's corner m
    const auto cm = quarter_turn<long long>(q.rotation, local_corner(m, n));
    q.origin = {c[0] - cm[0], c[1] - cm[1]};
    return q;
  }

  /// Unfolds the squares of P that meet the open box (−h, h)² around the point at local grid
  /// coordinates `at` (units of 1/n) of square `s`. Empty when the box holds an extraordinary
  /// vertex (k != 4) or the unfolding is not single-valued there (P wraps around within the box).
  std::optional<std::vector<Square_placement>> unfold(int s, const std::array<long long, 2>& at, long long n,
                                                      long long h) const
  {
    std::vector<Square_placement> placed;
    std::map<int, std::size_t> where;
    Square_placement p0;
    p0.square = s;
    p0.origin = {-at[0], -at[1]};
    placed.push_back(p0);
    where.emplace(s, 0);
    for(std::size_t i = 0; i < placed.size(); ++i) {
      const Square_placement p = placed[i];
      for(int k = 0; k < 4; ++k) {
        const auto c = corner_offset(p, k, n);
        if(std::abs(c[0]) < h && std::abs(c[1]) < h && vertices_[corner_vertex_[p.square][k]].k() != 4)
          return std::nullopt;
        const Square_placement q = unfold_across(p, k, n);
        if(!meets_box(q, n, h)) continue;
        const auto it = where.find(q.square);
        if(it == where.end()) {
          where.emplace(q.square, placed.size());
          placed.push_back(q);
        } else if(!(placed[it->second] == q)) {
          return std::nullopt;
        }
      }
    }
    return placed;
  }

  /// the (u, v) chart coordinates of label `l`: the two other axes, right-handed with the normal
  static std::array<double, 2> chart_uv(int l, const std::array<double, 3>& p)
  {
    const int a = l / 2, b = (a + 1) % 3, c = (a + 2) % 3;
    return (l % 2 == 0) ? std::array<double, 2>{p[b], p[c]} : std::array<double, 2>{p[c], p[b]};
  }

private:
  static std::array<long long, 2> local_corner(int k, long long n)
  {
    static const int c[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    return {c[k][0] * n, c[k][1] * n};
  }
  static std::array<long long, 2> corner_offset(const Square_placement& p, int k, long long n)
  {
    const auto r = quarter_turn<long long>(p.rotation, local_corner(k, n));
    return {p.origin[0] + r[0], p.origin[1] + r[1]};
  }
  static bool meets_box(const Square_placement& p, long long n, long long h)
  {
    const auto a = corner_offset(p, 0, n), b = corner_offset(p, 2, n);
    const long long x0 = std::min(a[0], b[0]), x1 = std::max(a[0], b[0]);
    const long long y0 = std::min(a[1], b[1]), y1 = std::max(a[1], b[1]);
    return x0 < h && x1 > -h && y0 < h && y1 > -h;
  }

  // label from the outward normal e_u × e_v; the square's chart position (its corner 0)
  void classify_squares()
  {
    label_.resize(squares_.size());
    for(std::size_t s = 0; s < squares_.size(); ++s) {
      const auto& q = squares_[s];
      Lattice_point_3 u, v;
      for(int d = 0; d < 3; ++d) { u[d] = q[1][d] - q[0][d]; v[d] = q[3][d] - q[0][d]; }
      const Lattice_point_3 nrm = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
      int l = -1;
      for(int d = 0; d < 3; ++d)
        if(nrm[d] == 1 || nrm[d] == -1) l = 2 * d + (nrm[d] > 0 ? 0 : 1);
      bool unit = l >= 0;
      for(int d = 0; d < 3; ++d) unit = unit && q[2][d] == q[1][d] + v[d] && std::abs(u[d]) + std::abs(v[d]) <= 1;
      if(!unit) throw Unsupported_configuration("polycube squares: square " + std::to_string(s) + " is not a unit lattice square");
      label_[s] = l;
      const std::array<double, 3> o = {double(q[0][0]), double(q[0][1]), double(q[0][2])};
      const auto uv = chart_uv(l, o);
      const std::array<double, 3> e1 = {o[0] + u[0], o[1] + u[1], o[2] + u[2]};
      const auto uv1 = chart_uv(l, e1);
      if(uv1[0] != uv[0] + 1 || uv1[1] != uv[1])
        throw Unsupported_configuration("polycube squares: square " + std::to_string(s) + " is not in chart orientation");
      by_chart_.emplace(std::array<long long, 4>{l, q[0][l / 2], std::llround(uv[0]), std::llround(uv[1])}, int(s));
    }
  }

  void link_edges()
  {
    std::map<std::pair<Lattice_point_3, Lattice_point_3>, std::pair<int, int>> directed;
    for(std::size_t s = 0; s < squares_.size(); ++s)
      for(int k = 0; k < 4; ++k)
        if(!directed.emplace(std::make_pair(squares_[s][k], squares_[s][(k + 1) % 4]), std::make_pair(int(s), k)).second)
          throw Unsupported_configuration("polycube squares: an edge of square " + std::to_string(s) +
                                          " is shared by more than two squares (P is not embedded)");
    across_.assign(squares_.size(), {});
    for(std::size_t s = 0; s < squares_.size(); ++s)
      for(int k = 0; k < 4; ++k) {
        const auto it = directed.find({squares_[s][(k + 1) % 4], squares_[s][k]});
        if(it == directed.end())
          throw Unsupported_configuration("polycube squares: edge " + std::to_string(k) + " of square " +
                                          std::to_string(s) + " has no opposite square (P is not closed)");
        across_[s][k] = it->second;
      }
  }

  // the fan around each corner, walking from square s at corner c to the square across edge c−1
  void build_fans()
  {
    std::map<Lattice_point_3, int> index;
    corner_vertex_.assign(squares_.size(), {-1, -1, -1, -1});
    for(std::size_t s0 = 0; s0 < squares_.size(); ++s0)
      for(int c0 = 0; c0 < 4; ++c0) {
        if(corner_vertex_[s0][c0] >= 0) continue;
        const auto [it, fresh] = index.emplace(squares_[s0][c0], int(vertices_.size()));
        if(!fresh)
          throw Unsupported_configuration("polycube squares: lattice vertex of square " + std::to_string(s0) +
                                          " is a pinch of several fans (P is not a manifold there)");
        Vertex v;
        v.point = squares_[s0][c0];
        int s = int(s0), c = c0;
        do {
          corner_vertex_[s][c] = it->second;
          v.fan.push_back({s, c});
          const auto [r, m] = across_[s][(c + 3) % 4];
          s = r;
          c = m;
        } while(!(s == int(s0) && c == c0) && v.fan.size() <= squares_.size());
        vertices_.push_back(std::move(v));
      }
  }

  std::vector<Polycube_square> squares_;
  std::vector<int> label_;
  std::vector<std::array<std::pair<int, int>, 4>> across_;
  std::vector<std::array<int, 4>> corner_vertex_;
  std::vector<Vertex> vertices_;
  std::map<std::array<long long, 4>, int> by_chart_;
};

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_POLYCUBE_SQUARE_COMPLEX_H
