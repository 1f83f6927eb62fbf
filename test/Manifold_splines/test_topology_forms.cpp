// Tests of Homology_basis, Discrete_one_form, Harmonic_one_form_basis, Holomorphic_one_form,
// Two_pole_one_form and One_form_zeros: the invariants of ALGORITHMS.md §11 (sections 1 and 2).
#include "test_support.h"

#include <CGAL/Manifold_splines/Holomorphic_one_form.h>
#include <CGAL/Manifold_splines/Double_cover_one_form.h>
#include <CGAL/Manifold_splines/One_form_refinement.h>
#include <CGAL/Manifold_splines/Two_pole_one_form.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/generators.h>
#include <CGAL/boost/graph/helpers.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <complex>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

// Compile-only: the main classes, and their constructors, with an exact-constructions kernel (the
// coordinates are read through CGAL::to_double; nothing here is run).
using Epeck_mesh = CGAL::Surface_mesh<CGAL::Exact_predicates_exact_constructions_kernel::Point_3>;
using Epeck_no_np = CGAL::parameters::Default_named_parameters;
template class CGAL::Homology_basis<Epeck_mesh>;
template class CGAL::Discrete_one_form<Epeck_mesh, double>;
template class CGAL::Discrete_one_form<Epeck_mesh, std::complex<double>>;
template class CGAL::Discrete_exterior_calculus<Epeck_mesh>;
template class CGAL::Harmonic_one_form_basis<Epeck_mesh>;
template class CGAL::One_form_zeros<Epeck_mesh>;
template class CGAL::Holomorphic_one_form<Epeck_mesh>;
template class CGAL::Two_pole_one_form<Epeck_mesh>;
template class CGAL::Double_cover_one_form<Epeck_mesh>;
template CGAL::Homology_basis<Epeck_mesh>::Homology_basis(const Epeck_mesh&, const CGAL::Manifold_splines::Homology_options&,
                                                          const Epeck_no_np&);
template CGAL::Harmonic_one_form_basis<Epeck_mesh>::Harmonic_one_form_basis(
  const CGAL::Homology_basis<Epeck_mesh>&, const CGAL::Discrete_exterior_calculus<Epeck_mesh>&,
  CGAL::Manifold_splines::Laplacian_weights, CGAL::Harmonic_one_form_basis<Epeck_mesh>::Solver, double);
template CGAL::Holomorphic_one_form<Epeck_mesh>::Holomorphic_one_form(
  const Epeck_mesh&, const CGAL::Manifold_splines::Holomorphic_one_form_options&, const Epeck_no_np&);
template CGAL::Two_pole_one_form<Epeck_mesh>::Two_pole_one_form(const Epeck_mesh&, const CGAL::Manifold_splines::Two_pole_options&,
                                                                const Epeck_no_np&);
template CGAL::Double_cover_one_form<Epeck_mesh>::Double_cover_one_form(
  const Epeck_mesh&, const CGAL::Manifold_splines::Holomorphic_one_form_options&, const Epeck_no_np&);

namespace {

using EPICK = CGAL::Exact_predicates_inexact_constructions_kernel;
using SC = CGAL::Simple_cartesian<double>;
using Mesh = CGAL::Surface_mesh<EPICK::Point_3>;
using Mesh_sc = CGAL::Surface_mesh<SC::Point_3>;
using Poly = CGAL::Polyhedron_3<EPICK>;
namespace MS = CGAL::Manifold_splines;

struct Soup
{
  std::vector<std::array<double, 3>> p;
  std::vector<std::array<int, 3>> f;
};

template <class TM>
TM to_mesh(const Soup& s)
{
  using Point = typename boost::property_traits<typename boost::property_map<TM, CGAL::vertex_point_t>::type>::value_type;
  TM tm;
  std::vector<typename boost::graph_traits<TM>::vertex_descriptor> vs;
  for(const auto& q : s.p) { auto v = add_vertex(tm); put(get(CGAL::vertex_point, tm), v, Point(q[0], q[1], q[2])); vs.push_back(v); }
  for(const auto& t : s.f)
  {
    auto fd = CGAL::Euler::add_face(std::vector<typename boost::graph_traits<TM>::vertex_descriptor>{vs[t[0]], vs[t[1]], vs[t[2]]}, tm);
    EXPECT_TRUE(fd != boost::graph_traits<TM>::null_face());
  }
  return tm;
}

Soup torus(int nu, int nv, double R = 2, double r = 1)
{
  Soup s;
  auto idx = [&](int i, int j) { return ((i % nu + nu) % nu) * nv + ((j % nv + nv) % nv); };
  for(int i = 0; i < nu; ++i)
    for(int j = 0; j < nv; ++j)
    {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      s.p.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
    }
  for(int i = 0; i < nu; ++i)
    for(int j = 0; j < nv; ++j)
    {
      const int a = idx(i, j), b = idx(i + 1, j), c = idx(i + 1, j + 1), d = idx(i, j + 1);
      s.f.push_back({a, b, c});
      s.f.push_back({a, c, d});
    }
  return s;
}

// Two tori joined by a tube through one quad of each outer equator (genus 2).
Soup genus2(int nu, int nv, int segments = 3)
{
  const Soup A = torus(nu, nv);
  Soup s;
  const int n = int(A.p.size());
  const double T = 7.0; // B = rotation of A by π about z, translated by T along x
  s.p = A.p;
  for(const auto& q : A.p) s.p.push_back({T - q[0], -q[1], q[2]});
  auto ia = [&](int i, int j) { return ((i % nu + nu) % nu) * nv + ((j % nv + nv) % nv); };
  // remove the quad (0,0)-(1,1) of A and the quad (nu-1,0)-(0,1) of B (faces 0,1 and 2*((nu-1)*nv)+0,1)
  const int qa = 0, qb = (nu - 1) * nv;
  for(std::size_t k = 0; k < A.f.size(); ++k)
    if(int(k / 2) != qa) s.f.push_back(A.f[k]);
  for(std::size_t k = 0; k < A.f.size(); ++k)
    if(int(k / 2) != qb) s.f.push_back({A.f[k][0] + n, A.f[k][1] + n, A.f[k][2] + n});
  const int la[4] = {ia(0, 0), ia(1, 0), ia(1, 1), ia(0, 1)};
  const int lb[4] = {ia(0, 0) + n, ia(nu - 1, 0) + n, ia(nu - 1, 1) + n, ia(0, 1) + n};
  std::vector<std::array<int, 4>> rings;
  rings.push_back({la[0], la[1], la[2], la[3]});
  for(int sgm = 1; sgm < segments; ++sgm)
  {
    std::array<int, 4> r;
    const double t = double(sgm) / segments;
    for(int k = 0; k < 4; ++k)
    {
      const auto& a = s.p[la[k]];
      const auto& b = s.p[lb[k]];
      r[k] = int(s.p.size());
      s.p.push_back({(1 - t) * a[0] + t * b[0], (1 - t) * a[1] + t * b[1], (1 - t) * a[2] + t * b[2]});
    }
    rings.push_back(r);
  }
  rings.push_back({lb[0], lb[1], lb[2], lb[3]});
  for(std::size_t sgm = 0; sgm + 1 < rings.size(); ++sgm)
    for(int k = 0; k < 4; ++k)
    {
      const int p0 = rings[sgm][k], p1 = rings[sgm][(k + 1) % 4], p2 = rings[sgm + 1][(k + 1) % 4], p3 = rings[sgm + 1][k];
      s.f.push_back({p0, p1, p2});
      s.f.push_back({p0, p2, p3});
    }
  return s;
}

Soup disk(int n)
{
  Soup s;
  for(int i = 0; i <= n; ++i)
    for(int j = 0; j <= n; ++j) s.p.push_back({double(i) / n, double(j) / n, 0.});
  for(int i = 0; i < n; ++i)
    for(int j = 0; j < n; ++j)
    {
      const int a = i * (n + 1) + j, b = (i + 1) * (n + 1) + j, c = b + 1, d = a + 1;
      s.f.push_back({a, b, c});
      s.f.push_back({a, c, d});
    }
  return s;
}

Soup annulus(int nt, int nr, double r0 = 1, double r1 = 2)
{
  Soup s;
  for(int i = 0; i < nt; ++i)
    for(int j = 0; j <= nr; ++j)
    {
      const double r = r0 * std::pow(r1 / r0, double(j) / nr), t = 2 * M_PI * i / nt;
      s.p.push_back({r * std::cos(t), r * std::sin(t), 0.});
    }
  for(int i = 0; i < nt; ++i)
    for(int j = 0; j < nr; ++j)
    {
      const int a = i * (nr + 1) + j, b = ((i + 1) % nt) * (nr + 1) + j, c = b + 1, d = a + 1;
      s.f.push_back({a, d, c});
      s.f.push_back({a, c, b});
    }
  return s;
}

Soup sphere(int nu, int nv)
{
  Soup s;
  s.p.push_back({0, 0, 1});
  for(int j = 1; j < nv; ++j)
    for(int i = 0; i < nu; ++i)
    {
      const double th = M_PI * j / nv, ph = 2 * M_PI * i / nu;
      s.p.push_back({std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)});
    }
  s.p.push_back({0, 0, -1});
  const int south = int(s.p.size()) - 1;
  auto id = [&](int j, int i) { return 1 + (j - 1) * nu + ((i % nu) + nu) % nu; };
  for(int i = 0; i < nu; ++i) s.f.push_back({0, id(1, i), id(1, i + 1)});
  for(int j = 1; j < nv - 1; ++j)
    for(int i = 0; i < nu; ++i)
    {
      s.f.push_back({id(j, i), id(j + 1, i), id(j + 1, i + 1)});
      s.f.push_back({id(j, i), id(j + 1, i + 1), id(j, i + 1)});
    }
  for(int i = 0; i < nu; ++i) s.f.push_back({south, id(nv - 1, i + 1), id(nv - 1, i)});
  return s;
}

