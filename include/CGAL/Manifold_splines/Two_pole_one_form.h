// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_TWO_POLE_ONE_FORM_H
#define CGAL_MANIFOLD_SPLINES_TWO_POLE_ONE_FORM_H

/// \file Two_pole_one_form.h
/// The two-pole route of the user manual for closed genus-0 surfaces and annuli: a zero-free closed
/// 1-form on the surface minus two small disks.

#include <CGAL/Manifold_splines/Holomorphic_one_form.h>
#include <CGAL/Manifold_splines/Discrete_one_form.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Harmonic_one_form_basis.h>
#include <CGAL/Manifold_splines/Homology_basis.h>
#include <CGAL/Manifold_splines/One_form_zeros.h>

#include <CGAL/Default.h>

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
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// Settings of `CGAL::Two_pole_one_form`.
struct Two_pole_options
{
  /// the two pole vertices, as positions in the iteration order of `vertices(tm)`; empty: automatic
  /// (the two extreme vertices along the longest principal axis of the vertex cloud)
  std::vector<std::size_t> poles;
  /// the hole around a pole is made of the faces incident to the vertices at graph distance
  /// `< hole_rings` from it (1: the pole's 1-ring)
  int hole_rings = 2;
  Zero_options zeros;         ///< clustering / merging of the zeros (the form has none on the annulus)
  /// validate the input first (`require_valid_mesh`, without the optional self-intersection test)
  bool validate_input = true;
  /// throw `Numerical_failure` when the zero-free check fails (flipped faces remain)
  bool throw_on_failed_zero_check = true;
};

} // namespace Manifold_splines

/// \ingroup PkgManifoldSplinesRef
/// The two-pole route for closed genus-0 surfaces (the user manual), also used for annuli.
///
/// Two small disks around two poles are removed (the input is not modified: a face mask marks the
/// annulus that remains); `u` is the harmonic function (cotan Laplacian, Dirichlet) equal to 0 on the
/// first hole and 1 on the second; its conjugate `⋆du` is the multiple `s γ` of the harmonic Neumann
/// form `γ` of the annulus (dual to a hole-to-hole dual path, harmonic projection) that is closest to the
/// 90°-rotated face vectors of `du` in L². `ω = du + i s γ` is exactly closed on the annulus, has no
/// zeros, and develops the annulus onto the strip `0 ≤ Re z ≤ 1`, periodic with period `i s`.
/// For an annulus mesh (genus 0, two boundary loops) the boundary loops are the holes.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `HalfedgeListGraph` (triangles)
/// \tparam VertexPointMap, GeomTraits, SolverTraits as in `CGAL::Holomorphic_one_form`
template <class TriangleMesh, class VertexPointMap = Default, class GeomTraits = Default, class SolverTraits = Default>
class Two_pole_one_form
{
public:
  /// \cond INTERNAL
  using Index = Manifold_splines::internal::Face_graph_index<TriangleMesh>;
  /// \endcond
  /// the sparse solver of the Laplace equations (`SolverTraits`, or `Manifold_splines::Default_laplacian_solver`)
  using Solver = typename Default::Get<SolverTraits, Manifold_splines::Default_laplacian_solver>::type;
  /// a complex 1-form on the mesh
  using Complex_form = Discrete_one_form<TriangleMesh, std::complex<double>>;
  /// the zeros of the form (none on the annulus when the check passes)
  using Zeros = One_form_zeros<TriangleMesh>;
  /// a vertex of the mesh
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  /// a face of the mesh
  using face_descriptor = typename boost::graph_traits<TriangleMesh>::face_descriptor;

