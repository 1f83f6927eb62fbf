// Tests of the spherical conformal map (Choi, Lam, Lui, "FLASH", SIAM J. Imaging Sci. 8(1), 2015) and
// of its Möbius centring and landmark alignment (Baden, Crane, Kazhdan, "Möbius registration", SGP 2018).
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/internal/Spherical_conformal_map.h>

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <map>
#include <random>
#include <utility>
#include <vector>

namespace MS = CGAL::Manifold_splines;
namespace MSI = CGAL::Manifold_splines::internal;

namespace {

using P3 = std::array<double, 3>;
using cd = std::complex<double>;
using Tris = std::vector<std::array<int, 3>>;

double norm3(const P3& p) { return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]); }
P3 unit(const P3& p) { const double n = norm3(p); return {p[0] / n, p[1] / n, p[2] / n}; }
double dist3(const P3& a, const P3& b) { return norm3({a[0] - b[0], a[1] - b[1], a[2] - b[2]}); }

// icosahedron subdivided `level` times (each triangle into 4), vertices on the unit sphere, outward faces
MSI::Indexed_mesh icosphere(int level)
{
  const double g = (1 + std::sqrt(5.)) / 2;
  std::vector<P3> p = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                       {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  Tris t = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
            {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
            {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for(auto& q : p) q = unit(q);
  for(int l = 0; l < level; ++l)
  {
    std::map<std::pair<int, int>, int> mid;
    auto m = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if(it != mid.end()) return it->second;
      p.push_back(unit({p[a][0] + p[b][0], p[a][1] + p[b][1], p[a][2] + p[b][2]}));
      return mid[key] = int(p.size()) - 1;
    };
    Tris s;
    for(const auto& f : t)
    {
      const int a = m(f[0], f[1]), b = m(f[1], f[2]), c = m(f[2], f[0]);
      s.insert(s.end(), {{f[0], a, c}, {f[1], b, a}, {f[2], c, b}, {a, b, c}});
    }
    t.swap(s);
  }
  MSI::Indexed_mesh mesh;
  MSI::build_indexed_mesh(mesh, int(p.size()), t);
  mesh.point = p;
  return mesh;
}

// genus-0 shape with large smooth bumps: r = 1 + 0.3 sin(3x) cos(2y) over the icosphere
MSI::Indexed_mesh bumpy(int level)
{
  MSI::Indexed_mesh m = icosphere(level);
  for(auto& p : m.point)
  {
    const double r = (1 + 0.3 * std::sin(3 * p[0]) * std::cos(2 * p[1])) / 1.3;
    for(auto& c : p) c *= r;
  }
  return m;
}

double max_norm_error(const std::vector<P3>& x)
{
  double e = 0;
  for(const auto& p : x) e = std::max(e, std::abs(norm3(p) - 1));
  return e;
}

// sign of det[x_i, x_j - x_i, x_k - x_i] of every face
std::vector<int> face_orientations(const MSI::Indexed_mesh& m, const std::vector<P3>& x)
{
  std::vector<int> s(m.nf);
  for(int f = 0; f < m.nf; ++f)
  {
    const Eigen::Map<const Eigen::Vector3d> a(x[m.face_vertex(f, 0)].data()), b(x[m.face_vertex(f, 1)].data()),
      c(x[m.face_vertex(f, 2)].data());
    const double d = a.dot((b - a).cross(c - a));
    s[f] = d > 0 ? 1 : (d < 0 ? -1 : 0);
  }
  return s;
}

// mean |μ| of the map sphere image -> surface; each face is measured in the stereographic chart
// centred at the pole farther from it (FLASH's distortion measure)
double mean_abs_mu(const MSI::Indexed_mesh& m, const std::vector<P3>& x)
{
  std::vector<std::array<double, 2>> zn(m.nv), zs(m.nv);
  for(int v = 0; v < m.nv; ++v)
  {
    const cd a = MSI::to_plane(x[v]), b = MSI::to_south_chart(x[v]);
    zn[v] = {a.real(), a.imag()};
    zs[v] = {b.real(), b.imag()};
  }
  const auto mun = MSI::beltrami_coefficient(m, zn, m.point), mus = MSI::beltrami_coefficient(m, zs, m.point);
  double s = 0;
  for(int f = 0; f < m.nf; ++f)
  {
    const double h = x[m.face_vertex(f, 0)][2] + x[m.face_vertex(f, 1)][2] + x[m.face_vertex(f, 2)][2];
    s += std::abs(h < 0 ? mun[f] : mus[f]);
  }
  return s / m.nf;
}

// (n+1)^2 vertices on [0,1]^2, two triangles per cell
MSI::Indexed_mesh unit_square_grid(int n, std::vector<std::array<double, 2>>& uv)
{
  Tris t;
  uv.clear();
  for(int j = 0; j <= n; ++j)
    for(int i = 0; i <= n; ++i) uv.push_back({double(i) / n, double(j) / n});
  auto id = [n](int i, int j) { return j * (n + 1) + i; };
  for(int j = 0; j < n; ++j)
    for(int i = 0; i < n; ++i)
    {
      t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  MSI::Indexed_mesh m;
  MSI::build_indexed_mesh(m, int(uv.size()), t);
  return m;
}

} // namespace

// Invariant: for μ ≡ 0 the Linear Beltrami Solver stiffness matrix is exactly the cotan Laplacian of
// the planar triangulation (entrywise), with constants in its kernel.
TEST(GeneratedSphereMap, LinearBeltramiWithZeroMuIsCotan)
{
  const MSI::Indexed_mesh m = icosphere(3);
  // a non-trivial planar triangulation: the harmonic map of the mesh minus one face
  const std::vector<cd> z = MSI::planar_harmonic_map(m, MSI::most_regular_face(m));
  std::vector<std::array<double, 2>> uv(m.nv);
  std::vector<P3> uv3(m.nv);
  for(int v = 0; v < m.nv; ++v)
  {
    uv[v] = {z[v].real(), z[v].imag()};
    uv3[v] = {z[v].real(), z[v].imag(), 0.};
  }
  const Eigen::SparseMatrix<double> K = MSI::linear_beltrami_matrix(m, uv, std::vector<cd>(m.nf, 0.));
  const Eigen::SparseMatrix<double> L = MSI::cotan_laplacian(m, uv3);
  ASSERT_EQ(K.rows(), m.nv);
  ASSERT_EQ(L.rows(), m.nv);
  auto max_abs = [](const Eigen::SparseMatrix<double>& A) {
    double mx = 0;
    for(int j = 0; j < A.outerSize(); ++j)
      for(Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it) mx = std::max(mx, std::abs(it.value()));
    return mx;
  };
  const Eigen::SparseMatrix<double> D = K - L;
  EXPECT_LT(max_abs(D), 1e-12);
  EXPECT_GT(max_abs(L), 1.); // not trivially zero
  EXPECT_LT((K * Eigen::VectorXd::Ones(m.nv)).cwiseAbs().maxCoeff(), 1e-12);
}

// Invariant: both coordinates of a (non-harmonic) quasi-conformal map with coefficient μ are in the
// kernel of the LBS matrix built from μ, so the Dirichlet solve with its boundary values reproduces
// it; the wrong convention conj(μ) (and μ = 0) does not.
TEST(GeneratedSphereMap, LinearBeltramiReproducesQuasiConformalMap)
{
  std::vector<std::array<double, 2>> uv;
  const MSI::Indexed_mesh m = unit_square_grid(16, uv);
  std::vector<P3> g(m.nv);
  std::vector<char> fixed(m.nv, 0);
  Eigen::MatrixXd val(m.nv, 2);
  for(int v = 0; v < m.nv; ++v)
  {
    const cd z(uv[v][0], uv[v][1]);
    const cd w = z + 0.3 * z * std::conj(z) + cd(0, 0.2) * std::conj(z); // μ = (0.3z + 0.2i)/(1 + 0.3 z̄)
    g[v] = {w.real(), w.imag(), 0.};
    val(v, 0) = w.real();
    val(v, 1) = w.imag();
    fixed[v] = m.is_border_vertex(v);
  }
  const std::vector<cd> mu = MSI::beltrami_coefficient(m, uv, g);
  std::vector<cd> muc(mu.size()), mu0(mu.size(), 0.);
  double mumax = 0;
  for(std::size_t f = 0; f < mu.size(); ++f)
  {
    muc[f] = std::conj(mu[f]);
    mumax = std::max(mumax, std::abs(mu[f]));
  }
  ASSERT_GT(mumax, 0.1); // genuinely non-conformal
  ASSERT_LT(mumax, 1.);
  const double scale = val.cwiseAbs().maxCoeff();
  auto rel_error = [&](const std::vector<cd>& c) {
    const Eigen::MatrixXd x = MSI::solve_dirichlet(MSI::linear_beltrami_matrix(m, uv, c), fixed, val);
    return (x - val).cwiseAbs().maxCoeff() / scale;
  };
  EXPECT_LT(rel_error(mu), 1e-12);
  EXPECT_GT(rel_error(muc), 1e-2);
  EXPECT_GT(rel_error(mu0), 1e-2);
}

// Invariant: the FLASH map of a round icosphere is on the unit sphere, flips no face and is nearly
// conformal (mean |μ| < 0.05).
TEST(GeneratedSphereMap, ConformalMapOfIcosphere)
{
  const MSI::Indexed_mesh m = icosphere(4);
  const std::vector<P3> x = MSI::spherical_conformal_map(m);
  ASSERT_EQ(int(x.size()), m.nv);
  EXPECT_LT(max_norm_error(x), 1e-12);
  EXPECT_EQ(MSI::count_flipped_faces(m, x), 0);
  EXPECT_LT(mean_abs_mu(m, x), 0.05);
}

// Invariant: on a bumpy (non-convex, genus-0) shape the map is still on the unit sphere and flips
// no face.
TEST(GeneratedSphereMap, ConformalMapOfBumpyShape)
{
  const MSI::Indexed_mesh m = bumpy(4);
  const std::vector<P3> x = MSI::spherical_conformal_map(m);
  ASSERT_EQ(int(x.size()), m.nv);
  EXPECT_LT(max_norm_error(x), 1e-12);
  EXPECT_EQ(MSI::count_flipped_faces(m, x), 0);
}

// Invariant: the Möbius centring puts the area-weighted centroid of the sphere map at the origin
// (< 5e-5), keeps every point on the unit sphere and the orientation of every face.
TEST(GeneratedSphereMap, MobiusCentringZeroesCentroid)
{
  const MSI::Indexed_mesh m = bumpy(3);
  std::vector<P3> x = MSI::spherical_conformal_map(m);
  // push the map far off-centre first with a hyperbolic translation of the ball
  for(auto& p : x) p = MSI::ball_translation({0.5, -0.3, 0.2}, p);
  MSI::renormalize(x);
  const std::vector<double> w = MSI::barycentric_vertex_areas(m, m.point);
  ASSERT_GT(MSI::weighted_centroid(x, w).norm(), 0.3);
  const std::vector<int> before = face_orientations(m, x);
  ASSERT_EQ(std::count(before.begin(), before.end(), 1), m.nf);
  MSI::mobius_center(x, w);
  EXPECT_LT(MSI::weighted_centroid(x, w).norm(), 5e-5);
  EXPECT_LT(max_norm_error(x), 1e-12);
  EXPECT_EQ(face_orientations(m, x), before);
}

// Invariant: the ball translation φ_a sends the origin to a and the unit sphere to itself.
TEST(GeneratedSphereMap, BallTranslationSendsOriginToA)
{
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0, 1);
  for(int t = 0; t < 200; ++t)
  {
    const P3 d = unit({N(rng), N(rng), N(rng)});
    const double r = 0.95 * std::abs(std::tanh(N(rng)));
    const P3 a = {r * d[0], r * d[1], r * d[2]};
    const P3 o = MSI::ball_translation(a, {0., 0., 0.});
    EXPECT_LT(dist3(o, a), 1e-15) << "a = (" << a[0] << ", " << a[1] << ", " << a[2] << ")";
    const P3 y = MSI::ball_translation(a, unit({N(rng), N(rng), N(rng)}));
    EXPECT_LT(std::abs(norm3(y) - 1), 1e-13);
  }
}

// Invariant: the Möbius map through three point pairs hits its three targets (relative 1e-12).
TEST(GeneratedSphereMap, MobiusFromThreeHitsTargets)
{
  std::mt19937 rng(7);
  std::normal_distribution<double> N(0, 1);
  auto rc = [&]() { return cd(N(rng), N(rng)); };
  for(int trial = 0; trial < 200; ++trial)
  {
    const std::array<cd, 3> p = {rc(), rc(), rc()}, q = {rc(), rc(), rc()};
    const MSI::Mobius_transform T = MSI::mobius_from_three(p, q);
    EXPECT_LT(std::abs(T.a * T.d - T.b * T.c - 1.), 1e-12);
    for(int k = 0; k < 3; ++k) EXPECT_LT(std::abs(T(p[k]) - q[k]) / std::max(1., std::abs(q[k])), 1e-12);
  }
}

// Invariant: least squares on K = 6 exact pairs recovers the Möbius map (coefficients up to the sign
// of the unit-determinant normalization, and values) to 1e-10.
TEST(GeneratedSphereMap, MobiusLeastSquaresRecoversExactMap)
{
  std::mt19937 rng(11);
  std::normal_distribution<double> N(0, 1);
  auto rc = [&]() { return cd(N(rng), N(rng)); };
  for(int trial = 0; trial < 100; ++trial)
  {
    const MSI::Mobius_transform S = MSI::unit_determinant({rc(), rc(), rc(), rc()});
    std::vector<cd> p(6), q(6);
    for(int k = 0; k < 6; ++k) { p[k] = rc(); q[k] = S(p[k]); }
    const MSI::Mobius_transform L = MSI::mobius_least_squares(p, q);
    const std::array<cd, 4> s = {S.a, S.b, S.c, S.d}, l = {L.a, L.b, L.c, L.d};
    double ep = 0, em = 0;
    for(int i = 0; i < 4; ++i)
    {
      ep = std::max(ep, std::abs(l[i] - s[i]));
      em = std::max(em, std::abs(l[i] + s[i]));
    }
    EXPECT_LT(std::min(ep, em), 1e-10);
    for(int k = 0; k < 20; ++k)
    {
      const cd z = rc();
      EXPECT_LT(std::abs(L(z) - S(z)) / std::max(1., std::abs(S(z))), 1e-10);
    }
  }
}

// Invariant: aligning a sphere map by 3 (exact) or 6 (least-squares) landmarks whose targets are the
// images under a Möbius map puts every landmark on its target and reproduces that map everywhere;
// landmarks exactly at both poles are handled too.
TEST(GeneratedSphereMap, AlignSphereLandmarksHitsTargets)
{
  const MSI::Indexed_mesh m = bumpy(3);
  std::vector<P3> x = MSI::spherical_conformal_map(m);
  MSI::mobius_center(x, MSI::barycentric_vertex_areas(m, m.point));
  const MSI::Mobius_transform S = MSI::unit_determinant({cd(1.1, 0.2), cd(0.3, -0.1), cd(-0.2, 0.15), cd(0.9, 0.)});
  for(int K : {3, 6})
  {
    std::vector<int> lm;
    std::vector<P3> tg;
    for(int k = 0; k < K; ++k)
    {
      const int v = (k * 97 + 11) % m.nv;
      lm.push_back(v);
      tg.push_back(MSI::apply_on_sphere(S, x[v]));
    }
    const std::vector<P3> y = MSI::align_sphere_landmarks(x, lm, tg);
    ASSERT_EQ(y.size(), x.size());
    double el = 0, ev = 0;
    for(int k = 0; k < K; ++k) el = std::max(el, dist3(y[lm[k]], tg[k]));
    for(int v = 0; v < m.nv; ++v) ev = std::max(ev, dist3(y[v], MSI::apply_on_sphere(S, x[v])));
    EXPECT_LT(el, 1e-10) << K << " landmarks";
    EXPECT_LT(ev, 1e-10) << K << " landmarks";
    EXPECT_LT(max_norm_error(y), 1e-12);
    EXPECT_EQ(MSI::count_flipped_faces(m, y), 0);
  }
  const std::vector<P3> poles = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, -1}};
  std::vector<P3> tg;
  for(const auto& p : poles) tg.push_back(MSI::apply_on_sphere(S, p));
  const std::vector<P3> y = MSI::align_sphere_landmarks(poles, {0, 1, 2, 3}, tg);
  for(int k = 0; k < 4; ++k) EXPECT_LT(dist3(y[k], tg[k]), 1e-10) << "landmark " << k;
}

