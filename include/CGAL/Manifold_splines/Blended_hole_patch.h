// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_BLENDED_HOLE_PATCH_H
#define CGAL_MANIFOLD_SPLINES_BLENDED_HOLE_PATCH_H

/// \file Blended_hole_patch.h
/// A hole of a manifold spline filled by a local surface over the cone chart of its singular point,
/// blended with the spline on a ring of faces around it by a smooth partition of unity: smooth by
/// construction, with no constraints to sample (the user manual, "Hole regions").

#include <CGAL/Manifold_splines/Cone_chart.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/Spline_fitting.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

/// \ingroup PkgManifoldSplinesRef
/// Options of `Blended_hole_patch`.
struct Blended_hole_options
{
  int rings = 2;       ///< rings of spline faces around the hole in the blend region at first
  int max_rings = 4;   ///< more rings while the blend annulus is thinner than `min_annulus_ratio`
  /// smallest ratio of the annulus' outer to inner radius in the cone chart
  double min_annulus_ratio = 1.25;
  /// knot intervals per side of the local surface's square, tried in this order until it meets
  /// `accuracy` (the last is kept otherwise)
  std::vector<int> intervals{6, 9, 12, 16, 20};
  /// weight of the local surface's second differences (thin-plate stand-in), relative to its data term
  double fairness = 1e-4;
  int spline_samples_per_face = 6;  ///< lattice points per ring face where the local surface fits the spline
  /// largest error of the local surface at the data inside and at the spline samples on the ring
  /// that counts as met (absolute; the fitting sets it from its tolerance)
  double accuracy = 0;
  /// rounds of closest-point correction of the data parameters per solve (0: the projection's
  /// parameters; on the eight, 2 rounds raised the largest error from below to above the tolerance)
  int parameter_corrections = 0;
  int check_samples_per_edge = 64;  ///< sample pairs per region boundary edge for the gap and normal checks
  /// largest normal angle across a region boundary edge accepted (surfaces), degrees
  double max_normal_deviation_deg = 0.5;
};

/// \ingroup PkgManifoldSplinesRef
/// What a `Blended_hole_patch` measured.
struct Blended_hole_report
{
  /// \var std::size_t hole_faces
  /// faces of the hole
  std::size_t hole_faces = 0, ring_faces = 0; ///< faces of the blend ring around the hole
  int rings = 0;                              ///< rings of faces around the hole in the blend region
  std::size_t control_points = 0;             ///< of the local surface
  int intervals = 0;                          ///< knot intervals per side of the local surface
  /// \var std::size_t data_points
  /// data points on the faces of the region (hole and ring), fitted by the local surface
  /// \var std::size_t spline_samples
  /// samples of the spline on the ring fitted by the local surface (those of positive weight \f$1 - b\f$)
  std::size_t data_points = 0, spline_samples = 0;
  Cone_chart_report chart;                    ///< what the cone chart of the region found
  /// \var double inner_radius
  /// the blend annulus in the cone chart: smallest inner radius \f$r_1(\theta)\f$ over the angles
  /// \var double inner_radius_max
  /// largest inner radius \f$r_1(\theta)\f$ over the angles
  /// \var double outer_radius
  /// smallest outer radius \f$r_2(\theta)\f$ over the angles
  /// \var double annulus_ratio
  /// smallest ratio \f$r_2/r_1\f$ over the angles
  double inner_radius = 0, inner_radius_max = 0, outer_radius = 0, annulus_ratio = 0;
  /// \var double data_rms
  /// RMS error of the blended surface at the data points of the region
  double data_rms = 0, data_max = 0;          ///< largest error there
  double spline_gap_max = 0;                  ///< local surface against the spline at the ring samples
  /// \var double position_gap_max
  /// across every edge between the hole, the ring and the spline faces: largest position gap
  /// (same point from both faces)
  /// \var double normal_deviation_max_deg
  /// across the same edges: largest normal angle (points 1e-6 apart), degrees
  double position_gap_max = 0, normal_deviation_max_deg = 0;
  /// triangles of a tessellation of the region (8 per face side) whose normal is more than 90
  /// degrees from a neighbour's
  std::size_t fold_triangles = 0;
};

