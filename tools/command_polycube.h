// `manifold_splines polycube INPUT [--polycube P.off --landmarks FILE] [--labels FILE] [--compactness W] [--rotated-frames N]
// [--lattice N] [--output DIR] [--json FILE]`: the polycube map of a closed mesh (automatic, from given
// labels, or through a given genus-0 polycube), with its bijectivity checks.
#ifndef MANIFOLD_SPLINES_COMMAND_POLYCUBE_H
#define MANIFOLD_SPLINES_COMMAND_POLYCUBE_H

#include "Svg_preview.h"
#include "Tool_support.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/IO/PLY_writer.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/Polycube_map.h>
#include <CGAL/Manifold_splines/Polycube_torus_route.h>
#include <CGAL/Manifold_splines/internal/Strict_off_reader.h>
#include <CGAL/Manifold_splines/internal/Text_tokens.h>
#include <CGAL/Surface_mesh.h>

#include <CLI/CLI.hpp>

#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace ms_tool {

struct Polycube_options
{
  std::string input;
  std::string json;
  std::string output;
  bool overwrite = false;
  std::string labels;
  std::string polycube;
  std::string landmarks;
  double compactness = 1.0;
  int rotated_frames = CGAL::Manifold_splines::Polycube_map_options().rotated_frames;
  int lattice = 16;
  bool no_fallback = false;
};

