// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_ONE_FORM_ZEROS_H
#define CGAL_MANIFOLD_SPLINES_ONE_FORM_ZEROS_H

/// \file One_form_zeros.h
/// Zeros of a holomorphic 1-form (the user manual). Every decision is an exact orientation
/// predicate on the developed image points (doubles, through
/// `Exact_predicates_inexact_constructions_kernel`): image orientation of every face, exact winding
/// number `w_v` of every developed vertex 1-ring around the developed vertex, and the sign changes
/// of `Re(e^{iθ}ω)` around every vertex for four angles θ. Singular vertices and faces are grouped
/// into clusters with multiplicity `Σ(w_v − 1) + #flipped faces`; the developing map is locally
/// injective outside the clusters by construction, and `check()` verifies it and that every cluster
/// has multiplicity ≥ 1, failing loudly otherwise.

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <complex>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// One cluster of singular elements, in the package's local numbering (see `CGAL::One_form_zeros`
/// for descriptor access).
struct Zero_cluster
{
  std::vector<int> vertices;     ///< singular vertices (`w_v ≠ 1`, saddles, degenerate rings)
  std::vector<int> faces;        ///< flipped or degenerate image faces
  int multiplicity = 0;          ///< `Σ (w_v − 1) + #flipped faces` (the zero's order on a closed surface)
  std::array<double, 3> position{{0., 0., 0.}}; ///< representative point, in the input's coordinates
  int representative_vertex = -1; ///< vertex of largest winding, or -1 when the point is a face barycentre
  bool on_boundary = false;      ///< touches a boundary vertex of the domain
  bool merged = false;           ///< grew by absorbing spurious clusters
};

/// \ingroup PkgManifoldSplinesRef
/// Options of the zero location.
struct Zero_options
{
  /// a spurious cluster (multiplicity ≤ 0: a flip pair, a discretisation defect) that lies within this
  /// many vertex rings of a cluster of positive multiplicity is merged into it (near a zero of order k,
  /// |ω| ~ r^k is small and the relative discretisation error large, so flip pairs gather there);
  /// 0 disables merging
  int merge_rings = 5;
};

namespace internal {

struct Zero_analysis
{
  static constexpr int NO_WINDING = INT_MIN;
  std::vector<int> winding;          // per vertex; NO_WINDING on the domain boundary
  std::vector<char> degenerate_ring; // the origin lies on the developed ring
  std::vector<int> orientation;      // per face: +1, 0, -1; 2 outside the domain
  std::vector<char> vertex_interior;
  std::array<std::vector<unsigned char>, 4> sign_changes; // per θ, per interior vertex
  std::array<long, 4> vertex_index_sum{{0, 0, 0, 0}}, face_index_sum{{0, 0, 0, 0}};
  std::array<int, 4> extrema{{0, 0, 0, 0}}, saddles{{0, 0, 0, 0}};
  int flipped = 0, degenerate = 0;
  long winding_excess = 0; // Σ_v (w_v − 1) over interior vertices
  std::vector<Zero_cluster> clusters;
  int spurious_found = 0, spurious_merged = 0, spurious_left = 0;
  int faces_outside_flipped = 0, vertices_outside_irregular = 0;

  static int orient(double ax, double ay, double bx, double by, double cx, double cy)
  {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    static const K::Orientation_2 o = K().orientation_2_object();
    return int(o(K::Point_2(ax, ay), K::Point_2(bx, by), K::Point_2(cx, cy)));
  }

