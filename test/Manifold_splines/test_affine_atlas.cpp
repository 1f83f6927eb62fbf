// Tests of the affine atlas (ALGORITHMS.md §3.7, §6.3): traits models and a minimal stand-in traits
// class, a minimal stand-in 1-form (the OneForm concept),
// 1-form atlases on generated meshes (flat torus, torus of revolution, synthetic zero
// clusters, open grid with a boundary zero), a quarter-turn atlas, errors, and real meshes.
#include "test_support.h"

#include <CGAL/Manifold_splines/One_form_atlas.h>
#include <CGAL/Manifold_splines/Affine_atlas_traits.h>
#include <CGAL/Manifold_splines/Holomorphic_one_form.h>
#include <CGAL/Manifold_splines/Double_cover_one_form.h>
#include <CGAL/Manifold_splines/Two_pole_one_form.h>
#include <CGAL/Manifold_splines/Mesh_validation.h>

#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <map>
#include <set>

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
typedef boost::graph_traits<Mesh>::vertex_descriptor vertex_descriptor;
typedef boost::graph_traits<Mesh>::halfedge_descriptor halfedge_descriptor;
typedef boost::graph_traits<Mesh>::face_descriptor face_descriptor;
namespace MS = CGAL::Manifold_splines;
namespace PMP = CGAL::Polygon_mesh_processing;
typedef std::array<double, 2> P2;

// ---------------------------------------------------------------- generated meshes
// (n x m) grid on a torus of revolution (periodic) or a planar square grid (open); vertex (i,j) has
// index i*m + j; every square (i,j)-(i+1,j)-(i+1,j+1)-(i,j+1) is split along its diagonal.
template <class PM>
void grid_mesh(PM& tm, int n, int m, bool periodic, double R = 2., double r = 1.)
{
  typedef typename boost::graph_traits<PM>::vertex_descriptor V;
  typedef typename boost::property_traits<typename boost::property_map<PM, CGAL::vertex_point_t>::type>::value_type Point;
  std::vector<Point> pts;
  std::vector<std::array<std::size_t, 3>> tris;
  const int ni = periodic ? n : n + 1, mj = periodic ? m : m + 1;
  for(int i = 0; i < ni; ++i)
    for(int j = 0; j < mj; ++j)
    {
      if(periodic)
      {
        const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
        pts.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
      }
      else
        pts.emplace_back(double(i), double(j), 0.);
    }
  auto id = [&](int i, int j) { return std::size_t(((i % ni) + ni) % ni * mj + ((j % mj) + mj) % mj); };
  for(int i = 0; i < n; ++i)
    for(int j = 0; j < m; ++j)
    {
      const std::size_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      tris.push_back({a, b, c});
      tris.push_back({a, c, d});
    }
  PMP::polygon_soup_to_polygon_mesh(pts, tris, tm);
  (void)sizeof(V);
}

// grid coordinates of the vertices (Surface_mesh and Polyhedron_3 alike: by iteration order)
template <class PM>
std::map<typename boost::graph_traits<PM>::vertex_descriptor, std::array<int, 2>> grid_ids(const PM& tm, int mj)
{
  std::map<typename boost::graph_traits<PM>::vertex_descriptor, std::array<int, 2>> r;
  int k = 0;
  for(auto v : vertices(tm)) { r[v] = {k / mj, k % mj}; ++k; }
  return r;
}

int wrap_delta(int d, int n) { if(d > n / 2) return d - n; if(d < -n / 2) return d + n; return d; }

// ω = dz on the flat torus (or the planar grid): z(i,j) = hx i + i hy j; exact in binary.
template <class PM>
struct Flat_form
{
  std::map<typename boost::graph_traits<PM>::vertex_descriptor, std::array<int, 2>> ids;
  const PM* tm;
  int n, m;
  bool periodic;
  double hx = 0.125, hy = 0.25;
  std::complex<double> operator()(typename boost::graph_traits<PM>::halfedge_descriptor h) const
  {
    const auto a = ids.at(source(h, *tm)), b = ids.at(target(h, *tm));
    int di = b[0] - a[0], dj = b[1] - a[1];
    if(periodic) { di = wrap_delta(di, n); dj = wrap_delta(dj, m); }
    return {hx * di, hy * dj};
  }
};

// Conformal form of the torus of revolution: ω = dθ + i r dφ / (R + r cos φ) (holomorphic for the
// conformal structure of the smooth torus; on the grid it is closed exactly by construction).
struct Revolution_form
{
  std::map<vertex_descriptor, std::array<int, 2>> ids;
  const Mesh* tm;
  int n, m;
  std::vector<double> dpsi; // ψ(j+1) − ψ(j)
  Revolution_form(const Mesh& t, int n_, int m_, double R, double r) : ids(grid_ids(t, m_)), tm(&t), n(n_), m(m_)
  {
    for(int j = 0; j < m; ++j)
    {
      const double a = 2 * M_PI * j / m, b = 2 * M_PI * (j + 1) / m;
      double s = 0;
      const int N = 64; // Simpson
      for(int k = 0; k <= N; ++k)
      {
        const double x = a + (b - a) * k / N, f = r / (R + r * std::cos(x));
        s += f * (k == 0 || k == N ? 1 : (k % 2 ? 4 : 2));
      }
      dpsi.push_back(s * (b - a) / (3 * N));
    }
  }
  std::complex<double> operator()(halfedge_descriptor h) const
  {
    const auto a = ids.at(source(h, *tm)), b = ids.at(target(h, *tm));
    const int di = wrap_delta(b[0] - a[0], n), dj = wrap_delta(b[1] - a[1], m);
    double y = 0;
    if(dj == 1) y = dpsi[a[1]];
    if(dj == -1) y = -dpsi[b[1]];
    return {di * 2 * M_PI / n, y};
  }
};

// ---------------------------------------------------------------- independent checks
// disk test written independently of the package: the face set as a polygon soup must be a polygon
// mesh (manifold, consistently oriented), connected, with χ = 1 and one boundary cycle
template <class PM, class FaceRange>
bool independent_is_disk(const PM& tm, const FaceRange& faces)
{
  std::map<typename boost::graph_traits<PM>::vertex_descriptor, std::size_t> vid;
  std::vector<K::Point_3> pts;
  std::vector<std::vector<std::size_t>> polys;
  for(auto f : faces)
  {
    std::vector<std::size_t> p;
    for(auto h : CGAL::halfedges_around_face(halfedge(f, tm), tm))
    {
      auto v = source(h, tm);
      auto it = vid.find(v);
      if(it == vid.end()) { it = vid.emplace(v, pts.size()).first; pts.push_back(K::Point_3(double(pts.size()), 0, 0)); }
      p.push_back(it->second);
    }
    polys.push_back(p);
  }
  if(polys.empty() || !PMP::is_polygon_soup_a_polygon_mesh(polys)) return false;
  Mesh s;
  PMP::polygon_soup_to_polygon_mesh(pts, polys, s);
  auto fcc = s.add_property_map<face_descriptor, std::size_t>("f:cc").first;
  if(PMP::connected_components(s, fcc) != 1) return false;
  const long chi = long(num_vertices(s)) - long(num_edges(s)) + long(num_faces(s));
  std::vector<halfedge_descriptor> cycles;
  PMP::extract_boundary_cycles(s, std::back_inserter(cycles));
  return chi == 1 && cycles.size() == 1;
}

