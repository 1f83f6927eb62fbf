// The polycube map stage on real meshes: time per stage (validation, labeling, deformation, checks),
// polycube faces, edges, squares, corners by k, flipped triangles, distortion, or the reason of a
// refusal (`wall`: the time of the whole construction, also when it is refused). Single thread;
// medians over the repetitions. Each genus-0 mesh is also mapped by the sphere route through a unit
// cube given as 6 quadrilaterals, with 4 landmarks: the vertices of M farthest out (by angle from the
// centroid) towards the cube corners (0,0,0), (1,1,0), (1,1,1), (1,0,1) (entry `<mesh> [sphere]`);
// each genus-1 mesh by the torus route through the 3x3x1 square ring (32 unit quads) with the one
// landmark (vertex 0 of M, vertex 0 of P) (entry `<mesh> [torus]`).
//
// Run: bench_polycube [--data DIR] [--json FILE] [--repetitions N] [--meshes a,b,...]
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/Polycube_map.h>
#include <CGAL/Manifold_splines/Polycube_torus_route.h>
#include <CGAL/Surface_mesh.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#ifndef MS_BENCH_DATA_DIR_DEFAULT
#define MS_BENCH_DATA_DIR_DEFAULT "../shared/data"
#endif

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
namespace MS = CGAL::Manifold_splines;

const char* const default_meshes =
  "closed_g1/cgal_pipe.off,closed_g2/cgal_joint.off,closed_g0/cgal_cactus.off,closed_g0/npm_bunny_lowres.off,"
  "closed_g0/cgal_armadillo.off,closed_g0/c3d_horse.off,closed_g0/c3d_igea.off,closed_g1/cgal_knot1.off,"
  "closed_g1/c3d_rocker-arm.off,closed_g2/cgal_eight.off,closed_g3plus/igl_3holes.off,"
  "closed_g3plus/igl_fertility.off,closed_g3plus/mra_botijo.off,closed_g0/spot.off,closed_g0/pmp_bunny_closed.off,"
  "closed_g2/cgal_double-torus.off,closed_g2/cgal_femur.off,closed_g3plus/hoppe_mechpart_recon.off,"
  "closed_g1/gc_bob_small.off";

// The unit cube as P, and landmarks from M's vertices towards four of its corners.
void give_cube(const Mesh& mesh, MS::Polycube_map_options& o)
{
  MS::make_box_polycube({0, 0, 0}, {1, 1, 1}, o.polycube_points, o.polycube_faces);
  double c[3] = {0, 0, 0};
  for(auto v : vertices(mesh))
    for(int d = 0; d < 3; ++d) c[d] += mesh.point(v)[d] / double(num_vertices(mesh));
  for(std::size_t corner : {0u, 3u, 7u, 5u}) {
    std::size_t best = 0, i = 0;
    double best_cos = -2;
    for(auto v : vertices(mesh)) {
      double dot = 0, len = 0;
      for(int d = 0; d < 3; ++d) {
        const double x = mesh.point(v)[d] - c[d];
        dot += x * (o.polycube_points[corner][d] - 0.5);
        len += x * x;
      }
      const double cos = len > 0 ? dot / std::sqrt(len) : -2;
      if(cos > best_cos) { best_cos = cos; best = i; }
      ++i;
    }
    o.landmarks.emplace_back(best, corner);
  }
}