  void compute(const Indexed_mesh& m, const Eigen::VectorXcd& w, const std::vector<int>& mask, const Zero_options& opt)
  {
    auto val = [&](int h) { return (h & 1) ? -w[h >> 1] : w[h >> 1]; };
    auto in_domain = [&](int f) { return f >= 0 && (mask.empty() || mask[f] != 0); };
    orientation.assign(m.nf, 2);
    flipped = degenerate = 0;
    for(int f = 0; f < m.nf; ++f)
    {
      if(!in_domain(f)) continue;
      // one developed triangle per face, from corner 0: 0, ω(h01), ω(h02) = −ω(h20)
      const std::complex<double> z1 = val(m.face_he[f][0]), z2 = -val(m.face_he[f][2]);
      orientation[f] = orient(0., 0., z1.real(), z1.imag(), z2.real(), z2.imag());
      if(orientation[f] < 0) ++flipped;
      if(orientation[f] == 0) ++degenerate;
    }
    winding.assign(m.nv, NO_WINDING);
    degenerate_ring.assign(m.nv, 0);
    vertex_interior.assign(m.nv, 0);
    for(auto& s : sign_changes) s.assign(m.nv, 0);
    winding_excess = 0;
    std::vector<std::complex<double>> ring;
    const double c4[4] = {1., std::cos(M_PI / 4), 0., -std::cos(M_PI / 4)};
    const double s4[4] = {0., std::sin(M_PI / 4), 1., std::sin(M_PI / 4)};
    for(int v = 0; v < m.nv; ++v)
    {
      if(m.vertex_out[v] < 0 || m.is_border_vertex(v)) continue;
      bool interior = true;
      ring.clear();
      int g = m.vertex_out[v];
      std::vector<int> out;
      do {
        if(!in_domain(m.face(g))) interior = false;
        out.push_back(g);
        ring.push_back(val(g));
        g = m.rotate_ccw(g);
      } while(g != m.vertex_out[v]);
      if(!interior) continue;
      vertex_interior[v] = 1;
      // exact winding number of the closed polygon ring[0..k-1] around the origin (crossings of the ray y = 0, x > 0)
      int wn = 0;
      bool deg = false;
      const std::size_t k = ring.size();
      for(std::size_t i = 0; i < k; ++i)
      {
        const auto a = ring[i], b = ring[(i + 1) % k];
        if(a == std::complex<double>(0., 0.)) deg = true;
        const int o = orient(a.real(), a.imag(), b.real(), b.imag(), 0., 0.);
        if(o == 0 && (a.real() * b.real() <= 0) && (a.imag() * b.imag() <= 0)) deg = true;
        if(a.imag() <= 0) { if(b.imag() > 0 && o > 0) ++wn; }
        else if(b.imag() <= 0 && o < 0) --wn;
      }
      if(deg)
      {
        // the origin is on the ring: fall back on the angle sum, and mark the vertex singular
        double th = 0;
        for(std::size_t i = 0; i < k; ++i) th += std::arg(ring[(i + 1) % k] / ring[i]);
        wn = int(std::lround(th / (2 * M_PI)));
        degenerate_ring[v] = 1;
      }
      winding[v] = wn;
      winding_excess += wn - 1;
      for(int t = 0; t < 4; ++t)
      {
        // sign of Re(e^{iθ}ω) with a symbolic perturbation: 0 counts as + on the canonical halfedge
        auto positive = [&](int h) {
          const std::complex<double> z = w[h >> 1];
          const double x = c4[t] * z.real() - s4[t] * z.imag();
          const bool canon_pos = x >= 0;
          return (h & 1) ? !canon_pos : canon_pos;
        };
        int sc = 0;
        for(std::size_t i = 0; i < out.size(); ++i)
          if(positive(out[i]) != positive(out[(i + 1) % out.size()])) ++sc;
        sign_changes[t][v] = static_cast<unsigned char>(std::min(sc, 255));
      }
    }
    for(int t = 0; t < 4; ++t)
    {
      vertex_index_sum[t] = face_index_sum[t] = 0;
      extrema[t] = saddles[t] = 0;
      for(int v = 0; v < m.nv; ++v)
      {
        if(!vertex_interior[v]) continue;
        const int sc = sign_changes[t][v];
        vertex_index_sum[t] += 2 - sc; // 2·ind(v)
        if(sc == 0) ++extrema[t];
        if(sc >= 4) ++saddles[t];
      }
      for(int f = 0; f < m.nf; ++f)
      {
        if(!in_domain(f)) continue;
        int sc = 0;
        auto positive = [&](int h) {
          const std::complex<double> z = w[h >> 1];
          const bool canon_pos = c4[t] * z.real() - s4[t] * z.imag() >= 0;
          return (h & 1) ? !canon_pos : canon_pos;
        };
        for(int i = 0; i < 3; ++i)
          if(positive(m.face_he[f][i]) != positive(m.face_he[f][(i + 1) % 3])) ++sc;
        face_index_sum[t] += 2 - sc;
      }
    }
    build_clusters(m, opt);
  }

