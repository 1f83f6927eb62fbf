// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_DISCRETE_ONE_FORM_H
#define CGAL_MANIFOLD_SPLINES_DISCRETE_ONE_FORM_H

/// \file Discrete_one_form.h
/// Discrete 1-forms (one value per edge in its canonical orientation, `ω(opposite h) = −ω(h)`) and
/// the DEC operators of the user manual: `d0`, `d1`, the per-face wedge product, the cotan
/// (diagonal Hodge star) inner product and the face vector of a closed form.

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <complex>
#include <memory>
#include <vector>

namespace CGAL {
namespace Manifold_splines {
namespace internal {

/// Per-face and per-edge geometry used by the operators (all doubles).
struct Mesh_geometry
{
  std::vector<double> cotan_weight;          // per edge: ½ Σ cot of the opposite angles
  std::vector<double> face_area;             // per face
  std::vector<std::array<double, 3>> normal; // unit normal per face
  std::vector<int> face_mask;                // empty, or 1 for the faces that are part of the domain

  static std::array<double, 3> sub(const std::array<double, 3>& a, const std::array<double, 3>& b)
  { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
  static std::array<double, 3> cross(const std::array<double, 3>& a, const std::array<double, 3>& b)
  { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
  static double dot(const std::array<double, 3>& a, const std::array<double, 3>& b)
  { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

  bool in_domain(int f) const { return face_mask.empty() || face_mask[f] != 0; }

  void compute(const Indexed_mesh& m, const std::vector<int>& mask = {})
  {
    face_mask = mask;
    cotan_weight.assign(m.ne, 0.);
    face_area.assign(m.nf, 0.);
    normal.assign(m.nf, {0., 0., 0.});
    for(int f = 0; f < m.nf; ++f)
    {
      const auto& p0 = m.point[m.face_vertex(f, 0)];
      const auto& p1 = m.point[m.face_vertex(f, 1)];
      const auto& p2 = m.point[m.face_vertex(f, 2)];
      const auto n = cross(sub(p1, p0), sub(p2, p0));
      const double nn = std::sqrt(dot(n, n));
      if(!(nn > 0.)) throw Invalid_input("face " + std::to_string(f) + " has zero area");
      face_area[f] = 0.5 * nn;
      normal[f] = {n[0] / nn, n[1] / nn, n[2] / nn};
      if(!in_domain(f)) continue;
      for(int k = 0; k < 3; ++k)
      {
        // edge k goes from corner k to k+1; its opposite corner is k+2
        const auto& a = m.point[m.face_vertex(f, k)];
        const auto& b = m.point[m.face_vertex(f, (k + 1) % 3)];
        const auto& c = m.point[m.face_vertex(f, (k + 2) % 3)];
        const auto u = sub(a, c), v = sub(b, c);
        cotan_weight[Indexed_mesh::edge(m.face_he[f][k])] += 0.5 * dot(u, v) / nn;
      }
    }
  }
};

/// Signed value of a form on local halfedge h.
template <class Vec>
inline auto value(const Vec& w, int h) -> typename Vec::Scalar
{ return (h & 1) ? -w[h >> 1] : w[h >> 1]; }

/// ∫_f ω∧η = ½ [ω(h01) η(h02) − ω(h02) η(h01)] with h02 = −h20 (exact for PL primitives)
template <class Vec>
inline typename Vec::Scalar face_wedge(const Indexed_mesh& m, const Vec& w, const Vec& eta, int f)
{
  const int h01 = m.face_he[f][0], h20 = m.face_he[f][2];
  const auto w01 = value(w, h01), w02 = -value(w, h20);
  const auto e01 = value(eta, h01), e02 = -value(eta, h20);
  return 0.5 * (w01 * e02 - w02 * e01);
}

} // namespace internal
} // namespace Manifold_splines

/// \ingroup PkgManifoldSplinesRef
/// A discrete 1-form with values of type `Scalar` (`double` or `std::complex<double>`): one value per
/// edge in the edge's canonical orientation (the orientation of `halfedge(e, tm)`); reading it on a
/// halfedge gives the value with the sign of the orientation.
///
/// \tparam TriangleMesh a model of `FaceListGraph`
/// \tparam Scalar `double` or `std::complex<double>`
///
/// \cgalModels `OneForm` (with `Scalar` = `std::complex<double>`)
template <class TriangleMesh, class Scalar = double>
class Discrete_one_form
{
public:
  /// a halfedge of the mesh
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;
  /// an edge of the mesh
  using edge_descriptor = typename boost::graph_traits<TriangleMesh>::edge_descriptor;
  /// the index tables of the mesh (numbering of its vertices, edges and faces), shared by the objects
  /// of the package built on the same mesh
  using Index = Manifold_splines::internal::Face_graph_index<TriangleMesh>;
  /// the canonical edge values, one per edge
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  /// the zero form
  explicit Discrete_one_form(std::shared_ptr<const Index> index)
    : index_(std::move(index)), values_(Vector::Zero(index_->mesh.ne)) {}
  /// a form from its canonical edge values (indexed like the package's edge numbering)
  Discrete_one_form(std::shared_ptr<const Index> index, Vector values)
    : index_(std::move(index)), values_(std::move(values)) {}