// Invariant: only closed genus-0 meshes have a conformal sphere map; a torus and an open mesh are
// refused with Invalid_input.
TEST(GeneratedSphereMap, RefusesTorusAndOpenMesh)
{
  std::vector<P3> p;
  Tris t;
  const int a = 12, b = 8;
  const double pi = std::acos(-1.);
  for(int i = 0; i < a; ++i)
    for(int j = 0; j < b; ++j)
    {
      const double u = 2 * pi * i / a, v = 2 * pi * j / b;
      p.push_back({(2 + std::cos(v)) * std::cos(u) / 3, (2 + std::cos(v)) * std::sin(u) / 3, std::sin(v) / 3});
    }
  for(int i = 0; i < a; ++i)
    for(int j = 0; j < b; ++j)
    {
      const int p0 = i * b + j, p1 = ((i + 1) % a) * b + j, p2 = ((i + 1) % a) * b + (j + 1) % b, p3 = i * b + (j + 1) % b;
      t.push_back({p0, p1, p2});
      t.push_back({p0, p2, p3});
    }
  MSI::Indexed_mesh torus;
  MSI::build_indexed_mesh(torus, int(p.size()), t);
  torus.point = p;
  ASSERT_EQ(torus.number_of_components, 1);
  EXPECT_THROW(MSI::spherical_conformal_map(torus), MS::Invalid_input);

  const MSI::Indexed_mesh sphere = icosphere(2);
  Tris open;
  for(int f = 0; f + 1 < sphere.nf; ++f)
    open.push_back({sphere.face_vertex(f, 0), sphere.face_vertex(f, 1), sphere.face_vertex(f, 2)});
  MSI::Indexed_mesh disk;
  MSI::build_indexed_mesh(disk, sphere.nv, open);
  disk.point = sphere.point;
  EXPECT_THROW(MSI::spherical_conformal_map(disk), MS::Invalid_input);
}
