// Tests of the polycube maps: labeling (graph cut, label graph, validity rules, label files), the
// deformation with exact snapping and lattice quantization, the bijectivity checks and the inverse
// query, on generated polycubes (exact answers known) and on real meshes (skipped without data).
#include "polycube_shapes.h"
#include "test_support.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Manifold_splines/Affine_atlas_traits.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>
#include <CGAL/Manifold_splines/Polycube_map.h>
#include <CGAL/Manifold_splines/Polycube_spline_fitting.h>
#include <CGAL/Manifold_splines/Polycube_torus_route.h>
#include <CGAL/Manifold_splines/internal/Foldover_free_untangling.h>
#include <CGAL/Manifold_splines/internal/Polycube_frames.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <set>

namespace MS = CGAL::Manifold_splines;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using Polyhedron = CGAL::Polyhedron_3<K>;

namespace {

MS::internal::Indexed_mesh indexed(const ms_test::Triangle_soup& s)
{
  MS::internal::Indexed_mesh m;
  MS::internal::build_indexed_mesh(m, int(s.points.size()), s.triangles);
  m.point = s.points;
  return m;
}

// labels of the faces of an axis-aligned soup from their exact normals
std::vector<int> exact_labels(const ms_test::Triangle_soup& s)
{
  const MS::internal::Indexed_mesh m = indexed(s);
  std::vector<std::array<double, 3>> n;
  std::vector<double> a;
  MS::internal::face_normals_and_areas(m, n, a);
  std::vector<int> l(m.nf);
  for(int f = 0; f < m.nf; ++f) l[f] = MS::internal::closest_label(n[f]);
  return l;
}

template <class M>
CGAL::Polycube_map<M> map_of(const ms_test::Triangle_soup& s, M& mesh, MS::Polycube_map_options o = {})
{
  ms_test::soup_to_mesh(s, mesh);
  return CGAL::Polycube_map<M>(mesh, o);
}

// max over vertices of |image − (λ·input + t)| for the best λ > 0 and t (least squares), relative to
// the image's extent: 0 when P is the input up to translation and scale
double distance_up_to_similarity(const Mesh& mesh, const CGAL::Polycube_map<Mesh>& pm)
{
  std::array<double, 3> ci{0, 0, 0}, co{0, 0, 0};
  const double n = double(num_vertices(mesh));
  for(auto v : vertices(mesh))
    for(int d = 0; d < 3; ++d) {
      ci[d] += mesh.point(v)[d] / n;
      co[d] += pm.image(v)[d] / n;
    }
  double num = 0, den = 0, extent = 0;
  for(auto v : vertices(mesh))
    for(int d = 0; d < 3; ++d) {
      num += (mesh.point(v)[d] - ci[d]) * (pm.image(v)[d] - co[d]);
      den += (mesh.point(v)[d] - ci[d]) * (mesh.point(v)[d] - ci[d]);
      extent = (std::max)(extent, std::abs(pm.image(v)[d] - co[d]));
    }
  const double lambda = num / den;
  double err = 0;
  for(auto v : vertices(mesh))
    for(int d = 0; d < 3; ++d)
      err = (std::max)(err, std::abs(pm.image(v)[d] - co[d] - lambda * (mesh.point(v)[d] - ci[d])));
  return lambda > 0 ? err / extent : 1e300;
}

// the fraction of the area whose label is the axis closest to its normal in the frame of P's axes
template <class M>
double label_agreement(const M& mesh, const CGAL::Polycube_map<M>& pm)
{
  const auto& R = pm.report().axes;
  double agree = 0, total = 0;
  for(auto f : faces(mesh)) {
    std::vector<K::Point_3> p;
    for(auto v : vertices_around_face(halfedge(f, mesh), mesh)) p.push_back(get(CGAL::vertex_point, mesh, v));
    const K::Vector_3 n = CGAL::cross_product(p[1] - p[0], p[2] - p[0]);
    const std::array<double, 3> rn = MS::internal::rotate(R, {n.x(), n.y(), n.z()});
    const double area = std::sqrt(n.squared_length());
    total += area;
    if(area > 0 && MS::internal::closest_label(rn) == pm.label(f)) agree += area;
  }
  return agree / total;
}

struct Expected_shape
{
  const char* name;
  ms_test::Triangle_soup soup;
  int genus, faces, edges, squares;
  std::map<int, int> corners;
};

std::vector<Expected_shape> generated_polycubes()
{
  return {{"box", ms_test::box(1, 1, 1, 3), 0, 6, 12, 6, {{3, 8}}},
          {"box 2x3x4", ms_test::box(2, 3, 4, 2), 0, 6, 12, 52, {{3, 8}}},
          {"L-shape", ms_test::l_shape(3), 0, 8, 18, 14, {{3, 10}, {5, 2}}},
          {"square ring", ms_test::square_ring(3), 1, 10, 24, 32, {{3, 8}, {5, 8}}},
          {"double ring", ms_test::double_ring(2), 2, 14, 36, 50, {{3, 8}, {5, 16}}},
          {"stairs", ms_test::stairs(2), 0, 21, 48, 36, {{3, 20}, {5, 6}, {6, 3}}}};
}

} // namespace

// An axis-aligned box is labeled exactly: 6 charts, 12 boundaries, 8 corners of 3 charts each.
TEST(GeneratedLabeling, BoxLabeledExactly)
{
  const auto s = ms_test::box(2, 1, 1, 4);
  const auto m = indexed(s);
  const MS::Polycube_labeling_result r = MS::compute_polycube_labeling(m);
  EXPECT_EQ(r.labels, exact_labels(s));
  const MS::Polycube_label_graph G(m, r.labels);
  EXPECT_EQ(G.number_of_charts(), 6);
  EXPECT_EQ(G.boundaries().size(), 12u);
  ASSERT_EQ(G.corners().size(), 8u);
  for(int v : G.corners()) EXPECT_EQ(G.vertex_sectors(v).size(), 3u);
  for(int c = 0; c < 6; ++c) EXPECT_EQ(G.chart_neighbours(c).size(), 4u);
  EXPECT_TRUE(r.violations.empty()) << r.violations.summary();
}

