// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_MANIFOLD_SPLINE_FITTING_H
#define CGAL_MANIFOLD_SPLINES_MANIFOLD_SPLINE_FITTING_H

/// \file Manifold_spline_fitting.h
/// The whole fitting pipeline: a dense mesh of any topology (and optionally a field on it) ->
/// coarse spline domain -> 1-form atlas -> manifold spline fitted with fairness and parameter
/// correction -> hole patches -> adaptive refinement of the domain until the maximum error is within
/// the tolerance or the control-point budget is spent.

#include <CGAL/Manifold_splines/One_form_atlas.h>
#include <CGAL/Manifold_splines/Boundary_collar.h>
#include <CGAL/Manifold_splines/Coordinate_normalization.h>
#include <CGAL/Manifold_splines/Domain_refinement.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Blended_hole_patch.h>
#include <CGAL/Manifold_splines/Hole_filling.h>
#include <CGAL/Manifold_splines/Manifold_spline_pipeline.h>
#include <CGAL/Manifold_splines/One_form_refinement.h>
#include <CGAL/Manifold_splines/Spline_fitting.h>
#include <CGAL/Manifold_splines/Tessellation.h>
#include <CGAL/Manifold_splines/Triangular_bspline_3.h>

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

namespace internal {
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
} // namespace internal

