// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_MESH_VALIDATION_H
#define CGAL_MANIFOLD_SPLINES_MESH_VALIDATION_H

/// \file Mesh_validation.h
/// Layer 1 of the package: checks that an input is a triangulated, finite, non-degenerate, oriented
/// 2-manifold (connected unless allowed), on a `FaceGraph` (`validate_mesh()`), on an indexed polygon
/// soup (`validate_polygon_soup()`, which can also see what a halfedge structure cannot represent:
/// non-manifold edges and inconsistent orientation) and on a file (`read_triangle_mesh()`).
/// Every decision is exact (integer combinatorics, `CGAL::collinear` and the self-intersection test
/// through `Exact_predicates_inexact_constructions_kernel` on the double coordinates).

#include <CGAL/Manifold_splines/Coordinate_normalization.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/internal/Ply_scanner.h>
#include <CGAL/Manifold_splines/internal/Soup_analysis.h>
#include <CGAL/Manifold_splines/internal/Strict_obj_stl_reader.h>
#include <CGAL/Manifold_splines/internal/Strict_off_reader.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// Reason codes of the validation. `to_string(Mesh_problem)` gives the identifier as text
/// (`"non_manifold_edge"`), stable for JSON reports.
enum class Mesh_problem {
  empty_input,                ///< no face (or an empty file)
  unreadable_file,            ///< the file cannot be opened or parsed; the message names the line
  not_triangle,               ///< a face with other than 3 vertices
  non_finite_coordinate,      ///< a NaN or infinite coordinate
  coordinate_out_of_range,    ///< a coordinate of magnitude above `max_coordinate_magnitude` (1e150)
  non_manifold_edge,          ///< an edge shared by more than two faces (soups only)
  non_manifold_vertex,        ///< the faces around a vertex form several fans
  non_orientable,             ///< a part of the surface admits no consistent orientation (Möbius strip)
  inconsistent_orientation,   ///< orientable, but two faces on an edge run it in the same direction
  degenerate_face,            ///< a repeated vertex index, exactly collinear corners, area below tolerance, or an angle below `Mesh_validation_options::min_angle_sine`
  several_components,         ///< more than one connected component (through shared vertices)
  duplicate_vertex_position,  ///< two referenced vertices at exactly the same position (warning)
  unreferenced_vertex,        ///< a vertex used by no face (warning)
  self_intersection,          ///< two faces intersect away from their shared elements (warning)
  vertex_index_out_of_range   ///< a soup face refers to a vertex index `>= points.size()`
};

/// \ingroup PkgManifoldSplinesRef
/// An error makes the input unacceptable for the package; a warning is information.
enum class Severity { warning, error };

/// \ingroup PkgManifoldSplinesRef
/// The identifier of `p` as text, e.g. `"non_manifold_edge"`.
inline const char* to_string(Mesh_problem p)
{
  switch(p) {
    case Mesh_problem::empty_input: return "empty_input";
    case Mesh_problem::unreadable_file: return "unreadable_file";
    case Mesh_problem::not_triangle: return "not_triangle";
    case Mesh_problem::non_finite_coordinate: return "non_finite_coordinate";
    case Mesh_problem::coordinate_out_of_range: return "coordinate_out_of_range";
    case Mesh_problem::non_manifold_edge: return "non_manifold_edge";
    case Mesh_problem::non_manifold_vertex: return "non_manifold_vertex";
    case Mesh_problem::non_orientable: return "non_orientable";
    case Mesh_problem::inconsistent_orientation: return "inconsistent_orientation";
    case Mesh_problem::degenerate_face: return "degenerate_face";
    case Mesh_problem::several_components: return "several_components";
    case Mesh_problem::duplicate_vertex_position: return "duplicate_vertex_position";
    case Mesh_problem::unreferenced_vertex: return "unreferenced_vertex";
    case Mesh_problem::self_intersection: return "self_intersection";
    case Mesh_problem::vertex_index_out_of_range: return "vertex_index_out_of_range";
  }
  return "unknown";
}

/// \ingroup PkgManifoldSplinesRef
/// `"warning"` or `"error"`.
inline const char* to_string(Severity s) { return s == Severity::error ? "error" : "warning"; }

/// \ingroup PkgManifoldSplinesRef
/// One problem found by the validation.
struct Mesh_issue
{
  Mesh_problem problem;              ///< the reason code
  Severity severity;                 ///< error (input refused) or warning
  std::string message;               ///< human-readable, names the first offending elements
  /// The first offending elements (at most `Mesh_validation_options::max_listed_elements`): vertex
  /// indices (non-finite, non-manifold vertex, duplicate position, unreferenced), face indices
  /// (not triangle, degenerate, orientation, several components: the first face of each component,
  /// self-intersection: the faces of the pairs), endpoint pairs `u0, v0, u1, v1, ...` for non-manifold
  /// edges; empty for file problems. Indices follow the iteration order of `vertices(tm)` and
  /// `faces(tm)` for a mesh, the positions in the ranges for a soup.
  std::vector<std::size_t> elements;
  std::size_t count = 0;             ///< how many elements (faces, vertices, edges, pairs, components) in all
};