// The α-expansion energy never increases over sweeps, and an expansion move is the exact minimum
// over all keep/take choices (brute force on a 12-face box).
TEST(GeneratedLabeling, GraphCutEnergyAndOptimality)
{
  auto s = ms_test::box(1, 1, 1, 6);
  ms_test::perturb(s, 0.06, 7);
  const auto m = indexed(s);
  MS::internal::Labeling_energy E(m, MS::Polycube_labeling_options{});
  std::vector<int> labels(m.nf);
  std::mt19937 rng(3);
  for(int& l : labels) l = int(rng() % 6);  // a bad start: many moves to make
  const std::vector<double> h = MS::internal::alpha_expansion(E, labels, 10);
  ASSERT_GE(h.size(), 2u);
  for(std::size_t i = 1; i < h.size(); ++i) EXPECT_LE(h[i], h[i - 1]);
  EXPECT_LT(h.back(), 0.5 * h.front());

  const auto small = indexed(ms_test::box(1, 1, 1, 1));
  MS::internal::Labeling_energy Es(small, MS::Polycube_labeling_options{});
  std::vector<int> start(small.nf);
  for(int f = 0; f < small.nf; ++f) start[f] = int(rng() % 6);
  for(int alpha = 0; alpha < 6; ++alpha) {
    const double cut = Es(MS::internal::expansion_move(Es, start, alpha));
    double best = 1e300;
    for(int mask = 0; mask < (1 << small.nf); ++mask) {
      std::vector<int> l = start;
      for(int f = 0; f < small.nf; ++f)
        if(mask >> f & 1) l[f] = alpha;
      best = (std::min)(best, Es(l));
    }
    EXPECT_NEAR(cut, best, 1e-9 * best) << "alpha " << alpha;
  }
}

// Hand-made invalid labelings are flagged: an opposite contact, an island chart (fewer than four
// neighbours), a boundary that doubles back along its axis, a corner missing an axis.
TEST(GeneratedLabeling, InvalidLabelingsFlagged)
{
  const auto s = ms_test::box(1, 1, 1, 10);
  const auto m = indexed(s);
  const std::vector<int> good = exact_labels(s);
  auto inside = [&](int f, double x0, double x1, double y0, double y1) {  // all corners in the rectangle
    for(int k = 0; k < 3; ++k) {
      const auto& p = m.point[m.face_vertex(f, k)];
      if(p[0] < x0 - 1e-9 || p[0] > x1 + 1e-9 || p[1] < y0 - 1e-9 || p[1] > y1 + 1e-9) return false;
    }
    return true;
  };
  ASSERT_TRUE(MS::check_polycube_labeling(MS::Polycube_label_graph(m, good)).empty());
  {  // a strip of the top face along the +X side labeled −X: contact +X/−X
    std::vector<int> l = good;
    for(int f = 0; f < m.nf; ++f)
      if(good[f] == 4 && inside(f, 0.9, 1, 0, 1)) l[f] = 1;
    EXPECT_FALSE(MS::check_polycube_labeling(MS::Polycube_label_graph(m, l)).opposite_edges.empty());
  }
  {  // an island of +X in the middle of the top face
    std::vector<int> l = good;
    for(int f = 0; f < m.nf; ++f)
      if(good[f] == 4 && inside(f, 0.3, 0.7, 0.3, 0.7)) l[f] = 0;
    const auto V = MS::check_polycube_labeling(MS::Polycube_label_graph(m, l));
    EXPECT_EQ(V.charts_with_few_neighbours.size(), 1u);
  }
  {  // a hook of −Y into the top face: the +Z/−Y boundary runs along x, back, and on again
    std::vector<int> l = good;
    for(int f = 0; f < m.nf; ++f) {
      if(good[f] == 4 && (inside(f, 0.5, 0.8, 0, 0.6) || inside(f, 0.1, 0.8, 0.4, 0.6))) l[f] = 3;
    }
    const auto V = MS::check_polycube_labeling(MS::Polycube_label_graph(m, l));
    EXPECT_TRUE(V.opposite_edges.empty());
    EXPECT_EQ(V.turning_boundaries.size(), 1u);
  }
  {  // two opposite faces of the fan of an inner vertex of the top face labeled +X: sectors +Z +X +Z +X
    int v = -1;
    for(int u = 0; u < m.nv && v < 0; ++u)
      if(std::abs(m.point[u][2] - 1) < 1e-12 && std::abs(m.point[u][0] - 0.5) < 1e-12 && std::abs(m.point[u][1] - 0.5) < 1e-12) v = u;
    ASSERT_GE(v, 0);
    std::vector<int> fan;
    int h = m.vertex_out[v];
    do { fan.push_back(m.face(h)); h = m.rotate_ccw(h); } while(h != m.vertex_out[v]);
    ASSERT_GE(fan.size(), 4u);
    std::vector<int> l = good;
    l[fan[0]] = 0;
    l[fan[fan.size() / 2]] = 0;
    const auto V = MS::check_polycube_labeling(MS::Polycube_label_graph(m, l));
    EXPECT_EQ(V.corners_missing_an_axis, std::vector<int>{v});
  }
  {  // the square ring's top face (an annulus, genus 0) and a band around its front bar, all +Z: a
     // chart with a handle
    const auto ring = ms_test::square_ring(3);
    const auto r = indexed(ring);
    std::vector<int> l = exact_labels(ring);
    const MS::Polycube_label_graph exact(r, l);
    EXPECT_EQ(exact.chart_genera(), std::vector<int>(std::size_t(exact.number_of_charts()), 0));
    EXPECT_TRUE(MS::check_polycube_labeling(exact).empty());
    for(int f = 0; f < r.nf; ++f) {
      double x = 0, y = 0;
      for(int k = 0; k < 3; ++k) {
        x += r.point[r.face_vertex(f, k)][0] / 3;
        y += r.point[r.face_vertex(f, k)][1] / 3;
      }
      if(x > 1.4 && x < 1.6 && y < 1 + 1e-9) l[f] = 4;
    }
    const MS::Polycube_label_graph G(r, l);
    const auto V = MS::check_polycube_labeling(G);
    ASSERT_EQ(V.charts_with_handles.size(), 1u);
    EXPECT_EQ(G.chart_label(V.charts_with_handles[0]), 4);
    EXPECT_EQ(G.chart_genera()[std::size_t(V.charts_with_handles[0])], 1);
  }
}

