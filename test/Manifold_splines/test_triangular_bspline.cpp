// Tests of CGAL::Triangular_bspline_2 (DMS triangular B-splines, ALGORITHMS.md §4, issue #2).
// The double-precision evaluators are measured against the exact rational reference of
// exact_simplex_spline.h. Lines starting with "[ measure ]" report the measured errors.
#include "test_support.h"
#include "exact_simplex_spline.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Triangular_bspline_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

// Compiles with EPECK: every member of the class is instantiated with the exact-constructions kernel.
template class CGAL::Triangular_bspline_2<CGAL::Exact_predicates_exact_constructions_kernel, 1>;

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel Epick;
typedef CGAL::Simple_cartesian<double> Sc;
typedef CGAL::Exact_predicates_exact_constructions_kernel Epeck;
namespace MS = CGAL::Manifold_splines;
using ms_test::Q;
using ms_test::Qpoint;
using ms_test::exact_point;

typedef CGAL::Triangular_bspline_2<Epick, 1> Spline;
typedef Spline::Point_2 Point;
typedef Spline::Triangle Triangle;
typedef Spline::Multi_index Multi_index;
typedef Spline::Value Value1;

const double nan_d = std::numeric_limits<double>::quiet_NaN();
const double inf_d = std::numeric_limits<double>::infinity();

void measure(const std::string& what, double v)
{
  std::printf("[ measure ] %-60s %.3e\n", what.c_str(), v);
}

std::string deg_str(int n) { return "n=" + std::to_string(n) + " "; }

// ---------------------------------------------------------------------------------------------
// Domains

template <class P>
struct Mesh
{
  std::vector<P> vertices;
  std::vector<Triangle> triangles;
  std::vector<bool> inner_triangle; // all three vertices interior: the basis is complete there
};

// (2m) x (2m) unit squares on [-m, m]^2, each split along its diagonal (ccw triangles); interior
// vertices moved by up to `jitter` in each coordinate (deterministic).
template <class P = Point>
Mesh<P> make_grid(int m, double jitter, unsigned seed = 3)
{
  Mesh<P> mesh;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  const int k = 2 * m + 1;
  std::vector<bool> interior;
  for(int i = 0; i < k; ++i)
    for(int j = 0; j < k; ++j) {
      const bool in = i > 0 && j > 0 && i < k - 1 && j < k - 1;
      double x = i - m, y = j - m;
      if(in && jitter > 0) {
        x += u(rng);
        y += u(rng);
      }
      mesh.vertices.push_back(P(x, y));
      interior.push_back(in);
    }
  auto id = [k](int i, int j) { return std::size_t(i * k + j); };
  for(int i = 0; i + 1 < k; ++i)
    for(int j = 0; j + 1 < k; ++j) {
      const std::size_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if((i + j) % 2 == 0) {
        mesh.triangles.push_back({a, b, c});
        mesh.triangles.push_back({a, c, d});
      } else {
        mesh.triangles.push_back({a, b, d});
        mesh.triangles.push_back({b, c, d});
      }
    }
  for(const Triangle& t : mesh.triangles)
    mesh.inner_triangle.push_back(interior[t[0]] && interior[t[1]] && interior[t[2]]);
  return mesh;
}

// The worked example of §4.7.
template <class P = Point>
Mesh<P> worked_example_mesh()
{
  Mesh<P> mesh;
  mesh.vertices = {P(0, 0), P(1, 0), P(1, 1), P(0, 1)};
  mesh.triangles = {Triangle{0, 1, 2}, Triangle{0, 2, 3}};
  mesh.inner_triangle = {false, false};
  return mesh;
}

template <class P = Point>
std::vector<std::vector<P>> worked_example_clouds()
{
  return {{P(0, 0), P(-0.06, 0.03), P(0.02, -0.07)},
          {P(1, 0), P(1.05, 0.04), P(0.97, -0.05)},
          {P(1, 1), P(1.04, 1.06), P(0.95, 1.03)},
          {P(0, 1), P(-0.05, 0.96), P(0.03, 1.07)}};
}

template <class S>
std::vector<std::vector<typename S::Point_2>> clouds_of(const S& s)
{
  std::vector<std::vector<typename S::Point_2>> c;
  for(std::size_t v = 0; v < s.number_of_vertices(); ++v)
    c.push_back(s.knot_cloud(v));
  return c;
}

template <class S>
ms_test::Exact_dms_basis exact_of(const S& s)
{
  return ms_test::Exact_dms_basis::from_clouds(clouds_of(s), s.triangles(), s.degree());
}

// A random point of triangle t: barycentric coordinates uniform; with band > 0 the smallest one is
// forced into [0, band] (a point near an edge), with corner = true two of them (near a vertex), so
// that the point falls into the thin bands outside every Omega_I.
template <class S>
Point random_point_in(const S& s, std::size_t t, std::mt19937& rng, double band = -1, bool corner = false)
{
  std::uniform_real_distribution<double> u(0, 1);
  double l[3] = {u(rng), u(rng), u(rng)};
  if(band > 0) {
    const int m = std::uniform_int_distribution<int>(0, 2)(rng);
    for(int k = 0; k < 3; ++k)
      if(corner ? k != m : k == m)
        l[k] = 0;
  }
  const double sum = l[0] + l[1] + l[2];
  for(double& v : l)
    v /= sum;
  if(band > 0)
    for(double& v : l)
      if(v == 0)
        v = band * u(rng);
  const double sum2 = l[0] + l[1] + l[2];
  const auto& T = s.triangles()[t];
  const auto& V = s.vertices();
  const double x = (l[0] * V[T[0]].x() + l[1] * V[T[1]].x() + l[2] * V[T[2]].x()) / sum2;
  const double y = (l[0] * V[T[0]].y() + l[1] * V[T[1]].y() + l[2] * V[T[2]].y()) / sum2;
  return Point(x, y);
}

