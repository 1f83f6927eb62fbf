// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_ONE_FORM_ATLAS_H
#define CGAL_MANIFOLD_SPLINES_ONE_FORM_ATLAS_H

/// \file One_form_atlas.h
/// The affine atlas given by a closed complex 1-form (the user manual): the singular clusters it
/// removes, the builder `make_one_form_atlas()` with its options and report, and the clusters of a
/// form's zeros (`zero_clusters_of()`).

#include <CGAL/Manifold_splines/Affine_atlas.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/One_form_zeros.h>
#include <CGAL/Manifold_splines/internal/Face_set_topology.h>
#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>
#include <CGAL/Default.h>
#include <CGAL/boost/graph/properties.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <unordered_set>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// The vertices and faces of one zero cluster of a 1-form (the singular set around which a
/// singular neighbourhood is removed), in descriptors of the mesh.
template <class TriangleMesh>
struct Singular_cluster
{
  std::vector<typename boost::graph_traits<TriangleMesh>::vertex_descriptor> vertices; ///< singular vertices
  std::vector<typename boost::graph_traits<TriangleMesh>::face_descriptor> faces;      ///< singular faces
};

/// \ingroup PkgManifoldSplinesRef
/// Options of `make_one_form_atlas()`.
struct One_form_atlas_options
{
  /// chart ring size `k`: the chart of root `v` is made of the faces incident to the vertices at
  /// graph distance `< k` from `v` (minus singular faces); on failure `k` shrinks down to 1
  int chart_rings = 2;
  /// initial radius `r` (1–3) of the singular neighbourhoods: faces incident to the vertices at
  /// graph distance `< r` from the cluster, plus the cluster's faces
  int hole_rings = 1;
  /// a neighbourhood that is not a disk grows ring by ring up to this radius, then the build fails
  int max_hole_rings = 8;
  /// minimal graph distance between the vertex sets of two neighbourhoods; closer ones are merged
  int hole_separation = 2;
  /// `|Σ_{h∈f} ω(h)| ≤ closedness_tolerance · max_{h∈f} |ω(h)|` on every face outside the holes
  /// (and the same relative bound on `|ω(h) + ω(opposite h)|`), else `Invalid_input`
  double closedness_tolerance = 1e-9;
  /// per-edge integration residual bound, relative to the chart's coordinate scale
  double integration_tolerance = 1e-12;
  /// transition fit bound, relative to the coordinate scale of the overlap
  double transition_tolerance = 1e-10;
};

/// \ingroup PkgManifoldSplinesRef
/// What `make_one_form_atlas()` did and measured.
struct One_form_atlas_report
{
  std::size_t charts = 0;                      ///< number of charts
  std::array<std::size_t, 8> charts_with_rings{}; ///< charts per ring size actually used (index k)
  std::size_t roots_without_chart = 0;         ///< candidate roots for which every k failed
  std::array<std::size_t, 8> rejections{};     ///< rejected candidates per `Chart_defect` value
  std::size_t holes = 0;                       ///< singular neighbourhoods
  std::size_t holes_grown = 0;                 ///< growth steps (a neighbourhood that was not a disk)
  std::size_t holes_merged = 0;                ///< merges of neighbourhoods closer than the separation
  std::size_t holes_filled = 0;                ///< neighbourhoods made disks by adding enclosed pockets / pinched stars
  std::vector<std::string> hole_events;        ///< one line per growth or merge
  double max_closedness_defect = 0;            ///< max relative `|d1 ω|` outside the holes
  double max_integration_residual = 0;         ///< max relative per-edge residual over the charts
  double max_transition_residual = 0;          ///< max relative transition residual over the overlaps
  std::size_t transitions = 0;                 ///< ordered chart pairs with a transition
  std::size_t non_disk_overlaps = 0;           ///< overlapping pairs whose union is not a disk (no transition)
  double seconds = 0;                          ///< wall time of the build
};