TEST(GeneratedLabeling, LabelFileRoundTrip)
{
  const std::string dir = (std::filesystem::temp_directory_path() / "ms_test_polycube_labels").string();
  std::filesystem::create_directories(dir);
  const std::vector<int> labels{0, 1, 2, 3, 4, 5, 5, 0};
  MS::write_polycube_labels(dir + "/l.txt", labels);
  EXPECT_EQ(MS::read_polycube_labels(dir + "/l.txt", labels.size()), labels);
  EXPECT_THROW(MS::read_polycube_labels(dir + "/l.txt", labels.size() + 1), MS::Invalid_input);
  EXPECT_THROW(MS::read_polycube_labels(dir + "/l.txt", labels.size() - 1), MS::Invalid_input);
  for(const char* bad : {"6\n", "1 2\n", "-1\n", "x\n", "1.0\n"}) {
    std::ofstream(dir + "/bad.txt") << bad;
    EXPECT_THROW(MS::read_polycube_labels(dir + "/bad.txt", 1), MS::Invalid_input) << bad;
  }
  std::filesystem::remove_all(dir);
}

// Generated polycubes come back as themselves up to translation and scale, with their exact face,
// edge, square and corner counts; the map is bijective on Surface_mesh and Polyhedron_3 alike.
TEST(GeneratedPolycubeMap, PolycubesReproduced)
{
  for(const auto& e : generated_polycubes()) {
    SCOPED_TRACE(e.name);
    Mesh mesh;
    const auto pm = map_of(e.soup, mesh);
    const auto& r = pm.report();
    EXPECT_TRUE(r.bijective());
    EXPECT_EQ(r.genus, e.genus);
    EXPECT_EQ(r.polycube_faces, e.faces);
    EXPECT_EQ(r.polycube_edges, e.edges);
    EXPECT_EQ(r.polycube_squares, e.squares);
    EXPECT_EQ(r.corners, e.corners);
    EXPECT_EQ(r.flipped_triangles, 0);
    EXPECT_EQ(r.gauss_bonnet_defect, 0);
    EXPECT_LT(distance_up_to_similarity(mesh, pm), 1e-9);
    EXPECT_NEAR(r.angle_distortion_max, 1.0, 1e-9);
    Polyhedron poly;
    const auto pp = map_of(e.soup, poly);
    EXPECT_EQ(pp.report().polycube_squares, e.squares);
    EXPECT_EQ(pp.report().corners, e.corners);
    EXPECT_EQ(pp.report().flipped_triangles, 0);
  }
}

// The same polycube scaled by 1e-3 and 1e6 and translated far away gives the same P.
TEST(GeneratedPolycubeMap, UnitsDoNotMatter)
{
  auto base = ms_test::square_ring(2);
  Mesh m0;
  const auto p0 = map_of(base, m0);
  for(double scale : {1e-3, 1e6}) {
    auto s = base;
    ms_test::transform(s, scale, {12345.0 * scale, -3.0 * scale, 7.0});
    Mesh m;
    const auto p = map_of(s, m);
    EXPECT_EQ(p.report().polycube_squares, p0.report().polycube_squares) << scale;
    EXPECT_EQ(p.report().corners, p0.report().corners) << scale;
    EXPECT_EQ(p.labels(), p0.labels()) << scale;
  }
}

// A noisy cube maps to a cube; after the snap every chart's normal coordinate is one value and every
// boundary vertex's two plane coordinates are the planes'; corners are lattice points.
TEST(GeneratedPolycubeMap, NoisyCubeSnapsExactly)
{
  auto s = ms_test::box(1, 1, 1, 8);
  ms_test::perturb(s, 0.02, 11);
  ms_test::rotate(s, 0.1, {1, 2, 3});
  Mesh mesh;
  const auto pm = map_of(s, mesh);
  const auto& r = pm.report();
  EXPECT_TRUE(r.bijective());
  EXPECT_EQ(r.polycube_faces, 6);
  EXPECT_EQ(r.polycube_squares, 6);
  EXPECT_EQ(r.corners, (std::map<int, int>{{3, 8}}));
  std::map<int, std::set<double>> plane;  // per polycube face, the values of its normal coordinate
  for(auto f : faces(mesh)) {
    const int c = pm.polycube_face(f), a = MS::polycube_label_axis(pm.polycube_face_label(c));
    for(auto v : vertices_around_face(halfedge(f, mesh), mesh)) plane[c].insert(pm.image(v)[a]);
  }
  for(const auto& [c, values] : plane) {
    EXPECT_EQ(values.size(), 1u) << "face " << c;
    EXPECT_EQ(*values.begin(), std::round(*values.begin()));
  }
  for(const auto& c : pm.corners())
    for(int d = 0; d < 3; ++d) EXPECT_EQ(c.point[d], std::round(c.point[d]));
  EXPECT_GT(r.angle_distortion_mean, 1.0);
  EXPECT_LT(r.angle_distortion_mean, 1.3);
}

// Given labels are used as they are; labels of the wrong size or range are refused.
TEST(GeneratedPolycubeMap, GivenLabels)
{
  const auto s = ms_test::l_shape(2);
  MS::Polycube_map_options o;
  o.labels = exact_labels(s);
  Mesh mesh;
  const auto pm = map_of(s, mesh, o);
  EXPECT_EQ(pm.report().route, "labels");
  EXPECT_EQ(pm.labels(), o.labels);
  o.labels.pop_back();
  Mesh m2;
  EXPECT_THROW(map_of(s, m2, o), MS::Invalid_input);
  o.labels = exact_labels(s);
  o.labels[3] = 6;
  Mesh m3;
  EXPECT_THROW(map_of(s, m3, o), MS::Invalid_input);
  o.labels = exact_labels(s);
  for(int& l : o.labels) if(l == 0) l = 1;  // +X faces become −X: no opposite contact, but the corner angles
  Mesh m4;                                  // the boundaries' directions give break Gauss–Bonnet
  try {
    map_of(s, m4, o);
    ADD_FAILURE() << "labels accepted";
  } catch(const MS::Invalid_input& e) {
    EXPECT_NE(std::string(e.what()).find("Gauss-Bonnet defect"), std::string::npos) << e.what();
  }
  o.labels = exact_labels(s);
  o.labels[0] ^= 1;  // one face takes the opposite of its chart's label: opposite contacts
  Mesh m6;
  EXPECT_THROW(map_of(s, m6, o), MS::Invalid_input);
}

