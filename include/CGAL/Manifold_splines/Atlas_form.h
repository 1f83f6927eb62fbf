// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_ATLAS_FORM_H
#define CGAL_MANIFOLD_SPLINES_ATLAS_FORM_H

/// \file Atlas_form.h
/// `Atlas_form`: the closed complex 1-form an affine atlas is built from, with the singular clusters
/// the atlas removes (computed by `compute_atlas_form()`, Atlas_form_routes.h).

#include <CGAL/Manifold_splines/One_form_atlas.h>

#include <boost/graph/graph_traits.hpp>

#include <array>
#include <complex>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// A closed complex 1-form for the affine atlas of a mesh, with the singular clusters to remove.
///
/// \cgalModels `OneForm`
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

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_ATLAS_FORM_H
