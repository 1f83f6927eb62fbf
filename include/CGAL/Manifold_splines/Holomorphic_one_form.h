// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_HOLOMORPHIC_ONE_FORM_H
#define CGAL_MANIFOLD_SPLINES_HOLOMORPHIC_ONE_FORM_H

/// \file Holomorphic_one_form.h
/// Holomorphic 1-forms on a closed triangle mesh of genus g ≥ 1 (the user manual): conjugate
/// of the harmonic basis by the wedge/Galerkin projection `L = W⁻¹G`, holomorphic basis
/// `φ_k = γ_k + i⋆γ_k`, canonical (symplectic) homology basis and period matrix τ, the choice of one
/// form by a distortion energy (or user coefficients), and its zeros. Genus 0 has no holomorphic
/// form: `CGAL::Two_pole_one_form` implements the two-pole route of the user manual (also for annuli).

#include <CGAL/Manifold_splines/Discrete_one_form.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Harmonic_one_form_basis.h>
#include <CGAL/Manifold_splines/Homology_basis.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/One_form_zeros.h>
#include <CGAL/Manifold_splines/internal/Local_refinement.h>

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

/// `∫ x_i ∧ x_j` over the faces in the mask.
inline Eigen::MatrixXd wedge_matrix(const Indexed_mesh& m, const std::vector<Eigen::VectorXd>& x,
                                    const std::vector<int>& mask = {})
{
  const std::size_t n = x.size();
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, n);
  for(int f = 0; f < m.nf; ++f)
  {
    if(!mask.empty() && !mask[f]) continue;
    const int h01 = m.face_he[f][0], h20 = m.face_he[f][2];
    for(std::size_t i = 0; i < n; ++i)
    {
      const double a01 = value(x[i], h01), a02 = -value(x[i], h20);
      if(a01 == 0 && a02 == 0) continue;
      for(std::size_t j = 0; j < n; ++j)
        W(i, j) += 0.5 * (a01 * (-value(x[j], h20)) - a02 * value(x[j], h01));
    }
  }
  return W;
}

/// `⟨x_i, x_j⟩ = Σ_e w_e x_i(e) x_j(e)`
inline Eigen::MatrixXd gram_matrix(const std::vector<double>& w, const std::vector<Eigen::VectorXd>& x)
{
  const std::size_t n = x.size();
  Eigen::MatrixXd G(n, n);
  const Eigen::Map<const Eigen::VectorXd> wv(w.data(), Eigen::Index(w.size()));
  for(std::size_t i = 0; i < n; ++i)
    for(std::size_t j = i; j < n; ++j) G(i, j) = G(j, i) = (wv.array() * x[i].array() * x[j].array()).sum();
  return G;
}

