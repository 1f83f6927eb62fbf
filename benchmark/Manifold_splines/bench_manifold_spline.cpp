// Throughput of manifold triangular B-splines (Triangular_bspline_3, cubic, shared control net) on real
// closed meshes, against OpenSubdiv 3.5's Loop limit evaluation on the SAME domain mesh (same faces,
// control points = the mesh vertices) at the SAME random surface points, in the same run.
//
// Entries (items_per_second = surface points per second; single thread):
//   <mesh>/ms/stencil_build/{values,values+d1}          Evaluation_stencils(spline, samples, derivatives)
//   <mesh>/ms/stencil_apply/values                      Evaluation_stencils::apply(C), C: N x 3 column-major
//   <mesh>/ms/stencil_apply/values_rowmajor_noalloc     out.noalias() = values() * C, C and out N x 3 row-major
//   <mesh>/ms/stencil_apply/values+d1[_rowmajor_noalloc] the same for values(), dx(), dy()
//   <mesh>/ms/evaluate/{order0,order1}                  Triangular_bspline_3::evaluate(f, b[, 1])
//   <mesh>/osd/limit_stencil_build/{values,values+d1}   LimitStencilTableFactoryReal<double>::Create, from a
//                                                       refined TopologyRefiner with its patch table and
//                                                       control-vertex stencils built beforehand
//   <mesh>/osd/limit_stencil_build_full/values+d1       same call given only the refiner (builds them itself)
//   <mesh>/osd/limit_stencil_apply/{values,values+d1}   LimitStencilTableReal<double>::UpdateValues/UpdateDerivs
//   <mesh>/osd/patch_eval/{values,values+d1}            PatchMap::FindPatch + PatchTable::EvaluateBasis + sum
// Counters: weights_per_point = average non-zero weights of one output row (values stencil), and
// weights_per_second = points x weights touched per second (x3 for values + first derivatives).
// Points: 65,536 uniformly random (face, barycentric) pairs over the spline domain (faces outside the
// singular neighbourhoods), in random order; OpenSubdiv gets the same faces and (s, t) = (b1, b2).
//
// Run: build/bin/bench_manifold_spline --benchmark_format=json [--benchmark_min_time=0.5]
// Data folder: MS_BENCH_DATA (environment) or the configured MANIFOLD_SPLINES_DATA_DIR; without
// meshes a generated flat torus (form dz of the grid) is used.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/One_form_atlas.h>
#include <CGAL/Manifold_splines/Evaluation_stencils.h>
#include <CGAL/Manifold_splines/Holomorphic_one_form.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/Triangular_bspline_3.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <benchmark/benchmark.h>

#ifdef MS_BENCH_WITH_OPENSUBDIV
#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTable.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/ptexIndices.h>
#include <opensubdiv/far/stencilTable.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#endif

#include <algorithm>
#include <array>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#ifndef MS_BENCH_DATA_DIR_DEFAULT
#define MS_BENCH_DATA_DIR_DEFAULT "../shared/data"
#endif

