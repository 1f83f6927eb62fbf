// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_ONE_FORM_REFINEMENT_H
#define CGAL_MANIFOLD_SPLINES_ONE_FORM_REFINEMENT_H

/// \file One_form_refinement.h
/// The local refinement repair of the holomorphic forms (the user manual): 1-to-4 splits around
/// spurious zero clusters until the zero check passes (`refine_until_zeros_are_valid()`,
/// `refine_double_cover_until_zeros_are_valid()`).

#include <CGAL/Manifold_splines/Holomorphic_one_form.h>
#include <CGAL/Manifold_splines/Double_cover_one_form.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/internal/Local_refinement.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace CGAL {

namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// Settings of the local refinement repair (`CGAL::refine_until_zeros_are_valid()`,
/// `CGAL::refine_double_cover_until_zeros_are_valid()`).
struct Local_refinement_options
{
  /// at most this many refinement rounds (each followed by a recomputation of the forms and zeros)
  int max_rounds = 3;
  /// the faces around the vertices of a spurious cluster, grown by this many further vertex rings, are
  /// split 1→4 (red–green closure keeps the mesh conforming)
  int rings = 1;
  /// give up (loudly, or with an invalid result) before the refined mesh exceeds this many faces
  std::size_t max_faces = 4000000;
  /// `true`: on the refined mesh take the holomorphic form whose real part is cohomologous to that of the
  /// form chosen on the input (the same form, better resolved); `false`: choose again by energy
  bool keep_form = true;
};

/// \ingroup PkgManifoldSplinesRef
/// One computation of the local refinement repair (round 0: the unrefined input).
struct Refinement_round
{
  /// \var std::size_t vertices
  /// vertices of the mesh of this round
  /// \var std::size_t faces
  /// faces of the mesh of this round
  std::size_t vertices = 0, faces = 0;
  /// spurious clusters found by the first attempt (before merging and every repair)
  int spurious_found = 0;
  /// spurious clusters left with the requested weights, before the intrinsic Delaunay repair
  int spurious_left_before_intrinsic_delaunay = 0;
  /// spurious clusters left after merging, other combinations and intrinsic Delaunay weights
  int spurious_left = 0;
  std::size_t clusters = 0;         ///< zero clusters of the form of this round
  bool intrinsic_delaunay = false;  ///< the form of this round uses the intrinsic Delaunay weights
  /// the zero check passed (every cluster of multiplicity ≥ 1, nothing singular outside the clusters)
  bool valid = false;
  /// \var std::size_t faces_marked
  /// faces marked around the spurious clusters after this round
  /// \var std::size_t faces_split
  /// faces split 1→4 after this round (closure included)
  std::size_t faces_marked = 0, faces_split = 0;
  double seconds = 0; ///< seconds spent in this round
};

/// \ingroup PkgManifoldSplinesRef
/// What the local refinement repair did.
struct Local_refinement_report
{
  std::vector<Refinement_round> rounds; ///< the computations, in order (round 0: the unrefined input)
  /// the round whose mesh and form are returned: the last one when it is valid, otherwise the one with the
  /// fewest spurious clusters left (the earliest among equals), so the repair never returns a worse result
  std::size_t chosen_round = 0;
  double seconds = 0; ///< seconds of the whole repair
  /// number of refinement rounds done (0: the input was already valid)
  int refinement_rounds() const { return rounds.empty() ? 0 : int(rounds.size()) - 1; }
  /// spurious clusters on the input, before any repair
  int spurious_clusters_found() const { return rounds.empty() ? 0 : rounds.front().spurious_found; }
  /// spurious clusters left on the input after merging, other combinations and intrinsic Delaunay weights
  int spurious_clusters_left_before_refinement() const { return rounds.empty() ? 0 : rounds.front().spurious_left; }
  /// spurious clusters left on the returned mesh (`chosen_round`)
  int spurious_clusters_left() const { return rounds.empty() ? 0 : rounds[chosen_round].spurious_left; }
  /// the returned form passes the zero check
  bool valid() const { return !rounds.empty() && rounds[chosen_round].valid; }
  /// one line: faces, spurious clusters found and left per round, and the round kept
  std::string summary() const
  {
    std::string r;
    for(std::size_t i = 0; i < rounds.size(); ++i)
      r += (i ? "; " : "") + std::string("round ") + std::to_string(i) + ": " + std::to_string(rounds[i].faces) +
           " faces, " + std::to_string(rounds[i].spurious_found) + " spurious found, " +
           std::to_string(rounds[i].spurious_left) + " left";
    if(!rounds.empty()) r += "; kept round " + std::to_string(chosen_round);
    return r;
  }
};

} // namespace Manifold_splines

