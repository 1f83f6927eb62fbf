// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_HOMOLOGY_BASIS_H
#define CGAL_MANIFOLD_SPLINES_HOMOLOGY_BASIS_H

/// \file Homology_basis.h
/// Combinatorial topology of a triangle mesh: Euler characteristic, boundary loops and genus per
/// connected component, and a basis of the first homology by tree–cotree (Eppstein 2003), with
/// primal loops (halfedge cycles) and dual loops (the halfedges a dual cycle crosses).
/// Everything here is decided by integers; edge lengths only choose *which* valid generators.

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>

#include <CGAL/Default.h>
#include <CGAL/assertions.h>

#include <algorithm>
#include <deque>
#include <functional>
#include <memory>
#include <queue>
#include <utility>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// How the primal spanning tree of the tree–cotree construction is grown.
enum class Generator_tree
{
  /// breadth-first trees: fastest, long and irregular loops
  BREADTH_FIRST,
  /// shortest-path (Dijkstra, edge length) primal tree and a maximum spanning dual tree for the
  /// loop length `d(u)+d(v)+|uv|` (greedy short generators of Erickson–Whittlesey): loops through
  /// the root that are geometrically short
  SHORTEST_PATH
};

/// \ingroup PkgManifoldSplinesRef
/// Options of `CGAL::Homology_basis`.
struct Homology_options
{
  Generator_tree tree = Generator_tree::SHORTEST_PATH; ///< how the primal spanning tree is grown
};

/// \ingroup PkgManifoldSplinesRef
/// Topological invariants of one connected component.
struct Component_topology
{
  /// \var std::size_t vertices
  /// number of vertices `V`
  /// \var std::size_t edges
  /// number of edges `E`
  /// \var std::size_t faces
  /// number of faces `F`
  std::size_t vertices = 0, edges = 0, faces = 0;
  std::size_t boundary_loops = 0; ///< number of boundary loops `b`
  long euler_characteristic = 0; ///< `V − E + F`
  long genus = 0;                ///< `(2 − χ − b) / 2`
  std::size_t number_of_generators = 0; ///< `2g` closed, `2g + b − 1` with boundary
};

namespace internal {

/// Tree–cotree on an indexed mesh; halfedges are local ids.
struct Tree_cotree
{
  std::vector<int> vertex_parent_he; // parent -> v, -1 at roots
  std::vector<int> vertex_depth;
  std::vector<double> vertex_distance;
  std::vector<int> dual_parent_he;   // crossing parent -> node (node(opposite) = node), -1 at roots
  std::vector<int> dual_depth;
  std::vector<char> in_tree, in_cotree; // per edge
  std::vector<int> leftover;            // edges
  std::vector<std::vector<int>> primal_loops, dual_loops;
  std::vector<int> generator_component;
  std::vector<std::vector<int>> boundary_loops; // border halfedge cycles
  std::vector<int> boundary_loop_component;
  std::vector<Component_topology> components;
  std::size_t tree_edges = 0, cotree_edges = 0;

  const Indexed_mesh* m = nullptr;
  int dual_node(int h) const { return m->face(h) >= 0 ? m->face(h) : m->nf + m->vertex_component[m->target(h)]; }

  void compute(const Indexed_mesh& mesh, Generator_tree mode)
  {
    m = &mesh;
    count_component_topology();
    grow_primal_tree(mode);
    tree_edges = std::count(in_tree.begin(), in_tree.end(), char(1));
    if(mode == Generator_tree::BREADTH_FIRST) grow_dual_tree_breadth_first();
    else grow_dual_maximum_spanning_tree();
    cotree_edges = std::count(in_cotree.begin(), in_cotree.end(), char(1));
    collect_generators();
  }

