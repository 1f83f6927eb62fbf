// Tests of the manifold triangular B-spline (Triangular_bspline_3) over affine atlases:
// chart independence, partition of unity, local polynomial reproduction, C^(n-1) smoothness across
// domain edges, both control-point layouts, both mesh types, and real meshes of genus 1, 2, 3; and a
// minimal stand-in spline (the ManifoldSpline concept) through the stencils, the least-squares fit,
// the tessellation and the control net.
#include "flat_torus.h"
#include "test_support.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/One_form_atlas.h>
#include <CGAL/Manifold_splines/Evaluation_stencils.h>
#include <CGAL/Manifold_splines/IO/Manifold_spline_file.h>
#include <CGAL/Manifold_splines/Manifold_spline_pipeline.h>
#include <CGAL/Manifold_splines/Spline_fitting.h>
#include <CGAL/Manifold_splines/Tessellation.h>
#include <CGAL/Manifold_splines/Holomorphic_one_form.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/Triangular_bspline_3.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <complex>
#include <map>
#include <random>

namespace {
using ms_test::Flat_torus;

namespace MS = CGAL::Manifold_splines;
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
typedef CGAL::Polyhedron_3<K> Poly;

template <class TM, class Atlas, int D>
using Spline = CGAL::Triangular_bspline_3<TM, Atlas, D>;

std::vector<std::array<double, 3>> sample_barycentrics(int count, unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::array<double, 3>> out = {{1.0 / 3, 1.0 / 3, 1.0 / 3}, {0.98, 0.01, 0.01}, {0.5, 0.5, 0}};
  while(int(out.size()) < count) {
    double a = u(gen), b = u(gen);
    if(a + b > 1) { a = 1 - a; b = 1 - b; }
    out.push_back({1 - a - b, a, b});
  }
  return out;
}

template <class S>
std::vector<typename S::Value> random_controls(const S& s, unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<typename S::Value> c(s.number_of_control_points());
  for(auto& v : c)
    for(int k = 0; k < v.size(); ++k) v(k) = u(gen);
  return c;
}

// max over faces, samples and charts of the chart dependence of the value
template <class S, class TM>
double chart_independence(const S& s, const TM& tm, int samples)
{
  double worst = 0;
  const auto bs = sample_barycentrics(samples, 5);
  for(auto f : faces(tm))
    for(const auto& b : bs) worst = std::max(worst, s.chart_independence(f, b));
  return worst;
}

void measure(const std::string& what, double v)
{
  std::printf("[ measure ] %-60s %.3e\n", what.c_str(), v);
}

} // namespace

// Every value is the same in every chart containing the point (translation atlas, both layouts).
TEST(Generated, ChartIndependenceFlatTorus)
{
  Flat_torus<Mesh> T(12, 8);
  auto atlas = MS::make_one_form_atlas(T.tm, T, {});
  for(int n = 1; n <= 4; ++n)
    for(auto layout : {MS::Control_point_layout::SHARED_CONTROL_NET, MS::Control_point_layout::FULL}) {
      Spline<Mesh, std::decay_t<decltype(*atlas)>, 3> s(T.tm, *atlas, n, layout);
      s.set_control_points(random_controls(s, 17 + n));
      const double w = chart_independence(s, T.tm, 6);
      measure("n=" + std::to_string(n) + (layout == MS::Control_point_layout::FULL ? " full" : " shared") +
                " chart independence (rel. to max |c|)", w);
      EXPECT_LE(w, 1e-12);
    }
}

// Each basis value is the same whichever chart the point is evaluated from (translation invariance
// of the DMS basis under the transitions), and the unit normal is orthogonal to both tangents.
TEST(Generated, BasisTranslationInvarianceAndNormals)
{
  Flat_torus<Mesh> T(10, 8);
  auto atlas = MS::make_one_form_atlas(T.tm, T, {});
  Spline<Mesh, std::decay_t<decltype(*atlas)>, 3> s(T.tm, *atlas, 3);
  s.set_control_points(random_controls(s, 21));
  std::vector<typename decltype(s)::Basis_value> a, b;
  double worst = 0, normal_defect = 0;
  std::size_t compared = 0;
  for(auto f : faces(T.tm))
    for(const auto& bc : sample_barycentrics(3, 12)) {
      const auto& charts = atlas->charts_of_face(f);
      s.basis_functions(f, bc, charts.front(), a, 1);
      for(std::size_t c : charts) {
        s.basis_functions(f, bc, c, b, 1);
        ASSERT_EQ(a.size(), b.size());
        for(const auto& x : a) {
          const auto it = std::find_if(b.begin(), b.end(), [&](const auto& y) { return y.control_point == x.control_point; });
          ASSERT_TRUE(it != b.end());
          worst = std::max({worst, std::abs(x.value - it->value), std::abs(x.dx - it->dx), std::abs(x.dy - it->dy)});
          ++compared;
        }
      }
      const auto j = s.evaluate(f, bc, 1);
      const Eigen::Vector3d nrm = s.normal(f, bc);
      normal_defect = std::max({normal_defect, std::abs(nrm.norm() - 1), std::abs(nrm.dot(j.dx)) / j.dx.norm(),
                                std::abs(nrm.dot(j.dy)) / j.dy.norm()});
    }
  measure("basis values and gradients over charts (" + std::to_string(compared) + " pairs)", worst);
  measure("normal: |n|-1 and n.F_x, n.F_y", normal_defect);
  EXPECT_LE(worst, 1e-11);
  EXPECT_LE(normal_defect, 1e-12);
}

