// Fits a cubic manifold spline surface to a dense mesh (a file given on the command line, or a
// generated torus) to a tolerance of 0.2 % of the bounding-box diagonal, prints the error history of
// the adaptive refinement, then measures the surface the other way (its tessellation against the
// input) and counts the fold triangles of the hole patches.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Fit_surface_quality.h>
#include <CGAL/Manifold_splines/Manifold_spline_fitting.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <iostream>

typedef CGAL::Epick K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
namespace MS = CGAL::Manifold_splines;

int main(int argc, char** argv)
{
  Mesh mesh;
  if(argc > 1)
    MS::read_triangle_mesh(argv[1], mesh); // validates; throws a typed error on bad input
  else {
    // a torus of revolution, 120 x 40 vertices
    const int n = 120, m = 40;
    std::vector<Mesh::Vertex_index> v;
    for(int j = 0; j < m; ++j)
      for(int i = 0; i < n; ++i) {
        const double u = 2 * CGAL_PI * i / n, w = 2 * CGAL_PI * j / m;
        v.push_back(mesh.add_vertex(K::Point_3((2 + std::cos(w)) * std::cos(u), (2 + std::cos(w)) * std::sin(u), std::sin(w))));
      }
    auto id = [&](int i, int j) { return v[std::size_t(((j + m) % m) * n + (i + n) % n)]; };
    for(int j = 0; j < m; ++j)
      for(int i = 0; i < n; ++i) {
        mesh.add_face(id(i, j), id(i + 1, j), id(i + 1, j + 1));
        mesh.add_face(id(i, j), id(i + 1, j + 1), id(i, j + 1));
      }
  }
  // the data: the vertex positions, one row per vertex in vertices(mesh) order
  Eigen::MatrixXd P(Eigen::Index(num_vertices(mesh)), 3);
  Eigen::Index row = 0;
  for(auto x : vertices(mesh)) P.row(row++) << mesh.point(x).x(), mesh.point(x).y(), mesh.point(x).z();

  MS::Manifold_spline_fitting_options options;
  options.tolerance = 2e-3;      // max error / bounding-box diagonal
  options.domain_faces = 400;    // initial spline domain
  options.max_control_points = 8000;
  const auto fit = MS::fit_manifold_spline<3>(mesh, P, options);

  for(const MS::Fitting_iteration& it : fit->history)
    std::cout << it.domain_faces << " domain faces, " << it.control_points << " control points: RMS " << it.rms_error
              << ", max " << it.max_error << "\n";
  // the fit measures the input's points against the surface; a hole patch that bulges out between
  // them is seen from the surface's side only
  const MS::Fit_surface_quality q = MS::measure_fit_surface(*fit, MS::tessellate_complete(*fit, 4), mesh);
  const bool met = fit->max_error <= options.tolerance && q.surface_to_input_max_error <= options.tolerance;
  std::cout << "genus " << fit->form.genus << ", " << fit->patches.size() << " hole patches; max error input to surface "
            << fit->max_error << ", surface to input " << q.surface_to_input_max_error << ", " << q.fold_triangles
            << " fold triangles; tolerance " << (met ? "met" : "not met") << " both ways\n";
  return met ? 0 : 2;
}
