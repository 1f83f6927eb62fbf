// Tests of the polycube splines: the square complex of P and its exact unfoldings, the basis (the
// dropped functions are exactly those next to extraordinary corners, partition of unity, linear
// precision on a face, chart independence), the cone coordinates of the corner disks, and fits on a
// generated sphere (Surface_mesh and Polyhedron_3, any units) and on a real mesh (skipped without data).
#include "polycube_shapes.h"
#include "test_support.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/Polycube_map.h>
#include <CGAL/Manifold_splines/Polycube_spline_fitting.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

namespace MS = CGAL::Manifold_splines;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using Polyhedron = CGAL::Polyhedron_3<K>;

namespace {

// the unit squares of P for a voxel shape, through the automatic map of its exact surface
std::shared_ptr<MS::internal::Polycube_square_complex> complex_of(const ms_test::Triangle_soup& s)
{
  Mesh mesh;
  ms_test::soup_to_mesh(s, mesh);
  const CGAL::Polycube_map<Mesh> map(mesh);
  return std::make_shared<MS::internal::Polycube_square_complex>(map.polycube_squares());
}

// a sphere of radius r: a subdivided box projected outward
ms_test::Triangle_soup sphere_soup(int n, double r)
{
  ms_test::Triangle_soup s = ms_test::box(1, 1, 1, n);
  for(auto& p : s.points) {
    const double x = p[0] - 0.5, y = p[1] - 0.5, z = p[2] - 0.5, l = std::sqrt(x * x + y * y + z * z);
    p = {r * x / l, r * y / l, r * z / l};
  }
  return s;
}

double dist(const std::array<double, 3>& a, const std::array<double, 3>& b)
{
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// (a, b) of the point of square r on its edge m at parameter t (corner m to corner m+1)
std::array<double, 2> on_edge(int m, double t)
{
  const double c[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const auto& p = c[m];
  const auto& q = c[(m + 1) % 4];
  return {p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])};
}

} // namespace

TEST(GeneratedPolycubeSpline, SquareComplexOfAnLShape)
{
  const auto P = complex_of(ms_test::l_shape(1));
  std::map<int, int> k;
  int defect = 0;
  for(const auto& v : P->vertices()) {
    ++k[v.k()];
    defect += 4 - v.k();
  }
  EXPECT_EQ(defect, 8);  // Σ(4 − k) = 4χ
  EXPECT_EQ(k[5], 2);
  EXPECT_GE(k[3], 10);
  // every edge is shared with its reverse, and unfolding across it and back is the identity
  for(int s = 0; s < P->number_of_squares(); ++s)
    for(int e = 0; e < 4; ++e) {
      const auto [r, m] = P->across(s, e);
      EXPECT_EQ(P->across(r, m), std::make_pair(s, e));
      MS::internal::Square_placement p;
      p.square = s;
      p.origin = {3, -5};
      p.rotation = 1;
      const auto q = P->unfold_across(p, e, 8);
      EXPECT_TRUE(P->unfold_across(q, m, 8) == p);
      // the shared edge lands on the same segment of the plane from both squares
      const auto a = on_edge(e, 0.25), b = on_edge(m, 0.75);
      const auto x = p.map(a[0], a[1], 8), y = q.map(b[0], b[1], 8);
      EXPECT_EQ(x, y);
      EXPECT_EQ(dist(P->point(s, a[0], a[1]), P->point(r, b[0], b[1])), 0.0);
    }
}

TEST(GeneratedPolycubeSpline, DroppedFunctionsAreThoseNextToCorners)
{
  // a 2 × 3 × 4 box: 8 corners of k = 3, all at least 4 knot intervals apart at n = 4
  const auto P = complex_of(ms_test::box(2, 3, 4, 1));
  for(int n : {4, 8}) {
    MS::Polycube_spline_3 S(P, n);
    // V − E + F = 2 on the knot grid, a quad mesh: V = F + 2
    const std::size_t knots = std::size_t(P->number_of_squares()) * n * n + 2;
    // at a corner of k squares: the corner, one knot on each of its k edges, one in each square
    EXPECT_EQ(S.number_of_dropped_functions(), std::size_t(8 * (1 + 2 * 3)));
    EXPECT_EQ(S.number_of_control_points() + S.number_of_dropped_functions(), knots);
    EXPECT_EQ(S.corner_patches().size(), 8u);
  }
  EXPECT_THROW(MS::Polycube_spline_3(P, 2), MS::Invalid_input);
}

