// A cubic manifold triangular B-spline over a torus: holomorphic 1-form, affine atlas (genus 1: no
// singular point), spline space, control points fitted to the mesh, evaluation in two charts.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Manifold_spline_pipeline.h>
#include <CGAL/Manifold_splines/One_form_atlas.h>
#include <CGAL/Manifold_splines/Triangular_bspline_3.h>
#include <CGAL/Surface_mesh.h>

#include "generated_torus.h"

#include <array>
#include <cstdlib>
#include <iostream>
#include <type_traits>

namespace MS = CGAL::Manifold_splines;
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;

int main()
{
  const Mesh tm = generated_torus(24, 12); // a torus of revolution (R = 2, r = 1), 24 x 12 grid

  const MS::Atlas_form<Mesh> form = MS::compute_atlas_form(tm); // holomorphic, no zeros on a torus
  const auto atlas = MS::make_one_form_atlas(tm, form, form.clusters);
  CGAL::Triangular_bspline_3<Mesh, std::decay_t<decltype(*atlas)>, 3> spline(tm, *atlas, 3);
  const MS::Domain_fit_report fit = MS::fit_control_points_to_domain(spline);

  std::cout << "genus " << form.genus << ", " << atlas->number_of_charts() << " charts, "
            << spline.number_of_control_points() << " control points (shared control net)\n"
            << "fit to the mesh: RMS " << fit.rms_error << ", max " << fit.max_error << "\n";
  // the same point in every chart that contains its face
  const auto f = *faces(tm).begin();
  const std::array<double, 3> b{0.2, 0.3, 0.5};
  for(std::size_t c : atlas->charts_of_face(f)) {
    const auto j = spline.evaluate(f, b, c, 1);
    std::cout << "chart " << c << ": F = (" << j.value.transpose() << ")\n";
  }
  const double dependence = spline.chart_independence(f, b);
  std::cout << "chart dependence " << dependence << " (relative to the control points)\n";
  return dependence < 1e-12 && fit.max_error < 0.05 ? EXIT_SUCCESS : EXIT_FAILURE;
}
