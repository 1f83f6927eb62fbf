// Error against control points and time per stage of the fitting pipeline (issue 5), on real meshes:
// for each model, fits with initial domains of increasing size (no refinement: one point of the
// curve each, no retry on finer domains), then one adaptive run to the default tolerance from 2000
// faces (with the retries). The last model is open (a disk: boundary collar). Plain timed driver, JSON output.
//
// With --blended-holes, instead: one fit per model with the CLI defaults, without and with the
// blended hole patches (Manifold_spline_fitting_options::blended_holes), the holes' outcomes side by side.
//
// With --atlas polycube, instead: the polycube route (`fit --atlas polycube`: the map at the finest
// lattice of 16, 12, 8, 6, 4 whose coarsest spline fits the budget, then `fit_polycube_spline()`) at
// budgets of 3000, 6000 and 12000 control points: error against control points for that atlas
// (--corner-agreement W sets `Polycube_spline_fit_options::corner_agreement`).
//
// Run: bench_fitting [--data DIR] [--json FILE] [--models a,b,...] [--blended-holes | --atlas polycube
//      [--corner-agreement W]]
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Fit_surface_quality.h>
#include <CGAL/Manifold_splines/Manifold_spline_fitting.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/Polycube_map.h>
#include <CGAL/Manifold_splines/Polycube_spline_fitting.h>
#include <CGAL/Surface_mesh.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <iostream>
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

nlohmann::json run(const Mesh& input, const Eigen::MatrixXd& P, MS::Manifold_spline_fitting_options o)
{
  const auto t0 = std::chrono::steady_clock::now();
  nlohmann::json j;
  try {
    const auto fit = MS::fit_manifold_spline<3>(input, P, o);
    j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    j["control_points"] = fit->spline->number_of_control_points();
    j["hole_control_points"] = fit->total_control_points() - fit->spline->number_of_control_points();
    j["domain_faces"] = num_faces(fit->domain);
    j["rms_error"] = fit->rms_error;
    // both ways, as the fit command reports them (complete tessellation at its default density 4)
    const MS::Fit_surface_quality q = MS::measure_fit_surface(*fit, MS::tessellate_complete(*fit, 4), input);
    j["input_to_surface_max_error"] = fit->max_error;
    j["surface_to_input_max_error"] = q.surface_to_input_max_error;
    j["max_error"] = std::max(fit->max_error, q.surface_to_input_max_error);
    j["tolerance_met"] = std::max(fit->max_error, q.surface_to_input_max_error) <= o.tolerance;
    j["fold_triangles"] = q.fold_triangles;
    j["rounds"] = fit->history.size();
    j["domain_attempts"] = fit->domain_attempts;
    j["hole_patches"] = fit->patches.size();
    double gap = 0, angle = 0;
    for(const auto& p : fit->patches) {
      gap = std::max(gap, p->report().position_gap_max / fit->scale);
      angle = std::max(angle, p->report().normal_deviation_max_deg);
    }
    j["hole_position_gap_max"] = gap;
    const auto& last = fit->history.back();
    j["blended_holes"] = last.blended_holes;
    j["blend_failures"] = last.blend_failures;
    j["hole_fold_triangles"] = last.hole_fold_triangles;
    j["iteration_hole_normal_deviation_max_deg"] = last.hole_normal_deviation_max_deg;
    j["hole_normal_deviation_max_deg"] = angle;
    for(const auto& kv : fit->timings_s) j["timings_s"][kv.first] = kv.second;
  } catch(const std::exception& e) {
    j["failed"] = e.what();
    j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return j;
}
// The polycube route at one budget, with the lattice rule of `fit --atlas polycube` (`polycube_map_within_budget()`).
nlohmann::json run_polycube(const Mesh& input, std::size_t budget, double corner_agreement)
{
  const auto t0 = std::chrono::steady_clock::now();
  nlohmann::json j;
  MS::Polycube_spline_fit_options fo;
  fo.max_control_points = budget;
  fo.corner_agreement = corner_agreement;
  try {
    const auto [map, lattice] = MS::polycube_map_within_budget<CGAL::Polycube_map<Mesh>>(input, MS::Polycube_map_options(), fo);
    const auto t1 = std::chrono::steady_clock::now();
    const auto fit = MS::fit_polycube_spline(input, *map, fo);
    const auto& r = fit.report;
    j["lattice_resolution"] = lattice;
    j["polycube_squares"] = map->polycube_squares().size();
    j["map_seconds"] = std::chrono::duration<double>(t1 - t0).count();
    j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    j["control_points"] = r.control_points;
    j["hole_control_points"] = r.corner_coefficients;
    j["rms_error"] = r.rms_error;
    j["input_to_surface_max_error"] = r.input_to_surface_max_error;
    j["surface_to_input_max_error"] = r.surface_to_input_max_error;
    j["max_error"] = r.max_error;
    j["tolerance_met"] = r.tolerance_met;
    j["fold_triangles"] = r.fold_triangles;
    j["corner_fold_triangles"] = r.corner_fold_triangles;
    j["hole_normal_deviation_max_deg"] = r.hole_normal_deviation_max_deg;
    j["hole_position_gap_max"] = r.hole_position_gap_max;
    for(const auto& kv : r.timings_s) j["timings_s"][kv.first] = kv.second;
    return j;
  } catch(const std::exception& e) {
    j["failed"] = e.what();
  }
  j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return j;
}
} // namespace

