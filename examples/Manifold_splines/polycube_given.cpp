// A polycube map through a polycube P the user gives: the sphere route for genus 0. By default M is
// an L-shaped block rounded by smoothing (no planar region left) and P the L itself as 10 quads; with
// an OFF file as argument, M is that closed genus-0 mesh and P its bounding box as 6 quads. Four
// landmarks pair vertices of P with the vertices of M nearest to them (vertices of M are counted in the
// order of vertices(mesh)).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/Polycube_map.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/smooth_shape.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/bounding_box.h>

#include <array>
#include <iostream>
#include <vector>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
namespace MS = CGAL::Manifold_splines;
namespace PMP = CGAL::Polygon_mesh_processing;

// The L made of the unit cubes at (0,0,0), (1,0,0) and (0,1,0), as 10 outward quads.
void l_polycube(std::vector<std::array<double, 3>>& points, std::vector<std::vector<std::size_t>>& quads)
{
  points = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0},
            {0, 0, 1}, {2, 0, 1}, {2, 1, 1}, {1, 1, 1}, {1, 2, 1}, {0, 2, 1}};
  quads = {{0, 5, 4, 3}, {0, 3, 2, 1}, {6, 7, 8, 9}, {6, 9, 10, 11}, {0, 1, 7, 6},
           {1, 2, 8, 7}, {2, 3, 9, 8}, {3, 4, 10, 9}, {4, 5, 11, 10}, {5, 0, 6, 11}};
}

std::size_t nearest_vertex(const Mesh& m, const std::array<double, 3>& p)
{
  std::size_t best = 0, i = 0;
  double best_d = 1e300;
  for(auto v : vertices(m)) {
    const double d = CGAL::squared_distance(m.point(v), K::Point_3(p[0], p[1], p[2]));
    if(d < best_d) { best_d = d; best = i; }
    ++i;
  }
  return best;
}

int main(int argc, char** argv)
{
  Mesh mesh;
  MS::Polycube_map_options options;
  if(argc > 1) {
    MS::read_triangle_mesh(argv[1], mesh, MS::Mesh_reading_options());
    std::vector<K::Point_3> p;
    for(auto v : vertices(mesh)) p.push_back(mesh.point(v));
    const K::Iso_cuboid_3 b = CGAL::bounding_box(p.begin(), p.end());
    MS::make_box_polycube({b.xmin(), b.ymin(), b.zmin()}, {b.xmax(), b.ymax(), b.zmax()}, options.polycube_points,
                          options.polycube_faces);
  } else {
    l_polycube(options.polycube_points, options.polycube_faces);
    std::vector<K::Point_3> p;
    for(const auto& q : options.polycube_points) p.emplace_back(q[0], q[1], q[2]);
    PMP::polygon_soup_to_polygon_mesh(p, options.polycube_faces, mesh);
    PMP::triangulate_faces(mesh);
    PMP::isotropic_remeshing(faces(mesh), 0.15, mesh, CGAL::parameters::number_of_iterations(3));
    PMP::smooth_shape(mesh, 0.05, CGAL::parameters::number_of_iterations(5));
  }
  for(std::size_t corner : {0u, 2u, 7u, 5u})
    options.landmarks.emplace_back(nearest_vertex(mesh, options.polycube_points[corner]), corner);

  options.require_bijective = false;  // report instead of throwing
  const CGAL::Polycube_map<Mesh> map(mesh, options);
  const MS::Polycube_map_report& r = map.report();
  std::cout << num_faces(mesh) << " triangles through the given P (" << options.polycube_faces.size()
            << " quads), route " << r.route << ": " << r.polycube_faces << " faces, " << r.polycube_edges
            << " edges\n";
  for(const auto& [k, n] : r.corners) std::cout << "  " << n << " corners with " << k << " squares around\n";
  std::cout << "flipped triangles " << r.flipped_triangles << ", mean angle distortion " << r.angle_distortion_mean
            << ", bijective: " << (r.bijective() ? "yes" : "no") << "\n";
  for(const auto& f : r.failures) std::cout << "  check failed: " << f << "\n";
  return r.bijective() ? 0 : 1;
}
