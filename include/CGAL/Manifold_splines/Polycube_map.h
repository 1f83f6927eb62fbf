// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_POLYCUBE_MAP_H
#define CGAL_MANIFOLD_SPLINES_POLYCUBE_MAP_H

/// \file Polycube_map.h
/// `CGAL::Manifold_splines::Polycube_map`: a bijective map f: M → P from a closed triangle mesh of any genus onto a
/// polycube P (a closed surface of axis-aligned unit squares), built automatically (per-face axis
/// labels, `Polycube_labeling.h`) or through a polycube the user gives (genus 0 through the sphere,
/// `internal/Polycube_sphere_route.h`; genus 1 through holomorphic 1-forms, `Polycube_torus_route.h`),
/// then deformation with fixed connectivity and exact snapping, lattice quantization and untangling
/// (`internal/Polycube_deformation.h`), and checks that prove the map bijective. It is a model of the concept `PolycubeMap`: P's faces are the charts of an affine
/// atlas whose transitions are translations and quarter turns (`Quarter_turn_affine_atlas_traits`),
/// with the polycube corners as its only extraordinary points (Wang, He, Li, Gu, Qin, "Polycube
/// splines", Computer-Aided Design 40(6), 2008).

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/Polycube_labeling.h>
#include <CGAL/Manifold_splines/internal/Exact_predicates_2.h>
#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>
#include <CGAL/Manifold_splines/internal/Polycube_deformation.h>
#include <CGAL/Manifold_splines/internal/Polycube_frames.h>
#include <CGAL/Manifold_splines/internal/Polycube_sphere_route.h>

#include <CGAL/Default.h>
#include <CGAL/Named_function_parameters.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesPolycube
/// Options of `Polycube_map`.
struct Polycube_map_options
{
  /// the automatic labeling (ignored when `labels` is given)
  Polycube_labeling_options labeling;
  /// one label 0..5 per face, in the order of `faces(tm)`; empty: automatic labeling
  std::vector<int> labels;
  /// a given polycube P for the sphere route (genus 0): its vertices and its faces (triangles or
  /// convex quadrilaterals, each in a plane orthogonal to an axis, oriented outward); empty: no P
  std::vector<std::array<double, 3>> polycube_points;
  /// the faces of the given P, as indices into `polycube_points` (see `polycube_points`)
  std::vector<std::vector<std::size_t>> polycube_faces;
  /// with P: pairs (vertex of M in the order of `vertices(tm)`, vertex of P) that the map must
  /// match; at least 3 (exact Möbius alignment for 3, least squares beyond)
  std::vector<std::pair<std::size_t, std::size_t>> landmarks;
  /// with a P of genus 1: the image on P of every vertex of M (order of `vertices(tm)`), with
  /// `labels`, as `prepare_polycube_torus_route()` (`Polycube_torus_route.h`) computes them
  std::vector<std::array<double, 3>> guide_points;
  /// when the automatic route fails at `labeling.compactness` (a labeling the repairs cannot make
  /// valid, boundary directions no polycube realizes, or a map that is not bijective), it is run
  /// again with the compactness multiplied by each factor in turn; the first bijective map is kept
  /// (empty: no retry)
  std::vector<double> compactness_retry_factors = {2., 4., 8., 0.5};
  /// when the automatic route fails in the input's axes at every compactness, and the bounding-box
  /// fallback does not apply (genus > 0, or the fallback is off), it runs in up to this many rotated
  /// frames, at `labeling.compactness` and twice that, the most axis-aligned frame first (area-weighted
  /// L1 norm of the normals); P's axes are then the frame's (`Polycube_map_report::axes`); 0: none
  int rotated_frames = 12;
  /// when the automatic route fails on a genus-0 mesh at every compactness, map it through its
  /// bounding box instead (the sphere route with P = the box and 4 landmarks: the vertices farthest
  /// out towards four of its corners); the report's route is then `box`
  bool bounding_box_fallback = true;
  /// lattice units across the largest extent of the polycube before quantization
  int lattice_resolution = 16;
  /// validate the mesh first (closed, manifold, no degenerate face)
  bool validate_input = true;
  /// throw `Polycube_map_failure` when a bijectivity check fails (otherwise only reported)
  bool require_bijective = true;
};

/// \ingroup PkgManifoldSplinesPolycube
/// The box [lo, hi] as a given polycube: its 8 corners (bit 0 of the index: x = hi, bit 1: y, bit 2:
/// z) and 6 outward quadrilaterals, for `Polycube_map_options::polycube_points` / `polycube_faces`.
inline void make_box_polycube(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                              std::vector<std::array<double, 3>>& points, std::vector<std::vector<std::size_t>>& faces)
{
  points.clear();
  for(int k = 0; k < 8; ++k)
    points.push_back({(k & 1) ? hi[0] : lo[0], (k & 2) ? hi[1] : lo[1], (k & 4) ? hi[2] : lo[2]});
  faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {1, 3, 7, 5}, {0, 4, 6, 2}};
}

/// \ingroup PkgManifoldSplinesPolycube
/// A check of `Polycube_map` failed: the map is not proven bijective (the message lists the failed
/// checks; construct with `require_bijective = false` to get the report instead).
class Polycube_map_failure : public Numerical_failure
{
public:
  /// the exception with message `what`
  explicit Polycube_map_failure(const std::string& what) : Numerical_failure(what) {}
};

