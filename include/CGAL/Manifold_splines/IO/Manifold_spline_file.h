// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_IO_MANIFOLD_SPLINE_FILE_H
#define CGAL_MANIFOLD_SPLINES_IO_MANIFOLD_SPLINE_FILE_H

/// \file Manifold_spline_file.h
/// A documented, versioned text format for manifold splines (`.msp`), with a validating reader.
///
/// The file stores what is needed to rebuild the spline exactly: the domain mesh, the closed
/// complex 1-form (one value per face corner), the zero clusters and the atlas options (the atlas
/// is rebuilt deterministically from them), the degree, the control-point layout, the knot offsets
/// of every vertex and the control points. Numbers are written with 17 significant digits, so a
/// round trip reproduces every stored number bit for bit; evaluation then agrees to round-off
/// (a face read back may start `halfedge(f)` at another corner, which reorders floating-point sums).
///
/// \code
/// MANIFOLD_SPLINE 1
/// degree <n>
/// dimension <d>
/// layout shared_control_net | full
/// vertices <V>                      then V lines: x y z
/// faces <F>                         then F lines: a b c  Re Im ω(a→b)  Re Im ω(b→c)  Re Im ω(c→a)
/// clusters <C>                      then C lines: nv nf  v_1 .. v_nv  f_1 .. f_nf
/// atlas_options <chart_rings> <hole_rings> <max_hole_rings> <hole_separation> <closedness_tol> <integration_tol> <transition_tol>
/// knots <V>                         then V lines: n+1 pairs  dx dy  (offsets t_{v,r} - v, r = 0..n)
/// control_points <N>                then N lines: d coordinates
/// ghost_faces <G>                   optional; then G lines: a face index (collar faces, see below)
/// end
/// \endcode
/// Vertex and face indices follow `vertices(tm)` / `faces(tm)` of a `Surface_mesh` built from the
/// file's polygon soup, which is also the order in which they are written. The ghost faces are those
/// of the boundary collar of a surface with boundary (`add_boundary_collar()`): part of the spline's
/// domain, with control points, but not of the surface, so a reader must not evaluate them.

#include <CGAL/Manifold_splines/One_form_atlas.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Triangular_bspline_3.h>
#include <CGAL/Manifold_splines/internal/Line_reader.h>

#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <cerrno>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace IO {

/// \ingroup PkgManifoldSplinesIO
/// A manifold spline read from a file, owning its domain mesh, 1-form, atlas and spline.
template <class Point_3 = CGAL::Epick::Point_3, int Dimension = 3>
struct Manifold_spline_bundle
{
  /// the domain mesh type
  typedef CGAL::Surface_mesh<Point_3> Mesh;
  /// a halfedge of the domain mesh
  typedef typename boost::graph_traits<Mesh>::halfedge_descriptor halfedge_descriptor;
  /// the atlas type
  typedef CGAL::Affine_atlas<Mesh> Atlas;
  /// the spline type
  typedef CGAL::Triangular_bspline_3<Mesh, Atlas, Dimension> Spline;

  /// the 1-form as a callable `halfedge -> complex`
  ///
  /// \cgalModels `OneForm`
  struct Form
  {
    const Manifold_spline_bundle* b; ///< the bundle whose `omega` is read
    /// the value of the 1-form on `h`
    std::complex<double> operator()(halfedge_descriptor h) const { return b->omega.at(std::size_t(h)); }
  };

  Mesh mesh;                               ///< the domain mesh
  std::vector<std::complex<double>> omega; ///< the 1-form, by halfedge index
  std::vector<Singular_cluster<Mesh>> clusters; ///< the zero clusters of the 1-form
  std::vector<char> ghost;                 ///< by face index: a ghost face of the boundary collar
  One_form_atlas_options atlas_options;    ///< the options the atlas was built with
  std::unique_ptr<Atlas> atlas;            ///< the atlas, rebuilt from the form and the clusters
  std::unique_ptr<Spline> spline;          ///< the spline, with its knots and control points
};


