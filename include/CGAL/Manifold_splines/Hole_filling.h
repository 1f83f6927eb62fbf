// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_HOLE_FILLING_H
#define CGAL_MANIFOLD_SPLINES_HOLE_FILLING_H

/// \file Hole_filling.h
/// Filling a hole of a manifold spline (a singular neighbourhood and the faces next to it where the
/// basis is incomplete) by a cubic triangular B-spline patch that minimizes thin-plate energy, fits
/// the data inside the hole and meets the spline with position and normal (G1) constraints along
/// the hole boundary: a KKT system (the user manual).

#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Spline_fitting.h>
#include <CGAL/Manifold_splines/Triangular_bspline_2.h>
#include <CGAL/Manifold_splines/internal/Disk_embedding.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <Eigen/SparseQR>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// Options of `Hole_patch`.
struct Hole_filling_options
{
  int degree = 3;                 ///< degree of the patch (the papers use cubics)
  int constraint_samples_per_edge = 2; ///< constraint points on every hole boundary edge
  int check_samples_per_edge = 16;     ///< points per boundary edge where gap and normal angle are measured
  int rings = 2;                  ///< rings of faces around the hole in the patch's domain (>= 1)
  double fairness = 1e-9;         ///< thin-plate weight over the unit disk of the patch (see the class)
  std::uint64_t seed = 1;         ///< seed of the patch's knot clouds
  /// whether the tangent plane is matched at the constraint samples besides the position
  /// (\f$n\cdot G_s = n\cdot G_t = 0\f$, surfaces only)
  bool normal_constraints = true;
  /// the patch fits the spline at a lattice of (n+1)(n+2)/2 points on every face of the ring around
  /// the hole where the spline is used (instead of the data points there); 0 fits the data there
  int spline_samples_per_face = 4;
  /// boundary loops of the mesh inside the region (every edge next to it: a small hole of the
  /// surface next to a zero) are capped by a fan for the patch's disk, which then covers the cap too
  /// (never evaluated there); without, such a region is an annulus and the patch fails
  bool cap_boundary_loops = true;
};

/// \ingroup PkgManifoldSplinesRef
/// What a `Hole_patch` measured.
struct Hole_patch_report
{
  /// \var std::size_t hole_faces
  /// faces of the hole
  /// \var std::size_t patch_triangles
  /// triangles of the patch's planar domain (the hole, its rings and the caps of boundary loops)
  /// \var std::size_t control_points
  /// control points of the patch (shared control net)
  std::size_t hole_faces = 0, patch_triangles = 0, control_points = 0;
  int rings = 0;                        ///< rings of faces around the hole in the patch's domain
  std::size_t data_points = 0;          ///< data points inside the hole fitted by the patch
  std::size_t spline_samples = 0;       ///< points of the spline around the hole fitted by the patch
  double embedding_uniform_blend = 0;   ///< weight of the uniform part of the disk embedding's weights (0: mean value)
  std::size_t capped_boundary_loops = 0; ///< boundary loops of the mesh inside the patch's region, capped for the patch
  std::size_t constraints = 0;          ///< constraint rows given
  std::size_t independent_constraints = 0; ///< rows kept after the rank-revealing QR
  double constraint_residual_max = 0;   ///< max |C g - d| of the kept rows after the solve
  double kkt_residual = 0;              ///< relative residual of the KKT solve
  double normal_constraint_max = 0;     ///< max |n . G_s|, |n . G_t| / |G_s| at the constraint samples (derivatives from the basis of the constraint rows)
  double position_gap_max = 0;          ///< max |G - F| along the boundary, densely sampled
  double normal_deviation_max_deg = 0;  ///< max angle between the normals of G and F there
  double normal_deviation_at_constraints_max_deg = 0; ///< the same angle at the constraint samples
  double position_gap_mean = 0;         ///< mean |G - F| along the boundary
  /// \var std::size_t spline_normal_flips
  /// boundary samples where the spline's normal opposes the domain face's
  std::size_t spline_normal_flips = 0, patch_normal_flips = 0; ///< the same for the patch's normal
  double normal_deviation_mean_deg = 0; ///< mean angle along the boundary
  /// \var double data_rms
  /// RMS error at the data points inside the hole
  double data_rms = 0, data_max = 0;    ///< largest error there
};

/// \ingroup PkgManifoldSplinesRef
///
/// A patch \f$G(w) = \sum_K g_K D_K(w)\f$ covering one hole of a manifold spline \f$F\f$
/// (`Triangular_bspline_3` over a `CGAL::Surface_mesh` domain).
///
/// The hole \f$H\f$ is a set of faces of the domain mesh (a disk). The patch is a planar DMS spline
/// (`Triangular_bspline_2`) over a convex-combination (mean value, Floater) embedding in the unit
/// disk of \f$H\f$ plus `options.rings` rings of faces around it (fewer when that is not a disk; the
/// weights are blended with uniform ones when the embedding or the patch's knot clouds degenerate), so
/// that the basis is complete on \f$H\f$ (which does not touch the embedding's boundary). Its
/// control points minimize
/// \f[ \|A g - P\|^2 + \lambda_H\, N_P \int_{\mathrm{disk}} \|\mathrm{Hess}\, G\|^2 \f]
/// over the data points of the hole and, on the faces of its first ring where the spline is used,
/// the spline itself at `options.spline_samples_per_face` lattice points per face (\f$N_P\f$ of them; \f$\lambda_H\f$ =
/// `options.fairness`; the plain thin-plate energy of the disk coordinates, which are not conformal)
/// subject to \f$G(w_m) = F(u_m)\f$ and, for surfaces, \f$n_m\cdot G_s(w_m) =
/// n_m\cdot G_t(w_m) = 0\f$ with \f$n_m\f$ the unit normal of \f$F\f$, at samples \f$q_m\f$ on the
/// hole boundary edges. Dependent constraint rows are dropped by a rank-revealing sparse QR of
/// \f$C^T\f$; the KKT system is solved by sparse LU with two steps of iterative refinement. For
/// values of dimension other than 3 only the position constraints are imposed. G1 holds at the
/// samples only; the report measures the gap and the normal angle densely in between.
template <class Spline>
class Hole_patch
{
public:
  /// the domain mesh type of the spline
  typedef typename Spline::Mesh Mesh;
  /// a face of the domain
  typedef typename Mesh::Face_index Face_index;
  /// a vertex of the domain
  typedef typename Mesh::Vertex_index Vertex_index;
  /// a halfedge of the domain
  typedef typename Mesh::Halfedge_index Halfedge_index;
  /// the dimension of the values
  static constexpr int d = Spline::dimension;
  /// the planar DMS spline of the patch, over the disk embedding
  typedef CGAL::Triangular_bspline_2<CGAL::Epick, d> Patch_spline;
  /// a value of the spline and of the patch
  typedef typename Spline::Value Value;

