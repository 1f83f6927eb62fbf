// `manifold_splines fit INPUT --atlas polycube [--labels FILE] [--lattice N] [--tolerance T]
// [--max-control-points N] [--output DIR] [--json FILE]`: a polycube map of the closed input, then a
// polycube spline fitted to it (`fit_polycube_spline()`); writes the spline (`.psp`), the
// tessellation with per-vertex error, the control points, the extraordinary corners, the corner patches and a JSON report.
#ifndef MANIFOLD_SPLINES_COMMAND_FIT_POLYCUBE_H
#define MANIFOLD_SPLINES_COMMAND_FIT_POLYCUBE_H

#include "Svg_preview.h"
#include "Tool_support.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/IO/PLY_writer.h>
#include <CGAL/Manifold_splines/IO/Polycube_spline_file.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/Polycube_map.h>
#include <CGAL/Manifold_splines/Polycube_spline_fitting.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace ms_tool {

struct Fit_polycube_options
{
  std::string labels;
  int lattice = 0;  // 0: the largest of 16, 12, 8, 6, 4 whose coarsest spline fits the budget
  double corners = 1.0; // the labeling's compactness: fewer polycube corners against more distortion
};

namespace fit_polycube_detail {

namespace MS = CGAL::Manifold_splines;
using Mesh = CGAL::Surface_mesh<CGAL::Epick::Point_3>;
using Map = CGAL::Polycube_map<Mesh>;

inline MS::IO::Attributed_mesh surface_mesh(const MS::Polycube_spline_tessellation& T, bool corners_only)
{
  MS::IO::Attributed_mesh a;
  std::vector<double> error;
  std::vector<std::int32_t> region;
  for(const auto& t : T.triangles)
    if(!corners_only || T.region[t[0]] >= 0 || T.region[t[1]] >= 0 || T.region[t[2]] >= 0) a.faces.push_back(t);
  // compact the points that the kept faces use
  std::vector<std::int64_t> id(T.points.size(), -1);
  for(auto& f : a.faces)
    for(auto& v : f) {
      if(id[v] < 0) {
        id[v] = std::int64_t(a.points.size());
        a.points.push_back(T.points[v]);
        error.push_back(T.error[v]);
        region.push_back(T.region[v]);
      }
      v = std::uint32_t(id[v]);
    }
  a.vertex_attributes.push_back({"error", error});
  a.vertex_int_attributes.push_back({"corner_patch", region});
  return a;
}

inline MS::IO::Attributed_mesh point_set(const std::vector<std::array<double, 3>>& p, const std::string& name,
                                         const std::vector<std::int32_t>& values)
{
  MS::IO::Attributed_mesh a;
  a.points = p;
  if(!name.empty()) a.vertex_int_attributes.push_back({name, values});
  return a;
}

// M (grey) beside the fitted surface, sampled at 2 vertices per lattice unit so that the picture
// stays small: the corner disks orange, the rest blue
inline void write_fit_preview(const std::string& path, const Mesh& tm, const MS::Polycube_spline_3& spline,
                              const std::string& title)
{
  Svg_surface a, b;
  for(auto v : vertices(tm)) a.points.push_back({tm.point(v).x(), tm.point(v).y(), tm.point(v).z()});
  for(auto f : faces(tm)) {
    std::vector<int> poly;
    for(auto v : vertices_around_face(halfedge(f, tm), tm)) poly.push_back(int(v));
    a.polygons.push_back(poly);
    a.colours.push_back({0.8, 0.8, 0.8});
  }
  a.title = "input";
  const MS::Polycube_spline_tessellation T = MS::internal::tessellate_polycube_spline(spline, 2);
  b.points = T.points;
  for(const auto& t : T.triangles) {
    b.polygons.push_back({int(t[0]), int(t[1]), int(t[2])});
    const bool corner = T.region[t[0]] >= 0 || T.region[t[1]] >= 0 || T.region[t[2]] >= 0;
    b.colours.push_back(corner ? std::array<double, 3>{1.0, 0.62, 0.2} : std::array<double, 3>{0.45, 0.65, 1.0});
  }
  b.title = title;
  write_svg_side_by_side(path, a, b);
}

} // namespace fit_polycube_detail

