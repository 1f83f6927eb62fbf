// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_AFFINE_ATLAS_H
#define CGAL_MANIFOLD_SPLINES_AFFINE_ATLAS_H

/// \file Affine_atlas.h
/// Affine atlases of a triangle mesh minus singular neighbourhoods (the user manual): charts that
/// are topological disks with developed vertex coordinates, transitions in a group fixed by an
/// `AffineAtlasTraits` model, the removed singular neighbourhoods, and the builder of atlases given
/// by a closed complex 1-form (`make_one_form_atlas()`). Every combinatorial decision (disk tests,
/// orientation of developed faces, simplicity and winding of chart boundaries) is exact.

#include <CGAL/Manifold_splines/Affine_atlas_traits.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/One_form_zeros.h>
#include <CGAL/Manifold_splines/internal/Face_set_topology.h>
#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>

#include <CGAL/Default.h>
#include <CGAL/boost/graph/properties.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <unordered_set>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// Why a candidate chart was rejected (`CGAL::Affine_atlas::chart_defect()`).
enum class Chart_defect
{
  NONE = 0,            ///< the chart is valid
  INVALID_ELEMENT,     ///< a face or vertex is out of range, or a vertex has no coordinates
  SINGULAR_FACE,       ///< a face belongs to a singular neighbourhood
  NOT_A_DISK,          ///< the face set is not a topological disk (exact combinatorial test)
  FLIPPED_FACE,        ///< a developed face is not positively oriented (exact)
  BOUNDARY_NOT_SIMPLE, ///< the developed boundary polygon touches or crosses itself (exact)
  BOUNDARY_WINDING,    ///< the developed boundary does not wind once around the chart (exact)
  INTEGRATION_RESIDUAL ///< (1-form builder) an edge of the chart does not develop to its form value
};

/// \ingroup PkgManifoldSplinesRef
/// The vertices and faces of one zero cluster of a 1-form (the singular set around which a
/// singular neighbourhood is removed), in descriptors of the mesh.
template <class TriangleMesh>
struct Singular_cluster
{
  std::vector<typename boost::graph_traits<TriangleMesh>::vertex_descriptor> vertices; ///< singular vertices
  std::vector<typename boost::graph_traits<TriangleMesh>::face_descriptor> faces;      ///< singular faces
};

/// \ingroup PkgManifoldSplinesRef
/// Options of `make_one_form_atlas()`.
struct One_form_atlas_options
{
  /// chart ring size `k`: the chart of root `v` is made of the faces incident to the vertices at
  /// graph distance `< k` from `v` (minus singular faces); on failure `k` shrinks down to 1
  int chart_rings = 2;
  /// initial radius `r` (1–3) of the singular neighbourhoods: faces incident to the vertices at
  /// graph distance `< r` from the cluster, plus the cluster's faces
  int hole_rings = 1;
  /// a neighbourhood that is not a disk grows ring by ring up to this radius, then the build fails
  int max_hole_rings = 8;
  /// minimal graph distance between the vertex sets of two neighbourhoods; closer ones are merged
  int hole_separation = 2;
  /// `|Σ_{h∈f} ω(h)| ≤ closedness_tolerance · max_{h∈f} |ω(h)|` on every face outside the holes
  /// (and the same relative bound on `|ω(h) + ω(opposite h)|`), else `Invalid_input`
  double closedness_tolerance = 1e-9;
  /// per-edge integration residual bound, relative to the chart's coordinate scale
  double integration_tolerance = 1e-12;
  /// transition fit bound, relative to the coordinate scale of the overlap
  double transition_tolerance = 1e-10;
};

/// \ingroup PkgManifoldSplinesRef
/// What `make_one_form_atlas()` did and measured.
struct One_form_atlas_report
{
  std::size_t charts = 0;                      ///< number of charts
  std::array<std::size_t, 8> charts_with_rings{}; ///< charts per ring size actually used (index k)
  std::size_t roots_without_chart = 0;         ///< candidate roots for which every k failed
  std::array<std::size_t, 8> rejections{};     ///< rejected candidates per `Chart_defect` value
  std::size_t holes = 0;                       ///< singular neighbourhoods
  std::size_t holes_grown = 0;                 ///< growth steps (a neighbourhood that was not a disk)
  std::size_t holes_merged = 0;                ///< merges of neighbourhoods closer than the separation
  std::size_t holes_filled = 0;                ///< neighbourhoods made disks by adding enclosed pockets / pinched stars
  std::vector<std::string> hole_events;        ///< one line per growth or merge
  double max_closedness_defect = 0;            ///< max relative `|d1 ω|` outside the holes
  double max_integration_residual = 0;         ///< max relative per-edge residual over the charts
  double max_transition_residual = 0;          ///< max relative transition residual over the overlaps
  std::size_t transitions = 0;                 ///< ordered chart pairs with a transition
  std::size_t non_disk_overlaps = 0;           ///< overlapping pairs whose union is not a disk (no transition)
  double seconds = 0;                          ///< wall time of the build
};

namespace internal {

// a one-form given as a callable h -> complex, or as a readable property map
template <class F, class H>
auto read_one_form(const F& f, const H& h, int) -> decltype(std::complex<double>(f(h)))
{ return std::complex<double>(f(h)); }
template <class F, class H>
std::complex<double> read_one_form(const F& f, const H& h, long)
{ return std::complex<double>(get(f, h)); }

inline bool on_collinear_segment(const std::array<double, 2>& a, const std::array<double, 2>& b,
                                 const std::array<double, 2>& p)
{
  // p collinear with (a,b): on the closed segment iff within its bounding box (exact comparisons)
  return (std::min)(a[0], b[0]) <= p[0] && p[0] <= (std::max)(a[0], b[0]) &&
         (std::min)(a[1], b[1]) <= p[1] && p[1] <= (std::max)(a[1], b[1]);
}

} // namespace internal
} // namespace Manifold_splines