std::vector<std::size_t> inner_triangles(const Mesh<Point>& mesh)
{
  std::vector<std::size_t> out;
  for(std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if(mesh.inner_triangle[t])
      out.push_back(t);
  return out;
}

// Sample points in the complete region: some random, some in the bands near edges and vertices
// (outside every Omega_I, so the full recurrence is used), and the interior vertices themselves.
std::vector<Point> complete_region_points(const Spline& s, const Mesh<Point>& mesh, int count,
                                          unsigned seed, bool with_vertices = true)
{
  std::mt19937 rng(seed);
  const std::vector<std::size_t> inner = inner_triangles(mesh);
  std::vector<Point> pts;
  for(int i = 0; i < count; ++i) {
    const std::size_t t = inner[rng() % inner.size()];
    // half uniform, a quarter near edges, a quarter near vertices
    const double band = (i % 2 == 0) ? -1.0 : 0.01;
    pts.push_back(random_point_in(s, t, rng, band, i % 4 == 3));
  }
  if(with_vertices)
    for(std::size_t t : inner)
      for(std::size_t v : mesh.triangles[t])
        if(std::find(pts.begin(), pts.end(), mesh.vertices[v]) == pts.end())
          pts.push_back(mesh.vertices[v]);
  return pts;
}

bool in_some_inner_region(const Spline& s, const Point& x)
{
  for(std::size_t t = 0; t < s.number_of_triangles(); ++t)
    if(s.in_inner_region(t, x))
      return true;
  return false;
}

double seg_distance(const Point& p, const Point& a, const Point& b)
{
  const double bx = b.x() - a.x(), by = b.y() - a.y(), px = p.x() - a.x(), py = p.y() - a.y();
  const double l2 = bx * bx + by * by;
  double t = l2 > 0 ? (px * bx + py * by) / l2 : 0;
  t = std::max(0.0, std::min(1.0, t));
  return std::hypot(px - t * bx, py - t * by);
}

// Distance from x to the nearest segment between two knots of one triangle's clouds (a superset
// of all knot lines: every V^I_beta lies in the clouds of I), skipping the segment (skip_a, skip_b).
double knot_line_distance(const Spline& s, const Point& x, const Point* skip_a = nullptr,
                          const Point* skip_b = nullptr)
{
  double d = std::numeric_limits<double>::infinity();
  for(std::size_t t = 0; t < s.number_of_triangles(); ++t) {
    std::vector<Point> knots;
    for(std::size_t v : s.triangles()[t])
      for(const Point& p : s.knot_cloud(v))
        knots.push_back(p);
    for(std::size_t i = 0; i < knots.size(); ++i)
      for(std::size_t j = i + 1; j < knots.size(); ++j) {
        if(skip_a && ((knots[i] == *skip_a && knots[j] == *skip_b) || (knots[i] == *skip_b && knots[j] == *skip_a)))
          continue;
        d = std::min(d, seg_distance(x, knots[i], knots[j]));
      }
  }
  return d;
}

// Points of the complete region at distance > min_distance from every knot line.
std::vector<Point> smooth_points(const Spline& s, const Mesh<Point>& mesh, int count, unsigned seed,
                                 double min_distance)
{
  std::vector<Point> out;
  for(const Point& p : complete_region_points(s, mesh, 4 * count, seed, false)) {
    if(int(out.size()) == count)
      break;
    if(knot_line_distance(s, p) > min_distance)
      out.push_back(p);
  }
  return out;
}

std::vector<Value1> random_controls(std::size_t count, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Value1> c(count);
  for(Value1& v : c)
    v[0] = u(rng);
  return c;
}

std::map<std::size_t, double> basis_map(const Spline& s, const Point& x, int order = 0,
                                        std::vector<Spline::Basis_value>* raw = nullptr)
{
  std::vector<Spline::Basis_value> out;
  s.basis_functions(x, out, order);
  std::map<std::size_t, double> m;
  for(const auto& b : out)
    m[b.index] = b.value;
  if(raw)
    *raw = out;
  return m;
}

// Blossom (polar form) of the monomial x^a y^b as a polynomial of degree n: the symmetric
// multi-affine average over the ways to pick a arguments for x and b arguments for y.
template <class NT>
struct Monomial_blossom_nt
{
  int a, b, n;
  template <class PointList, class GetX, class GetY>
  NT eval(const PointList& U, GetX gx, GetY gy) const
  {
    // f[i][j]: sum over disjoint subsets A (|A|=i), B (|B|=j) of the arguments seen so far
    std::vector<std::vector<NT>> f(a + 1, std::vector<NT>(b + 1, NT(0)));
    f[0][0] = NT(1);
    for(const auto& u : U)
      for(int i = a; i >= 0; --i)
        for(int j = b; j >= 0; --j) {
          if(i > 0)
            f[i][j] = f[i][j] + gx(u) * f[i - 1][j];
          if(j > 0)
            f[i][j] = f[i][j] + gy(u) * f[i][j - 1];
        }
    // number of (A,B) pairs: n! / (a! b! (n-a-b)!)
    double count = 1;
    for(int k = 1; k <= n; ++k)
      count *= k;
    for(int k = 1; k <= a; ++k)
      count /= k;
    for(int k = 1; k <= b; ++k)
      count /= k;
    for(int k = 1; k <= n - a - b; ++k)
      count /= k;
    return f[a][b] / NT(count);
  }
};

template <class S>
struct Monomial_blossom
{
  int a, b, n;
  typename S::Value operator()(const std::vector<typename S::Point_2>& U) const
  {
    EXPECT_EQ(int(U.size()), n) << "blossom called with the wrong number of arguments";
    typename S::Value v = S::Value::Zero();
    v[0] = Monomial_blossom_nt<double>{a, b, n}.eval(
      U, [](const typename S::Point_2& p) { return CGAL::to_double(p.x()); },
      [](const typename S::Point_2& p) { return CGAL::to_double(p.y()); });
    return v;
  }
};

double monomial(int a, int b, double x, double y) { return std::pow(x, a) * std::pow(y, b); }
// d^(i+j)/dx^i dy^j of x^a y^b
double monomial_derivative(int a, int b, int i, int j, double x, double y)
{
  if(i > a || j > b)
    return 0;
  double c = 1;
  for(int k = 0; k < i; ++k)
    c *= a - k;
  for(int k = 0; k < j; ++k)
    c *= b - k;
  return c * std::pow(x, a - i) * std::pow(y, b - j);
}

std::vector<std::pair<int, int>> monomials(int n)
{
  std::vector<std::pair<int, int>> out;
  for(int s = 0; s <= n; ++s)
    for(int a = 0; a <= s; ++a)
      out.push_back({a, s - a});
  return out;
}

Spline grid_spline(int n, const Mesh<Point>& mesh)
{
  return Spline(mesh.vertices, mesh.triangles, n);
}

// =============================================================================================
// Basis: partition of unity, non-negativity, local support, agreement with the exact reference

// Sum N = 1 where the basis is complete; every N >= 0; every non-zero N^I_beta(x) has x in
// conv(V^I_beta); on Omega_I only triangle I's functions are non-zero. Tolerances: the accuracy
// of basis values required by issue #2 (1e-12 for n <= 3, 1e-10 for n = 4).
TEST(Basis, PartitionOfUnityNonNegativityLocalSupport)
{
  const Mesh<Point> mesh = make_grid(2, 0.15);
  for(int n = 1; n <= 4; ++n) {
    const Spline s = grid_spline(n, mesh);
    const ms_test::Exact_dms_basis ex = exact_of(s);
    const double tol = 1e-13; // ALGORITHMS.md 11 (one-knot-per-cloud W rule, extended precision)
    double worst_pu = 0, most_negative = 0;
    int full_points = 0, omega_points = 0;
    for(const Point& x : complete_region_points(s, mesh, 60, 10 + n)) {
      std::vector<Spline::Basis_value> raw;
      const std::map<std::size_t, double> N = basis_map(s, x, 0, &raw);
      EXPECT_EQ(raw.size(), N.size()) << "basis_functions returned an index twice";
      double sum = 0;
      for(const auto& kv : N) {
        ASSERT_LT(kv.first, s.number_of_basis_functions());
        sum += kv.second;
        most_negative = std::min(most_negative, kv.second);
        EXPECT_GE(kv.second, -tol);
        const auto fb = s.basis_function_of(kv.first);
        if(kv.second != 0) { // support of N^I_beta is conv(V^I_beta) (exact test)
          EXPECT_TRUE(ms_test::in_convex_hull(exact_point(x), ex.knot_set(fb.first, fb.second)))
            << "n=" << n << " basis " << kv.first << " non-zero outside conv(V) at " << x;
        }
      }
      worst_pu = std::max(worst_pu, std::abs(sum - 1));
      EXPECT_NEAR(sum, 1.0, tol) << "n=" << n << " x=" << x;
      bool in_omega = false;
      for(std::size_t t = 0; t < s.number_of_triangles(); ++t)
        if(s.in_inner_region(t, x)) {
          in_omega = true;
          for(const auto& kv : N) // locality: only I's functions on Omega_I
            if(s.basis_function_of(kv.first).first != t) {
              EXPECT_EQ(kv.second, 0.0) << "foreign function " << kv.first << " on Omega_" << t;
            }
        }
      (in_omega ? omega_points : full_points)++;
    }
    // both evaluation regimes were exercised
    EXPECT_GE(omega_points, 10) << "n=" << n;
    EXPECT_GE(full_points, 10) << "n=" << n;
    measure(deg_str(n) + "max |sum N - 1| (complete region)", worst_pu);
    measure(deg_str(n) + "most negative basis value", -most_negative);
  }
}

// A single basis function evaluated away from its support is exactly zero, and basis_function
// agrees with basis_functions.
TEST(Basis, LocalSupportOfSingleFunctions)
{
  const Mesh<Point> mesh = make_grid(2, 0.15);
  for(int n = 1; n <= 4; ++n) {
    const Spline s = grid_spline(n, mesh);
    const ms_test::Exact_dms_basis ex = exact_of(s);
    std::mt19937 rng(40 + n);
    int outside_checked = 0;
    for(const Point& x : complete_region_points(s, mesh, 6, 50 + n, false)) {
      const std::map<std::size_t, double> N = basis_map(s, x);
      for(std::size_t idx = 0; idx < s.number_of_basis_functions(); idx += 1 + rng() % 5) {
        const double v = s.basis_function(idx, x);
        const auto it = N.find(idx);
        EXPECT_NEAR(v, it == N.end() ? 0.0 : it->second, 1e-14) << "n=" << n << " index " << idx;
        const auto fb = s.basis_function_of(idx);
        if(!ms_test::in_convex_hull(exact_point(x), ex.knot_set(fb.first, fb.second))) {
          EXPECT_EQ(v, 0.0);
          ++outside_checked;
        }
      }
    }
    EXPECT_GT(outside_checked, 20);
  }
}

// Reference self-checks in exact arithmetic: the Micchelli recurrence does not depend on W (two
// naive rules agree exactly), Sum N = 1 exactly, Sum D_y N = 0 exactly, and blossom control
// points reproduce x^a y^b exactly (this validates the reference before it judges anything).
TEST(Basis, ExactReferenceIdentities)
{
  const Mesh<Point> mesh = make_grid(2, 0.15);
  for(int n = 1; n <= 4; ++n) {
    const Spline s = grid_spline(n, mesh);
    const ms_test::Exact_dms_basis ex = exact_of(s);
    const std::vector<Point> pts = smooth_points(s, mesh, n <= 2 ? 4 : 2, 70 + n, 1e-6);
    ASSERT_FALSE(pts.empty());
    const Qpoint y = exact_point(0.375, -1.25);
    for(const Point& xp : pts) {
      const Qpoint x = exact_point(xp);
      Q sum(0), dsum(0), rep(0);
      const int a = n / 2, b = n - n / 2; // x^a y^b, total degree n
      for(std::size_t I = 0; I < ex.triangles().size(); ++I)
        for(const Multi_index& beta : ms_test::Exact_dms_basis::multi_indices(n)) {
          std::vector<Qpoint> V = ex.knot_set(I, beta);
          bool near = false; // conv(V) is within 1 of x (cheap exact-free prefilter)
          for(const Qpoint& v : V)
            near = near || (CGAL::abs(v.x - x.x) < Q(1.5) && CGAL::abs(v.y - x.y) < Q(1.5));
          if(!near)
            continue;
          const Q v1 = ex.basis(I, beta, x, ms_test::W_rule::first);
          const Q v2 = ex.basis(I, beta, x, ms_test::W_rule::last);
          EXPECT_TRUE(v1 == v2) << "W dependence, n=" << n;
          sum += v1;
          dsum += ex.basis_derivative(I, beta, x, {y});
          const std::vector<Qpoint> U = ex.blossom_arguments(I, beta);
          rep += v1 * Monomial_blossom_nt<Q>{a, b, n}.eval(U, [](const Qpoint& p) { return p.x; },
                                                             [](const Qpoint& p) { return p.y; });
        }
      EXPECT_TRUE(sum == Q(1)) << "exact partition of unity fails, n=" << n;
      EXPECT_TRUE(CGAL::is_zero(dsum)) << "exact derivative of the partition of unity, n=" << n;
      Q p(1);
      for(int k = 0; k < a; ++k)
        p *= x.x;
      for(int k = 0; k < b; ++k)
        p *= x.y;
      EXPECT_TRUE(rep == p) << "exact polynomial reproduction fails, n=" << n;
    }
  }
}

// The full recurrence (basis_functions and basis_function) equals the exact reference: within
// 1e-12 for n <= 3, 1e-10 for n = 4; also at interior vertices and on points near knot lines.
TEST(Basis, FullRecurrenceMatchesExactReference)
{
  const Mesh<Point> mesh = make_grid(2, 0.15);
  for(int n = 1; n <= 4; ++n) {
    const Spline s = grid_spline(n, mesh);
    const ms_test::Exact_dms_basis ex = exact_of(s);
    const double tol = n <= 3 ? 1e-12 : 1e-10;
    std::vector<Point> pts = complete_region_points(s, mesh, 40, 90 + n, false);
    pts.push_back(mesh.vertices[12]); // the centre vertex (a knot of every incident simplex spline)
    double worst = 0;
    int compared = 0;
    for(const Point& x : pts) {
      const Qpoint qx = exact_point(x);
      const std::map<std::size_t, double> N = basis_map(s, x);
      std::map<std::size_t, double> reference;
      for(std::size_t I = 0; I < s.number_of_triangles(); ++I) {
        // candidate triangles: those whose clouds' bounding box contains x (support = conv(V))
        double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
        for(std::size_t v : s.triangles()[I])
          for(const Point& p : s.knot_cloud(v)) {
            xmin = std::min(xmin, p.x()); xmax = std::max(xmax, p.x());
            ymin = std::min(ymin, p.y()); ymax = std::max(ymax, p.y());
          }
        if(x.x() < xmin || x.x() > xmax || x.y() < ymin || x.y() > ymax)
          continue;
        for(const Multi_index& beta : ms_test::Exact_dms_basis::multi_indices(n))
          reference[s.basis_index(I, beta)] = CGAL::to_double(ex.basis(I, beta, qx));
      }
      for(const auto& kv : N)
        EXPECT_TRUE(reference.count(kv.first) || kv.second == 0)
          << "non-zero value for a function whose support does not reach x";
      for(const auto& kv : reference) {
        const auto it = N.find(kv.first);
        const double got = it == N.end() ? 0.0 : it->second;
        worst = std::max(worst, std::abs(got - kv.second));
        EXPECT_NEAR(got, kv.second, tol) << "n=" << n << " x=" << x << " basis " << kv.first;
        ++compared;
      }
    }
    EXPECT_GT(compared, 50);
    measure(deg_str(n) + "max |full recurrence - exact| (basis values)", worst);
  }
}

// The fast path (B-patch on Omega_I) gives the exact basis values: with control points e_k, the
// B-patch of triangle I is N_k on Omega_I; evaluate() (which picks the B-patch there) agrees.
TEST(Basis, FastPathMatchesExactReference)
{
  const Mesh<Point> mesh = make_grid(2, 0.15);
  for(int n = 1; n <= 4; ++n) {
    Spline s = grid_spline(n, mesh);
    const ms_test::Exact_dms_basis ex = exact_of(s);
    const double tol = n <= 3 ? 1e-12 : 1e-10;
    std::mt19937 rng(110 + n);
    double worst = 0, worst_eval = 0;
    int points = 0;
    for(std::size_t I : inner_triangles(mesh)) {
      if(points >= (n <= 2 ? 8 : 4))
        break;
      const Point x = random_point_in(s, I, rng);
      const Qpoint qx = exact_point(x);
      EXPECT_EQ(s.in_inner_region(I, x), ex.in_inner_region(I, qx)) << "Omega_I membership";
      if(!ex.in_inner_region(I, qx))
        continue;
      ++points;
      std::vector<Value1> c(s.number_of_basis_functions(), Value1::Zero());
      for(const Multi_index& beta : ms_test::Exact_dms_basis::multi_indices(n)) {
        const std::size_t k = s.basis_index(I, beta);
        std::fill(c.begin(), c.end(), Value1::Zero());
        c[k][0] = 1;
        s.set_control_points(c);
        const double exact = CGAL::to_double(ex.basis(I, beta, qx));
        const double fast = s.evaluate_b_patch(I, x).value[0];
        const double auto_path = s.evaluate(x).value[0];
        worst = std::max(worst, std::abs(fast - exact));
        worst_eval = std::max(worst_eval, std::abs(auto_path - exact));
        EXPECT_NEAR(fast, exact, tol) << "n=" << n << " triangle " << I;
        EXPECT_NEAR(auto_path, exact, tol) << "n=" << n << " triangle " << I;
      }
    }
    EXPECT_GE(points, 2);
    measure(deg_str(n) + "max |B-patch - exact| (basis values on Omega_I)", worst);
    measure(deg_str(n) + "max |evaluate() - exact| (basis values on Omega_I)", worst_eval);
  }
}

// evaluate() of a spline with random control points equals the exact sum of c_k N_k(x) at points
// of every triangle (boundary triangles and the bands outside Omega_I included): the choice between
// B-patch and full recurrence never changes the value.
TEST(Basis, EvaluateMatchesExactSplineEverywhere)
{
  const Mesh<Point> mesh = make_grid(2, 0.15);
  for(int n = 1; n <= 4; ++n) {
    Spline s = grid_spline(n, mesh);
    const ms_test::Exact_dms_basis ex = exact_of(s);
    const std::vector<Value1> c = random_controls(s.number_of_basis_functions(), 115 + n);
    s.set_control_points(c);
    const double tol = n <= 3 ? 1e-12 : 1e-10;
    std::mt19937 rng(116 + n);
    double worst = 0;
    int omega = 0, full = 0;
    for(std::size_t t = 0; t < s.number_of_triangles(); ++t)
      for(int i = 0; i < 2; ++i) {
        const Point x = random_point_in(s, t, rng, i == 0 ? -1.0 : 0.01);
        ASSERT_EQ(s.locate(x), std::optional<std::size_t>(t));
        const Qpoint qx = exact_point(x);
        (ex.in_inner_region(t, qx) ? omega : full)++;
        EXPECT_EQ(s.in_inner_region(t, x), ex.in_inner_region(t, qx)) << "Omega_" << t << " membership of " << x;
        Q F(0);
        for(std::size_t J = 0; J < s.number_of_triangles(); ++J) {
          bool shares_vertex = false; // supports reach x only from triangles sharing a vertex with t
          for(std::size_t v : s.triangles()[J])
            for(std::size_t w : s.triangles()[t])
              shares_vertex = shares_vertex || v == w;
          if(!shares_vertex)
            continue;
          for(const Multi_index& beta : ms_test::Exact_dms_basis::multi_indices(n))
            F += Q(c[s.basis_index(J, beta)][0]) * ex.basis(J, beta, qx);
        }
        const double got = s.evaluate(x).value[0];
        worst = std::max(worst, std::abs(got - CGAL::to_double(F)));
        EXPECT_NEAR(got, CGAL::to_double(F), tol) << "n=" << n << " triangle " << t << " x=" << x;
      }
    EXPECT_GE(omega, 10);
    EXPECT_GE(full, 10);
    measure(deg_str(n) + "max |evaluate() - exact spline| (all triangles)", worst);
  }
}

// evaluate() outside the inner regions splits the full recurrence (B-patch intermediates times
// two-cloud simplex splines per edge, Triangular_bspline_2.h "fast evaluation"). Many random points
// in the edge and vertex bands of every triangle: the value equals the exact spline, the jets equal
// evaluate_full()'s (relative to the condition sum_k |c_k| |D N_k(x)|), evaluate(t, barycentric)
// agrees, and after a write through control_point() (which drops the Bezier form) both paths
// still agree with the full recurrence.
TEST(Basis, BandEvaluationMatchesExactAndFullRecurrence)
{
  const Mesh<Point> mesh = make_grid(2, 0.15);
  for(int n = 1; n <= 4; ++n) {
    Spline s = grid_spline(n, mesh);
    const ms_test::Exact_dms_basis ex = exact_of(s);
    const std::vector<Value1> c = random_controls(s.number_of_basis_functions(), 315 + n);
    s.set_control_points(c);
    const double tol = n <= 3 ? 1e-12 : 1e-10;
    std::mt19937 rng(316 + n);
    double worst = 0, worst_jet = 0, worst_bary = 0;
    int band_points = 0;
    for(std::size_t t = 0; t < s.number_of_triangles(); ++t)
      for(int i = 0; i < 8; ++i) {
        const Point x = random_point_in(s, t, rng, i % 2 == 0 ? 0.01 : 0.03, i % 4 >= 2);
        if(s.locate(x) != std::optional<std::size_t>(t) || s.in_inner_region(t, x))
          continue;
        ++band_points;
        const Spline::Jet J = s.evaluate(x, 2);
        const Spline::Jet R = s.evaluate_full(x, 2);
        EXPECT_NEAR(J.value[0], R.value[0], tol) << "n=" << n << " triangle " << t << " x=" << x;
        if(i == 0 || i == 2) { // against the exact spline (the slow part of the test), edge and vertex bands
          const Qpoint qx = exact_point(x);
          Q F(0);
          for(std::size_t K = 0; K < s.number_of_triangles(); ++K) {
            bool shares_vertex = false;
            for(std::size_t v : s.triangles()[K])
              for(std::size_t w : s.triangles()[t])
                shares_vertex = shares_vertex || v == w;
            if(!shares_vertex)
              continue;
            for(const Multi_index& beta : ms_test::Exact_dms_basis::multi_indices(n))
              F += Q(c[s.basis_index(K, beta)][0]) * ex.basis(K, beta, qx);
          }
          worst = std::max(worst, std::abs(J.value[0] - CGAL::to_double(F)));
          EXPECT_NEAR(J.value[0], CGAL::to_double(F), tol) << "n=" << n << " triangle " << t << " x=" << x;
        }
        std::vector<Spline::Basis_value> B;
        s.basis_functions(x, B, 2);
        double cond1 = 1, cond2 = 1;
        for(const auto& bv : B) {
          cond1 += std::abs(c[bv.index][0]) * (std::abs(bv.dx) + std::abs(bv.dy));
          cond2 += std::abs(c[bv.index][0]) * (std::abs(bv.dxx) + std::abs(bv.dxy) + std::abs(bv.dyy));
        }
        const double e1 = std::max(std::abs(J.dx[0] - R.dx[0]), std::abs(J.dy[0] - R.dy[0])) / cond1;
        const double e2 =
          std::max({std::abs(J.dxx[0] - R.dxx[0]), std::abs(J.dxy[0] - R.dxy[0]), std::abs(J.dyy[0] - R.dyy[0])}) / cond2;
        worst_jet = std::max({worst_jet, e1, e2});
        EXPECT_LE(e1, 1e-12) << "n=" << n << " triangle " << t << " x=" << x;
        EXPECT_LE(e2, 1e-12) << "n=" << n << " triangle " << t << " x=" << x;
        const Spline::Jet J1 = s.evaluate(x, 1);
        EXPECT_EQ(J1.value[0], J.value[0]);
        EXPECT_EQ(J1.dxx[0], 0.0);
        // the same point from (triangle, barycentric coordinates)
        const Triangle& T = s.triangles()[t];
        const Point &a = s.vertices()[T[0]], &b = s.vertices()[T[1]], &cc = s.vertices()[T[2]];
        const double D = CGAL::to_double(CGAL::area(a, b, cc));
        const double l0 = CGAL::to_double(CGAL::area(x, b, cc)) / D, l1 = CGAL::to_double(CGAL::area(a, x, cc)) / D;
        const Spline::Jet Jb = s.evaluate(t, std::array<double, 3>{l0, l1, 1 - l0 - l1}, 1);
        worst_bary = std::max(worst_bary, std::abs(Jb.value[0] - J.value[0]));
        EXPECT_NEAR(Jb.value[0], J.value[0], 1e-10) << "n=" << n << " triangle " << t;
      }
    EXPECT_GE(band_points, int(s.number_of_triangles()) * 3);
    measure(deg_str(n) + "band points: max |evaluate() - exact spline|", worst);
    measure(deg_str(n) + "band points: max jet difference to evaluate_full (rel. to cond.)", worst_jet);
    measure(deg_str(n) + "band points: max |evaluate(t, bary) - evaluate(x)|", worst_bary);
    // control_point(): evaluate() falls back to the B-patch recurrence on Omega and stays exact
    s.control_point(0, ms_test::Exact_dms_basis::multi_indices(n)[0])[0] += 0.5;
    for(std::size_t t = 0; t < s.number_of_triangles(); ++t)
      for(int i = 0; i < 2; ++i) {
        const Point x = random_point_in(s, t, rng, i == 0 ? -1.0 : 0.01);
        EXPECT_NEAR(s.evaluate(x).value[0], s.evaluate_full(x).value[0], tol) << "after control_point(), n=" << n;
      }
  }
}

// Degree-0 half-open indicators partition the domain: every point (also exactly on edges and at
// vertices) lies in exactly one half-open triangle, and locate() returns that triangle.
TEST(Basis, HalfOpenTrianglesPartitionAndLocate)
{
  const Mesh<Point> mesh = make_grid(2, 0.0); // integer vertices: k/2 points lie exactly on edges
  const Spline s = grid_spline(1, mesh);
  std::vector<Point> pts;
  for(int i = -4; i <= 4; ++i)
    for(int j = -4; j <= 4; ++j)
      pts.push_back(Point(i / 2.0, j / 2.0)); // vertices, edge midpoints, diagonal midpoints
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2, 2);
  for(int i = 0; i < 50; ++i)
    pts.push_back(Point(u(rng), u(rng)));
  int found = 0;
  for(const Point& x : pts) {
    int count = 0;
    std::size_t which = 0;
    for(std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const Triangle& T = mesh.triangles[t];
      if(ms_test::in_half_open_triangle(exact_point(x), exact_point(mesh.vertices[T[0]]),
                                        exact_point(mesh.vertices[T[1]]), exact_point(mesh.vertices[T[2]]))) {
        ++count;
        which = t;
      }
    }
    const bool on_domain_boundary = std::abs(x.x()) == 2 || std::abs(x.y()) == 2;
    if(!on_domain_boundary) {
      EXPECT_EQ(count, 1) << "x=" << x;
    }
    EXPECT_LE(count, 1);
    const std::optional<std::size_t> loc = s.locate(x);
    if(count == 1) {
      ++found;
      ASSERT_TRUE(bool(loc)) << "x=" << x;
      EXPECT_EQ(*loc, which) << "x=" << x;
    } else {
      EXPECT_FALSE(bool(loc)) << "x=" << x << " is in no half-open triangle";
    }
  }
  EXPECT_GT(found, 80);
}