/// \ingroup PkgManifoldSplinesRef
/// Everything the validation found, plus the repairs that were applied (by `read_triangle_mesh()`).
struct Mesh_validation_report
{
  std::vector<Mesh_issue> issues;    ///< errors and warnings, at most one issue per `Mesh_problem`
  std::vector<std::string> repairs;  ///< what was changed in the input, one sentence each
  std::vector<std::string> notes;    ///< what was not checked and why, format details
  std::string source;                ///< the file name when read from a file
  std::size_t number_of_vertices = 0;        ///< of the mesh or soup checked (`read_triangle_mesh()`: of the mesh built)
  std::size_t number_of_faces = 0;           ///< of the mesh or soup checked (`read_triangle_mesh()`: of the mesh built)
  std::size_t number_of_components = 0;      ///< through shared vertices
  std::size_t number_of_boundary_edges = 0;  ///< edges with exactly one incident face
  /// Set by `read_triangle_mesh()`: for each vertex of the mesh built (in the order of `vertices(tm)`),
  /// its index among the vertices of the file (after the welding of an STL soup). Vertices of the file
  /// that no face uses are dropped, and the copies made by a non-manifold-vertex repair refer to their
  /// original, so per-vertex data given in file order (a scalar field) maps to the mesh through it.
  std::vector<std::size_t> source_vertex;
  std::size_t number_of_source_vertices = 0; ///< vertices in the file (after STL welding)

  /// `true` when no issue is an error.
  bool is_valid() const
  {
    return std::none_of(issues.begin(), issues.end(),
                        [](const Mesh_issue& i) { return i.severity == Severity::error; });
  }
  /// `true` when some issue (error or warning) has reason `p`.
  bool has(Mesh_problem p) const { return find(p) != nullptr; }
  /// `true` when some issue with reason `p` is an error.
  bool has_error(Mesh_problem p) const
  {
    const Mesh_issue* i = find(p);
    return i != nullptr && i->severity == Severity::error;
  }
  /// The issue with reason `p`, or `nullptr`.
  const Mesh_issue* find(Mesh_problem p) const
  {
    for(const Mesh_issue& i : issues)
      if(i.problem == p) return &i;
    return nullptr;
  }
  /// A multi-line summary: counts, then one line per issue, repair and note.
  std::string to_string() const
  {
    std::ostringstream os;
    if(!source.empty()) os << source << ": ";
    if(has(Mesh_problem::unreadable_file))
      os << "not read: INVALID\n";
    else
      os << number_of_vertices << " vertices, " << number_of_faces << " faces, " << number_of_components
         << " component(s), " << number_of_boundary_edges << " boundary edge(s): "
         << (is_valid() ? "valid" : "INVALID") << "\n";
    for(const Mesh_issue& i : issues)
      os << "  " << Manifold_splines::to_string(i.severity) << " [" << Manifold_splines::to_string(i.problem)
         << "] " << i.message << "\n";
    for(const std::string& r : repairs) os << "  repair: " << r << "\n";
    for(const std::string& n : notes) os << "  note: " << n << "\n";
    return os.str();
  }
};

/// \ingroup PkgManifoldSplinesRef
/// Thrown by `require_valid_mesh()` and `read_triangle_mesh()` when the input is refused; carries the
/// full report.
class Invalid_mesh : public Invalid_input
{
public:
  /// `what()` is `report.to_string()`.
  explicit Invalid_mesh(Mesh_validation_report report)
    : Invalid_input("invalid mesh: " + report.to_string()), report_(std::move(report))
  {}
  /// the report that caused the refusal
  const Mesh_validation_report& report() const { return report_; }

private:
  Mesh_validation_report report_;
};

/// \ingroup PkgManifoldSplinesRef
/// Settings of `validate_mesh()`, `validate_polygon_soup()` and `require_valid_mesh()`.
struct Mesh_validation_options
{
  /// several connected components are then a warning instead of an error
  bool allow_several_components = false;
  /// run `CGAL::Polygon_mesh_processing::self_intersections()` (meshes only; a warning, never an error)
  bool check_self_intersections = true;
  /// a face is degenerate when its corners are exactly collinear, and also, when this is positive,
  /// when its area is `<= degenerate_area_tolerance * (bounding-box diagonal)^2` (a relative test,
  /// evaluated in the unit box: the same answer in any units)
  double degenerate_area_tolerance = 0;
  /// a triangle with an angle whose sine is below this is degenerate too (0: no limit). The cotangent
  /// weights of a needle of angle \f$\theta\f$, about \f$1/\theta\f$ and \f$\theta/2\f$, differ by
  /// \f$2/\theta^2\f$: beyond \f$1/\varepsilon \approx 4.5\cdot 10^{15}\f$ (\f$\theta \approx 2\cdot
  /// 10^{-8}\f$) the Laplacian loses its small weights to round-off. Scale-free (a ratio); the
  /// smallest sine of the meshes of the test data is 9.4e-5, a torus stretched 1e9 times along its
  /// axis has 6.2e-10.
  double min_angle_sine = 1e-8;
  /// above this number of faces the self-intersection test is skipped (with a note in the report):
  /// it costs about 0.15 s per 100k faces on the reference machine (0.37 s on 269k faces)
  std::size_t self_intersection_face_limit = 300000;
  /// at most this many elements are listed in every `Mesh_issue::elements`
  std::size_t max_listed_elements = 16;
};

/// \ingroup PkgManifoldSplinesRef
/// Settings of `read_triangle_mesh()`. Repairs are applied only when the corresponding problem is the
/// only kind of error, and every repair is listed in `Mesh_validation_report::repairs`.
struct Mesh_reading_options
{
  /// re-orient an orientable but inconsistently oriented soup (`orient_polygon_soup()`)
  bool orient_if_possible = false;
  /// duplicate non-manifold vertices, one copy per fan (`orient_polygon_soup()` on the soup)
  bool split_non_manifold_vertices = false;
  /// several components are then a warning (overrides `validation.allow_several_components`)
  bool allow_several_components = false;
  /// the other validation settings
  Mesh_validation_options validation = Mesh_validation_options();
};

