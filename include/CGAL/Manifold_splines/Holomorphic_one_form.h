// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_HOLOMORPHIC_ONE_FORM_H
#define CGAL_MANIFOLD_SPLINES_HOLOMORPHIC_ONE_FORM_H

/// \file Holomorphic_one_form.h
/// Holomorphic 1-forms on a closed triangle mesh of genus g ≥ 1 (the user manual): conjugate
/// of the harmonic basis by the wedge/Galerkin projection `L = W⁻¹G`, holomorphic basis
/// `φ_k = γ_k + i⋆γ_k`, canonical (symplectic) homology basis and period matrix τ, the choice of one
/// form by a distortion energy (or user coefficients), and its zeros. Genus 0 has no holomorphic
/// form: `CGAL::Two_pole_one_form` (Two_pole_one_form.h) implements the two-pole route of the user
/// manual (also for annuli); surfaces with boundary have `CGAL::Double_cover_one_form`
/// (Double_cover_one_form.h), and the local refinement repair is in One_form_refinement.h.

#include <CGAL/Manifold_splines/Discrete_one_form.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Harmonic_one_form_basis.h>
#include <CGAL/Manifold_splines/Homology_basis.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/One_form_zeros.h>
#include <CGAL/Manifold_splines/internal/Holomorphic_form_numerics.h>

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
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// Thrown when the surface carries no (non-trivial) holomorphic 1-form of the requested kind:
/// closed genus 0 (use `CGAL::Two_pole_one_form`), a topological disk (no form is needed: a single
/// planar chart, e.g. from `CGAL::Surface_mesh_parameterization`), or a case the package does not
/// handle (several components, surfaces with boundary other than an annulus).
class No_holomorphic_one_form : public Invalid_input
{
public:
  /// the message `what`, the genus and the number of boundary loops of the input
  No_holomorphic_one_form(const std::string& what, long genus, std::size_t boundary_loops)
    : Invalid_input(what), genus_(genus), boundary_loops_(boundary_loops) {}
  /// genus of the input
  long genus() const { return genus_; }
  /// number of boundary loops of the input
  std::size_t boundary_loops() const { return boundary_loops_; }

private:
  long genus_;
  std::size_t boundary_loops_;
};

/// \ingroup PkgManifoldSplinesRef
/// How the holomorphic form is chosen among the `2g`-dimensional real space `ω_c = Σ c_k φ_k`.
enum class Form_selection
{
  /// minimise the distortion energy of the user manual (zero clusters and flip pairs excluded), deterministic
  MINIMAL_DISTORTION,
  /// use `Holomorphic_one_form_options::coefficients`
  USER_COEFFICIENTS,
  /// the form whose real part is cohomologous to `Holomorphic_one_form_options::real_part_class`
  /// (its coefficients are the periods of that closed form on the primal generators); used by the
  /// local refinement repair to keep the same form on a refined mesh
  REAL_PART_CLASS
};

/// \ingroup PkgManifoldSplinesRef
/// Settings of `CGAL::Holomorphic_one_form`.
struct Holomorphic_one_form_options
{
  Homology_options homology;                ///< generators (short by default)
  Form_selection selection = Form_selection::MINIMAL_DISTORTION; ///< how the form is chosen
  std::vector<double> coefficients;         ///< `c ∈ ℝ^{2g}` in the basis `φ_k` (USER_COEFFICIENTS)
  /// total budget of energy evaluations of the selection (Nelder–Mead, split among the starts)
  int max_energy_evaluations = 160;
  /// number of Nelder–Mead starts (the first a-normalised forms `ψ_1, ψ_2, …`), at most `g`
  int selection_starts = 2;
  /// during the search the energy is evaluated on a stride sample of at most this many faces
  /// (0: all); the reported energy uses all faces
  std::size_t selection_sample_faces = 5000;
  Zero_options zeros;                       ///< clustering / merging of the zeros
  /// the Hodge star of the harmonic forms
  Laplacian_weights weights = Laplacian_weights::COTAN;
  /// when spurious zero clusters remain with the mesh's cotan weights, recompute with the intrinsic
  /// Delaunay weights and keep the better result
  bool intrinsic_delaunay_repair = true;
  /// when spurious zero clusters remain after the intrinsic Delaunay repair, recompute with the
  /// intrinsic Delaunay weights of the mollified metric `l_e + δ·mean(l)` for these `δ` (ascending)
  /// and keep, among the results that pass the zero checks, the one of smallest mean conformal
  /// distortion (else the one with the fewest spurious clusters). Spike and sliver triangles (cone angles far from 2π) are self-similar under 1→4
  /// splits, so refinement alone does not remove the flip pairs they cause; mollification moves every
  /// triangle towards equilateral. The form is then holomorphic for a nearby conformal structure on
  /// the same mesh (still exactly closed, transitions still translations); its conformal distortion
  /// against the input geometry is reported (`conformal_distortion()`). Empty: off.
  std::vector<double> mollification_repair = {0.05, 0.1, 0.2, 0.5, 1.0};
  /// validate the input first (`require_valid_mesh`, without the optional self-intersection test)
  bool validate_input = true;
  /// throw `Numerical_failure` when the zero checks fail after repair (otherwise only report it)
  bool throw_on_failed_zero_check = true;
  /// optional orientation-reversing isometric involution σ of the mesh, as a vertex permutation in the
  /// iteration order of `vertices(tm)` (used by `CGAL::Double_cover_one_form`): the form is then chosen
  /// among the σ-compatible forms `σ*ω = conj(ω)` (real coefficient subspace `P c = c`, where `P` is
  /// the integer action of σ on the harmonic basis), with a real gauge
  std::vector<std::size_t> antiholomorphic_involution;
  /// `REAL_PART_CLASS`: the value of a closed real 1-form on the edge from vertex `s` to vertex `t`
  /// (positions in the iteration order of `vertices(tm)`); only its periods matter
  std::function<double(std::size_t s, std::size_t t)> real_part_class;
};

