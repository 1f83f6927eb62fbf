// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_MANIFOLD_SPLINE_FITTING_ROUND_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_MANIFOLD_SPLINE_FITTING_ROUND_H

// One round of `fit_manifold_spline()` on the current domain of a fit: the atlas and the spline
// space, the least-squares fit with fairness and parameter correction, a patch for every hole
// (blended or with boundary constraints, the best of several candidates) and the errors at the data
// points against the complete surface. The refinement between the rounds is in
// Manifold_spline_fitting.h.

#include <CGAL/Manifold_splines/Blended_hole_patch.h>
#include <CGAL/Manifold_splines/Boundary_collar.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Hole_filling.h>
#include <CGAL/Manifold_splines/Manifold_spline_fit.h>
#include <CGAL/Manifold_splines/One_form_atlas.h>
#include <CGAL/Manifold_splines/Spline_fitting.h>

#include <Eigen/Core>
#include <Eigen/Sparse>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

inline double seconds_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

// adds the faces outside the clusters whose image under the form (developed from its halfedge
// values) has an angle with sine below `min_sine` to the cluster they touch, or to a new one
template <class Mesh>
std::size_t absorb_chart_slivers(const Mesh& tm, Atlas_form<Mesh>& form, double min_sine)
{
  typedef typename boost::graph_traits<Mesh>::face_descriptor Face_index;
  if(!(min_sine > 0)) return 0;
  std::set<Face_index> in_cluster;
  for(const auto& cl : form.clusters) in_cluster.insert(cl.faces.begin(), cl.faces.end());
  // the orientation of the development (a form may develop the surface mirrored)
  double area = 0;
  for(Face_index f : faces(tm)) {
    const auto h = halfedge(f, tm);
    const std::complex<double> a = form(h), b = -form(prev(h, tm));
    area += a.real() * b.imag() - a.imag() * b.real();
  }
  const double orientation = area < 0 ? -1.0 : 1.0;
  std::vector<Face_index> slivers;
  for(Face_index f : faces(tm)) {
    if(in_cluster.count(f)) continue;
    const auto h = halfedge(f, tm);
    const std::complex<double> e[3] = {form(h), form(next(h, tm)), form(next(next(h, tm), tm))};
    double worst = 1;
    for(int k = 0; k < 3; ++k) { // the angle between edge k and the reversed edge k - 1
      const std::complex<double> a = e[k], b = -e[(k + 2) % 3];
      const double l = std::abs(a) * std::abs(b);
      worst = (std::min)(worst, l > 0 ? orientation * (a.real() * b.imag() - a.imag() * b.real()) / l : 0.0);
    }
    if(worst < min_sine) slivers.push_back(f);
  }
  return add_faces_to_clusters(tm, slivers, form.clusters);
}

// the notches of hole `c` (faces where the spline is used, with two edges on the hole or a corner
// where the hole holds more than half of the faces), two passes, without faces that touch another
// hole: sharp corners of the hole boundary are where the patches fold
template <class Fit>
std::vector<typename Fit::Face_index> hole_notches(const Fit& fit, const std::vector<char>& in_spline, const std::vector<int>& comp, int c)
{
  typedef typename Fit::Mesh Mesh;
  typedef typename Fit::Face_index Face_index;
  const Mesh& tm = fit.domain;
  std::vector<char> in(num_faces(tm), 0);
  for(Face_index f : faces(tm)) in[std::size_t(f)] = comp[std::size_t(f)] == c;
  auto usable = [&](Face_index g) { return g != Mesh::null_face() && !fit.is_ghost(g); };
  std::vector<Face_index> out;
  for(int pass = 0; pass < 2; ++pass) {
    std::vector<Face_index> join;
    for(Face_index f : faces(tm)) {
      if(!in_spline[std::size_t(f)] || in[std::size_t(f)] || fit.is_ghost(f)) continue;
      int edges_on_hole = 0;
      bool other_hole = false, corner = false;
      for(auto h : halfedges_around_face(halfedge(f, tm), tm)) {
        const Face_index g = face(opposite(h, tm), tm);
        edges_on_hole += usable(g) && in[std::size_t(g)];
      }
      for(auto v : face_corners(f, tm)) {
        int total = 0, inside = 0;
        for(Face_index g : faces_around_target(halfedge(v, tm), tm)) {
          if(!usable(g)) continue;
          ++total;
          inside += in[std::size_t(g)];
          other_hole = other_hole || (!in[std::size_t(g)] && !in_spline[std::size_t(g)]);
        }
        corner = corner || 2 * inside > total;
      }
      if(!other_hole && (edges_on_hole >= 2 || corner)) join.push_back(f);
    }
    if(join.empty()) break;
    for(Face_index f : join) in[std::size_t(f)] = 1;
    out.insert(out.end(), join.begin(), join.end());
  }
  return out;
}