namespace internal {

// Keeps the first `max` entries of `v`.
inline std::vector<std::size_t> first_elements(const std::vector<std::size_t>& v, std::size_t max)
{
  return std::vector<std::size_t>(v.begin(), v.begin() + std::min(v.size(), max));
}

inline std::string list_elements(const std::vector<std::size_t>& v, std::size_t max = 5)
{
  std::string s;
  for(std::size_t i = 0; i < v.size() && i < max; ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  if(v.size() > max) s += ", ...";
  return s;
}

inline void add_issue(Mesh_validation_report& r, Mesh_problem p, Severity s, std::string msg,
                      std::vector<std::size_t> elements, std::size_t count)
{
  r.issues.push_back(Mesh_issue{p, s, std::move(msg), std::move(elements), count});
}

// Turns the raw findings of the soup analysis into the report's issues.
inline Mesh_validation_report make_report(const Soup_findings& f, const Mesh_validation_options& o,
                                          bool is_soup)
{
  Mesh_validation_report r;
  const std::size_t mx = o.max_listed_elements;
  r.number_of_vertices = f.number_of_vertices;
  r.number_of_faces = f.number_of_faces;
  r.number_of_components = f.number_of_components;
  r.number_of_boundary_edges = f.number_of_boundary_edges;
  const Severity E = Severity::error, W = Severity::warning;
  if(f.number_of_faces == 0) {
    add_issue(r, Mesh_problem::empty_input, E,
              "the input has no face (" + std::to_string(f.number_of_vertices) + " vertices)", {}, 0);
  }
  if(!f.non_triangle_faces.empty())
    add_issue(r, Mesh_problem::not_triangle, E,
              std::to_string(f.non_triangle_faces.size()) + " face(s) are not triangles (faces " +
                  list_elements(f.non_triangle_faces) + "); triangulate the input first",
              first_elements(f.non_triangle_faces, mx), f.non_triangle_faces.size());
  if(!f.non_finite_vertices.empty())
    add_issue(r, Mesh_problem::non_finite_coordinate, E,
              std::to_string(f.non_finite_vertices.size()) + " vertex(es) have a NaN or infinite coordinate (vertices " +
                  list_elements(f.non_finite_vertices) + ")",
              first_elements(f.non_finite_vertices, mx), f.non_finite_vertices.size());
  if(!f.out_of_range_vertices.empty())
    add_issue(r, Mesh_problem::coordinate_out_of_range, E,
              std::to_string(f.out_of_range_vertices.size()) + " vertex(es) are beyond the coordinate limit (vertices " +
                  list_elements(f.out_of_range_vertices) + "): " +
                  coordinate_limit_message(f.out_of_range_vertices.front(), f.first_out_of_range_point),
              first_elements(f.out_of_range_vertices, mx), f.out_of_range_vertices.size());
  if(f.non_manifold_edge_count > 0) {
    std::string e;
    for(std::size_t i = 0; i + 1 < f.non_manifold_edges.size() && i < 6; i += 2)
      e += (i ? ", " : "") + std::string("(") + std::to_string(f.non_manifold_edges[i]) + "," +
           std::to_string(f.non_manifold_edges[i + 1]) + ")";
    add_issue(r, Mesh_problem::non_manifold_edge, E,
              std::to_string(f.non_manifold_edge_count) + " edge(s) are shared by more than two faces (edges " + e +
                  (f.non_manifold_edge_count > 3 ? ", ..." : "") + ")",
              first_elements(f.non_manifold_edges, 2 * mx), f.non_manifold_edge_count);
  }
  if(!f.non_manifold_vertices.empty())
    add_issue(r, Mesh_problem::non_manifold_vertex, E,
              std::to_string(f.non_manifold_vertices.size()) +
                  " vertex(es) are non-manifold: their faces form several fans (vertices " +
                  list_elements(f.non_manifold_vertices) + "); Mesh_reading_options::split_non_manifold_vertices splits them",
              first_elements(f.non_manifold_vertices, mx), f.non_manifold_vertices.size());
  if(f.non_orientable_parts > 0)
    add_issue(r, Mesh_problem::non_orientable, E,
              std::to_string(f.non_orientable_parts) +
                  " edge-connected part(s) are non-orientable, like a Moebius strip (orientation conflict at face(s) " +
                  list_elements(f.non_orientable_faces) + ")",
              first_elements(f.non_orientable_faces, mx), f.non_orientable_parts);
  if(f.inconsistent_edge_count > 0)
    add_issue(r, Mesh_problem::inconsistent_orientation, E,
              "the surface is orientable but " + std::to_string(f.inconsistent_edge_count) +
                  " edge(s) are traversed in the same direction by both their faces (faces " +
                  list_elements(f.inconsistent_faces) + "); Mesh_reading_options::orient_if_possible re-orients",
              first_elements(f.inconsistent_faces, mx), f.inconsistent_edge_count);
  if(!f.bad_index_faces.empty())
    add_issue(r, Mesh_problem::vertex_index_out_of_range, E,
              std::to_string(f.bad_index_faces.size()) + " face(s) refer to a vertex index >= " +
                  std::to_string(f.number_of_vertices) + " (faces " + list_elements(f.bad_index_faces) + ")",
              first_elements(f.bad_index_faces, mx), f.bad_index_faces.size());
  {
    std::vector<std::size_t> deg(f.repeated_index_faces);
    deg.insert(deg.end(), f.collinear_faces.begin(), f.collinear_faces.end());
    deg.insert(deg.end(), f.small_area_faces.begin(), f.small_area_faces.end());
    deg.insert(deg.end(), f.needle_faces.begin(), f.needle_faces.end());
    std::sort(deg.begin(), deg.end());
    if(!deg.empty()) {
      std::string m = std::to_string(deg.size()) + " degenerate face(s) (faces " + list_elements(deg) + "):";
      if(!f.repeated_index_faces.empty())
        m += " " + std::to_string(f.repeated_index_faces.size()) + " with a repeated vertex index;";
      if(!f.collinear_faces.empty())
        m += " " + std::to_string(f.collinear_faces.size()) + " with exactly collinear corners (zero area);";
      if(!f.small_area_faces.empty())
        m += " " + std::to_string(f.small_area_faces.size()) + " with an area below the tolerance;";
      if(!f.needle_faces.empty())
        m += " " + std::to_string(f.needle_faces.size()) + " with an angle whose sine is below the limit " +
             short_number(o.min_angle_sine) + " (smallest: " + short_number(f.smallest_angle_sine) + " at face " +
             std::to_string(f.smallest_angle_face) +
             "; the cotangent weights of such a face differ by a factor of about 2/sine^2, beyond the 1/epsilon "
             "of double precision: remesh the input, or undo an anisotropic scaling);";
      m.pop_back();
      add_issue(r, Mesh_problem::degenerate_face, E, m, first_elements(deg, mx), deg.size());
    }
  }
  if(f.number_of_components > 1)
    add_issue(r, Mesh_problem::several_components, o.allow_several_components ? W : E,
              "the input has " + std::to_string(f.number_of_components) +
                  " connected components (first faces " + list_elements(f.component_first_faces) + ")" +
                  (o.allow_several_components ? "" : "; process them one by one or allow several components"),
              first_elements(f.component_first_faces, mx), f.number_of_components);
  if(!f.duplicate_position_vertices.empty())
    add_issue(r, Mesh_problem::duplicate_vertex_position, W,
              std::to_string(f.duplicate_position_vertices.size()) +
                  " vertex(es) repeat the exact position of another vertex (vertices " +
                  list_elements(f.duplicate_position_vertices) + ")",
              first_elements(f.duplicate_position_vertices, mx), f.duplicate_position_vertices.size());
  if(!f.unreferenced_vertices.empty())
    add_issue(r, Mesh_problem::unreferenced_vertex, W,
              std::to_string(f.unreferenced_vertices.size()) + " vertex(es) belong to no face (vertices " +
                  list_elements(f.unreferenced_vertices) + ")" + (is_soup ? "" : " (isolated vertices)"),
              first_elements(f.unreferenced_vertices, mx), f.unreferenced_vertices.size());
  return r;
}

// Reads the vertex point map as EPICK points, so that exact predicates do not depend on the user's
// kernel (a `Simple_cartesian<double>` mesh is tested exactly too).
template <class VertexPointMap>
struct Epick_point_map
{
  typedef typename boost::property_traits<VertexPointMap>::key_type key_type;
  typedef CGAL::Exact_predicates_inexact_constructions_kernel::Point_3 value_type;
  typedef value_type reference;
  typedef boost::readable_property_map_tag category;
  VertexPointMap vpm;
  friend value_type get(const Epick_point_map& m, const key_type& k)
  {
    const auto& p = get(m.vpm, k);
    return value_type(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
};

// Self-intersection test (a warning): only on meshes that passed everything else, below the size limit.
template <class TriangleMesh, class VertexPointMap>
void check_self_intersections(const TriangleMesh& tm, VertexPointMap vpm, const Mesh_validation_options& o,
                              Mesh_validation_report& r)
{
  typedef typename boost::graph_traits<TriangleMesh>::face_descriptor face_descriptor;
  if(!o.check_self_intersections) return;
  if(!r.is_valid()) {
    r.notes.push_back("self-intersections not checked: the mesh already has errors");
    return;
  }
  if(r.number_of_faces > o.self_intersection_face_limit) {
    r.notes.push_back("self-intersections not checked: " + std::to_string(r.number_of_faces) +
                      " faces exceed Mesh_validation_options::self_intersection_face_limit = " +
                      std::to_string(o.self_intersection_face_limit));
    return;
  }
  std::vector<std::pair<face_descriptor, face_descriptor> > pairs;
  Epick_point_map<VertexPointMap> epm{vpm};
  try {
    CGAL::Polygon_mesh_processing::self_intersections(
        tm, std::back_inserter(pairs),
        CGAL::parameters::vertex_point_map(epm).geom_traits(CGAL::Exact_predicates_inexact_constructions_kernel()));
  } catch(const std::exception& e) {
    r.notes.push_back(std::string("self-intersection test failed: ") + e.what());
    return;
  }
  if(pairs.empty()) return;
  auto fim = get(CGAL::dynamic_face_property_t<std::size_t>(), tm);
  std::size_t i = 0;
  for(face_descriptor f : faces(tm)) put(fim, f, i++);
  std::vector<std::size_t> el;
  for(std::size_t k = 0; k < pairs.size() && el.size() + 1 < o.max_listed_elements; ++k) {
    el.push_back(get(fim, pairs[k].first));
    el.push_back(get(fim, pairs[k].second));
  }
  add_issue(r, Mesh_problem::self_intersection, Severity::warning,
            std::to_string(pairs.size()) + " pair(s) of faces intersect (first pair: faces " +
                std::to_string(el[0]) + " and " + std::to_string(el[1]) +
                "); the algorithms are intrinsic and proceed, but the geometry is not an embedding",
            el, pairs.size());
}

} // namespace internal

/// \ingroup PkgManifoldSplinesRef
/// Validates an indexed polygon soup: non-triangle faces, indices out of range, non-finite
/// coordinates, degenerate faces (repeated index, exactly collinear corners, area below tolerance),
/// non-manifold edges and vertices, non-orientable parts versus orientable but inconsistently oriented
/// ones (faces are oriented by a breadth-first search over manifold edges), connected components,
/// duplicate positions, unreferenced vertices. Self-intersections are not tested on soups.
///
/// \tparam PointRange a random-access range of points with `operator[]` for the three Cartesian
///         coordinates (`Point_3` of any kernel, `std::array<double,3>`)
/// \tparam PolygonRange a range of ranges of vertex indices (e.g. `std::vector<std::vector<std::size_t>>`)
/// \return the report; never throws on bad input.
template <class PointRange, class PolygonRange>
Mesh_validation_report validate_polygon_soup(const PointRange& points, const PolygonRange& polygons,
                                             const Mesh_validation_options& options = Mesh_validation_options())
{
  std::vector<std::array<double, 3> > pts;
  pts.reserve(static_cast<std::size_t>(std::distance(std::begin(points), std::end(points))));
  for(const auto& p : points)
    pts.push_back({{CGAL::to_double(p[0]), CGAL::to_double(p[1]), CGAL::to_double(p[2])}});
  return internal::make_report(
      internal::analyze_soup(pts, polygons, options.degenerate_area_tolerance, options.min_angle_sine), options, true);
}

/// \ingroup PkgManifoldSplinesRef
/// Validates a face graph: the checks of `validate_polygon_soup()` that a halfedge structure can
/// fail (non-triangle faces, non-finite coordinates, degenerate faces, non-manifold (pinched)
/// vertices, components, duplicate positions, isolated vertices), then, when everything else is fine
/// and the mesh is not larger than `options.self_intersection_face_limit`, self-intersections (a
/// warning with the number of intersecting pairs).
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `HalfedgeGraph` (`Surface_mesh`, `Polyhedron_3`, ...)
/// \tparam NamedParameters a sequence of named parameters
/// \param tm the mesh
/// \param options the validation settings
/// \param np \cgalNamedParamsBegin
///   \cgalParamNBegin{vertex_point_map}
///     \cgalParamDescription{a property map associating points to the vertices of `tm`}
///     \cgalParamDefault{`boost::get(CGAL::vertex_point, tm)`}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
/// \return the report (vertex and face indices follow the iteration order of `vertices(tm)`,
///         `faces(tm)`); never throws on bad input.
template <class TriangleMesh, typename CGAL_NP_TEMPLATE_PARAMETERS>
Mesh_validation_report validate_mesh(const TriangleMesh& tm, const Mesh_validation_options& options,
                                     const CGAL_NP_CLASS& np = parameters::default_values())
{
  typedef typename boost::graph_traits<TriangleMesh>::vertex_descriptor vertex_descriptor;
  typedef typename boost::graph_traits<TriangleMesh>::face_descriptor face_descriptor;
  typedef typename boost::graph_traits<TriangleMesh>::halfedge_descriptor halfedge_descriptor;
  using parameters::choose_parameter;
  using parameters::get_parameter;
  auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point), get_const_property_map(CGAL::vertex_point, tm));

  // The mesh as an index soup, so that mesh and soup are judged by one piece of code.
  auto vim = get(CGAL::dynamic_vertex_property_t<std::size_t>(), tm);
  std::vector<std::array<double, 3> > pts;
  pts.reserve(static_cast<std::size_t>(num_vertices(tm)));
  std::size_t i = 0;
  for(vertex_descriptor v : vertices(tm)) {
    put(vim, v, i++);
    const auto& p = get(vpm, v);
    pts.push_back({{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())}});
  }
  std::vector<std::vector<std::size_t> > polys;
  polys.reserve(static_cast<std::size_t>(num_faces(tm)));
  for(face_descriptor f : faces(tm)) {
    polys.emplace_back();
    for(halfedge_descriptor h : halfedges_around_face(halfedge(f, tm), tm)) polys.back().push_back(get(vim, target(h, tm)));
  }
  Mesh_validation_report r =
      internal::make_report(internal::analyze_soup(pts, polys, options.degenerate_area_tolerance, options.min_angle_sine),
                            options, false);
  internal::check_self_intersections(tm, vpm, options, r);
  return r;
}