// Control-point counts: the shared net has V + (n-1)E + (n-1)(n-2)/2 F points, the full set F(n+1)(n+2)/2.
TEST(Generated, ControlPointCounts)
{
  Flat_torus<Mesh> T(10, 6);
  auto atlas = MS::make_one_form_atlas(T.tm, T, {});
  const std::size_t V = num_vertices(T.tm), E = num_edges(T.tm), F = num_faces(T.tm);
  for(int n = 1; n <= 4; ++n) {
    Spline<Mesh, std::decay_t<decltype(*atlas)>, 1> sh(T.tm, *atlas, n);
    Spline<Mesh, std::decay_t<decltype(*atlas)>, 1> fu(T.tm, *atlas, n, MS::Control_point_layout::FULL);
    EXPECT_EQ(sh.number_of_control_points(), V + std::size_t(n - 1) * E + std::size_t((n - 1) * (n - 2) / 2) * F);
    EXPECT_EQ(fu.number_of_control_points(), F * std::size_t((n + 1) * (n + 2) / 2));
  }
}

// On a closed translation surface the basis is complete everywhere: the basis functions sum to 1.
TEST(Generated, PartitionOfUnityFlatTorus)
{
  Flat_torus<Mesh> T(9, 7);
  auto atlas = MS::make_one_form_atlas(T.tm, T, {});
  for(int n = 1; n <= 4; ++n) {
    Spline<Mesh, std::decay_t<decltype(*atlas)>, 1> s(T.tm, *atlas, n);
    s.set_control_points(std::vector<Eigen::Matrix<double, 1, 1>>(s.number_of_control_points(), Eigen::Matrix<double, 1, 1>(1.0)));
    double worst = 0, most_negative = 0;
    std::vector<typename decltype(s)::Basis_value> out;
    for(auto f : faces(T.tm))
      for(const auto& b : sample_barycentrics(5, 3)) {
        worst = std::max(worst, std::abs(s.evaluate(f, b).value(0) - 1));
        s.basis_functions(f, b, atlas->preferred_chart(f), out);
        double sum = 0;
        for(const auto& v : out) { sum += v.value; most_negative = std::min(most_negative, v.value); }
        worst = std::max(worst, std::abs(sum - 1));
      }
    measure("n=" + std::to_string(n) + " partition of unity", worst);
    EXPECT_LE(worst, 1e-13);
    EXPECT_GE(most_negative, -1e-14);
  }
}

// In one chart, control points taken from the blossom of a polynomial of degree <= n in that
// chart's coordinates reproduce it wherever all contributing control points were set from there.
TEST(Generated, LocalPolynomialReproduction)
{
  Flat_torus<Mesh> T(14, 10);
  auto atlas = MS::make_one_form_atlas(T.tm, T, {});
  typedef std::decay_t<decltype(*atlas)> Atlas;
  for(int n = 1; n <= 4; ++n)
    for(auto layout : {MS::Control_point_layout::SHARED_CONTROL_NET, MS::Control_point_layout::FULL}) {
      Spline<Mesh, Atlas, 1> s(T.tm, *atlas, n, layout);
      const std::size_t c = 0;
      // p(x) = (0.3 x - 0.2 y + 1)^n + (0.1 x + 0.25 y - 0.5)^n; blossom: products of the linear forms
      auto lin1 = [](const std::array<double, 2>& u) { return 0.3 * u[0] - 0.2 * u[1] + 1; };
      auto lin2 = [](const std::array<double, 2>& u) { return 0.1 * u[0] + 0.25 * u[1] - 0.5; };
      std::vector<Eigen::Matrix<double, 1, 1>> cps(s.number_of_control_points(), Eigen::Matrix<double, 1, 1>(0.0));
      std::vector<char> set(s.number_of_control_points(), 0);
      for(std::size_t t = 0; t < s.number_of_triangles(); ++t)
        for(std::size_t b = 0; b < s.multi_indices().size(); ++b) {
          const auto U = s.blossom_arguments(t, b, c);
          if(U.size() != std::size_t(n)) continue;
          double p1 = 1, p2 = 1;
          for(const auto& u : U) { p1 *= lin1(u); p2 *= lin2(u); }
          cps[s.control_point_index(t, b)](0) = p1 + p2;
          set[s.control_point_index(t, b)] = 1;
        }
      s.set_control_points(cps);
      double worst = 0;
      int tested = 0;
      std::vector<typename Spline<Mesh, Atlas, 1>::Basis_value> out;
      for(auto f : faces(T.tm)) {
        if(!atlas->chart_contains(c, f)) continue;
        for(const auto& b : sample_barycentrics(4, 9)) {
          s.basis_functions(f, b, c, out);
          bool complete = true;
          for(const auto& v : out) complete = complete && set[v.control_point];
          if(!complete) continue;
          const auto x = atlas->chart_point(c, f, b);
          const double p = std::pow(lin1(x), n) + std::pow(lin2(x), n);
          worst = std::max(worst, std::abs(s.evaluate(f, b, c).value(0) - p));
          ++tested;
        }
      }
      measure("n=" + std::to_string(n) + " local polynomial reproduction (" + std::to_string(tested) + " points)", worst);
      EXPECT_GT(tested, 10);
      EXPECT_LE(worst, 1e-10);
    }
}