/// \ingroup PkgManifoldSplinesRef
/// Seconds spent in each stage.
struct One_form_timings
{
  /// \var double validation
  /// validation of the input
  /// \var double indexing
  /// indexing of the mesh
  /// \var double homology
  /// homology generators
  /// \var double assembly
  /// assembly of the Laplacian
  /// \var double factorization
  /// factorization of the Laplacian
  /// \var double harmonic_solves
  /// solves of the harmonic basis
  /// \var double conjugate
  /// conjugation of the harmonic forms
  /// \var double selection
  /// selection of the form
  /// \var double zeros
  /// location of the zeros
  /// \var double total
  /// the whole computation
  double validation = 0, indexing = 0, homology = 0, assembly = 0, factorization = 0, harmonic_solves = 0,
         conjugate = 0, selection = 0, zeros = 0, total = 0;
  /// time of the first attempt discarded by the intrinsic Delaunay repair, plus the repair itself
  double repair = 0;
};

namespace internal {

// The first steps of the one-form constructors: the input check if asked (without the
// self-intersection test: a warning only, and it would dominate the run time), then the index of
// the mesh; their times (the check's from `t_start`) into `timings.validation` and `timings.indexing`.
template <class Index, class TriangleMesh, class NamedParameters, class Timings>
std::shared_ptr<Index> validated_index(const TriangleMesh& tm, bool validate, const NamedParameters& np,
                                       std::chrono::steady_clock::time_point t_start, Timings& timings)
{
  if(validate)
  {
    Mesh_validation_options vo;
    vo.check_self_intersections = false;
    require_valid_mesh(tm, vo, np);
  }
  timings.validation = seconds_since(t_start);
  const auto t = std::chrono::steady_clock::now();
  std::shared_ptr<Index> index = std::make_shared<Index>(tm, vertex_point_map_of(tm, np));
  timings.indexing = seconds_since(t);
  return index;
}

} // namespace internal
} // namespace Manifold_splines

/// \ingroup PkgManifoldSplinesRef
/// The holomorphic 1-forms of a closed, connected triangle mesh of genus `g ≥ 1`, and one chosen
/// form with its zeros.
///
/// Construction (the user manual): tree–cotree generators, harmonic basis `γ_1..γ_2g` (one
/// factorization), wedge matrix `W_ik = ∫γ_i∧γ_k` (integer, unimodular), Gram matrix
/// `G_ij = ⟨γ_i,γ_j⟩`, conjugation `⋆γ_j = Σ_k L_kj γ_k` with `L = W⁻¹G`, holomorphic basis
/// `φ_k = γ_k + i⋆γ_k` (every holomorphic form is `Σ c_k φ_k` with real `c`), canonical basis
/// (integer symplectic reduction of `W`), a-normalised forms `ψ_m` and the period matrix
/// `τ_jm = ∫_{b_j} ψ_m` (b-cycles oriented so that Im τ is positive definite).
///
/// The chosen form `ω = e^{iθ} Σ c_k φ_k` minimises the distortion energy
/// `Σ_f A_f (log λ_f − μ)²/Σ A_f`, `λ_f = Â_f/A_f` (image area over area), over the faces outside
/// flipped image faces and their edge neighbours (the zero clusters), by Nelder–Mead on
/// `c ∈ ℝ^{2g}` from the `g` a-normalised forms (and, when the best result has spurious zero
/// clusters, the next best candidates are tried: "another combination" repair). The rotation gauge is
/// fixed by making the period of `ω` on `a_1` real and positive, the scale by `Σ Â_f = Σ A_f`.
/// Everything is deterministic.
///
/// Units: everything is computed on the input mapped into the unit box (`Coordinate_normalization`,
/// held by `shared_index()->mesh.normalization`), so the results do not depend on the input's units.
/// The areas `A_f` are those of the unit box: the form in the input's units is `omega_values()`
/// times `shared_index()->mesh.normalization.scale`; the period matrix is unchanged, and the zeros'
/// positions are in the input's coordinates.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `HalfedgeListGraph` (triangles)
/// \tparam VertexPointMap a readable property map from vertices to points; `Default`: the internal one
/// \tparam GeomTraits the kernel of the points (coordinates are read through `to_double`); `Default`:
///         deduced from the point type
/// \tparam SolverTraits a model of `SparseLinearAlgebraWithFactorTraits_d` (one factorization, many
///         solves); `Default`: Eigen SimplicialLDLT
template <class TriangleMesh, class VertexPointMap = Default, class GeomTraits = Default, class SolverTraits = Default>
class Holomorphic_one_form
{
public:
  /// the vertex point map (`VertexPointMap`, or the internal one of `TriangleMesh`)
  using VPM = typename Default::Get<VertexPointMap,
                                    typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::const_type>::type;
  /// the point type of the mesh
  using Point = typename boost::property_traits<VPM>::value_type;
  /// the kernel of the points (`GeomTraits`, or deduced from `Point`)
  using Geom_traits = typename Default::Get<GeomTraits, typename CGAL::Kernel_traits<Point>::Kernel>::type;
  /// \cond INTERNAL
  using Index = Manifold_splines::internal::Face_graph_index<TriangleMesh>;
  /// \endcond
  /// the homology generators of the mesh
  using Homology = Homology_basis<TriangleMesh, VertexPointMap>;
  /// the harmonic basis `γ_1..γ_2g`
  using Harmonic = Harmonic_one_form_basis<TriangleMesh, SolverTraits>;
  /// a real 1-form on the mesh (the harmonic forms and their conjugates)
  using Real_form = Discrete_one_form<TriangleMesh, double>;
  /// a complex 1-form on the mesh (the holomorphic forms)
  using Complex_form = Discrete_one_form<TriangleMesh, std::complex<double>>;
  /// the zeros of the chosen form
  using Zeros = One_form_zeros<TriangleMesh>;
  /// a halfedge of the mesh
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;

