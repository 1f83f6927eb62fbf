// Fits a cubic manifold spline surface to a dense mesh, CGAL's knot1.off (genus 1, 3,200 vertices) or
// the mesh given as first argument, to a tolerance of 0.5 % of the bounding-box diagonal; prints the
// error history of the adaptive refinement, then measures the surface the other way (its
// tessellation against the input) and counts the fold triangles of the hole patches.
// Usage: fit_surface [FILE]   (OFF, OBJ, PLY or STL)
// Exit code EXIT_SUCCESS when the tolerance is met both ways, EXIT_FAILURE otherwise.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Fit_surface_quality.h>
#include <CGAL/Manifold_splines/Manifold_spline_fitting.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Surface_mesh.h>

#include <cstdlib>
#include <iostream>
#include <string>

typedef CGAL::Epick K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
namespace MS = CGAL::Manifold_splines;

int main(int argc, char** argv)
{
  const std::string path = argc > 1 ? argv[1] : CGAL::data_file_path("meshes/knot1.off");
  Mesh mesh;
  try {
    MS::read_triangle_mesh(path, mesh); // validates; throws Invalid_mesh with the report on bad input
  } catch(const MS::Invalid_mesh& e) {
    std::cerr << "refused: " << e.what() << "\n";
    return EXIT_FAILURE;
  }
  // the data: the vertex positions, one row per vertex in vertices(mesh) order
  Eigen::MatrixXd P(Eigen::Index(num_vertices(mesh)), 3);
  Eigen::Index row = 0;
  for(auto x : vertices(mesh)) P.row(row++) << mesh.point(x).x(), mesh.point(x).y(), mesh.point(x).z();

  MS::Manifold_spline_fitting_options options;
  options.tolerance = 5e-3;      // max error / bounding-box diagonal
  options.domain_faces = 400;    // faces of the initial spline domain (the input simplified)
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
  return met ? EXIT_SUCCESS : EXIT_FAILURE;
}
