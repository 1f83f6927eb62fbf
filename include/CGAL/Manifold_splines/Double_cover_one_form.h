// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_DOUBLE_COVER_ONE_FORM_H
#define CGAL_MANIFOLD_SPLINES_DOUBLE_COVER_ONE_FORM_H

/// \file Double_cover_one_form.h
/// Holomorphic 1-forms on a surface with boundary through its double cover (the user manual).

#include <CGAL/Manifold_splines/Holomorphic_one_form.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Homology_basis.h>
#include <CGAL/Manifold_splines/One_form_zeros.h>

#include <CGAL/Default.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Dense>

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

/// \ingroup PkgManifoldSplinesRef
/// A holomorphic 1-form on a connected surface with boundary (genus `g`, `b` boundary loops, not a disk
/// nor an annulus) through its double cover (see the user manual).
///
/// The double cover `M̄ = M ∪ M'` (a mirror copy with reversed orientation glued along the boundary,
/// genus `ḡ = 2g + b − 1`) is built as an internal `Surface_mesh`; its holomorphic forms are computed by
/// `CGAL::Holomorphic_one_form`, and the form is chosen by the same distortion energy among the forms
/// compatible with the mirror involution σ (`σ*ω = conj ω`, real dimension `ḡ`), so that restricted to
/// `M` every boundary loop is mapped to horizontal segments. Zeros are located on `M̄`; a cluster that
/// touches the boundary of `M` is a fixed point of σ and counts ½ on `M`, so that the total on `M` is
/// `2g − 2 + b`.
///
/// \tparam TriangleMesh, VertexPointMap, GeomTraits, SolverTraits as in `CGAL::Holomorphic_one_form`
template <class TriangleMesh, class VertexPointMap = Default, class GeomTraits = Default, class SolverTraits = Default>
class Double_cover_one_form
{
public:
  /// the mesh type of the double cover `M̄`
  using Cover = CGAL::Surface_mesh<CGAL::Simple_cartesian<double>::Point_3>;
  /// the holomorphic form on the double cover
  using Cover_form = Holomorphic_one_form<Cover, Default, Default, SolverTraits>;
  /// \cond INTERNAL
  using Index = Manifold_splines::internal::Face_graph_index<TriangleMesh>;
  /// \endcond
  /// a complex 1-form on the mesh (the restriction of the cover's form to `M`)
  using Complex_form = Discrete_one_form<TriangleMesh, std::complex<double>>;

