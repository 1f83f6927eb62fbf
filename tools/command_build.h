// `manifold_splines build`: mesh -> spline domain -> 1-form and zeros -> affine atlas -> manifold
// triangular B-spline whose control points best fit the domain geometry; writes the spline file,
// a tessellation, the control net and the singular points.
#ifndef MANIFOLD_SPLINES_COMMAND_BUILD_H
#define MANIFOLD_SPLINES_COMMAND_BUILD_H

#include "Tool_support.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/IO/Manifold_spline_file.h>
#include <CGAL/Manifold_splines/IO/PLY_writer.h>
#include <CGAL/Manifold_splines/Manifold_spline_pipeline.h>
#include <CGAL/Manifold_splines/One_form_atlas.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/Tessellation.h>
#include <CGAL/Manifold_splines/Triangular_bspline_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/bounding_box.h>

#include <CLI/CLI.hpp>

namespace ms_tool {

struct Build_options
{
  std::string input;
  int degree = 3;
  std::size_t domain_faces = 1000;
  std::string layout = "shared";
  int density = 6;
  std::uint64_t seed = 1;
  std::string output;
  std::string json;
  bool overwrite = false;
};

inline int run_build(const Build_options& o)
{
  namespace MS = CGAL::Manifold_splines;
  typedef CGAL::Epick K;
  typedef CGAL::Surface_mesh<K::Point_3> Mesh;
  Run_outputs out({"build", o.output, o.json, o.overwrite, {o.input}}); // checked before any work
  nlohmann::json report, timings;
  Stage_timer timer(timings);

  Mesh input;
  const MS::Mesh_validation_report vr = MS::read_triangle_mesh(o.input, input);
  print_warnings(vr);
  timer.stage("read_validate");
  Mesh domain;
  MS::make_spline_domain(input, o.domain_faces, domain);
  // bounded memory: refuse before the spline when its tessellation would be too large
  MS::require_tessellation_size(num_faces(domain), o.density,
                                "build: --density " + std::to_string(o.density) + " with --domain-faces " +
                                  std::to_string(o.domain_faces) + " (lower one of them)");
  timer.stage("domain");
  const MS::Atlas_form<Mesh> form = MS::compute_atlas_form(domain);
  timer.stage("one_form");
  MS::One_form_atlas_options ao;
  MS::One_form_atlas_report ar;
  const auto atlas = MS::make_one_form_atlas(domain, form, form.clusters, ao, &ar);
  timer.stage("atlas");
  typedef std::decay_t<decltype(*atlas)> Atlas;
  MS::Knot_cloud_options ko;
  ko.seed = o.seed;
  const MS::Control_point_layout layout =
    o.layout == "full" ? MS::Control_point_layout::FULL : MS::Control_point_layout::SHARED_CONTROL_NET;
  CGAL::Triangular_bspline_3<Mesh, Atlas, 3> spline(domain, *atlas, o.degree, layout, ko);
  timer.stage("spline_space");
  const MS::Domain_fit_report fit = MS::fit_control_points_to_domain(spline, 4);
  timer.stage("fit_control_points");
  // chart independence: every domain face, three points, all charts containing it
  double chart_independence = 0;
  std::size_t charts_per_face = 0;
  for(auto f : faces(domain)) {
    if(atlas->is_singular(f)) continue;
    charts_per_face += atlas->charts_of_face(f).size();
    for(const std::array<double, 3>& b : {std::array<double, 3>{1.0 / 3, 1.0 / 3, 1.0 / 3}, {0.7, 0.2, 0.1}, {0.05, 0.15, 0.8}})
      chart_independence = (std::max)(chart_independence, spline.chart_independence(f, b));
  }
  timer.stage("chart_independence");
  Mesh surface;
  MS::tessellate(spline, o.density, surface);
  timer.stage("tessellate");

  const auto bbox = CGAL::bounding_box(input.points().begin(), input.points().end());
  const double diagonal = std::sqrt(CGAL::squared_distance(bbox.min(), bbox.max()));
  if(out.enabled()) {
    MS::IO::write_manifold_spline(out.file("spline.msp"), spline, form, form.clusters, ao);
    MS::IO::Attributed_mesh s;
    const auto vface = surface.property_map<Mesh::Vertex_index, int>("v:domain_face").first;
    const auto vchart = surface.property_map<Mesh::Vertex_index, int>("v:chart").first;
    const auto fface = surface.property_map<Mesh::Face_index, int>("f:domain_face").first;
    std::vector<std::int32_t> df, ch, ff;
    for(auto v : vertices(surface)) {
      const K::Point_3& p = surface.point(v);
      s.points.push_back({p.x(), p.y(), p.z()});
      df.push_back(vface[v]);
      ch.push_back(vchart[v]);
    }
    for(auto f : faces(surface)) {
      std::array<std::uint32_t, 3> t;
      int m = 0;
      for(auto v : vertices_around_face(halfedge(f, surface), surface)) t[m++] = std::uint32_t(v);
      s.faces.push_back(t);
      ff.push_back(fface[f]);
    }
    s.vertex_int_attributes = {{"domain_face", df}, {"chart", ch}};
    s.face_int_attributes = {{"domain_face", ff}};
    MS::IO::write_PLY(out.file("surface.ply"), s);
    MS::IO::write_PLY(out.file("control_net.ply"), MS::control_net(spline));
    MS::IO::Attributed_mesh z;
    std::vector<std::int32_t> mult;
    for(std::size_t i = 0; i < form.zero_positions.size(); ++i) {
      z.points.push_back(form.zero_positions[i]);
      mult.push_back(form.zero_multiplicities[i]);
    }
    z.vertex_int_attributes = {{"multiplicity", mult}};
    MS::IO::write_PLY(out.file("singular_points.ply"), z);
  }
  timer.stage("write");
  timer.finish();

  report["command"] = "build";
  report["input"] = o.input;
  report["input_vertices"] = num_vertices(input);
  report["input_faces"] = num_faces(input);
  report["warnings"] = nlohmann::json::array();
  for(const auto& w : vr.issues) report["warnings"].push_back(w.message);
  report["genus"] = form.genus;
  report["boundary_loops"] = form.boundary_loops;
  report["one_form_route"] = form.route;
  report["singular_points"] = form.zero_positions.size();
  report["singular_point_list"] = nlohmann::json::array();
  for(std::size_t i = 0; i < form.zero_positions.size(); ++i)
    report["singular_point_list"].push_back(
      {{"position", form.zero_positions[i]}, {"multiplicity", form.zero_multiplicities[i]}});
  report["singular_neighbourhoods"] = atlas->number_of_singular_neighbourhoods();
  report["degree"] = o.degree;
  report["layout"] = layout == MS::Control_point_layout::FULL ? "full" : "shared_control_net";
  report["domain_vertices"] = num_vertices(domain);
  report["domain_faces"] = num_faces(domain);
  report["domain_triangles"] = spline.number_of_triangles();
  report["control_points"] = spline.number_of_control_points();
  report["basis_functions"] = spline.number_of_basis_functions();
  report["charts"] = atlas->number_of_charts();
  report["charts_per_face_mean"] = double(charts_per_face) / double(std::max(std::size_t(1), spline.number_of_triangles()));
  report["transitions"] = ar.transitions;
  report["atlas_max_integration_residual"] = ar.max_integration_residual;
  report["atlas_max_transition_residual"] = ar.max_transition_residual;
  report["chart_independence_max"] = chart_independence;
  report["knot_resampling_rounds"] = spline.knot_resampling_rounds();
  report["fit_samples"] = fit.samples;
  report["fit_rms_error_relative"] = fit.rms_error / diagonal;
  report["fit_max_error_relative"] = fit.max_error / diagonal;
  report["fit_complete_samples"] = fit.complete_samples;
  report["fit_incomplete_basis_max_error_relative"] = fit.incomplete_max_error / diagonal;
  report["stencil_weights_per_sample"] = fit.weights_per_sample;
  report["tessellation_vertices"] = num_vertices(surface);
  report["tessellation_faces"] = num_faces(surface);
  report["timings_s"] = timings;
  if(out.enabled()) report["outputs"] = {"spline.msp", "surface.ply", "control_net.ply", "singular_points.ply"};

  // a chart-dependent spline is a bug, not a property of the input
  if(chart_independence > 1e-10)
    throw CGAL::Manifold_splines::Numerical_failure("chart independence self-check failed: " +
                                                    std::to_string(chart_independence));
  out.commit(report);
  std::cout << "build: genus " << form.genus << ", " << form.boundary_loops << " boundary loops (" << form.route
            << " form), " << form.zero_positions.size() << " singular points; domain " << spline.number_of_triangles()
            << " triangles, " << atlas->number_of_charts() << " charts; degree " << o.degree << ", "
            << spline.number_of_control_points() << " control points (" << report["layout"].get<std::string>()
            << "); fit RMS " << fit.rms_error / diagonal << " of the diagonal; chart independence " << chart_independence
            << "\n";
  if(out.enabled()) std::cout << "outputs in " << o.output << "/\n";
  return success;
}

inline void register_build_command(CLI::App& app, std::function<int()>& action)
{
  auto o = std::make_shared<Build_options>();
  CLI::App* c = app.add_subcommand("build", "Manifold triangular B-spline of a mesh of any topology: spline domain, "
                                            "1-form and zeros, affine atlas, spline fitted to the domain geometry; writes "
                                            "DIR/spline.msp, DIR/surface.ply, DIR/control_net.ply, DIR/singular_points.ply");
  c->add_option("input", o->input, "input mesh (OFF, OBJ, PLY, STL)")->required();
  c->add_option("--degree", o->degree, "spline degree")->check(integer_in(1, 5));
  c->add_option("--domain-faces", o->domain_faces,
                "faces of the spline domain (topology-preserving simplification; 0 keeps the input)")
    ->check(integer_in(0, 1000000));
  c->add_option("--layout", o->layout,
                "control points: 'shared' (the paper's control net: one per vertex, n-1 per edge, ...; default: half the "
                "unknowns of the full set with the same reproduction and smoothness) or 'full' (one per triangle and "
                "multi-index)")
    ->check(CLI::IsMember({"shared", "full"}));
  c->add_option("--density", o->density, "tessellation subdivisions per domain edge")->check(integer_in(1, 64));
  c->add_option("--seed", o->seed, "seed of the knot clouds")->check(integer_in(0, 18446744073709551615ull));
  add_output_options(c, o->output, o->json, o->overwrite);
  c->callback([o, &action] { action = [o] { return run_build(*o); }; });
}

} // namespace ms_tool

#endif