namespace polycube_detail {

namespace MS = CGAL::Manifold_splines;
using Mesh = CGAL::Surface_mesh<CGAL::Epick::Point_3>;
using Map = CGAL::Polycube_map<Mesh>;

/// P as an OFF file of unit quads (lattice coordinates, welded at lattice points).
inline void write_polycube_off(const std::string& path, const Map& pm)
{
  std::map<std::array<long long, 3>, int> id;
  std::vector<std::array<long long, 3>> points;
  std::vector<std::array<int, 4>> quads;
  for(const auto& s : pm.polycube_squares()) {
    std::array<int, 4> q;
    for(int k = 0; k < 4; ++k) {
      const auto it = id.emplace(s[k], int(points.size()));
      if(it.second) points.push_back(s[k]);
      q[k] = it.first->second;
    }
    quads.push_back(q);
  }
  std::ofstream out(path);
  out << "OFF\n" << points.size() << ' ' << quads.size() << " 0\n";
  for(const auto& p : points) out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  for(const auto& q : quads) out << "4 " << q[0] << ' ' << q[1] << ' ' << q[2] << ' ' << q[3] << '\n';
  if(!out) throw MS::Invalid_input("cannot write '" + path + "'");
}

/// M's connectivity at its positions on P, with each vertex's original position and each face's
/// polycube face and label.
inline MS::IO::Attributed_mesh polycube_map_mesh(const Mesh& tm, const Map& pm)
{
  MS::IO::Attributed_mesh a;
  std::vector<double> ox, oy, oz;
  for(auto v : vertices(tm)) {
    a.points.push_back(pm.image(v));
    const auto& p = tm.point(v);
    ox.push_back(p.x());
    oy.push_back(p.y());
    oz.push_back(p.z());
  }
  std::vector<std::int32_t> chart, label;
  for(auto f : faces(tm)) {
    std::array<std::uint32_t, 3> t;
    int k = 0;
    for(auto v : vertices_around_face(halfedge(f, tm), tm)) t[k++] = std::uint32_t(v.idx());
    a.faces.push_back(t);
    chart.push_back(pm.polycube_face(f));
    label.push_back(pm.label(f));
  }
  a.vertex_attributes = {{"original_x", ox}, {"original_y", oy}, {"original_z", oz}};
  a.face_int_attributes = {{"polycube_face", chart}, {"label", label}};
  return a;
}

/// The corners of P as points with their lattice position and k.
inline MS::IO::Attributed_mesh corners_mesh(const Mesh& tm, const Map& pm)
{
  MS::IO::Attributed_mesh a;
  std::vector<std::int32_t> k, vertex;
  std::vector<double> ux, uy, uz;
  for(const auto& c : pm.corners()) {
    const auto& p = tm.point(c.vertex);
    a.points.push_back({p.x(), p.y(), p.z()});
    ux.push_back(c.point[0]);
    uy.push_back(c.point[1]);
    uz.push_back(c.point[2]);
    k.push_back(c.k);
    vertex.push_back(std::int32_t(c.vertex.idx()));
  }
  a.vertex_attributes = {{"lattice_x", ux}, {"lattice_y", uy}, {"lattice_z", uz}};
  a.vertex_int_attributes = {{"k", k}, {"vertex", vertex}};
  return a;
}

inline std::array<double, 3> label_colour(int l)
{
  static const std::array<double, 3> c[6] = {{0.95, 0.35, 0.3}, {0.65, 0.2, 0.2},  {0.4, 0.85, 0.35},
                                             {0.2, 0.55, 0.2},  {0.4, 0.5, 0.95}, {0.25, 0.3, 0.65}};
  return c[l];
}

/// M coloured by its labels beside P coloured by its faces' normals.
inline void write_preview(const std::string& path, const Mesh& tm, const Map& pm)
{
  Svg_surface a, b;
  for(auto v : vertices(tm)) a.points.push_back({tm.point(v).x(), tm.point(v).y(), tm.point(v).z()});
  for(auto f : faces(tm)) {
    std::vector<int> p;
    for(auto v : vertices_around_face(halfedge(f, tm), tm)) p.push_back(int(v.idx()));
    a.polygons.push_back(p);
    a.colours.push_back(label_colour(pm.label(f)));
  }
  for(const auto& s : pm.polycube_squares()) {
    std::vector<int> p;
    for(const auto& q : s) {
      p.push_back(int(b.points.size()));
      b.points.push_back({double(q[0]), double(q[1]), double(q[2])});
    }
    const int axis = (s[0][0] == s[2][0]) ? 0 : ((s[0][1] == s[2][1]) ? 1 : 2);
    const auto& P = b.points;
    const int n = int(P.size());
    const double u[3] = {P[n - 3][0] - P[n - 4][0], P[n - 3][1] - P[n - 4][1], P[n - 3][2] - P[n - 4][2]};
    const double w[3] = {P[n - 1][0] - P[n - 4][0], P[n - 1][1] - P[n - 4][1], P[n - 1][2] - P[n - 4][2]};
    const double nz = u[(axis + 1) % 3] * w[(axis + 2) % 3] - u[(axis + 2) % 3] * w[(axis + 1) % 3];
    b.polygons.push_back(p);
    b.colours.push_back(label_colour(2 * axis + (nz > 0 ? 0 : 1)));
  }
  a.title = "M: " + std::to_string(num_faces(tm)) + " triangles, labels";
  b.title = "P: " + std::to_string(pm.report().polycube_faces) + " faces, " +
            std::to_string(pm.report().polycube_squares) + " unit squares";
  write_svg_side_by_side(path, a, b);
}

/// A given polycube P from an OFF file (triangles or quads in axis planes).
inline void read_given_polycube(const std::string& path, MS::Polycube_map_options& po)
{
  const MS::internal::Off_read_result r = MS::internal::read_off_strict(path);
  if(!r.ok)
    throw MS::Invalid_input("polycube P '" + path + "'" + (r.line ? ", line " + std::to_string(r.line) : "") + ": " +
                            r.error);
  po.polycube_points = r.points;
  po.polycube_faces = r.polygons;
}

/// Landmarks: one pair "vertex-of-M vertex-of-P" (0-based, file order) per line; '#' starts a comment.
inline std::vector<std::pair<std::size_t, std::size_t>> read_landmarks(const std::string& path)
{
  std::ifstream in(path);
  if(!in) throw MS::Invalid_input("cannot read the landmark file '" + path + "'");
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  std::string line;
  std::vector<std::string> t;
  for(std::size_t n = 1; std::getline(in, line); ++n) {
    MS::internal::split_tokens(line, t, '#');
    if(t.empty()) continue;
    std::size_t a = 0, b = 0;
    if(t.size() != 2 || !MS::internal::parse_digits(t[0], a) || !MS::internal::parse_digits(t[1], b))
      throw MS::Invalid_input("landmark file '" + path + "', line " + std::to_string(n) +
                              ": expected two vertex indices (M then P)");
    pairs.emplace_back(a, b);
    if(pairs.size() > 100000) throw MS::Invalid_input("landmark file '" + path + "': more than 100000 landmarks");
  }
  return pairs;
}

inline nlohmann::json report_json(const MS::Polycube_map_report& r)
{
  nlohmann::json j;
  j["genus"] = r.genus;
  j["route"] = r.route;
  if(!r.automatic_route_failure.empty()) j["automatic_route_failure"] = r.automatic_route_failure;
  j["polycube_faces"] = r.polycube_faces;
  j["polycube_edges"] = r.polycube_edges;
  j["polycube_squares"] = r.polycube_squares;
  nlohmann::json corners = nlohmann::json::object();
  for(const auto& [k, n] : r.corners) corners[std::to_string(k)] = n;
  j["corners"] = corners;
  j["flipped_triangles"] = r.flipped_triangles;
  j["max_chart_area_error"] = r.max_chart_area_error;
  j["gauss_bonnet_defect"] = r.gauss_bonnet_defect;
  j["polycube_embedded"] = r.polycube_embedded;
  j["angle_distortion_mean"] = r.angle_distortion_mean;
  j["angle_distortion_max"] = r.angle_distortion_max;
  j["area_distortion_mean"] = r.area_distortion_mean;
  j["area_distortion_max"] = r.area_distortion_max;
  j["labeling_repair_rounds"] = r.labeling_repair_rounds;
  j["labeling_escalations"] = r.labeling_escalations;
  j["labeling_compactness"] = r.labeling_compactness;
  j["labeling_attempts"] = r.labeling_attempts;
  j["labeling_frame"] = r.labeling_frame;
  j["axes"] = r.axes;
  j["labeling_energy"] = r.labeling_energy;
  j["untangled_charts"] = r.untangled_charts;
  j["sphere_flipped_faces"] = r.sphere_flipped_faces;
  j["bijective"] = r.bijective();
  j["failures"] = r.failures;
  return j;
}

} // namespace polycube_detail

