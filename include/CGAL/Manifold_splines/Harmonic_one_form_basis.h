// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_HARMONIC_ONE_FORM_BASIS_H
#define CGAL_MANIFOLD_SPLINES_HARMONIC_ONE_FORM_BASIS_H

/// \file Harmonic_one_form_basis.h
/// Closed cocycles dual to the tree–cotree generators (the user manual) and their harmonic
/// representatives `γ = ω − d0 α`, `(d0ᵀ⋆1 d0) α = d0ᵀ⋆1 ω`, with the cotan Laplacian
/// assembled once and factored once for all right-hand sides.

#include <CGAL/Manifold_splines/Discrete_one_form.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Homology_basis.h>
#include <CGAL/Manifold_splines/internal/Intrinsic_delaunay.h>

#include <CGAL/Default.h>
#include <CGAL/Eigen_solver_traits.h>
#include <CGAL/Eigen_matrix.h>
#include <CGAL/Eigen_vector.h>

#include <Eigen/SparseCholesky>
#ifdef CGAL_MANIFOLD_SPLINES_HAS_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

#include <memory>
#include <CGAL/Eigen_sparse_matrix.h>
#include <CGAL/Eigen_vector.h>

#include <Eigen/Sparse>

#include <chrono>
#include <memory>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// A model of `SparseLinearAlgebraWithFactorTraits_d` (`factor()` and `linear_solver()`) for the
/// symmetric positive definite cotan Laplacian that picks the factorization by size: Eigen's
/// simplicial LDLᵀ below `threshold` unknowns (fastest there), CHOLMOD's supernodal Cholesky above
/// it when the package is built with CHOLMOD (`CGAL_MANIFOLD_SPLINES_HAS_CHOLMOD`, Debian
/// `libsuitesparse-dev`; measured: 1.07M faces, 29 s LDLᵀ vs 2 s supernodal with OpenBLAS).
/// Without CHOLMOD it is always LDLᵀ.
class Size_adaptive_laplacian_solver
{
public:
  /// the sparse matrix type
  typedef CGAL::Eigen_sparse_matrix<double> Matrix;
  /// the vector type
  typedef CGAL::Eigen_vector<double> Vector;
  /// the number type
  typedef double NT;

  /// a solver that switches to the supernodal Cholesky factorization (when built with CHOLMOD) at
  /// `threshold` unknowns
  explicit Size_adaptive_laplacian_solver(std::size_t threshold = 60000) : threshold_(threshold) {}
  /// a solver with the threshold of `o` and no factorization
  Size_adaptive_laplacian_solver(const Size_adaptive_laplacian_solver& o) : threshold_(o.threshold_) {}
  /// a solver with the threshold of `o` and no factorization
  Size_adaptive_laplacian_solver(Size_adaptive_laplacian_solver&& o) noexcept : threshold_(o.threshold_) {}

  /// factors `A` (kept by reference: it must outlive the solves)
  bool factor(const Matrix& A, NT& D)
  {
    D = 1;
    const Matrix::EigenType& M = A.eigen_object();
#ifdef CGAL_MANIFOLD_SPLINES_HAS_CHOLMOD
    if(std::size_t(M.rows()) >= threshold_) {
      supernodal_ = true;
      cholmod_ = std::make_unique<Eigen::CholmodSupernodalLLT<Matrix::EigenType>>();
      cholmod_->compute(M);
      return cholmod_->info() == Eigen::Success;
    }
#endif
    supernodal_ = false;
    ldlt_ = std::make_unique<Eigen::SimplicialLDLT<Matrix::EigenType>>();
    ldlt_->compute(M);
    return ldlt_->info() == Eigen::Success;
  }
  /// solves with the factorization of the last `factor()`
  bool linear_solver(const Vector& B, Vector& X)
  {
#ifdef CGAL_MANIFOLD_SPLINES_HAS_CHOLMOD
    if(supernodal_) {
      X = cholmod_->solve(B);
      return cholmod_->info() == Eigen::Success;
    }
#endif
    if(!ldlt_) return false;
    X = ldlt_->solve(B);
    return ldlt_->info() == Eigen::Success;
  }
  /// "cholmod_supernodal" or "simplicial_ldlt": what the last `factor()` used
  const char* backend() const { return supernodal_ ? "cholmod_supernodal" : "simplicial_ldlt"; }

private:
  std::size_t threshold_;
  bool supernodal_ = false;
  std::unique_ptr<Eigen::SimplicialLDLT<Matrix::EigenType>> ldlt_;
#ifdef CGAL_MANIFOLD_SPLINES_HAS_CHOLMOD
  std::unique_ptr<Eigen::CholmodSupernodalLLT<Matrix::EigenType>> cholmod_;
#endif
};