/// \ingroup PkgManifoldSplinesIO
/// Writes `spline` (a `Triangular_bspline_3` over a mesh whose vertex points have `x()`, `y()`,
/// `z()`), the 1-form `omega` (callable `halfedge -> std::complex<double>`), the zero clusters and
/// the atlas options it was built with, to `filename` (format: see the file documentation).
/// `ghost`, when not empty, flags (by face index) the ghost faces of the boundary collar.
/// \throws Error if the file cannot be written
template <class Spline, class OneForm, class Clusters>
void write_manifold_spline(const std::string& filename, const Spline& spline, const OneForm& omega,
                           const Clusters& clusters, const One_form_atlas_options& options,
                           const std::vector<char>& ghost = std::vector<char>())
{
  const auto& tm = spline.mesh();
  std::ofstream os(filename);
  if(!os) throw Error("write_manifold_spline: cannot open '" + filename + "'");
  const auto layout = spline.layout() == Control_point_layout::FULL ? "full" : "shared_control_net";
  os << "MANIFOLD_SPLINE 1\ndegree " << spline.degree() << "\ndimension " << Spline::Value::RowsAtCompileTime
     << "\nlayout " << layout << "\n";
  std::map<typename Spline::vertex_descriptor, std::size_t> vid;
  os << "vertices " << num_vertices(tm) << "\n";
  for(auto v : vertices(tm)) {
    const auto& p = get(CGAL::vertex_point, tm, v);
    vid.emplace(v, vid.size());
    internal::write_number(os, CGAL::to_double(p.x())); os << ' ';
    internal::write_number(os, CGAL::to_double(p.y())); os << ' ';
    internal::write_number(os, CGAL::to_double(p.z())); os << '\n';
  }
  std::map<typename Spline::face_descriptor, std::size_t> fid;
  os << "faces " << num_faces(tm) << "\n";
  for(auto f : faces(tm)) {
    fid.emplace(f, fid.size());
    const auto h = halfedge(f, tm);
    os << vid[source(h, tm)] << ' ' << vid[target(h, tm)] << ' ' << vid[target(next(h, tm), tm)];
    for(auto g : {h, next(h, tm), next(next(h, tm), tm)}) {
      const std::complex<double> w = omega(g);
      os << ' ';
      internal::write_number(os, w.real());
      os << ' ';
      internal::write_number(os, w.imag());
    }
    os << '\n';
  }
  os << "clusters " << clusters.size() << "\n";
  for(const auto& c : clusters) {
    os << c.vertices.size() << ' ' << c.faces.size();
    for(auto v : c.vertices) os << ' ' << vid.at(v);
    for(auto f : c.faces) os << ' ' << fid.at(f);
    os << '\n';
  }
  os << "atlas_options " << options.chart_rings << ' ' << options.hole_rings << ' ' << options.max_hole_rings << ' '
     << options.hole_separation << ' ';
  internal::write_number(os, options.closedness_tolerance); os << ' ';
  internal::write_number(os, options.integration_tolerance); os << ' ';
  internal::write_number(os, options.transition_tolerance); os << '\n';
  os << "knots " << spline.number_of_vertices() << "\n";
  for(const auto& cloud : spline.all_knot_offsets()) {
    for(std::size_t r = 0; r < cloud.size(); ++r) {
      if(r) os << ' ';
      internal::write_number(os, cloud[r][0]); os << ' ';
      internal::write_number(os, cloud[r][1]);
    }
    os << '\n';
  }
  os << "control_points " << spline.number_of_control_points() << "\n";
  for(const auto& c : spline.control_points()) {
    for(int k = 0; k < c.size(); ++k) {
      if(k) os << ' ';
      internal::write_number(os, c(k));
    }
    os << '\n';
  }
  std::vector<std::size_t> ghosts;
  for(auto f : faces(tm))
    if(std::size_t(f) < ghost.size() && ghost[std::size_t(f)]) ghosts.push_back(fid.at(f));
  if(!ghosts.empty()) {
    os << "ghost_faces " << ghosts.size() << "\n";
    for(std::size_t f : ghosts) os << f << '\n';
  }
  os << "end\n";
  os.flush();
  if(!os) throw Error("write_manifold_spline: writing '" + filename + "' failed");
}

