/*!
\ingroup PkgManifoldSplinesConcepts
\cgalConcept

The concept `OneForm` describes a discrete complex 1-form ω on a triangle mesh `TriangleMesh`, read
one halfedge at a time, as the builder of its affine atlas (`CGAL::Manifold_splines::make_one_form_atlas()`)
and the writer of manifold splines (`CGAL::Manifold_splines::IO::write_manifold_spline()`) need it.
`CGAL::Manifold_splines::compute_atlas_form()` stores the form it computes through the same call.

Integrating ω develops the mesh into the plane: the chart coordinates of the target of `h` are those
of its source plus `ω(h)`, read as `(Re ω(h), Im ω(h))`. The requirements on the values are:
- ω is defined and finite on every halfedge of the mesh, border halfedges included (the atlas
  builder reads all of them; the writer reads the halfedges of the faces);
- ω is antisymmetric: `ω(opposite(h)) = −ω(h)`;
- ω is closed, `Σ_{h∈f} ω(h) = 0` for the three halfedges of every face `f` outside the singular
  neighbourhoods of the atlas (the faces around its zero clusters).

`make_one_form_atlas()` checks antisymmetry and closedness within
`One_form_atlas_options::closedness_tolerance` and throws `Invalid_input` naming the edge or the face
otherwise. It also accepts, instead of a model of `OneForm`, a readable property map from halfedges to
`std::complex<double>` (read with `get(omega, h)`); `write_manifold_spline()` does not.

The form classes `CGAL::Holomorphic_one_form`, `CGAL::Two_pole_one_form` and
`CGAL::Double_cover_one_form` are not models themselves: they compute a form, and their `form()`
(and `Holomorphic_one_form::basis_form()`) return a `CGAL::Discrete_one_form` with complex values,
which is a model. The real forms of `CGAL::Harmonic_one_form_basis` develop every chart onto a line
and are not.

\cgalHasModel `CGAL::Discrete_one_form<TriangleMesh, std::complex<double>>`
\cgalHasModel `CGAL::Manifold_splines::Atlas_form<TriangleMesh>`
\cgalHasModel `CGAL::Manifold_splines::IO::Manifold_spline_bundle<Point_3, Dimension>::Form`
*/
class OneForm
{
public:
  /// \name Operations
  /// @{

  /// `ω(h)`, for `h` a `boost::graph_traits<TriangleMesh>::halfedge_descriptor` of the mesh the
  /// form lives on; the return type may be any type implicitly convertible to `std::complex<double>`
  std::complex<double> operator()(boost::graph_traits<TriangleMesh>::halfedge_descriptor h) const;

  /// @}
};