struct Atlas_stats
{
  double max_edge_residual = 0, max_transition_spread = 0, max_inverse_defect = 0, max_cocycle = 0;
  std::size_t pairs_checked = 0, triples_checked = 0, unions_checked = 0, charts_checked = 0;
};

// Checks every §3.7 invariant of an atlas of the translation group whose form is `omega`.
// `max_pairs` bounds the (slow, independent) union disk tests.
template <class Atlas, class PM, class Form>
Atlas_stats check_translation_atlas(const Atlas& atlas, const PM& tm, const Form& omega, std::size_t max_pairs = 1u << 30)
{
  Atlas_stats st;
  const auto& tr = atlas.traits();
  K::Orientation_2 orient;
  for(std::size_t c = 0; c < atlas.number_of_charts(); ++c)
  {
    const auto F = atlas.chart_faces(c);
    EXPECT_TRUE(independent_is_disk(tm, F)) << "chart " << c;
    EXPECT_TRUE(atlas.chart_contains(c, atlas.chart_root(c)));
    double scale = 0, res = 0;
    for(auto f : F)
    {
      EXPECT_FALSE(atlas.is_singular(f));
      const auto p = atlas.chart_points(c, f);
      EXPECT_EQ(orient(K::Point_2(p[0][0], p[0][1]), K::Point_2(p[1][0], p[1][1]), K::Point_2(p[2][0], p[2][1])),
                CGAL::LEFT_TURN);
      for(auto h : CGAL::halfedges_around_face(halfedge(f, tm), tm))
      {
        const auto a = atlas.chart_point(c, source(h, tm)), b = atlas.chart_point(c, target(h, tm));
        const std::complex<double> w = omega(h);
        scale = std::max({scale, std::abs(w), std::hypot(a[0], a[1])});
        res = std::max(res, std::abs(std::complex<double>(b[0] - a[0], b[1] - a[1]) - w));
      }
    }
    st.max_edge_residual = std::max(st.max_edge_residual, res / scale);
    ++st.charts_checked;
  }
  // coverage and preferred charts
  for(auto f : faces(tm))
  {
    if(atlas.is_singular(f)) { EXPECT_TRUE(atlas.charts_of_face(f).empty()); continue; }
    EXPECT_FALSE(atlas.charts_of_face(f).empty());
    EXPECT_TRUE(atlas.chart_contains(atlas.preferred_chart(f), f));
  }
  // transitions: constant over the overlap, inverse, disk union
  std::size_t n_checked = 0;
  for(const auto& ab : atlas.transition_pairs())
  {
    const std::size_t a = ab.first, b = ab.second;
    const auto T = atlas.transition(a, b);
    const auto Ti = atlas.transition(b, a);
    const auto id = tr.compose_transitions_2_object()(Ti, T);
    st.max_inverse_defect = std::max(st.max_inverse_defect, std::hypot(id.t[0], id.t[1]));
    double scale = 1e-300, spread = 0;
    for(auto v : atlas.chart_vertices(a))
    {
      if(!atlas.chart_contains(b, v)) continue;
      const auto pa = atlas.chart_point(a, v), pb = atlas.chart_point(b, v);
      const auto q = atlas.map_point(a, b, pa);
      scale = std::max({scale, std::abs(pa[0]), std::abs(pa[1]), std::abs(pb[0]), std::abs(pb[1])});
      spread = std::max(spread, std::hypot(q[0] - pb[0], q[1] - pb[1]));
    }
    st.max_transition_spread = std::max(st.max_transition_spread, spread / scale);
    ++st.pairs_checked;
    if(a < b && n_checked < max_pairs)
    {
      auto U = atlas.chart_faces(a);
      for(auto f : atlas.chart_faces(b))
        if(!atlas.chart_contains(a, f)) U.push_back(f);
      EXPECT_TRUE(independent_is_disk(tm, U)) << "union of charts " << a << ", " << b;
      ++n_checked;
      ++st.unions_checked;
    }
  }
  // cocycle on triples with pairwise transitions and a disk union (a few per face)
  std::set<std::array<std::size_t, 3>> done;
  for(auto f : faces(tm))
  {
    const auto& l = atlas.charts_of_face(f);
    for(std::size_t i = 0; i < l.size() && i < 4; ++i)
      for(std::size_t j = i + 1; j < l.size() && j < 5; ++j)
        for(std::size_t k = j + 1; k < l.size() && k < 6; ++k)
        {
          const std::size_t a = l[i], b = l[j], c = l[k];
          if(!done.insert({a, b, c}).second) continue;
          if(!atlas.has_transition(a, b) || !atlas.has_transition(b, c) || !atlas.has_transition(a, c)) continue;
          if(st.triples_checked < 400)
          {
            auto U = atlas.chart_faces(a);
            for(std::size_t x : {b, c})
              for(auto g : atlas.chart_faces(x))
                if(std::find(U.begin(), U.end(), g) == U.end()) U.push_back(g);
            if(!independent_is_disk(tm, U)) continue;
          }
          const auto Tac = atlas.transition(a, c);
          const auto Tbc_ab = tr.compose_transitions_2_object()(atlas.transition(b, c), atlas.transition(a, b));
          double scale = 1e-300;
          for(const auto& x : atlas.chart_points(a, f)) scale = std::max({scale, std::abs(x[0]), std::abs(x[1])});
          for(const auto& x : atlas.chart_points(c, f)) scale = std::max({scale, std::abs(x[0]), std::abs(x[1])});
          st.max_cocycle = std::max(st.max_cocycle, std::hypot(Tac.t[0] - Tbc_ab.t[0], Tac.t[1] - Tbc_ab.t[1]) / scale);
          ++st.triples_checked;
        }
  }
  // holes: disks, pairwise disjoint
  std::set<typename boost::graph_traits<PM>::face_descriptor> seen;
  for(std::size_t i = 0; i < atlas.number_of_singular_neighbourhoods(); ++i)
  {
    const auto& H = atlas.singular_neighbourhood(i);
    EXPECT_TRUE(independent_is_disk(tm, H.faces)) << "hole " << i;
    for(auto f : H.faces) EXPECT_TRUE(seen.insert(f).second) << "holes overlap";
    const std::size_t nb = H.boundary_halfedges.size();
    for(std::size_t k = 0; k < nb; ++k)
    {
      EXPECT_EQ(target(H.boundary_halfedges[k], tm), source(H.boundary_halfedges[(k + 1) % nb], tm));
      EXPECT_EQ(H.boundary_vertices[k], source(H.boundary_halfedges[k], tm));
    }
  }
  EXPECT_LT(st.max_edge_residual, 1e-12);
  EXPECT_LT(st.max_transition_spread, 1e-12);
  EXPECT_LT(st.max_inverse_defect, 1e-12);
  EXPECT_LT(st.max_cocycle, 1e-12);
  return st;
}