// The boundary of the 3x3x1 voxels minus the centre one, as outward unit quads, and one landmark.
void give_square_ring(MS::Polycube_map_options& o)
{
  std::map<std::array<int, 3>, std::size_t> id;
  auto point = [&](std::array<int, 3> p) {
    const auto it = id.emplace(p, o.polycube_points.size());
    if(it.second) o.polycube_points.push_back({double(p[0]), double(p[1]), double(p[2])});
    return it.first->second;
  };
  auto voxel = [](int i, int j, int k) { return k == 0 && i >= 0 && i < 3 && j >= 0 && j < 3 && !(i == 1 && j == 1); };
  for(int i = 0; i < 3; ++i)
    for(int j = 0; j < 3; ++j) {
      if(!voxel(i, j, 0)) continue;
      for(int axis = 0; axis < 3; ++axis)
        for(int sign : {1, -1}) {
          std::array<int, 3> n{i, j, 0};
          n[axis] += sign;
          if(voxel(n[0], n[1], n[2])) continue;
          std::array<int, 3> c{i, j, 0};
          if(sign > 0) c[axis] += 1;
          const int u = (axis + 1) % 3, v = (axis + 2) % 3;
          std::vector<std::size_t> q;
          for(const auto& d : {std::array<int, 2>{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
            std::array<int, 3> p = c;
            p[u] += d[0];
            p[v] += d[1];
            q.push_back(point(p));
          }
          if(sign < 0) std::reverse(q.begin(), q.end());
          o.polycube_faces.push_back(q);
        }
    }
  o.landmarks = {{0, 0}};
}

nlohmann::json run(const std::string& path, int repetitions, bool sphere_route, bool torus_route = false)
{
  Mesh mesh;
  MS::read_triangle_mesh(path, mesh, MS::Mesh_reading_options());
  nlohmann::json j;
  j["faces"] = num_faces(mesh);
  std::map<std::string, std::vector<double>> times;
  for(int r = 0; r < repetitions; ++r) {
    MS::Polycube_map_options o;
    o.require_bijective = false;
    if(sphere_route) give_cube(mesh, o);
    if(torus_route) give_square_ring(o);
    const auto start = std::chrono::steady_clock::now();
    auto wall = [&] { times["wall"].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()); };
    try {
      if(torus_route) MS::prepare_polycube_torus_route(mesh, o);
      const CGAL::Polycube_map<Mesh> pm(mesh, o);
      const auto& R = pm.report();
      for(const auto& [stage, s] : R.timings_s) times[stage].push_back(s);
      j["genus"] = R.genus;
      j["polycube_faces"] = R.polycube_faces;
      j["polycube_edges"] = R.polycube_edges;
      j["polycube_squares"] = R.polycube_squares;
      nlohmann::json corners = nlohmann::json::object();
      for(const auto& [k, n] : R.corners) corners[std::to_string(k)] = n;
      j["corners"] = corners;
      j["flipped_triangles"] = R.flipped_triangles;
      j["bijective"] = R.bijective();
      j["angle_distortion_mean"] = R.angle_distortion_mean;
      j["area_distortion_mean"] = R.area_distortion_mean;
      j["labeling_repair_rounds"] = R.labeling_repair_rounds;
      j["labeling_compactness"] = R.labeling_compactness;
      j["labeling_attempts"] = R.labeling_attempts;
      j["labeling_frame"] = R.labeling_frame;
      j["route"] = R.route;
      if(!R.automatic_route_failure.empty()) j["automatic_route_failure"] = R.automatic_route_failure;
      j["sphere_flipped_faces"] = R.sphere_flipped_faces;
      j["failures"] = R.failures;
      wall();
    } catch(const MS::Unsupported_configuration& e) {
      wall();  // the time until the refusal
      j["refused"] = e.what();
    } catch(const MS::Numerical_failure& e) {
      wall();
      j["refused"] = e.what();
    }
  }
  nlohmann::json t = nlohmann::json::object();
  for(auto& [stage, v] : times) {
    std::sort(v.begin(), v.end());
    t[stage] = v[v.size() / 2];
  }
  j["timings_s"] = t;
  return j;
}

} // namespace

int main(int argc, char** argv)
{
  std::string data = MS_BENCH_DATA_DIR_DEFAULT, json_path, meshes = default_meshes;
  int repetitions = 3;
  for(int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if(a == "--data") data = argv[i + 1];
    else if(a == "--json") json_path = argv[i + 1];
    else if(a == "--repetitions") repetitions = std::max(1, std::atoi(argv[i + 1]));
    else if(a == "--meshes") meshes = argv[i + 1];
    else { std::cerr << "unknown option " << a << "\n"; return 1; }
  }
  nlohmann::json all;
  std::stringstream list(meshes);
  for(std::string rel; std::getline(list, rel, ',');) {
    const std::string path = data + "/" + rel;
    if(!std::ifstream(path)) { std::cerr << rel << ": not found, skipped\n"; continue; }
    all[rel] = run(path, repetitions, false);
    std::cout << rel << ": " << all[rel].dump() << "\n" << std::flush;
    if(all[rel].value("genus", -1) == 0 || rel.rfind("closed_g0/", 0) == 0) {
      const std::string key = rel + " [sphere]";
      all[key] = run(path, repetitions, true);
      std::cout << key << ": " << all[key].dump() << "\n" << std::flush;
    }
    if(all[rel].value("genus", -1) == 1 || rel.rfind("closed_g1/", 0) == 0) {
      const std::string key = rel + " [torus]";
      all[key] = run(path, repetitions, false, true);
      std::cout << key << ": " << all[key].dump() << "\n" << std::flush;
    }
  }
  if(!json_path.empty()) std::ofstream(json_path) << all.dump(2) << "\n";
  return 0;
}