namespace internal {

// a one-form given as a callable h -> complex, or as a readable property map
template <class F, class H>
auto read_one_form(const F& f, const H& h, int) -> decltype(std::complex<double>(f(h)))
{ return std::complex<double>(f(h)); }
template <class F, class H>
std::complex<double> read_one_form(const F& f, const H& h, long)
{ return std::complex<double>(get(f, h)); }

} // namespace internal
namespace internal {

// vertices at graph distance < r from the seeds (r >= 1)
inline std::vector<int> vertex_ball(const Indexed_mesh& m, const std::vector<int>& seeds, int r, std::vector<int>& dist)
{
  std::vector<int> out;
  for(int v : seeds)
    if(dist[v] < 0) { dist[v] = 0; out.push_back(v); }
  for(std::size_t i = 0; i < out.size(); ++i)
  {
    const int v = out[i];
    if(dist[v] + 1 >= r || m.vertex_out[v] < 0) continue;
    int g0 = m.vertex_out[v], g = g0;
    do
    {
      const int w = m.target(g);
      if(dist[w] < 0) { dist[w] = dist[v] + 1; out.push_back(w); }
      g = m.rotate_cw(g);
    } while(g != g0);
  }
  for(int v : out) dist[v] = -1; // leave the scratch clean
  return out;
}

// faces incident to a vertex set (sorted, unique)
// Fills a face set: every component of its complement (edge-connected through faces outside the
// set) but the largest is added, and so is the star of every vertex whose faces in the set form
// several fans; repeated until nothing changes (a few rounds).
inline void make_simply_filled(const Indexed_mesh& m, std::vector<int>& faces)
{
  std::vector<char> in(m.nf, 0);
  for(int f : faces) in[f] = 1;
  for(int round = 0; round < 8; ++round)
  {
    bool changed = false;
    // complement components
    std::vector<int> comp(m.nf, -1);
    std::vector<std::vector<int>> comps;
    for(int f0 = 0; f0 < m.nf; ++f0)
    {
      if(in[f0] || comp[f0] >= 0) continue;
      comps.emplace_back();
      std::vector<int> q{f0};
      comp[f0] = int(comps.size()) - 1;
      for(std::size_t i = 0; i < q.size(); ++i)
      {
        comps.back().push_back(q[i]);
        for(int k = 0; k < 3; ++k)
        {
          const int g = m.face(m.face_he[q[i]][k] ^ 1);
          if(g >= 0 && !in[g] && comp[g] < 0) { comp[g] = comp[f0]; q.push_back(g); }
        }
      }
    }
    std::size_t largest = 0;
    for(std::size_t c = 1; c < comps.size(); ++c)
      if(comps[c].size() > comps[largest].size()) largest = c;
    for(std::size_t c = 0; c < comps.size(); ++c)
      if(c != largest)
        for(int f : comps[c]) { in[f] = 1; changed = true; }
    // pinched vertices: count the fans of set faces around every vertex of the set
    std::vector<char> seen(m.nv, 0);
    for(int f = 0; f < m.nf; ++f)
    {
      if(!in[f]) continue;
      for(int k = 0; k < 3; ++k)
      {
        const int v = m.face_vertex(f, k);
        if(seen[v]) continue;
        seen[v] = 1;
        // walk around v: count transitions from outside to inside the set
        const int h0 = m.vertex_out[v];
        if(h0 < 0) continue;
        int entries = 0, total = 0;
        int h = h0;
        std::vector<int> ring;
        do { ring.push_back(m.face(h)); h = m.rotate_cw(h); ++total; } while(h != h0 && total < 10000);
        for(std::size_t i = 0; i < ring.size(); ++i)
        {
          const int a = ring[(i + ring.size() - 1) % ring.size()], b = ring[i];
          const bool ia = a >= 0 && in[a], ib = b >= 0 && in[b];
          if(!ia && ib) ++entries;
        }
        if(entries > 1)
          for(int g : ring)
            if(g >= 0 && !in[g]) { in[g] = 1; changed = true; }
      }
    }
    if(!changed) break;
  }
  faces.clear();
  for(int f = 0; f < m.nf; ++f)
    if(in[f]) faces.push_back(f);
}

inline std::vector<int> star_faces(const Indexed_mesh& m, const std::vector<int>& verts)
{
  std::vector<int> f;
  for(int v : verts)
  {
    if(m.vertex_out[v] < 0) continue;
    int g0 = m.vertex_out[v], g = g0;
    do
    {
      if(m.face(g) >= 0) f.push_back(m.face(g));
      g = m.rotate_cw(g);
    } while(g != g0);
  }
  std::sort(f.begin(), f.end());
  f.erase(std::unique(f.begin(), f.end()), f.end());
  return f;
}

} // namespace internal