namespace internal {
// r(θ) = c0 + Σ_k (a_k cos kθ + b_k sin kθ), k <= 8: a smooth periodic radius, fitted to the largest
// (smallest) radius per angular bin of a point set and shifted to lie above (below) all of them
struct Radial_envelope
{
  static constexpr int K = 8, bins = 96;
  std::array<double, 2 * K + 1> c{};
  double operator()(double t) const
  {
    double r = c[0];
    for(int k = 1; k <= K; ++k) r += c[std::size_t(2 * k - 1)] * std::cos(k * t) + c[std::size_t(2 * k)] * std::sin(k * t);
    return r;
  }
  bool fit_above(const std::vector<std::complex<double>>& p) { return fit(p, 1); }
  bool fit_below(const std::vector<std::complex<double>>& p) { return fit(p, -1); }

private:
  static double bin_angle(int b) { return -CGAL_PI + (b + 0.5) * 2 * CGAL_PI / bins; }
  bool fit(const std::vector<std::complex<double>>& p, int side)
  {
    // per bin the extreme radius, over the bin and its two neighbours (points between bin centres)
    std::array<double, bins> e;
    std::array<char, bins> has{};
    for(const auto& z : p) {
      const int b = (std::min)(bins - 1, int((std::arg(z) + CGAL_PI) / (2 * CGAL_PI) * bins));
      for(int db = -1; db <= 1; ++db) {
        const int q = (b + db + bins) % bins;
        const double r = std::abs(z);
        if(!has[std::size_t(q)] || (side > 0 ? r > e[std::size_t(q)] : r < e[std::size_t(q)])) e[std::size_t(q)] = r;
        has[std::size_t(q)] = 1;
      }
    }
    Eigen::MatrixXd A(bins, 2 * K + 1);
    Eigen::VectorXd y(bins);
    int n = 0;
    for(int b = 0; b < bins; ++b) {
      if(!has[std::size_t(b)]) {
        if(side < 0) return false; // the region's boundary must surround the centre
        continue;
      }
      const double t = bin_angle(b);
      A(n, 0) = 1;
      for(int k = 1; k <= K; ++k) {
        A(n, 2 * k - 1) = std::cos(k * t);
        A(n, 2 * k) = std::sin(k * t);
      }
      y(n++) = e[std::size_t(b)];
    }
    if(n < 2 * K + 1) {
      c.fill(0);
      for(int b = 0; b < bins; ++b)
        if(has[std::size_t(b)]) c[0] = side > 0 ? (std::max)(c[0], e[std::size_t(b)]) : (c[0] == 0 ? e[std::size_t(b)] : (std::min)(c[0], e[std::size_t(b)]));
      return n > 0;
    }
    // least squares, then the targets of the bins on the wrong side are moved by their violation
    // and the fit redone: an envelope that hugs the extremes instead of their mean
    const auto qr = A.topRows(n).colPivHouseholderQr();
    Eigen::VectorXd target = y.head(n), x;
    for(int round = 0; round < 30; ++round) {
      x = qr.solve(target);
      const Eigen::VectorXd v = side * (y.head(n) - A.topRows(n) * x); // > 0: on the wrong side
      if(v.maxCoeff() <= 1e-3 * std::abs(x[0])) break;
      for(int i = 0; i < n; ++i)
        if(v[i] > 0) target[i] += side * v[i];
    }
    for(int i = 0; i <= 2 * K; ++i) c[std::size_t(i)] = x[i];
    // shift onto the right side of every point (1% of the mean radius to spare)
    double shift = 0;
    for(const auto& z : p) shift = (std::max)(shift, side * (std::abs(z) - (*this)(std::arg(z))));
    c[0] += side * (shift + 0.01 * std::abs(x[0]));
    return true;
  }
};

// ζ -> (ζ - a) / (1 - conj(a) ζ), composed for every a: holomorphic automorphisms of the unit disk
struct Disk_recentring
{
  std::vector<std::complex<double>> a;
  static std::complex<double> move(std::complex<double> z, std::complex<double> c) { return (z - c) / (1. - std::conj(c) * z); }
  std::complex<double> operator()(std::complex<double> z) const
  {
    for(const auto& c : a) z = move(z, c);
    return z;
  }
};

// ζ -> s ζ |ζ|^(γ-1)
struct Radial_map
{
  double gamma = 1, scale = 1;
  std::complex<double> operator()(std::complex<double> z) const
  {
    const double r = std::abs(z);
    return r > 0 ? scale * std::pow(r, gamma - 1) * z : z;
  }
};

// uniform cubic B-spline basis on [-1, 1] with n intervals: first index and the 4 weights
inline int uniform_cubic_basis(double x, int n, std::array<double, 4>& w)
{
  const double s = (x + 1) * 0.5 * n;
  int i = int(std::floor(s));
  i = (std::max)(0, (std::min)(n - 1, i));
  const double t = s - i, u = 1 - t;
  w = {{u * u * u / 6, (3 * t * t * t - 6 * t * t + 4) / 6, (-3 * t * t * t + 3 * t * t + 3 * t + 1) / 6, t * t * t / 6}};
  return i;
}
} // namespace internal

