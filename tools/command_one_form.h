// `manifold_splines one-form INPUT [--json FILE] [--output DIR]`: topology, harmonic and holomorphic
// 1-forms, the chosen form and its zeros (genus ≥ 1), or the two-pole route (genus 0, annuli).
#ifndef MANIFOLD_SPLINES_COMMAND_ONE_FORM_H
#define MANIFOLD_SPLINES_COMMAND_ONE_FORM_H

#include "Tool_support.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Holomorphic_one_form.h>
#include <CGAL/Manifold_splines/Double_cover_one_form.h>
#include <CGAL/Manifold_splines/One_form_refinement.h>
#include <CGAL/Manifold_splines/Two_pole_one_form.h>
#include <CGAL/Manifold_splines/IO/PLY_writer.h>
#include <CGAL/Manifold_splines/Manifold_spline_pipeline.h> // least_squares_conformal_map (disk route)
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Surface_mesh.h>

#include <CLI/CLI.hpp>

#include <complex>
#include <functional>
#include <memory>
#include <numeric>
#include <string>
#include <type_traits>
#include <vector>

namespace ms_tool {

struct One_form_options
{
  std::string input;
  std::string json;
  std::string output;
  bool overwrite = false;
  std::string trees = "shortest";
  std::vector<double> coefficients;
  int hole_rings = 2;
  bool allow_spurious = false;
  /// local refinement repair when spurious clusters remain: rounds (0: off), rings, keep the form
  int refine_rounds = 3;
  int refine_rings = 1;
  bool refine_reselect = false;
  /// the mollified-metric repair (`Holomorphic_one_form_options::mollification_repair`)
  bool mollify = true;
};

namespace one_form_detail {

namespace MS = CGAL::Manifold_splines;
using Mesh = CGAL::Surface_mesh<CGAL::Epick::Point_3>;

/// The mesh with per-corner texture coordinates (u, v) = (Re, Im) of the integral of `w` over a dual
/// spanning tree of the faces in `mask` (empty: all), the PLY face property `texcoord`.
struct Developed_mesh
{
  MS::IO::Attributed_mesh mesh; ///< the original vertices (same numbering), the faces of the domain
  std::size_t seam_edges = 0;   ///< edges of the cut graph across which the corner values jump
};

/// Integrates `w` over a breadth-first dual spanning tree of the faces in `mask` (empty: all), corner
/// by corner, and returns the unsplit mesh with the six corner values of every face as `texcoord`.
/// The seams are the cut graph (the edges off the dual tree) without its dangling branches, across
/// which a closed form integrates to the same values on both sides: 2g loops on a closed surface.
inline Developed_mesh developed_mesh(const MS::internal::Indexed_mesh& m, const Eigen::VectorXcd& w,
                                     const std::vector<int>& mask)
{
  auto in = [&](int f) { return f >= 0 && (mask.empty() || mask[f] != 0); };
  auto val = [&](int h) { return (h & 1) ? -w[h >> 1] : w[h >> 1]; };
  std::vector<std::complex<double>> corner(3 * std::size_t(m.nf));
  std::vector<char> seen(m.nf, 0);
  std::vector<int> uf(3 * std::size_t(m.nf));
  std::iota(uf.begin(), uf.end(), 0);
  auto find = [&](int x) { while(uf[x] != x) { uf[x] = uf[uf[x]]; x = uf[x]; } return x; };
  auto corner_of = [&](int f, int v) { for(int k = 0; k < 3; ++k) if(m.face_vertex(f, k) == v) return 3 * f + k; return -1; };
  for(int root = 0; root < m.nf; ++root)
  {
    if(!in(root) || seen[root]) continue;
    seen[root] = 1;
    corner[3 * root] = 0.;
    corner[3 * root + 1] = val(m.face_he[root][0]);
    corner[3 * root + 2] = -val(m.face_he[root][2]);
    std::vector<int> q{root};
    for(std::size_t qi = 0; qi < q.size(); ++qi)
    {
      const int f = q[qi];
      for(int k = 0; k < 3; ++k)
      {
        const int h = m.face_he[f][k], g = m.face(h ^ 1);
        if(!in(g) || seen[g]) continue;
        seen[g] = 1;
        // g shares the edge h: its corners at source(h), target(h) get the same values
        const int a = m.source(h), b = m.target(h);
        const int ca = corner_of(g, a), cb = corner_of(g, b);
        corner[ca] = corner[3 * f + k];
        corner[cb] = corner[3 * f + (k + 1) % 3];
        const int kc = 3 - (ca - 3 * g) - (cb - 3 * g);
        const int hc = m.face_he[g][(kc + 2) % 3]; // from the corner before kc into kc
        corner[3 * g + kc] = corner[3 * g + (kc + 2) % 3] + val(hc);
        uf[find(ca)] = find(3 * f + k);
        uf[find(cb)] = find(3 * f + (k + 1) % 3);
        q.push_back(g);
      }
    }
  }
  // seams: the interior edges off the dual tree, pruned of their dangling branches (a closed form
  // integrates to zero around them, so the corner values on both sides agree there)
  std::vector<char> cut(m.ne, 0);
  std::vector<int> degree(m.nv, 0);
  for(int f = 0; f < m.nf; ++f)
    if(in(f))
      for(int k = 0; k < 3; ++k)
      {
        const int h = m.face_he[f][k], g = m.face(h ^ 1);
        if(in(g)) cut[h >> 1] = 1;
      }
  // an interior edge is in the dual tree when the corners at both its ends are already joined
  for(int e = 0; e < m.ne; ++e)
  {
    if(!cut[e]) continue;
    const int f = m.face(2 * e), g = m.face(2 * e + 1);
    const int a = m.source(2 * e), b = m.target(2 * e);
    if(find(corner_of(f, a)) == find(corner_of(g, a)) && find(corner_of(f, b)) == find(corner_of(g, b))) cut[e] = 0;
  }
  for(int e = 0; e < m.ne; ++e) if(cut[e]) { ++degree[m.source(2 * e)]; ++degree[m.target(2 * e)]; }
  // seams end on the boundary of the domain (paths between boundary loops): only interior vertices are pruned
  std::vector<char> interior(m.nv, 0);
  for(int v = 0; v < m.nv; ++v)
  {
    if(m.vertex_out[v] < 0 || m.is_border_vertex(v)) continue;
    bool all = true;
    int g = m.vertex_out[v];
    do { if(!in(m.face(g))) all = false; g = m.rotate_cw(g); } while(g != m.vertex_out[v]);
    interior[v] = all;
  }
  std::vector<int> leaves;
  for(int v = 0; v < m.nv; ++v) if(degree[v] == 1 && interior[v]) leaves.push_back(v);
  while(!leaves.empty())
  {
    const int v = leaves.back();
    leaves.pop_back();
    if(degree[v] != 1) continue;
    int g = m.vertex_out[v];
    do {
      const int e = g >> 1;
      if(cut[e])
      {
        cut[e] = 0;
        --degree[v];
        const int u = m.target(g);
        if(--degree[u] == 1 && interior[u]) leaves.push_back(u);
        break;
      }
      g = m.rotate_cw(g);
    } while(g != m.vertex_out[v]);
  }
  Developed_mesh out;
  std::size_t seams = 0;
  for(int e = 0; e < m.ne; ++e) seams += cut[e] != 0;
  out.seam_edges = seams;
  // the index holds the unit box (scale-free numerics): positions and values in the input's units
  for(int v = 0; v < m.nv; ++v) out.mesh.points.push_back(m.input_point(v));
  const double unit = m.normalization.scale;
  MS::IO::Face_float_list_attribute tex;
  tex.name = "texcoord";
  tex.values_per_face = 6;
  for(int f = 0; f < m.nf; ++f)
  {
    if(!in(f)) continue;
    std::array<std::uint32_t, 3> t;
    for(int k = 0; k < 3; ++k)
    {
      t[k] = std::uint32_t(m.face_vertex(f, k));
      tex.values.push_back(unit * corner[3 * std::size_t(f) + k].real());
      tex.values.push_back(unit * corner[3 * std::size_t(f) + k].imag());
    }
    out.mesh.faces.push_back(t);
  }
  tex.double_precision = !MS::IO::fits_in_float(tex.values); // in the input's units, which may exceed float
  out.mesh.face_float_list_attributes.push_back(std::move(tex));
  return out;
}

inline nlohmann::json zeros_json(const std::vector<MS::Zero_cluster>& cl)
{
  nlohmann::json z = nlohmann::json::array();
  for(const auto& c : cl)
    z.push_back({{"position", {c.position[0], c.position[1], c.position[2]}},
                 {"multiplicity", c.multiplicity},
                 {"on_boundary", c.on_boundary},
                 {"vertices", c.vertices.size()},
                 {"faces", c.faces.size()}});
  return z;
}

/// The local refinement report as JSON (one entry per computation, round 0 on the input).
inline nlohmann::json refinement_json(const MS::Local_refinement_report& r)
{
  nlohmann::json a = nlohmann::json::array();
  for(const auto& x : r.rounds)
    a.push_back({{"vertices", x.vertices}, {"faces", x.faces}, {"spurious_clusters_found", x.spurious_found},
                 {"spurious_clusters_left_before_intrinsic_delaunay", x.spurious_left_before_intrinsic_delaunay},
                 {"spurious_clusters_left", x.spurious_left}, {"clusters", x.clusters},
                 {"intrinsic_delaunay", x.intrinsic_delaunay}, {"zero_check_passed", x.valid},
                 {"faces_marked", x.faces_marked}, {"faces_split", x.faces_split}, {"seconds", x.seconds}});
  return a;
}

inline MS::IO::Attributed_mesh zeros_mesh(const std::vector<MS::Zero_cluster>& cl)
{
  MS::IO::Attributed_mesh z;
  std::vector<std::int32_t> mult, bnd;
  for(const auto& c : cl) { z.points.push_back(c.position); mult.push_back(c.multiplicity); bnd.push_back(c.on_boundary); }
  z.vertex_int_attributes = {{"multiplicity", mult}, {"on_boundary", bnd}};
  return z;
}

// What a route found: the zeros, the developed mesh for the outputs, the summary line.
struct Route_result
{
  std::vector<CGAL::Manifold_splines::Zero_cluster> clusters;
  Developed_mesh developed;
  bool have_form = false;
  bool check_passed = true;
  std::string summary;
};

// One run of the command: the mesh, its topology and options, and the report, timings and outputs a
// route writes into; one member function per route.
struct Route_run
{
  const Mesh& tm;
  const CGAL::Homology_basis<Mesh>& hb;
  const One_form_options& o;
  long g;
  std::size_t b;
  nlohmann::json& report;
  nlohmann::json& timings;
  nlohmann::json& warnings;
  Stage_timer& timer;
  const Run_outputs& out;