namespace internal {

// the form on the local halfedges of `index`, checked finite and antisymmetric on every edge
template <class Index, class OneForm>
std::vector<std::complex<double>> local_form_values(const Index& index, const OneForm& omega, double closedness_tolerance)
{
  using cplx = std::complex<double>;
  const auto& m = index.mesh;
  std::vector<cplx> w(2 * std::size_t(m.ne));
  for(int h = 0; h < 2 * m.ne; ++h) w[h] = read_one_form(omega, index.halfedges[h], 0);
  for(int e = 0; e < m.ne; ++e)
  {
    const cplx a = w[2 * e], b = w[2 * e + 1];
    if(!std::isfinite(a.real()) || !std::isfinite(a.imag()) || !std::isfinite(b.real()) || !std::isfinite(b.imag()) ||
       std::abs(a + b) > closedness_tolerance * (std::max)(std::abs(a), std::abs(b)))
      throw Invalid_input("make_one_form_atlas: the form is not finite and antisymmetric on edge " + std::to_string(e) +
                          " (vertices " + std::to_string(m.source(2 * e)) + ", " + std::to_string(m.target(2 * e)) + ")");
  }
  return w;
}

// a singular neighbourhood while it grows: the vertices and faces of its zero clusters (local
// indices) and the rings of faces around them
struct Hole_seed
{
  std::vector<int> vertices, faces;
  int rings;
};

// the seeds of the singular neighbourhoods, one per zero cluster, of `rings` rings
template <class Index, class TriangleMesh>
std::vector<Hole_seed> hole_seeds(const Index& index, const std::vector<Singular_cluster<TriangleMesh>>& zero_clusters,
                                  int rings)
{
  const auto& m = index.mesh;
  std::vector<Hole_seed> seeds;
  for(const auto& zc : zero_clusters)
  {
    Hole_seed s;
    for(auto v : zc.vertices) s.vertices.push_back(index.index(v));
    for(auto f : zc.faces)
    {
      const int fi = index.face_index(f);
      s.faces.push_back(fi);
      for(int k = 0; k < 3; ++k) s.vertices.push_back(m.face_vertex(fi, k));
    }
    if(s.vertices.empty()) throw Invalid_input("make_one_form_atlas: empty zero cluster");
    s.rings = rings;
    seeds.push_back(std::move(s));
  }
  return seeds;
}

// the faces of the neighbourhood of seed `j`, grown ring by ring (pockets and pinches filled
// first) until it is a disk; throws past `options.max_hole_rings`
inline std::vector<int> grow_hole_to_disk(const Indexed_mesh& m, Face_set_topology& topo, Hole_seed& seed, std::size_t j,
                                          const One_form_atlas_options& options, std::vector<int>& dist,
                                          One_form_atlas_report& rep)
{
  for(;;)
  {
    std::vector<int> hf = star_faces(m, vertex_ball(m, seed.vertices, seed.rings, dist));
    hf.insert(hf.end(), seed.faces.begin(), seed.faces.end());
    std::sort(hf.begin(), hf.end());
    hf.erase(std::unique(hf.begin(), hf.end()), hf.end());
    // On coarse meshes a ball around a zero cluster often encloses pockets or pinches at a
    // vertex; fill the pockets and the stars of pinched vertices before growing further.
    if(topo.disk_test(hf) != Face_set_defect::NONE)
    {
      const std::size_t before = hf.size();
      make_simply_filled(m, hf);
      if(hf.size() != before)
      {
        ++rep.holes_filled;
        rep.hole_events.push_back("cluster " + std::to_string(j) + ": neighbourhood not a disk, " +
                                  std::to_string(hf.size() - before) + " enclosed or pinched faces added");
      }
    }
    const auto d = topo.disk_test(hf);
    if(d == Face_set_defect::NONE && int(hf.size()) < m.nf) return hf;
    if(seed.rings >= options.max_hole_rings || int(hf.size()) >= m.nf)
      throw Singular_neighbourhood_failure("make_one_form_atlas: the neighbourhood of zero cluster " +
                                             std::to_string(j) + " is not a disk up to " +
                                             std::to_string(seed.rings) + " rings (" +
                                             face_set_defect_name(d) + ")", j);
    ++seed.rings;
    ++rep.holes_grown;
    rep.hole_events.push_back("cluster " + std::to_string(j) + ": neighbourhood not a disk (" +
                              face_set_defect_name(d) + "), grown to " + std::to_string(seed.rings) +
                              " rings");
  }
}

// merges the first neighbourhood closer than `options.hole_separation` edges to an earlier one
// into it (their vertex sets must be that far apart); returns whether one was merged
inline bool merge_close_holes(const Indexed_mesh& m, std::vector<Hole_seed>& seeds,
                              const std::vector<std::vector<int>>& hole_faces, const One_form_atlas_options& options,
                              std::vector<int>& dist, One_form_atlas_report& rep)
{
  std::vector<int> owner(m.nv, -1);
  for(std::size_t j = 0; j < seeds.size(); ++j)
  {
    std::vector<int> hv;
    for(int f : hole_faces[j])
      for(int k = 0; k < 3; ++k) hv.push_back(m.face_vertex(f, k));
    std::sort(hv.begin(), hv.end());
    hv.erase(std::unique(hv.begin(), hv.end()), hv.end());
    for(int v : vertex_ball(m, hv, options.hole_separation, dist))
    {
      if(owner[v] >= 0 && std::size_t(owner[v]) != j)
      {
        const std::size_t i = std::size_t(owner[v]);
        rep.hole_events.push_back("clusters " + std::to_string(i) + " and " + std::to_string(j) +
                                  ": neighbourhoods closer than " + std::to_string(options.hole_separation) +
                                  " edges, merged");
        ++rep.holes_merged;
        seeds[i].vertices.insert(seeds[i].vertices.end(), seeds[j].vertices.begin(), seeds[j].vertices.end());
        seeds[i].faces.insert(seeds[i].faces.end(), seeds[j].faces.begin(), seeds[j].faces.end());
        seeds[i].rings = (std::max)(seeds[i].rings, seeds[j].rings);
        seeds.erase(seeds.begin() + std::ptrdiff_t(j));
        return true;
      }
    }
    // only the hole's own vertices are owned: dist(H_i, H_j) < sep iff the ball of H_j meets H_i
    for(int v : hv) owner[v] = int(j);
  }
  return false;
}

// the singular neighbourhoods: grown until disks, merged until separated
inline std::vector<std::vector<int>> singular_neighbourhoods(const Indexed_mesh& m, Face_set_topology& topo,
                                                             std::vector<Hole_seed>& seeds,
                                                             const One_form_atlas_options& options,
                                                             std::vector<int>& dist, One_form_atlas_report& rep)
{
  std::vector<std::vector<int>> hole_faces;
  for(bool changed = true; changed;)
  {
    hole_faces.assign(seeds.size(), {});
    for(std::size_t j = 0; j < seeds.size(); ++j) hole_faces[j] = grow_hole_to_disk(m, topo, seeds[j], j, options, dist, rep);
    changed = merge_close_holes(m, seeds, hole_faces, options, dist, rep);
  }
  return hole_faces;
}

// the form must be closed on every face outside the holes (the charts integrate it there); the
// largest relative defect goes to the report
template <class Atlas>
void check_closed_outside_holes(const Atlas& atlas, const Indexed_mesh& m, const std::vector<std::complex<double>>& w,
                                double closedness_tolerance, One_form_atlas_report& rep)
{
  using cplx = std::complex<double>;
  for(int f = 0; f < m.nf; ++f)
  {
    if(atlas.hole_of_face(f) >= 0) continue;
    cplx s = 0;
    double mx = 0;
    for(int k = 0; k < 3; ++k) { s += w[m.face_he[f][k]]; mx = (std::max)(mx, std::abs(w[m.face_he[f][k]])); }
    const double rel = mx > 0 ? std::abs(s) / mx : 0.;
    rep.max_closedness_defect = (std::max)(rep.max_closedness_defect, rel);
    if(rel > closedness_tolerance)
      throw Invalid_input("make_one_form_atlas: the form is not closed on face " + std::to_string(f) +
                          " (relative |d1 omega| = " + std::to_string(rel) + ")");
  }
}

// scratch of the chart construction, reused from chart to chart (stamps instead of clearing)
struct Chart_scratch
{
  std::vector<std::complex<double>> uv;
  std::vector<int> stamp, fstamp, queue;
  int stamp_id = 0;
};

// the chart of `root` over the faces of its k-ring outside the holes that are edge-connected to
// `seed_face`, the form integrated breadth first from the root: pushed to `atlas` when it passes the
// integration residual and the atlas' checks; returns its defect
template <class Atlas>
Chart_defect try_chart(Atlas& atlas, const Indexed_mesh& m, const std::vector<std::complex<double>>& w, int root,
                       int seed_face, int k, const One_form_atlas_options& options, const typename Atlas::Traits& traits,
                       std::vector<int>& dist, Chart_scratch& s, One_form_atlas_report& rep)
{
  using Chart = typename Atlas::Chart;
  const auto construct = traits.construct_point_2_object();
  auto& uv = s.uv;
  auto& stamp = s.stamp;
  auto& fstamp = s.fstamp;
  auto& queue = s.queue;
  // faces of the k-ring outside the holes, restricted to the edge-connected part of seed_face
  std::vector<int> cand = star_faces(m, vertex_ball(m, {root}, k, dist));
  ++s.stamp_id;
  for(int f : cand)
    if(atlas.hole_of_face(f) < 0) fstamp[f] = s.stamp_id;
  Chart c;
  c.root = root;
  c.rings = k;
  c.faces.assign(1, seed_face);
  fstamp[seed_face] = -s.stamp_id;
  for(std::size_t i = 0; i < c.faces.size(); ++i)
    for(int j = 0; j < 3; ++j)
    {
      const int g = m.face(m.face_he[c.faces[i]][j] ^ 1);
      if(g >= 0 && fstamp[g] == s.stamp_id) { fstamp[g] = -s.stamp_id; c.faces.push_back(g); }
    }
  std::sort(c.faces.begin(), c.faces.end());
  // integrate breadth first over the chart's edges from the root
  ++s.stamp_id;
  const int vstamp = s.stamp_id;
  for(int f : c.faces) fstamp[f] = vstamp; // chart membership for the BFS
  queue.assign(1, root);
  stamp[root] = vstamp;
  uv[root] = 0;
  for(std::size_t i = 0; i < queue.size(); ++i)
  {
    const int v = queue[i];
    int g0 = m.vertex_out[v], g = g0;
    do
    {
      const int fl = m.face(g), fr = m.face(g ^ 1);
      const bool edge_in = (fl >= 0 && fstamp[fl] == vstamp) || (fr >= 0 && fstamp[fr] == vstamp);
      const int t = m.target(g);
      if(edge_in && stamp[t] != vstamp) { stamp[t] = vstamp; uv[t] = uv[v] + w[g]; queue.push_back(t); }
      g = m.rotate_cw(g);
    } while(g != g0);
  }
  // per-edge residual against the chart's scale
  double scale = 0, res = 0;
  for(int v : queue) scale = (std::max)(scale, std::abs(uv[v]));
  for(int f : c.faces)
    for(int j = 0; j < 3; ++j)
    {
      const int h = m.face_he[f][j];
      scale = (std::max)(scale, std::abs(w[h]));
      res = (std::max)(res, std::abs(uv[m.target(h)] - uv[m.source(h)] - w[h]));
    }
  const double rel = scale > 0 ? res / scale : 0.;
  Chart_defect d = Chart_defect::NONE;
  if(rel > options.integration_tolerance) d = Chart_defect::INTEGRATION_RESIDUAL;
  if(d == Chart_defect::NONE)
  {
    c.vertices = queue;
    std::sort(c.vertices.begin(), c.vertices.end());
    for(int v : c.vertices) c.coords.push_back(construct(uv[v].real(), uv[v].imag()));
    d = atlas.check_chart(c);
  }
  if(d == Chart_defect::NONE)
  {
    rep.max_integration_residual = (std::max)(rep.max_integration_residual, rel);
    ++rep.charts_with_rings[std::size_t(k)];
    atlas.push_chart(std::move(c));
  }
  return d;
}

// one chart per vertex outside the holes, of `options.chart_rings` rings or, where that fails, of
// fewer: the roots without a chart and the reasons of the rejections go to the report
template <class Atlas>
void build_charts(Atlas& atlas, const Indexed_mesh& m, const std::vector<std::complex<double>>& w,
                  const One_form_atlas_options& options, const typename Atlas::Traits& traits, std::vector<int>& dist,
                  One_form_atlas_report& rep)
{
  Chart_scratch s;
  s.uv.resize(m.nv);
  s.stamp.assign(m.nv, -1);
  s.fstamp.assign(m.nf, -1);
  for(int root = 0; root < m.nv; ++root)
  {
    const std::vector<int> star = star_faces(m, {root});
    int seed_face = -1;
    for(int f : star)
      if(atlas.hole_of_face(f) < 0) { seed_face = f; break; }
    if(seed_face < 0) continue; // the root is inside a hole
    bool done = false;
    for(int k = options.chart_rings; k >= 1 && !done; --k)
    {
      const Chart_defect d = try_chart(atlas, m, w, root, seed_face, k, options, traits, dist, s, rep);
      if(d == Chart_defect::NONE) done = true;
      else ++rep.rejections[std::size_t(d)];
    }
    if(!done) ++rep.roots_without_chart;
  }
}

// The steps of `make_one_form_atlas()`: the form on the local halfedges, the singular
// neighbourhoods, the closedness outside them, the charts and their transitions.
template <class Atlas, class OneForm>
std::unique_ptr<Atlas>
build_one_form_atlas(std::shared_ptr<const typename Atlas::Index> index, const OneForm& omega,
                     const std::vector<Singular_cluster<typename Atlas::Triangle_mesh>>& zero_clusters,
                     const One_form_atlas_options& options, One_form_atlas_report* report,
                     const typename Atlas::Traits& traits)
{
  using cplx = std::complex<double>;
  const auto t0 = std::chrono::steady_clock::now();
  if(options.chart_rings < 1 || options.chart_rings > 7)
    throw Invalid_input("make_one_form_atlas: chart_rings must be in [1, 7]");
  if(options.hole_rings < 1 || options.hole_rings > 3)
    throw Invalid_input("make_one_form_atlas: hole_rings must be in [1, 3]");
  if(options.hole_separation < 1) throw Invalid_input("make_one_form_atlas: hole_separation must be >= 1");
  One_form_atlas_report rep;
  const auto& m = index->mesh;
  auto atlas = std::make_unique<Atlas>(index, traits);
  const std::vector<cplx> w = local_form_values(*index, omega, options.closedness_tolerance);
  std::vector<Hole_seed> seeds = hole_seeds(*index, zero_clusters, options.hole_rings);
  std::vector<int> dist(m.nv, -1);
  const std::vector<std::vector<int>> hole_faces = singular_neighbourhoods(m, atlas->topology(), seeds, options, dist, rep);
  for(auto& hf : hole_faces) atlas->add_hole(hf);
  rep.holes = hole_faces.size();
  check_closed_outside_holes(*atlas, m, w, options.closedness_tolerance, rep);
  build_charts(*atlas, m, w, options, traits, dist, rep);
  rep.charts = atlas->number_of_charts();
  atlas->compute_transitions(options.transition_tolerance);
  rep.transitions = atlas->transition_pairs().size();
  rep.non_disk_overlaps = atlas->non_disk_overlaps().size();
  rep.max_transition_residual = atlas->max_transition_residual();
  atlas->set_coverage_hint(" (" + std::to_string(rep.roots_without_chart) +
                           " roots got no chart; rejections: flipped " +
                           std::to_string(rep.rejections[std::size_t(Chart_defect::FLIPPED_FACE)]) + ", not a disk " +
                           std::to_string(rep.rejections[std::size_t(Chart_defect::NOT_A_DISK)]) + ")");
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if(report) *report = rep;
  atlas->check_coverage();
  return atlas;
}

} // namespace internal