TEST(GeneratedPolycubeSpline, PartitionOfUnityLinearPrecisionChartIndependence)
{
  const auto P = complex_of(ms_test::l_shape(1));
  const int n = 8;
  MS::Polycube_spline_3 S(P, n);
  // control points at their knots: S reproduces P where every support lies in one face plane
  for(std::size_t i = 0; i < S.number_of_control_points(); ++i) S.control_points()[i] = S.knots()[i];
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<MS::Polycube_spline_3::Basis_term> terms;
  int interior = 0;
  for(int trial = 0; trial < 2000; ++trial) {
    const int s = int(rng() % unsigned(P->number_of_squares()));
    const double a = u(rng), b = u(rng);
    const double W = S.basis(s, a, b, terms);
    ASSERT_GT(W, 0);
    double sum = 0, sa = 0, sbb = 0;
    for(const auto& t : terms) { sum += t.value; sa += t.d_a; sbb += t.d_bb; }
    // Σ R = 1, so its derivatives vanish (their natural scale is n and n² per lattice unit)
    EXPECT_NEAR(sum, 1, 1e-13);
    EXPECT_LE(std::abs(sa), 1e-12 * n);
    EXPECT_LE(std::abs(sbb), 1e-12 * n * n);
    // all supports in the plane of the square: every basis knot on it
    bool flat = std::abs(W - 1) < 1e-14;  // no function dropped here
    const int axis = P->label(s) / 2;
    const double plane = double(P->square(s)[0][axis]);
    for(const auto& t : terms) flat = flat && S.knots()[std::size_t(t.index)][axis] == plane;
    if(!flat) continue;
    ++interior;
    std::array<double, 3> x, xa, xb;
    ASSERT_TRUE(S.evaluate_spline(s, a, b, x, xa, xb));
    EXPECT_LT(dist(x, P->point(s, a, b)), 1e-13);
  }
  EXPECT_GT(interior, 200);
  // random control points: one point of an edge seen from its two squares
  for(auto& c : S.control_points()) c = {u(rng), u(rng), u(rng)};
  double gap = 0;
  for(int s = 0; s < P->number_of_squares(); ++s)
    for(int e = 0; e < 4; ++e) {
      const auto [r, m] = P->across(s, e);
      for(double t : {0.13, 0.5, 0.77}) {
        const auto a = on_edge(e, t), b = on_edge(m, 1 - t);
        std::array<double, 3> x, y, d1, d2;
        if(!S.evaluate_spline(s, a[0], a[1], x, d1, d2) || !S.evaluate_spline(r, b[0], b[1], y, d1, d2)) continue;
        gap = std::max(gap, dist(x, y));
      }
    }
  EXPECT_LT(gap, 1e-12);
}