void print(const char* name, const MS::One_form_atlas_report& r, const Atlas_stats& s)
{
  std::printf("ATLASSTAT %s charts=%zu k2=%zu k1=%zu no_chart=%zu holes=%zu grown=%zu merged=%zu transitions=%zu "
              "non_disk=%zu edge_res=%.3g trans_spread=%.3g inverse=%.3g cocycle=%.3g pairs=%zu unions=%zu triples=%zu "
              "closed=%.3g t=%.3fs\n",
              name, r.charts, r.charts_with_rings[2], r.charts_with_rings[1], r.roots_without_chart, r.holes,
              r.holes_grown, r.holes_merged, r.transitions, r.non_disk_overlaps, s.max_edge_residual,
              s.max_transition_spread, s.max_inverse_defect, s.max_cocycle, s.pairs_checked, s.unions_checked,
              s.triples_checked, r.max_closedness_defect, r.seconds);
}

// ---------------------------------------------------------------- minimal stand-in traits
// Only what the AffineAtlasTraits concept lists: a custom point type, translations, functors.
struct Stand_in_traits
{
  typedef double FT;
  struct Point_2 { double x, y; };
  struct Transition { double dx, dy; };
  struct Construct_point_2 { Point_2 operator()(FT x, FT y) const { return {x, y}; } };
  struct Compute_coordinates_2 { std::array<FT, 2> operator()(const Point_2& p) const { return {p.x, p.y}; } };
  struct Apply_transition_2 { Point_2 operator()(const Transition& t, const Point_2& p) const { return {p.x + t.dx, p.y + t.dy}; } };
  struct Compose_transitions_2 { Transition operator()(const Transition& a, const Transition& b) const { return {a.dx + b.dx, a.dy + b.dy}; } };
  struct Inverse_transition_2 { Transition operator()(const Transition& t) const { return {-t.dx, -t.dy}; } };
  struct Identity_transition_2 { Transition operator()() const { return {0, 0}; } };
  struct Transition_residual_2
  {
    template <class It>
    FT operator()(const Transition& t, It b, It e) const
    {
      FT r = 0;
      for(; b != e; ++b) r = std::max(r, std::hypot(b->first.x + t.dx - b->second.x, b->first.y + t.dy - b->second.y));
      return r;
    }
  };
  struct Compute_transition_2
  {
    template <class It>
    std::optional<Transition> operator()(It b, It e, FT tol) const
    {
      if(b == e) return std::nullopt;
      const Transition t{b->second.x - b->first.x, b->second.y - b->first.y};
      double s = 1e-300;
      for(It i = b; i != e; ++i) s = std::max({s, std::abs(i->first.x), std::abs(i->first.y), std::abs(i->second.x), std::abs(i->second.y)});
      if(Transition_residual_2()(t, b, e) > tol * s) return std::nullopt;
      return t;
    }
  };
  struct Orientation_2
  {
    CGAL::Orientation operator()(const Point_2& p, const Point_2& q, const Point_2& r) const
    { return K().orientation_2_object()(K::Point_2(p.x, p.y), K::Point_2(q.x, q.y), K::Point_2(r.x, r.y)); }
  };
  Construct_point_2 construct_point_2_object() const { return {}; }
  Compute_coordinates_2 compute_coordinates_2_object() const { return {}; }
  Apply_transition_2 apply_transition_2_object() const { return {}; }
  Compose_transitions_2 compose_transitions_2_object() const { return {}; }
  Inverse_transition_2 inverse_transition_2_object() const { return {}; }
  Identity_transition_2 identity_transition_2_object() const { return {}; }
  Transition_residual_2 transition_residual_2_object() const { return {}; }
  Compute_transition_2 compute_transition_2_object() const { return {}; }
  Orientation_2 orientation_2_object() const { return {}; }
};

// ================================================================= Concept tests
TEST(Concept, Translation_traits_functors)
{
  typedef CGAL::Affine_atlas_traits<K> T;
  T tr;
  std::vector<std::pair<P2, P2>> one{{{1., 2.}, {4., -1.}}};
  auto t = tr.compute_transition_2_object()(one.begin(), one.end(), 1e-12);
  ASSERT_TRUE(t.has_value()); // one pair suffices for a translation
  EXPECT_EQ(t->t[0], 3.);
  EXPECT_EQ(t->t[1], -3.);
  std::vector<std::pair<P2, P2>> bad{{{0., 0.}, {1., 0.}}, {{1., 0.}, {1., 1.}}};
  EXPECT_FALSE(tr.compute_transition_2_object()(bad.begin(), bad.end(), 1e-12).has_value());
  const auto c = tr.compose_transitions_2_object()(*t, tr.inverse_transition_2_object()(*t));
  EXPECT_EQ(c.t[0], 0.);
  EXPECT_EQ(c.t[1], 0.);
  EXPECT_EQ(tr.orientation_2_object()({0., 0.}, {1., 0.}, {0.5, 1e-300}), CGAL::LEFT_TURN);
  EXPECT_EQ(tr.orientation_2_object()({0., 0.}, {1., 1.}, {3., 3.}), CGAL::COLLINEAR); // exact
  EXPECT_EQ(tr.orientation_2_object()({0.1, 0.1}, {0.2, 0.2}, {0.3, 0.3}),
            K().orientation_2_object()(K::Point_2(0.1, 0.1), K::Point_2(0.2, 0.2), K::Point_2(0.3, 0.3)));
}