/// \ingroup PkgManifoldSplinesRef
/// Builds the affine atlas of a closed complex 1-form `omega` on `tm` minus singular
/// neighbourhoods of `zero_clusters` (the user manual).
///
/// 1. Every cluster gets a neighbourhood: the faces incident to the vertices at graph distance
///    `< options.hole_rings` from it, plus its faces. A neighbourhood that is not a disk grows by one
///    ring; two neighbourhoods closer than `options.hole_separation` are merged (both are reported).
/// 2. The form must be antisymmetric and closed on every face outside the neighbourhoods.
/// 3. Every vertex with a face outside the neighbourhoods roots a candidate chart: the faces incident
///    to the vertices at distance `< k` (the edge-connected part that touches the root), developed by
///    integrating `omega` breadth first from the root (`φ(root) = 0`). It is kept when it is a disk,
///    free of singular faces, every edge develops to its form value within
///    `options.integration_tolerance` (relative), every developed face is positively oriented and the
///    boundary is simple and winds once; otherwise `k` shrinks down to 1.
/// 4. Transitions (translations) on every overlapping pair whose union is a disk.
///
/// \tparam Traits a model of `AffineAtlasTraits` whose transitions include translations (translation
///         transitions are what a 1-form atlas has), default `CGAL::Affine_atlas_traits<>`
/// \tparam OneForm a callable `halfedge_descriptor -> std::complex<double>` or a readable property
///         map with that value type, antisymmetric (`ω(opposite h) = −ω(h)`); e.g. a
///         `CGAL::Discrete_one_form<TriangleMesh, std::complex<double>>`
///
/// \throws Invalid_input (form not antisymmetric or not closed, naming the edge or face; bad options),
///         Numerical_failure (a neighbourhood that cannot be made a disk, a face outside the
///         neighbourhoods that no chart covers — the message names the face)
template <class Traits = CGAL::Affine_atlas_traits<>, class TriangleMesh, class OneForm>
std::unique_ptr<CGAL::Affine_atlas<TriangleMesh, Traits>>
make_one_form_atlas(const TriangleMesh& tm, const OneForm& omega,
                    const std::vector<Singular_cluster<TriangleMesh>>& zero_clusters,
                    const One_form_atlas_options& options = One_form_atlas_options(),
                    One_form_atlas_report* report = nullptr, const Traits& traits = Traits())
{
  using Atlas = CGAL::Affine_atlas<TriangleMesh, Traits>;
  auto index = std::make_shared<const typename Atlas::Index>(tm, get_const_property_map(CGAL::vertex_point, tm));
  return internal::build_one_form_atlas<Atlas>(index, omega, zero_clusters, options, report, traits);
}

