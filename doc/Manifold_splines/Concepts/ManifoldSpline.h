/*!
\ingroup PkgManifoldSplinesConcepts
\cgalConcept

The concept `ManifoldSpline` describes a spline with values in \f$\mathbb{R}^d\f$ over the domain
triangles of a triangle mesh (its faces outside the singular neighbourhoods of an affine atlas),
evaluated through the charts of that atlas and linear in its control points, as the stencils, the
least-squares fitting and the tessellation need it:
`CGAL::Manifold_splines::Evaluation_stencils` (its constructor),
`CGAL::Manifold_splines::complete_basis_triangles()`, `CGAL::Manifold_splines::thin_plate_matrix()`,
`CGAL::Manifold_splines::fit_spline_least_squares()`,
`CGAL::Manifold_splines::manifold_tessellation_samples()`, `CGAL::Manifold_splines::tessellate()`,
`CGAL::Manifold_splines::control_net()` and `CGAL::Manifold_splines::fit_control_points_to_domain()`.
`CGAL::Manifold_splines::fit_manifold_spline()` builds a `CGAL::Triangular_bspline_3` itself (its
spline type is fixed) and calls `complete_basis_triangles()`, `thin_plate_matrix()` and
`fit_spline_least_squares()` on it.

Conventions: a point of face `f` is given by barycentric coordinates `b` (`std::array<double, 3>`)
relative to the corners of `f` in `halfedge(f)` order (corner `m` is the source of the `m`-th
halfedge from `halfedge(f)`); a chart `c` is an index of the atlas and must contain `f`.
Derivatives are taken with respect to the coordinates of the chart the point is evaluated in. The
spline is linear in its control points: at every point,
`evaluate(f, b, c, 0).value` is the sum of `v.value * control_points()[v.control_point]` over the
entries `v` that `basis_functions(f, b, c, out, 0)` puts in `out`.

Dimensions: `fit_spline_least_squares()` takes data with `dimension` columns and corrects the
parameters only when `dimension == 3`; `tessellate()` and `fit_control_points_to_domain()` need
`dimension == 3`; `control_net()` uses the first three coordinates of the control points.

`CGAL::Manifold_splines::Polycube_spline_3` is parametrised over the unit squares of a polycube,
not over the charts of an affine atlas, and is not a model.

\cgalHasModel `CGAL::Triangular_bspline_3<TriangleMesh, AffineAtlas, Dimension>`
*/
class ManifoldSpline
{
public:
  /// \name Types
  /// @{

  /// the mesh of the domain, a model of `FaceListGraph` whose internal vertex point map gives points
  /// with `x()`, `y()` and `z()`
  typedef unspecified_type Mesh;
  /// `boost::graph_traits<Mesh>::face_descriptor`
  typedef unspecified_type face_descriptor;
  /// the atlas the spline is evaluated through (e.g. `CGAL::Affine_atlas`); it provides
  /// - `std::size_t preferred_chart(face_descriptor f) const`: a chart that contains `f` (the
  ///   consumers evaluate the points of `f` in it);
  /// - `std::array<Chart_point, 3> chart_points(std::size_t c, face_descriptor f) const`: the
  ///   coordinates in chart `c` of the corners of `f`, in `halfedge(f)` order, `Chart_point` being
  ///   `std::array<double, 2>` or a type with `x()` and `y()`;
  /// - `const std::vector<std::size_t>& charts_of_face(face_descriptor f) const`: the charts that
  ///   contain `f`.
  typedef unspecified_type Atlas;
  /// `Eigen::Matrix<double, dimension, 1>`: a value of the spline, and a control point
  typedef unspecified_type Value;
  /// a non-zero basis function at a point, with the members `std::size_t control_point` (the index
  /// of its control point) and `double value, dx, dy, dxx, dxy, dyy` (its value and derivatives)
  typedef unspecified_type Basis_value;
  /// the value of the spline at a point: a type with a member `Value value`
  typedef unspecified_type Jet;

  /// @}

  /// \name Constants
  /// @{

  /// the dimension \f$d\f$ of the values, a constant expression (`static constexpr int`)
  static const int dimension;

  /// @}

  /// \name Access
  /// @{

  /// the mesh of the domain
  const Mesh& mesh() const;
  /// the atlas
  const Atlas& atlas() const;
  /// the degree \f$n\f$
  int degree() const;
  /// the number of domain triangles, numbered `0 .. number_of_triangles() − 1`
  std::size_t number_of_triangles() const;
  /// the face of domain triangle `t`
  face_descriptor triangle_face(std::size_t t) const;
  /// the indices of the three vertices of domain triangle `t`, in `halfedge(f)` order: the same
  /// index for the same vertex in every triangle (what tessellations share their lattice points by)
  const std::array<std::size_t, 3>& triangle_vertices(std::size_t t) const;
  /// the domain triangle of face `f`, or a negative number when `f` is not a domain triangle
  long domain_triangle(face_descriptor f) const;
  /// the multi-indices \f$\beta\f$ of order `degree()` of the basis functions of a triangle, in local
  /// order, all of them; entry `m` of \f$\beta\f$ refers to corner `m` of the triangle
  const std::vector<std::array<int, 3>>& multi_indices() const;
  /// the index of the control point of the basis function of triangle `t` whose multi-index is
  /// `multi_indices()[b]`
  std::size_t control_point_index(std::size_t t, std::size_t b) const;
  /// @}

  /// \name Control points
  /// @{

  /// the number of control points
  std::size_t number_of_control_points() const;
  /// the control points, `number_of_control_points()` of them
  const std::vector<Value>& control_points() const;
  /// sets all control points (`number_of_control_points()` of them, in the same order)
  void set_control_points(const std::vector<Value>& c);
  /// @}

  /// \name Evaluation
  /// @{

  /// Clears `out` and fills it with the basis functions that are not zero at the point `b` of face
  /// `f`, one entry per control point, evaluated in chart `c`, with their derivatives up to
  /// `derivative_order` (0, 1 or 2; the consumers read `dx`, `dy` only when they ask for order 1 or
  /// more, `dxx`, `dxy`, `dyy` only for order 2).
  void basis_functions(face_descriptor f, const std::array<double, 3>& b, std::size_t c,
                       std::vector<Basis_value>& out, int derivative_order) const;
  /// the value of the spline at the point `b` of face `f`, evaluated in chart `c` (the consumers
  /// pass `derivative_order = 0` and read `value` only)
  Jet evaluate(face_descriptor f, const std::array<double, 3>& b, std::size_t c, int derivative_order) const;
  /// @}
};
