// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_MANIFOLD_SPLINE_FITTING_H
#define CGAL_MANIFOLD_SPLINES_MANIFOLD_SPLINE_FITTING_H

/// \file Manifold_spline_fitting.h
/// The whole fitting pipeline: a dense mesh of any topology (and optionally a field on it) ->
/// coarse spline domain -> 1-form atlas -> manifold spline fitted with fairness and parameter
/// correction -> hole patches -> adaptive refinement of the domain until the maximum error is within
/// the tolerance or the control-point budget is spent.
/// The options and the result (`Manifold_spline_fit`, its tessellation) are in
/// Manifold_spline_fit.h, one refinement round in internal/Manifold_spline_fitting_round.h; both
/// are included.

#include <CGAL/Manifold_splines/One_form_atlas.h>
#include <CGAL/Manifold_splines/Boundary_collar.h>
#include <CGAL/Manifold_splines/Coordinate_normalization.h>
#include <CGAL/Manifold_splines/Domain_refinement.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Blended_hole_patch.h>
#include <CGAL/Manifold_splines/Hole_filling.h>
#include <CGAL/Manifold_splines/Manifold_spline_fit.h>
#include <CGAL/Manifold_splines/Manifold_spline_pipeline.h>
#include <CGAL/Manifold_splines/One_form_refinement.h>
#include <CGAL/Manifold_splines/Spline_fitting.h>
#include <CGAL/Manifold_splines/Tessellation.h>
#include <CGAL/Manifold_splines/Triangular_bspline_3.h>
#include <CGAL/Manifold_splines/internal/Manifold_spline_fitting_round.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/bounding_box.h>

#include <chrono>
#include <complex>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

namespace internal {
// appends the interior points of the barycentric lattice of step 1/n of every face of `input` to
// `points` (the vertex positions, in `vertices(input)` order) and writes to `values` the rows of
// `P` followed by their linear interpolation at those points; returns the points per face
template <class FaceGraph, class Point>
std::size_t append_face_samples(const FaceGraph& input, const Eigen::MatrixXd& P, int n, std::vector<Point>& points,
                                Eigen::MatrixXd& values)
{
  const std::size_t per_face = std::size_t((n - 1) * (n - 2) / 2);
  auto row_of = get(CGAL::dynamic_vertex_property_t<std::size_t>(), input);
  std::size_t r = 0;
  for(auto v : vertices(input)) put(row_of, v, r++);
  values.resize(P.rows() + Eigen::Index(std::size_t(num_faces(input)) * per_face), P.cols());
  values.topRows(P.rows()) = P;
  Eigen::Index row = P.rows();
  for(auto f : faces(input)) {
    std::array<std::size_t, 3> c;
    int m = 0;
    for(auto v : CGAL::vertices_around_face(halfedge(f, input), input)) {
      if(m < 3) c[std::size_t(m)] = get(row_of, v);
      ++m;
    }
    if(m != 3) throw Invalid_input("fit_manifold_spline: a face of the input has " + std::to_string(m) + " vertices, not 3");
    for(int i = 1; i < n; ++i)
      for(int j = 1; i + j < n; ++j) {
        const double a = double(i) / n, b = double(j) / n, g = 1.0 - a - b;
        points.emplace_back(CGAL::ORIGIN + (a * (points[c[0]] - CGAL::ORIGIN) + b * (points[c[1]] - CGAL::ORIGIN) +
                                            g * (points[c[2]] - CGAL::ORIGIN)));
        values.row(row++) = a * P.row(Eigen::Index(c[0])) + b * P.row(Eigen::Index(c[1])) + g * P.row(Eigen::Index(c[2]));
      }
  }
  return per_face;
}

/// Splits the faces within one ring of every homology generator (short generators) with fewer
/// than `min_edges` edges, up to `max_rounds` times: a handle a few edges around leaves no room for
/// the disks the atlas, the spline basis and the hole patches need there.
template <class Mesh, class Say, class Affordable>
void refine_thin_handles(Mesh& domain, int min_edges, int max_rounds, int& rounds, const Say& say,
                         const Affordable& affordable)
{
  rounds = 0;
  if(min_edges <= 0) return;
  for(; rounds < max_rounds; ++rounds) {
    const Homology_basis<Mesh> hb(domain);
    std::vector<char> marked(num_faces(domain), 0);
    std::size_t thin = 0, shortest = std::numeric_limits<std::size_t>::max();
    for(std::size_t i = 0; i < hb.number_of_generators(); ++i) {
      const auto loop = hb.primal_loop(i);
      shortest = (std::min)(shortest, loop.size());
      if(loop.size() >= std::size_t(min_edges)) continue;
      ++thin;
      std::set<typename Mesh::Vertex_index> ring;
      for(auto h : loop) ring.insert(source(h, domain));
      for(int r = 0; r < 1; ++r) {
        const std::vector<typename Mesh::Vertex_index> cur(ring.begin(), ring.end());
        for(auto v : cur)
          for(auto u : vertices_around_target(halfedge(v, domain), domain)) ring.insert(u);
      }
      for(auto v : ring)
        for(auto f : faces_around_target(halfedge(v, domain), domain))
          if(f != Mesh::null_face()) marked[std::size_t(f)] = 1;
    }
    if(thin == 0) break;
    Atlas_form<Mesh> none; // geometry only: no form yet
    none.values.assign(num_halfedges(domain), std::complex<double>(0));
    Mesh refined;
    Atlas_form<Mesh> unused;
    refine_domain(domain, none, marked, refined, unused);
    if(!affordable(refined)) {
      say("domain: refining its thin handles further would exceed the control-point budget");
      break;
    }
    say("domain: " + std::to_string(thin) + " generator loop(s) shorter than " + std::to_string(min_edges) +
        " edges (shortest " + std::to_string(shortest) + "): " + std::to_string(num_faces(domain)) + " -> " +
        std::to_string(num_faces(refined)) + " faces around them");
    domain = std::move(refined);
  }
}

// control points of a cubic-or-other shared-layout spline on `tm` minus nothing (an upper estimate)
inline std::size_t estimated_control_points(std::size_t V, std::size_t E, std::size_t F, int n, Control_point_layout l)
{
  if(l == Control_point_layout::FULL) return F * std::size_t((n + 1) * (n + 2) / 2);
  return V + std::size_t(n - 1) * E + std::size_t((n - 1) * (n - 2) / 2) * F;
}
} // namespace internal