/// \ingroup PkgManifoldSplinesRef
/// The mesh type of the local refinement repair (an internal copy of the input, refined).
using Locally_refined_mesh = CGAL::Surface_mesh<CGAL::Exact_predicates_inexact_constructions_kernel::Point_3>;

/// \ingroup PkgManifoldSplinesRef
/// Result of the local refinement repair: the refined mesh (its first vertices are those of the input,
/// in the iteration order of `vertices(tm)`, with the same points; the new vertices are edge midpoints
/// in 3D), the form computed on it, the face of the input every refined face lies in, and the report.
/// `Form` is `Holomorphic_one_form<Locally_refined_mesh>` or `Double_cover_one_form<Locally_refined_mesh>`.
template <class Form>
struct Locally_refined_one_form
{
  std::unique_ptr<Locally_refined_mesh> mesh; ///< never moved: the form refers to it
  std::unique_ptr<Form> form; ///< the form computed on `*mesh`
  /// per face of `*mesh` (iteration order): the face of the input (position in `faces(tm)`) containing it
  std::vector<int> face_origin;
  /// \var std::size_t original_vertices
  /// number of vertices of the input (the first vertices of `*mesh`)
  /// \var std::size_t original_faces
  /// number of faces of the input
  std::size_t original_vertices = 0, original_faces = 0;
  Manifold_splines::Local_refinement_report report; ///< what the repair did
};