// Reduce a torus modulus to the standard fundamental domain of SL(2,Z) (Im > 0).
std::complex<double> reduce_modulus(std::complex<double> t)
{
  if(t.imag() < 0) t = std::conj(t);
  for(int it = 0; it < 100; ++it)
  {
    t -= std::floor(t.real() + 0.5);
    if(std::abs(t) < 1 - 1e-12) t = -1. / t;
    else break;
  }
  return t;
}

template <class HF>
void expect_section1_invariants(const HF& hf, bool closed = true)
{
  const auto& hb = hf.harmonic_basis();
  const std::size_t n = hb.size();
  const auto& hom = hf.homology();
  // tree–cotree counts
  const auto& c = hom.component(0);
  EXPECT_EQ(hom.primal_tree_size(), c.vertices - 1);
  EXPECT_EQ(hom.dual_tree_size(), closed ? c.faces - 1 : c.faces);
  EXPECT_EQ(n, std::size_t(2 * hf.genus()));
  // cocycles exactly closed
  for(std::size_t i = 0; i < n; ++i) EXPECT_EQ(hb.cocycle(i).closedness_residual(), 0.);
  // W integer antisymmetric det 1, unchanged by the projection
  const Eigen::MatrixXd& W0 = hf.cocycle_wedge_matrix();
  EXPECT_EQ((W0 - W0.array().round().matrix()).cwiseAbs().maxCoeff(), 0.);
  EXPECT_EQ((W0 + W0.transpose()).cwiseAbs().maxCoeff(), 0.);
  EXPECT_NEAR(W0.determinant(), 1., 1e-9);
  EXPECT_LT((hf.wedge_matrix() - W0).cwiseAbs().maxCoeff(), 1e-12);
  // harmonic
  EXPECT_LT(hb.coclosedness_residual(), 1e-10);
  EXPECT_LT(hb.closedness_residual(), 1e-12);
  EXPECT_LT(hb.period_residual(), 1e-12);
  // conjugates closed (combinations of closed forms)
  EXPECT_LT(hf.conjugate_closedness_residual(), 1e-12);
  // period matrix symmetric, Im τ PD
  const Eigen::MatrixXcd& tau = hf.period_matrix();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (tau.imag() + tau.imag().transpose()));
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.);
}

template <class Z>
void expect_section2_invariants(const Z& z, long g, long chi)
{
  // winding identity Σ(w_v − 1) + F₋ = 2g − 2 (no degenerate image face)
  EXPECT_EQ(z.number_of_degenerate_faces(), 0);
  EXPECT_EQ(z.winding_excess() + z.number_of_flipped_faces(), 2 * g - 2);
  // GGT: Σ_v ind + Σ_f ind = χ for four θ; faces of a closed form carry 2 sign changes
  for(int t = 0; t < 4; ++t)
  {
    EXPECT_EQ(z.twice_vertex_index_sum(t) + z.twice_face_index_sum(t), 2 * chi);
  }
  // clusters: multiplicity ≥ 1 each, total 2g − 2, nothing singular outside
  EXPECT_EQ(z.flipped_faces_outside_zeros(), 0);
  EXPECT_LE(long(z.number_of_clusters()), std::max(0L, 2 * g - 2));
  for(const auto& c : z.clusters()) EXPECT_GE(c.multiplicity, 1);
  EXPECT_EQ(z.multiplicity_total(), 2 * g - 2);
  EXPECT_NO_THROW(z.check());
}

// ------------------------------------------------------------------------------------------- torus

TEST(GeneratedTorus, Homology_counts_both_trees)
{
  const Mesh tm = to_mesh<Mesh>(torus(40, 20));
  for(auto mode : {MS::Generator_tree::BREADTH_FIRST, MS::Generator_tree::SHORTEST_PATH})
  {
    CGAL::Homology_basis<Mesh> hb(tm, MS::Homology_options{mode});
    ASSERT_EQ(hb.number_of_components(), 1u);
    EXPECT_EQ(hb.component(0).euler_characteristic, 0);
    EXPECT_EQ(hb.component(0).genus, 1);
    EXPECT_EQ(hb.number_of_boundary_loops(), 0u);
    EXPECT_EQ(hb.number_of_generators(), 2u);
    EXPECT_EQ(hb.primal_tree_size(), num_vertices(tm) - 1);
    EXPECT_EQ(hb.dual_tree_size(), num_faces(tm) - 1);
    for(std::size_t i = 0; i < 2; ++i)
    {
      const auto loop = hb.primal_loop(i);
      for(std::size_t k = 0; k < loop.size(); ++k)
        EXPECT_EQ(target(loop[k], tm), source(loop[(k + 1) % loop.size()], tm)); // closed cycle
      for(auto h : hb.dual_loop(i)) EXPECT_FALSE(CGAL::is_border(h, tm));
    }
  }
}

