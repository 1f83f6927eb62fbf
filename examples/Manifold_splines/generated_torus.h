// The generated input of the torus examples: a torus of revolution triangulated on a periodic grid.
#ifndef CGAL_MANIFOLD_SPLINES_EXAMPLES_GENERATED_TORUS_H
#define CGAL_MANIFOLD_SPLINES_EXAMPLES_GENERATED_TORUS_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <vector>

// The torus of revolution about the z axis with radii R (centre circle) and r (tube) on an n x m grid:
// vertex i * m + j (its index in the mesh, and its position in vertices(tm)) is at the angle
// 2 pi i / n around the axis and 2 pi j / m around the tube, and every grid cell is split into two
// triangles, all oriented alike. The mesh is closed, of genus 1, with n m vertices and 2 n m faces.
inline CGAL::Surface_mesh<CGAL::Epick::Point_3> generated_torus(int n, int m, double R = 2, double r = 1)
{
  typedef CGAL::Surface_mesh<CGAL::Epick::Point_3> Mesh;
  Mesh tm;
  std::vector<Mesh::Vertex_index> v;
  for(int i = 0; i < n; ++i)
    for(int j = 0; j < m; ++j) {
      const double u = 2 * CGAL_PI * i / n, w = 2 * CGAL_PI * j / m;
      v.push_back(tm.add_vertex(CGAL::Epick::Point_3((R + r * std::cos(w)) * std::cos(u),
                                                     (R + r * std::cos(w)) * std::sin(u), r * std::sin(w))));
    }
  auto id = [&](int i, int j) { return v[std::size_t(((i + n) % n) * m + (j + m) % m)]; };
  for(int i = 0; i < n; ++i)
    for(int j = 0; j < m; ++j) {
      tm.add_face(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      tm.add_face(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return tm;
}

#endif // CGAL_MANIFOLD_SPLINES_EXAMPLES_GENERATED_TORUS_H