// C^(n-1) across domain edges, measured on the manifold: the jump of the (n-1)-th derivative between
// points at distance +-eps from an edge midpoint, in one chart, shrinks linearly with eps.
TEST(Generated, SmoothnessAcrossDomainEdges)
{
  Flat_torus<Mesh> T(8, 6);
  auto atlas = MS::make_one_form_atlas(T.tm, T, {});
  typedef std::decay_t<decltype(*atlas)> Atlas;
  for(int n = 2; n <= 3; ++n) {
    Spline<Mesh, Atlas, 1> s(T.tm, *atlas, n);
    s.set_control_points(random_controls(s, 40 + n));
    int count = 0;
    for(auto e : CGAL::edges(T.tm)) {
      if(++count > 12) break;
      const auto h = halfedge(e, T.tm);
      const auto f = face(h, T.tm), g = face(opposite(h, T.tm), T.tm);
      const std::size_t c = atlas->preferred_chart(f);
      if(!atlas->chart_contains(c, g)) continue;
      // barycentric coordinates of points at distance eps across the edge midpoint
      auto bary_of = [&](decltype(f) face_, const std::array<double, 2>& x) {
        const auto P = atlas->chart_points(c, face_);
        const double d = (P[1][0] - P[0][0]) * (P[2][1] - P[0][1]) - (P[1][1] - P[0][1]) * (P[2][0] - P[0][0]);
        const double b1 = ((x[0] - P[0][0]) * (P[2][1] - P[0][1]) - (x[1] - P[0][1]) * (P[2][0] - P[0][0])) / d;
        const double b2 = ((P[1][0] - P[0][0]) * (x[1] - P[0][1]) - (P[1][1] - P[0][1]) * (x[0] - P[0][0])) / d;
        return std::array<double, 3>{1 - b1 - b2, b1, b2};
      };
      const auto a = atlas->chart_point(c, source(h, T.tm)), b = atlas->chart_point(c, target(h, T.tm));
      const std::array<double, 2> mid{0.55 * a[0] + 0.45 * b[0], 0.55 * a[1] + 0.45 * b[1]};
      const std::array<double, 2> nrm{-(b[1] - a[1]), b[0] - a[0]}; // points into f (left of h)
      std::vector<double> jumps;
      // offsets below the distance to the nearest other knot line (clouds are ~1e-2 wide): the
      // asymptotic regime where only the domain edge (a knot line with two knots) is crossed
      for(double eps : {1e-5, 1e-6, 1e-7}) {
        const std::array<double, 2> xf{mid[0] + eps * nrm[0], mid[1] + eps * nrm[1]};
        const std::array<double, 2> xg{mid[0] - eps * nrm[0], mid[1] - eps * nrm[1]};
        const auto jf = s.evaluate(f, bary_of(f, xf), c, 2), jg = s.evaluate(g, bary_of(g, xg), c, 2);
        double jump = 0;
        if(n == 2) jump = std::hypot(jf.dx(0) - jg.dx(0), jf.dy(0) - jg.dy(0));
        else jump = std::abs(jf.dxx(0) - jg.dxx(0)) + std::abs(jf.dxy(0) - jg.dxy(0)) + std::abs(jf.dyy(0) - jg.dyy(0));
        jumps.push_back(jump);
      }
      // linear decay: each factor 10 in eps divides the jump by ~10 (a discontinuity would not decay)
      EXPECT_LT(jumps[1], 0.2 * jumps[0] + 1e-9) << "n=" << n;
      EXPECT_LT(jumps[2], 0.2 * jumps[1] + 1e-9) << "n=" << n;
    }
  }
}

// The same construction over Polyhedron_3 gives the same spline as over Surface_mesh.
TEST(Generated, PolyhedronMatchesSurfaceMesh)
{
  Flat_torus<Mesh> A(9, 6);
  Flat_torus<Poly> B(9, 6);
  auto aa = MS::make_one_form_atlas(A.tm, A, {});
  auto ab = MS::make_one_form_atlas(B.tm, B, {});
  Spline<Mesh, std::decay_t<decltype(*aa)>, 3> sa(A.tm, *aa, 3);
  Spline<Poly, std::decay_t<decltype(*ab)>, 3> sb(B.tm, *ab, 3);
  ASSERT_EQ(sa.number_of_control_points(), sb.number_of_control_points());
  sa.set_control_points(random_controls(sa, 3));
  sb.set_control_points(random_controls(sb, 3));
  // faces are created in the same order from the same soup
  auto fa = faces(A.tm).begin();
  double worst = 0;
  for(auto fb : faces(B.tm)) {
    for(const auto& b : sample_barycentrics(3, 1))
      worst = std::max(worst, (sa.evaluate(*fa, b).value - sb.evaluate(fb, b).value).norm());
    ++fa;
  }
  measure("Surface_mesh vs Polyhedron_3", worst);
  EXPECT_LE(worst, 1e-12);
}

