// A generated flat torus shared by the tests of the manifold spline and of the fitting layer.
#ifndef MS_TEST_FLAT_TORUS_H
#define MS_TEST_FLAT_TORUS_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

#include <cmath>
#include <complex>
#include <map>
#include <vector>

namespace ms_test {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;

// A torus of revolution (R = 2, r = 1) on an n x m grid with the flat form dz of the grid parameter
// (u, v) in [0, n) x [0, m): closed, no zeros, a translation atlas without singular points.
template <class TM>
struct Flat_torus
{
  TM tm;
  int n, m;
  std::map<std::array<double, 3>, std::pair<int, int>> grid_of_xy; // embedding -> (i,j)
  typedef typename boost::graph_traits<TM>::halfedge_descriptor halfedge_descriptor;

  Flat_torus(int n_, int m_) : n(n_), m(m_)
  {
    std::vector<K::Point_3> pts;
    std::vector<std::vector<std::size_t>> faces;
    for(int j = 0; j < m; ++j)
      for(int i = 0; i < n; ++i) {
        const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
        pts.emplace_back((2 + std::cos(v)) * std::cos(u), (2 + std::cos(v)) * std::sin(u), std::sin(v));
      }
    auto id = [&](int i, int j) { return std::size_t(((j + m) % m) * n + (i + n) % n); };
    for(int j = 0; j < m; ++j)
      for(int i = 0; i < n; ++i) {
        faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(pts, faces, tm);
    for(int j = 0; j < m; ++j)
      for(int i = 0; i < n; ++i) grid_of_xy[{pts[id(i, j)].x(), pts[id(i, j)].y(), pts[id(i, j)].z()}] = {i, j};
  }
  std::pair<int, int> grid(typename boost::graph_traits<TM>::vertex_descriptor v) const
  {
    const K::Point_3& p = get(CGAL::vertex_point, tm, v);
    return grid_of_xy.at({p.x(), p.y(), p.z()});
  }
  // dz along h, with the periodic wrap of the grid (scaled so that a grid cell is 1 x 1)
  std::complex<double> operator()(halfedge_descriptor h) const
  {
    const auto a = grid(source(h, tm)), b = grid(target(h, tm));
    int du = b.first - a.first, dv = b.second - a.second;
    if(du > n / 2) du -= n;
    if(du < -n / 2) du += n;
    if(dv > m / 2) dv -= m;
    if(dv < -m / 2) dv += m;
    return {double(du), double(dv)};
  }
};

} // namespace ms_test

#endif