/// \ingroup PkgManifoldSplinesRef
/// A hole of a manifold spline filled by a local surface \f$G\f$ over the cone chart \f$\zeta\f$ of
/// its singular point (`Cone_chart`) and blended with the spline \f$F\f$ on a ring of faces around
/// it: \f$S = b\,G + (1 - b)\,F\f$ with \f$b = 1\f$ for \f$|\zeta| \le r_1\f$ (the hole, where the
/// spline's basis is incomplete), \f$b = 0\f$ for \f$|\zeta| \ge r_2\f$ (the region's boundary), and
/// the quintic smoothstep of \f$|\zeta|\f$ between. \f$\zeta\f$ is holomorphic in the chart
/// coordinates of the ring and \f$G\f$ is a bicubic B-spline in \f$\zeta\f$ on the square
/// \f$[-1,1]^2\f$, so \f$S\f$ is \f$C^2\f$ wherever \f$F\f$ is: \f$G^1\f$ holds everywhere, not at
/// samples. The radii \f$r_1(\theta) < r_2(\theta)\f$ are smooth envelopes (8 harmonics) of the hole
/// and of the region's boundary in the chart, after a disk automorphism centres the hole and a
/// radial power map puts it at half the boundary's radius. \f$G\f$ is fitted by least squares to the
/// data points of the region and to samples of \f$F\f$ on the ring weighted by \f$1 - b\f$, with a
/// second-difference penalty on its control points; its knot intervals grow until the blended
/// surface meets `Blended_hole_options::accuracy` at the data. The patch is refused (throws) when
/// it misses that accuracy, or when its tessellation folds or a normal angle across a region
/// boundary edge exceeds `Blended_hole_options::max_normal_deviation_deg`.
///
/// \tparam Spline a `Triangular_bspline_3` over an `Affine_atlas`
template <class Spline>
class Blended_hole_patch
{
public:
  /// the domain mesh type of the spline
  typedef typename Spline::Mesh Mesh;
  /// a face of the domain
  typedef typename Mesh::Face_index Face_index;
  /// a halfedge of the domain
  typedef typename Mesh::Halfedge_index Halfedge_index;
  /// a value of the spline and of the patch
  typedef typename Spline::Value Value;
  /// the dimension of the values
  static constexpr int d = Spline::dimension;
  /// barycentric coordinates of a point of a face, as the spline and the cone chart take them
  typedef std::array<double, 3> Barycentric_coordinates;

  /// Builds the patch of the hole `hole_faces` (a disk of faces where `spline` is not used) of
  /// `spline`, whose control points are fitted, around the singular vertex `cone_vertex` (the
  /// chart develops the whole region; `Mesh::null_vertex()` if the singular point is not one
  /// vertex) or the singular faces `core_faces` (the chart develops the others; empty: the whole hole). The blend ring is made of faces `usable(f)` accepts (faces where the spline is
  /// used, not claimed by another hole); `edge_vector(h)` gives the flat metric of the spline's
  /// charts on every halfedge of the region but the core (the atlas' 1-form, see `Cone_chart`). `data` and `values`: the data
  /// points (parameters and values, one row each); those on the region's faces are fitted (their
  /// parameters moved by `Blended_hole_options::parameter_corrections`, restored on failure).
  /// \throws Numerical_failure if no ring gives a cone chart with a wide enough annulus, or the result
  /// misses `options.accuracy` (when positive) or folds (the caller then falls back to a `Hole_patch`)
  Blended_hole_patch(const Spline& spline, const std::vector<Face_index>& hole_faces,
                     const std::vector<Face_index>& core_faces, typename Mesh::Vertex_index cone_vertex,
                     const std::function<bool(Face_index)>& usable,
                     const std::function<std::complex<double>(Halfedge_index)>& edge_vector,
                     std::vector<Surface_parameter<Face_index>>& data, const Eigen::MatrixXd& values,
                     const Blended_hole_options& options = Blended_hole_options())
      : spline_(spline), options_(options)
  {
    report_.hole_faces = hole_faces.size();
    build_chart(hole_faces, core_faces, cone_vertex, usable, edge_vector);
    fit_local_surface(data, values);
    measure();
    auto restore = [&] {
      for(const auto& o : original_) data[o.first] = o.second;
    };
    if(options_.accuracy > 0 && !(report_.data_max <= options_.accuracy)) {
      restore();
      fail("the local surface misses the accuracy (data " + std::to_string(report_.data_max) + ", spline " +
           std::to_string(report_.spline_gap_max) + ", accuracy " + std::to_string(options_.accuracy) + ")");
    }
    if constexpr(d == 3)
      if(report_.fold_triangles > 0 || !(report_.normal_deviation_max_deg <= options_.max_normal_deviation_deg)) {
        restore();
        fail("folds (" + std::to_string(report_.fold_triangles) + " triangles, normal angle " +
             std::to_string(report_.normal_deviation_max_deg) + " degrees)");
      }
  }