// The data of the main least-squares fit of a round: the data points on the domain triangles.
template <int D>
struct Main_fit_data
{
  typedef typename Manifold_spline_fit<D>::Face_index Face_index;
  std::vector<std::size_t> ids;                          // their indices in `fit.parameters`
  std::vector<Surface_parameter<Face_index>> parameters; // their parameters (corrected by the fit)
  Eigen::MatrixXd values;                                // their values, one row each
  std::vector<double> data_weights;                      // the weight of every data point (empty: all 1)
};

// The holes of a round: the vertex-connected components of the faces where the spline is not used.
template <int D>
struct Round_holes
{
  typedef typename Manifold_spline_fit<D>::Face_index Face_index;
  std::vector<int> component;                 // per domain face: its hole, or -1
  std::vector<std::vector<Face_index>> faces; // the faces of every hole
  int count = 0;
};

// The absolute errors of a round at the input's vertices.
struct Round_errors
{
  double sum_of_squares = 0, max = 0;
  double spline_max = 0, hole_max = 0; // where the spline (blend rings included) or a hole patch is used
};

// 1. the spline over the atlas, retried with the chart slivers in the clusters when knot clouds
// fail there; `fit.complete` flags where it is used. Returns where its basis is complete
template <int D>
std::vector<char> make_spline_space(Manifold_spline_fit<D>& fit, const Manifold_spline_fitting_options& o,
                                    const One_form_atlas_options& ao)
{
  typedef Manifold_spline_fit<D> Fit;
  Knot_cloud_options ko;
  ko.seed = o.seed;
  try {
    fit.spline = std::make_unique<typename Fit::Spline>(fit.domain, *fit.atlas, o.degree, o.layout, ko);
  } catch(const Invalid_knot_configuration&) {
    // a face the development squashed to a sliver (next to a zero) leaves no room for valid knot
    // clouds: such faces join the singular clusters (their holes are patched), only when needed
    // since every extra hole face costs patch quality
    const std::size_t added = internal::absorb_chart_slivers(fit.domain, fit.form, o.min_chart_angle_sine);
    if(added == 0) throw;
    fit.chart_slivers_in_clusters += added;
    fit.atlas.reset();
    fit.atlas = make_one_form_atlas(fit.domain, fit.form, fit.form.clusters, ao);
    fit.spline = std::make_unique<typename Fit::Spline>(fit.domain, *fit.atlas, o.degree, o.layout, ko);
  }
  fit.complete = complete_basis_triangles(*fit.spline);
  const std::vector<char> basis_complete = fit.complete;
  for(std::size_t t = 0; t < fit.complete.size(); ++t)
    if(fit.is_ghost(fit.spline->triangle_face(t))) fit.complete[t] = 0; // never evaluated
  return basis_complete;
}