namespace Manifold_splines {
namespace internal {

template <class M, class V, class G, class S>
const Holomorphic_one_form<M, V, G, S>& holomorphic_part(const Holomorphic_one_form<M, V, G, S>& f) { return f; }
template <class M, class V, class G, class S>
const typename Double_cover_one_form<M, V, G, S>::Cover_form& holomorphic_part(const Double_cover_one_form<M, V, G, S>& f)
{
  return f.cover_form();
}

/// cluster elements of multiplicity ≤ 0, as faces and vertices of the surface itself
template <class M, class V, class G, class S>
void spurious_seeds(const Holomorphic_one_form<M, V, G, S>& f, std::vector<char>& faces, std::vector<char>& vertices)
{
  const auto& m = f.shared_index()->mesh;
  faces.assign(m.nf, 0);
  vertices.assign(m.nv, 0);
  for(const Zero_cluster& c : f.zeros().clusters())
  {
    if(c.multiplicity > 0) continue;
    for(int x : c.faces) faces[x] = 1;
    for(int v : c.vertices) vertices[v] = 1;
  }
}
template <class M, class V, class G, class S>
void spurious_seeds(const Double_cover_one_form<M, V, G, S>& f, std::vector<char>& faces, std::vector<char>& vertices)
{
  const auto& m = f.shared_index()->mesh;
  const auto& cm = f.cover_form().shared_index()->mesh;
  const auto& origin = f.cover_face_origin();
  faces.assign(m.nf, 0);
  vertices.assign(m.nv, 0);
  for(const Zero_cluster& c : f.cover_form().zeros().clusters())
  {
    if(c.multiplicity > 0) continue;
    for(int x : c.faces) faces[origin[x]] = 1;
    for(int v : c.vertices)
    {
      int g = cm.vertex_out[v];
      if(g < 0) continue;
      do { const int x = cm.face(g); if(x >= 0) faces[origin[x]] = 1; g = cm.rotate_cw(g); } while(g != cm.vertex_out[v]);
    }
  }
}

inline std::unique_ptr<Locally_refined_mesh> mesh_of_soup(const Refinable_soup& s)
{
  auto r = std::make_unique<Locally_refined_mesh>();
  using P = Locally_refined_mesh::Point;
  std::vector<Locally_refined_mesh::Vertex_index> v;
  v.reserve(s.points.size());
  for(const auto& p : s.points) v.push_back(r->add_vertex(P(p[0], p[1], p[2])));
  for(const auto& t : s.tris)
  {
    const auto f = r->add_face(v[t[0]], v[t[1]], v[t[2]]);
    if(f == Locally_refined_mesh::null_face()) throw Numerical_failure("local refinement: a refined face could not be added");
    // halfedge(f) from t[0]: the package numbering of the copy is then that of the soup (round 0 = the input's)
    auto h = r->halfedge(f);
    for(int k = 0; k < 3 && r->source(h) != v[t[0]]; ++k) h = r->next(h);
    r->set_halfedge(f, h);
  }
  return r;
}

template <class Form, class TriangleMesh, class NamedParameters>
Locally_refined_one_form<Form> refine_until_valid(const TriangleMesh& tm, const Holomorphic_one_form_options& options,
                                                  const Local_refinement_options& ro, const NamedParameters& np)
{
  const auto t_start = std::chrono::steady_clock::now();
  if(options.validate_input)
  {
    Mesh_validation_options vo;
    vo.check_self_intersections = false;
    require_valid_mesh(tm, vo, np);
  }
  Refinable_soup soup;
  {
    Face_graph_index<TriangleMesh> idx(tm, vertex_point_map_of(tm, np));
    std::vector<std::array<int, 3>> tris(idx.mesh.nf);
    for(int f = 0; f < idx.mesh.nf; ++f)
      for(int k = 0; k < 3; ++k) tris[f][k] = idx.mesh.face_vertex(f, k);
    // the refined meshes are built in the input's coordinates, like `tm`
    std::vector<std::array<double, 3>> points(idx.mesh.point.size());
    for(int v = 0; v < idx.mesh.nv; ++v) points[std::size_t(v)] = idx.mesh.input_point(v);
    soup.init(points, std::move(tris));
  }
  Locally_refined_one_form<Form> r;
  r.original_vertices = soup.original_vertices;
  r.original_faces = soup.original_faces;
  Holomorphic_one_form_options o = options;
  o.validate_input = false;
  o.throw_on_failed_zero_check = false;
  std::vector<std::array<double, 3>> prim; // per input face, per corner of soup.tris: primitive of Re ω of round 0
  Locally_refined_one_form<Form> best;      // the round with the fewest spurious clusters so far
  for(int round = 0;; ++round)
  {
    const auto t = std::chrono::steady_clock::now();
    if(round > 0 && (!best.form || r.report.rounds.back().spurious_left < best.report.rounds.back().spurious_left))
    {
      best.form = std::move(r.form); // keeps its mesh alive with it
      best.mesh = std::move(r.mesh);
      best.face_origin = r.face_origin;
      best.report.rounds = {r.report.rounds.back()};
      best.report.chosen_round = std::size_t(round - 1);
    }
    r.form.reset(); // it refers to the previous mesh
    r.mesh = mesh_of_soup(soup);
    r.form = std::make_unique<Form>(*r.mesh, o);
    const auto& h = holomorphic_part(*r.form);
    Refinement_round rr;
    rr.vertices = soup.points.size();
    rr.faces = soup.tris.size();
    rr.spurious_found = h.spurious_clusters_found_initially();
    rr.spurious_left_before_intrinsic_delaunay = h.spurious_clusters_before_repair();
    rr.spurious_left = h.zeros().spurious_clusters_left();
    rr.clusters = h.zeros().number_of_clusters();
    rr.intrinsic_delaunay = h.repaired_with_intrinsic_delaunay();
    rr.valid = h.zeros().is_valid();
    rr.seconds = seconds_since(t);
    r.report.rounds.push_back(rr);
    r.face_origin = soup.parent;
    r.report.chosen_round = std::size_t(round);
    if(rr.valid || round >= ro.max_rounds) break;
    // ---- the faces around the spurious clusters
    const auto& m = r.form->shared_index()->mesh;
    std::vector<char> sf, sv;
    spurious_seeds(*r.form, sf, sv);
    const std::vector<char> marked = neighbourhood_faces(m, sf, sv, std::max(0, ro.rings));
    const std::size_t nmarked = std::size_t(std::count(marked.begin(), marked.end(), char(1)));
    if(nmarked == 0) break; // invalid for another reason: refinement cannot help
    if(soup.tris.size() + 3 * nmarked > ro.max_faces) break;
    if(round == 0 && ro.keep_form)
    {
      // the class of Re ω on the input, as its piecewise-linear primitive per face
      const Eigen::VectorXcd& w = r.form->omega_values();
      auto re = [&](int he) { return (he & 1) ? -w[he >> 1].real() : w[he >> 1].real(); };
      prim.assign(m.nf, {{0., 0., 0.}});
      for(int f = 0; f < m.nf; ++f)
      {
        const double pk[3] = {0., re(m.face_he[f][0]), -re(m.face_he[f][2])};
        for(int j = 0; j < 3; ++j)
          for(int k = 0; k < 3; ++k)
            if(m.face_vertex(f, k) == soup.tris[f][j]) prim[f][j] = pk[k];
      }
    }
    r.report.rounds.back().faces_marked = nmarked;
    r.report.rounds.back().faces_split = soup.refine(marked);
    if(ro.keep_form)
    {
      auto values = std::make_shared<std::unordered_map<std::uint64_t, double>>();
      values->reserve(3 * soup.tris.size());
      for(std::size_t f = 0; f < soup.tris.size(); ++f)
      {
        const auto& P = prim[soup.parent[f]];
        const auto& b = soup.bary[f];
        for(int k = 0; k < 3; ++k)
        {
          const auto& b0 = b[k];
          const auto& b1 = b[(k + 1) % 3];
          double d = 0;
          for(int i = 0; i < 3; ++i) d += (b1[i] - b0[i]) * P[i];
          values->emplace((std::uint64_t(std::uint32_t(soup.tris[f][k])) << 32) | std::uint32_t(soup.tris[f][(k + 1) % 3]), d);
        }
      }
      o.selection = Form_selection::REAL_PART_CLASS;
      o.real_part_class = [values](std::size_t s, std::size_t t) {
        auto it = values->find((std::uint64_t(s) << 32) | std::uint64_t(t));
        if(it != values->end()) return it->second;
        it = values->find((std::uint64_t(t) << 32) | std::uint64_t(s));
        if(it != values->end()) return -it->second;
        throw Numerical_failure("local refinement: real_part_class asked for a non-edge");
      };
    }
  }
  if(!r.report.valid() && best.form && best.report.rounds.back().spurious_left <= r.report.rounds.back().spurious_left)
  {
    r.form = std::move(best.form);
    r.mesh = std::move(best.mesh);
    r.face_origin = std::move(best.face_origin);
    r.report.chosen_round = best.report.chosen_round;
  }
  r.report.seconds = seconds_since(t_start);
  if(options.throw_on_failed_zero_check && !r.report.valid())
    throw Numerical_failure("zero location: spurious clusters remain after local refinement (" + r.report.summary() + ")");
  return r;
}

} // namespace internal
} // namespace Manifold_splines