inline int run_polycube(const Polycube_options& o)
{
  namespace MS = CGAL::Manifold_splines;
  using namespace polycube_detail;
  nlohmann::json report, timings;
  std::vector<std::string> inputs{o.input};
  if(!o.labels.empty()) inputs.push_back(o.labels);
  if(!o.polycube.empty()) inputs.push_back(o.polycube);
  if(!o.landmarks.empty()) inputs.push_back(o.landmarks);
  Run_outputs out({"polycube", o.output, o.json, o.overwrite, inputs}); // checked before any work
  Stage_timer timer(timings);
  std::cerr << "polycube: reading " << o.input << "\n";
  Mesh tm;
  const MS::Mesh_validation_report vr = MS::read_triangle_mesh(o.input, tm, MS::Mesh_reading_options());
  print_warnings(vr);
  nlohmann::json warnings = nlohmann::json::array();
  for(const auto& i : vr.issues) warnings.push_back(i.message);
  for(const auto& r : vr.repairs) warnings.push_back("repair: " + r);
  timer.stage("read_validate");
  MS::Polycube_map_options po;
  po.validate_input = false;  // done by read_triangle_mesh
  po.labeling.compactness = o.compactness;
  po.rotated_frames = o.rotated_frames;
  po.lattice_resolution = o.lattice;
  po.bounding_box_fallback = !o.no_fallback;
  if(!o.labels.empty()) po.labels = MS::read_polycube_labels(o.labels, num_faces(tm));
  if(!o.polycube.empty()) {
    read_given_polycube(o.polycube, po);
    po.landmarks = read_landmarks(o.landmarks);
    const MS::internal::Triangulated_polycube p =
      MS::internal::triangulate_given_polycube(po.polycube_points, po.polycube_faces);
    if(p.mesh.nv - p.mesh.ne + p.mesh.nf == 0) MS::prepare_polycube_torus_route(tm, po);  // genus 1
  }
  Map pm(tm, po);
  for(const auto& [stage, s] : pm.report().timings_s)
    if(stage != "total") timings["polycube_" + stage] = s;
  timer.stage("polycube_map");
  report = report_json(pm.report());
  report["command"] = "polycube";
  report["input"] = o.input;
  report["vertices"] = num_vertices(tm);
  report["faces"] = num_faces(tm);
  report["warnings"] = warnings;
  if(out.enabled()) {
    write_polycube_off(out.file("polycube.off"), pm);
    MS::IO::write_PLY(out.file("polycube_map.ply"), polycube_map_mesh(tm, pm));
    MS::write_polycube_labels(out.file("labels.txt"), pm.labels());
    MS::IO::write_PLY(out.file("corners.ply"), corners_mesh(tm, pm));
    write_preview(out.file("preview.svg"), tm, pm);
    report["outputs"] = {"polycube.off", "polycube_map.ply", "labels.txt", "corners.ply", "preview.svg"};
    timer.stage("write");
  }
  timer.finish();
  report["timings_s"] = timings;
  out.commit(report);
  const auto& r = pm.report();
  std::cout << "polycube: " << o.input << ": genus " << r.genus << ", " << r.polycube_faces << " faces, "
            << r.polycube_edges << " edges, " << r.corners.size() << " corner kinds, " << r.polycube_squares
            << " unit squares, 0 flipped triangles, mean angle distortion " << r.angle_distortion_mean << "\n";
  if(out.enabled()) std::cout << "outputs in " << o.output << "/\n";
  return success;
}