// What the quarter-turn atlas needs: across every edge of P, the chart coordinates of the shared
// vertices of M differ by a quarter turn and a translation (`Quarter_turn_affine_atlas_traits`), which
// unfolds the two triangles of the edge to either side of it.
TEST(GeneratedPolycubeMap, AtlasTransitionsAreQuarterTurns)
{
  using Traits = CGAL::Quarter_turn_affine_atlas_traits<K>;
  const Traits tr;
  for(auto s : {ms_test::stairs(2), ms_test::square_ring(2)}) {
    ms_test::perturb(s, 0.01, 2);
    Mesh mesh;
    const auto pm = map_of(s, mesh);
    ASSERT_TRUE(pm.report().bijective());
    // chart coordinates of each vertex in each chart of its faces
    std::map<std::pair<int, int>, std::array<double, 2>> in_chart;  // (vertex, chart) → point
    for(auto f : faces(mesh)) {
      const auto q = pm.chart_coordinates(f);
      int k = 0;
      for(auto h : halfedges_around_face(halfedge(f, mesh), mesh)) in_chart[{int(source(h, mesh)), pm.polycube_face(f)}] = q[k++];
    }
    int checked = 0;
    for(auto e : edges(mesh)) {  // each edge of M on an edge of P: its two vertices in both charts
      const auto h = halfedge(e, mesh);
      const int A = pm.polycube_face(face(h, mesh)), B = pm.polycube_face(face(opposite(h, mesh), mesh));
      if(A == B) continue;
      std::vector<std::pair<std::array<double, 2>, std::array<double, 2>>> P;
      for(auto v : {source(h, mesh), target(h, mesh)}) P.push_back({in_chart.at({int(v), A}), in_chart.at({int(v), B})});
      const auto T = tr.compute_transition_2_object()(P.begin(), P.end(), 1e-12);
      ASSERT_TRUE(T.has_value()) << "charts " << A << " " << B;
      // unfolded by T, the two triangles of the edge lie on either side of it: no overlap
      const auto apex = [&](auto hh) { return in_chart.at({int(target(next(hh, mesh), mesh)), pm.polycube_face(face(hh, mesh))}); };
      const auto a = tr.apply_transition_2_object()(*T, apex(h));
      const auto b = apex(opposite(h, mesh));
      const auto o1 = tr.orientation_2_object()(P[0].second, P[1].second, a);
      const auto o2 = tr.orientation_2_object()(P[0].second, P[1].second, b);
      EXPECT_EQ(int(o1), -int(o2)) << "charts " << A << " " << B;
      EXPECT_NE(int(o1), 0);
      ++checked;
    }
    EXPECT_GT(checked, 0);
  }
}

namespace {

// The requirements of the concept PolycubeMap that hold for every model, checked through the concept's
// interface only: chart triangles counterclockwise, chart coordinates the image's coordinates on the
// face's two axes, corners adding up to 4χ, and the inverse query finding each face's centroid.
template <class PolycubeMap>
void check_polycube_map_concept(const PolycubeMap& pm, const Mesh& mesh)
{
  int faces_checked = 0;
  for(auto f : faces(mesh)) {
    const auto q = pm.chart_coordinates(f);
    EXPECT_GT(MS::internal::orientation({q[0][0], q[0][1]}, {q[1][0], q[1][1]}, {q[2][0], q[2][1]}), 0);
    const int c = pm.polycube_face(f), l = pm.polycube_face_label(c);
    ASSERT_GE(c, 0);
    ASSERT_LT(c, pm.number_of_polycube_faces());
    EXPECT_EQ(pm.label(f), l);
    int k = 0;
    for(auto h : halfedges_around_face(halfedge(f, mesh), mesh)) {
      const auto p = MS::internal::polycube_chart_coordinates(l, pm.image(source(h, mesh)));
      EXPECT_EQ(p[0], q[k][0]);
      EXPECT_EQ(p[1], q[k][1]);
      ++k;
    }
    const std::array<double, 2> centre{(q[0][0] + q[1][0] + q[2][0]) / 3, (q[0][1] + q[1][1] + q[2][1]) / 3};
    const auto hit = pm.locate(c, centre);
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->first, f);
    ++faces_checked;
  }
  int defect = 0;
  for(const auto& corner : pm.corners()) defect += 4 - corner.k;
  const int chi = int(num_vertices(mesh)) - int(num_edges(mesh)) + int(num_faces(mesh));
  EXPECT_EQ(defect, 4 * chi);
  EXPECT_EQ(faces_checked, int(num_faces(mesh)));
  // the unit squares form a closed surface with P's corners (k != 4) at its extraordinary vertices
  const MS::internal::Polycube_square_complex P(pm.polycube_squares());
  std::map<std::array<double, 3>, int> extraordinary;
  for(const auto& v : P.vertices())
    if(v.k() != 4) extraordinary[{double(v.point[0]), double(v.point[1]), double(v.point[2])}] = v.k();
  std::map<std::array<double, 3>, int> corners;
  for(const auto& corner : pm.corners())
    if(corner.k != 4) corners[{corner.point[0], corner.point[1], corner.point[2]}] = corner.k;
  EXPECT_EQ(extraordinary, corners);
}

// A minimal stand-in model of PolycubeMap: the identity map of an axis-aligned unit cube mesh onto
// itself (labels from the exact normals, the corners of the cube with k = 3), written against the
// concept's documentation only.
class Cube_identity_map
{
public:
  using face_descriptor = Mesh::Face_index;
  using vertex_descriptor = Mesh::Vertex_index;
  using Chart_point = std::array<double, 2>;
  using Lattice_point = std::array<double, 3>;
  struct Corner { vertex_descriptor vertex; Lattice_point point; int k; };