// Stencils: the sparse product equals direct evaluation, for values and first derivatives.
TEST(Generated, StencilsMatchDirectEvaluation)
{
  Flat_torus<Mesh> T(10, 7);
  auto atlas = MS::make_one_form_atlas(T.tm, T, {});
  Spline<Mesh, std::decay_t<decltype(*atlas)>, 3> s(T.tm, *atlas, 3);
  const auto c = random_controls(s, 11);
  s.set_control_points(c);
  std::vector<std::pair<Mesh::Face_index, std::array<double, 3>>> samples;
  for(auto f : faces(T.tm))
    for(const auto& b : sample_barycentrics(4, 8)) samples.push_back({f, b});
  const MS::Evaluation_stencils st(s, samples, true);
  Eigen::MatrixXd C(c.size(), 3);
  for(std::size_t i = 0; i < c.size(); ++i) C.row(Eigen::Index(i)) = c[i].transpose();
  const Eigen::MatrixXd P = st.apply(C), Dx = st.dx() * C, Dy = st.dy() * C;
  double worst = 0;
  for(std::size_t i = 0; i < samples.size(); ++i) {
    const auto j = s.evaluate(samples[i].first, samples[i].second, 1);
    worst = std::max({worst, (P.row(Eigen::Index(i)).transpose() - j.value).norm(),
                      (Dx.row(Eigen::Index(i)).transpose() - j.dx).norm(), (Dy.row(Eigen::Index(i)).transpose() - j.dy).norm()});
  }
  // the allocation-free paths give the same products
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> Cr = C, X, XX, XY, XV;
  st.apply_into(Cr, X);
  st.apply_with_derivatives_into(Cr, XV, XX, XY);
  worst = std::max({worst, (X - P).cwiseAbs().maxCoeff(), (XV - P).cwiseAbs().maxCoeff(),
                    (XX - Dx).cwiseAbs().maxCoeff(), (XY - Dy).cwiseAbs().maxCoeff()});
  measure("stencil vs direct (values and first derivatives)", worst);
  measure("stencil weights per sample", st.weights_per_sample());
  EXPECT_LE(worst, 1e-12);
  EXPECT_THROW(st.apply(Eigen::MatrixXd(3, 3)), MS::Invalid_input);
}

// Tessellation of a closed spline surface is a closed mesh without cracks; the control net has
// one point per control point.
TEST(Generated, TessellationAndControlNet)
{
  Flat_torus<Mesh> T(8, 6);
  auto atlas = MS::make_one_form_atlas(T.tm, T, {});
  Spline<Mesh, std::decay_t<decltype(*atlas)>, 3> s(T.tm, *atlas, 3);
  // control points: quasi-interpolation of the torus itself (the mesh vertex positions)
  std::vector<Eigen::Vector3d> cps(s.number_of_control_points(), Eigen::Vector3d::Zero());
  s.set_control_points(random_controls(s, 2));
  const int d = 4;
  Mesh out;
  MS::tessellate(s, d, out);
  EXPECT_TRUE(CGAL::is_closed(out));
  EXPECT_EQ(num_faces(out), num_faces(T.tm) * std::size_t(d * d));
  // Euler characteristic of a torus
  EXPECT_EQ(long(num_vertices(out)) - long(num_edges(out)) + long(num_faces(out)), 0);
  const auto vf = out.property_map<Mesh::Vertex_index, int>("v:domain_face");
  ASSERT_TRUE(vf.second);
  const MS::IO::Attributed_mesh net = MS::control_net(s);
  EXPECT_EQ(net.points.size(), s.number_of_control_points());
  EXPECT_EQ(net.faces.size(), s.number_of_triangles() * 9u);
}

// File round trip: the spline read back evaluates bit for bit like the one written.
TEST(Generated, FileRoundTrip)
{
  Flat_torus<Mesh> T(9, 6);
  auto atlas = MS::make_one_form_atlas(T.tm, T, {});
  for(auto layout : {MS::Control_point_layout::SHARED_CONTROL_NET, MS::Control_point_layout::FULL}) {
    Spline<Mesh, std::decay_t<decltype(*atlas)>, 3> s(T.tm, *atlas, 3, layout);
    s.set_control_points(random_controls(s, 4));
    const std::string file = ::testing::TempDir() + "/round_trip.msp";
    MS::IO::write_manifold_spline(file, s, T, std::vector<MS::Singular_cluster<Mesh>>(), MS::One_form_atlas_options());
    MS::IO::Manifold_spline_bundle<K::Point_3, 3> b;
    MS::IO::read_manifold_spline(file, b);
    ASSERT_EQ(b.spline->number_of_control_points(), s.number_of_control_points());
    double worst = 0;
    auto fb = faces(b.mesh).begin();
    for(auto f : faces(T.tm)) {
      // barycentric coordinates follow halfedge(f), whose first vertex may differ after reading:
      // vertex 0 of f is vertex `shift` of the face read back (same vertex indices)
      std::array<std::size_t, 3> vb;
      auto hb = halfedge(*fb, b.mesh);
      for(int m = 0; m < 3; ++m, hb = next(hb, b.mesh)) vb[m] = std::size_t(source(hb, b.mesh));
      const std::size_t v0 = std::size_t(source(halfedge(f, T.tm), T.tm));
      const int shift = int(std::find(vb.begin(), vb.end(), v0) - vb.begin());
      ASSERT_LT(shift, 3);
      for(const auto& bc : sample_barycentrics(3, 6)) {
        std::array<double, 3> bb;
        for(int m = 0; m < 3; ++m) bb[(m + shift) % 3] = bc[m];
        worst = std::max(worst, (s.evaluate(f, bc).value - b.spline->evaluate(*fb, bb).value).norm());
      }
      ++fb;
    }
    // stored data come back bit for bit; evaluation agrees to round-off (the face read back may
    // start halfedge(f) at another corner, which changes the order of floating-point sums)
    for(std::size_t i = 0; i < s.number_of_control_points(); ++i)
      ASSERT_EQ((s.control_points()[i] - b.spline->control_points()[i]).norm(), 0.0);
    EXPECT_TRUE(s.all_knot_offsets() == b.spline->all_knot_offsets());
    measure("file round trip: max value difference", worst);
    EXPECT_LE(worst, 1e-13);
    // a corrupted file is refused with a message naming the line
    {
      std::ifstream in(file);
      std::stringstream all;
      all << in.rdbuf();
      std::string text = all.str();
      text.replace(text.find("control_points"), 14, "control_pointz");
      std::ofstream bad(file);
      bad << text;
    }
    MS::IO::Manifold_spline_bundle<K::Point_3, 3> c;
    try {
      MS::IO::read_manifold_spline(file, c);
      ADD_FAILURE() << "corrupted file accepted";
    } catch(const MS::Invalid_input& e) {
      EXPECT_NE(std::string(e.what()).find("line"), std::string::npos) << e.what();
    }
  }
  MS::IO::Manifold_spline_bundle<K::Point_3, 3> missing;
  EXPECT_THROW(MS::IO::read_manifold_spline("/nonexistent/x.msp", missing), MS::Invalid_input);
}

