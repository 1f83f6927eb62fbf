// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_MANIFOLD_SPLINE_FIT_H
#define CGAL_MANIFOLD_SPLINES_MANIFOLD_SPLINE_FIT_H

/// \file Manifold_spline_fit.h
/// What `fit_manifold_spline()` (Manifold_spline_fitting.h) takes and returns: its options, the
/// record of a refinement round, the fitted complete surface (spline and hole patches) with its
/// evaluation, and the watertight tessellation of that surface. Enough for code that handles a fit
/// without running the pipeline.

#include <CGAL/Manifold_splines/Affine_atlas.h>
#include <CGAL/Manifold_splines/Affine_atlas_traits.h>
#include <CGAL/Manifold_splines/Atlas_form.h>
#include <CGAL/Manifold_splines/Blended_hole_patch.h>
#include <CGAL/Manifold_splines/Boundary_collar.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Hole_filling.h>
#include <CGAL/Manifold_splines/Spline_fitting.h>
#include <CGAL/Manifold_splines/Tessellation.h>
#include <CGAL/Manifold_splines/Triangular_bspline_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {


/// \ingroup PkgManifoldSplinesRef
/// Options of `fit_manifold_spline()`. The defaults are those of `manifold_splines fit --help`.
struct Manifold_spline_fitting_options
{
  int degree = 3;                        ///< spline degree
  /// target: max error <= tolerance x (bounding-box diagonal for surfaces, value range for fields)
  double tolerance = 5e-3;
  std::size_t max_control_points = 12000; ///< budget of the refinement (spline plus hole patches not counted)
  std::size_t domain_faces = 1000;       ///< faces of the initial spline domain
  double fairness = 1e-9;                ///< \f$\hat\lambda\f$ (see `fit_spline_least_squares()`)
  int parameter_corrections = 3;         ///< Gauss-Newton rounds per fit (surfaces)
  double tikhonov = 1e-10;               ///< see `Least_squares_options::tikhonov`
  int max_refinements = 8;               ///< refinement rounds at most
  std::uint64_t seed = 1;                ///< seed of the knot clouds
  /// how the control points of the spline are shared among its DMS basis functions
  Control_point_layout layout = Control_point_layout::SHARED_CONTROL_NET;
  /// options of the hole patches; their fairness weight is separate: a patch has more control points
  /// per data point than the spline (one per triangle and multi-index) and needs more of it
  Hole_filling_options holes;
  /// fairness weights tried for every hole patch (`holes.fairness` is ignored unless this is empty):
  /// the patch whose data inside meet the tolerance with the smallest mean normal deviation along the hole
  /// boundary is kept, else the one with the smallest data error
  std::vector<double> hole_fairness_choices{1e-9, 1e-8, 1e-7, 1e-6, 1e-5};
  /// whether every hole is first tried with a `Blended_hole_patch` (a local surface over the cone
  /// chart of its singular point, blended with the spline on a ring of faces: smooth by
  /// construction), kept only where it meets the accuracy without folds, a `Hole_patch` with
  /// boundary constraints otherwise (`Fitting_iteration::blend_failures` says why). Off by default:
  /// on the shipped meshes the blend annulus is still too thin or the local surface misses the
  /// accuracy at most holes (see the benchmark README)
  bool blended_holes = false;
  /// options of the blended hole patches (`accuracy` is set from the tolerance)
  Blended_hole_options blend;
  /// rings of ghost faces glued along the boundary of an open surface (`add_boundary_collar()`),
  /// so that the spline basis is complete up to the boundary
  int collar_rings = 1;
  /// faces whose image under the atlas form has an angle with sine below this are added to the
  /// singular cluster they touch (or form one; the hole patches cover them): near a zero of the
  /// form the development squashes faces, and knot clouds as small as such a sliver's inradius
  /// are below the resolution of the coordinates
  double min_chart_angle_sine = 1e-3;
  /// when the atlas or a hole patch of the initial domain fails (`Numerical_failure`), the whole fit
  /// is retried this many times with 1.3 times as many domain faces, within `max_control_points`
  int domain_retries = 4;
  /// handles thinner than the spline basis and the hole patches need (a tunnel a few edges around,
  /// common in scans): when the atlas or a hole patch fails at every initial domain size (see
  /// `domain_retries`), the fit starts again from `domain_faces` with them refined, and then from
  /// coarser domains (1/1.3 times the faces, `domain_retries` times, so that the refined handles fit
  /// in the budget): while a homology generator of the domain (short generators)
  /// has fewer edges than this, the faces within one ring of its vertices are split 1 -> 4 (red-green),
  /// at most `handle_refinement_rounds` times; 0 turns it off
  int min_handle_loop_edges = 16;
  int handle_refinement_rounds = 3; ///< see `min_handle_loop_edges`
  /// a coarse input, with fewer vertices than this many per control point of the initial spline
  /// (estimated from its domain), leaves most control points to the fairness term, and the spline
  /// ripples between the vertices (measured on a 231-vertex double torus: gaps of 0.15 of the
  /// diagonal between spline and hole patch). Points on the input's faces (the interior points of a
  /// barycentric lattice, values interpolated linearly) then join the data of the fit, as many per
  /// face as this ratio needs (at most 45). The errors reported and refined on stay those at the
  /// input's vertices; `Manifold_spline_fit::face_sample_max_error` is the error at these points.
  /// 0 turns it off
  double min_data_per_control_point = 1;
  /// weight of those points in the least squares (the vertices weigh 1)
  double face_sample_weight = 0.1;
  /// every hole is also patched with the notches of its boundary filled (faces with two edges on the
  /// hole, or at a corner where the hole holds more than half of the faces; two passes): the patch
  /// whose data inside meet the tolerance with the smaller largest normal deviation along the
  /// boundary is kept (the sharp corners of a hole boundary are where the patches fold)
  bool rounded_hole_candidates = true;
  /// called with a one-line message at every stage (e.g. to print progress)
  std::function<void(const std::string&)> progress;
};

