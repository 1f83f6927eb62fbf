// Closed triangle meshes of polycubes (unions of unit voxels) for the tests of the polycube map.
//
// Corner count k of a unit-lattice vertex = number of boundary unit squares around it:
// k = 3 at a corner (convex, or the inner corner of a missing octant), k = 4 on a flat face or
// on an edge, k = 5 or 6 at a saddle-like concave corner (angle defect -pi/2 or -pi).
#ifndef MS_TEST_POLYCUBE_SHAPES_H
#define MS_TEST_POLYCUBE_SHAPES_H

#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ms_test {

struct Triangle_soup
{
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<int, 3>> triangles;
};

namespace polycube_internal {

typedef std::array<long, 3> Lattice_point; // a point of the n-refined lattice, times n

// Welds lattice points: one soup vertex per refined lattice point.
struct Welder
{
  Triangle_soup& soup;
  int n;
  std::map<Lattice_point, int> index;

  int operator()(const Lattice_point& p)
  {
    auto ins = index.emplace(p, int(soup.points.size()));
    if(ins.second) soup.points.push_back({double(p[0]) / n, double(p[1]) / n, double(p[2]) / n});
    return ins.first->second;
  }
};

// Adds the n x n grid of the unit square of `voxel` facing direction `sign` along `axis`.
// (u, v, axis) is a cyclic, hence right-handed, frame: (u, v) order is counterclockwise seen
// from +axis, and is reversed for the face looking at -axis.
inline void add_unit_square(const std::array<int, 3>& voxel, int axis, int sign, Welder& weld)
{
  const int n = weld.n, u = (axis + 1) % 3, v = (axis + 2) % 3;
  auto lattice = [&](int a, int b) {
    Lattice_point p;
    p[axis] = long(n) * (voxel[axis] + (sign > 0 ? 1 : 0));
    p[u] = long(n) * voxel[u] + a;
    p[v] = long(n) * voxel[v] + b;
    return weld(p);
  };
  for(int a = 0; a < n; ++a)
    for(int b = 0; b < n; ++b) {
      const int p00 = lattice(a, b), p10 = lattice(a + 1, b), p11 = lattice(a + 1, b + 1),
                p01 = lattice(a, b + 1);
      if(sign > 0) {
        weld.soup.triangles.push_back({p00, p10, p11});
        weld.soup.triangles.push_back({p00, p11, p01});
      } else {
        weld.soup.triangles.push_back({p00, p11, p10});
        weld.soup.triangles.push_back({p00, p01, p11});
      }
    }
}

// Every oriented edge must appear once, its opposite once: exactly two triangles, coherently
// oriented. Fails where voxels touch along an edge only (four triangles share the edge).
inline void check_edges(const Triangle_soup& s)
{
  std::map<std::pair<int, int>, int> count;
  for(const auto& t : s.triangles)
    for(int i = 0; i < 3; ++i) ++count[{t[i], t[(i + 1) % 3]}];
  for(const auto& e : count) {
    auto opp = count.find({e.first.second, e.first.first});
    if(e.second != 1 || opp == count.end() || opp->second != 1)
      throw std::invalid_argument("voxel_polycube: non-manifold edge");
  }
}

// The link of each vertex (the edges opposite to it) must be one cycle. Fails where voxels
// touch at a corner only (the link is two cycles).
inline void check_vertex_links(const Triangle_soup& s)
{
  std::vector<std::map<int, int>> next(s.points.size()); // link edge b -> c of the vertex
  for(const auto& t : s.triangles)
    for(int i = 0; i < 3; ++i)
      if(!next[t[i]].emplace(t[(i + 1) % 3], t[(i + 2) % 3]).second)
        throw std::invalid_argument("voxel_polycube: non-manifold vertex");
  for(const auto& link : next) {
    if(link.empty()) continue;
    std::size_t steps = 0;
    int b = link.begin()->first;
    do {
      auto it = link.find(b);
      if(it == link.end()) throw std::invalid_argument("voxel_polycube: open vertex link");
      b = it->second;
      ++steps;
    } while(b != link.begin()->first && steps <= link.size());
    if(steps != link.size()) throw std::invalid_argument("voxel_polycube: non-manifold vertex");
  }
}

} // namespace polycube_internal

/// Boundary of the union of the voxels [i,i+1]x[j,j+1]x[k,k+1], each unit square split into
/// n x n squares of two triangles, welded, with outward normals.
/// \throws std::invalid_argument if the surface is empty or not a 2-manifold.
inline Triangle_soup voxel_polycube(const std::vector<std::array<int, 3>>& voxels, int n)
{
  if(n < 1) throw std::invalid_argument("voxel_polycube: n < 1");
  const std::set<std::array<int, 3>> occupied(voxels.begin(), voxels.end());
  if(occupied.empty()) throw std::invalid_argument("voxel_polycube: no voxel");
  Triangle_soup soup;
  polycube_internal::Welder weld{soup, n, {}};
  for(const auto& voxel : occupied)
    for(int axis = 0; axis < 3; ++axis)
      for(int sign = -1; sign <= 1; sign += 2) {
        std::array<int, 3> neighbor = voxel;
        neighbor[axis] += sign;
        if(!occupied.count(neighbor)) polycube_internal::add_unit_square(voxel, axis, sign, weld);
      }
  polycube_internal::check_edges(soup);
  polycube_internal::check_vertex_links(soup);
  return soup;
}