  bool vertex_singular(int v) const
  {
    if(!vertex_interior[v]) return false;
    if(winding[v] != 1 || degenerate_ring[v]) return true;
    for(int t = 0; t < 4; ++t)
      if(sign_changes[t][v] != 2) return true;
    return false;
  }
  bool face_singular(int f) const { return orientation[f] == 0 || orientation[f] == -1; }

  void build_clusters(const Indexed_mesh& m, const Zero_options& opt)
  {
    const std::vector<std::vector<int>> members = singular_components(m);
    std::vector<int> mult(members.size());
    for(std::size_t c = 0; c < members.size(); ++c) mult[c] = cluster_multiplicity(m, members[c]);
    spurious_found = int(std::count_if(mult.begin(), mult.end(), [](int x) { return x <= 0; }));
    std::vector<int> parent_cluster(members.size());
    std::iota(parent_cluster.begin(), parent_cluster.end(), 0);
    std::vector<char> was_merged(members.size(), 0);
    spurious_merged = 0;
    if(opt.merge_rings > 0) merge_spurious_clusters(m, members, mult, opt.merge_rings, parent_cluster, was_merged);
    spurious_left = spurious_found - spurious_merged;
    assemble_clusters(m, members, mult, parent_cluster, was_merged);
    for(Zero_cluster& z : clusters) locate_cluster(m, z);
    count_singular_outside_clusters(m);
  }

  // the connected components of the singular vertices and faces (nodes: vertices [0, nv), faces
  // [nv, nv+nf); adjacent through edges and corners), by union-find
  std::vector<std::vector<int>> singular_components(const Indexed_mesh& m) const
  {
    const int N = m.nv + m.nf;
    std::vector<int> uf(N);
    std::iota(uf.begin(), uf.end(), 0);
    auto find = [&](int x) { while(uf[x] != x) { uf[x] = uf[uf[x]]; x = uf[x]; } return x; };
    auto unite = [&](int a, int b) { a = find(a); b = find(b); if(a != b) uf[std::max(a, b)] = std::min(a, b); };
    std::vector<char> sing(N, 0);
    for(int v = 0; v < m.nv; ++v) sing[v] = vertex_singular(v);
    for(int f = 0; f < m.nf; ++f) sing[m.nv + f] = face_singular(f);
    for(int e = 0; e < m.ne; ++e)
    {
      const int a = m.source(2 * e), b = m.target(2 * e);
      if(sing[a] && sing[b]) unite(a, b);
      const int f0 = m.face(2 * e), f1 = m.face(2 * e + 1);
      if(f0 >= 0 && f1 >= 0 && sing[m.nv + f0] && sing[m.nv + f1]) unite(m.nv + f0, m.nv + f1);
    }
    for(int f = 0; f < m.nf; ++f)
      if(sing[m.nv + f])
        for(int k = 0; k < 3; ++k)
          if(sing[m.face_vertex(f, k)]) unite(m.nv + f, m.face_vertex(f, k));
    std::vector<int> cid(N, -1);
    std::vector<std::vector<int>> members;
    for(int x = 0; x < N; ++x)
    {
      if(!sing[x]) continue;
      const int r = find(x);
      if(cid[r] < 0) { cid[r] = int(members.size()); members.emplace_back(); }
      members[cid[r]].push_back(x);
    }
    return members;
  }

  // the multiplicity of a component: winding - 1 per vertex, 1 per flipped face
  int cluster_multiplicity(const Indexed_mesh& m, const std::vector<int>& mem) const
  {
    long s = 0;
    for(int x : mem)
    {
      if(x < m.nv) s += winding[x] - 1;
      else if(orientation[x - m.nv] < 0) s += 1;
    }
    return int(s);
  }