/// \ingroup PkgManifoldSplinesRef
/// `validate_mesh(tm, Mesh_validation_options(), np)`.
template <class TriangleMesh, typename CGAL_NP_TEMPLATE_PARAMETERS>
Mesh_validation_report validate_mesh(const TriangleMesh& tm, const CGAL_NP_CLASS& np = parameters::default_values())
{
  return validate_mesh(tm, Mesh_validation_options(), np);
}

/// \ingroup PkgManifoldSplinesRef
/// Validates `tm` like `validate_mesh()` and throws `Invalid_mesh` (with the report) when it has an
/// error. \return the report when valid (it may hold warnings).
template <class TriangleMesh, typename CGAL_NP_TEMPLATE_PARAMETERS>
Mesh_validation_report require_valid_mesh(const TriangleMesh& tm, const Mesh_validation_options& options,
                                          const CGAL_NP_CLASS& np = parameters::default_values())
{
  Mesh_validation_report r = validate_mesh(tm, options, np);
  if(!r.is_valid()) throw Invalid_mesh(std::move(r));
  return r;
}

/// \ingroup PkgManifoldSplinesRef
/// `require_valid_mesh(tm, Mesh_validation_options(), np)`.
template <class TriangleMesh, typename CGAL_NP_TEMPLATE_PARAMETERS>
Mesh_validation_report require_valid_mesh(const TriangleMesh& tm, const CGAL_NP_CLASS& np = parameters::default_values())
{
  return require_valid_mesh(tm, Mesh_validation_options(), np);
}