/// Registers `polycube` on `app`; the parsed command is stored in `action`.
inline void register_polycube_command(CLI::App& app, std::function<int()>& action)
{
  auto o = std::make_shared<Polycube_options>();
  CLI::App* c = app.add_subcommand(
    "polycube", "Polycube map of a closed mesh (any genus): per-face axis labels, deformation onto a polycube P "
                "with fixed connectivity, and the checks that prove it bijective; writes DIR/polycube.off (P as "
                "unit quads), DIR/polycube_map.ply (M at its positions on P, original positions and charts), "
                "DIR/labels.txt, DIR/corners.ply and DIR/preview.svg (M beside P)");
  c->add_option("input", o->input, "input mesh (OFF, OBJ, PLY, STL), closed")->required();
  add_output_options(c, o->output, o->json, o->overwrite);
  CLI::Option* labels = c->add_option("--labels", o->labels,
                "label file instead of the automatic labeling: one integer per face, 0..5 = +X -X +Y -Y +Z -Z");
  CLI::Option* given = c->add_option("--polycube", o->polycube,
                                     "a given polycube P (OFF; triangles or quads in axis planes) of genus 0 (M and P "
                                     "mapped conformally onto the sphere, aligned by the landmarks' Moebius map) or "
                                     "genus 1 (holomorphic 1-forms, the lattice map between their periods)");
  CLI::Option* marks = c->add_option("--landmarks", o->landmarks,
                                     "with --polycube: lines 'i j', vertex i of M (0-based, file order) goes to vertex "
                                     "j of P; at least 3 for genus 0, 1 for genus 1");
  given->needs(marks);
  given->excludes(labels);
  marks->needs(given);
  c->add_option("--compactness", o->compactness,
                "weight of short chart boundaries against normal fidelity: larger values give fewer polycube "
                "faces and corners and more distortion (default 1)")
    ->check(finite_in(0, 1e6));
  c->add_option("--rotated-frames", o->rotated_frames,
                "when the labeling fails in the input's axes (genus > 0, or --no-fallback): try up to this many "
                "rotated frames, the most axis-aligned first; P's axes are then the frame's (JSON 'axes')")
    ->check(integer_in(0, 256));
  c->add_flag("--no-fallback", o->no_fallback,
              "genus 0: exit 2 when the automatic labeling fails instead of mapping through the bounding box");
  c->add_option("--lattice", o->lattice, "at most this many lattice units across the polycube (default 16)")
    ->check(integer_in(1, 256));
  c->callback([o, &action] { action = [o] { return run_polycube(*o); }; });
}

} // namespace ms_tool

#endif