  explicit Cube_identity_map(const Mesh& m) : m_(m)
  {
    for(auto v : vertices(m)) {
      const auto p = image(v);
      if((p[0] == 0 || p[0] == 1) && (p[1] == 0 || p[1] == 1) && (p[2] == 0 || p[2] == 1)) corners_.push_back({v, p, 3});
    }
    for(int l = 0; l < 6; ++l) squares_.push_back(face_square(l));
  }
  int number_of_polycube_faces() const { return 6; }
  int polycube_face_label(int c) const { return c; }
  int polycube_face(face_descriptor f) const
  {
    const auto h = halfedge(f, m_);
    const auto a = m_.point(source(h, m_)), b = m_.point(target(h, m_)), c = m_.point(target(next(h, m_), m_));
    const auto n = CGAL::cross_product(b - a, c - a);
    return MS::internal::closest_label({n.x(), n.y(), n.z()});
  }
  Lattice_point image(vertex_descriptor v) const { return {m_.point(v).x(), m_.point(v).y(), m_.point(v).z()}; }
  std::array<Chart_point, 3> chart_coordinates(face_descriptor f) const
  {
    std::array<Chart_point, 3> q;
    int k = 0;
    for(auto h : halfedges_around_face(halfedge(f, m_), m_))
      q[k++] = MS::internal::polycube_chart_coordinates(polycube_face(f), image(source(h, m_)));
    return q;
  }
  int label(face_descriptor f) const { return polycube_face(f); }
  const std::vector<Corner>& corners() const { return corners_; }
  const std::vector<std::array<std::array<long long, 3>, 4>>& polycube_squares() const { return squares_; }
  std::optional<std::pair<face_descriptor, std::array<double, 3>>> locate(int c, const Chart_point& p) const
  {
    for(auto f : faces(m_)) {
      if(polycube_face(f) != c) continue;
      const auto q = chart_coordinates(f);
      const MS::internal::Point2d A{q[0][0], q[0][1]}, B{q[1][0], q[1][1]}, C{q[2][0], q[2][1]}, P{p[0], p[1]};
      if(MS::internal::orientation(A, B, P) >= 0 && MS::internal::orientation(B, C, P) >= 0 &&
         MS::internal::orientation(C, A, P) >= 0) {
        const double s = MS::internal::det3(A, B, C);
        return std::make_pair(f, std::array<double, 3>{MS::internal::det3(B, C, P) / s, MS::internal::det3(C, A, P) / s,
                                                       MS::internal::det3(A, B, P) / s});
      }
    }
    return std::nullopt;
  }

private:
  // the face of label l of the unit cube as a square from its corner of smallest chart coordinates
  static std::array<std::array<long long, 3>, 4> face_square(int l)
  {
    std::array<std::array<long long, 3>, 4> q;
    const int axis = l / 2;
    const long long side = l % 2 == 0 ? 1 : 0;
    std::vector<std::array<long long, 3>> on;
    for(int c = 0; c < 8; ++c) {
      const std::array<long long, 3> p = {c & 1, (c >> 1) & 1, (c >> 2) & 1};
      if(p[axis] == side) on.push_back(p);
    }
    auto chart = [&](const std::array<long long, 3>& p) {
      return MS::internal::polycube_chart_coordinates(l, {double(p[0]), double(p[1]), double(p[2])});
    };
    std::array<double, 2> lo = chart(on[0]);
    for(const auto& p : on) lo = {std::min(lo[0], chart(p)[0]), std::min(lo[1], chart(p)[1])};
    const std::array<double, 2> at[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for(int k = 0; k < 4; ++k)
      for(const auto& p : on)
        if(chart(p)[0] == lo[0] + at[k][0] && chart(p)[1] == lo[1] + at[k][1]) q[std::size_t(k)] = p;
    return q;
  }

  const Mesh& m_;
  std::vector<Corner> corners_;
  std::vector<std::array<std::array<long long, 3>, 4>> squares_;
};

} // namespace

// The concept's requirements hold for the stand-in model and for CGAL::Polycube_map alike.
TEST(GeneratedPolycubeMap, ConceptRequirements)
{
  Mesh cube;
  ms_test::soup_to_mesh(ms_test::box(1, 1, 1, 3), cube);
  check_polycube_map_concept(Cube_identity_map(cube), cube);
  Mesh ring;
  auto s = ms_test::square_ring(2);
  ms_test::perturb(s, 0.01, 9);
  const auto pm = map_of(s, ring);
  check_polycube_map_concept(pm, ring);
}

// What the fit uses of a PolycubeMap is in the concept: a polycube spline through the stand-in model.
TEST(GeneratedPolycubeMap, StandInModelCarriesASplineFit)
{
  Mesh cube;
  ms_test::soup_to_mesh(ms_test::box(1, 1, 1, 6), cube);
  const Cube_identity_map map(cube);
  MS::Polycube_spline_fit_options o;
  o.max_refinements = 0;
  const auto fit = MS::fit_polycube_spline(cube, map, o);
  EXPECT_EQ(fit.spline->square_complex().number_of_squares(), 6);
  EXPECT_EQ(fit.report.corner_patches, 8);
  // the surface rounds the cube's edges and corners: near the input, not on it
  EXPECT_LT(fit.report.max_error, 0.1);
  double far = 0;
  for(auto f : faces(cube)) {
    const auto x = MS::evaluate_polycube_spline(*fit.spline, cube, map, f, {1. / 3, 1. / 3, 1. / 3}).value;
    // the map is the identity: the face's centroid is the image of its centroid
    const CGAL::Epick::Point_3 c = CGAL::centroid(cube.point(source(halfedge(f, cube), cube)), cube.point(target(halfedge(f, cube), cube)),
                                            cube.point(target(next(halfedge(f, cube), cube), cube)));
    far = std::max(far, std::sqrt(CGAL::squared_distance(c, CGAL::Epick::Point_3(x[0], x[1], x[2]))));
  }
  EXPECT_LT(far, 0.1 * std::sqrt(3.));
}

// The inverse query finds the face and barycentric coordinates of points of P.
TEST(GeneratedPolycubeMap, InverseQuery)
{
  auto s = ms_test::square_ring(3);
  ms_test::perturb(s, 0.01, 5);
  Mesh mesh;
  const auto pm = map_of(s, mesh);
  ASSERT_TRUE(pm.report().bijective());
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(0.05, 0.95);
  int found = 0, tried = 0;
  for(auto f : faces(mesh)) {
    if(tried++ == 300) break;
    const auto q = pm.chart_coordinates(f);
    double b0 = U(rng), b1 = U(rng) * (1 - b0);
    const double b2 = 1 - b0 - b1;
    const std::array<double, 2> p{b0 * q[0][0] + b1 * q[1][0] + b2 * q[2][0], b0 * q[0][1] + b1 * q[1][1] + b2 * q[2][1]};
    const auto hit = pm.locate(pm.polycube_face(f), p);
    ASSERT_TRUE(hit.has_value());
    if(hit->first == f) {
      ++found;
      EXPECT_NEAR(hit->second[0], b0, 1e-9);
      EXPECT_NEAR(hit->second[1], b1, 1e-9);
    }
  }
  EXPECT_EQ(found, 300);
  EXPECT_FALSE(pm.locate(0, {1e6, 1e6}).has_value());
}

// Open meshes and several components are refused with a typed error.
TEST(GeneratedPolycubeMap, BadInputRefused)
{
  auto s = ms_test::box(1, 1, 1, 2);
  s.triangles.pop_back();
  Mesh open;
  ms_test::soup_to_mesh(s, open);
  EXPECT_THROW(CGAL::Polycube_map<Mesh>(open, MS::Polycube_map_options{}), MS::Invalid_input);
}

