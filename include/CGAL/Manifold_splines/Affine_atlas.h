// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_AFFINE_ATLAS_H
#define CGAL_MANIFOLD_SPLINES_AFFINE_ATLAS_H

/// \file Affine_atlas.h
/// Affine atlases of a triangle mesh minus singular neighbourhoods (the user manual): charts that
/// are topological disks with developed vertex coordinates, transitions in a group fixed by an
/// `AffineAtlasTraits` model, and the removed singular neighbourhoods. The atlases of a closed
/// complex 1-form are built by `make_one_form_atlas()` (One_form_atlas.h). Every combinatorial
/// decision (disk tests, orientation of developed faces, simplicity and winding of chart
/// boundaries) is exact.

#include <CGAL/Manifold_splines/Affine_atlas_traits.h>
#include <CGAL/Manifold_splines/Exceptions.h>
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

namespace internal {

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

} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_AFFINE_ATLAS_H