/// Integer symplectic reduction: unimodular `S` with `Sᵀ W S = J = [[0, I], [−I, 0]]` for an integer
/// antisymmetric unimodular `W` (symplectic Gram–Schmidt with Euclid steps; every step is an
/// integer unimodular column operation).
inline Eigen::MatrixXi symplectic_basis(const Eigen::MatrixXi& W)
{
  const int n = int(W.rows());
  if(n % 2 != 0) throw Numerical_failure("intersection form of odd size");
  auto pair = [&](const Eigen::VectorXi& x, const Eigen::VectorXi& y) { return long((x.transpose() * W * y)(0, 0)); };
  std::vector<Eigen::VectorXi> rest;
  for(int i = 0; i < n; ++i) rest.push_back(Eigen::VectorXi::Unit(n, i));
  std::vector<Eigen::VectorXi> es, fs;
  while(!rest.empty())
  {
    Eigen::VectorXi e = rest.front();
    rest.erase(rest.begin());
    // Euclid on the pairings with e until one vector pairs to ±1 and the others to 0
    for(;;)
    {
      int best = -1, nz = 0;
      for(std::size_t k = 0; k < rest.size(); ++k)
      {
        const long p = pair(e, rest[k]);
        if(p == 0) continue;
        ++nz;
        if(best < 0 || std::abs(p) < std::abs(pair(e, rest[best]))) best = int(k);
      }
      if(best < 0) throw Numerical_failure("intersection form is degenerate (not unimodular)");
      const long pb = pair(e, rest[best]);
      if(nz == 1 && std::abs(pb) == 1) break;
      for(std::size_t k = 0; k < rest.size(); ++k)
      {
        if(int(k) == best) continue;
        const long q = pair(e, rest[k]) / pb;
        if(q != 0) rest[k] -= int(q) * rest[best];
      }
      if(std::abs(pb) != 1)
      {
        bool changed = false;
        for(std::size_t k = 0; k < rest.size(); ++k)
          if(int(k) != best && pair(e, rest[k]) != 0) changed = true;
        if(!changed) throw Numerical_failure("intersection form is not unimodular");
      }
    }
    int fi = -1;
    for(std::size_t k = 0; k < rest.size(); ++k)
      if(pair(e, rest[k]) != 0) fi = int(k);
    Eigen::VectorXi f = rest[fi];
    rest.erase(rest.begin() + fi);
    if(pair(e, f) < 0) f = -f;
    for(auto& u : rest)
    {
      const long ue = pair(u, e), uf = pair(u, f);
      u = u - int(uf) * e + int(ue) * f;
    }
    es.push_back(e);
    fs.push_back(f);
  }
  const int g = n / 2;
  Eigen::MatrixXi S(n, n);
  for(int j = 0; j < g; ++j) { S.col(j) = es[j]; S.col(g + j) = fs[j]; }
  return S;
}

/// Nelder–Mead on ℝⁿ (deterministic), `f` evaluated at most `budget` times.
template <class F>
double nelder_mead(F&& f, Eigen::VectorXd& x, double step, int budget)
{
  const int n = int(x.size());
  std::vector<Eigen::VectorXd> p(n + 1, x);
  std::vector<double> v(n + 1);
  for(int i = 0; i < n; ++i) p[i + 1][i] += step;
  int evals = 0;
  for(int i = 0; i <= n; ++i) { v[i] = f(p[i]); ++evals; }
  while(evals < budget)
  {
    std::vector<int> o(n + 1);
    std::iota(o.begin(), o.end(), 0);
    std::sort(o.begin(), o.end(), [&](int a, int b) { return v[a] < v[b]; });
    const int best = o[0], worst = o[n], second = o[n - 1];
    if(std::abs(v[worst] - v[best]) <= 1e-10 * (1 + std::abs(v[best]))) break;
    Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
    for(int i = 0; i <= n; ++i) if(i != worst) c += p[i];
    c /= n;
    const Eigen::VectorXd xr = c + (c - p[worst]);
    const double fr = f(xr); ++evals;
    if(fr < v[best])
    {
      const Eigen::VectorXd xe = c + 2 * (c - p[worst]);
      const double fe = f(xe); ++evals;
      if(fe < fr) { p[worst] = xe; v[worst] = fe; } else { p[worst] = xr; v[worst] = fr; }
    }
    else if(fr < v[second]) { p[worst] = xr; v[worst] = fr; }
    else
    {
      const Eigen::VectorXd xc = c + 0.5 * (p[worst] - c);
      const double fc = f(xc); ++evals;
      if(fc < v[worst]) { p[worst] = xc; v[worst] = fc; }
      else
        for(int i = 0; i <= n; ++i)
          if(i != best) { p[i] = p[best] + 0.5 * (p[i] - p[best]); v[i] = f(p[i]); ++evals; }
    }
  }
  int b = int(std::min_element(v.begin(), v.end()) - v.begin());
  x = p[b];
  return v[b];
}

/// Distortion energy on precomputed face data: `E = Σ A_f (log λ_f − μ)² / Σ A_f` over the
/// faces whose image is positively oriented and none of whose edge neighbours is flipped (so the
/// zero clusters and flip pairs are excluded). Scale invariant. During the search it is
/// evaluated on a deterministic stride sample of the faces.
struct Distortion_energy
{
  const Indexed_mesh* m = nullptr;
  std::vector<double> area;
  int n = 0;                                  // number of basis forms
  std::vector<std::complex<double>> z1, z2;   // per face × n: φ_k(h01), φ_k(h02)
  std::vector<int> sample;                    // faces evaluated (all, or a deterministic stride sample)
  mutable std::vector<double> logl;
  mutable std::vector<signed char> state;     // -1 unknown, 0 positive, 1 flipped/degenerate
  mutable int last_excluded = 0;
  bool check_neighbours = true;               // off during the search (cost), on for the reported energy