// Real meshes of genus 0 to 4: the automatic route either proves its map bijective (then checked
// again here, independently) or refuses with a typed error; the figures are printed.
// An L-shaped region (non-convex: Tutte's theorem does not apply) triangulated on a grid, its inner
// vertices thrown at random inside the bounding box: the barrier untangling makes every triangle
// positive (exact orientation), with the outline untouched.
TEST(GeneratedPolycubeMap, BarrierUntanglingOfANonConvexChart)
{
  const int n = 6;  // grid steps per unit; the L is [0,2]^2 minus (1,2]^2
  auto inside = [&](int i, int j) { return i <= 2 * n && j <= 2 * n && (i <= n || j <= n); };
  MS::internal::Untangling_problem p;
  std::map<std::pair<int, int>, int> id;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0., 2.);
  for(int i = 0; i <= 2 * n; ++i)
    for(int j = 0; j <= 2 * n; ++j) {
      if(!inside(i, j)) continue;
      const bool outline = i == 0 || j == 0 || i == 2 * n || j == 2 * n || (i >= n && j == n) || (j >= n && i == n);
      id[{i, j}] = int(p.position.size());
      p.position.push_back(outline ? std::array<double, 2>{double(i) / n, double(j) / n}
                                   : std::array<double, 2>{U(rng), U(rng)});
      p.fixed.push_back(outline ? 1 : 0);
    }
  const std::vector<std::array<double, 2>> start = p.position;
  const double h = 1.0 / n;
  for(int i = 0; i < 2 * n; ++i)
    for(int j = 0; j < 2 * n; ++j) {
      if(!(inside(i, j) && inside(i + 1, j + 1) && (i < n || j < n))) continue;
      const int a = id[{i, j}], b = id[{i + 1, j}], c = id[{i + 1, j + 1}], d = id[{i, j + 1}];
      p.triangles.push_back({a, b, c});
      p.triangles.push_back({a, c, d});
      p.reference.push_back({{{0., 0.}, {h, 0.}, {h, h}}});
      p.reference.push_back({{{0., 0.}, {h, h}, {0., h}}});
    }
  auto negative = [&] {
    int k = 0;
    for(const auto& t : p.triangles) {
      const auto &a = p.position[t[0]], &b = p.position[t[1]], &c = p.position[t[2]];
      k += MS::internal::orientation({a[0], a[1]}, {b[0], b[1]}, {c[0], c[1]}) <= 0;
    }
    return k;
  };
  ASSERT_GT(negative(), 10);  // the start is tangled
  EXPECT_TRUE(MS::internal::untangle_triangulation_2(p));
  EXPECT_EQ(negative(), 0);
  for(std::size_t v = 0; v < start.size(); ++v)
    if(p.fixed[v]) { EXPECT_EQ(p.position[v], start[v]); }
}

// Uniform Laplacian smoothing: rounds a voxel shape into an organic genus-0 surface.
ms_test::Triangle_soup smoothed(ms_test::Triangle_soup s, int iterations)
{
  std::vector<std::set<int>> nb(s.points.size());
  for(const auto& t : s.triangles)
    for(int k = 0; k < 3; ++k) nb[t[k]].insert(t[(k + 1) % 3]), nb[t[(k + 1) % 3]].insert(t[k]);
  for(int it = 0; it < iterations; ++it) {
    auto q = s.points;
    for(std::size_t v = 0; v < q.size(); ++v) {
      std::array<double, 3> c{0, 0, 0};
      for(int u : nb[v])
        for(int d = 0; d < 3; ++d) c[d] += s.points[u][d] / nb[v].size();
      for(int d = 0; d < 3; ++d) q[v][d] = 0.5 * (s.points[v][d] + c[d]);
    }
    s.points = q;
  }
  return s;
}

void give_polycube(const ms_test::Triangle_soup& P, MS::Polycube_map_options& o)
{
  o.polycube_points = P.points;
  o.polycube_faces.clear();
  for(const auto& t : P.triangles) o.polycube_faces.push_back({std::size_t(t[0]), std::size_t(t[1]), std::size_t(t[2])});
}

std::size_t nearest_vertex(const ms_test::Triangle_soup& s, const std::array<double, 3>& p)
{
  std::size_t best = 0;
  double bd = 1e300;
  for(std::size_t v = 0; v < s.points.size(); ++v) {
    double d = 0;
    for(int k = 0; k < 3; ++k) d += (s.points[v][k] - p[k]) * (s.points[v][k] - p[k]);
    if(d < bd) { bd = d; best = v; }
  }
  return best;
}

// The sphere route: a rounded L (no planar region left) mapped through the given L polycube with 4
// landmarks at corners comes out bijective with P's faces, edges and corners, on Surface_mesh and
// Polyhedron_3; a rounded cube through a cube given as 6 quadrilaterals, with 3 landmarks.
TEST(GivenPolycube, SphereRouteReproducesP)
{
  {
    const ms_test::Triangle_soup P = ms_test::l_shape(1), M = smoothed(ms_test::l_shape(5), 30);
    MS::Polycube_map_options o;
    give_polycube(P, o);
    for(const std::array<double, 3>& c : {std::array<double, 3>{0, 0, 0}, {2, 0, 1}, {0, 2, 1}, {1, 1, 0}})
      o.landmarks.emplace_back(nearest_vertex(M, c), nearest_vertex(P, c));
    Mesh mesh;
    const auto pm = map_of(M, mesh, o);
    const auto& r = pm.report();
    EXPECT_EQ(r.route, "sphere");
    EXPECT_TRUE(r.bijective());
    EXPECT_EQ(r.polycube_faces, 8);
    EXPECT_EQ(r.polycube_edges, 18);
    EXPECT_EQ(r.corners, (std::map<int, int>{{3, 10}, {5, 2}}));
    Polyhedron poly;
    const auto pp = map_of(M, poly, o);
    EXPECT_TRUE(pp.report().bijective());
    EXPECT_EQ(pp.report().corners, r.corners);
  }
  {
    const ms_test::Triangle_soup M = smoothed(ms_test::box(1, 1, 1, 8), 20);
    MS::Polycube_map_options o;
    o.polycube_points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    o.polycube_faces = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
    for(std::size_t c : {0u, 6u, 5u}) o.landmarks.emplace_back(nearest_vertex(M, o.polycube_points[c]), c);
    Mesh mesh;
    const auto pm = map_of(M, mesh, o);
    EXPECT_TRUE(pm.report().bijective());
    EXPECT_EQ(pm.report().polycube_faces, 6);
    EXPECT_EQ(pm.report().corners, (std::map<int, int>{{3, 8}}));
  }
}