  // the counts of every component, its boundary loops, Euler characteristic, genus and the number
  // of generators Euler's formula predicts (checked against the leftover edges at the end)
  void count_component_topology()
  {
    const Indexed_mesh& mesh = *m;
    const int nv = mesh.nv, ne = mesh.ne, nf = mesh.nf, nc = mesh.number_of_components;
    components.assign(nc, Component_topology());
    for(int v = 0; v < nv; ++v)
      if(mesh.vertex_component[v] >= 0) ++components[mesh.vertex_component[v]].vertices;
    for(int e = 0; e < ne; ++e) ++components[mesh.vertex_component[mesh.target(2 * e)]].edges;
    for(int f = 0; f < nf; ++f) ++components[mesh.face_component[f]].faces;
    // boundary loops
    std::vector<char> seen(2 * std::size_t(ne), 0);
    for(int h = 0; h < 2 * ne; ++h)
    {
      if(!mesh.is_border(h) || seen[h]) continue;
      std::vector<int> loop;
      int g = h;
      do { seen[g] = 1; loop.push_back(g); g = mesh.next(g); } while(g != h);
      boundary_loops.push_back(std::move(loop));
      const int c = mesh.vertex_component[mesh.target(h)];
      boundary_loop_component.push_back(c);
      ++components[c].boundary_loops;
    }
    for(auto& c : components)
    {
      c.euler_characteristic = long(c.vertices) - long(c.edges) + long(c.faces);
      c.genus = (2 - c.euler_characteristic - long(c.boundary_loops)) / 2;
      c.number_of_generators = std::size_t(c.boundary_loops == 0 ? 2 - c.euler_characteristic
                                                                 : 1 - c.euler_characteristic);
    }
  }

  // the primal spanning tree, one root per component (its smallest vertex index), grown as `mode` says
  void grow_primal_tree(Generator_tree mode)
  {
    const Indexed_mesh& mesh = *m;
    const int nv = mesh.nv, nc = mesh.number_of_components;
    vertex_parent_he.assign(nv, -1);
    vertex_depth.assign(nv, -1);
    vertex_distance.assign(nv, 0.);
    in_tree.assign(mesh.ne, 0);
    std::vector<char> root_done(nc, 0);
    for(int r = 0; r < nv; ++r)
    {
      const int c = mesh.vertex_component[r];
      if(c < 0 || root_done[c]) continue;
      root_done[c] = 1;
      vertex_depth[r] = 0;
      if(mode == Generator_tree::BREADTH_FIRST) grow_primal_breadth_first(r);
      else grow_primal_shortest_paths(r, c);
    }
  }

  // the tree of component of root `r` by breadth-first search
  void grow_primal_breadth_first(int r)
  {
    const Indexed_mesh& mesh = *m;
    std::deque<int> q{r};
    while(!q.empty())
    {
      const int u = q.front(); q.pop_front();
      int g = mesh.vertex_out[u];
      do {
        const int w = mesh.target(g);
        if(vertex_depth[w] < 0)
        {
          vertex_depth[w] = vertex_depth[u] + 1;
          vertex_distance[w] = vertex_distance[u] + mesh.edge_length(Indexed_mesh::edge(g));
          vertex_parent_he[w] = g;
          in_tree[Indexed_mesh::edge(g)] = 1;
          q.push_back(w);
        }
        g = mesh.rotate_cw(g);
      } while(g != mesh.vertex_out[u]);
    }
  }

  // the shortest-path tree of component `c` from its root `r` (Dijkstra, ties broken by the
  // smaller halfedge so that the tree does not depend on the queue)
  void grow_primal_shortest_paths(int r, int c)
  {
    const Indexed_mesh& mesh = *m;
    const int nv = mesh.nv;
    using QE = std::pair<double, int>;
    std::priority_queue<QE, std::vector<QE>, std::greater<QE>> q;
    std::vector<char> done(nv, 0);
    std::vector<double>& d = vertex_distance;
    for(int v = 0; v < nv; ++v) if(mesh.vertex_component[v] == c) d[v] = std::numeric_limits<double>::infinity();
    d[r] = 0.;
    q.push({0., r});
    while(!q.empty())
    {
      const auto [du, u] = q.top(); q.pop();
      if(done[u]) continue;
      done[u] = 1;
      if(vertex_parent_he[u] >= 0)
      {
        in_tree[Indexed_mesh::edge(vertex_parent_he[u])] = 1;
        vertex_depth[u] = vertex_depth[mesh.source(vertex_parent_he[u])] + 1;
      }
      int g = mesh.vertex_out[u];
      do {
        const int w = mesh.target(g);
        const double nd = du + mesh.edge_length(Indexed_mesh::edge(g));
        if(!done[w] && (nd < d[w] || (nd == d[w] && vertex_parent_he[w] >= 0 && g < vertex_parent_he[w])))
        {
          d[w] = nd;
          vertex_parent_he[w] = g;
          q.push({nd, w});
        }
        g = mesh.rotate_cw(g);
      } while(g != mesh.vertex_out[u]);
    }
  }

