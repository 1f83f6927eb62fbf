// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_DOMAIN_REFINEMENT_H
#define CGAL_MANIFOLD_SPLINES_DOMAIN_REFINEMENT_H

/// \file Domain_refinement.h
/// Local red-green refinement of a spline domain that carries the closed 1-form of its affine
/// atlas. The form is transferred exactly: in every old face the form integrates to an affine
/// development, new vertices are edge midpoints of that development, and the form on a new halfedge
/// is the difference of its end points there. The refined atlas is therefore the same flat structure
/// with the same singular points, and every old surface point keeps its position.

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Atlas_form.h>

#include <CGAL/Surface_mesh.h>

#include <Eigen/Dense>

#include <array>
#include <complex>
#include <map>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// Where the faces of a refined domain come from: `parent[f]` is the old face (index in the old
/// `faces()` order) of new face `f`, and `corners[f][k]` the barycentric coordinates, in the old
/// face, of the `k`-th vertex of `f` (in `halfedge(f)` order).
struct Domain_refinement_map
{
  std::vector<std::size_t> parent;                           ///< old face of every new face
  std::vector<std::array<std::array<double, 3>, 3>> corners; ///< barycentric coordinates of the new corners in the old face
  /// new faces of every old face
  std::vector<std::vector<std::size_t>> children;
  std::size_t red = 0;   ///< old faces split 1 -> 4
  std::size_t green = 0; ///< old faces split 1 -> 2 (conformity closure)

  /// The new face and barycentric coordinates of the old surface point `(old_face, b)`.
  std::pair<std::size_t, std::array<double, 3>> map_point(std::size_t old_face, const std::array<double, 3>& b) const
  {
    std::size_t best = children[old_face].front();
    std::array<double, 3> best_l{{1, 0, 0}};
    double best_min = -1e300;
    for(std::size_t f : children[old_face]) {
      Eigen::Matrix3d M;
      for(int k = 0; k < 3; ++k)
        for(int m = 0; m < 3; ++m) M(m, k) = corners[f][k][m];
      const Eigen::Vector3d l = M.partialPivLu().solve(Eigen::Vector3d(b[0], b[1], b[2]));
      const double mn = l.minCoeff();
      if(mn > best_min) {
        best_min = mn;
        best = f;
        best_l = {{l(0), l(1), l(2)}};
      }
      if(mn >= 0) break;
    }
    // clamp round-off
    double s = 0;
    for(double& x : best_l) {
      x = (std::max)(0.0, x);
      s += x;
    }
    for(double& x : best_l) x /= s;
    return {best, best_l};
  }
};