  /// Builds and solves the patch of the hole `hole_faces` of `spline` (whose control points are
  /// already fitted), with `data` the parameters of the data points (those on the faces of the
  /// patch are used) and `values` their values (one row each). `complete` flags the domain triangles where `spline` is used.
  /// `data_weights` (empty: all 1) weighs the data points in the objective.
  /// Without data on the patch the thin-plate energy alone is minimized.
  /// \throws Unsupported_configuration (a `Numerical_failure`) if the hole plus its ring is not a disk
  /// \throws Numerical_failure if no disk embedding with valid knot clouds is found (after blending
  ///         uniform weights in) or the KKT system fails
  Hole_patch(const Spline& spline, const std::vector<Face_index>& hole_faces, const std::vector<char>& complete,
             const std::vector<Surface_parameter<Face_index>>& data, const Eigen::MatrixXd& values,
             const Hole_filling_options& options = Hole_filling_options(), const std::vector<double>& data_weights = {})
    : spline_(spline), fairness_(options.fairness)
  {
    in_hole_.assign(num_faces(spline.mesh()), 0);
    for(Face_index f : hole_faces) in_hole_[std::size_t(f)] = 1;
    report_.hole_faces = hole_faces.size();
    Patch_region region = select_region(hole_faces, options);
    add_region_geometry(region);
    build_patch_spline(region, hole_faces.front(), options);
    std::size_t control_points = 0;
    const std::vector<std::size_t> shared = shared_control_points(control_points);
    report_.control_points = control_points;
    const Eigen::Index N = Eigen::Index(control_points) * d;
    Objective objective;
    objective.b = Eigen::VectorXd::Zero(N);
    add_data_samples(region, complete, data, values, options, data_weights, shared, objective);
    add_thin_plate_energy(region, options.fairness, shared, objective);
    const Eigen::SparseMatrix<double> Q = regularized_objective_matrix(objective, N);
    const Boundary_constraints constraints = boundary_constraints(hole_faces, complete, options, shared, N);
    const std::vector<Eigen::Index> keep = independent_constraint_rows(constraints.C);
    solve_kkt(Q, objective.b, constraints, keep, shared, hole_faces.front());
    measure_constraint_samples(options.constraint_samples_per_edge);
    measure_boundary(options.check_samples_per_edge);
    measure_data_errors(data, values);
  }

  /// the fairness weight the patch was solved with (`Hole_filling_options::fairness`)
  double fairness() const { return fairness_; }
  /// whether `f` is a face of the hole
  bool covers(Face_index f) const { return in_hole_[std::size_t(f)] != 0; }
  /// the patch at the surface point `(f, b)` of a face of the hole (derivatives are with respect to
  /// the disk coordinates of the patch)
  typename Patch_spline::Jet evaluate(Face_index f, const std::array<double, 3>& b, int derivative_order = 0) const
  {
    const long t = triangle_of_face_[std::size_t(f)];
    if(t < 0) throw Invalid_input("Hole_patch::evaluate: face " + std::to_string(std::size_t(f)) + " is not in the patch");
    return patch_->evaluate(std::size_t(t), b, derivative_order);
  }
  /// the disk coordinates of the surface point `(f, b)`
  CGAL::Epick::Point_2 disk_point(Face_index f, const std::array<double, 3>& b) const { return point_of({f, b}); }
  /// the planar spline \f$G\f$ of the patch (over the disk coordinates)
  const Patch_spline& patch() const { return *patch_; }
  /// what the patch measured
  const Hole_patch_report& report() const { return report_; }
  /// Maps the values of the patch by \f$v \mapsto s\,v + c\f$ (the basis is a partition of unity: this
  /// is the patch of the mapped data; for surfaces, `s > 0` and the same map as the spline's, so
  /// that the normals still agree) and the absolute lengths of the report by `s`.
  /// `fit_manifold_spline()` computes in the unit box and maps the result back with it.
  void map_values(double s, const Value& c)
  {
    std::vector<Value> cps = patch_->control_points();
    for(Value& v : cps) v = s * v + c;
    patch_->set_control_points(cps);
    for(double* x : {&report_.constraint_residual_max, &report_.position_gap_max, &report_.position_gap_mean,
                     &report_.data_rms, &report_.data_max})
      *x *= s;
  }
  /// the hole boundary halfedges (hole face on their side)
  const std::vector<Halfedge_index>& boundary() const { return boundary_; }

private:
  struct Boundary_point
  {
    Face_index outside_face;
    std::array<double, 3> outside_b;
    CGAL::Epick::Point_2 w;
  };
  static Eigen::Vector3d unit_normal(const Value& a, const Value& b)
  {
    const Eigen::Vector3d n = Eigen::Vector3d(a.template head<3>()).cross(Eigen::Vector3d(b.template head<3>()));
    const double l = n.norm();
    return l > 0 ? Eigen::Vector3d(n / l) : n;
  }
  // unit normal of the spline oriented like the mesh: a chart may reverse the orientation of the
  // faces (the patch's disk coordinates never do: its triangles are checked counter-clockwise)
  template <class Jet>
  Eigen::Vector3d spline_normal(const Boundary_point& bp, const Jet& Fj) const
  {
    const auto& atlas = spline_.atlas();
    const auto p = atlas.chart_points(atlas.preferred_chart(bp.outside_face), bp.outside_face);
    const Eigen::Vector3d n = unit_normal(Fj.dx, Fj.dy);
    return internal::signed_area_2(p[0], p[1], p[2]) < 0 ? Eigen::Vector3d(-n) : n;
  }
  // point at parameter t on the edge of h (from source to target), seen from the outside face
  Boundary_point boundary_point(Halfedge_index h, double t) const
  {
    const Mesh& tm = spline_.mesh();
    const Halfedge_index o = opposite(h, tm);
    const Face_index g = face(o, tm);
    const Vertex_index a = source(h, tm), bv = target(h, tm);
    std::array<double, 3> bc{{0, 0, 0}};
    int m = 0;
    for(Vertex_index v : internal::face_corners(g, tm)) {
      if(v == a) bc[m] = 1 - t;
      if(v == bv) bc[m] = t;
      ++m;
    }
    const Face_index f = face(h, tm);
    std::array<double, 3> bf{{0, 0, 0}};
    m = 0;
    for(Vertex_index v : internal::face_corners(f, tm)) {
      if(v == a) bf[m] = 1 - t;
      if(v == bv) bf[m] = t;
      ++m;
    }
    return Boundary_point{g, bc, point_of({f, bf})};
  }
  CGAL::Epick::Point_2 point_of(const Surface_parameter<Face_index>& s) const
  {
    const long t = triangle_of_face_[std::size_t(s.first)];
    if(t < 0) throw Invalid_input("Hole_patch: face " + std::to_string(std::size_t(s.first)) + " is not in the patch");
    const auto& c = corners_[std::size_t(t)];
    double x = 0, y = 0;
    for(int k = 0; k < 3; ++k) {
      x += s.second[k] * w_[c[k]][0];
      y += s.second[k] * w_[c[k]][1];
    }
    return CGAL::Epick::Point_2(x, y);
  }

