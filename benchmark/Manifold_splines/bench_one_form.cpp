// Per-stage timings of the 1-form stage (issue 3): validation, indexing, tree–cotree, Laplacian assembly,
// factorization, harmonic solves, conjugate, selection, zeros; and, in the same run, one plain Eigen
// SimplicialLDLT analyze+factor of the cotan Laplacian plus its 2g solves as the reference cost.
//
// Run: bench_one_form [--data DIR] [--json FILE] [--repetitions N] [--large]
//   meshes: closed_g3plus/igl_fertility.off (9k faces, genus 4), closed_g3plus/cgal_refined_elephant.off
//   (89k, genus 3), closed_g0/c3d_igea.off (269k, genus 0, two-pole route); --large adds igea subdivided
//   1-to-4 (1.07M faces). Medians over the repetitions are reported (single thread).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Holomorphic_one_form.h>
#include <CGAL/Manifold_splines/Two_pole_one_form.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Sparse>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#ifndef MS_BENCH_DATA_DIR_DEFAULT
#define MS_BENCH_DATA_DIR_DEFAULT "../shared/data"
#endif

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
namespace MS = CGAL::Manifold_splines;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v.empty() ? 0. : v[v.size() / 2];
}

// 1-to-4 midpoint subdivision (keeps the topology, ×4 faces)
Mesh subdivide(const Mesh& in)
{
  Mesh out;
  std::vector<Mesh::Vertex_index> vmap(in.number_of_vertices());
  for(auto v : in.vertices()) vmap[v] = out.add_vertex(in.point(v));
  std::unordered_map<std::size_t, Mesh::Vertex_index> mid;
  auto midpoint = [&](Mesh::Halfedge_index h) {
    const std::size_t e = std::size_t(in.edge(h));
    auto it = mid.find(e);
    if(it != mid.end()) return it->second;
    const auto v = out.add_vertex(CGAL::midpoint(in.point(in.source(h)), in.point(in.target(h))));
    mid.emplace(e, v);
    return v;
  };
  for(auto f : in.faces())
  {
    const auto h0 = in.halfedge(f), h1 = in.next(h0), h2 = in.next(h1);
    const auto a = vmap[in.source(h0)], b = vmap[in.source(h1)], c = vmap[in.source(h2)];
    const auto ab = midpoint(h0), bc = midpoint(h1), ca = midpoint(h2);
    out.add_face(a, ab, ca);
    out.add_face(ab, b, bc);
    out.add_face(ca, bc, c);
    out.add_face(ab, bc, ca);
  }
  return out;
}

// One plain Eigen SimplicialLDLT analyze+factor of the pinned cotan Laplacian, and 2g solves.
void reference_factorization(const Mesh& tm, int rhs, double& t_assemble, double& t_factor, double& t_solves)
{
  auto t = Clock::now();
  const int n = int(tm.number_of_vertices());
  std::vector<Eigen::Triplet<double>> T;
  T.reserve(std::size_t(tm.number_of_faces()) * 12);
  std::vector<double> diag(n, 0.);
  for(auto f : tm.faces())
  {
    auto h = tm.halfedge(f);
    for(int k = 0; k < 3; ++k, h = tm.next(h))
    {
      const auto& a = tm.point(tm.source(h));
      const auto& b = tm.point(tm.target(h));
      const auto& c = tm.point(tm.target(tm.next(h)));
      const auto u = a - c, v = b - c;
      const double w = 0.5 * (u * v) / std::sqrt(CGAL::cross_product(u, v).squared_length());
      const int i = int(tm.source(h)), j = int(tm.target(h));
      diag[i] += w; diag[j] += w;
      if(i > 0 && j > 0) { T.emplace_back(i - 1, j - 1, -w); T.emplace_back(j - 1, i - 1, -w); }
    }
  }
  for(int i = 1; i < n; ++i) T.emplace_back(i - 1, i - 1, diag[i]);
  Eigen::SparseMatrix<double> L(n - 1, n - 1);
  L.setFromTriplets(T.begin(), T.end());
  t_assemble = since(t);
  t = Clock::now();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  ldlt.analyzePattern(L);
  ldlt.factorize(L);
  t_factor = since(t);
  if(ldlt.info() != Eigen::Success) throw MS::Numerical_failure("reference factorization failed");
  t = Clock::now();
  for(int r = 0; r < rhs; ++r)
  {
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n - 1);
    b[(r * 7919) % (n - 1)] = 1.;
    volatile double s = ldlt.solve(b).sum();
    (void)s;
  }
  t_solves = since(t);
}