namespace {

namespace MS = CGAL::Manifold_splines;
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
typedef boost::graph_traits<Mesh>::face_descriptor face_descriptor;
typedef boost::graph_traits<Mesh>::vertex_descriptor vertex_descriptor;
typedef boost::graph_traits<Mesh>::halfedge_descriptor halfedge_descriptor;
typedef std::array<double, 3> Bary;
typedef std::pair<face_descriptor, Bary> Sample;
typedef Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> RowMatrix;

constexpr std::size_t number_of_points = 1 << 16;
constexpr int degree = 3;

// A torus of revolution on an n x m grid with the flat form dz of the grid parameter (fallback domain).
struct Flat_torus_form
{
  const Mesh* tm;
  int n, m;
  std::map<std::array<double, 3>, std::pair<int, int>> grid_of_xy;
  std::pair<int, int> grid(vertex_descriptor v) const
  {
    const K::Point_3& p = tm->point(v);
    return grid_of_xy.at({p.x(), p.y(), p.z()});
  }
  std::complex<double> operator()(halfedge_descriptor h) const
  {
    const auto a = grid(source(h, *tm)), b = grid(target(h, *tm));
    int du = b.first - a.first, dv = b.second - a.second;
    if(du > n / 2) du -= n;
    if(du < -n / 2) du += n;
    if(dv > m / 2) dv -= m;
    if(dv < -m / 2) dv += m;
    return {double(du), double(dv)};
  }
};

void make_flat_torus(int n, int m, Mesh& tm, Flat_torus_form& form)
{
  std::vector<K::Point_3> pts;
  std::vector<std::vector<std::size_t>> faces;
  auto id = [&](int i, int j) { return std::size_t(((j + m) % m) * n + (i + n) % n); };
  for(int j = 0; j < m; ++j)
    for(int i = 0; i < n; ++i) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      pts.emplace_back((2 + std::cos(v)) * std::cos(u), (2 + std::cos(v)) * std::sin(u), std::sin(v));
    }
  for(int j = 0; j < m; ++j)
    for(int i = 0; i < n; ++i) {
      faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(pts, faces, tm);
  form.tm = &tm;
  form.n = n;
  form.m = m;
  for(int j = 0; j < m; ++j)
    for(int i = 0; i < n; ++i) form.grid_of_xy[{pts[id(i, j)].x(), pts[id(i, j)].y(), pts[id(i, j)].z()}] = {i, j};
}

#ifdef MS_BENCH_WITH_OPENSUBDIV
namespace Far = OpenSubdiv::Far;
struct Osd_vertex
{
  double p[3];
  void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0; }
  void AddWithWeight(const Osd_vertex& s, double w)
  {
    p[0] += w * s.p[0];
    p[1] += w * s.p[1];
    p[2] += w * s.p[2];
  }
};
constexpr int osd_isolation_level = 3;
#endif

// Everything built once per mesh, before timing.
struct Fixture
{
  std::string name;
  Mesh tm;
  long genus = -1;
  std::size_t holes = 0, charts = 0, control_points = 0, domain_triangles = 0;
  std::vector<Sample> samples;
  std::vector<std::size_t> sample_face_index; // index of the face in faces(tm) order
  // type-erased spline pieces (the atlas type depends on the form type)
  std::function<void(const std::vector<Sample>&, bool, MS::Evaluation_stencils&)> build_stencils;
  std::function<void(benchmark::State&, int)> run_evaluate;
  MS::Evaluation_stencils stencils, stencils_d1;
  Eigen::MatrixXd C;
  RowMatrix C_row;
  std::shared_ptr<void> keep_alive;
#ifdef MS_BENCH_WITH_OPENSUBDIV
  std::unique_ptr<Far::TopologyRefiner> refiner;
  std::unique_ptr<const Far::PatchTable> patch_table;
  std::unique_ptr<const Far::StencilTableReal<double>> cv_stencils;
  std::unique_ptr<const Far::LimitStencilTableReal<double>> limit_values, limit_d1;
  std::unique_ptr<Far::PatchMap> patch_map;
  std::vector<Osd_vertex> control_vertices; // base mesh vertices
  std::vector<Osd_vertex> patch_points;     // all refined vertices + local points
  std::vector<int> ptex;                    // ptex face of each sample
  std::vector<double> s, t;
  Far::LimitStencilTableFactoryReal<double>::LocationArrayVec locations;
  double osd_patch_eval_cvs = 0;
#endif
};