  // the options of the holomorphic and double-cover forms
  MS::Holomorphic_one_form_options form_options() const
  {
    MS::Holomorphic_one_form_options ho;
    ho.homology.tree = o.trees == "bfs" ? MS::Generator_tree::BREADTH_FIRST : MS::Generator_tree::SHORTEST_PATH;
    ho.validate_input = false; // done by read_triangle_mesh
    ho.throw_on_failed_zero_check = false;
    if(!o.mollify) ho.mollification_repair.clear();
    return ho;
  }

  // the local refinement of a form in the report (null: not refined, the input mesh is kept)
  template <class Refined>
  void report_refinement(const std::unique_ptr<Refined>& refined) const
  {
    report["refinement_rounds"] = refined ? refined->report.refinement_rounds() : 0;
    report["refined_faces"] = refined ? std::size_t(refined->mesh->number_of_faces()) : std::size_t(num_faces(tm));
    report["refined_vertices"] = refined ? std::size_t(refined->mesh->number_of_vertices()) : std::size_t(num_vertices(tm));
    if(refined) report["local_refinement"] = refinement_json(refined->report);
    if(refined) report["refinement_chosen_round"] = refined->report.chosen_round;
    if(refined) timings["local_refinement"] = refined->report.seconds;
  }

  MS::Local_refinement_options refinement_options() const
  {
    MS::Local_refinement_options ro;
    ro.max_rounds = o.refine_rounds;
    ro.rings = o.refine_rings;
    ro.keep_form = !o.refine_reselect;
    return ro;
  }

