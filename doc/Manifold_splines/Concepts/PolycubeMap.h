/*!
\ingroup PkgManifoldSplinesConcepts
\cgalConcept

The concept `PolycubeMap` describes a bijective map f: M → P from a closed triangle mesh M (a
`FaceGraph`) onto a polycube P, a closed surface made of axis-aligned unit squares of the integer
lattice, as the polycube T-splines need it. P's faces are maximal planar regions (disks, or annuli and
other non-disks in genus > 0); every face of M lies in one face of P, and its three corners have
coordinates in that face's chart: the two lattice axes other than the face's normal axis, ordered so
that (u, v, outward normal) is right-handed. Two charts that share an edge of P differ by a quarter
turn and a translation (`CGAL::Quarter_turn_affine_atlas_traits`); the corners of P with k ≠ 4 unit
squares around them are the only extraordinary points.

Labels: `0..5` stand for the outward normals `+X, −X, +Y, −Y, +Z, −Z`.

\cgalHasModel `CGAL::Manifold_splines::Polycube_map<TriangleMesh, VertexPointMap>`
*/
class PolycubeMap
{
public:
  /// \name Types
  /// @{

  /// `boost::graph_traits<TriangleMesh>::face_descriptor` of M
  typedef unspecified_type face_descriptor;
  /// `boost::graph_traits<TriangleMesh>::vertex_descriptor` of M
  typedef unspecified_type vertex_descriptor;
  /// `std::array<double, 2>`: a point of a chart of P
  typedef unspecified_type Chart_point;
  /// `std::array<double, 3>`: a point of P in lattice coordinates
  typedef unspecified_type Lattice_point;
  /// a corner of P: members `vertex` (the vertex of M mapped to it), `point` and `k`
  typedef unspecified_type Corner;

  /// @}

  /// \name Queries
  /// @{

  /// the number of faces of P
  int number_of_polycube_faces() const;
  /// the label (0..5) of face `c` of P
  int polycube_face_label(int c) const;
  /// the face of P that holds face `f` of M
  int polycube_face(face_descriptor f) const;
  /// the label (0..5) of the face of P that holds face `f` of M
  int label(face_descriptor f) const;
  /// f(v), in lattice coordinates
  Lattice_point image(vertex_descriptor v) const;
  /// the chart coordinates of the three corners of `f`: corner `k` is the source of the `k`-th
  /// halfedge of `f` from `halfedge(f)`; counterclockwise
  std::array<Chart_point, 3> chart_coordinates(face_descriptor f) const;
  /// the corners of P
  const std::vector<Corner>& corners() const;
  /// the unit squares of P, each as its 4 lattice corners (`std::array<std::array<long long, 3>, 4>`),
  /// counterclockwise seen from outside and starting at the corner of smallest chart coordinates,
  /// so that its first edge runs along the chart's first axis (what `fit_polycube_spline()` builds
  /// its knots on)
  const std::vector<std::array<std::array<long long, 3>, 4>>& polycube_squares() const;
  /// the inverse map: the face of M and the barycentric coordinates of the point `p` of face `c` of
  /// P, or nothing if `p` is not on that face
  std::optional<std::pair<face_descriptor, std::array<double, 3>>> locate(int c, const Chart_point& p) const;

  /// @}
};