template <class Atlas>
void finish_spline(Fixture& F, std::shared_ptr<Atlas> atlas)
{
  typedef CGAL::Triangular_bspline_3<Mesh, Atlas, 3> Spline;
  auto spline = std::make_shared<Spline>(F.tm, *atlas, degree);
  F.holes = atlas->number_of_singular_neighbourhoods();
  F.charts = atlas->number_of_charts();
  F.control_points = spline->number_of_control_points();
  F.domain_triangles = spline->number_of_triangles();
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<typename Spline::Value> c(F.control_points);
  F.C.resize(Eigen::Index(F.control_points), 3);
  for(std::size_t i = 0; i < c.size(); ++i) {
    c[i] << u(gen), u(gen), u(gen);
    F.C.row(Eigen::Index(i)) = c[i].transpose();
  }
  F.C_row = F.C;
  spline->set_control_points(c);
  // random samples over the spline domain, random order
  std::vector<std::size_t> index_of_face(num_faces(F.tm));
  {
    std::size_t i = 0;
    for(face_descriptor f : faces(F.tm)) index_of_face[std::size_t(f)] = i++;
  }
  std::uniform_int_distribution<std::size_t> tri(0, F.domain_triangles - 1);
  std::uniform_real_distribution<double> u01(0, 1);
  for(std::size_t k = 0; k < number_of_points; ++k) {
    double a = u01(gen), b = u01(gen);
    if(a + b > 1) { a = 1 - a; b = 1 - b; }
    const face_descriptor f = spline->triangle_face(tri(gen));
    F.samples.push_back({f, Bary{1 - a - b, a, b}});
    F.sample_face_index.push_back(index_of_face[std::size_t(f)]);
  }
  F.build_stencils = [spline](const std::vector<Sample>& s, bool d, MS::Evaluation_stencils& out) {
    out = MS::Evaluation_stencils(*spline, s, d);
  };
  F.run_evaluate = [spline, &F](benchmark::State& state, int order) {
    for(auto _ : state) {
      for(const Sample& s : F.samples) {
        const typename Spline::Jet j = spline->evaluate(s.first, s.second, order);
        benchmark::DoNotOptimize(j);
      }
    }
  };
  F.keep_alive = std::make_shared<std::pair<std::shared_ptr<Atlas>, std::shared_ptr<Spline>>>(atlas, spline);
  F.build_stencils(F.samples, false, F.stencils);
  F.build_stencils(F.samples, true, F.stencils_d1);
}

