// Fits a scalar field on a surface: the function f(x, y, z) = x y + z, sampled at the vertices of
// CGAL's handle.off (closed, genus 0, 1,165 vertices) or of the mesh given as first argument, is
// fitted by a cubic manifold spline with one value per control point (fit_manifold_spline<1>) over a
// spline domain made from the mesh, to 0.5 % of the range of the values. Prints the rounds of the
// refinement, then evaluates the fitted field at every vertex and prints its largest difference from f.
// Usage: fit_scalar_field [FILE]   (OFF, OBJ, PLY or STL)
// Exit code EXIT_SUCCESS when the tolerance is met at the vertices, EXIT_FAILURE otherwise.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Manifold_spline_fitting.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

typedef CGAL::Epick K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
namespace MS = CGAL::Manifold_splines;

// the field to fit
double f(const K::Point_3& p) { return p.x() * p.y() + p.z(); }

int main(int argc, char** argv)
{
  const std::string path = argc > 1 ? argv[1] : CGAL::data_file_path("meshes/handle.off");
  Mesh mesh;
  try {
    MS::read_triangle_mesh(path, mesh); // validates; throws Invalid_mesh with the report on bad input
  } catch(const MS::Invalid_mesh& e) {
    std::cerr << "refused: " << e.what() << "\n";
    return EXIT_FAILURE;
  }
  // the data: one value per vertex, in vertices(mesh) order (a one-column matrix: a scalar field)
  Eigen::MatrixXd F(Eigen::Index(num_vertices(mesh)), 1);
  Eigen::Index row = 0;
  for(auto v : vertices(mesh)) F(row++, 0) = f(mesh.point(v));

  MS::Manifold_spline_fitting_options options;
  options.tolerance = 5e-3;   // max error / range of the values
  options.domain_faces = 600; // faces of the initial spline domain (the mesh simplified)
  const auto fit = MS::fit_manifold_spline<1>(mesh, F, options);
  for(const MS::Fitting_iteration& it : fit->history)
    std::cout << it.domain_faces << " domain faces, " << it.control_points << " control points: max error "
              << it.max_error << " of the range\n";

  // every vertex has its parameter on the domain (face, barycentric coordinates), in vertices(mesh)
  // order: the fitted field there against the exact value
  double max_error = 0;
  std::size_t i = 0;
  for(auto v : vertices(mesh)) {
    const auto& [domain_face, barycentric] = fit->parameters[i++];
    max_error = (std::max)(max_error, std::abs(fit->evaluate(domain_face, barycentric)(0) - f(mesh.point(v))));
  }
  const double range = F.maxCoeff() - F.minCoeff();
  std::cout << path << ": genus " << fit->form.genus << " (" << fit->form.route << " form), " << fit->patches.size()
            << " hole patches, " << fit->total_control_points() << " control points in all\n"
            << "f = xy + z takes values in [" << F.minCoeff() << ", " << F.maxCoeff() << "]; largest difference at the "
            << num_vertices(mesh) << " vertices " << max_error << " = " << max_error / range << " of the range\n";
  return max_error <= options.tolerance * range ? EXIT_SUCCESS : EXIT_FAILURE;
}