  // the dual tree (faces plus one virtual outside node per component with boundary) avoiding the
  // primal tree, by breadth-first search from every face not reached yet
  void grow_dual_tree_breadth_first()
  {
    const int nd = m->nf + m->number_of_components;
    in_cotree.assign(m->ne, 0);
    dual_parent_he.assign(nd, -1);
    dual_depth.assign(nd, -1);
    auto visit_from = [&](int root) {
      dual_depth[root] = 0;
      std::deque<int> q{root};
      while(!q.empty())
      {
        const int n = q.front(); q.pop_front();
        for_each_dual_halfedge(n, [&](int h) {
          const int e = Indexed_mesh::edge(h);
          if(in_tree[e]) return;
          const int o = dual_node(h ^ 1);
          if(dual_depth[o] >= 0) return;
          dual_depth[o] = dual_depth[n] + 1;
          dual_parent_he[o] = h;
          in_cotree[e] = 1;
          q.push_back(o);
        });
      }
    };
    for(int f = 0; f < m->nf; ++f)
      if(dual_depth[f] < 0) visit_from(f);
  }

  // the dual tree as the maximum spanning tree of the dual graph for the loop length
  // (Erickson–Whittlesey greedy), then oriented from a root per dual component
  void grow_dual_maximum_spanning_tree()
  {
    const Indexed_mesh& mesh = *m;
    const int ne = mesh.ne, nf = mesh.nf, nd = nf + mesh.number_of_components;
    in_cotree.assign(ne, 0);
    std::vector<std::pair<double, int>> cand;
    cand.reserve(ne);
    for(int e = 0; e < ne; ++e)
      if(!in_tree[e])
        cand.push_back({vertex_distance[mesh.target(2 * e)] + vertex_distance[mesh.source(2 * e)] +
                          mesh.edge_length(e), e});
    std::sort(cand.begin(), cand.end(), [](const auto& a, const auto& b) {
      return a.first > b.first || (a.first == b.first && a.second < b.second);
    });
    std::vector<int> uf(nd);
    std::iota(uf.begin(), uf.end(), 0);
    auto find = [&](int x) { while(uf[x] != x) { uf[x] = uf[uf[x]]; x = uf[x]; } return x; };
    std::vector<std::vector<int>> tree_adj(nd);
    for(const auto& [len, e] : cand)
    {
      const int a = find(dual_node(2 * e)), b = find(dual_node(2 * e + 1));
      if(a == b) continue;
      uf[a] = b;
      in_cotree[e] = 1;
      tree_adj[dual_node(2 * e)].push_back(2 * e);
      tree_adj[dual_node(2 * e + 1)].push_back(2 * e + 1);
    }
    dual_parent_he.assign(nd, -1);
    dual_depth.assign(nd, -1);
    for(int root = 0; root < nd; ++root)
    {
      if(dual_depth[root] >= 0 || (tree_adj[root].empty() && !(root < nf))) continue;
      dual_depth[root] = 0;
      std::deque<int> q{root};
      while(!q.empty())
      {
        const int n = q.front(); q.pop_front();
        for(int h : tree_adj[n])
        {
          const int o = dual_node(h ^ 1);
          if(dual_depth[o] >= 0) continue;
          dual_depth[o] = dual_depth[n] + 1;
          dual_parent_he[o] = h;
          q.push_back(o);
        }
      }
    }
  }