TEST(GeneratedPolycubeSpline, ConeCoordinatesAreSingleValued)
{
  const auto P = complex_of(ms_test::l_shape(1));  // corners of k = 3 and k = 5
  MS::Polycube_spline_3 S(P, 8);
  std::set<int> ks;
  for(int p = 0; p < int(S.corner_patches().size()); ++p) {
    const auto& fan = S.corner_fan(p);
    ks.insert(S.corner_patches()[p].k);
    double turn = 0;
    for(std::size_t i = 0; i < fan.size(); ++i) {
      const auto [s, c] = fan[i];
      const auto [r, rc] = fan[(i + 1) % fan.size()];
      const double y = 0.3 * S.corner_patches()[p].radius;
      const auto ab = MS::internal::corner_local(c, 0, y), ab2 = MS::internal::corner_local(rc, y, 0);
      const auto z1 = S.cone_coordinates(s, ab[0], ab[1]), z2 = S.cone_coordinates(r, ab2[0], ab2[1]);
      ASSERT_EQ(z1.patch, p);
      ASSERT_EQ(z2.patch, p);
      EXPECT_LT(std::abs(z1.zeta - z2.zeta), 1e-14);  // the sector edge seen from both sides
      EXPECT_NEAR(z1.rho, 0.3, 1e-14);
      // a point in the middle of each sector: the k sectors cover the ζ-disk once, 2π/k each
      const auto mid = MS::internal::corner_local(c, 0.2 * S.corner_patches()[p].radius, 0.2 * S.corner_patches()[p].radius);
      const double arg = std::arg(S.cone_coordinates(s, mid[0], mid[1]).zeta);
      const double expect = 2 * 3.14159265358979323846 * (i + 0.5) / double(fan.size());
      EXPECT_NEAR(std::remainder(arg - expect, 2 * 3.14159265358979323846), 0, 1e-12);
      turn += 2 * 3.14159265358979323846 / double(fan.size());
    }
    EXPECT_NEAR(turn, 2 * 3.14159265358979323846, 1e-12);
  }
  EXPECT_TRUE(ks.count(3) && ks.count(5));
}

template <class M>
MS::Polycube_spline_fit fit_sphere(double scale)
{
  ms_test::Triangle_soup s = sphere_soup(12, 3 * scale);
  M mesh;
  ms_test::soup_to_mesh(s, mesh);
  MS::Polycube_map_options o;
  o.lattice_resolution = 4;
  const CGAL::Polycube_map<M> map(mesh, o);
  return MS::fit_polycube_spline(mesh, map);
}