// Bad given polycubes and landmarks are refused with Invalid_input; genus 1 is not implemented yet.
TEST(GivenPolycube, BadInputRefused)
{
  const ms_test::Triangle_soup M = smoothed(ms_test::l_shape(3), 10);
  auto attempt = [&](MS::Polycube_map_options o) { Mesh mesh; map_of(M, mesh, o); };
  MS::Polycube_map_options o;
  give_polycube(ms_test::l_shape(1), o);
  o.landmarks = {{0, 0}, {1, 1}, {2, 2}};
  MS::Polycube_map_options far = o;
  far.landmarks.back() = {M.points.size(), 2};  // M has no such vertex
  EXPECT_THROW(attempt(far), MS::Invalid_input);
  MS::Polycube_map_options two = o;
  two.landmarks.pop_back();
  EXPECT_THROW(attempt(two), MS::Invalid_input);
  MS::Polycube_map_options tilted = o;
  tilted.polycube_points[0][0] += 0.1;  // a face no longer in an axis plane
  EXPECT_THROW(attempt(tilted), MS::Invalid_input);
  MS::Polycube_map_options ring = o;
  give_polycube(ms_test::square_ring(1), ring);  // genus 1 against genus 0
  EXPECT_THROW(attempt(ring), MS::Invalid_input);
  const ms_test::Triangle_soup M2 = ms_test::double_ring(2);
  MS::Polycube_map_options g2;
  give_polycube(ms_test::double_ring(1), g2);
  g2.landmarks = {{0, 0}, {1, 1}, {2, 2}};
  try {
    Mesh mesh;
    map_of(M2, mesh, g2);
    ADD_FAILURE() << "a genus-2 P was accepted";
  } catch(const MS::Invalid_input& e) {
    EXPECT_NE(std::string(e.what()).find("automatic route"), std::string::npos) << e.what();
  }
  const ms_test::Triangle_soup M1 = ms_test::square_ring(2);
  MS::Polycube_map_options g1;
  give_polycube(ms_test::square_ring(1), g1);
  g1.landmarks = {{0, 0}, {1, 1}, {2, 2}};
  Mesh mesh1;
  EXPECT_THROW(map_of(M1, mesh1, g1), MS::Unsupported_configuration);
}

// The torus route: a rounded square ring (genus 1) through the square-ring polycube with 3 landmarks
// comes out bijective with P's faces, edges and corners.
TEST(GivenPolycube, TorusRouteReproducesP)
{
  const ms_test::Triangle_soup P = ms_test::square_ring(1), M = smoothed(ms_test::square_ring(4), 20);
  Mesh pmesh;
  const auto reference = map_of(P, pmesh);  // P's own faces, edges and corners
  MS::Polycube_map_options o;
  give_polycube(P, o);
  for(const std::array<double, 3>& c : {std::array<double, 3>{0, 0, 0}, {3, 3, 1}, {1, 2, 0}})
    o.landmarks.emplace_back(nearest_vertex(M, c), nearest_vertex(P, c));
  Mesh mesh;
  ms_test::soup_to_mesh(M, mesh);
  MS::prepare_polycube_torus_route(mesh, o);
  EXPECT_EQ(o.labels.size(), num_faces(mesh));
  const CGAL::Polycube_map<Mesh> pm(mesh, o);
  const auto& r = pm.report();
  EXPECT_EQ(r.route, "torus");
  EXPECT_TRUE(r.bijective());
  EXPECT_EQ(r.genus, 1);
  EXPECT_EQ(r.polycube_faces, reference.report().polycube_faces);
  EXPECT_EQ(r.polycube_edges, reference.report().polycube_edges);
  EXPECT_EQ(r.corners, reference.report().corners);
}

// The genus-0 fallback: the labels closest to the normals, left as they are (no sweep, no repair, no
// retry), are invalid on a rounded L turned away from the axes, so the map goes through the bounding
// box (route "box", bijective, P a box); without the fallback the same options refuse.
TEST(GivenPolycube, BoundingBoxFallback)
{
  ms_test::Triangle_soup M = smoothed(ms_test::l_shape(5), 30);
  const double c = std::cos(0.5), s = std::sin(0.5);
  for(auto& p : M.points) p = {c * p[0] - s * p[1], s * c * p[0] + c * c * p[1] - s * p[2], s * s * p[0] + s * c * p[1] + c * p[2]};
  MS::Polycube_map_options o;
  o.labeling.max_sweeps = 0;
  o.labeling.max_repair_rounds = 0;
  o.compactness_retry_factors.clear();
  Mesh mesh;
  const auto pm = map_of(M, mesh, o);
  EXPECT_EQ(pm.report().route, "box");
  EXPECT_FALSE(pm.report().automatic_route_failure.empty());
  EXPECT_TRUE(pm.report().bijective());
  EXPECT_EQ(pm.report().polycube_faces, 6);
  EXPECT_EQ(pm.report().corners, (std::map<int, int>{{3, 8}}));
  o.bounding_box_fallback = false;
  Mesh again;
  EXPECT_THROW(map_of(M, again, o), MS::Unsupported_configuration);
}

// The frame candidates: rotations, sorted by the L1 energy of the normals; for a box turned by an
// arbitrary rotation the best of them brings it back close to its axes.
TEST(GeneratedPolycubeMap, RotatedFrameCandidates)
{
  auto s = ms_test::box(2, 3, 4, 2);
  ms_test::rotate(s, 0.7, {1., 2., 3.});
  MS::internal::Indexed_mesh m = indexed(s);
  const auto frames = MS::internal::polycube_frame_candidates(m, 12);
  ASSERT_EQ(frames.size(), 12u);
  std::vector<std::array<double, 3>> area_normals;
  {
    std::vector<std::array<double, 3>> n;
    std::vector<double> a;
    MS::internal::face_normals_and_areas(m, n, a);
    for(int f = 0; f < m.nf; ++f) area_normals.push_back({n[f][0] * a[f], n[f][1] * a[f], n[f][2] * a[f]});
  }
  EXPECT_GT(MS::internal::axis_alignment_energy(area_normals, MS::internal::identity_rotation()), 1.3);
  double previous = 0;
  for(const auto& R : frames) {
    for(int i = 0; i < 3; ++i)
      for(int j = 0; j < 3; ++j) {
        const double d = R[i][0] * R[j][0] + R[i][1] * R[j][1] + R[i][2] * R[j][2];
        EXPECT_NEAR(d, i == j ? 1. : 0., 1e-12);
      }
    const double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
                       R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                       R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
    EXPECT_NEAR(det, 1., 1e-12);
    const double e = MS::internal::axis_alignment_energy(area_normals, R);
    EXPECT_GE(e, previous);
    previous = e;
  }
  EXPECT_LT(MS::internal::axis_alignment_energy(area_normals, frames.front()), 1.1);
  // in that frame the box labels as a box
  const auto r = MS::compute_polycube_labeling(MS::internal::rotated_mesh(m, frames.front()));
  const MS::Polycube_label_graph G(m, r.labels);
  EXPECT_TRUE(r.violations.empty()) << r.violations.summary();
  EXPECT_EQ(G.number_of_charts(), 6);
  EXPECT_EQ(G.corners().size(), 8u);
}