/// \ingroup PkgManifoldSplinesRef
///
/// Fits a manifold spline to the values `P` (one row per vertex of `input`, in `vertices(input)`
/// order; the vertex positions for a surface) over a domain made from `input`:
/// 1. the spline domain: `input` simplified to `options.domain_faces` faces (`make_spline_domain()`);
/// 2. the 1-form of the atlas (`compute_atlas_form()`) on the domain; on a closed domain of genus
///    >= 1 whose zeros fail the checks, the domain is refined locally around the spurious clusters
///    (`refine_until_zeros_are_valid()`);
/// 3. every vertex gets a parameter `(domain face, barycentric)` by closest-point projection
///    onto the domain (AABB tree), and per round:
///    the atlas, the spline space, the least-squares fit with fairness and parameter correction
///    (`fit_spline_least_squares()`) on the data where the basis is complete, a `Hole_patch` for every
///    other region (singular neighbourhoods with their incomplete rim), and the error at every data
///    point against this complete surface;
/// 4. while the max error exceeds `options.tolerance` times the scale (diagonal of the bounding box
///    of the vertices for surfaces, range of the values for fields), the faces holding data points
///    above the tolerance are refined (`refine_domain()`: red-green, the form transferred exactly)
///    and the round is redone, until `options.max_refinements` rounds are done; when refining all
///    of them would exceed `options.max_control_points`, only the faces with the largest errors are
///    refined (as many as the budget allows), and the refinement stops when not even one fits.
///
/// The round with the smallest max error is returned (refined DMS spaces are not nested, so the
/// error is not promised to decrease); `tolerance_met` says whether it meets the tolerance. A later
/// round that fails (`Numerical_failure`) ends the refinement with the best round so far; when the
/// first round fails, the whole fit is retried on a domain of 1.3 times as many faces, at most
/// `options.domain_retries` times and within the control-point budget. A surface with boundary gets
/// a collar of ghost faces (`add_boundary_collar()`).
///
/// Units: the whole fit runs on the input mapped into the unit box (`Coordinate_normalization`; for
/// fields, the values are mapped by their own range), so that its results do not depend on the
/// input's units; the domain, the zeros, the control points of the spline and the patches, the
/// absolute errors and `scale` are mapped back (the relative errors are unchanged). The form and the
/// atlas are the parameter domain and stay those of the unit box.
///
/// \tparam FaceGraph a model of `FaceListGraph` with a vertex point map (e.g. `CGAL::Surface_mesh`,
///         `CGAL::Polyhedron_3`), closed of genus >= 0 (see `compute_atlas_form()`)
/// \throws Invalid_input for bad options or sizes, a coordinate above `max_coordinate_magnitude`, and
///         whatever the steps throw
template <int D, class FaceGraph>
std::unique_ptr<Manifold_spline_fit<D>> fit_manifold_spline(const FaceGraph& input, const Eigen::MatrixXd& P,
                                                            const Manifold_spline_fitting_options& options);