TEST(GeneratedTorus, Forms_modulus_and_no_zeros)
{
  const Mesh tm = to_mesh<Mesh>(torus(40, 20));
  CGAL::Holomorphic_one_form<Mesh> hf(tm);
  expect_section1_invariants(hf);
  ASSERT_EQ(hf.genus(), 1);
  const std::complex<double> t = reduce_modulus(hf.period_matrix()(0, 0));
  std::printf("torus 40x20: tau = %.6f %+.6fi, reduced %.6f %+.6fi, |L^2+I| = %.4g\n", hf.period_matrix()(0, 0).real(),
              hf.period_matrix()(0, 0).imag(), t.real(), t.imag(), hf.conjugation_defect());
  EXPECT_NEAR(t.real(), 0., 0.01 * std::sqrt(3.));
  EXPECT_NEAR(t.imag(), std::sqrt(3.), 0.01 * std::sqrt(3.));
  const auto& z = hf.zeros();
  EXPECT_EQ(z.number_of_flipped_faces(), 0);
  EXPECT_EQ(z.number_of_clusters(), 0u);
  for(auto v : vertices(tm)) EXPECT_EQ(z.winding(v), 1);
  for(int th = 0; th < 4; ++th) EXPECT_EQ(z.number_of_saddles(th) + z.number_of_extrema(th), 0);
  expect_section2_invariants(z, 1, 0);
  // Discrete_one_form access: halfedge sign and integration
  const auto w = hf.form();
  for(auto h : halfedges(tm)) EXPECT_EQ(w(h), -w(opposite(h, tm)));
  for(std::size_t i = 0; i < 2; ++i)
  {
    const auto p = hf.harmonic_basis().harmonic(0).integrate(hf.homology().primal_loop(i));
    EXPECT_NEAR(p, i == 0 ? 1. : 0., 1e-12);
  }
  // face vectors reproduce the edge values
  const auto& dec = hf.calculus();
  const auto& g0 = hf.harmonic_basis().harmonic(0);
  for(auto f : faces(tm))
  {
    const auto gv = dec.face_vector(g0, f);
    auto h = halfedge(f, tm);
    const auto& p0 = tm.point(source(h, tm));
    const auto& p1 = tm.point(target(h, tm));
    const double d = gv[0] * (p1.x() - p0.x()) + gv[1] * (p1.y() - p0.y()) + gv[2] * (p1.z() - p0.z());
    EXPECT_NEAR(d, g0(h), 1e-12);
  }
}

TEST(GeneratedTorus, Conjugation_defect_decreases_under_refinement)
{
  double prev = 1e9;
  for(int k : {1, 2, 4})
  {
    const Mesh tm = to_mesh<Mesh>(torus(20 * k, 10 * k));
    CGAL::Holomorphic_one_form<Mesh> hf(tm);
    const double d = hf.conjugation_defect();
    std::printf("torus %dx%d: |L^2+I|_max = %.5g\n", 20 * k, 10 * k, d);
    EXPECT_LT(d, prev);
    if(k > 1) {
      EXPECT_LT(d, 0.5 * prev); // roughly ×4 per halving on a smooth surface
    }
    prev = d;
  }
}

// ------------------------------------------------------------------------------------------ genus 2

TEST(GeneratedGenus2, Section1_and_zeros)
{
  const Mesh tm = to_mesh<Mesh>(genus2(40, 20));
  CGAL::Holomorphic_one_form<Mesh> hf(tm);
  ASSERT_EQ(hf.genus(), 2);
  expect_section1_invariants(hf);
  const Eigen::MatrixXcd& tau = hf.period_matrix();
  const double asym = (tau - tau.transpose()).cwiseAbs().maxCoeff() / tau.cwiseAbs().maxCoeff();
  std::printf("genus 2: |L^2+I| = %.4g, tau asym = %.3g, zeros %zu, flips %d\n", hf.conjugation_defect(), asym,
              hf.zeros().number_of_clusters(), hf.zeros().number_of_flipped_faces());
  EXPECT_LT(asym, 0.05);
  // Sᵀ W S = J
  const Eigen::MatrixXi S = hf.symplectic_change_of_basis();
  const Eigen::MatrixXi W = hf.cocycle_wedge_matrix().array().round().cast<int>().matrix();
  const Eigen::MatrixXi J = S.transpose() * W * S;
  EXPECT_EQ(std::abs(std::llround(S.cast<double>().determinant())), 1);
  for(int i = 0; i < 4; ++i)
    for(int j = 0; j < 4; ++j)
      EXPECT_EQ(std::abs(J(i, j)), (std::abs(i - j) == 2) ? 1 : 0);
  // a-normalised forms
  for(long m = 0; m < 2; ++m)
    for(long j = 0; j < 2; ++j)
    {
      std::complex<double> p(0, 0);
      for(long k = 0; k < 4; ++k) p += hf.canonical_periods()(j, k) * hf.normalized_coefficients()(k, m);
      EXPECT_NEAR(std::abs(p - std::complex<double>(j == m ? 1. : 0., 0.)), 0., 1e-10);
    }
  expect_section2_invariants(hf.zeros(), 2, -2);
  // gauge: the first a-period is real and positive
  std::complex<double> pa(0, 0);
  for(long k = 0; k < 4; ++k) pa += hf.canonical_periods()(0, k) * hf.coefficients()[k];
  pa *= hf.gauge();
  EXPECT_NEAR(pa.imag(), 0., 1e-10 * std::abs(pa));
  EXPECT_GT(pa.real(), 0.);
}

// Scale-free numerics: the genus-2 surface at 1e-100, 1 and 1e100, moved away from the origin,
// gives the same periods and zeros up to the factor (positions scaled and moved; the form, in the
// input's units, scaled). Before the indexed mesh was normalized into the unit box, 1e100 overflowed
// the squared areas (the factorization failed) and 1e-100 underflowed them ("face 0 has zero area").
TEST(GeneratedGenus2, Scale_free_forms_and_zeros)
{
  const Soup base = genus2(40, 20);
  auto at = [&](double s) {
    Soup q = base;
    for(auto& p : q.p)
    {
      p[0] += 5;
      for(double& x : p) x *= s;
    }
    return to_mesh<Mesh>(q);
  };
  const Mesh m1 = at(1);
  const CGAL::Holomorphic_one_form<Mesh> ref(m1);
  const Eigen::VectorXcd w1 = ref.omega_values() * ref.shared_index()->mesh.normalization.scale;
  const auto& z1 = ref.zeros().clusters();
  for(double s : {1e-100, 1e100})
  {
    const Mesh ms = at(s);
    const CGAL::Holomorphic_one_form<Mesh> hf(ms);
    ASSERT_EQ(hf.genus(), 2);
    EXPECT_LT((hf.period_matrix() - ref.period_matrix()).cwiseAbs().maxCoeff(), 1e-9 * ref.period_matrix().cwiseAbs().maxCoeff());
    const auto& z = hf.zeros().clusters();
    ASSERT_EQ(z.size(), z1.size()) << s;
    for(std::size_t i = 0; i < z.size(); ++i)
    {
      EXPECT_EQ(z[i].multiplicity, z1[i].multiplicity);
      for(int k = 0; k < 3; ++k) EXPECT_NEAR(z[i].position[k] / s, z1[i].position[k], 1e-9) << s;
    }
    // the form in the input's units: the values on the unit box times its scale
    const Eigen::VectorXcd w = hf.omega_values() * (hf.shared_index()->mesh.normalization.scale / s);
    EXPECT_LT((w - w1).cwiseAbs().maxCoeff(), 1e-8 * w1.cwiseAbs().maxCoeff()) << s;
    std::printf("scale %g: %zu zero clusters, |tau - tau(1)| = %.2e\n", s, z.size(),
                (hf.period_matrix() - ref.period_matrix()).cwiseAbs().maxCoeff());
  }
  // a coordinate beyond the limit is refused before any computation, with the limit in the message
  Mesh far = at(1);
  far.point(*vertices(far).begin()) = EPICK::Point_3(1e155, 0, 0);
  for(bool validate : {true, false})
  {
    MS::Holomorphic_one_form_options o;
    o.validate_input = validate;
    try
    {
      CGAL::Holomorphic_one_form<Mesh> hf(far, o);
      ADD_FAILURE() << "a coordinate of 1e155 was accepted";
    }
    catch(const MS::Invalid_input& e)
    {
      EXPECT_NE(std::string(e.what()).find("limit 1e+150"), std::string::npos) << e.what();
    }
  }
}