  /// Computes the form. Named parameters: `vertex_point_map`.
  /// \throws Manifold_splines::Invalid_mesh, Manifold_splines::No_holomorphic_one_form (not genus 0 closed
  ///         nor an annulus), Manifold_splines::Invalid_input (holes that are not disjoint disks),
  ///         Manifold_splines::Numerical_failure
  template <class NamedParameters = parameters::Default_named_parameters>
  explicit Two_pole_one_form(const TriangleMesh& tm, const Manifold_splines::Two_pole_options& options = {},
                             const NamedParameters& np = parameters::default_values())
  {
    using namespace Manifold_splines;
    using Manifold_splines::internal::seconds_since;
    const auto t_start = std::chrono::steady_clock::now();
    index_ = Manifold_splines::internal::validated_index<Index>(tm, options.validate_input, np, t_start, timings_);
    auto t = std::chrono::steady_clock::now();
    const auto& m = index_->mesh;
    Homology_basis<TriangleMesh, VertexPointMap> hb(index_, Homology_options{Generator_tree::BREADTH_FIRST});
    timings_.homology = seconds_since(t);
    const bool annulus_input = check_topology(hb);
    mark_holes(hb, annulus_input, options);
    remove_ears();
    check_annulus();
    dec_ = std::make_unique<Discrete_exterior_calculus<TriangleMesh>>(index_);
    geometry_.compute(m, mask_);
    std::vector<char> fixed;
    const Eigen::VectorXd du = solve_dirichlet_problem(fixed);
    const Eigen::VectorXd ga = harmonic_neumann_form();
    t = std::chrono::steady_clock::now();
    combine_with_conjugate(du, ga);
    timings_.conjugate = seconds_since(t);
    measure_residuals(du, ga, fixed);
    // ---- zeros (there must be none)
    t = std::chrono::steady_clock::now();
    zeros_ = std::make_unique<Zeros>(index_, omega_, mask_, options.zeros);
    timings_.zeros = seconds_since(t);
    timings_.total = seconds_since(t_start);
    if(options.throw_on_failed_zero_check && !is_zero_free())
      throw Unsupported_configuration("two-pole route: the form du + i*du has " + std::to_string(zeros_->number_of_flipped_faces()) +
                              " flipped and " + std::to_string(zeros_->number_of_degenerate_faces()) +
                              " degenerate image faces (" + std::to_string(zeros_->number_of_clusters()) +
                              " clusters); try other poles or a finer mesh");
  }

  /// the form on the annulus (0 on the edges of the removed disks)
  Complex_form form() const { return Complex_form(index_, omega_); }
  /// the harmonic function `u` (0 on the first hole, 1 on the second), per vertex in the package numbering
  const Eigen::VectorXd& harmonic_function() const { return u_; }
  /// `s`: the period of `ω` around the annulus is `± i s` (the flux of `du`)
  double period() const { return s_; }
  /// the pole vertices (empty for an annulus input)
  std::vector<vertex_descriptor> poles() const
  {
    std::vector<vertex_descriptor> r;
    for(int p : poles_) r.push_back(index_->vertices[p]);
    return r;
  }
  /// faces removed around the poles
  std::vector<face_descriptor> removed_faces() const
  {
    std::vector<face_descriptor> r;
    for(int f : removed_) r.push_back(index_->faces[f]);
    return r;
  }
  /// `true` if face `f` belongs to the annulus
  bool in_annulus(face_descriptor f) const { return mask_[index_->face_index(f)] != 0; }
  /// zero analysis on the annulus
  const Zeros& zeros() const { return *zeros_; }
  /// no flipped or degenerate image face and no irregular vertex on the annulus
  bool is_zero_free() const
  {
    return zeros_->number_of_flipped_faces() == 0 && zeros_->number_of_degenerate_faces() == 0 &&
           zeros_->number_of_clusters() == 0;
  }
  /// `max |d1 ω|` over the annulus faces
  double closedness_residual() const { return closedness_; }
  /// `max |d0ᵀ⋆1 du|` over the free vertices
  double coclosedness_residual() const { return coclosedness_; }
  /// `max |d0ᵀ⋆1 γ|` over the annulus vertices (Neumann form)
  double neumann_coclosedness_residual() const { return neumann_coclosedness_; }
  /// time per stage
  const Manifold_splines::One_form_timings& timings() const { return timings_; }
  /// \cond INTERNAL
  const std::shared_ptr<const Index>& shared_index() const { return index_; }
  const Eigen::VectorXcd& omega_values() const { return omega_; }
  const std::vector<int>& face_mask() const { return mask_; }
  /// \endcond

private:
  bool kept(int f) const { return f >= 0 && mask_[f] != 0; }
  bool edge_kept(int e) const { return kept(index_->mesh.face(2 * e)) || kept(index_->mesh.face(2 * e + 1)); }
  bool is_kept_vertex(const Manifold_splines::internal::Indexed_mesh& m, int v) const
  {
    int gh = m.vertex_out[v];
    if(gh < 0) return false;
    do { if(kept(m.face(gh))) return true; gh = m.rotate_cw(gh); } while(gh != m.vertex_out[v]);
    return false;
  }