/// \ingroup PkgManifoldSplinesPolycube
/// What `Polycube_map` measured.
struct Polycube_map_report
{
  int genus = 0;                        ///< of M (and of P)
  int polycube_faces = 0;               ///< charts of the labeling
  int polycube_edges = 0;               ///< boundaries between charts
  std::map<int, int> corners;           ///< k (unit squares around the corner) → count
  int flipped_triangles = 0;            ///< faces of M not positively oriented in their chart
  double max_chart_area_error = 0;      ///< max over charts of |Σ signed area − face area| / face area
  int gauss_bonnet_defect = 0;          ///< Σ(4 − k) − 4χ over all vertices (0 when consistent)
  int polycube_squares = 0;             ///< unit squares of P
  bool polycube_embedded = true;        ///< P's squares meet in space only along its own edges
  /// mean over the positively oriented faces of σ₁/σ₂ of the map's Jacobian (1 = conformal)
  double angle_distortion_mean = 0;
  double angle_distortion_max = 0;      ///< the maximum of σ₁/σ₂ over the same faces
  /// mean over the positively oriented faces of |log(area ratio)| after global scaling
  double area_distortion_mean = 0;
  double area_distortion_max = 0;       ///< the maximum of |log(area ratio)| over the same faces
  int labeling_repair_rounds = 0;       ///< rounds of repairs the automatic labeling needed
  int labeling_escalations = 0;         ///< of the compactness near violations (`Polycube_labeling_options::max_escalations`)
  double labeling_compactness = 0;      ///< the compactness of the labeling kept (automatic route)
  int labeling_attempts = 0;            ///< runs of the automatic route (1 + retries)
  /// 0: P's axes are the input's; i > 0: the i-th rotated frame of `Polycube_map_options::rotated_frames`
  int labeling_frame = 0;
  /// P's axes in the input's coordinates (rows); P's lattice coordinates are along them
  std::array<std::array<double, 3>, 3> axes{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  int sphere_flipped_faces = 0;        ///< sphere route: faces of M and P inverted by their sphere maps
  int untangled_charts = 0;             ///< charts re-embedded because the first layout folded
  std::vector<double> labeling_energy;  ///< α-expansion energy history
  /// how the map was built: `automatic`, `labels` (given labels), `sphere` or `torus` (through a
  /// given P), `box` (the bounding-box fallback)
  std::string route = "automatic";
  std::string automatic_route_failure;  ///< with route `box`: why the automatic route failed
  std::map<std::string, double> timings_s; ///< seconds per stage (`validation`, `labeling`, …, `total`)
  std::vector<std::string> failures;    ///< the checks that failed (empty: bijective)

  /// every bijectivity check passed (`failures` is empty)
  bool bijective() const { return failures.empty(); }
};

namespace internal {

/// A unit square of P: lattice corners in counterclockwise order seen from outside.
using Polycube_square = std::array<std::array<long long, 3>, 4>;

/// The loops of a chart's outline (halfedges with the chart on their left), as vertex sequences.
inline std::vector<std::vector<int>> chart_outline(const Indexed_mesh& m, const Polycube_label_graph& G, int c)
{
  std::vector<int> next_of(m.nv, -1);
  std::vector<int> starts;
  for(int f : G.chart_faces(c))
    for(int k = 0; k < 3; ++k) {
      const int h = m.face_he[f][k], g = m.face(h ^ 1);
      if(g >= 0 && G.chart_of_face(g) == c) continue;
      next_of[m.source(h)] = m.target(h);  // a pinched vertex would need a multimap: rules exclude it
      starts.push_back(m.source(h));
    }
  std::vector<std::vector<int>> loops;
  std::vector<char> used(m.nv, 0);
  for(int s : starts) {
    if(used[s]) continue;
    std::vector<int> loop;
    for(int v = s; v >= 0 && !used[v]; v = next_of[v]) {
      used[v] = 1;
      loop.push_back(v);
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

} // namespace internal

/// \ingroup PkgManifoldSplinesPolycube
/// A bijective map from a closed triangle mesh `tm` (any genus) onto a polycube, built automatically
/// (with retries at other compactness values, and for genus 0 a fallback through the bounding box),
/// from given labels, or through a given polycube P with landmarks; model of `PolycubeMap`.
///
/// \tparam TriangleMesh a model of `FaceListGraph` whose faces are triangles
/// \tparam VertexPointMap a readable property map from vertices to points (default: the mesh's)
template <class TriangleMesh, class VertexPointMap = Default>
class Polycube_map
{
public:
  /// \cond INTERNAL
  using Index = internal::Face_graph_index<TriangleMesh>;
  /// \endcond
  /// a vertex of M
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  /// a face of M
  using face_descriptor = typename boost::graph_traits<TriangleMesh>::face_descriptor;
  /// a point of a chart of P
  using Chart_point = std::array<double, 2>;
  /// a point of P in lattice coordinates
  using Lattice_point = std::array<double, 3>;

  /// a corner of P: the vertex of M at it, its lattice point, and the number of unit squares around it
  struct Corner
  {
    vertex_descriptor vertex; ///< the vertex of M mapped to the corner
    Lattice_point point;      ///< the corner's lattice point
    int k = 0;                ///< unit squares of P around the corner
  };

  /// Builds the map. Named parameters: `vertex_point_map`.
  /// \throws Invalid_input (invalid mesh, not closed, labels of the wrong size or range),
  ///         Unsupported_configuration (an automatic labeling the repairs could not make valid),
  ///         Polycube_map_failure (a bijectivity check failed, with `require_bijective`)
  template <class NamedParameters = parameters::Default_named_parameters>
  explicit Polycube_map(const TriangleMesh& tm, const Polycube_map_options& options = {},
                        const NamedParameters& np = parameters::default_values())
  {
    const auto t0 = std::chrono::steady_clock::now();
    auto t = t0;
    auto lap = [&](const char* stage) {
      const auto now = std::chrono::steady_clock::now();
      report_.timings_s[stage] += std::chrono::duration<double>(now - t).count();
      t = now;
    };
    if(options.validate_input) {
      Mesh_validation_options vo;
      vo.check_self_intersections = false;
      require_valid_mesh(tm, vo, np);
    }
    index_ = std::make_shared<Index>(tm, internal::vertex_point_map_of(tm, np));
    const internal::Indexed_mesh& m = index_->mesh;
    require_closed_connected(m);
    lap("validation");
    if(!options.polycube_faces.empty()) {
      map_through_given_polycube(tm, m, options, lap);
      finish(options, t0, t);
      return;
    }
    run_automatic_route(tm, m, options, lap);
    finish(options, t0, t);
  }

  /// what was measured
  const Polycube_map_report& report() const { return report_; }
  /// the number of faces of P (charts)
  int number_of_polycube_faces() const { return graph_->number_of_charts(); }
  /// the face of P that holds face `f` of M
  int polycube_face(face_descriptor f) const { return graph_->chart_of_face(index_->face_index(f)); }
  /// the label (0..5 = +X −X +Y −Y +Z −Z) of face `c` of P
  int polycube_face_label(int c) const { return graph_->chart_label(c); }
  /// the label of face `f` of M
  int label(face_descriptor f) const { return labels_[index_->face_index(f)]; }
  /// the labels in the order of `faces(tm)`
  const std::vector<int>& labels() const { return labels_; }
  /// the image f(v) on P, in lattice coordinates
  Lattice_point image(vertex_descriptor v) const { return deformation_->position(index_->index(v)); }
  /// the coordinates of the three corners of `f` in the chart of its polycube face (the two axes
  /// other than the face's, right-handed with the outward normal): corner `k` is the source of the
  /// `k`-th halfedge of `f` from `halfedge(f)`, so the triangle is counterclockwise
  std::array<Chart_point, 3> chart_coordinates(face_descriptor f) const
  {
    const int i = index_->face_index(f);
    return {deformation_->chart_point(i, 0), deformation_->chart_point(i, 1), deformation_->chart_point(i, 2)};
  }
  /// the corners of P
  const std::vector<Corner>& corners() const { return corners_; }
  /// the unit squares of P
  const std::vector<internal::Polycube_square>& polycube_squares() const { return squares_; }
  /// The inverse map: the face of M and the barycentric coordinates (with respect to the corners of
  /// `chart_coordinates()`) of the point `p` of face `c` of P, if `p` lies on that face.
  std::optional<std::pair<face_descriptor, std::array<double, 3>>> locate(int c, const Chart_point& p) const
  {
    const Locator& L = locators_[c];
    const int i = int(std::floor((p[0] - L.lo[0]) / L.cell)), j = int(std::floor((p[1] - L.lo[1]) / L.cell));
    if(i < 0 || j < 0 || i >= L.n[0] || j >= L.n[1]) return std::nullopt;
    for(int f : L.bucket[std::size_t(j) * L.n[0] + i]) {
      const auto a = deformation_->chart_point(f, 0), b = deformation_->chart_point(f, 1),
                 d = deformation_->chart_point(f, 2);
      const internal::Point2d A{a[0], a[1]}, B{b[0], b[1]}, D{d[0], d[1]}, P{p[0], p[1]};
      if(internal::orientation(A, B, P) < 0 || internal::orientation(B, D, P) < 0 || internal::orientation(D, A, P) < 0)
        continue;
      const double area = internal::det3(A, B, D);
      return std::make_pair(index_->faces[f], std::array<double, 3>{internal::det3(B, D, P) / area,
                                                                    internal::det3(D, A, P) / area,
                                                                    internal::det3(A, B, P) / area});
    }
    return std::nullopt;
  }

private:
  struct Locator
  {
    std::array<double, 2> lo{0, 0};
    std::array<int, 2> n{1, 1};
    double cell = 1;
    std::vector<std::vector<int>> bucket;
  };

  static void require_closed_connected(const internal::Indexed_mesh& m)
  {
    for(int e = 0; e < m.ne; ++e)
      if(m.is_border_edge(e))
        throw Invalid_input("polycube map: the mesh has a boundary (edge " + std::to_string(e) +
                            "); polycube maps need a closed surface");
    if(m.number_of_components != 1)
      throw Invalid_input("polycube map: the mesh has " + std::to_string(m.number_of_components) +
                          " connected components; map each one on its own");
  }

  template <class Time>
  void finish(const Polycube_map_options& options, const Time& t0, const Time& t)
  {
    report_.timings_s["total"] = std::chrono::duration<double>(t - t0).count();
    if(options.require_bijective && !report_.bijective()) {
      std::string s;
      for(const auto& f : report_.failures) s += (s.empty() ? "" : "; ") + f;
      throw Polycube_map_failure("polycube map is not bijective: " + s);
    }
  }

  // The sphere route: P's labels carried over to M by the composed conformal maps, then the map built
  // from them; it must reproduce P's faces and edges.
  template <class Lap>
  void map_through_given_polycube(const TriangleMesh& tm, const internal::Indexed_mesh& m,
                                  const Polycube_map_options& options, Lap& lap)
  {
    internal::Triangulated_polycube P =
      internal::triangulate_given_polycube(options.polycube_points, options.polycube_faces);
    for(int h = 0; h < 2 * P.mesh.ne; ++h)
      if(P.mesh.is_border(h)) throw Invalid_input("polycube P has a boundary (it must be closed)");
    if(P.mesh.number_of_components != 1)
      throw Invalid_input("polycube P has " + std::to_string(P.mesh.number_of_components) + " components");
    const int genus_m = (2 - (m.nv - m.ne + m.nf)) / 2, genus_p = (2 - (P.mesh.nv - P.mesh.ne + P.mesh.nf)) / 2;
    if(genus_p != genus_m)
      throw Invalid_input("polycube P has genus " + std::to_string(genus_p) + ", the mesh genus " + std::to_string(genus_m));
    if(genus_p > 1)
      throw Invalid_input("a given polycube of genus " + std::to_string(genus_p) + " is not supported (only genus 0, "
                          "through the sphere); omit P to use the automatic route, which maps any genus");
    const bool torus = genus_p == 1;
    if(torus && (options.labels.size() != std::size_t(m.nf) || options.guide_points.size() != std::size_t(m.nv)))
      throw Unsupported_configuration("a given polycube of genus 1 needs the torus route: call "
                                      "prepare_polycube_torus_route() (Polycube_torus_route.h) on the options first, "
                                      "or omit P to use the automatic route");
    const std::vector<std::pair<int, int>> landmarks =
      internal::local_landmarks(tm, *index_, options.landmarks, options.polycube_points.size());
    const Polycube_label_graph given(P.mesh, P.labels);
    Polycube_map_options o = options;
    internal::Sphere_route_result s;
    if(torus) {
      s.labels = options.labels;
      s.positions = options.guide_points;
    } else {
      internal::refine_polycube(P, (std::max)(2000, (std::min)(m.nf, 50000)));
      s = internal::polycube_labels_through_sphere(m, P, landmarks);
    }
    // The labeling checks and the deformation see M at its images on P, so that the boundaries'
    // directions are P's; the transferred boundaries zigzag along M's edges: the repairs smooth out
    // their ears.
    route_mesh_ = std::make_unique<internal::Indexed_mesh>(m);
    route_mesh_->point = std::move(s.positions);
    o.labels = repair_polycube_labeling(*route_mesh_, std::move(s.labels), options.labeling).labels;
    o.compactness_retry_factors.clear();
    lap(torus ? "torus_maps" : "sphere_maps");
    route_ = torus ? "torus" : "sphere";
    build(*route_mesh_, o, options.labeling.compactness, lap);
    report_.sphere_flipped_faces = s.flipped_on_sphere;
    if(report_.polycube_faces != given.number_of_charts() || report_.polycube_edges != int(given.boundaries().size()))
      report_.failures.push_back("the map's polycube has " + std::to_string(report_.polycube_faces) + " faces and " +
                                 std::to_string(report_.polycube_edges) + " edges, the given P " +
                                 std::to_string(given.number_of_charts()) + " and " +
                                 std::to_string(given.boundaries().size()));
  }

  // The genus-0 fallback: the sphere route through M's bounding box, landmarks towards 4 corners.
  template <class Lap>
  void map_through_bounding_box(const TriangleMesh& tm, const internal::Indexed_mesh& m,
                                const Polycube_map_options& options, Lap& lap, const std::string& why)
  {
    Polycube_map_options o = options;
    o.labeling.max_repair_rounds = Polycube_labeling_options().max_repair_rounds;  // the carried-over labels need them
    std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300}, c{0, 0, 0};
    for(const auto& p : m.point)
      for(int d = 0; d < 3; ++d) {
        lo[d] = (std::min)(lo[d], p[d]);
        hi[d] = (std::max)(hi[d], p[d]);
        c[d] += p[d] / m.nv;
      }
    make_box_polycube(lo, hi, o.polycube_points, o.polycube_faces);
    o.landmarks.clear();
    std::vector<std::size_t> ordinal(m.nv, 0);  // landmarks count vertices in the order of vertices(tm)
    std::size_t i = 0;
    for(vertex_descriptor v : vertices(tm)) ordinal[std::size_t(index_->index(v))] = i++;
    for(std::size_t corner : {0u, 3u, 7u, 5u}) {
      int best = 0;
      double best_cos = -2;
      for(int v = 0; v < m.nv; ++v) {
        double dot = 0, len = 0, dlen = 0;
        for(int d = 0; d < 3; ++d) {
          const double x = m.point[v][d] - c[d], y = o.polycube_points[corner][d] - c[d];
          dot += x * y;
          len += x * x;
          dlen += y * y;
        }
        const double cosine = len > 0 ? dot / std::sqrt(len * dlen) : -2;
        if(cosine > best_cos) { best_cos = cosine; best = v; }
      }
      o.landmarks.emplace_back(ordinal[std::size_t(best)], corner);
    }
    try {
      map_through_given_polycube(tm, m, o, lap);
    } catch(const std::exception& e) {
      throw Unsupported_configuration(why + "; the bounding-box fallback failed too: " + e.what());
    }
    report_.route = "box";
    report_.automatic_route_failure = why;
  }

  // What the attempts of the automatic route found so far.
  struct Attempts
  {
    std::string first_failure;   // why the first attempt gave no polycube
    int failed = 0;              // attempts that gave no polycube
    int mapped_frame = -1;       // the first attempt that gave a map (not bijective): its frame
    double mapped_compactness = 0;
    bool mapped_escalated = false;  // ... and whether it came with the compactness escalation
    bool last_is_mapped = false;    // the current state is that map
    bool escalated = false;         // the attempts now run with the escalation
  };

  // The input's axes at each compactness, then rotated frames (unless the genus-0 fallback applies),
  // then, if no bijective map came out, the input's axes again with the labeling's local escalation of the
  // compactness; the first bijective map is kept, else the first map found, else the fallback or
  // the first failure.
  template <class Lap>
  void run_automatic_route(const TriangleMesh& tm, const internal::Indexed_mesh& m,
                           const Polycube_map_options& options, Lap& lap)
  {
    const double c = options.labeling.compactness;
    std::vector<double> compactness{c};
    if(options.labels.empty())
      for(double f : options.compactness_retry_factors) compactness.push_back(f * c);
    Attempts a;
    // the local escalation of the compactness is the last resort: it costs a few more labeling runs
    // per attempt, which the meshes that map without it do not pay
    Polycube_map_options plain = options;
    plain.labeling.max_escalations = 0;
    std::vector<internal::Rotation_3> frames{internal::identity_rotation()};
    if(try_frame(m, plain, frames, 0, compactness, lap, a)) return;
    const bool fallback = options.bounding_box_fallback && options.labels.empty() && m.nv - m.ne + m.nf == 2;
    if(options.labels.empty() && !fallback && options.rotated_frames > 0) {
      const auto more = internal::polycube_frame_candidates(m, options.rotated_frames);
      frames.insert(frames.end(), more.begin(), more.end());
      for(int i = 1; i < int(frames.size()); ++i)
        if(try_frame(m, plain, frames, i, {c, 2 * c}, lap, a)) return;
    }
    const bool escalate = options.labels.empty() && options.labeling.max_escalations > 0;
    if(escalate) {
      a.escalated = true;
      if(try_frame(m, options, frames, 0, compactness, lap, a)) return;
    }
    if(a.mapped_frame >= 0) {  // report the first map found
      if(!a.last_is_mapped)
        build_in_frame(m, a.mapped_escalated ? options : plain, frames, a.mapped_frame, a.mapped_compactness, lap);
      return;
    }
    const std::string what = a.failed == 1 ? a.first_failure
                                           : a.first_failure + " (compactness " + std::to_string(c) + "; " +
                                               std::to_string(a.failed - 1) +
                                               " other attempts, at other compactness values or in rotated "
                                               "frames, failed too)";
    if(!fallback) throw Unsupported_configuration(what);
    map_through_bounding_box(tm, m, options, lap, what);
  }

  // The attempts in frame `i` at each compactness; true at the first bijective map.
  template <class Lap>
  bool try_frame(const internal::Indexed_mesh& m, const Polycube_map_options& options,
                 const std::vector<internal::Rotation_3>& frames, int i, const std::vector<double>& compactness,
                 Lap& lap, Attempts& a)
  {
    for(double c : compactness) {
      a.last_is_mapped = false;
      try {
        if(build_in_frame(m, options, frames, i, c, lap)) return true;
        if(a.mapped_frame < 0) {
          a.mapped_frame = i;
          a.mapped_compactness = c;
          a.mapped_escalated = a.escalated;
          a.last_is_mapped = true;
        }
      } catch(const Unsupported_configuration& e) {
        if(a.first_failure.empty()) a.first_failure = e.what();
        ++a.failed;
      }
    }
    return false;
  }

  // `build()` on M in frame `i` (0: the input's axes)
  template <class Lap>
  bool build_in_frame(const internal::Indexed_mesh& m, const Polycube_map_options& options,
                      const std::vector<internal::Rotation_3>& frames, int i, double compactness, Lap& lap)
  {
    route_mesh_.reset();
    if(i > 0) route_mesh_ = std::make_unique<internal::Indexed_mesh>(internal::rotated_mesh(m, frames[std::size_t(i)]));
    const bool bijective = build(i > 0 ? *route_mesh_ : m, options, compactness, lap);
    report_.labeling_frame = i;
    report_.axes = frames[std::size_t(i)];
    return bijective;
  }

  // One run of the route at the given compactness; false when the map is not bijective (the report
  // says why). Throws Unsupported_configuration when no polycube comes out at all.
  template <class Lap>
  bool build(const internal::Indexed_mesh& m, const Polycube_map_options& options, double compactness, Lap& lap)
  {
    const int attempts = report_.labeling_attempts + 1;
    const auto timings = report_.timings_s;
    report_ = Polycube_map_report();
    report_.timings_s = timings;
    report_.labeling_attempts = attempts;
    corners_.clear();
    squares_.clear();
    Polycube_map_options o = options;
    o.labeling.compactness = compactness;
    label(m, o);
    lap("labeling");
    graph_ = std::make_unique<Polycube_label_graph>(m, labels_);
    const Polycube_labeling_violations V = check_polycube_labeling(*graph_);
    if(!V.empty() && !route_.empty())
      throw Polycube_map_failure("polycube map: the labels the " + route_ + " route carries over from P break the rules of a "
                                 "polycube labeling (" + V.summary() + ")");
    if(!V.empty() && !options.labels.empty())
      throw Invalid_input("polycube map: the given labels break the rules of a polycube labeling (" + V.summary() + ")");
    if(!V.empty())
      throw Unsupported_configuration("polycube map: the automatic labeling could not be made valid for a polycube (" +
                                      V.summary() + "); another compactness may help");
    internal::Polycube_deformation_options dopt;
    dopt.lattice_resolution = options.lattice_resolution;
    deformation_ = std::make_unique<internal::Polycube_deformation>(m, *graph_, dopt);
    report_.untangled_charts = deformation_->number_of_untangled_charts();
    lap("deformation");
    check_bijectivity();
    measure_distortion();
    build_locator();
    lap("checks");
    return report_.bijective();
  }

  void label(const internal::Indexed_mesh& m, const Polycube_map_options& o)
  {
    if(!o.labels.empty()) {
      if(int(o.labels.size()) != m.nf)
        throw Invalid_input("polycube map: " + std::to_string(o.labels.size()) + " labels for " +
                            std::to_string(m.nf) + " faces");
      for(std::size_t i = 0; i < o.labels.size(); ++i)
        if(o.labels[i] < 0 || o.labels[i] > 5)
          throw Invalid_input("polycube map: label " + std::to_string(o.labels[i]) + " of face " + std::to_string(i) +
                              " is not in 0..5");
      labels_ = o.labels;
      report_.route = route_.empty() ? "labels" : route_;
      return;
    }
    Polycube_labeling_result r = compute_polycube_labeling(m, o.labeling);
    report_.labeling_compactness = o.labeling.compactness;
    labels_ = std::move(r.labels);
    report_.labeling_energy = r.energy_history;
    report_.labeling_repair_rounds = r.repair_rounds;
    report_.labeling_escalations = r.escalations;
  }

  void check_bijectivity()
  {
    const internal::Indexed_mesh& m = index_->mesh;
    const Polycube_label_graph& G = *graph_;
    report_.genus = (2 - (m.nv - m.ne + m.nf)) / 2;
    report_.polycube_faces = G.number_of_charts();
    report_.polycube_edges = int(G.boundaries().size());
    for(int v = 0; v < m.nv; ++v)
      for(int d = 0; d < 3; ++d)
        if(!std::isfinite(deformation_->position(v)[d])) {
          report_.failures.push_back("vertex " + std::to_string(v) + " has no image");
          return;
        }
    for(int f = 0; f < m.nf; ++f)
      if(deformation_->face_orientation(f) <= 0) ++report_.flipped_triangles;
    if(report_.flipped_triangles)
      report_.failures.push_back(std::to_string(report_.flipped_triangles) + " triangles not positively oriented");
    check_chart_areas();
    check_corners();
    rasterize_polycube();
  }

  // Σ signed area of M's triangles in a chart equals the area of P's face (its outline reduced to its
  // corners): with no flipped triangle, this is degree one on every face.
  void check_chart_areas()
  {
    const Polycube_label_graph& G = *graph_;
    for(int c = 0; c < G.number_of_charts(); ++c) {
      double sum = 0;
      for(int f : G.chart_faces(c)) {
        const auto a = deformation_->chart_point(f, 0), b = deformation_->chart_point(f, 1),
                   d = deformation_->chart_point(f, 2);
        sum += 0.5 * ((b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]));
      }
      double face_area = 0;
      for(const auto& q : corner_loops(c)) {
        for(std::size_t i = 0; i < q.size(); ++i) {
          const auto& a = q[i];
          const auto& b = q[(i + 1) % q.size()];
          face_area += 0.5 * (a[0] * b[1] - a[1] * b[0]);
        }
      }
      const double err = std::abs(sum - face_area) / (std::max)(face_area, 1e-300);
      report_.max_chart_area_error = (std::max)(report_.max_chart_area_error, err);
      if(!(face_area > 0) || err > 1e-9)
        report_.failures.push_back("face " + std::to_string(c) + " of P: area " + std::to_string(face_area) +
                                   ", triangles of M cover " + std::to_string(sum));
    }
  }

  // k at every vertex from the angle sums in the charts; Gauss–Bonnet Σ(4 − k) = 4χ.
  void check_corners()
  {
    const internal::Indexed_mesh& m = index_->mesh;
    std::vector<double> angle(m.nv, 0.);
    for(int f = 0; f < m.nf; ++f)
      for(int k = 0; k < 3; ++k) {
        const auto a = deformation_->chart_point(f, k), b = deformation_->chart_point(f, (k + 1) % 3),
                   c = deformation_->chart_point(f, (k + 2) % 3);
        const double ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - a[0], vy = c[1] - a[1];
        angle[m.face_vertex(f, k)] += std::atan2(ux * vy - uy * vx, ux * vx + uy * vy);
      }
    const double quarter = std::acos(-1.) / 2;
    int defect = 0;
    for(int v = 0; v < m.nv; ++v) {
      const int k = int(std::lround(angle[v] / quarter));
      defect += 4 - k;
      if(graph_->is_corner(v)) {
        ++report_.corners[k];
        corners_.push_back({index_->vertices[v], deformation_->position(v), k});
      }
    }
    const int chi = m.nv - m.ne + m.nf;
    report_.gauss_bonnet_defect = defect - 4 * chi;
    if(report_.gauss_bonnet_defect != 0)
      report_.failures.push_back("the corners of P give sum(4 - k) = " + std::to_string(defect) + ", not 4 chi = " +
                                 std::to_string(4 * chi));
  }

  // The outline loops of face `c` of P reduced to its corners, in chart coordinates.
  std::vector<std::vector<Chart_point>> corner_loops(int c) const
  {
    const Polycube_label_graph& G = *graph_;
    std::vector<std::vector<Chart_point>> loops;
    for(const auto& loop : internal::chart_outline(index_->mesh, G, c)) {
      loops.emplace_back();
      for(int v : loop)
        if(G.is_corner(v))
          loops.back().push_back(internal::polycube_chart_coordinates(G.chart_label(c), deformation_->position(v)));
    }
    return loops;
  }

  // The unit squares of every face of P (cells whose centre lies inside the face's outline), then the
  // Euler characteristic of the squares welded at lattice points: P has M's genus.
  void rasterize_polycube()
  {
    const internal::Indexed_mesh& m = index_->mesh;
    const Polycube_label_graph& G = *graph_;
    for(int c = 0; c < G.number_of_charts(); ++c) {
      const int l = G.chart_label(c), a = polycube_label_axis(l);
      std::vector<std::pair<Chart_point, Chart_point>> edges;
      double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
      const double plane = deformation_->position(m.face_vertex(G.chart_faces(c).front(), 0))[a];
      for(const auto& q : corner_loops(c)) {
        for(std::size_t i = 0; i < q.size(); ++i) {
          edges.push_back({q[i], q[(i + 1) % q.size()]});
          for(int d = 0; d < 2; ++d) { lo[d] = (std::min)(lo[d], q[i][d]); hi[d] = (std::max)(hi[d], q[i][d]); }
        }
      }
      for(long long i = std::llround(lo[0]); i < std::llround(hi[0]); ++i)
        for(long long j = std::llround(lo[1]); j < std::llround(hi[1]); ++j)
          if(winding(edges, i + 0.5, j + 0.5) > 0) squares_.push_back(square(l, std::llround(plane), i, j));
    }
    report_.polycube_squares = int(squares_.size());
    std::map<std::array<long long, 3>, int> vid;
    std::map<std::pair<int, int>, int> half;
    for(const auto& s : squares_)
      for(int k = 0; k < 4; ++k) {
        const int p = vid.emplace(s[k], int(vid.size())).first->second;
        const int q = vid.emplace(s[(k + 1) % 4], int(vid.size())).first->second;
        ++half[{p, q}];
      }
    long long undirected = 0;
    for(const auto& [e, n] : half) {
      const auto it = half.find({e.second, e.first});
      if(n != 1 || it == half.end() || it->second != 1) report_.polycube_embedded = false;
      if(e.first < e.second) ++undirected;
    }
    if(!report_.polycube_embedded) return;  // squares meet in space: the welded count says nothing
    const long long chi = (long long)vid.size() - undirected + (long long)squares_.size();
    if(chi != m.nv - m.ne + m.nf)
      report_.failures.push_back("P's unit squares have Euler characteristic " + std::to_string(chi) + ", M has " +
                                 std::to_string(m.nv - m.ne + m.nf));
  }

  static int winding(const std::vector<std::pair<Chart_point, Chart_point>>& edges, double x, double y)
  {
    int w = 0;  // axis-parallel edges on integers, the point on half-integers: no degenerate case
    for(const auto& [a, b] : edges)
      if(a[0] == b[0] && a[0] > x && ((a[1] < y) != (b[1] < y))) w += (b[1] > a[1]) ? 1 : -1;
    return w;
  }

  // the square [i,i+1]×[j,j+1] of a chart with label l at lattice plane `plane`, counterclockwise
  static internal::Polycube_square square(int l, long long plane, long long i, long long j)
  {
    const int a = polycube_label_axis(l), b = (a + 1) % 3, c = (a + 2) % 3;
    const long long uv[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
    internal::Polycube_square s;
    for(int k = 0; k < 4; ++k) {
      s[k][a] = plane;
      // chart (u, v) = (p_b, p_c) for a positive label, (p_c, p_b) for a negative one
      s[k][b] = polycube_label_sign(l) > 0 ? uv[k][0] : uv[k][1];
      s[k][c] = polycube_label_sign(l) > 0 ? uv[k][1] : uv[k][0];
    }
    return s;
  }

  // σ₁/σ₂ and |log area ratio| of the affine map from each input triangle to its chart triangle
  void measure_distortion()
  {
    const internal::Indexed_mesh& m = index_->mesh;
    std::vector<double> area_in(m.nf), area_out(m.nf), conformal(m.nf);
    double sum_in = 0, sum_out = 0;
    for(int f = 0; f < m.nf; ++f) {
      const auto& A = m.point[m.face_vertex(f, 0)];
      const auto& B = m.point[m.face_vertex(f, 1)];
      const auto& C = m.point[m.face_vertex(f, 2)];
      const double u[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]}, w[3] = {C[0] - A[0], C[1] - A[1], C[2] - A[2]};
      const double lu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
      const double px = (u[0] * w[0] + u[1] * w[1] + u[2] * w[2]) / lu;
      const double nx = u[1] * w[2] - u[2] * w[1], ny = u[2] * w[0] - u[0] * w[2], nz = u[0] * w[1] - u[1] * w[0];
      const double py = std::sqrt(nx * nx + ny * ny + nz * nz) / lu;
      const auto a = deformation_->chart_point(f, 0), b = deformation_->chart_point(f, 1),
                 c = deformation_->chart_point(f, 2);
      // J = Q P⁻¹ with P = [[lu, px], [0, py]], Q = [b − a, c − a]
      const double q00 = b[0] - a[0], q01 = c[0] - a[0], q10 = b[1] - a[1], q11 = c[1] - a[1];
      const double j00 = q00 / lu, j10 = q10 / lu;
      const double j01 = (q01 - j00 * px) / py, j11 = (q11 - j10 * px) / py;
      // singular values from the conformal and anticonformal parts (no cancellation when conformal)
      const double cq = std::hypot(0.5 * (j00 + j11), 0.5 * (j10 - j01));
      const double cr = std::hypot(0.5 * (j00 - j11), 0.5 * (j10 + j01));
      const double det = j00 * j11 - j01 * j10;
      conformal[f] = (det > 0 && cq > cr) ? (cq + cr) / (cq - cr) : std::numeric_limits<double>::infinity();
      area_in[f] = 0.5 * lu * py;
      area_out[f] = 0.5 * det;
      sum_in += area_in[f];
      sum_out += area_out[f];
    }
    const double k = sum_out / sum_in;
    int counted = 0;
    for(int f = 0; f < m.nf; ++f) {
      if(!(area_out[f] > 0) || !std::isfinite(conformal[f])) continue;  // flipped: counted as such
      ++counted;
      report_.angle_distortion_mean += conformal[f];
      report_.angle_distortion_max = (std::max)(report_.angle_distortion_max, conformal[f]);
      const double r = std::abs(std::log(area_out[f] / (k * area_in[f])));
      report_.area_distortion_mean += r;
      report_.area_distortion_max = (std::max)(report_.area_distortion_max, r);
    }
    if(counted > 0) {
      report_.angle_distortion_mean /= counted;
      report_.area_distortion_mean /= counted;
    }
  }

  // a bucket grid per chart over the triangles' bounding boxes, about two triangles per cell
  void build_locator()
  {
    const Polycube_label_graph& G = *graph_;
    locators_.assign(G.number_of_charts(), Locator());
    for(int c = 0; c < G.number_of_charts(); ++c) {
      Locator& L = locators_[c];
      double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
      for(int f : G.chart_faces(c))
        for(int k = 0; k < 3; ++k)
          for(int d = 0; d < 2; ++d) {
            lo[d] = (std::min)(lo[d], deformation_->chart_point(f, k)[d]);
            hi[d] = (std::max)(hi[d], deformation_->chart_point(f, k)[d]);
          }
      const double area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
      L.cell = (std::max)(std::sqrt(2 * area / double(G.chart_faces(c).size())), 1e-12);
      L.lo = {lo[0], lo[1]};
      for(int d = 0; d < 2; ++d) L.n[d] = (std::max)(1, int(std::ceil((hi[d] - lo[d]) / L.cell)) + 1);
      L.bucket.assign(std::size_t(L.n[0]) * L.n[1], {});
      for(int f : G.chart_faces(c)) {
        double a[2] = {1e300, 1e300}, b[2] = {-1e300, -1e300};
        for(int k = 0; k < 3; ++k)
          for(int d = 0; d < 2; ++d) {
            a[d] = (std::min)(a[d], deformation_->chart_point(f, k)[d]);
            b[d] = (std::max)(b[d], deformation_->chart_point(f, k)[d]);
          }
        const int i0 = int((a[0] - lo[0]) / L.cell), i1 = (std::min)(L.n[0] - 1, int((b[0] - lo[0]) / L.cell));
        const int j0 = int((a[1] - lo[1]) / L.cell), j1 = (std::min)(L.n[1] - 1, int((b[1] - lo[1]) / L.cell));
        for(int j = j0; j <= j1; ++j)
          for(int i = i0; i <= i1; ++i) L.bucket[std::size_t(j) * L.n[0] + i].push_back(f);
      }
    }
  }

  std::shared_ptr<Index> index_;
  // M as the labeling and the deformation see it, if not at its input points: at its images on a given
  // P, or in a rotated frame
  std::unique_ptr<internal::Indexed_mesh> route_mesh_;
  std::vector<int> labels_;
  std::unique_ptr<Polycube_label_graph> graph_;
  std::unique_ptr<internal::Polycube_deformation> deformation_;
  Polycube_map_report report_;
  std::vector<Corner> corners_;
  std::vector<internal::Polycube_square> squares_;
  std::string route_;  // "sphere" on the route through a given polycube
  std::vector<Locator> locators_;
};

} // namespace Manifold_splines

using Manifold_splines::Polycube_map;

} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_POLYCUBE_MAP_H