TEST(Concept, Quarter_turn_traits_functors)
{
  typedef CGAL::Quarter_turn_affine_atlas_traits<K> T;
  T tr;
  T::Transition A;
  A.q = 1;
  A.t = {2., -1.};
  T::Transition B;
  B.q = 3;
  B.t = {0.5, 4.};
  const P2 x{0.3, -1.7};
  const P2 y = tr.apply_transition_2_object()(A, tr.apply_transition_2_object()(B, x));
  const P2 z = tr.apply_transition_2_object()(tr.compose_transitions_2_object()(A, B), x);
  EXPECT_NEAR(y[0], z[0], 1e-15);
  EXPECT_NEAR(y[1], z[1], 1e-15);
  const auto I = tr.compose_transitions_2_object()(tr.inverse_transition_2_object()(A), A);
  EXPECT_EQ(I.q, 0);
  EXPECT_NEAR(std::hypot(I.t[0], I.t[1]), 0., 1e-15);
  // R(1,0) = (0,1)
  T::Transition R;
  R.q = 1;
  const P2 r = tr.apply_transition_2_object()(R, {1., 0.});
  EXPECT_EQ(r[0], 0.);
  EXPECT_EQ(r[1], 1.);
  // recover A from pairs: one pair is not enough (rotation undetermined), two are
  std::vector<std::pair<P2, P2>> pairs{{x, tr.apply_transition_2_object()(A, x)}};
  EXPECT_FALSE(tr.compute_transition_2_object()(pairs.begin(), pairs.end(), 1e-12).has_value());
  pairs.push_back({{x[0] + 1e-20, x[1]}, tr.apply_transition_2_object()(A, {x[0] + 1e-20, x[1]})});
  EXPECT_FALSE(tr.compute_transition_2_object()(pairs.begin(), pairs.end(), 1e-12).has_value()); // degenerate
  const P2 w{5., 1.};
  pairs.push_back({w, tr.apply_transition_2_object()(A, w)});
  const auto F = tr.compute_transition_2_object()(pairs.begin(), pairs.end(), 1e-12);
  ASSERT_TRUE(F.has_value());
  EXPECT_EQ(F->q, 1);
  EXPECT_LT(tr.transition_residual_2_object()(*F, pairs.begin(), pairs.end()), 1e-14);
  pairs.push_back({{0., 0.}, {100., 100.}});
  EXPECT_FALSE(tr.compute_transition_2_object()(pairs.begin(), pairs.end(), 1e-12).has_value());
}

// The fast evaluation path of Triangular_bspline_3 is taken for any model that says its transitions
// are translations, not only for the package's own
struct Tagged_stand_in_traits : Stand_in_traits
{
  typedef std::true_type Translations_only;
};
TEST(Concept, Translation_tag_is_detected)
{
  using MS::internal::Is_translation_traits;
  EXPECT_TRUE(Is_translation_traits<CGAL::Affine_atlas_traits<>>::value);
  EXPECT_FALSE(Is_translation_traits<CGAL::Quarter_turn_affine_atlas_traits<>>::value);
  EXPECT_FALSE(Is_translation_traits<Stand_in_traits>::value); // no tag: the general path
  EXPECT_TRUE(Is_translation_traits<Tagged_stand_in_traits>::value);
}

TEST(Concept, Stand_in_traits_suffice)
{
  const int n = 10, m = 8;
  Mesh tm;
  grid_mesh(tm, n, m, true);
  Flat_form<Mesh> w{grid_ids(tm, m), &tm, n, m, true};
  auto ref = MS::make_one_form_atlas(tm, w, {});
  auto alt = MS::make_one_form_atlas<Stand_in_traits>(tm, w, {});
  ASSERT_EQ(ref->number_of_charts(), alt->number_of_charts());
  EXPECT_EQ(ref->transition_pairs().size(), alt->transition_pairs().size());
  for(std::size_t c = 0; c < ref->number_of_charts(); ++c)
    for(auto v : ref->chart_vertices(c))
    {
      const auto p = ref->chart_point(c, v);
      const auto q = alt->chart_point(c, v);
      EXPECT_EQ(p[0], q.x);
      EXPECT_EQ(p[1], q.y);
    }
  for(const auto& ab : ref->transition_pairs())
  {
    const auto t = ref->transition(ab.first, ab.second);
    const auto s = alt->transition(ab.first, ab.second);
    EXPECT_EQ(t.t[0], s.dx);
    EXPECT_EQ(t.t[1], s.dy);
  }
}

// ---------------------------------------------------------------- minimal stand-in 1-form
// Only what the OneForm concept lists: the value on a halfedge. ω = dz of a skew flat torus,
// z(i,j) = i e1 + j e2 on the periodic (n x m) grid of grid_mesh(), so its periods are n e1 (around
// i) and m e2 (around j); every value is a multiple of 1/16, so the development is exact.
struct Stand_in_one_form
{
  static constexpr double e1x = 0.125, e1y = 0, e2x = 0.0625, e2y = 0.25;
  const Mesh* tm;
  int n, m;
  std::complex<double> operator()(halfedge_descriptor h) const
  {
    // grid_mesh(): vertex (i,j) is the vertex of index i*m + j
    const int a = int(source(h, *tm)), b = int(target(h, *tm));
    const int di = wrap_delta(b / m - a / m, n), dj = wrap_delta(b % m - a % m, m);
    return {di * e1x + dj * e2x, di * e1y + dj * e2y};
  }
};