/// the polycube route of `fit`: `o` holds the shared fit options (input, tolerance, budget, outputs)
template <class FitOptions>
int run_fit_polycube(const FitOptions& o, const Fit_polycube_options& po_cli)
{
  namespace MS = CGAL::Manifold_splines;
  using namespace fit_polycube_detail;
  Output_request request{"fit", o.output, o.json, o.overwrite, {o.input}};
  if(!po_cli.labels.empty()) request.inputs.push_back(po_cli.labels);
  if(!o.field.empty()) throw MS::Invalid_input("fit --atlas polycube: --field is not supported on this route; use --atlas conformal");
  Run_outputs out(request);  // the output paths are checked before any work
  nlohmann::json timings, report;
  Stage_timer timer(timings);
  Mesh tm;
  const MS::Mesh_validation_report vr = MS::read_triangle_mesh(o.input, tm, MS::Mesh_reading_options());
  print_warnings(vr);
  timer.stage("read_validate");
  MS::Polycube_spline_fit_options fo;
  fo.tolerance = o.tolerance;
  fo.max_control_points = o.max_control_points;
  MS::Polycube_map_options po;
  po.validate_input = false;  // done by read_triangle_mesh
  po.labeling.compactness = po_cli.corners;
  if(!po_cli.labels.empty()) po.labels = MS::read_polycube_labels(po_cli.labels, num_faces(tm));
  // a given lattice is used as it is (a budget below its coarsest spline is then bad input)
  std::unique_ptr<Map> pm;
  int lattice = po_cli.lattice;
  if(lattice > 0) {
    po.lattice_resolution = lattice;
    pm = std::make_unique<Map>(tm, po);
  } else {
    std::tie(pm, lattice) = MS::polycube_map_within_budget<Map>(tm, po, fo);
  }
  timer.stage("polycube_map");
  const MS::Polycube_spline_fit fit = MS::fit_polycube_spline(tm, *pm, fo);
  for(const auto& [stage, s] : fit.report.timings_s) timings["fit_" + stage] = s;
  timer.stage("polycube_spline_fit");
  const auto& r = fit.report;
  report["command"] = "fit";
  report["atlas"] = "polycube";
  report["input"] = o.input;
  report["vertices"] = num_vertices(tm);
  report["faces"] = num_faces(tm);
  report["polycube_faces"] = pm->number_of_polycube_faces();
  report["polycube_squares"] = pm->polycube_squares().size();
  report["lattice_resolution"] = lattice;
  nlohmann::json corners = nlohmann::json::object();
  for(const auto& [k, n] : pm->report().corners) corners[std::to_string(k)] = n;
  report["corners"] = corners;
  report["t_junctions"] = 0;
  report["labeling_compactness"] = pm->report().labeling_compactness;
  report["knot_intervals_per_lattice_unit"] = r.subdivisions;
  report["rms_error"] = r.rms_error;
  report["max_error"] = r.max_error;
  report["input_to_surface_max_error"] = r.input_to_surface_max_error;
  report["surface_to_input_max_error"] = r.surface_to_input_max_error;
  report["tolerance"] = o.tolerance;
  report["tolerance_met"] = r.tolerance_met;
  report["control_points"] = r.control_points;
  report["spline_control_points"] = r.spline_control_points;
  report["corner_coefficients"] = r.corner_coefficients;
  report["dropped_functions"] = r.dropped_functions;
  report["fold_triangles"] = r.fold_triangles;
  report["corner_fold_triangles"] = r.corner_fold_triangles;
  report["hole_normal_deviation_max_deg"] = r.hole_normal_deviation_max_deg;
  report["hole_position_gap_max"] = r.hole_position_gap_max;
  nlohmann::json history = nlohmann::json::array();
  for(const auto& [n, e] : r.error_history) history.push_back({{"control_points", n}, {"max_error", e}});
  report["error_history"] = history;
  if(out.enabled()) {
    MS::IO::write_polycube_spline(out.file("spline.psp"), *fit.spline);
    MS::IO::write_PLY(out.file("surface.ply"), surface_mesh(fit.tessellation, false));
    MS::IO::write_PLY(out.file("hole_patches.ply"), surface_mesh(fit.tessellation, true));
    MS::IO::write_PLY(out.file("control_net.ply"), point_set(fit.spline->control_points(), "", {}));
    std::vector<std::array<double, 3>> corner_points;
    std::vector<std::int32_t> ks;
    for(const auto& cp : fit.spline->corner_patches()) {
      corner_points.push_back(cp.coefficients.front());  // G(0): the surface at the corner
      ks.push_back(cp.k);
    }
    MS::IO::write_PLY(out.file("singular_points.ply"), point_set(corner_points, "k", ks));
    char title[160];
    std::snprintf(title, sizeof title, "polycube spline: %zu control points, max error %.2g", r.control_points, r.max_error);
    write_fit_preview(out.file("preview.svg"), tm, *fit.spline, title);
    report["outputs"] = {"spline.psp", "surface.ply", "hole_patches.ply", "control_net.ply", "singular_points.ply", "preview.svg"};
    timer.stage("write");
  }
  timer.finish();
  report["timings_s"] = timings;
  out.commit(report);
  std::cout << "fit --atlas polycube: " << o.input << ": " << pm->polycube_squares().size() << " unit squares, "
            << r.corner_patches << " corners, " << r.control_points << " control points, max error " << r.max_error
            << " (input to surface " << r.input_to_surface_max_error << ", surface to input "
            << r.surface_to_input_max_error << "), rms " << r.rms_error << ", " << r.fold_triangles
            << " fold triangles, tolerance " << (r.tolerance_met ? "met" : "not met") << "\n";
  if(out.enabled()) std::cout << "outputs in " << o.output << "/\n";
  return r.tolerance_met ? success : tolerance_not_met;
}

} // namespace ms_tool

#endif