  /// Computes everything. Named parameters: `vertex_point_map`.
  /// \throws Manifold_splines::Invalid_mesh (invalid input), Manifold_splines::No_holomorphic_one_form
  ///         (genus 0, disk, surfaces with boundary, several components),
  ///         Manifold_splines::Numerical_failure (a self-check failed)
  template <class NamedParameters = parameters::Default_named_parameters>
  explicit Holomorphic_one_form(const TriangleMesh& tm,
                                const Manifold_splines::Holomorphic_one_form_options& options = {},
                                const NamedParameters& np = parameters::default_values())
    : options_(options)
  {
    using namespace Manifold_splines;
    using Manifold_splines::internal::seconds_since;
    const auto t_start = std::chrono::steady_clock::now();
    index_ = Manifold_splines::internal::validated_index<Index>(tm, options.validate_input, np, t_start, timings_);
    auto t = std::chrono::steady_clock::now();
    homology_ = std::make_unique<Homology>(index_, options.homology);
    timings_.homology = seconds_since(t);
    refuse_unsupported(*homology_);
    for(double delta : options.mollification_repair)
      if(!(delta > 0) || !std::isfinite(delta))
        throw Invalid_input("mollification_repair: every delta must be finite and > 0, got " + std::to_string(delta));
    dec_ = std::make_unique<Discrete_exterior_calculus<TriangleMesh>>(index_);
    compute_forms(options.weights);
    spurious_before_repair_ = zeros_->spurious_clusters_left();
    spurious_found_initially_ = zeros_->spurious_clusters_found();
    if(!zeros_->is_valid() && options.intrinsic_delaunay_repair &&
       options.weights == Laplacian_weights::COTAN)
    {
      // repair: the harmonic forms of the intrinsic Delaunay Hodge star (all weights ≥ 0)
      const auto tr = std::chrono::steady_clock::now();
      compute_forms(Laplacian_weights::INTRINSIC_DELAUNAY);
      repaired_ = true;
      if(zeros_->spurious_clusters_left() > spurious_before_repair_)
      {
        compute_forms(Laplacian_weights::COTAN); // worse: keep the plain result
        repaired_ = false;
      }
      timings_.repair = seconds_since(tr);
    }
    if(!zeros_->is_valid() && options.intrinsic_delaunay_repair && !options.mollification_repair.empty() &&
       options.weights == Laplacian_weights::COTAN)
    {
      // repair: intrinsic Delaunay weights of a mollified metric. Among the δ that pass the zero
      // checks keep the most conformal one for the input geometry (smallest mean distortion K: a
      // nearly degenerate image triangle, which pinches its charts, makes it huge); K grows with δ
      // once the flip pairs are gone, so the search stops at the first valid δ that is worse.
      const auto tr = std::chrono::steady_clock::now();
      const bool repaired_before = repaired_;
      double best_delta = -1, best_k = std::numeric_limits<double>::infinity();
      double fewest_delta = 0;
      int fewest_left = zeros_->spurious_clusters_left();
      for(double delta : options.mollification_repair)
      {
        compute_forms(Laplacian_weights::INTRINSIC_DELAUNAY, delta);
        ++mollification_attempts_;
        if(zeros_->is_valid())
        {
          const double k = conformal_distortion().first;
          if(k < best_k) { best_k = k; best_delta = delta; }
          else break;
        }
        else if(best_delta < 0 && zeros_->spurious_clusters_left() < fewest_left)
        {
          fewest_left = zeros_->spurious_clusters_left();
          fewest_delta = delta;
        }
      }
      const double keep = best_delta > 0 ? best_delta : fewest_delta;
      if(harmonic_->mollification() != keep || !(keep > 0))
      {
        if(keep > 0) compute_forms(Laplacian_weights::INTRINSIC_DELAUNAY, keep);
        else compute_forms(repaired_before ? Laplacian_weights::INTRINSIC_DELAUNAY : Laplacian_weights::COTAN);
      }
      repaired_ = harmonic_->laplacian_weights() == Laplacian_weights::INTRINSIC_DELAUNAY;
      timings_.repair += seconds_since(tr);
    }
    if(options.throw_on_failed_zero_check) zeros_->check();
    timings_.total = seconds_since(t_start);
  }