  // closed, genus >= 1: the holomorphic 1-form (locally refined if its zero check fails)
  Route_result holomorphic() const
  {
    Route_result r;
    MS::Holomorphic_one_form_options ho = form_options();
    if(!o.coefficients.empty()) { ho.selection = MS::Form_selection::USER_COEFFICIENTS; ho.coefficients = o.coefficients; }
    static_assert(std::is_same<Mesh, CGAL::Locally_refined_mesh>::value, "the refined form has the type of the direct one");
    auto direct = std::make_unique<CGAL::Holomorphic_one_form<Mesh>>(tm, ho);
    std::unique_ptr<CGAL::Locally_refined_one_form<CGAL::Holomorphic_one_form<Mesh>>> refined;
    const MS::Local_refinement_options ro = refinement_options();
    if(direct->mollification() > 0)
      std::cerr << "  spurious zero clusters repaired with the mollified metric l + " << direct->mollification()
                << " mean(l) (" << direct->mollification_attempts() << " tried)\n";
    if(!direct->zeros().is_valid() && o.refine_rounds > 0)
    {
      timer.stage("holomorphic_one_form");
      std::cerr << "  " << direct->zeros().spurious_clusters_left() << " spurious zero cluster(s) left: local refinement\n";
      refined = std::make_unique<CGAL::Locally_refined_one_form<CGAL::Holomorphic_one_form<Mesh>>>(
        CGAL::refine_until_zeros_are_valid(tm, ho, ro));
      timer.stage("local_refinement");
    }
    const auto& hf = refined ? *refined->form : *direct;
    const auto& t = hf.timings();
    timings["indexing"] = t.indexing; timings["tree_cotree"] = t.homology; timings["assembly"] = t.assembly;
    timings["factorization"] = t.factorization; timings["harmonic_solves"] = t.harmonic_solves;
    timings["conjugate"] = t.conjugate; timings["selection"] = t.selection; timings["zeros"] = t.zeros;
    if(!refined) timer.stage("holomorphic_one_form");
    const auto& z = hf.zeros();
    report["route"] = "holomorphic";
    report["closedness_residual_max"] = std::max(hf.harmonic_basis().closedness_residual(), hf.conjugate_closedness_residual());
    report["coclosedness_residual_max"] = hf.harmonic_basis().coclosedness_residual();
    report["conjugate_coclosedness_residual_max"] = hf.conjugate_coclosedness_residual();
    report["period_residual_max"] = hf.harmonic_basis().period_residual();
    report["conjugation_defect"] = hf.conjugation_defect();
    nlohmann::json tau = nlohmann::json::array();
    for(long i = 0; i < g; ++i)
    {
      nlohmann::json row = nlohmann::json::array();
      for(long j = 0; j < g; ++j) row.push_back({hf.period_matrix()(i, j).real(), hf.period_matrix()(i, j).imag()});
      tau.push_back(row);
    }
    report["period_matrix"] = tau;
    report["coefficients"] = std::vector<double>(hf.coefficients().data(), hf.coefficients().data() + hf.coefficients().size());
    report["selection_energy"] = hf.selection_energy();
    report["candidates_tried"] = hf.candidates_tried();
    r.clusters = z.clusters();
    report["zero_multiplicity_total"] = z.multiplicity_total();
    report["expected_zero_total"] = 2 * g - 2;
    report["spurious_clusters_found"] = direct->spurious_clusters_found_initially();
    report["spurious_clusters_left_before_intrinsic_delaunay"] = direct->spurious_clusters_before_repair();
    report["spurious_clusters_left_before_refinement"] = direct->zeros().spurious_clusters_left();
    report["repaired_with_intrinsic_delaunay"] = hf.repaired_with_intrinsic_delaunay();
    report["mollification"] = hf.mollification();
    report["mollification_attempts"] = hf.mollification_attempts();
    {
      const auto k = hf.conformal_distortion();
      report["conformal_distortion_mean"] = k.first;
      report["conformal_distortion_max"] = k.second;
    }
    report["spurious_clusters_merged"] = z.spurious_clusters_merged();
    report["spurious_clusters_left"] = z.spurious_clusters_left();
    report_refinement(refined);
    report["flipped_faces"] = z.number_of_flipped_faces();
    report["flipped_faces_outside_zeros"] = z.flipped_faces_outside_zeros();
    report["laplacian_weights"] = hf.harmonic_basis().laplacian_weights() == MS::Laplacian_weights::COTAN ? "cotan" : "intrinsic_delaunay";
    timings["repair"] = t.repair;
    r.check_passed = z.is_valid();
    if(out.enabled()) r.developed = developed_mesh(hf.shared_index()->mesh, hf.omega_values(), {});
    r.have_form = true;
    r.summary = "holomorphic 1-form, " + std::to_string(r.clusters.size()) + " zero cluster(s), multiplicity total " +
              std::to_string(z.multiplicity_total()) + " (expected " + std::to_string(2 * g - 2) + ")";
    return r;
  }