  /// what the patch measured
  const Blended_hole_report& report() const { return report_; }
  /// the cone chart \f$\zeta\f$ of the region (hole and ring)
  const Cone_chart<Mesh>& chart() const { return *chart_; }
  /// whether `f` is a face of the region (hole or ring)
  bool covers(Face_index f) const { return chart_->contains(f); }
  /// whether `f` is a face of the hole (the local surface alone)
  bool is_hole(Face_index f) const { return chart_->is_inner(f); }
  /// the blend weight of the local surface at \f$\zeta\f$
  double blend_weight(std::complex<double> z) const
  {
    const double r = std::abs(z), theta = std::arg(z);
    const double r1 = inner_(theta), r2 = outer_(theta);
    if(r <= r1) return 1;
    if(r >= r2) return 0;
    const double t = (r - r1) / (r2 - r1);
    return 1 - t * t * t * (10 - 15 * t + 6 * t * t);
  }
  /// the local surface at \f$\zeta\f$
  Value local_surface(std::complex<double> z) const
  {
    std::array<double, 4> wx, wy;
    const int n = report_.intervals;
    const int i = internal::uniform_cubic_basis(z.real(), n, wx), j = internal::uniform_cubic_basis(z.imag(), n, wy);
    Value v = Value::Zero();
    for(int a = 0; a < 4; ++a)
      for(int b = 0; b < 4; ++b) v += wx[std::size_t(a)] * wy[std::size_t(b)] * control_.row((i + a) * (n + 3) + j + b).transpose();
    return v;
  }
  /// the coordinate of the local surface at `(f, b)`: the cone chart's \f$\zeta\f$ composed with
  /// the radial map \f$\zeta \mapsto s\,\zeta|\zeta|^{\gamma-1}\f$ (smooth away from the centre, which
  /// lies in the hole) that puts the hole at half the radius of the blend region's boundary (an
  /// exponential chart squeezes a pole's hole to a dot, a cone chart widens it)
  std::complex<double> coordinate(Face_index f, const Barycentric_coordinates& b) const
  {
    return radial_(recentre_(chart_->operator()(f, b)));
  }
  /// the surface at the point `(f, b)` of a face of the region
  Value evaluate(Face_index f, const Barycentric_coordinates& b) const
  {
    const std::complex<double> z = coordinate(f, b);
    if(chart_->is_inner(f)) return local_surface(z);
    const double w = blend_weight(z);
    const Value F = spline_.evaluate(f, b, 0).value;
    return w == 0 ? F : Value(w * local_surface(z) + (1 - w) * F);
  }
  /// maps the local surface's values by \f$v \mapsto s\,v + c\f$ (back to the input's units, as the
  /// spline's control points are mapped), and the measured gaps and errors with them
  void map_values(double s, const Value& c)
  {
    for(Eigen::Index r = 0; r < control_.rows(); ++r) control_.row(r) = s * control_.row(r) + c.transpose();
    for(double* x : {&report_.data_rms, &report_.data_max, &report_.spline_gap_max, &report_.position_gap_max}) *x *= s;
  }

private:
  [[noreturn]] static void fail(const std::string& why) { throw Numerical_failure("Blended_hole_patch: " + why); }

  // the region grows ring by ring (faces sharing a vertex with it) until the annulus is wide enough
  void build_chart(const std::vector<Face_index>& hole_faces, const std::vector<Face_index>& core_faces,
                   typename Mesh::Vertex_index cone_vertex, const std::function<bool(Face_index)>& usable,
                   const std::function<std::complex<double>(Halfedge_index)>& edge_vector)
  {
    const Mesh& tm = spline_.mesh();
    std::set<Face_index> region(hole_faces.begin(), hole_faces.end());
    std::string last;
    double best_ratio = 1.05; // thinner annuli are refused
    for(int ring = 1; ring <= options_.max_rings; ++ring) {
      const std::vector<Face_index> current(region.begin(), region.end());
      bool blocked = false;
      for(Face_index f : current)
        for(auto v : vertices_around_face(halfedge(f, tm), tm))
          for(Face_index g : faces_around_target(halfedge(v, tm), tm)) {
            if(region.count(g)) continue;
            if(g == Mesh::null_face() || !usable(g)) blocked = true;
            else region.insert(g);
          }
      blocked = !fill_pockets(region, usable) || blocked;
      if(ring < options_.rings) continue;
      try {
        const std::vector<Face_index> all(region.begin(), region.end()), inner = enclosed(region, hole_faces);
        std::unique_ptr<Cone_chart<Mesh>> chart;
        // the metric on the whole region around a single cone vertex, else but for the core, else on
        // the ring only
        if(cone_vertex != Mesh::null_vertex()) try {
            chart = std::make_unique<Cone_chart<Mesh>>(tm, all, inner, cone_vertex, edge_vector);
          } catch(const Numerical_failure&) {
          }
        if(!chart && !core_faces.empty()) try {
            chart = std::make_unique<Cone_chart<Mesh>>(tm, all, inner, core_faces, edge_vector);
          } catch(const Numerical_failure&) {
          }
        if(!chart) chart = std::make_unique<Cone_chart<Mesh>>(tm, all, inner, edge_vector);
        internal::Radial_envelope r1, r2;
        internal::Radial_map radial;
        internal::Disk_recentring recentre;
        const double ratio = annulus(*chart, r1, r2, recentre, radial);
        if(ratio > best_ratio) { // the widest annulus so far
          best_ratio = ratio;
          chart_ = std::move(chart);
          inner_ = r1;
          outer_ = r2;
          radial_ = radial;
          recentre_ = recentre;
          report_.rings = ring;
        } else
          last += std::string(last.empty() ? "" : "; ") + "ring " + std::to_string(ring) + ": annulus ratio " +
                  std::to_string(ratio) + " (radii " + std::to_string(chart->inner_radius()) + ", " +
                  std::to_string(chart->outer_radius()) + ")";
        if(best_ratio >= options_.min_annulus_ratio) break;
      } catch(const Numerical_failure& e) {
        last += std::string(last.empty() ? "" : "; ") + "ring " + std::to_string(ring) + ": " + e.what();
        if(blocked || chart_) break; // a larger region only gets worse
      }
      if(blocked) break;
    }
    if(!chart_) fail("no cone chart around the hole with a blend annulus (" + (last.empty() ? "annuli too thin" : last) + ")");
    report_.chart = chart_->report();
    report_.ring_faces = report_.chart.ring_faces;
    report_.annulus_ratio = best_ratio;
    report_.inner_radius = report_.outer_radius = std::numeric_limits<double>::infinity();
    for(int i = 0; i < 360; ++i) {
      const double t = (i - 180) * CGAL_PI / 180;
      report_.inner_radius = (std::min)(report_.inner_radius, inner_(t));
      report_.inner_radius_max = (std::max)(report_.inner_radius_max, inner_(t));
      report_.outer_radius = (std::min)(report_.outer_radius, outer_(t));
    }
  }