  /// genus `g`
  long genus() const { return g_; }
  /// the homology generators
  const Homology& homology() const { return *homology_; }
  /// the harmonic basis `γ`
  const Harmonic& harmonic_basis() const { return *harmonic_; }
  /// the DEC operators
  const Discrete_exterior_calculus<TriangleMesh>& calculus() const { return *dec_; }
  /// `W = [∫ω_i∧ω_j]` of the cocycles (integer, antisymmetric, det 1)
  const Eigen::MatrixXd& cocycle_wedge_matrix() const { return W_cocycles_; }
  /// `W = [∫γ_i∧γ_j]` of the harmonic forms (equal to the cocycles' up to round-off)
  const Eigen::MatrixXd& wedge_matrix() const { return W_; }
  /// `G = [⟨γ_i,γ_j⟩]`
  const Eigen::MatrixXd& gram_matrix() const { return G_; }
  /// conjugation matrix `L = W⁻¹G` (`⋆γ_j = Σ_k L_kj γ_k`)
  const Eigen::MatrixXd& conjugation_matrix() const { return L_; }
  /// `max |L² + I|` (discretisation diagnostic, → 0 under refinement)
  double conjugation_defect() const { return conjugation_defect_; }
  /// `max |d1 φ_k|` (the conjugates are exactly combinations of closed forms)
  double conjugate_closedness_residual() const { return conjugate_closedness_; }
  /// `max |d0ᵀ⋆1 Im φ_k|`, how far the conjugates are from co-closed (a discretisation effect)
  double conjugate_coclosedness_residual() const { return conjugate_coclosedness_; }
  /// holomorphic basis form `φ_k`
  Complex_form basis_form(std::size_t k) const { return Complex_form(index_, phi_[k]); }
  /// integer change of basis `S` with `Sᵀ W S = ±J` (columns: α_1..α_g, β_1..β_g in the cocycle basis)
  const Eigen::MatrixXi& symplectic_change_of_basis() const { return S_; }
  /// periods of `φ_k` (columns) on the canonical cycles `a_1..a_g, b_1..b_g` (rows)
  const Eigen::MatrixXcd& canonical_periods() const { return Pc_; }
  /// the period matrix τ (symmetric, Im τ positive definite up to discretisation)
  const Eigen::MatrixXcd& period_matrix() const { return tau_; }
  /// real coefficients (in the `φ` basis) of the a-normalised form `ψ_m` (column m)
  const Eigen::MatrixXd& normalized_coefficients() const { return C_; }
  /// a-normalised holomorphic form `ψ_m` (`∫_{a_j} ψ_m = δ_jm`)
  Complex_form canonical_form(std::size_t m) const { return Complex_form(index_, combine(C_.col(m))); }
  /// coefficients `c` of the chosen form (before the rotation gauge)
  const Eigen::VectorXd& coefficients() const { return c_; }
  /// rotation θ of the gauge: `ω = e^{iθ} Σ c_k φ_k`
  std::complex<double> gauge() const { return gauge_; }
  /// the chosen holomorphic form
  Complex_form form() const { return Complex_form(index_, omega_); }
  /// its distortion energy
  double selection_energy() const { return energy_; }
  /// number of candidate combinations tried by the spurious-cluster repair
  int candidates_tried() const { return candidates_tried_; }
  /// spurious clusters of the first (lowest-energy) candidate, before any repair
  int spurious_clusters_first_candidate() const { return spurious_first_; }
  /// zeros of the chosen form
  const Zeros& zeros() const { return *zeros_; }
  /// spurious clusters left by the first attempt (the requested weights), before the intrinsic Delaunay repair
  int spurious_clusters_before_repair() const { return spurious_before_repair_; }
  /// spurious clusters (multiplicity ≤ 0) found by the first attempt before any repair (merging included)
  int spurious_clusters_found_initially() const { return spurious_found_initially_; }
  /// integer action `P` of the antiholomorphic involution on the harmonic basis (empty without one)
  const Eigen::MatrixXd& involution_action() const { return involution_action_; }
  /// `true` if the result comes from the intrinsic Delaunay repair (mollified or not)
  bool repaired_with_intrinsic_delaunay() const { return repaired_; }
  /// Another form of the same space, `ω_c = e^{iθ} s Σ c_k φ_k` with the gauge rules of the chosen one,
  /// its zeros (same options, same Hodge star: no repair is run for it) and its distortion energy.
  /// Used when the chosen form is unusable for a reason the energy does not see, e.g. a zero on a
  /// handle too thin to cut a disk around it (`compute_atlas_form()`).
  struct Alternative
  {
    Eigen::VectorXd coefficients;   ///< `c`
    Eigen::VectorXcd values;        ///< `ω_c` per edge (canonical orientation of the index)
    std::unique_ptr<Zeros> zeros;   ///< its zeros
    double energy = 0;              ///< its distortion energy
    /// the form
    Complex_form form(const std::shared_ptr<const Index>& index) const { return Complex_form(index, values); }
  };

  /// The alternative of coefficients `c` (see `Alternative`).
  Alternative alternative(const Eigen::VectorXd& c) const
  {
    if(c.size() != Eigen::Index(phi_.size()) || !(c.norm() > 0) || !c.allFinite())
      throw Manifold_splines::Invalid_input("Holomorphic_one_form::alternative: " + std::to_string(phi_.size()) +
                                            " finite coefficients, not all zero, expected");
    Alternative a;
    a.coefficients = c;
    const Eigen::VectorXcd w = combine(c);
    a.values = w * gauge_of(c, w);
    a.zeros = std::make_unique<Zeros>(index_, a.values, std::vector<int>{}, options_.zeros);
    a.energy = energy_of(c);
    return a;
  }