nlohmann::json run(const std::string& name, const Mesh& tm, int reps)
{
  std::map<std::string, std::vector<double>> st;
  nlohmann::json r;
  r["mesh"] = name;
  r["faces"] = tm.number_of_faces();
  r["vertices"] = tm.number_of_vertices();
  long g = 0;
  for(int rep = 0; rep < reps; ++rep)
  {
    MS::Homology_options ho;
    CGAL::Homology_basis<Mesh> hb(tm, ho);
    g = hb.genus();
    MS::One_form_timings t;
    if(g >= 1)
    {
      MS::Holomorphic_one_form_options o;
      o.throw_on_failed_zero_check = false;
      CGAL::Holomorphic_one_form<Mesh> hf(tm, o);
      t = hf.timings();
      r["route"] = "holomorphic";
      r["zeros"] = hf.zeros().number_of_clusters();
      r["zero_multiplicity_total"] = hf.zeros().multiplicity_total();
      r["spurious_clusters_left"] = hf.zeros().spurious_clusters_left();
    }
    else
    {
      MS::Two_pole_options o;
      o.throw_on_failed_zero_check = false;
      CGAL::Two_pole_one_form<Mesh> tp(tm, o);
      t = tp.timings();
      r["route"] = "two_pole";
      r["zero_free"] = tp.is_zero_free();
    }
    st["validate"].push_back(t.validation);
    st["indexing"].push_back(t.indexing);
    st["homology"].push_back(t.homology);
    st["assembly"].push_back(t.assembly);
    st["factorization"].push_back(t.factorization);
    st["harmonic_solves"].push_back(t.harmonic_solves);
    st["conjugate"].push_back(t.conjugate);
    st["selection"].push_back(t.selection);
    st["zeros"].push_back(t.zeros);
    st["total"].push_back(t.total);
    double ta, tf, ts;
    reference_factorization(tm, int(std::max(2L, 2 * g)), ta, tf, ts);
    st["reference_assembly"].push_back(ta);
    st["reference_ldlt_factorization"].push_back(tf);
    st["reference_solves"].push_back(ts);
  }
  r["genus"] = g;
  nlohmann::json tj;
  for(const auto& [k, v] : st) tj[k] = median(v);
  r["timings_s"] = tj;
  const double ref = median(st["reference_ldlt_factorization"]) + median(st["reference_solves"]);
  r["stage_over_reference"] = median(st["total"]) / ref;
  std::cerr << name << ": " << tm.number_of_faces() << " faces, genus " << g << ", total " << median(st["total"])
            << " s, reference LDLT factor+solves " << ref << " s, ratio " << r["stage_over_reference"].get<double>() << "\n";
  return r;
}

} // namespace

int main(int argc, char** argv)
{
  std::string data = MS_BENCH_DATA_DIR_DEFAULT, json;
  int reps = 3;
  bool large = false;
  for(int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if(a == "--data" && i + 1 < argc) data = argv[++i];
    else if(a == "--json" && i + 1 < argc) json = argv[++i];
    else if(a == "--repetitions" && i + 1 < argc) reps = std::max(1, std::atoi(argv[++i]));
    else if(a == "--large") large = true;
    else { std::cerr << "usage: bench_one_form [--data DIR] [--json FILE] [--repetitions N] [--large]\n"; return 1; }
  }
  nlohmann::json out;
  out["benchmark"] = "one_form";
  out["runs"] = nlohmann::json::array();
  const std::vector<std::pair<std::string, int>> files = {{"closed_g3plus/igl_fertility.off", reps},
                                                          {"closed_g3plus/cgal_refined_elephant.off", reps},
                                                          {"closed_g0/c3d_igea.off", std::max(1, reps / 2)}};
  for(const auto& [f, r] : files)
  {
    Mesh tm;
    const std::string path = data + "/" + f;
    // reading and validation (read_triangle_mesh: parsing, soup and mesh checks, self-intersections)
    std::vector<double> reads;
    try
    {
      for(int k = 0; k < r; ++k)
      {
        Mesh m;
        const auto t0 = std::chrono::steady_clock::now();
        MS::read_triangle_mesh(path, m);
        reads.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        if(k == 0) tm = std::move(m);
      }
    }
    catch(const std::exception& e) { std::cerr << "skipping " << path << ": " << e.what() << "\n"; continue; }
    nlohmann::json one = run(f, tm, r);
    one["timings_s"]["read_validate"] = median(reads);
    one["read_validate_over_stage"] = median(reads) / one["timings_s"]["total"].get<double>();
    std::cerr << f << ": read_validate " << median(reads) << " s, "
              << one["read_validate_over_stage"].get<double>() << " of the form stage\n";
    out["runs"].push_back(one);
    if(large && f == "closed_g0/c3d_igea.off") out["runs"].push_back(run(f + " (1-to-4 subdivided)", subdivide(tm), 1));
  }
  const std::string s = out.dump(2);
  if(!json.empty()) { std::ofstream os(json); os << s << "\n"; }
  std::cout << s << "\n";
  return 0;
}
