// Tests of layer 1 (input validation): generated soups, meshes and files for every reason code, on
// Surface_mesh and Polyhedron_3 with EPICK and Simple_cartesian<double>; then the real meshes of
// shared/data: every file of bad/ against bad/EXPECTED.tsv, and the good meshes against INDEX.tsv.
#include "test_support.h"

#include <CGAL/Manifold_splines/Mesh_validation.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace MS = CGAL::Manifold_splines;
using MS::Mesh_problem;

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel EPICK;
typedef CGAL::Simple_cartesian<double> SC;
typedef std::array<double, 3> P3;
typedef std::vector<std::vector<std::size_t> > Polys;

struct Soup
{
  std::vector<P3> points;
  Polys polygons;
};

Soup tetrahedron(double shift = 0)
{
  Soup s;
  s.points = {{shift + 0, 0, 0}, {shift + 1, 0, 0}, {shift + 0, 1, 0}, {shift + 0, 0, 1}};
  s.polygons = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return s;
}

Soup append(Soup a, const Soup& b)
{
  const std::size_t n = a.points.size();
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  for(auto poly : b.polygons) {
    for(auto& i : poly) i += n;
    a.polygons.push_back(poly);
  }
  return a;
}

// Two tetrahedra sharing vertex 0 (an hourglass): one component, one non-manifold vertex.
Soup hourglass()
{
  Soup s = tetrahedron();
  s.points.push_back({0, 0, -1});
  s.points.push_back({-1, 0, 0});
  s.points.push_back({0, -1, 0});
  // second tetrahedron on vertices 0, 4, 5, 6
  Polys t = {{0, 5, 4}, {0, 4, 6}, {4, 5, 6}, {0, 6, 5}};
  s.polygons.insert(s.polygons.end(), t.begin(), t.end());
  return s;
}

// A Möbius strip: n quads (split into triangles) around a circle, the last one glued with a twist.
Soup moebius(int n = 12)
{
  Soup s;
  const double pi = std::acos(-1.0);
  for(int i = 0; i < n; ++i) {
    const double t = 2 * pi * i / n, w = 0.3;
    for(int side = -1; side <= 1; side += 2) {
      const double r = 1 + side * w * std::cos(t / 2);
      s.points.push_back({r * std::cos(t), r * std::sin(t), side * w * std::sin(t / 2)});
    }
  }
  for(int i = 0; i < n; ++i) {
    std::size_t a = 2 * i, b = 2 * i + 1, c = 2 * ((i + 1) % n), d = 2 * ((i + 1) % n) + 1;
    if(i == n - 1) std::swap(c, d);  // the twist
    s.polygons.push_back({a, c, b});
    s.polygons.push_back({b, c, d});
  }
  return s;
}

std::string temp_file(const std::string& name, const std::string& content)
{
  const std::string path = (std::filesystem::temp_directory_path() / ("ms_validation_" + name)).string();
  std::ofstream out(path, std::ios::binary);
  out << content;
  return path;
}

std::string to_off(const Soup& s)
{
  std::ostringstream os;
  os.precision(17);
  os << "OFF\n" << s.points.size() << " " << s.polygons.size() << " 0\n";
  for(const auto& p : s.points) os << p[0] << " " << p[1] << " " << p[2] << "\n";
  for(const auto& f : s.polygons) {
    os << f.size();
    for(auto i : f) os << " " << i;
    os << "\n";
  }
  return os.str();
}

MS::Mesh_validation_report soup_report(const Soup& s, const MS::Mesh_validation_options& o = {})
{
  return MS::validate_polygon_soup(s.points, s.polygons, o);
}

// Reads `path` and returns the refusal report, or fails the test if it is accepted.
template <class Mesh>
MS::Mesh_validation_report expect_refused(const std::string& path, const MS::Mesh_reading_options& o = {})
{
  Mesh m;
  try {
    MS::Mesh_validation_report r = MS::read_triangle_mesh(path, m, o);
    ADD_FAILURE() << path << " accepted but should be refused:\n" << r.to_string();
    return r;
  } catch(const MS::Invalid_mesh& e) {
    EXPECT_FALSE(e.report().is_valid());
    return e.report();
  }
}

} // namespace

// ------------------------------------------------------------------------------------------------
// Generated soups: one test per reason code.

TEST(GeneratedSoup, TetrahedronIsValid)
{
  const auto r = soup_report(tetrahedron());
  EXPECT_TRUE(r.is_valid()) << r.to_string();
  EXPECT_TRUE(r.issues.empty()) << r.to_string();
  EXPECT_EQ(r.number_of_components, 1u);
  EXPECT_EQ(r.number_of_boundary_edges, 0u);
  EXPECT_EQ(r.number_of_faces, 4u);
}

TEST(GeneratedSoup, EmptyInput)
{
  Soup s;
  auto r = soup_report(s);
  EXPECT_TRUE(r.has_error(Mesh_problem::empty_input));
  s.points = {{0, 0, 0}};
  r = soup_report(s);
  EXPECT_TRUE(r.has_error(Mesh_problem::empty_input));
}

TEST(GeneratedSoup, NonManifoldEdge)
{
  Soup s;  // three triangles on edge (0,1)
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  s.polygons = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const auto r = soup_report(s);
  ASSERT_TRUE(r.has_error(Mesh_problem::non_manifold_edge)) << r.to_string();
  const MS::Mesh_issue* i = r.find(Mesh_problem::non_manifold_edge);
  EXPECT_EQ(i->count, 1u);
  ASSERT_EQ(i->elements.size(), 2u);
  EXPECT_EQ(i->elements[0], 0u);
  EXPECT_EQ(i->elements[1], 1u);
  EXPECT_FALSE(r.has(Mesh_problem::non_manifold_vertex)) << "an nm edge is not also reported as nm vertices";
}

TEST(GeneratedSoup, FlippedFaceIsInconsistentNotNonOrientable)
{
  Soup s = tetrahedron();
  std::swap(s.polygons[2][0], s.polygons[2][1]);
  const auto r = soup_report(s);
  EXPECT_TRUE(r.has_error(Mesh_problem::inconsistent_orientation)) << r.to_string();
  EXPECT_FALSE(r.has(Mesh_problem::non_orientable)) << r.to_string();
  EXPECT_EQ(r.find(Mesh_problem::inconsistent_orientation)->count, 3u);
}