// per domain face: whether the spline is used there (the rest is holes and ghost faces)
template <int D>
std::vector<char> spline_faces(const Manifold_spline_fit<D>& fit)
{
  std::vector<char> in_spline(num_faces(fit.domain), 0);
  for(auto f : faces(fit.domain)) {
    const long t = fit.spline->domain_triangle(f);
    in_spline[std::size_t(f)] = t >= 0 && fit.complete[std::size_t(t)];
  }
  return in_spline;
}

// 2. the data of the main fit, on all domain triangles, and the weights of all data points
template <int D>
Main_fit_data<D> main_fit_data(const Manifold_spline_fit<D>& fit, const Eigen::MatrixXd& P,
                               const Manifold_spline_fitting_options& o)
{
  // Main fit on the data points of all domain triangles: on the triangles next to the holes the
  // basis is incomplete (the patch is used there), but their data still determine the control
  // points shared with the complete triangles (without them those control points are left to the
  // fairness term and the spline ripples along the hole boundary).
  Main_fit_data<D> main;
  for(std::size_t i = 0; i < fit.parameters.size(); ++i)
    if(fit.spline->domain_triangle(fit.parameters[i].first) >= 0) main.ids.push_back(i);
  if(main.ids.empty())
    throw Unsupported_configuration("fit_manifold_spline: no data point falls where the spline basis is complete");
  main.values.resize(Eigen::Index(main.ids.size()), D);
  for(std::size_t k = 0; k < main.ids.size(); ++k) {
    main.parameters.push_back(fit.parameters[main.ids[k]]);
    main.values.row(Eigen::Index(k)) = P.row(Eigen::Index(main.ids[k]));
  }
  // the points on the faces of a coarse input weigh less than its vertices: they determine what the
  // vertices leave open, without trading the vertices for the flat faces
  if(fit.parameters.size() > fit.input_vertices) {
    main.data_weights.assign(fit.parameters.size(), o.face_sample_weight);
    std::fill(main.data_weights.begin(), main.data_weights.begin() + std::ptrdiff_t(fit.input_vertices), 1.0);
  }
  return main;
}

// 3. the least-squares fit of the spline, fairness over the surface's triangles; the corrected
// parameters go back to `fit.parameters`
template <int D, class Stage, class Say>
Least_squares_report fit_main_spline(Manifold_spline_fit<D>& fit, Main_fit_data<D>& main,
                                     const std::vector<char>& basis_complete, const Manifold_spline_fitting_options& o,
                                     double surface_area, const Stage& stage, const Say& say)
{
  // the thin-plate energy and the parameter corrections cover the surface's triangles, not the
  // collar: its pieces are never evaluated, and its basis is incomplete (an affine function would
  // have bending energy there, and the fairness would pull the surface away from it)
  std::vector<char> surface_triangles(fit.spline->number_of_triangles(), 1), bending(surface_triangles);
  for(std::size_t t = 0; t < surface_triangles.size(); ++t) {
    surface_triangles[t] = !fit.is_ghost(fit.spline->triangle_face(t));
    bending[t] = surface_triangles[t] || basis_complete[t];
  }
  const Eigen::SparseMatrix<double> K = thin_plate_matrix(*fit.spline, bending);
  stage("thin_plate");
  Least_squares_options lo;
  lo.fairness = o.fairness;
  lo.surface_area = surface_area;
  lo.parameter_corrections = o.parameter_corrections;
  lo.tikhonov = o.tikhonov;
  if(!main.data_weights.empty())
    for(std::size_t k = 0; k < main.ids.size(); ++k) lo.weights.push_back(main.data_weights[main.ids[k]]);
  say("fit: " + std::to_string(fit.spline->number_of_control_points()) + " control points, " +
      std::to_string(main.ids.size()) + " data points on the spline");
  const Least_squares_report lsr = fit_spline_least_squares(*fit.spline, main.parameters, main.values, K, surface_triangles, lo);
  for(std::size_t k = 0; k < main.ids.size(); ++k) fit.parameters[main.ids[k]] = main.parameters[k];
  return lsr;
}

