// Fits a cubic manifold spline surface to a closed surface of genus 2, CGAL's eight.off (315 vertices)
// or the mesh given as first argument, read into a CGAL::Polyhedron_3 (fit_manifold_spline() takes
// any FaceGraph). The holomorphic 1-form of the spline domain has 2g - 2 = 2 zeros (counted with
// multiplicity), whose neighbourhoods are covered by hole patches. Prints the genus, the control
// points and the max error both ways; with a second argument, writes the watertight tessellation of
// the fitted surface there as a binary PLY file (per vertex: "error", the distance to the input
// relative to the diagonal, and "hole_patch", the hole patch or -1 where the spline is used).
// Usage: fit_genus2_polyhedron [INPUT [OUTPUT.ply]]
// Exit code EXIT_SUCCESS when the tolerance is met both ways and the tessellation is a closed mesh of
// the input's genus, EXIT_FAILURE otherwise.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Fit_surface_quality.h>
#include <CGAL/Manifold_splines/IO/PLY_writer.h>
#include <CGAL/Manifold_splines/Manifold_spline_fitting.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Polyhedron_3.h>

#include <cstdlib>
#include <iostream>
#include <string>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Polyhedron_3<K> Polyhedron;
namespace MS = CGAL::Manifold_splines;

int main(int argc, char** argv)
{
  const std::string path = argc > 1 ? argv[1] : CGAL::data_file_path("meshes/eight.off");
  Polyhedron poly;
  try {
    MS::read_triangle_mesh(path, poly); // validates; throws Invalid_mesh with the report on bad input
  } catch(const MS::Invalid_mesh& e) {
    std::cerr << "refused: " << e.what() << "\n";
    return EXIT_FAILURE;
  }
  // the data: the vertex positions, one row per vertex in vertices(poly) order
  Eigen::MatrixXd P(Eigen::Index(num_vertices(poly)), 3);
  Eigen::Index row = 0;
  for(auto v : vertices(poly)) P.row(row++) << v->point().x(), v->point().y(), v->point().z();

  MS::Manifold_spline_fitting_options options;
  options.tolerance = 5e-3;   // max error / bounding-box diagonal
  options.domain_faces = 500; // faces of the initial spline domain (eight.off has 634)
  const auto fit = MS::fit_manifold_spline<3>(poly, P, options);

  // the complete surface (spline and hole patches), 4 x 4 triangles per domain face: watertight by
  // construction, so a closed surface of genus g gives Euler characteristic 2 - 2g and no border
  const MS::Complete_tessellation<3> tess = MS::tessellate_complete(*fit, 4);
  const auto [euler, border_edges] = MS::triangle_soup_topology(std::size_t(tess.values.rows()), tess.lattice.triangles);
  const MS::Fit_surface_quality q = MS::measure_fit_surface(*fit, tess, poly);

  const bool closed = border_edges == 0 && euler == 2 - 2 * fit->form.genus;
  const bool met = fit->max_error <= options.tolerance && q.surface_to_input_max_error <= options.tolerance;
  std::cout << path << ": " << num_vertices(poly) << " vertices, genus " << fit->form.genus << ", "
            << fit->form.zero_positions.size() << " zeros of the form\n"
            << num_faces(fit->domain) << " domain faces, " << fit->spline->number_of_control_points()
            << " control points in the spline and " << fit->total_control_points() - fit->spline->number_of_control_points()
            << " in the " << fit->patches.size() << " hole patches\n"
            << "max error input to surface " << fit->max_error << ", surface to input " << q.surface_to_input_max_error
            << " of the diagonal (tolerance " << options.tolerance << (met ? ": met" : ": not met") << "), "
            << q.fold_triangles << " fold triangles\n"
            << "tessellation: " << tess.values.rows() << " vertices, " << tess.lattice.triangles.size()
            << " triangles, Euler characteristic " << euler << ", " << border_edges << " border edges\n";

  if(argc > 2) {
    MS::IO::Attributed_mesh out;
    for(Eigen::Index i = 0; i < tess.values.rows(); ++i)
      out.points.push_back({tess.values(i, 0), tess.values(i, 1), tess.values(i, 2)});
    out.faces = tess.lattice.triangles;
    out.vertex_attributes = {{"error", q.vertex_distance}};
    out.vertex_int_attributes = {{"hole_patch", tess.region}};
    try {
      MS::IO::write_PLY(argv[2], out);
    } catch(const MS::Error& e) { // the file cannot be written
      std::cerr << e.what() << "\n";
      return EXIT_FAILURE;
    }
    std::cout << "written to " << argv[2] << "\n";
  }
  return met && closed ? EXIT_SUCCESS : EXIT_FAILURE;
}