#ifdef MS_BENCH_WITH_OPENSUBDIV
void build_opensubdiv(Fixture& F)
{
  // same mesh: vertices in vertices(tm) order, faces in faces(tm) order, corners in halfedge(f) order
  std::map<vertex_descriptor, int> vid;
  for(vertex_descriptor v : vertices(F.tm)) {
    const K::Point_3& p = F.tm.point(v);
    vid.emplace(v, int(vid.size()));
    F.control_vertices.push_back(Osd_vertex{{p.x(), p.y(), p.z()}});
  }
  std::vector<int> face_sizes, face_verts;
  for(face_descriptor f : faces(F.tm)) {
    face_sizes.push_back(3);
    const halfedge_descriptor h = halfedge(f, F.tm);
    face_verts.push_back(vid[source(h, F.tm)]);
    face_verts.push_back(vid[target(h, F.tm)]);
    face_verts.push_back(vid[target(next(h, F.tm), F.tm)]);
  }
  Far::TopologyDescriptor desc;
  desc.numVertices = int(F.control_vertices.size());
  desc.numFaces = int(face_sizes.size());
  desc.numVertsPerFace = face_sizes.data();
  desc.vertIndicesPerFace = face_verts.data();
  OpenSubdiv::Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(OpenSubdiv::Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  typedef Far::TopologyRefinerFactory<Far::TopologyDescriptor> Factory;
  F.refiner.reset(Factory::Create(desc, Factory::Options(OpenSubdiv::Sdc::SCHEME_LOOP, sdc)));
  if(!F.refiner) throw std::runtime_error("OpenSubdiv: TopologyRefinerFactory failed");
  // patch table (double precision, Gregory end caps) refines adaptively
  Far::PatchTableFactory::Options popt(osd_isolation_level);
  popt.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
  popt.SetPatchPrecision<double>();
  F.refiner->RefineAdaptive(popt.GetRefineAdaptiveOptions());
  F.patch_table.reset(Far::PatchTableFactory::Create(*F.refiner, popt));
  // control-vertex stencils of every refined vertex, plus the patch table's local points
  Far::StencilTableFactoryReal<double>::Options sopt;
  sopt.generateIntermediateLevels = true;
  sopt.generateOffsets = true;
  sopt.generateControlVerts = true; // as LimitStencilTableFactory does internally
  std::unique_ptr<const Far::StencilTableReal<double>> cv(Far::StencilTableFactoryReal<double>::Create(*F.refiner, sopt));
  const Far::StencilTableReal<double>* local = F.patch_table->GetLocalPointStencilTable<double>();
  if(local) {
    const Far::StencilTableReal<double>* all =
      Far::StencilTableFactoryReal<double>::AppendLocalPointStencilTable(*F.refiner, cv.get(), local);
    F.cv_stencils.reset(all);
  } else {
    F.cv_stencils = std::move(cv);
  }
  // the same points: ptex face of the sample's face, (s, t) = (b1, b2)
  Far::PtexIndices ptex(*F.refiner);
  for(std::size_t k = 0; k < F.samples.size(); ++k) {
    F.ptex.push_back(ptex.GetFaceId(Far::Index(F.sample_face_index[k])));
    F.s.push_back(F.samples[k].second[1]);
    F.t.push_back(F.samples[k].second[2]);
  }
  // one location array per point keeps the random order of the points
  for(std::size_t k = 0; k < F.samples.size(); ++k) {
    Far::LimitStencilTableFactoryReal<double>::LocationArray a;
    a.ptexIdx = F.ptex[k];
    a.numLocations = 1;
    a.s = &F.s[k];
    a.t = &F.t[k];
    F.locations.push_back(a);
  }
  Far::LimitStencilTableFactoryReal<double>::Options lo;
  lo.generate1stDerivatives = false;
  F.limit_values.reset(Far::LimitStencilTableFactoryReal<double>::Create(*F.refiner, F.locations, F.cv_stencils.get(),
                                                                          F.patch_table.get(), lo));
  lo.generate1stDerivatives = true;
  F.limit_d1.reset(Far::LimitStencilTableFactoryReal<double>::Create(*F.refiner, F.locations, F.cv_stencils.get(),
                                                                      F.patch_table.get(), lo));
  if(!F.limit_values || F.limit_values->GetNumStencils() != int(F.samples.size()))
    throw std::runtime_error("OpenSubdiv: limit stencil table has the wrong size");
  // patch points for direct patch evaluation: refined vertices level by level, then local points
  const int nref = F.refiner->GetNumVerticesTotal();
  F.patch_points.assign(std::size_t(nref + F.patch_table->GetNumLocalPoints()), Osd_vertex{{0, 0, 0}});
  std::copy(F.control_vertices.begin(), F.control_vertices.end(), F.patch_points.begin());
  Far::PrimvarRefinerReal<double> primvar(*F.refiner);
  Osd_vertex* src = F.patch_points.data();
  for(int level = 1; level <= F.refiner->GetMaxLevel(); ++level) {
    Osd_vertex* dst = src + F.refiner->GetLevel(level - 1).GetNumVertices();
    primvar.Interpolate(level, src, dst);
    src = dst;
  }
  if(F.patch_table->GetNumLocalPoints())
    F.patch_table->ComputeLocalPointValues(F.patch_points.data(), F.patch_points.data() + nref);
  F.patch_map = std::make_unique<Far::PatchMap>(*F.patch_table);
  double cvs = 0;
  for(std::size_t k = 0; k < F.samples.size(); ++k) {
    const Far::PatchTable::PatchHandle* h = F.patch_map->FindPatch(F.ptex[k], F.s[k], F.t[k]);
    cvs += F.patch_table->GetPatchVertices(*h).size();
  }
  F.osd_patch_eval_cvs = cvs / double(F.samples.size());
}
#endif

std::unique_ptr<Fixture> make_fixture(const std::string& name, const std::string& path)
{
  auto F = std::make_unique<Fixture>();
  F->name = name;
  if(path.empty()) {
    auto form = std::make_shared<Flat_torus_form>();
    make_flat_torus(60, 40, F->tm, *form);
    F->genus = 1;
    auto atlas = MS::make_one_form_atlas(F->tm, *form, {});
    finish_spline(*F, std::shared_ptr<std::decay_t<decltype(*atlas)>>(std::move(atlas)));
    F->keep_alive = std::make_shared<std::pair<std::shared_ptr<void>, std::shared_ptr<void>>>(F->keep_alive, form);
  } else {
    MS::read_triangle_mesh(path, F->tm);
    auto hf = std::make_shared<CGAL::Holomorphic_one_form<Mesh>>(F->tm);
    F->genus = hf->genus();
    auto atlas = MS::make_one_form_atlas(F->tm, hf->form(), MS::zero_clusters_of(hf->zeros()));
    finish_spline(*F, std::shared_ptr<std::decay_t<decltype(*atlas)>>(std::move(atlas)));
    F->keep_alive = std::make_shared<std::pair<std::shared_ptr<void>, std::shared_ptr<void>>>(F->keep_alive, hf);
  }
#ifdef MS_BENCH_WITH_OPENSUBDIV
  build_opensubdiv(*F);
#endif
  return F;
}

void set_counters(benchmark::State& state, double weights_per_point, int matrices)
{
  const double pts = double(state.iterations()) * double(number_of_points);
  state.SetItemsProcessed(int64_t(pts));
  state.counters["weights_per_point"] = weights_per_point;
  state.counters["weights_per_second"] = benchmark::Counter(pts * weights_per_point * matrices, benchmark::Counter::kIsRate);
}

typedef MS::Evaluation_stencils::Matrix Stencil_matrix;
void csr_apply(const Stencil_matrix& A, const RowMatrix& C, RowMatrix& X)
{
  const auto* outer = A.outerIndexPtr();
  const auto* inner = A.innerIndexPtr();
  const double* val = A.valuePtr();
  const double* c = C.data();
  double* x = X.data();
  for(Eigen::Index i = 0; i < A.rows(); ++i) {
    double a0 = 0, a1 = 0, a2 = 0;
    for(auto k = outer[i]; k < outer[i + 1]; ++k) {
      const double* q = c + 3 * inner[k];
      a0 += val[k] * q[0];
      a1 += val[k] * q[1];
      a2 += val[k] * q[2];
    }
    x[3 * i] = a0;
    x[3 * i + 1] = a1;
    x[3 * i + 2] = a2;
  }
}
bool same_pattern(const Stencil_matrix& A, const Stencil_matrix& B)
{
  return A.isCompressed() && B.isCompressed() && A.nonZeros() == B.nonZeros() &&
         std::equal(A.outerIndexPtr(), A.outerIndexPtr() + A.rows() + 1, B.outerIndexPtr()) &&
         std::equal(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros(), B.innerIndexPtr());
}
void csr_apply_d1(const Stencil_matrix& A, const Stencil_matrix& Ax, const Stencil_matrix& Ay, const RowMatrix& C,
                  RowMatrix& X, RowMatrix& DX, RowMatrix& DY)
{
  const auto* outer = A.outerIndexPtr();
  const auto* inner = A.innerIndexPtr();
  const double *v = A.valuePtr(), *vx = Ax.valuePtr(), *vy = Ay.valuePtr();
  const double* c = C.data();
  for(Eigen::Index i = 0; i < A.rows(); ++i) {
    double a[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    for(auto k = outer[i]; k < outer[i + 1]; ++k) {
      const double* q = c + 3 * inner[k];
      for(int d = 0; d < 3; ++d) {
        a[d] += v[k] * q[d];
        a[3 + d] += vx[k] * q[d];
        a[6 + d] += vy[k] * q[d];
      }
    }
    for(int d = 0; d < 3; ++d) {
      X.data()[3 * i + d] = a[d];
      DX.data()[3 * i + d] = a[3 + d];
      DY.data()[3 * i + d] = a[6 + d];
    }
  }
}

void register_all(Fixture& F)
{
  const std::string p = F.name + "/";
  const double w = F.stencils.weights_per_sample();
  // ---------------------------------------------------------------- ours
  benchmark::RegisterBenchmark((p + "ms/stencil_build/values").c_str(), [&F, w](benchmark::State& st) {
    for(auto _ : st) {
      MS::Evaluation_stencils s;
      F.build_stencils(F.samples, false, s);
      benchmark::DoNotOptimize(s.values().nonZeros());
    }
    set_counters(st, w, 1);
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark((p + "ms/stencil_build/values+d1").c_str(), [&F, w](benchmark::State& st) {
    for(auto _ : st) {
      MS::Evaluation_stencils s;
      F.build_stencils(F.samples, true, s);
      benchmark::DoNotOptimize(s.values().nonZeros());
    }
    set_counters(st, w, 3);
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark((p + "ms/stencil_apply/values").c_str(), [&F, w](benchmark::State& st) {
    for(auto _ : st) {
      Eigen::MatrixXd X = F.stencils.apply(F.C);
      benchmark::DoNotOptimize(X.data());
    }
    set_counters(st, w, 1);
  })->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark((p + "ms/stencil_apply/values_rowmajor_noalloc").c_str(), [&F, w](benchmark::State& st) {
    RowMatrix X(F.stencils.number_of_samples(), 3);
    for(auto _ : st) {
      X.noalias() = F.stencils.values() * F.C_row;
      benchmark::DoNotOptimize(X.data());
      benchmark::ClobberMemory();
    }
    set_counters(st, w, 1);
  })->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark((p + "ms/stencil_apply/values+d1").c_str(), [&F, w](benchmark::State& st) {
    for(auto _ : st) {
      Eigen::MatrixXd X = F.stencils_d1.apply(F.C);
      Eigen::MatrixXd DX = F.stencils_d1.dx() * F.C;
      Eigen::MatrixXd DY = F.stencils_d1.dy() * F.C;
      benchmark::DoNotOptimize(X.data());
      benchmark::DoNotOptimize(DX.data());
      benchmark::DoNotOptimize(DY.data());
    }
    set_counters(st, w, 3);
  })->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark((p + "ms/stencil_apply/values+d1_rowmajor_noalloc").c_str(), [&F, w](benchmark::State& st) {
    const Eigen::Index n = F.stencils_d1.number_of_samples();
    RowMatrix X(n, 3), DX(n, 3), DY(n, 3);
    for(auto _ : st) {
      X.noalias() = F.stencils_d1.values() * F.C_row;
      DX.noalias() = F.stencils_d1.dx() * F.C_row;
      DY.noalias() = F.stencils_d1.dy() * F.C_row;
      benchmark::DoNotOptimize(X.data());
      benchmark::DoNotOptimize(DX.data());
      benchmark::DoNotOptimize(DY.data());
      benchmark::ClobberMemory();
    }
    set_counters(st, w, 3);
  })->Unit(benchmark::kMicrosecond);
  // Not the library's code path: a plain CSR loop over the same matrices (3 fixed columns, row-major
  // control points), i.e. the fix suggested for Evaluation_stencils::apply; values+d1 walks the shared
  // sparsity pattern of values(), dx(), dy() once.
  benchmark::RegisterBenchmark((p + "ms/stencil_apply/values_csr_loop").c_str(), [&F, w](benchmark::State& st) {
    RowMatrix X(F.stencils.number_of_samples(), 3);
    for(auto _ : st) {
      csr_apply(F.stencils.values(), F.C_row, X);
      benchmark::DoNotOptimize(X.data());
      benchmark::ClobberMemory();
    }
    set_counters(st, w, 1);
  })->Unit(benchmark::kMicrosecond);
  if(same_pattern(F.stencils_d1.values(), F.stencils_d1.dx()) && same_pattern(F.stencils_d1.values(), F.stencils_d1.dy()))
    benchmark::RegisterBenchmark((p + "ms/stencil_apply/values+d1_csr_loop").c_str(), [&F, w](benchmark::State& st) {
      const Eigen::Index n = F.stencils_d1.number_of_samples();
      RowMatrix X(n, 3), DX(n, 3), DY(n, 3);
      for(auto _ : st) {
        csr_apply_d1(F.stencils_d1.values(), F.stencils_d1.dx(), F.stencils_d1.dy(), F.C_row, X, DX, DY);
        benchmark::DoNotOptimize(X.data());
        benchmark::DoNotOptimize(DX.data());
        benchmark::DoNotOptimize(DY.data());
        benchmark::ClobberMemory();
      }
      set_counters(st, w, 3);
    })->Unit(benchmark::kMicrosecond);
  // the library's fast path (Evaluation_stencils::apply_into / apply_with_derivatives_into)
  benchmark::RegisterBenchmark((p + "ms/stencil_apply/values_apply_into").c_str(), [&F, w](benchmark::State& st) {
    RowMatrix X(F.stencils.number_of_samples(), 3);
    for(auto _ : st) {
      F.stencils.apply_into(F.C_row, X);
      benchmark::DoNotOptimize(X.data());
      benchmark::ClobberMemory();
    }
    set_counters(st, w, 1);
  })->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark((p + "ms/stencil_apply/values+d1_apply_into").c_str(), [&F, w](benchmark::State& st) {
    const Eigen::Index n = F.stencils_d1.number_of_samples();
    RowMatrix X(n, 3), DX(n, 3), DY(n, 3);
    for(auto _ : st) {
      F.stencils_d1.apply_with_derivatives_into(F.C_row, X, DX, DY);
      benchmark::DoNotOptimize(X.data());
      benchmark::DoNotOptimize(DX.data());
      benchmark::DoNotOptimize(DY.data());
      benchmark::ClobberMemory();
    }
    set_counters(st, w, 3);
  })->Unit(benchmark::kMicrosecond);
  for(int order : {0, 1})
    benchmark::RegisterBenchmark((p + "ms/evaluate/order" + std::to_string(order)).c_str(), [&F, w, order](benchmark::State& st) {
      F.run_evaluate(st, order);
      set_counters(st, w, order ? 3 : 1);
    })->Unit(benchmark::kMillisecond);
#ifdef MS_BENCH_WITH_OPENSUBDIV
  // ---------------------------------------------------------------- OpenSubdiv
  const double ow = double(F.limit_values->GetWeights().size()) / F.limit_values->GetNumStencils();
  for(bool d1 : {false, true})
    benchmark::RegisterBenchmark((p + "osd/limit_stencil_build/" + (d1 ? "values+d1" : "values")).c_str(), [&F, ow, d1](benchmark::State& st) {
      Far::LimitStencilTableFactoryReal<double>::Options lo;
      lo.generate1stDerivatives = d1;
      for(auto _ : st) {
        std::unique_ptr<const Far::LimitStencilTableReal<double>> t(Far::LimitStencilTableFactoryReal<double>::Create(
          *F.refiner, F.locations, F.cv_stencils.get(), F.patch_table.get(), lo));
        benchmark::DoNotOptimize(t.get());
      }
      set_counters(st, ow, d1 ? 3 : 1);
    })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark((p + "osd/limit_stencil_build_full/values+d1").c_str(), [&F, ow](benchmark::State& st) {
    for(auto _ : st) {
      std::unique_ptr<const Far::LimitStencilTableReal<double>> t(
        Far::LimitStencilTableFactoryReal<double>::Create(*F.refiner, F.locations));
      benchmark::DoNotOptimize(t.get());
    }
    set_counters(st, ow, 3);
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark((p + "osd/limit_stencil_apply/values").c_str(), [&F, ow](benchmark::State& st) {
    std::vector<Osd_vertex> out(number_of_points);
    for(auto _ : st) {
      F.limit_values->UpdateValues(F.control_vertices.data(), out.data());
      benchmark::DoNotOptimize(out.data());
      benchmark::ClobberMemory();
    }
    set_counters(st, ow, 1);
  })->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark((p + "osd/limit_stencil_apply/values+d1").c_str(), [&F, ow](benchmark::State& st) {
    std::vector<Osd_vertex> out(number_of_points), du(number_of_points), dv(number_of_points);
    for(auto _ : st) {
      F.limit_d1->UpdateValues(F.control_vertices.data(), out.data());
      F.limit_d1->UpdateDerivs(F.control_vertices.data(), du.data(), dv.data());
      benchmark::DoNotOptimize(out.data());
      benchmark::DoNotOptimize(du.data());
      benchmark::ClobberMemory();
    }
    set_counters(st, ow, 3);
  })->Unit(benchmark::kMicrosecond);
  for(bool d1 : {false, true})
    benchmark::RegisterBenchmark((p + "osd/patch_eval/" + (d1 ? "values+d1" : "values")).c_str(), [&F, d1](benchmark::State& st) {
      double wP[20], wDs[20], wDt[20];
      for(auto _ : st) {
        for(std::size_t k = 0; k < F.samples.size(); ++k) {
          const Far::PatchTable::PatchHandle* h = F.patch_map->FindPatch(F.ptex[k], F.s[k], F.t[k]);
          F.patch_table->EvaluateBasis(*h, F.s[k], F.t[k], wP, d1 ? wDs : nullptr, d1 ? wDt : nullptr);
          const Far::ConstIndexArray cvs = F.patch_table->GetPatchVertices(*h);
          Osd_vertex P, Ds, Dt;
          P.Clear();
          Ds.Clear();
          Dt.Clear();
          for(int i = 0; i < cvs.size(); ++i) {
            P.AddWithWeight(F.patch_points[std::size_t(cvs[i])], wP[i]);
            if(d1) {
              Ds.AddWithWeight(F.patch_points[std::size_t(cvs[i])], wDs[i]);
              Dt.AddWithWeight(F.patch_points[std::size_t(cvs[i])], wDt[i]);
            }
          }
          benchmark::DoNotOptimize(P);
          benchmark::DoNotOptimize(Ds);
          benchmark::DoNotOptimize(Dt);
        }
      }
      set_counters(st, F.osd_patch_eval_cvs, d1 ? 3 : 1);
    })->Unit(benchmark::kMillisecond);
#endif
}

} // namespace

int main(int argc, char** argv)
{
  benchmark::Initialize(&argc, argv);
  std::string data = MS_BENCH_DATA_DIR_DEFAULT;
  if(const char* e = std::getenv("MS_BENCH_DATA")) data = e;
  const std::vector<std::pair<std::string, std::string>> wanted = {{"igl_3holes", "closed_g3plus/igl_3holes.off"},
                                                                   {"cgal_knot1", "closed_g1/cgal_knot1.off"}};
  std::vector<std::unique_ptr<Fixture>> fixtures;
  for(const auto& w : wanted) {
    const std::string path = data + "/" + w.second;
    if(data.empty() || !std::ifstream(path)) continue;
    fixtures.push_back(make_fixture(w.first, path));
  }
  if(fixtures.empty()) fixtures.push_back(make_fixture("flat_torus_60x40", ""));
  benchmark::AddCustomContext("points", std::to_string(number_of_points));
  benchmark::AddCustomContext("spline", "Triangular_bspline_3 degree 3, SHARED_CONTROL_NET");
#ifdef MS_BENCH_WITH_OPENSUBDIV
  benchmark::AddCustomContext("opensubdiv", "3.5 Loop, RefineAdaptive level " + std::to_string(osd_isolation_level) +
                                              ", Gregory end caps, double precision");
#else
  benchmark::AddCustomContext("opensubdiv", "not built (osdCPU not found at configure time)");
#endif
  for(const auto& F : fixtures) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "faces %zu, vertices %zu, genus %ld, singular neighbourhoods %zu, charts %zu, domain triangles %zu, "
                  "control points %zu, ms weights/point %.2f (values)",
                  std::size_t(num_faces(F->tm)), std::size_t(num_vertices(F->tm)), F->genus, F->holes, F->charts,
                  F->domain_triangles, F->control_points, F->stencils.weights_per_sample());
    std::string info = buf;
#ifdef MS_BENCH_WITH_OPENSUBDIV
    std::snprintf(buf, sizeof buf, ", osd limit-stencil weights/point %.2f, osd patch CVs/point %.2f, osd patches %d",
                  double(F->limit_values->GetWeights().size()) / F->limit_values->GetNumStencils(),
                  F->osd_patch_eval_cvs, F->patch_table->GetNumPatchesTotal());
    info += buf;
#endif
    benchmark::AddCustomContext("mesh " + F->name, info);
    register_all(*F);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