/// \ingroup PkgManifoldSplinesRef
/// The third repair of spurious zero clusters (the user manual), for closed surfaces of genus ≥ 1:
/// computes `Holomorphic_one_form` on an internal copy of `tm` (`Locally_refined_mesh`, same vertex and
/// face order); while clusters of multiplicity ≤ 0 remain after the other repairs (merging, other
/// combinations, intrinsic Delaunay weights), the faces in and around them (`rings`) are split 1→4 at
/// their edge midpoints (red–green, conforming), and the forms and zeros are recomputed on the refined
/// mesh, at most `max_rounds` times. With `keep_form` (default) the refined computations keep the form
/// chosen on the input (same cohomology class of the real part, carried exactly through the
/// refinement) so that its zeros stay where they were. The refined mesh is returned with the form.
/// \throws Manifold_splines::Numerical_failure when spurious clusters remain and
///         `options.throw_on_failed_zero_check` (the message lists every round), and what
///         `Holomorphic_one_form` throws
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Locally_refined_one_form<Holomorphic_one_form<Locally_refined_mesh>>
refine_until_zeros_are_valid(const TriangleMesh& tm, const Manifold_splines::Holomorphic_one_form_options& options = {},
                             const Manifold_splines::Local_refinement_options& refinement = {},
                             const NamedParameters& np = parameters::default_values())
{
  return Manifold_splines::internal::refine_until_valid<Holomorphic_one_form<Locally_refined_mesh>>(tm, options, refinement, np);
}

/// \ingroup PkgManifoldSplinesRef
/// The local refinement repair for surfaces with boundary (`Double_cover_one_form`): the surface is
/// refined around the faces under the spurious clusters of its double cover, and the cover is rebuilt
/// from the refined surface (so the refinement stays symmetric under the mirror involution).
/// Otherwise as `refine_until_zeros_are_valid()`.
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Locally_refined_one_form<Double_cover_one_form<Locally_refined_mesh>>
refine_double_cover_until_zeros_are_valid(const TriangleMesh& tm, const Manifold_splines::Holomorphic_one_form_options& options = {},
                                          const Manifold_splines::Local_refinement_options& refinement = {},
                                          const NamedParameters& np = parameters::default_values())
{
  return Manifold_splines::internal::refine_until_valid<Double_cover_one_form<Locally_refined_mesh>>(tm, options, refinement, np);
}

} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_ONE_FORM_REFINEMENT_H
