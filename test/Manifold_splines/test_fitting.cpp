// Tests of the fitting layer: least squares with thin-plate fairness and parameter correction,
// red-green domain refinement with exact transfer of the form, hole patches (KKT), the whole
// adaptive pipeline with its error report, watertightness and genus of the output, scalar fields.
#include "flat_torus.h"
#include "test_support.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/One_form_atlas.h>
#include <CGAL/Manifold_splines/Domain_refinement.h>
#include <CGAL/Manifold_splines/IO/Manifold_spline_file.h>
#include <CGAL/Manifold_splines/Homology_basis.h>
#include <CGAL/Manifold_splines/Fit_surface_quality.h>
#include <CGAL/Manifold_splines/Manifold_spline_fitting.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/Spline_fitting.h>
#include <CGAL/Manifold_splines/Tessellation.h>
#include <CGAL/Manifold_splines/Triangular_bspline_3.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <map>
#include <random>
#include <limits>
#include <set>

namespace {

namespace MS = CGAL::Manifold_splines;
using ms_test::Flat_torus;
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
typedef Mesh::Face_index Face_index;

std::vector<MS::Surface_parameter<Face_index>> random_parameters(const Mesh& tm, int per_face, unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<MS::Surface_parameter<Face_index>> out;
  for(Face_index f : faces(tm))
    for(int k = 0; k < per_face; ++k) {
      double a = u(gen), b = u(gen);
      if(a + b > 1) { a = 1 - a; b = 1 - b; }
      out.push_back({f, {{1 - a - b, a, b}}});
    }
  return out;
}

// the flat form dz of a generated torus as an atlas form
MS::Atlas_form<Mesh> flat_form(const Flat_torus<Mesh>& t)
{
  MS::Atlas_form<Mesh> form;
  for(auto h : halfedges(t.tm)) {
    form.halfedge_position.emplace(h, form.values.size());
    form.values.push_back(t(h));
  }
  return form;
}

void measure(const std::string& what, double v) { std::printf("[ measure ] %-60s %.3e\n", what.c_str(), v); }

// the vertex positions of `tm`, one row each in `vertices(tm)` order (the data of a surface fit)
Eigen::MatrixXd vertex_positions(const Mesh& tm)
{
  Eigen::MatrixXd P(Eigen::Index(num_vertices(tm)), 3);
  Eigen::Index i = 0;
  for(auto v : vertices(tm)) P.row(i++) << tm.point(v).x(), tm.point(v).y(), tm.point(v).z();
  return P;
}

// Data sampled from a spline of the space are recovered exactly with lambda = 0.
TEST(Generated, ExactRecoveryWithoutFairness)
{
  Flat_torus<Mesh> t(8, 6);
  auto atlas = MS::make_one_form_atlas(t.tm, t, {});
  typedef std::decay_t<decltype(*atlas)> Atlas;
  CGAL::Triangular_bspline_3<Mesh, Atlas, 3> truth(t.tm, *atlas, 3), fit(t.tm, *atlas, 3);
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector3d> c(truth.number_of_control_points());
  for(auto& x : c) x = Eigen::Vector3d(u(gen), u(gen), u(gen));
  truth.set_control_points(c);
  auto params = random_parameters(t.tm, 25, 7);
  Eigen::MatrixXd P(Eigen::Index(params.size()), 3);
  for(std::size_t i = 0; i < params.size(); ++i) P.row(Eigen::Index(i)) = truth.evaluate(params[i].first, params[i].second).value.transpose();
  const std::vector<char> all(fit.number_of_triangles(), 1);
  const Eigen::SparseMatrix<double> Kt = MS::thin_plate_matrix(fit, all);
  MS::Least_squares_options o;
  o.fairness = 0;
  o.parameter_corrections = 0;
  o.tikhonov = 1e-14;
  const MS::Least_squares_report r = MS::fit_spline_least_squares(fit, params, P, Kt, all, o);
  double cmax = 0;
  for(std::size_t i = 0; i < c.size(); ++i) cmax = std::max(cmax, (fit.control_points()[i] - c[i]).norm());
  measure("exact recovery: control point error", cmax);
  measure("exact recovery: RMS at the samples", r.rms_error);
  EXPECT_LE(cmax, 1e-9);
  EXPECT_LE(r.rms_error, 1e-11);
}

// The thin-plate energy vanishes on affine functions of the chart coordinates and is positive
// semi-definite; fitting constant data reproduces them for every lambda.
TEST(Generated, ThinPlateAffineNullSpaceAndReproduction)
{
  Flat_torus<Mesh> t(8, 6);
  auto atlas = MS::make_one_form_atlas(t.tm, t, {});
  typedef std::decay_t<decltype(*atlas)> Atlas;
  CGAL::Triangular_bspline_3<Mesh, Atlas, 1> s(t.tm, *atlas, 3);
  const std::vector<char> all(s.number_of_triangles(), 1);
  const Eigen::SparseMatrix<double> Kt = MS::thin_plate_matrix(s, all);
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(Kt.rows());
  const double k1 = (Kt * one).cwiseAbs().maxCoeff() / Kt.cwiseAbs().sum() * double(Kt.rows());
  measure("|K 1| / mean |K| row sum", k1);
  EXPECT_LE(k1, 1e-9);
  std::mt19937 gen(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for(int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd x(Kt.rows());
    for(Eigen::Index i = 0; i < x.size(); ++i) x(i) = u(gen);
    EXPECT_GE(x.dot(Kt * x), -1e-12 * x.squaredNorm() * Kt.cwiseAbs().sum());
  }
  for(double lambda : {0.0, 1e-6, 1e-2, 1.0}) {
    auto params = random_parameters(t.tm, 4, 11);
    Eigen::MatrixXd P = Eigen::MatrixXd::Constant(Eigen::Index(params.size()), 1, 2.5);
    MS::Least_squares_options o;
    o.fairness = lambda;
    o.surface_area = 10;
    const MS::Least_squares_report r = MS::fit_spline_least_squares(s, params, P, Kt, all, o);
    measure("constant reproduced, lambda = " + std::to_string(lambda), r.max_error);
    EXPECT_LE(r.max_error, 1e-9);
  }
}

// Red-green refinement keeps the form closed and antisymmetric, every surface point where it was,
// and gives an atlas whose spline is chart independent.
TEST(Generated, RefinementTransfersTheFormExactly)
{
  Flat_torus<Mesh> t(8, 6);
  MS::Atlas_form<Mesh> form = flat_form(t);
  std::vector<char> marked(num_faces(t.tm), 0);
  marked[3] = marked[17] = marked[40] = 1;
  Mesh refined;
  MS::Atlas_form<Mesh> rform;
  const MS::Domain_refinement_map map = MS::refine_domain(t.tm, form, marked, refined, rform);
  EXPECT_GE(map.red, 3u);
  EXPECT_EQ(num_faces(refined), num_faces(t.tm) + 3 * map.red + map.green);
  EXPECT_TRUE(CGAL::is_closed(refined));
  double closed = 0, anti = 0;
  for(auto f : faces(refined)) {
    std::complex<double> s = 0;
    for(auto h : CGAL::halfedges_around_face(halfedge(f, refined), refined)) s += rform(h);
    closed = std::max(closed, std::abs(s));
  }
  for(auto h : halfedges(refined)) anti = std::max(anti, std::abs(rform(h) + rform(opposite(h, refined))));
  measure("refined form: max |sum over a face|", closed);
  EXPECT_LE(closed, 1e-13);
  EXPECT_EQ(anti, 0.0);
  // old surface points are the same 3-D points in the refined mesh
  double moved = 0;
  for(const auto& p : random_parameters(t.tm, 5, 2)) {
    const auto q = map.map_point(std::size_t(p.first), p.second);
    auto point = [](const Mesh& m, Face_index f, const std::array<double, 3>& b) {
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      int k = 0;
      for(auto v : MS::internal::face_corners(f, m)) x += b[k++] * Eigen::Vector3d(m.point(v).x(), m.point(v).y(), m.point(v).z());
      return x;
    };
    moved = std::max(moved, (point(t.tm, p.first, p.second) - point(refined, Face_index(std::uint32_t(q.first)), q.second)).norm());
  }
  measure("refinement: max displacement of mapped points", moved);
  EXPECT_LE(moved, 1e-12);
  auto atlas = MS::make_one_form_atlas(refined, rform, rform.clusters);
  typedef std::decay_t<decltype(*atlas)> Atlas;
  CGAL::Triangular_bspline_3<Mesh, Atlas, 3> s(refined, *atlas, 3);
  std::vector<Eigen::Vector3d> c(s.number_of_control_points());
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for(auto& x : c) x = Eigen::Vector3d(u(gen), u(gen), u(gen));
  s.set_control_points(c);
  double ci = 0;
  for(auto f : faces(refined)) ci = std::max(ci, s.chart_independence(f, {{0.2, 0.3, 0.5}}));
  measure("refined atlas: chart independence", ci);
  EXPECT_LE(ci, 1e-10);
}

// Inside a singular cluster the form need not be closed (the two-pole form vanishes on the edges of
// its removed disks): the refined form must stay closed on every face outside the cluster.
TEST(Generated, RefinementNextToNonClosedClusterFaces)
{
  Flat_torus<Mesh> t(8, 6);
  MS::Atlas_form<Mesh> form = flat_form(t);
  // zero the edges at one vertex: the faces around it are no longer closed and form the cluster
  const auto v0 = *vertices(t.tm).begin();
  MS::Singular_cluster<Mesh> c;
  for(auto h : CGAL::halfedges_around_target(halfedge(v0, t.tm), t.tm)) {
    form.values[std::size_t(h)] = form.values[std::size_t(opposite(h, t.tm))] = 0;
    c.faces.push_back(face(h, t.tm));
  }
  form.clusters.push_back(c);
  std::vector<char> marked(num_faces(t.tm), 0);
  for(auto f : c.faces)
    for(auto h : CGAL::halfedges_around_face(halfedge(f, t.tm), t.tm)) {
      marked[std::size_t(f)] = 1;
      marked[std::size_t(face(opposite(h, t.tm), t.tm))] = 1; // the closed neighbours too
    }
  Mesh refined;
  MS::Atlas_form<Mesh> rform;
  MS::refine_domain(t.tm, form, marked, refined, rform);
  std::set<Face_index> in_cluster(rform.clusters[0].faces.begin(), rform.clusters[0].faces.end());
  double closed = 0;
  for(auto f : faces(refined)) {
    if(in_cluster.count(f)) continue;
    std::complex<double> sum = 0;
    for(auto h : CGAL::halfedges_around_face(halfedge(f, refined), refined)) sum += rform(h);
    closed = std::max(closed, std::abs(sum));
  }
  measure("refined form outside a non-closed cluster: max |sum over a face|", closed);
  EXPECT_LE(closed, 1e-13);
  EXPECT_NO_THROW(MS::make_one_form_atlas(refined, rform, rform.clusters));
}

Mesh dense_torus(int n, int m)
{
  Flat_torus<Mesh> t(n, m);
  return t.tm;
}

// The whole pipeline on a generated dense torus: tolerance met, error history, watertight genus-1
// tessellation, errors at all vertices within the tolerance.
TEST(Generated, PipelineTorusMeetsTolerance)
{
  const Mesh input = dense_torus(90, 40);
  const Eigen::MatrixXd P = vertex_positions(input);
  MS::Manifold_spline_fitting_options o;
  o.domain_faces = 300;
  o.tolerance = 2e-3;
  o.fairness = 1e-9;
  o.min_data_per_control_point = 3; // 3600 vertices, about 1340 control points: points on the faces too
  const auto fit = MS::fit_manifold_spline<3>(input, P, o);
  ASSERT_FALSE(fit->history.empty());
  for(const auto& it : fit->history)
    std::printf("[ measure ] round: %zu faces, %zu control points, RMS %.3e, max %.3e\n", it.domain_faces, it.control_points,
                it.rms_error, it.max_error);
  EXPECT_TRUE(fit->tolerance_met);
  EXPECT_LE(fit->max_error, o.tolerance);
  // the reported errors are those at the input's vertices (the first data points); this coarse
  // input gets points on its faces as data too
  ASSERT_EQ(fit->input_vertices, num_vertices(input));
  EXPECT_GT(fit->face_samples_per_face, 0u);
  ASSERT_EQ(fit->errors.size(), num_vertices(input) + fit->face_samples_per_face * num_faces(input));
  double mx = 0, mxs = 0;
  for(std::size_t i = 0; i < fit->errors.size(); ++i) {
    double& m = i < fit->input_vertices ? mx : mxs;
    m = std::max(m, fit->errors[i]);
  }
  EXPECT_NEAR(mx / fit->scale, fit->max_error, 1e-15);
  EXPECT_NEAR(mxs / fit->scale, fit->face_sample_max_error, 1e-15);
  measure("torus: max error at the points on the input's faces", fit->face_sample_max_error);
  EXPECT_TRUE(fit->patches.empty()); // genus 1: no singular points
  const MS::Complete_tessellation<3> tess = MS::tessellate_complete(*fit, 3);
  const auto topo = MS::triangle_soup_topology(std::size_t(tess.values.rows()), tess.lattice.triangles);
  EXPECT_EQ(topo.second, 0u);
  EXPECT_EQ(topo.first, 0); // genus 1
  // the other way: the surface's tessellation against the input meets the tolerance too, unfolded
  const MS::Fit_surface_quality q = MS::measure_fit_surface(*fit, tess, input);
  measure("torus: max error from the surface to the input", q.surface_to_input_max_error);
  ASSERT_EQ(q.vertex_distance.size(), std::size_t(tess.values.rows()));
  EXPECT_EQ(*std::max_element(q.vertex_distance.begin(), q.vertex_distance.end()), q.surface_to_input_max_error);
  EXPECT_LE(q.surface_to_input_max_error, o.tolerance);
  EXPECT_EQ(q.fold_triangles, 0u);
}

// Scale-free numerics: a (jittered, so that no tie depends on the rounding) torus at 1e-100, 1 and
// 1e100, moved away from the origin, gives the same fit up to the factor: genus, zeros, domain and
// control point counts, rounds and relative errors; positions, control points, absolute errors and
// the scale multiplied by the factor. Before, 1e100 overflowed the squared areas of the 1-form
// ("factorization of the cotan Laplacian failed") and 1e-100 underflowed them ("zero area").
TEST(Generated, FitDoesNotDependOnTheUnits)
{
  Mesh base = dense_torus(40, 16);
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  for(auto v : vertices(base)) {
    const K::Point_3& p = base.point(v);
    base.point(v) = K::Point_3(p.x() + jitter(gen) + 3, p.y() + jitter(gen), p.z() + jitter(gen));
  }
  MS::Manifold_spline_fitting_options o;
  o.domain_faces = 300;
  o.tolerance = 2e-3;
  auto at = [&](double s) {
    Mesh m = base;
    for(auto v : vertices(m)) m.point(v) = K::Point_3(s * m.point(v).x(), s * m.point(v).y(), s * m.point(v).z());
    return m;
  };
  const Mesh m1 = at(1);
  const auto ref = MS::fit_manifold_spline<3>(m1, vertex_positions(m1), o);
  const auto& c1 = ref->spline->control_points();
  for(double s : {1e-100, 1e100}) {
    const Mesh ms = at(s);
    const auto fit = MS::fit_manifold_spline<3>(ms, vertex_positions(ms), o);
    EXPECT_EQ(fit->form.genus, 1);
    EXPECT_EQ(fit->form.zero_positions.size(), ref->form.zero_positions.size());
    EXPECT_EQ(num_faces(fit->domain), num_faces(ref->domain));
    EXPECT_EQ(fit->spline->number_of_control_points(), ref->spline->number_of_control_points());
    ASSERT_EQ(fit->history.size(), ref->history.size());
    EXPECT_EQ(fit->tolerance_met, ref->tolerance_met);
    EXPECT_NEAR(fit->scale / s, ref->scale, 1e-12 * ref->scale);
    EXPECT_NEAR(fit->rms_error, ref->rms_error, 1e-6 * ref->rms_error) << s;
    EXPECT_NEAR(fit->max_error, ref->max_error, 1e-6 * ref->max_error) << s;
    ASSERT_EQ(fit->errors.size(), ref->errors.size());
    double cp = 0, dom = 0, err = 0;
    const auto& c = fit->spline->control_points();
    for(std::size_t i = 0; i < c.size(); ++i) cp = std::max(cp, (c[i] / s - c1[i]).norm());
    for(auto v : vertices(fit->domain))
      dom = std::max(dom, std::sqrt(CGAL::squared_distance(
                              K::Point_3(fit->domain.point(v).x() / s, fit->domain.point(v).y() / s, fit->domain.point(v).z() / s),
                              ref->domain.point(v))));
    for(std::size_t i = 0; i < fit->errors.size(); ++i) err = std::max(err, std::abs(fit->errors[i] / s - ref->errors[i]));
    std::printf("[ measure ] scale %g: control points %zu, max %.6e (at 1: %.6e); |C/s - C(1)| %.2e, domain %.2e, errors %.2e "
                "of the diagonal\n", s, c.size(), fit->max_error, ref->max_error, cp / ref->scale, dom / ref->scale,
                err / ref->scale);
    EXPECT_LT(cp, 1e-9 * ref->scale);
    EXPECT_LT(dom, 1e-12 * ref->scale);
    EXPECT_LT(err, 1e-9 * ref->scale);
    // the tessellation is in the input's units too
    const MS::Complete_tessellation<3> t = MS::tessellate_complete(*fit, 2), t1 = MS::tessellate_complete(*ref, 2);
    ASSERT_EQ(t.values.rows(), t1.values.rows());
    EXPECT_LT((t.values / s - t1.values).cwiseAbs().maxCoeff(), 1e-9 * ref->scale);
  }
  // a coordinate beyond the limit is refused before any computation, with the limit in the message
  Mesh far = at(1);
  far.point(*vertices(far).begin()) = K::Point_3(2e150, 0, 0);
  try {
    MS::fit_manifold_spline<3>(far, vertex_positions(far), o);
    ADD_FAILURE() << "a coordinate of 2e150 was accepted";
  } catch(const MS::Invalid_input& e) {
    EXPECT_NE(std::string(e.what()).find("limit 1e+150"), std::string::npos) << e.what();
  }
}

// An unreachable tolerance with a budget that refining every marked face would exceed: the worst
// faces are refined within the budget (before, the refinement stopped after the first round).
TEST(Generated, RefinementWithinTheBudget)
{
  const Mesh input = dense_torus(90, 40);
  const Eigen::MatrixXd P = vertex_positions(input);
  MS::Manifold_spline_fitting_options o;
  o.domain_faces = 300;
  o.tolerance = 1e-7;
  o.max_refinements = 3;
  o.max_control_points = 1400; // the initial domain has 1341; refining all (marked) faces: about 4x
  const auto fit = MS::fit_manifold_spline<3>(input, P, o);
  ASSERT_GE(fit->history.size(), 2u);
  EXPECT_FALSE(fit->tolerance_met);
  for(std::size_t r = 0; r < fit->history.size(); ++r) {
    const auto& it = fit->history[r];
    std::printf("[ measure ] round %zu: %zu faces, %zu control points, max %.3e\n", r, it.domain_faces, it.control_points, it.max_error);
    EXPECT_LE(it.control_points, o.max_control_points);
    if(r > 0) {
      EXPECT_GT(it.domain_faces, fit->history[r - 1].domain_faces);           // refined ...
      EXPECT_LT(it.domain_faces, 4 * fit->history[r - 1].domain_faces);       // ... but not everywhere
    }
  }
}

// A smooth scalar field on the torus is fitted within the tolerance (relative to its range).
TEST(Generated, ScalarFieldFit)
{
  const Mesh input = dense_torus(90, 40);
  Eigen::MatrixXd F(Eigen::Index(num_vertices(input)), 1);
  Eigen::Index i = 0;
  for(auto v : vertices(input)) {
    const auto& p = input.point(v);
    F(i++, 0) = std::sin(2 * p.x()) * std::cos(p.y()) + p.z();
  }
  MS::Manifold_spline_fitting_options o;
  o.domain_faces = 300;
  o.tolerance = 2e-3;
  o.fairness = 1e-9;
  const auto fit = MS::fit_manifold_spline<1>(input, F, o);
  measure("scalar field: max error / range", fit->max_error);
  measure("scalar field: RMS error / range", fit->rms_error);
  EXPECT_TRUE(fit->tolerance_met);
  // the control net of a scalar spline: its value on the x axis (the net used to read coordinates 1
  // and 2 of a one-component control point, out of bounds)
  const auto net = MS::control_net(*fit->spline);
  ASSERT_EQ(net.points.size(), fit->spline->control_points().size());
  for(std::size_t i = 0; i < net.points.size(); ++i) {
    EXPECT_EQ(net.points[i][0], fit->spline->control_points()[i](0));
    EXPECT_EQ(net.points[i][1], 0.);
    EXPECT_EQ(net.points[i][2], 0.);
  }
}

// A tilted planar grid (a topological disk, jittered inside) over [-1, 1]^2.
Mesh planar_disk(int n)
{
  Mesh tm;
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  std::vector<Mesh::Vertex_index> vs;
  for(int j = 0; j <= n; ++j)
    for(int i = 0; i <= n; ++i) {
      double x = -1 + 2.0 * i / n, y = -1 + 2.0 * j / n;
      if(i > 0 && i < n && j > 0 && j < n) {
        x += u(gen) * 2.0 / n;
        y += u(gen) * 2.0 / n;
      }
      vs.push_back(tm.add_vertex(K::Point_3(x, y, 0.3 * x - 0.2 * y + 1)));
    }
  for(int j = 0; j < n; ++j)
    for(int i = 0; i < n; ++i) {
      const auto a = vs[std::size_t(j * (n + 1) + i)], b = vs[std::size_t(j * (n + 1) + i + 1)];
      const auto c = vs[std::size_t((j + 1) * (n + 1) + i + 1)], d = vs[std::size_t((j + 1) * (n + 1) + i)];
      tm.add_face(a, b, c);
      tm.add_face(a, c, d);
    }
  return tm;
}

// An open surface (one chart: the disk route, with the boundary collar): the collar makes the
// basis complete on every surface triangle, so a tilted plane and an affine field (no bending
// energy) are reproduced for every fairness weight, up to the conditioning of the normal equations
// (at fairness 1 the bending term outweighs the data term by about 1e8), and the tessellation is
// crack-free with the disk's topology.
TEST(Generated, PlanarDiskWithCollar)
{
  const Mesh input = planar_disk(30);
  Eigen::MatrixXd P(Eigen::Index(num_vertices(input)), 3), F(Eigen::Index(num_vertices(input)), 1);
  Eigen::Index i = 0;
  for(auto v : vertices(input)) {
    const auto& p = input.point(v);
    P.row(i) << p.x(), p.y(), p.z();
    F(i++, 0) = 2 * p.x() - p.y() + 3;
  }
  for(double lambda : {0.0, 1e-9, 1e-6, 1e-2, 1.0}) {
    MS::Manifold_spline_fitting_options o;
    o.domain_faces = 400;
    o.max_refinements = 0;
    o.fairness = lambda;
    // the vertices alone: with the points on the faces the data are as affine, but the Tikhonov
    // pull (towards zero in the first solve) weighs more on the collar's control points, which hold
    // no data (measured: field 7.5e-7 .. 9.5e-7 at lambda <= 1e-2, 2.2e-6 at 1)
    o.min_data_per_control_point = 0;
    const auto fit = MS::fit_manifold_spline<3>(input, P, o);
    const auto ffit = MS::fit_manifold_spline<1>(input, F, o);
    std::printf("[ measure ] planar disk, lambda %g: plane max error %.2e of the diagonal, affine field %.2e of the range\n",
                lambda, fit->max_error, ffit->max_error);
    // measured: plane 6.7e-9, 8.7e-8, 1.1e-7, 2.1e-6 and field 4.0e-7, 4.7e-7, 4.9e-7, 3.0e-6 of the
    // range at lambda 0, 1e-6, 1e-2, 1 (one solve with the Tikhonov pull scaled by the whole matrix,
    // before: 3.4e-2 and 1.2e-1 at lambda 1)
    const double bound = lambda <= 1e-2 ? 1e-6 : 1e-5;
    EXPECT_LE(fit->max_error, bound) << "lambda " << lambda;
    EXPECT_LE(ffit->max_error, bound) << "lambda " << lambda;
    if(lambda > 1e-9) continue;
    EXPECT_EQ(fit->form.route, "disk");
    EXPECT_GT(fit->collar.ghost_faces, 0u);
    EXPECT_TRUE(fit->patches.empty());
    std::size_t incomplete = 0;
    for(auto f : faces(fit->domain)) {
      if(fit->is_ghost(f)) continue;
      const long t = fit->spline->domain_triangle(f);
      incomplete += t < 0 || !fit->complete[std::size_t(t)];
    }
    EXPECT_EQ(incomplete, 0u) << "surface faces without a complete basis";
    const MS::Complete_tessellation<3> tess = MS::tessellate_complete(*fit, 3);
    const auto topo = MS::triangle_soup_topology(std::size_t(tess.values.rows()), tess.lattice.triangles);
    EXPECT_EQ(topo.second, 3 * tess.surface_boundary_edges); // no crack: only the disk's own boundary
    EXPECT_EQ(topo.first, 1);                                 // a disk
    if(lambda > 0) continue;
    // the file keeps the collar's ghost flags: the same faces (by centroid) come back flagged
    const std::string file = ::testing::TempDir() + "/collar.msp";
    MS::IO::write_manifold_spline(file, *fit->spline, fit->form, fit->form.clusters, MS::One_form_atlas_options(), fit->ghost);
    MS::IO::Manifold_spline_bundle<K::Point_3, 3> b;
    MS::IO::read_manifold_spline(file, b);
    auto centroids = [](const Mesh& tm, const std::vector<char>& flags) {
      std::set<std::array<double, 3>> out;
      for(auto f : faces(tm)) {
        if(std::size_t(f) >= flags.size() || !flags[std::size_t(f)]) continue;
        std::array<double, 3> c{{0, 0, 0}};
        for(auto v : vertices_around_face(halfedge(f, tm), tm))
          for(int k = 0; k < 3; ++k) c[std::size_t(k)] += tm.point(v)[k] / 3;
        for(double& x : c) x = std::round(x * 1e9); // the summation order may differ after reading
        out.insert(c);
      }
      return out;
    };
    EXPECT_EQ(centroids(b.mesh, b.ghost).size(), fit->collar.ghost_faces);
    EXPECT_EQ(centroids(b.mesh, b.ghost), centroids(fit->domain, fit->ghost));
  }
}

TEST(Generated, BadParameters)
{
  const Mesh input = dense_torus(20, 10);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(Eigen::Index(num_vertices(input)), 3);
  MS::Manifold_spline_fitting_options o;
  o.tolerance = 0;
  EXPECT_THROW(MS::fit_manifold_spline<3>(input, P, o), MS::Invalid_input);
  o.tolerance = 1e-3;
  o.fairness = -1;
  EXPECT_THROW(MS::fit_manifold_spline<3>(input, P, o), MS::Invalid_input);
  o.fairness = 1e-9;
  o.min_handle_loop_edges = -1;
  EXPECT_THROW(MS::fit_manifold_spline<3>(input, P, o), MS::Invalid_input);
  o.min_handle_loop_edges = 16;
  o.min_chart_angle_sine = std::nan("");
  EXPECT_THROW(MS::fit_manifold_spline<3>(input, P, o), MS::Invalid_input);
  o.min_chart_angle_sine = 1e-3;
  o.holes.spline_samples_per_face = -1;
  EXPECT_THROW(MS::fit_manifold_spline<3>(input, P, o), MS::Invalid_input);
  o.holes.spline_samples_per_face = 4;
  o.min_data_per_control_point = -1;
  EXPECT_THROW(MS::fit_manifold_spline<3>(input, P, o), MS::Invalid_input);
  o.min_data_per_control_point = 3;
  o.face_sample_weight = 0;
  EXPECT_THROW(MS::fit_manifold_spline<3>(input, P, o), MS::Invalid_input);
  o.face_sample_weight = 0.1;
  EXPECT_THROW(MS::fit_manifold_spline<3>(input, Eigen::MatrixXd::Zero(3, 3), o), MS::Invalid_input);
  Eigen::MatrixXd Q = P;
  Q(0, 0) = std::nan("");
  EXPECT_THROW(MS::fit_manifold_spline<3>(input, Q, o), MS::Invalid_input);
}

// Polyhedron_3 input goes through the same pipeline.
TEST(Generated, PolyhedronInput)
{
  const Mesh sm = dense_torus(60, 30);
  CGAL::Polyhedron_3<K> poly;
  CGAL::copy_face_graph(sm, poly);
  Eigen::MatrixXd P(Eigen::Index(num_vertices(poly)), 3);
  Eigen::Index i = 0;
  for(auto v : vertices(poly)) P.row(i++) << v->point().x(), v->point().y(), v->point().z();
  MS::Manifold_spline_fitting_options o;
  o.domain_faces = 300;
  o.tolerance = 5e-3;
  o.fairness = 1e-9;
  const auto fit = MS::fit_manifold_spline<3>(poly, P, o);
  EXPECT_TRUE(fit->tolerance_met);
}

// a real mesh of ../shared/data (see MS_REQUIRE_DATA_FILE)
Mesh read_mesh(const std::string& path)
{
  Mesh tm;
  MS::read_triangle_mesh(path, tm);
  return tm;
}

// crack-free complete tessellation: its only boundary edges are those of the surface's own
// boundary loops, and its Euler characteristic is the input's
void expect_crack_free_of_the_input_topology(const MS::Manifold_spline_fit<3>& fit)
{
  const MS::Complete_tessellation<3> tess = MS::tessellate_complete(fit, 2);
  const auto topo = MS::triangle_soup_topology(std::size_t(tess.values.rows()), tess.lattice.triangles);
  EXPECT_EQ(topo.second, 2 * tess.surface_boundary_edges);
  EXPECT_EQ(topo.first, 2 - 2 * fit.form.genus - long(fit.form.boundary_loops));
}

class RealMeshFit : public ::testing::TestWithParam<const char*>
{};

// Real meshes: rounds, errors at all vertices, hole patches (KKT residuals and G1 constraints at
// the samples), watertight output of the input's genus.
TEST_P(RealMeshFit, FitWithHoles)
{
  MS_REQUIRE_DATA_FILE(path, GetParam());
  const Mesh input = read_mesh(path);
  const Eigen::MatrixXd P = vertex_positions(input);
  MS::Manifold_spline_fitting_options o;
  o.domain_faces = 2000;
  o.max_refinements = 0;
  o.fairness = 1e-9;
  const auto fit = MS::fit_manifold_spline<3>(input, P, o);
  std::printf("[ measure ] %s: genus %ld, %zu patches, %zu control points, RMS %.3e, max %.3e\n", GetParam(),
              fit->form.genus, fit->patches.size(), fit->spline->number_of_control_points(), fit->rms_error, fit->max_error);
  for(const auto& p : fit->patches) {
    const auto& r = p->report();
    std::printf("[ measure ]   patch: %zu faces, %zu cps, KKT %.1e, position constraint %.1e, normal constraint %.1e, "
                "gap %.3e, angle %.2f deg\n",
                r.hole_faces, r.control_points, r.kkt_residual, r.constraint_residual_max / fit->scale,
                r.normal_constraint_max, r.position_gap_max / fit->scale, r.normal_deviation_max_deg);
    // measured on the horse with the shared control net: KKT 3e-16 .. 2.2e-11
    EXPECT_LE(r.kkt_residual, 1e-10);
    // dense checks between the samples: the patch normal agrees with the surface's (measured: 0-1
    // opposed samples per patch, mean angle 3-5 degrees on the horse)
    EXPECT_LE(r.patch_normal_flips, 3u);
    EXPECT_LE(r.normal_deviation_mean_deg, 10.0);
    EXPECT_LE(r.constraint_residual_max / fit->scale, 1e-10);
    EXPECT_LE(r.normal_constraint_max, 1e-10);
  }
  EXPECT_LE(fit->rms_error, 2e-3);
  expect_crack_free_of_the_input_topology(*fit);
  const MS::Fit_surface_quality q = MS::measure_fit_surface(*fit, MS::tessellate_complete(*fit, 4), input);
  std::printf("[ measure ] %s: surface to input %.3e, input to surface %.3e, %zu fold triangles\n", GetParam(),
              q.surface_to_input_max_error, fit->max_error, q.fold_triangles);
}

// A coarse closed mesh (genus 2, 231 vertices: the domain is the mesh itself, about 3700 control
// points): with its vertices alone as data most control points were left to the fairness term, and
// the spline rippled between the vertices (position gap 0.15 of the diagonal along a hole boundary).
// Points on the input's faces join the data: measured gap 7.8e-4.
TEST(RealMeshCoarse, DoubleTorusFaceSamplesCloseTheHoleGaps)
{
  MS_REQUIRE_DATA_FILE(path, "closed_g2/cgal_double-torus.off");
  const Mesh input = read_mesh(path);
  const Eigen::MatrixXd P = vertex_positions(input);
  MS::Manifold_spline_fitting_options o;
  const auto fit = MS::fit_manifold_spline<3>(input, P, o);
  const auto& it = fit->history.back();
  std::printf("[ measure ] double torus: %zu points per input face, %zu control points, max %.3e, at the face points "
              "%.3e, hole gap %.3e\n", fit->face_samples_per_face, it.control_points, fit->max_error,
              fit->face_sample_max_error, it.hole_position_gap_max);
  EXPECT_GT(fit->face_samples_per_face, 0u);
  EXPECT_TRUE(fit->tolerance_met);
  ASSERT_FALSE(fit->patches.empty());
  for(const auto& p : fit->patches) EXPECT_LE(p->report().position_gap_max / fit->scale, o.tolerance);
  expect_crack_free_of_the_input_topology(*fit);
}

// The patches fold where the hole boundary has a sharp corner (a vertex with most of its faces in
// the hole): every hole is also patched with its notches filled, and the one with the smaller
// largest normal deviation is kept (both meet the tolerance inside).
TEST(RealMeshHoles, RoundedHolesLowerTheLargestFold)
{
  MS_REQUIRE_DATA_FILE(path, "closed_g0/c3d_horse.off");
  const Mesh input = read_mesh(path);
  const Eigen::MatrixXd P = vertex_positions(input);
  MS::Manifold_spline_fitting_options o;
  o.domain_faces = 2000;
  o.max_refinements = 0;
  double deviation[2], gap[2];
  std::size_t rounded = 0;
  for(int on = 0; on < 2; ++on) {
    o.rounded_hole_candidates = on != 0;
    const auto fit = MS::fit_manifold_spline<3>(input, P, o);
    const auto& it = fit->history.back();
    deviation[on] = it.hole_normal_deviation_max_deg;
    gap[on] = it.hole_position_gap_max;
    if(on) rounded = it.rounded_holes;
    std::printf("[ measure ] horse, rounded holes %s: %zu of %zu holes rounded (%zu faces), largest normal deviation "
                "%.1f deg, gap %.2e, max error %.3e\n", on ? "on" : "off", it.rounded_holes, it.hole_patches,
                it.notch_faces, deviation[on], gap[on], fit->max_error);
    if(on) expect_crack_free_of_the_input_topology(*fit);
  }
  EXPECT_GE(rounded, 1u);
  EXPECT_LT(deviation[1], deviation[0]);
}

// The capsule (genus 0, 3 boundary loops): its zero sits next to a boundary loop. Without caps
// (see the bunny below) the hole patch's disk holds ghost faces of the collar that are nearly flat:
// mean value weights then give the patch degenerate triangles (no valid knot clouds: the fit used to
// fail), blended with uniform weights they do not. With the caps (the default) the loop is inside
// the patch's disk.
TEST(RealMeshOpen, CapsuleHoleNextToTheCollar)
{
  MS_REQUIRE_DATA_FILE(path, "open/pmp_hole_capsule.off");
  const Mesh input = read_mesh(path);
  const Eigen::MatrixXd P = vertex_positions(input);
  for(bool caps : {false, true}) {
    MS::Manifold_spline_fitting_options o;
    o.holes.cap_boundary_loops = caps;
    const auto fit = MS::fit_manifold_spline<3>(input, P, o);
    ASSERT_EQ(fit->patches.size(), 1u);
    const auto& r = fit->patches.front()->report();
    std::printf("[ measure ] capsule (caps %d): RMS %.3e, max %.3e, patch blend %g, %zu capped loops, %zu spline samples, "
                "gap %.3e, angle max %.1f mean %.2f deg\n",
                int(caps), fit->rms_error, fit->max_error, r.embedding_uniform_blend, r.capped_boundary_loops,
                r.spline_samples, r.position_gap_max / fit->scale, r.normal_deviation_max_deg, r.normal_deviation_mean_deg);
    if(caps)
      EXPECT_GE(r.capped_boundary_loops, 1u);
    else
      EXPECT_GT(r.embedding_uniform_blend, 0.0);
    EXPECT_GT(r.spline_samples, 0u);
    EXPECT_TRUE(fit->tolerance_met);
    EXPECT_LE(r.kkt_residual, 1e-10);
    EXPECT_LE(r.normal_constraint_max, 1e-10);
    expect_crack_free_of_the_input_topology(*fit);
  }
}

// The stanford-bunny (genus 0, 5 boundary loops): a zero next to a small hole of the scan, so that
// the region of its patch (hole and ring) is an annulus around that hole with its collar. The patch
// caps the loop with a fan for its disk (never evaluated); the tessellation keeps the loop open.
TEST(RealMeshOpen, BunnyPatchAroundASmallBoundaryLoop)
{
  MS_REQUIRE_DATA_FILE(path, "open/c3d_stanford-bunny.off");
  const Mesh input = read_mesh(path);
  const Eigen::MatrixXd P = vertex_positions(input);
  MS::Manifold_spline_fitting_options o;
  o.max_refinements = 0;
  const auto fit = MS::fit_manifold_spline<3>(input, P, o);
  std::size_t capped = 0;
  for(const auto& p : fit->patches) {
    const auto& r = p->report();
    capped += r.capped_boundary_loops;
    EXPECT_LE(r.kkt_residual, 1e-10);
    EXPECT_LE(r.constraint_residual_max / fit->scale, 1e-10);
  }
  std::printf("[ measure ] bunny: %zu patches, %zu capped loops, RMS %.3e, max %.3e\n", fit->patches.size(), capped,
              fit->rms_error, fit->max_error);
  EXPECT_GE(capped, 1u);
  EXPECT_LE(fit->rms_error, 2e-3);
  expect_crack_free_of_the_input_topology(*fit);
  // without the caps the patch fails (as before)
  o.holes.cap_boundary_loops = false;
  o.domain_retries = 0;
  o.handle_refinement_rounds = 0;
  EXPECT_THROW(MS::fit_manifold_spline<3>(input, P, o), MS::Numerical_failure);
}

// The femur: two tunnels 5 edges around on the input (3 on the simplified domain) and, for the form
// of lowest energy, both zeros on one of them. Thin-handle refinement of the domain and another
// combination of the holomorphic basis make the fit possible; without them it fails loudly.
TEST(RealMeshFemur, ThinHandlesAndZerosNextToThem)
{
  MS_REQUIRE_DATA_FILE(path, "closed_g2/cgal_femur.off");
  const Mesh input = read_mesh(path);
  const Eigen::MatrixXd P = vertex_positions(input);
  MS::Manifold_spline_fitting_options o;
  o.max_refinements = 0;
  const auto fit = MS::fit_manifold_spline<3>(input, P, o);
  std::printf("[ measure ] femur: %d handle refinement rounds, %zu domain faces, %zu combinations tried, %zu patches, "
              "%zu control points, RMS %.3e, max %.3e\n", fit->handle_refinement_rounds, std::size_t(num_faces(fit->domain)),
              fit->form.combinations_tried, fit->patches.size(), fit->spline->number_of_control_points(), fit->rms_error,
              fit->max_error);
  EXPECT_EQ(fit->form.genus, 2);
  EXPECT_GE(fit->handle_refinement_rounds, 1);
  // the refinement thickened the thin handles: the shortest generator is longer than on the
  // simplified domain (measured: 3 edges there; the budget may stop the rounds before 16)
  auto shortest_generator = [](const Mesh& m) {
    const CGAL::Homology_basis<Mesh> hb(m);
    std::size_t shortest = std::numeric_limits<std::size_t>::max();
    for(std::size_t i = 0; i < hb.number_of_generators(); ++i) shortest = std::min(shortest, hb.primal_loop(i).size());
    return shortest;
  };
  Mesh simplified;
  MS::make_spline_domain(input, o.domain_faces, simplified);
  const std::size_t before = shortest_generator(simplified), after = shortest_generator(fit->domain);
  std::printf("[ measure ] femur: shortest generator %zu edges on the simplified domain, %zu after\n", before, after);
  EXPECT_GT(after, before);
  // the lowest-energy form has its zeros on a tunnel: an alternative combination was taken
  EXPECT_GE(fit->form.combinations_tried, 1u);
  EXPECT_EQ(fit->form.coefficients.size(), 4u);
  for(int m : fit->form.zero_multiplicities) EXPECT_GE(m, 1);
  EXPECT_LE(fit->rms_error, 2e-3);
  const MS::Complete_tessellation<3> tess = MS::tessellate_complete(*fit, 2);
  const auto topo = MS::triangle_soup_topology(std::size_t(tess.values.rows()), tess.lattice.triangles);
  EXPECT_EQ(topo.second, 0u); // closed
  EXPECT_EQ(topo.first, -2);  // genus 2
  // without the thin-handle refinement no domain size works
  o.min_handle_loop_edges = 0;
  o.domain_retries = 1;
  EXPECT_THROW(MS::fit_manifold_spline<3>(input, P, o), MS::Numerical_failure);
}

INSTANTIATE_TEST_SUITE_P(Meshes, RealMeshFit,
                         ::testing::Values("closed_g1/c3d_rocker-arm.off", "closed_g0/c3d_horse.off",
                                           "open/igl_camelhead.off", "open/hoppe_club.off"));

} // namespace