  // the vertices of a component: its own and the corners of its faces
  static std::vector<int> component_vertices(const Indexed_mesh& m, const std::vector<int>& mem)
  {
    std::vector<int> vs;
    for(int x : mem)
    {
      if(x < m.nv) vs.push_back(x);
      else for(int k = 0; k < 3; ++k) vs.push_back(m.face_vertex(x - m.nv, k));
    }
    std::sort(vs.begin(), vs.end());
    vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
    return vs;
  }

  // repair by merging: every spurious component (multiplicity <= 0) grows ring by ring, up to
  // `merge_rings`, and joins the first positive one it meets (`parent_cluster`, `was_merged`)
  void merge_spurious_clusters(const Indexed_mesh& m, const std::vector<std::vector<int>>& members,
                               const std::vector<int>& mult, int merge_rings, std::vector<int>& parent_cluster,
                               std::vector<char>& was_merged)
  {
    std::vector<int> owner(m.nv, -1); // cluster owning a vertex (its own or a corner of its faces)
    for(std::size_t c = 0; c < members.size(); ++c)
      if(mult[c] > 0)
        for(int v : component_vertices(m, members[c])) owner[v] = int(c);
    for(std::size_t c = 0; c < members.size(); ++c)
    {
      if(mult[c] > 0) continue;
      std::vector<int> front = component_vertices(m, members[c]);
      std::vector<char> visited(m.nv, 0);
      for(int v : front) visited[v] = 1;
      int target = -1;
      for(int ring = 0; ring <= merge_rings && target < 0; ++ring)
      {
        for(int v : front)
          if(owner[v] >= 0) { target = owner[v]; break; }
        if(target >= 0 || ring == merge_rings) break;
        grow_vertex_front(m, front, visited);
      }
      if(target >= 0)
      {
        parent_cluster[c] = target;
        was_merged[target] = 1;
        ++spurious_merged;
      }
    }
  }

  // the final clusters (`clusters`): the components, merged ones joined to their parent
  void assemble_clusters(const Indexed_mesh& m, const std::vector<std::vector<int>>& members, const std::vector<int>& mult,
                         const std::vector<int>& parent_cluster, const std::vector<char>& was_merged)
  {
    clusters.clear();
    std::vector<int> final_id(members.size(), -1);
    for(std::size_t c = 0; c < members.size(); ++c)
    {
      const int p = parent_cluster[c];
      if(final_id[p] < 0) { final_id[p] = int(clusters.size()); clusters.emplace_back(); }
      Zero_cluster& z = clusters[final_id[p]];
      for(int x : members[c])
      {
        if(x < m.nv) z.vertices.push_back(x);
        else z.faces.push_back(x - m.nv);
      }
      z.multiplicity += mult[c];
      if(was_merged[p]) z.merged = true;
    }
  }

  // the position of a cluster (its vertex of the largest winding above 1, else the mean of its
  // flipped faces, its faces or its vertices) and whether it touches the boundary
  void locate_cluster(const Indexed_mesh& m, Zero_cluster& z) const
  {
    std::sort(z.vertices.begin(), z.vertices.end());
    std::sort(z.faces.begin(), z.faces.end());
    int best = -1;
    for(int v : z.vertices)
      if(winding[v] > 1 && (best < 0 || winding[v] > winding[best])) best = v;
    if(best >= 0)
    {
      z.position = m.input_point(best);
      z.representative_vertex = best;
    }
    else
    {
      std::array<double, 3> s{{0., 0., 0.}};
      int n = 0;
      const bool any_flip = std::any_of(z.faces.begin(), z.faces.end(), [&](int f) { return orientation[f] < 0; });
      for(int f : z.faces)
      {
        if(any_flip && orientation[f] >= 0) continue;
        for(int k = 0; k < 3; ++k)
          for(int d = 0; d < 3; ++d) s[d] += m.point[m.face_vertex(f, k)][d] / 3.;
        ++n;
      }
      if(n == 0)
        for(int v : z.vertices) { for(int d = 0; d < 3; ++d) s[d] += m.point[v][d]; ++n; }
      for(int d = 0; d < 3; ++d) s[d] /= std::max(n, 1);
      z.position = m.normalization.from_unit(s); // the mean is taken in the unit box
    }
    for(int f : z.faces)
      for(int k = 0; k < 3; ++k)
        if(!vertex_interior[m.face_vertex(f, k)]) z.on_boundary = true;
    for(int v : z.vertices)
      for(int g = m.vertex_out[v], g0 = g;;)
      {
        if(!vertex_interior[m.target(g)]) z.on_boundary = true;
        g = m.rotate_cw(g);
        if(g == g0) break;
      }
  }