/// a x b x c voxels. Genus 0; 8 corners with k = 3, no saddle.
inline Triangle_soup box(int a, int b, int c, int n)
{
  std::vector<std::array<int, 3>> voxels;
  for(int i = 0; i < a; ++i)
    for(int j = 0; j < b; ++j)
      for(int k = 0; k < c; ++k) voxels.push_back({i, j, k});
  return voxel_polycube(voxels, n);
}

/// Voxels (0,0,0), (1,0,0), (0,1,0). Genus 0; 10 corners with k = 3,
/// 2 with k = 5: (1,1,0) and (1,1,1), the ends of the concave edge.
inline Triangle_soup l_shape(int n)
{
  return voxel_polycube({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, n);
}

/// 3 x 3 x 1 voxels minus the centre. Genus 1; k = 3 at the 8 outer corners,
/// k = 5 at the 8 corners of the hole (4 on top, 4 at the bottom).
inline Triangle_soup square_ring(int n)
{
  std::vector<std::array<int, 3>> voxels;
  for(int i = 0; i < 3; ++i)
    for(int j = 0; j < 3; ++j)
      if(i != 1 || j != 1) voxels.push_back({i, j, 0});
  return voxel_polycube(voxels, n);
}

/// 5 x 3 x 1 voxels minus (1,1,0) and (3,1,0). Genus 2; k = 3 at the 8 outer corners,
/// k = 5 at the 16 corners of the two holes.
inline Triangle_soup double_ring(int n)
{
  std::vector<std::array<int, 3>> voxels;
  for(int i = 0; i < 5; ++i)
    for(int j = 0; j < 3; ++j)
      if(j != 1 || (i != 1 && i != 3)) voxels.push_back({i, j, 0});
  return voxel_polycube(voxels, n);
}

/// A corner staircase: the 10 voxels (i,j,k) >= 0 with i + j + k <= 2. Genus 0;
/// k = 3 at 20 vertices (19 convex, (1,1,1) the inner corner of a missing octant),
/// k = 5 at (2,1,0), (1,2,0), (2,0,1), (0,2,1), (1,0,2), (0,1,2) (ends of concave edges),
/// k = 6 at (2,1,1), (1,2,1), (1,1,2) (a voxel with three neighbours in +x, +y, +z around it).
/// For reference, the 2 x 2 x 2 box minus a corner voxel has k = 3 x 11 and k = 5 x 3.
inline Triangle_soup stairs(int n)
{
  std::vector<std::array<int, 3>> voxels;
  for(int i = 0; i < 3; ++i)
    for(int j = 0; j < 3; ++j)
      for(int k = 0; k < 3; ++k)
        if(i + j + k <= 2) voxels.push_back({i, j, k});
  return voxel_polycube(voxels, n);
}

/// Moves each vertex by a uniform random vector of [-amplitude, amplitude]^3 (deterministic).
inline void perturb(Triangle_soup& s, double amplitude, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-amplitude, amplitude);
  for(auto& p : s.points)
    for(double& x : p) x += d(rng);
}

/// p -> scale * p + translation.
inline void transform(Triangle_soup& s, double scale, std::array<double, 3> translation)
{
  for(auto& p : s.points)
    for(int i = 0; i < 3; ++i) p[i] = scale * p[i] + translation[i];
}

/// Rotation by `angle_radians` around `axis` (through the origin, need not be unit), Rodrigues.
inline void rotate(Triangle_soup& s, double angle_radians, std::array<double, 3> axis)
{
  const double len = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  if(!(len > 0)) throw std::invalid_argument("rotate: null axis");
  for(double& x : axis) x /= len;
  const double c = std::cos(angle_radians), sn = std::sin(angle_radians);
  for(auto& p : s.points) {
    const double kp = axis[0] * p[0] + axis[1] * p[1] + axis[2] * p[2];
    const std::array<double, 3> kxp = {axis[1] * p[2] - axis[2] * p[1], axis[2] * p[0] - axis[0] * p[2],
                                       axis[0] * p[1] - axis[1] * p[0]};
    for(int i = 0; i < 3; ++i) p[i] = p[i] * c + kxp[i] * sn + axis[i] * kp * (1 - c);
  }
}

/// Clears `m` and fills it with the soup (any CGAL FaceGraph with a Point_3 vertex point map,
/// e.g. Surface_mesh or Polyhedron_3).
template <class Mesh>
void soup_to_mesh(const Triangle_soup& s, Mesh& m)
{
  clear(m);
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(s.points, s.triangles, m);
}

/// Plain ASCII OFF, full double precision.
inline void write_off(const Triangle_soup& s, const std::string& path)
{
  std::ofstream out(path);
  if(!out) throw std::runtime_error("write_off: cannot open " + path);
  out << "OFF\n" << s.points.size() << ' ' << s.triangles.size() << " 0\n" << std::setprecision(17);
  for(const auto& p : s.points) out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  for(const auto& t : s.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  if(!out) throw std::runtime_error("write_off: cannot write " + path);
}

} // namespace ms_test

#endif