  void use_sample(std::size_t max_faces)
  {
    sample.clear();
    const std::size_t nf = std::size_t(m->nf);
    const std::size_t stride = max_faces == 0 || nf <= max_faces ? 1 : (nf + max_faces - 1) / max_faces;
    for(std::size_t f = 0; f < nf; f += stride) sample.push_back(int(f));
  }

  double image_area(const Eigen::VectorXd& c, int f) const
  {
    std::complex<double> a(0, 0), b(0, 0);
    const std::complex<double>* p1 = &z1[std::size_t(f) * n];
    const std::complex<double>* p2 = &z2[std::size_t(f) * n];
    for(int k = 0; k < n; ++k) { a += c[k] * p1[k]; b += c[k] * p2[k]; }
    return 0.5 * (std::conj(a) * b).imag();
  }

  double operator()(const Eigen::VectorXd& c) const
  {
    const double cn2 = c.squaredNorm();
    if(!(cn2 > 0)) return std::numeric_limits<double>::max();
    if(check_neighbours) state.assign(m->nf, -1);
    else state.resize(m->nf);
    auto flipped = [&](int f) {
      if(state[f] < 0) state[f] = image_area(c, f) > 0 ? 0 : 1;
      return state[f] == 1;
    };
    double sw = 0, s1 = 0, s2 = 0;
    last_excluded = 0;
    for(int f : sample)
    {
      const double img = image_area(c, f);
      state[f] = img > 0 ? 0 : 1;
      bool ex = !(img > 0);
      for(int k = 0; k < 3 && !ex && check_neighbours; ++k)
      {
        const int o = m->face(m->face_he[f][k] ^ 1);
        if(o >= 0 && flipped(o)) ex = true;
      }
      if(ex) { ++last_excluded; continue; }
      const double l = std::log(img / (cn2 * area[f]));
      sw += area[f]; s1 += area[f] * l; s2 += area[f] * l * l;
    }
    if(!(sw > 0)) return std::numeric_limits<double>::max();
    const double mu = s1 / sw;
    return std::max(0., s2 / sw - mu * mu);
  }
};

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
/// \tparam SolverTraits a model of `SparseLinearAlgebraTraits_d`; `Default`: Eigen SimplicialLDLT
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
    if(options.validate_input)
    {
      Mesh_validation_options vo;
      vo.check_self_intersections = false; // a warning only, and it would dominate the run time
      require_valid_mesh(tm, vo, np);
    }
    timings_.validation = seconds_since(t_start);
    auto t = std::chrono::steady_clock::now();
    index_ = std::make_shared<Index>(tm, Manifold_splines::internal::vertex_point_map_of(tm, np));
    timings_.indexing = seconds_since(t);
    t = std::chrono::steady_clock::now();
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
    if(options.validate_input)
    {
      Mesh_validation_options vo;
      vo.check_self_intersections = false;
      require_valid_mesh(tm, vo, np);
    }
    timings_.validation = seconds_since(t_start);
    auto t = std::chrono::steady_clock::now();
    index_ = std::make_shared<Index>(tm, Manifold_splines::internal::vertex_point_map_of(tm, np));
    timings_.indexing = seconds_since(t);
    t = std::chrono::steady_clock::now();
    const auto& m = index_->mesh;
    Homology_basis<TriangleMesh, VertexPointMap> hb(index_, Homology_options{Generator_tree::BREADTH_FIRST});
    timings_.homology = seconds_since(t);
    if(hb.number_of_components() != 1)
      throw No_holomorphic_one_form("two-pole route: the mesh has " + std::to_string(hb.number_of_components()) +
                                    " components; process them one by one", hb.genus(), hb.number_of_boundary_loops());
    const long g = hb.genus();
    const std::size_t b = hb.number_of_boundary_loops();
    const bool annulus_input = (g == 0 && b == 2);
    if(!(g == 0 && (b == 0 || b == 2)))
      throw No_holomorphic_one_form("two-pole route: for closed genus-0 surfaces and annuli only (genus " +
                                    std::to_string(g) + ", " + std::to_string(b) + " boundary loops)", g, b);
    // ---- holes: hole[v] = 1 or 2 for the vertices of the removed disks (or of the boundary loops)
    side_.assign(m.nv, 0);
    mask_.assign(m.nf, 1);
    if(annulus_input)
    {
      for(int i = 0; i < 2; ++i)
        for(int h : hb.tree_cotree().boundary_loops[i]) side_[m.target(h)] = char(i + 1);
    }
    else
    {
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
    // they join the hole (ears) until there are none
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
    // ---- the remaining complex must be an annulus: χ = 0
    {
      std::vector<char> vk(m.nv, 0);
      long V = 0, E = 0, F = 0;
      for(int f = 0; f < m.nf; ++f)
        if(mask_[f]) { ++F; for(int k = 0; k < 3; ++k) vk[m.face_vertex(f, k)] = 1; }
      for(int v = 0; v < m.nv; ++v) V += vk[v];
      for(int e = 0; e < m.ne; ++e) E += (kept(m.face(2 * e)) || kept(m.face(2 * e + 1)));
      if(V - E + F != 0)
        throw Invalid_input("two-pole route: removing the holes does not leave an annulus (Euler characteristic " +
                            std::to_string(V - E + F) + "); the holes are not disks, use fewer hole_rings");
    }
    dec_ = std::make_unique<Discrete_exterior_calculus<TriangleMesh>>(index_);
    geometry_.compute(m, mask_);
    const auto& w = geometry_.cotan_weight;
    // ---- Dirichlet problem u = 0 / 1 on the holes
    t = std::chrono::steady_clock::now();
    std::vector<char> fixed(m.nv, 0);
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
    // ---- γ: harmonic Neumann form of the annulus dual to a hole-to-hole dual path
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
    // ---- conjugate: ⋆du ≈ s γ, L² projection of the rotated face vectors
    t = std::chrono::steady_clock::now();
    double num = 0, den = 0;
    for(int f = 0; f < m.nf; ++f)
    {
      if(!mask_[f]) continue;
      const auto gu = dec_->face_vector(du, f), gg = dec_->face_vector(ga, f);
      const auto ju = Manifold_splines::internal::Mesh_geometry::cross(geometry_.normal[f], gu);
      num += geometry_.face_area[f] * Manifold_splines::internal::Mesh_geometry::dot(ju, gg);
      den += geometry_.face_area[f] * Manifold_splines::internal::Mesh_geometry::dot(gg, gg);
    }
    if(!(den > 0)) throw Numerical_failure("two-pole route: the harmonic Neumann form vanishes");
    s_ = num / den;
    omega_.resize(m.ne);
    omega_.real() = du;
    omega_.imag() = s_ * ga;
    timings_.conjugate = seconds_since(t);
    // ---- residuals
    Complex_form cf(index_, omega_);
    const Eigen::VectorXcd d1 = cf.d1();
    for(int f = 0; f < m.nf; ++f) if(mask_[f]) closedness_ = std::max(closedness_, std::abs(d1[f]));
    const Eigen::VectorXd cu = Manifold_splines::internal::codifferential(m, w, du), cg = Manifold_splines::internal::codifferential(m, w, ga);
    for(int v = 0; v < m.nv; ++v)
    {
      if(!fixed[v]) coclosedness_ = std::max(coclosedness_, std::abs(cu[v]));
      if(is_kept_vertex(m, v)) neumann_coclosedness_ = std::max(neumann_coclosedness_, std::abs(cg[v]));
    }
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

#endif // CGAL_MANIFOLD_SPLINES_HOLOMORPHIC_ONE_FORM_H