// Polynomial reproduction: blossom control points P(U^I_beta) reproduce every monomial x^a y^b,
// a+b <= n, within 1e-10 through evaluate(), evaluate_full() and the B-patch of the triangle
// (the B-patch everywhere, §4.5 polar-form view); the control points are the blossom values.
TEST(Basis, PolynomialReproduction)
{
  const Mesh<Point> mesh = make_grid(2, 0.15);
  for(int n = 1; n <= 4; ++n) {
    Spline s = grid_spline(n, mesh);
    const ms_test::Exact_dms_basis ex = exact_of(s);
    const std::vector<Point> pts = complete_region_points(s, mesh, 24, 130 + n);
    std::mt19937 rng(140 + n);
    double worst_eval = 0, worst_full = 0, worst_patch = 0;
    for(const auto& mono : monomials(n)) {
      const int a = mono.first, b = mono.second;
      s.set_control_points_from_blossom(Monomial_blossom<Spline>{a, b, n});
      // control points are the blossom values at U^I_beta (checked on a few functions)
      for(std::size_t idx = 0; idx < s.number_of_basis_functions(); idx += 7) {
        const auto fb = s.basis_function_of(idx);
        const std::vector<Point> U = s.blossom_arguments(fb.first, fb.second);
        const std::vector<Qpoint> Uq = ex.blossom_arguments(fb.first, fb.second);
        ASSERT_EQ(U.size(), Uq.size());
        for(std::size_t k = 0; k < U.size(); ++k)
          EXPECT_TRUE(exact_point(U[k]).x == Uq[k].x && exact_point(U[k]).y == Uq[k].y)
            << "blossom arguments differ from U^I_beta";
        const Monomial_blossom<Spline> P{a, b, n};
        EXPECT_NEAR(s.control_points()[idx][0], P(U)[0], 1e-15);
      }
      for(const Point& x : pts) {
        const double p = monomial(a, b, x.x(), x.y());
        const double e1 = std::abs(s.evaluate(x).value[0] - p);
        const double e2 = std::abs(s.evaluate_full(x).value[0] - p);
        worst_eval = std::max(worst_eval, e1);
        worst_full = std::max(worst_full, e2);
        EXPECT_LE(e1, 1e-10) << "n=" << n << " x^" << a << " y^" << b << " at " << x;
        EXPECT_LE(e2, 1e-10) << "n=" << n << " x^" << a << " y^" << b << " at " << x;
      }
      for(int i = 0; i < 20; ++i) { // B-patch of blossom control points = p everywhere
        const std::size_t t = rng() % s.number_of_triangles();
        std::uniform_real_distribution<double> u(-1.5, 1.5);
        const Point x(u(rng), u(rng));
        const double e = std::abs(s.evaluate_b_patch(t, x).value[0] - monomial(a, b, x.x(), x.y()));
        worst_patch = std::max(worst_patch, e);
        EXPECT_LE(e, 1e-10) << "n=" << n << " triangle " << t;
      }
    }
    measure(deg_str(n) + "polynomial reproduction, evaluate()", worst_eval);
    measure(deg_str(n) + "polynomial reproduction, evaluate_full()", worst_full);
    measure(deg_str(n) + "polynomial reproduction, B-patch anywhere", worst_patch);
  }
}