/// \ingroup PkgManifoldSplinesRef
/// An affine atlas of a triangle mesh minus removed singular neighbourhoods.
///
/// A *chart* is a set of faces that is a topological disk (connected, every vertex link a single
/// path or cycle, χ = 1, one boundary loop: an exact combinatorial test), contains no face of a
/// singular neighbourhood, and has coordinates (`Point_2`) at each of its vertices such that every
/// face is positively oriented and the boundary polygon is simple and winds once (exact
/// predicates): the chart map is then an embedding. It has a root vertex.
///
/// A *transition* `transition(a, b)` maps chart-`a` coordinates to chart-`b` coordinates
/// (`x_b = T_ab(x_a)`). It is recorded for every pair of charts that share a face **and whose
/// union is a disk**: then the charts' maps differ by one element of the group over the whole
/// overlap, fitted on all shared vertices and verified. A pair whose union is not a disk (e.g. an
/// annulus around a hole, where the two overlap components may differ by a period) gets no
/// transition and is listed by `non_disk_overlaps()`; points are then mapped through a chart that
/// forms a disk with both. The cocycle condition `T_ac = T_bc ∘ T_ab` holds on triples whose union
/// is a disk. For translations, the vector of `T_ab` is `φ_b − φ_a` (the user manual names it `t_ba`).
///
/// A *singular neighbourhood* is a removed disk of faces (a half-disk when it touches the surface
/// boundary) with its ordered boundary loop.
///
/// Points of the surface are `(face, barycentric)` with barycentric coordinates relative to
/// `source(halfedge(f))`, `target(halfedge(f))`, `target(next(halfedge(f)))`, as in
/// `CGAL::Polygon_mesh_processing::Face_location`.
///
/// Construction: `add_singular_neighbourhood()`, then `add_chart()` for every chart, then
/// `compute_transitions()`; or `Manifold_splines::make_one_form_atlas()` for atlases of a 1-form.
///
/// \tparam TriangleMesh a model of `FaceListGraph` (triangles, oriented 2-manifold, possibly with boundary)
/// \tparam AffineAtlasTraits a model of `AffineAtlasTraits`
/// \tparam VertexPointMap a model of `ReadablePropertyMap` from vertices to points (only used to
///         index the mesh); `Default`: the internal vertex point map
template <class TriangleMesh, class AffineAtlasTraits = Affine_atlas_traits<>, class VertexPointMap = Default>
class Affine_atlas
{
public:
  /// \name Types
  /// @{

  /// the mesh type `TriangleMesh`
  typedef TriangleMesh Triangle_mesh;
  /// the traits `AffineAtlasTraits` (the transition group)
  typedef AffineAtlasTraits Traits;
  /// number type of chart coordinates
  typedef typename Traits::FT FT;
  /// a point of a chart
  typedef typename Traits::Point_2 Point_2;
  /// a transition between two charts
  typedef typename Traits::Transition Transition;
  /// a vertex of the mesh
  typedef typename boost::graph_traits<TriangleMesh>::vertex_descriptor vertex_descriptor;
  /// a halfedge of the mesh
  typedef typename boost::graph_traits<TriangleMesh>::halfedge_descriptor halfedge_descriptor;
  /// a face of the mesh
  typedef typename boost::graph_traits<TriangleMesh>::face_descriptor face_descriptor;
  /// the vertex point map (`VertexPointMap`, or the internal one of `TriangleMesh`)
  typedef typename Default::Get<VertexPointMap,
                                typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::const_type>::type
    Vertex_point_map;
  /// barycentric coordinates relative to the face's vertices in `halfedge(f)` order
  typedef std::array<double, 3> Barycentric_coordinates;
  /// \cond INTERNAL
  typedef Manifold_splines::internal::Face_graph_index<TriangleMesh> Index;
  /// \endcond

  /// A removed singular neighbourhood.
  struct Singular_neighbourhood
  {
    std::vector<face_descriptor> faces; ///< its faces
    /// boundary loop: halfedges of the neighbourhood's faces whose opposite is outside, in ccw order
    /// around the neighbourhood (`target(h_i) == source(h_{i+1})`, cyclic)
    std::vector<halfedge_descriptor> boundary_halfedges;
    std::vector<vertex_descriptor> boundary_vertices; ///< `source(h_i)`, in the same order
    /// per boundary halfedge: true if it lies on the surface boundary (half-disk part)
    std::vector<bool> on_surface_boundary;
    bool half_disk = false; ///< touches the surface boundary
  };
  /// @}

  /// Indexes `tm` (which must outlive the atlas); the atlas starts empty.
  explicit Affine_atlas(const TriangleMesh& tm, const Traits& traits = Traits())
    : Affine_atlas(std::make_shared<const Index>(tm, get_const_property_map(CGAL::vertex_point, tm)), traits)
  {}
  /// Same, with an explicit vertex point map.
  Affine_atlas(const TriangleMesh& tm, const Traits& traits, Vertex_point_map vpm)
    : Affine_atlas(std::make_shared<const Index>(tm, vpm), traits)
  {}
  /// \cond INTERNAL
  Affine_atlas(std::shared_ptr<const Index> index, const Traits& traits)
    : index_(std::move(index)), traits_(traits), topo_(index_->mesh)
  {
    const auto& m = index_->mesh;
    hole_of_face_.assign(m.nf, -1);
    charts_of_face_.assign(m.nf, {});
    preferred_.assign(m.nf, -1);
  }
  /// \endcond

  /// \name Construction
  /// @{

  /// Records a removed singular neighbourhood made of `faces` (a range of `face_descriptor`).
  /// \throws Manifold_splines::Invalid_input if the set is not a disk or meets a recorded one
  template <class FaceRange>
  std::size_t add_singular_neighbourhood(const FaceRange& faces)
  {
    std::vector<int> fl;
    for(face_descriptor f : faces) fl.push_back(index_->face_index(f));
    return add_hole(fl);
  }

  /// The defect of the candidate chart with root `root`, faces `faces` and coordinates
  /// `coordinates(v)` (a callable `vertex_descriptor -> Point_2`), or `Chart_defect::NONE`.
  template <class FaceRange, class CoordinateFunction>
  Manifold_splines::Chart_defect chart_defect(vertex_descriptor root, const FaceRange& faces,
                                              const CoordinateFunction& coordinates)
  {
    Chart c;
    if(!make_chart(root, faces, coordinates, c)) return Manifold_splines::Chart_defect::INVALID_ELEMENT;
    return check_chart(c);
  }

  /// Adds a chart (see `chart_defect()` for the arguments); returns its index.
  /// \throws Manifold_splines::Invalid_input naming the defect when the chart is not valid
  template <class FaceRange, class CoordinateFunction>
  std::size_t add_chart(vertex_descriptor root, const FaceRange& faces, const CoordinateFunction& coordinates)
  {
    Chart c;
    Manifold_splines::Chart_defect d = Manifold_splines::Chart_defect::INVALID_ELEMENT;
    if(make_chart(root, faces, coordinates, c)) d = check_chart(c);
    if(d != Manifold_splines::Chart_defect::NONE)
      throw Manifold_splines::Invalid_input("Affine_atlas::add_chart: chart rooted at vertex " +
                                            std::to_string(index_->index(root)) + " rejected: defect " +
                                            std::to_string(int(d)));
    return push_chart(std::move(c));
  }