namespace internal {
// The sections of a `.msp` file, in the order `read_manifold_spline()` reads them.

// the layout record
inline Control_point_layout read_msp_layout(Line_reader& in)
{
  Control_point_layout layout = Control_point_layout::SHARED_CONTROL_NET;
  std::istringstream s = in.next("layout");
  std::string k, v;
  s >> k >> v;
  if(k != "layout") in.fail("expected 'layout'");
  if(v == "full") layout = Control_point_layout::FULL;
  else if(v == "shared_control_net") layout = Control_point_layout::SHARED_CONTROL_NET;
  else in.fail("unknown layout '" + v + "'");
  in.end_of_record(s, "the layout");
  return layout;
}

// the vertices of the domain
template <class Point_3>
std::vector<Point_3> read_msp_vertices(Line_reader& in)
{
  // The least bytes a record of each section takes: "x y z\n", "a b c" and six numbers, "0 0\n", ...
  const std::size_t V = in.keyword_count("vertices", 6);
  std::vector<Point_3> pts;
  pts.reserve(V);
  for(std::size_t i = 0; i < V; ++i) {
    std::istringstream s = in.next("a vertex");
    const double x = in.number<double>(s, "x"), y = in.number<double>(s, "y"), z = in.number<double>(s, "z");
    in.end_of_record(s, "a vertex");
    pts.emplace_back(x, y, z);
  }
  return pts;
}

// the faces of the domain over `V` vertices, and the form on their corners (directed edges)
inline std::vector<std::vector<std::size_t>>
read_msp_faces(Line_reader& in, std::size_t V, std::map<std::pair<std::size_t, std::size_t>, std::complex<double>>& corner_form)
{
  const std::size_t F = in.keyword_count("faces", 18);
  std::vector<std::vector<std::size_t>> polys;
  polys.reserve(F);
  for(std::size_t i = 0; i < F; ++i) {
    std::istringstream s = in.next("a face");
    std::vector<std::size_t> p(3);
    for(auto& v : p) {
      const long long k = in.number<long long>(s, "vertex index");
      if(k < 0 || std::size_t(k) >= V) in.fail("vertex index " + std::to_string(k) + " out of range (" + std::to_string(V) + " vertices)");
      v = std::size_t(k);
    }
    if(p[0] == p[1] || p[1] == p[2] || p[2] == p[0]) in.fail("face with a repeated vertex");
    for(int m = 0; m < 3; ++m) {
      const double re = in.number<double>(s, "form value"), im = in.number<double>(s, "form value");
      if(!corner_form.emplace(std::make_pair(p[m], p[(m + 1) % 3]), std::complex<double>(re, im)).second)
        in.fail("edge (" + std::to_string(p[m]) + "," + std::to_string(p[(m + 1) % 3]) + ") is used twice in the same direction");
    }
    in.end_of_record(s, "a face");
    polys.push_back(p);
  }
  return polys;
}

// the domain mesh of `out` from the soup, and its form on every halfedge (a boundary halfedge gets
// the opposite of its twin's value)
template <class Bundle, class Point_3>
void build_msp_domain(Line_reader& in, const std::vector<Point_3>& pts, const std::vector<std::vector<std::size_t>>& polys,
                      const std::map<std::pair<std::size_t, std::size_t>, std::complex<double>>& corner_form, Bundle& out)
{
  out.mesh.clear();
  // CGAL's conversion assumes a soup that is a mesh (it asserts, or corrupts the mesh, otherwise).
  if(!CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(polys))
    in.fail("the domain mesh is not a valid oriented triangle mesh (non-manifold edge or vertex)");
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(pts, polys, out.mesh);
  if(num_faces(out.mesh) != polys.size() || num_vertices(out.mesh) != pts.size())
    in.fail("the domain mesh is not a valid oriented triangle mesh");
  out.omega.assign(num_halfedges(out.mesh), std::complex<double>(0, 0));
  for(auto h : halfedges(out.mesh)) {
    auto it = corner_form.find({std::size_t(source(h, out.mesh)), std::size_t(target(h, out.mesh))});
    if(it != corner_form.end()) out.omega[std::size_t(h)] = it->second;
    else {
      // boundary halfedge: the opposite value
      auto jt = corner_form.find({std::size_t(target(h, out.mesh)), std::size_t(source(h, out.mesh))});
      if(jt != corner_form.end()) out.omega[std::size_t(h)] = -jt->second;
    }
  }
}

// the singular clusters, by indices into the vertices `vs` and faces `fs` of the domain
template <class Bundle>
void read_msp_clusters(Line_reader& in, const std::vector<typename Bundle::Mesh::Vertex_index>& vs,
                       const std::vector<typename Bundle::Mesh::Face_index>& fs, Bundle& out)
{
  const std::size_t V = vs.size(), F = fs.size();
  const std::size_t C = in.keyword_count("clusters", 4);
  out.clusters.assign(C, {});
  std::vector<std::size_t> seen_v(V, C), seen_f(F, C);  // the last cluster that listed it
  for(std::size_t c = 0; c < C; ++c) {
    std::istringstream s = in.next("a cluster");
    const long long nv = in.number<long long>(s, "vertex count"), nf = in.number<long long>(s, "face count");
    if(nv < 0 || nf < 0 || std::size_t(nv) > V || std::size_t(nf) > F) in.fail("bad cluster sizes");
    for(long long i = 0; i < nv; ++i) {
      const long long k = in.number<long long>(s, "cluster vertex");
      if(k < 0 || std::size_t(k) >= V) in.fail("cluster vertex " + std::to_string(k) + " out of range");
      if(seen_v[std::size_t(k)] == c) in.fail("cluster vertex " + std::to_string(k) + " listed twice");
      seen_v[std::size_t(k)] = c;
      out.clusters[c].vertices.push_back(vs[std::size_t(k)]);
    }
    for(long long i = 0; i < nf; ++i) {
      const long long k = in.number<long long>(s, "cluster face");
      if(k < 0 || std::size_t(k) >= F) in.fail("cluster face " + std::to_string(k) + " out of range");
      if(seen_f[std::size_t(k)] == c) in.fail("cluster face " + std::to_string(k) + " listed twice");
      seen_f[std::size_t(k)] = c;
      out.clusters[c].faces.push_back(fs[std::size_t(k)]);
    }
    in.end_of_record(s, "a cluster");
  }
}

// the options the atlas was made with, checked against the ranges `make_one_form_atlas()` accepts
inline void read_msp_atlas_options(Line_reader& in, One_form_atlas_options& o)
{
  std::istringstream s = in.next("atlas_options");
  std::string k;
  s >> k;
  if(k != "atlas_options") in.fail("expected 'atlas_options'");
  o.chart_rings = in.number<int>(s, "chart_rings");
  o.hole_rings = in.number<int>(s, "hole_rings");
  o.max_hole_rings = in.number<int>(s, "max_hole_rings");
  o.hole_separation = in.number<int>(s, "hole_separation");
  o.closedness_tolerance = in.number<double>(s, "closedness_tolerance");
  o.integration_tolerance = in.number<double>(s, "integration_tolerance");
  o.transition_tolerance = in.number<double>(s, "transition_tolerance");
  in.end_of_record(s, "the atlas options");
  // the ranges make_one_form_atlas() accepts, checked here to name the line
  if(o.chart_rings < 1 || o.chart_rings > 7) in.fail("chart_rings " + std::to_string(o.chart_rings) + " out of range [1, 7]");
  if(o.hole_rings < 1 || o.hole_rings > 3) in.fail("hole_rings " + std::to_string(o.hole_rings) + " out of range [1, 3]");
  if(o.hole_separation < 1) in.fail("hole_separation " + std::to_string(o.hole_separation) + " below 1");
  if(o.max_hole_rings < o.hole_rings || o.max_hole_rings > 64)
    in.fail("max_hole_rings " + std::to_string(o.max_hole_rings) + " out of range [hole_rings, 64]");
  if(o.hole_separation > 64) in.fail("hole_separation " + std::to_string(o.hole_separation) + " above 64");
  if(!(o.closedness_tolerance > 0) || !(o.integration_tolerance > 0) || !(o.transition_tolerance > 0))
    in.fail("the atlas tolerances must be positive");
}

// the knot cloud (degree + 1 offsets) of every one of the `V` vertices
inline std::vector<std::vector<std::array<double, 2>>> read_msp_knot_clouds(Line_reader& in, int degree, std::size_t V)
{
  if(in.keyword_count("knots", 4 * std::size_t(degree + 1)) != V) in.fail("knot clouds must be given for every vertex");
  std::vector<std::vector<std::array<double, 2>>> offsets(V);
  for(std::size_t v = 0; v < V; ++v) {
    std::istringstream s = in.next("a knot cloud");
    for(int r = 0; r <= degree; ++r) {
      const double x = in.number<double>(s, "knot offset"), y = in.number<double>(s, "knot offset");
      offsets[v].push_back({x, y});
    }
    in.end_of_record(s, "a knot cloud");
  }
  return offsets;
}

// the control points
template <class Value, int Dimension>
std::vector<Value> read_msp_control_points(Line_reader& in)
{
  const std::size_t N = in.keyword_count("control_points", 2 * std::size_t(Dimension));
  std::vector<Value> cps(N);
  for(std::size_t i = 0; i < N; ++i) {
    std::istringstream s = in.next("a control point");
    for(int k = 0; k < Dimension; ++k) cps[i](k) = in.number<double>(s, "control point coordinate");
    in.end_of_record(s, "a control point");
  }
  return cps;
}

// the optional ghost faces (into `ghost`, per face of the domain `fs`), then 'end' and nothing after it
template <class Face_index>
void read_msp_ghost_faces_and_end(Line_reader& in, std::istream& is, const std::vector<Face_index>& fs,
                                  std::vector<char>& ghost)
{
  const std::size_t F = fs.size();
  ghost.assign(F, 0);
  {
    std::istringstream s = in.next("end");
    std::string k;
    s >> k;
    if(k == "ghost_faces") {
      const long long G = in.number<long long>(s, "count");
      in.end_of_record(s, "the count");
      if(G < 0 || std::size_t(G) > F) in.fail("implausible ghost face count " + std::to_string(G));
      for(long long i = 0; i < G; ++i) {
        std::istringstream t = in.next("a ghost face");
        const long long f = in.number<long long>(t, "ghost face");
        in.end_of_record(t, "a ghost face");
        if(f < 0 || std::size_t(f) >= F) in.fail("ghost face " + std::to_string(f) + " out of range");
        ghost[std::size_t(fs[std::size_t(f)])] = 1;
      }
      s = in.next("end");
      s >> k;
    }
    if(k != "end") in.fail("expected 'end', found '" + k + "'");
    in.end_of_record(s, "'end'");
  }
  std::string rest;
  if(is >> rest) in.fail("unexpected content after 'end'");
}
} // namespace internal