// =============================================================================================
// Worked example of §4.7

struct Printed_value
{
  std::size_t triangle;
  Multi_index beta;
  double value;
};

struct Printed_point
{
  double x, y;
  bool in_omega0, in_omega1;
  double sum;
  std::vector<Printed_value> values;
};

std::vector<Printed_point> printed_worked_example()
{
  return {
    {0.7, 0.25, true, false, 1.0,
     {{0, {0, 0, 2}, 0.058962264150933}, {0, {0, 1, 1}, 0.218159443302818}, {0, {0, 2, 0}, 0.200495049504948},
      {0, {1, 0, 1}, 0.149811320754717}, {0, {1, 1, 0}, 0.287666261909210}, {0, {2, 0, 0}, 0.084905660377359}}},
    {0.3, 0.7, false, true, 1.0,
     {{1, {0, 0, 2}, 0.158415841584153}, {1, {0, 1, 1}, 0.246190022848421}, {1, {0, 2, 0}, 0.086538461538478},
      {1, {1, 0, 1}, 0.225312850872717}, {1, {1, 1, 0}, 0.190759318001586}, {1, {2, 0, 0}, 0.092783505154639}}},
    {0.52, 0.49, false, false, 1.0,
     {{0, {0, 0, 2}, 0.226509433962257}, {0, {0, 1, 1}, 0.033894545114861}, {0, {0, 2, 0}, 0.000891089108906},
      {0, {1, 0, 1}, 0.472939622641509}, {0, {1, 1, 0}, 0.048406818606390}, {0, {2, 0, 0}, 0.205833436099807},
      {1, {2, 0, 0}, 0.011525054466231}}},
    {0.5, 0.03, false, false, 0.978927705095392, {}},
  };
}

template <class K>
void check_worked_example(double* worst_exact, double* worst_printed)
{
  typedef CGAL::Triangular_bspline_2<K, 1> S;
  typedef typename S::Point_2 P;
  const Mesh<P> mesh = worked_example_mesh<P>();
  S s(mesh.vertices, mesh.triangles, 2, worked_example_clouds<P>());
  ASSERT_EQ(s.number_of_basis_functions(), 12u);
  const ms_test::Exact_dms_basis ex = exact_of(s);
  for(const Printed_point& pp : printed_worked_example()) {
    const P x(pp.x, pp.y);
    const Qpoint qx = exact_point(pp.x, pp.y);
    EXPECT_EQ(s.in_inner_region(0, x), pp.in_omega0) << pp.x << "," << pp.y;
    EXPECT_EQ(s.in_inner_region(1, x), pp.in_omega1) << pp.x << "," << pp.y;
    std::vector<typename S::Basis_value> out;
    s.basis_functions(x, out);
    std::map<std::size_t, double> N;
    for(const auto& b : out)
      N[b.index] = b.value;
    double sum = 0;
    Q exact_sum(0);
    for(std::size_t I = 0; I < 2; ++I)
      for(const Multi_index& beta : ms_test::Exact_dms_basis::multi_indices(2)) {
        const std::size_t k = s.basis_index(I, beta);
        const double got = N.count(k) ? N[k] : 0.0;
        const Q e = ex.basis(I, beta, qx);
        exact_sum += e;
        sum += got;
        *worst_exact = std::max(*worst_exact, std::abs(got - CGAL::to_double(e)));
        EXPECT_NEAR(got, CGAL::to_double(e), 1e-12) << "N[I" << I << "] at " << pp.x << "," << pp.y;
        EXPECT_NEAR(s.basis_function(k, x), CGAL::to_double(e), 1e-12);
        double printed = 0;
        for(const Printed_value& v : pp.values)
          if(v.triangle == I && v.beta == beta)
            printed = v.value;
        if(!pp.values.empty()) { // the printed lists hold all non-zero values
          *worst_printed = std::max(*worst_printed, std::abs(got - printed));
          EXPECT_NEAR(got, printed, 1e-12) << "N[I" << I << "," << beta[0] << beta[1] << beta[2] << "]";
        }
      }
    EXPECT_NEAR(sum, pp.sum, 1e-12);
    EXPECT_NEAR(CGAL::to_double(exact_sum), pp.sum, 1e-13);
    // a spline with random control points: evaluate() (B-patch on Omega) = full = exact sum
    const std::vector<Value1> c1 = random_controls(12, 77);
    std::vector<typename S::Value> c(12);
    Q exact_F(0);
    for(std::size_t k = 0; k < 12; ++k) {
      c[k][0] = c1[k][0];
      const auto fb = s.basis_function_of(k);
      exact_F += Q(c1[k][0]) * ex.basis(fb.first, fb.second, qx);
    }
    s.set_control_points(c);
    EXPECT_NEAR(s.evaluate(x).value[0], CGAL::to_double(exact_F), 1e-12);
    EXPECT_NEAR(s.evaluate_full(x).value[0], CGAL::to_double(exact_F), 1e-12);
    if(pp.in_omega0) {
      EXPECT_NEAR(s.evaluate_b_patch(0, x).value[0], CGAL::to_double(exact_F), 1e-12);
    }
    if(pp.in_omega1) {
      EXPECT_NEAR(s.evaluate_b_patch(1, x).value[0], CGAL::to_double(exact_F), 1e-12);
    }
    EXPECT_EQ(s.locate(x), std::optional<std::size_t>(pp.x > pp.y ? 0 : 1));
  }
}

// The worked example of §4.7: values within 1e-12 of the exact rational ones and of the printed
// numbers, membership of Omega_I as printed, incomplete basis next to the boundary.
TEST(Worked_example, ValuesEpick)
{
  double we = 0, wp = 0;
  check_worked_example<Epick>(&we, &wp);
  measure("worked example: max |value - exact|", we);
  measure("worked example: max |value - printed|", wp);
}

// The same with Simple_cartesian<double>.
TEST(Worked_example, ValuesSimpleCartesian)
{
  double we = 0, wp = 0;
  check_worked_example<Sc>(&we, &wp);
  EXPECT_LE(we, 1e-12);
}

// =============================================================================================
// Configuration: automatic clouds satisfy §4.3, are deterministic; bad user clouds are rejected

