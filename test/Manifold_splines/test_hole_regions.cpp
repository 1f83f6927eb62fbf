// Cone charts of singular points and the blended hole regions built on them.
#include "test_support.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Cone_chart.h>
#include <CGAL/Manifold_splines/Fit_surface_quality.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <complex>
#include <map>
#include <vector>

namespace {
typedef CGAL::Epick::Point_3 Point_3;
typedef CGAL::Surface_mesh<Point_3> Mesh;
typedef Mesh::Face_index Face;
typedef std::complex<double> Complex;

// A cone of total angle `alpha` made of `sectors` wedges around a centre vertex and `rings` rings
// of vertices; every face's corners in the unrolled plane (angles 0..alpha), the last wedge closing
// onto the first one (its edge vectors there differ from the first wedge's by a rotation).
struct Cone_mesh
{
  Mesh tm;
  std::map<Face, std::array<Complex, 3>> unrolled; // per face, corners in `halfedge(f)` source order
  std::vector<std::vector<Mesh::Vertex_index>> ring_vertices;
};

Cone_mesh make_cone(double alpha, int sectors, int rings)
{
  Cone_mesh c;
  auto pos = [&](int r, int j) { return std::polar(double(r) / rings, alpha * j / sectors); };
  const auto centre = c.tm.add_vertex(Point_3(0, 0, 0));
  c.ring_vertices.resize(std::size_t(rings + 1));
  for(int r = 1; r <= rings; ++r)
    for(int j = 0; j < sectors; ++j) {
      // any embedding in 3D will do for the combinatorics; the metric comes from `unrolled`
      const Complex p = pos(r, j);
      c.ring_vertices[std::size_t(r)].push_back(c.tm.add_vertex(Point_3(p.real(), p.imag(), 0.1 * r)));
    }
  auto vid = [&](int r, int j) { return r == 0 ? centre : c.ring_vertices[std::size_t(r)][std::size_t(j % sectors)]; };
  auto add = [&](int r0, int j0, int r1, int j1, int r2, int j2) {
    const Face f = c.tm.add_face(vid(r0, j0), vid(r1, j1), vid(r2, j2));
    EXPECT_TRUE(f != Mesh::null_face());
    // corner order of the package: source of halfedge(f) first
    std::map<Mesh::Vertex_index, Complex> at{{vid(r0, j0), pos(r0, j0)}, {vid(r1, j1), pos(r1, j1)}, {vid(r2, j2), pos(r2, j2)}};
    auto h = c.tm.halfedge(f);
    std::array<Complex, 3> z;
    for(int k = 0; k < 3; ++k, h = c.tm.next(h)) z[std::size_t(k)] = at.at(c.tm.source(h));
    c.unrolled[f] = z;
  };
  for(int j = 0; j < sectors; ++j) add(0, 0, 1, j, 1, j + 1);
  for(int r = 1; r < rings; ++r)
    for(int j = 0; j < sectors; ++j) {
      add(r, j, r + 1, j, r + 1, j + 1);
      add(r, j, r + 1, j + 1, r, j + 1);
    }
  return c;
}

// the faces with a corner within `rings` rings of the centre
std::vector<Face> faces_near_centre(const Cone_mesh& c, int rings)
{
  std::vector<Face> out;
  for(Face f : c.tm.faces()) {
    bool near = false;
    for(auto v : CGAL::vertices_around_face(c.tm.halfedge(f), c.tm)) {
      const double r = std::hypot(c.tm.point(v).x(), c.tm.point(v).y());
      near = near || c.tm.point(v).z() < 0.1 * rings + 1e-9 || r < 1e-12;
    }
    if(near) out.push_back(f);
  }
  return out;
}

std::function<Complex(Mesh::Halfedge_index)> unrolled_edge_vector(const Cone_mesh& c)
{
  return [&c](Mesh::Halfedge_index h) {
    const Face f = c.tm.face(h);
    auto g = c.tm.halfedge(f);
    int k = 0;
    while(g != h) {
      g = c.tm.next(g);
      ++k;
    }
    const auto& z = c.unrolled.at(f);
    return z[std::size_t((k + 1) % 3)] - z[std::size_t(k)];
  };
}
} // namespace