  /// Deterministic candidates for `alternative()`, in increasing distortion energy: the basis forms
  /// `φ_k` and the sums and differences `φ_i ± φ_j` (`2g²` in all; mixing the forms of different handles
  /// moves the zeros away from the handles where a single basis form vanishes). The chosen form's own
  /// coefficients are not repeated.
  std::vector<Eigen::VectorXd> alternative_coefficients() const
  {
    const int n = int(phi_.size());
    const Manifold_splines::internal::Distortion_energy E = distortion_energy(); // built once for all
    std::vector<std::pair<double, Eigen::VectorXd>> r;
    auto add = [&](Eigen::VectorXd c) {
      c.normalize();
      if((c - c_.normalized()).norm() < 1e-9 || (c + c_.normalized()).norm() < 1e-9) return;
      r.push_back({E(c), c});
    };
    for(int i = 0; i < n; ++i) add(Eigen::VectorXd::Unit(n, i));
    for(int i = 0; i < n; ++i)
      for(int j = i + 1; j < n; ++j)
      {
        add(Eigen::VectorXd::Unit(n, i) + Eigen::VectorXd::Unit(n, j));
        add(Eigen::VectorXd::Unit(n, i) - Eigen::VectorXd::Unit(n, j));
      }
    std::stable_sort(r.begin(), r.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<Eigen::VectorXd> out;
    for(auto& x : r) out.push_back(std::move(x.second));
    return out;
  }

  /// relative mollification `δ` of the metric the chosen form is holomorphic for (0: the input's own)
  double mollification() const { return harmonic_->mollification(); }
  /// number of mollified metrics tried by the mollification repair
  int mollification_attempts() const { return mollification_attempts_; }
  /// Quasi-conformal distortion of the developing map of the chosen form against the input geometry,
  /// `K_f = σ₁/σ₂ ≥ 1` of the linear map from each 3-D triangle to its image (1: conformal), over the
  /// faces with a positively oriented image: area-weighted mean and maximum. It measures how far the
  /// form is from holomorphic for the input's own conformal structure (discretisation, mollification).
  std::pair<double, double> conformal_distortion() const
  {
    const auto& m = index_->mesh;
    double sum = 0, area = 0, kmax = 1;
    for(int f = 0; f < m.nf; ++f)
    {
      if(zeros_->analysis().orientation[f] != 1) continue;
      const auto& p0 = m.point[m.face_vertex(f, 0)];
      const auto& p1 = m.point[m.face_vertex(f, 1)];
      const auto& p2 = m.point[m.face_vertex(f, 2)];
      double e1[3], e2[3];
      for(int k = 0; k < 3; ++k) { e1[k] = p1[k] - p0[k]; e2[k] = p2[k] - p0[k]; }
      const double a = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
      if(!(a > 0)) continue;
      const double x = (e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2]) / a;
      const double y = std::sqrt(std::max(0., e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2] - x * x));
      if(!(y > 0)) continue;
      const std::complex<double> z1 = Manifold_splines::internal::value(omega_, m.face_he[f][0]);
      const std::complex<double> z2 = -Manifold_splines::internal::value(omega_, m.face_he[f][2]);
      // J (a,0) = z1, J (x,y) = z2: ∂u J = z1/a, ∂v J = (z2 − x ∂u J)/y; f_z = (∂u − i∂v)/2, f_z̄ = (∂u + i∂v)/2
      const std::complex<double> du = z1 / a, dv = (z2 - x * du) / y, I(0, 1);
      const double fz = std::abs(0.5 * (du - I * dv)), fzb = std::abs(0.5 * (du + I * dv));
      if(!(fz > fzb)) continue;
      const double K = (fz + fzb) / (fz - fzb), A = 0.5 * a * y;
      sum += A * K;
      area += A;
      kmax = std::max(kmax, K);
    }
    return {area > 0 ? sum / area : 1., kmax};
  }
  /// `2g − 2`
  long expected_zero_total() const { return 2 * g_ - 2; }
  /// time per stage
  const Manifold_splines::One_form_timings& timings() const { return timings_; }
  /// \cond INTERNAL
  const std::shared_ptr<const Index>& shared_index() const { return index_; }
  const Eigen::VectorXcd& omega_values() const { return omega_; }
  /// \endcond