  // the route's surfaces: one component, closed of genus 0 or an annulus; returns whether it is an annulus
  template <class Homology>
  static bool check_topology(const Homology& hb)
  {
    using namespace Manifold_splines;
    if(hb.number_of_components() != 1)
      throw No_holomorphic_one_form("two-pole route: the mesh has " + std::to_string(hb.number_of_components()) +
                                    " components; process them one by one", hb.genus(), hb.number_of_boundary_loops());
    const long g = hb.genus();
    const std::size_t b = hb.number_of_boundary_loops();
    if(!(g == 0 && (b == 0 || b == 2)))
      throw No_holomorphic_one_form("two-pole route: for closed genus-0 surfaces and annuli only (genus " +
                                    std::to_string(g) + ", " + std::to_string(b) + " boundary loops)", g, b);
    return g == 0 && b == 2;
  }

  // the two holes: `side_[v]` = 1 or 2 for the vertices of the boundary loops of an annulus, or of
  // the disks of `options.hole_rings` rings removed around the poles (`mask_` 0 on their faces)
  template <class Homology>
  void mark_holes(const Homology& hb, bool annulus_input, const Manifold_splines::Two_pole_options& options)
  {
    using namespace Manifold_splines;
    const auto& m = index_->mesh;
    side_.assign(m.nv, 0);
    mask_.assign(m.nf, 1);
    if(annulus_input)
    {
      for(int i = 0; i < 2; ++i)
        for(int h : hb.tree_cotree().boundary_loops[i]) side_[m.target(h)] = char(i + 1);
      return;
    }
    choose_poles(m, options);
    const int rings = std::max(1, options.hole_rings);
    std::vector<int> face_hole(m.nf, 0);
    for(int i = 0; i < 2; ++i)
    {
      std::vector<int> dist(m.nv, -1), q{poles_[i]};
      dist[poles_[i]] = 0;
      for(std::size_t qi = 0; qi < q.size(); ++qi)
      {
        const int v = q[qi];
        if(dist[v] + 1 >= rings) continue;
        int gh = m.vertex_out[v];
        do { const int u = m.target(gh); if(dist[u] < 0) { dist[u] = dist[v] + 1; q.push_back(u); } gh = m.rotate_cw(gh); }
        while(gh != m.vertex_out[v]);
      }
      for(int v : q)
      {
        int gh = m.vertex_out[v];
        do {
          const int f = m.face(gh);
          if(f >= 0)
          {
            if(face_hole[f] != 0 && face_hole[f] != i + 1)
              throw Invalid_input("two-pole route: the holes around the two poles overlap; use fewer hole_rings");
            face_hole[f] = i + 1;
          }
          gh = m.rotate_cw(gh);
        } while(gh != m.vertex_out[v]);
      }
    }
    for(int f = 0; f < m.nf; ++f)
    {
      if(face_hole[f] == 0) continue;
      mask_[f] = 0;
      for(int k = 0; k < 3; ++k)
      {
        const int v = m.face_vertex(f, k);
        if(side_[v] != 0 && side_[v] != face_hole[f])
          throw Invalid_input("two-pole route: the holes around the two poles touch; use fewer hole_rings");
        side_[v] = char(face_hole[f]);
      }
    }
  }

  // faces whose three corners lie on one hole would have a degenerate image (u constant on them):
  // they join the hole (ears) until there are none; `removed_` lists the faces off the annulus
  void remove_ears()
  {
    const auto& m = index_->mesh;
    for(bool again = true; again;)
    {
      again = false;
      for(int f = 0; f < m.nf; ++f)
      {
        if(!mask_[f]) continue;
        const char s0 = side_[m.face_vertex(f, 0)];
        if(s0 != 0 && side_[m.face_vertex(f, 1)] == s0 && side_[m.face_vertex(f, 2)] == s0) { mask_[f] = 0; again = true; }
      }
    }
    for(int f = 0; f < m.nf; ++f) if(!mask_[f]) removed_.push_back(f);
  }

  // the remaining complex must be an annulus (χ = 0): else the holes are not disjoint disks
  void check_annulus() const
  {
    const auto& m = index_->mesh;
    std::vector<char> vk(m.nv, 0);
    long V = 0, E = 0, F = 0;
    for(int f = 0; f < m.nf; ++f)
      if(mask_[f]) { ++F; for(int k = 0; k < 3; ++k) vk[m.face_vertex(f, k)] = 1; }
    for(int v = 0; v < m.nv; ++v) V += vk[v];
    for(int e = 0; e < m.ne; ++e) E += (kept(m.face(2 * e)) || kept(m.face(2 * e + 1)));
    if(V - E + F != 0)
      throw Manifold_splines::Invalid_input("two-pole route: removing the holes does not leave an annulus (Euler characteristic " +
                          std::to_string(V - E + F) + "); the holes are not disks, use fewer hole_rings");
  }