// a cone of angle α: the chart finds α, is single-valued and an embedding, and maps the rings of
// the cone to circles (|ζ| = (r/R)^(2π/α))
TEST(GeneratedConeChart, ConesOfPolycubeCornersAndOneFormZeros)
{
  for(double alpha : {1.5 * CGAL_PI, 2.5 * CGAL_PI, 3 * CGAL_PI, 4 * CGAL_PI, 6 * CGAL_PI}) {
    const int sectors = int(std::lround(12 * alpha / CGAL_PI));
    const Cone_mesh c = make_cone(alpha, sectors, 6);
    std::vector<Face> region(c.tm.faces().begin(), c.tm.faces().end());
    const std::vector<Face> inner = faces_near_centre(c, 2);
    CGAL::Manifold_splines::Cone_chart<Mesh> chart(c.tm, region, inner, unrolled_edge_vector(c));
    const auto& r = chart.report();
    std::printf("[ measure ] cone %.3f pi: angle %.12f pi, consistency %.2e, inverted %zu, radii %.4f %.4f\n", alpha / CGAL_PI,
                r.cone_angle / CGAL_PI, r.consistency_max, r.inverted_faces, chart.inner_radius(), chart.outer_radius());
    EXPECT_NEAR(r.cone_angle, alpha, 1e-9);
    EXPECT_FALSE(r.exponential);
    EXPECT_LT(r.consistency_max, 1e-12);
    EXPECT_EQ(r.inverted_faces, 0u);
    // ring k of the cone lies on the circle |ζ| = (k / 6)^(2π/α), outermost at 1
    for(int k = 3; k <= 6; ++k)
      for(auto v : c.ring_vertices[std::size_t(k)])
        EXPECT_NEAR(std::abs(chart.vertex_coordinate(v)), std::pow(k / 6., 2 * CGAL_PI / alpha), 1e-9);
    // the outer boundary's chords come closest to the centre at their midpoints
    EXPECT_NEAR(chart.outer_radius(), std::pow(std::cos(alpha / (2 * sectors)), 2 * CGAL_PI / alpha), 1e-4);
    EXPECT_LT(chart.inner_radius(), chart.outer_radius());
    // ζ is continuous from an inner face to the ring face across their edge
    for(Face f : inner)
      for(auto h : CGAL::halfedges_around_face(c.tm.halfedge(f), c.tm)) {
        const Face g = c.tm.face(c.tm.opposite(h));
        if(g == Mesh::null_face() || !chart.contains(g) || chart.is_inner(g)) continue;
        auto corner = [&](Face x, Mesh::Vertex_index v) {
          int k = 0;
          for(auto w = c.tm.halfedge(x); c.tm.source(w) != v; w = c.tm.next(w)) ++k;
          return k;
        };
        for(double t : {0.25, 0.5, 0.75}) {
          std::array<double, 3> bf{{0, 0, 0}}, bg{{0, 0, 0}};
          bf[std::size_t(corner(f, c.tm.source(h)))] = 1 - t;
          bf[std::size_t(corner(f, c.tm.target(h)))] = t;
          bg[std::size_t(corner(g, c.tm.source(h)))] = 1 - t;
          bg[std::size_t(corner(g, c.tm.target(h)))] = t;
          EXPECT_LT(std::abs(chart(f, bf) - chart(g, bg)), 1e-12);
        }
      }
  }
}

