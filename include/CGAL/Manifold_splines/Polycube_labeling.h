// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_POLYCUBE_LABELING_H
#define CGAL_MANIFOLD_SPLINES_POLYCUBE_LABELING_H

/// \file Polycube_labeling.h
/// Per-face axis labels of a closed triangle mesh, the first step of the automatic polycube map
/// (see the user manual, "Polycube maps"). A label is one of the six directions
/// `0..5 = +X, −X, +Y, −Y, +Z, −Z`; a *chart* is a connected set of faces with one label (a face of
/// the polycube to be), a *boundary* the edges between two charts, a *corner* a vertex where three
/// or more charts meet. Labels start from the face normals and are refined by α-expansion
/// (Boykov–Veksler–Zabih) on a fidelity + compactness energy, each move a minimum cut computed with
/// Boost.Graph's Boykov–Kolmogorov max-flow; then the labeling rules a polycube imposes are checked
/// and simple violations repaired.

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Polycube_label_graph.h>
#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>

// GCC 12 takes an edge iterator of Boost's max-flow setup for maybe uninitialized (a false positive)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/property_map/property_map.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <limits>
#include <numeric>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesPolycube
/// Options of the automatic labeling.
struct Polycube_labeling_options
{
  /// weight of the agreement between a face's normal and its label
  double fidelity = 1.0;
  /// weight of short chart boundaries: larger values give fewer charts and corners and a polycube
  /// further from the surface (more distortion)
  double compactness = 1.0;
  /// at most this many α-expansion sweeps over the six labels (a sweep that changes nothing ends it)
  int max_sweeps = 6;
  /// at most this many rounds of repairs of rule violations
  int max_repair_rounds = 30;
  /// when the repairs leave violations, the compactness weight of the edges near them (within
  /// `escalation_rings` rings of faces) is multiplied by `escalation_factor` and the α-expansion and
  /// repairs are run again, at most this many times (0: no escalation). Features too small or too
  /// thin for the mesh's resolution to carry a valid set of charts (tips of thin limbs, ears, the
  /// rims of thin sheets) thus end up merged into their neighbours' charts, while the rest of the
  /// labeling keeps the global compactness.
  int max_escalations = 3;
  double escalation_factor = 4.0; ///< factor of the compactness weight near violations, per escalation
  int escalation_rings = 3;       ///< rings of faces around a violation whose edges are escalated
};

/// \ingroup PkgManifoldSplinesPolycube
/// The violations of the labeling rules found by `check_polycube_labeling()`: each one keeps the
/// deformation from producing a valid polycube.
struct Polycube_labeling_violations
{
  /// edges between opposite labels (+X next to −X)
  std::vector<int> opposite_edges;
  /// charts with fewer than four neighbouring charts
  std::vector<int> charts_with_few_neighbours;
  /// charts that hold a handle (of genus above 0): a face of P is a planar polygon, possibly with holes
  std::vector<int> charts_with_handles;
  /// corners whose charts do not use all three axes
  std::vector<int> corners_missing_an_axis;
  /// boundaries (index into the label graph's boundaries) that double back along their axis
  std::vector<int> turning_boundaries;
  /// corners where two boundaries of one chart leave in the same direction (a sector of angle 0)
  std::vector<int> corners_with_a_flat_sector;
  /// faces with two edges on one boundary (their common vertex not a corner), whose three corners would
  /// lie on one straight segment of the polycube, and single faces spanning a corner sector of angle π
  /// or 3π/2
  std::vector<int> ear_faces;
  /// Σ(4 − k) over the corners minus 4χ: the corner angles the boundaries' directions give must add up
  /// as on any closed surface (Gauss–Bonnet); 0 for a valid labeling
  int gauss_bonnet_defect = 0;

  /// no violation: the labeling satisfies every rule
  bool empty() const
  {
    return opposite_edges.empty() && charts_with_few_neighbours.empty() && charts_with_handles.empty() &&
           corners_missing_an_axis.empty() &&
           turning_boundaries.empty() && corners_with_a_flat_sector.empty() && ear_faces.empty() &&
           gauss_bonnet_defect == 0;
  }
  /// one line naming the counts, for messages
  std::string summary() const
  {
    return std::to_string(opposite_edges.size()) + " edges between opposite labels, " +
           std::to_string(charts_with_few_neighbours.size()) + " charts with fewer than 4 neighbours, " +
           std::to_string(charts_with_handles.size()) + " charts with a handle, " +
           std::to_string(corners_missing_an_axis.size()) + " corners missing an axis, " +
           std::to_string(turning_boundaries.size()) + " turning boundaries, " +
           std::to_string(corners_with_a_flat_sector.size()) + " corners with a flat sector, " +
           std::to_string(ear_faces.size()) + " faces with two edges on one boundary or spanning a wide corner, Gauss-Bonnet defect " +
           std::to_string(gauss_bonnet_defect);
  }
};