// The atlas of a stand-in form: every chart develops the form (the edge differences are its values)
// and every transition is a translation by the difference of the chart roots' z plus a period
// k (n e1) + l (m e2), with both periods taken by transitions across the seams of the grid.
TEST(Concept, Stand_in_one_form_transitions_are_periods)
{
  const int n = 12, m = 10;
  Mesh tm;
  grid_mesh(tm, n, m, true);
  const Stand_in_one_form w{&tm, n, m};
  MS::One_form_atlas_report rep;
  auto atlas = MS::make_one_form_atlas(tm, w, {}, MS::One_form_atlas_options(), &rep);
  EXPECT_EQ(atlas->number_of_charts(), num_vertices(tm));
  EXPECT_EQ(atlas->number_of_singular_neighbourhoods(), 0u);
  const auto st = check_translation_atlas(*atlas, tm, w);
  EXPECT_EQ(st.max_edge_residual, 0.);
  EXPECT_EQ(st.max_cocycle, 0.);
  auto z = [&](vertex_descriptor v) {
    const int i = int(v) / m, j = int(v) % m;
    return std::array<double, 2>{i * w.e1x + j * w.e2x, i * w.e1y + j * w.e2y};
  };
  std::set<std::array<long, 2>> periods;
  ASSERT_GT(atlas->transition_pairs().size(), 0u);
  for(const auto& ab : atlas->transition_pairs()) {
    const auto t = atlas->transition(ab.first, ab.second);
    const auto za = z(atlas->chart_root(ab.first)), zb = z(atlas->chart_root(ab.second));
    const double dx = t.t[0] - (za[0] - zb[0]), dy = t.t[1] - (za[1] - zb[1]);
    // dx + i dy = k (n e1) + l (m e2), exactly, with integers k and l
    const double l = dy / (m * w.e2y), k = (dx - l * m * w.e2x) / (n * w.e1x);
    EXPECT_EQ(l, std::round(l)) << "charts " << ab.first << ", " << ab.second;
    EXPECT_EQ(k, std::round(k)) << "charts " << ab.first << ", " << ab.second;
    periods.insert({std::lround(k), std::lround(l)});
  }
  EXPECT_TRUE(periods.count({0, 0}));
  EXPECT_TRUE(periods.count({1, 0}) && periods.count({-1, 0})) << "the period n e1 is missing";
  EXPECT_TRUE(periods.count({0, 1}) && periods.count({0, -1})) << "the period m e2 is missing";
  // the form is read on the halfedges only: the same atlas through a property map of the values
  std::map<halfedge_descriptor, std::complex<double>> values;
  for(auto h : halfedges(tm)) values[h] = w(h);
  auto pm_atlas = MS::make_one_form_atlas(tm, boost::make_assoc_property_map(values), {});
  ASSERT_EQ(pm_atlas->number_of_charts(), atlas->number_of_charts());
  for(const auto& ab : atlas->transition_pairs()) {
    const auto t = atlas->transition(ab.first, ab.second), s = pm_atlas->transition(ab.first, ab.second);
    EXPECT_EQ(t.t[0], s.t[0]);
    EXPECT_EQ(t.t[1], s.t[1]);
  }
}

// ================================================================= generated meshes
TEST(Generated, Flat_torus_one_chart_per_vertex_exact_cocycle)
{
  const int n = 12, m = 10;
  Mesh tm;
  grid_mesh(tm, n, m, true);
  Flat_form<Mesh> w{grid_ids(tm, m), &tm, n, m, true};
  MS::One_form_atlas_report rep;
  auto atlas = MS::make_one_form_atlas(tm, w, {}, MS::One_form_atlas_options(), &rep);
  EXPECT_EQ(atlas->number_of_charts(), num_vertices(tm)); // one chart per vertex, all with k = 2
  EXPECT_EQ(rep.charts_with_rings[2], num_vertices(tm));
  EXPECT_EQ(atlas->number_of_singular_neighbourhoods(), 0u); // genus 1: no hole
  EXPECT_EQ(rep.non_disk_overlaps, 0u);
  EXPECT_GT(rep.transitions, 0u);
  const auto st = check_translation_atlas(*atlas, tm, w);
  // exact binary arithmetic: everything is exactly zero
  EXPECT_EQ(st.max_edge_residual, 0.);
  EXPECT_EQ(st.max_transition_spread, 0.);
  EXPECT_EQ(st.max_cocycle, 0.);
  // translations are grid steps: t_ab = φ_b − φ_a is the root offset of the two charts, up to the period
  for(const auto& ab : atlas->transition_pairs())
  {
    const auto t = atlas->transition(ab.first, ab.second);
    EXPECT_EQ(std::fmod(t.t[0], 0.125), 0.);
    EXPECT_EQ(std::fmod(t.t[1], 0.25), 0.);
  }
  // chart coordinates of a surface point, and mapping between charts
  for(auto f : faces(tm))
  {
    const auto& l = atlas->charts_of_face(f);
    ASSERT_GE(l.size(), 3u); // the charts of its three vertices at least
    const std::array<double, 3> b{0.2, 0.3, 0.5};
    const auto x = atlas->chart_point(l[0], f, b);
    for(std::size_t c : l)
    {
      if(!atlas->has_transition(l[0], c)) continue;
      const auto y = atlas->map_point(l[0], c, x);
      const auto z = atlas->chart_point(c, f, b);
      EXPECT_NEAR(y[0], z[0], 1e-15);
      EXPECT_NEAR(y[1], z[1], 1e-15);
    }
  }
  print("flat_torus", rep, st);
}

TEST(Generated, Flat_torus_polyhedron_matches_surface_mesh)
{
  typedef CGAL::Polyhedron_3<K> Poly;
  const int n = 9, m = 7;
  Mesh sm;
  Poly ph;
  grid_mesh(sm, n, m, true);
  grid_mesh(ph, n, m, true);
  Flat_form<Mesh> ws{grid_ids(sm, m), &sm, n, m, true};
  Flat_form<Poly> wp{grid_ids(ph, m), &ph, n, m, true};
  MS::One_form_atlas_report rs, rp;
  auto as = MS::make_one_form_atlas(sm, ws, {}, {}, &rs);
  auto ap = MS::make_one_form_atlas(ph, wp, {}, {}, &rp);
  EXPECT_EQ(as->number_of_charts(), num_vertices(sm));
  EXPECT_EQ(ap->number_of_charts(), num_vertices(ph));
  EXPECT_EQ(rs.transitions, rp.transitions);
  const auto st = check_translation_atlas(*ap, ph, wp);
  print("flat_torus_polyhedron", rp, st);
}

TEST(Generated, Torus_of_revolution_conformal_form)
{
  const int n = 24, m = 12;
  Mesh tm;
  grid_mesh(tm, n, m, true, 2., 1.);
  Revolution_form w(tm, n, m, 2., 1.);
  MS::One_form_atlas_report rep;
  auto atlas = MS::make_one_form_atlas(tm, w, {}, {}, &rep);
  EXPECT_EQ(atlas->number_of_charts(), num_vertices(tm));
  EXPECT_EQ(atlas->number_of_singular_neighbourhoods(), 0u);
  const auto st = check_translation_atlas(*atlas, tm, w);
  EXPECT_GT(st.triples_checked, 0u);
  print("torus_of_revolution", rep, st);
}