/// \ingroup PkgManifoldSplinesRef
/// The default sparse solver: `Size_adaptive_laplacian_solver` (Eigen simplicial LDLᵀ, CHOLMOD
/// supernodal for large meshes when available).
using Default_laplacian_solver = Size_adaptive_laplacian_solver;

/// \ingroup PkgManifoldSplinesRef
/// Which discrete Hodge star `⋆1` the harmonic forms are harmonic for.
enum class Laplacian_weights
{
  /// cotan weights of the mesh itself (negative on edges whose opposite angles sum to more than π)
  COTAN,
  /// cotan weights of the intrinsic Delaunay triangulation of the mesh's metric (all ≥ 0), built by
  /// edge flips; the forms stay defined on the mesh's own edges
  INTRINSIC_DELAUNAY
};

namespace internal {

inline double seconds_since(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Cotan Laplacian `L = d0ᵀ⋆1 d0` restricted to the free vertices, factored once by a model of
/// `SparseLinearAlgebraWithFactorTraits_d`. Fixed vertices carry prescribed values (pins or Dirichlet data).
template <class SolverTraits>
class Cotan_laplacian_solver
{
public:
  using Matrix = typename SolverTraits::Matrix;
  using Vector = typename SolverTraits::Vector;

  Cotan_laplacian_solver(const Indexed_mesh& m, const std::vector<double>& w, const std::vector<char>& fixed,
                         SolverTraits solver = SolverTraits())
    : m_(m), w_(w), fixed_(fixed), solver_(std::move(solver))
  {
    const auto t0 = std::chrono::steady_clock::now();
    row_.assign(m.nv, -1);
    n_ = 0;
    for(int v = 0; v < m.nv; ++v)
      if(!fixed[v] && m.vertex_out[v] >= 0) row_[v] = n_++;
    // a mesh so coarse that every vertex is fixed (e.g. the two-pole route's holes take them all)
    if(n_ == 0)
      throw Unsupported_configuration("cotan Laplacian: no free vertex is left (" + std::to_string(m.nv) +
                                      " vertices, all fixed); the mesh is too coarse for this route");
    A_ = std::make_unique<Matrix>(std::size_t(n_)); // square constructor: CGAL 5.5's rectangular one reads an unset bool
    std::vector<double> diag(n_, 0.);
    for(int e = 0; e < m.ne; ++e)
    {
      const int a = row_[m.source(2 * e)], b = row_[m.target(2 * e)];
      if(a >= 0) diag[a] += w[e];
      if(b >= 0) diag[b] += w[e];
      if(a >= 0 && b >= 0)
      {
        // both triangles are offered: a symmetric matrix type keeps the lower one only
        A_->add_coef(std::size_t(a), std::size_t(b), -w[e]);
        A_->add_coef(std::size_t(b), std::size_t(a), -w[e]);
      }
    }
    for(int i = 0; i < n_; ++i) A_->add_coef(std::size_t(i), std::size_t(i), diag[i]);
    assembly_seconds = seconds_since(t0);
    const auto t1 = std::chrono::steady_clock::now();
    double D = 1;
    if(n_ > 0 && !solver_.factor(*A_, D))
      throw Numerical_failure("factorization of the cotan Laplacian failed (is the mesh connected, "
                              "are the cotan weights finite?)");
    factorization_seconds = seconds_since(t1);
  }

  /// Solves `L x = b` on the free vertices, `x = values` on the fixed ones (`b`, `values` full size).
  Eigen::VectorXd solve(const Eigen::VectorXd& b, const Eigen::VectorXd& values)
  {
    const auto t0 = std::chrono::steady_clock::now();
    Vector B(static_cast<std::size_t>(n_)), X(static_cast<std::size_t>(n_));
    for(int v = 0; v < m_.nv; ++v)
      if(row_[v] >= 0) B[row_[v]] = b[v];
    for(int e = 0; e < m_.ne; ++e)
    {
      const int s = m_.source(2 * e), t = m_.target(2 * e);
      if(row_[s] >= 0 && row_[t] < 0) B[row_[s]] += w_[e] * values[t];
      if(row_[t] >= 0 && row_[s] < 0) B[row_[t]] += w_[e] * values[s];
    }
    if(n_ > 0 && !solver_.linear_solver(B, X))
      throw Numerical_failure("solve with the factored cotan Laplacian failed");
    Eigen::VectorXd x = values;
    for(int v = 0; v < m_.nv; ++v)
      if(row_[v] >= 0) x[v] = X[row_[v]];
    solve_seconds += seconds_since(t0);
    return x;
  }

  int size() const { return n_; }
  double assembly_seconds = 0, factorization_seconds = 0, solve_seconds = 0;

private:
  const Indexed_mesh& m_;
  const std::vector<double>& w_;
  std::vector<char> fixed_;
  SolverTraits solver_;
  std::unique_ptr<Matrix> A_; // the solver keeps a pointer to it: it must stay alive
  std::vector<int> row_;
  int n_ = 0;
};

/// `(d0ᵀ⋆1 ω)(v)` for every vertex (incoming minus outgoing weighted values).
inline Eigen::VectorXd codifferential(const Indexed_mesh& m, const std::vector<double>& w, const Eigen::VectorXd& x)
{
  Eigen::VectorXd r = Eigen::VectorXd::Zero(m.nv);
  for(int e = 0; e < m.ne; ++e)
  {
    const double t = w[e] * x[e];
    r[m.target(2 * e)] += t;
    r[m.source(2 * e)] -= t;
  }
  return r;
}

/// The ±1 cochain of a dual loop: +1 on each crossed halfedge (closed on every face).
inline Eigen::VectorXd cocycle_of_dual_loop(const Indexed_mesh& m, const std::vector<int>& loop)
{
  Eigen::VectorXd w = Eigen::VectorXd::Zero(m.ne);
  for(int h : loop) w[h >> 1] += Indexed_mesh::sign(h);
  return w;
}

} // namespace internal
} // namespace Manifold_splines