  /// Computes the face-to-chart table, the preferred chart of every face and the transitions of
  /// all overlapping pairs whose union is a disk (fitted on every shared vertex within
  /// `relative_tolerance`). Call after the last `add_chart()`.
  /// \throws Manifold_splines::Numerical_failure if a disk union admits no transition of the group
  void compute_transitions(double relative_tolerance = 1e-10)
  {
    const auto& m = index_->mesh;
    for(auto& l : charts_of_face_) l.clear();
    for(std::size_t c = 0; c < charts_.size(); ++c)
      for(int f : charts_[c].faces) charts_of_face_[f].push_back(c);
    transitions_.clear();
    non_disk_.clear();
    max_transition_residual_ = 0;
    std::unordered_set<std::uint64_t> seen;
    std::vector<int> uni, shared;
    std::vector<std::pair<Point_2, Point_2>> ab, ba;
    for(int f = 0; f < m.nf; ++f)
    {
      const auto& l = charts_of_face_[f];
      for(std::size_t i = 0; i < l.size(); ++i)
        for(std::size_t j = i + 1; j < l.size(); ++j)
        {
          const std::size_t a = l[i], b = l[j];
          if(!seen.insert((std::uint64_t(a) << 32) | std::uint64_t(b)).second) continue;
          const Chart& A = charts_[a];
          const Chart& B = charts_[b];
          uni.clear();
          std::set_union(A.faces.begin(), A.faces.end(), B.faces.begin(), B.faces.end(), std::back_inserter(uni));
          if(topo_.disk_test(uni) != Manifold_splines::internal::Face_set_defect::NONE)
          {
            non_disk_.emplace_back(a, b);
            continue;
          }
          shared.clear();
          std::set_intersection(A.faces.begin(), A.faces.end(), B.faces.begin(), B.faces.end(), std::back_inserter(shared));
          ab.clear();
          ba.clear();
          std::vector<int> sv;
          for(int g : shared)
            for(int k = 0; k < 3; ++k) sv.push_back(m.face_vertex(g, k));
          std::sort(sv.begin(), sv.end());
          sv.erase(std::unique(sv.begin(), sv.end()), sv.end());
          for(int v : sv)
          {
            const Point_2& pa = A.coords[A.slot(v)];
            const Point_2& pb = B.coords[B.slot(v)];
            ab.emplace_back(pa, pb);
            ba.emplace_back(pb, pa);
          }
          const auto tab = traits_.compute_transition_2_object()(ab.begin(), ab.end(), relative_tolerance);
          const auto tba = traits_.compute_transition_2_object()(ba.begin(), ba.end(), relative_tolerance);
          if(!tab || !tba)
            throw Manifold_splines::Numerical_failure(
              "Affine_atlas: charts " + std::to_string(a) + " and " + std::to_string(b) +
              " form a disk but no transition of the group maps one onto the other on their " +
              std::to_string(sv.size()) + " shared vertices");
          double scale = 1e-300;
          for(const auto& pq : ab)
            for(const Point_2* x : {&pq.first, &pq.second})
            {
              const auto c = traits_.compute_coordinates_2_object()(*x);
              scale = (std::max)({scale, std::abs(double(c[0])), std::abs(double(c[1]))});
            }
          const auto res = traits_.transition_residual_2_object();
          max_transition_residual_ = (std::max)({max_transition_residual_, res(*tab, ab.begin(), ab.end()) / scale,
                                                 res(*tba, ba.begin(), ba.end()) / scale});
          transitions_.emplace(std::make_pair(a, b), *tab);
          transitions_.emplace(std::make_pair(b, a), *tba);
        }
    }
    compute_preferred_charts();
  }

  /// \throws Manifold_splines::Numerical_failure naming the first face outside the singular
  ///         neighbourhoods that no chart contains
  void check_coverage() const
  {
    for(int f = 0; f < index_->mesh.nf; ++f)
      if(hole_of_face_[f] < 0 && charts_of_face_[f].empty())
        throw Manifold_splines::Numerical_failure(
          "Affine_atlas: face " + std::to_string(f) + " (position in faces(tm)) is outside every singular "
          "neighbourhood but no valid chart contains it" + coverage_hint_);
  }
  /// @}

  /// \name Charts
  /// @{

  /// number of charts
  std::size_t number_of_charts() const { return charts_.size(); }
  /// root vertex of chart `c`
  vertex_descriptor chart_root(std::size_t c) const { return index_->vertices[charts_[c].root]; }
  /// ring size the chart was built with (0 if it was added directly)
  int chart_rings(std::size_t c) const { return charts_[c].rings; }
  /// faces of chart `c`
  std::vector<face_descriptor> chart_faces(std::size_t c) const
  {
    std::vector<face_descriptor> r;
    for(int f : charts_[c].faces) r.push_back(index_->faces[f]);
    return r;
  }
  /// vertices of chart `c`
  std::vector<vertex_descriptor> chart_vertices(std::size_t c) const
  {
    std::vector<vertex_descriptor> r;
    for(int v : charts_[c].vertices) r.push_back(index_->vertices[v]);
    return r;
  }
  /// true if face `f` belongs to chart `c`
  bool chart_contains(std::size_t c, face_descriptor f) const
  {
    const auto& F = charts_[c].faces;
    return std::binary_search(F.begin(), F.end(), index_->face_index(f));
  }
  /// true if vertex `v` belongs to chart `c`
  bool chart_contains(std::size_t c, vertex_descriptor v) const { return charts_[c].slot(index_->index(v)) >= 0; }
  /// coordinates of vertex `v` in chart `c`
  /// \throws Manifold_splines::Invalid_input if `v` is not a vertex of the chart
  const Point_2& chart_point(std::size_t c, vertex_descriptor v) const
  {
    const int s = charts_[c].slot(index_->index(v));
    if(s < 0)
      throw Manifold_splines::Invalid_input("Affine_atlas: vertex " + std::to_string(index_->index(v)) +
                                            " is not in chart " + std::to_string(c));
    return charts_[c].coords[s];
  }
  /// coordinates in chart `c` of the vertices of `f`, in `halfedge(f)` order
  std::array<Point_2, 3> chart_points(std::size_t c, face_descriptor f) const
  {
    require_face_in_chart(c, f);
    const int fi = index_->face_index(f);
    const auto& m = index_->mesh;
    const Chart& C = charts_[c];
    return {C.coords[C.slot(m.face_vertex(fi, 0))], C.coords[C.slot(m.face_vertex(fi, 1))],
            C.coords[C.slot(m.face_vertex(fi, 2))]};
  }
  /// coordinates in chart `c` of the surface point `(f, b)`
  /// \throws Manifold_splines::Invalid_input if `f` is not in chart `c`
  Point_2 chart_point(std::size_t c, face_descriptor f, const Barycentric_coordinates& b) const
  {
    const std::array<Point_2, 3> p = chart_points(c, f);
    const auto xy = traits_.compute_coordinates_2_object();
    double x = 0, y = 0;
    for(int k = 0; k < 3; ++k)
    {
      const auto q = xy(p[k]);
      x += b[k] * double(q[0]);
      y += b[k] * double(q[1]);
    }
    return traits_.construct_point_2_object()(FT(x), FT(y));
  }
  /// charts containing face `f` (increasing indices)
  const std::vector<std::size_t>& charts_of_face(face_descriptor f) const { return charts_of_face_[index_->face_index(f)]; }
  /// The evaluation chart of `f`: among the charts containing `f`, the one in which `f` lies
  /// deepest (largest sum of its vertices' edge distances to the chart boundary; ties: smallest index).
  /// \throws Manifold_splines::Invalid_input if no chart contains `f`
  std::size_t preferred_chart(face_descriptor f) const
  {
    const int p = preferred_[index_->face_index(f)];
    if(p < 0)
      throw Manifold_splines::Invalid_input("Affine_atlas: face " + std::to_string(index_->face_index(f)) +
                                            " is in no chart");
    return std::size_t(p);
  }
  /// @}