TEST(GeneratedSoup, MoebiusStripIsNonOrientable)
{
  const auto r = soup_report(moebius());
  EXPECT_TRUE(r.has_error(Mesh_problem::non_orientable)) << r.to_string();
  EXPECT_FALSE(r.has(Mesh_problem::non_manifold_edge));
  EXPECT_FALSE(r.has(Mesh_problem::non_manifold_vertex));
  EXPECT_EQ(r.number_of_components, 1u);
}

TEST(GeneratedSoup, NonFiniteCoordinate)
{
  Soup s = tetrahedron();
  s.points[3][1] = std::numeric_limits<double>::quiet_NaN();
  auto r = soup_report(s);
  ASSERT_TRUE(r.has_error(Mesh_problem::non_finite_coordinate)) << r.to_string();
  EXPECT_EQ(r.find(Mesh_problem::non_finite_coordinate)->elements, std::vector<std::size_t>{3});
  s.points[3][1] = std::numeric_limits<double>::infinity();
  r = soup_report(s);
  EXPECT_TRUE(r.has_error(Mesh_problem::non_finite_coordinate));
}

TEST(GeneratedSoup, QuadIsNotTriangle)
{
  Soup s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  s.polygons = {{0, 1, 2, 3}};
  const auto r = soup_report(s);
  EXPECT_TRUE(r.has_error(Mesh_problem::not_triangle)) << r.to_string();
  EXPECT_EQ(r.find(Mesh_problem::not_triangle)->elements, std::vector<std::size_t>{0});
  EXPECT_FALSE(r.has(Mesh_problem::degenerate_face));
}

TEST(GeneratedSoup, DegenerateFaces)
{
  // zero area: exactly collinear corners
  Soup s = tetrahedron();
  s.points.push_back({0.5, 0.5, 0});  // on the segment (1,0,0)-(0,1,0)
  s.polygons.push_back({1, 2, 4});
  auto r = soup_report(s);
  ASSERT_TRUE(r.has_error(Mesh_problem::degenerate_face)) << r.to_string();
  EXPECT_EQ(r.find(Mesh_problem::degenerate_face)->elements, std::vector<std::size_t>{4});
  // repeated vertex index
  Soup t = tetrahedron();
  t.polygons[1] = {0, 1, 1};
  r = soup_report(t);
  EXPECT_TRUE(r.has_error(Mesh_problem::degenerate_face)) << r.to_string();
  // tiny but positive area: only with a tolerance
  Soup u = tetrahedron();
  u.points.push_back({0.5, 0.5 + 1e-9, 0});
  u.polygons.push_back({1, 4, 2});
  MS::Mesh_validation_options o;
  o.min_angle_sine = 0; // the area tolerance alone (the face is also a needle: sine 1e-9 < 1e-8)
  r = soup_report(u, o);
  EXPECT_FALSE(r.has(Mesh_problem::degenerate_face)) << r.to_string();
  r = soup_report(u);
  EXPECT_TRUE(r.has_error(Mesh_problem::degenerate_face)) << r.to_string();
  o.degenerate_area_tolerance = 1e-6;
  r = soup_report(u, o);
  EXPECT_TRUE(r.has_error(Mesh_problem::degenerate_face)) << r.to_string();
}