/// \ingroup PkgManifoldSplinesRef
/// A basis of harmonic 1-forms `γ_1 … γ_n` (`n = 2g` on a closed surface, `2g+b−1` with boundary,
/// natural Neumann condition) whose cohomology classes are those of the tree–cotree cocycles
/// `ω_i` of a `CGAL::Homology_basis`, so that the period of `γ_i` on primal loop `j` is `δ_ij`.
///
/// The cotan Laplacian is assembled once and factored once (one vertex pinned per component),
/// then each `α_i` costs one solve. The Hodge star is the mesh's cotan weights or those of its
/// intrinsic Delaunay triangulation (`Manifold_splines::Laplacian_weights`); the cocycles and the
/// forms `γ_i = ω_i − d0 α_i` are exactly closed on the mesh's own edges in both cases.
///
/// \tparam TriangleMesh a model of `FaceListGraph`
/// \tparam SolverTraits a model of `SparseLinearAlgebraWithFactorTraits_d` for symmetric positive definite
///         systems; `Default` is `Manifold_splines::Default_laplacian_solver` (Eigen SimplicialLDLT)
template <class TriangleMesh, class SolverTraits = Default>
class Harmonic_one_form_basis
{
public:
  /// the sparse solver (`SolverTraits`, or `Manifold_splines::Default_laplacian_solver`)
  using Solver = typename Default::Get<SolverTraits, Manifold_splines::Default_laplacian_solver>::type;
  /// \cond INTERNAL
  using Index = Manifold_splines::internal::Face_graph_index<TriangleMesh>;
  /// \endcond
  /// a real 1-form on the mesh
  using Form = Discrete_one_form<TriangleMesh, double>;