// Automatic clouds: n+1 knots, first = the vertex, radii within [min_fraction, 1] * rho_v, every
// beta-triangle (|beta| <= n) positively oriented (exact), no three knots of a triangle collinear,
// Omega_I non-empty (its B-patch region contains a point); same seed => same clouds.
TEST(Configuration, AutomaticCloudsAreValidAndDeterministic)
{
  const Mesh<Point> mesh = make_grid(2, 0.15);
  for(int n = 1; n <= 4; ++n) {
    MS::Knot_cloud_options opt;
    const Spline s(mesh.vertices, mesh.triangles, n, opt);
    EXPECT_EQ(s.degree(), n);
    EXPECT_EQ(s.number_of_vertices(), mesh.vertices.size());
    EXPECT_EQ(s.number_of_triangles(), mesh.triangles.size());
    EXPECT_EQ(s.number_of_basis_functions(), mesh.triangles.size() * (n + 1) * (n + 2) / 2);
    const ms_test::Exact_dms_basis ex = exact_of(s);
    // rho_v = radius_factor * smallest inradius of the incident triangles
    std::vector<double> rho(mesh.vertices.size(), 1e300);
    for(const Triangle& T : mesh.triangles) {
      const Point &a = mesh.vertices[T[0]], &b = mesh.vertices[T[1]], &c = mesh.vertices[T[2]];
      const double area = std::abs(CGAL::to_double(CGAL::area(a, b, c)));
      const double per = std::sqrt(CGAL::squared_distance(a, b)) + std::sqrt(CGAL::squared_distance(b, c)) +
                         std::sqrt(CGAL::squared_distance(c, a));
      for(std::size_t v : T)
        rho[v] = std::min(rho[v], opt.radius_factor * 2 * area / per); // inradius = 2 area / perimeter
    }
    for(std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      const std::vector<Point>& c = s.knot_cloud(v);
      ASSERT_EQ(int(c.size()), n + 1);
      EXPECT_EQ(c[0], mesh.vertices[v]);
      for(int r = 1; r <= n; ++r) {
        const double d = std::sqrt(CGAL::squared_distance(c[r], c[0]));
        EXPECT_GE(d, opt.min_radius_fraction * rho[v] * (1 - 1e-9)) << "vertex " << v;
        EXPECT_LE(d, rho[v] * (1 + 1e-9)) << "vertex " << v;
      }
    }
    for(std::size_t I = 0; I < mesh.triangles.size(); ++I) {
      for(int k = 0; k <= n; ++k)
        for(const Multi_index& beta : ms_test::Exact_dms_basis::multi_indices(k)) {
          const auto t = ex.beta_triangle(I, beta);
          EXPECT_TRUE(CGAL::is_positive(ms_test::det(t[0], t[1], t[2]))) << "triangle " << I;
        }
      std::vector<Qpoint> all;
      for(std::size_t v : mesh.triangles[I])
        for(const Qpoint& p : ex.cloud(v))
          all.push_back(p);
      for(std::size_t i = 0; i < all.size(); ++i)
        for(std::size_t j = i + 1; j < all.size(); ++j)
          for(std::size_t k = j + 1; k < all.size(); ++k)
            EXPECT_FALSE(CGAL::is_zero(ms_test::det(all[i], all[j], all[k]))) << "collinear knots, triangle " << I;
      // the centroid of the triangle lies in Omega_I for such small clouds
      const Triangle& T = mesh.triangles[I];
      const Point g = CGAL::centroid(mesh.vertices[T[0]], mesh.vertices[T[1]], mesh.vertices[T[2]]);
      EXPECT_TRUE(ex.in_inner_region(I, exact_point(g)));
      EXPECT_TRUE(s.in_inner_region(I, g));
    }
    const Spline same(mesh.vertices, mesh.triangles, n, opt);
    MS::Knot_cloud_options other = opt;
    other.seed = 12345;
    const Spline different(mesh.vertices, mesh.triangles, n, other);
    bool all_same = true, all_equal_other = true;
    for(std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      all_same = all_same && same.knot_cloud(v) == s.knot_cloud(v);
      all_equal_other = all_equal_other && different.knot_cloud(v) == s.knot_cloud(v);
    }
    EXPECT_TRUE(all_same) << "knot clouds are not deterministic";
    EXPECT_FALSE(all_equal_other) << "the seed has no effect";
    // user clouds equal to the automatic ones give the same spline
    const Spline user(mesh.vertices, mesh.triangles, n, clouds_of(s));
    const Point x(0.1234, -0.0567);
    const auto N1 = basis_map(s, x), N2 = basis_map(user, x);
    EXPECT_EQ(N1, N2);
  }
}

// basis_index and basis_function_of are inverse bijections onto [0, F(n+1)(n+2)/2).
TEST(Configuration, BasisIndexing)
{
  const Mesh<Point> mesh = make_grid(1, 0.1);
  for(int n = 1; n <= 4; ++n) {
    const Spline s = grid_spline(n, mesh);
    std::set<std::size_t> seen;
    for(std::size_t I = 0; I < s.number_of_triangles(); ++I)
      for(const Multi_index& beta : ms_test::Exact_dms_basis::multi_indices(n)) {
        const std::size_t k = s.basis_index(I, beta);
        EXPECT_LT(k, s.number_of_basis_functions());
        EXPECT_TRUE(seen.insert(k).second);
        const auto back = s.basis_function_of(k);
        EXPECT_EQ(back.first, I);
        EXPECT_EQ(back.second, beta);
      }
    EXPECT_EQ(seen.size(), s.number_of_basis_functions());
  }
}

// Runs f, expects Invalid_knot_configuration naming `triangle` and `beta` (beta unchecked when
// it is nullptr), and returns the message.
template <class F>
std::string expect_bad_configuration(F f, std::size_t triangle, const Multi_index* beta)
{
  try {
    f();
  } catch(const MS::Invalid_knot_configuration& e) {
    EXPECT_EQ(e.triangle(), triangle) << e.what();
    if(beta) {
      EXPECT_EQ(e.multi_index(), *beta) << e.what();
      const std::string b = std::to_string((*beta)[0]) + "," + std::to_string((*beta)[1]) + "," +
                            std::to_string((*beta)[2]);
      const std::string msg = e.what();
      std::string compact;
      for(char ch : msg)
        if(ch != ' ')
          compact += ch;
      EXPECT_NE(compact.find(b), std::string::npos) << "message does not name the multi-index: " << msg;
    }
    const std::string msg = e.what(), id = std::to_string(triangle);
    EXPECT_TRUE(msg.find("triangle " + id) != std::string::npos || msg.find("triangles " + id) != std::string::npos)
      << "message does not name the triangle: " << msg;
    return e.what();
  } catch(const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return "";
  }
  ADD_FAILURE() << "configuration accepted";
  return "";
}

// User clouds violating §4.3 are rejected with Invalid_knot_configuration naming triangle and
// multi-index: an inverted and a degenerate beta-triangle, coincident and collinear knots.
TEST(Configuration, RejectsBadUserClouds)
{
  const Mesh<Point> mesh = worked_example_mesh();
  // vertex 1 only belongs to triangle 0 = (0,1,2); its last knot enters only Delta^{0}_{(0,2,0)}
  {
    auto c = worked_example_clouds();
    c[1][2] = Point(0.4, 0.6); // left of v0 -> v2: Delta^0_(0,2,0) = [v0, t_{1,2}, v2] inverted
    const Multi_index b{0, 2, 0};
    expect_bad_configuration([&] { Spline(mesh.vertices, mesh.triangles, 2, c); }, 0, &b);
  }
  {
    auto c = worked_example_clouds();
    c[1][2] = Point(0.96875, 0.96875); // exactly on the line v0 v2: degenerate Delta^0_(0,2,0)
    const Multi_index b{0, 2, 0};
    expect_bad_configuration([&] { Spline(mesh.vertices, mesh.triangles, 2, c); }, 0, &b);
  }
  // vertex 3 only belongs to triangle 1 = (0,2,3): Delta^1_(0,0,1) = [v0, v2, t_{3,1}]
  {
    auto c = worked_example_clouds();
    c[3][1] = Point(0.7, 0.6); // right of v0 -> v2: inverted
    const Multi_index b{0, 0, 1};
    expect_bad_configuration([&] { Spline(mesh.vertices, mesh.triangles, 2, c); }, 1, &b);
  }
  {
    auto c = worked_example_clouds();
    c[1][2] = c[1][1]; // coincident knots in one cloud
    expect_bad_configuration([&] { Spline(mesh.vertices, mesh.triangles, 2, c); }, 0, nullptr);
  }
  {
    auto c = worked_example_clouds();
    c[1][1] = Point(1.0625, 0.0); // t_{1,1} collinear with t_{0,0} = v0 and t_{1,0} = v1
    expect_bad_configuration([&] { Spline(mesh.vertices, mesh.triangles, 2, c); }, 0, nullptr);
  }
  // the unmodified clouds are accepted (the cases above fail for the stated reason only)
  EXPECT_NO_THROW(Spline(mesh.vertices, mesh.triangles, 2, worked_example_clouds()));
}

// =============================================================================================
// Smoothness: C^(n-1) across knot lines

// Across a knot segment [t_{i,r}, t_{j,s}] (r+s <= n) at a point p with unit normal nu, let
// h(t) = D_nu^m F(p + t nu), m = min(n-1, 2), q = n-1-m. The jump of the (n-1)-th derivative,
// measured by q-th one-sided differences of h at offset delta, shrinks linearly with delta
// (log-log slope in [0.8, 2.2]), while the n-th derivative jump stays O(1) (the line is a real
// knot line, so the test would fail for a spline that is only C^(n-2)).
TEST(Smoothness, KnotLineJumpsShrinkLinearly)
{
  const Mesh<Point> mesh = make_grid(2, 0.15);
  for(int n = 1; n <= 4; ++n) {
    MS::Knot_cloud_options opt;
    opt.radius_factor = 0.3; // wider bands: more isolated stretches of knot lines
    Spline s(mesh.vertices, mesh.triangles, n, opt);
    s.set_control_points(random_controls(s.number_of_basis_functions(), 150 + n));
    const int m = std::min(n - 1, 2), q = n - 1 - m;
    std::mt19937 rng(160 + n);
    const std::vector<std::size_t> inner = inner_triangles(mesh);
    int lines = 0;
    double min_slope = 1e9, max_slope = -1e9, min_kratio = 1e9, max_kratio = -1e9;
    for(int attempt = 0; attempt < 400 && lines < 6; ++attempt) {
      const Triangle& T = mesh.triangles[inner[rng() % inner.size()]];
      const int vi = rng() % 3, vj = (vi + 1 + rng() % 2) % 3;
      const int r = rng() % (n + 1), sidx = rng() % (n + 1 - r);
      const Point A = s.knot_cloud(T[vi])[r], B = s.knot_cloud(T[vj])[sidx];
      const double u = std::uniform_real_distribution<double>(0.25, 0.75)(rng);
      const Point p(A.x() + u * (B.x() - A.x()), A.y() + u * (B.y() - A.y()));
      if(knot_line_distance(s, p, &A, &B) < 2e-3)
        continue; // another knot line within reach of the stencil
      const double L = std::hypot(B.x() - A.x(), B.y() - A.y());
      const double nx = -(B.y() - A.y()) / L, ny = (B.x() - A.x()) / L;
      auto h = [&](double t) {
        const Spline::Jet J = s.evaluate_full(Point(p.x() + t * nx, p.y() + t * ny), m);
        if(m == 0)
          return J.value[0];
        if(m == 1)
          return nx * J.dx[0] + ny * J.dy[0];
        return nx * nx * J.dxx[0] + 2 * nx * ny * J.dxy[0] + ny * ny * J.dyy[0];
      };
      // jump of the (n-1)-th derivative and of the n-th derivative at offset d
      auto jumps = [&](double d, double& J, double& K) {
        const double p1 = h(d), p2 = h(2 * d), p3 = h(3 * d), m1 = h(-d), m2 = h(-2 * d), m3 = h(-3 * d);
        if(q == 0) {
          J = p1 - m1;
          K = (p2 - p1) / d - (m1 - m2) / d;
        } else {
          J = (p2 - p1) / d - (m1 - m2) / d;
          K = (p3 - 2 * p2 + p1) / (d * d) - (m1 - 2 * m2 + m3) / (d * d);
        }
      };
      double J1, K1, J2, K2;
      jumps(1e-4, J1, K1);
      jumps(1e-5, J2, K2);
      // scale of the n-th derivative on this line, to recognise a genuine knot line
      if(std::abs(K1) < 1e-6 * (std::abs(J1) / 1e-4 + 1))
        continue; // the n-th derivative happens to be continuous here: not a knot line of F
      ++lines;
      const double slope = std::log10(std::abs(J1) / std::abs(J2));
      const double kratio = K1 / K2;
      min_slope = std::min(min_slope, slope);
      max_slope = std::max(max_slope, slope);
      min_kratio = std::min(min_kratio, kratio);
      max_kratio = std::max(max_kratio, kratio);
      EXPECT_GE(slope, 0.8) << "n=" << n << " jumps " << J1 << " " << J2;
      EXPECT_LE(slope, 2.2) << "n=" << n << " jumps " << J1 << " " << J2;
      EXPECT_NEAR(kratio, 1.0, 0.3) << "n=" << n << " n-th derivative jumps " << K1 << " " << K2;
    }
    EXPECT_GE(lines, 4) << "n=" << n << ": too few isolated knot lines found";
    measure(deg_str(n) + "C^(n-1): min log-log slope of jumps", min_slope);
    measure(deg_str(n) + "C^(n-1): max log-log slope of jumps", max_slope);
    std::printf("[ measure ] n=%d n-th derivative jump ratio (1e-4 vs 1e-5) in [%.4f, %.4f] over %d lines\n", n,
                min_kratio, max_kratio, lines);
  }
}