// 4. the holes: vertex-connected components of the faces where the spline is not used
template <int D>
Round_holes<D> hole_components(const Manifold_spline_fit<D>& fit, const std::vector<char>& in_spline)
{
  typedef typename Manifold_spline_fit<D>::Mesh Mesh;
  typedef typename Manifold_spline_fit<D>::Face_index Face_index;
  Round_holes<D> holes;
  std::vector<int>& comp = holes.component;
  comp.assign(num_faces(fit.domain), -1);
  int ncomp = 0;
  for(Face_index f0 : faces(fit.domain)) {
    if(in_spline[std::size_t(f0)] || fit.is_ghost(f0) || comp[std::size_t(f0)] >= 0) continue;
    std::vector<Face_index> q{f0};
    comp[std::size_t(f0)] = ncomp;
    for(std::size_t i = 0; i < q.size(); ++i)
      for(auto v : internal::face_corners(q[i], fit.domain))
        for(Face_index g : faces_around_target(halfedge(v, fit.domain), fit.domain))
          if(g != Mesh::null_face() && !in_spline[std::size_t(g)] && !fit.is_ghost(g) && comp[std::size_t(g)] < 0) {
            comp[std::size_t(g)] = ncomp;
            q.push_back(g);
          }
    ++ncomp;
  }
  holes.faces.resize(std::size_t(ncomp));
  for(Face_index f : faces(fit.domain))
    if(comp[std::size_t(f)] >= 0) holes.faces[std::size_t(comp[std::size_t(f)])].push_back(f);
  holes.count = ncomp;
  return holes;
}

// 5a. the faces whose cone charts a blend cannot develop the 1-form on: the clusters' faces, the
// faces around their vertices and the faces where the form is not closed
template <int D>
std::vector<char> blend_singular_faces(const Manifold_spline_fit<D>& fit)
{
  typedef typename Manifold_spline_fit<D>::Mesh Mesh;
  typedef typename Manifold_spline_fit<D>::Face_index Face_index;
  std::vector<char> singular(num_faces(fit.domain), 0);
  for(const auto& cl : fit.form.clusters) {
    for(Face_index f : cl.faces) singular[std::size_t(f)] = 1;
    for(auto v : cl.vertices)
      for(Face_index f : faces_around_target(halfedge(v, fit.domain), fit.domain))
        if(f != Mesh::null_face()) singular[std::size_t(f)] = 1;
  }
  // and the faces where the form is not closed (the atlas requires it only outside the clusters)
  for(Face_index f : faces(fit.domain)) {
    std::complex<double> sum = 0;
    double mx = 0;
    for(auto h : halfedges_around_face(halfedge(f, fit.domain), fit.domain)) {
      sum += fit.form(h);
      mx = (std::max)(mx, std::abs(fit.form(h)));
    }
    if(!(std::abs(sum) <= 1e-9 * mx)) singular[std::size_t(f)] = 1;
  }
  return singular;
}

