/*!
\ingroup PkgManifoldSplinesConcepts
\cgalConcept

The concept `AffineAtlasTraits` fixes the transition group of an affine atlas
(`CGAL::Affine_atlas`) and the few operations and predicates the atlas needs on chart
coordinates: the group operations on transitions, fitting a transition to corresponding point
pairs, and the exact orientation predicate used for every combinatorial decision (flipped faces,
simplicity and winding of chart boundaries).

Chart coordinates are double-based: `FT` must be constructible from and convertible to `double`.
The orientation predicate must be exact on the coordinates (the models use the filtered predicates
of `CGAL::Exact_predicates_inexact_constructions_kernel`).

Conventions: a transition `T` from chart `a` to chart `b` maps chart-`a` coordinates to chart-`b`
coordinates; `Compose_transitions_2()(A, B)` is `A ∘ B` (first `B`, then `A`), so the cocycle
condition reads `T_ac = T_bc ∘ T_ab`.

\cgalHasModel `CGAL::Affine_atlas_traits<K>` (translations: atlases of a holomorphic 1-form)
\cgalHasModel `CGAL::Quarter_turn_affine_atlas_traits<K>` (`x ↦ R^q x + t`, `q ∈ ℤ/4`: polycube atlases)
*/
class AffineAtlasTraits
{
public:
  /// \name Types
  /// @{

  /// number type of chart coordinates (double-based)
  typedef unspecified_type FT;
  /// a point of a chart; default constructible, copyable
  typedef unspecified_type Point_2;
  /// an element of the transition group; default constructible, copyable
  typedef unspecified_type Transition;
  /// optional: `std::true_type` when every transition is a translation `x ↦ x + t` (then knot
  /// offsets are the same in every chart and `Triangular_bspline_3` develops a triangle in any
  /// chart that contains its vertices, its fast evaluation path); absent or `std::false_type`
  /// otherwise
  typedef unspecified_type Translations_only;

  /// a model of `std::function<Point_2(FT x, FT y)>`
  typedef unspecified_type Construct_point_2;
  /// a model of `std::function<std::array<FT,2>(const Point_2&)>`: the Cartesian coordinates
  typedef unspecified_type Compute_coordinates_2;
  /// a model of `std::function<Point_2(const Transition& T, const Point_2& p)>`: `T(p)`
  typedef unspecified_type Apply_transition_2;
  /// a model of `std::function<Transition(const Transition& A, const Transition& B)>`: `A ∘ B`
  typedef unspecified_type Compose_transitions_2;
  /// a model of `std::function<Transition(const Transition& T)>`: `T⁻¹`
  typedef unspecified_type Inverse_transition_2;
  /// a model of `std::function<Transition()>`: the identity
  typedef unspecified_type Identity_transition_2;
  /// Function object with
  /// `template <class InputIterator> FT operator()(const Transition& T, InputIterator first, InputIterator beyond) const`
  /// returning `max_i |T(p_i) − q_i|` over the pairs `(p_i, q_i)` (value type `std::pair<Point_2, Point_2>`).
  typedef unspecified_type Transition_residual_2;
  /// Function object with
  /// `template <class InputIterator> std::optional<Transition> operator()(InputIterator first, InputIterator beyond, FT relative_tolerance) const`:
  /// given one or more pairs `(p_i, q_i)` of corresponding points (value type
  /// `std::pair<Point_2, Point_2>`, `p_i` in the source chart, `q_i` in the target chart), the
  /// transition `T` of the group with `|T(p_i) − q_i| ≤ relative_tolerance · s` for all `i`, `s`
  /// the largest coordinate magnitude among the pairs; nothing when there is none, or when the
  /// pairs do not determine it (an empty range; for the quarter-turn group a single pair, or pairs
  /// whose `p_i` all coincide within the tolerance).
  typedef unspecified_type Compute_transition_2;
  /// a model of `std::function<CGAL::Orientation(const Point_2&, const Point_2&, const Point_2&)>`, exact
  typedef unspecified_type Orientation_2;
  /// @}

  /// \name Operations
  /// @{
  Construct_point_2 construct_point_2_object() const; ///< an instance of `Construct_point_2`
  Compute_coordinates_2 compute_coordinates_2_object() const; ///< an instance of `Compute_coordinates_2`
  Apply_transition_2 apply_transition_2_object() const; ///< an instance of `Apply_transition_2`
  Compose_transitions_2 compose_transitions_2_object() const; ///< an instance of `Compose_transitions_2`
  Inverse_transition_2 inverse_transition_2_object() const; ///< an instance of `Inverse_transition_2`
  Identity_transition_2 identity_transition_2_object() const; ///< an instance of `Identity_transition_2`
  Transition_residual_2 transition_residual_2_object() const; ///< an instance of `Transition_residual_2`
  Compute_transition_2 compute_transition_2_object() const; ///< an instance of `Compute_transition_2`
  Orientation_2 orientation_2_object() const; ///< an instance of `Orientation_2`
  /// @}
};