// =============================================================================================
// Derivatives

// Central difference of g at 0 with step h, Richardson-extrapolated from h and h/2: exact (up to
// round-off) for polynomials of degree <= 4, i.e. for every spline piece of degree n <= 4 when the
// stencil does not cross a knot line.
double richardson_difference(const std::function<double(double)>& g, double h)
{
  const double c1 = (g(h) - g(-h)) / (2 * h), c2 = (g(h / 2) - g(-h / 2)) / h;
  return (4 * c2 - c1) / 3;
}

const double fd_step = 2e-5; // points are >= 1e-4 away from every knot line

// First and second derivatives of every non-zero basis function: against Richardson central
// differences of the values / first derivatives, and against the exact derivative formula of §4.1.
TEST(Derivatives, BasisFunctionsVsCentralDifferencesAndExact)
{
  const Mesh<Point> mesh = make_grid(2, 0.15);
  for(int n = 1; n <= 4; ++n) {
    const Spline s = grid_spline(n, mesh);
    const ms_test::Exact_dms_basis ex = exact_of(s);
    double worst_fd1 = 0, worst_fd2 = 0, worst_ex1 = 0, worst_ex2 = 0;
    int exact_points = 0, full_points = 0;
    // relative to 1 + |derivatives|; the recurrence loses more digits for n = 4 near the vertices
    // (two close knots of one cloud in W), and differences amplify that noise by 1/h
    const double exact_tol = n <= 3 ? 1e-11 : 1e-9, fd_tol = n <= 3 ? 1e-8 : 1e-6;
    for(const Point& x : smooth_points(s, mesh, 8, 170 + n, 1e-4)) {
      full_points += !in_some_inner_region(s, x);
      std::vector<Spline::Basis_value> B;
      s.basis_functions(x, B, 2);
      // basis jets along the line x + t e, e = (1,0) or (0,1)
      auto along = [&](int axis, double t) {
        std::vector<Spline::Basis_value> out;
        s.basis_functions(Point(x.x() + (axis == 0 ? t : 0), x.y() + (axis == 1 ? t : 0)), out, 1);
        return out;
      };
      std::map<double, std::vector<Spline::Basis_value>> cache[2];
      auto component = [&](int axis, std::size_t k, int what) { // what: 0 value, 1 dx, 2 dy
        return [&, axis, k, what](double t) {
          auto it = cache[axis].find(t);
          if(it == cache[axis].end())
            it = cache[axis].emplace(t, along(axis, t)).first;
          for(const auto& b : it->second)
            if(b.index == k)
              return what == 0 ? b.value : (what == 1 ? b.dx : b.dy);
          return 0.0;
        };
      };
      const bool exact_here = exact_points < 4;
      exact_points += exact_here;
      for(const auto& b : B) {
        const double g = 1 + std::abs(b.dx) + std::abs(b.dy);
        const double H = 1 + std::abs(b.dxx) + std::abs(b.dxy) + std::abs(b.dyy);
        const double fdx = richardson_difference(component(0, b.index, 0), fd_step);
        const double fdy = richardson_difference(component(1, b.index, 0), fd_step);
        const double fdxx = richardson_difference(component(0, b.index, 1), fd_step);
        const double fdyy = richardson_difference(component(1, b.index, 2), fd_step);
        const double fdxy = richardson_difference(component(1, b.index, 1), fd_step);
        const double fdyx = richardson_difference(component(0, b.index, 2), fd_step);
        const double e1 = std::max(std::abs(fdx - b.dx), std::abs(fdy - b.dy)) / g;
        const double e2 = std::max({std::abs(fdxx - b.dxx), std::abs(fdyy - b.dyy), std::abs(fdxy - b.dxy),
                                    std::abs(fdyx - b.dxy)}) / H;
        worst_fd1 = std::max(worst_fd1, e1);
        worst_fd2 = std::max(worst_fd2, e2);
        EXPECT_LE(e1, fd_tol) << "n=" << n << " basis " << b.index << " first derivatives at " << x;
        EXPECT_LE(e2, fd_tol) << "n=" << n << " basis " << b.index << " second derivatives at " << x;
        if(exact_here) {
          const auto fb = s.basis_function_of(b.index);
          const Qpoint qx = exact_point(x), ex_ = exact_point(1, 0), ey_ = exact_point(0, 1);
          const double dx = CGAL::to_double(ex.basis_derivative(fb.first, fb.second, qx, {ex_}));
          const double dy = CGAL::to_double(ex.basis_derivative(fb.first, fb.second, qx, {ey_}));
          const double dxx = CGAL::to_double(ex.basis_derivative(fb.first, fb.second, qx, {ex_, ex_}));
          const double dxy = CGAL::to_double(ex.basis_derivative(fb.first, fb.second, qx, {ex_, ey_}));
          const double dyy = CGAL::to_double(ex.basis_derivative(fb.first, fb.second, qx, {ey_, ey_}));
          const double r1 = std::max(std::abs(dx - b.dx), std::abs(dy - b.dy)) / g;
          const double r2 = std::max({std::abs(dxx - b.dxx), std::abs(dxy - b.dxy), std::abs(dyy - b.dyy)}) / H;
          worst_ex1 = std::max(worst_ex1, r1);
          worst_ex2 = std::max(worst_ex2, r2);
          EXPECT_LE(r1, exact_tol) << "n=" << n << " basis " << b.index << " vs exact first derivatives";
          EXPECT_LE(r2, exact_tol) << "n=" << n << " basis " << b.index << " vs exact second derivatives";
        }
      }
    }
    EXPECT_GE(exact_points, 4);
    EXPECT_GE(full_points, 2) << "n=" << n << ": no point near the knot lines of the bands";
    measure(deg_str(n) + "basis D1 vs Richardson differences (rel.)", worst_fd1);
    measure(deg_str(n) + "basis D2 vs Richardson differences (rel.)", worst_fd2);
    measure(deg_str(n) + "basis D1 vs exact (rel.)", worst_ex1);
    measure(deg_str(n) + "basis D2 vs exact (rel.)", worst_ex2);
  }
}

// Jets of a spline with random control points, on both paths (B-patch on Omega_I, full
// recurrence elsewhere), against Richardson central differences; derivatives above the requested
// order are zero; evaluate(triangle, barycentric) equals evaluate(point).
TEST(Derivatives, SplineJetsBothPathsVsCentralDifferences)
{
  const Mesh<Point> mesh = make_grid(2, 0.15);
  for(int n = 1; n <= 4; ++n) {
    Spline s = grid_spline(n, mesh);
    s.set_control_points(random_controls(s.number_of_basis_functions(), 180 + n));
    double worst1 = 0, worst2 = 0, worst_paths = 0;
    int omega = 0, full = 0;
    for(const Point& x : smooth_points(s, mesh, 16, 190 + n, 1e-4)) {
      const bool in_omega = in_some_inner_region(s, x);
      (in_omega ? omega : full)++;
      const Spline::Jet J = s.evaluate(x, 2);
      const Spline::Jet F = s.evaluate_full(x, 2);
      const double g = 1 + std::abs(J.dx[0]) + std::abs(J.dy[0]);
      const double H = 1 + std::abs(J.dxx[0]) + std::abs(J.dxy[0]) + std::abs(J.dyy[0]);
      worst_paths = std::max({worst_paths, std::abs(J.value[0] - F.value[0]),
                              (std::abs(J.dx[0] - F.dx[0]) + std::abs(J.dy[0] - F.dy[0])) / g,
                              (std::abs(J.dxx[0] - F.dxx[0]) + std::abs(J.dxy[0] - F.dxy[0]) +
                               std::abs(J.dyy[0] - F.dyy[0])) / H});
      EXPECT_NEAR(J.value[0], F.value[0], 1e-12);
      auto jet = [&](int axis, int what) { // what: 0 value, 1 dx, 2 dy of the jet at x + t e_axis
        return [&, axis, what](double t) {
          const Spline::Jet K = s.evaluate(Point(x.x() + (axis == 0 ? t : 0), x.y() + (axis == 1 ? t : 0)), 1);
          return what == 0 ? K.value[0] : (what == 1 ? K.dx[0] : K.dy[0]);
        };
      };
      const double e1 = std::max(std::abs(richardson_difference(jet(0, 0), fd_step) - J.dx[0]),
                                 std::abs(richardson_difference(jet(1, 0), fd_step) - J.dy[0])) / g;
      const double e2 = std::max({std::abs(richardson_difference(jet(0, 1), fd_step) - J.dxx[0]),
                                  std::abs(richardson_difference(jet(1, 2), fd_step) - J.dyy[0]),
                                  std::abs(richardson_difference(jet(1, 1), fd_step) - J.dxy[0])}) / H;
      worst1 = std::max(worst1, e1);
      worst2 = std::max(worst2, e2);
      EXPECT_LE(e1, n <= 3 ? 1e-8 : 1e-6) << "n=" << n << " at " << x << (in_omega ? " (B-patch)" : " (full)");
      EXPECT_LE(e2, n <= 3 ? 1e-8 : 1e-6) << "n=" << n << " at " << x << (in_omega ? " (B-patch)" : " (full)");
      // only the requested orders are filled in
      const Spline::Jet J0 = s.evaluate(x, 0), J1 = s.evaluate(x, 1);
      EXPECT_EQ(J0.dx[0], 0.0);
      EXPECT_EQ(J0.dxx[0], 0.0);
      EXPECT_EQ(J1.dxx[0], 0.0);
      EXPECT_EQ(J1.dyy[0], 0.0);
      EXPECT_NEAR(J1.dx[0], J.dx[0], 1e-12 * g);
      // evaluation from (triangle, barycentric coordinates)
      const std::size_t t = *s.locate(x);
      const Triangle& T = s.triangles()[t];
      const Point &a = s.vertices()[T[0]], &b = s.vertices()[T[1]], &c = s.vertices()[T[2]];
      const double D = CGAL::to_double(CGAL::area(a, b, c));
      const double l0 = CGAL::to_double(CGAL::area(x, b, c)) / D, l1 = CGAL::to_double(CGAL::area(a, x, c)) / D;
      const Spline::Jet Jb = s.evaluate(t, std::array<double, 3>{l0, l1, 1 - l0 - l1}, 2);
      EXPECT_NEAR(Jb.value[0], J.value[0], 1e-10);
      EXPECT_NEAR(Jb.dx[0], J.dx[0], 1e-8 * g);
      EXPECT_NEAR(Jb.dxx[0], J.dxx[0], 1e-8 * H);
    }
    EXPECT_GE(omega, 3);
    EXPECT_GE(full, 3);
    measure(deg_str(n) + "spline D1 vs Richardson differences (rel.)", worst1);
    measure(deg_str(n) + "spline D2 vs Richardson differences (rel.)", worst2);
    measure(deg_str(n) + "evaluate vs evaluate_full, jets (rel.)", worst_paths);
  }
}