  // genus 0, closed or an annulus: the two-pole form
  Route_result two_pole() const
  {
    Route_result r;
    MS::Two_pole_options to;
    to.validate_input = false;
    to.throw_on_failed_zero_check = false;
    to.hole_rings = o.hole_rings;
    CGAL::Two_pole_one_form<Mesh> tp(tm, to);
    const auto& t = tp.timings();
    timings["indexing"] = t.indexing; timings["tree_cotree"] = t.homology; timings["assembly"] = t.assembly;
    timings["factorization"] = t.factorization; timings["harmonic_solves"] = t.harmonic_solves;
    timings["conjugate"] = t.conjugate; timings["zeros"] = t.zeros;
    timer.stage("two_pole_one_form");
    const auto& z = tp.zeros();
    report["route"] = b == 0 ? "two_pole" : "annulus";
    report["removed_faces"] = tp.removed_faces().size();
    report["closedness_residual_max"] = tp.closedness_residual();
    report["coclosedness_residual_max"] = std::max(tp.coclosedness_residual(), tp.neumann_coclosedness_residual());
    report["period_matrix"] = nlohmann::json::array();
    report["annulus_period"] = tp.period();
    r.clusters = z.clusters();
    report["zero_multiplicity_total"] = z.multiplicity_total();
    report["expected_zero_total"] = 0;
    report["spurious_clusters_found"] = z.spurious_clusters_found();
    report["spurious_clusters_merged"] = z.spurious_clusters_merged();
    report["spurious_clusters_left"] = int(r.clusters.size());
    report["flipped_faces"] = z.number_of_flipped_faces();
    report["flipped_faces_outside_zeros"] = z.flipped_faces_outside_zeros();
    r.check_passed = tp.is_zero_free();
    if(b == 0) warnings.push_back("genus 0: no holomorphic 1-form exists; two-pole route (two holes of " +
                                  std::to_string(tp.removed_faces().size()) + " faces in all, to be filled later)");
    if(out.enabled()) r.developed = developed_mesh(tp.shared_index()->mesh, tp.omega_values(), tp.face_mask());
    r.have_form = true;
    r.summary = std::string(b == 0 ? "two-pole" : "annulus") + " form du + i*du, " +
              (r.check_passed ? "no zeros" : "NOT zero-free (" + std::to_string(z.number_of_flipped_faces()) + " flipped faces)");
    return r;
  }