namespace internal {

// 1. the edges to split: those of the marked faces, closed under "two split edges make a red face"
template <class Mesh>
std::vector<char> refinement_split_edges(const Mesh& domain, const std::vector<char>& marked)
{
  typedef typename Mesh::Face_index F;
  typedef typename Mesh::Halfedge_index H;
  std::vector<char> split(num_edges(domain), 0);
  for(F f : faces(domain))
    if(marked[std::size_t(f)])
      for(H h : CGAL::halfedges_around_face(halfedge(f, domain), domain)) split[std::size_t(edge(h, domain))] = 1;
  for(bool changed = true; changed;) {
    changed = false;
    for(F f : faces(domain)) {
      int c = 0;
      for(H h : CGAL::halfedges_around_face(halfedge(f, domain), domain)) c += split[std::size_t(edge(h, domain))];
      if(c == 2) {
        for(H h : CGAL::halfedges_around_face(halfedge(f, domain), domain)) split[std::size_t(edge(h, domain))] = 1;
        changed = true;
      }
    }
  }
  return split;
}

// 3. the children of every face (red 1 -> 4, green 1 -> 2, or the face itself) in `refined`, with
// their corners in the old face (`map`) and the developed coordinates of their corners (`dev`)
template <class Point_3>
void add_refined_faces(const CGAL::Surface_mesh<Point_3>& domain, const Atlas_form<CGAL::Surface_mesh<Point_3>>& form,
                       const std::vector<char>& split, const std::vector<typename CGAL::Surface_mesh<Point_3>::Vertex_index>& mid,
                       CGAL::Surface_mesh<Point_3>& refined, Domain_refinement_map& map,
                       std::vector<std::array<std::complex<double>, 3>>& dev)
{
  typedef CGAL::Surface_mesh<Point_3> Mesh;
  typedef typename Mesh::Vertex_index V;
  typedef typename Mesh::Face_index F;
  typedef typename Mesh::Halfedge_index H;
  typedef std::complex<double> cplx;
  map.children.resize(num_faces(domain));
  for(F f : faces(domain)) {
    const H h0 = halfedge(f, domain), h1 = next(h0, domain), h2 = next(h1, domain);
    const std::array<H, 3> hs{{h0, h1, h2}};
    const std::array<V, 3> vs{{source(h0, domain), source(h1, domain), source(h2, domain)}};
    const std::array<cplx, 3> z{{cplx(0), form.values[std::size_t(h0)], form.values[std::size_t(h0)] + form.values[std::size_t(h1)]}};
    // corner k: vertex vs[k]; edge k: from vs[k] to vs[k+1]
    struct Corner { V v; std::array<double, 3> b; };
    auto vertex_corner = [&](int k) { std::array<double, 3> b{{0, 0, 0}}; b[k] = 1; return Corner{vs[k], b}; };
    auto mid_corner = [&](int k) {
      std::array<double, 3> b{{0, 0, 0}};
      b[k] = 0.5;
      b[(k + 1) % 3] = 0.5;
      return Corner{mid[std::size_t(edge(hs[k], domain))], b};
    };
    std::vector<std::array<Corner, 3>> kids;
    int nsplit = 0, which = -1;
    for(int k = 0; k < 3; ++k)
      if(split[std::size_t(edge(hs[k], domain))]) {
        ++nsplit;
        which = k;
      }
    if(nsplit == 3) {
      ++map.red;
      kids.push_back({vertex_corner(0), mid_corner(0), mid_corner(2)});
      kids.push_back({mid_corner(0), vertex_corner(1), mid_corner(1)});
      kids.push_back({mid_corner(2), mid_corner(1), vertex_corner(2)});
      kids.push_back({mid_corner(0), mid_corner(1), mid_corner(2)});
    } else if(nsplit == 1) {
      ++map.green;
      const int k = which;
      kids.push_back({vertex_corner(k), mid_corner(k), vertex_corner((k + 2) % 3)});
      kids.push_back({mid_corner(k), vertex_corner((k + 1) % 3), vertex_corner((k + 2) % 3)});
    } else
      kids.push_back({vertex_corner(0), vertex_corner(1), vertex_corner(2)});
    for(const auto& kid : kids) {
      const F g = refined.add_face(kid[0].v, kid[1].v, kid[2].v);
      if(g == Mesh::null_face())
        throw Numerical_failure("refine_domain: could not insert a child of face " + std::to_string(std::size_t(f)));
      // add_face starts halfedge(g) at an unspecified corner: record corners in halfedge(g) order
      std::array<std::array<double, 3>, 3> corners;
      std::array<cplx, 3> zc;
      H hg = halfedge(g, refined);
      for(int m = 0; m < 3; ++m, hg = next(hg, refined)) {
        const V s = source(hg, refined);
        int k = 0;
        while(kid[k].v != s) ++k;
        corners[m] = kid[k].b;
        zc[m] = kid[k].b[0] * z[0] + kid[k].b[1] * z[1] + kid[k].b[2] * z[2];
      }
      if(std::size_t(g) != map.parent.size()) throw Numerical_failure("refine_domain: unexpected face numbering");
      map.parent.push_back(std::size_t(f));
      map.corners.push_back(corners);
      map.children[std::size_t(f)].push_back(std::size_t(g));
      dev.push_back(zc);
    }
  }
}

// 4. the form on the refined halfedges, set once per edge (the opposite halfedge gets the exact
// negative), and the rest of `form` copied
template <class Point_3>
void transfer_form(const CGAL::Surface_mesh<Point_3>& domain, const Atlas_form<CGAL::Surface_mesh<Point_3>>& form,
                   const Domain_refinement_map& map, const std::vector<std::array<std::complex<double>, 3>>& dev,
                   const CGAL::Surface_mesh<Point_3>& refined, Atlas_form<CGAL::Surface_mesh<Point_3>>& refined_form)
{
  typedef CGAL::Surface_mesh<Point_3> Mesh;
  typedef typename Mesh::Face_index F;
  typedef typename Mesh::Halfedge_index H;
  typedef std::complex<double> cplx;
  refined_form.route = form.route;
  refined_form.genus = form.genus;
  refined_form.combinations_tried = form.combinations_tried;
  refined_form.coefficients = form.coefficients;
  refined_form.boundary_loops = form.boundary_loops;
  refined_form.zero_positions = form.zero_positions;
  refined_form.zero_multiplicities = form.zero_multiplicities;
  refined_form.flip_clusters = form.flip_clusters;
  refined_form.values.assign(num_halfedges(refined), cplx(0));
  std::vector<char> set(num_halfedges(refined), 0);
  for(F g : faces(refined)) {
    H h = halfedge(g, refined);
    const F f(static_cast<typename F::size_type>(map.parent[std::size_t(g)]));
    const H f0 = halfedge(f, domain);
    const std::array<H, 3> fh{{f0, next(f0, domain), next(next(f0, domain), domain)}};
    for(int m = 0; m < 3; ++m, h = next(h, refined)) {
      if(set[std::size_t(h)]) continue;
      const auto& bp = map.corners[std::size_t(g)][std::size_t(m)];
      const auto& bq = map.corners[std::size_t(g)][std::size_t((m + 1) % 3)];
      // a piece of an old edge takes its share of the old value (exact also where the old face is
      // not closed, i.e. inside singular clusters, so that its neighbours stay closed); an edge
      // inside an old face takes the difference of the developed end points
      cplx w = dev[std::size_t(g)][(m + 1) % 3] - dev[std::size_t(g)][m];
      for(int k = 0; k < 3; ++k) {
        const int o = (k + 2) % 3;
        if(bp[std::size_t(o)] == 0 && bq[std::size_t(o)] == 0) {
          const std::size_t t = std::size_t((k + 1) % 3);
          w = (bq[t] - bp[t]) * form.values[std::size_t(fh[std::size_t(k)])];
          break;
        }
      }
      refined_form.values[std::size_t(h)] = w;
      set[std::size_t(h)] = 1;
      const H o = opposite(h, refined);
      refined_form.values[std::size_t(o)] = -w;
      set[std::size_t(o)] = 1;
    }
  }
  for(H h : halfedges(refined)) refined_form.halfedge_position.emplace(h, std::size_t(h));
}

} // namespace internal