  // `u_`: the harmonic function 0 on the first hole and 1 on the second (`fixed`: their vertices);
  // returns `du` on the annulus edges
  Eigen::VectorXd solve_dirichlet_problem(std::vector<char>& fixed)
  {
    const auto& m = index_->mesh;
    const auto& w = geometry_.cotan_weight;
    fixed.assign(m.nv, 0);
    Eigen::VectorXd values = Eigen::VectorXd::Zero(m.nv);
    for(int v = 0; v < m.nv; ++v)
      if(side_[v] != 0) { fixed[v] = 1; values[v] = side_[v] == 2 ? 1. : 0.; }
    Manifold_splines::internal::Cotan_laplacian_solver<Solver> dirichlet(m, w, fixed);
    timings_.assembly += dirichlet.assembly_seconds;
    timings_.factorization += dirichlet.factorization_seconds;
    u_ = dirichlet.solve(Eigen::VectorXd::Zero(m.nv), values);
    timings_.harmonic_solves += dirichlet.solve_seconds;
    Eigen::VectorXd du(m.ne);
    for(int e = 0; e < m.ne; ++e) du[e] = edge_kept(e) ? u_[m.target(2 * e)] - u_[m.source(2 * e)] : 0.;
    return du;
  }

  // γ: the harmonic Neumann form of the annulus dual to a hole-to-hole dual path (the cocycle minus
  // its exact part, one vertex pinned), the direction of the conjugate of du
  Eigen::VectorXd harmonic_neumann_form()
  {
    const auto& m = index_->mesh;
    const auto& w = geometry_.cotan_weight;
    const Eigen::VectorXd om = hole_to_hole_cocycle(m);
    std::vector<char> fixed_n(m.nv, 1);
    for(int f = 0; f < m.nf; ++f)
      if(mask_[f]) for(int k = 0; k < 3; ++k) fixed_n[m.face_vertex(f, k)] = 0;
    for(int v = 0; v < m.nv; ++v) if(!fixed_n[v]) { fixed_n[v] = 1; break; } // pin one vertex
    Manifold_splines::internal::Cotan_laplacian_solver<Solver> neumann(m, w, fixed_n);
    timings_.assembly += neumann.assembly_seconds;
    timings_.factorization += neumann.factorization_seconds;
    const Eigen::VectorXd alpha = neumann.solve(Manifold_splines::internal::codifferential(m, w, om), Eigen::VectorXd::Zero(m.nv));
    timings_.harmonic_solves += neumann.solve_seconds;
    Eigen::VectorXd ga(m.ne);
    for(int e = 0; e < m.ne; ++e) ga[e] = edge_kept(e) ? om[e] - (alpha[m.target(2 * e)] - alpha[m.source(2 * e)]) : 0.;
    return ga;
  }

  // ω = du + i s γ with ⋆du ≈ s γ: `s_` by the L² projection of the rotated face vectors of du
  void combine_with_conjugate(const Eigen::VectorXd& du, const Eigen::VectorXd& ga)
  {
    const auto& m = index_->mesh;
    double num = 0, den = 0;
    for(int f = 0; f < m.nf; ++f)
    {
      if(!mask_[f]) continue;
      const auto gu = dec_->face_vector(du, f), gg = dec_->face_vector(ga, f);
      const auto ju = Manifold_splines::internal::Mesh_geometry::cross(geometry_.normal[f], gu);
      num += geometry_.face_area[f] * Manifold_splines::internal::Mesh_geometry::dot(ju, gg);
      den += geometry_.face_area[f] * Manifold_splines::internal::Mesh_geometry::dot(gg, gg);
    }
    if(!(den > 0)) throw Manifold_splines::Numerical_failure("two-pole route: the harmonic Neumann form vanishes");
    s_ = num / den;
    omega_.resize(m.ne);
    omega_.real() = du;
    omega_.imag() = s_ * ga;
  }

  // the residuals the accessors report: closedness of ω, coclosedness of du and γ
  void measure_residuals(const Eigen::VectorXd& du, const Eigen::VectorXd& ga, const std::vector<char>& fixed)
  {
    const auto& m = index_->mesh;
    const auto& w = geometry_.cotan_weight;
    Complex_form cf(index_, omega_);
    const Eigen::VectorXcd d1 = cf.d1();
    for(int f = 0; f < m.nf; ++f) if(mask_[f]) closedness_ = std::max(closedness_, std::abs(d1[f]));
    const Eigen::VectorXd cu = Manifold_splines::internal::codifferential(m, w, du), cg = Manifold_splines::internal::codifferential(m, w, ga);
    for(int v = 0; v < m.nv; ++v)
    {
      if(!fixed[v]) coclosedness_ = std::max(coclosedness_, std::abs(cu[v]));
      if(is_kept_vertex(m, v)) neumann_coclosedness_ = std::max(neumann_coclosedness_, std::abs(cg[v]));
    }
  }