private:
  void compute_forms(Manifold_splines::Laplacian_weights weights, double mollification = 0)
  {
    using namespace Manifold_splines;
    using Manifold_splines::internal::seconds_since;
    const auto& m = index_->mesh;
    auto t = std::chrono::steady_clock::now();
    harmonic_ = std::make_unique<Harmonic>(*homology_, *dec_, weights, typename Harmonic::Solver(), mollification);
    conjugate_closedness_ = conjugate_coclosedness_ = 0;
    candidates_tried_ = 0;
    timings_.assembly = harmonic_->assembly_seconds() + harmonic_->intrinsic_delaunay_seconds(); // flips included
    timings_.factorization = harmonic_->factorization_seconds();
    timings_.harmonic_solves = harmonic_->solve_seconds();

    // ---- conjugate by the wedge / Galerkin projection
    t = std::chrono::steady_clock::now();
    const std::size_t n = harmonic_->size();
    g_ = long(n / 2);
    std::vector<Eigen::VectorXd> om(n), ga(n);
    for(std::size_t i = 0; i < n; ++i) { om[i] = harmonic_->cocycle(i).values(); ga[i] = harmonic_->harmonic(i).values(); }
    W_cocycles_ = Manifold_splines::internal::wedge_matrix(m, om);
    W_ = Manifold_splines::internal::wedge_matrix(m, ga);
    G_ = harmonic_->gram_matrix();
    Wi_ = W_cocycles_.array().round().cast<int>().matrix();
    if((W_cocycles_ - Wi_.cast<double>()).cwiseAbs().maxCoeff() > 1e-12)
      throw Numerical_failure("wedge matrix of the cocycles is not integer");
    if(std::abs(std::llround(Wi_.cast<double>().determinant())) != 1)
      throw Numerical_failure("wedge matrix of the cocycles is not unimodular (det = " +
                              std::to_string(Wi_.cast<double>().determinant()) + ")");
    L_ = W_cocycles_.fullPivLu().solve(G_); // W is exact, W(γ) = W(ω) up to round-off
    conjugation_defect_ = (L_ * L_ + Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff();
    phi_.resize(n);
    for(std::size_t j = 0; j < n; ++j)
    {
      Eigen::VectorXd s = Eigen::VectorXd::Zero(m.ne);
      for(std::size_t k = 0; k < n; ++k) s += L_(k, j) * ga[k];
      Eigen::VectorXcd p(m.ne);
      p.real() = ga[j];
      p.imag() = s;
      phi_[j] = std::move(p);
    }
    for(std::size_t j = 0; j < n; ++j)
    {
      Complex_form cf(index_, phi_[j]);
      conjugate_closedness_ = std::max(conjugate_closedness_, cf.closedness_residual());
      const Eigen::VectorXd im = phi_[j].imag();
      conjugate_coclosedness_ =
        std::max(conjugate_coclosedness_, Manifold_splines::internal::codifferential(m, dec_->geometry().cotan_weight, im).cwiseAbs().maxCoeff());
    }
    // ---- canonical basis and period matrix. Periods of φ_k on primal loop i: δ_ik + i L_ik.
    S_ = Manifold_splines::internal::symplectic_basis(Wi_);
    const Eigen::MatrixXd Sinv = S_.cast<double>().inverse();
    Eigen::MatrixXcd Pi(n, n);
    Pi.real() = Eigen::MatrixXd::Identity(n, n);
    Pi.imag() = L_;
    Eigen::MatrixXcd Pc = Sinv.cast<std::complex<double>>() * Pi; // rows: a_1..a_g, b_1..b_g
    compute_period_matrix(Pc);
    if(tau_.imag().trace() < 0)
    {
      // orient the b-cycles so that Im τ > 0 (fixes the sign convention of the intersection pairing)
      S_.rightCols(g_) *= -1;
      Pc.bottomRows(g_) *= -1;
      compute_period_matrix(Pc);
    }
    Pc_ = Pc;
    timings_.conjugate = seconds_since(t);

    // ---- selection
    t = std::chrono::steady_clock::now();
    select_form(m);
    timings_.selection = seconds_since(t) - timings_.zeros;
  }

  void refuse_unsupported(const Homology& h)
  {
    using Manifold_splines::No_holomorphic_one_form;
    if(h.number_of_components() != 1)
      throw No_holomorphic_one_form("the mesh has " + std::to_string(h.number_of_components()) +
                                    " connected components: process them one by one "
                                    "(CGAL::Polygon_mesh_processing::split_connected_components)",
                                    h.genus(), h.number_of_boundary_loops());
    const long g = h.genus();
    const std::size_t b = h.number_of_boundary_loops();
    if(b == 0 && g == 0)
      throw No_holomorphic_one_form(
        "a closed genus-0 surface carries no non-zero holomorphic 1-form (H^1 = 0): use the two-pole "
        "route, CGAL::Two_pole_one_form, which removes two small disks and builds the zero-free form "
        "du + i*du on the resulting annulus (the user manual)", g, b);
    if(b == 1 && g == 0)
      throw No_holomorphic_one_form(
        "a topological disk needs no holomorphic 1-form: one planar chart covers it (a conformal "
        "disk map such as CGAL::Surface_mesh_parameterization's LSCM or discrete conformal map)", g, b);
    if(b == 2 && g == 0)
      throw No_holomorphic_one_form(
        "an annulus has the zero-free form du + i*du: use CGAL::Two_pole_one_form (its boundary loops "
        "serve as the two holes)", g, b);
    if(b > 0)
      throw No_holomorphic_one_form(
        "surfaces with boundary (genus " + std::to_string(g) + ", " + std::to_string(b) +
        " boundary loops): use CGAL::Double_cover_one_form (see the double cover in the user manual)", g, b);
  }

  Eigen::VectorXcd combine(const Eigen::VectorXd& c) const
  {
    Eigen::VectorXcd r = Eigen::VectorXcd::Zero(index_->mesh.ne);
    for(std::size_t k = 0; k < phi_.size(); ++k) r += c[k] * phi_[k];
    return r;
  }

  void compute_period_matrix(const Eigen::MatrixXcd& Pc)
  {
    const long g = g_, n = 2 * g;
    const Eigen::MatrixXcd A = Pc.topRows(g), B = Pc.bottomRows(g);
    Eigen::MatrixXd M(n, n);
    M.topRows(g) = A.real();
    M.bottomRows(g) = A.imag();
    Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n, g);
    R.topRows(g) = Eigen::MatrixXd::Identity(g, g);
    C_ = M.fullPivLu().solve(R);
    tau_ = B * C_.cast<std::complex<double>>();
  }

  void select_form(const Manifold_splines::internal::Indexed_mesh& m)
  {
    using namespace Manifold_splines;
    const int n = int(phi_.size());
    Manifold_splines::internal::Distortion_energy E = distortion_energy();
    std::vector<std::pair<double, Eigen::VectorXd>> results;
    real_gauge_ = false;
    if(options_.selection == Form_selection::REAL_PART_CLASS)
    {
      if(!options_.real_part_class) throw Invalid_input("REAL_PART_CLASS selection without a real_part_class");
      // Re Σ c_k φ_k has the period c_l on the primal loop l
      const auto& tc = homology_->tree_cotree();
      Eigen::VectorXd c(n);
      for(int l = 0; l < n; ++l)
      {
        double p = 0;
        for(int h : tc.primal_loops[l]) p += options_.real_part_class(std::size_t(m.source(h)), std::size_t(m.target(h)));
        c[l] = p;
      }
      if(!options_.antiholomorphic_involution.empty())
      {
        const Eigen::MatrixXd B = involution_subspace(m); // project onto the σ-compatible forms
        real_gauge_ = true;
        c = B * (B.transpose() * B).ldlt().solve(B.transpose() * c);
      }
      if(!(c.norm() > 0) || !c.allFinite()) throw Numerical_failure("real_part_class has no non-zero period");
      results.push_back({E(c), c});
    }
    else if(!options_.antiholomorphic_involution.empty())
    {
      const Eigen::MatrixXd B = involution_subspace(m);
      real_gauge_ = true;
      const int d = int(B.cols());
      Manifold_splines::internal::Distortion_energy& EE = E;
      auto Ey = [&](const Eigen::VectorXd& y) { return EE(B * y); };
      const int starts = std::max(1, std::min(d, options_.selection_starts));
      const int budget = std::max(2 * d + 2, options_.max_energy_evaluations / starts);
      E.use_sample(options_.selection_sample_faces);
      E.check_neighbours = false;
      for(int s = 0; s < starts; ++s)
      {
        Eigen::VectorXd y = Eigen::VectorXd::Unit(d, s);
        if(d > 1) Manifold_splines::internal::nelder_mead(Ey, y, 0.3, budget);
        results.push_back({0., (B * y).normalized()});
      }
      E.use_sample(0);
      E.check_neighbours = true;
      for(auto& r : results) r.first = E(r.second);
      std::stable_sort(results.begin(), results.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    }
    else if(options_.selection == Form_selection::USER_COEFFICIENTS)
    {
      if(int(options_.coefficients.size()) != n)
        throw Invalid_input("user coefficients: " + std::to_string(n) + " real numbers expected (2g), got " +
                            std::to_string(options_.coefficients.size()));
      Eigen::VectorXd c = Eigen::Map<const Eigen::VectorXd>(options_.coefficients.data(), n);
      if(!(c.norm() > 0) || !c.allFinite()) throw Invalid_input("user coefficients must be finite and not all zero");
      results.push_back({E(c), c});
    }
    else if(g_ == 1)
    {
      // one form up to rotation and scale: nothing to choose
      const Eigen::VectorXd c = C_.col(0);
      results.push_back({E(c), c});
    }
    else
    {
      const int starts = int(std::max(1L, std::min<long>(g_, options_.selection_starts)));
      const int budget = std::max(2 * n + 2, options_.max_energy_evaluations / starts);
      E.use_sample(options_.selection_sample_faces);
      E.check_neighbours = false;
      for(int s = 0; s < starts; ++s)
      {
        Eigen::VectorXd c = C_.col(s).normalized();
        Manifold_splines::internal::nelder_mead(E, c, 0.3, budget);
        results.push_back({0., c.normalized()});
      }
      E.use_sample(0);
      E.check_neighbours = true;
      for(auto& r : results) r.first = E(r.second);
      std::stable_sort(results.begin(), results.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    }
    // repair "another combination": the lowest-energy candidate without spurious clusters
    const auto tz = std::chrono::steady_clock::now();
    int chosen = -1;
    std::vector<std::unique_ptr<Zeros>> zs;
    for(std::size_t i = 0; i < results.size(); ++i)
    {
      const Eigen::VectorXcd w = gauged(results[i].second);
      zs.push_back(std::make_unique<Zeros>(index_, w, std::vector<int>{}, options_.zeros));
      ++candidates_tried_;
      if(i == 0) spurious_first_ = zs.back()->spurious_clusters_found();
      if(zs.back()->is_valid()) { chosen = int(i); break; }
    }
    if(chosen < 0) chosen = 0;
    timings_.zeros = Manifold_splines::internal::seconds_since(tz);
    c_ = results[chosen].second;
    energy_ = results[chosen].first;
    omega_ = gauged(c_);
    zeros_ = std::move(zs[chosen]);
  }

  /// the distortion energy over the forms `Σ c_k φ_k`, on all faces
  Manifold_splines::internal::Distortion_energy distortion_energy() const
  {
    const auto& m = index_->mesh;
    const int n = int(phi_.size());
    Manifold_splines::internal::Distortion_energy E;
    E.m = &m;
    E.area = dec_->geometry().face_area;
    E.n = n;
    E.use_sample(0);
    E.z1.resize(std::size_t(m.nf) * n);
    E.z2.resize(std::size_t(m.nf) * n);
    for(int f = 0; f < m.nf; ++f)
      for(int k = 0; k < n; ++k)
      {
        E.z1[std::size_t(f) * n + k] = Manifold_splines::internal::value(phi_[k], m.face_he[f][0]);
        E.z2[std::size_t(f) * n + k] = -Manifold_splines::internal::value(phi_[k], m.face_he[f][2]);
      }
    return E;
  }

  double energy_of(const Eigen::VectorXd& c) const { return distortion_energy()(c); }

  /// Basis (columns, in the φ coefficients) of the σ-compatible subspace `P c = c`.
  Eigen::MatrixXd involution_subspace(const Manifold_splines::internal::Indexed_mesh& m)
  {
    using namespace Manifold_splines;
    const auto& inv = options_.antiholomorphic_involution;
    if(inv.size() != std::size_t(m.nv)) throw Invalid_input("antiholomorphic involution: one image per vertex expected");
    std::unordered_map<std::uint64_t, int> he;
    he.reserve(2 * std::size_t(m.ne));
    for(int h = 0; h < 2 * m.ne; ++h) he.emplace((std::uint64_t(m.source(h)) << 32) | std::uint64_t(m.target(h)), h);
    auto sigma = [&](int h) {
      auto it = he.find((std::uint64_t(inv[m.source(h)]) << 32) | std::uint64_t(inv[m.target(h)]));
      if(it == he.end()) throw Invalid_input("antiholomorphic involution does not map edges to edges");
      return it->second;
    };
    const auto& tc = homology_->tree_cotree();
    const int n = int(phi_.size());
    Eigen::MatrixXd P(n, n);
    for(int l = 0; l < n; ++l)
      for(int k = 0; k < n; ++k)
      {
        double p = 0;
        for(int h : tc.primal_loops[l]) p += Manifold_splines::internal::value(harmonic_->harmonic(k).values(), sigma(h));
        P(l, k) = p;
      }
    const Eigen::MatrixXd Pr = P.array().round().matrix();
    if((P - Pr).cwiseAbs().maxCoeff() > 1e-6)
      throw Numerical_failure("the involution does not act by an integer matrix on the harmonic forms (not an isometry?)");
    involution_action_ = Pr;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(Pr - Eigen::MatrixXd::Identity(n, n));
    const Eigen::MatrixXd B = lu.kernel();
    if(B.cols() != g_)
      throw Numerical_failure("sigma-compatible subspace has dimension " + std::to_string(B.cols()) + ", expected " +
                              std::to_string(g_));
    return B;
  }

  /// `e^{iθ} s Σ c_k φ_k` with the period on a_1 real positive and `Σ Â_f = Σ A_f`
  Eigen::VectorXcd gauged(const Eigen::VectorXd& c)
  {
    Eigen::VectorXcd w = combine(c);
    gauge_ = gauge_of(c, w);
    return w * gauge_;
  }

  std::complex<double> gauge_of(const Eigen::VectorXd& c, const Eigen::VectorXcd& w) const
  {
    const auto& m = index_->mesh;
    std::complex<double> pa(0, 0);
    for(std::size_t k = 0; k < phi_.size(); ++k) pa += Pc_(0, k) * c[k];
    std::complex<double> rot = std::abs(pa) > 0 ? std::conj(pa) / std::abs(pa) : std::complex<double>(1, 0);
    if(real_gauge_) rot = 1.; // a rotation would break σ*ω = conj(ω)
    double img = 0, area = 0;
    for(int f = 0; f < m.nf; ++f)
    {
      const std::complex<double> z1 = Manifold_splines::internal::value(w, m.face_he[f][0]);
      const std::complex<double> z2 = -Manifold_splines::internal::value(w, m.face_he[f][2]);
      img += 0.5 * (std::conj(z1) * z2).imag();
      area += dec_->geometry().face_area[f];
    }
    const double s = img > 0 ? std::sqrt(area / img) : 1.;
    return rot * s;
  }

  Manifold_splines::Holomorphic_one_form_options options_;
  Manifold_splines::One_form_timings timings_;
  std::shared_ptr<const Index> index_;
  std::unique_ptr<Homology> homology_;
  std::unique_ptr<Discrete_exterior_calculus<TriangleMesh>> dec_;
  std::unique_ptr<Harmonic> harmonic_;
  long g_ = 0;
  Eigen::MatrixXd W_cocycles_, W_, G_, L_, C_;
  Eigen::MatrixXi Wi_, S_;
  Eigen::MatrixXcd Pc_, tau_;
  double conjugation_defect_ = 0, conjugate_closedness_ = 0, conjugate_coclosedness_ = 0;
  std::vector<Eigen::VectorXcd> phi_;
  Eigen::VectorXd c_;
  std::complex<double> gauge_{1, 0};
  Eigen::VectorXcd omega_;
  double energy_ = 0;
  int candidates_tried_ = 0, spurious_first_ = 0, spurious_before_repair_ = 0, spurious_found_initially_ = 0;
  int mollification_attempts_ = 0;
  bool repaired_ = false, real_gauge_ = false;
  Eigen::MatrixXd involution_action_;
  std::unique_ptr<Zeros> zeros_;
};

} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_HOLOMORPHIC_ONE_FORM_H