// 5. a `Blended_hole_patch` for every hole where one is accepted (`o.blended_holes`; the reasons
// of the others in `it`), first, since their rings are faces where the spline is used. Returns
// the blend of every hole, or -1
template <int D>
std::vector<int> fill_blended_holes(Manifold_spline_fit<D>& fit, const Eigen::MatrixXd& P,
                                    const Manifold_spline_fitting_options& o, const std::vector<char>& in_spline,
                                    const Round_holes<D>& holes, Fitting_iteration& it)
{
  typedef Manifold_spline_fit<D> Fit;
  typedef typename Fit::Mesh Mesh;
  typedef typename Fit::Face_index Face_index;
  const int ncomp = holes.count;
  const std::vector<int>& comp = holes.component;
  std::vector<int> blend_of_comp(std::size_t(ncomp), -1);
  fit.blend_of_face.assign(num_faces(fit.domain), -1);
  Blended_hole_options bo = o.blend;
  bo.accuracy = 0.5 * o.tolerance * fit.scale;
  // the singular faces of every hole (its cone charts develop the 1-form on the others)
  const std::vector<char> singular =
    o.blended_holes ? blend_singular_faces(fit) : std::vector<char>(num_faces(fit.domain), 0);
  auto edge_vector = [&](typename Mesh::Halfedge_index h) { return fit.form(h); };
  for(int c = 0; c < ncomp && o.blended_holes; ++c) {
    auto usable = [&](Face_index g) {
      return in_spline[std::size_t(g)] && !fit.is_ghost(g) && fit.blend_of_face[std::size_t(g)] < 0;
    };
    std::vector<Face_index> core;
    for(Face_index f : holes.faces[std::size_t(c)])
      if(singular[std::size_t(f)]) core.push_back(f);
    // a hole around one cluster of one vertex (a simple zero) is charted around that vertex
    typename Mesh::Vertex_index cone_vertex = Mesh::null_vertex();
    int clusters_in_hole = 0;
    for(const auto& cl : fit.form.clusters) {
      bool inside = false;
      for(auto v : cl.vertices)
        for(Face_index f : faces_around_target(halfedge(v, fit.domain), fit.domain))
          inside = inside || (f != Mesh::null_face() && comp[std::size_t(f)] == c);
      if(!inside) continue;
      ++clusters_in_hole;
      if(cl.vertices.size() == 1 && cl.faces.empty()) cone_vertex = cl.vertices.front();
    }
    if(clusters_in_hole != 1) cone_vertex = Mesh::null_vertex();
    try {
      auto b = std::make_unique<typename Fit::Blend>(*fit.spline, holes.faces[std::size_t(c)], core, cone_vertex, usable,
                                                     edge_vector, fit.parameters, P, bo);
      blend_of_comp[std::size_t(c)] = int(fit.blends.size());
      for(Face_index f : faces(fit.domain))
        if(b->covers(f)) fit.blend_of_face[std::size_t(f)] = int(fit.blends.size());
      fit.blends.push_back(std::move(b));
    } catch(const Numerical_failure& e) {
      it.blend_failures.push_back(e.what());
    }
  }
  it.blended_holes = fit.blends.size();
  return blend_of_comp;
}

// 6a. the patch kept for one hole among its candidate holes and fairness weights (see
// `Manifold_spline_fitting_options::hole_fairness_choices` and `rounded_hole_candidates`), and which
// candidate it covers
template <int D>
std::unique_ptr<typename Manifold_spline_fit<D>::Patch>
best_hole_patch(const Manifold_spline_fit<D>& fit, const Eigen::MatrixXd& P, const Manifold_spline_fitting_options& o,
                const std::vector<std::vector<typename Manifold_spline_fit<D>::Face_index>>& candidates,
                const std::vector<double>& weights, const std::vector<double>& data_weights, Hole_filling_options& ho,
                std::size_t& chosen_candidate)
{
  typedef Manifold_spline_fit<D> Fit;
  typedef typename Fit::Face_index Face_index;
  std::unique_ptr<typename Fit::Patch> chosen;
  chosen_candidate = 0;
  bool chosen_meets = false;
  double gap_limit = std::numeric_limits<double>::infinity();
  for(std::size_t ci = 0; ci < candidates.size(); ++ci) {
    if(ci == 1 && chosen)
      gap_limit = (std::max)(1.25 * chosen->report().position_gap_max, 0.1 * o.tolerance * fit.scale);
    std::vector<char> complete = fit.complete;
    for(Face_index f : candidates[ci]) {
      const long t = fit.spline->domain_triangle(f);
      if(t >= 0) complete[std::size_t(t)] = 0;
    }
    for(std::size_t k = 0; k < weights.size(); ++k) {
      ho.fairness = weights[k];
      std::unique_ptr<typename Fit::Patch> p;
      try {
        p = std::make_unique<typename Fit::Patch>(*fit.spline, candidates[ci], complete, fit.parameters, P, ho, data_weights);
      } catch(const Numerical_failure&) {
        if(ci + 1 == candidates.size() && k + 1 == weights.size() && !chosen) throw;
        continue;
      }
      const auto& r = p->report();
      const bool meets = r.data_max <= o.tolerance * fit.scale;
      // a rounded hole only where its largest position gap stays about that of the hole itself
      // (measured on the head: a rounded hole with the smaller fold and the smaller data error but
      // a gap of 1.7e-2 of the diagonal, against 3.6e-4)
      if(ci > 0 && r.position_gap_max > gap_limit) continue;
      // among the patches that meet the tolerance inside: the same hole by the mean normal
      // deviation along its boundary, another candidate hole by the largest deviation (a fold)
      bool better = !chosen || (meets && !chosen_meets);
      if(!better && meets == chosen_meets) {
        const auto& q = chosen->report();
        if(!meets) better = r.data_max < q.data_max;
        else if(ci == chosen_candidate) better = r.normal_deviation_mean_deg < q.normal_deviation_mean_deg;
        else better = r.normal_deviation_max_deg < q.normal_deviation_max_deg;
      }
      if(better) {
        chosen = std::move(p);
        chosen_meets = meets;
        chosen_candidate = ci;
      }
    }
  }
  return chosen;
}