  // the generators: one primal and one dual loop per edge in neither tree, as many per component
  // as Euler's formula says (else the trees are wrong)
  void collect_generators()
  {
    const Indexed_mesh& mesh = *m;
    const int ne = mesh.ne, nc = mesh.number_of_components;
    for(int e = 0; e < ne; ++e)
      if(!in_tree[e] && !in_cotree[e]) leftover.push_back(e);
    for(int e : leftover)
    {
      primal_loops.push_back(primal_loop(2 * e));
      dual_loops.push_back(dual_loop(2 * e));
      generator_component.push_back(mesh.vertex_component[mesh.target(2 * e)]);
    }
    std::vector<std::size_t> count(nc, 0);
    for(int c : generator_component) ++count[c];
    for(int c = 0; c < nc; ++c)
      if(count[c] != components[c].number_of_generators)
        throw Numerical_failure("tree-cotree: component " + std::to_string(c) + " has " +
                                std::to_string(count[c]) + " leftover edges, Euler's formula wants " +
                                std::to_string(components[c].number_of_generators));
  }

  template <class Fn>
  void for_each_dual_halfedge(int n, Fn fn) const
  {
    // halfedges h with dual_node(h) == n
    if(n < m->nf) { for(int k = 0; k < 3; ++k) fn(m->face_he[n][k]); return; }
    const int c = n - m->nf;
    for(std::size_t i = 0; i < boundary_loops.size(); ++i)
      if(boundary_loop_component[i] == c)
        for(int h : boundary_loops[i]) fn(h);
  }

  /// a -> b along h, then b up the tree to the common ancestor and down to a
  std::vector<int> primal_loop(int h) const
  {
    int a = m->source(h), b = m->target(h);
    std::vector<int> up, down; // up: from b (child -> parent), down: collected from a (parent -> child), reversed
    while(vertex_depth[b] > vertex_depth[a]) { up.push_back(vertex_parent_he[b] ^ 1); b = m->source(vertex_parent_he[b]); }
    while(vertex_depth[a] > vertex_depth[b]) { down.push_back(vertex_parent_he[a]); a = m->source(vertex_parent_he[a]); }
    while(a != b)
    {
      up.push_back(vertex_parent_he[b] ^ 1); b = m->source(vertex_parent_he[b]);
      down.push_back(vertex_parent_he[a]); a = m->source(vertex_parent_he[a]);
    }
    std::vector<int> loop{h};
    loop.insert(loop.end(), up.begin(), up.end());
    loop.insert(loop.end(), down.rbegin(), down.rend());
    return loop;
  }

  /// Crosses h from dual_node(h) to n1 = dual_node(opposite h), then n1 up the cotree and down back
  /// to dual_node(h). Every listed halfedge k is crossed from dual_node(k) to dual_node(opposite k).
  std::vector<int> dual_loop(int h) const
  {
    int a = dual_node(h), b = dual_node(h ^ 1);
    std::vector<int> up, down;
    while(dual_depth[b] > dual_depth[a]) { up.push_back(dual_parent_he[b] ^ 1); b = dual_node(dual_parent_he[b]); }
    while(dual_depth[a] > dual_depth[b]) { down.push_back(dual_parent_he[a]); a = dual_node(dual_parent_he[a]); }
    while(a != b)
    {
      up.push_back(dual_parent_he[b] ^ 1); b = dual_node(dual_parent_he[b]);
      down.push_back(dual_parent_he[a]); a = dual_node(dual_parent_he[a]);
    }
    std::vector<int> loop{h};
    loop.insert(loop.end(), up.begin(), up.end());
    loop.insert(loop.end(), down.rbegin(), down.rend());
    return loop;
  }
};

} // namespace internal

} // namespace Manifold_splines