int main(int argc, char** argv)
{
  std::string data = MS_BENCH_DATA_DIR_DEFAULT, json;
  double corner_agreement = MS::Polycube_spline_fit_options().corner_agreement;
  bool blended = false;
  bool polycube = false;
  for(int i = 1; i < argc; ++i) blended = blended || std::string(argv[i]) == "--blended-holes";
  for(int i = 1; i + 1 < argc; ++i) polycube = polycube || (std::string(argv[i]) == "--atlas" && std::string(argv[i + 1]) == "polycube");
  std::vector<std::string> models = {"closed_g0/c3d_horse.off", "closed_g1/c3d_rocker-arm.off", "closed_g2/cgal_femur.off",
                                     "closed_g3plus/cgal_refined_elephant.off", "closed_g0/c3d_igea.off",
                                     "open/igl_camelhead.off"};
  for(int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if(a == "--blended-holes") {
      --i;
      continue;
    }
    if(a == "--atlas") continue;  // its value was read above
    if(a == "--data") data = argv[i + 1];
    else if(a == "--json") json = argv[i + 1];
    else if(a == "--corner-agreement") corner_agreement = std::stod(argv[i + 1]);
    else if(a == "--models") {
      models.clear();
      std::stringstream ss(argv[i + 1]);
      for(std::string m; std::getline(ss, m, ',');) models.push_back(m);
    }
  }
  nlohmann::json out;
  out["benchmark"] = "fitting";
  for(const std::string& m : models) {
    Mesh input;
    try {
      MS::read_triangle_mesh(data + "/" + m, input);
    } catch(const std::exception& e) {
      std::cerr << m << ": skipped (" << e.what() << ")\n";
      continue;
    }
    Eigen::MatrixXd P(Eigen::Index(num_vertices(input)), 3);
    Eigen::Index r = 0;
    for(auto v : vertices(input)) P.row(r++) << input.point(v).x(), input.point(v).y(), input.point(v).z();
    nlohmann::json model;
    model["vertices"] = num_vertices(input);
    model["faces"] = num_faces(input);
    if(polycube) {
      for(std::size_t budget : {3000, 6000, 12000}) {
        nlohmann::json j = run_polycube(input, budget, corner_agreement);
        j["budget"] = budget;
        j["corner_agreement"] = corner_agreement;
        std::cerr << m << " polycube @" << budget << ": " << j.dump() << "\n";
        model["polycube"].push_back(j);
      }
      out["models"][m] = model;
      continue;
    }
    if(blended) {
      for(bool on : {false, true}) {
        MS::Manifold_spline_fitting_options o; // the CLI defaults
        o.blended_holes = on;
        nlohmann::json j = run(input, P, o);
        std::cerr << m << (on ? " blended: " : " constrained: ") << j.dump() << "\n";
        model[on ? "blended" : "constrained"] = j;
      }
      out["models"][m] = model;
      continue;
    }
    for(std::size_t faces : {1000, 1500, 2000, 2600}) {
      MS::Manifold_spline_fitting_options o;
      o.domain_faces = faces;
      o.max_refinements = 0;
      o.max_control_points = 1000000;
      o.domain_retries = 0; // one point of the curve per domain size
      nlohmann::json j = run(input, P, o);
      j["initial_domain_faces"] = faces;
      std::cerr << m << " @" << faces << ": " << j.dump() << "\n";
      model["curve"].push_back(j);
    }
    MS::Manifold_spline_fitting_options o; // defaults: adaptive to 5e-3 within 12000 control points
    o.domain_faces = 2000;
    nlohmann::json j = run(input, P, o);
    std::cerr << m << " adaptive: " << j.dump() << "\n";
    model["adaptive"] = j;
    out["models"][m] = model;
  }
  if(!json.empty()) std::ofstream(json) << out.dump(2) << "\n";
  else std::cout << out.dump(2) << "\n";
  return 0;
}