  typedef typename Mesh::Point Point_3;

  // The faces the patch is built on (the hole and its rings; a disk once the boundary loops of the
  // mesh inside are capped), their local vertices and the triangulation of their disk embedding:
  // what the construction steps pass on to each other.
  struct Patch_region
  {
    std::vector<Face_index> faces;                     // the faces of the region
    std::vector<char> in_patch;                        // per mesh face: a face of the region
    std::vector<char> fitted;                          // per mesh face: its data are fitted by the patch
    std::map<Vertex_index, std::size_t> local;         // local index of every vertex of the region
    std::size_t vertices = 0;                          // vertices of the region (the caps' centres follow)
    std::vector<Vertex_index> loop;                    // the boundary loop of the region, in order
    std::vector<Point_3> positions;                    // of the local vertices, the caps' centres included
    std::vector<std::array<std::size_t, 3>> triangles; // the faces of the region, then the fans of the caps
    std::vector<double> loop_edge_length;              // of every edge of `loop`
    double mean_loop_edge_length = 0;
    std::vector<CGAL::Epick::Point_2> disk_points;     // the disk embedding of the local vertices
    std::vector<std::array<std::size_t, 3>> disk_triangles; // the triangles of the planar spline
  };

  // The normal equations of the objective, as triplets: data and spline samples, thin-plate energy.
  struct Objective
  {
    std::vector<Eigen::Triplet<double>> triplets;
    Eigen::VectorXd b;
    double used = 0; // total weight of the data term
  };

  // The constraint rows `C g = rhs` on the hole boundary edges and the kind of every row.
  struct Boundary_constraints
  {
    Eigen::SparseMatrix<double> C;
    std::vector<double> rhs;
    std::vector<int> kind; // 0 position, 1 normal
  };

  // whether the spline is used on `f` (its domain triangle is flagged in `complete`)
  bool is_complete(Face_index f, const std::vector<char>& complete) const
  {
    const long t = spline_.domain_triangle(f);
    return t >= 0 && complete[std::size_t(t)];
  }

  // whether the face of `h` is a face of the region
  bool in_region(const Patch_region& region, Halfedge_index h) const
  {
    const Face_index f = face(h, spline_.mesh());
    return f != Mesh::null_face() && region.in_patch[std::size_t(f)];
  }

  // 1. the region of the patch: the hole and `options.rings` rings of faces around it (its basis is
  // complete on the faces off the region's boundary), fewer rings where that is not a disk
  Patch_region select_region(const std::vector<Face_index>& hole_faces, const Hole_filling_options& options)
  {
    Patch_region region;
    for(int rings = (std::max)(1, options.rings);; --rings) {
      grow_region(hole_faces, rings, region);
      const std::set<Halfedge_index> capped = cap_boundary_loops(region, options.cap_boundary_loops);
      const std::pair<long, std::size_t> topology = trace_boundary_loop(region, capped);
      const long chi = topology.first;
      const std::size_t border_edges = topology.second;
      if(chi == 1 && region.loop.size() == border_edges) {
        report_.capped_boundary_loops = caps_.size();
        report_.rings = rings;
        return region;
      }
      if(rings == 1)
        throw Unsupported_configuration("Hole_patch: the hole of " + std::to_string(hole_faces.size()) + " faces (first face " +
                                std::to_string(std::size_t(hole_faces.front())) +
                                ") with its ring of faces is not a topological disk (Euler characteristic " +
                                std::to_string(chi) + ", " + std::to_string(border_edges) + " boundary edges, loop of " +
                                std::to_string(region.loop.size()) + ")");
    }
  }