  // the blend annulus: smooth radial functions r1 above the inner region and r2 below the region's
  // boundary (envelopes of a few harmonics); returns min r2/r1 (0 if they cross)
  static double annulus(const Cone_chart<Mesh>& chart, internal::Radial_envelope& r1, internal::Radial_envelope& r2,
                        internal::Disk_recentring& recentre, internal::Radial_map& radial)
  {
    std::vector<std::complex<double>> in = chart.inner_points(), out = chart.outer_points();
    // the disk automorphisms that take the inner region's centroid to the centre (three rounds)
    recentre.a.clear();
    for(int round = 0; round < 3; ++round) {
      std::complex<double> m = 0;
      for(const auto& z : in) m += z;
      m /= double(in.size());
      if(!(std::abs(m) < 0.9)) return 0;
      recentre.a.push_back(m);
      for(auto& z : in) z = internal::Disk_recentring::move(z, m);
    }
    for(auto& z : out) z = recentre(z);
    if(!r1.fit_above(in) || !r2.fit_below(out)) return 0;
    // mean radii of the two envelopes -> 0.45 and 0.9
    const double a = r1.c[0], b = r2.c[0];
    radial.gamma = a > 0 && a < b ? std::log(0.5) / std::log(a / b) : 1.;
    radial.scale = 1;
    radial.scale = 0.9 / std::abs(radial(std::complex<double>(b, 0)));
    for(auto& z : in) z = radial(z);
    for(auto& z : out) z = radial(z);
    if(!r1.fit_above(in) || !r2.fit_below(out)) return 0;
    double ratio = std::numeric_limits<double>::infinity();
    for(int i = 0; i < 720; ++i) {
      const double t = (i - 360) * CGAL_PI / 360;
      if(!(r1(t) > 0)) return 0;
      ratio = (std::min)(ratio, r2(t) / r1(t));
    }
    return ratio;
  }

  // adds the faces outside `region` that it encloses (all edge-connected components of the other
  // faces but the largest); false if one of them is not usable
  bool fill_pockets(std::set<Face_index>& region, const std::function<bool(Face_index)>& usable) const
  {
    const Mesh& tm = spline_.mesh();
    std::vector<int> comp(num_faces(tm), -1);
    std::vector<std::vector<Face_index>> comps;
    for(Face_index f0 : faces(tm)) {
      if(region.count(f0) || comp[std::size_t(f0)] >= 0) continue;
      comps.emplace_back(1, f0);
      comp[std::size_t(f0)] = int(comps.size()) - 1;
      for(std::size_t i = 0; i < comps.back().size(); ++i)
        for(Halfedge_index h : halfedges_around_face(halfedge(comps.back()[i], tm), tm)) {
          const Face_index g = face(opposite(h, tm), tm);
          if(g == Mesh::null_face() || region.count(g) || comp[std::size_t(g)] >= 0) continue;
          comp[std::size_t(g)] = comp[std::size_t(f0)];
          comps.back().push_back(g);
        }
    }
    std::size_t largest = 0;
    for(std::size_t c = 1; c < comps.size(); ++c)
      if(comps[c].size() > comps[largest].size()) largest = c;
    bool ok = true;
    for(std::size_t c = 0; c < comps.size(); ++c) {
      if(c == largest) continue;
      for(Face_index f : comps[c]) ok = ok && usable(f);
      if(ok) region.insert(comps[c].begin(), comps[c].end());
    }
    return ok;
  }

  // the hole with the pockets of spline faces it encloses: the region minus the ring faces
  // reachable from the region's boundary across edges
  std::vector<Face_index> enclosed(const std::set<Face_index>& region, const std::vector<Face_index>& hole_faces) const
  {
    const Mesh& tm = spline_.mesh();
    const std::set<Face_index> hole(hole_faces.begin(), hole_faces.end());
    std::set<Face_index> outer;
    std::vector<Face_index> queue;
    for(Face_index f : region) {
      if(hole.count(f)) continue;
      for(Halfedge_index h : halfedges_around_face(halfedge(f, tm), tm))
        if(!region.count(face(opposite(h, tm), tm)) && outer.insert(f).second) queue.push_back(f);
    }
    for(std::size_t i = 0; i < queue.size(); ++i)
      for(Halfedge_index h : halfedges_around_face(halfedge(queue[i], tm), tm)) {
        const Face_index g = face(opposite(h, tm), tm);
        if(region.count(g) && !hole.count(g) && outer.insert(g).second) queue.push_back(g);
      }
    std::vector<Face_index> inner;
    for(Face_index f : region)
      if(!outer.count(f)) inner.push_back(f);
    return inner;
  }