// Noisy rings of genus 1 and 2 turned by 45 degrees about x (no bounding-box fallback beyond genus
// 0): half of their faces lie half-way between two axes, the input's axes give no valid labeling,
// and a rotated frame maps them onto their polycubes; the report's axes are that frame.
TEST(GeneratedPolycubeMap, TurnedRingsMapInARotatedFrame)
{
  const Expected_shape rings[] = {{"square ring", ms_test::square_ring(3), 1, 10, 24, 32, {{3, 8}, {5, 8}}},
                                  {"double ring", ms_test::double_ring(2), 2, 14, 36, 50, {{3, 8}, {5, 16}}}};
  for(const auto& e : rings) {
    SCOPED_TRACE(e.name);
    auto s = e.soup;
    ms_test::rotate(s, 0.78539816339744831, {1., 0., 0.});
    ms_test::perturb(s, 0.02, 3);
    Mesh mesh;
    const auto pm = map_of(s, mesh);
    const auto& r = pm.report();
    EXPECT_TRUE(r.bijective());
    EXPECT_GT(r.labeling_frame, 0);
    EXPECT_EQ(r.polycube_faces, e.faces);
    EXPECT_EQ(r.polycube_edges, e.edges);
    EXPECT_EQ(r.corners, e.corners);
    EXPECT_EQ(r.flipped_triangles, 0);
    // the labels are the axes closest to the normals in the reported frame
    EXPECT_GT(label_agreement(mesh, pm), 0.99);
  }
}

TEST(RealMeshPolycube, AutomaticRoute)
{
  const char* files[] = {"closed_g1/cgal_pipe.off", "closed_g2/cgal_joint.off", "closed_g0/cgal_cactus.off", "closed_g0/spot.off", "closed_g0/npm_bunny_lowres.off",
                         "closed_g1/cgal_knot1.off", "closed_g1/c3d_rocker-arm.off", "closed_g2/cgal_eight.off",
                         "closed_g3plus/igl_3holes.off", "closed_g3plus/igl_fertility.off", "closed_g1/gc_bob_small.off",
                         "closed_g2/cgal_double-torus.off"};
  // the meshes whose automatic labeling is valid today: their maps must be bijective
  const std::set<std::string> must_be_bijective = {"closed_g1/cgal_pipe.off", "closed_g2/cgal_joint.off",
                                                   "closed_g0/cgal_cactus.off", "closed_g0/spot.off",
                                                   "closed_g0/npm_bunny_lowres.off", "closed_g2/cgal_eight.off",
                                                   "closed_g3plus/igl_3holes.off", "closed_g1/c3d_rocker-arm.off",
                                                   "closed_g1/cgal_knot1.off", "closed_g1/gc_bob_small.off",
                                                   "closed_g2/cgal_double-torus.off"};
  int ran = 0;
  for(const char* rel : files) {
    const std::string path = ms_test::data_file(rel);
    if(path.empty()) continue;
    ++ran;
    Mesh mesh;
    MS::read_triangle_mesh(path, mesh, MS::Mesh_reading_options());
    MS::Polycube_map_options o;
    o.require_bijective = false;
    try {
      const CGAL::Polycube_map<Mesh> pm(mesh, o);
      const auto& r = pm.report();
      std::printf("POLYCUBE %s genus=%d faces=%d edges=%d squares=%d flipped=%d bijective=%d angle=%.3f time=%.2f compactness=%.2f\n",
                  rel, r.genus, r.polycube_faces, r.polycube_edges, r.polycube_squares, r.flipped_triangles,
                  int(r.bijective()), r.angle_distortion_mean, r.timings_s.at("total"), r.labeling_compactness);
      int negative = 0;
      for(auto f : faces(mesh)) {
        const auto q = pm.chart_coordinates(f);
        negative += MS::internal::orientation({q[0][0], q[0][1]}, {q[1][0], q[1][1]}, {q[2][0], q[2][1]}) <= 0;
      }
      EXPECT_EQ(negative, r.flipped_triangles) << rel;
      EXPECT_EQ(r.bijective(), r.flipped_triangles == 0 && r.gauss_bonnet_defect == 0 && r.failures.empty()) << rel;
      if(must_be_bijective.count(rel)) {
        EXPECT_TRUE(r.bijective()) << rel;
      }
      // the compactness kept is the given one or one of its retry multiples (twice it in a rotated frame)
      bool tried = r.route != "automatic" || r.labeling_compactness == o.labeling.compactness ||
                   (r.labeling_frame > 0 && r.labeling_compactness == 2 * o.labeling.compactness);
      for(double f : o.compactness_retry_factors)
        tried = tried || (r.labeling_frame == 0 && r.labeling_compactness == f * o.labeling.compactness);
      // the input's axes at every compactness, twice in the rotated frames, and the input's axes again
      // with the local escalation
      EXPECT_TRUE(tried && r.labeling_attempts >= 1 &&
                  r.labeling_attempts <= 2 * (int(o.compactness_retry_factors.size()) + 1) + 2 * o.rotated_frames)
        << rel;
      // most of the area carries the label of its normal in P's frame
      if(r.route == "automatic") {
        EXPECT_GT(label_agreement(mesh, pm), 0.6) << rel;
      }
      if(!r.bijective()) {  // the same map with the default option throws
        Mesh again;
        MS::read_triangle_mesh(path, again, MS::Mesh_reading_options());
        EXPECT_THROW(CGAL::Polycube_map<Mesh>(again, MS::Polycube_map_options{}), MS::Polycube_map_failure) << rel;
      }
    } catch(const MS::Unsupported_configuration& e) {
      std::printf("POLYCUBE %s refused: %s\n", rel, e.what());
      EXPECT_EQ(must_be_bijective.count(rel), 0u) << rel;
    }
  }
  if(ran == 0) GTEST_SKIP() << "no real mesh found under '" << ms_test::data_dir() << "'";
}
