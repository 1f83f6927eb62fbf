// The polycube map stage on real meshes: time per stage (validation, labeling, deformation, checks),
// polycube faces, edges, squares, corners by k, flipped triangles, distortion, or the reason of a
// refusal (`wall`: the time of the whole construction, also when it is refused). Single thread;
// medians over the repetitions.
//
// Run: bench_polycube [--data DIR] [--json FILE] [--repetitions N] [--meshes a,b,...]
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/Polycube_map.h>
#include <CGAL/Surface_mesh.h>

#include <nlohmann/json.hpp>

#include <algorithm>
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
  "closed_g3plus/igl_fertility.off,closed_g3plus/mra_botijo.off";

nlohmann::json run(const std::string& path, int repetitions)
{
  Mesh mesh;
  MS::read_triangle_mesh(path, mesh, MS::Mesh_reading_options());
  nlohmann::json j;
  j["faces"] = num_faces(mesh);
  std::map<std::string, std::vector<double>> times;
  for(int r = 0; r < repetitions; ++r) {
    MS::Polycube_map_options o;
    o.require_bijective = false;
    const auto start = std::chrono::steady_clock::now();
    auto wall = [&] { times["wall"].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()); };
    try {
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
      wall();
    } catch(const MS::Unsupported_configuration& e) {
      wall();  // the time until the refusal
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
    all[rel] = run(path, repetitions);
    std::cout << rel << ": " << all[rel].dump() << "\n" << std::flush;
  }
  if(!json_path.empty()) std::ofstream(json_path) << all.dump(2) << "\n";
  return 0;
}