/// \ingroup PkgManifoldSplinesRef
/// Homology generators of a triangle mesh by tree–cotree.
///
/// On a closed component of genus `g` there are `2g` generators, on a component with `b > 0`
/// boundary loops `2g + b − 1` (the dual tree then has one virtual node "outside" that every
/// boundary edge connects to). Generator `i` comes as
/// - a *primal loop*: a closed cycle of halfedges, starting with the leftover edge's canonical halfedge;
/// - a *dual loop*: the halfedges it crosses, each from its face to the face of its opposite
///   (a null face stands for the outside node); the cochain that is `+1` on these halfedges is a
///   closed 1-form (see `CGAL::Harmonic_one_form_basis`), and its period on primal loop `j` is `δ_ij`.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `HalfedgeListGraph` whose faces are triangles
/// \tparam VertexPointMap a readable property map from vertices to 3D points (only used to choose
///         short generators); `Default` is the internal point map
template <class TriangleMesh, class VertexPointMap = Default>
class Homology_basis
{
public:
  /// a halfedge of the mesh
  using halfedge_descriptor = typename boost::graph_traits<TriangleMesh>::halfedge_descriptor;
  /// \cond INTERNAL
  using Index = Manifold_splines::internal::Face_graph_index<TriangleMesh>;
  /// \endcond

  /// Computes everything. Named parameters: `vertex_point_map`.
  /// \throws Manifold_splines::Invalid_input on a non-triangle, non-manifold or inconsistently oriented mesh
  template <class NamedParameters = parameters::Default_named_parameters>
  explicit Homology_basis(const TriangleMesh& tm,
                          const Manifold_splines::Homology_options& options = {},
                          const NamedParameters& np = parameters::default_values())
    : index_(std::make_shared<Index>(tm, Manifold_splines::internal::vertex_point_map_of(tm, np)))
  {
    tc_.compute(index_->mesh, options.tree);
  }

  /// Reuses an existing index (internal use by the other classes of the package).
  Homology_basis(std::shared_ptr<const Index> index, const Manifold_splines::Homology_options& options)
    : index_(std::move(index))
  {
    tc_.compute(index_->mesh, options.tree);
  }

  /// number of connected components (isolated vertices are ignored)
  std::size_t number_of_components() const { return tc_.components.size(); }
  /// invariants of component `c`
  const Manifold_splines::Component_topology& component(std::size_t c) const { return tc_.components[c]; }
  /// sum of the genera of all components
  long genus() const { long g = 0; for(const auto& c : tc_.components) g += c.genus; return g; }
  /// `V − E + F` over the whole mesh (isolated vertices excluded)
  long euler_characteristic() const { long x = 0; for(const auto& c : tc_.components) x += c.euler_characteristic; return x; }
  /// number of boundary loops
  std::size_t number_of_boundary_loops() const { return tc_.boundary_loops.size(); }
  /// boundary loop `i` as a cycle of border halfedges (`is_border(h, tm)` holds)
  std::vector<halfedge_descriptor> boundary_loop(std::size_t i) const { return to_descriptors(tc_.boundary_loops[i]); }

  /// number of generators over all components
  std::size_t number_of_generators() const { return tc_.leftover.size(); }
  /// closed halfedge cycle of generator `i`
  std::vector<halfedge_descriptor> primal_loop(std::size_t i) const { return to_descriptors(tc_.primal_loops[i]); }
  /// halfedges crossed by the dual loop of generator `i`, each from `face(h)` to `face(opposite(h))`
  std::vector<halfedge_descriptor> dual_loop(std::size_t i) const { return to_descriptors(tc_.dual_loops[i]); }
  /// the component of generator `i`
  std::size_t generator_component(std::size_t i) const { return std::size_t(tc_.generator_component[i]); }
  /// number of edges of the primal spanning forest (`V − #components`)
  std::size_t primal_tree_size() const { return tc_.tree_edges; }
  /// number of edges of the dual spanning forest (`F − 1` per closed component, `F` with boundary)
  std::size_t dual_tree_size() const { return tc_.cotree_edges; }

  /// \cond INTERNAL
  const Index& index() const { return *index_; }
  std::shared_ptr<const Index> shared_index() const { return index_; }
  const Manifold_splines::internal::Tree_cotree& tree_cotree() const { return tc_; }
  /// \endcond

private:
  std::vector<halfedge_descriptor> to_descriptors(const std::vector<int>& l) const
  {
    std::vector<halfedge_descriptor> r;
    r.reserve(l.size());
    for(int h : l) r.push_back(index_->halfedges[h]);
    return r;
  }

  std::shared_ptr<const Index> index_;
  Manifold_splines::internal::Tree_cotree tc_;
};

} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_HOMOLOGY_BASIS_H