  /// `ω(h)`, with `ω(opposite(h)) = −ω(h)`
  Scalar operator()(halfedge_descriptor h) const
  { return Manifold_splines::internal::value(values_, index_->index(h)); }
  /// value on the canonical halfedge `halfedge(e, tm)`
  Scalar operator()(edge_descriptor e) const { return (*this)(halfedge(e, *index_->tm)); }
  /// sets `ω(h) = x` (so `ω(opposite h) = −x`)
  void set(halfedge_descriptor h, Scalar x)
  {
    const int l = index_->index(h);
    values_[l >> 1] = (l & 1) ? -x : x;
  }
  /// sum of the values along a halfedge path (a period on a closed loop)
  Scalar integrate(const std::vector<halfedge_descriptor>& path) const
  {
    Scalar s(0);
    for(halfedge_descriptor h : path) s += (*this)(h);
    return s;
  }
  /// `(d1 ω)(f) = Σ_{h∈f} ω(h)` for every face (in the package's face numbering)
  Vector d1() const
  {
    const auto& m = index_->mesh;
    Vector r(m.nf);
    for(int f = 0; f < m.nf; ++f)
    {
      Scalar s(0);
      for(int k = 0; k < 3; ++k) s += Manifold_splines::internal::value(values_, m.face_he[f][k]);
      r[f] = s;
    }
    return r;
  }
  /// `max_f |d1 ω (f)|`; zero exactly for the package's cocycles
  double closedness_residual() const
  {
    const Vector r = d1();
    return r.size() == 0 ? 0. : r.cwiseAbs().maxCoeff();
  }
  /// `∫_f ω ∧ η` on one face
  Scalar wedge(const Discrete_one_form& eta, typename boost::graph_traits<TriangleMesh>::face_descriptor f) const
  { return Manifold_splines::internal::face_wedge(index_->mesh, values_, eta.values_, index_->face_index(f)); }
  /// `∫_M ω ∧ η`
  Scalar wedge(const Discrete_one_form& eta) const
  {
    Scalar s(0);
    for(int f = 0; f < index_->mesh.nf; ++f) s += Manifold_splines::internal::face_wedge(index_->mesh, values_, eta.values_, f);
    return s;
  }
  /// canonical edge values
  const Vector& values() const { return values_; }
  /// canonical edge values
  Vector& values() { return values_; }
  /// the index tables shared with the other objects
  const std::shared_ptr<const Index>& shared_index() const { return index_; }

private:
  std::shared_ptr<const Index> index_;
  Vector values_;
};

/// \ingroup PkgManifoldSplinesRef
/// The DEC operators that need geometry: cotan weights (the diagonal Hodge star `⋆1`), the cotan
/// inner product, co-differential, `d0` and face vectors.
///
/// \tparam TriangleMesh a model of `FaceListGraph`
template <class TriangleMesh>
class Discrete_exterior_calculus
{
public:
  /// the index tables of the mesh (numbering of its vertices, edges and faces), shared by the objects
  /// of the package built on the same mesh
  using Index = Manifold_splines::internal::Face_graph_index<TriangleMesh>;
  /// a real 1-form on the mesh
  using Form = Discrete_one_form<TriangleMesh, double>;
  /// a face of the mesh
  using face_descriptor = typename boost::graph_traits<TriangleMesh>::face_descriptor;
  /// a vertex of the mesh
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;