  // independent verification: nothing singular outside the clusters
  void count_singular_outside_clusters(const Indexed_mesh& m)
  {
    std::vector<char> in_cluster_v(m.nv, 0), in_cluster_f(m.nf, 0);
    for(const auto& z : clusters)
    {
      for(int v : z.vertices) in_cluster_v[v] = 1;
      for(int f : z.faces) in_cluster_f[f] = 1;
    }
    faces_outside_flipped = vertices_outside_irregular = 0;
    for(int f = 0; f < m.nf; ++f)
      if(orientation[f] != 2 && orientation[f] <= 0 && !in_cluster_f[f]) ++faces_outside_flipped;
    for(int v = 0; v < m.nv; ++v)
      if(vertex_interior[v] && (winding[v] != 1 || degenerate_ring[v]) && !in_cluster_v[v]) ++vertices_outside_irregular;
  }

  int multiplicity_total() const
  {
    int s = 0;
    for(const auto& z : clusters) s += z.multiplicity;
    return s;
  }
  int clusters_with_nonpositive_multiplicity() const
  {
    return int(std::count_if(clusters.begin(), clusters.end(), [](const Zero_cluster& z) { return z.multiplicity <= 0; }));
  }
};

} // namespace internal
} // namespace Manifold_splines

/// \ingroup PkgManifoldSplinesRef
/// The zeros of a complex 1-form on a triangle mesh (the form is given by its canonical edge values,
/// i.e. the edge vectors of the developed image triangles).
///
/// \tparam TriangleMesh a model of `FaceListGraph`
template <class TriangleMesh>
class One_form_zeros
{
public:
  /// the index tables of the mesh (numbering of its vertices, edges and faces), shared by the objects
  /// of the package built on the same mesh
  using Index = Manifold_splines::internal::Face_graph_index<TriangleMesh>;
  /// a vertex of the mesh
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  /// a face of the mesh
  using face_descriptor = typename boost::graph_traits<TriangleMesh>::face_descriptor;

  /// Analyses `omega` (one complex value per edge, canonical orientation); `face_mask` (empty or one
  /// entry per face, 0 = not part of the domain) restricts the domain, e.g. to the annulus of the
  /// two-pole route.
  One_form_zeros(std::shared_ptr<const Index> index, const Eigen::VectorXcd& omega,
                 const std::vector<int>& face_mask = {}, const Manifold_splines::Zero_options& options = {})
    : index_(std::move(index))
  {
    a_.compute(index_->mesh, omega, face_mask, options);
  }