  // with boundary (not a disk): the form of the double cover
  Route_result double_cover() const
  {
    Route_result r;
    MS::Holomorphic_one_form_options ho = form_options();
    auto direct = std::make_unique<CGAL::Double_cover_one_form<Mesh>>(tm, ho);
    std::unique_ptr<CGAL::Locally_refined_one_form<CGAL::Double_cover_one_form<Mesh>>> refined;
    const MS::Local_refinement_options ro = refinement_options();
    if(!direct->cover_form().zeros().is_valid() && o.refine_rounds > 0)
    {
      timer.stage("double_cover_one_form");
      std::cerr << "  " << direct->cover_form().zeros().spurious_clusters_left()
                << " spurious zero cluster(s) left on the double cover: local refinement\n";
      refined = std::make_unique<CGAL::Locally_refined_one_form<CGAL::Double_cover_one_form<Mesh>>>(
        CGAL::refine_double_cover_until_zeros_are_valid(tm, ho, ro));
      timer.stage("local_refinement");
    }
    const auto& dc = refined ? *refined->form : *direct;
    const auto& hf = dc.cover_form();
    const auto& t = hf.timings();
    timings["indexing"] = t.indexing; timings["tree_cotree"] = t.homology; timings["assembly"] = t.assembly;
    timings["factorization"] = t.factorization; timings["harmonic_solves"] = t.harmonic_solves;
    timings["conjugate"] = t.conjugate; timings["selection"] = t.selection; timings["zeros"] = t.zeros; timings["repair"] = t.repair;
    if(!refined) timer.stage("double_cover_one_form");
    const auto& z = hf.zeros();
    report["route"] = "double_cover";
    report["cover_genus"] = dc.cover_genus();
    report["closedness_residual_max"] = std::max({hf.harmonic_basis().closedness_residual(), hf.conjugate_closedness_residual(),
                                                  dc.form().closedness_residual()});
    report["coclosedness_residual_max"] = hf.harmonic_basis().coclosedness_residual();
    report["conjugation_defect"] = hf.conjugation_defect();
    report["period_matrix"] = nlohmann::json::array(); // of M: not defined for surfaces with boundary
    r.clusters = dc.zeros();
    report["zero_multiplicity_total"] = 0.5 * double(dc.twice_zero_multiplicity_total());
    report["expected_zero_total"] = 2 * g - 2 + long(b);
    report["spurious_clusters_found"] = direct->cover_form().spurious_clusters_found_initially();
    report["spurious_clusters_left_before_intrinsic_delaunay"] = direct->cover_form().spurious_clusters_before_repair();
    report["spurious_clusters_left_before_refinement"] = direct->cover_form().zeros().spurious_clusters_left();
    report["spurious_clusters_left"] = z.spurious_clusters_left();
    report["repaired_with_intrinsic_delaunay"] = hf.repaired_with_intrinsic_delaunay();
    report["mollification"] = hf.mollification();
    report["mollification_attempts"] = hf.mollification_attempts();
    report_refinement(refined);
    report["flipped_faces_outside_zeros"] = z.flipped_faces_outside_zeros();
    report["zero_multiplicity_note"] = "multiplicities are orders on the double cover; boundary zeros count 1/2 on the surface";
    r.check_passed = z.is_valid();
    if(out.enabled()) r.developed = developed_mesh(dc.shared_index()->mesh, dc.omega_values(), {});
    r.have_form = true;
    r.summary = "double-cover form (cover genus " + std::to_string(dc.cover_genus()) + "), " + std::to_string(r.clusters.size()) +
              " zero cluster(s) on the surface, total " + std::to_string(0.5 * double(dc.twice_zero_multiplicity_total())) +
              " (expected " + std::to_string(2 * g - 2 + long(b)) + ")";
    return r;
  }