  void choose_poles(const Manifold_splines::internal::Indexed_mesh& m, const Manifold_splines::Two_pole_options& o)
  {
    poles_.clear();
    if(!o.poles.empty())
    {
      if(o.poles.size() != 2 || o.poles[0] == o.poles[1] || o.poles[0] >= std::size_t(m.nv) || o.poles[1] >= std::size_t(m.nv))
        throw Manifold_splines::Invalid_input("two-pole route: two distinct valid pole vertices expected");
      poles_ = {int(o.poles[0]), int(o.poles[1])};
      return;
    }
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    int n = 0;
    for(int v = 0; v < m.nv; ++v)
      if(m.vertex_out[v] >= 0) { c += Eigen::Vector3d(m.point[v][0], m.point[v][1], m.point[v][2]); ++n; }
    c /= std::max(n, 1);
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for(int v = 0; v < m.nv; ++v)
      if(m.vertex_out[v] >= 0)
      {
        const Eigen::Vector3d d = Eigen::Vector3d(m.point[v][0], m.point[v][1], m.point[v][2]) - c;
        C += d * d.transpose();
      }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
    const Eigen::Vector3d axis = es.eigenvectors().col(2);
    int lo = -1, hi = -1;
    double vlo = 0, vhi = 0;
    for(int v = 0; v < m.nv; ++v)
    {
      if(m.vertex_out[v] < 0) continue;
      const double x = axis.dot(Eigen::Vector3d(m.point[v][0], m.point[v][1], m.point[v][2]) - c);
      if(lo < 0 || x < vlo) { lo = v; vlo = x; }
      if(hi < 0 || x > vhi) { hi = v; vhi = x; }
    }
    poles_ = {lo, hi};
  }

  /// ±1 cochain of a dual path from hole 1 to hole 2 through the annulus faces (closed on them)
  Eigen::VectorXd hole_to_hole_cocycle(const Manifold_splines::internal::Indexed_mesh& m) const
  {
    auto outside_side = [&](int h) -> int { // hole (1/2) on the far side of h, 0 if inside the annulus
      const int f = m.face(h ^ 1);
      if(kept(f)) return 0;
      return side_[m.target(h)] != 0 ? side_[m.target(h)] : side_[m.source(h)];
    };
    std::vector<int> parent(m.nf, -2);
    std::deque<int> q;
    for(int f = 0; f < m.nf; ++f)
    {
      if(!kept(f)) continue;
      for(int k = 0; k < 3; ++k)
        if(outside_side(m.face_he[f][k]) == 1 && parent[f] == -2) { parent[f] = m.face_he[f][k] ^ 1; q.push_back(f); }
    }
    while(!q.empty())
    {
      const int f = q.front(); q.pop_front();
      for(int k = 0; k < 3; ++k)
      {
        const int h = m.face_he[f][k];
        if(outside_side(h) == 2)
        {
          Eigen::VectorXd w = Eigen::VectorXd::Zero(m.ne);
          w[h >> 1] += Manifold_splines::internal::Indexed_mesh::sign(h);
          int g = f;
          for(;;)
          {
            const int ph = parent[g]; // crossed from face(ph) (or the hole) into g
            w[ph >> 1] += Manifold_splines::internal::Indexed_mesh::sign(ph);
            const int pf = m.face(ph);
            if(!kept(pf)) break;
            g = pf;
          }
          return w;
        }
        const int o = m.face(h ^ 1);
        if(kept(o) && parent[o] == -2) { parent[o] = h; q.push_back(o); }
      }
    }
    throw Manifold_splines::Numerical_failure("two-pole route: the holes are not connected through the annulus");
  }

  Manifold_splines::One_form_timings timings_;
  std::shared_ptr<const Index> index_;
  std::unique_ptr<Discrete_exterior_calculus<TriangleMesh>> dec_;
  Manifold_splines::internal::Mesh_geometry geometry_;
  std::vector<int> mask_, poles_, removed_;
  std::vector<char> side_;
  Eigen::VectorXd u_;
  Eigen::VectorXcd omega_;
  double s_ = 0, closedness_ = 0, coclosedness_ = 0, neumann_coclosedness_ = 0;
  std::unique_ptr<Zeros> zeros_;
};

} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_TWO_POLE_ONE_FORM_H