  // G is fitted to the data on the whole region and to the spline on the ring, weighted by 1 - b
  // there (where the blend uses the spline); between solves the data points' parameters are moved
  // to their closest points on the blended surface (Gauss-Newton within their faces), as the
  // spline's fit does: the data's parameters come from a projection onto the piecewise-flat
  // domain, whose kinks no smooth surface follows
  void fit_local_surface(std::vector<Surface_parameter<Face_index>>& data, const Eigen::MatrixXd& values)
  {
    std::vector<std::size_t> ids;
    for(std::size_t i = 0; i < data.size(); ++i)
      if(chart_->contains(data[i].first)) ids.push_back(i);
    for(std::size_t i : ids) original_.emplace_back(i, data[i]);
    std::vector<std::complex<double>> sz;
    std::vector<Value> sv;
    std::vector<double> sw;
    const int m = options_.spline_samples_per_face;
    for(Face_index f : faces_of_ring())
      for(int i = 0; i <= m; ++i)
        for(int j = 0; i + j <= m; ++j) {
          const Barycentric_coordinates b{{double(i) / m, double(j) / m, double(m - i - j) / m}};
          const std::complex<double> z = coordinate(f, b);
          if(std::abs(z) > 1.15 * outer_(std::arg(z))) continue; // the spline alone there
          const double w = 1 - blend_weight(z);
          if(w <= 0) continue;
          sz.push_back(z);
          sv.push_back(spline_.evaluate(f, b, 0).value);
          sw.push_back(w);
        }
    report_.data_points = ids.size();
    report_.spline_samples = sz.size();
    for(std::size_t k = 0; k < options_.intervals.size(); ++k) {
      for(int round = 0; round <= options_.parameter_corrections; ++round) {
        std::vector<std::complex<double>> zs = sz;
        std::vector<Value> targets = sv;
        std::vector<double> weights = sw;
        for(std::size_t i : ids) {
          zs.push_back(coordinate(data[i].first, data[i].second));
          targets.push_back(values.row(Eigen::Index(i)).transpose());
          weights.push_back(1);
        }
        solve(options_.intervals[k], zs, targets, weights);
        if(round < options_.parameter_corrections)
          for(std::size_t i : ids) correct_parameter(data[i], values.row(Eigen::Index(i)).transpose());
      }
      double sq = 0, dmax = 0, gmax = 0;
      for(std::size_t i : ids) {
        const double e = (evaluate(data[i].first, data[i].second) - Value(values.row(Eigen::Index(i)).transpose())).norm();
        sq += e * e;
        dmax = (std::max)(dmax, e);
      }
      for(std::size_t s = 0; s < sz.size(); ++s) gmax = (std::max)(gmax, (1 - sw[s]) * (local_surface(sz[s]) - sv[s]).norm());
      report_.data_max = dmax;
      report_.data_rms = ids.empty() ? 0 : std::sqrt(sq / double(ids.size()));
      report_.spline_gap_max = gmax;
      if(dmax <= options_.accuracy) break;
    }
  }
  // one Gauss-Newton step (two tries) towards the closest point of the surface, inside the face
  void correct_parameter(Surface_parameter<Face_index>& s, const Value& p) const
  {
    const double h = 1e-6;
    for(int it = 0; it < 2; ++it) {
      const Barycentric_coordinates& b = s.second;
      const Value S = evaluate(s.first, b);
      const Barycentric_coordinates b1{{b[0] + h, b[1], b[2] - h}}, b2{{b[0], b[1] + h, b[2] - h}};
      const bool back = b[2] < h; // step the other way at the edge b[2] = 0
      const double sh = back ? -h : h;
      const Barycentric_coordinates c1 = back ? Barycentric_coordinates{{b[0] - h, b[1], b[2] + h}} : b1;
      const Barycentric_coordinates c2 = back ? Barycentric_coordinates{{b[0], b[1] - h, b[2] + h}} : b2;
      if((std::min)({c1[0], c1[1], c2[0], c2[1]}) < 0) return;
      const Value J1 = (evaluate(s.first, c1) - S) / sh, J2 = (evaluate(s.first, c2) - S) / sh;
      Eigen::Matrix2d N;
      N << J1.dot(J1), J1.dot(J2), J1.dot(J2), J2.dot(J2);
      const Eigen::Vector2d g(J1.dot(p - S), J2.dot(p - S));
      if(!(N.determinant() > 1e-30 * N.trace() * N.trace())) return;
      Eigen::Vector2d step = N.ldlt().solve(g);
      // stay inside the face
      Barycentric_coordinates n{{b[0] + step[0], b[1] + step[1], b[2] - step[0] - step[1]}};
      double t = 1;
      for(int k = 0; k < 3; ++k) {
        const double dk = n[std::size_t(k)] - b[std::size_t(k)];
        if(n[std::size_t(k)] < 0 && dk < 0) t = (std::min)(t, -b[std::size_t(k)] / dk);
      }
      for(int k = 0; k < 3; ++k) n[std::size_t(k)] = (std::max)(0., b[std::size_t(k)] + t * (n[std::size_t(k)] - b[std::size_t(k)]));
      const double sum = n[0] + n[1] + n[2];
      for(double& x : n) x /= sum;
      if((evaluate(s.first, n) - p).norm() >= (S - p).norm()) return;
      s.second = n;
    }
  }
  std::vector<Face_index> faces_of_ring() const
  {
    std::vector<Face_index> out;
    for(Face_index f : faces(spline_.mesh()))
      if(chart_->contains(f) && !chart_->is_inner(f)) out.push_back(f);
    return out;
  }

