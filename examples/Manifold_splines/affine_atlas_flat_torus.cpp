// Affine atlas of a flat torus: the 1-form ω = dz on a periodic grid, one chart per vertex,
// translations between overlapping charts, and a surface point mapped between two charts.
#include <CGAL/Manifold_splines/One_form_atlas.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include "generated_torus.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <iostream>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
typedef Mesh::Vertex_index Vertex;
namespace MS = CGAL::Manifold_splines;

int main()
{
  const int n = 16, m = 12; // grid of n x m vertices, embedded as a torus of revolution
  const Mesh tm = generated_torus(n, m); // vertex i * m + j at grid point (i, j)

  // ω = dz with z(i,j) = i/n + I j/m (I the imaginary unit): the difference of the grid coordinates, wrapped around the torus
  auto grid = [&](Vertex x) { return std::array<int, 2>{int(x.idx()) / m, int(x.idx()) % m}; };
  auto wrap = [](int d, int p) { return d > p / 2 ? d - p : (d < -p / 2 ? d + p : d); };
  auto omega = [&](Mesh::Halfedge_index h) {
    const auto a = grid(tm.source(h)), b = grid(tm.target(h));
    return std::complex<double>(double(wrap(b[0] - a[0], n)) / n, double(wrap(b[1] - a[1], m)) / m);
  };

  MS::One_form_atlas_report report;
  auto atlas = MS::make_one_form_atlas(tm, omega, {} /* genus 1: no zeros */, MS::One_form_atlas_options(), &report);
  std::cout << "charts: " << atlas->number_of_charts() << " (one per vertex), singular neighbourhoods: "
            << atlas->number_of_singular_neighbourhoods() << ", transitions: " << report.transitions
            << ", max per-edge residual: " << report.max_integration_residual << "\n";

  // a surface point (face, barycentric) in its preferred chart and in every other chart containing it
  const Mesh::Face_index f = *faces(tm).begin();
  const std::array<double, 3> b{0.2, 0.3, 0.5};
  const std::size_t c0 = atlas->preferred_chart(f);
  const auto x = atlas->chart_point(c0, f, b);
  std::cout << "face " << f << " is in " << atlas->charts_of_face(f).size() << " charts; in chart " << c0 << ": ("
            << x[0] << ", " << x[1] << ")\n";
  double worst = 0;
  for(std::size_t c : atlas->charts_of_face(f))
  {
    if(!atlas->has_transition(c0, c)) continue;
    const auto y = atlas->map_point(c0, c, x);   // through the translation
    const auto z = atlas->chart_point(c, f, b);  // directly in chart c
    worst = std::max(worst, std::hypot(y[0] - z[0], y[1] - z[1]));
    const auto t = atlas->transition(c0, c);
    std::cout << "  chart " << c << ": translation (" << t.t[0] << ", " << t.t[1] << ")\n";
  }
  std::cout << "largest disagreement between mapped and direct coordinates: " << worst << "\n";
  return worst < 1e-12 ? EXIT_SUCCESS : EXIT_FAILURE;
}