/// \ingroup PkgManifoldSplinesRef
/// One round of the adaptive refinement.
struct Fitting_iteration
{
  /// \var std::size_t domain_faces
  /// faces of the spline domain (ghost faces of the boundary collar included)
  /// \var std::size_t domain_triangles
  /// domain triangles of the spline (faces outside the singular neighbourhoods)
  /// \var std::size_t control_points
  /// control points of the spline
  /// \var std::size_t hole_patches
  /// hole patches, constrained and blended
  std::size_t domain_faces = 0, domain_triangles = 0, control_points = 0, hole_patches = 0;
  std::size_t hole_control_points = 0;   ///< control points of all hole patches (blends' local surfaces included)
  /// \var double rms_error
  /// relative (to the diagonal or the value range) RMS error at the input's vertices
  double rms_error = 0, max_error = 0;   ///< relative max error at the input's vertices
  /// \var double spline_max_error
  /// relative max error at the input's vertices evaluated on the spline (blend rings included)
  double spline_max_error = 0, hole_max_error = 0; ///< the same on the hole patches (blends' holes included)
  /// relative max error at the points on the input's faces added to the data of a coarse input
  /// (`Manifold_spline_fitting_options::min_data_per_control_point`; 0 without them)
  double face_sample_max_error = 0;
  /// \var double hole_position_gap_max
  /// largest position gap along the boundaries of the hole patches and blend regions, relative
  double hole_position_gap_max = 0, hole_normal_deviation_max_deg = 0; ///< largest normal angle there, degrees
  std::vector<double> hole_fairness;     ///< the fairness weight chosen for every constrained hole patch
  /// holes filled by a `Blended_hole_patch`, and the reasons of the others (one per hole)
  std::size_t blended_holes = 0;
  /// the reason of every hole where the `Blended_hole_patch` was refused (empty unless
  /// `Manifold_spline_fitting_options::blended_holes`)
  std::vector<std::string> blend_failures;
  std::size_t hole_fold_triangles = 0;   ///< fold triangles of the blended patches' tessellations
  std::size_t refined_faces = 0;         ///< faces marked for refinement after this round
  /// \var std::size_t rounded_holes
  /// holes patched with their notches filled (`Manifold_spline_fitting_options::rounded_hole_candidates`)
  /// \var std::size_t notch_faces
  /// notch faces added to those holes, in all
  std::size_t rounded_holes = 0, notch_faces = 0;
  double seconds = 0;                    ///< wall-clock time of the round (fit and error measurement)
};