  /// geometry of the mesh indexed by `index`
  explicit Discrete_exterior_calculus(std::shared_ptr<const Index> index) : index_(std::move(index))
  { geometry_.compute(index_->mesh); }

  /// cotan weight `w_e = ½(cot α + cot β)` of the edge of local number `e`
  double cotan_weight(int e) const { return geometry_.cotan_weight[e]; }
  /// `⟨ω,η⟩ = Σ_e w_e ω(e) η(e)`
  double inner_product(const Form& w, const Form& eta) const
  {
    double s = 0;
    for(int e = 0; e < index_->mesh.ne; ++e) s += geometry_.cotan_weight[e] * w.values()[e] * eta.values()[e];
    return s;
  }
  /// `(d0 f)(h) = f(target) − f(source)`; `f` indexed by the package's vertex numbering
  Form d0(const Eigen::VectorXd& f) const
  {
    const auto& m = index_->mesh;
    Eigen::VectorXd r(m.ne);
    for(int e = 0; e < m.ne; ++e) r[e] = f[m.target(2 * e)] - f[m.source(2 * e)];
    return Form(index_, std::move(r));
  }
  /// co-differential `(d0ᵀ ⋆1 ω)(v) = Σ_{h leaving v} w_e ω(h)` at every vertex, with the sign of
  /// `d0ᵀ` (incoming minus outgoing)
  Eigen::VectorXd codifferential(const Form& w) const
  {
    const auto& m = index_->mesh;
    Eigen::VectorXd r = Eigen::VectorXd::Zero(m.nv);
    for(int e = 0; e < m.ne; ++e)
    {
      const double t = geometry_.cotan_weight[e] * w.values()[e];
      r[m.target(2 * e)] += t;
      r[m.source(2 * e)] -= t;
    }
    return r;
  }
  /// constant vector of a closed form on face `f` (the user manual): `g·e01 = ω(h01)`, `g·e02 = ω(h02)`,
  /// with the edge vectors `e` in the input's units (the geometry is held in the unit box)
  std::array<double, 3> face_vector(const Form& w, face_descriptor fd) const
  {
    std::array<double, 3> g = face_vector(w.values(), index_->face_index(fd));
    for(double& x : g) x /= index_->mesh.normalization.scale;
    return g;
  }
  /// \cond INTERNAL
  std::array<double, 3> face_vector(const Eigen::VectorXd& w, int f) const
  {
    using G = Manifold_splines::internal::Mesh_geometry;
    const auto& m = index_->mesh;
    const auto& p0 = m.point[m.face_vertex(f, 0)];
    const auto& p1 = m.point[m.face_vertex(f, 1)];
    const auto& p2 = m.point[m.face_vertex(f, 2)];
    const double w01 = Manifold_splines::internal::value(w, m.face_he[f][0]);
    const double w02 = -Manifold_splines::internal::value(w, m.face_he[f][2]);
    const auto& n = geometry_.normal[f];
    const auto a = G::cross(n, G::sub(p0, p2)), b = G::cross(n, G::sub(p1, p0));
    const double s = 1. / (2. * geometry_.face_area[f]);
    return {(w01 * a[0] + w02 * b[0]) * s, (w01 * a[1] + w02 * b[1]) * s, (w01 * a[2] + w02 * b[2]) * s};
  }
  const Manifold_splines::internal::Mesh_geometry& geometry() const { return geometry_; }
  const std::shared_ptr<const Index>& shared_index() const { return index_; }
  /// \endcond

private:
  std::shared_ptr<const Index> index_;
  Manifold_splines::internal::Mesh_geometry geometry_;
};

} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_DISCRETE_ONE_FORM_H