  // 1a. the hole and `rings` rings around it, vertices numbered; `fitted`: the faces whose data are fitted
  void grow_region(const std::vector<Face_index>& hole_faces, int rings, Patch_region& region) const
  {
    const Mesh& tm = spline_.mesh();
    // the basis of the patch is complete on the faces that do not touch the boundary of the
    // region, which include the hole and its first ring when rings >= 2 (the data of both are fitted)
    std::set<Face_index> patch(hole_faces.begin(), hole_faces.end());
    region.fitted.assign(num_faces(tm), 0);
    for(int ring = 0; ring < rings; ++ring) {
      if(ring <= 1)
        for(Face_index f : patch) region.fitted[std::size_t(f)] = 1;
      const std::vector<Face_index> current(patch.begin(), patch.end());
      for(Face_index f : current)
        for(Vertex_index v : internal::face_corners(f, tm))
          for(Face_index g : faces_around_target(halfedge(v, tm), tm))
            if(g != Mesh::null_face()) patch.insert(g);
    }
    if(rings <= 1)
      for(Face_index f : patch) region.fitted[std::size_t(f)] = 1;
    region.faces.assign(patch.begin(), patch.end());
    region.local.clear();
    for(Face_index f : region.faces)
      for(Vertex_index v : internal::face_corners(f, tm)) region.local.emplace(v, 0);
    region.vertices = 0;
    for(auto& p : region.local) p.second = region.vertices++;
    region.in_patch.assign(num_faces(tm), 0);
    for(Face_index f : region.faces) region.in_patch[std::size_t(f)] = 1;
  }

  // 1b. caps (into `caps_`) the boundary loops of the mesh inside the region, which is then a disk;
  // returns their halfedges
  std::set<Halfedge_index> cap_boundary_loops(const Patch_region& region, bool cap)
  {
    const Mesh& tm = spline_.mesh();
    // boundary loops of the mesh whose every edge borders the region (a small hole of the
    // surface, with its collar, next to a zero) are capped, for the patch only, by a fan around a
    // virtual vertex: the region is then a disk, and the cap is never evaluated
    std::set<Halfedge_index> capped;
    caps_.clear();
    for(Face_index f : region.faces)
      for(Halfedge_index h : halfedges_around_face(halfedge(f, tm), tm)) {
        const Halfedge_index b = opposite(h, tm);
        if(face(b, tm) != Mesh::null_face() || capped.count(b)) continue;
        std::vector<Vertex_index> cycle;
        bool all_inside = true;
        Halfedge_index c = b;
        do {
          cycle.push_back(source(c, tm));
          all_inside = all_inside && in_region(region, opposite(c, tm));
          c = next(c, tm);
        } while(c != b && cycle.size() <= num_halfedges(tm));
        if(!all_inside || !cap) continue;
        c = b;
        do {
          capped.insert(c);
          c = next(c, tm);
        } while(c != b);
        caps_.push_back(cycle);
      }
    return capped;
  }

  // 1c. the boundary loop in order (into `region.loop`) and, for the disk check, the Euler
  // characteristic of the capped region and its number of boundary edges
  std::pair<long, std::size_t> trace_boundary_loop(Patch_region& region, const std::set<Halfedge_index>& capped) const
  {
    const Mesh& tm = spline_.mesh();
    std::set<std::size_t> edges_seen;
    std::vector<Halfedge_index> border;
    for(Face_index f : region.faces)
      for(Halfedge_index h : halfedges_around_face(halfedge(f, tm), tm)) {
        edges_seen.insert(std::size_t(edge(h, tm)));
        if(!in_region(region, opposite(h, tm)) && !capped.count(opposite(h, tm))) border.push_back(h);
      }
    const long chi = long(region.vertices) - long(edges_seen.size()) + long(region.faces.size()) + long(caps_.size());
    region.loop.clear();
    if(!border.empty()) {
      Halfedge_index h = border.front();
      do {
        region.loop.push_back(source(h, tm));
        Halfedge_index g = next(h, tm);
        while(in_region(region, opposite(g, tm)) || capped.count(opposite(g, tm))) g = next(opposite(g, tm), tm);
        h = g;
      } while(h != border.front() && region.loop.size() <= border.size());
    }
    return {chi, border.size()};
  }

  // 2. what the disk embedding maps: local vertices and triangles, caps included, and the loop's edge lengths
  void add_region_geometry(Patch_region& region) const
  {
    const Mesh& tm = spline_.mesh();
    // local vertices: those of the region, then one virtual vertex per cap (at the centroid of its
    // loop); triangles: the faces of the region, then the fans of the caps
    const std::size_t nv = region.vertices;
    region.positions = std::vector<Point_3>(nv + caps_.size());
    for(const auto& p : region.local) region.positions[p.second] = tm.point(p.first);
    for(Face_index f : region.faces) {
      std::array<std::size_t, 3> c;
      int m = 0;
      for(Vertex_index v : internal::face_corners(f, tm)) c[std::size_t(m++)] = region.local.at(v);
      region.triangles.push_back(c);
    }
    for(std::size_t k = 0; k < caps_.size(); ++k) {
      double x = 0, y = 0, z = 0;
      for(Vertex_index v : caps_[k]) {
        x += CGAL::to_double(tm.point(v).x());
        y += CGAL::to_double(tm.point(v).y());
        z += CGAL::to_double(tm.point(v).z());
      }
      const double n = double(caps_[k].size());
      region.positions[nv + k] = Point_3(x / n, y / n, z / n);
      // the border halfedges run around the hole of the mesh as its face would: the fan triangles
      // (source, target, centre) are oriented like the mesh
      for(std::size_t i = 0; i < caps_[k].size(); ++i)
        region.triangles.push_back(
          {{region.local.at(caps_[k][i]), region.local.at(caps_[k][(i + 1) % caps_[k].size()]), nv + k}});
    }
    const std::vector<Vertex_index>& loop = region.loop;
    region.loop_edge_length.assign(loop.size(), 0);
    region.mean_loop_edge_length = 0;
    for(std::size_t i = 0; i < loop.size(); ++i) {
      region.loop_edge_length[i] = std::sqrt(CGAL::squared_distance(tm.point(loop[i]), tm.point(loop[(i + 1) % loop.size()])));
      region.mean_loop_edge_length += region.loop_edge_length[i] / double(loop.size());
    }
  }