TEST(Generated, BadArguments)
{
  Flat_torus<Mesh> T(6, 5);
  auto atlas = MS::make_one_form_atlas(T.tm, T, {});
  typedef std::decay_t<decltype(*atlas)> Atlas;
  EXPECT_THROW((Spline<Mesh, Atlas, 1>(T.tm, *atlas, 0)), MS::Invalid_input);
  EXPECT_THROW((Spline<Mesh, Atlas, 1>(T.tm, *atlas, 6)), MS::Invalid_input);
  Spline<Mesh, Atlas, 1> s(T.tm, *atlas, 2);
  const auto f = *faces(T.tm).begin();
  EXPECT_THROW(s.evaluate(f, {0.5, 0.6, 0.1}), MS::Invalid_input);
  EXPECT_THROW(s.evaluate(f, {0.2, 0.3, 0.5}, 3), MS::Invalid_input);
  std::size_t other = 0;
  while(other < atlas->number_of_charts() && atlas->chart_contains(other, f)) ++other;
  if(other < atlas->number_of_charts()) {
    EXPECT_THROW(s.evaluate(f, {0.2, 0.3, 0.5}, other), MS::Invalid_input);
  }
  EXPECT_THROW(s.set_control_points({}), MS::Invalid_input);
}

namespace {

// ---------------------------------------------------------------- minimal stand-in spline
// Only what the ManifoldSpline concept lists: the piecewise-linear spline (degree 1, one control point
// per vertex, the hat functions) over the domain triangles of an affine atlas.
template <class TM, class AtlasT, int D>
class Stand_in_spline
{
public:
  typedef TM Mesh;
  typedef typename boost::graph_traits<TM>::face_descriptor face_descriptor;
  typedef AtlasT Atlas;
  static constexpr int dimension = D;
  typedef Eigen::Matrix<double, D, 1> Value;
  struct Basis_value
  {
    std::size_t control_point;
    double value, dx, dy, dxx, dxy, dyy;
  };
  struct Jet
  {
    Value value;
  };

  Stand_in_spline(const TM& tm, const Atlas& atlas) : tm_(tm), atlas_(atlas)
  {
    std::map<typename boost::graph_traits<TM>::vertex_descriptor, std::size_t> vid;
    for(auto v : vertices(tm)) vid.emplace(v, vid.size());
    for(auto f : faces(tm)) {
      if(atlas.is_singular(f)) continue;
      triangle_of_face_[f] = long(faces_.size());
      faces_.push_back(f);
      const auto h = halfedge(f, tm);
      triangles_.push_back({vid[source(h, tm)], vid[source(next(h, tm), tm)], vid[source(prev(h, tm), tm)]});
    }
    control_points_.assign(vid.size(), Value::Zero());
  }

  const Mesh& mesh() const { return tm_; }
  const Atlas& atlas() const { return atlas_; }
  int degree() const { return 1; }
  std::size_t number_of_triangles() const { return faces_.size(); }
  face_descriptor triangle_face(std::size_t t) const { return faces_[t]; }
  const std::array<std::size_t, 3>& triangle_vertices(std::size_t t) const { return triangles_[t]; }
  long domain_triangle(face_descriptor f) const
  {
    const auto it = triangle_of_face_.find(f);
    return it == triangle_of_face_.end() ? -1 : it->second;
  }
  const std::vector<std::array<int, 3>>& multi_indices() const
  {
    static const std::vector<std::array<int, 3>> betas{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}};
    return betas;
  }
  std::size_t control_point_index(std::size_t t, std::size_t b) const { return triangles_[t][b]; }

  std::size_t number_of_control_points() const { return control_points_.size(); }
  const std::vector<Value>& control_points() const { return control_points_; }
  void set_control_points(const std::vector<Value>& c) { control_points_ = c; }