TEST(Generated, Synthetic_zero_clusters_holes_and_merging)
{
  const int n = 16, m = 16;
  Mesh tm;
  grid_mesh(tm, n, m, true);
  Flat_form<Mesh> w{grid_ids(tm, m), &tm, n, m, true};
  std::vector<vertex_descriptor> vs(vertices(tm).begin(), vertices(tm).end());
  auto vtx = [&](int i, int j) { return vs[std::size_t(i * m + j)]; };
  // two separated clusters: two holes, disks, disjoint, covered outside
  {
    std::vector<MS::Singular_cluster<Mesh>> z(2);
    z[0].vertices = {vtx(2, 2)};
    z[1].vertices = {vtx(10, 9)};
    z[1].faces = {face(halfedge(vtx(10, 9), tm), tm)};
    MS::One_form_atlas_report rep;
    auto atlas = MS::make_one_form_atlas(tm, w, z, {}, &rep);
    ASSERT_EQ(atlas->number_of_singular_neighbourhoods(), 2u);
    EXPECT_EQ(rep.holes_merged, 0u);
    EXPECT_EQ(atlas->singular_neighbourhood(0).faces.size(), 6u); // the 1-ring of the zero
    EXPECT_FALSE(atlas->singular_neighbourhood(0).half_disk);
    EXPECT_EQ(rep.charts_with_rings[2], rep.charts); // a 1-ring hole never lies inside a 2-ring chart
    EXPECT_GT(rep.non_disk_overlaps, 0u);            // pairs wrapping around a hole get no transition
    const auto st = check_translation_atlas(*atlas, tm, w);
    print("synthetic_two_holes", rep, st);
    // 3-ring charts around a 1-ring hole are annuli: they shrink to k = 2
    MS::One_form_atlas_options o;
    o.chart_rings = 3;
    MS::One_form_atlas_report rep3;
    auto atlas3 = MS::make_one_form_atlas(tm, w, z, o, &rep3);
    EXPECT_GT(rep3.charts_with_rings[2], 0u);
    EXPECT_GT(rep3.charts_with_rings[3], 0u);
    EXPECT_GT(rep3.rejections[std::size_t(MS::Chart_defect::NOT_A_DISK)], 0u);
    const auto st3 = check_translation_atlas(*atlas3, tm, w, 1500);
    print("synthetic_two_holes_k3", rep3, st3);
  }
  // two clusters one edge apart: merged into one neighbourhood (reported)
  {
    std::vector<MS::Singular_cluster<Mesh>> z(2);
    z[0].vertices = {vtx(5, 5)};
    z[1].vertices = {vtx(6, 7)};
    MS::One_form_atlas_report rep;
    auto atlas = MS::make_one_form_atlas(tm, w, z, {}, &rep);
    EXPECT_EQ(atlas->number_of_singular_neighbourhoods(), 1u);
    EXPECT_EQ(rep.holes_merged, 1u);
    ASSERT_FALSE(rep.hole_events.empty());
    const auto st = check_translation_atlas(*atlas, tm, w);
    print("synthetic_merged", rep, st);
  }
  // a cluster whose 1-ring neighbourhood is not a disk (four vertices around a middle vertex make an
  // annulus around it): made a disk by filling the enclosed pocket (or, failing that, by growing)
  {
    std::vector<MS::Singular_cluster<Mesh>> z(1);
    z[0].vertices = {vtx(8, 8), vtx(8, 10), vtx(10, 10), vtx(10, 8)};
    MS::One_form_atlas_report rep;
    auto atlas = MS::make_one_form_atlas(tm, w, z, {}, &rep);
    EXPECT_EQ(atlas->number_of_singular_neighbourhoods(), 1u);
    EXPECT_GE(rep.holes_grown + rep.holes_filled, 1u);
    // the vertex enclosed by the four is inside the hole
    const auto& hole = atlas->singular_neighbourhood(0);
    bool middle_inside = false;
    for(auto f : hole.faces)
      for(auto v : CGAL::vertices_around_face(halfedge(f, tm), tm)) middle_inside = middle_inside || v == vtx(9, 9);
    EXPECT_TRUE(middle_inside);
    check_translation_atlas(*atlas, tm, w, 200);
  }
}

TEST(Generated, Open_grid_boundary_zero_half_disk)
{
  const int n = 10, m = 8;
  Mesh tm;
  grid_mesh(tm, n, m, false);
  Flat_form<Mesh> w{grid_ids(tm, m + 1), &tm, n, m, false};
  std::vector<vertex_descriptor> vs(vertices(tm).begin(), vertices(tm).end());
  std::vector<MS::Singular_cluster<Mesh>> z(1);
  z[0].vertices = {vs[std::size_t(5 * (m + 1) + 0)]}; // (5,0) on the boundary
  MS::One_form_atlas_report rep;
  auto atlas = MS::make_one_form_atlas(tm, w, z, {}, &rep);
  ASSERT_EQ(atlas->number_of_singular_neighbourhoods(), 1u);
  const auto& H = atlas->singular_neighbourhood(0);
  EXPECT_TRUE(H.half_disk);
  EXPECT_EQ(std::count(H.on_surface_boundary.begin(), H.on_surface_boundary.end(), true), 2);
  const auto st = check_translation_atlas(*atlas, tm, w);
  EXPECT_EQ(st.max_edge_residual, 0.);
  print("open_grid_half_disk", rep, st);
}