// The reproduced monomials have the exact derivatives of the polynomial, on both paths. The error
// is measured relative to the condition number of the sum, sum_k |c_k| |D N_k(x)| (the basis
// derivatives are O(1/rho^2) and cancel).
TEST(Derivatives, ReproducedPolynomialDerivatives)
{
  const Mesh<Point> mesh = make_grid(2, 0.15);
  for(int n = 1; n <= 4; ++n) {
    Spline s = grid_spline(n, mesh);
    const std::vector<Point> pts = complete_region_points(s, mesh, 16, 200 + n, false);
    double worst = 0, worst_abs = 0;
    for(const auto& mono : monomials(n)) {
      const int a = mono.first, b = mono.second;
      s.set_control_points_from_blossom(Monomial_blossom<Spline>{a, b, n});
      for(const Point& x : pts) {
        std::vector<Spline::Basis_value> B;
        s.basis_functions(x, B, 2);
        double cond1 = 1, cond2 = 1;
        for(const auto& bv : B) {
          const double c = std::abs(s.control_points()[bv.index][0]);
          cond1 += c * (std::abs(bv.dx) + std::abs(bv.dy));
          cond2 += c * (std::abs(bv.dxx) + std::abs(bv.dxy) + std::abs(bv.dyy));
        }
        for(int path = 0; path < 2; ++path) {
          const Spline::Jet J = path == 0 ? s.evaluate(x, 2) : s.evaluate_full(x, 2);
          const double X = x.x(), Y = x.y();
          const double e1 = std::max(std::abs(J.dx[0] - monomial_derivative(a, b, 1, 0, X, Y)),
                                     std::abs(J.dy[0] - monomial_derivative(a, b, 0, 1, X, Y)));
          const double e2 = std::max({std::abs(J.dxx[0] - monomial_derivative(a, b, 2, 0, X, Y)),
                                      std::abs(J.dxy[0] - monomial_derivative(a, b, 1, 1, X, Y)),
                                      std::abs(J.dyy[0] - monomial_derivative(a, b, 0, 2, X, Y))});
          const double e = std::max(e1 / cond1, e2 / cond2);
          worst = std::max(worst, e);
          worst_abs = std::max({worst_abs, e1, e2});
          EXPECT_LE(e, 1e-12) << "n=" << n << " x^" << a << " y^" << b << " at " << x << " path " << path;
        }
      }
    }
    measure(deg_str(n) + "derivatives of reproduced monomials (rel. to cond.)", worst);
    measure(deg_str(n) + "derivatives of reproduced monomials (abs.)", worst_abs);
  }
}

// =============================================================================================
// Invariance

struct Affine
{
  double a, b, c, d, tx, ty; // x -> (a x + b y + tx, c x + d y + ty), a d - b c > 0
  Point operator()(const Point& p) const
  {
    return Point(a * p.x() + b * p.y() + tx, c * p.x() + d * p.y() + ty);
  }
};

// Moving vertices, knots and evaluation point by the same affine map leaves every basis value
// unchanged: within 1e-12 for translation, rotation, shear, scale; 1e-10 after translating by 1e3.
TEST(Invariance, AffineMapsLeaveBasisValuesUnchanged)
{
  const Mesh<Point> mesh = make_grid(2, 0.15);
  const double th = 0.7;
  const std::vector<std::pair<std::string, Affine>> maps = {
    {"translation", {1, 0, 0, 1, 0.375, -2.25}},
    {"rotation", {std::cos(th), -std::sin(th), std::sin(th), std::cos(th), 0, 0}},
    {"shear", {1, 0.6, 0, 1, 0, 0}},
    {"scale", {3.5, 0, 0, 0.4, 0, 0}},
    {"general", {1.3, 0.4, -0.2, 0.8, 0.5, 0.25}},
    {"translation by 1e3", {1, 0, 0, 1, 1000, -777}},
  };
  for(int n = 1; n <= 4; ++n) {
    Spline s = grid_spline(n, mesh);
    const std::vector<Value1> c = random_controls(s.number_of_basis_functions(), 210 + n);
    s.set_control_points(c);
    const std::vector<Point> pts = smooth_points(s, mesh, 12, 220 + n, 1e-7);
    for(const auto& named : maps) {
      const Affine& A = named.second;
      const double tol = named.first == "translation by 1e3" ? 1e-10 : 1e-12;
      std::vector<Point> V;
      for(const Point& p : mesh.vertices)
        V.push_back(A(p));
      std::vector<std::vector<Point>> clouds = clouds_of(s);
      for(auto& cl : clouds)
        for(Point& p : cl)
          p = A(p);
      for(std::size_t v = 0; v < V.size(); ++v)
        clouds[v][0] = V[v];
      Spline t(V, mesh.triangles, n, clouds);
      t.set_control_points(c);
      double worst = 0, worst_F = 0;
      for(const Point& x : pts) {
        const Point y = A(x);
        const std::map<std::size_t, double> N1 = basis_map(s, x), N2 = basis_map(t, y);
        std::set<std::size_t> keys;
        for(const auto& kv : N1)
          keys.insert(kv.first);
        for(const auto& kv : N2)
          keys.insert(kv.first);
        for(std::size_t k : keys) {
          const double v1 = N1.count(k) ? N1.at(k) : 0.0, v2 = N2.count(k) ? N2.at(k) : 0.0;
          worst = std::max(worst, std::abs(v1 - v2));
          EXPECT_NEAR(v1, v2, tol) << named.first << " n=" << n << " basis " << k;
        }
        const double F1 = s.evaluate(x).value[0], F2 = t.evaluate(y).value[0];
        worst_F = std::max(worst_F, std::abs(F1 - F2));
        EXPECT_NEAR(F1, F2, 10 * tol) << named.first << " n=" << n << " spline value";
      }
      measure(deg_str(n) + named.first + ": max basis drift", worst);
      measure(deg_str(n) + named.first + ": max spline drift", worst_F);
    }
  }
}

// =============================================================================================
// Kernels

template <class K, int D>
std::vector<double> kernel_values(int n)
{
  typedef CGAL::Triangular_bspline_2<K, D> S;
  typedef typename S::Point_2 P;
  const Mesh<P> mesh = make_grid<P>(1, 0.1);
  S s(mesh.vertices, mesh.triangles, n);
  std::vector<typename S::Value> c(s.number_of_basis_functions());
  std::mt19937 rng(230);
  std::uniform_real_distribution<double> u(-1, 1);
  for(auto& v : c)
    for(int i = 0; i < D; ++i)
      v[i] = u(rng);
  s.set_control_points(c);
  std::vector<double> out;
  for(int i = 0; i < 20; ++i) {
    const P x(u(rng) * 0.9, u(rng) * 0.9);
    const typename S::Jet J = s.evaluate(x, 2);
    for(int k = 0; k < D; ++k)
      out.insert(out.end(), {J.value[k], J.dx[k], J.dy[k], J.dxx[k], J.dxy[k], J.dyy[k]});
    const typename S::Jet F = s.evaluate_full(x, 1);
    for(int k = 0; k < D; ++k)
      out.insert(out.end(), {F.value[k], F.dx[k], F.dy[k]});
  }
  return out;
}

// EPICK and Simple_cartesian<double> give the same values (all decisions use exact predicates
// on the same doubles), also for a 3-dimensional value type.
TEST(Kernels, EpickAndSimpleCartesianAgree)
{
  for(int n = 1; n <= 4; ++n) {
    const std::vector<double> a = kernel_values<Epick, 3>(n), b = kernel_values<Sc, 3>(n);
    ASSERT_EQ(a.size(), b.size());
    double worst = 0;
    for(std::size_t i = 0; i < a.size(); ++i)
      worst = std::max(worst, std::abs(a[i] - b[i]) / (1 + std::abs(a[i])));
    EXPECT_LE(worst, 1e-13) << "n=" << n;
  }
}

// EPECK: the explicit instantiation at the top compiles every member; the worked example runs.
TEST(Kernels, EpeckWorkedExample)
{
  typedef CGAL::Triangular_bspline_2<Epeck, 1> S;
  typedef S::Point_2 P;
  const Mesh<P> mesh = worked_example_mesh<P>();
  S s(mesh.vertices, mesh.triangles, 2, worked_example_clouds<P>());
  std::vector<S::Basis_value> out;
  s.basis_functions(P(0.52, 0.49), out);
  double sum = 0;
  for(const auto& b : out)
    sum += b.value;
  EXPECT_NEAR(sum, 1.0, 1e-13);
  EXPECT_TRUE(bool(s.locate(P(0.5, 0.5))));
}

// =============================================================================================
// Basis (continued): linear precision where the double recurrence used to lose digits

// The planar-demo domain: a (res x res) grid of the unit square, interior vertices jittered by up to
// 20 % of the spacing (the generator of tools/command_demo.h, same seeds).
Mesh<Point> demo_grid(int res, std::uint64_t seed)
{
  Mesh<Point> mesh;
  std::mt19937_64 gen(seed);
  auto u = [&] { return double(gen() >> 11) * (1.0 / 9007199254740992.0) - 0.5; };
  const double h = 1.0 / res;
  std::vector<bool> interior;
  for(int j = 0; j <= res; ++j)
    for(int i = 0; i <= res; ++i) {
      const bool in = i > 0 && i < res && j > 0 && j < res;
      double x = i * h, y = j * h;
      if(in) { x += 0.4 * h * u(); y += 0.4 * h * u(); }
      mesh.vertices.push_back(Point(x, y));
      interior.push_back(in);
    }
  for(int j = 0; j < res; ++j)
    for(int i = 0; i < res; ++i) {
      const std::size_t a = j * (res + 1) + i, b = a + 1, c = a + res + 2, d = a + res + 1;
      if((i + j) % 2 == 0) { mesh.triangles.push_back({a, b, c}); mesh.triangles.push_back({a, c, d}); }
      else { mesh.triangles.push_back({a, b, d}); mesh.triangles.push_back({b, c, d}); }
    }
  for(const Triangle& t : mesh.triangles)
    mesh.inner_triangle.push_back(interior[t[0]] && interior[t[1]] && interior[t[2]]);
  return mesh;
}