namespace internal {
// 1. the options and sizes `fit_manifold_spline()` refuses
template <int D, class FaceGraph>
void check_fitting_arguments(const FaceGraph& input, const Eigen::MatrixXd& P, const Manifold_spline_fitting_options& o)
{
  if(!(o.tolerance > 0) || !std::isfinite(o.tolerance))
    throw Invalid_input("fit_manifold_spline: the tolerance must be > 0 (got " + std::to_string(o.tolerance) + ")");
  if(!(o.fairness >= 0) || !std::isfinite(o.fairness))
    throw Invalid_input("fit_manifold_spline: the fairness weight must be >= 0 (got " + std::to_string(o.fairness) + ")");
  if(o.degree < 2 || o.degree > 5) throw Invalid_input("fit_manifold_spline: the degree must be in [2, 5]");
  if(o.parameter_corrections < 0 || o.max_refinements < 0)
    throw Invalid_input("fit_manifold_spline: parameter_corrections and max_refinements must be >= 0");
  if(o.min_handle_loop_edges < 0 || o.handle_refinement_rounds < 0)
    throw Invalid_input("fit_manifold_spline: min_handle_loop_edges and handle_refinement_rounds must be >= 0");
  if(P.rows() != Eigen::Index(num_vertices(input)) || P.cols() != D)
    throw Invalid_input("fit_manifold_spline: " + std::to_string(P.rows()) + " values given for " +
                        std::to_string(num_vertices(input)) + " vertices");
  if(!P.allFinite()) throw Invalid_input("fit_manifold_spline: the values are not all finite");
  if(!(o.min_chart_angle_sine >= 0 && o.min_chart_angle_sine < 1))
    throw Invalid_input("fit_manifold_spline: min_chart_angle_sine must be in [0, 1) (got " +
                        std::to_string(o.min_chart_angle_sine) + ")");
  if(!(o.face_sample_weight > 0) || !std::isfinite(o.face_sample_weight))
    throw Invalid_input("fit_manifold_spline: face_sample_weight must be > 0 (got " + std::to_string(o.face_sample_weight) + ")");
  if(!(o.min_data_per_control_point >= 0) || !std::isfinite(o.min_data_per_control_point))
    throw Invalid_input("fit_manifold_spline: min_data_per_control_point must be >= 0 (got " +
                        std::to_string(o.min_data_per_control_point) + ")");
  if(o.holes.spline_samples_per_face < 0)
    throw Invalid_input("fit_manifold_spline: holes.spline_samples_per_face must be >= 0 (got " +
                        std::to_string(o.holes.spline_samples_per_face) + ")");
}

// 2. the input in the unit box of `unit`, where everything is computed: a copy of its mesh, and
// its vertices in `vertices(input)` order, the order of the rows of `P` (the copy may renumber)
template <class FaceGraph, class Mesh>
void copy_into_unit_box(const FaceGraph& input, const Coordinate_normalization& unit, Mesh& dense,
                        std::vector<typename Mesh::Point>& points)
{
  CGAL::copy_face_graph(input, dense);
  internal::map_points(dense, [&](const std::array<double, 3>& p) { return unit.to_unit(p); });
  for(auto v : vertices(input)) {
    const std::array<double, 3> q = unit.to_unit(coordinates_of(get(CGAL::vertex_point, input, v)));
    points.emplace_back(q[0], q[1], q[2]);
  }
}

// 3. what the errors are relative to: the bounding-box diagonal of a surface, the value range of a field
template <int D, class Point>
double data_scale(const std::vector<Point>& points, const Eigen::MatrixXd& P)
{
  if(D == 3) {
    const auto bb = CGAL::bounding_box(points.begin(), points.end());
    return std::sqrt(CGAL::squared_distance(bb.min(), bb.max()));
  }
  return (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm();
}

// 4. the initial spline domain: `dense` simplified, with its thin handles refined when asked (a
// fifth of the control-point budget left for the adaptive refinement)
template <class Fit, class Say>
void make_initial_domain(Fit& fit, const typename Fit::Mesh& dense, std::size_t domain_faces, bool refine_handles,
                         const Manifold_spline_fitting_options& o, const Say& say)
{
  typedef typename Fit::Mesh Mesh;
  say("domain: simplifying " + std::to_string(num_faces(dense)) + " faces to " + std::to_string(domain_faces));
  make_spline_domain(dense, domain_faces, fit.domain);
  if(refine_handles)
    internal::refine_thin_handles(fit.domain, o.min_handle_loop_edges, o.handle_refinement_rounds,
                                  fit.handle_refinement_rounds, say, [&](const Mesh& m) {
                                    // a fifth of the budget stays for the adaptive refinement
                                    return 5 * internal::estimated_control_points(num_vertices(m), num_edges(m),
                                                                                  num_faces(m), o.degree, o.layout) <=
                                           4 * o.max_control_points;
                                  });
}

// 5a. the domain refined locally until its zeros pass the checks (spurious zero clusters on a coarse
// closed domain), with the form of the refined domain: a finer spline domain of the same surface
template <class Fit, class Say>
void refine_domain_around_spurious_zeros(Fit& fit, const Homology_basis<typename Fit::Mesh>& hb, bool double_cover,
                                         const Say& say)
{
  typedef typename Fit::Mesh Mesh;
  Holomorphic_one_form_options ho;
  ho.throw_on_failed_zero_check = false;
  if(double_cover) {
    auto r = refine_double_cover_until_zeros_are_valid(fit.domain, ho);
    fit.spurious_clusters_as_holes = std::size_t(r.report.spurious_clusters_left());
    fit.domain = *r.mesh;
    Atlas_form<Mesh> af;
    af.genus = hb.genus();
    af.boundary_loops = hb.number_of_boundary_loops();
    internal::store_double_cover_form(fit.domain, *r.form, af);
    fit.form = std::move(af);
    fit.domain_refinement_rounds = r.report.refinement_rounds();
    say("one-form: " + r.report.summary());
  } else {
    // when spurious clusters remain, they are removed from the atlas like the zeros: the
    // developing map is not injective there, and the hole patches cover them
    auto r = refine_until_zeros_are_valid(fit.domain, ho);
    fit.spurious_clusters_as_holes = std::size_t(r.report.spurious_clusters_left());
    fit.domain = *r.mesh;
    Atlas_form<Mesh> af;
    af.route = "holomorphic";
    af.genus = hb.genus();
    internal::store_form(fit.domain, r.form->form(), af);
    af.clusters = zero_clusters_of(r.form->zeros());
    for(const Zero_cluster& z : r.form->zeros().clusters()) {
      af.zero_positions.push_back(z.position);
      af.zero_multiplicities.push_back(z.multiplicity);
    }
    fit.form = std::move(af);
    fit.domain_refinement_rounds = r.report.refinement_rounds();
    say("one-form: " + r.report.summary());
  }
}

// 5. the 1-form of the atlas on the domain (by topology), and the collar of ghost faces of an open
// surface that completes the spline basis up to its boundary
template <class Fit, class Say>
void make_domain_form(Fit& fit, const Manifold_spline_fitting_options& o, const Say& say)
{
  typedef typename Fit::Mesh Mesh;
  say("one-form: " + std::to_string(num_faces(fit.domain)) + " domain faces");
  try {
    fit.form = compute_atlas_form(fit.domain);
  } catch(const Numerical_failure& e) {
    // spurious zero clusters on a coarse closed domain: the local refinement repair refines the
    // domain around them (the refined mesh is a finer spline domain of the same surface)
    const Homology_basis<Mesh> hb(fit.domain);
    const bool double_cover = hb.number_of_boundary_loops() != 0 && !(hb.genus() == 0 && hb.number_of_boundary_loops() <= 2);
    if(!double_cover && (hb.number_of_boundary_loops() != 0 || hb.genus() < 1)) throw;
    say(std::string("one-form: ") + e.what() + "; refining the domain locally");
    refine_domain_around_spurious_zeros(fit, hb, double_cover, say);
  }
  if(fit.form.combinations_tried > 0)
    say("one-form: a zero neighbourhood of the chosen form is not a disk; " +
        std::string(fit.form.coefficients.empty() ? "no" : "the") + " alternative combination works (" +
        std::to_string(fit.form.combinations_tried) + " tried)");
  if(fit.form.boundary_loops > 0 && o.collar_rings > 0) {
    fit.collar = add_boundary_collar(fit.domain, fit.form, o.collar_rings, fit.ghost);
    say("collar: " + std::to_string(fit.collar.ghost_faces) + " ghost faces along the boundary (" +
        std::to_string(fit.collar.ghost_faces_in_clusters) + " of them in singular clusters)");
  }
  fit.ghost.resize(num_faces(fit.domain), 0);
}

// 6. a coarse input: points on its faces join the data (see `min_data_per_control_point`), appended
// to `points` with their values in `sampled_values`; returns the values of all the data points
template <class Fit, class FaceGraph, class Point, class Say>
const Eigen::MatrixXd* add_face_samples_if_coarse(Fit& fit, const FaceGraph& input, const Eigen::MatrixXd& P,
                                                  const Manifold_spline_fitting_options& o, std::vector<Point>& points,
                                                  Eigen::MatrixXd& sampled_values, const Say& say)
{
  fit.input_vertices = points.size();
  const double cps = double(internal::estimated_control_points(num_vertices(fit.domain), num_edges(fit.domain),
                                                               num_faces(fit.domain), o.degree, o.layout));
  const std::size_t nfi = std::size_t(num_faces(input));
  const double needed = o.min_data_per_control_point * cps;
  if(!(double(points.size()) < needed && nfi > 0)) return &P;
  // the interior points of the lattice of step 1/n on every face: (n-1)(n-2)/2 of them
  int n = 3;
  while(n < 11 && double(points.size()) + double(nfi) * double((n - 1) * (n - 2) / 2) < needed) ++n;
  fit.face_samples_per_face = internal::append_face_samples(input, P, n, points, sampled_values);
  say("data: " + std::to_string(fit.input_vertices) + " vertices for about " + std::to_string(std::size_t(cps)) +
      " control points; " + std::to_string(fit.face_samples_per_face) + " points on every input face join them");
  return &sampled_values;
}

// 7. the parameter of every data point: its closest point on the domain's surface faces (AABB
// tree), not on the collar
template <class Fit, class Point>
void project_data_points(Fit& fit, const std::vector<Point>& points)
{
  typedef typename Fit::Mesh Mesh;
  typedef typename Fit::Face_index Face_index;
  typedef CGAL::AABB_face_graph_triangle_primitive<Mesh> Primitive;
  typedef CGAL::AABB_tree<CGAL::AABB_traits<CGAL::Epick, Primitive>> Tree;
  std::vector<Face_index> surface_faces; // the data project onto the surface, not onto the collar
  for(Face_index f : faces(fit.domain))
    if(!fit.is_ghost(f)) surface_faces.push_back(f);
  Tree tree(surface_faces.begin(), surface_faces.end(), fit.domain);
  tree.accelerate_distance_queries();
  for(const auto& p : points) {
    const auto cp = tree.closest_point_and_primitive(p);
    const Face_index f = cp.second;
    std::array<CGAL::Epick::Point_3, 3> t;
    int m = 0;
    for(auto v : internal::face_corners(f, fit.domain)) t[m++] = fit.domain.point(v);
    // barycentric coordinates of the foot point (areas of the sub-triangles)
    const CGAL::Epick::Vector_3 n = CGAL::cross_product(t[1] - t[0], t[2] - t[0]);
    std::array<double, 3> b;
    double s = 0;
    for(int k = 0; k < 3; ++k) {
      b[k] = (std::max)(0.0, CGAL::cross_product(t[(k + 1) % 3] - cp.first, t[(k + 2) % 3] - cp.first) * n);
      s += b[k];
    }
    if(!(s > 0)) b = {{1.0 / 3, 1.0 / 3, 1.0 / 3}};
    else for(double& x : b) x /= s;
    fit.parameters.push_back({f, b});
  }
}

// 8a. keeps the round of `fit` as the best: moves it out, and the next round continues from a copy
// of its domain, form and parameters
template <class Fit>
void keep_best_round(std::unique_ptr<Fit>& fit, std::unique_ptr<Fit>& best)
{
  auto next = std::make_unique<Fit>();
  next->domain = fit->domain;
  next->form = fit->form;
  next->parameters = fit->parameters;
  next->input_vertices = fit->input_vertices;
  next->face_samples_per_face = fit->face_samples_per_face;
  next->scale = fit->scale;
  next->domain_refinement_rounds = fit->domain_refinement_rounds;
  next->handle_refinement_rounds = fit->handle_refinement_rounds;
  next->spurious_clusters_as_holes = fit->spurious_clusters_as_holes;
  next->chart_slivers_in_clusters = fit->chart_slivers_in_clusters;
  next->ghost = fit->ghost;
  next->collar = fit->collar;
  next->history = fit->history;
  best = std::move(fit);
  fit = std::move(next);
}

// `estimated_control_points()` of the domain `m` with the degree and layout of `o`
template <class Mesh>
std::size_t estimated_control_points_of(const Mesh& m, const Manifold_spline_fitting_options& o)
{
  return internal::estimated_control_points(num_vertices(m), num_edges(m), num_faces(m), o.degree, o.layout);
}

// 8b. when refining all the marked faces exceeds the budget: the refinement of the largest number of
// them, the worst first, that stays within it (bisection); false when not even one fits
template <class Fit, class Say>
bool refine_worst_within_budget(const Fit& fit, const std::vector<char>& marked, const std::vector<double>& worst,
                                const Manifold_spline_fitting_options& o, const Say& say, typename Fit::Mesh& refined,
                                Atlas_form<typename Fit::Mesh>& refined_form, Domain_refinement_map& map)
{
  typedef typename Fit::Mesh Mesh;
  std::vector<std::size_t> order;
  for(std::size_t f = 0; f < marked.size(); ++f)
    if(marked[f]) order.push_back(f);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return worst[a] > worst[b]; });
  std::size_t lo = 0, hi = order.size(); // refining the lo first fits, the hi first does not
  Mesh best_refined;
  Atlas_form<Mesh> best_form;
  Domain_refinement_map best_map;
  while(hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    std::vector<char> some(marked.size(), 0);
    for(std::size_t k = 0; k < mid; ++k) some[order[k]] = 1;
    Mesh r;
    Atlas_form<Mesh> rf;
    Domain_refinement_map rm = refine_domain(fit.domain, fit.form, some, r, rf);
    if(estimated_control_points_of(r, o) <= o.max_control_points) {
      lo = mid;
      best_refined = std::move(r);
      best_form = std::move(rf);
      best_map = std::move(rm);
    } else {
      hi = mid;
    }
  }
  if(lo == 0) {
    say("refinement stopped: refining even the worst face would exceed the budget of " +
        std::to_string(o.max_control_points) + " control points");
    return false;
  }
  say("refinement: the budget of " + std::to_string(o.max_control_points) + " control points allows " +
      std::to_string(lo) + " of the " + std::to_string(order.size()) + " faces above the tolerance (the worst)");
  refined = std::move(best_refined);
  refined_form = std::move(best_form);
  map = std::move(best_map);
  return true;
}