/// \ingroup PkgManifoldSplinesRef
///
/// A fitted manifold spline with its hole patches: the complete surface (or field). Owns the
/// domain mesh, the 1-form, the atlas, the spline and the patches.
template <int Dimension>
class Manifold_spline_fit
{
public:
  /// the kernel of the domain mesh
  typedef CGAL::Epick Kernel;
  /// the type of the spline domain
  typedef CGAL::Surface_mesh<Kernel::Point_3> Mesh;
  /// a face of the domain
  typedef Mesh::Face_index Face_index;
  /// the atlas of the domain (charts from the 1-form)
  typedef CGAL::Affine_atlas<Mesh, CGAL::Affine_atlas_traits<>> Atlas;
  /// the manifold spline, with values of dimension `Dimension`
  typedef CGAL::Triangular_bspline_3<Mesh, Atlas, Dimension> Spline;
  /// a hole patch with boundary constraints
  typedef Hole_patch<Spline> Patch;
  /// a hole patch blended with the spline
  typedef Blended_hole_patch<Spline> Blend;
  /// a value of the surface (or field)
  typedef typename Spline::Value Value;

  /// \name Results
  /// @{
  Mesh domain;                           ///< the (refined) spline domain
  Atlas_form<Mesh> form;                 ///< its 1-form and singular clusters
  std::unique_ptr<Atlas> atlas;          ///< the atlas of `domain` made from `form`
  std::unique_ptr<Spline> spline;        ///< the fitted spline over `atlas`
  std::vector<std::unique_ptr<Patch>> patches; ///< one per hole filled with boundary constraints
  std::vector<std::unique_ptr<Blend>> blends;   ///< one per hole filled by blending
  /// per domain face: the blend whose region (hole and ring) holds it, or -1
  std::vector<int> blend_of_face;
  std::vector<char> complete;            ///< per domain triangle: the spline is used there
  /// per domain face: a ghost face of the boundary collar (open surfaces), not part of the surface
  std::vector<char> ghost;
  Boundary_collar_report collar;         ///< the collar of an open surface (0 rings when closed)
  /// of every data point: the input's vertices (in `vertices(input)` order), then the points on
  /// its faces added for a coarse input (see `face_samples_per_face`)
  std::vector<Surface_parameter<Face_index>> parameters;
  std::vector<double> errors;            ///< absolute error of every data point
  std::size_t input_vertices = 0;        ///< data points that are input vertices (the first ones)
  /// points on every input face added to the data (`Manifold_spline_fitting_options::min_data_per_control_point`)
  std::size_t face_samples_per_face = 0;
  double face_sample_max_error = 0;      ///< relative max error at those points (0 without them)
  double scale = 1;                      ///< the diagonal (surfaces) or value range (fields)
  /// rounds of the local refinement repair of the initial domain (`refine_until_zeros_are_valid()`;
  /// 0 when the simplified domain already had valid zeros)
  int domain_refinement_rounds = 0;
  /// spurious zero clusters (multiplicity <= 0) the local refinement left: removed from the atlas
  /// and filled by patches like the singular neighbourhoods
  std::size_t spurious_clusters_as_holes = 0;
  /// faces outside the clusters whose developed image is a sliver (see
  /// `Manifold_spline_fitting_options::min_chart_angle_sine`): added to the clusters they touch
  std::size_t chart_slivers_in_clusters = 0;
  /// rounds of the thin-handle refinement of the initial domain (`min_handle_loop_edges`)
  int handle_refinement_rounds = 0;
  /// fits of the whole pipeline made (1 + retries with finer initial domains, see `domain_retries`)
  int domain_attempts = 1;
  /// \var double rms_error
  /// relative RMS error at the input's vertices
  double rms_error = 0, max_error = 0;   ///< relative max error at the input's vertices
  bool tolerance_met = false;            ///< whether `max_error` is within the tolerance
  /// every completed round of the refinement, in order (the rounds after the kept one included)
  std::vector<Fitting_iteration> history;
  std::map<std::string, double> timings_s; ///< seconds per stage, summed over the rounds
  /// @}