// 6. a `Hole_patch` with boundary constraints for every hole without a blend; the notches of a
// rounded hole that is kept join it (in `in_spline`, `holes.component` and `fit.complete`).
// Returns the patch of every hole, or -1
template <int D>
std::vector<int> fill_constrained_holes(Manifold_spline_fit<D>& fit, const Eigen::MatrixXd& P,
                                        const Manifold_spline_fitting_options& o, const std::vector<double>& data_weights,
                                        const std::vector<int>& blend_of_comp, std::vector<char>& in_spline,
                                        Round_holes<D>& holes, Fitting_iteration& it)
{
  typedef Manifold_spline_fit<D> Fit;
  typedef typename Fit::Face_index Face_index;
  const int ncomp = holes.count;
  std::vector<int>& comp = holes.component;
  const std::vector<std::vector<Face_index>>& hole_faces = holes.faces;
  std::vector<int> patch_of_comp(std::size_t(ncomp), -1);
  Hole_filling_options ho = o.holes;
  ho.seed = o.seed;
  // per hole, the fairness weight among `hole_fairness_choices` whose patch meets the tolerance at
  // the data inside with the smallest mean normal deviation along the boundary (else the one with the
  // smallest data error): the weight that keeps the patch from folding depends on how many data
  // points the hole holds and how well the spline around it fits them
  std::vector<double> weights = o.hole_fairness_choices;
  if(weights.empty()) weights.push_back(o.holes.fairness);
  for(int c = 0; c < ncomp; ++c) {
    if(blend_of_comp[std::size_t(c)] >= 0) continue;
    // candidate holes: the component, and (see `rounded_hole_candidates`) the component with the
    // notches of its boundary filled
    std::vector<std::vector<Face_index>> candidates{hole_faces[std::size_t(c)]};
    if(o.rounded_hole_candidates) {
      std::vector<Face_index> notches = internal::hole_notches(fit, in_spline, comp, c);
      if(!notches.empty()) {
        candidates.push_back(hole_faces[std::size_t(c)]);
        candidates.back().insert(candidates.back().end(), notches.begin(), notches.end());
      }
    }
    std::size_t chosen_candidate = 0;
    std::unique_ptr<typename Fit::Patch> chosen =
      best_hole_patch(fit, P, o, candidates, weights, data_weights, ho, chosen_candidate);
    if(chosen_candidate > 0) { // the notches join the hole: the patch is used there
      for(std::size_t j = hole_faces[std::size_t(c)].size(); j < candidates[chosen_candidate].size(); ++j) {
        const Face_index f = candidates[chosen_candidate][j];
        fit.complete[std::size_t(fit.spline->domain_triangle(f))] = 0;
        in_spline[std::size_t(f)] = 0;
        comp[std::size_t(f)] = c;
      }
      it.rounded_holes += 1;
      it.notch_faces += candidates[chosen_candidate].size() - hole_faces[std::size_t(c)].size();
    }
    it.hole_fairness.push_back(chosen->fairness());
    patch_of_comp[std::size_t(c)] = int(fit.patches.size());
    fit.patches.push_back(std::move(chosen));
  }
  return patch_of_comp;
}