/// \ingroup PkgManifoldSplinesIO
/// Reads a manifold spline written by `write_manifold_spline()` into `out`: validates every count
/// (against the file size, before anything is allocated for it), index and number (whole tokens,
/// finite, no value left over on a line), rebuilds the mesh, the atlas (with the stored options) and the spline (with the
/// stored knots, validated exactly), and sets the control points.
/// \throws Invalid_input naming the file and line of the first problem, or any exception of the
///         atlas and spline constructors for inconsistent contents
template <class Point_3, int Dimension>
void read_manifold_spline(const std::string& filename, Manifold_spline_bundle<Point_3, Dimension>& out)
{
  typedef Manifold_spline_bundle<Point_3, Dimension> Bundle;
  typedef typename Bundle::Mesh Mesh;
  internal::Record_file file(filename, "read_manifold_spline", "MANIFOLD_SPLINE", "manifold spline", 1);
  internal::Line_reader& in = file.reader();
  const int degree = in.keyword_value("degree", 1, 5);
  const int dim = in.keyword_value("dimension", 1, 1000);
  if(dim != Dimension) in.fail("dimension " + std::to_string(dim) + " but the reader expects " + std::to_string(Dimension));
  const Control_point_layout layout = internal::read_msp_layout(in);
  const std::vector<Point_3> pts = internal::read_msp_vertices<Point_3>(in);
  std::map<std::pair<std::size_t, std::size_t>, std::complex<double>> corner_form;
  const std::vector<std::vector<std::size_t>> polys = internal::read_msp_faces(in, pts.size(), corner_form);
  internal::build_msp_domain(in, pts, polys, corner_form, out);
  const std::vector<typename Mesh::Vertex_index> vs(vertices(out.mesh).begin(), vertices(out.mesh).end());
  const std::vector<typename Mesh::Face_index> fs(faces(out.mesh).begin(), faces(out.mesh).end());
  internal::read_msp_clusters(in, vs, fs, out);
  internal::read_msp_atlas_options(in, out.atlas_options);
  const std::vector<std::vector<std::array<double, 2>>> offsets = internal::read_msp_knot_clouds(in, degree, pts.size());
  const std::vector<typename Bundle::Spline::Value> cps =
    internal::read_msp_control_points<typename Bundle::Spline::Value, Dimension>(in);
  internal::read_msp_ghost_faces_and_end(in, file.stream(), fs, out.ghost);
  typename Bundle::Form form{&out};
  out.atlas = make_one_form_atlas(out.mesh, form, out.clusters, out.atlas_options);
  out.spline = std::make_unique<typename Bundle::Spline>(out.mesh, *out.atlas, degree, layout, offsets);
  if(out.spline->number_of_control_points() != cps.size())
    in.fail(std::to_string(cps.size()) + " control points but the spline space has " +
            std::to_string(out.spline->number_of_control_points()));
  out.spline->set_control_points(cps);
}

} // namespace IO
} // namespace Manifold_splines
} // namespace CGAL

#endif