  /// Computes the double cover, its σ-compatible form and the zeros. Named parameters: `vertex_point_map`.
  /// \throws Manifold_splines::Invalid_mesh, Manifold_splines::No_holomorphic_one_form (closed
  ///         surfaces, disks, annuli, several components), Manifold_splines::Numerical_failure
  template <class NamedParameters = parameters::Default_named_parameters>
  explicit Double_cover_one_form(const TriangleMesh& tm, const Manifold_splines::Holomorphic_one_form_options& options = {},
                                 const NamedParameters& np = parameters::default_values())
  {
    using namespace Manifold_splines;
    const auto t0 = std::chrono::steady_clock::now();
    if(options.validate_input)
    {
      Mesh_validation_options vo;
      vo.check_self_intersections = false;
      require_valid_mesh(tm, vo, np);
    }
    index_ = std::make_shared<const Index>(tm, Manifold_splines::internal::vertex_point_map_of(tm, np));
    const auto& m = index_->mesh;
    Homology_basis<TriangleMesh, VertexPointMap> hb(index_, options.homology);
    g_ = hb.genus();
    b_ = hb.number_of_boundary_loops();
    if(hb.number_of_components() != 1 || b_ == 0 || (g_ == 0 && b_ <= 2))
      throw No_holomorphic_one_form("double cover: for connected surfaces with boundary other than disks and annuli "
                                    "(genus " + std::to_string(g_) + ", " + std::to_string(b_) + " boundary loops)", g_, b_);
    // ---- the cover: original vertices first (same numbering), then the mirror copies of interior vertices.
    // An interior edge between two boundary vertices would be doubled in the cover (a parallel edge):
    // such edges get a midpoint vertex in the cover (the flat metric is unchanged, and the value of a
    // closed form on the edge is the sum over its two halves).
    std::vector<Cover::Vertex_index> vid(m.nv), mid(m.nv);
    std::vector<char> side; // per cover vertex: 0 original half (boundary included), 1 mirror
    auto add = [&](const std::array<double, 3>& p, char sd) {
      side.push_back(sd);
      return cover_.add_vertex(Cover::Point(p[0], p[1], p[2]));
    };
    // the cover in the input's coordinates: its own index normalizes it like `tm` (same bounding box)
    for(int v = 0; v < m.nv; ++v) vid[v] = add(m.input_point(v), 0);
    for(int v = 0; v < m.nv; ++v) mid[v] = m.is_border_vertex(v) ? vid[v] : add(m.input_point(v), 1);
    std::vector<Cover::Vertex_index> emid(m.ne), emid_m(m.ne);
    std::vector<char> split(m.ne, 0);
    for(int e = 0; e < m.ne; ++e)
    {
      const int a = m.source(2 * e), b = m.target(2 * e);
      if(m.is_border_edge(e) || !m.is_border_vertex(a) || !m.is_border_vertex(b)) continue;
      split[e] = 1;
      std::array<double, 3> p;
      for(int d = 0; d < 3; ++d) p[d] = 0.5 * (m.point[a][d] + m.point[b][d]);
      p = m.normalization.from_unit(p);
      emid[e] = add(p, 0);
      emid_m[e] = add(p, 1);
    }
    split_edges_ = std::size_t(std::count(split.begin(), split.end(), char(1)));
    std::vector<int> face_origin; // cover face -> face of M, or -1 on the mirror half
    for(int mirror = 0; mirror < 2; ++mirror)
      for(int f = 0; f < m.nf; ++f)
      {
        std::vector<Cover::Vertex_index> poly;
        int first_mid = -1;
        for(int k = 0; k < 3; ++k)
        {
          const int v = m.face_vertex(f, k), e = Manifold_splines::internal::Indexed_mesh::edge(m.face_he[f][k]);
          poly.push_back(mirror ? mid[v] : vid[v]);
          if(split[e]) { if(first_mid < 0) first_mid = int(poly.size()); poly.push_back(mirror ? emid_m[e] : emid[e]); }
        }
        if(first_mid > 0) std::rotate(poly.begin(), poly.begin() + first_mid, poly.end()); // fan from a midpoint
        for(std::size_t i = 1; i + 1 < poly.size(); ++i)
        {
          const Cover::Face_index nf = mirror ? cover_.add_face(poly[0], poly[i + 1], poly[i]) : cover_.add_face(poly[0], poly[i], poly[i + 1]);
          if(nf == Cover::null_face()) throw Numerical_failure("double cover: a face could not be added");
          face_origin.push_back(mirror ? -1 : f);
          cover_face_origin_.push_back(f);
        }
      }
    std::vector<std::size_t> sigma(cover_.number_of_vertices());
    for(int v = 0; v < m.nv; ++v) { sigma[std::size_t(vid[v])] = std::size_t(mid[v]); sigma[std::size_t(mid[v])] = std::size_t(vid[v]); }
    for(int e = 0; e < m.ne; ++e)
      if(split[e]) { sigma[std::size_t(emid[e])] = std::size_t(emid_m[e]); sigma[std::size_t(emid_m[e])] = std::size_t(emid[e]); }
    Holomorphic_one_form_options o = options;
    o.validate_input = false;
    o.antiholomorphic_involution = sigma;
    o.throw_on_failed_zero_check = false;
    o.selection = Form_selection::MINIMAL_DISTORTION;
    if(options.selection == Form_selection::REAL_PART_CLASS)
    {
      // the class given on M, carried to the cover: a cover vertex is a vertex of M (or its mirror) or the
      // midpoint of an edge of M; on a cover edge inside a face of M the value is the difference of the
      // linear primitive there, and σ*Re ω = Re ω on the mirror half
      if(!options.real_part_class) throw Invalid_input("REAL_PART_CLASS selection without a real_part_class");
      std::vector<std::array<int, 2>> proj(cover_.number_of_vertices());
      for(int v = 0; v < m.nv; ++v) proj[std::size_t(vid[v])] = proj[std::size_t(mid[v])] = {{v, v}};
      for(int e = 0; e < m.ne; ++e)
        if(split[e]) proj[std::size_t(emid[e])] = proj[std::size_t(emid_m[e])] = {{m.source(2 * e), m.target(2 * e)}};
      const auto real = options.real_part_class;
      o.selection = Form_selection::REAL_PART_CLASS;
      o.real_part_class = [proj, real](std::size_t s, std::size_t t) {
        const auto& a = proj[s];
        const auto& b = proj[t];
        auto r = [&](int x, int y) { return x == y ? 0. : real(std::size_t(x), std::size_t(y)); };
        return 0.5 * (r(a[0], b[0]) + r(a[1], b[1]));
      };
    }
    form_ = std::make_unique<Cover_form>(cover_, o);
    // ---- restriction to M (the original halfedges of the cover)
    omega_.resize(m.ne);
    const auto w = form_->form();
    auto value = [&](Cover::Vertex_index a, Cover::Vertex_index b) {
      const auto hc = halfedge(a, b, cover_);
      if(!hc.second) throw Numerical_failure("double cover: an edge is missing");
      return w(hc.first);
    };
    for(int e = 0; e < m.ne; ++e)
    {
      const auto a = vid[m.source(2 * e)], b = vid[m.target(2 * e)];
      omega_[e] = split[e] ? value(a, emid[e]) + value(emid[e], b) : value(a, b);
    }
    // ---- zeros on M: clusters of the cover that meet the original half; boundary ones count ½
    const auto& z = form_->zeros();
    for(const Zero_cluster& c : z.clusters())
    {
      bool original = false, boundary = false, mirror = false;
      Zero_cluster r = c;
      r.vertices.clear();
      r.faces.clear();
      for(int f : c.faces)
      {
        if(face_origin[f] >= 0) { original = true; r.faces.push_back(face_origin[f]); }
        else mirror = true;
      }
      for(int v : c.vertices)
      {
        if(side[v] == 0)
        {
          original = true;
          if(v < m.nv) { r.vertices.push_back(v); if(m.is_border_vertex(v)) boundary = true; }
        }
        else mirror = true;
      }
      if(original && mirror) boundary = true;
      if(!original) continue;
      std::sort(r.faces.begin(), r.faces.end());
      r.faces.erase(std::unique(r.faces.begin(), r.faces.end()), r.faces.end());
      r.on_boundary = boundary;
      twice_total_ += boundary ? c.multiplicity : 2 * c.multiplicity;
      clusters_.push_back(r);
    }
    seconds_ = Manifold_splines::internal::seconds_since(t0);
    if(options.throw_on_failed_zero_check) z.check();
  }