// a 1-form with a zero of multiplicity m: ω = d(z^(m+1)) on a planar disk; the cone chart of the
// ring around the zero is z itself up to rotation and scale
TEST(GeneratedConeChart, ZeroOfAOneFormUnfoldsToTheDisk)
{
  for(int m : {1, 2, 3}) {
    const Cone_mesh c = make_cone(2 * CGAL_PI, 36, 8);
    std::vector<Face> region(c.tm.faces().begin(), c.tm.faces().end());
    const std::vector<Face> inner = faces_near_centre(c, 2);
    auto omega = [&](Mesh::Halfedge_index h) {
      auto p = [&](Mesh::Vertex_index v) { return Complex(c.tm.point(v).x(), c.tm.point(v).y()); };
      return std::pow(p(c.tm.target(h)), m + 1) - std::pow(p(c.tm.source(h)), m + 1);
    };
    CGAL::Manifold_splines::Cone_chart<Mesh> chart(c.tm, region, inner, omega);
    const auto& r = chart.report();
    EXPECT_NEAR(r.cone_angle, 2 * CGAL_PI * (m + 1), 1e-9);
    EXPECT_EQ(r.inverted_faces, 0u);
    // ζ / z is one constant of modulus 1 on the ring vertices
    Complex q0 = 0;
    double spread = 0;
    for(int k = 3; k <= 8; ++k)
      for(auto v : c.ring_vertices[std::size_t(k)]) {
        const Complex z(c.tm.point(v).x(), c.tm.point(v).y());
        const Complex q = chart.vertex_coordinate(v) / z;
        if(q0 == Complex(0)) q0 = q;
        spread = (std::max)(spread, std::abs(q - q0));
      }
    std::printf("[ measure ] zero of multiplicity %d: angle %.12f pi, |zeta/z - const| %.2e\n", m, r.cone_angle / CGAL_PI, spread);
    EXPECT_NEAR(std::abs(q0), 1., 1e-9);
    EXPECT_LT(spread, 1e-9);
  }
}

// the chart developed on the whole region around the cone vertex (a polycube corner, a simple
// zero): exact on every ring of the cone, the inner ones included
TEST(GeneratedConeChart, AroundTheConeVertex)
{
  for(double alpha : {1.5 * CGAL_PI, 2.5 * CGAL_PI, 4 * CGAL_PI}) {
    const int sectors = int(std::lround(12 * alpha / CGAL_PI));
    const Cone_mesh c = make_cone(alpha, sectors, 6);
    std::vector<Face> region(c.tm.faces().begin(), c.tm.faces().end());
    const std::vector<Face> inner = faces_near_centre(c, 2);
    const auto centre = *c.tm.vertices().begin();
    CGAL::Manifold_splines::Cone_chart<Mesh> chart(c.tm, region, inner, centre, unrolled_edge_vector(c));
    const auto& r = chart.report();
    EXPECT_NEAR(r.cone_angle, alpha, 1e-9);
    EXPECT_EQ(r.developed_faces, region.size());
    EXPECT_EQ(r.inner_vertices, 0u);
    EXPECT_EQ(r.inverted_faces, 0u);
    EXPECT_LT(std::abs(chart.vertex_coordinate(centre)), 1e-12);
    for(int k = 1; k <= 6; ++k)
      for(auto v : c.ring_vertices[std::size_t(k)])
        EXPECT_NEAR(std::abs(chart.vertex_coordinate(v)), std::pow(k / 6., 2 * CGAL_PI / alpha), 1e-9);
  }
}

// the chart developed on the inner region but for a core around the singular point: the centre is
// the point the core's boundary winds around (m+1) times, far from it; single-valued, embedded
TEST(GeneratedConeChart, AroundACore)
{
  for(int m : {1, 2}) {
    const Cone_mesh c = make_cone(2 * CGAL_PI, 36, 8);
    std::vector<Face> region(c.tm.faces().begin(), c.tm.faces().end());
    const std::vector<Face> inner = faces_near_centre(c, 3), core = faces_near_centre(c, 1);
    auto omega = [&](Mesh::Halfedge_index h) {
      auto p = [&](Mesh::Vertex_index v) { return Complex(c.tm.point(v).x(), c.tm.point(v).y()); };
      return std::pow(p(c.tm.target(h)), m + 1) - std::pow(p(c.tm.source(h)), m + 1);
    };
    CGAL::Manifold_splines::Cone_chart<Mesh> chart(c.tm, region, inner, core, omega);
    const auto& r = chart.report();
    std::printf("[ measure ] core of %zu faces, zero of multiplicity %d: angle %.9f pi, consistency %.2e, inverted %zu\n",
                core.size(), m, r.cone_angle / CGAL_PI, r.consistency_max, r.inverted_faces);
    EXPECT_NEAR(r.cone_angle, 2 * CGAL_PI * (m + 1), 1e-9);
    EXPECT_EQ(r.developed_faces, region.size() - core.size());
    EXPECT_LT(r.consistency_max, 1e-9);
    EXPECT_EQ(r.inverted_faces, 0u);
    EXPECT_LT(chart.inner_radius(), chart.outer_radius());
  }
}

