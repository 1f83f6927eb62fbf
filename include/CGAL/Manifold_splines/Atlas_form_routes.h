// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_ATLAS_FORM_ROUTES_H
#define CGAL_MANIFOLD_SPLINES_ATLAS_FORM_ROUTES_H

/// \file Atlas_form_routes.h
/// `compute_atlas_form()`: the 1-form of a mesh's affine atlas by the route its topology calls for
/// (holomorphic for closed genus >= 1, two poles for genus 0 and annuli, double cover for other
/// surfaces with boundary, a conformal map for a disk), with its singular clusters.

#include <CGAL/Manifold_splines/Atlas_form.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Double_cover_one_form.h>
#include <CGAL/Manifold_splines/Holomorphic_one_form.h>
#include <CGAL/Manifold_splines/Homology_basis.h>
#include <CGAL/Manifold_splines/One_form_atlas.h>
#include <CGAL/Manifold_splines/Two_pole_one_form.h>
#include <CGAL/Manifold_splines/internal/Least_squares_conformal_map.h>

#include <CGAL/Kernel_traits.h>
#include <CGAL/Surface_mesh_parameterization/Mean_value_coordinates_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>
#include <boost/property_map/property_map.hpp>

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

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_ATLAS_FORM_ROUTES_H