  /// genus of `M`
  long genus() const { return g_; }
  /// number of boundary loops of `M`
  std::size_t number_of_boundary_loops() const { return b_; }
  /// genus of the double cover, `2g + b − 1`
  long cover_genus() const { return form_->genus(); }
  /// the form on `M`
  Complex_form form() const { return Complex_form(index_, omega_); }
  /// the computation on the double cover (basis, period matrix, zeros on `M̄`, timings)
  const Cover_form& cover_form() const { return *form_; }
  /// the double cover
  const Cover& cover() const { return cover_; }
  /// zero clusters on `M` (vertex and face numbers of `M`; `multiplicity` is the order on `M̄`)
  const std::vector<Manifold_splines::Zero_cluster>& zeros() const { return clusters_; }
  /// `2 ×` the total multiplicity on `M` (boundary zeros count ½): `2(2g − 2 + b)`
  long twice_zero_multiplicity_total() const { return twice_total_; }
  /// seconds for everything
  double seconds() const { return seconds_; }
  /// interior edges of `M` between two boundary vertices, split at their midpoint in the cover
  std::size_t number_of_split_edges() const { return split_edges_; }
  /// per face of the cover (in its iteration order, both halves): the face of `M` (package numbering) it lies in
  const std::vector<int>& cover_face_origin() const { return cover_face_origin_; }
  /// \cond INTERNAL
  const Eigen::VectorXcd& omega_values() const { return omega_; }
  const std::shared_ptr<const Index>& shared_index() const { return index_; }
  /// \endcond

private:
  std::shared_ptr<const Index> index_;
  Cover cover_;
  std::unique_ptr<Cover_form> form_;
  Eigen::VectorXcd omega_;
  std::vector<Manifold_splines::Zero_cluster> clusters_;
  std::vector<int> cover_face_origin_;
  long g_ = 0, twice_total_ = 0;
  std::size_t b_ = 0, split_edges_ = 0;
  double seconds_ = 0;
};

} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_DOUBLE_COVER_ONE_FORM_H
