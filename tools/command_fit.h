// `manifold_splines fit`: dense mesh (and optionally a scalar field on it) -> manifold spline fitted
// with fairness, parameter correction and adaptive refinement, plus hole patches; writes the
// spline, a watertight tessellation with per-vertex error, the control net, the singular points,
// the hole patches and a JSON report.
#ifndef MANIFOLD_SPLINES_COMMAND_FIT_H
#define MANIFOLD_SPLINES_COMMAND_FIT_H

#include "Tool_support.h"
#include "command_fit_polycube.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/IO/Manifold_spline_file.h>
#include <CGAL/Manifold_splines/IO/PLY_writer.h>
#include <CGAL/Manifold_splines/IO/Vertex_field_file.h>
#include <CGAL/Manifold_splines/Fit_surface_quality.h>
#include <CGAL/Manifold_splines/Manifold_spline_fitting.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Surface_mesh.h>

#include <CLI/CLI.hpp>

#include <fstream>
#include <set>
#include <sstream>

namespace ms_tool {

struct Fit_options
{
  std::string input;
  int degree = 3;
  double tolerance = 5e-3;
  std::size_t max_control_points = 12000;
  std::size_t domain_faces = 1000;
  double fairness = 1e-9;
  double tikhonov = 1e-10;
  double hole_fairness = -1; // < 0: chosen per hole among the library's choices
  bool hole_fairness_given = false;
  int hole_constraint_samples = 2;
  int corrections = 3;
  int max_refinements = 8;
  int density = 4;
  std::uint64_t seed = 1;
  std::string field;
  std::string atlas = "conformal";
  Fit_polycube_options polycube;
  std::string output;
  std::string json;
  bool overwrite = false;
};

/// what a fit reads and writes
inline Output_request fit_outputs(const Fit_options& o, const char* command)
{
  Output_request r{command, o.output, o.json, o.overwrite, {}};
  if(!o.input.empty()) r.inputs.push_back(o.input);
  if(!o.field.empty()) r.inputs.push_back(o.field);
  return r;
}

/// one value per vertex: a PLY of the input with a per-vertex scalar property, or one number per line
inline Eigen::MatrixXd read_field(const std::string& file, std::size_t vertices)
{
  namespace MS = CGAL::Manifold_splines;
  std::vector<double> v;
  try {
    v = MS::IO::read_vertex_field(file, vertices);
  } catch(const MS::Invalid_input& e) {
    throw MS::Invalid_input(std::string("--field: ") + e.what());
  }
  Eigen::MatrixXd P(Eigen::Index(v.size()), 1);
  for(std::size_t i = 0; i < v.size(); ++i) P(Eigen::Index(i), 0) = v[i];
  return P;
}

/// The field given in the order of the file's vertices, reordered to the mesh's (see
/// `Mesh_validation_report::source_vertex`: unreferenced vertices dropped, repaired copies added).
inline Eigen::MatrixXd field_on_mesh(const Eigen::MatrixXd& in_file_order, const std::vector<std::size_t>& source_vertex)
{
  if(source_vertex.empty()) return in_file_order;
  Eigen::MatrixXd P(Eigen::Index(source_vertex.size()), in_file_order.cols());
  for(std::size_t i = 0; i < source_vertex.size(); ++i) P.row(Eigen::Index(i)) = in_file_order.row(Eigen::Index(source_vertex[i]));
  return P;
}

// The library's fitting options from the command line's.
inline CGAL::Manifold_splines::Manifold_spline_fitting_options fitting_options(const Fit_options& o)
{
  namespace MS = CGAL::Manifold_splines;
  MS::Manifold_spline_fitting_options fo;
  fo.degree = o.degree;
  fo.tolerance = o.tolerance;
  fo.max_control_points = o.max_control_points;
  fo.domain_faces = o.domain_faces;
  fo.fairness = o.fairness;
  fo.parameter_corrections = o.corrections;
  fo.tikhonov = o.tikhonov;
  if(o.hole_fairness_given) fo.hole_fairness_choices = {o.hole_fairness};
  fo.holes.constraint_samples_per_edge = o.hole_constraint_samples;
  fo.max_refinements = o.max_refinements;
  fo.seed = o.seed;
  fo.progress = [](const std::string& s) { std::cerr << "  " << s << "\n"; };
  return fo;
}

// The largest gap, normal angle and residuals over the hole patches, and one JSON object per patch.
struct Hole_summary
{
  double gap = 0, angle = 0, kkt = 0, constraint_residual = 0, normal_constraint = 0;
  nlohmann::json holes = nlohmann::json::array();
};

template <class Fit>
Hole_summary hole_summary(const Fit& fit)
{
  Hole_summary h;
  for(const auto& p : fit.patches) {
    const auto& r = p->report();
    h.gap = (std::max)(h.gap, r.position_gap_max / fit.scale);
    h.angle = (std::max)(h.angle, r.normal_deviation_max_deg);
    h.kkt = (std::max)(h.kkt, r.kkt_residual);
    h.constraint_residual = (std::max)(h.constraint_residual, r.constraint_residual_max / fit.scale);
    h.normal_constraint = (std::max)(h.normal_constraint, r.normal_constraint_max);
    h.holes.push_back({{"hole_faces", r.hole_faces}, {"patch_triangles", r.patch_triangles}, {"fairness", p->fairness()},
                       {"control_points", r.control_points}, {"data_points", r.data_points},
                       {"constraints", r.constraints}, {"independent_constraints", r.independent_constraints},
                       {"constraint_residual_max_relative", r.constraint_residual_max / fit.scale},
                       {"normal_constraint_max", r.normal_constraint_max}, {"kkt_residual", r.kkt_residual},
                       {"position_gap_max_relative", r.position_gap_max / fit.scale},
                       {"normal_deviation_max_deg", r.normal_deviation_max_deg},
                       {"normal_deviation_mean_deg", r.normal_deviation_mean_deg},
                       {"spline_normal_flips", r.spline_normal_flips}, {"patch_normal_flips", r.patch_normal_flips},
                       {"normal_deviation_at_constraints_max_deg", r.normal_deviation_at_constraints_max_deg},
                       {"position_gap_mean_relative", r.position_gap_mean / fit.scale},
                       {"data_rms_relative", r.data_rms / fit.scale}, {"data_max_relative", r.data_max / fit.scale}});
  }
  return h;
}

// spline.msp, surface.ply, hole_patches.ply, control_net.ply and singular_points.ply
template <int D, class Fit, class Tessellation>
void write_fit_outputs(Run_outputs& out, const Fit& fit, const Tessellation& tess, const std::vector<double>& tess_error)
{
  namespace MS = CGAL::Manifold_splines;
  typedef CGAL::Surface_mesh<CGAL::Epick::Point_3> Mesh;
  MS::One_form_atlas_options ao;
  MS::IO::write_manifold_spline(out.file("spline.msp"), *fit.spline, fit.form, fit.form.clusters, ao, fit.ghost);
  MS::IO::Attributed_mesh s;
  std::vector<std::int32_t> region;
  std::vector<double> value;
  for(Eigen::Index i = 0; i < tess.values.rows(); ++i) {
    if(D == 3) s.points.push_back({tess.values(i, 0), tess.values(i, 1), tess.values(i, 2)});
    else {
      s.points.push_back({tess.domain_points(i, 0), tess.domain_points(i, 1), tess.domain_points(i, 2)});
      value.push_back(tess.values(i, 0));
    }
    region.push_back(tess.region[std::size_t(i)]);
  }
  s.faces = tess.lattice.triangles;
  s.vertex_attributes = {{"error", tess_error}};
  if(D != 3) s.vertex_attributes.push_back({"value", value});
  s.vertex_int_attributes = {{"hole_patch", region}};
  MS::IO::write_PLY(out.file("surface.ply"), s);
  // the hole patches alone
  MS::IO::Attributed_mesh h;
  std::map<std::uint32_t, std::uint32_t> renumber;
  std::vector<std::int32_t> hid;
  for(std::size_t t = 0; t < tess.lattice.triangles.size(); ++t) {
    const auto f = typename Mesh::Face_index(
      std::uint32_t(tess.surface_faces[std::size_t(tess.lattice.triangle_domain_face[t])]));
    if(fit.hole_region(f) < 0) continue;
    std::array<std::uint32_t, 3> tri;
    for(int k = 0; k < 3; ++k) {
      const std::uint32_t v = tess.lattice.triangles[t][k];
      auto it = renumber.find(v);
      if(it == renumber.end()) {
        it = renumber.emplace(v, std::uint32_t(h.points.size())).first;
        h.points.push_back(s.points[v]);
        hid.push_back(region[v]);
      }
      tri[k] = it->second;
    }
    h.faces.push_back(tri);
  }
  h.vertex_int_attributes = {{"hole_patch", hid}};
  MS::IO::write_PLY(out.file("hole_patches.ply"), h);
  MS::IO::write_PLY(out.file("control_net.ply"), MS::control_net(*fit.spline));
  MS::IO::Attributed_mesh z;
  std::vector<std::int32_t> mult;
  for(std::size_t i = 0; i < fit.form.zero_positions.size(); ++i) {
    z.points.push_back(fit.form.zero_positions[i]);
    mult.push_back(fit.form.zero_multiplicities[i]);
  }
  z.vertex_int_attributes = {{"multiplicity", mult}};
  MS::IO::write_PLY(out.file("singular_points.ply"), z);
}

// One JSON object per round of the fit.
template <class Fit>
nlohmann::json error_history_json(const Fit& fit)
{
  nlohmann::json a = nlohmann::json::array();
  for(const auto& it : fit.history)
    a.push_back({{"domain_faces", it.domain_faces}, {"control_points", it.control_points},
                 {"hole_control_points", it.hole_control_points}, {"rms_error", it.rms_error},
                 {"max_error", it.max_error}, {"spline_max_error", it.spline_max_error},
                 {"hole_max_error", it.hole_max_error}, {"refined_faces", it.refined_faces},
                 {"face_sample_max_error", it.face_sample_max_error},
                 {"rounded_holes", it.rounded_holes}, {"notch_faces", it.notch_faces},
                 {"hole_position_gap_max", it.hole_position_gap_max},
                 {"hole_normal_deviation_max_deg", it.hole_normal_deviation_max_deg},
                 {"seconds", it.seconds}});
  return a;
}

template <int D>
int run_fit_dimension(const Fit_options& o, const CGAL::Surface_mesh<CGAL::Epick::Point_3>& input, const Eigen::MatrixXd& P,
                      const CGAL::Manifold_splines::Mesh_validation_report& vr, nlohmann::json& timings, Stage_timer& timer,
                      Run_outputs& out)
{
  namespace MS = CGAL::Manifold_splines;
  const MS::Manifold_spline_fitting_options fo = fitting_options(o);
  // bounded memory: refuse before fitting when the tessellation of the largest domain the fit may
  // reach would be too large
  MS::require_tessellation_size(MS::max_fitted_domain_faces(num_faces(input), fo), o.density,
                                "fit: --density " + std::to_string(o.density) + " with --max-control-points " +
                                  std::to_string(o.max_control_points) + " (lower one of them)");
  const auto fit = MS::fit_manifold_spline<D>(input, P, fo);
  timer.stage("fit");
  const MS::Complete_tessellation<D> tess = MS::tessellate_complete(*fit, o.density);
  timer.stage("tessellate");
  // per tessellation vertex: distance to the input surface (surfaces) or nothing (fields); both ways:
  // the fit measures the input's points against the surface, this the surface against the input (a
  // hole patch that bulges out is seen only this way)
  std::vector<double> tess_error(std::size_t(tess.values.rows()), 0.0);
  std::size_t fold_triangles = 0;
  double surface_to_input = 0;
  if constexpr(D == 3) {
    MS::Fit_surface_quality q = MS::measure_fit_surface(*fit, tess, input);
    tess_error = std::move(q.vertex_distance);
    fold_triangles = q.fold_triangles;
    surface_to_input = q.surface_to_input_max_error;
  }
  const double max_error = (std::max)(fit->max_error, surface_to_input);
  const bool tolerance_met = max_error <= o.tolerance;
  const auto topo = MS::triangle_soup_topology(std::size_t(tess.values.rows()), tess.lattice.triangles);
  timer.stage("measure_tessellation");
  const Hole_summary hs = hole_summary(*fit);
  const double gap = hs.gap, angle = hs.angle;
  if(out.enabled()) write_fit_outputs<D>(out, *fit, tess, tess_error);
  timer.stage("write");
  timer.finish();
  nlohmann::json report;
  report["command"] = "fit";
  report["input"] = o.input;
  report["field"] = o.field;
  report["input_vertices"] = num_vertices(input);
  report["input_faces"] = num_faces(input);
  report["warnings"] = nlohmann::json::array();
  for(const auto& w : vr.issues) report["warnings"].push_back(w.message);
  for(const auto& r : vr.repairs) report["warnings"].push_back("repair: " + r);
  report["genus"] = fit->form.genus;
  report["one_form_route"] = fit->form.route;
  report["degree"] = o.degree;
  report["error_scale"] = D == 3 ? "bounding_box_diagonal" : "value_range";
  report["scale"] = fit->scale;
  report["rms_error"] = fit->rms_error;
  report["max_error"] = max_error;
  report["input_to_surface_max_error"] = fit->max_error;
  if(D == 3) report["surface_to_input_max_error"] = surface_to_input;
  report["tolerance"] = o.tolerance;
  report["tolerance_met"] = tolerance_met;
  report["fairness"] = o.fairness;
  report["control_points"] = fit->spline->number_of_control_points();
  report["hole_control_points"] = fit->total_control_points() - fit->spline->number_of_control_points();
  report["max_control_points"] = o.max_control_points;
  report["domain_faces"] = num_faces(fit->domain);
  report["domain_triangles"] = fit->spline->number_of_triangles();
  report["singular_points"] = fit->form.zero_positions.size();
  report["flip_clusters_removed"] = fit->form.flip_clusters;
  report["domain_refinement_rounds_for_zeros"] = fit->domain_refinement_rounds;
  report["spurious_clusters_as_holes"] = fit->spurious_clusters_as_holes;
  report["chart_slivers_in_clusters"] = fit->chart_slivers_in_clusters;
  report["data_points"] = fit->parameters.size();
  report["face_samples_per_input_face"] = fit->face_samples_per_face;
  report["face_sample_max_error"] = fit->face_sample_max_error;
  report["form_combinations_tried"] = fit->form.combinations_tried;
  report["handle_refinement_rounds"] = fit->handle_refinement_rounds;
  report["form_coefficients"] = fit->form.coefficients;
  report["domain_attempts"] = fit->domain_attempts;
  report["hole_patches"] = fit->patches.size();
  report["holes"] = hs.holes;
  report["hole_position_gap_max"] = gap;
  report["hole_normal_deviation_max_deg"] = angle;
  report["hole_kkt_residual_max"] = hs.kkt;
  report["hole_constraint_residual_max"] = hs.constraint_residual;
  report["hole_normal_constraint_max"] = hs.normal_constraint;
  report["iterations"] = fit->history.size();
  report["error_history"] = error_history_json(*fit);
  report["tessellation_vertices"] = tess.values.rows();
  report["tessellation_faces"] = tess.lattice.triangles.size();
  report["tessellation_euler_characteristic"] = topo.first;
  report["tessellation_boundary_edges"] = topo.second;
  // watertight: no crack, so the only boundary edges are those along the surface's own boundary
  const bool watertight = topo.second == std::size_t(o.density) * tess.surface_boundary_edges;
  report["tessellation_watertight"] = watertight;
  report["tessellation_genus"] = watertight ? (2 - topo.first - long(fit->form.boundary_loops)) / 2 : -1;
  report["boundary_loops"] = fit->form.boundary_loops;
  report["collar_ghost_faces"] = fit->collar.ghost_faces;
  if(D == 3) {
    report["tessellation_distance_max"] = surface_to_input;
    report["fold_triangles"] = fold_triangles;
  }
  nlohmann::json ft;
  for(const auto& kv : fit->timings_s) ft[kv.first] = kv.second;
  timings["fit_stages"] = ft;
  report["timings_s"] = timings;
  if(out.enabled())
    report["outputs"] = {"spline.msp", "surface.ply", "control_net.ply", "singular_points.ply", "hole_patches.ply"};
  out.commit(report);
  std::cout << "fit: genus " << fit->form.genus << " (" << fit->form.route << " form), " << fit->patches.size()
            << " hole patches; " << fit->spline->number_of_control_points() << " control points (+"
            << fit->total_control_points() - fit->spline->number_of_control_points() << " in the patches), "
            << fit->history.size() << " rounds; RMS " << fit->rms_error << ", max " << max_error
            << " of the " << (D == 3 ? "diagonal" : "value range");
  if(D == 3) std::cout << " (input to surface " << fit->max_error << ", surface to input " << surface_to_input << ")";
  std::cout << " (tolerance " << o.tolerance << ": " << (tolerance_met ? "met" : "NOT met") << "); hole gap " << gap
            << ", normal deviation " << angle << " deg";
  if(D == 3) std::cout << ", " << fold_triangles << " fold triangles in the holes";
  std::cout << "\n";
  if(out.enabled()) std::cout << "outputs in " << o.output << "/\n";
  return tolerance_met ? success : tolerance_not_met;
}

/// a torus of revolution (R = 2, r = 0.8) on an n x m grid: the generated default input
inline CGAL::Surface_mesh<CGAL::Epick::Point_3> generated_torus(int n, int m)
{
  typedef CGAL::Surface_mesh<CGAL::Epick::Point_3> Mesh;
  Mesh tm;
  std::vector<Mesh::Vertex_index> v;
  for(int j = 0; j < m; ++j)
    for(int i = 0; i < n; ++i) {
      const double u = 2 * CGAL_PI * i / n, w = 2 * CGAL_PI * j / m;
      v.push_back(tm.add_vertex({(2 + 0.8 * std::cos(w)) * std::cos(u), (2 + 0.8 * std::cos(w)) * std::sin(u), 0.8 * std::sin(w)}));
    }
  auto id = [&](int i, int j) { return v[std::size_t(((j + m) % m) * n + (i + n) % n)]; };
  for(int j = 0; j < m; ++j)
    for(int i = 0; i < n; ++i) {
      tm.add_face(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      tm.add_face(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return tm;
}

inline int run_fit_mesh(const Fit_options& o, const CGAL::Surface_mesh<CGAL::Epick::Point_3>& input,
                        const CGAL::Manifold_splines::Mesh_validation_report& vr, nlohmann::json& timings, Stage_timer& timer,
                        Run_outputs& out);

inline int run_fit(const Fit_options& o)
{
  namespace MS = CGAL::Manifold_splines;
  typedef CGAL::Surface_mesh<CGAL::Epick::Point_3> Mesh;
  Run_outputs out(fit_outputs(o, "fit")); // the output paths are checked before any work
  nlohmann::json timings;
  Stage_timer timer(timings);
  Mesh input;
  const MS::Mesh_validation_report vr = MS::read_triangle_mesh(o.input, input);
  print_warnings(vr);
  return run_fit_mesh(o, input, vr, timings, timer, out);
}

inline int run_fit_mesh(const Fit_options& o, const CGAL::Surface_mesh<CGAL::Epick::Point_3>& input,
                        const CGAL::Manifold_splines::Mesh_validation_report& vr, nlohmann::json& timings, Stage_timer& timer,
                        Run_outputs& out)
{
  namespace MS = CGAL::Manifold_splines;
  typedef CGAL::Epick K;
  if(!(o.tolerance > 0)) throw MS::Invalid_input("--tolerance must be > 0");
  if(!(o.fairness >= 0)) throw MS::Invalid_input("--fairness must be >= 0");
  if(o.hole_fairness_given && !(o.hole_fairness >= 0)) throw MS::Invalid_input("--hole-fairness must be >= 0");
  if(num_faces(input) > 0) {
    const std::size_t smallest =
      MS::internal::estimated_control_points(4, 6, 4, o.degree, MS::Control_point_layout::SHARED_CONTROL_NET);
    if(o.max_control_points < smallest)
      throw MS::Invalid_input("--max-control-points " + std::to_string(o.max_control_points) + " is too small");
  }
  if(o.domain_faces > 0) {
    // the initial domain alone must fit the budget
    const std::size_t F = std::min<std::size_t>(o.domain_faces, num_faces(input));
    const std::size_t need = MS::internal::estimated_control_points(F / 2 + 2, 3 * F / 2, F, o.degree,
                                                                    MS::Control_point_layout::SHARED_CONTROL_NET);
    if(need > o.max_control_points)
      throw MS::Invalid_input("--max-control-points " + std::to_string(o.max_control_points) + " is below the about " +
                              std::to_string(need) + " control points of the initial domain of " + std::to_string(F) +
                              " faces; lower --domain-faces or raise the budget");
  }
  Eigen::MatrixXd P;
  if(o.field.empty()) {
    P.resize(Eigen::Index(num_vertices(input)), 3);
    Eigen::Index i = 0;
    for(auto v : vertices(input)) {
      const K::Point_3& p = input.point(v);
      P.row(i++) << p.x(), p.y(), p.z();
    }
  } else {
    const std::size_t file_vertices = vr.source_vertex.empty() ? num_vertices(input) : vr.number_of_source_vertices;
    P = field_on_mesh(read_field(o.field, file_vertices), vr.source_vertex);
  }
  timer.stage("read_validate");
  if(o.field.empty()) return run_fit_dimension<3>(o, input, P, vr, timings, timer, out);
  return run_fit_dimension<1>(o, input, P, vr, timings, timer, out);
}

inline void add_fit_options(CLI::App* c, Fit_options& o)
{
  c->add_option("--degree", o.degree, "spline degree (default 3)")->check(integer_in(2, 5));
  c->add_option("--tolerance", o.tolerance,
                "target max error relative to the bounding-box diagonal, both ways (input to surface and surface to "
                "input; fields: input values, relative to the value range); default 5e-3")
    ->check(finite_in(1e-12, 1));
  c->add_option("--max-control-points", o.max_control_points,
                "budget of spline control points for the refinement (default 12000)")
    ->check(integer_in(1, 2000000));
  c->add_option("--domain-faces", o.domain_faces, "faces of the initial spline domain (default 1000)")
    ->check(integer_in(0, 1000000));
  c->add_option("--fairness", o.fairness,
                "thin-plate weight lambda of (1/N) sum |F(u_i)-p_i|^2 + lambda * A * int |Hess F|^2 dA, "
                "dimensionless: independent of the model's size and sampling (default 1e-9)")
    ->check(finite_in(0, 1e6));
  c->add_option_function<double>(
    "--hole-fairness", [&o](const double& v) { o.hole_fairness = v; o.hole_fairness_given = true; },
    "thin-plate weight of the hole patches, same meaning over the unit disk of the patch (default: per hole, "
    "the one of 1e-9, 1e-8, 1e-7, 1e-6, 1e-5 whose patch meets the tolerance at its data with the smallest mean "
    "normal deviation along the hole boundary)")
    ->check(finite_in(0, 1e6));
  c->add_option("--hole-constraint-samples", o.hole_constraint_samples,
                "position and tangency constraint points per hole boundary edge (default 2)")
    ->check(integer_in(0, 16));
  c->add_option("--tikhonov", o.tikhonov,
                "pull towards the previous control points, relative to the mean diagonal of the data term B^T B "
                "(keeps control points with few data determined; default 1e-10)")
    ->check(finite_in(0, 1));
  c->add_option("--corrections", o.corrections, "parameter-correction rounds per fit (default 3)")->check(integer_in(0, 20));
  c->add_option("--max-refinements", o.max_refinements, "adaptive refinement rounds at most (default 8)")->check(integer_in(0, 50));
  c->add_option("--density", o.density, "tessellation subdivisions per domain edge (default 4)")->check(integer_in(1, 64));
  c->add_option("--seed", o.seed, "seed of the knot clouds")->check(integer_in(0, 18446744073709551615ull));
  c->add_option("--field", o.field,
                "fit this per-vertex scalar field instead of the geometry: a PLY of the input with a scalar vertex "
                "property, or one value per line in vertex order");
  add_output_options(c, o.output, o.json, o.overwrite);
}

/// `demo`: `fit` on CGAL's genus-1 example mesh knot1.off (Debian libcgal-demo), or on a generated
/// torus when that file is absent
inline int run_fit_demo(Fit_options o)
{
  namespace MS = CGAL::Manifold_splines;
  const std::string knot = std::string(MANIFOLD_SPLINES_CGAL_DATA_DIR) + "/knot1.off";
  const bool have_knot = std::ifstream(knot).good();
  if(have_knot) o.input = knot;
  Run_outputs out(fit_outputs(o, "demo"));
  nlohmann::json timings;
  Stage_timer timer(timings);
  CGAL::Surface_mesh<CGAL::Epick::Point_3> input;
  MS::Mesh_validation_report vr;
  if(have_knot) {
    vr = MS::read_triangle_mesh(knot, input);
    print_warnings(vr);
  } else {
    o.input = "generated torus 160 x 60";
    std::cerr << "demo: " << knot << " not found (install libcgal-demo); fitting a generated torus\n";
    input = generated_torus(160, 60);
  }
  timer.stage("input");
  return run_fit_mesh(o, input, vr, timings, timer, out);
}

inline void register_fit_demo_command(CLI::App& app, std::function<int()>& action)
{
  auto o = std::make_shared<Fit_options>();
  o->output = "demo_output";
  o->domain_faces = 600; // knot1.off has 3200 vertices: fewer control points than data points
  o->fairness = 1e-9;
  CLI::App* c = app.add_subcommand("demo", "The main job on a default input: `fit` on CGAL's genus-1 knot1.off "
                                           "(libcgal-demo; a generated torus without it), outputs in DIR (default "
                                           "demo_output/) as for `fit`");
  add_fit_options(c, *o);
  c->callback([o, &action] { action = [o] { return run_fit_demo(*o); }; });
}

inline void register_fit_command(CLI::App& app, std::function<int()>& action)
{
  auto o = std::make_shared<Fit_options>();
  CLI::App* c = app.add_subcommand(
    "fit", "Fit a smooth one-piece spline surface (or a scalar field) to a dense mesh of any genus, closed or with "
           "boundary (a collar of ghost faces completes the basis along the boundary): least squares with thin-plate "
           "fairness, parameter correction, adaptive refinement to a tolerance, singular holes filled by G1 cubic "
           "patches. Writes DIR/spline.msp, DIR/surface.ply (watertight, per-vertex error), "
           "DIR/control_net.ply, DIR/singular_points.ply, DIR/hole_patches.ply. Exit 2 (outputs written, "
           "\"tolerance_met\": false) when the tolerance is not reached within the budget.");
  c->add_option("input", o->input, "input mesh (OFF, OBJ, PLY, STL)")->required();
  add_fit_options(c, *o);
  c->add_option("--atlas", o->atlas,
                "conformal (default): manifold triangular B-splines over the atlas of a holomorphic 1-form; polycube: "
                "a polycube map of the closed input, then bicubic polycube splines with a cone-chart patch at every "
                "extraordinary corner (uses --tolerance, --max-control-points and the output options)")
    ->check(CLI::IsMember({"conformal", "polycube"}));
  c->add_option("--labels", o->polycube.labels,
                "--atlas polycube: per-face labels instead of the automatic labeling (one integer per face, 0..5 = "
                "+X -X +Y -Y +Z -Z)");
  c->add_option("--corners", o->polycube.corners,
                "--atlas polycube: weight of short chart boundaries against normal fidelity in the labeling (its "
                "compactness): larger values give fewer polycube faces and corners and more distortion (default 1)")
    ->check(finite_in(0, 1e6));
  c->add_option("--lattice", o->polycube.lattice,
                "--atlas polycube: lattice units across the polycube (default: the largest of 16, 12, 8, 6, 4 whose "
                "coarsest spline fits --max-control-points)")
    ->check(integer_in(1, 256));
  c->callback([o, &action] {
    action = [o] { return o->atlas == "polycube" ? run_fit_polycube(*o, o->polycube) : run_fit(*o); };
  });
}

} // namespace ms_tool

#endif