// Scale-free validation: a torus at 1e-100, 1 and 1e100 (moved away from the origin) gets the same
// verdict, with and without the relative area tolerance, and a real sliver is found at every scale.
// Before, the squared cross products underflowed at 1e-100: every face had "an area below the tolerance".
TEST(GeneratedSoup, VerdictDoesNotDependOnTheUnits)
{
  Soup base;
  const int n = 12, m = 6;
  const double pi = std::acos(-1.0);
  for(int j = 0; j < m; ++j)
    for(int i = 0; i < n; ++i) {
      const double u = 2 * pi * i / n, w = 2 * pi * j / m;
      base.points.push_back({(2 + 0.8 * std::cos(w)) * std::cos(u) + 7, (2 + 0.8 * std::cos(w)) * std::sin(u),
                             0.8 * std::sin(w)});
    }
  auto id = [&](int i, int j) { return std::size_t(((j + m) % m) * n + (i + n) % n); };
  for(int j = 0; j < m; ++j)
    for(int i = 0; i < n; ++i) {
      base.polygons.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      base.polygons.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  // a sliver: vertex 0 moved to 1e-9 of the diagonal from the segment of its neighbours 1 and n+1
  Soup sliver = base;
  for(int k = 0; k < 3; ++k) sliver.points[0][k] = 0.5 * (base.points[1][k] + base.points[n + 1][k]);
  sliver.points[0][2] += 1e-8;
  MS::Mesh_validation_options tol;
  tol.degenerate_area_tolerance = 1e-6;
  const std::vector<std::size_t> slivers{0}; // the face (0, 1, n+1)
  for(double scale : {1e-100, 1.0, 1e100}) {
    Soup a = base, b = sliver;
    for(Soup* q : {&a, &b})
      for(auto& p : q->points)
        for(double& x : p) x *= scale;
    const auto plain = soup_report(a), relative = soup_report(a, tol), thin = soup_report(b, tol);
    EXPECT_TRUE(plain.is_valid()) << scale << ": " << plain.to_string();
    EXPECT_TRUE(relative.is_valid()) << scale << ": " << relative.to_string();
    ASSERT_TRUE(thin.has_error(Mesh_problem::degenerate_face)) << scale << ": " << thin.to_string();
    EXPECT_EQ(thin.find(Mesh_problem::degenerate_face)->elements, slivers) << scale << ": " << thin.to_string();
  }
}

// A torus stretched 1e9 times along its axis (every triangle a needle, smallest angle sine 6e-10) is
// refused as degenerate, with the measured sine and the limit; stretched 1e3 times it is accepted.
// Before, it was accepted, and the 1-form came out with a conformal distortion of 2e7 while the fit
// failed with "non-finite cotan weight on edge 54 (degenerate triangle)".
TEST(GeneratedSoup, StretchedTorusNeedlesAreRefusedWithTheMeasuredSine)
{
  const int n = 40, m = 16;
  const double pi = std::acos(-1.0);
  auto torus = [&](double stretch) {
    Soup s;
    for(int j = 0; j < m; ++j)
      for(int i = 0; i < n; ++i) {
        const double u = 2 * pi * i / n, w = 2 * pi * j / m;
        s.points.push_back({(2 + 0.8 * std::cos(w)) * std::cos(u), (2 + 0.8 * std::cos(w)) * std::sin(u),
                            stretch * 0.8 * std::sin(w)});
      }
    auto id = [&](int i, int j) { return std::size_t(((j + m) % m) * n + (i + n) % n); };
    for(int j = 0; j < m; ++j)
      for(int i = 0; i < n; ++i) {
        s.polygons.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        s.polygons.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    return s;
  };
  const auto mild = soup_report(torus(1e3));
  EXPECT_TRUE(mild.is_valid()) << mild.to_string();
  const auto r = soup_report(torus(1e9));
  ASSERT_TRUE(r.has_error(Mesh_problem::degenerate_face)) << r.to_string();
  const std::string& msg = r.find(Mesh_problem::degenerate_face)->message;
  EXPECT_NE(msg.find("sine is below the limit 1e-08"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(smallest: 6."), std::string::npos) << msg; // 6.2e-10
  EXPECT_FALSE(r.has(Mesh_problem::self_intersection));
  // the limit is an option: 0 turns it off
  MS::Mesh_validation_options off;
  off.min_angle_sine = 0;
  EXPECT_TRUE(soup_report(torus(1e9), off).is_valid());
}

// A coordinate beyond `max_coordinate_magnitude` is a typed error naming the vertex and the limit,
// for soups, meshes and files (before: a crash or unbounded memory in the tree-cotree step).
TEST(GeneratedSoup, CoordinateBeyondTheLimit)
{
  Soup s = tetrahedron();
  s.points[2][0] = 1e155;
  const auto r = soup_report(s);
  ASSERT_TRUE(r.has_error(Mesh_problem::coordinate_out_of_range)) << r.to_string();
  const MS::Mesh_issue& i = *r.find(Mesh_problem::coordinate_out_of_range);
  EXPECT_EQ(i.elements, std::vector<std::size_t>{2});
  EXPECT_NE(i.message.find("1e+155"), std::string::npos) << i.message;
  EXPECT_NE(i.message.find("limit 1e+150"), std::string::npos) << i.message;
  EXPECT_STREQ(MS::to_string(Mesh_problem::coordinate_out_of_range), "coordinate_out_of_range");
  Soup at_limit = tetrahedron(); // the limit itself is accepted
  for(auto& p : at_limit.points)
    for(double& x : p) x *= -MS::max_coordinate_magnitude;
  EXPECT_TRUE(soup_report(at_limit).is_valid()) << soup_report(at_limit).to_string();
  const std::string path = temp_file("beyond_limit.off", to_off(s));
  const auto f = expect_refused<CGAL::Surface_mesh<EPICK::Point_3> >(path);
  EXPECT_TRUE(f.has_error(Mesh_problem::coordinate_out_of_range)) << f.to_string();
  std::remove(path.c_str());
}

TEST(GeneratedSoup, TwoComponents)
{
  const Soup s = append(tetrahedron(), tetrahedron(5));
  auto r = soup_report(s);
  ASSERT_TRUE(r.has_error(Mesh_problem::several_components)) << r.to_string();
  EXPECT_EQ(r.find(Mesh_problem::several_components)->count, 2u);
  EXPECT_EQ(r.number_of_components, 2u);
  MS::Mesh_validation_options o;
  o.allow_several_components = true;
  r = soup_report(s, o);
  EXPECT_TRUE(r.is_valid()) << r.to_string();
  EXPECT_TRUE(r.has(Mesh_problem::several_components));
}

TEST(GeneratedSoup, NonManifoldVertex)
{
  const auto r = soup_report(hourglass());
  ASSERT_TRUE(r.has_error(Mesh_problem::non_manifold_vertex)) << r.to_string();
  EXPECT_EQ(r.find(Mesh_problem::non_manifold_vertex)->elements, std::vector<std::size_t>{0});
  EXPECT_EQ(r.number_of_components, 1u);
  EXPECT_FALSE(r.has(Mesh_problem::non_manifold_edge));
}

TEST(GeneratedSoup, DuplicateAndUnreferencedVerticesAreWarnings)
{
  Soup s = tetrahedron();
  s.points.push_back({9, 9, 9});  // unreferenced
  s.points.push_back({0, 0, 1});  // same position as vertex 3; used by a face
  s.polygons[1] = {0, 1, 5};
  s.polygons[2] = {1, 2, 3};      // the surface is now open at vertex 3 / 5
  auto r = soup_report(s);
  EXPECT_TRUE(r.has(Mesh_problem::unreferenced_vertex)) << r.to_string();
  EXPECT_EQ(r.find(Mesh_problem::unreferenced_vertex)->elements, std::vector<std::size_t>{4});
  ASSERT_TRUE(r.has(Mesh_problem::duplicate_vertex_position)) << r.to_string();
  EXPECT_EQ(r.find(Mesh_problem::duplicate_vertex_position)->count, 1u);
  EXPECT_TRUE(r.is_valid()) << r.to_string();
}

TEST(GeneratedSoup, IndexOutOfRange)
{
  Soup s = tetrahedron();
  s.polygons[0][2] = 17;
  const auto r = soup_report(s);
  EXPECT_TRUE(r.has_error(Mesh_problem::vertex_index_out_of_range)) << r.to_string();
}

TEST(GeneratedSoup, KernelPointsAndToString)
{
  std::vector<SC::Point_3> pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  Polys f = {{0, 1, 2}};
  const auto r = MS::validate_polygon_soup(pts, f);
  EXPECT_TRUE(r.is_valid()) << r.to_string();
  EXPECT_EQ(r.number_of_boundary_edges, 3u);
  EXPECT_STREQ(MS::to_string(Mesh_problem::non_manifold_edge), "non_manifold_edge");
  EXPECT_STREQ(MS::to_string(Mesh_problem::unreadable_file), "unreadable_file");
  EXPECT_NE(soup_report(moebius()).to_string().find("non_orientable"), std::string::npos);
}

// ------------------------------------------------------------------------------------------------
// Generated meshes, on both halfedge structures and both kernels.

template <class M>
class GeneratedMesh : public ::testing::Test
{};
typedef ::testing::Types<CGAL::Surface_mesh<EPICK::Point_3>, CGAL::Surface_mesh<SC::Point_3>,
                         CGAL::Polyhedron_3<EPICK>, CGAL::Polyhedron_3<SC> >
    Mesh_types;
TYPED_TEST_SUITE(GeneratedMesh, Mesh_types);

template <class Mesh>
Mesh make_mesh(const Soup& s)
{
  typedef typename boost::property_traits<typename boost::property_map<Mesh, CGAL::vertex_point_t>::type>::value_type
      Point;
  std::vector<Point> pts;
  for(const auto& p : s.points) pts.push_back(Point(p[0], p[1], p[2]));
  Mesh m;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(pts, s.polygons, m);
  return m;
}

TYPED_TEST(GeneratedMesh, TetrahedronIsValid)
{
  const TypeParam m = make_mesh<TypeParam>(tetrahedron());
  const auto r = MS::validate_mesh(m);
  EXPECT_TRUE(r.is_valid()) << r.to_string();
  EXPECT_TRUE(r.issues.empty()) << r.to_string();
  EXPECT_EQ(r.number_of_faces, 4u);
  EXPECT_NO_THROW(MS::require_valid_mesh(m));
  // explicit named parameter and options
  MS::Mesh_validation_options o;
  o.check_self_intersections = false;
  EXPECT_TRUE(MS::validate_mesh(m, o, CGAL::parameters::vertex_point_map(get(CGAL::vertex_point, m))).is_valid());
  EXPECT_TRUE(MS::validate_mesh(m, CGAL::parameters::vertex_point_map(get(CGAL::vertex_point, m))).is_valid());
}

TYPED_TEST(GeneratedMesh, EmptyMesh)
{
  const TypeParam m;
  EXPECT_TRUE(MS::validate_mesh(m).has_error(Mesh_problem::empty_input));
  EXPECT_THROW(MS::require_valid_mesh(m), MS::Invalid_input);
}

TYPED_TEST(GeneratedMesh, TwoComponentsThrowTypedException)
{
  const TypeParam m = make_mesh<TypeParam>(append(tetrahedron(), tetrahedron(3)));
  try {
    MS::require_valid_mesh(m);
    FAIL() << "two components accepted";
  } catch(const MS::Invalid_mesh& e) {
    EXPECT_TRUE(e.report().has_error(Mesh_problem::several_components));
    EXPECT_NE(std::string(e.what()).find("several_components"), std::string::npos);
  }
  MS::Mesh_validation_options o;
  o.allow_several_components = true;
  EXPECT_TRUE(MS::validate_mesh(m, o).is_valid());
}

TYPED_TEST(GeneratedMesh, DegenerateFace)
{
  Soup s = tetrahedron();
  s.points[2] = {2, 0, 0};  // face (0,2,1) becomes collinear
  const TypeParam m = make_mesh<TypeParam>(s);
  const auto r = MS::validate_mesh(m);
  ASSERT_TRUE(r.has_error(Mesh_problem::degenerate_face)) << r.to_string();
  EXPECT_EQ(r.find(Mesh_problem::degenerate_face)->count, 1u);
}

TYPED_TEST(GeneratedMesh, NonFiniteCoordinate)
{
  Soup s = tetrahedron();
  s.points[1][0] = std::numeric_limits<double>::quiet_NaN();
  const TypeParam m = make_mesh<TypeParam>(s);
  const auto r = MS::validate_mesh(m);
  EXPECT_TRUE(r.has_error(Mesh_problem::non_finite_coordinate)) << r.to_string();
  EXPECT_FALSE(r.has(Mesh_problem::self_intersection));
}

TYPED_TEST(GeneratedMesh, QuadIsNotTriangle)
{
  Soup s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  s.polygons = {{0, 1, 2, 3}};
  const TypeParam m = make_mesh<TypeParam>(s);
  EXPECT_TRUE(MS::validate_mesh(m).has_error(Mesh_problem::not_triangle));
}

TYPED_TEST(GeneratedMesh, PinchedVertex)
{
  // A bow tie: two triangles sharing only vertex 0 -- representable by a halfedge structure.
  TypeParam m;
  typedef typename boost::graph_traits<TypeParam>::vertex_descriptor V;
  typedef typename boost::property_traits<typename boost::property_map<TypeParam, CGAL::vertex_point_t>::type>::value_type
      Point;
  std::vector<V> v;
  const double c[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  for(auto& p : c) {
    v.push_back(add_vertex(m));
    put(get(CGAL::vertex_point, m), v.back(), Point(p[0], p[1], p[2]));
  }
  ASSERT_NE(CGAL::Euler::add_face(std::vector<V>{v[0], v[1], v[2]}, m), boost::graph_traits<TypeParam>::null_face());
  ASSERT_NE(CGAL::Euler::add_face(std::vector<V>{v[0], v[3], v[4]}, m), boost::graph_traits<TypeParam>::null_face());
  const auto r = MS::validate_mesh(m);
  ASSERT_TRUE(r.has_error(Mesh_problem::non_manifold_vertex)) << r.to_string();
  EXPECT_EQ(r.find(Mesh_problem::non_manifold_vertex)->elements, std::vector<std::size_t>{0});
  EXPECT_EQ(r.number_of_components, 1u);
}

TYPED_TEST(GeneratedMesh, SelfIntersectionIsAWarning)
{
  // Two triangles on edge (0,1), folded flat onto each other: a disk that overlaps itself.
  Soup s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.25, 0.25, 0}};
  s.polygons = {{0, 1, 2}, {1, 0, 3}};
  const TypeParam m = make_mesh<TypeParam>(s);
  auto r = MS::validate_mesh(m);
  EXPECT_TRUE(r.is_valid()) << r.to_string();
  ASSERT_TRUE(r.has(Mesh_problem::self_intersection)) << r.to_string();
  EXPECT_EQ(r.find(Mesh_problem::self_intersection)->severity, MS::Severity::warning);
  EXPECT_EQ(r.find(Mesh_problem::self_intersection)->count, 1u);
  MS::Mesh_validation_options o;
  o.check_self_intersections = false;
  EXPECT_FALSE(MS::validate_mesh(m, o).has(Mesh_problem::self_intersection));
  o.check_self_intersections = true;
  o.self_intersection_face_limit = 1;
  r = MS::validate_mesh(m, o);
  EXPECT_FALSE(r.has(Mesh_problem::self_intersection));
  EXPECT_FALSE(r.notes.empty());
}

TYPED_TEST(GeneratedMesh, IsolatedVertexWarning)
{
  TypeParam m = make_mesh<TypeParam>(tetrahedron());
  add_vertex(m);
  put(get(CGAL::vertex_point, m), *std::prev(vertices(m).end()),
      typename boost::property_traits<typename boost::property_map<TypeParam, CGAL::vertex_point_t>::type>::value_type(5, 5, 5));
  const auto r = MS::validate_mesh(m);
  EXPECT_TRUE(r.is_valid()) << r.to_string();
  EXPECT_TRUE(r.has(Mesh_problem::unreferenced_vertex)) << r.to_string();
}

TEST(GeneratedMeshExactKernel, CompilesAndValidatesWithEpeck)
{
  // Decisions go through EPICK whatever the kernel; an exact-constructions kernel works too.
  typedef CGAL::Exact_predicates_exact_constructions_kernel EPECK;
  const auto m = make_mesh<CGAL::Surface_mesh<EPECK::Point_3> >(tetrahedron());
  const auto r = MS::validate_mesh(m);
  EXPECT_TRUE(r.is_valid()) << r.to_string();
  EXPECT_TRUE(r.issues.empty()) << r.to_string();
}

// ------------------------------------------------------------------------------------------------
// Generated files through read_triangle_mesh().

template <class M>
class GeneratedFile : public ::testing::Test
{};
typedef ::testing::Types<CGAL::Surface_mesh<EPICK::Point_3>, CGAL::Polyhedron_3<SC> > File_mesh_types;
TYPED_TEST_SUITE(GeneratedFile, File_mesh_types);

TYPED_TEST(GeneratedFile, TetrahedronInEveryFormat)
{
  TypeParam m;
  auto r = MS::read_triangle_mesh(temp_file("tetra.off", to_off(tetrahedron())), m);
  EXPECT_TRUE(r.is_valid()) << r.to_string();
  EXPECT_EQ(num_faces(m), 4u);
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
  r = MS::read_triangle_mesh(temp_file("tetra.obj", obj), m);
  EXPECT_TRUE(r.is_valid()) << r.to_string();
  EXPECT_EQ(num_faces(m), 4u);
  // ASCII STL: every facet has its own corners, welded on exact coordinates.
  const Soup t = tetrahedron();
  std::ostringstream stl;
  stl << "solid t\n";
  for(const auto& f : t.polygons) {
    stl << "facet normal 0 0 0\nouter loop\n";
    for(auto i : f) stl << "vertex " << t.points[i][0] << " " << t.points[i][1] << " " << t.points[i][2] << "\n";
    stl << "endloop\nendfacet\n";
  }
  stl << "endsolid t\n";
  r = MS::read_triangle_mesh(temp_file("tetra.stl", stl.str()), m);
  EXPECT_TRUE(r.is_valid()) << r.to_string();
  EXPECT_EQ(num_vertices(m), 4u);
  EXPECT_EQ(num_faces(m), 4u);
  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
                          "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  r = MS::read_triangle_mesh(temp_file("tetra.ply", ply), m);
  EXPECT_TRUE(r.is_valid()) << r.to_string();
  EXPECT_EQ(num_faces(m), 4u);
  // OFF variants: counts on the header line, comments, vertex colours, RGB / RGBA / indexed face colours.
  const std::string coff = "COFF 4 4 0 # counts on the header line\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n"
                           "0 1 0 0 0 255 255\n\n0 0 1 9 9 9 255\n3 0 2 1 255 0 0\n3 0 1 3 0.5 0.5 0.5 1\n"
                           "3 1 2 3 7\n3 0 3 2\n";
  r = MS::read_triangle_mesh(temp_file("tetra_colours.off", coff), m);
  EXPECT_TRUE(r.is_valid()) << r.to_string();
  EXPECT_EQ(num_faces(m), 4u);
}

TYPED_TEST(GeneratedFile, EmptyMissingAndMalformedFiles)
{
  auto r = expect_refused<TypeParam>(temp_file("empty.off", ""));
  EXPECT_TRUE(r.has_error(Mesh_problem::empty_input)) << r.to_string();
  r = expect_refused<TypeParam>(temp_file("blank.off", "\n  \n# only a comment\n"));
  EXPECT_TRUE(r.has_error(Mesh_problem::empty_input)) << r.to_string();
  r = expect_refused<TypeParam>("/nonexistent/dir/mesh.off");
  EXPECT_TRUE(r.has_error(Mesh_problem::unreadable_file)) << r.to_string();
  // A face record announcing 4 vertices followed by 3 indices and an RGBA colour (line 8).
  const std::string bad = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n4 0 1 3 1.0 0.0 0.0 0.75\n3 1 2 3\n3 0 3 2\n";
  r = expect_refused<TypeParam>(temp_file("malformed.off", bad));
  ASSERT_TRUE(r.has_error(Mesh_problem::unreadable_file)) << r.to_string();
  EXPECT_NE(r.find(Mesh_problem::unreadable_file)->message.find("line 8"), std::string::npos) << r.to_string();
  // Too few faces, garbage header, index out of range, wrong counts.
  r = expect_refused<TypeParam>(temp_file("short.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n"));
  EXPECT_TRUE(r.has_error(Mesh_problem::unreadable_file)) << r.to_string();
  r = expect_refused<TypeParam>(temp_file("header.off", "PLY\n"));
  EXPECT_TRUE(r.has_error(Mesh_problem::unreadable_file)) << r.to_string();
  r = expect_refused<TypeParam>(temp_file("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"));
  ASSERT_TRUE(r.has_error(Mesh_problem::unreadable_file)) << r.to_string();
  EXPECT_NE(r.find(Mesh_problem::unreadable_file)->message.find("line 6"), std::string::npos) << r.to_string();
  r = expect_refused<TypeParam>(temp_file("garbage.obj", "this is not a mesh\n"));
  EXPECT_FALSE(r.is_valid());
  r = expect_refused<TypeParam>(temp_file("noformat.xyz9", "1 2 3\n"));
  EXPECT_TRUE(r.has_error(Mesh_problem::unreadable_file)) << r.to_string();
}

TYPED_TEST(GeneratedFile, DefectsAreRefusedWithTheirReason)
{
  Soup quad;
  quad.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  quad.polygons = {{0, 1, 2, 3}};
  EXPECT_TRUE(expect_refused<TypeParam>(temp_file("quad.off", to_off(quad))).has_error(Mesh_problem::not_triangle));
  Soup nan = tetrahedron();
  const std::string off = "OFF\n4 4 0\n0 0 0\n1 0 nan\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  EXPECT_TRUE(expect_refused<TypeParam>(temp_file("nan.off", off)).has_error(Mesh_problem::non_finite_coordinate));
  Soup fan;
  fan.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  fan.polygons = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  EXPECT_TRUE(expect_refused<TypeParam>(temp_file("fan.off", to_off(fan))).has_error(Mesh_problem::non_manifold_edge));
  EXPECT_TRUE(expect_refused<TypeParam>(temp_file("moebius.off", to_off(moebius()))).has_error(Mesh_problem::non_orientable));
  Soup zero = tetrahedron();
  zero.points[2] = {2, 0, 0};
  EXPECT_TRUE(expect_refused<TypeParam>(temp_file("zero.off", to_off(zero))).has_error(Mesh_problem::degenerate_face));
  const std::string two = temp_file("two.off", to_off(append(tetrahedron(), tetrahedron(4))));
  EXPECT_TRUE(expect_refused<TypeParam>(two).has_error(Mesh_problem::several_components));
  MS::Mesh_reading_options o;
  o.allow_several_components = true;
  TypeParam m;
  EXPECT_TRUE(MS::read_triangle_mesh(two, m, o).is_valid());
  EXPECT_EQ(num_faces(m), 8u);
}

TYPED_TEST(GeneratedFile, RepairsAreReported)
{
  Soup flipped = tetrahedron();
  std::swap(flipped.polygons[2][0], flipped.polygons[2][1]);
  const std::string f = temp_file("flipped.off", to_off(flipped));
  EXPECT_TRUE(expect_refused<TypeParam>(f).has_error(Mesh_problem::inconsistent_orientation));
  MS::Mesh_reading_options o;
  o.orient_if_possible = true;
  TypeParam m;
  auto r = MS::read_triangle_mesh(f, m, o);
  EXPECT_TRUE(r.is_valid()) << r.to_string();
  ASSERT_EQ(r.repairs.size(), 1u) << r.to_string();
  EXPECT_NE(r.repairs[0].find("re-oriented 1 face"), std::string::npos) << r.to_string();
  EXPECT_TRUE(CGAL::is_closed(m));

  const std::string h = temp_file("hourglass.off", to_off(hourglass()));
  EXPECT_TRUE(expect_refused<TypeParam>(h).has_error(Mesh_problem::non_manifold_vertex));
  MS::Mesh_reading_options split;
  split.split_non_manifold_vertices = true;
  // Splitting the pinch leaves two spheres: refused for that reason now, unless allowed.
  r = expect_refused<TypeParam>(h, split);
  EXPECT_FALSE(r.has(Mesh_problem::non_manifold_vertex)) << r.to_string();
  EXPECT_TRUE(r.has_error(Mesh_problem::several_components)) << r.to_string();
  split.allow_several_components = true;
  r = MS::read_triangle_mesh(h, m, split);
  EXPECT_TRUE(r.is_valid()) << r.to_string();
  ASSERT_FALSE(r.repairs.empty());
  EXPECT_NE(r.repairs[0].find("non-manifold"), std::string::npos) << r.to_string();
  EXPECT_EQ(num_vertices(m), 8u);
}

// Vertices no face uses are dropped (a fit would take them for data); `source_vertex` maps every mesh
// vertex to its file vertex, also through the copies of a pinch-vertex repair.
TYPED_TEST(GeneratedFile, UnreferencedVerticesDroppedAndMappedToTheFile)
{
  Soup s = tetrahedron();
  s.points.insert(s.points.begin() + 2, std::array<double, 3>{{7, 7, 7}}); // unreferenced, in the middle
  for(auto& f : s.polygons)
    for(auto& i : f)
      if(i >= 2) ++i;
  s.points.push_back({{9, 9, 9}});
  TypeParam m;
  auto r = MS::read_triangle_mesh(temp_file("tetra_unreferenced.off", to_off(s)), m);
  EXPECT_TRUE(r.is_valid()) << r.to_string();
  EXPECT_TRUE(r.has(Mesh_problem::unreferenced_vertex)) << r.to_string();
  ASSERT_EQ(r.repairs.size(), 1u) << r.to_string();
  EXPECT_NE(r.repairs[0].find("dropped 2 vertex(es) that no face uses (file vertices 2, 5)"), std::string::npos)
    << r.to_string();
  EXPECT_EQ(num_vertices(m), 4u);
  EXPECT_EQ(r.number_of_vertices, 4u);
  EXPECT_EQ(r.number_of_source_vertices, 6u);
  auto check_sources = [&](const Soup& file) {
    ASSERT_EQ(r.source_vertex.size(), num_vertices(m));
    std::size_t k = 0;
    for(auto v : vertices(m)) {
      const auto& p = get(CGAL::vertex_point, m, v);
      const auto& q = file.points[r.source_vertex[k++]];
      EXPECT_EQ(CGAL::to_double(p.x()), q[0]);
      EXPECT_EQ(CGAL::to_double(p.y()), q[1]);
      EXPECT_EQ(CGAL::to_double(p.z()), q[2]);
    }
  };
  check_sources(s);

  MS::Mesh_reading_options split;
  split.split_non_manifold_vertices = true;
  split.allow_several_components = true;
  r = MS::read_triangle_mesh(temp_file("hourglass_sources.off", to_off(hourglass())), m, split);
  EXPECT_EQ(num_vertices(m), 8u);
  EXPECT_EQ(r.number_of_source_vertices, 7u);
  check_sources(hourglass());
  EXPECT_EQ(std::count(r.source_vertex.begin(), r.source_vertex.end(), std::size_t(0)), 2) << "the pinch and its copy";
}

// ------------------------------------------------------------------------------------------------
// Real meshes.

namespace {

std::vector<std::vector<std::string> > read_tsv(const std::string& path)
{
  std::vector<std::vector<std::string> > rows;
  std::ifstream in(path);
  std::string line;
  while(std::getline(in, line)) {
    if(!line.empty() && line.back() == '\r') line.pop_back();
    if(line.empty()) continue;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    while(std::getline(ls, cell, '\t')) cells.push_back(cell);
    if(!line.empty() && line.back() == '\t') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

// "non-manifold edge" -> Mesh_problem::non_manifold_edge ("unreadable input" -> unreadable_file).
bool problem_from_phrase(std::string phrase, Mesh_problem& p)
{
  while(!phrase.empty() && phrase.front() == ' ') phrase.erase(phrase.begin());
  while(!phrase.empty() && phrase.back() == ' ') phrase.pop_back();
  for(char& c : phrase)
    if(c == ' ' || c == '-') c = '_';
  if(phrase.compare(0, 10, "unreadable") == 0) phrase = "unreadable_file";
  for(int i = 0; i <= static_cast<int>(Mesh_problem::vertex_index_out_of_range); ++i)
    if(phrase == MS::to_string(static_cast<Mesh_problem>(i))) {
      p = static_cast<Mesh_problem>(i);
      return true;
    }
  return false;
}

struct Expected_outcome
{
  bool accept = false;
  std::vector<Mesh_problem> problems;  // all must be errors of the refusal
  MS::Mesh_reading_options alternative;  // the "(or ...)" way to go on, if any
  bool has_alternative = false;
};

Expected_outcome parse_outcome(const std::string& text)
{
  Expected_outcome e;
  if(text.compare(0, 6, "accept") == 0) {
    e.accept = true;
    return e;
  }
  EXPECT_EQ(text.compare(0, 7, "refuse:"), 0) << "unknown outcome '" << text << "'";
  std::string list = text.substr(7);
  const std::size_t paren = list.find('(');
  std::string alt;
  if(paren != std::string::npos) {
    alt = list.substr(paren);
    list = list.substr(0, paren);
  }
  std::size_t start = 0;
  while(start <= list.size()) {
    std::size_t slash = list.find('/', start);
    if(slash == std::string::npos) slash = list.size();
    Mesh_problem p;
    const std::string phrase = list.substr(start, slash - start);
    if(problem_from_phrase(phrase, p)) e.problems.push_back(p);
    else ADD_FAILURE() << "unknown problem '" << phrase << "' in outcome '" << text << "'";
    start = slash + 1;
  }
  if(alt.find("split") != std::string::npos) {
    e.has_alternative = true;
    e.alternative.split_non_manifold_vertices = true;
  }
  if(alt.find("re-orient") != std::string::npos) {
    e.has_alternative = true;
    e.alternative.orient_if_possible = true;
  }
  if(alt.find("per component") != std::string::npos) {
    e.has_alternative = true;
    e.alternative.allow_several_components = true;
  }
  return e;
}

double seconds_since(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class Mesh>
void check_bad_file(const std::string& dir, const std::vector<std::string>& row)
{
  const std::string path = dir + "/" + row[0];
  SCOPED_TRACE(row[0] + " (" + row[2] + ")");
  const Expected_outcome e = parse_outcome(row[2]);
  Mesh m;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const MS::Mesh_validation_report r = MS::read_triangle_mesh(path, m);
    EXPECT_TRUE(e.accept) << "accepted:\n" << r.to_string();
    std::cout << "  " << row[0] << ": accepted (" << seconds_since(t0) << " s)\n" << r.to_string();
  } catch(const MS::Invalid_mesh& ex) {
    const MS::Mesh_validation_report& r = ex.report();
    EXPECT_FALSE(e.accept) << "refused:\n" << r.to_string();
    for(Mesh_problem p : e.problems) {
      EXPECT_TRUE(r.has_error(p)) << "expected error " << MS::to_string(p) << ", got:\n" << r.to_string();
    }
    std::cout << "  " << row[0] << ": refused (" << seconds_since(t0) << " s)\n" << r.to_string();
  }
  if(!e.has_alternative) return;
  // The "(or ...)" alternative: the relaxed problem must be gone (repaired or allowed).
  try {
    const MS::Mesh_validation_report r = MS::read_triangle_mesh(path, m, e.alternative);
    EXPECT_TRUE(r.is_valid());
    if(e.alternative.split_non_manifold_vertices || e.alternative.orient_if_possible) {
      EXPECT_FALSE(r.repairs.empty()) << r.to_string();
    }
    std::cout << "    with the alternative: accepted\n" << r.to_string();
  } catch(const MS::Invalid_mesh& ex) {
    const MS::Mesh_validation_report& r = ex.report();
    if(e.alternative.split_non_manifold_vertices) {
      EXPECT_FALSE(r.has_error(Mesh_problem::non_manifold_vertex)) << r.to_string();
    }
    if(e.alternative.orient_if_possible) {
      EXPECT_FALSE(r.has_error(Mesh_problem::inconsistent_orientation)) << r.to_string();
    }
    if(e.alternative.allow_several_components) {
      EXPECT_FALSE(r.has_error(Mesh_problem::several_components)) << r.to_string();
    }
    std::cout << "    with the alternative: refused\n" << r.to_string();
  }
}

} // namespace

TEST(RealMeshBad, EveryFileHasItsExpectedOutcome)
{
  MS_REQUIRE_DATA_FILE(tsv, "bad/EXPECTED.tsv");
  const std::string dir = std::filesystem::path(tsv).parent_path().string();
  const auto rows = read_tsv(tsv);
  ASSERT_GT(rows.size(), 1u);
  std::set<std::string> listed;
  for(std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_GE(rows[i].size(), 3u) << "malformed row " << i;
    listed.insert(rows[i][0]);
    check_bad_file<CGAL::Surface_mesh<EPICK::Point_3> >(dir, rows[i]);
    check_bad_file<CGAL::Polyhedron_3<SC> >(dir, rows[i]);
  }
  // every mesh of bad/ must be described in EXPECTED.tsv
  for(const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if(name != "EXPECTED.tsv" && name.find('.') != std::string::npos) {
      EXPECT_TRUE(listed.count(name)) << name << " is in bad/ but not in EXPECTED.tsv";
    }
  }
}

TEST(RealMeshBad, SoupCountsMatchIndex)
{
  // The counts of INDEX.tsv (computed by an independent script) for the bad meshes it describes.
  MS_REQUIRE_DATA_FILE(index, "INDEX.tsv");
  const std::string dir = std::filesystem::path(index).parent_path().string();
  const auto rows = read_tsv(index);
  std::map<std::string, std::size_t> col;
  for(std::size_t k = 0; k < rows[0].size(); ++k) col[rows[0][k]] = k;
  for(std::size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    if(row[col["class"]] != "bad") continue;
    SCOPED_TRACE(row[0]);
    const auto off = MS::internal::read_off_strict(dir + "/" + row[0]);
    if(!off.ok) {
      // malformed on purpose (tested above); INDEX.tsv describes what a lenient reader made of it
      std::cout << "  " << row[0] << ": not parsed (" << off.error << ")\n";
      continue;
    }
    const auto r = MS::validate_polygon_soup(off.points, off.polygons);
    auto count = [&](Mesh_problem p) { return r.has(p) ? r.find(p)->count : std::size_t(0); };
    EXPECT_EQ(count(Mesh_problem::non_manifold_edge), std::stoul(row[col["nm_edges"]])) << r.to_string();
    EXPECT_EQ(count(Mesh_problem::non_manifold_vertex), std::stoul(row[col["nm_vertices"]])) << r.to_string();
    EXPECT_EQ(r.number_of_components, std::stoul(row[col["components"]])) << r.to_string();
    EXPECT_EQ(count(Mesh_problem::duplicate_vertex_position), std::stoul(row[col["duplicate_vertex_positions"]]))
        << r.to_string();
    const std::string orient = row[col["orientation"]];
    EXPECT_EQ(r.has(Mesh_problem::non_orientable), orient == "non-orientable") << r.to_string();
    if(orient == "orientable-but-inconsistent") {
      EXPECT_EQ(count(Mesh_problem::inconsistent_orientation), std::stoul(row[col["inconsistent_edges"]]))
          << r.to_string();
    }
  }
}

namespace {

// Reads a good mesh and compares the report with its INDEX.tsv row.
template <class Mesh>
void check_good_row(const std::string& dir, const std::vector<std::string>& row, std::map<std::string, std::size_t>& col)
{
  SCOPED_TRACE(row[0]);
  Mesh m;
  const auto t0 = std::chrono::steady_clock::now();
  MS::Mesh_validation_report r;
  try {
    r = MS::read_triangle_mesh(dir + "/" + row[0], m);
  } catch(const MS::Invalid_mesh& e) {
    ADD_FAILURE() << "refused:\n" << e.report().to_string();
    return;
  }
  const double t = seconds_since(t0);
  auto count = [&](Mesh_problem p) { return r.has(p) ? r.find(p)->count : std::size_t(0); };
  // the vertices no face uses are dropped: the mesh has the others, and maps back to the file's
  const std::size_t unreferenced = std::stoul(row[col["unreferenced_vertices"]]);
  EXPECT_EQ(r.number_of_vertices, std::stoul(row[col["V"]]) - unreferenced);
  EXPECT_EQ(r.number_of_source_vertices, std::stoul(row[col["V"]]));
  if(unreferenced > 0) {
    EXPECT_EQ(r.source_vertex.size(), r.number_of_vertices);
  }
  EXPECT_EQ(r.number_of_faces, std::stoul(row[col["F"]]));
  EXPECT_EQ((3 * r.number_of_faces + r.number_of_boundary_edges) / 2, std::stoul(row[col["E"]]));
  EXPECT_EQ(r.number_of_components, std::stoul(row[col["components"]]));
  EXPECT_EQ(count(Mesh_problem::duplicate_vertex_position), std::stoul(row[col["duplicate_vertex_positions"]]));
  EXPECT_EQ(count(Mesh_problem::unreferenced_vertex), std::stoul(row[col["unreferenced_vertices"]]));
  const bool si_checked = std::none_of(r.notes.begin(), r.notes.end(), [](const std::string& n) {
    return n.find("self-intersections not checked") != std::string::npos;
  });
  if(si_checked) {
    // INDEX.tsv's script skips coplanar overlaps and treats faces meeting at two vertices of equal
    // position as intersecting only when they cross: PMP finds at least as many pairs, and exactly as
    // many when no two vertices share a position.
    EXPECT_GE(count(Mesh_problem::self_intersection), std::stoul(row[col["selfint_pairs"]]));
    if(!r.has(Mesh_problem::duplicate_vertex_position)) {
      EXPECT_EQ(count(Mesh_problem::self_intersection), std::stoul(row[col["selfint_pairs"]]));
    }
  }
  // Validation alone (the mesh is already built), to time it separately from parsing.
  const auto t1 = std::chrono::steady_clock::now();
  MS::validate_mesh(m);
  const double tv = seconds_since(t1);
  MS::Mesh_validation_options no_si;
  no_si.check_self_intersections = false;
  const auto t2 = std::chrono::steady_clock::now();
  MS::validate_mesh(m, no_si);
  const double tn = seconds_since(t2);
  std::printf("  %-40s F=%7zu read+validate %.3f s, validate_mesh %.3f s (without self-intersections %.3f s)%s\n",
              row[0].c_str(), r.number_of_faces, t, tv, tn, si_checked ? "" : " [self-intersections skipped]");
  if(!r.issues.empty() || !r.notes.empty()) std::cout << r.to_string();
}

} // namespace

TEST(RealMeshGood, ElephantWithHolesAcceptedWithDuplicatePositions)
{
  MS_REQUIRE_DATA_FILE(path, "open/cgal_elephant-with-holes.off");
  CGAL::Surface_mesh<EPICK::Point_3> m;
  const auto r = MS::read_triangle_mesh(path, m);
  EXPECT_TRUE(r.is_valid());
  ASSERT_TRUE(r.has(Mesh_problem::duplicate_vertex_position)) << r.to_string();
  EXPECT_EQ(r.find(Mesh_problem::duplicate_vertex_position)->severity, MS::Severity::warning);
  EXPECT_EQ(r.find(Mesh_problem::duplicate_vertex_position)->count, 65u);
  CGAL::Polyhedron_3<EPICK> p;
  EXPECT_TRUE(MS::read_triangle_mesh(path, p).has(Mesh_problem::duplicate_vertex_position));
}

TEST(RealMeshGood, BeetleAcceptedWithWarnings)
{
  MS_REQUIRE_DATA_FILE(path, "open/igl_beetle.off");
  CGAL::Surface_mesh<SC::Point_3> m;
  const auto r = MS::read_triangle_mesh(path, m);
  EXPECT_TRUE(r.is_valid());
  EXPECT_FALSE(r.issues.empty());
  EXPECT_TRUE(r.has(Mesh_problem::duplicate_vertex_position)) << r.to_string();
  for(const auto& i : r.issues) EXPECT_EQ(i.severity, MS::Severity::warning) << r.to_string();
}

TEST(RealMeshGood, EveryClosedAndOpenMeshOfIndexIsAccepted)
{
  MS_REQUIRE_DATA_FILE(index, "INDEX.tsv");
  const std::string dir = std::filesystem::path(index).parent_path().string();
  const auto rows = read_tsv(index);
  std::map<std::string, std::size_t> col;
  for(std::size_t k = 0; k < rows[0].size(); ++k) col[rows[0][k]] = k;
  std::size_t n = 0;
  for(std::size_t i = 1; i < rows.size(); ++i) {
    const std::string cls = rows[i][col["class"]];
    if(cls != "open" && cls.compare(0, 7, "closed_") != 0) continue;
    check_good_row<CGAL::Surface_mesh<EPICK::Point_3> >(dir, rows[i], col);
    // the other structure and kernel on the small ones
    if(rows[i][col["size"]] == "small") check_good_row<CGAL::Polyhedron_3<SC> >(dir, rows[i], col);
    ++n;
  }
  EXPECT_GT(n, 10u);
}