// 7. the error at every data point against the complete surface (`fit.errors`, and the relative
// max error at the points on the input's faces); returns those at the input's vertices
template <int D>
Round_errors measure_round_errors(Manifold_spline_fit<D>& fit, const Eigen::MatrixXd& P, const Main_fit_data<D>& main,
                                  const Least_squares_report& lsr, const std::vector<char>& in_spline,
                                  const Round_holes<D>& holes, const std::vector<int>& blend_of_comp,
                                  const std::vector<int>& patch_of_comp, Fitting_iteration& it)
{
  typedef Manifold_spline_fit<D> Fit;
  const int ncomp = holes.count;
  const std::vector<int>& comp = holes.component;
  const auto& ps = main.parameters;
  const auto& main_ids = main.ids;
  fit.errors.assign(fit.parameters.size(), 0);
  double sq = 0, mx = 0, mxs = 0, mxh = 0;
  // the least squares measured the spline at its samples already (final parameters and control points)
  for(std::size_t k = 0; k < main_ids.size(); ++k) {
    if(!in_spline[std::size_t(ps[k].first)] || fit.blend_of(ps[k].first)) continue; // measured below
    fit.errors[main_ids[k]] = lsr.errors[k];
    if(main_ids[k] < fit.input_vertices) mxs = (std::max)(mxs, lsr.errors[k]);
  }
  // the points of the blend rings, where the surface is the blend
  for(std::size_t i = 0; i < fit.parameters.size(); ++i) {
    const auto& s = fit.parameters[i];
    const auto* b = fit.blend_of(s.first);
    if(!b || comp[std::size_t(s.first)] >= 0) continue; // the holes below
    fit.errors[i] = (b->evaluate(s.first, s.second) - typename Fit::Value(P.row(Eigen::Index(i)).transpose())).norm();
    if(i < fit.input_vertices) (b->is_hole(s.first) ? mxh : mxs) = (std::max)(b->is_hole(s.first) ? mxh : mxs, fit.errors[i]);
  }
  // the data points of every hole, notches included
  std::vector<std::vector<std::size_t>> hole_ids((std::size_t(ncomp)));
  for(std::size_t i = 0; i < fit.parameters.size(); ++i) {
    const int c = comp[std::size_t(fit.parameters[i].first)];
    if(c >= 0) hole_ids[std::size_t(c)].push_back(i);
  }
  for(int c = 0; c < ncomp; ++c)
    for(std::size_t i : hole_ids[std::size_t(c)]) {
      const auto& s = fit.parameters[i];
      const int bi = blend_of_comp[std::size_t(c)];
      const typename Fit::Value v = bi >= 0 ? fit.blends[std::size_t(bi)]->evaluate(s.first, s.second)
                                            : typename Fit::Value(fit.patches[std::size_t(patch_of_comp[std::size_t(c)])]
                                                                    ->evaluate(s.first, s.second, 0).value);
      const double e = (v - typename Fit::Value(P.row(Eigen::Index(i)).transpose())).norm();
      fit.errors[i] = e;
      if(i < fit.input_vertices) mxh = (std::max)(mxh, e);
    }
  // the reported errors are those at the input's vertices; the points on its faces apart
  double mx_samples = 0;
  for(std::size_t i = 0; i < fit.errors.size(); ++i) {
    const double e = fit.errors[i];
    if(i >= fit.input_vertices) {
      mx_samples = (std::max)(mx_samples, e);
      continue;
    }
    sq += e * e;
    mx = (std::max)(mx, e);
  }
  it.face_sample_max_error = fit.face_sample_max_error = mx_samples / fit.scale;
  Round_errors errors;
  errors.sum_of_squares = sq;
  errors.max = mx;
  errors.spline_max = mxs;
  errors.hole_max = mxh;
  return errors;
}