  // least squares with the second differences of the control net as fairness term
  void solve(int n, const std::vector<std::complex<double>>& zs, const std::vector<Value>& targets,
             const std::vector<double>& weights)
  {
    const int side = n + 3, N = side * side;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N, N), rhs = Eigen::MatrixXd::Zero(N, d);
    std::array<double, 4> wx, wy;
    for(std::size_t s = 0; s < zs.size(); ++s) {
      const int i = internal::uniform_cubic_basis(zs[s].real(), n, wx), j = internal::uniform_cubic_basis(zs[s].imag(), n, wy);
      std::array<int, 16> id;
      std::array<double, 16> w;
      for(int a = 0; a < 4; ++a)
        for(int b = 0; b < 4; ++b) {
          id[std::size_t(4 * a + b)] = (i + a) * side + j + b;
          w[std::size_t(4 * a + b)] = wx[std::size_t(a)] * wy[std::size_t(b)];
        }
      const double ws = weights[s];
      for(int p = 0; p < 16; ++p) {
        rhs.row(id[std::size_t(p)]) += ws * w[std::size_t(p)] * targets[s].transpose();
        for(int q = 0; q < 16; ++q) A(id[std::size_t(p)], id[std::size_t(q)]) += ws * w[std::size_t(p)] * w[std::size_t(q)];
      }
    }
    // second differences xx, yy and (twice) xy, scaled like the data term per control point
    const double lambda = options_.fairness * double(zs.size()) / double(N);
    auto add_stencil = [&](const std::vector<std::pair<int, double>>& st, double weight) {
      for(const auto& p : st)
        for(const auto& q : st) A(p.first, q.first) += weight * lambda * p.second * q.second;
    };
    for(int a = 0; a < side; ++a)
      for(int b = 0; b < side; ++b) {
        if(a + 2 < side) add_stencil({{a * side + b, 1.}, {(a + 1) * side + b, -2.}, {(a + 2) * side + b, 1.}}, 1);
        if(b + 2 < side) add_stencil({{a * side + b, 1.}, {a * side + b + 1, -2.}, {a * side + b + 2, 1.}}, 1);
        if(a + 1 < side && b + 1 < side)
          add_stencil({{a * side + b, 1.}, {(a + 1) * side + b, -1.}, {a * side + b + 1, -1.}, {(a + 1) * side + b + 1, 1.}}, 2);
      }
    // a tiny ridge keeps the control points no sample or difference reaches determined
    A.diagonal().array() += 1e-12 * (A.diagonal().maxCoeff() + 1);
    Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
    if(ldlt.info() != Eigen::Success) fail("the local surface's normal equations failed");
    control_ = ldlt.solve(rhs);
    if(!control_.allFinite()) fail("the local surface's normal equations failed");
    report_.intervals = n;
    report_.control_points = std::size_t(N);
  }

  // normal of the surface at (f, b) by one-sided differences towards the face's interior
  Eigen::Vector3d normal_at(Face_index f, const Barycentric_coordinates& b, bool in_region) const
  {
    const double h = 1e-5;
    auto at = [&](const Barycentric_coordinates& x) -> Value {
      return in_region ? evaluate(f, x) : spline_.evaluate(f, x, 0).value;
    };
    const Barycentric_coordinates c{{1. / 3, 1. / 3, 1. / 3}};
    // two directions into the face: towards the centroid, and the centroid direction turned along the face
    Barycentric_coordinates b1, b2;
    int far = 0;
    for(int k = 1; k < 3; ++k)
      if(b[std::size_t(k)] < b[std::size_t(far)]) far = k;
    for(int k = 0; k < 3; ++k) {
      b1[std::size_t(k)] = b[std::size_t(k)] + h * (c[std::size_t(k)] - b[std::size_t(k)]);
      b2[std::size_t(k)] = b[std::size_t(k)] + h * ((k == far ? 1. : 0.) - b[std::size_t(k)]);
    }
    const Value p = at(b), p1 = at(b1), p2 = at(b2);
    Eigen::Vector3d u, v;
    for(int k = 0; k < 3; ++k) {
      u[k] = p1[k] - p[k];
      v[k] = p2[k] - p[k];
    }
    Eigen::Vector3d n = u.cross(v);
    return n.normalized();
  }

  // gap and normal angle across every edge between hole, ring and spline faces; folds in the region
  void measure()
  {
    if constexpr(d == 3) {
      const Mesh& tm = spline_.mesh();
      const int m = options_.check_samples_per_edge;
      for(Face_index f : faces(tm)) {
        if(!chart_->contains(f)) continue;
        for(Halfedge_index h : halfedges_around_face(halfedge(f, tm), tm)) {
          const Face_index g = face(opposite(h, tm), tm);
          if(g == Mesh::null_face()) continue;
          const bool g_in = chart_->contains(g);
          // every boundary between regions once: hole|ring from the hole, region|spline from the region
          const bool boundary = g_in ? (chart_->is_inner(f) && !chart_->is_inner(g)) : true;
          if(!boundary) continue;
          measure_edge(f, g, h, g_in, m);
        }
      }
      count_folds();
    }
  }
  int corner_of(Face_index f, typename Mesh::Vertex_index v) const
  {
    const Mesh& tm = spline_.mesh();
    int k = 0;
    for(Halfedge_index g = halfedge(f, tm); source(g, tm) != v; g = next(g, tm)) ++k;
    return k;
  }
  void measure_edge(Face_index f, Face_index g, Halfedge_index h, bool g_in, int m)
  {
    const Mesh& tm = spline_.mesh();
    const int fs = corner_of(f, source(h, tm)), ft = corner_of(f, target(h, tm));
    const int gs = corner_of(g, source(h, tm)), gt = corner_of(g, target(h, tm));
    const double eps = 1e-6;
    for(int i = 0; i < m; ++i) {
      const double t = (i + 0.5) / m;
      Barycentric_coordinates bf{{0, 0, 0}}, bg{{0, 0, 0}};
      bf[std::size_t(fs)] = 1 - t;
      bf[std::size_t(ft)] = t;
      bg[std::size_t(gs)] = 1 - t;
      bg[std::size_t(gt)] = t;
      const Value pf = evaluate(f, bf);
      const Value pg = g_in ? evaluate(g, bg) : spline_.evaluate(g, bg, 0).value;
      report_.position_gap_max = (std::max)(report_.position_gap_max, (pf - pg).norm());
      // 1e-6 into each face
      auto inward = [&](Barycentric_coordinates b) {
        for(double& x : b) x = (1 - eps) * x + eps / 3;
        return b;
      };
      const Eigen::Vector3d nf = normal_at(f, inward(bf), true), ng = normal_at(g, inward(bg), g_in);
      const double c = (std::max)(-1., (std::min)(1., nf.dot(ng)));
      report_.normal_deviation_max_deg = (std::max)(report_.normal_deviation_max_deg, std::acos(c) * 180 / CGAL_PI);
    }
  }
  void count_folds()
  {
    const int s = 8;
    for(Face_index f : faces(spline_.mesh())) {
      if(!chart_->contains(f)) continue;
      // sub-triangles of the lattice, (i, j) the first two barycentric indices
      std::vector<std::vector<Eigen::Vector3d>> p(std::size_t(s + 1));
      for(int i = 0; i <= s; ++i)
        for(int j = 0; i + j <= s; ++j) {
          const Value v = evaluate(f, {{double(i) / s, double(j) / s, double(s - i - j) / s}});
          p[std::size_t(i)].push_back(Eigen::Vector3d(v[0], v[1], v[2]));
        }
      auto normal = [&](int i0, int j0, int i1, int j1, int i2, int j2) {
        const Eigen::Vector3d& a = p[std::size_t(i0)][std::size_t(j0)];
        return (p[std::size_t(i1)][std::size_t(j1)] - a).cross(p[std::size_t(i2)][std::size_t(j2)] - a);
      };
      for(int i = 0; i < s; ++i)
        for(int j = 0; i + j < s; ++j) {
          const Eigen::Vector3d up = normal(i, j, i + 1, j, i, j + 1);
          if(i + j + 1 < s) {
            const Eigen::Vector3d down = normal(i + 1, j, i + 1, j + 1, i, j + 1);
            if(up.dot(down) < 0) ++report_.fold_triangles;
          }
          if(j > 0) {
            const Eigen::Vector3d left = normal(i, j, i + 1, j - 1, i + 1, j);
            if(up.dot(left) < 0) ++report_.fold_triangles;
          }
        }
    }
  }

  const Spline& spline_;
  Blended_hole_options options_;
  std::unique_ptr<Cone_chart<Mesh>> chart_;
  internal::Radial_envelope inner_, outer_;
  internal::Radial_map radial_;
  internal::Disk_recentring recentre_;
  Eigen::MatrixXd control_;
  std::vector<std::pair<std::size_t, Surface_parameter<Face_index>>> original_; // data parameters before the corrections
  Blended_hole_report report_;
};

} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_BLENDED_HOLE_PATCH_H