namespace internal {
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

inline double seconds_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

// one fitting round on the current domain of `fit`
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

template <int D>
void fit_round(Manifold_spline_fit<D>& fit, const Eigen::MatrixXd& P, const Manifold_spline_fitting_options& o,
               double surface_area, Fitting_iteration& it, std::map<std::string, double>& timings)
{
  typedef Manifold_spline_fit<D> Fit;
  typedef typename Fit::Mesh Mesh;
  typedef typename Fit::Face_index Face_index;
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
  stage("spline_space");
  const std::size_t nf = num_faces(fit.domain);
  std::vector<char> in_spline(nf, 0);
  for(Face_index f : faces(fit.domain)) {
    const long t = fit.spline->domain_triangle(f);
    in_spline[std::size_t(f)] = t >= 0 && fit.complete[std::size_t(t)];
  }
  // Main fit on the data points of all domain triangles: on the triangles next to the holes the
  // basis is incomplete (the patch is used there), but their data still determine the control
  // points shared with the complete triangles (without them those control points are left to the
  // fairness term and the spline ripples along the hole boundary).
  std::vector<std::size_t> main_ids;
  for(std::size_t i = 0; i < fit.parameters.size(); ++i)
    if(fit.spline->domain_triangle(fit.parameters[i].first) >= 0) main_ids.push_back(i);
  if(main_ids.empty())
    throw Unsupported_configuration("fit_manifold_spline: no data point falls where the spline basis is complete");
  std::vector<Surface_parameter<Face_index>> ps;
  Eigen::MatrixXd Pm(Eigen::Index(main_ids.size()), D);
  for(std::size_t k = 0; k < main_ids.size(); ++k) {
    ps.push_back(fit.parameters[main_ids[k]]);
    Pm.row(Eigen::Index(k)) = P.row(Eigen::Index(main_ids[k]));
  }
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
  // the points on the faces of a coarse input weigh less than its vertices: they determine what the
  // vertices leave open, without trading the vertices for the flat faces
  std::vector<double> data_weights;
  if(fit.parameters.size() > fit.input_vertices) {
    data_weights.assign(fit.parameters.size(), o.face_sample_weight);
    std::fill(data_weights.begin(), data_weights.begin() + std::ptrdiff_t(fit.input_vertices), 1.0);
    for(std::size_t k = 0; k < main_ids.size(); ++k) lo.weights.push_back(data_weights[main_ids[k]]);
  }
  say("fit: " + std::to_string(fit.spline->number_of_control_points()) + " control points, " +
      std::to_string(main_ids.size()) + " data points on the spline");
  const Least_squares_report lsr = fit_spline_least_squares(*fit.spline, ps, Pm, K, surface_triangles, lo);
  for(std::size_t k = 0; k < main_ids.size(); ++k) fit.parameters[main_ids[k]] = ps[k];
  stage("least_squares");
  // holes: vertex-connected components of the faces where the spline is not used
  std::vector<int> comp(nf, -1);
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
  std::vector<std::vector<Face_index>> hole_faces((std::size_t(ncomp)));
  for(Face_index f : faces(fit.domain))
    if(comp[std::size_t(f)] >= 0) hole_faces[std::size_t(comp[std::size_t(f)])].push_back(f);
  Hole_filling_options ho = o.holes;
  ho.seed = o.seed;
  // per hole, the fairness weight among `hole_fairness_choices` whose patch meets the tolerance at
  // the data inside with the smallest mean normal deviation along the boundary (else the one with the
  // smallest data error): the weight that keeps the patch from folding depends on how many data
  // points the hole holds and how well the spline around it fits them
  std::vector<double> weights = o.hole_fairness_choices;
  if(weights.empty()) weights.push_back(o.holes.fairness);
  // blended patches first: their rings are faces where the spline is used, one region each
  std::vector<int> blend_of_comp(std::size_t(ncomp), -1), patch_of_comp(std::size_t(ncomp), -1);
  fit.blend_of_face.assign(nf, -1);
  Blended_hole_options bo = o.blend;
  bo.accuracy = 0.5 * o.tolerance * fit.scale;
  // the singular faces of every hole (its cone charts develop the 1-form on the others): the
  // clusters' faces and the faces around their vertices
  std::vector<char> singular(nf, 0);
  if(o.blended_holes) {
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
  }
  auto edge_vector = [&](typename Mesh::Halfedge_index h) { return fit.form(h); };
  for(int c = 0; c < ncomp && o.blended_holes; ++c) {
    auto usable = [&](Face_index g) {
      return in_spline[std::size_t(g)] && !fit.is_ghost(g) && fit.blend_of_face[std::size_t(g)] < 0;
    };
    std::vector<Face_index> core;
    for(Face_index f : hole_faces[std::size_t(c)])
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
      auto b = std::make_unique<typename Fit::Blend>(*fit.spline, hole_faces[std::size_t(c)], core, cone_vertex, usable, edge_vector,
                                                     fit.parameters, P, bo);
      blend_of_comp[std::size_t(c)] = int(fit.blends.size());
      for(Face_index f : faces(fit.domain))
        if(b->covers(f)) fit.blend_of_face[std::size_t(f)] = int(fit.blends.size());
      fit.blends.push_back(std::move(b));
    } catch(const Numerical_failure& e) {
      it.blend_failures.push_back(e.what());
    }
  }
  it.blended_holes = fit.blends.size();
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
    std::unique_ptr<typename Fit::Patch> chosen;
    std::size_t chosen_candidate = 0;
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
  // the data points of every hole, notches included
  std::vector<std::vector<std::size_t>> hole_ids((std::size_t(ncomp)));
  for(std::size_t i = 0; i < fit.parameters.size(); ++i) {
    const int c = comp[std::size_t(fit.parameters[i].first)];
    if(c >= 0) hole_ids[std::size_t(c)].push_back(i);
  }
  stage("hole_filling");
  // errors at all data points against the complete surface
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
  stage("errors");
  fit.rms_error = std::sqrt(sq / double(fit.input_vertices)) / fit.scale;
  fit.max_error = mx / fit.scale;
  it.domain_faces = nf;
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
  it.spline_max_error = mxs / fit.scale;
  it.hole_max_error = mxh / fit.scale;
}