TEST(GeneratedGenus2, Intrinsic_delaunay_weights)
{
  Soup s = genus2(24, 12);
  // shear the vertex positions a little so that some cotan weights become negative
  for(auto& p : s.p) p[0] += 0.6 * p[1] * std::sin(3 * p[2]);
  const Mesh tm = to_mesh<Mesh>(s);
  MS::Holomorphic_one_form_options o;
  o.weights = MS::Laplacian_weights::INTRINSIC_DELAUNAY;
  o.throw_on_failed_zero_check = false;
  CGAL::Holomorphic_one_form<Mesh> hi(tm, o);
  EXPECT_EQ(hi.harmonic_basis().number_of_negative_weights(), 0u);
  expect_section1_invariants(hi); // closed exactly on the mesh's edges, co-closed for the intrinsic star
  o.weights = MS::Laplacian_weights::COTAN;
  o.intrinsic_delaunay_repair = false;
  CGAL::Holomorphic_one_form<Mesh> hc(tm, o);
  std::printf("sheared genus 2: negative cotan weights %zu, intrinsic flips %zu, |L^2+I| cotan %.4g idt %.4g\n",
              hc.harmonic_basis().number_of_negative_weights(), hi.harmonic_basis().number_of_intrinsic_flips(),
              hc.conjugation_defect(), hi.conjugation_defect());
  EXPECT_GT(hi.harmonic_basis().number_of_intrinsic_flips(), 0u);
  EXPECT_EQ(hi.zeros().winding_excess() + hi.zeros().number_of_flipped_faces(), 2);
}

TEST(GeneratedGenus2, Deterministic_and_user_coefficients)
{
  const Mesh tm = to_mesh<Mesh>(genus2(24, 12));
  CGAL::Holomorphic_one_form<Mesh> a(tm), b(tm);
  EXPECT_EQ((a.omega_values() - b.omega_values()).cwiseAbs().maxCoeff(), 0.);
  MS::Holomorphic_one_form_options o;
  o.selection = MS::Form_selection::USER_COEFFICIENTS;
  o.coefficients = {1., 0., 0., 0.};
  o.throw_on_failed_zero_check = false;
  CGAL::Holomorphic_one_form<Mesh> u(tm, o);
  EXPECT_EQ(u.coefficients()[0], 1.);
  // identity and GGT hold for any holomorphic form, spurious clusters or not
  const auto& z = u.zeros();
  EXPECT_EQ(z.winding_excess() + z.number_of_flipped_faces(), 2);
  EXPECT_EQ(z.multiplicity_total(), 2);
  o.coefficients = {1., 0.};
  EXPECT_THROW(CGAL::Holomorphic_one_form<Mesh>(tm, o), MS::Invalid_input);
}

TEST(GeneratedGenus2, Real_part_class_selects_the_same_form)
{
  const Mesh tm = to_mesh<Mesh>(genus2(24, 12));
  CGAL::Holomorphic_one_form<Mesh> a(tm);
  const auto& m = a.shared_index()->mesh;
  std::map<std::pair<std::size_t, std::size_t>, double> re;
  for(int e = 0; e < m.ne; ++e)
  {
    re[{std::size_t(m.source(2 * e)), std::size_t(m.target(2 * e))}] = a.omega_values()[e].real();
    re[{std::size_t(m.target(2 * e)), std::size_t(m.source(2 * e))}] = -a.omega_values()[e].real();
  }
  MS::Holomorphic_one_form_options o;
  o.selection = MS::Form_selection::REAL_PART_CLASS;
  o.real_part_class = [&](std::size_t s, std::size_t t) { return re.at({s, t}); };
  o.throw_on_failed_zero_check = false;
  CGAL::Holomorphic_one_form<Mesh> b(tm, o);
  // the same form up to the gauge (a rotation of the order of the conjugation defect, and the scale)
  const Eigen::VectorXcd& wa = a.omega_values();
  const Eigen::VectorXcd& wb = b.omega_values();
  const std::complex<double> k = wa.dot(wb) / wa.squaredNorm(); // wb ≈ k wa
  const double rel = (wb - k * wa).norm() / wb.norm();
  std::printf("real part class: relative difference %.3g, |k| = %.6f, arg k = %.3g\n", rel, std::abs(k), std::arg(k));
  EXPECT_LT(rel, 0.05);
  EXPECT_EQ(a.zeros().number_of_clusters(), b.zeros().number_of_clusters());
  EXPECT_EQ(b.zeros().multiplicity_total(), 2);
  o.real_part_class = nullptr;
  EXPECT_THROW((CGAL::Holomorphic_one_form<Mesh>{tm, o}), MS::Invalid_input);
}

TEST(GeneratedGenus2, Local_refinement_is_conforming_and_keeps_provenance)
{
  const Soup s = genus2(24, 12);
  MS::internal::Refinable_soup r;
  r.init(s.p, s.f);
  std::vector<char> marked(s.f.size(), 0);
  for(std::size_t f = 0; f < s.f.size(); f += 7) marked[f] = 1;
  const std::size_t reds = r.refine(marked);
  EXPECT_GE(reds, std::size_t(std::count(marked.begin(), marked.end(), char(1))));
  const std::size_t once = r.tris.size();
  r.refine(std::vector<char>(r.tris.size(), 0)); // nothing marked: unchanged
  EXPECT_EQ(r.tris.size(), once);
  std::vector<char> some(r.tris.size(), 0);
  some[3] = some[100] = 1;
  r.refine(some);
  Soup t{r.points, r.tris};
  const Mesh tm = to_mesh<Mesh>(t);
  EXPECT_TRUE(CGAL::is_closed(tm));
  CGAL::Homology_basis<Mesh> hb(tm);
  EXPECT_EQ(hb.genus(), 2);
  // areas: the refined faces of an input face tile it; their corners' barycentric coordinates agree with their points
  auto area = [](const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c) {
    const Eigen::Vector3d u(b[0] - a[0], b[1] - a[1], b[2] - a[2]), v(c[0] - a[0], c[1] - a[1], c[2] - a[2]);
    return 0.5 * u.cross(v).norm();
  };
  std::vector<double> sum(s.f.size(), 0.);
  double worst = 0;
  for(std::size_t f = 0; f < r.tris.size(); ++f)
  {
    const int p = r.parent[f];
    ASSERT_GE(p, 0);
    ASSERT_LT(p, int(s.f.size()));
    sum[p] += area(r.points[r.tris[f][0]], r.points[r.tris[f][1]], r.points[r.tris[f][2]]);
    for(int k = 0; k < 3; ++k)
      for(int d = 0; d < 3; ++d)
      {
        double x = 0;
        for(int i = 0; i < 3; ++i) x += r.bary[f][k][i] * s.p[s.f[p][i]][d];
        worst = std::max(worst, std::abs(x - r.points[r.tris[f][k]][d]));
      }
  }
  EXPECT_LT(worst, 1e-12);
  for(std::size_t f = 0; f < s.f.size(); ++f)
    EXPECT_NEAR(sum[f], area(s.p[s.f[f][0]], s.p[s.f[f][1]], s.p[s.f[f][2]]), 1e-12);
  for(std::size_t v = 0; v < s.p.size(); ++v) EXPECT_EQ(r.points[v], s.p[v]); // input vertices first
}

