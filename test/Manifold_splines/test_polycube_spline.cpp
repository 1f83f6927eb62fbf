// Tests of the polycube splines: the square complex of P and its exact unfoldings, the basis (the
// dropped functions are exactly those next to extraordinary corners, partition of unity, linear
// precision on a face, chart independence), the cone coordinates of the corner disks, the `.psp` file
// round trip and its refusals, and fits on a generated sphere (Surface_mesh and Polyhedron_3, any
// units) and on real meshes (skipped without data).
#include "polycube_shapes.h"
#include "test_support.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/IO/Polycube_spline_file.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/Polycube_map.h>
#include <CGAL/Manifold_splines/Polycube_spline_fitting.h>
#include <CGAL/Manifold_splines/Polycube_spline_rank.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <fstream>
#include <map>
#include <memory>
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

// the automatic map of a sphere of radius r (a subdivided box projected outward) at lattice 4
std::unique_ptr<CGAL::Polycube_map<Mesh>> sphere_map(Mesh& mesh, int n, double r)
{
  ms_test::soup_to_mesh(sphere_soup(n, r), mesh);
  MS::Polycube_map_options o;
  o.lattice_resolution = 4;
  return std::make_unique<CGAL::Polycube_map<Mesh>>(mesh, o);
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

namespace {

std::string read_text(const std::string& file)
{
  std::ifstream is(file);
  return std::string(std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>());
}

void write_text(const std::string& file, const std::string& text)
{
  std::ofstream(file) << text;
}

// `text` with the first occurrence of `from` replaced by `to`
std::string replaced(std::string text, const std::string& from, const std::string& to)
{
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if(at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

} // namespace

TEST(GeneratedPolycubeSpline, FileRoundTripIsExact)
{
  // a refined spline with random control points and corner polynomials
  const auto P = complex_of(ms_test::box(2, 3, 4, 1));
  MS::Polycube_spline_3 S(P, 4);
  S.refine({0, 5, 11});
  S.refine({0, 7});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for(auto& c : S.control_points()) c = {u(rng), u(rng), u(rng)};
  for(auto& cp : S.corner_patches()) {
    cp.coefficients.resize(MS::Polycube_spline_3::corner_polynomial_size(cp.degree));
    for(auto& c : cp.coefficients) c = {u(rng), u(rng), u(rng)};
  }
  S.corner_patches()[1].coefficients.clear();  // an unset patch stays unset
  const std::string file = ::testing::TempDir() + "/round_trip.psp";
  MS::IO::write_polycube_spline(file, S);
  const auto R = MS::IO::read_polycube_spline(file);
  ASSERT_EQ(R->number_of_control_points(), S.number_of_control_points());
  EXPECT_EQ(R->control_points(), S.control_points());
  EXPECT_EQ(R->knots(), S.knots());
  EXPECT_EQ(R->function_levels(), S.function_levels());
  EXPECT_EQ(R->refinements(), S.refinements());
  ASSERT_EQ(R->corner_patches().size(), S.corner_patches().size());
  for(std::size_t i = 0; i < S.corner_patches().size(); ++i)
    EXPECT_EQ(R->corner_patches()[i].coefficients, S.corner_patches()[i].coefficients);
  int compared = 0;
  std::uniform_real_distribution<double> w(0, 1);
  for(int trial = 0; trial < 500; ++trial) {
    const int s = int(rng() % unsigned(P->number_of_squares()));
    const double a = w(rng), b = w(rng);
    const bool unset = S.cone_coordinates(s, a, b).patch == 1;
    if(unset) {  // the patch without coefficients: S alone, which is undefined at the corner
      EXPECT_EQ(R->cone_coordinates(s, a, b).patch, 1);
      continue;
    }
    const auto x = S.evaluate(s, a, b), y = R->evaluate(s, a, b);
    EXPECT_EQ(x.value, y.value);
    EXPECT_EQ(x.normal, y.normal);
    ++compared;
  }
  EXPECT_GT(compared, 400);
  // writing what was read gives the same bytes
  const std::string again = ::testing::TempDir() + "/round_trip_again.psp";
  MS::IO::write_polycube_spline(again, *R);
  EXPECT_EQ(read_text(again), read_text(file));
}

TEST(GeneratedPolycubeSpline, MalformedFilesAreRefusedWithTheirLine)
{
  const auto P = complex_of(ms_test::box(1, 1, 2, 1));
  MS::Polycube_spline_3 S(P, 4);
  S.refine({2});
  for(std::size_t i = 0; i < S.number_of_control_points(); ++i) S.control_points()[i] = S.knots()[i];
  for(auto& cp : S.corner_patches()) cp.coefficients.assign(MS::Polycube_spline_3::corner_polynomial_size(cp.degree), {0, 0, 0});
  const std::string good = ::testing::TempDir() + "/good.psp", bad = ::testing::TempDir() + "/bad.psp";
  MS::IO::write_polycube_spline(good, S);
  const std::string text = read_text(good);
  ASSERT_NO_THROW(MS::IO::read_polycube_spline(good));
  const std::string squares = "squares " + std::to_string(P->number_of_squares()) + "\n";
  const std::string first_square = text.substr(text.find(squares) + squares.size(),
                                               text.find('\n', text.find(squares) + squares.size()) + 1 -
                                                 text.find(squares) - squares.size());
  const std::string controls = "control_points " + std::to_string(S.number_of_control_points()) + "\n";
  const std::size_t first_control = text.find(controls) + controls.size();
  const std::string one_control = text.substr(first_control, text.find('\n', first_control) + 1 - first_control);
  const std::string patches = "corner_patches " + std::to_string(S.corner_patches().size()) + "\n";
  const std::string first_patch = std::to_string(S.corner_patches().front().vertex);
  const std::vector<std::pair<std::string, std::string>> cases = {
    {"header", replaced(text, "POLYCUBE_SPLINE", "MANIFOLD_SPLINE")},
    {"version", replaced(text, "POLYCUBE_SPLINE 1", "POLYCUBE_SPLINE 2")},
    {"subdivisions", replaced(text, "subdivisions 4", "subdivisions 3")},
    {"huge count", replaced(text, squares, "squares 99999999999\n")},
    {"not an integer", replaced(text, first_square, "0.5" + first_square.substr(1))},
    {"P not closed", replaced(replaced(text, squares + first_square, squares), squares,
                              "squares " + std::to_string(P->number_of_squares() - 1) + "\n")},
    {"square index", replaced(text, "refinements 1\n1 2\n", "refinements 1\n1 " + std::to_string(P->number_of_squares()) + "\n")},
    {"refinements missing", replaced(text, "refinements 1\n1 2\n", "refinements 0\n")},
    {"control point missing", replaced(replaced(text, controls + one_control, controls), controls,
                                       "control_points " + std::to_string(S.number_of_control_points() - 1) + "\n")},
    {"not finite", replaced(text, controls + one_control, controls + "nan 0 0\n")},
    {"left over value", replaced(text, controls + one_control, controls + one_control.substr(0, one_control.size() - 1) + " 7\n")},
    {"corner valence", replaced(text, patches + first_patch + " 3 ", patches + first_patch + " 4 ")},
    {"coefficient count", replaced(text, " 4 1 15 ", " 4 1 14 ")},
    {"after end", text + "squares 1\n"},
    {"truncated", text.substr(0, text.size() / 2)},
  };
  for(const auto& [what, contents] : cases) {
    write_text(bad, contents);
    try {
      MS::IO::read_polycube_spline(bad);
      ADD_FAILURE() << what << ": read";
    } catch(const MS::Invalid_input& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("read_polycube_spline: '" + bad + "' line "), std::string::npos) << what << ": " << m;
    }
  }
  EXPECT_THROW(MS::IO::read_polycube_spline(::testing::TempDir() + "/absent.psp"), MS::Invalid_input);
}

TEST(GeneratedPolycubeSpline, EvaluationAtInputPointsIsChartIndependent)
{
  Mesh mesh;
  const auto sphere = sphere_map(mesh, 8, 2);
  const CGAL::Polycube_map<Mesh>& map = *sphere;
  const auto fit = MS::fit_polycube_spline(mesh, map);
  // a vertex seen from each of its faces: one point, although the faces lie on up to 3 faces of P
  std::map<Mesh::Vertex_index, std::vector<std::array<double, 3>>> seen;
  for(auto f : faces(mesh)) {
    int k = 0;
    for(auto v : vertices_around_face(halfedge(f, mesh), mesh)) {
      std::array<double, 3> b{0, 0, 0};
      b[k++] = 1;
      seen[v].push_back(MS::evaluate_polycube_spline(*fit.spline, mesh, map, f, b).value);
    }
  }
  double spread = 0, far = 0;
  for(const auto& [v, values] : seen) {
    for(const auto& x : values) spread = std::max(spread, dist(x, values.front()));
    const auto& p = mesh.point(v);
    far = std::max(far, dist(values.front(), {p.x(), p.y(), p.z()}));
  }
  EXPECT_LE(spread, 1e-12 * fit.report.diagonal);
  // the surface at a vertex's image is near the vertex (a residual of the fit, not a distance)
  EXPECT_LE(far, 0.02 * fit.report.diagonal);
  const auto f = *faces(mesh).begin();
  EXPECT_THROW(MS::evaluate_polycube_spline(*fit.spline, mesh, map, f, {0.5, 0.6, -0.1}), MS::Invalid_input);
  EXPECT_THROW(MS::evaluate_polycube_spline(*fit.spline, mesh, map, f, {0.5, 0.6, 0.0}), MS::Invalid_input);
}

TEST(GeneratedPolycubeSpline, RankTestFlagsTheDependentHierarchicalBasis)
{
  const auto P = complex_of(ms_test::box(1, 1, 3, 1));
  MS::Polycube_spline_3 S(P, 4);
  const auto base = MS::polycube_spline_collocation_rank(S);
  EXPECT_EQ(base.functions, S.number_of_control_points());
  EXPECT_TRUE(base.independent()) << base.rank << " of " << base.functions;
  // a square away from the corners: the next level there holds the 5 × 5 children of each of the
  // 3 × 3 coarse knots inside it, so those 9 coarse functions are combinations of finer ones
  int s = 0;
  auto regular = [&](int q) {
    for(int k = 0; k < 4; ++k)
      if(P->vertices()[std::size_t(P->vertex(q, k))].k() != 4) return false;
    return true;
  };
  while(!regular(s)) ++s;
  S.refine({s});
  const auto refined = MS::polycube_spline_collocation_rank(S);
  EXPECT_EQ(refined.functions, S.number_of_control_points());
  EXPECT_FALSE(refined.independent());
  EXPECT_EQ(refined.functions - refined.rank, 9u);
}

TEST(GeneratedPolycubeSpline, BudgetBelowTheCoarsestSplineIsRefused)
{
  Mesh mesh;
  const auto sphere = sphere_map(mesh, 6, 1);
  const CGAL::Polycube_map<Mesh>& map = *sphere;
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

TEST(GeneratedPolycubeSpline, LatticeWithinTheBudget)
{
  Mesh mesh;
  const auto sphere = sphere_map(mesh, 12, 1);
  const CGAL::Polycube_map<Mesh>& map = *sphere;
  ASSERT_EQ(map.corners().size(), 8u);
  MS::Polycube_spline_fit_options fo;
  const std::size_t size = MS::coarsest_polycube_spline_size(map, fo);
  // 16 knots per square and 2 more (genus 0), less 1 + 2·3 at each corner, and 15 coefficients there
  EXPECT_EQ(size, 16 * map.polycube_squares().size() + 2 - 8 * 7 + 8 * 15);
  // the choice of the lattice, through a stand-in map: a 1 × 1 × r/4 box at lattice r, none at 12
  struct Cube_map
  {
    struct Options { int lattice_resolution = 0; };
    Cube_map(const Mesh&, const Options& o)
    {
      if(o.lattice_resolution == 12) throw MS::Numerical_failure("not bijective at 12");
      const int a = o.lattice_resolution / 4;
      squares = complex_of(ms_test::box(1, 1, a, 1))->squares();
    }
    const std::vector<MS::internal::Polycube_square>& polycube_squares() const { return squares; }
    std::vector<MS::internal::Polycube_square> squares;
  };
  const Cube_map at8(mesh, {8}), at16(mesh, {16});
  const std::size_t size8 = MS::coarsest_polycube_spline_size(at8, fo), size16 = MS::coarsest_polycube_spline_size(at16, fo);
  ASSERT_LT(size8, size16);
  fo.max_control_points = size16 - 1;  // 16 is too large, 12 fails, 8 fits
  const auto [fits, lattice] = MS::polycube_map_within_budget<Cube_map>(mesh, Cube_map::Options(), fo, {16, 12, 8, 4});
  EXPECT_EQ(lattice, 8);
  EXPECT_EQ(fits->polycube_squares().size(), 4u * 2 + 2);
  fo.max_control_points = size16;
  EXPECT_EQ(MS::polycube_map_within_budget<Cube_map>(mesh, Cube_map::Options(), fo, {16, 12, 8}).second, 16);
  fo.max_control_points = MS::coarsest_polycube_spline_size(Cube_map(mesh, {4}), fo) - 1;
  try {
    MS::polycube_map_within_budget<Cube_map>(mesh, Cube_map::Options(), fo, {16, 12, 8, 4});
    ADD_FAILURE() << "a budget below every lattice's coarsest spline was accepted";
  } catch(const MS::Unsupported_configuration& e) {
    EXPECT_NE(std::string(e.what()).find("at lattice 4 the coarsest spline has"), std::string::npos) << e.what();
  }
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