  // b_m(x) = area(x, p_{m+1}, p_{m+2}) / area(p_0, p_1, p_2) in chart c: the gradient is constant
  void basis_functions(face_descriptor f, const std::array<double, 3>& b, std::size_t c, std::vector<Basis_value>& out,
                       int /* derivative_order: the second derivatives are zero, the first cost nothing */) const
  {
    out.clear();
    const auto& tri = triangles_[std::size_t(domain_triangle(f))];
    const auto p = atlas_.chart_points(c, f);
    const double a2 = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
    for(int m = 0; m < 3; ++m) {
      const auto &q1 = p[(m + 1) % 3], &q2 = p[(m + 2) % 3];
      out.push_back({tri[std::size_t(m)], b[std::size_t(m)], (q1[1] - q2[1]) / a2, (q2[0] - q1[0]) / a2, 0., 0., 0.});
    }
  }
  Jet evaluate(face_descriptor f, const std::array<double, 3>& b, std::size_t /* c */, int /* derivative_order */) const
  {
    Jet j{Value::Zero()};
    const auto& tri = triangles_[std::size_t(domain_triangle(f))];
    for(int m = 0; m < 3; ++m) j.value += b[std::size_t(m)] * control_points_[tri[std::size_t(m)]];
    return j;
  }

private:
  const TM& tm_;
  const Atlas& atlas_;
  std::vector<face_descriptor> faces_;
  std::vector<std::array<std::size_t, 3>> triangles_;
  std::map<face_descriptor, long> triangle_of_face_;
  std::vector<Value> control_points_;
};

} // namespace

// The stencils of the stand-in spline reproduce a linear function of the coordinates of one chart
// (values and gradient), wherever its control points were set from there; its basis is complete.
TEST(Concept, Stand_in_spline_stencils_reproduce_linear_functions)
{
  Flat_torus<Mesh> T(10, 8);
  auto atlas = MS::make_one_form_atlas(T.tm, T, {});
  typedef std::decay_t<decltype(*atlas)> Atlas;
  typedef Stand_in_spline<Mesh, Atlas, 1> S;
  S s(T.tm, *atlas);
  EXPECT_EQ(s.number_of_control_points(), num_vertices(T.tm));
  // L(x, y) = 0.75 x - 0.5 y + 2 on the vertices of chart 0, far-off values elsewhere
  const std::size_t c = 0;
  auto L = [](const std::array<double, 2>& x) { return 0.75 * x[0] - 0.5 * x[1] + 2; };
  std::vector<S::Value> cps(s.number_of_control_points(), S::Value(100.0));
  std::map<boost::graph_traits<Mesh>::vertex_descriptor, std::size_t> vid;
  for(auto v : vertices(T.tm)) vid.emplace(v, vid.size());
  for(auto v : atlas->chart_vertices(c)) cps[vid[v]](0) = L(atlas->chart_point(c, v));
  s.set_control_points(cps);
  std::vector<std::pair<Mesh::Face_index, std::array<double, 3>>> samples;
  for(auto f : faces(T.tm))
    if(atlas->chart_contains(c, f))
      for(const auto& b : sample_barycentrics(4, 6)) samples.push_back({f, b});
  ASSERT_GT(samples.size(), 10u);
  const MS::Evaluation_stencils st(s, samples, true);
  EXPECT_EQ(st.number_of_control_points(), Eigen::Index(s.number_of_control_points()));
  Eigen::MatrixXd C(cps.size(), 1);
  for(std::size_t i = 0; i < cps.size(); ++i) C(Eigen::Index(i), 0) = cps[i](0);
  const Eigen::MatrixXd V = st.apply(C), Dx = st.dx() * C, Dy = st.dy() * C;
  double worst = 0;
  for(std::size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Index k = Eigen::Index(i);
    const double l = L(atlas->chart_point(c, samples[i].first, samples[i].second));
    worst = std::max({worst, std::abs(V(k, 0) - l), std::abs(Dx(k, 0) - 0.75), std::abs(Dy(k, 0) + 0.5),
                      std::abs(s.evaluate(samples[i].first, samples[i].second, c, 0).value(0) - l)});
  }
  measure("stand-in spline: stencils vs a linear function of chart 0", worst);
  EXPECT_LE(worst, 1e-12);
  const std::vector<char> complete = MS::complete_basis_triangles(s);
  EXPECT_EQ(std::count(complete.begin(), complete.end(), 1), std::ptrdiff_t(s.number_of_triangles()));
}