// a pole: the ring's metric is d(log z), periodic around the hole; the chart is exponential and
// takes the inner region to the centre
TEST(GeneratedConeChart, PoleGivesAnExponentialChart)
{
  const Cone_mesh c = make_cone(2 * CGAL_PI, 36, 8);
  std::vector<Face> region(c.tm.faces().begin(), c.tm.faces().end());
  const std::vector<Face> inner = faces_near_centre(c, 2);
  // log z with the angle of the unrolled corners (continuous in every face)
  auto log_edge = [&](Mesh::Halfedge_index h) {
    const auto& z = c.unrolled.at(c.tm.face(h));
    auto g = c.tm.halfedge(c.tm.face(h));
    int k = 0;
    while(g != h) {
      g = c.tm.next(g);
      ++k;
    }
    const Complex a = z[std::size_t(k)], b = z[std::size_t((k + 1) % 3)];
    return std::log(b / a);
  };
  CGAL::Manifold_splines::Cone_chart<Mesh> chart(c.tm, region, inner, log_edge);
  const auto& r = chart.report();
  EXPECT_TRUE(r.exponential);
  EXPECT_NEAR(r.cone_angle, 0, 1e-9);
  EXPECT_LT(r.consistency_max, 1e-9);
  EXPECT_EQ(r.inverted_faces, 0u);
  // exp of log z is z up to a constant: rings on circles |ζ| = k / 8
  for(int k = 3; k <= 8; ++k)
    for(auto v : c.ring_vertices[std::size_t(k)]) EXPECT_NEAR(std::abs(chart.vertex_coordinate(v)), k / 8., 1e-9);
}

// The fold triangles of a hole region: a 4 x 4 grid of 32 triangles over the unit square, the input
// the square itself (normal +z). Unfolded: none. One triangle turned over: it and its three edge
// neighbours. Outside the hole regions nothing is counted; against an input turned over, every
// triangle of the region folds.
TEST(GeneratedFitSurface, FoldTrianglesCounted)
{
  namespace MSI = CGAL::Manifold_splines::internal;
  using P = MSI::Unit_mesh::Point;
  std::vector<P> p;
  for(int j = 0; j <= 4; ++j)
    for(int i = 0; i <= 4; ++i) p.emplace_back(0.25 * i, 0.25 * j, 0.);
  std::vector<std::array<std::uint32_t, 3>> T;
  for(std::uint32_t j = 0; j < 4; ++j)
    for(std::uint32_t i = 0; i < 4; ++i) {
      const std::uint32_t a = 5 * j + i;
      T.push_back({a, a + 1, a + 6});
      T.push_back({a, a + 6, a + 5});
    }
  auto square = [](bool up) {
    MSI::Unit_mesh m;
    const auto a = m.add_vertex(P(-1, -1, 0)), b = m.add_vertex(P(2, -1, 0)), c = m.add_vertex(P(2, 2, 0)),
               d = m.add_vertex(P(-1, 2, 0));
    if(up) { m.add_face(a, b, c); m.add_face(a, c, d); }
    else { m.add_face(a, c, b); m.add_face(a, d, c); }
    return m;
  };
  const MSI::Unit_mesh up = square(true), down = square(false);
  const MSI::Unit_tree tree_up(faces(up).first, faces(up).second, up), tree_down(faces(down).first, faces(down).second, down);
  const std::vector<std::int32_t> hole(p.size(), 0), spline(p.size(), -1);
  EXPECT_EQ(MSI::count_fold_triangles(T, hole, p, up, tree_up), 0u);
  EXPECT_EQ(MSI::count_fold_triangles(T, spline, p, up, tree_up), 0u);
  EXPECT_EQ(MSI::count_fold_triangles(T, hole, p, down, tree_down), T.size());
  auto turned = T;
  std::swap(turned[11][1], turned[11][2]);  // an inner triangle: three edge neighbours
  EXPECT_EQ(MSI::count_fold_triangles(turned, hole, p, up, tree_up), 4u);
  EXPECT_EQ(MSI::count_fold_triangles(turned, spline, p, up, tree_up), 0u);
}