  /// \name Transitions
  /// @{

  /// true if a transition from chart `a` to chart `b` is recorded (always for `a == b`)
  bool has_transition(std::size_t a, std::size_t b) const { return a == b || transitions_.count({a, b}) > 0; }
  /// the transition mapping chart-`a` coordinates to chart-`b` coordinates
  /// \throws Manifold_splines::Invalid_input if none is recorded
  Transition transition(std::size_t a, std::size_t b) const
  {
    if(a == b) return traits_.identity_transition_2_object()();
    auto it = transitions_.find({a, b});
    if(it == transitions_.end())
      throw Manifold_splines::Invalid_input("Affine_atlas: no transition between charts " + std::to_string(a) +
                                            " and " + std::to_string(b) + " (no overlap, or their union is not a disk)");
    return it->second;
  }
  /// maps `p` from chart `a` coordinates to chart `b` coordinates
  Point_2 map_point(std::size_t a, std::size_t b, const Point_2& p) const
  { return traits_.apply_transition_2_object()(transition(a, b), p); }
  /// all ordered pairs `(a, b)` with a recorded transition, `a != b`
  std::vector<std::pair<std::size_t, std::size_t>> transition_pairs() const
  {
    std::vector<std::pair<std::size_t, std::size_t>> r;
    for(const auto& kv : transitions_) r.push_back(kv.first);
    return r;
  }
  /// overlapping pairs `(a < b)` without transition because their union is not a disk
  const std::vector<std::pair<std::size_t, std::size_t>>& non_disk_overlaps() const { return non_disk_; }
  /// largest transition residual measured when fitting, relative to the coordinate scale
  double max_transition_residual() const { return max_transition_residual_; }
  /// @}

  /// \name Singular neighbourhoods
  /// @{

  /// number of removed neighbourhoods
  std::size_t number_of_singular_neighbourhoods() const { return holes_.size(); }
  /// neighbourhood `i`
  const Singular_neighbourhood& singular_neighbourhood(std::size_t i) const { return holes_[i]; }
  /// true if `f` belongs to a removed neighbourhood
  bool is_singular(face_descriptor f) const { return hole_of_face_[index_->face_index(f)] >= 0; }
  /// @}

  /// the traits object
  const Traits& traits() const { return traits_; }
  /// the mesh
  const TriangleMesh& mesh() const { return *index_->tm; }

  /// \cond INTERNAL
  struct Chart
  {
    int root = -1;
    int rings = 0;
    std::vector<int> faces;    // sorted
    std::vector<int> vertices; // sorted
    std::vector<Point_2> coords;
    int slot(int v) const
    {
      auto it = std::lower_bound(vertices.begin(), vertices.end(), v);
      return (it != vertices.end() && *it == v) ? int(it - vertices.begin()) : -1;
    }
  };
  const std::shared_ptr<const Index>& shared_index() const { return index_; }
  const Chart& chart(std::size_t c) const { return charts_[c]; }
  int hole_of_face(int f) const { return hole_of_face_[f]; }
  Manifold_splines::internal::Face_set_topology& topology() { return topo_; }
  std::size_t push_chart(Chart&& c)
  {
    charts_.push_back(std::move(c));
    return charts_.size() - 1;
  }
  /// exact checks of a chart given in local indices (sorted faces/vertices, coordinates set)
  Manifold_splines::Chart_defect check_chart(const Chart& c)
  {
    using Manifold_splines::Chart_defect;
    const auto& m = index_->mesh;
    for(int f : c.faces)
      if(hole_of_face_[f] >= 0) return Chart_defect::SINGULAR_FACE;
    std::vector<int> loop;
    if(topo_.disk_test(c.faces, &loop) != Manifold_splines::internal::Face_set_defect::NONE)
      return Chart_defect::NOT_A_DISK;
    const auto orient = traits_.orientation_2_object();
    for(int f : c.faces)
    {
      const int s0 = c.slot(m.face_vertex(f, 0)), s1 = c.slot(m.face_vertex(f, 1)), s2 = c.slot(m.face_vertex(f, 2));
      if(s0 < 0 || s1 < 0 || s2 < 0) return Chart_defect::INVALID_ELEMENT;
      if(orient(c.coords[s0], c.coords[s1], c.coords[s2]) != CGAL::POSITIVE) return Chart_defect::FLIPPED_FACE;
    }
    // developed boundary polygon (exact): simple, and winding once around a point of the chart
    std::vector<Point_2> poly;
    std::vector<std::array<double, 2>> xy;
    const auto cc = traits_.compute_coordinates_2_object();
    for(int h : loop)
    {
      poly.push_back(c.coords[c.slot(m.source(h))]);
      const auto q = cc(poly.back());
      xy.push_back({double(q[0]), double(q[1])});
    }
    if(!boundary_is_simple(poly, xy)) return Chart_defect::BOUNDARY_NOT_SIMPLE;
    const int f0 = c.faces.front();
    double px = 0, py = 0;
    for(int k = 0; k < 3; ++k)
    {
      const auto q = cc(c.coords[c.slot(m.face_vertex(f0, k))]);
      px += double(q[0]) / 3.;
      py += double(q[1]) / 3.;
    }
    if(winding_number(poly, xy, traits_.construct_point_2_object()(FT(px), FT(py)), py) != 1)
      return Chart_defect::BOUNDARY_WINDING;
    return Chart_defect::NONE;
  }
  /// records a hole (local face indices); throws Invalid_input when not a disk or overlapping
  std::size_t add_hole(std::vector<int> fl)
  {
    const auto& m = index_->mesh;
    std::sort(fl.begin(), fl.end());
    fl.erase(std::unique(fl.begin(), fl.end()), fl.end());
    std::vector<int> loop;
    const auto d = topo_.disk_test(fl, &loop);
    if(d != Manifold_splines::internal::Face_set_defect::NONE)
      throw Manifold_splines::Invalid_input(std::string("Affine_atlas: singular neighbourhood is not a disk (") +
                                            Manifold_splines::internal::face_set_defect_name(d) + ")");
    for(int f : fl)
      if(hole_of_face_[f] >= 0)
        throw Manifold_splines::Invalid_input("Affine_atlas: singular neighbourhoods overlap at face " + std::to_string(f));
    Singular_neighbourhood H;
    for(int f : fl)
    {
      hole_of_face_[f] = int(holes_.size());
      H.faces.push_back(index_->faces[f]);
    }
    for(int h : loop)
    {
      H.boundary_halfedges.push_back(index_->halfedges[h]);
      H.boundary_vertices.push_back(index_->vertices[m.source(h)]);
      const bool b = m.is_border(h ^ 1);
      H.on_surface_boundary.push_back(b);
      H.half_disk = H.half_disk || b;
    }
    holes_.push_back(std::move(H));
    return holes_.size() - 1;
  }
  void set_coverage_hint(const std::string& s) { coverage_hint_ = s; }
  /// \endcond

private:
  template <class FaceRange, class CoordinateFunction>
  bool make_chart(vertex_descriptor root, const FaceRange& faces, const CoordinateFunction& coordinates, Chart& c) const
  {
    const auto& m = index_->mesh;
    c.root = index_->index(root);
    if(c.root < 0) return false;
    for(face_descriptor f : faces)
    {
      const int fi = index_->face_index(f);
      if(fi < 0) return false;
      c.faces.push_back(fi);
      for(int k = 0; k < 3; ++k) c.vertices.push_back(m.face_vertex(fi, k));
    }
    std::sort(c.faces.begin(), c.faces.end());
    c.faces.erase(std::unique(c.faces.begin(), c.faces.end()), c.faces.end());
    std::sort(c.vertices.begin(), c.vertices.end());
    c.vertices.erase(std::unique(c.vertices.begin(), c.vertices.end()), c.vertices.end());
    if(c.slot(c.root) < 0) return false;
    for(int v : c.vertices) c.coords.push_back(coordinates(index_->vertices[v]));
    return true;
  }