// 8c. refines the marked faces of the domain (red-green, the form transferred exactly) within the
// control-point budget and maps the parameters and ghost flags onto the refined domain; false when
// the budget allows no refinement
template <class Fit, class Say>
bool refine_fit_domain(Fit& fit, const std::vector<char>& marked, const std::vector<double>& worst,
                       const Manifold_spline_fitting_options& o, const Say& say)
{
  typedef typename Fit::Mesh Mesh;
  typedef typename Fit::Face_index Face_index;
  Mesh refined;
  Atlas_form<Mesh> refined_form;
  Domain_refinement_map map = refine_domain(fit.domain, fit.form, marked, refined, refined_form);
  // what is left of the budget goes to the faces with the largest errors
  if(estimated_control_points_of(refined, o) > o.max_control_points &&
     !refine_worst_within_budget(fit, marked, worst, o, say, refined, refined_form, map))
    return false;
  for(auto& s : fit.parameters) {
    const auto np = map.map_point(std::size_t(s.first), s.second);
    s = {Face_index(np.first), np.second};
  }
  std::vector<char> ghost(map.parent.size(), 0);
  for(std::size_t f = 0; f < map.parent.size(); ++f) ghost[f] = fit.ghost[map.parent[f]];
  fit.ghost = std::move(ghost);
  fit.domain = std::move(refined);
  fit.form = std::move(refined_form);
  return true;
}