  /// whether `f` is a ghost face of the boundary collar
  bool is_ghost(Face_index f) const { return std::size_t(f) < ghost.size() && ghost[std::size_t(f)] != 0; }
  /// the blend whose region (hole or ring) holds face `f`, or null
  const Blend* blend_of(Face_index f) const
  {
    const std::size_t i = std::size_t(f);
    return i < blend_of_face.size() && blend_of_face[i] >= 0 ? blends[std::size_t(blend_of_face[i])].get() : nullptr;
  }
  /// the constrained patch covering face `f`, or null for a face where the spline is used or a
  /// face of a blend's region
  const Patch* patch_of(Face_index f) const
  {
    if(is_ghost(f)) throw Invalid_input("Manifold_spline_fit: face " + std::to_string(std::size_t(f)) +
                                        " is a ghost face of the boundary collar, not a face of the surface");
    if(blend_of(f)) return nullptr;
    const long t = spline->domain_triangle(f);
    if(t >= 0 && complete[std::size_t(t)]) return nullptr;
    for(const auto& p : patches)
      if(p->covers(f)) return p.get();
    throw Numerical_failure("Manifold_spline_fit: face " + std::to_string(std::size_t(f)) + " is covered by nothing");
  }
  /// the hole region holding face `f`: `k` for `patches[k]`, `patches.size() + k` for `blends[k]`,
  /// -1 for a face where the spline alone is used
  long hole_region(Face_index f) const
  {
    if(blend_of(f)) return long(patches.size()) + blend_of_face[std::size_t(f)];
    const Patch* p = patch_of(f);
    for(std::size_t k = 0; p && k < patches.size(); ++k)
      if(patches[k].get() == p) return long(k);
    return -1;
  }
  /// The complete surface at the domain point `(f, b)`. A point on an edge or vertex shared by
  /// several faces is evaluated in the one of highest rank (spline alone, blend ring, hole), so that
  /// the tessellation is watertight whatever face a point is reached from.
  Value evaluate(Face_index f, const std::array<double, 3>& b) const
  {
    int zeros = 0, nz = -1;
    for(int k = 0; k < 3; ++k)
      if(b[k] == 0) ++zeros;
      else nz = k;
    const Mesh& tm = domain;
    std::array<Mesh::Vertex_index, 3> vs;
    {
      int m = 0;
      for(auto v : internal::face_corners(f, tm)) vs[m++] = v;
    }
    auto in_face = [&](Face_index g) {
      std::array<double, 3> bg{{0, 0, 0}};
      int m = 0;
      for(auto v : internal::face_corners(g, tm)) {
        for(int k = 0; k < 3; ++k)
          if(vs[k] == v) bg[m] = b[k];
        ++m;
      }
      return bg;
    };
    Face_index best = f;
    int best_rank = rank(f);
    auto consider = [&](Face_index g) {
      const int r = rank(g);
      if(r > best_rank) {
        best = g;
        best_rank = r;
      }
    };
    if(zeros == 1) {
      int k = 0;
      while(b[k] != 0) ++k;
      auto h = halfedge(f, tm);
      for(int m = 0; m < (k + 1) % 3; ++m) h = next(h, tm);
      consider(face(opposite(h, tm), tm));
    } else if(zeros == 2) {
      for(Face_index g : faces_around_target(halfedge(vs[nz], tm), tm)) consider(g);
    }
    return evaluate_in(best, best == f ? b : in_face(best));
  }
  /// control points of the spline plus those of the hole patches
  std::size_t total_control_points() const
  {
    std::size_t n = spline->number_of_control_points();
    for(const auto& p : patches) n += p->report().control_points;
    for(const auto& p : blends) n += p->report().control_points;
    return n;
  }

private:
  // which of the faces sharing a point evaluates it: spline alone 2, blend ring 1, hole 0
  int rank(Face_index g) const
  {
    if(g == Mesh::null_face() || is_ghost(g)) return -1;
    if(const Blend* b = blend_of(g)) return b->is_hole(g) ? 0 : 1;
    const long t = spline->domain_triangle(g);
    return t >= 0 && complete[std::size_t(t)] ? 2 : 0;
  }
  Value evaluate_in(Face_index g, const std::array<double, 3>& b) const
  {
    if(const Blend* bl = blend_of(g)) return bl->evaluate(g, b);
    if(const Patch* p = patch_of(g)) return p->evaluate(g, b, 0).value;
    return spline->evaluate(g, b, 0).value;
  }
};

/// \ingroup PkgManifoldSplinesRef
/// An upper bound of the faces of the domain `fit_manifold_spline()` returns for an input of
/// `input_faces` faces: the initial domain (`options.domain_faces`, or the input), grown at most
/// fourfold per refinement round and not beyond what `options.max_control_points` allows. Lets a
/// caller bound what depends on the final domain, such as its tessellation, before fitting.
inline std::size_t max_fitted_domain_faces(std::size_t input_faces, const Manifold_spline_fitting_options& options)
{
  const std::size_t initial =
    options.domain_faces == 0 || options.domain_faces >= input_faces ? input_faces : options.domain_faces;
  std::size_t grown = initial;
  for(int r = 0; r < options.max_refinements && grown < (std::numeric_limits<std::size_t>::max)() / 4; ++r) grown *= 4;
  // control points per face of a closed shared-layout domain (V = F/2, E = 3F/2)
  const int n = options.degree;
  const double per_face = 0.5 + 1.5 * (n - 1) + 0.5 * (n - 1) * (n - 2);
  const double budget = double(options.max_control_points) / per_face;
  const double bound = (std::min)(double(grown), (std::max)(double(initial), budget));
  return std::size_t(bound);
}