namespace internal {

// Records which polygons `orient_polygon_soup()` reversed (the visitor is copied: keep a pointer).
struct Orientation_recorder : public CGAL::Polygon_mesh_processing::Default_orientation_visitor
{
  std::vector<char>* reversed;
  explicit Orientation_recorder(std::vector<char>* r) : reversed(r) {}
  void polygon_orientation_reversed(std::size_t id)
  {
    if(id < reversed->size()) (*reversed)[id] ^= 1;  // reversed twice = unchanged
  }
};

[[noreturn]] inline void throw_file_problem(const std::string& filename, Mesh_problem p, const std::string& msg)
{
  Mesh_validation_report r;
  r.source = filename;
  add_issue(r, p, Severity::error, msg, {}, 0);
  throw Invalid_mesh(std::move(r));
}

// For each point of the repaired soup, the point of the file it stands for: itself, or for a copy made
// by the non-manifold-vertex repair (appended after the file's points) the corner of the same polygon
// at the same position in the polygon as read. Polygons keep their order through the repair.
inline std::vector<std::size_t> soup_sources(std::size_t file_vertices,
                                             const std::vector<std::vector<std::size_t> >& file_polygons,
                                             const std::vector<std::array<double, 3> >& points,
                                             const std::vector<std::vector<std::size_t> >& polygons)
{
  std::vector<std::size_t> source(points.size());
  for(std::size_t i = 0; i < points.size(); ++i) source[i] = i;
  if(points.size() == file_vertices || polygons.size() != file_polygons.size()) return source;
  for(std::size_t f = 0; f < polygons.size(); ++f)
    for(std::size_t q : polygons[f]) {
      if(q < file_vertices || q >= points.size()) continue;
      for(std::size_t o : file_polygons[f])
        if(o < file_vertices && points[o] == points[q]) source[q] = o;
    }
  return source;
}

// Removes the points no polygon uses (they carry no surface and would be fitted as data), renumbering
// the polygons and `source`; says so in `repairs`.
inline void drop_unreferenced_vertices(std::vector<std::array<double, 3> >& points,
                                       std::vector<std::vector<std::size_t> >& polygons,
                                       std::vector<std::size_t>& source, std::vector<std::string>& repairs)
{
  const std::size_t none = static_cast<std::size_t>(-1);
  std::vector<std::size_t> renumber(points.size(), none);
  for(const auto& poly : polygons)
    for(std::size_t v : poly)
      if(v < points.size()) renumber[v] = 0;
  std::size_t kept = 0;
  for(std::size_t& r : renumber)
    if(r != none) r = kept++;
  if(kept == points.size()) return;
  std::vector<std::array<double, 3> > p(kept);
  std::vector<std::size_t> s(kept);
  std::vector<std::size_t> dropped;
  for(std::size_t i = 0; i < points.size(); ++i) {
    if(renumber[i] == none) { dropped.push_back(source[i]); continue; }
    p[renumber[i]] = points[i];
    s[renumber[i]] = source[i];
  }
  for(auto& poly : polygons)
    for(std::size_t& v : poly)
      if(v < renumber.size()) v = renumber[v];
  points.swap(p);
  source.swap(s);
  repairs.push_back("dropped " + std::to_string(dropped.size()) + " vertex(es) that no face uses (file vertices " +
                    list_elements(dropped) + ")");
}

inline std::string lower_extension(const std::string& filename)
{
  const std::size_t dot = filename.find_last_of('.');
  const std::size_t slash = filename.find_last_of("/\\");
  if(dot == std::string::npos || (slash != std::string::npos && dot < slash)) return std::string();
  std::string e = filename.substr(dot + 1);
  for(char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// Welds exactly equal finite coordinates of an STL soup (every triangle stores its own corners); a
// non-finite corner stays on its own, for the validation to report (NaN has no order to key a map on).
inline void weld_stl_soup(std::vector<std::array<double, 3> >& points, std::vector<std::vector<std::size_t> >& polygons,
                          std::vector<std::string>& notes)
{
  std::map<std::array<double, 3>, std::size_t> index;
  std::vector<std::size_t> remap(points.size());
  std::vector<std::array<double, 3> > welded;
  for(std::size_t k = 0; k < points.size(); ++k) {
    const std::array<double, 3>& p = points[k];
    if(!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) {
      remap[k] = welded.size();
      welded.push_back(p);
      continue;
    }
    auto it = index.emplace(p, welded.size());
    if(it.second) welded.push_back(p);
    remap[k] = it.first->second;
  }
  for(auto& poly : polygons)
    for(auto& id : poly)
      if(id < remap.size()) id = remap[id];
  if(welded.size() != points.size())
    notes.push_back("STL welded on exact coordinates: " + std::to_string(points.size()) + " -> " +
                    std::to_string(welded.size()) + " vertices");
  points.swap(welded);
}

// Turns the result of one of the strict readers into the soup, or throws Invalid_mesh naming the line.
inline void take_strict_soup(const std::string& filename, Off_read_result& o, std::vector<std::array<double, 3> >& points,
                             std::vector<std::vector<std::size_t> >& polygons)
{
  if(o.empty_file) throw_file_problem(filename, Mesh_problem::empty_input, "file '" + filename + "' is empty");
  if(!o.ok)
    throw_file_problem(filename, Mesh_problem::unreadable_file,
                       "'" + filename + "'" + (o.line ? ", line " + std::to_string(o.line) : std::string()) + ": " +
                           o.error);
  points = std::move(o.points);
  polygons = std::move(o.polygons);
}

// A PLY file goes to CGAL's reader only after our scanner accepted its header and whole body: CGAL's
// reader crashes on a property before any element, and resizes to any list count the body holds.
inline void read_ply_soup(const std::string& filename, std::size_t file_size, std::vector<std::array<double, 3> >& points,
                          std::vector<std::vector<std::size_t> >& polygons)
{
  const Ply_scan_result scan = scan_ply(filename, file_size, [](Ply_scan_result& h) {
    ply_check_mesh_header(h);
    return Ply_capture();
  });
  if(!scan.ok)
    throw_file_problem(filename, Mesh_problem::unreadable_file,
                       "'" + filename + "'" + (scan.line ? ", line " + std::to_string(scan.line) : std::string()) +
                           ": " + scan.error);
  typedef CGAL::Exact_predicates_inexact_constructions_kernel::Point_3 P;
  std::vector<P> pts;
  bool ok = false;
  std::string why;
  try {
    ok = CGAL::IO::read_PLY(filename, pts, polygons, CGAL::parameters::verbose(false));
  } catch(const std::exception& e) {
    why = std::string(": ") + e.what();
  }
  if(!ok)
    throw_file_problem(filename, Mesh_problem::unreadable_file,
                       "CGAL::IO::read_PLY cannot read '" + filename + "'" + why);
  points.clear();
  points.reserve(pts.size());
  for(const P& p : pts) points.push_back({{p.x(), p.y(), p.z()}});
}

// Reads any supported file into a soup of double coordinates, or throws Invalid_mesh. No input makes
// a reader allocate more than its file size explains: every announced count is checked against it.
inline void read_soup(const std::string& filename, std::vector<std::array<double, 3> >& points,
                      std::vector<std::vector<std::size_t> >& polygons, std::vector<std::string>& notes)
{
  std::size_t file_size = 0;
  {
    std::ifstream probe(filename, std::ios::binary | std::ios::ate);
    if(!probe) throw_file_problem(filename, Mesh_problem::unreadable_file, "cannot open file '" + filename + "'");
    const std::streamoff size = probe.tellg();
    if(size < 0) throw_file_problem(filename, Mesh_problem::unreadable_file, "cannot read '" + filename + "'");
    if(size == 0) throw_file_problem(filename, Mesh_problem::empty_input, "file '" + filename + "' is empty");
    file_size = std::size_t(size);
  }
  const std::string ext = lower_extension(filename);
  if(ext == "off") {
    // Our own strict parser: CGAL's may accept a malformed face record silently.
    Off_read_result o = read_off_strict(filename);
    take_strict_soup(filename, o, points, polygons);
    if(o.binary) notes.push_back("binary OFF");
  } else if(ext == "obj") {
    Off_read_result o = read_obj_strict(filename);
    take_strict_soup(filename, o, points, polygons);
  } else if(ext == "stl") {
    Off_read_result o = read_stl_strict(filename, file_size);
    take_strict_soup(filename, o, points, polygons);
    weld_stl_soup(points, polygons, notes);
  } else if(ext == "ply") {
    read_ply_soup(filename, file_size, points, polygons);
  } else {
    throw_file_problem(filename, Mesh_problem::unreadable_file,
                       "'" + filename + "': unsupported file extension '" + ext +
                           "' (supported: OFF, OBJ, PLY, STL, by extension)");
  }
}

} // namespace internal

/// \ingroup PkgManifoldSplinesRef
/// Reads a triangle mesh from an OFF, OBJ, PLY or STL file, validates it and builds `tm`.
///
/// ASCII OFF is parsed by a strict reader that names the offending line; the other formats go through
/// `CGAL::IO::read_polygon_soup()` (STL soups are welded on exact coordinates). The soup is validated
/// with `validate_polygon_soup()`; if its only errors are non-manifold vertices and/or an inconsistent
/// orientation and the options allow those repairs, `CGAL::Polygon_mesh_processing::orient_polygon_soup()`
/// applies them (each repair is listed in the report). The mesh is then built with
/// `polygon_soup_to_polygon_mesh()` (`tm` is cleared first) and validated with `validate_mesh()`
/// (including self-intersections, a warning).
///
/// \tparam TriangleMesh a model of `MutableFaceGraph` with an internal vertex point map
/// \return the report (warnings, repairs, notes) of an accepted mesh
/// \throws Invalid_mesh with `Mesh_problem::unreadable_file` (naming the file and, for OFF, the line)
///         or `empty_input` if the file cannot be read, or with the full report if it has errors; `tm`
///         is then left empty.
template <class TriangleMesh>
Mesh_validation_report read_triangle_mesh(const std::string& filename, TriangleMesh& tm,
                                          const Mesh_reading_options& options = Mesh_reading_options())
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  typedef typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::type VPM;
  typedef typename boost::property_traits<VPM>::value_type Point;

  CGAL::clear(tm);
  Mesh_validation_options vopt = options.validation;
  vopt.allow_several_components = options.allow_several_components;

  std::vector<std::array<double, 3> > dpts;
  std::vector<std::vector<std::size_t> > polygons;
  std::vector<std::string> notes;
  {
    std::error_code ec;
    if(std::filesystem::is_directory(filename, ec))
      internal::throw_file_problem(filename, Mesh_problem::unreadable_file,
                                   "'" + filename + "' is a folder, not a mesh file");
  }
  internal::read_soup(filename, dpts, polygons, notes);
  const std::size_t file_vertices = dpts.size();
  std::vector<std::vector<std::size_t> > file_polygons; // the polygons as read, kept only for a repair

  Mesh_validation_report soup = validate_polygon_soup(dpts, polygons, vopt);
  soup.source = filename;
  soup.notes.insert(soup.notes.begin(), notes.begin(), notes.end());

  // Repairs: only when the repairable problems are the only errors and each one is allowed.
  const bool nmv = soup.has_error(Mesh_problem::non_manifold_vertex);
  const bool inc = soup.has_error(Mesh_problem::inconsistent_orientation);
  bool other_errors = false;
  for(const Mesh_issue& i : soup.issues)
    if(i.severity == Severity::error && i.problem != Mesh_problem::non_manifold_vertex &&
       i.problem != Mesh_problem::inconsistent_orientation)
      other_errors = true;
  if((nmv || inc) && !other_errors && (!nmv || options.split_non_manifold_vertices) &&
     (!inc || options.orient_if_possible)) {
    const std::size_t n0 = dpts.size();
    const std::size_t nmv_count = nmv ? soup.find(Mesh_problem::non_manifold_vertex)->count : 0;
    file_polygons = polygons;
    std::vector<char> reversed(polygons.size(), 0);
    PMP::orient_polygon_soup(dpts, polygons, CGAL::parameters::visitor(internal::Orientation_recorder{&reversed}));
    const std::size_t flipped = static_cast<std::size_t>(std::count(reversed.begin(), reversed.end(), char(1)));
    std::vector<std::string> repairs = soup.repairs;
    if(dpts.size() > n0)
      repairs.push_back("duplicated " + std::to_string(nmv_count) + " non-manifold vertex(es): " +
                        std::to_string(dpts.size() - n0) +
                        " vertex copies added (CGAL::Polygon_mesh_processing::orient_polygon_soup)");
    if(flipped > 0)
      repairs.push_back("re-oriented " + std::to_string(flipped) +
                        " face(s) to a consistent orientation (CGAL::Polygon_mesh_processing::orient_polygon_soup)");
    std::vector<std::string> kept_notes = soup.notes;
    soup = validate_polygon_soup(dpts, polygons, vopt);
    soup.source = filename;
    soup.repairs = repairs;
    soup.notes = kept_notes;
  }
  if(!soup.is_valid()) throw Invalid_mesh(std::move(soup));
  std::vector<std::size_t> source = internal::soup_sources(file_vertices, file_polygons, dpts, polygons);
  internal::drop_unreferenced_vertices(dpts, polygons, source, soup.repairs);

  // A valid soup has manifold edges and vertices, one orientation and no repeated index: it is a
  // polygon mesh, so PMP::is_polygon_soup_a_polygon_mesh() (a quarter of the reading time on large
  // inputs) is not repeated.
  std::vector<Point> points;
  points.reserve(dpts.size());
  for(const auto& p : dpts) points.push_back(Point(p[0], p[1], p[2]));
  PMP::polygon_soup_to_polygon_mesh(points, polygons, tm);

  Mesh_validation_report out = soup;
  out.number_of_source_vertices = file_vertices;
  if(std::size_t(num_vertices(tm)) == dpts.size() && std::size_t(num_faces(tm)) == polygons.size()) {
    // the mesh is the soup just validated, face for face: only the self-intersection test, which
    // needs the mesh, is left
    out.number_of_vertices = dpts.size();
    out.number_of_faces = polygons.size();
    internal::check_self_intersections(tm, get(CGAL::vertex_point, tm), vopt, out);
  } else {
    Mesh_validation_report mesh = validate_mesh(tm, vopt);
    if(mesh.has_error(Mesh_problem::non_manifold_vertex) && options.split_non_manifold_vertices) {
      const std::size_t n = PMP::duplicate_non_manifold_vertices(tm);
      out.repairs.push_back("duplicated " + std::to_string(n) +
                            " non-manifold vertex(es) of the mesh (CGAL::Polygon_mesh_processing::duplicate_non_manifold_vertices)");
      mesh = validate_mesh(tm, vopt);
    }
    // The soup report knows more (it saw the input as given); add what only the mesh check found.
    for(const Mesh_issue& i : mesh.issues)
      if(!out.has(i.problem)) out.issues.push_back(i);
    out.notes.insert(out.notes.end(), mesh.notes.begin(), mesh.notes.end());
    out.number_of_vertices = mesh.number_of_vertices;
    out.number_of_faces = mesh.number_of_faces;
    out.number_of_components = mesh.number_of_components;
    out.number_of_boundary_edges = mesh.number_of_boundary_edges;
  }
  if(source.size() == num_vertices(tm)) out.source_vertex = std::move(source);
  if(!out.is_valid()) {
    CGAL::clear(tm);
    throw Invalid_mesh(std::move(out));
  }
  return out;
}

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_MESH_VALIDATION_H