TEST(Generated, Quarter_turn_atlas)
{
  // The flat torus charts, each turned by R^{q_c} and shifted: every transition must come out as
  // x ↦ R^{q_b − q_a} x + t, consistent over the overlap, with the cocycle condition.
  typedef CGAL::Quarter_turn_affine_atlas_traits<K> QT;
  const int n = 10, m = 10;
  Mesh tm;
  grid_mesh(tm, n, m, true);
  Flat_form<Mesh> w{grid_ids(tm, m), &tm, n, m, true};
  auto base = MS::make_one_form_atlas(tm, w, {});
  CGAL::Affine_atlas<Mesh, QT> qa(tm);
  QT tr;
  auto q_of = [](std::size_t c) { return int((c * 7) % 4); };
  for(std::size_t c = 0; c < base->number_of_charts(); ++c)
  {
    QT::Transition T;
    T.q = q_of(c);
    T.t = {0.5 * double(c % 3), -0.25 * double(c % 5)};
    auto coords = [&](vertex_descriptor v) { return tr.apply_transition_2_object()(T, base->chart_point(c, v)); };
    EXPECT_EQ(qa.chart_defect(base->chart_root(c), base->chart_faces(c), coords), MS::Chart_defect::NONE);
    EXPECT_EQ(qa.add_chart(base->chart_root(c), base->chart_faces(c), coords), c);
  }
  qa.compute_transitions(1e-12);
  qa.check_coverage();
  ASSERT_EQ(qa.transition_pairs().size(), base->transition_pairs().size());
  double spread = 0, cocycle = 0;
  for(const auto& ab : qa.transition_pairs())
  {
    const auto T = qa.transition(ab.first, ab.second);
    EXPECT_EQ(T.q, ((q_of(ab.second) - q_of(ab.first)) % 4 + 4) % 4);
    for(auto v : qa.chart_vertices(ab.first))
    {
      if(!qa.chart_contains(ab.second, v)) continue;
      const auto p = qa.map_point(ab.first, ab.second, qa.chart_point(ab.first, v));
      const auto q = qa.chart_point(ab.second, v);
      spread = std::max(spread, std::hypot(p[0] - q[0], p[1] - q[1]));
    }
  }
  for(auto f : faces(tm))
  {
    const auto& l = qa.charts_of_face(f);
    for(std::size_t i = 0; i + 2 < l.size() && i < 3; ++i)
    {
      const std::size_t a = l[i], b = l[i + 1], c = l[i + 2];
      if(!qa.has_transition(a, b) || !qa.has_transition(b, c) || !qa.has_transition(a, c)) continue;
      const auto C = tr.compose_transitions_2_object()(qa.transition(b, c), qa.transition(a, b));
      const auto D = qa.transition(a, c);
      EXPECT_EQ(C.q, D.q);
      cocycle = std::max(cocycle, std::hypot(C.t[0] - D.t[0], C.t[1] - D.t[1]));
    }
  }
  EXPECT_LT(spread, 1e-12);
  EXPECT_LT(cocycle, 1e-12);
  std::printf("ATLASSTAT quarter_turn charts=%zu transitions=%zu spread=%.3g cocycle=%.3g\n", qa.number_of_charts(),
              qa.transition_pairs().size(), spread, cocycle);
  // a chart whose coordinates are mirrored (orientation reversed) is rejected exactly
  auto mirrored = [&](vertex_descriptor v) { const auto p = base->chart_point(0, v); return P2{p[0], -p[1]}; };
  EXPECT_EQ(qa.chart_defect(base->chart_root(0), base->chart_faces(0), mirrored), MS::Chart_defect::FLIPPED_FACE);
  EXPECT_THROW(qa.add_chart(base->chart_root(0), base->chart_faces(0), mirrored), MS::Invalid_input);
  // a face set that is not a disk (an annulus: all faces around two rings minus the star)
  const std::vector<face_descriptor> ring = base->chart_faces(0);
  std::vector<face_descriptor> annulus;
  const auto root = base->chart_root(0);
  for(auto f : ring)
  {
    bool touches = false;
    for(auto h : CGAL::halfedges_around_face(halfedge(f, tm), tm)) touches = touches || target(h, tm) == root;
    if(!touches) annulus.push_back(f);
  }
  auto any = [&](vertex_descriptor v) { return base->chart_point(0, v); };
  EXPECT_NE(qa.chart_defect(base->chart_root(0), annulus, any), MS::Chart_defect::NONE);
  EXPECT_FALSE(independent_is_disk(tm, annulus));
}

TEST(Generated, Simple_cartesian_kernel_and_direct_construction)
{
  typedef CGAL::Simple_cartesian<double> SC;
  typedef CGAL::Surface_mesh<SC::Point_3> SMesh;
  const int n = 8, m = 8;
  SMesh tm;
  grid_mesh(tm, n, m, true);
  Flat_form<SMesh> w{grid_ids(tm, m), &tm, n, m, true};
  auto atlas = MS::make_one_form_atlas<CGAL::Affine_atlas_traits<SC>>(tm, w, {});
  EXPECT_EQ(atlas->number_of_charts(), num_vertices(tm));
  // direct construction: a recorded neighbourhood excludes its faces from every chart
  CGAL::Affine_atlas<SMesh, CGAL::Affine_atlas_traits<SC>> direct(tm);
  const auto f0 = atlas->chart_faces(0).front();
  std::vector<SMesh::Face_index> hole{f0};
  direct.add_singular_neighbourhood(hole);
  EXPECT_THROW(direct.add_singular_neighbourhood(hole), MS::Invalid_input); // overlap
  auto coords = [&](SMesh::Vertex_index v) { return atlas->chart_point(0, v); };
  EXPECT_EQ(direct.chart_defect(atlas->chart_root(0), atlas->chart_faces(0), coords), MS::Chart_defect::SINGULAR_FACE);
  EXPECT_TRUE(direct.is_singular(f0));
  EXPECT_EQ(direct.singular_neighbourhood(0).boundary_halfedges.size(), 3u);
  // without the charts the faces are not covered: the failure names a face
  EXPECT_THROW(direct.check_coverage(), MS::Numerical_failure);
}

// ================================================================= errors
TEST(Generated, Errors_are_typed_and_name_the_element)
{
  const int n = 10, m = 10;
  Mesh tm;
  grid_mesh(tm, n, m, true);
  Flat_form<Mesh> w{grid_ids(tm, m), &tm, n, m, true};
  // not closed on one face
  {
    const halfedge_descriptor bad = *halfedges(tm).begin();
    auto nc = [&](halfedge_descriptor h) {
      std::complex<double> z = w(h);
      if(h == bad) z += 0.01;
      if(h == opposite(bad, tm)) z -= 0.01;
      return z;
    };
    EXPECT_THROW(MS::make_one_form_atlas(tm, nc, {}), MS::Invalid_input);
    try { MS::make_one_form_atlas(tm, nc, {}); }
    catch(const MS::Invalid_input& e) { EXPECT_NE(std::string(e.what()).find("face"), std::string::npos); }
  }
  // not antisymmetric
  {
    auto na = [&](halfedge_descriptor h) { return std::complex<double>(1., 0.) + 0. * w(h); };
    EXPECT_THROW(MS::make_one_form_atlas(tm, na, {}), MS::Invalid_input);
  }
  // a flipped face that no cluster contains: the developing map folds, no chart can cover it
  {
    std::vector<vertex_descriptor> vs(vertices(tm).begin(), vertices(tm).end());
    const vertex_descriptor pv = vs[44];
    auto fold = [&](halfedge_descriptor h) {
      std::complex<double> z = w(h);
      if(target(h, tm) == pv) z += std::complex<double>(0.4, 0.);
      if(source(h, tm) == pv) z -= std::complex<double>(0.4, 0.);
      return z; // d(z + 0.4·δ_pv): still closed, but the ring of pv flips
    };
    EXPECT_THROW(MS::make_one_form_atlas(tm, fold, {}), MS::Numerical_failure);
    try { MS::make_one_form_atlas(tm, fold, {}); }
    catch(const MS::Numerical_failure& e) { EXPECT_NE(std::string(e.what()).find("face"), std::string::npos); }
    // declared as a zero cluster, the fold is cut out and the rest is covered
    std::vector<MS::Singular_cluster<Mesh>> z(1);
    z[0].vertices = {pv};
    auto atlas = MS::make_one_form_atlas(tm, fold, z);
    EXPECT_EQ(atlas->number_of_singular_neighbourhoods(), 1u);
  }
  MS::One_form_atlas_options o;
  o.hole_rings = 4;
  EXPECT_THROW(MS::make_one_form_atlas(tm, w, {}, o), MS::Invalid_input);
}