/// \ingroup PkgManifoldSplinesRef
/// Refines the faces of `domain` flagged in `marked` (by `faces()` position) 1 -> 4 at edge
/// midpoints, closes the refinement conformingly (a face with two or three split edges is split
/// 1 -> 4, one with a single split edge 1 -> 2), and transfers the atlas form `form` exactly to
/// `refined` (see the file comment). Singular clusters keep their vertices; their faces are
/// replaced by the children. Old vertices keep their indices; new vertices follow.
/// \throws Invalid_input if `marked` does not have one entry per face or the form does not match
template <class Point_3>
Domain_refinement_map refine_domain(const CGAL::Surface_mesh<Point_3>& domain,
                                    const Atlas_form<CGAL::Surface_mesh<Point_3>>& form, const std::vector<char>& marked,
                                    CGAL::Surface_mesh<Point_3>& refined, Atlas_form<CGAL::Surface_mesh<Point_3>>& refined_form)
{
  typedef CGAL::Surface_mesh<Point_3> Mesh;
  typedef typename Mesh::Vertex_index V;
  typedef typename Mesh::Face_index F;
  typedef std::complex<double> cplx;
  if(marked.size() != num_faces(domain))
    throw Invalid_input("refine_domain: " + std::to_string(marked.size()) + " flags for " +
                        std::to_string(num_faces(domain)) + " faces");
  if(form.values.size() != num_halfedges(domain))
    throw Invalid_input("refine_domain: the form has " + std::to_string(form.values.size()) + " values for " +
                        std::to_string(num_halfedges(domain)) + " halfedges");
  if(domain.has_garbage()) throw Invalid_input("refine_domain: the domain has garbage; call collect_garbage()");
  const std::vector<char> split = internal::refinement_split_edges(domain, marked);
  // 2. vertices: old ones, then the midpoints
  refined.clear();
  refined_form = Atlas_form<Mesh>();
  for(V v : vertices(domain)) refined.add_vertex(domain.point(v));
  std::vector<V> mid(num_edges(domain));
  for(auto e : edges(domain))
    if(split[std::size_t(e)]) {
      const Point_3& a = domain.point(source(halfedge(e, domain), domain));
      const Point_3& b = domain.point(target(halfedge(e, domain), domain));
      mid[std::size_t(e)] = refined.add_vertex(CGAL::midpoint(a, b));
    }
  Domain_refinement_map map;
  std::vector<std::array<cplx, 3>> dev; // developed corner coordinates of every new face
  internal::add_refined_faces(domain, form, split, mid, refined, map, dev);
  internal::transfer_form(domain, form, map, dev, refined, refined_form);
  // 5. clusters
  for(const auto& c : form.clusters) {
    Singular_cluster<Mesh> r;
    for(V v : c.vertices) r.vertices.push_back(V(std::size_t(v)));
    for(F f : c.faces)
      for(std::size_t g : map.children[std::size_t(f)]) r.faces.push_back(F(g));
    refined_form.clusters.push_back(r);
  }
  return map;
}

} // namespace Manifold_splines
} // namespace CGAL

#endif
