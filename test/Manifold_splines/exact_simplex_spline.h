// Test-only reference evaluator of bivariate simplex splines and DMS triangular B-spline basis
// functions in exact rational arithmetic (CGAL::Exact_rational, GMP), ALGORITHMS.md §4.1-§4.2.
//
// Deliberately slow and obviously correct: the plain Micchelli recurrence with a naive choice of the
// three knots W (the first / last affinely independent triple in list order; in exact arithmetic the
// value does not depend on the choice), the half-open base case with the fixed direction
// d = (0.7548776662, 0.5698402910) read as exact decimals, no local frames, no pivoting rules.
// Inputs given as doubles are converted exactly (every double is a dyadic rational).
#ifndef MS_TEST_EXACT_SIMPLEX_SPLINE_H
#define MS_TEST_EXACT_SIMPLEX_SPLINE_H

#include <CGAL/Exact_rational.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

namespace ms_test {

typedef CGAL::Exact_rational Q;

struct Qpoint
{
  Q x, y;
};

inline Qpoint exact_point(double x, double y) { return Qpoint{Q(x), Q(y)}; }

/// Exact copy of any point type with `x()`/`y()` convertible to double (all our kernels store doubles).
template <class Point>
Qpoint exact_point(const Point& p)
{
  return Qpoint{Q(CGAL::to_double(p.x())), Q(CGAL::to_double(p.y()))};
}

/// det(a,b,c) = (b-a) x (c-a), twice the signed area.
inline Q det(const Qpoint& a, const Qpoint& b, const Qpoint& c)
{
  return (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
}

/// The fixed generic direction of the half-open rule, as the exact decimals 0.7548776662, 0.5698402910.
inline const Qpoint& half_open_direction()
{
  static const Qpoint d{Q(7548776662.0) / Q(10000000000.0), Q(5698402910.0) / Q(10000000000.0)};
  return d;
}

/// x in [a,b,c) iff x + eps*d lies in the open triangle for all small eps > 0; degenerate => false.
inline bool in_half_open_triangle(const Qpoint& x, const Qpoint& a, Qpoint b, Qpoint c)
{
  const Q D = det(a, b, c);
  if(CGAL::is_zero(D))
    return false;
  if(CGAL::is_negative(D))
    std::swap(b, c); // make (a,b,c) counter-clockwise
  const Qpoint& d = half_open_direction();
  const Qpoint* v[3] = {&a, &b, &c};
  for(int e = 0; e < 3; ++e) {
    const Qpoint& p = *v[e];
    const Qpoint& q = *v[(e + 1) % 3];
    // det(p,q,x + eps d) = det(p,q,x) + eps * ((q-p) x d)
    const Q o = det(p, q, x);
    if(CGAL::is_positive(o))
      continue;
    if(CGAL::is_negative(o))
      return false;
    const Q s = (q.x - p.x) * d.y - (q.y - p.y) * d.x;
    if(!CGAL::is_positive(s))
      return false;
  }
  return true;
}

/// x in the closed triangle (a,b,c) of either orientation; degenerate => false.
inline bool in_closed_triangle(const Qpoint& x, const Qpoint& a, const Qpoint& b, const Qpoint& c)
{
  const int s = CGAL::sign(det(a, b, c));
  if(s == 0)
    return false;
  return s * CGAL::sign(det(a, b, x)) >= 0 && s * CGAL::sign(det(b, c, x)) >= 0 &&
         s * CGAL::sign(det(c, a, x)) >= 0;
}

/// x in the closed segment [a,b].
inline bool on_closed_segment(const Qpoint& x, const Qpoint& a, const Qpoint& b)
{
  if(!CGAL::is_zero(det(a, b, x)))
    return false;
  const Q t = (x.x - a.x) * (b.x - a.x) + (x.y - a.y) * (b.y - a.y);
  const Q l = (b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y);
  return !CGAL::is_negative(t) && t <= l;
}

/// x in conv(V) (closed), by Caratheodory: some closed triangle or segment of knots contains x.
inline bool in_convex_hull(const Qpoint& x, const std::vector<Qpoint>& V)
{
  const std::size_t m = V.size();
  for(std::size_t i = 0; i < m; ++i)
    for(std::size_t j = i + 1; j < m; ++j) {
      if(on_closed_segment(x, V[i], V[j]))
        return true;
      for(std::size_t k = j + 1; k < m; ++k)
        if(in_closed_triangle(x, V[i], V[j], V[k]))
          return true;
    }
  return false;
}

/// How the reference picks the three knots W of the recurrence: first or last affinely independent
/// triple in list order (two independent naive rules; exact arithmetic makes the choice irrelevant).
enum class W_rule { first, last };

/// The simplex spline M(.|V) of §4.1 (normalisation without extra factors) and its derivatives, for a
/// fixed knot list V (|V| >= 3, at most 32 knots) and a fixed point x. Sub-multisets are keyed by a
/// bitmask over the positions in V; memoisation only avoids recomputing identical subsets.
class Exact_simplex_spline
{
public:
  Exact_simplex_spline(std::vector<Qpoint> V, Qpoint x, W_rule rule = W_rule::first)
    : V_(std::move(V)), x_(std::move(x)), rule_(rule)
  {
    if(V_.size() < 3 || V_.size() > 32)
      throw std::invalid_argument("Exact_simplex_spline: need 3..32 knots");
  }

  /// M(x|V).
  Q value() { return eval(full_mask(), {}); }

  /// D_{y_1} ... D_{y_k} M(x|V) by the derivative formula D_y M(x|S) = deg * sum_j mu_j M(x|S\{w_j}),
  /// y = sum_j mu_j w_j, sum_j mu_j = 0 (valid where x is off every knot line).
  Q derivative(const std::vector<Qpoint>& directions) { return eval(full_mask(), directions); }

private:
  typedef std::uint32_t Mask;
  Mask full_mask() const { return V_.size() == 32 ? ~Mask(0) : ((Mask(1) << V_.size()) - 1); }

  static int popcount(Mask m)
  {
    int c = 0;
    for(; m; m &= m - 1)
      ++c;
    return c;
  }

  // First (or last) affinely independent triple of S in list order; false if S is collinear.
  bool pick_W(Mask S, std::array<int, 3>& W) const
  {
    std::vector<int> ids;
    for(int i = 0; i < int(V_.size()); ++i)
      if(S & (Mask(1) << i))
        ids.push_back(i);
    if(rule_ == W_rule::last)
      std::vector<int>(ids.rbegin(), ids.rend()).swap(ids);
    const std::size_t m = ids.size();
    for(std::size_t a = 0; a < m; ++a)
      for(std::size_t b = a + 1; b < m; ++b)
        for(std::size_t c = b + 1; c < m; ++c)
          if(!CGAL::is_zero(det(V_[ids[a]], V_[ids[b]], V_[ids[c]]))) {
            W = {ids[a], ids[b], ids[c]};
            return true;
          }
    return false;
  }

  Q eval(Mask S, std::vector<Qpoint> dirs)
  {
    const int size = popcount(S);
    const int deg = size - 3;
    const std::size_t k = dirs.size();
    if(int(k) > deg)
      return Q(0); // piecewise polynomial of degree deg (distributional parts ignored)
    const auto key = std::make_pair(S, k);
    auto it = memo_.find(key);
    if(it != memo_.end())
      return it->second;
    Q result(0);
    if(size == 3) { // base case, k == 0
      std::array<int, 3> t{};
      int c = 0;
      for(int i = 0; i < int(V_.size()); ++i)
        if(S & (Mask(1) << i))
          t[c++] = i;
      const Q D = det(V_[t[0]], V_[t[1]], V_[t[2]]);
      if(!CGAL::is_zero(D) && in_half_open_triangle(x_, V_[t[0]], V_[t[1]], V_[t[2]]))
        result = Q(1) / CGAL::abs(D);
    } else {
      std::array<int, 3> W;
      if(pick_W(S, W)) { // all knots collinear: a line measure, 0 off the line
        const Qpoint &a = V_[W[0]], &b = V_[W[1]], &c = V_[W[2]];
        const Q D = det(a, b, c);
        std::array<Q, 3> coef;
        if(k == 0) { // barycentric coordinates of the point x
          coef[0] = det(x_, b, c) / D;
          coef[1] = det(a, x_, c) / D;
          coef[2] = det(a, b, x_) / D;
        } else { // barycentric coordinates of the vector y (they sum to 0), times deg
          const Qpoint y = dirs.back();
          dirs.pop_back();
          const Q m1 = (y.x * (c.y - a.y) - (c.x - a.x) * y.y) / D;
          const Q m2 = ((b.x - a.x) * y.y - y.x * (b.y - a.y)) / D;
          coef[0] = Q(deg) * (-m1 - m2);
          coef[1] = Q(deg) * m1;
          coef[2] = Q(deg) * m2;
        }
        for(int j = 0; j < 3; ++j)
          if(!CGAL::is_zero(coef[j]))
            result += coef[j] * eval(S & ~(Mask(1) << W[j]), dirs);
      }
    }
    memo_.emplace(key, result);
    return result;
  }

  std::vector<Qpoint> V_;
  Qpoint x_;
  W_rule rule_;
  std::map<std::pair<Mask, std::size_t>, Q> memo_; // per (subset, number of directions left)
};

/// DMS basis functions of §4.2 in exact arithmetic, from vertex knot clouds (cloud[v][0] = v).
class Exact_dms_basis
{
public:
  typedef std::array<std::size_t, 3> Triangle;
  typedef std::array<int, 3> Multi_index;

  Exact_dms_basis(std::vector<std::vector<Qpoint>> clouds, std::vector<Triangle> triangles, int degree)
    : clouds_(std::move(clouds)), triangles_(std::move(triangles)), n_(degree)
  {}

  /// From double-precision clouds of any point type (converted exactly).
  template <class Point>
  static Exact_dms_basis from_clouds(const std::vector<std::vector<Point>>& clouds,
                                     const std::vector<Triangle>& triangles, int degree)
  {
    std::vector<std::vector<Qpoint>> q(clouds.size());
    for(std::size_t v = 0; v < clouds.size(); ++v)
      for(const Point& p : clouds[v])
        q[v].push_back(exact_point(p));
    return Exact_dms_basis(std::move(q), triangles, degree);
  }

  int degree() const { return n_; }
  const std::vector<Triangle>& triangles() const { return triangles_; }
  const std::vector<Qpoint>& cloud(std::size_t v) const { return clouds_[v]; }

  /// All beta with |beta| = s, in the order (a, b, s-a-b) for a, b ascending.
  static std::vector<Multi_index> multi_indices(int s)
  {
    std::vector<Multi_index> out;
    for(int a = 0; a <= s; ++a)
      for(int b = 0; a + b <= s; ++b)
        out.push_back({a, b, s - a - b});
    return out;
  }

  /// V^I_beta = {t_{i,0..b0}, t_{j,0..b1}, t_{k,0..b2}} (n+3 knots).
  std::vector<Qpoint> knot_set(std::size_t I, const Multi_index& beta) const
  {
    std::vector<Qpoint> V;
    for(int m = 0; m < 3; ++m)
      for(int r = 0; r <= beta[m]; ++r)
        V.push_back(clouds_[triangles_[I][m]][r]);
    return V;
  }

  /// U^I_beta = {t_{i,0..b0-1}, t_{j,0..b1-1}, t_{k,0..b2-1}} (n knots): the blossom arguments.
  std::vector<Qpoint> blossom_arguments(std::size_t I, const Multi_index& beta) const
  {
    std::vector<Qpoint> U;
    for(int m = 0; m < 3; ++m)
      for(int r = 0; r < beta[m]; ++r)
        U.push_back(clouds_[triangles_[I][m]][r]);
    return U;
  }

  /// The beta-triangle Delta^I_beta = [t_{i,b0}, t_{j,b1}, t_{k,b2}] (any |beta| <= n).
  std::array<Qpoint, 3> beta_triangle(std::size_t I, const Multi_index& beta) const
  {
    return {clouds_[triangles_[I][0]][beta[0]], clouds_[triangles_[I][1]][beta[1]],
            clouds_[triangles_[I][2]][beta[2]]};
  }

  /// d^I_beta = |det(Delta^I_beta)|.
  Q scale(std::size_t I, const Multi_index& beta) const
  {
    const auto t = beta_triangle(I, beta);
    return CGAL::abs(det(t[0], t[1], t[2]));
  }

  /// N^I_beta(x) = d^I_beta M(x | V^I_beta).
  Q basis(std::size_t I, const Multi_index& beta, const Qpoint& x, W_rule rule = W_rule::first) const
  {
    Exact_simplex_spline M(knot_set(I, beta), x, rule);
    return scale(I, beta) * M.value();
  }

  /// D_{y_1}..D_{y_k} N^I_beta(x) (x off the knot lines).
  Q basis_derivative(std::size_t I, const Multi_index& beta, const Qpoint& x,
                     const std::vector<Qpoint>& directions, W_rule rule = W_rule::first) const
  {
    Exact_simplex_spline M(knot_set(I, beta), x, rule);
    return scale(I, beta) * M.derivative(directions);
  }

  /// Is x in Omega_I, the interior of the intersection of all beta-triangles, |beta| <= n?
  bool in_inner_region(std::size_t I, const Qpoint& x) const
  {
    for(int s = 0; s <= n_; ++s)
      for(const Multi_index& b : multi_indices(s)) {
        const auto t = beta_triangle(I, b);
        if(!CGAL::is_positive(det(t[0], t[1], t[2])) || !CGAL::is_positive(det(t[0], t[1], x)) ||
           !CGAL::is_positive(det(t[1], t[2], x)) || !CGAL::is_positive(det(t[2], t[0], x)))
          return false;
      }
    return true;
  }

private:
  std::vector<std::vector<Qpoint>> clouds_;
  std::vector<Triangle> triangles_;
  int n_;
};

} // namespace ms_test

#endif // MS_TEST_EXACT_SIMPLEX_SPLINE_H