  // 3. the disk embedding and the patch's planar spline over it, uniform weights blended in until both are valid
  void build_patch_spline(Patch_region& region, Face_index first_hole_face, const Hole_filling_options& options)
  {
    // mean value weights first, blended with more and more uniform weights when a triangle comes
    // out degenerate or no valid knot clouds exist
    const std::vector<double> blends{0.0, 0.1, 1.0, 10.0};
    for(std::size_t attempt = 0; attempt < blends.size(); ++attempt) {
      const double uniform_blend = blends[attempt];
      const bool last_blend = attempt + 1 == blends.size();
      embed_in_disk(region, uniform_blend);
      const bool flipped = !triangulate_embedding(region);
      Knot_cloud_options ko;
      ko.seed = options.seed;
      if(flipped) {
        if(last_blend)
          throw Unsupported_configuration("Hole_patch: the disk embedding of the hole at face " +
                                  std::to_string(std::size_t(first_hole_face)) + " has a flipped or degenerate triangle");
        continue;
      }
      try {
        patch_ = std::make_unique<Patch_spline>(region.disk_points, region.disk_triangles, options.degree, ko);
      } catch(const Invalid_knot_configuration& e) {
        if(last_blend)
          throw Unsupported_configuration("Hole_patch: the hole at face " +
                                          std::to_string(std::size_t(first_hole_face)) + ": " + e.what());
        continue;
      }
      report_.embedding_uniform_blend = uniform_blend;
      break;
    }
    report_.patch_triangles = region.disk_triangles.size();
  }

  // 3a. the disk coordinates `w_`: the loop on the unit circle by arc length, mean value weights inside
  void embed_in_disk(const Patch_region& region, double uniform_blend)
  {
    const std::vector<Vertex_index>& loop = region.loop;
    const std::size_t nv_all = region.vertices + caps_.size();
    std::vector<double> arc(loop.size() + 1, 0);
    for(std::size_t i = 0; i < loop.size(); ++i) // (the uniform part also spaces out coincident boundary vertices)
      arc[i + 1] = arc[i] + region.loop_edge_length[i] + uniform_blend * region.mean_loop_edge_length;
    w_.assign(nv_all, {0, 0});
    std::vector<char> fixed(nv_all, 0);
    for(std::size_t i = 0; i < loop.size(); ++i) {
      const double a = 2 * CGAL_PI * arc[i] / arc.back();
      const std::size_t k = region.local.at(loop[i]);
      w_[k] = {std::cos(a), std::sin(a)};
      fixed[k] = 1;
    }
    if(!internal::solve_convex_combination(
         internal::blended_mean_value_weights(region.positions, region.triangles, uniform_blend), fixed, w_))
      throw Numerical_failure("Hole_patch: the disk embedding could not be solved");
  }

  // 3b. the triangles of the planar spline (region, then caps); false when one is not counter-clockwise
  bool triangulate_embedding(Patch_region& region)
  {
    const Mesh& tm = spline_.mesh();
    std::vector<CGAL::Epick::Point_2>& pts = region.disk_points;
    std::vector<std::array<std::size_t, 3>>& tris = region.disk_triangles;
    pts.clear();
    tris.clear();
    for(const auto& p : w_) pts.emplace_back(p[0], p[1]);
    triangle_of_face_.assign(num_faces(tm), -1);
    corners_.clear();
    bool flipped = false;
    for(Face_index f : region.faces) {
      std::array<std::size_t, 3> c;
      int m = 0;
      for(Vertex_index v : internal::face_corners(f, tm)) c[m++] = region.local.at(v);
      if(!(internal::signed_area_2(pts[c[0]], pts[c[1]], pts[c[2]]) > 0))
        flipped = true;
      triangle_of_face_[std::size_t(f)] = long(tris.size());
      tris.push_back(c);
      corners_.push_back(c);
    }
    for(std::size_t t = region.faces.size(); t < region.triangles.size(); ++t) { // the caps
      const auto& c = region.triangles[t];
      if(!(internal::signed_area_2(pts[c[0]], pts[c[1]], pts[c[2]]) > 0)) flipped = true;
      tris.push_back(c);
      corners_.push_back(c);
    }
    return !flipped;
  }

  // 4. the control point of every basis function (a shared control net), and their number `count`
  std::vector<std::size_t> shared_control_points(std::size_t& count) const
  {
    // The control net of the manifold-spline paper, as for the spline (SHARED_CONTROL_NET): basis
    // functions whose blossom arguments are the same knots share their control point. With one
    // control point per triangle and multi-index the pieces of adjacent triangles are independent
    // and only the thin bands of the knot clouds join them: the patch then wrinkles along the edges,
    // where the boundary constraints sit.
    std::vector<std::size_t> shared(patch_->number_of_basis_functions());
    std::map<std::vector<std::pair<std::size_t, int>>, std::size_t> key_index;
    const auto& betas = patch_->multi_indices();
    for(std::size_t t = 0; t < patch_->number_of_triangles(); ++t)
      for(std::size_t bi = 0; bi < betas.size(); ++bi) {
        std::vector<std::pair<std::size_t, int>> key;
        for(int m = 0; m < 3; ++m)
          for(int r = 0; r < betas[bi][std::size_t(m)]; ++r) key.push_back({patch_->triangles()[t][std::size_t(m)], r});
        std::sort(key.begin(), key.end());
        const auto it = key_index.emplace(key, key_index.size()).first;
        shared[patch_->basis_index(t, betas[bi])] = it->second;
      }
    count = key_index.size();
    return shared;
  }

  // adds the least-squares term of the value `target` at the disk point `w`, weighted, to `objective`
  void add_sample(const CGAL::Epick::Point_2& w, const Value& target, double weight, const std::vector<std::size_t>& shared,
                  std::vector<typename Patch_spline::Basis_value>& row, Objective& objective) const
  {
    patch_->basis_functions(w, row, 0);
    for(const auto& x : row) {
      for(const auto& y : row)
        for(int j = 0; j < d; ++j)
          objective.triplets.emplace_back(Eigen::Index(shared[x.index]) * d + j, Eigen::Index(shared[y.index]) * d + j,
                                          weight * x.value * y.value);
      for(int j = 0; j < d; ++j) objective.b(Eigen::Index(shared[x.index]) * d + j) += weight * x.value * target(j);
    }
  }

  // 5. the data term on the fitted faces, so that the patch is determined between the constraint samples too
  void add_data_samples(const Patch_region& region, const std::vector<char>& complete,
                        const std::vector<Surface_parameter<Face_index>>& data, const Eigen::MatrixXd& values,
                        const Hole_filling_options& options, const std::vector<double>& data_weights,
                        const std::vector<std::size_t>& shared, Objective& objective)
  {
    // the data of the hole; on the ring around it, where the spline is used, the spline itself
    // at a lattice of points per face (as many as the face holds data points, at least): the patch
    // then follows the surface it has to meet over a band, not only at the constraint samples
    // (with the raw data there it overshoots between the samples and folds near the corners of
    // the hole boundary)
    const Mesh& tm = spline_.mesh();
    std::vector<typename Patch_spline::Basis_value> row;
    const double data_weight = 1.0;
    std::vector<std::size_t> data_in_face(num_faces(tm), 0);
    for(std::size_t i = 0; i < data.size(); ++i) {
      const Face_index f = data[i].first;
      if(!region.in_patch[std::size_t(f)] || !region.fitted[std::size_t(f)]) continue;
      ++data_in_face[std::size_t(f)];
      const bool matched_to_spline =
        options.spline_samples_per_face > 0 && !in_hole_[std::size_t(f)] && is_complete(f, complete);
      if(matched_to_spline) continue;
      const double wi = i < data_weights.size() ? data_weights[i] : data_weight;
      objective.used += wi;
      if(in_hole_[std::size_t(f)]) ++report_.data_points;
      add_sample(point_of(data[i]), Value(values.row(Eigen::Index(i)).transpose()), wi, shared, row, objective);
    }
    if(options.spline_samples_per_face > 0) {
      const int n = options.spline_samples_per_face;
      const int lattice = (n + 1) * (n + 2) / 2;
      for(Face_index f : region.faces) {
        if(!region.fitted[std::size_t(f)] || in_hole_[std::size_t(f)] || !is_complete(f, complete)) continue;
        const double weight = (std::max)(1.0, double(data_in_face[std::size_t(f)]) / double(lattice));
        for(int i = 0; i <= n; ++i)
          for(int j = 0; i + j <= n; ++j) {
            const std::array<double, 3> bc{{double(i) / n, double(j) / n, double(n - i - j) / n}};
            add_sample(point_of({f, bc}), spline_.evaluate(f, bc, 0).value, weight, shared, row, objective);
            ++report_.spline_samples;
            objective.used += std::ceil(weight);
          }
      }
    }
  }

  // 6. the thin-plate energy over the disk (three-point rule per triangle), weighted like the data term
  void add_thin_plate_energy(const Patch_region& region, double fairness, const std::vector<std::size_t>& shared,
                             Objective& objective) const
  {
    const std::vector<CGAL::Epick::Point_2>& pts = region.disk_points;
    const std::vector<Point_3>& pos = region.positions;
    std::vector<typename Patch_spline::Basis_value> row;
    static const double q[3][3] = {{2.0 / 3, 1.0 / 6, 1.0 / 6}, {1.0 / 6, 2.0 / 3, 1.0 / 6}, {1.0 / 6, 1.0 / 6, 2.0 / 3}};
    // without data, the energy alone decides: scale does not matter then
    // E = |A g - P|^2 + fairness * N_used * ||Hess G||^2 over the unit disk: both terms scale like
    // a squared length times the number of data points
    const double tp_weight = !(objective.used > 0) ? 1.0 : fairness * objective.used;
    for(std::size_t t = 0; t < corners_.size(); ++t) { // the faces of the region and the caps
      const auto& c = corners_[t];
      const double aw = internal::signed_area_2(pts[c[0]], pts[c[1]], pts[c[2]]);
      const double a3 = std::sqrt(CGAL::squared_area(pos[c[0]], pos[c[1]], pos[c[2]]));
      if(!(a3 > 0)) continue;
      // plain thin-plate energy of the disk coordinates: the embedding is not conformal, and an
      // intrinsic factor would leave the most compressed triangles without fairness
      const double wgt = tp_weight * aw / 3.0;
      for(const auto& bq : q) {
        const CGAL::Epick::Point_2 x(bq[0] * w_[c[0]][0] + bq[1] * w_[c[1]][0] + bq[2] * w_[c[2]][0],
                                     bq[0] * w_[c[0]][1] + bq[1] * w_[c[1]][1] + bq[2] * w_[c[2]][1]);
        patch_->basis_functions(x, row, 2);
        for(const auto& u : row)
          for(const auto& v : row) {
            const double k = wgt * (u.dxx * v.dxx + 2 * u.dxy * v.dxy + u.dyy * v.dyy);
            for(int j = 0; j < d; ++j)
              objective.triplets.emplace_back(Eigen::Index(shared[u.index]) * d + j, Eigen::Index(shared[v.index]) * d + j, k);
          }
      }
    }
  }

  // 7. the matrix of the objective, plus 1e-10 times its mean diagonal so that it is definite
  static Eigen::SparseMatrix<double> regularized_objective_matrix(const Objective& objective, Eigen::Index N)
  {
    Eigen::SparseMatrix<double> Q(N, N);
    Q.setFromTriplets(objective.triplets.begin(), objective.triplets.end());
    double md = 0;
    for(Eigen::Index i = 0; i < N; ++i) md += Q.coeff(i, i);
    md /= double((std::max)(Eigen::Index(1), N));
    Eigen::SparseMatrix<double> I(N, N);
    I.setIdentity();
    Q += 1e-10 * (md > 0 ? md : 1.0) * I;
    return Q;
  }

  // 8. position and tangent-plane rows at samples of the hole boundary edges (into `boundary_`): the G1 join
  Boundary_constraints boundary_constraints(const std::vector<Face_index>& hole_faces, const std::vector<char>& complete,
                                            const Hole_filling_options& options, const std::vector<std::size_t>& shared,
                                            Eigen::Index N)
  {
    // the boundary edges: between a hole face and a complete face
    const Mesh& tm = spline_.mesh();
    std::vector<Eigen::Triplet<double>> ct; // rows of C
    Boundary_constraints out;
    std::vector<double>& rhs_c = out.rhs;
    std::vector<typename Patch_spline::Basis_value> row;
    const int k_c = options.constraint_samples_per_edge;
    for(Face_index f : hole_faces)
      for(Halfedge_index h : halfedges_around_face(halfedge(f, tm), tm)) {
        const Face_index g = face(opposite(h, tm), tm);
        if(g == Mesh::null_face() || in_hole_[std::size_t(g)] || !is_complete(g, complete)) continue;
        boundary_.push_back(h);
        for(int s = 0; s < k_c; ++s) {
          const double t = double(s + 1) / double(k_c + 1);
          const Boundary_point bp = boundary_point(h, t);
          const auto Fj = spline_.evaluate(bp.outside_face, bp.outside_b, 1);
          patch_->basis_functions(bp.w, row, 1);
          for(int j = 0; j < d; ++j) {
            const Eigen::Index r = Eigen::Index(rhs_c.size());
            for(const auto& x : row) ct.emplace_back(r, Eigen::Index(shared[x.index]) * d + j, x.value);
            rhs_c.push_back(Fj.value(j));
            out.kind.push_back(0);
          }
          if(d == 3 && options.normal_constraints) {
            const Eigen::Vector3d n = spline_normal(bp, Fj);
            for(int dir = 0; dir < 2; ++dir) {
              const Eigen::Index r = Eigen::Index(rhs_c.size());
              for(const auto& x : row)
                for(int j = 0; j < 3; ++j) ct.emplace_back(r, Eigen::Index(shared[x.index]) * 3 + j, n(j) * (dir == 0 ? x.dx : x.dy));
              rhs_c.push_back(0);
              out.kind.push_back(1);
            }
          }
        }
      }
    if(boundary_.empty())
      throw Unsupported_configuration("Hole_patch: the hole at face " + std::to_string(std::size_t(hole_faces.front())) +
                                      " has no boundary edge next to the spline");
    const Eigen::Index m = Eigen::Index(rhs_c.size());
    report_.constraints = std::size_t(m);
    out.C = Eigen::SparseMatrix<double>(m, N);
    out.C.setFromTriplets(ct.begin(), ct.end());
    return out;
  }

  // 9. independent rows of `C` by a rank-revealing QR of C^T: dependent rows make the KKT system singular
  std::vector<Eigen::Index> independent_constraint_rows(const Eigen::SparseMatrix<double>& C)
  {
    std::vector<Eigen::Index> keep;
    if(C.rows() > 0) {
      Eigen::SparseMatrix<double> Ct = C.transpose();
      Ct.makeCompressed();
      Eigen::SparseQR<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> qr;
      qr.setPivotThreshold(1e-10);
      qr.compute(Ct);
      if(qr.info() != Eigen::Success) throw Numerical_failure("Hole_patch: the QR factorization of the constraints failed");
      const Eigen::Index rank = qr.rank();
      for(Eigen::Index i = 0; i < rank; ++i) keep.push_back(qr.colsPermutation().indices()(i));
      std::sort(keep.begin(), keep.end());
    }
    report_.independent_constraints = keep.size();
    return keep;
  }

  // 10. the control points: the KKT system [2Q C^T; C 0] [g; mu] = [2b; d] of the kept rows, by sparse LU
  void solve_kkt(const Eigen::SparseMatrix<double>& Q, const Eigen::VectorXd& b, const Boundary_constraints& constraints,
                 const std::vector<Eigen::Index>& keep, const std::vector<std::size_t>& shared, Face_index first_hole_face)
  {
    const Eigen::SparseMatrix<double>& C = constraints.C;
    const std::vector<double>& rhs_c = constraints.rhs;
    const Eigen::Index N = Q.rows(), m = C.rows();
    const Eigen::Index r = Eigen::Index(keep.size());
    std::vector<Eigen::Triplet<double>> kt;
    for(int k = 0; k < Q.outerSize(); ++k)
      for(Eigen::SparseMatrix<double>::InnerIterator it(Q, k); it; ++it) kt.emplace_back(it.row(), it.col(), 2 * it.value());
    Eigen::SparseMatrix<double, Eigen::RowMajor> Cr(C);
    Eigen::VectorXd rhs(N + r);
    rhs.head(N) = 2 * b;
    for(Eigen::Index i = 0; i < r; ++i) {
      for(Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(Cr, keep[std::size_t(i)]); it; ++it) {
        kt.emplace_back(N + i, it.col(), it.value());
        kt.emplace_back(it.col(), N + i, it.value());
      }
      rhs(N + i) = rhs_c[std::size_t(keep[std::size_t(i)])];
    }
    Eigen::SparseMatrix<double> KKT(N + r, N + r);
    KKT.setFromTriplets(kt.begin(), kt.end());
    KKT.makeCompressed();
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.analyzePattern(KKT);
    lu.factorize(KKT);
    if(lu.info() != Eigen::Success)
      throw Numerical_failure("Hole_patch: the KKT system of the hole at face " + std::to_string(std::size_t(first_hole_face)) +
                              " is singular");
    Eigen::VectorXd x = lu.solve(rhs);
    // the system is indefinite and badly scaled (data, energy and constraint rows): two steps of
    // iterative refinement bring the residual down to round-off
    for(int step = 0; step < 2 && x.allFinite(); ++step) x += lu.solve(rhs - KKT * x);
    if(!x.allFinite()) throw Numerical_failure("Hole_patch: the KKT solve produced non-finite values");
    report_.kkt_residual = (KKT * x - rhs).norm() / (std::max)(rhs.norm(), 1e-300);
    const Eigen::VectorXd g = x.head(N);
    const std::size_t ng = shared.size();
    std::vector<Value> cps(ng);
    for(std::size_t i = 0; i < ng; ++i)
      for(int j = 0; j < d; ++j) cps[i](j) = g(Eigen::Index(shared[i]) * d + j);
    patch_->set_control_points(cps);
    const Eigen::VectorXd res = C * g - Eigen::Map<const Eigen::VectorXd>(rhs_c.data(), m);
    for(Eigen::Index i : keep) {
      if(constraints.kind[std::size_t(i)] == 0)
        report_.constraint_residual_max = (std::max)(report_.constraint_residual_max, std::abs(res(i)));
    }
  }

  // 11. measured at the constraint samples: the normal angle and the normal rows' relative residual
  void measure_constraint_samples(int samples_per_edge)
  {
    const int k_c = samples_per_edge;
    for(Halfedge_index h : boundary_)
      for(int s = 0; s < k_c; ++s) {
        const Boundary_point bp = boundary_point(h, double(s + 1) / double(k_c + 1));
        if(d != 3) break;
        const auto Fj = spline_.evaluate(bp.outside_face, bp.outside_b, 1);
        const auto Gj = patch_->evaluate(bp.w, 1);
        const Eigen::Vector3d n = spline_normal(bp, Fj);
        {
          const Eigen::Vector3d ng3 = unit_normal(Gj.dx, Gj.dy);
          const double c = (std::max)(-1.0, (std::min)(1.0, n.dot(ng3)));
          report_.normal_deviation_at_constraints_max_deg =
            (std::max)(report_.normal_deviation_at_constraints_max_deg, std::acos(c) * 180.0 / CGAL_PI);
        }
        // The normal rows are measured with the basis they were assembled from (basis_functions(),
        // the full recurrence) rather than with evaluate(): this is the residual of those rows after
        // the solve. Next to the hole boundary the control points may cancel (sum_k |c_k| |D N_k| up
        // to ~1e4 |G_s|) while the double-precision basis derivatives can carry a relative error of
        // ~1e-13, so the exact G_s of the solved patch, which evaluate() approximates independently
        // of that rounding, may miss the constraint by ~1e-10 |G_s| with the rows met to round-off.
        const auto Gc = patch_->evaluate_full(bp.w, 1);
        report_.normal_constraint_max = (std::max)(
          report_.normal_constraint_max, (std::max)(std::abs(n.dot(Eigen::Vector3d(Gc.dx.template head<3>()))) / Gc.dx.norm(),
                                                    std::abs(n.dot(Eigen::Vector3d(Gc.dy.template head<3>()))) / Gc.dy.norm()));
      }
  }

  // 12. measured densely along the boundary (G1 holds at the samples only): gap, normal angle, flips
  void measure_boundary(int samples_per_edge)
  {
    const Mesh& tm = spline_.mesh();
    std::size_t checks = 0;
    for(Halfedge_index h : boundary_)
      for(int s = 0; s <= samples_per_edge; ++s) {
        const Boundary_point bp = boundary_point(h, double(s) / double(samples_per_edge));
        const auto Fj = spline_.evaluate(bp.outside_face, bp.outside_b, 1);
        const auto Gj = patch_->evaluate(bp.w, 1);
        report_.position_gap_max = (std::max)(report_.position_gap_max, (Fj.value - Gj.value).norm());
        report_.position_gap_mean += (Fj.value - Gj.value).norm();
        ++checks;
        if(d == 3) {
          const Eigen::Vector3d nf = spline_normal(bp, Fj), ng3 = unit_normal(Gj.dx, Gj.dy);
          {
            const auto cv = internal::face_corners(bp.outside_face, tm);
            const auto fa = tm.point(cv[1]) - tm.point(cv[0]), fb = tm.point(cv[2]) - tm.point(cv[0]);
            const auto fn = CGAL::cross_product(fa, fb);
            const Eigen::Vector3d nm(fn.x(), fn.y(), fn.z());
            if(nm.dot(nf) < 0) ++report_.spline_normal_flips;
            if(nm.dot(ng3) < 0) ++report_.patch_normal_flips;
          }
          const double c = (std::max)(-1.0, (std::min)(1.0, nf.dot(ng3)));
          report_.normal_deviation_max_deg = (std::max)(report_.normal_deviation_max_deg, std::acos(c) * 180.0 / CGAL_PI);
          report_.normal_deviation_mean_deg += std::acos(c) * 180.0 / CGAL_PI;
        }
      }
    if(checks > 0) {
      report_.position_gap_mean /= double(checks);
      report_.normal_deviation_mean_deg /= double(checks);
    }
  }

  // 13. measured at the data points inside the hole: RMS and max error
  void measure_data_errors(const std::vector<Surface_parameter<Face_index>>& data, const Eigen::MatrixXd& values)
  {
    double sq = 0;
    for(std::size_t i = 0; i < data.size(); ++i) {
      if(!in_hole_[std::size_t(data[i].first)]) continue;
      const double e = (evaluate(data[i].first, data[i].second).value - Value(values.row(Eigen::Index(i)).transpose())).norm();
      sq += e * e;
      report_.data_max = (std::max)(report_.data_max, e);
    }
    report_.data_rms = report_.data_points == 0 ? 0.0 : std::sqrt(sq / double(report_.data_points));
  }

  const Spline& spline_;
  std::vector<char> in_hole_;
  std::vector<long> triangle_of_face_;
  std::vector<std::array<std::size_t, 3>> corners_;
  std::vector<std::array<double, 2>> w_;
  std::vector<Halfedge_index> boundary_;
  std::vector<std::vector<Vertex_index>> caps_; // capped boundary loops of the mesh
  std::unique_ptr<Patch_spline> patch_;
  Hole_patch_report report_;
  double fairness_ = 0;
};

} // namespace Manifold_splines
} // namespace CGAL

#endif