// How close a knot of triangle t comes to one of its edge lines (the knot line through two vertices,
// on which planar-demo samples): the smallest sine of the largest angle of a triple (two vertices of
// t, another knot of its clouds). Independent of the library's own measure.
template <class S>
double flattest_edge_triple(const S& s, std::size_t t)
{
  const Triangle& T = s.triangles()[t];
  double worst = 1;
  for(int m = 0; m < 3; ++m) {
    const Point a = s.knot_cloud(T[m])[0], b = s.knot_cloud(T[(m + 1) % 3])[0];
    for(std::size_t v : T)
      for(const Point& c : s.knot_cloud(v)) {
        if(c == a || c == b) continue;
        double e[3] = {std::sqrt(CGAL::squared_distance(a, b)), std::sqrt(CGAL::squared_distance(b, c)),
                       std::sqrt(CGAL::squared_distance(c, a))};
        std::sort(e, e + 3);
        worst = std::min(worst, 2 * std::abs(CGAL::to_double(CGAL::area(a, b, c))) / (e[0] * e[1]));
      }
  }
  return worst;
}

// Linear precision, F(x) = x through the blossom of the identity, on the edges of the triangles with
// the flattest knot triples of the planar-demo domain at resolution 60, seed 5: planar-demo failed
// its 1e-10 self-check there (3.3e-9 at an edge point, a knot at a sine of 4e-5 from an edge line,
// where the double recurrence cancelled a 1/|det| ~ 1e9). Both the extended-precision evaluation
// alone (no conditioning bound on the clouds) and the default placement must pass.
TEST(Basis, LinearPrecisionOnKnotLinesOfJitteredDemoGrid)
{
  typedef CGAL::Triangular_bspline_2<Epick, 2> Spline2;
  const Mesh<Point> mesh = demo_grid(62, 5);
  for(const double min_sine : {0.0, MS::Knot_cloud_options().min_knot_triple_sine}) {
    MS::Knot_cloud_options ko;
    ko.seed = 5;
    ko.min_knot_triple_sine = min_sine;
    Spline2 s(mesh.vertices, mesh.triangles, 3, ko);
    s.set_control_points_from_blossom([](const std::vector<Point>& U) {
      Spline2::Value c(0, 0);
      for(const Point& p : U) c += Spline2::Value(p.x(), p.y());
      return Spline2::Value(c / double(U.size()));
    });
    std::vector<std::pair<double, std::size_t>> flat;
    for(std::size_t t = 0; t < mesh.triangles.size(); ++t)
      if(!s.touches_boundary(t)) flat.emplace_back(flattest_edge_triple(s, t), t);
    std::sort(flat.begin(), flat.end());
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(0, 1);
    double worst = 0;
    for(std::size_t f = 0; f < 12; ++f) {
      const std::size_t t = flat[f].second;
      const Triangle& T = mesh.triangles[t];
      for(int e = 0; e < 3; ++e)
        for(int k = 0; k <= 100; ++k) {
          std::array<double, 3> b{0, 0, 0};
          const double w = k < 100 ? u(rng) : 0.5;
          b[(e + 1) % 3] = w;
          b[(e + 2) % 3] = 1 - w;
          if(k % 4 == 0) { // and just inside, in the band of the full recurrence
            b[e] = 1e-3 * u(rng) * std::min(w, 1 - w);
            b[(e + 1) % 3] -= b[e] / 2;
            b[(e + 2) % 3] -= b[e] / 2;
          }
          double px = 0, py = 0;
          for(int m = 0; m < 3; ++m) {
            px += b[m] * mesh.vertices[T[m]].x();
            py += b[m] * mesh.vertices[T[m]].y();
          }
          const Spline2::Jet j = s.evaluate(t, b, 1); // as planar-demo
          const Spline2::Value v = s.evaluate(Point(px, py)).value;
          const double err = std::max(std::hypot(j.value[0] - px, j.value[1] - py), std::hypot(v[0] - px, v[1] - py));
          worst = std::max(worst, err);
          EXPECT_LE(err, 1e-10) << "triangle " << t << " (knot near an edge line: sine " << flat[f].first << "), barycentric ("
                                << b[0] << ", " << b[1] << ", " << b[2] << ")";
        }
    }
    measure("n=3 linear precision on knot lines, min_knot_triple_sine " + std::to_string(min_sine), worst);
    if(min_sine > 0) {
      EXPECT_GE(flat[0].first, min_sine * (1 - 1e-9));
    }
  }
}

// =============================================================================================
// Errors: typed exceptions for bad input

// Degrees outside [1, max_degree] are rejected with Invalid_input.
TEST(Errors, DegreeOutOfRange)
{
  const Mesh<Point> mesh = make_grid(1, 0.1);
  for(int n : {-1, 0, 50})
    EXPECT_THROW(Spline(mesh.vertices, mesh.triangles, n), MS::Invalid_input) << "degree " << n;
}

// Nonsensical automatic-placement options are rejected with Invalid_input.
TEST(Errors, BadKnotCloudOptions)
{
  const Mesh<Point> mesh = make_grid(1, 0.1);
  MS::Knot_cloud_options o;
  o.radius_factor = 0;
  EXPECT_THROW(Spline(mesh.vertices, mesh.triangles, 2, o), MS::Invalid_input);
  o = MS::Knot_cloud_options();
  o.max_attempts = 0;
  EXPECT_THROW(Spline(mesh.vertices, mesh.triangles, 2, o), MS::Invalid_input);
  o = MS::Knot_cloud_options();
  o.min_radius_fraction = -0.5;
  EXPECT_THROW(Spline(mesh.vertices, mesh.triangles, 2, o), MS::Invalid_input);
  for(const double bad : {-1e-3, 0.1, nan_d}) {
    o = MS::Knot_cloud_options();
    o.min_knot_triple_sine = bad;
    EXPECT_THROW(Spline(mesh.vertices, mesh.triangles, 2, o), MS::Invalid_input);
  }
}

// NaN/inf in vertices, knots or query points give a typed exception, never a silent result.
TEST(Errors, NonFiniteCoordinates)
{
  const Mesh<Point> mesh = make_grid(1, 0.1);
  for(double bad : {nan_d, inf_d, -inf_d}) {
    std::vector<Point> V = mesh.vertices;
    V[4] = Point(bad, 0.1);
    EXPECT_THROW(Spline(V, mesh.triangles, 2), MS::Invalid_input);
    auto c = worked_example_clouds();
    c[2][1] = Point(1.04, bad);
    EXPECT_THROW(Spline(worked_example_mesh().vertices, worked_example_mesh().triangles, 2, c), MS::Invalid_input);
  }
  const Spline s(mesh.vertices, mesh.triangles, 2);
  EXPECT_THROW(s.evaluate(Point(nan_d, 0.0)), MS::Error);
  EXPECT_THROW(s.evaluate_full(Point(0.0, inf_d)), MS::Error);
  EXPECT_THROW(s.locate(Point(nan_d, nan_d)), MS::Invalid_input);
}

// Inverted, degenerate, out-of-range, repeated-vertex triangles and empty input: Invalid_input.
TEST(Errors, BadTriangles)
{
  const Mesh<Point> mesh = worked_example_mesh();
  std::vector<Triangle> cw = {Triangle{0, 2, 1}, Triangle{0, 2, 3}};
  EXPECT_THROW(Spline(mesh.vertices, cw, 2), MS::Invalid_input) << "inverted triangle";
  std::vector<Point> V = mesh.vertices;
  V.push_back(Point(2, 2));
  std::vector<Triangle> flat = {Triangle{0, 1, 2}, Triangle{0, 2, 4}};
  EXPECT_THROW(Spline(V, flat, 2), MS::Invalid_input) << "degenerate triangle";
  std::vector<Triangle> out_of_range = {Triangle{0, 1, 7}};
  EXPECT_THROW(Spline(mesh.vertices, out_of_range, 2), MS::Invalid_input) << "vertex index out of range";
  std::vector<Triangle> repeated = {Triangle{0, 1, 1}};
  EXPECT_THROW(Spline(mesh.vertices, repeated, 2), MS::Invalid_input) << "repeated vertex";
  EXPECT_THROW(Spline(mesh.vertices, std::vector<Triangle>{}, 2), MS::Invalid_input) << "no triangles";
}

// User clouds of the wrong size, not starting at their vertex, or missing: Invalid_input.
TEST(Errors, BadUserCloudShapes)
{
  const Mesh<Point> mesh = worked_example_mesh();
  auto c = worked_example_clouds();
  c[2].pop_back();
  EXPECT_THROW(Spline(mesh.vertices, mesh.triangles, 2, c), MS::Invalid_input) << "cloud too small";
  c = worked_example_clouds();
  c[2][0] = Point(1.01, 1.0);
  EXPECT_THROW(Spline(mesh.vertices, mesh.triangles, 2, c), MS::Invalid_input) << "cloud[v][0] != v";
  c = worked_example_clouds();
  c.pop_back();
  EXPECT_THROW(Spline(mesh.vertices, mesh.triangles, 2, c), MS::Invalid_input) << "missing cloud";
}

// Points outside the domain give Out_of_domain (locate gives nothing); bad indices, orders,
// control-point counts and barycentric coordinates give typed exceptions.
TEST(Errors, OutOfDomainAndBadArguments)
{
  const Mesh<Point> mesh = worked_example_mesh();
  Spline s(mesh.vertices, mesh.triangles, 2, worked_example_clouds());
  EXPECT_THROW(s.evaluate(Point(1.5, 0.5)), MS::Out_of_domain);
  EXPECT_THROW(s.evaluate(Point(-1e-9, 0.5)), MS::Out_of_domain);
  EXPECT_FALSE(bool(s.locate(Point(1.5, 0.5))));
  EXPECT_NO_THROW(s.evaluate(Point(0.5, 0.5)));
  EXPECT_THROW(s.evaluate_full(Point(1.5, 0.5)), MS::Out_of_domain);
  // a point just outside the domain still has non-zero basis functions (support = conv(V)):
  // reported, not evaluated as undefined behaviour
  std::vector<Spline::Basis_value> out;
  EXPECT_NO_THROW(s.basis_functions(Point(0.5, -0.01), out));
  EXPECT_THROW(s.set_control_points(std::vector<Value1>(5)), MS::Invalid_input);
  EXPECT_THROW(s.evaluate(Point(0.5, 0.5), 3), MS::Invalid_input);
  EXPECT_THROW(s.evaluate(Point(0.5, 0.5), -1), MS::Invalid_input);
  EXPECT_THROW(s.evaluate_b_patch(2, Point(0.5, 0.5)), MS::Invalid_input);
  EXPECT_THROW(s.evaluate(std::size_t(5), std::array<double, 3>{0.2, 0.3, 0.5}), MS::Invalid_input);
  // barycentric coordinates that do not describe a point of the triangle
  EXPECT_THROW(s.evaluate(std::size_t(0), std::array<double, 3>{0.5, 0.6, -0.1}), MS::Out_of_domain);
  EXPECT_THROW(s.evaluate(std::size_t(0), std::array<double, 3>{0.5, 0.6, 0.1}), MS::Out_of_domain);
  EXPECT_THROW(s.evaluate(std::size_t(0), std::array<double, 3>{nan_d, 0.5, 0.5}), MS::Error);
  EXPECT_NO_THROW(s.evaluate(std::size_t(0), std::array<double, 3>{0.2, 0.3, 0.5}));
  EXPECT_THROW(s.basis_function(12, Point(0.5, 0.5)), MS::Invalid_input);
  EXPECT_THROW(s.basis_index(0, Multi_index{1, 0, 0}), MS::Invalid_input);
  EXPECT_THROW(s.basis_index(2, Multi_index{1, 1, 0}), MS::Invalid_input);
}

} // namespace