/// \ingroup PkgManifoldSplinesRef
/// `make_one_form_atlas()` with an explicit vertex point map (a model of `ReadablePropertyMap`).
template <class Traits, class TriangleMesh, class OneForm, class VertexPointMap>
std::unique_ptr<CGAL::Affine_atlas<TriangleMesh, Traits, VertexPointMap>>
make_one_form_atlas(const TriangleMesh& tm, const OneForm& omega,
                    const std::vector<Singular_cluster<TriangleMesh>>& zero_clusters,
                    const One_form_atlas_options& options, One_form_atlas_report* report, const Traits& traits,
                    VertexPointMap vpm)
{
  using Atlas = CGAL::Affine_atlas<TriangleMesh, Traits, VertexPointMap>;
  auto index = std::make_shared<const typename Atlas::Index>(tm, vpm);
  return internal::build_one_form_atlas<Atlas>(index, omega, zero_clusters, options, report, traits);
}

/// \ingroup PkgManifoldSplinesRef
/// The zero clusters of `CGAL::One_form_zeros` (e.g. `Holomorphic_one_form::zeros()`) as input of
/// `make_one_form_atlas()`: `make_one_form_atlas(tm, hf.form(), zero_clusters_of(hf.zeros()))`.
template <class TriangleMesh>
std::vector<Singular_cluster<TriangleMesh>> zero_clusters_of(const CGAL::One_form_zeros<TriangleMesh>& zeros)
{
  std::vector<Singular_cluster<TriangleMesh>> r(zeros.number_of_clusters());
  for(std::size_t i = 0; i < r.size(); ++i)
  {
    r[i].vertices = zeros.cluster_vertices(i);
    r[i].faces = zeros.cluster_faces(i);
  }
  return r;
}

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_ONE_FORM_ATLAS_H
