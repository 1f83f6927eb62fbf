// A picture of two surfaces side by side as an SVG file (orthographic view, painter's algorithm, flat
// shading): the `polycube` command shows M beside P with it, the manual's figures come from it.
#ifndef MANIFOLD_SPLINES_SVG_PREVIEW_H
#define MANIFOLD_SPLINES_SVG_PREVIEW_H

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ms_tool {

/// A surface to draw: polygons (3 or 4 corners) with one RGB colour each (0..1).
struct Svg_surface
{
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<int>> polygons;
  std::vector<std::array<double, 3>> colours;
  std::string title;
};

namespace svg_detail {

using V3 = std::array<double, 3>;
inline V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline V3 cross(const V3& a, const V3& b)
{
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline V3 unit(const V3& a)
{
  const double l = std::sqrt(dot(a, a));
  return {a[0] / l, a[1] / l, a[2] / l};
}

// The polygons facing the viewer, far to near, as SVG path elements in a box of `size` at x offset `x0`.
inline void draw(std::ostream& out, const Svg_surface& s, double x0, double size)
{
  const V3 eye = unit({1.0, -1.3, 0.9}), up0{0, 0, 1};
  const V3 right = unit(cross(up0, eye)), up = cross(eye, right);
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for(const auto& p : s.points) {
    const double u = dot(p, right), v = dot(p, up);
    lo[0] = std::min(lo[0], u); hi[0] = std::max(hi[0], u);
    lo[1] = std::min(lo[1], v); hi[1] = std::max(hi[1], v);
  }
  const double scale = 0.9 * size / std::max({hi[0] - lo[0], hi[1] - lo[1], 1e-300});
  auto sx = [&](const V3& p) { return x0 + 0.5 * size + scale * (dot(p, right) - 0.5 * (lo[0] + hi[0])); };
  auto sy = [&](const V3& p) { return 0.55 * size - scale * (dot(p, up) - 0.5 * (lo[1] + hi[1])); };
  std::vector<std::pair<double, int>> order;
  for(int i = 0; i < int(s.polygons.size()); ++i) {
    const auto& P = s.polygons[i];
    const V3 n = cross(sub(s.points[P[1]], s.points[P[0]]), sub(s.points[P[2]], s.points[P[0]]));
    if(dot(n, eye) <= 0) continue;  // back face
    double depth = 0;
    for(int v : P) depth += dot(s.points[v], eye) / double(P.size());
    order.push_back({depth, i});
  }
  std::sort(order.begin(), order.end());
  const V3 light = unit({0.4, -0.6, 1.0});
  for(const auto& [depth, i] : order) {
    const auto& P = s.polygons[i];
    const V3 n = unit(cross(sub(s.points[P[1]], s.points[P[0]]), sub(s.points[P[2]], s.points[P[0]])));
    const double shade = 0.35 + 0.65 * std::abs(dot(n, light));
    char colour[32];
    std::snprintf(colour, sizeof colour, "#%02x%02x%02x", int(255 * shade * s.colours[i][0]),
                  int(255 * shade * s.colours[i][1]), int(255 * shade * s.colours[i][2]));
    out << "<path fill=\"" << colour << "\" stroke=\"" << colour << "\" stroke-width=\"0.3\" d=\"";
    for(std::size_t k = 0; k < P.size(); ++k) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%c%.1f %.1f", k == 0 ? 'M' : 'L', sx(s.points[P[k]]), sy(s.points[P[k]]));
      out << buf;
    }
    out << "Z\"/>\n";
  }
  out << "<text x=\"" << x0 + 0.5 * size << "\" y=\"" << 0.97 * size
      << "\" text-anchor=\"middle\" font-family=\"sans-serif\" font-size=\"" << 0.045 * size << "\">" << s.title
      << "</text>\n";
}

} // namespace svg_detail

/// Writes `a` and `b` side by side, each in a square of `size` pixels.
inline void write_svg_side_by_side(const std::string& path, const Svg_surface& a, const Svg_surface& b,
                                   double size = 400)
{
  std::ofstream out(path);
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << 2 * size << "\" height=\"" << size << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg_detail::draw(out, a, 0, size);
  svg_detail::draw(out, b, size, size);
  out << "</svg>\n";
  if(!out) throw std::runtime_error("cannot write '" + path + "'");
}

} // namespace ms_tool

#endif