  bool boundary_is_simple(const std::vector<Point_2>& p, const std::vector<std::array<double, 2>>& xy) const
  {
    using Manifold_splines::internal::on_collinear_segment;
    const auto orient = traits_.orientation_2_object();
    const std::size_t n = p.size();
    if(n < 3) return false;
    auto o = [&](std::size_t a, std::size_t b, std::size_t c) { return int(orient(p[a], p[b], p[c])); };
    for(std::size_t i = 0; i < n; ++i)
    {
      const std::size_t i1 = (i + 1) % n, i2 = (i + 2) % n;
      // consecutive edges must not fold back onto each other
      if(o(i, i1, i2) == 0)
      {
        const auto &a = xy[i], &b = xy[i1], &c = xy[i2];
        const int sa = a[0] != b[0] ? (a[0] < b[0] ? -1 : 1) : (a[1] < b[1] ? -1 : (a[1] > b[1] ? 1 : 0));
        const int sc = c[0] != b[0] ? (c[0] < b[0] ? -1 : 1) : (c[1] < b[1] ? -1 : (c[1] > b[1] ? 1 : 0));
        if(sa == sc) return false;
      }
      for(std::size_t j = i + 2; j < n; ++j)
      {
        const std::size_t j1 = (j + 1) % n;
        if(j1 == i) continue; // adjacent through the wrap
        const int o1 = o(i, i1, j), o2 = o(i, i1, j1), o3 = o(j, j1, i), o4 = o(j, j1, i1);
        if(o1 * o2 < 0 && o3 * o4 < 0) return false;
        if(o1 == 0 && on_collinear_segment(xy[i], xy[i1], xy[j])) return false;
        if(o2 == 0 && on_collinear_segment(xy[i], xy[i1], xy[j1])) return false;
        if(o3 == 0 && on_collinear_segment(xy[j], xy[j1], xy[i])) return false;
        if(o4 == 0 && on_collinear_segment(xy[j], xy[j1], xy[i1])) return false;
      }
    }
    return true;
  }

  // Sunday's crossing rule: exact with exact orientations and exact y comparisons
  int winding_number(const std::vector<Point_2>& p, const std::vector<std::array<double, 2>>& xy, const Point_2& q,
                     double qy) const
  {
    const auto orient = traits_.orientation_2_object();
    int w = 0;
    const std::size_t n = p.size();
    for(std::size_t i = 0; i < n; ++i)
    {
      const std::size_t j = (i + 1) % n;
      if(xy[i][1] <= qy)
      {
        if(xy[j][1] > qy && orient(p[i], p[j], q) == CGAL::POSITIVE) ++w;
      }
      else if(xy[j][1] <= qy && orient(p[i], p[j], q) == CGAL::NEGATIVE)
        --w;
    }
    return w;
  }

  void require_face_in_chart(std::size_t c, face_descriptor f) const
  {
    if(c >= charts_.size() || !chart_contains(c, f))
      throw Manifold_splines::Invalid_input("Affine_atlas: face " + std::to_string(index_->face_index(f)) +
                                            " is not in chart " + std::to_string(c));
  }

  void compute_preferred_charts()
  {
    const auto& m = index_->mesh;
    std::vector<int> best(m.nf, -1);
    std::fill(preferred_.begin(), preferred_.end(), -1);
    std::vector<int> depth, queue;
    std::vector<char> in_chart(m.nf, 0);
    for(std::size_t c = 0; c < charts_.size(); ++c)
    {
      const Chart& C = charts_[c];
      for(int f : C.faces) in_chart[f] = 1;
      depth.assign(C.vertices.size(), -1);
      queue.clear();
      // boundary vertices of the chart: endpoints of halfedges whose opposite face is outside
      for(int f : C.faces)
        for(int k = 0; k < 3; ++k)
        {
          const int h = m.face_he[f][k], g = m.face(h ^ 1);
          if(g >= 0 && in_chart[g]) continue;
          for(int v : {m.source(h), m.target(h)})
          {
            const int s = C.slot(v);
            if(depth[s] < 0) { depth[s] = 0; queue.push_back(s); }
          }
        }
      for(std::size_t i = 0; i < queue.size(); ++i)
      {
        const int v = C.vertices[queue[i]];
        int g0 = m.vertex_out[v], g = g0;
        do
        {
          const int fl = m.face(g), fr = m.face(g ^ 1);
          if((fl >= 0 && in_chart[fl]) || (fr >= 0 && in_chart[fr]))
          {
            const int s = C.slot(m.target(g));
            if(s >= 0 && depth[s] < 0) { depth[s] = depth[queue[i]] + 1; queue.push_back(s); }
          }
          g = m.rotate_cw(g);
        } while(g != g0);
      }
      for(int f : C.faces)
      {
        int d = 0;
        for(int k = 0; k < 3; ++k) d += (std::max)(0, depth[C.slot(m.face_vertex(f, k))]);
        if(d > best[f]) { best[f] = d; preferred_[f] = int(c); }
      }
      for(int f : C.faces) in_chart[f] = 0;
    }
  }

  std::shared_ptr<const Index> index_;
  Traits traits_;
  Manifold_splines::internal::Face_set_topology topo_;
  std::vector<Chart> charts_;
  std::vector<std::vector<std::size_t>> charts_of_face_;
  std::vector<int> preferred_;
  std::vector<int> hole_of_face_;
  std::vector<Singular_neighbourhood> holes_;
  std::map<std::pair<std::size_t, std::size_t>, Transition> transitions_;
  std::vector<std::pair<std::size_t, std::size_t>> non_disk_;
  double max_transition_residual_ = 0;
  std::string coverage_hint_;
};