namespace internal {

/// Unit normal and area of every face (normalized coordinates).
inline void face_normals_and_areas(const Indexed_mesh& m, std::vector<std::array<double, 3>>& n,
                                   std::vector<double>& area)
{
  n.resize(m.nf);
  area.resize(m.nf);
  for(int f = 0; f < m.nf; ++f) {
    const auto& a = m.point[m.face_vertex(f, 0)];
    const auto& b = m.point[m.face_vertex(f, 1)];
    const auto& c = m.point[m.face_vertex(f, 2)];
    const std::array<double, 3> u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    std::array<double, 3> x{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double l = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    area[f] = 0.5 * l;
    for(double& t : x) t = (l > 0) ? t / l : 0.;
    n[f] = x;
  }
}

/// The label whose direction is closest to `n`.
inline int closest_label(const std::array<double, 3>& n)
{
  int best = 0;
  for(int l = 1; l < 6; ++l)
    if(polycube_label_sign(l) * n[polycube_label_axis(l)] >
       polycube_label_sign(best) * n[polycube_label_axis(best)])
      best = l;
  return best;
}

/// The energy minimized by the labeling: `Σ_f D_f(l_f) + Σ_e w_e V(l_f, l_g)`, with
/// `D_f(l) = fidelity · A_f/Ā · (1 − exp(−½((n_f·e_l − 1)/0.2)²))` and
/// `w_e = compactness · |e|/|ē| · exp(−½((n_f·n_g − 1)/0.25)²)` (both scale free), `V` = 0 for equal
/// labels, 1 for perpendicular ones and 2 for opposite ones (a metric, as α-expansion requires).
struct Labeling_energy
{
  std::vector<std::array<double, 6>> data;    // per face
  std::vector<double> edge_weight;            // per edge (0 on the border)
  const Indexed_mesh* mesh = nullptr;

  static double label_distance(int a, int b) { return a == b ? 0. : ((a ^ 1) == b ? 2. : 1.); }

  Labeling_energy(const Indexed_mesh& m, const Polycube_labeling_options& o) : mesh(&m)
  {
    std::vector<std::array<double, 3>> n;
    std::vector<double> area;
    face_normals_and_areas(m, n, area);
    const double mean_area = std::accumulate(area.begin(), area.end(), 0.) / (std::max)(1, m.nf);
    data.resize(m.nf);
    for(int f = 0; f < m.nf; ++f)
      for(int l = 0; l < 6; ++l) {
        const double d = (polycube_label_sign(l) * n[f][polycube_label_axis(l)] - 1.) / 0.2;
        data[f][l] = o.fidelity * (area[f] / mean_area) * (1. - std::exp(-0.5 * d * d));
      }
    double mean_length = 0;
    for(int e = 0; e < m.ne; ++e) mean_length += m.edge_length(e);
    mean_length /= (std::max)(1, m.ne);
    edge_weight.assign(m.ne, 0.);
    for(int e = 0; e < m.ne; ++e) {
      const int f = m.face(2 * e), g = m.face(2 * e + 1);
      if(f < 0 || g < 0) continue;
      const double d = (n[f][0] * n[g][0] + n[f][1] * n[g][1] + n[f][2] * n[g][2] - 1.) / 0.25;
      edge_weight[e] = o.compactness * (m.edge_length(e) / mean_length) * std::exp(-0.5 * d * d);
    }
  }

  double operator()(const std::vector<int>& labels) const
  {
    double E = 0;
    for(int f = 0; f < mesh->nf; ++f) E += data[f][labels[f]];
    for(int e = 0; e < mesh->ne; ++e) {
      const int f = mesh->face(2 * e), g = mesh->face(2 * e + 1);
      if(f >= 0 && g >= 0) E += edge_weight[e] * label_distance(labels[f], labels[g]);
    }
    return E;
  }
};

// The s–t graph of one expansion move, built as a list of arc pairs and handed to Boost's
// Boykov–Kolmogorov max-flow as a compressed sparse row graph: each vertex's arcs in the order they
// were added (the order the max-flow visits). The arrays are kept from one move to the next, so that
// the sweeps do not pay for fresh memory at every move.
class Expansion_cut_graph
{
public:
  /// no arcs, `vertices` vertices
  void clear(int vertices)
  {
    n_ = vertices;
    from_.clear(); to_.clear(); pair_.clear(); cap_.clear();
  }

  /// arcs a -> b of capacity c_ab and b -> a of capacity c_ba, each the other's reverse
  void add(int a, int b, double c_ab, double c_ba)
  {
    const int i = int(from_.size());
    from_.push_back(a); to_.push_back(b); cap_.push_back(c_ab); pair_.push_back(i + 1);
    from_.push_back(b); to_.push_back(a); cap_.push_back(c_ba); pair_.push_back(i);
  }

  /// the minimum cut between s and t: true for the vertices on the source side
  const std::vector<char>& source_side(int s, int t)
  {
    using Graph = boost::compressed_sparse_row_graph<boost::directedS>;
    using Edge = boost::graph_traits<Graph>::edge_descriptor;
    const std::size_t m = from_.size(), n = static_cast<std::size_t>(n_);
    // stable counting sort of the arcs by source: position of arc i in the graph
    start_.assign(n + 1, 0);
    position_.resize(m);
    sorted_.resize(m);
    for(int a : from_) ++start_[std::size_t(a) + 1];
    for(std::size_t v = 0; v < n; ++v) start_[v + 1] += start_[v];
    for(std::size_t i = 0; i < m; ++i) {
      position_[i] = start_[std::size_t(from_[i])]++;
      sorted_[position_[i]] = {from_[i], to_[i]};
    }
    const Graph g(boost::edges_are_sorted, sorted_.begin(), sorted_.end(), n);
    capacity_.resize(m);
    residual_.resize(m);
    std::vector<Edge> reverse(m);
    for(std::size_t i = 0; i < m; ++i) {
      capacity_[position_[i]] = cap_[i];
      const std::size_t j = std::size_t(pair_[i]);
      reverse[position_[i]] = Edge(std::size_t(from_[j]), position_[j]);
    }
    std::vector<Edge> predecessor(n);
    color_.assign(n, boost::white_color);
    distance_.assign(n, 0);
    const auto edge_id = boost::get(boost::edge_index, g);
    const auto vertex_id = boost::get(boost::vertex_index, g);
    boost::boykov_kolmogorov_max_flow(g, boost::make_iterator_property_map(capacity_.begin(), edge_id),
                                      boost::make_iterator_property_map(residual_.begin(), edge_id),
                                      boost::make_iterator_property_map(reverse.begin(), edge_id),
                                      boost::make_iterator_property_map(predecessor.begin(), vertex_id),
                                      boost::make_iterator_property_map(color_.begin(), vertex_id),
                                      boost::make_iterator_property_map(distance_.begin(), vertex_id),
                                      vertex_id, std::size_t(s), std::size_t(t));
    side_.resize(n);
    for(std::size_t v = 0; v < n; ++v) side_[v] = color_[v] == boost::black_color;
    return side_;
  }

private:
  int n_ = 0;
  std::vector<int> from_, to_, pair_;
  std::vector<double> cap_, capacity_, residual_;
  std::vector<std::size_t> start_, position_;
  std::vector<std::pair<int, int>> sorted_;
  std::vector<boost::default_color_type> color_;
  std::vector<long> distance_;
  std::vector<char> side_;
};

/// what `expansion_move()` allocates, kept between the moves of a sweep
struct Expansion_workspace
{
  Expansion_cut_graph graph;
  std::vector<int> node;
  std::vector<double> keep_cost, take_cost;
};

/// One α-expansion move: every face may keep its label or take `alpha`, whichever lowers the energy
/// most, found as a minimum s–t cut (Kolmogorov–Zabih construction; source side = keep).
inline std::vector<int> expansion_move(const Labeling_energy& E, const std::vector<int>& labels, int alpha,
                                       Expansion_workspace& w)
{
  const Indexed_mesh& m = *E.mesh;
  std::vector<int>& node = w.node;
  node.assign(m.nf, -1);
  int nn = 0;
  for(int f = 0; f < m.nf; ++f)
    if(labels[f] != alpha) node[f] = nn++;
  if(nn == 0) return labels;
  Expansion_cut_graph& g = w.graph;
  g.clear(nn + 2);
  const int s = nn, t = nn + 1;
  std::vector<double>&keep_cost = w.keep_cost, &take_cost = w.take_cost;  // cut when kept / when taking alpha
  keep_cost.assign(nn, 0.);
  take_cost.assign(nn, 0.);
  for(int f = 0; f < m.nf; ++f)
    if(node[f] >= 0) {
      keep_cost[node[f]] += E.data[f][labels[f]];
      take_cost[node[f]] += E.data[f][alpha];
    }
  for(int e = 0; e < m.ne; ++e) {
    const int f = m.face(2 * e), h = m.face(2 * e + 1);
    if(f < 0 || h < 0 || E.edge_weight[e] == 0) continue;
    const double we = E.edge_weight[e];
    const int p = node[f], q = node[h];
    if(p < 0 && q < 0) continue;
    if(p < 0 || q < 0) {  // the other face is alpha already: pays only if this one keeps its label
      const int r = (p < 0) ? q : p, fr = (p < 0) ? h : f;
      keep_cost[r] += we * Labeling_energy::label_distance(labels[fr], alpha);
      continue;
    }
    const double A = we * Labeling_energy::label_distance(labels[f], labels[h]);
    const double B = we * Labeling_energy::label_distance(labels[f], alpha);
    const double C = we * Labeling_energy::label_distance(alpha, labels[h]);
    // V(x_p, x_q) = A + (C − A) x_p − C x_q + (B + C − A)(1 − x_p) x_q, x = 1 taking alpha
    if(C - A > 0) take_cost[p] += C - A; else keep_cost[p] += A - C;
    keep_cost[q] += C;  // −C x_q = −C + C (1 − x_q)
    g.add(p, q, B + C - A, 0.);
  }
  for(int i = 0; i < nn; ++i) {
    const double lo = (std::min)(keep_cost[i], take_cost[i]);
    if(take_cost[i] - lo > 0) g.add(s, i, take_cost[i] - lo, 0.);
    if(keep_cost[i] - lo > 0) g.add(i, t, keep_cost[i] - lo, 0.);
  }
  const std::vector<char>& keep = g.source_side(s, t);
  std::vector<int> out = labels;
  for(int f = 0; f < m.nf; ++f)
    if(node[f] >= 0 && !keep[std::size_t(node[f])]) out[f] = alpha;  // sink side
  return out;
}

/// `expansion_move()` with its own workspace
inline std::vector<int> expansion_move(const Labeling_energy& E, const std::vector<int>& labels, int alpha)
{
  Expansion_workspace w;
  return expansion_move(E, labels, alpha, w);
}

/// α-expansion sweeps from `labels`; a move is kept only when it lowers the energy, so the energy
/// never increases. Returns the energy after each sweep (the first entry: before any sweep).
inline std::vector<double> alpha_expansion(const Labeling_energy& E, std::vector<int>& labels, int max_sweeps)
{
  double current = E(labels);
  std::vector<double> history{current};
  Expansion_workspace workspace;
  for(int sweep = 0; sweep < max_sweeps; ++sweep) {
    bool changed = false;
    for(int alpha = 0; alpha < 6; ++alpha) {
      std::vector<int> next = expansion_move(E, labels, alpha, workspace);
      const double e = E(next);
      if(e < current - 1e-12 * std::abs(current)) {
        labels.swap(next);
        current = e;
        changed = true;
      }
    }
    history.push_back(current);
    if(!changed) break;
  }
  return history;
}

} // namespace internal


namespace internal {

/// The direction (±1 along the boundary's axis) in which the boundary leaving corner `v` through the
/// outgoing halfedge `g` runs, from the input positions of its two corners; 0 if undetermined.
inline int boundary_direction_from(const Polycube_label_graph& G, int v, int g, int& axis)
{
  const Indexed_mesh& m = G.mesh();
  const auto& B = G.boundaries()[G.boundary_of_halfedge(g)];
  const int a = polycube_label_axis(G.chart_label(B.left_chart)), b = polycube_label_axis(G.chart_label(B.right_chart));
  axis = 3 - a - b;
  if(a == b || B.closed) return 0;
  const int p = m.source(B.halfedges.front()), q = m.target(B.halfedges.back());
  const int far = (p == v) ? q : p;
  const double d = m.point[far][axis] - m.point[v][axis];
  return (p == q || d == 0) ? 0 : (d > 0 ? 1 : -1);
}

/// The corners' sector angles from the boundaries' directions (each a multiple of π/2 in the chart's
/// plane), their k, and the Gauss–Bonnet count Σ(4 − k) = 4χ.
inline void check_corner_angles(const Polycube_label_graph& G, Polycube_labeling_violations& out)
{
  const Indexed_mesh& m = G.mesh();
  int defect = 0;
  for(int v : G.corners()) {
    std::vector<int> out_boundary;  // outgoing boundary halfedges, counterclockwise
    const int h0 = m.vertex_out[v];
    int h = h0;
    do {
      if(G.boundary_of_halfedge(h) >= 0) out_boundary.push_back(h);
      h = m.rotate_ccw(h);
    } while(h != h0);
    int quarter_turns = 0;
    bool flat = false;
    for(std::size_t i = 0; i < out_boundary.size(); ++i) {
      const int g1 = out_boundary[i], g2 = out_boundary[(i + 1) % out_boundary.size()];
      int a1 = 0, a2 = 0;
      const int s1 = boundary_direction_from(G, v, g1, a1), s2 = boundary_direction_from(G, v, g2, a2);
      const int l = G.chart_label(G.chart_of_face(m.face(g1)));
      if(s1 == 0 || s2 == 0 || polycube_label_axis(l) == a1 || polycube_label_axis(l) == a2) { flat = true; continue; }
      if(a1 == a2) {
        if(s1 == s2) flat = true; else quarter_turns += 2;
        if(s1 != s2 && m.rotate_ccw(g1) == g2) out.ear_faces.push_back(m.face(g1));  // one triangle, angle π
        continue;
      }
      // (d1 × d2)·n for axis directions: the sign of the permutation (a1, a2, axis of n)
      const int cyclic = ((a2 - a1 + 3) % 3 == 1) ? 1 : -1;
      const int turn = cyclic * s1 * s2 * polycube_label_sign(l);
      quarter_turns += (turn > 0) ? 1 : 3;
      if(turn < 0 && m.rotate_ccw(g1) == g2) out.ear_faces.push_back(m.face(g1));  // one triangle, 3π/2
    }
    if(flat) out.corners_with_a_flat_sector.push_back(v);
    else defect += 4 - quarter_turns;
  }
  const int chi = m.nv - m.ne + m.nf;
  out.gauss_bonnet_defect = out.corners_with_a_flat_sector.empty() ? defect - 4 * chi : 0;
}

} // namespace internal

/// \ingroup PkgManifoldSplinesPolycube
/// Checks the rules every labeling of a polycube obeys: no edge between opposite labels, every chart
/// with at least four neighbouring charts and no handle (a face of P is a planar polygon, possibly
/// with holes), every corner surrounded by charts of all three axes, and
/// every boundary between charts of axes `a` and `b` monotone along the third axis (on the input
/// geometry: it may not double back by more than `turning_tolerance` times its extent along that
/// axis, since the deformation would fold it), and the corner angles that the boundaries' directions
/// give (no sector of angle 0; Σ(4 − k) = 4χ).
inline Polycube_labeling_violations check_polycube_labeling(const Polycube_label_graph& G,
                                                            double turning_tolerance = 0.25)
{
  const internal::Indexed_mesh& m = G.mesh();
  const std::vector<int>& L = G.labels();
  Polycube_labeling_violations out;
  for(int e = 0; e < m.ne; ++e) {
    const int f = m.face(2 * e), g = m.face(2 * e + 1);
    if(f >= 0 && g >= 0 && (L[f] ^ 1) == L[g]) out.opposite_edges.push_back(e);
  }
  const std::vector<int> genus = G.chart_genera();
  for(int c = 0; c < G.number_of_charts(); ++c) {
    if(G.chart_neighbours(c).size() < 4) out.charts_with_few_neighbours.push_back(c);
    if(genus[c] > 0) out.charts_with_handles.push_back(c);
  }
  for(int v : G.corners()) {
    int axes = 0;
    for(int c : G.vertex_sectors(v)) axes |= 1 << polycube_label_axis(G.chart_label(c));
    if(axes != 7) out.corners_missing_an_axis.push_back(v);
  }
  const auto& B = G.boundaries();
  for(int i = 0; i < int(B.size()); ++i) {
    const int a = polycube_label_axis(G.chart_label(B[i].left_chart));
    const int b = polycube_label_axis(G.chart_label(B[i].right_chart));
    if(a == b) continue;  // same-axis neighbours are opposite (reported above) or parallel (steps)
    const int c = 3 - a - b;
    // largest backtrack against the net direction, relative to the extent
    std::vector<double> x{m.point[m.source(B[i].halfedges.front())][c]};
    for(int h : B[i].halfedges) x.push_back(m.point[m.target(h)][c]);
    const double dir = (x.back() >= x.front()) ? 1. : -1.;
    double lo = x.front() * dir, hi = lo, back = 0;
    for(double t : x) {
      hi = (std::max)(hi, t * dir);
      lo = (std::min)(lo, t * dir);
      back = (std::max)(back, hi - t * dir);
    }
    if(B[i].closed || back > turning_tolerance * (std::max)(hi - lo, 1e-300)) out.turning_boundaries.push_back(i);
  }
  internal::check_corner_angles(G, out);
  for(int f = 0; f < m.nf; ++f)
    for(int k = 0; k < 3; ++k) {
      const int h1 = m.face_he[f][k], h2 = m.face_he[f][(k + 1) % 3];
      const int b1 = G.boundary_of_halfedge(h1);
      if(b1 >= 0 && b1 == G.boundary_of_halfedge(h2) && !G.is_corner(m.target(h1))) {
        out.ear_faces.push_back(f);
        break;
      }
    }
  return out;
}

namespace internal {

/// Relabels each listed face to its cheapest label among `allowed` (a 6-bit mask per face).
inline void relabel_faces(const Labeling_energy& E, const std::vector<int>& faces,
                          const std::vector<int>& allowed, std::vector<int>& labels)
{
  for(std::size_t i = 0; i < faces.size(); ++i) {
    int best = -1;
    for(int l = 0; l < 6; ++l)
      if((allowed[i] >> l & 1) && (best < 0 || E.data[faces[i]][l] < E.data[faces[i]][best])) best = l;
    if(best >= 0) labels[faces[i]] = best;
  }
}

/// One round of repairs; returns false when nothing could be changed.
///  - a chart with fewer than 4 neighbours joins the neighbouring label its faces fit best;
///  - across an opposite contact, the faces of the smaller chart along it take a perpendicular label;
///  - the fan of a corner missing an axis takes the label of the vertex normal, or failing that the
///    best label of the missing axis.
inline bool repair_labeling_round(const Labeling_energy& E, const Polycube_label_graph& G,
                                  const Polycube_labeling_violations& V, std::vector<int>& labels)
{
  const Indexed_mesh& m = G.mesh();
  const std::vector<int> before = labels;
  for(int c : V.charts_with_few_neighbours) {
    int mask = 0;
    for(int d : G.chart_neighbours(c)) mask |= 1 << G.chart_label(d);
    if(mask == 0) continue;
    int best = -1;
    double best_cost = 0;
    for(int l = 0; l < 6; ++l) {
      if(!(mask >> l & 1)) continue;
      double cost = 0;
      for(int f : G.chart_faces(c)) cost += E.data[f][l];
      if(best < 0 || cost < best_cost) { best = l; best_cost = cost; }
    }
    for(int f : G.chart_faces(c)) labels[f] = best;
  }
  std::vector<int> faces, allowed;
  for(int e : V.opposite_edges) {
    const int f = m.face(2 * e), g = m.face(2 * e + 1);
    const int side = G.chart_faces(G.chart_of_face(f)).size() <= G.chart_faces(G.chart_of_face(g)).size() ? f : g;
    faces.push_back(side);
    allowed.push_back(63 & ~(3 << (2 * polycube_label_axis(before[side]))));
  }
  relabel_faces(E, faces, allowed, labels);
  for(int v : V.corners_missing_an_axis) {
    int axes = 0;
    for(int c : G.vertex_sectors(v)) axes |= 1 << polycube_label_axis(G.chart_label(c));
    const int missing = (7 & ~axes) == 1 ? 0 : ((7 & ~axes) == 2 ? 1 : 2);
    std::vector<int> fan;
    int h = m.vertex_out[v];
    const int h0 = h;
    do { fan.push_back(m.face(h)); h = m.rotate_ccw(h); } while(h != h0);
    // the face of the fan that fits the missing axis best takes it
    int best = fan.front(), bl = 2 * missing;
    for(int f : fan)
      for(int l = 2 * missing; l < 2 * missing + 2; ++l)
        if(E.data[f][l] < E.data[best][bl]) { best = f; bl = l; }
    labels[best] = bl;
  }
  // an ear face joins a chart across one of its boundary edges; one at a time, next to no face changed
  // in this round (two neighbouring ears swapping labels would only make two new charts)
  std::vector<char> changed(m.nf, 0);
  for(int f = 0; f < m.nf; ++f) changed[f] = labels[f] != before[f];
  for(int f : V.ear_faces) {
    bool near_change = changed[f] != 0;
    for(int k = 0; k < 3; ++k) near_change = near_change || changed[m.face(m.face_he[f][k] ^ 1)];
    if(near_change) continue;
    for(int k = 0; k < 3; ++k)
      if(G.boundary_of_halfedge(m.face_he[f][k]) >= 0) {
        labels[f] = labels[m.face(m.face_he[f][k] ^ 1)];
        changed[f] = 1;
        break;
      }
  }
  for(int v : V.corners_with_a_flat_sector) {
    // the fan takes the label that fits its faces best
    std::vector<int> fan;
    int h = m.vertex_out[v];
    const int h0 = h;
    do {
      const int f = m.face(h);
      fan.push_back(f);
      h = m.rotate_ccw(h);
    } while(h != h0);
    int best = 0;
    double best_cost = 1e300;
    for(int l = 0; l < 6; ++l) {
      double c = 0;
      for(int f : fan) c += E.data[f][l];
      if(c < best_cost) { best_cost = c; best = l; }
    }
    for(int f : fan) labels[f] = best;
  }
  return labels != before;
}

} // namespace internal

/// \ingroup PkgManifoldSplinesPolycube
/// The result of `compute_polycube_labeling()`.
struct Polycube_labeling_result
{
  std::vector<int> labels;                 ///< per face, 0..5
  std::vector<double> energy_history;      ///< α-expansion energy before the first sweep and after each one
  int repair_rounds = 0;                   ///< rounds of repairs needed
  int escalations = 0;                     ///< runs again with the compactness raised near violations
  Polycube_labeling_violations violations; ///< what is left (empty for a valid labeling)
};

namespace internal {

// Rounds of repairs until `r.labels` is valid, a round changes nothing, or `max_rounds` were run.
inline void repair_polycube_labeling(const Labeling_energy& E, Polycube_labeling_result& r, int max_rounds)
{
  for(;;) {
    Polycube_label_graph G(*E.mesh, r.labels);
    r.violations = check_polycube_labeling(G);
    if(r.violations.empty() || r.repair_rounds >= max_rounds) break;
    ++r.repair_rounds;
    if(!repair_labeling_round(E, G, r.violations, r.labels)) break;
  }
}

} // namespace internal

/// \ingroup PkgManifoldSplinesPolycube
/// Repairs the labels `labels` of the closed mesh `m` (for instance labels carried over from another
/// surface) by the rounds of `compute_polycube_labeling()`, without its graph-cut stage.
inline Polycube_labeling_result repair_polycube_labeling(const internal::Indexed_mesh& m, std::vector<int> labels,
                                                         const Polycube_labeling_options& options = {})
{
  internal::Labeling_energy E(m, options);
  Polycube_labeling_result r;
  r.labels = std::move(labels);
  internal::repair_polycube_labeling(E, r, options.max_repair_rounds);
  return r;
}

namespace internal {

// The faces next to the violations left in `r` (their faces, or the faces around their vertices),
// grown by `rings` rings of faces.
inline std::vector<char> faces_near_violations(const Indexed_mesh& m, const Polycube_labeling_result& r, int rings)
{
  const Polycube_label_graph G(m, r.labels);
  std::vector<char> near(m.nf, 0);
  auto mark_vertex = [&](int v) {
    int h = m.vertex_out[v];
    const int h0 = h;
    do {
      if(m.face(h) >= 0) near[m.face(h)] = 1;
      h = m.rotate_ccw(h);
    } while(h != h0);
  };
  const Polycube_labeling_violations& V = r.violations;
  for(int e : V.opposite_edges) { mark_vertex(m.source(2 * e)); mark_vertex(m.target(2 * e)); }
  for(int c : V.charts_with_few_neighbours) for(int f : G.chart_faces(c)) near[f] = 1;
  for(int c : V.charts_with_handles) for(int f : G.chart_faces(c)) near[f] = 1;
  for(int v : V.corners_missing_an_axis) mark_vertex(v);
  for(int b : V.turning_boundaries) for(int h : G.boundaries()[b].halfedges) mark_vertex(m.source(h));
  for(int v : V.corners_with_a_flat_sector) mark_vertex(v);
  for(int f : V.ear_faces) near[f] = 1;
  if(V.gauss_bonnet_defect != 0) for(int v : G.corners()) mark_vertex(v);
  for(int ring = 0; ring < rings; ++ring) {
    const std::vector<char> seed = near;
    for(int f = 0; f < m.nf; ++f)
      if(seed[f]) for(int k = 0; k < 3; ++k) mark_vertex(m.face_vertex(f, k));
  }
  return near;
}

} // namespace internal

/// \ingroup PkgManifoldSplinesPolycube
/// Labels the faces of the closed mesh `m`: closest label to the normal, α-expansion sweeps, then up
/// to `options.max_repair_rounds` rounds of repairs of the violations `check_polycube_labeling()`
/// finds; the rounds stop as soon as the labeling is valid or a round changes nothing. When
/// violations are left, the compactness near them is raised and the whole labeling run again, at
/// most `options.max_escalations` times (the result's `violations` then says what is left).
inline Polycube_labeling_result compute_polycube_labeling(const internal::Indexed_mesh& m,
                                                          const Polycube_labeling_options& options = {})
{
  internal::Labeling_energy E(m, options);
  Polycube_labeling_result r;
  std::vector<std::array<double, 3>> n;
  std::vector<double> area;
  internal::face_normals_and_areas(m, n, area);
  std::vector<int> initial(m.nf);
  for(int f = 0; f < m.nf; ++f) initial[f] = internal::closest_label(n[f]);
  for(int escalation = 0;; ++escalation) {
    r.labels = initial;
    const std::vector<double> history = internal::alpha_expansion(E, r.labels, options.max_sweeps);
    if(escalation == 0) r.energy_history = history;
    internal::repair_polycube_labeling(E, r, options.max_repair_rounds);
    r.escalations = escalation;
    if(r.violations.empty() || escalation >= options.max_escalations) break;
    // the edges near what is left weigh more in the next run
    const std::vector<char> near = internal::faces_near_violations(m, r, options.escalation_rings);
    for(int e = 0; e < m.ne; ++e) {
      const int f = m.face(2 * e), g = m.face(2 * e + 1);
      if((f >= 0 && near[f]) || (g >= 0 && near[g])) E.edge_weight[e] *= options.escalation_factor;
    }
    r.repair_rounds = 0;
  }
  return r;
}

/// \ingroup PkgManifoldSplinesPolycube
/// Writes one label per line (0..5 = +X −X +Y −Y +Z −Z, the order of the mesh's faces).
inline void write_polycube_labels(const std::string& filename, const std::vector<int>& labels)
{
  std::ofstream out(filename);
  for(int l : labels) out << l << '\n';
  if(!out) throw Invalid_input("cannot write the label file '" + filename + "'");
}

/// \ingroup PkgManifoldSplinesPolycube
/// Reads a label file (one integer 0..5 per line, blank lines skipped) for a mesh of
/// `number_of_faces` faces; throws `Invalid_input` naming the line for anything else, and for a file
/// with another number of labels.
inline std::vector<int> read_polycube_labels(const std::string& filename, std::size_t number_of_faces)
{
  std::ifstream in(filename);
  if(!in) throw Invalid_input("cannot open the label file '" + filename + "'");
  std::vector<int> labels;
  std::string line;
  std::size_t ln = 0;
  while(std::getline(in, line)) {
    ++ln;
    std::size_t i = line.find_first_not_of(" \t\r");
    if(i == std::string::npos) continue;
    const std::size_t j = line.find_last_not_of(" \t\r");
    if(j != i || line[i] < '0' || line[i] > '5')
      throw Invalid_input("label file '" + filename + "' line " + std::to_string(ln) +
                          ": expected one label 0..5 (+X -X +Y -Y +Z -Z), got '" + line.substr(0, 40) + "'");
    if(labels.size() == number_of_faces)
      throw Invalid_input("label file '" + filename + "' has more labels than the mesh's " +
                          std::to_string(number_of_faces) + " faces (line " + std::to_string(ln) + ")");
    labels.push_back(line[i] - '0');
  }
  if(labels.size() != number_of_faces)
    throw Invalid_input("label file '" + filename + "' has " + std::to_string(labels.size()) +
                        " labels for a mesh of " + std::to_string(number_of_faces) + " faces");
  return labels;
}

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_POLYCUBE_LABELING_H