// Fitting and tessellation through the stand-in spline: the least-squares fit to points of the mesh
// recovers the vertices as control points (a piecewise-linear spline has no bending energy), the
// tessellation evaluates the spline at its lattice points, and the control net is the mesh.
TEST(Concept, Stand_in_spline_fit_tessellation_and_control_net)
{
  Flat_torus<Mesh> T(8, 6);
  auto atlas = MS::make_one_form_atlas(T.tm, T, {});
  typedef std::decay_t<decltype(*atlas)> Atlas;
  typedef Stand_in_spline<Mesh, Atlas, 3> S;
  S s(T.tm, *atlas);
  std::vector<Eigen::Vector3d> X;
  for(auto v : vertices(T.tm)) {
    const auto& p = T.tm.point(v);
    X.emplace_back(p.x(), p.y(), p.z());
  }
  auto on_mesh = [&](std::size_t t, const std::array<double, 3>& b) {
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    for(int m = 0; m < 3; ++m) q += b[std::size_t(m)] * X[s.triangle_vertices(t)[std::size_t(m)]];
    return q;
  };
  std::vector<MS::Surface_parameter<Mesh::Face_index>> samples;
  std::vector<Eigen::Vector3d> data;
  // inside the faces (a sample on an edge could be moved across it by a round-off step)
  const std::array<double, 3> inside[] = {{{1.0 / 3, 1.0 / 3, 1.0 / 3}}, {{0.6, 0.3, 0.1}}, {{0.15, 0.7, 0.15}}, {{0.2, 0.1, 0.7}}};
  for(std::size_t t = 0; t < s.number_of_triangles(); ++t)
    for(const auto& b : inside) {
      samples.push_back({s.triangle_face(t), b});
      data.push_back(on_mesh(t, b));
    }
  Eigen::MatrixXd P(Eigen::Index(data.size()), 3);
  for(std::size_t i = 0; i < data.size(); ++i) P.row(Eigen::Index(i)) = data[i].transpose();
  const std::vector<char> complete = MS::complete_basis_triangles(s);
  const Eigen::SparseMatrix<double> K = MS::thin_plate_matrix(s, complete);
  EXPECT_EQ(K.rows(), Eigen::Index(s.number_of_control_points()));
  EXPECT_EQ(K.norm(), 0.);
  MS::Least_squares_options o;
  o.fairness = 1e-3;
  const auto before = samples;
  const MS::Least_squares_report r = MS::fit_spline_least_squares(s, samples, P, K, complete, o);
  double cp_error = 0, moved = 0;
  for(std::size_t i = 0; i < X.size(); ++i) cp_error = std::max(cp_error, (s.control_points()[i] - X[i]).norm());
  for(std::size_t i = 0; i < samples.size(); ++i) {
    EXPECT_EQ(samples[i].first, before[i].first);
    for(int m = 0; m < 3; ++m) moved = std::max(moved, std::abs(samples[i].second[m] - before[i].second[m]));
  }
  measure("stand-in spline: fitted control points vs vertices", cp_error);
  EXPECT_LE(r.rms_error, 1e-9);
  EXPECT_LE(cp_error, 1e-8);
  EXPECT_LE(moved, 1e-8);
  EXPECT_GE(r.parameter_corrections, 1);

  // tessellation: vertex k is the spline at lattice sample k, shared along edges (a closed torus)
  const int d = 3;
  Mesh out;
  MS::tessellate(s, d, out);
  const MS::Tessellation_samples ts = MS::manifold_tessellation_samples(s, d);
  ASSERT_EQ(num_vertices(out), ts.samples.size());
  EXPECT_EQ(num_vertices(out), num_vertices(T.tm) + std::size_t(d - 1) * num_edges(T.tm) + num_faces(T.tm));
  EXPECT_EQ(num_faces(out), num_faces(T.tm) * std::size_t(d * d));
  EXPECT_TRUE(CGAL::is_closed(out));
  double tess_error = 0;
  for(auto v : vertices(out)) {
    const auto& q = out.point(v);
    const auto& sample = ts.samples[std::size_t(v)];
    tess_error = std::max(tess_error, (Eigen::Vector3d(q.x(), q.y(), q.z()) - on_mesh(sample.first, sample.second)).norm());
  }
  EXPECT_LE(tess_error, 1e-8);

  // control net: one point per control point, one triangle per domain triangle, the mesh's own
  const MS::IO::Attributed_mesh net = MS::control_net(s);
  ASSERT_EQ(net.points.size(), s.number_of_control_points());
  ASSERT_EQ(net.faces.size(), s.number_of_triangles());
  for(std::size_t t = 0; t < s.number_of_triangles(); ++t)
    for(int m = 0; m < 3; ++m) EXPECT_EQ(std::size_t(net.faces[t][std::size_t(m)]), s.triangle_vertices(t)[std::size_t(m)]);
  for(std::size_t i = 0; i < X.size(); ++i)
    for(int k = 0; k < 3; ++k) EXPECT_EQ(net.points[i][std::size_t(k)], s.control_points()[i](k));
}

// Real meshes: holomorphic form, zeros, atlas, cubic spline; chart independence and, away from the
// singular neighbourhoods, partition of unity.
class RealMesh : public ::testing::TestWithParam<const char*>
{};