namespace Manifold_splines {
namespace internal {

// vertices at graph distance < r from the seeds (r >= 1)
inline std::vector<int> vertex_ball(const Indexed_mesh& m, const std::vector<int>& seeds, int r, std::vector<int>& dist)
{
  std::vector<int> out;
  for(int v : seeds)
    if(dist[v] < 0) { dist[v] = 0; out.push_back(v); }
  for(std::size_t i = 0; i < out.size(); ++i)
  {
    const int v = out[i];
    if(dist[v] + 1 >= r || m.vertex_out[v] < 0) continue;
    int g0 = m.vertex_out[v], g = g0;
    do
    {
      const int w = m.target(g);
      if(dist[w] < 0) { dist[w] = dist[v] + 1; out.push_back(w); }
      g = m.rotate_cw(g);
    } while(g != g0);
  }
  for(int v : out) dist[v] = -1; // leave the scratch clean
  return out;
}

// faces incident to a vertex set (sorted, unique)
// Fills a face set: every component of its complement (edge-connected through faces outside the
// set) but the largest is added, and so is the star of every vertex whose faces in the set form
// several fans; repeated until nothing changes (a few rounds).
inline void make_simply_filled(const Indexed_mesh& m, std::vector<int>& faces)
{
  std::vector<char> in(m.nf, 0);
  for(int f : faces) in[f] = 1;
  for(int round = 0; round < 8; ++round)
  {
    bool changed = false;
    // complement components
    std::vector<int> comp(m.nf, -1);
    std::vector<std::vector<int>> comps;
    for(int f0 = 0; f0 < m.nf; ++f0)
    {
      if(in[f0] || comp[f0] >= 0) continue;
      comps.emplace_back();
      std::vector<int> q{f0};
      comp[f0] = int(comps.size()) - 1;
      for(std::size_t i = 0; i < q.size(); ++i)
      {
        comps.back().push_back(q[i]);
        for(int k = 0; k < 3; ++k)
        {
          const int g = m.face(m.face_he[q[i]][k] ^ 1);
          if(g >= 0 && !in[g] && comp[g] < 0) { comp[g] = comp[f0]; q.push_back(g); }
        }
      }
    }
    std::size_t largest = 0;
    for(std::size_t c = 1; c < comps.size(); ++c)
      if(comps[c].size() > comps[largest].size()) largest = c;
    for(std::size_t c = 0; c < comps.size(); ++c)
      if(c != largest)
        for(int f : comps[c]) { in[f] = 1; changed = true; }
    // pinched vertices: count the fans of set faces around every vertex of the set
    std::vector<char> seen(m.nv, 0);
    for(int f = 0; f < m.nf; ++f)
    {
      if(!in[f]) continue;
      for(int k = 0; k < 3; ++k)
      {
        const int v = m.face_vertex(f, k);
        if(seen[v]) continue;
        seen[v] = 1;
        // walk around v: count transitions from outside to inside the set
        const int h0 = m.vertex_out[v];
        if(h0 < 0) continue;
        int entries = 0, total = 0;
        int h = h0;
        std::vector<int> ring;
        do { ring.push_back(m.face(h)); h = m.rotate_cw(h); ++total; } while(h != h0 && total < 10000);
        for(std::size_t i = 0; i < ring.size(); ++i)
        {
          const int a = ring[(i + ring.size() - 1) % ring.size()], b = ring[i];
          const bool ia = a >= 0 && in[a], ib = b >= 0 && in[b];
          if(!ia && ib) ++entries;
        }
        if(entries > 1)
          for(int g : ring)
            if(g >= 0 && !in[g]) { in[g] = 1; changed = true; }
      }
    }
    if(!changed) break;
  }
  faces.clear();
  for(int f = 0; f < m.nf; ++f)
    if(in[f]) faces.push_back(f);
}

inline std::vector<int> star_faces(const Indexed_mesh& m, const std::vector<int>& verts)
{
  std::vector<int> f;
  for(int v : verts)
  {
    if(m.vertex_out[v] < 0) continue;
    int g0 = m.vertex_out[v], g = g0;
    do
    {
      if(m.face(g) >= 0) f.push_back(m.face(g));
      g = m.rotate_cw(g);
    } while(g != g0);
  }
  std::sort(f.begin(), f.end());
  f.erase(std::unique(f.begin(), f.end()), f.end());
  return f;
}

} // namespace internal

namespace internal {

template <class Atlas, class OneForm>
std::unique_ptr<Atlas>
build_one_form_atlas(std::shared_ptr<const typename Atlas::Index> index, const OneForm& omega,
                     const std::vector<Singular_cluster<typename Atlas::Triangle_mesh>>& zero_clusters,
                     const One_form_atlas_options& options, One_form_atlas_report* report,
                     const typename Atlas::Traits& traits)
{
  using Chart = typename Atlas::Chart;
  using cplx = std::complex<double>;
  const auto t0 = std::chrono::steady_clock::now();
  if(options.chart_rings < 1 || options.chart_rings > 7)
    throw Invalid_input("make_one_form_atlas: chart_rings must be in [1, 7]");
  if(options.hole_rings < 1 || options.hole_rings > 3)
    throw Invalid_input("make_one_form_atlas: hole_rings must be in [1, 3]");
  if(options.hole_separation < 1) throw Invalid_input("make_one_form_atlas: hole_separation must be >= 1");
  One_form_atlas_report rep;
  const auto& m = index->mesh;
  auto atlas = std::make_unique<Atlas>(index, traits);

  // ---- the form on local halfedges
  std::vector<cplx> w(2 * std::size_t(m.ne));
  for(int h = 0; h < 2 * m.ne; ++h) w[h] = read_one_form(omega, index->halfedges[h], 0);
  for(int e = 0; e < m.ne; ++e)
  {
    const cplx a = w[2 * e], b = w[2 * e + 1];
    if(!std::isfinite(a.real()) || !std::isfinite(a.imag()) || !std::isfinite(b.real()) || !std::isfinite(b.imag()) ||
       std::abs(a + b) > options.closedness_tolerance * (std::max)(std::abs(a), std::abs(b)))
      throw Invalid_input("make_one_form_atlas: the form is not finite and antisymmetric on edge " + std::to_string(e) +
                          " (vertices " + std::to_string(m.source(2 * e)) + ", " + std::to_string(m.target(2 * e)) + ")");
  }

  // ---- singular neighbourhoods: grow until disks, merge until separated
  struct Seed { std::vector<int> vertices, faces; int rings; };
  std::vector<Seed> seeds;
  for(const auto& zc : zero_clusters)
  {
    Seed s;
    for(auto v : zc.vertices) s.vertices.push_back(index->index(v));
    for(auto f : zc.faces)
    {
      const int fi = index->face_index(f);
      s.faces.push_back(fi);
      for(int k = 0; k < 3; ++k) s.vertices.push_back(m.face_vertex(fi, k));
    }
    if(s.vertices.empty()) throw Invalid_input("make_one_form_atlas: empty zero cluster");
    s.rings = options.hole_rings;
    seeds.push_back(std::move(s));
  }
  std::vector<int> dist(m.nv, -1);
  std::vector<std::vector<int>> hole_faces;
  auto& topo = atlas->topology();
  for(bool changed = true; changed;)
  {
    changed = false;
    hole_faces.assign(seeds.size(), {});
    for(std::size_t j = 0; j < seeds.size(); ++j)
    {
      for(;;)
      {
        std::vector<int> hf = star_faces(m, vertex_ball(m, seeds[j].vertices, seeds[j].rings, dist));
        hf.insert(hf.end(), seeds[j].faces.begin(), seeds[j].faces.end());
        std::sort(hf.begin(), hf.end());
        hf.erase(std::unique(hf.begin(), hf.end()), hf.end());
        // On coarse meshes a ball around a zero cluster often encloses pockets or pinches at a
        // vertex; fill the pockets and the stars of pinched vertices before growing further.
        if(topo.disk_test(hf) != Face_set_defect::NONE)
        {
          const std::size_t before = hf.size();
          make_simply_filled(m, hf);
          if(hf.size() != before)
          {
            ++rep.holes_filled;
            rep.hole_events.push_back("cluster " + std::to_string(j) + ": neighbourhood not a disk, " +
                                      std::to_string(hf.size() - before) + " enclosed or pinched faces added");
          }
        }
        const auto d = topo.disk_test(hf);
        if(d == Face_set_defect::NONE && int(hf.size()) < m.nf) { hole_faces[j] = std::move(hf); break; }
        if(seeds[j].rings >= options.max_hole_rings || int(hf.size()) >= m.nf)
          throw Singular_neighbourhood_failure("make_one_form_atlas: the neighbourhood of zero cluster " +
                                                 std::to_string(j) + " is not a disk up to " +
                                                 std::to_string(seeds[j].rings) + " rings (" +
                                                 face_set_defect_name(d) + ")", j);
        ++seeds[j].rings;
        ++rep.holes_grown;
        rep.hole_events.push_back("cluster " + std::to_string(j) + ": neighbourhood not a disk (" +
                                  face_set_defect_name(d) + "), grown to " + std::to_string(seeds[j].rings) +
                                  " rings");
      }
    }
    // separation: vertex sets at graph distance >= hole_separation
    std::vector<int> owner(m.nv, -1);
    for(std::size_t j = 0; j < seeds.size() && !changed; ++j)
    {
      std::vector<int> hv;
      for(int f : hole_faces[j])
        for(int k = 0; k < 3; ++k) hv.push_back(m.face_vertex(f, k));
      std::sort(hv.begin(), hv.end());
      hv.erase(std::unique(hv.begin(), hv.end()), hv.end());
      for(int v : vertex_ball(m, hv, options.hole_separation, dist))
      {
        if(owner[v] >= 0 && std::size_t(owner[v]) != j)
        {
          const std::size_t i = std::size_t(owner[v]);
          rep.hole_events.push_back("clusters " + std::to_string(i) + " and " + std::to_string(j) +
                                    ": neighbourhoods closer than " + std::to_string(options.hole_separation) +
                                    " edges, merged");
          ++rep.holes_merged;
          seeds[i].vertices.insert(seeds[i].vertices.end(), seeds[j].vertices.begin(), seeds[j].vertices.end());
          seeds[i].faces.insert(seeds[i].faces.end(), seeds[j].faces.begin(), seeds[j].faces.end());
          seeds[i].rings = (std::max)(seeds[i].rings, seeds[j].rings);
          seeds.erase(seeds.begin() + std::ptrdiff_t(j));
          changed = true;
          break;
        }
      }
      if(changed) break;
      // only the hole's own vertices are owned: dist(H_i, H_j) < sep iff the ball of H_j meets H_i
      for(int v : hv) owner[v] = int(j);
    }
  }
  for(auto& hf : hole_faces) atlas->add_hole(hf);
  rep.holes = hole_faces.size();

  // ---- closedness outside the holes
  for(int f = 0; f < m.nf; ++f)
  {
    if(atlas->hole_of_face(f) >= 0) continue;
    cplx s = 0;
    double mx = 0;
    for(int k = 0; k < 3; ++k) { s += w[m.face_he[f][k]]; mx = (std::max)(mx, std::abs(w[m.face_he[f][k]])); }
    const double rel = mx > 0 ? std::abs(s) / mx : 0.;
    rep.max_closedness_defect = (std::max)(rep.max_closedness_defect, rel);
    if(rel > options.closedness_tolerance)
      throw Invalid_input("make_one_form_atlas: the form is not closed on face " + std::to_string(f) +
                          " (relative |d1 omega| = " + std::to_string(rel) + ")");
  }

  // ---- charts
  const auto construct = traits.construct_point_2_object();
  std::vector<cplx> uv(m.nv);
  std::vector<int> stamp(m.nv, -1), fstamp(m.nf, -1), queue;
  int stamp_id = 0;
  for(int root = 0; root < m.nv; ++root)
  {
    const std::vector<int> star = star_faces(m, {root});
    int seed_face = -1;
    for(int f : star)
      if(atlas->hole_of_face(f) < 0) { seed_face = f; break; }
    if(seed_face < 0) continue; // the root is inside a hole
    bool done = false;
    for(int k = options.chart_rings; k >= 1 && !done; --k)
    {
      // faces of the k-ring outside the holes, restricted to the edge-connected part of seed_face
      std::vector<int> cand = star_faces(m, vertex_ball(m, {root}, k, dist));
      ++stamp_id;
      for(int f : cand)
        if(atlas->hole_of_face(f) < 0) fstamp[f] = stamp_id;
      Chart c;
      c.root = root;
      c.rings = k;
      c.faces.assign(1, seed_face);
      fstamp[seed_face] = -stamp_id;
      for(std::size_t i = 0; i < c.faces.size(); ++i)
        for(int j = 0; j < 3; ++j)
        {
          const int g = m.face(m.face_he[c.faces[i]][j] ^ 1);
          if(g >= 0 && fstamp[g] == stamp_id) { fstamp[g] = -stamp_id; c.faces.push_back(g); }
        }
      std::sort(c.faces.begin(), c.faces.end());
      // integrate breadth first over the chart's edges from the root
      ++stamp_id;
      const int vstamp = stamp_id;
      for(int f : c.faces) fstamp[f] = vstamp; // chart membership for the BFS
      queue.assign(1, root);
      stamp[root] = vstamp;
      uv[root] = 0;
      for(std::size_t i = 0; i < queue.size(); ++i)
      {
        const int v = queue[i];
        int g0 = m.vertex_out[v], g = g0;
        do
        {
          const int fl = m.face(g), fr = m.face(g ^ 1);
          const bool edge_in = (fl >= 0 && fstamp[fl] == vstamp) || (fr >= 0 && fstamp[fr] == vstamp);
          const int t = m.target(g);
          if(edge_in && stamp[t] != vstamp) { stamp[t] = vstamp; uv[t] = uv[v] + w[g]; queue.push_back(t); }
          g = m.rotate_cw(g);
        } while(g != g0);
      }
      // per-edge residual against the chart's scale
      double scale = 0, res = 0;
      for(int v : queue) scale = (std::max)(scale, std::abs(uv[v]));
      for(int f : c.faces)
        for(int j = 0; j < 3; ++j)
        {
          const int h = m.face_he[f][j];
          scale = (std::max)(scale, std::abs(w[h]));
          res = (std::max)(res, std::abs(uv[m.target(h)] - uv[m.source(h)] - w[h]));
        }
      const double rel = scale > 0 ? res / scale : 0.;
      Chart_defect d = Chart_defect::NONE;
      if(rel > options.integration_tolerance) d = Chart_defect::INTEGRATION_RESIDUAL;
      if(d == Chart_defect::NONE)
      {
        c.vertices = queue;
        std::sort(c.vertices.begin(), c.vertices.end());
        for(int v : c.vertices) c.coords.push_back(construct(uv[v].real(), uv[v].imag()));
        d = atlas->check_chart(c);
      }
      if(d == Chart_defect::NONE)
      {
        rep.max_integration_residual = (std::max)(rep.max_integration_residual, rel);
        ++rep.charts_with_rings[std::size_t(k)];
        atlas->push_chart(std::move(c));
        done = true;
      }
      else
        ++rep.rejections[std::size_t(d)];
    }
    if(!done) ++rep.roots_without_chart;
  }
  rep.charts = atlas->number_of_charts();
  atlas->compute_transitions(options.transition_tolerance);
  rep.transitions = atlas->transition_pairs().size();
  rep.non_disk_overlaps = atlas->non_disk_overlaps().size();
  rep.max_transition_residual = atlas->max_transition_residual();
  atlas->set_coverage_hint(" (" + std::to_string(rep.roots_without_chart) +
                           " roots got no chart; rejections: flipped " +
                           std::to_string(rep.rejections[std::size_t(Chart_defect::FLIPPED_FACE)]) + ", not a disk " +
                           std::to_string(rep.rejections[std::size_t(Chart_defect::NOT_A_DISK)]) + ")");
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if(report) *report = rep;
  atlas->check_coverage();
  return atlas;
}

} // namespace internal

/// \ingroup PkgManifoldSplinesRef
/// Builds the affine atlas of a closed complex 1-form `omega` on `tm` minus singular
/// neighbourhoods of `zero_clusters` (the user manual).
///
/// 1. Every cluster gets a neighbourhood: the faces incident to the vertices at graph distance
///    `< options.hole_rings` from it, plus its faces. A neighbourhood that is not a disk grows by one
///    ring; two neighbourhoods closer than `options.hole_separation` are merged (both are reported).
/// 2. The form must be antisymmetric and closed on every face outside the neighbourhoods.
/// 3. Every vertex with a face outside the neighbourhoods roots a candidate chart: the faces incident
///    to the vertices at distance `< k` (the edge-connected part that touches the root), developed by
///    integrating `omega` breadth first from the root (`φ(root) = 0`). It is kept when it is a disk,
///    free of singular faces, every edge develops to its form value within
///    `options.integration_tolerance` (relative), every developed face is positively oriented and the
///    boundary is simple and winds once; otherwise `k` shrinks down to 1.
/// 4. Transitions (translations) on every overlapping pair whose union is a disk.
///
/// \tparam Traits a model of `AffineAtlasTraits` whose transitions include translations (translation
///         transitions are what a 1-form atlas has), default `CGAL::Affine_atlas_traits<>`
/// \tparam OneForm a callable `halfedge_descriptor -> std::complex<double>` or a readable property
///         map with that value type, antisymmetric (`ω(opposite h) = −ω(h)`); e.g. a
///         `CGAL::Discrete_one_form<TriangleMesh, std::complex<double>>`
///
/// \throws Invalid_input (form not antisymmetric or not closed, naming the edge or face; bad options),
///         Numerical_failure (a neighbourhood that cannot be made a disk, a face outside the
///         neighbourhoods that no chart covers — the message names the face)
template <class Traits = CGAL::Affine_atlas_traits<>, class TriangleMesh, class OneForm>
std::unique_ptr<CGAL::Affine_atlas<TriangleMesh, Traits>>
make_one_form_atlas(const TriangleMesh& tm, const OneForm& omega,
                    const std::vector<Singular_cluster<TriangleMesh>>& zero_clusters,
                    const One_form_atlas_options& options = One_form_atlas_options(),
                    One_form_atlas_report* report = nullptr, const Traits& traits = Traits())
{
  using Atlas = CGAL::Affine_atlas<TriangleMesh, Traits>;
  auto index = std::make_shared<const typename Atlas::Index>(tm, get_const_property_map(CGAL::vertex_point, tm));
  return internal::build_one_form_atlas<Atlas>(index, omega, zero_clusters, options, report, traits);
}

/// \ingroup PkgManifoldSplinesRef
/// `make_one_form_atlas()` with an explicit vertex point map (a model of `ReadablePropertyMap`).
template <class Traits, class TriangleMesh, class OneForm, class VertexPointMap>
std::unique_ptr<CGAL::Affine_atlas<TriangleMesh, Traits, VertexPointMap>>
make_one_form_atlas(const TriangleMesh& tm, const OneForm& omega,
                    const std::vector<Singular_cluster<TriangleMesh>>& zero_clusters,
                    const One_form_atlas_options& options, One_form_atlas_report* report, const Traits& traits,
                    VertexPointMap vpm)
{
  using Atlas = CGAL::Affine_atlas<TriangleMesh, Traits, VertexPointMap>;
  auto index = std::make_shared<const typename Atlas::Index>(tm, vpm);
  return internal::build_one_form_atlas<Atlas>(index, omega, zero_clusters, options, report, traits);
}

/// \ingroup PkgManifoldSplinesRef
/// The zero clusters of `CGAL::One_form_zeros` (e.g. `Holomorphic_one_form::zeros()`) as input of
/// `make_one_form_atlas()`: `make_one_form_atlas(tm, hf.form(), zero_clusters_of(hf.zeros()))`.
template <class TriangleMesh>
std::vector<Singular_cluster<TriangleMesh>> zero_clusters_of(const CGAL::One_form_zeros<TriangleMesh>& zeros)
{
  std::vector<Singular_cluster<TriangleMesh>> r(zeros.number_of_clusters());
  for(std::size_t i = 0; i < r.size(); ++i)
  {
    r[i].vertices = zeros.cluster_vertices(i);
    r[i].faces = zeros.cluster_faces(i);
  }
  return r;
}

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_AFFINE_ATLAS_H