  /// number of clusters (after merging spurious ones into neighbouring zeros)
  std::size_t number_of_clusters() const { return a_.clusters.size(); }
  /// cluster `i`
  const Manifold_splines::Zero_cluster& cluster(std::size_t i) const { return a_.clusters[i]; }
  /// all clusters
  const std::vector<Manifold_splines::Zero_cluster>& clusters() const { return a_.clusters; }
  /// the singular vertices of cluster `i`
  std::vector<vertex_descriptor> cluster_vertices(std::size_t i) const
  {
    std::vector<vertex_descriptor> r;
    for(int v : a_.clusters[i].vertices) r.push_back(index_->vertices[v]);
    return r;
  }
  /// the flipped or degenerate faces of cluster `i`
  std::vector<face_descriptor> cluster_faces(std::size_t i) const
  {
    std::vector<face_descriptor> r;
    for(int f : a_.clusters[i].faces) r.push_back(index_->faces[f]);
    return r;
  }
  /// exact winding number of the developed 1-ring of `v` around its image (1 at a regular vertex,
  /// `k+1` at a zero of order `k`); `INT_MIN` on the boundary of the domain
  int winding(vertex_descriptor v) const { return a_.winding[index_->index(v)]; }
  /// orientation of the image of `f`: +1, 0 (degenerate) or −1 (flipped)
  int image_orientation(face_descriptor f) const { return a_.orientation[index_->face_index(f)]; }
  /// number of flipped image faces `F₋`
  int number_of_flipped_faces() const { return a_.flipped; }
  /// number of degenerate (zero-area) image faces
  int number_of_degenerate_faces() const { return a_.degenerate; }
  /// `Σ_v (w_v − 1)` over the interior vertices; equals `2g − 2 − F₋` on a closed surface
  long winding_excess() const { return a_.winding_excess; }
  /// `Σ_v (2 − sc(v))` (twice the vertex index sum of Gortler–Gotsman–Thurston) for `Re(e^{iθ}ω)`, θ = tπ/4
  long twice_vertex_index_sum(int t) const { return a_.vertex_index_sum[t]; }
  /// `Σ_f (2 − sc(f))` for `Re(e^{iθ}ω)`, θ = tπ/4
  long twice_face_index_sum(int t) const { return a_.face_index_sum[t]; }
  /// vertices with no sign change of `Re(e^{iθ}ω)` (extrema; none for a harmonic form with positive weights)
  int number_of_extrema(int t) const { return a_.extrema[t]; }
  /// vertices with ≥ 4 sign changes (saddles)
  int number_of_saddles(int t) const { return a_.saddles[t]; }
  /// `Σ multiplicity` over the clusters
  int multiplicity_total() const { return a_.multiplicity_total(); }
  /// spurious clusters (multiplicity ≤ 0) found before merging
  int spurious_clusters_found() const { return a_.spurious_found; }
  /// spurious clusters merged into a neighbouring zero cluster
  int spurious_clusters_merged() const { return a_.spurious_merged; }
  /// spurious clusters left (isolated flip pairs)
  int spurious_clusters_left() const { return a_.spurious_left; }
  /// flipped or degenerate faces outside every cluster (0 by construction; verified)
  int flipped_faces_outside_zeros() const { return a_.faces_outside_flipped; }

  /// Throws `Manifold_splines::Numerical_failure` unless the developing map is locally injective
  /// outside the clusters and every cluster has multiplicity ≥ 1 (the user manual).
  void check() const
  {
    if(a_.faces_outside_flipped > 0 || a_.vertices_outside_irregular > 0)
      throw Manifold_splines::Numerical_failure(
        "zero location: " + std::to_string(a_.faces_outside_flipped) + " flipped/degenerate faces and " +
        std::to_string(a_.vertices_outside_irregular) + " irregular vertices outside the zero clusters");
    const int bad = a_.clusters_with_nonpositive_multiplicity();
    if(bad > 0)
      throw Manifold_splines::Numerical_failure(
        "zero location: " + std::to_string(bad) + " cluster(s) of multiplicity <= 0 remain (spurious flip "
        "pairs: the developing map is not locally injective there; refine the mesh locally or choose "
        "other coefficients)");
  }
  /// true if `check()` would not throw
  bool is_valid() const
  {
    return a_.faces_outside_flipped == 0 && a_.vertices_outside_irregular == 0 &&
           a_.clusters_with_nonpositive_multiplicity() == 0;
  }
  /// \cond INTERNAL
  const Manifold_splines::internal::Zero_analysis& analysis() const { return a_; }
  /// \endcond

private:
  std::shared_ptr<const Index> index_;
  Manifold_splines::internal::Zero_analysis a_;
};

} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_ONE_FORM_ZEROS_H