TEST_P(RealMesh, ChartIndependenceAndPartitionOfUnity)
{
  MS_REQUIRE_DATA_FILE(path, GetParam());
  Mesh tm;
  MS::read_triangle_mesh(path, tm);
  CGAL::Holomorphic_one_form<Mesh> hf(tm);
  MS::One_form_atlas_report rep;
  auto atlas = MS::make_one_form_atlas(tm, hf.form(), MS::zero_clusters_of(hf.zeros()), {}, &rep);
  typedef std::decay_t<decltype(*atlas)> Atlas;
  Spline<Mesh, Atlas, 3> s(tm, *atlas, 3);
  s.set_control_points(random_controls(s, 7));
  double worst = 0;
  std::size_t tested_faces = 0;
  const auto bs = sample_barycentrics(3, 2);
  for(auto f : faces(tm)) {
    if(atlas->is_singular(f)) continue;
    if(++tested_faces % 3) continue; // a third of the faces keeps the test fast
    for(const auto& b : bs) worst = std::max(worst, s.chart_independence(f, b));
  }
  // partition of unity where the basis is complete: faces whose star's stars avoid the holes
  Spline<Mesh, Atlas, 1> one(tm, *atlas, 3);
  one.set_control_points(std::vector<Eigen::Matrix<double, 1, 1>>(one.number_of_control_points(), Eigen::Matrix<double, 1, 1>(1.0)));
  std::vector<char> near_hole(num_faces(tm), 0);
  std::map<boost::graph_traits<Mesh>::face_descriptor, std::size_t> fid;
  for(auto f : faces(tm)) fid.emplace(f, fid.size());
  for(int ring = 0; ring < 3; ++ring) {
    std::vector<char> next = near_hole;
    for(auto f : faces(tm)) {
      bool mark = atlas->is_singular(f) || near_hole[fid[f]];
      if(!mark) continue;
      for(auto h : CGAL::halfedges_around_face(halfedge(f, tm), tm))
        for(auto g : CGAL::faces_around_target(h, tm))
          if(g != boost::graph_traits<Mesh>::null_face()) next[fid[g]] = 1;
    }
    near_hole = next;
  }
  double pu = 0;
  std::size_t complete = 0;
  for(auto f : faces(tm)) {
    if(near_hole[fid[f]]) continue;
    ++complete;
    for(const auto& b : bs) pu = std::max(pu, std::abs(one.evaluate(f, b).value(0) - 1));
  }
  std::printf("[ measure ] %s: genus %ld, %zu clusters, %zu holes, %zu charts, %zu control points, "
              "chart independence %.3e, partition of unity %.3e on %zu faces\n",
              GetParam(), hf.genus(), hf.zeros().number_of_clusters(), atlas->number_of_singular_neighbourhoods(),
              atlas->number_of_charts(), s.number_of_control_points(), worst, pu, complete);
  EXPECT_LE(worst, 1e-10);
  EXPECT_LE(pu, 1e-12);
  if(hf.genus() == 1) {
    EXPECT_EQ(atlas->number_of_singular_neighbourhoods(), 0u);
  }
}

// Genus 0 (two poles) and surfaces with boundary (double cover, annulus), through the pipeline:
// chart independence everywhere, partition of unity where the basis is complete.
class RealMeshAnyTopology : public ::testing::TestWithParam<const char*>
{};

TEST_P(RealMeshAnyTopology, PipelineChartIndependence)
{
  MS_REQUIRE_DATA_FILE(path, GetParam());
  Mesh input, tm;
  MS::read_triangle_mesh(path, input);
  MS::make_spline_domain(input, 1500, tm);
  const MS::Atlas_form<Mesh> form = MS::compute_atlas_form(tm);
  auto atlas = MS::make_one_form_atlas(tm, form, form.clusters);
  typedef std::decay_t<decltype(*atlas)> Atlas;
  Spline<Mesh, Atlas, 3> s(tm, *atlas, 3);
  s.set_control_points(random_controls(s, 9));
  Spline<Mesh, Atlas, 1> one(tm, *atlas, 3);
  one.set_control_points(std::vector<Eigen::Matrix<double, 1, 1>>(one.number_of_control_points(), Eigen::Matrix<double, 1, 1>(1.0)));
  double worst = 0, pu = 0;
  std::size_t complete = 0;
  std::vector<typename Spline<Mesh, Atlas, 1>::Basis_value> row;
  for(auto f : faces(tm)) {
    if(atlas->is_singular(f)) continue;
    for(const auto& b : sample_barycentrics(2, 4)) {
      worst = std::max(worst, s.chart_independence(f, b));
      one.basis_functions(f, b, atlas->preferred_chart(f), row);
      double sum = 0;
      for(const auto& v : row) sum += v.value;
      if(std::abs(sum - 1) < 1e-6) { // complete basis (away from boundary and holes)
        ++complete;
        pu = std::max(pu, std::abs(one.evaluate(f, b).value(0) - 1));
      }
    }
  }
  std::printf("[ measure ] %s: %s form, genus %ld, %zu boundary loops, %zu holes, chart independence %.3e, "
              "partition of unity %.3e on %zu complete samples\n",
              GetParam(), form.route.c_str(), form.genus, form.boundary_loops, atlas->number_of_singular_neighbourhoods(),
              worst, pu, complete);
  EXPECT_LE(worst, 1e-10);
  // edge collapse leaves thin domain triangles (their knot clouds are small): round-off of the
  // recurrence grows with their aspect ratio, measured 7e-13 .. 2.4e-12 here
  EXPECT_LE(pu, 1e-11);
  EXPECT_GT(complete, 100u);
}

INSTANTIATE_TEST_SUITE_P(Meshes, RealMeshAnyTopology,
                         ::testing::Values("closed_g0/cgal_cactus.off", "open/cgal_head.off", "open/cgal_blade.off"));

INSTANTIATE_TEST_SUITE_P(Meshes, RealMesh,
                         ::testing::Values("closed_g1/cgal_pipe.off", "closed_g1/gc_bob_small.off",
                                           "closed_g2/cgal_eight.off", "closed_g2/cgal_double-torus.off",
                                           "closed_g3plus/igl_3holes.off"));