TEST(GeneratedGenus2, Local_refinement_repair_leaves_valid_input_alone)
{
  const Mesh tm = to_mesh<Mesh>(genus2(40, 20));
  CGAL::Holomorphic_one_form<Mesh> direct(tm);
  ASSERT_TRUE(direct.zeros().is_valid());
  const auto r = CGAL::refine_until_zeros_are_valid(tm);
  EXPECT_EQ(r.report.refinement_rounds(), 0);
  EXPECT_TRUE(r.report.valid());
  EXPECT_EQ(r.mesh->number_of_faces(), num_faces(tm));
  EXPECT_EQ(r.face_origin.size(), num_faces(tm));
  // round 0 is the direct computation on an identically numbered copy
  EXPECT_LT((r.form->omega_values() - direct.omega_values()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(r.form->zeros().number_of_clusters(), direct.zeros().number_of_clusters());
}

TEST(GeneratedGenus2, Mesh_types_and_kernels_agree)
{
  const Soup s = genus2(24, 12);
  const Mesh a = to_mesh<Mesh>(s);
  const Mesh_sc b = to_mesh<Mesh_sc>(s);
  const Poly c = to_mesh<Poly>(s);
  CGAL::Holomorphic_one_form<Mesh> ha(a);
  CGAL::Holomorphic_one_form<Mesh_sc> hb(b);
  CGAL::Holomorphic_one_form<Poly> hc(c);
  ASSERT_EQ(hb.genus(), 2);
  ASSERT_EQ(hc.genus(), 2);
  EXPECT_LT((ha.period_matrix() - hb.period_matrix()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((ha.period_matrix() - hc.period_matrix()).cwiseAbs().maxCoeff(), 1e-9);
  expect_section1_invariants(hc);
  EXPECT_EQ(ha.zeros().number_of_clusters(), hc.zeros().number_of_clusters());
  EXPECT_EQ(ha.zeros().multiplicity_total(), hc.zeros().multiplicity_total());
  // a non-default vertex point map and the BFS trees
  MS::Holomorphic_one_form_options o;
  o.homology.tree = MS::Generator_tree::BREADTH_FIRST;
  CGAL::Holomorphic_one_form<Poly> hd(c, o, CGAL::parameters::vertex_point_map(get(CGAL::vertex_point, c)));
  expect_section1_invariants(hd);
  // other generators change the bases by integer unimodular matrices: det G is invariant
  EXPECT_NEAR(hd.gram_matrix().determinant() / hc.gram_matrix().determinant(), 1., 1e-8);
}

TEST(GeneratedGenus2, Solver_is_a_template_parameter)
{
  using LLT = CGAL::Eigen_solver_traits<Eigen::SimplicialLLT<CGAL::Eigen_sparse_matrix<double>::EigenType>>;
  const Mesh tm = to_mesh<Mesh>(genus2(24, 12));
  CGAL::Holomorphic_one_form<Mesh> a(tm);
  CGAL::Holomorphic_one_form<Mesh, CGAL::Default, CGAL::Default, LLT> b(tm);
  EXPECT_LT((a.period_matrix() - b.period_matrix()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(b.harmonic_basis().coclosedness_residual(), 1e-10);
}

// The default solver picks CHOLMOD's supernodal factorization above a size threshold (when built with
// CHOLMOD); forced on a small mesh it must give the same forms as the simplicial LDLT.
struct Always_supernodal : MS::Size_adaptive_laplacian_solver
{
  Always_supernodal() : MS::Size_adaptive_laplacian_solver(0) {}
};
struct Never_supernodal : MS::Size_adaptive_laplacian_solver
{
  Never_supernodal() : MS::Size_adaptive_laplacian_solver(std::size_t(-1)) {}
};

TEST(GeneratedGenus2, Size_adaptive_solver_backends_agree)
{
  const Mesh tm = to_mesh<Mesh>(genus2(24, 12));
  CGAL::Holomorphic_one_form<Mesh, CGAL::Default, CGAL::Default, Never_supernodal> a(tm);
  CGAL::Holomorphic_one_form<Mesh, CGAL::Default, CGAL::Default, Always_supernodal> b(tm);
  EXPECT_LT((a.period_matrix() - b.period_matrix()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(b.harmonic_basis().coclosedness_residual(), 1e-10);
  Always_supernodal s;
  CGAL::Eigen_sparse_matrix<double> A(2, 2);
  A.set_coef(0, 0, 2, true);
  A.set_coef(1, 1, 3, true);
  double D;
  ASSERT_TRUE(s.factor(A, D));
#ifdef CGAL_MANIFOLD_SPLINES_HAS_CHOLMOD
  EXPECT_STREQ(s.backend(), "cholmod_supernodal");
#else
  EXPECT_STREQ(s.backend(), "simplicial_ldlt");
#endif
}

// --------------------------------------------------------------------------------- boundary, genus 0

TEST(GeneratedDisk, No_form_needed)
{
  const Mesh tm = to_mesh<Mesh>(disk(10));
  CGAL::Homology_basis<Mesh> hb(tm);
  EXPECT_EQ(hb.number_of_generators(), 0u);
  EXPECT_EQ(hb.number_of_boundary_loops(), 1u);
  EXPECT_EQ(hb.dual_tree_size(), num_faces(tm));
  try { CGAL::Holomorphic_one_form<Mesh> hf(tm); FAIL() << "no exception"; }
  catch(const MS::No_holomorphic_one_form& e)
  {
    EXPECT_NE(std::string(e.what()).find("Surface_mesh_parameterization"), std::string::npos);
  }
}

TEST(GeneratedAnnulus, Homology_and_zero_free_form)
{
  const Mesh tm = to_mesh<Mesh>(annulus(64, 16));
  CGAL::Homology_basis<Mesh> hb(tm);
  EXPECT_EQ(hb.number_of_generators(), 1u);
  EXPECT_EQ(hb.number_of_boundary_loops(), 2u);
  EXPECT_EQ(hb.dual_tree_size(), num_faces(tm));
  EXPECT_THROW(CGAL::Holomorphic_one_form<Mesh>{tm}, MS::No_holomorphic_one_form);
  CGAL::Two_pole_one_form<Mesh> tp(tm);
  EXPECT_TRUE(tp.is_zero_free());
  EXPECT_LT(tp.closedness_residual(), 1e-12);
  EXPECT_LT(tp.coclosedness_residual(), 1e-10);
  EXPECT_LT(tp.neumann_coclosedness_residual(), 1e-10);
  // u = log(r)/log 2, ⋆du = dθ / log 2: period 2π / log 2
  std::printf("annulus: period %.6f (exact %.6f)\n", tp.period(), 2 * M_PI / std::log(2.));
  EXPECT_NEAR(std::abs(tp.period()), 2 * M_PI / std::log(2.), 0.01 * 2 * M_PI / std::log(2.));
}

TEST(GeneratedBoundary, Harmonic_basis_with_boundary)
{
  // a torus with one quad removed: genus 1, one boundary loop, 2g + b − 1 = 2 Neumann forms
  Soup s = torus(30, 15);
  s.f.erase(s.f.begin(), s.f.begin() + 2);
  const Mesh tm = to_mesh<Mesh>(s);
  CGAL::Homology_basis<Mesh> hb(tm);
  EXPECT_EQ(hb.component(0).genus, 1);
  EXPECT_EQ(hb.number_of_generators(), 2u);
  CGAL::Discrete_exterior_calculus<Mesh> dec(hb.shared_index());
  CGAL::Harmonic_one_form_basis<Mesh> hf(hb, dec);
  EXPECT_LT(hf.coclosedness_residual(), 1e-10);
  EXPECT_LT(hf.period_residual(), 1e-12);
  for(std::size_t i = 0; i < hf.size(); ++i) EXPECT_EQ(hf.cocycle(i).closedness_residual(), 0.);
  EXPECT_THROW(CGAL::Holomorphic_one_form<Mesh>{tm}, MS::No_holomorphic_one_form);
}

TEST(GeneratedBoundary, Double_cover_torus_with_hole)
{
  Soup s = torus(30, 15);
  s.f.erase(s.f.begin(), s.f.begin() + 2);
  const Mesh tm = to_mesh<Mesh>(s);
  CGAL::Double_cover_one_form<Mesh> dc(tm);
  EXPECT_EQ(dc.cover_genus(), 2);
  EXPECT_EQ(dc.twice_zero_multiplicity_total(), 2); // 2g − 2 + b = 1
  EXPECT_LT(dc.form().closedness_residual(), 1e-12);
  EXPECT_EQ(dc.cover_form().involution_action().rows(), 4);
  // P is an integer involution: P² = I
  const Eigen::MatrixXd P = dc.cover_form().involution_action();
  EXPECT_EQ((P * P - Eigen::MatrixXd::Identity(4, 4)).cwiseAbs().maxCoeff(), 0.);
  const Poly p = to_mesh<Poly>(s);
  CGAL::Double_cover_one_form<Poly> dp(p);
  EXPECT_EQ(dp.twice_zero_multiplicity_total(), 2);
}

TEST(GeneratedSphere, Two_pole_route)
{
  const Mesh tm = to_mesh<Mesh>(sphere(32, 16));
  try { CGAL::Holomorphic_one_form<Mesh> hf(tm); FAIL() << "no exception"; }
  catch(const MS::No_holomorphic_one_form& e)
  {
    EXPECT_EQ(e.genus(), 0);
    EXPECT_NE(std::string(e.what()).find("Two_pole_one_form"), std::string::npos);
  }
  CGAL::Two_pole_one_form<Mesh> tp(tm);
  EXPECT_TRUE(tp.is_zero_free());
  EXPECT_EQ(tp.poles().size(), 2u);
  EXPECT_LT(tp.closedness_residual(), 1e-12);
  EXPECT_LT(tp.coclosedness_residual(), 1e-10);
  const Poly p = to_mesh<Poly>(sphere(32, 16));
  CGAL::Two_pole_one_form<Poly> tq(p);
  EXPECT_NEAR(tq.period(), tp.period(), 1e-9);
}

TEST(GeneratedInvalid, Typed_exceptions)
{
  // two components
  Soup s = torus(12, 6);
  Soup t = torus(12, 6);
  const int n = int(s.p.size());
  for(auto q : t.p) s.p.push_back({q[0] + 10, q[1], q[2]});
  for(auto f : t.f) s.f.push_back({f[0] + n, f[1] + n, f[2] + n});
  const Mesh tm = to_mesh<Mesh>(s);
  EXPECT_THROW(CGAL::Holomorphic_one_form<Mesh>{tm}, MS::Invalid_input);
  MS::Holomorphic_one_form_options o;
  o.validate_input = false;
  EXPECT_THROW(CGAL::Holomorphic_one_form<Mesh>(tm, o), MS::No_holomorphic_one_form);
  // a mollification that is not > 0: refused up front, whether or not the repair would run
  MS::Holomorphic_one_form_options bad;
  bad.mollification_repair = {0.1, -1.};
  EXPECT_THROW(CGAL::Holomorphic_one_form<Mesh>(to_mesh<Mesh>(torus(12, 6)), bad), MS::Invalid_input);
  CGAL::Homology_basis<Mesh> hb(tm);
  EXPECT_EQ(hb.number_of_components(), 2u);
  EXPECT_EQ(hb.number_of_generators(), 4u);
  EXPECT_EQ(hb.genus(), 2);
}

// ------------------------------------------------------------------------------------------ real meshes

template <class TM>
bool load(const std::string& path, TM& tm)
{
  MS::Mesh_reading_options o;
  o.validation.check_self_intersections = false;
  MS::read_triangle_mesh(path, tm, o);
  return true;
}

void print_stats(const std::string& name, long g, std::size_t b, std::size_t nz, int mult, double closed, double coclosed,
                 const MS::One_form_timings& t, int spurious_found, int spurious_merged, int spurious_left, int flips)
{
  std::printf("MESHSTAT %s genus=%ld b=%zu zeros=%zu mult=%d closed=%.3g coclosed=%.3g spurious_found=%d merged=%d left=%d "
              "flips=%d t_val=%.3f t_hom=%.3f t_asm=%.3f t_fac=%.3f t_sol=%.3f t_conj=%.3f t_sel=%.3f t_zero=%.3f total=%.3f\n",
              name.c_str(), g, b, nz, mult, closed, coclosed, spurious_found, spurious_merged, spurious_left, flips, t.validation,
              t.homology, t.assembly, t.factorization, t.harmonic_solves, t.conjugate, t.selection, t.zeros, t.total);
}

class RealMeshClosed : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(RealMeshClosed, Forms_and_zeros)
{
  MS_REQUIRE_DATA_FILE(path, GetParam().first);
  Mesh tm;
  load(path, tm);
  CGAL::Holomorphic_one_form<Mesh> hf(tm);
  const long g = GetParam().second;
  ASSERT_EQ(hf.genus(), g);
  expect_section1_invariants(hf);
  const auto& z = hf.zeros();
  expect_section2_invariants(z, g, 2 - 2 * g);
  if(g == 1) { EXPECT_EQ(z.number_of_flipped_faces(), 0); EXPECT_EQ(z.number_of_clusters(), 0u); }
  print_stats(GetParam().first, g, 0, z.number_of_clusters(), z.multiplicity_total(),
              std::max(hf.harmonic_basis().closedness_residual(), hf.conjugate_closedness_residual()),
              hf.harmonic_basis().coclosedness_residual(), hf.timings(), hf.spurious_clusters_found_initially(),
              z.spurious_clusters_merged(), z.spurious_clusters_left(), z.number_of_flipped_faces());
  const auto k = hf.conformal_distortion();
  EXPECT_GE(k.first, 1.);
  EXPECT_GE(k.second, k.first);
  std::printf("MESHSTAT2 %s repaired_idt=%d left_before_idt=%d conj_defect=%.4g mollification=%g (%d tried) "
              "distortion_mean=%.4g max=%.4g\n", GetParam().first, int(hf.repaired_with_intrinsic_delaunay()),
              hf.spurious_clusters_before_repair(), hf.conjugation_defect(), hf.mollification(),
              hf.mollification_attempts(), k.first, k.second);
}

INSTANTIATE_TEST_SUITE_P(
  RealMesh, RealMeshClosed,
  ::testing::Values(std::make_pair("closed_g1/cgal_torus_quad.off", 1), std::make_pair("closed_g1/cgal_pipe.off", 1),
                    std::make_pair("closed_g1/gc_bob_small.off", 1), std::make_pair("closed_g1/cgal_knot1.off", 1),
                    std::make_pair("closed_g1/c3d_rocker-arm.off", 1), std::make_pair("closed_g2/cgal_joint.off", 2),
                    std::make_pair("closed_g2/cgal_eight.off", 2), std::make_pair("closed_g2/cgal_double-torus.off", 2),
                    std::make_pair("closed_g2/cgal_femur.off", 2), std::make_pair("closed_g3plus/cgal_3torus.off", 3),
                    std::make_pair("closed_g3plus/hoppe_mechpart_ctrl.off", 3),
                    std::make_pair("closed_g3plus/cgal_helmet.off", 3), std::make_pair("closed_g3plus/igl_3holes.off", 3),
                    std::make_pair("closed_g3plus/igl_fertility.off", 4),
                    std::make_pair("closed_g3plus/hoppe_mechpart_recon.off", 3),
                    std::make_pair("closed_g3plus/mra_botijo.off", 5),
                    std::make_pair("closed_g3plus/cgal_refined_elephant.off", 3),
                    std::make_pair("closed_g3plus/cgal_turbine.off", 11),
                    std::make_pair("closed_g3plus/trimesh_ADIS16480.off", 24)),
  [](const auto& info) {
    std::string s = info.param.first;
    for(char& ch : s) if(!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return s;
  });

// Meshes on which spurious flip pairs survive merging, other combinations, intrinsic Delaunay weights
// and local refinement (spike vertices: cone angles far from 2π are self-similar under 1→4 splits):
// without the mollification repair the failure must be loud (Numerical_failure) and fully reported;
// with it the zero checks pass on the input mesh.
class RealMeshSpuriousLeft : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(RealMeshSpuriousLeft, Mollification_repairs_what_refinement_cannot)
{
  MS_REQUIRE_DATA_FILE(path, GetParam().first);
  Mesh tm;
  load(path, tm);
  const long g = GetParam().second;
  {
    // the default repairs, mollification included
    CGAL::Holomorphic_one_form<Mesh> hm(tm);
    const auto& zm = hm.zeros();
    EXPECT_TRUE(zm.is_valid());
    EXPECT_GT(hm.mollification(), 0.);
    EXPECT_TRUE(hm.repaired_with_intrinsic_delaunay());
    EXPECT_EQ(zm.spurious_clusters_left(), 0);
    EXPECT_EQ(zm.flipped_faces_outside_zeros(), 0);
    EXPECT_LE(zm.number_of_clusters(), std::size_t(2 * g - 2));
    for(const auto& c : zm.clusters()) EXPECT_GE(c.multiplicity, 1);
    EXPECT_EQ(zm.multiplicity_total(), 2 * g - 2);
    // the kept δ is the most conformal valid one among those tried: any other valid δ is not better
    const auto k = hm.conformal_distortion();
    MS::Holomorphic_one_form_options other;
    other.throw_on_failed_zero_check = false;
    for(double d : MS::Holomorphic_one_form_options().mollification_repair)
    {
      if(d == hm.mollification()) continue;
      other.mollification_repair = {d};
      CGAL::Holomorphic_one_form<Mesh> ho(tm, other);
      if(ho.mollification() == d && ho.zeros().is_valid()) { EXPECT_GE(ho.conformal_distortion().first, k.first) << d; }
    }
    // the same on a Polyhedron_3 (the repair works on the package's index, not on the mesh type)
    Poly pm;
    load(path, pm);
    CGAL::Holomorphic_one_form<Poly> hp(pm);
    EXPECT_TRUE(hp.zeros().is_valid());
    EXPECT_EQ(hp.mollification(), hm.mollification());
    EXPECT_EQ(hp.zeros().number_of_clusters(), zm.number_of_clusters());
    EXPECT_NEAR(hp.conformal_distortion().first, k.first, 1e-9 * k.first);
    std::printf("femur mollified: delta %g (%d tried), %zu clusters, distortion mean %.4g max %.4g, %.3f s\n",
                hm.mollification(), hm.mollification_attempts(), zm.number_of_clusters(), k.first, k.second,
                hm.timings().total);
  }
  MS::Holomorphic_one_form_options o;
  o.mollification_repair.clear();
  EXPECT_THROW(CGAL::Holomorphic_one_form<Mesh>(tm, o), MS::Numerical_failure);
  o.throw_on_failed_zero_check = false;
  CGAL::Holomorphic_one_form<Mesh> hf(tm, o);
  ASSERT_EQ(hf.genus(), g);
  expect_section1_invariants(hf);
  const auto& z = hf.zeros();
  EXPECT_FALSE(z.is_valid());
  EXPECT_GT(z.spurious_clusters_left(), 0);
  EXPECT_TRUE(hf.repaired_with_intrinsic_delaunay());
  EXPECT_LT(z.spurious_clusters_left(), hf.spurious_clusters_before_repair()); // the repair helps, not enough
  std::printf("femur: spurious found %d, left after merging %d, left after intrinsic Delaunay repair %d\n",
              hf.spurious_clusters_found_initially(), hf.spurious_clusters_before_repair(), z.spurious_clusters_left());
  EXPECT_EQ(z.winding_excess() + z.number_of_flipped_faces(), 2 * g - 2);
  EXPECT_EQ(z.multiplicity_total(), 2 * g - 2);
  EXPECT_EQ(z.flipped_faces_outside_zeros(), 0);
  print_stats(GetParam().first, g, 0, z.number_of_clusters(), z.multiplicity_total(),
              std::max(hf.harmonic_basis().closedness_residual(), hf.conjugate_closedness_residual()),
              hf.harmonic_basis().coclosedness_residual(), hf.timings(), z.spurious_clusters_found(),
              z.spurious_clusters_merged(), z.spurious_clusters_left(), z.number_of_flipped_faces());
  // the local refinement repair does not fix this mesh either (measured: the spurious clusters
  // crowd the region of small |ω| around the two nearby zeros, and new flip pairs appear as the old
  // ones are refined away): the failure stays loud, and every round is reported
  MS::Holomorphic_one_form_options unmollified_throwing;
  unmollified_throwing.mollification_repair.clear();
  EXPECT_THROW(CGAL::refine_until_zeros_are_valid(tm, unmollified_throwing), MS::Numerical_failure);
  const auto r = CGAL::refine_until_zeros_are_valid(tm, o);
  const MS::Local_refinement_options ro;
  ASSERT_EQ(r.report.refinement_rounds(), ro.max_rounds);
  EXPECT_FALSE(r.report.valid());
  EXPECT_FALSE(r.form->zeros().is_valid());
  EXPECT_GT(r.report.spurious_clusters_left(), 0);
  EXPECT_EQ(r.report.rounds[0].faces, num_faces(tm));
  EXPECT_EQ(r.report.rounds[0].spurious_found, hf.spurious_clusters_found_initially());
  EXPECT_EQ(r.report.rounds[0].spurious_left, z.spurious_clusters_left());
  for(std::size_t i = 1; i < r.report.rounds.size(); ++i) EXPECT_GT(r.report.rounds[i].faces, r.report.rounds[i - 1].faces);
  // the round with the fewest spurious clusters left is returned (never worse than no refinement)
  ASSERT_LT(r.report.chosen_round, r.report.rounds.size());
  for(const auto& x : r.report.rounds) EXPECT_LE(r.report.spurious_clusters_left(), x.spurious_left);
  EXPECT_LE(r.report.spurious_clusters_left(), z.spurious_clusters_left());
  EXPECT_EQ(r.mesh->number_of_faces(), r.report.rounds[r.report.chosen_round].faces);
  EXPECT_EQ(r.face_origin.size(), r.mesh->number_of_faces());
  EXPECT_EQ(r.form->zeros().spurious_clusters_left(), r.report.spurious_clusters_left());
  const auto& rz = r.form->zeros();
  // the identity of §2.2 holds unless image faces are degenerate (measured: 2 degenerate faces on the
  // third round, where an edge value vanishes exactly); they are singular and inside the clusters
  if(rz.number_of_degenerate_faces() == 0)
  {
    EXPECT_EQ(rz.winding_excess() + rz.number_of_flipped_faces(), 2 * g - 2);
  }
  EXPECT_EQ(rz.flipped_faces_outside_zeros(), 0);
  std::printf("femur local refinement: degenerate image faces on the kept round %d\n", rz.number_of_degenerate_faces());
  std::printf("femur local refinement: %s (%.3f s)\n", r.report.summary().c_str(), r.report.seconds);
}

INSTANTIATE_TEST_SUITE_P(RealMesh, RealMeshSpuriousLeft,
                         ::testing::Values(std::make_pair("closed_g2/cgal_femur.off", 2)),
                         [](const auto& info) {
                           std::string s = info.param.first;
                           for(char& ch : s) if(!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

class RealMeshOpen : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(RealMeshOpen, Homology_and_harmonic_basis)
{
  MS_REQUIRE_DATA_FILE(path, GetParam().first);
  Mesh tm;
  load(path, tm);
  CGAL::Homology_basis<Mesh> hb(tm);
  ASSERT_EQ(hb.number_of_components(), 1u);
  const auto& c = hb.component(0);
  EXPECT_EQ(long(hb.number_of_boundary_loops()), GetParam().second);
  EXPECT_EQ(hb.number_of_generators(), std::size_t(2 * c.genus + long(c.boundary_loops) - 1));
  EXPECT_EQ(hb.primal_tree_size(), c.vertices - 1);
  EXPECT_EQ(hb.dual_tree_size(), c.faces);
  CGAL::Discrete_exterior_calculus<Mesh> dec(hb.shared_index());
  CGAL::Harmonic_one_form_basis<Mesh> hf(hb, dec);
  for(std::size_t i = 0; i < hf.size(); ++i) EXPECT_EQ(hf.cocycle(i).closedness_residual(), 0.);
  EXPECT_LT(hf.coclosedness_residual(), 1e-10);
  EXPECT_LT(hf.period_residual(), 1e-12);
  std::printf("MESHSTAT %s genus=%ld b=%zu generators=%zu closed=%.3g coclosed=%.3g t_fac=%.3f t_sol=%.3f\n",
              GetParam().first, c.genus, c.boundary_loops, hf.size(), hf.closedness_residual(), hf.coclosedness_residual(),
              hf.factorization_seconds(), hf.solve_seconds());
  if(c.genus == 0 && c.boundary_loops == 2)
  {
    CGAL::Two_pole_one_form<Mesh> tp(tm);
    EXPECT_TRUE(tp.is_zero_free());
  }
  else
    EXPECT_THROW(CGAL::Holomorphic_one_form<Mesh>{tm}, MS::No_holomorphic_one_form);
  if(c.genus == 0 && c.boundary_loops <= 2)
  {
    EXPECT_THROW(CGAL::Double_cover_one_form<Mesh>{tm}, MS::No_holomorphic_one_form);
    return;
  }
  // double cover (§1.9): genus 2g + b − 1, σ-compatible form, zeros 2g − 2 + b with boundary ones ½
  MS::Holomorphic_one_form_options o;
  o.throw_on_failed_zero_check = false;
  CGAL::Double_cover_one_form<Mesh> dc(tm, o);
  EXPECT_EQ(dc.cover_genus(), 2 * c.genus + long(c.boundary_loops) - 1);
  EXPECT_LT(dc.form().closedness_residual(), 1e-12);
  const auto& cz = dc.cover_form().zeros();
  EXPECT_EQ(cz.winding_excess() + cz.number_of_flipped_faces(), 2 * dc.cover_genus() - 2);
  EXPECT_EQ(dc.twice_zero_multiplicity_total(), 2 * (2 * c.genus - 2 + long(c.boundary_loops)));
  EXPECT_EQ(cz.flipped_faces_outside_zeros(), 0);
  // boundary loops map to horizontal segments: Im ω on boundary edges relative to |ω|
  double im = 0, ab = 0;
  const auto w = dc.form();
  for(std::size_t i = 0; i < hb.number_of_boundary_loops(); ++i)
    for(auto h : hb.boundary_loop(i)) { im += std::abs(w(h).imag()); ab += std::abs(w(h)); }
  std::printf("MESHSTAT %s double-cover gbar=%ld zeros_on_M=%zu twice_total=%ld spurious_found=%d left=%d flips=%d "
              "boundary_Im/|w|=%.3g split_edges=%zu t=%.3f\n", GetParam().first, dc.cover_genus(), dc.zeros().size(),
              dc.twice_zero_multiplicity_total(), dc.cover_form().spurious_clusters_found_initially(), cz.spurious_clusters_left(),
              cz.number_of_flipped_faces(), im / ab, dc.number_of_split_edges(), dc.seconds());
  EXPECT_TRUE(cz.is_valid());
  for(const auto& z : dc.zeros()) EXPECT_GE(z.multiplicity, 1);
  if(std::string(GetParam().first) == "open/igl_beetle.off")
  {
    // the mollification repair is what makes the beetle's cover form valid (δ = 0.05 measured) ...
    EXPECT_GT(dc.cover_form().mollification(), 0.);
    // ... without it, 2 spurious clusters survive the other repairs (loud failure of the direct
    // computation) ...
    MS::Holomorphic_one_form_options unmollified = o;
    unmollified.mollification_repair.clear();
    CGAL::Double_cover_one_form<Mesh> du(tm, unmollified);
    const auto& uz = du.cover_form().zeros();
    EXPECT_FALSE(uz.is_valid());
    EXPECT_GT(uz.spurious_clusters_left(), 0);
    unmollified.throw_on_failed_zero_check = true;
    EXPECT_THROW(CGAL::Double_cover_one_form<Mesh>(tm, unmollified), MS::Numerical_failure);
    // ... and the local refinement repair removes them: the §2.4b invariants on the refined surface
    const auto r = CGAL::refine_double_cover_until_zeros_are_valid(tm, unmollified);
    ASSERT_TRUE(r.report.valid());
    EXPECT_GE(r.report.refinement_rounds(), 1);
    EXPECT_EQ(r.report.chosen_round, r.report.rounds.size() - 1);
    EXPECT_EQ(r.report.rounds[0].spurious_left, uz.spurious_clusters_left());
    EXPECT_EQ(r.report.spurious_clusters_left(), 0);
    const auto& rdc = *r.form;
    const auto& rz = rdc.cover_form().zeros();
    EXPECT_TRUE(rz.is_valid());
    EXPECT_EQ(rz.flipped_faces_outside_zeros(), 0);
    EXPECT_EQ(rz.winding_excess() + rz.number_of_flipped_faces(), 2 * rdc.cover_genus() - 2);
    EXPECT_EQ(rdc.twice_zero_multiplicity_total(), 2 * (2 * c.genus - 2 + long(c.boundary_loops)));
    for(const auto& z : rdc.zeros()) EXPECT_GE(z.multiplicity, 1);
    EXPECT_EQ(rdc.genus(), c.genus);
    EXPECT_EQ(rdc.number_of_boundary_loops(), c.boundary_loops);
    EXPECT_LT(rdc.form().closedness_residual(), 1e-12);
    EXPECT_GT(r.mesh->number_of_faces(), num_faces(tm));
    EXPECT_EQ(r.face_origin.size(), r.mesh->number_of_faces());
    std::printf("beetle local refinement: %s (%.3f s)\n", r.report.summary().c_str(), r.report.seconds);
  }
}

INSTANTIATE_TEST_SUITE_P(
  RealMesh, RealMeshOpen,
  ::testing::Values(std::make_pair("open/gc_cat_head.off", 1), std::make_pair("open/cgal_blade.off", 2),
                    std::make_pair("open/pmp_hole_capsule.off", 3), std::make_pair("open/cgal_head.off", 3),
                    std::make_pair("open/cgal_lion.off", 5), std::make_pair("open/cgal_pig.off", 7),
                    std::make_pair("open/cgal_double-torus-3-holes.off", 3),
                    std::make_pair("open/igl_beetle.off", 11), std::make_pair("open/cgal_elephant-with-holes.off", 106)),
  [](const auto& info) {
    std::string s = info.param.first;
    for(char& ch : s) if(!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return s;
  });

class RealMeshGenus0 : public ::testing::TestWithParam<const char*> {};

TEST_P(RealMeshGenus0, Two_pole_route)
{
  MS_REQUIRE_DATA_FILE(path, GetParam());
  Mesh tm;
  load(path, tm);
  EXPECT_THROW(CGAL::Holomorphic_one_form<Mesh>{tm}, MS::No_holomorphic_one_form);
  MS::Two_pole_options o;
  o.throw_on_failed_zero_check = false;
  CGAL::Two_pole_one_form<Mesh> tp(tm, o);
  EXPECT_LT(tp.closedness_residual(), 1e-12);
  EXPECT_LT(tp.coclosedness_residual(), 1e-10);
  const auto& z = tp.zeros();
  std::printf("MESHSTAT %s genus=0 two-pole zeros=%zu flips=%d degenerate=%d closed=%.3g coclosed=%.3g period=%.5g total=%.3f\n",
              GetParam(), z.number_of_clusters(), z.number_of_flipped_faces(), z.number_of_degenerate_faces(),
              tp.closedness_residual(), tp.coclosedness_residual(), tp.period(), tp.timings().total);
  EXPECT_TRUE(tp.is_zero_free());
}

INSTANTIATE_TEST_SUITE_P(RealMesh, RealMeshGenus0,
                         ::testing::Values("closed_g0/cgal_cactus.off", "closed_g0/npm_bunny_lowres.off",
                                           "closed_g0/spot.off", "closed_g0/cgal_armadillo.off"),
                         [](const auto& info) {
                           std::string s = info.param;
                           for(char& ch : s) if(!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

} // namespace
