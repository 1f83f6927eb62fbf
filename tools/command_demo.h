// `manifold_splines demo`: a planar triangular B-spline surface over a generated triangulation,
// tessellated and written out; exercises the whole planar spline engine.
#ifndef MANIFOLD_SPLINES_COMMAND_DEMO_H
#define MANIFOLD_SPLINES_COMMAND_DEMO_H

#include "Tool_support.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/IO/PLY_writer.h>
#include <CGAL/Manifold_splines/Tessellation.h>
#include <CGAL/Manifold_splines/Triangular_bspline_2.h>

#include <Eigen/Geometry> // cross products of normals

#include <CLI/CLI.hpp>

#include <cmath>

namespace ms_tool {

struct Demo_options
{
  int degree = 3;
  int resolution = 8;
  int density = 12;
  std::uint64_t seed = 1;
  std::string output = "demo_output";
  std::string json;
  bool overwrite = false;
};

/// A jittered regular triangulation of the unit square (interior vertices moved by up to 20 %
/// of the spacing, seeded), so the demo domain is not a uniform grid.
inline void demo_domain(int res, std::uint64_t seed, std::vector<CGAL::Epick::Point_2>& V,
                        std::vector<std::array<std::size_t, 3>>& T)
{
  std::mt19937_64 gen(seed);
  auto u = [&] { return double(gen() >> 11) * (1.0 / 9007199254740992.0) - 0.5; };
  const double h = 1.0 / res;
  for(int j = 0; j <= res; ++j)
    for(int i = 0; i <= res; ++i) {
      double x = i * h, y = j * h;
      if(i > 0 && i < res && j > 0 && j < res) { x += 0.4 * h * u(); y += 0.4 * h * u(); }
      V.emplace_back(x, y);
    }
  for(int j = 0; j < res; ++j)
    for(int i = 0; i < res; ++i) {
      const std::size_t a = j * (res + 1) + i, b = a + 1, c = a + res + 2, d = a + res + 1;
      if((i + j) % 2 == 0) { T.push_back({a, b, c}); T.push_back({a, c, d}); }
      else { T.push_back({a, b, d}); T.push_back({b, c, d}); }
    }
}

/// Refuses, before any work, a combination of options whose spline space and tessellation would take
/// more than 512 MiB: the spline space takes about 1.2, 1.7, 2.6, 4.1, 5.1 KB per domain triangle for
/// degrees 1 to 5 (peak RSS measured at resolutions 50 and 100), the tessellation about 100 bytes per
/// triangle (3.3 million triangles: 347 MB).
inline void require_demo_memory(const Demo_options& o)
{
  static const double kb_per_triangle[] = {1.2, 1.7, 2.6, 4.1, 5.1};
  const double limit = 512.0 * 1024 * 1024;
  const double domain = 2.0 * (o.resolution + 2) * (o.resolution + 2), shown = 2.0 * o.resolution * o.resolution;
  const double spline = domain * 1024 * kb_per_triangle[(std::min)((std::max)(o.degree, 1), 5) - 1];
  const double tessellation = shown * o.density * o.density * 100;
  if(spline + tessellation > limit)
    throw CGAL::Manifold_splines::Invalid_input(
      "planar-demo: --resolution " + std::to_string(o.resolution) + ", --degree " + std::to_string(o.degree) +
      " and --density " + std::to_string(o.density) + " need about " + std::to_string(int((spline + tessellation) / 1048576)) +
      " MiB (spline space " + std::to_string(int(spline / 1048576)) + " MiB for " + std::to_string(std::size_t(domain)) +
      " triangles, tessellation " + std::to_string(int(tessellation / 1048576)) + " MiB), above the limit of 512 MiB; "
      "lower --resolution or --density");
}

inline int run_demo(const Demo_options& o)
{
  typedef CGAL::Epick K;
  typedef CGAL::Triangular_bspline_2<K, 3> Spline;
  nlohmann::json report, timings;
  Stage_timer timer(timings);
  if(o.resolution < 1 || o.resolution > 400) throw CGAL::Manifold_splines::Invalid_input("--resolution must be in [1, 400]");
  Run_outputs out({"planar-demo", o.output, o.json, o.overwrite, {}});

  std::vector<K::Point_2> V;
  std::vector<Spline::Triangle> T;
  // bounded memory: the shown region has 2 r^2 triangles, each tessellated into density^2
  CGAL::Manifold_splines::require_tessellation_size(
    2 * std::size_t(o.resolution) * std::size_t(o.resolution), o.density,
    "planar-demo: --resolution " + std::to_string(o.resolution) + " with --density " + std::to_string(o.density) +
      " (lower one of them)");
  require_demo_memory(o);
  demo_domain(o.resolution + 2, o.seed, V, T); // one extra ring of triangles around the shown region
  CGAL::Manifold_splines::Knot_cloud_options ko;
  ko.seed = o.seed;
  Spline spline(V, T, o.degree, ko);
  timer.stage("build_spline_space");

  // Control points: (x, y) reproduced exactly through the blossom of the identity (the mean of the
  // blossom arguments); the height is a quasi-interpolant of a smooth bump at the same mean.
  spline.set_control_points_from_blossom([](const std::vector<K::Point_2>& U) {
    double x = 0, y = 0;
    for(const K::Point_2& p : U) { x += p.x(); y += p.y(); }
    x /= double(U.size());
    y /= double(U.size());
    Spline::Value c;
    c << x, y, 0.25 * std::sin(2 * M_PI * x) * std::cos(2 * M_PI * y);
    return c;
  });
  timer.stage("control_points");

  // Tessellate the triangles away from the boundary: the outer ring only completes the basis there.
  std::vector<Spline::Triangle> inner;
  std::vector<std::size_t> inner_id;
  for(std::size_t t = 0; t < T.size(); ++t)
    if(!spline.touches_boundary(t)) { inner.push_back(T[t]); inner_id.push_back(t); }
  CGAL::Manifold_splines::Tessellation_samples ts = CGAL::Manifold_splines::uniform_tessellation_samples(inner, o.density);
  for(auto& s : ts.samples) s.first = inner_id[s.first];
  for(auto& f : ts.triangle_domain_face) f = std::int32_t(inner_id[std::size_t(f)]);
  CGAL::Manifold_splines::IO::Attributed_mesh mesh;
  std::vector<double> nx, ny, nz;
  std::vector<std::int32_t> face, fast;
  std::size_t in_omega = 0;
  double max_xy_error = 0;
  for(const auto& s : ts.samples) {
    const Spline::Jet j = spline.evaluate(s.first, s.second, 1);
    mesh.points.push_back({j.value(0), j.value(1), j.value(2)});
    Eigen::Vector3d n = j.dx.cross(j.dy);
    n.normalize();
    nx.push_back(n(0)); ny.push_back(n(1)); nz.push_back(n(2));
    face.push_back(std::int32_t(s.first));
    // the xy part must reproduce the domain point exactly (linear precision)
    const Spline::Triangle& tr = T[s.first];
    double px = 0, py = 0;
    for(int m = 0; m < 3; ++m) { px += s.second[m] * V[tr[m]].x(); py += s.second[m] * V[tr[m]].y(); }
    max_xy_error = (std::max)(max_xy_error, std::hypot(j.value(0) - px, j.value(1) - py));
    K::Point_2 p(px, py);
    const bool f = spline.in_inner_region(s.first, p);
    fast.push_back(f ? 1 : 0);
    in_omega += f;
  }
  timer.stage("evaluate");
  mesh.faces = ts.triangles;
  mesh.vertex_attributes = {{"nx", nx}, {"ny", ny}, {"nz", nz}};
  mesh.vertex_int_attributes = {{"domain_face", face}, {"b_patch", fast}};
  mesh.face_int_attributes = {{"domain_face", ts.triangle_domain_face}};

  CGAL::Manifold_splines::IO::Attributed_mesh knots;
  std::vector<std::int32_t> kv, kr;
  for(std::size_t v = 0; v < V.size(); ++v) {
    const std::vector<K::Point_2> cloud = spline.knot_cloud(v);
    for(std::size_t r = 0; r < cloud.size(); ++r) {
      knots.points.push_back({cloud[r].x(), cloud[r].y(), 0.0});
      kv.push_back(std::int32_t(v));
      kr.push_back(std::int32_t(r));
    }
  }
  knots.vertex_int_attributes = {{"vertex", kv}, {"knot", kr}};
  if(out.enabled()) {
    CGAL::Manifold_splines::IO::write_PLY(out.file("tessellation.ply"), mesh);
    CGAL::Manifold_splines::IO::write_PLY(out.file("knots.ply"), knots);
  }
  timer.stage("write");
  timer.finish();

  report["command"] = "demo";
  report["degree"] = o.degree;
  report["domain_vertices"] = V.size();
  report["domain_triangles"] = T.size();
  report["tessellated_triangles"] = inner.size();
  report["basis_functions"] = spline.number_of_basis_functions();
  report["knot_resampling_rounds"] = spline.knot_resampling_rounds();
  report["tessellation_vertices"] = mesh.points.size();
  report["tessellation_triangles"] = mesh.faces.size();
  report["fraction_b_patch"] = double(in_omega) / double(ts.samples.size());
  report["linear_precision_error_max"] = max_xy_error;
  report["timings_s"] = timings;
  if(out.enabled()) report["outputs"] = {"tessellation.ply", "knots.ply"};

  if(max_xy_error > 1e-10)
    throw CGAL::Manifold_splines::Numerical_failure("linear precision self-check failed: error " + [&] { std::ostringstream s; s.precision(3); s << std::scientific << max_xy_error; return s.str(); }() + " (tolerance 1e-10)");
  out.commit(report);
  std::cout << "demo: degree " << o.degree << " triangular B-spline over " << T.size() << " triangles, "
            << spline.number_of_basis_functions() << " basis functions; tessellation " << mesh.points.size()
            << " vertices / " << mesh.faces.size() << " triangles (" << 100.0 * double(in_omega) / double(ts.samples.size())
            << " % by B-patch); linear precision error " << max_xy_error << "\n";
  if(out.enabled()) std::cout << "outputs in " << o.output << "/\n";
  return success;
}

inline void register_demo_command(CLI::App& app, std::function<int()>& action)
{
  auto o = std::make_shared<Demo_options>();
  CLI::App* c = app.add_subcommand("planar-demo", "Planar triangular B-spline (DMS) surface over a generated triangulation, "
                                           "tessellated; writes DIR/tessellation.ply and DIR/knots.ply");
  c->add_option("--degree", o->degree, "spline degree")->check(integer_in(1, 5));
  c->add_option("--resolution", o->resolution, "grid resolution of the shown region (2 r^2 triangles, plus a ring)")->check(integer_in(1, 400));
  c->add_option("--density", o->density, "tessellation subdivisions per domain edge")->check(integer_in(1, 256));
  c->add_option("--seed", o->seed, "seed of the domain jitter and the knot clouds")->check(integer_in(0, 18446744073709551615ull));
  add_output_options(c, o->output, o->json, o->overwrite);
  c->callback([o, &action] { action = [o] { return run_demo(*o); }; });
}

} // namespace ms_tool

#endif
