// A polycube spline fitted to a closed mesh (CGAL's eight.off by default, or an OFF file as argument):
// the polycube map, then bicubic splines over its atlas with a cone-chart patch at every extraordinary
// corner, measured both ways against the input. With a second argument, the spline is written there
// (`.psp`) and read back.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/IO/Polycube_spline_file.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/Polycube_map.h>
#include <CGAL/Manifold_splines/Polycube_spline_fitting.h>
#include <CGAL/Surface_mesh.h>

#include <iostream>
#include <string>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
namespace MS = CGAL::Manifold_splines;

int main(int argc, char** argv)
{
  const std::string path = argc > 1 ? argv[1] : CGAL::data_file_path("meshes/eight.off");
  Mesh mesh;
  MS::read_triangle_mesh(path, mesh, MS::Mesh_reading_options());  // validates; typed error on bad input

  const CGAL::Polycube_map<Mesh> map(mesh);  // automatic labeling; throws unless bijective
  MS::Polycube_spline_fit_options options;
  options.max_control_points = 8000;
  const MS::Polycube_spline_fit fit = MS::fit_polycube_spline(mesh, map, options);

  const MS::Polycube_spline_fit_report& r = fit.report;
  std::cout << path << ": " << map.polycube_squares().size() << " unit squares, " << r.corner_patches
            << " extraordinary corners\n"
            << r.control_points << " control points (" << r.spline_control_points << " spline, "
            << r.corner_coefficients << " in the corner patches), " << r.subdivisions
            << " knot intervals per lattice unit\n"
            << "max error " << r.max_error << " of the diagonal (input to surface " << r.input_to_surface_max_error
            << ", surface to input " << r.surface_to_input_max_error << "), rms " << r.rms_error << "\n"
            << "corner disks: normal angle across their boundaries " << r.hole_normal_deviation_max_deg
            << " deg, position gap " << r.hole_position_gap_max << ", " << r.fold_triangles << " fold triangles\n";

  // the surface at the image of the first vertex, from its square of P
  const auto& P = fit.spline->square_complex();
  const auto v = *vertices(mesh).begin();
  const auto h = halfedge(v, mesh);
  const auto where = P.locate(map.label(face(h, mesh)), map.image(v), 1e-6);
  if(where) {
    const auto e = fit.spline->evaluate(where->first, where->second[0], where->second[1]);
    std::cout << "vertex 0 at " << mesh.point(v) << ", surface there " << e.value[0] << ' ' << e.value[1] << ' '
              << e.value[2] << "\n";
  }
  bool same = true;
  if(argc > 2) {  // the spline file: the surface read back is the same
    MS::IO::write_polycube_spline(argv[2], *fit.spline);
    const auto back = MS::IO::read_polycube_spline(argv[2]);
    same = back->evaluate(0, 0.5, 0.5).value == fit.spline->evaluate(0, 0.5, 0.5).value;
    std::cout << "written to " << argv[2] << " and read back: " << (same ? "same surface" : "different surface") << "\n";
  }
  return r.hole_normal_deviation_max_deg <= 0.5 && same ? 0 : 1;
}