// ================================================================= real meshes
void load(const std::string& path, Mesh& tm)
{
  MS::Mesh_reading_options o;
  o.validation.check_self_intersections = false;
  MS::read_triangle_mesh(path, tm, o);
}

class RealMeshAtlas : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(RealMeshAtlas, Holomorphic_form_atlas)
{
  MS_REQUIRE_DATA_FILE(path, GetParam().first);
  Mesh tm;
  load(path, tm);
  CGAL::Holomorphic_one_form<Mesh> hf(tm);
  ASSERT_EQ(hf.genus(), GetParam().second);
  const auto form = hf.form();
  MS::One_form_atlas_report rep;
  auto atlas = MS::make_one_form_atlas(tm, form, MS::zero_clusters_of(hf.zeros()), {}, &rep);
  if(hf.genus() == 1) EXPECT_EQ(atlas->number_of_singular_neighbourhoods(), 0u);
  else EXPECT_GE(atlas->number_of_singular_neighbourhoods(), 1u);
  EXPECT_LE(long(atlas->number_of_singular_neighbourhoods()), 2 * hf.genus() - 2 + (hf.genus() == 1 ? 0 : 0));
  const auto st = check_translation_atlas(*atlas, tm, form, 3000);
  print(GetParam().first, rep, st);
}

INSTANTIATE_TEST_SUITE_P(RealMesh, RealMeshAtlas,
                         ::testing::Values(std::make_pair("closed_g1/cgal_knot1.off", 1),
                                           std::make_pair("closed_g1/gc_bob_small.off", 1),
                                           std::make_pair("closed_g2/cgal_eight.off", 2),
                                           std::make_pair("closed_g2/cgal_double-torus.off", 2),
                                           std::make_pair("closed_g3plus/igl_3holes.off", 3)),
                         [](const auto& info) {
                           std::string s = info.param.first;
                           for(char& ch : s) if(!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

// surfaces with boundary through the double cover: zeros on the boundary give half-disks
class RealMeshOpenAtlas : public ::testing::TestWithParam<const char*> {};

TEST_P(RealMeshOpenAtlas, Double_cover_form_atlas)
{
  MS_REQUIRE_DATA_FILE(path, GetParam());
  Mesh tm;
  load(path, tm);
  CGAL::Double_cover_one_form<Mesh> dc(tm);
  const auto form = dc.form();
  // the clusters are in the package numbering: positions in vertices(tm) / faces(tm)
  std::vector<vertex_descriptor> vs(vertices(tm).begin(), vertices(tm).end());
  std::vector<face_descriptor> fs(faces(tm).begin(), faces(tm).end());
  std::vector<MS::Singular_cluster<Mesh>> z;
  bool on_boundary = false;
  for(const auto& c : dc.zeros())
  {
    MS::Singular_cluster<Mesh> s;
    for(int v : c.vertices) s.vertices.push_back(vs[std::size_t(v)]);
    for(int f : c.faces) s.faces.push_back(fs[std::size_t(f)]);
    on_boundary = on_boundary || c.on_boundary;
    z.push_back(s);
  }
  MS::One_form_atlas_report rep;
  auto atlas = MS::make_one_form_atlas(tm, form, z, {}, &rep);
  EXPECT_GE(atlas->number_of_singular_neighbourhoods(), 1u);
  bool half = false;
  for(std::size_t i = 0; i < atlas->number_of_singular_neighbourhoods(); ++i)
    half = half || atlas->singular_neighbourhood(i).half_disk;
  if(on_boundary) { EXPECT_TRUE(half); }
  const auto st = check_translation_atlas(*atlas, tm, form, 2000);
  std::printf("ATLASSTAT %s zeros_on_boundary=%d half_disk=%d\n", GetParam(), int(on_boundary), int(half));
  print(GetParam(), rep, st);
}

INSTANTIATE_TEST_SUITE_P(RealMesh, RealMeshOpenAtlas,
                         ::testing::Values("open/pmp_hole_capsule.off", "open/cgal_head.off"),
                         [](const auto& info) {
                           std::string s = info.param;
                           for(char& ch : s) if(!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

// an annulus (two-pole route without poles): zero-free, no singular neighbourhood
TEST(RealMeshAnnulus, Two_pole_annulus_atlas)
{
  MS_REQUIRE_DATA_FILE(path, "open/cgal_blade.off");
  Mesh tm;
  load(path, tm);
  CGAL::Two_pole_one_form<Mesh> tp(tm);
  const auto form = tp.form();
  MS::One_form_atlas_report rep;
  auto atlas = MS::make_one_form_atlas(tm, form, {}, {}, &rep);
  EXPECT_EQ(atlas->number_of_singular_neighbourhoods(), 0u);
  const auto st = check_translation_atlas(*atlas, tm, form, 2000);
  print("open/cgal_blade.off (annulus)", rep, st);
}

// genus 0 through the two-pole route: the removed pole disks are the singular neighbourhoods
TEST(RealMeshGenus0, Two_pole_atlas)
{
  MS_REQUIRE_DATA_FILE(path, "closed_g0/cgal_cactus.off");
  Mesh tm;
  load(path, tm);
  CGAL::Two_pole_one_form<Mesh> tp(tm);
  const auto form = tp.form();
  // one cluster per removed disk (edge-connected components of the removed faces)
  const auto removed = tp.removed_faces();
  std::set<face_descriptor> rs(removed.begin(), removed.end()), seen;
  std::vector<MS::Singular_cluster<Mesh>> z;
  for(auto f0 : removed)
  {
    if(seen.count(f0)) continue;
    MS::Singular_cluster<Mesh> c;
    std::vector<face_descriptor> q{f0};
    seen.insert(f0);
    for(std::size_t i = 0; i < q.size(); ++i)
      for(auto h : CGAL::halfedges_around_face(halfedge(q[i], tm), tm))
      {
        auto g = face(opposite(h, tm), tm);
        if(g != Mesh::null_face() && rs.count(g) && seen.insert(g).second) q.push_back(g);
      }
    c.faces = q;
    z.push_back(c);
  }
  ASSERT_EQ(z.size(), 2u);
  MS::One_form_atlas_report rep;
  auto atlas = MS::make_one_form_atlas(tm, form, z, {}, &rep);
  EXPECT_EQ(atlas->number_of_singular_neighbourhoods(), 2u);
  const auto st = check_translation_atlas(*atlas, tm, form, 2000);
  print("closed_g0/cgal_cactus.off (two poles)", rep, st);
}

} // namespace