// 8. the relative errors of the fit and the record of the round: sizes, hole patch measurements
template <int D>
void record_round(Manifold_spline_fit<D>& fit, const Round_errors& errors, Fitting_iteration& it)
{
  fit.rms_error = std::sqrt(errors.sum_of_squares / double(fit.input_vertices)) / fit.scale;
  fit.max_error = errors.max / fit.scale;
  it.domain_faces = num_faces(fit.domain);
  it.domain_triangles = fit.spline->number_of_triangles();
  it.control_points = fit.spline->number_of_control_points();
  it.hole_patches = fit.patches.size() + fit.blends.size();
  for(const auto& p : fit.patches) {
    it.hole_control_points += p->report().control_points;
    it.hole_position_gap_max = (std::max)(it.hole_position_gap_max, p->report().position_gap_max / fit.scale);
    it.hole_normal_deviation_max_deg = (std::max)(it.hole_normal_deviation_max_deg, p->report().normal_deviation_max_deg);
  }
  for(const auto& p : fit.blends) {
    const auto& r = p->report();
    it.hole_control_points += r.control_points;
    it.hole_position_gap_max = (std::max)(it.hole_position_gap_max, r.position_gap_max / fit.scale);
    it.hole_normal_deviation_max_deg = (std::max)(it.hole_normal_deviation_max_deg, r.normal_deviation_max_deg);
    it.hole_fold_triangles += r.fold_triangles;
  }
  it.rms_error = fit.rms_error;
  it.max_error = fit.max_error;
  it.spline_max_error = errors.spline_max / fit.scale;
  it.hole_max_error = errors.hole_max / fit.scale;
}

// One fitting round on the current domain of `fit` (its parameters and form), the steps above in
// order; the seconds of every stage are added to `timings`.
template <int D>
void fit_round(Manifold_spline_fit<D>& fit, const Eigen::MatrixXd& P, const Manifold_spline_fitting_options& o,
               double surface_area, Fitting_iteration& it, std::map<std::string, double>& timings)
{
  auto say = [&](const std::string& s) { if(o.progress) o.progress(s); };
  auto t0 = std::chrono::steady_clock::now();
  auto stage = [&](const char* name) {
    const auto t = std::chrono::steady_clock::now();
    timings[name] += seconds_between(t0, t);
    t0 = t;
  };
  fit.blends.clear();
  fit.blend_of_face.clear();
  fit.patches.clear();
  fit.spline.reset();
  fit.atlas.reset();
  One_form_atlas_options ao;
  fit.atlas = make_one_form_atlas(fit.domain, fit.form, fit.form.clusters, ao);
  stage("atlas");
  const std::vector<char> basis_complete = make_spline_space(fit, o, ao);
  std::vector<char> in_spline = spline_faces(fit);
  stage("spline_space");
  Main_fit_data<D> main = main_fit_data(fit, P, o);
  const Least_squares_report lsr = fit_main_spline(fit, main, basis_complete, o, surface_area, stage, say);
  stage("least_squares");
  Round_holes<D> holes = hole_components(fit, in_spline);
  const std::vector<int> blend_of_comp = fill_blended_holes(fit, P, o, in_spline, holes, it);
  const std::vector<int> patch_of_comp =
    fill_constrained_holes(fit, P, o, main.data_weights, blend_of_comp, in_spline, holes, it);
  stage("hole_filling");
  const Round_errors errors = measure_round_errors(fit, P, main, lsr, in_spline, holes, blend_of_comp, patch_of_comp, it);
  stage("errors");
  record_round(fit, errors, it);
}

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif
