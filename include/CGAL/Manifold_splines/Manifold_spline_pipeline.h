// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_MANIFOLD_SPLINE_PIPELINE_H
#define CGAL_MANIFOLD_SPLINES_MANIFOLD_SPLINE_PIPELINE_H

/// \file Manifold_spline_pipeline.h
/// The steps that turn a triangle mesh of any topology into a manifold spline: a coarse spline
/// domain of the same topology, the 1-form of its affine atlas (holomorphic for closed genus >= 1,
/// double cover for surfaces with boundary, two poles for genus 0 and annuli) with its singular
/// clusters, and control points fitted to the domain geometry.

#include <CGAL/Manifold_splines/Affine_atlas.h>
#include <CGAL/Manifold_splines/Coordinate_normalization.h>
#include <CGAL/Manifold_splines/Evaluation_stencils.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Holomorphic_one_form.h>
#include <CGAL/Manifold_splines/Homology_basis.h>
#include <CGAL/Manifold_splines/Tessellation.h>

#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/Mean_value_coordinates_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>
#include <boost/property_map/property_map.hpp>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <Eigen/SparseCholesky>

#include <array>
#include <cmath>
#include <complex>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// A closed complex 1-form for the affine atlas of a mesh, with the singular clusters to remove.
template <class TriangleMesh>
struct Atlas_form
{
  /// a halfedge of the mesh
  typedef typename boost::graph_traits<TriangleMesh>::halfedge_descriptor halfedge_descriptor;
  /// which construction gave the form: "holomorphic", "double_cover", "two_pole", "annulus" or "disk"
  std::string route;
  long genus = 0;                  ///< genus of the mesh
  std::size_t boundary_loops = 0;  ///< number of boundary loops of the mesh
  /// the form, as one value per halfedge in `halfedges(tm)` order
  std::vector<std::complex<double>> values;
  /// `halfedges(tm)` position of every halfedge
  std::map<halfedge_descriptor, std::size_t> halfedge_position;
  /// the clusters whose neighbourhoods the atlas removes (zeros, or pole disks)
  std::vector<Singular_cluster<TriangleMesh>> clusters;
  /// representative point and multiplicity of every zero (empty for the two-pole route)
  std::vector<std::array<double, 3>> zero_positions;
  std::vector<int> zero_multiplicities; ///< multiplicity of every zero, in the order of `zero_positions`
  /// two-pole route: clusters of flipped image faces, removed like singular neighbourhoods (see
  /// `compute_atlas_form()`); they are the last entries of `clusters`
  std::size_t flip_clusters = 0;
  /// holomorphic route: alternative combinations tried because a zero neighbourhood of the chosen
  /// form is not a disk (0: the chosen form was kept)
  std::size_t combinations_tried = 0;
  /// holomorphic route: the coefficients `c` (basis `φ_k`) of the alternative taken (empty: the chosen form)
  std::vector<double> coefficients;
  /// the value of the form on `h`
  std::complex<double> operator()(halfedge_descriptor h) const { return values[halfedge_position.at(h)]; }
};

/// \ingroup PkgManifoldSplinesRef
/// Options of `compute_atlas_form()`.
struct Atlas_form_options
{
  /// holomorphic route: the neighbourhood the atlas cuts around every zero, grown by this many rings
  /// of faces, must be a topological disk, else another combination of the holomorphic basis is
  /// taken (the hole patches of `fit_manifold_spline()` cover the neighbourhood, the rim of about two
  /// rings where the cubic basis is incomplete, and one ring more); 0 checks the neighbourhood only
  int hole_margin_rings = 3;
};

namespace internal {
/// `true` if the atlas of `af` can cut a disk around every cluster (the default atlas options) and
/// that disk grown by `margin_rings` rings of faces is a disk too (the hole patches of the fitting
/// cover the neighbourhood, the rim where the spline basis is incomplete, and one ring more)
template <class TriangleMesh>
bool singular_neighbourhoods_are_disks(const TriangleMesh& tm, const Atlas_form<TriangleMesh>& af, int margin_rings)
{
  try {
    auto atlas = make_one_form_atlas(tm, af, af.clusters);
    const auto& index = *atlas->shared_index();
    const auto& m = index.mesh;
    for(std::size_t i = 0; i < atlas->number_of_singular_neighbourhoods(); ++i) {
      std::set<int> patch;
      for(auto f : atlas->singular_neighbourhood(i).faces) patch.insert(index.face_index(f));
      for(int ring = 0; ring < margin_rings; ++ring) {
        const std::vector<int> current(patch.begin(), patch.end());
        for(int fi : current)
          for(int k = 0; k < 3; ++k) {
            // the faces around every corner
            const int h0 = m.vertex_out[m.face_vertex(fi, k)];
            if(h0 < 0) continue;
            int h = h0;
            do {
              if(m.face(h) >= 0) patch.insert(m.face(h));
              h = m.rotate_cw(h);
            } while(h != h0);
          }
      }
      if(atlas->topology().disk_test(std::vector<int>(patch.begin(), patch.end())) != Face_set_defect::NONE) return false;
    }
  } catch(const Singular_neighbourhood_failure&) {
    return false;
  }
  return true;
}

template <class TriangleMesh, class Form>
void store_form(const TriangleMesh& tm, const Form& form, Atlas_form<TriangleMesh>& out)
{
  for(auto h : halfedges(tm)) {
    out.halfedge_position.emplace(h, out.values.size());
    out.values.push_back(read_one_form(form, h, 0));
  }
}

// Replaces every vertex position `p` of `tm` by `f(p)` (coordinates as `std::array<double, 3>`).
template <class Point_3, class F>
void map_points(CGAL::Surface_mesh<Point_3>& tm, const F& f)
{
  for(auto v : vertices(tm)) {
    const std::array<double, 3> q = f(coordinates_of(tm.point(v)));
    tm.point(v) = Point_3(q[0], q[1], q[2]);
  }
}

// Least-squares conformal map (Lévy et al. 2002) of a topological disk, solved directly (sparse
// LDLT of the normal equations, two boundary vertices pinned): the residual of a face is
// sum_k W_k z_k with W_k the opposite edge of its flattened triangle over sqrt(2 area), zero exactly
// for holomorphic maps, so a planar disk is mapped by an exact similarity. (CGAL's
// LSCM_parameterizer_3 solves the same system iteratively, which leaves a residual of ~1e-7.)
template <class TriangleMesh>
std::map<typename boost::graph_traits<TriangleMesh>::vertex_descriptor, std::complex<double>>
least_squares_conformal_map(const TriangleMesh& tm)
{
  typedef boost::graph_traits<TriangleMesh> GT;
  typedef typename GT::vertex_descriptor vertex_descriptor;
  const auto vpm = get(CGAL::vertex_point, tm);
  std::map<vertex_descriptor, int> id;
  std::vector<Eigen::Vector3d> pos;
  std::vector<std::array<double, 3>> input;
  for(vertex_descriptor v : vertices(tm)) {
    id.emplace(v, int(input.size()));
    input.push_back(coordinates_of(get(vpm, v)));
  }
  // in the unit box, like the other routes: areas neither overflow nor underflow
  require_coordinates_within_limit(input, "least_squares_conformal_map");
  const Coordinate_normalization unit = coordinate_normalization(input);
  for(const auto& p : input) {
    const std::array<double, 3> q = unit.to_unit(p);
    pos.emplace_back(q[0], q[1], q[2]);
  }
  // pins: a boundary vertex and the boundary vertex farthest from it
  int p0 = -1, p1 = -1;
  std::vector<int> border;
  for(auto h : halfedges(tm))
    if(is_border(h, tm)) border.push_back(id.at(target(h, tm)));
  if(border.size() < 2) throw Invalid_input("least_squares_conformal_map: the mesh has no boundary");
  p0 = border.front();
  double far = -1;
  for(int v : border)
    if((pos[std::size_t(v)] - pos[std::size_t(p0)]).norm() > far) {
      far = (pos[std::size_t(v)] - pos[std::size_t(p0)]).norm();
      p1 = v;
    }
  const int n = int(pos.size());
  std::vector<int> unknown(std::size_t(n), -1);
  int nu = 0;
  for(int v = 0; v < n; ++v)
    if(v != p0 && v != p1) unknown[std::size_t(v)] = nu++;
  const std::complex<double> z0(0, 0), z1(far, 0);
  std::vector<Eigen::Triplet<double>> trip;
  std::vector<double> rhs;
  int row = 0;
  for(auto f : faces(tm)) {
    std::array<int, 3> c;
    int m = 0;
    for(auto v : CGAL::vertices_around_face(halfedge(f, tm), tm)) c[std::size_t(m++)] = id.at(v);
    const Eigen::Vector3d a = pos[std::size_t(c[1])] - pos[std::size_t(c[0])], b = pos[std::size_t(c[2])] - pos[std::size_t(c[0])];
    const double la = a.norm(), area2 = a.cross(b).norm();
    if(!(la > 0) || !(area2 > 0)) continue; // validated input has no degenerate face
    const Eigen::Vector3d e1 = a / la, e2 = (a.cross(b)).cross(a).normalized();
    const std::array<std::complex<double>, 3> zeta{{{0, 0}, {la, 0}, {b.dot(e1), b.dot(e2)}}};
    const double s = 1 / std::sqrt(area2);
    std::array<std::complex<double>, 3> W;
    for(int k = 0; k < 3; ++k) W[std::size_t(k)] = s * (zeta[std::size_t((k + 2) % 3)] - zeta[std::size_t((k + 1) % 3)]);
    // real and imaginary rows of sum_k W_k (u_k + i v_k)
    double r_re = 0, r_im = 0;
    for(int k = 0; k < 3; ++k) {
      const int v = c[std::size_t(k)];
      const double wr = W[std::size_t(k)].real(), wi = W[std::size_t(k)].imag();
      if(unknown[std::size_t(v)] >= 0) {
        const int j = unknown[std::size_t(v)];
        trip.emplace_back(row, 2 * j, wr);
        trip.emplace_back(row, 2 * j + 1, -wi);
        trip.emplace_back(row + 1, 2 * j, wi);
        trip.emplace_back(row + 1, 2 * j + 1, wr);
      } else {
        const std::complex<double> z = v == p0 ? z0 : z1;
        const std::complex<double> wz = W[std::size_t(k)] * z;
        r_re -= wz.real();
        r_im -= wz.imag();
      }
    }
    rhs.push_back(r_re);
    rhs.push_back(r_im);
    row += 2;
  }
  Eigen::SparseMatrix<double> A(row, 2 * nu);
  A.setFromTriplets(trip.begin(), trip.end());
  const Eigen::SparseMatrix<double> N = Eigen::SparseMatrix<double>(A.transpose()) * A;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(N);
  if(ldlt.info() != Eigen::Success) throw Numerical_failure("least_squares_conformal_map: the normal equations could not be factored");
  const Eigen::VectorXd x = ldlt.solve(Eigen::SparseMatrix<double>(A.transpose()) * Eigen::Map<const Eigen::VectorXd>(rhs.data(), row));
  if(!x.allFinite()) throw Numerical_failure("least_squares_conformal_map: the solve produced non-finite coordinates");
  std::map<vertex_descriptor, std::complex<double>> out;
  for(const auto& kv : id) {
    const int v = kv.second;
    out[kv.first] = v == p0 ? z0 : v == p1 ? z1 : std::complex<double>(x(2 * unknown[std::size_t(v)]), x(2 * unknown[std::size_t(v)] + 1));
  }
  return out;
}

// the differential of the least-squares conformal map of a topological disk (exact: its atlas
// is one flat structure without singular points), or of Floater's mean value map onto a circle
// (CGAL's Surface_mesh_parameterization, one-to-one) when the conformal map flips a face
template <class TriangleMesh>
void store_disk_conformal_form(const TriangleMesh& tm, Atlas_form<TriangleMesh>& out)
{
  typedef boost::graph_traits<TriangleMesh> GT;
  typedef typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::const_type VPM;
  typedef typename CGAL::Kernel_traits<typename boost::property_traits<VPM>::value_type>::Kernel K;
  typedef typename K::Point_2 Point_2;
  std::map<typename GT::vertex_descriptor, std::complex<double>> z = least_squares_conformal_map(tm);
  auto flipped_faces = [&]() {
    std::size_t flipped = 0;
    for(auto f : faces(tm)) {
      const auto h = halfedge(f, tm);
      const std::complex<double> a = z.at(source(h, tm)), b = z.at(target(h, tm)), c = z.at(target(next(h, tm), tm));
      const std::complex<double> e1 = b - a, e2 = c - a;
      if(!(e1.real() * e2.imag() - e1.imag() * e2.real() > 0)) ++flipped;
    }
    return flipped;
  };
  std::size_t flipped = flipped_faces();
  if(flipped > 0) {
    namespace SMP = CGAL::Surface_mesh_parameterization;
    std::map<typename GT::vertex_descriptor, Point_2> uv;
    boost::associative_property_map<std::map<typename GT::vertex_descriptor, Point_2>> uvmap(uv);
    typename GT::halfedge_descriptor bh = GT::null_halfedge();
    for(auto h : halfedges(tm))
      if(is_border(h, tm)) {
        bh = h;
        break;
      }
    // `parameterize()` takes the mesh by reference for historical reasons; it only reads it
    const SMP::Error_code err =
      SMP::parameterize(const_cast<TriangleMesh&>(tm), SMP::Mean_value_coordinates_parameterizer_3<TriangleMesh>(), bh, uvmap);
    if(err != SMP::OK)
      throw Numerical_failure(std::string("compute_atlas_form: the map of the disk failed: ") + SMP::get_error_message(err));
    for(const auto& kv : uv) z[kv.first] = {CGAL::to_double(kv.second.x()), CGAL::to_double(kv.second.y())};
    flipped = flipped_faces();
    if(flipped > num_faces(tm) / 2) { // the circle traversed the other way: mirror
      for(auto& kv : z) kv.second = std::conj(kv.second);
      flipped = flipped_faces();
    }
  }
  if(flipped > 0)
    throw Unsupported_configuration("compute_atlas_form: the maps of the disk flip " + std::to_string(flipped) + " of " +
                            std::to_string(num_faces(tm)) + " faces");
  for(auto h : halfedges(tm)) {
    out.halfedge_position.emplace(h, out.values.size());
    out.values.push_back(z.at(target(h, tm)) - z.at(source(h, tm)));
  }
}

// the form and zero clusters of a double cover on `tm` (numbered by positions in vertices(tm) /
// faces(tm)), the spurious ones included when the zero check was not enforced
template <class TriangleMesh, class DoubleCover>
void store_double_cover_form(const TriangleMesh& tm, const DoubleCover& dc, Atlas_form<TriangleMesh>& out)
{
  typedef typename boost::graph_traits<TriangleMesh>::vertex_descriptor vertex_descriptor;
  typedef typename boost::graph_traits<TriangleMesh>::face_descriptor face_descriptor;
  out.route = "double_cover";
  store_form(tm, dc.form(), out);
  const std::vector<vertex_descriptor> vs(vertices(tm).begin(), vertices(tm).end());
  const std::vector<face_descriptor> fs(faces(tm).begin(), faces(tm).end());
  for(const Zero_cluster& z : dc.zeros()) {
    Singular_cluster<TriangleMesh> s;
    for(int v : z.vertices) s.vertices.push_back(vs[std::size_t(v)]);
    for(int f : z.faces) s.faces.push_back(fs[std::size_t(f)]);
    out.clusters.push_back(s);
    out.zero_positions.push_back(z.position);
    out.zero_multiplicities.push_back(z.multiplicity);
  }
}
} // namespace internal

/// \ingroup PkgManifoldSplinesRef
/// Computes the 1-form of the affine atlas of `tm` by the route its topology calls for: closed
/// genus >= 1: the holomorphic form (`CGAL::Holomorphic_one_form`) and its zero clusters; genus 0
/// closed: two poles (`CGAL::Two_pole_one_form`), whose removed disks become the clusters, together
/// with the clusters of flipped image faces the form may have where the shape is far from both
/// poles (`flip_clusters`; the atlas removes them, hole filling covers them); an
/// annulus: the two-pole form without poles; other surfaces with boundary: the double cover
/// (`CGAL::Double_cover_one_form`).
/// On the holomorphic route, when the neighbourhood of a zero grown by `options.hole_margin_rings`
/// rings is not a disk (a zero on a handle thinner than those rings: a basis form of one handle
/// vanishes at the mouths of the others), the lowest-energy alternative of
/// `Holomorphic_one_form::alternative_coefficients()` whose zeros pass the checks and whose
/// neighbourhoods are disks is taken (`Atlas_form::combinations_tried`, `Atlas_form::coefficients`).
/// A topological disk gets the differential of its least-squares conformal map (Lévy et al.
/// 2002, solved directly), or of Floater's mean value map onto a circle (CGAL's
/// `Surface_mesh_parameterization`) when that flips a face: route "disk", with no cluster.
/// \throws No_holomorphic_one_form for several components, Numerical_failure if the conformal map
///         of a disk flips a face, and whatever the form classes throw
template <class TriangleMesh>
Atlas_form<TriangleMesh> compute_atlas_form(const TriangleMesh& tm, const Atlas_form_options& options = Atlas_form_options())
{
  typedef typename boost::graph_traits<TriangleMesh>::face_descriptor face_descriptor;
  if(options.hole_margin_rings < 0)
    throw Invalid_input("compute_atlas_form: hole_margin_rings must be >= 0 (got " +
                        std::to_string(options.hole_margin_rings) + ")");
  Atlas_form<TriangleMesh> out;
  const CGAL::Homology_basis<TriangleMesh> hb(tm);
  if(hb.number_of_components() != 1)
    throw No_holomorphic_one_form("compute_atlas_form: the mesh has " + std::to_string(hb.number_of_components()) +
                                    " components; process them one by one",
                                  -1, 0);
  out.genus = hb.genus();
  out.boundary_loops = hb.number_of_boundary_loops();
  if(out.boundary_loops == 0 && out.genus >= 1) {
    const CGAL::Holomorphic_one_form<TriangleMesh> hf(tm);
    auto fill = [&](Atlas_form<TriangleMesh>& af, const auto& form, const CGAL::One_form_zeros<TriangleMesh>& zeros) {
      af.route = "holomorphic";
      internal::store_form(tm, form, af);
      af.clusters = zero_clusters_of(zeros);
      for(const Zero_cluster& z : zeros.clusters()) {
        af.zero_positions.push_back(z.position);
        af.zero_multiplicities.push_back(z.multiplicity);
      }
    };
    fill(out, hf.form(), hf.zeros());
    if(internal::singular_neighbourhoods_are_disks(tm, out, options.hole_margin_rings)) return out;
    // A zero on (or next to) a handle thinner than the rings around it: no disk can be cut around it.
    // This happens with a basis form of one handle, which vanishes at the mouths of the others;
    // mixing the forms of several handles moves the zeros away. Take the lowest-energy alternative
    // whose zeros pass the checks and whose neighbourhoods are disks.
    for(const Eigen::VectorXd& c : hf.alternative_coefficients()) {
      ++out.combinations_tried;
      const auto a = hf.alternative(c);
      if(!a.zeros->is_valid()) continue;
      Atlas_form<TriangleMesh> alt;
      alt.genus = out.genus;
      alt.boundary_loops = out.boundary_loops;
      fill(alt, a.form(hf.shared_index()), *a.zeros);
      if(internal::singular_neighbourhoods_are_disks(tm, alt, options.hole_margin_rings)) {
        alt.combinations_tried = out.combinations_tried;
        alt.coefficients.assign(c.data(), c.data() + c.size());
        return alt;
      }
    }
    return out; // none works: the atlas build reports the failure of the chosen form
  }
  if(out.boundary_loops == 1 && out.genus == 0) {
    // a disk has no holomorphic form without zeros on its double cover (a sphere); its
    // conformal map is one chart, and its differential an exact form with no zeros
    out.route = "disk";
    internal::store_disk_conformal_form(tm, out);
    return out;
  }
  if((out.boundary_loops == 0 && out.genus == 0) || (out.boundary_loops == 2 && out.genus == 0)) {
    // Coarse or strongly non-convex shapes (limbs far from both poles) can give regions where the
    // conformal factor is so small that image triangles flip. Those regions are removed like the
    // singular neighbourhoods (hole filling covers them) and counted in `flip_clusters`.
    Two_pole_options tpo;
    tpo.throw_on_failed_zero_check = false;
    const CGAL::Two_pole_one_form<TriangleMesh> tp(tm, tpo);
    out.route = out.boundary_loops == 0 ? "two_pole" : "annulus";
    internal::store_form(tm, tp.form(), out);
    // one cluster per removed pole disk (edge-connected components of the removed faces)
    const std::vector<face_descriptor> removed = tp.removed_faces();
    std::set<face_descriptor> rs(removed.begin(), removed.end()), seen;
    for(face_descriptor f0 : removed) {
      if(seen.count(f0)) continue;
      Singular_cluster<TriangleMesh> c;
      std::vector<face_descriptor> q{f0};
      seen.insert(f0);
      for(std::size_t i = 0; i < q.size(); ++i)
        for(auto h : CGAL::halfedges_around_face(halfedge(q[i], tm), tm)) {
          const face_descriptor g = face(opposite(h, tm), tm);
          if(g != boost::graph_traits<TriangleMesh>::null_face() && rs.count(g) && seen.insert(g).second) q.push_back(g);
        }
      c.faces = q;
      out.clusters.push_back(c);
    }
    const auto flips = zero_clusters_of(tp.zeros());
    out.flip_clusters = flips.size();
    out.clusters.insert(out.clusters.end(), flips.begin(), flips.end());
    return out;
  }
  const CGAL::Double_cover_one_form<TriangleMesh> dc(tm);
  internal::store_double_cover_form(tm, dc, out);
  return out;
}

/// \ingroup PkgManifoldSplinesRef
/// A spline domain for `input`: a copy simplified by topology-preserving edge collapses (CGAL's
/// `Surface_mesh_simplification`, Lindstrom-Turk cost and placement) down to about `target_faces`
/// faces, with contiguous indices. A `target_faces` of 0, or one not below the input's face count,
/// keeps the input as it is. The simplification runs in the unit box (`Coordinate_normalization`):
/// the Lindstrom-Turk cost is of degree 4 in the coordinates and would overflow or underflow
/// otherwise; the result is mapped back to the input's coordinates.
/// \throws Invalid_input for a coordinate above `max_coordinate_magnitude`
template <class Point_3>
void make_spline_domain(const CGAL::Surface_mesh<Point_3>& input, std::size_t target_faces,
                        CGAL::Surface_mesh<Point_3>& domain)
{
  domain = input;
  if(target_faces == 0 || target_faces >= num_faces(domain)) {
    domain.collect_garbage();
    return;
  }
  if(target_faces < 4) throw Invalid_input("make_spline_domain: at least 4 faces are needed, " +
                                           std::to_string(target_faces) + " requested");
  domain.collect_garbage();
  require_coordinates_within_limit(domain.points(), "make_spline_domain");
  const Coordinate_normalization unit = coordinate_normalization(domain.points());
  internal::map_points(domain, [&](const std::array<double, 3>& p) { return unit.to_unit(p); });
  // a closed triangle mesh has E = 3F/2 edges
  namespace SMS = CGAL::Surface_mesh_simplification;
  SMS::Count_stop_predicate<CGAL::Surface_mesh<Point_3>> stop(target_faces * 3 / 2);
  SMS::edge_collapse(domain, stop);
  domain.collect_garbage();
  internal::map_points(domain, [&](const std::array<double, 3>& p) { return unit.from_unit(p); });
}

/// \ingroup PkgManifoldSplinesRef
/// What `fit_control_points_to_domain()` measured.
struct Domain_fit_report
{
  std::size_t samples = 0;            ///< lattice samples on the domain triangles
  std::size_t complete_samples = 0;   ///< samples where the basis is complete (used by the fit)
  double rms_error = 0;               ///< RMS distance spline - domain at the complete samples
  double max_error = 0;               ///< max distance at the complete samples
  /// max distance at the other samples, next to the surface boundary and the singular
  /// neighbourhoods, where the basis functions do not sum to one (the user manual): there the
  /// spline is extrapolated from the fitted control points; hole filling replaces it
  double incomplete_max_error = 0;
  double weights_per_sample = 0;      ///< stencil weights per sample
};

/// \ingroup PkgManifoldSplinesRef
/// Control points of a surface spline (`Triangular_bspline_3`, `Dimension == 3`) that best fit
/// the piecewise-linear domain itself in least squares, at the lattice samples of `density`
/// subdivisions per domain edge where the basis is complete (the basis functions sum to one within
/// 1e-9): \f$\min \|B C - P\|^2 + \lambda \|C - \bar C\|^2\f$, with \f$\lambda\f$ = `regularization`
/// times the mean diagonal of \f$B^T B\f$ and \f$\bar C\f$ the centroid of the domain (this keeps
/// the control points that no complete sample sees, around the singular holes, finite and near the
/// surface). Samples with an incomplete basis are left out: fitting them would pull the control
/// points they share with the rest. The fit to dense scan data with fairness is the subject of the
/// fitting layer.
template <class Spline>
Domain_fit_report fit_control_points_to_domain(Spline& spline, int density = 4, double regularization = 1e-8)
{
  const auto& tm = spline.mesh();
  const Tessellation_samples ts = manifold_tessellation_samples(spline, density);
  std::vector<std::pair<typename Spline::face_descriptor, std::array<double, 3>>> samples;
  Eigen::MatrixXd P(Eigen::Index(ts.samples.size()), 3);
  Eigen::Index row = 0;
  for(const auto& s : ts.samples) {
    const auto f = spline.triangle_face(s.first);
    samples.push_back({f, s.second});
    auto h = halfedge(f, tm);
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for(int m = 0; m < 3; ++m, h = next(h, tm)) {
      const auto& q = get(CGAL::vertex_point, tm, source(h, tm));
      p += s.second[m] * Eigen::Vector3d(CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z()));
    }
    P.row(row++) = p.transpose();
  }
  const Evaluation_stencils st(spline, samples);
  const Evaluation_stencils::Matrix& B_all = st.values();
  // keep the rows whose weights sum to one
  std::vector<Eigen::Index> complete;
  for(Eigen::Index i = 0; i < B_all.rows(); ++i) {
    double sum = 0;
    for(Evaluation_stencils::Matrix::InnerIterator it(B_all, i); it; ++it) sum += it.value();
    if(std::abs(sum - 1) <= 1e-9) complete.push_back(i);
  }
  if(complete.empty()) throw Numerical_failure("fit_control_points_to_domain: no sample has a complete basis");
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::MatrixXd Pc(Eigen::Index(complete.size()), 3);
  for(std::size_t k = 0; k < complete.size(); ++k) {
    for(Evaluation_stencils::Matrix::InnerIterator it(B_all, complete[k]); it; ++it)
      trip.emplace_back(Eigen::Index(k), it.col(), it.value());
    Pc.row(Eigen::Index(k)) = P.row(complete[k]);
  }
  Eigen::SparseMatrix<double> B(Eigen::Index(complete.size()), B_all.cols());
  B.setFromTriplets(trip.begin(), trip.end());
  Eigen::SparseMatrix<double> A = B.transpose() * B;
  double mean_diag = 0;
  for(Eigen::Index i = 0; i < A.rows(); ++i) mean_diag += A.coeff(i, i);
  mean_diag /= double((std::max)(Eigen::Index(1), A.rows()));
  const double lambda = regularization * mean_diag;
  Eigen::SparseMatrix<double> I(A.rows(), A.cols());
  I.setIdentity();
  A += lambda * I;
  const Eigen::RowVector3d centroid = P.colwise().mean();
  Eigen::MatrixXd rhs = B.transpose() * Pc;
  rhs.rowwise() += lambda * centroid;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if(solver.info() != Eigen::Success)
    throw Numerical_failure("fit_control_points_to_domain: the normal equations could not be factored");
  const Eigen::MatrixXd C = solver.solve(rhs);
  std::vector<typename Spline::Value> cps(std::size_t(C.rows()));
  for(Eigen::Index i = 0; i < C.rows(); ++i) cps[std::size_t(i)] = C.row(i).transpose();
  spline.set_control_points(cps);
  const Eigen::MatrixXd E = st.apply(C) - P;
  Domain_fit_report r;
  r.samples = samples.size();
  r.complete_samples = complete.size();
  r.weights_per_sample = st.weights_per_sample();
  std::vector<char> is_complete(samples.size(), 0);
  for(Eigen::Index i : complete) is_complete[std::size_t(i)] = 1;
  double sq = 0;
  for(Eigen::Index i = 0; i < E.rows(); ++i) {
    const double e = E.row(i).norm();
    if(is_complete[std::size_t(i)]) {
      sq += e * e;
      r.max_error = (std::max)(r.max_error, e);
    } else
      r.incomplete_max_error = (std::max)(r.incomplete_max_error, e);
  }
  r.rms_error = std::sqrt(sq / double(complete.size()));
  return r;
}

} // namespace Manifold_splines
} // namespace CGAL

#endif
