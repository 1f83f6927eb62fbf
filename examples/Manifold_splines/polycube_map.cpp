// A polycube map of an L-shaped block (given as a mesh, or an OFF file as argument): per-face axis
// labels, the polycube P and the checks that prove the map bijective, then the inverse query.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/Polycube_map.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <iostream>
#include <vector>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
namespace MS = CGAL::Manifold_splines;
namespace PMP = CGAL::Polygon_mesh_processing;

// The boundary of the L made of the unit cubes at (0,0,0), (1,0,0) and (0,1,0), remeshed so that it
// is an ordinary triangle mesh rather than a polycube already.
Mesh l_shaped_block()
{
  const std::vector<K::Point_3> p = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0},
                                     {0, 0, 1}, {2, 0, 1}, {2, 1, 1}, {1, 1, 1}, {1, 2, 1}, {0, 2, 1}};
  std::vector<std::vector<std::size_t>> f = {{0, 5, 4, 3}, {0, 3, 2, 1}, {6, 7, 8, 9}, {6, 9, 10, 11},
                                             {0, 1, 7, 6}, {1, 2, 8, 7}, {2, 3, 9, 8}, {3, 4, 10, 9},
                                             {4, 5, 11, 10}, {5, 0, 6, 11}};
  Mesh m;
  PMP::polygon_soup_to_polygon_mesh(p, f, m);
  PMP::triangulate_faces(m);
  PMP::isotropic_remeshing(faces(m), 0.15, m, CGAL::parameters::number_of_iterations(3));
  return m;
}

int main(int argc, char** argv)
{
  Mesh mesh;
  if(argc > 1) MS::read_triangle_mesh(argv[1], mesh, MS::Mesh_reading_options());
  else mesh = l_shaped_block();

  MS::Polycube_map_options options;
  options.require_bijective = false;  // report instead of throwing
  const CGAL::Polycube_map<Mesh> map(mesh, options);
  const MS::Polycube_map_report& r = map.report();
  std::cout << num_faces(mesh) << " triangles, genus " << r.genus << ": P has " << r.polycube_faces << " faces, "
            << r.polycube_edges << " edges and " << r.polycube_squares << " unit squares\n";
  for(const auto& [k, n] : r.corners) std::cout << "  " << n << " corners with " << k << " squares around\n";
  std::cout << "flipped triangles " << r.flipped_triangles << ", mean angle distortion " << r.angle_distortion_mean
            << ", bijective: " << (r.bijective() ? "yes" : "no") << "\n";
  if(!r.bijective()) {
    for(const auto& f : r.failures) std::cout << "  check failed: " << f << "\n";
    return 1;
  }
  // the inverse map: the centre of the first triangle's image, found back on M
  const auto f0 = *faces(mesh).begin();
  const auto q = map.chart_coordinates(f0);
  const std::array<double, 2> centre{(q[0][0] + q[1][0] + q[2][0]) / 3, (q[0][1] + q[1][1] + q[2][1]) / 3};
  const auto hit = map.locate(map.polycube_face(f0), centre);
  std::cout << "inverse query: " << (hit && hit->first == f0 ? "found the triangle back" : "missed") << "\n";
  return (hit && hit->first == f0) ? 0 : 1;
}