  // a disk needs no form: one planar chart
  Route_result disk() const
  {
    Route_result r;
    // a disk needs no form: one planar chart
    CGAL::Discrete_exterior_calculus<Mesh> dec(hb.shared_index());
    CGAL::Harmonic_one_form_basis<Mesh> hf(hb, dec);
    timer.stage("harmonic_basis");
    report["route"] = "disk";
    report["closedness_residual_max"] = 0.;
    report["coclosedness_residual_max"] = 0.;
    report["period_matrix"] = nlohmann::json::array();
    report["zero_multiplicity_total"] = 0;
    report["expected_zero_total"] = 0;
    report["spurious_clusters_found"] = 0;
    report["spurious_clusters_left"] = 0;
    report["flipped_faces_outside_zeros"] = 0;
    warnings.push_back("topological disk: no holomorphic 1-form is needed, one planar chart covers it; "
                       "one_form.ply holds that chart (the least-squares conformal map), the exact form dz");
    r.summary = "disk: no form needed (one chart, the least-squares conformal map)";
    if(out.enabled()) {
      // the chart's differential dz is the (exact) holomorphic form of a disk: outputs as for the others
      const auto z = MS::internal::least_squares_conformal_map(tm);
      const auto& index = *hb.shared_index();
      std::vector<std::complex<double>> zi(std::size_t(index.mesh.nv));
      for(auto v : vertices(tm)) zi[std::size_t(index.index(v))] = z.at(v);
      Eigen::VectorXcd w(index.mesh.ne);
      for(int e = 0; e < index.mesh.ne; ++e) w[e] = zi[index.mesh.target(2 * e)] - zi[index.mesh.source(2 * e)];
      r.developed = developed_mesh(index.mesh, w, {});
      r.have_form = true;
    }
    return r;
  }
};

} // namespace one_form_detail

inline int run_one_form(const One_form_options& o)
{
  namespace MS = CGAL::Manifold_splines;
  using namespace one_form_detail;
  nlohmann::json report, timings, warnings = nlohmann::json::array();
  Run_outputs out({"one-form", o.output, o.json, o.overwrite, {o.input}}); // checked before any work
  Stage_timer timer(timings);
  std::cerr << "one-form: reading " << o.input << "\n";
  Mesh tm;
  MS::Mesh_reading_options ro;
  const MS::Mesh_validation_report vr = MS::read_triangle_mesh(o.input, tm, ro); // throws Invalid_mesh (exit 1)
  print_warnings(vr);
  for(const auto& i : vr.issues) warnings.push_back(i.message);
  for(const auto& r : vr.repairs) warnings.push_back("repair: " + r);
  timer.stage("read_validate");

  CGAL::Homology_basis<Mesh> hb(tm);
  timer.stage("homology");
  long g = hb.genus();
  const std::size_t b = hb.number_of_boundary_loops();
  report["command"] = "one-form";
  report["input"] = o.input;
  report["vertices"] = num_vertices(tm);
  report["faces"] = num_faces(tm);
  report["components"] = hb.number_of_components();
  report["genus"] = g;
  report["boundary_loops"] = b;
  report["euler_characteristic"] = hb.euler_characteristic();
  report["homology_generators"] = hb.number_of_generators();
  std::cerr << "  " << num_vertices(tm) << " vertices, " << num_faces(tm) << " faces, genus " << g << ", " << b
            << " boundary loop(s), " << hb.number_of_generators() << " generators\n";
  if(hb.number_of_components() != 1)
    throw MS::Invalid_input("the mesh has " + std::to_string(hb.number_of_components()) +
                            " components; the one-form command processes one connected surface");

  const Route_run run{tm, hb, o, g, b, report, timings, warnings, timer, out};
  const Route_result r = (b == 0 && g >= 1)                 ? run.holomorphic()
                         : (g == 0 && (b == 0 || b == 2))    ? run.two_pole()
                         : (b > 0 && !(g == 0 && b == 1))    ? run.double_cover()
                                                             : run.disk();
  const bool check_passed = r.check_passed, have_form = r.have_form;
  const std::vector<MS::Zero_cluster>& clusters = r.clusters;
  const Developed_mesh& developed = r.developed;
  const std::string& summary = r.summary;
  report["zeros"] = zeros_json(clusters);
  report["zero_check_passed"] = check_passed;
  report["warnings"] = warnings;
  if(out.enabled() && have_form && check_passed)
  {
    MS::IO::write_PLY(out.file("one_form.ply"), developed.mesh);
    report["one_form_ply_seam_edges"] = developed.seam_edges;
    MS::IO::write_PLY(out.file("zeros.ply"), zeros_mesh(clusters));
    timer.stage("write");
  }
  timer.finish();
  report["timings_s"] = timings;
  if(out.enabled() && have_form && check_passed) report["outputs"] = {"one_form.ply", "zeros.ply"};
  if(!check_passed && !o.allow_spurious)
  {
    out.commit_report_only(report);
    throw MS::Numerical_failure("zero check failed: " + std::to_string(report.value("spurious_clusters_left", 0)) +
                                " spurious cluster(s) remain after repair (the developing map is not locally injective "
                                "there); the JSON report was written, no output folder");
  }
  out.commit(report);
  std::cout << "one-form: " << o.input << ": genus " << g << ", " << b << " boundary loop(s): " << summary << "\n";
  if(out.enabled() && have_form) std::cout << "outputs in " << o.output << "/\n";
  return success;
}

/// Registers `one-form` on `app`; the parsed command is stored in `action`.
inline void register_one_form_command(CLI::App& app, std::function<int()>& action)
{
  auto o = std::make_shared<One_form_options>();
  CLI::App* c = app.add_subcommand(
    "one-form", "Homology, harmonic and holomorphic 1-forms, the chosen form and its zeros (genus >= 1), or the "
                "two-pole route (genus 0); writes DIR/one_form.ply (the mesh with per-corner texture "
                "coordinates integrated over a cut graph, PLY face property texcoord) and DIR/zeros.ply");
  c->add_option("input", o->input, "input mesh (OFF, OBJ, PLY, STL)")->required();
  add_output_options(c, o->output, o->json, o->overwrite);
  c->add_option("--trees", o->trees, "spanning trees of the generators: shortest (default) or bfs")
    ->check(CLI::IsMember({"shortest", "bfs"}));
  c->add_option("--coefficients", o->coefficients, "2g real coefficients of the form in the basis phi_k (instead of the energy minimum)")
    ->check(finite_in(-1e12, 1e12));
  c->add_option("--hole-rings", o->hole_rings, "genus 0: vertex rings removed around each pole")->check(integer_in(1, 50));
  c->add_flag("--allow-spurious", o->allow_spurious, "exit 0 even when spurious zero clusters remain (report only)");
  c->add_option("--refine-rounds", o->refine_rounds,
                "local refinement repair when spurious zero clusters remain after the other repairs: at most this "
                "many rounds of 1->4 splits around them (0: off); the outputs are then on the refined mesh")
    ->check(integer_in(0, 8));
  c->add_option("--refine-rings", o->refine_rings, "local refinement: further vertex rings split around each spurious cluster")
    ->check(integer_in(0, 10));
  c->add_flag("!--no-mollification", o->mollify,
              "turn off the repair by a mollified metric (edge lengths + delta mean length, delta 0.05..1) when "
              "spurious zero clusters remain after intrinsic Delaunay weights");
  c->add_flag("--refine-reselect", o->refine_reselect,
              "local refinement: choose the form again by energy on the refined mesh (default: keep the input's form)");
  c->callback([o, &action] { action = [o] { return run_one_form(*o); }; });
}

} // namespace ms_tool

#endif
