// Evaluation throughput of planar triangular B-splines (DMS), single thread, against a hand-unrolled
// de Casteljau evaluation of triangular Bezier patches (one per domain triangle) at the same points.
//
// Domain: a jittered regular triangulation with ~10,000 triangles; points: uniformly random
// (triangle, barycentric) pairs in random order. items_per_second = points evaluated per second.
// dms_deg3_P_inner / dms_deg3_P_band / dms_deg3_PD1_band: evaluate(triangle, barycentric) on the same
// samples restricted to those inside / outside the inner regions Omega_I (same order).
// Run: build/bin/bench_triangular_bspline --benchmark_format=json
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Triangular_bspline_2.h>

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace {

typedef CGAL::Epick K;
typedef CGAL::Triangular_bspline_2<K, 3> Spline;
typedef std::pair<std::size_t, std::array<double, 3>> Sample;

constexpr int grid = 71; // 2 * 71^2 = 10,082 triangles
constexpr std::size_t number_of_points = 1 << 16;

void make_domain(std::vector<K::Point_2>& V, std::vector<Spline::Triangle>& T)
{
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for(int j = 0; j <= grid; ++j)
    for(int i = 0; i <= grid; ++i) {
      const bool inner = i > 0 && j > 0 && i < grid && j < grid;
      V.emplace_back(i + (inner ? u(gen) : 0.0), j + (inner ? u(gen) : 0.0));
    }
  for(std::size_t j = 0; j < std::size_t(grid); ++j)
    for(std::size_t i = 0; i < std::size_t(grid); ++i) {
      const std::size_t a = j * (grid + 1) + i, b = a + 1, c = a + grid + 2, d = a + grid + 1;
      T.push_back({a, b, c});
      T.push_back({a, c, d});
    }
}

std::vector<Sample> random_samples(std::size_t F)
{
  std::mt19937_64 gen(11);
  std::uniform_int_distribution<std::size_t> tri(0, F - 1);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Sample> s;
  for(std::size_t i = 0; i < number_of_points; ++i) {
    double a = u(gen), b = u(gen);
    if(a + b > 1) { a = 1 - a; b = 1 - b; }
    s.push_back({tri(gen), {{1 - a - b, a, b}}});
  }
  return s;
}

struct Fixture
{
  std::vector<K::Point_2> V;
  std::vector<Spline::Triangle> T;
  std::unique_ptr<Spline> spline;
  std::vector<Sample> samples;
  std::vector<std::pair<std::size_t, K::Point_2>> inner_points; // samples that lie in Omega_I
  std::vector<K::Point_2> points;
  std::vector<Sample> inner_samples, band_samples; // samples in / outside Omega_I, same order
  double fraction_inner = 0;

  explicit Fixture(int degree)
  {
    make_domain(V, T);
    spline = std::make_unique<Spline>(V, T, degree);
    std::mt19937_64 gen(3);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Spline::Value> c(spline->number_of_basis_functions());
    for(Spline::Value& v : c) v << u(gen), u(gen), u(gen);
    spline->set_control_points(c);
    samples = random_samples(T.size());
    for(const Sample& s : samples) {
      const Spline::Triangle& t = T[s.first];
      double x = 0, y = 0;
      for(int m = 0; m < 3; ++m) { x += s.second[m] * V[t[m]].x(); y += s.second[m] * V[t[m]].y(); }
      points.emplace_back(x, y);
      const bool inner = spline->in_inner_region(s.first, points.back());
      if(inner) inner_points.push_back({s.first, points.back()});
      (inner ? inner_samples : band_samples).push_back(s);
    }
    fraction_inner = double(inner_points.size()) / double(samples.size());
  }
};

Fixture& fixture(int degree)
{
  static std::unique_ptr<Fixture> f[6];
  if(!f[degree]) f[degree] = std::make_unique<Fixture>(degree);
  return *f[degree];
}

template <int Degree, int Order>
void dms_combined(benchmark::State& state)
{
  Fixture& f = fixture(Degree);
  std::size_t i = 0;
  for(auto _ : state) {
    const Sample& s = f.samples[i++ & (number_of_points - 1)];
    benchmark::DoNotOptimize(f.spline->evaluate(s.first, s.second, Order));
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["fraction_b_patch"] = f.fraction_inner;
  state.counters["triangles"] = double(f.T.size());
}

// evaluate(triangle, barycentric) restricted to the samples in (Inner) or outside (Band) the inner regions
template <int Order, bool Inner>
void dms_deg3_split(benchmark::State& state)
{
  Fixture& f = fixture(3);
  const std::vector<Sample>& s = Inner ? f.inner_samples : f.band_samples;
  std::size_t i = 0;
  for(auto _ : state) {
    const Sample& p = s[i++ % s.size()];
    benchmark::DoNotOptimize(f.spline->evaluate(p.first, p.second, Order));
  }
  state.SetItemsProcessed(state.iterations());
}

void dms_deg3_P_bpatch(benchmark::State& state)
{
  Fixture& f = fixture(3);
  const std::size_t n = f.inner_points.size();
  std::size_t i = 0;
  for(auto _ : state) {
    const auto& p = f.inner_points[i++ % n];
    benchmark::DoNotOptimize(f.spline->evaluate_b_patch(p.first, p.second, 0));
  }
  state.SetItemsProcessed(state.iterations());
}

void dms_deg3_P_full(benchmark::State& state)
{
  Fixture& f = fixture(3);
  std::size_t i = 0;
  for(auto _ : state) benchmark::DoNotOptimize(f.spline->evaluate_full(f.points[i++ & (number_of_points - 1)], 0));
  state.SetItemsProcessed(state.iterations());
}

// Cubic triangular Bezier patches, control points b_{ijk} (i+j+k = 3) in the order
// 300 210 201 120 111 102 030 021 012 003; de Casteljau written out by hand.
struct Bezier3
{
  std::vector<std::array<double, 30>> patches;
};

inline std::array<double, 3> eval_bezier3(const std::array<double, 30>& b, const std::array<double, 3>& l)
{
  const double u = l[0], v = l[1], w = l[2];
  std::array<double, 3> out;
  for(int d = 0; d < 3; ++d) {
    const double *c = b.data() + d;
    // level 1 (six points of degree 2)
    const double c200 = u * c[0] + v * c[3] + w * c[6];
    const double c110 = u * c[3] + v * c[9] + w * c[12];
    const double c101 = u * c[6] + v * c[12] + w * c[15];
    const double c020 = u * c[9] + v * c[18] + w * c[21];
    const double c011 = u * c[12] + v * c[21] + w * c[24];
    const double c002 = u * c[15] + v * c[24] + w * c[27];
    // level 2
    const double c100 = u * c200 + v * c110 + w * c101;
    const double c010 = u * c110 + v * c020 + w * c011;
    const double c001 = u * c101 + v * c011 + w * c002;
    out[d] = u * c100 + v * c010 + w * c001;
  }
  return out;
}

void bezier_deg3_P(benchmark::State& state)
{
  Fixture& f = fixture(3);
  Bezier3 bz;
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> u(-1, 1);
  bz.patches.resize(f.T.size());
  for(auto& p : bz.patches)
    for(double& c : p) c = u(gen);
  std::size_t i = 0;
  for(auto _ : state) {
    const Sample& s = f.samples[i++ & (number_of_points - 1)];
    benchmark::DoNotOptimize(eval_bezier3(bz.patches[s.first], s.second));
  }
  state.SetItemsProcessed(state.iterations());
}

} // namespace

BENCHMARK_TEMPLATE(dms_combined, 2, 0)->Name("dms_deg2_P");
BENCHMARK_TEMPLATE(dms_combined, 3, 0)->Name("dms_deg3_P");
BENCHMARK_TEMPLATE(dms_combined, 3, 1)->Name("dms_deg3_PD1");
BENCHMARK_TEMPLATE(dms_deg3_split, 0, true)->Name("dms_deg3_P_inner");
BENCHMARK_TEMPLATE(dms_deg3_split, 0, false)->Name("dms_deg3_P_band");
BENCHMARK_TEMPLATE(dms_deg3_split, 1, false)->Name("dms_deg3_PD1_band");
BENCHMARK(dms_deg3_P_bpatch);
BENCHMARK(dms_deg3_P_full);
BENCHMARK(bezier_deg3_P);
BENCHMARK_MAIN();