void expect_watertight_of_genus(const MS::Polycube_spline_tessellation& T, int genus)
{
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for(const auto& t : T.triangles)
    for(int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  for(const auto& [e, c] : edges) {
    ASSERT_EQ(c, 1);
    ASSERT_EQ(edges.count({e.second, e.first}), 1u);
  }
  const long long chi = (long long)T.points.size() - (long long)edges.size() / 2 + (long long)T.triangles.size();
  EXPECT_EQ(chi, 2 - 2 * genus);
}

TEST(GeneratedPolycubeSpline, SphereFitsBothWaysSmoothAndFoldFree)
{
  const auto fit = fit_sphere<Mesh>(1.0);
  const auto& r = fit.report;
  EXPECT_TRUE(r.tolerance_met);
  EXPECT_LE(r.input_to_surface_max_error, 5e-3);
  EXPECT_LE(r.surface_to_input_max_error, 5e-3);
  EXPECT_EQ(r.fold_triangles, 0u);
  EXPECT_LE(r.hole_normal_deviation_max_deg, 0.5);
  EXPECT_LE(r.hole_position_gap_max, 1e-9);
  EXPECT_EQ(r.corner_patches, 8);
  EXPECT_EQ(r.control_points, r.spline_control_points + r.corner_coefficients);
  expect_watertight_of_genus(fit.tessellation, 0);
  // the same fit on a Polyhedron_3, and in other units: the same relative figures
  const auto other = fit_sphere<Polyhedron>(1000.0);
  EXPECT_EQ(other.report.control_points, r.control_points);
  EXPECT_NEAR(other.report.max_error, r.max_error, 1e-9);
  EXPECT_NEAR(other.report.rms_error, r.rms_error, 1e-9);
  EXPECT_EQ(other.report.fold_triangles, 0u);
}

TEST(GeneratedPolycubeSpline, BudgetBelowTheCoarsestSplineIsRefused)
{
  Mesh mesh;
  ms_test::soup_to_mesh(sphere_soup(6, 1), mesh);
  MS::Polycube_map_options o;
  o.lattice_resolution = 4;
  const CGAL::Polycube_map<Mesh> map(mesh, o);
  MS::Polycube_spline_fit_options fo;
  fo.max_control_points = 50;
  EXPECT_THROW(MS::fit_polycube_spline(mesh, map, fo), MS::Invalid_input);
  MS::Polycube_spline_fit_options bad;
  bad.fairness = -1;
  EXPECT_THROW(MS::fit_polycube_spline(mesh, map, bad), MS::Invalid_input);
  bad = MS::Polycube_spline_fit_options();
  bad.tolerance = 0;
  EXPECT_THROW(MS::fit_polycube_spline(mesh, map, bad), MS::Invalid_input);
}

TEST(RealMeshPolycubeSpline, RockerArmWatertightAndSmooth)
{
  MS_REQUIRE_DATA_FILE(path, "closed_g1/c3d_rocker-arm.off");
  Mesh mesh;
  MS::read_triangle_mesh(path, mesh, MS::Mesh_reading_options());
  const CGAL::Polycube_map<Mesh> map(mesh);
  MS::Polycube_spline_fit_options fo;
  fo.max_control_points = 6000;
  const auto fit = MS::fit_polycube_spline(mesh, map, fo);
  const auto& r = fit.report;
  expect_watertight_of_genus(fit.tessellation, 1);
  EXPECT_LE(r.control_points, 6000u);
  EXPECT_LE(r.hole_normal_deviation_max_deg, 0.5);
  EXPECT_LE(r.hole_position_gap_max, 1e-9);
  // measured at this budget: 0.77 % input to surface, 0.59 % surface to input
  EXPECT_LT(r.max_error, 0.015);
  EXPECT_GT(r.max_error, 0.0);
  std::cout << "rocker arm: " << r.control_points << " control points, rms " << r.rms_error << ", input to surface "
            << r.input_to_surface_max_error << ", surface to input " << r.surface_to_input_max_error << ", folds "
            << r.fold_triangles << ", corner angle " << r.hole_normal_deviation_max_deg << " deg\n";
}

TEST(RealMeshPolycubeSpline, ToleranceMetBothWaysOnSpotAnd3holes)
{
  // the lattice is the finest of 16, 12, 8 whose coarsest spline fits the budget, as the command picks it
  const std::pair<const char*, int> cases[] = {{"closed_g0/spot.off", 8}, {"closed_g3plus/igl_3holes.off", 12}};
  int ran = 0;
  for(const auto& [rel, lattice] : cases) {
    const std::string path = ms_test::data_file(rel);
    if(path.empty()) continue;
    ++ran;
    Mesh mesh;
    MS::read_triangle_mesh(path, mesh, MS::Mesh_reading_options());
    MS::Polycube_map_options o;
    o.lattice_resolution = lattice;
    const CGAL::Polycube_map<Mesh> map(mesh, o);
    MS::Polycube_spline_fit_options fo;
    fo.max_control_points = 6000;
    const auto fit = MS::fit_polycube_spline(mesh, map, fo);
    const auto& r = fit.report;
    EXPECT_TRUE(r.tolerance_met) << rel;
    EXPECT_LE(r.input_to_surface_max_error, 5e-3) << rel;
    EXPECT_LE(r.surface_to_input_max_error, 5e-3) << rel;
    EXPECT_LE(r.control_points, 6000u) << rel;
    EXPECT_LE(r.hole_normal_deviation_max_deg, 0.5) << rel;
    EXPECT_LE(r.hole_position_gap_max, 1e-9) << rel;
    expect_watertight_of_genus(fit.tessellation, std::string(rel).find("3holes") != std::string::npos ? 3 : 0);
    std::cout << rel << ": " << r.control_points << " control points, rms " << r.rms_error << ", input to surface "
              << r.input_to_surface_max_error << ", surface to input " << r.surface_to_input_max_error << ", folds "
              << r.fold_triangles << "\n";
  }
  if(ran == 0) GTEST_SKIP() << "real meshes not found under '" << ms_test::data_dir() << "' (set MANIFOLD_SPLINES_DATA_DIR)";
}