/// \ingroup PkgManifoldSplinesRef
/// A watertight tessellation of a fitted complete surface (or field): every face of the domain,
/// singular neighbourhoods included, split into `density`² triangles with shared lattice points
/// (`uniform_tessellation_samples()`), evaluated by `Manifold_spline_fit::evaluate()`. The
/// tessellation has the topology of the domain: a closed domain gives a closed manifold mesh of
/// the same genus. `region[i]` is -1 where the spline is used and the patch index elsewhere.
template <int D>
struct Complete_tessellation
{
  Tessellation_samples lattice;          ///< `first` of each sample: index of the face among the surface faces (`faces(domain)` minus the ghost faces)
  Eigen::MatrixXd values;                ///< one row per lattice point
  Eigen::MatrixXd domain_points;         ///< the lattice points on the piecewise-linear domain
  /// per lattice point: `Manifold_spline_fit::hole_region()` of its face (-1 where the spline alone is used)
  std::vector<std::int32_t> region;
  /// index in `faces(domain)` of every tessellated face (the lattice's triangle index runs over these)
  std::vector<std::size_t> surface_faces;
  /// boundary edges of the surface (domain edges between a surface face and a ghost face or none):
  /// a crack-free tessellation has `density` times as many boundary edges
  std::size_t surface_boundary_edges = 0;
};

/// \ingroup PkgManifoldSplinesRef
/// Tessellates `fit` at `density` subdivisions per domain edge (see `Complete_tessellation`).
template <int D>
Complete_tessellation<D> tessellate_complete(const Manifold_spline_fit<D>& fit, int density)
{
  typedef typename Manifold_spline_fit<D>::Face_index Face_index;
  Complete_tessellation<D> out;
  std::vector<std::array<std::size_t, 3>> tris;
  std::vector<Face_index> surface_faces;
  for(auto f : faces(fit.domain)) {
    if(fit.is_ghost(f)) continue;
    surface_faces.push_back(f);
    std::array<std::size_t, 3> t;
    int m = 0;
    for(auto v : internal::face_corners(f, fit.domain)) t[m++] = std::size_t(v);
    tris.push_back(t);
  }
  out.lattice = uniform_tessellation_samples(tris, density);
  for(Face_index f : surface_faces) {
    out.surface_faces.push_back(std::size_t(f));
    for(auto h : halfedges_around_face(halfedge(f, fit.domain), fit.domain)) {
      const Face_index g = face(opposite(h, fit.domain), fit.domain);
      if(g == Manifold_spline_fit<D>::Mesh::null_face() || fit.is_ghost(g)) ++out.surface_boundary_edges;
    }
  }
  const Eigen::Index n = Eigen::Index(out.lattice.samples.size());
  out.values.resize(n, D);
  out.domain_points.resize(n, 3);
  out.region.assign(std::size_t(n), -1);
  for(Eigen::Index i = 0; i < n; ++i) {
    const auto& s = out.lattice.samples[std::size_t(i)];
    const Face_index f = surface_faces[s.first];
    out.values.row(i) = fit.evaluate(f, s.second).transpose();
    out.region[std::size_t(i)] = std::int32_t(fit.hole_region(f));
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    int m = 0;
    for(auto v : internal::face_corners(f, fit.domain)) {
      const auto& x = fit.domain.point(v);
      q += s.second[m++] * Eigen::Vector3d(x.x(), x.y(), x.z());
    }
    out.domain_points.row(i) = q.transpose();
  }
  return out;
}

/// \ingroup PkgManifoldSplinesRef
/// Euler characteristic and number of boundary edges (edges of one triangle) of `triangles` over
/// `vertices` shared points: a watertight tessellation has no boundary edge, and a closed one of
/// genus \f$g\f$ has Euler characteristic \f$2 - 2g\f$.
inline std::pair<long, std::size_t> triangle_soup_topology(std::size_t vertices,
                                                           const std::vector<std::array<std::uint32_t, 3>>& triangles)
{
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> e;
  for(const auto& f : triangles)
    for(int k = 0; k < 3; ++k) ++e[std::minmax(f[k], f[(k + 1) % 3])];
  std::size_t border = 0;
  for(const auto& x : e) border += x.second == 1;
  return {long(vertices) - long(e.size()) + long(triangles.size()), border};
}

} // namespace Manifold_splines
} // namespace CGAL

#endif