// One fit of the whole pipeline on an initial domain of `domain_faces` faces: the steps above, then
// rounds (`fit_round()`) with the domain refined between them, the round with the smallest max
// error kept.
template <int D, class FaceGraph>
std::unique_ptr<Manifold_spline_fit<D>> fit_manifold_spline_attempt(const FaceGraph& input, const Eigen::MatrixXd& P,
                                                                    const Manifold_spline_fitting_options& options,
                                                                    std::size_t domain_faces, bool refine_handles,
                                                                    const Coordinate_normalization& unit)
{
  typedef Manifold_spline_fit<D> Fit;
  typedef typename Fit::Mesh Mesh;
  const auto& o = options;
  check_fitting_arguments<D>(input, P, o);
  auto say = [&](const std::string& s) { if(o.progress) o.progress(s); };
  auto t0 = std::chrono::steady_clock::now();
  std::map<std::string, double> timings;
  auto stage = [&](const char* name) {
    const auto t = std::chrono::steady_clock::now();
    timings[name] += internal::seconds_between(t0, t);
    t0 = t;
  };
  // everything is computed in the unit box of `unit` (`P` is already mapped by the caller)
  Mesh dense;
  std::vector<typename Mesh::Point> points;
  copy_into_unit_box(input, unit, dense, points);
  double area = 0;
  for(auto f : faces(dense)) area += internal::face_area_3(dense, f);
  auto fit = std::make_unique<Fit>();
  fit->scale = data_scale<D>(points, P);
  if(!(fit->scale > 0)) throw Invalid_input("fit_manifold_spline: the data have zero extent; nothing to fit");
  make_initial_domain(*fit, dense, domain_faces, refine_handles, o, say);
  stage("domain");
  make_domain_form(*fit, o, say);
  stage("one_form");
  Eigen::MatrixXd sampled_values;
  const Eigen::MatrixXd* values = add_face_samples_if_coarse(*fit, input, P, o, points, sampled_values, say);
  project_data_points(*fit, points);
  stage("parameterization");
  std::unique_ptr<Fit> best;
  for(int round = 0;; ++round) {
    Fitting_iteration it;
    const auto tr = std::chrono::steady_clock::now();
    try {
      internal::fit_round<D>(*fit, *values, o, area, it, timings);
    } catch(const Numerical_failure& e) {
      // a refined domain whose holes or atlas fail: keep the best complete round so far
      if(!best) throw;
      say(std::string("round ") + std::to_string(round) + " failed (" + e.what() + "); keeping round " +
          std::to_string(best->history.size() - 1));
      break;
    }
    t0 = std::chrono::steady_clock::now();
    it.seconds = internal::seconds_between(tr, std::chrono::steady_clock::now());
    fit->tolerance_met = fit->max_error <= o.tolerance;
    say("round " + std::to_string(round) + ": " + std::to_string(it.control_points) + " control points, RMS " +
        std::to_string(it.rms_error) + ", max " + std::to_string(it.max_error) + " (spline " +
        std::to_string(it.spline_max_error) + ", holes " + std::to_string(it.hole_max_error) + ")");
    // mark the faces that hold points above the tolerance
    // (and the largest error on every face, which decides what to refine when the budget is short)
    std::vector<char> marked(num_faces(fit->domain), 0);
    std::vector<double> worst(num_faces(fit->domain), 0);
    for(std::size_t i = 0; i < fit->input_vertices; ++i) {
      const std::size_t f = std::size_t(fit->parameters[i].first);
      if(fit->errors[i] > o.tolerance * fit->scale) marked[f] = 1;
      worst[f] = (std::max)(worst[f], fit->errors[i]);
    }
    for(char c : marked) it.refined_faces += std::size_t(c);
    std::vector<Fitting_iteration> hist = fit->history;
    hist.push_back(it);
    fit->history = hist;
    if(!best || fit->max_error < best->max_error) keep_best_round(fit, best);
    best->history = hist;
    if(best->tolerance_met || round >= o.max_refinements) break;
    // refine; stop when the budget would be exceeded
    if(!refine_fit_domain(*fit, marked, worst, o, say)) break;
    stage("refinement");
  }
  best->timings_s = timings;
  return best;
}

// The affine map of the values of a fit into the unit box: the similarity of the geometry for
// surfaces (the values are the vertex positions), the value range's own for fields.
template <int D>
struct Value_normalization
{
  typedef Eigen::Matrix<double, D, 1> Value;
  Value center = Value::Zero();
  double scale = 1;
  Eigen::MatrixXd to_unit(const Eigen::MatrixXd& P) const
  {
    Eigen::MatrixXd U = P;
    if(P.cols() == D) U = (P.rowwise() - center.transpose()) / scale;
    return U;
  }
  Value from_unit(const Value& v) const { return scale * v + center; }
};

template <int D>
Value_normalization<D> value_normalization(const Eigen::MatrixXd& P, const Coordinate_normalization& geometry)
{
  Value_normalization<D> n;
  if constexpr(D == 3) {
    for(int k = 0; k < 3; ++k) n.center(k) = geometry.center[std::size_t(k)];
    n.scale = geometry.scale;
  } else {
    if(P.rows() == 0 || P.cols() != D || !P.allFinite()) return n; // refused by the fit
    double half = 0;
    for(int k = 0; k < D; ++k) {
      const double lo = P.col(k).minCoeff(), hi = P.col(k).maxCoeff();
      n.center(k) = 0.5 * lo + 0.5 * hi;
      half = (std::max)(half, 0.5 * hi - 0.5 * lo);
    }
    if(half > 0) {
      int e = 0;
      const double m = std::frexp(half, &e);
      n.scale = std::ldexp(1., m == 0.5 ? e - 1 : e);
    }
  }
  return n;
}

// Maps a fit computed in the unit box back: domain and zeros by the similarity of the geometry,
// control points by the value map (affine invariance: the basis is a partition of unity), absolute
// errors and lengths by its scale. The 1-form and the atlas stay in the unit box: they are the
// parameter domain, independent of the input's units.
template <int D>
void map_fit_back(Manifold_spline_fit<D>& fit, const Coordinate_normalization& unit, const Value_normalization<D>& values)
{
  map_points(fit.domain, [&](const std::array<double, 3>& p) { return unit.from_unit(p); });
  for(auto& z : fit.form.zero_positions) z = unit.from_unit(z);
  std::vector<typename Manifold_spline_fit<D>::Value> cps = fit.spline->control_points();
  for(auto& c : cps) c = values.from_unit(c);
  fit.spline->set_control_points(cps);
  for(auto& p : fit.patches) p->map_values(values.scale, values.center);
  for(auto& p : fit.blends) p->map_values(values.scale, values.center);
  for(double& e : fit.errors) e *= values.scale;
  fit.scale *= values.scale;
}
} // namespace internal

template <int D, class FaceGraph>
std::unique_ptr<Manifold_spline_fit<D>> fit_manifold_spline(const FaceGraph& input, const Eigen::MatrixXd& P,
                                                            const Manifold_spline_fitting_options& options)
{
  // scale-free numerics: the whole fit runs in the unit box, the result is mapped back
  std::vector<std::array<double, 3>> xyz;
  for(auto v : vertices(input)) xyz.push_back(internal::coordinates_of(get(CGAL::vertex_point, input, v)));
  require_coordinates_within_limit(xyz, "fit_manifold_spline");
  const Coordinate_normalization unit = coordinate_normalization(xyz);
  const internal::Value_normalization<D> values = internal::value_normalization<D>(P, unit);
  const Eigen::MatrixXd unit_P = values.to_unit(P);
  std::size_t faces = options.domain_faces;
  bool refine_handles = false;
  for(int attempt = 0, retries = 0;; ++attempt) {
    try {
      auto fit = internal::fit_manifold_spline_attempt<D>(input, unit_P, options, faces, refine_handles, unit);
      fit->domain_attempts = attempt + 1;
      internal::map_fit_back(*fit, unit, values);
      return fit;
    } catch(const Numerical_failure& e) {
      if(refine_handles) {
        // the refined handles cost faces: coarser base domains leave room for them in the budget
        const std::size_t coarser = faces * 10 / 13;
        if(retries++ >= options.domain_retries || coarser < 100) throw;
        if(options.progress)
          options.progress("domain of " + std::to_string(faces) + " faces with refined handles failed (" + e.what() +
                           "); retrying with " + std::to_string(coarser) + " faces");
        faces = coarser;
        continue;
      }
      // Coarse domains of high genus put zeros on handles that are thin at their resolution (no
      // disk-shaped neighbourhood): a finer domain, within the control-point budget, resolves them
      std::size_t next = faces * 13 / 10;
      const std::size_t estimate =
        internal::estimated_control_points(next / 2, next * 3 / 2, next, options.degree, options.layout);
      if(estimate > options.max_control_points) // the largest domain within the budget
        next = std::size_t(double(next) * double(options.max_control_points) / double(estimate) * 0.98);
      if(retries++ >= options.domain_retries || faces == 0 || next >= num_faces(input) || next <= faces + faces / 20) {
        // Handles only a few edges around leave no room for the disks around nearby zeros at any of
        // these sizes: start again from the first size with them refined (only then, since coarse
        // handles are fine elsewhere and the refinement costs control points)
        if(options.min_handle_loop_edges <= 0 || options.handle_refinement_rounds <= 0) throw;
        refine_handles = true;
        retries = 0;
        if(options.progress)
          options.progress("domain of " + std::to_string(faces) + " faces failed (" + e.what() +
                           "); starting again from " + std::to_string(options.domain_faces) +
                           " faces with the thin handles refined");
        faces = options.domain_faces;
        continue;
      }
      if(options.progress)
        options.progress("domain of " + std::to_string(faces) + " faces failed (" + e.what() + "); retrying with " +
                         std::to_string(next) + " faces");
      faces = next;
    }
  }
}

} // namespace Manifold_splines
} // namespace CGAL

#endif