// control points of a cubic-or-other shared-layout spline on `tm` minus nothing (an upper estimate)
inline std::size_t estimated_control_points(std::size_t V, std::size_t E, std::size_t F, int n, Control_point_layout l)
{
  if(l == Control_point_layout::FULL) return F * std::size_t((n + 1) * (n + 2) / 2);
  return V + std::size_t(n - 1) * E + std::size_t((n - 1) * (n - 2) / 2) * F;
}
} // namespace internal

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
template <int D, class FaceGraph>
std::unique_ptr<Manifold_spline_fit<D>> fit_manifold_spline_attempt(const FaceGraph& input, const Eigen::MatrixXd& P,
                                                                    const Manifold_spline_fitting_options& options,
                                                                    std::size_t domain_faces, bool refine_handles,
                                                                    const Coordinate_normalization& unit)
{
  typedef Manifold_spline_fit<D> Fit;
  typedef typename Fit::Mesh Mesh;
  typedef typename Fit::Face_index Face_index;
  const auto& o = options;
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
  CGAL::copy_face_graph(input, dense);
  internal::map_points(dense, [&](const std::array<double, 3>& p) { return unit.to_unit(p); });
  // the data points in `vertices(input)` order, the order of the rows of `P` (the copy may renumber)
  std::vector<typename Mesh::Point> points;
  for(auto v : vertices(input)) {
    const std::array<double, 3> q = unit.to_unit(coordinates_of(get(CGAL::vertex_point, input, v)));
    points.emplace_back(q[0], q[1], q[2]);
  }
  double area = 0;
  for(auto f : faces(dense)) area += internal::face_area_3(dense, f);
  auto fit = std::make_unique<Fit>();
  if(D == 3) {
    const auto bb = CGAL::bounding_box(points.begin(), points.end());
    fit->scale = std::sqrt(CGAL::squared_distance(bb.min(), bb.max()));
  } else {
    fit->scale = (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm();
  }
  if(!(fit->scale > 0)) throw Invalid_input("fit_manifold_spline: the data have zero extent; nothing to fit");
  say("domain: simplifying " + std::to_string(num_faces(dense)) + " faces to " + std::to_string(domain_faces));
  make_spline_domain(dense, domain_faces, fit->domain);
  if(refine_handles)
    internal::refine_thin_handles(fit->domain, o.min_handle_loop_edges, o.handle_refinement_rounds,
                                  fit->handle_refinement_rounds, say, [&](const Mesh& m) {
                                    // a fifth of the budget stays for the adaptive refinement
                                    return 5 * internal::estimated_control_points(num_vertices(m), num_edges(m),
                                                                                  num_faces(m), o.degree, o.layout) <=
                                           4 * o.max_control_points;
                                  });
  stage("domain");
  say("one-form: " + std::to_string(num_faces(fit->domain)) + " domain faces");
  try {
    fit->form = compute_atlas_form(fit->domain);
  } catch(const Numerical_failure& e) {
    // spurious zero clusters on a coarse closed domain: the local refinement repair refines the
    // domain around them (the refined mesh is a finer spline domain of the same surface)
    const Homology_basis<Mesh> hb(fit->domain);
    const bool double_cover = hb.number_of_boundary_loops() != 0 && !(hb.genus() == 0 && hb.number_of_boundary_loops() <= 2);
    if(!double_cover && (hb.number_of_boundary_loops() != 0 || hb.genus() < 1)) throw;
    say(std::string("one-form: ") + e.what() + "; refining the domain locally");
    Holomorphic_one_form_options ho;
    ho.throw_on_failed_zero_check = false;
    if(double_cover) {
      auto r = refine_double_cover_until_zeros_are_valid(fit->domain, ho);
      fit->spurious_clusters_as_holes = std::size_t(r.report.spurious_clusters_left());
      fit->domain = *r.mesh;
      Atlas_form<Mesh> af;
      af.genus = hb.genus();
      af.boundary_loops = hb.number_of_boundary_loops();
      internal::store_double_cover_form(fit->domain, *r.form, af);
      fit->form = std::move(af);
      fit->domain_refinement_rounds = r.report.refinement_rounds();
      say("one-form: " + r.report.summary());
    } else {
      // when spurious clusters remain, they are removed from the atlas like the zeros: the
      // developing map is not injective there, and the hole patches cover them
      auto r = refine_until_zeros_are_valid(fit->domain, ho);
      fit->spurious_clusters_as_holes = std::size_t(r.report.spurious_clusters_left());
      fit->domain = *r.mesh;
      Atlas_form<Mesh> af;
      af.route = "holomorphic";
      af.genus = hb.genus();
      internal::store_form(fit->domain, r.form->form(), af);
      af.clusters = zero_clusters_of(r.form->zeros());
      for(const Zero_cluster& z : r.form->zeros().clusters()) {
        af.zero_positions.push_back(z.position);
        af.zero_multiplicities.push_back(z.multiplicity);
      }
      fit->form = std::move(af);
      fit->domain_refinement_rounds = r.report.refinement_rounds();
      say("one-form: " + r.report.summary());
    }
  }
  if(fit->form.combinations_tried > 0)
    say("one-form: a zero neighbourhood of the chosen form is not a disk; " +
        std::string(fit->form.coefficients.empty() ? "no" : "the") + " alternative combination works (" +
        std::to_string(fit->form.combinations_tried) + " tried)");
  if(fit->form.boundary_loops > 0 && o.collar_rings > 0) {
    fit->collar = add_boundary_collar(fit->domain, fit->form, o.collar_rings, fit->ghost);
    say("collar: " + std::to_string(fit->collar.ghost_faces) + " ghost faces along the boundary (" +
        std::to_string(fit->collar.ghost_faces_in_clusters) + " of them in singular clusters)");
  }
  fit->ghost.resize(num_faces(fit->domain), 0);
  stage("one_form");
  // a coarse input: points on its faces join the data (see `min_data_per_control_point`)
  fit->input_vertices = points.size();
  Eigen::MatrixXd sampled_values;
  const Eigen::MatrixXd* values = &P;
  {
    const double cps = double(internal::estimated_control_points(num_vertices(fit->domain), num_edges(fit->domain),
                                                                 num_faces(fit->domain), o.degree, o.layout));
    const std::size_t nfi = std::size_t(num_faces(input));
    const double needed = o.min_data_per_control_point * cps;
    if(double(points.size()) < needed && nfi > 0) {
      // the interior points of the lattice of step 1/n on every face: (n-1)(n-2)/2 of them
      int n = 3;
      while(n < 11 && double(points.size()) + double(nfi) * double((n - 1) * (n - 2) / 2) < needed) ++n;
      fit->face_samples_per_face = internal::append_face_samples(input, P, n, points, sampled_values);
      values = &sampled_values;
      say("data: " + std::to_string(fit->input_vertices) + " vertices for about " + std::to_string(std::size_t(cps)) +
          " control points; " + std::to_string(fit->face_samples_per_face) + " points on every input face join them");
    }
  }
  {
    typedef CGAL::AABB_face_graph_triangle_primitive<Mesh> Primitive;
    typedef CGAL::AABB_tree<CGAL::AABB_traits<CGAL::Epick, Primitive>> Tree;
    std::vector<Face_index> surface_faces; // the data project onto the surface, not onto the collar
    for(Face_index f : faces(fit->domain))
      if(!fit->is_ghost(f)) surface_faces.push_back(f);
    Tree tree(surface_faces.begin(), surface_faces.end(), fit->domain);
    tree.accelerate_distance_queries();
    for(const auto& p : points) {
      const auto cp = tree.closest_point_and_primitive(p);
      const Face_index f = cp.second;
      std::array<CGAL::Epick::Point_3, 3> t;
      int m = 0;
      for(auto v : internal::face_corners(f, fit->domain)) t[m++] = fit->domain.point(v);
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
      fit->parameters.push_back({f, b});
    }
  }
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
    if(!best || fit->max_error < best->max_error) {
      // keep this round: move it out and continue from a copy of its domain, form and parameters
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
    best->history = hist;
    if(best->tolerance_met || round >= o.max_refinements) break;
    // refine; stop when the budget would be exceeded
    Mesh refined;
    Atlas_form<Mesh> refined_form;
    Domain_refinement_map map = refine_domain(fit->domain, fit->form, marked, refined, refined_form);
    auto estimate_of = [&](const Mesh& m) {
      return internal::estimated_control_points(num_vertices(m), num_edges(m), num_faces(m), o.degree, o.layout);
    };
    if(estimate_of(refined) > o.max_control_points) {
      // what is left of the budget goes to the faces with the largest errors: the largest number of
      // them (bisection) whose refinement stays within the budget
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
        Domain_refinement_map rm = refine_domain(fit->domain, fit->form, some, r, rf);
        if(estimate_of(r) <= o.max_control_points) {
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
        break;
      }
      say("refinement: the budget of " + std::to_string(o.max_control_points) + " control points allows " +
          std::to_string(lo) + " of the " + std::to_string(order.size()) + " faces above the tolerance (the worst)");
      refined = std::move(best_refined);
      refined_form = std::move(best_form);
      map = std::move(best_map);
    }
    for(auto& s : fit->parameters) {
      const auto np = map.map_point(std::size_t(s.first), s.second);
      s = {Face_index(np.first), np.second};
    }
    std::vector<char> ghost(map.parent.size(), 0);
    for(std::size_t f = 0; f < map.parent.size(); ++f) ghost[f] = fit->ghost[map.parent[f]];
    fit->ghost = std::move(ghost);
    fit->domain = std::move(refined);
    fit->form = std::move(refined_form);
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