  /// Computes the cocycles of `homology` and their harmonic projections with the geometry of `dec`
  /// (both must share the same index, i.e. `dec` built from `homology.shared_index()`).
  /// `mollification = δ > 0` (intrinsic Delaunay weights only) uses the intrinsic Delaunay
  /// triangulation of the mollified metric `l_e + δ·mean(l)` instead of the mesh's own metric.
  template <class VPM>
  Harmonic_one_form_basis(const Homology_basis<TriangleMesh, VPM>& homology,
                          const Discrete_exterior_calculus<TriangleMesh>& dec,
                          Manifold_splines::Laplacian_weights weights = Manifold_splines::Laplacian_weights::COTAN,
                          Solver solver = Solver(), double mollification = 0)
    : index_(homology.shared_index()), weights_kind_(weights), mollification_(mollification)
  {
    if(!(mollification >= 0) || !std::isfinite(mollification))
      throw Manifold_splines::Invalid_input("harmonic forms: the mollification must be finite and >= 0, got " +
                                            std::to_string(mollification));
    if(mollification > 0 && weights != Manifold_splines::Laplacian_weights::INTRINSIC_DELAUNAY)
      throw Manifold_splines::Invalid_input("harmonic forms: a mollified metric needs the intrinsic Delaunay weights");
    using Manifold_splines::internal::Indexed_mesh;
    const auto& m = index_->mesh;
    const auto& tc = homology.tree_cotree();
    const std::size_t n = tc.dual_loops.size();
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<Eigen::VectorXd> om(n);
    for(std::size_t i = 0; i < n; ++i) om[i] = Manifold_splines::internal::cocycle_of_dual_loop(m, tc.dual_loops[i]);
    // the triangulation whose cotan weights define ⋆1: the mesh itself, or its intrinsic Delaunay
    // triangulation (same vertices; the cocycles are carried through the flips)
    const Indexed_mesh* star_mesh = &m;
    std::vector<Eigen::VectorXd> om_star;
    if(weights == Manifold_splines::Laplacian_weights::INTRINSIC_DELAUNAY)
    {
      Eigen::MatrixXd X(m.ne, Eigen::Index(n));
      for(std::size_t i = 0; i < n; ++i) X.col(Eigen::Index(i)) = om[i];
      idt_.compute(m, X, mollification);
      weights_ = idt_.weights();
      star_mesh = &idt_.t;
      for(std::size_t i = 0; i < n; ++i) om_star.push_back(idt_.forms.col(Eigen::Index(i)));
    }
    else
    {
      weights_ = dec.geometry().cotan_weight;
      om_star = om;
    }
    intrinsic_seconds_ = Manifold_splines::internal::seconds_since(t0);
    for(int e = 0; e < m.ne; ++e)
      if(!std::isfinite(weights_[e]))
        throw Manifold_splines::Invalid_input("non-finite cotan weight on edge " + std::to_string(e) +
                                              ": a triangle next to it is degenerate in double precision (an angle "
                                              "whose sine rounds to 0; validation refuses angles with a sine below "
                                              "Mesh_validation_options::min_angle_sine = 1e-8)");
    std::vector<char> fixed(m.nv, 0);
    std::vector<char> comp_pinned(m.number_of_components, 0);
    for(int v = 0; v < m.nv; ++v)
    {
      const int c = m.vertex_component[v];
      if(c >= 0 && !comp_pinned[c]) { comp_pinned[c] = 1; fixed[v] = 1; }
    }
    laplacian_ = std::make_unique<Manifold_splines::internal::Cotan_laplacian_solver<Solver>>(*star_mesh, weights_, fixed, std::move(solver));
    const auto t1 = std::chrono::steady_clock::now();
    cocycles_.reserve(n);
    harmonic_.reserve(n);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv);
    for(std::size_t i = 0; i < n; ++i)
    {
      const Eigen::VectorXd b = Manifold_splines::internal::codifferential(*star_mesh, weights_, om_star[i]);
      // (d0ᵀ⋆1 d0) α = d0ᵀ⋆1 ω; the assembled matrix is d0ᵀ⋆1 d0: (Lα)_v = Σ w (α_v − α_u)
      const Eigen::VectorXd alpha = laplacian_->solve(b, zero);
      Eigen::VectorXd g = om[i], gs = om_star[i];
      for(int e = 0; e < m.ne; ++e) g[e] -= alpha[m.target(2 * e)] - alpha[m.source(2 * e)];
      for(int e = 0; e < m.ne; ++e) gs[e] -= alpha[star_mesh->target(2 * e)] - alpha[star_mesh->source(2 * e)];
      cocycles_.emplace_back(index_, std::move(om[i]));
      harmonic_.emplace_back(index_, std::move(g));
      harmonic_star_.push_back(std::move(gs));
    }
    harmonic_seconds_ = Manifold_splines::internal::seconds_since(t1);
    total_seconds_ = Manifold_splines::internal::seconds_since(t0);
    // residuals (cheap, always computed: they are part of the result)
    const Eigen::Map<const Eigen::VectorXd> wv(weights_.data(), Eigen::Index(weights_.size()));
    gram_.resize(Eigen::Index(n), Eigen::Index(n));
    for(std::size_t i = 0; i < n; ++i)
    {
      const Eigen::VectorXd r = Manifold_splines::internal::codifferential(*star_mesh, weights_, harmonic_star_[i]);
      coclosed_residual_ = (std::max)(coclosed_residual_, r.cwiseAbs().maxCoeff());
      closed_residual_ = (std::max)(closed_residual_, harmonic_[i].closedness_residual());
      for(std::size_t j = 0; j < n; ++j)
      {
        double p = 0;
        for(int h : tc.primal_loops[j]) p += Manifold_splines::internal::value(harmonic_[i].values(), h);
        period_residual_ = (std::max)(period_residual_, std::abs(p - (i == j ? 1. : 0.)));
        if(j >= i)
          gram_(Eigen::Index(i), Eigen::Index(j)) = gram_(Eigen::Index(j), Eigen::Index(i)) =
            (wv.array() * harmonic_star_[i].array() * harmonic_star_[j].array()).sum();
      }
    }
    // beyond round-off, the threshold of the flip criterion (co-circular quads give weights of ±1e-17)
    for(int e = 0; e < m.ne; ++e) if(weights_[e] < -1e-12) ++negative_weights_;
  }

  /// number of forms
  std::size_t size() const { return harmonic_.size(); }
  /// the closed ±1 cocycle dual to generator `i` (exactly closed)
  const Form& cocycle(std::size_t i) const { return cocycles_[i]; }
  /// its harmonic representative `γ_i`
  const Form& harmonic(std::size_t i) const { return harmonic_[i]; }
  /// `max |d1 γ|` over faces and forms (round-off only)
  double closedness_residual() const { return closed_residual_; }
  /// `max |d0ᵀ⋆1 γ|` over vertices and forms
  double coclosedness_residual() const { return coclosed_residual_; }
  /// `max |∫_{loop j} γ_i − δ_ij|`
  double period_residual() const { return period_residual_; }
  /// seconds spent assembling the Laplacian
  double assembly_seconds() const { return laplacian_->assembly_seconds; }
  /// seconds spent in the single factorization
  double factorization_seconds() const { return laplacian_->factorization_seconds; }
  /// seconds spent in the `n` solves (and forming right-hand sides)
  double solve_seconds() const { return harmonic_seconds_; }
  /// `G_ij = ⟨γ_i, γ_j⟩` with the Hodge star the forms are harmonic for
  const Eigen::MatrixXd& gram_matrix() const { return gram_; }
  /// which cotan weights define the Hodge star
  Manifold_splines::Laplacian_weights laplacian_weights() const { return weights_kind_; }
  /// number of edges with a weight below −1e-12 (none for intrinsic Delaunay weights)
  std::size_t number_of_negative_weights() const { return negative_weights_; }
  /// relative mollification `δ` of the metric (0: the mesh's own metric)
  double mollification() const { return mollification_; }
  /// number of intrinsic edge flips (0 for plain cotan weights)
  std::size_t number_of_intrinsic_flips() const { return idt_.flips; }
  /// seconds spent building the intrinsic Delaunay triangulation (and the cocycles)
  double intrinsic_delaunay_seconds() const { return intrinsic_seconds_; }
  /// \cond INTERNAL
  const std::shared_ptr<const Index>& shared_index() const { return index_; }
  /// \endcond

private:
  std::shared_ptr<const Index> index_;
  Manifold_splines::Laplacian_weights weights_kind_;
  double mollification_ = 0;
  Manifold_splines::internal::Intrinsic_delaunay idt_;
  std::vector<double> weights_;
  std::vector<Eigen::VectorXd> harmonic_star_;
  Eigen::MatrixXd gram_;
  std::size_t negative_weights_ = 0;
  double intrinsic_seconds_ = 0;
  std::unique_ptr<Manifold_splines::internal::Cotan_laplacian_solver<Solver>> laplacian_;
  std::vector<Form> cocycles_, harmonic_;
  double closed_residual_ = 0, coclosed_residual_ = 0, period_residual_ = 0;
  double harmonic_seconds_ = 0, total_seconds_ = 0;
};

} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_HARMONIC_ONE_FORM_BASIS_H
