// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_HOLOMORPHIC_FORM_NUMERICS_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_HOLOMORPHIC_FORM_NUMERICS_H

/// \file Holomorphic_form_numerics.h
/// The numerics of the holomorphic forms (internal): wedge and Gram matrices of a basis, the
/// integer symplectic reduction, Nelder-Mead, and the distortion energy that chooses a form.

#include <CGAL/Manifold_splines/Discrete_one_form.h>
#include <CGAL/Manifold_splines/Exceptions.h>
#include <CGAL/Manifold_splines/internal/Indexed_mesh.h>

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace CGAL {
namespace Manifold_splines {

namespace internal {

/// `∫ x_i ∧ x_j` over the faces in the mask.
inline Eigen::MatrixXd wedge_matrix(const Indexed_mesh& m, const std::vector<Eigen::VectorXd>& x,
                                    const std::vector<int>& mask = {})
{
  const std::size_t n = x.size();
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, n);
  for(int f = 0; f < m.nf; ++f)
  {
    if(!mask.empty() && !mask[f]) continue;
    const int h01 = m.face_he[f][0], h20 = m.face_he[f][2];
    for(std::size_t i = 0; i < n; ++i)
    {
      const double a01 = value(x[i], h01), a02 = -value(x[i], h20);
      if(a01 == 0 && a02 == 0) continue;
      for(std::size_t j = 0; j < n; ++j)
        W(i, j) += 0.5 * (a01 * (-value(x[j], h20)) - a02 * value(x[j], h01));
    }
  }
  return W;
}

/// `⟨x_i, x_j⟩ = Σ_e w_e x_i(e) x_j(e)`
inline Eigen::MatrixXd gram_matrix(const std::vector<double>& w, const std::vector<Eigen::VectorXd>& x)
{
  const std::size_t n = x.size();
  Eigen::MatrixXd G(n, n);
  const Eigen::Map<const Eigen::VectorXd> wv(w.data(), Eigen::Index(w.size()));
  for(std::size_t i = 0; i < n; ++i)
    for(std::size_t j = i; j < n; ++j) G(i, j) = G(j, i) = (wv.array() * x[i].array() * x[j].array()).sum();
  return G;
}

/// Integer symplectic reduction: unimodular `S` with `Sᵀ W S = J = [[0, I], [−I, 0]]` for an integer
/// antisymmetric unimodular `W` (symplectic Gram–Schmidt with Euclid steps; every step is an
/// integer unimodular column operation).
inline Eigen::MatrixXi symplectic_basis(const Eigen::MatrixXi& W)
{
  const int n = int(W.rows());
  if(n % 2 != 0) throw Numerical_failure("intersection form of odd size");
  auto pair = [&](const Eigen::VectorXi& x, const Eigen::VectorXi& y) { return long((x.transpose() * W * y)(0, 0)); };
  std::vector<Eigen::VectorXi> rest;
  for(int i = 0; i < n; ++i) rest.push_back(Eigen::VectorXi::Unit(n, i));
  std::vector<Eigen::VectorXi> es, fs;
  while(!rest.empty())
  {
    Eigen::VectorXi e = rest.front();
    rest.erase(rest.begin());
    // Euclid on the pairings with e until one vector pairs to ±1 and the others to 0
    for(;;)
    {
      int best = -1, nz = 0;
      for(std::size_t k = 0; k < rest.size(); ++k)
      {
        const long p = pair(e, rest[k]);
        if(p == 0) continue;
        ++nz;
        if(best < 0 || std::abs(p) < std::abs(pair(e, rest[best]))) best = int(k);
      }
      if(best < 0) throw Numerical_failure("intersection form is degenerate (not unimodular)");
      const long pb = pair(e, rest[best]);
      if(nz == 1 && std::abs(pb) == 1) break;
      for(std::size_t k = 0; k < rest.size(); ++k)
      {
        if(int(k) == best) continue;
        const long q = pair(e, rest[k]) / pb;
        if(q != 0) rest[k] -= int(q) * rest[best];
      }
      if(std::abs(pb) != 1)
      {
        bool changed = false;
        for(std::size_t k = 0; k < rest.size(); ++k)
          if(int(k) != best && pair(e, rest[k]) != 0) changed = true;
        if(!changed) throw Numerical_failure("intersection form is not unimodular");
      }
    }
    int fi = -1;
    for(std::size_t k = 0; k < rest.size(); ++k)
      if(pair(e, rest[k]) != 0) fi = int(k);
    Eigen::VectorXi f = rest[fi];
    rest.erase(rest.begin() + fi);
    if(pair(e, f) < 0) f = -f;
    for(auto& u : rest)
    {
      const long ue = pair(u, e), uf = pair(u, f);
      u = u - int(uf) * e + int(ue) * f;
    }
    es.push_back(e);
    fs.push_back(f);
  }
  const int g = n / 2;
  Eigen::MatrixXi S(n, n);
  for(int j = 0; j < g; ++j) { S.col(j) = es[j]; S.col(g + j) = fs[j]; }
  return S;
}

/// Nelder–Mead on ℝⁿ (deterministic), `f` evaluated at most `budget` times.
template <class F>
double nelder_mead(F&& f, Eigen::VectorXd& x, double step, int budget)
{
  const int n = int(x.size());
  std::vector<Eigen::VectorXd> p(n + 1, x);
  std::vector<double> v(n + 1);
  for(int i = 0; i < n; ++i) p[i + 1][i] += step;
  int evals = 0;
  for(int i = 0; i <= n; ++i) { v[i] = f(p[i]); ++evals; }
  while(evals < budget)
  {
    std::vector<int> o(n + 1);
    std::iota(o.begin(), o.end(), 0);
    std::sort(o.begin(), o.end(), [&](int a, int b) { return v[a] < v[b]; });
    const int best = o[0], worst = o[n], second = o[n - 1];
    if(std::abs(v[worst] - v[best]) <= 1e-10 * (1 + std::abs(v[best]))) break;
    Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
    for(int i = 0; i <= n; ++i) if(i != worst) c += p[i];
    c /= n;
    const Eigen::VectorXd xr = c + (c - p[worst]);
    const double fr = f(xr); ++evals;
    if(fr < v[best])
    {
      const Eigen::VectorXd xe = c + 2 * (c - p[worst]);
      const double fe = f(xe); ++evals;
      if(fe < fr) { p[worst] = xe; v[worst] = fe; } else { p[worst] = xr; v[worst] = fr; }
    }
    else if(fr < v[second]) { p[worst] = xr; v[worst] = fr; }
    else
    {
      const Eigen::VectorXd xc = c + 0.5 * (p[worst] - c);
      const double fc = f(xc); ++evals;
      if(fc < v[worst]) { p[worst] = xc; v[worst] = fc; }
      else
        for(int i = 0; i <= n; ++i)
          if(i != best) { p[i] = p[best] + 0.5 * (p[i] - p[best]); v[i] = f(p[i]); ++evals; }
    }
  }
  int b = int(std::min_element(v.begin(), v.end()) - v.begin());
  x = p[b];
  return v[b];
}

/// Distortion energy on precomputed face data: `E = Σ A_f (log λ_f − μ)² / Σ A_f` over the
/// faces whose image is positively oriented and none of whose edge neighbours is flipped (so the
/// zero clusters and flip pairs are excluded). Scale invariant. During the search it is
/// evaluated on a deterministic stride sample of the faces.
struct Distortion_energy
{
  const Indexed_mesh* m = nullptr;
  std::vector<double> area;
  int n = 0;                                  // number of basis forms
  std::vector<std::complex<double>> z1, z2;   // per face × n: φ_k(h01), φ_k(h02)
  std::vector<int> sample;                    // faces evaluated (all, or a deterministic stride sample)
  mutable std::vector<double> logl;
  mutable std::vector<signed char> state;     // -1 unknown, 0 positive, 1 flipped/degenerate
  mutable int last_excluded = 0;
  bool check_neighbours = true;               // off during the search (cost), on for the reported energy

  void use_sample(std::size_t max_faces)
  {
    sample.clear();
    const std::size_t nf = std::size_t(m->nf);
    const std::size_t stride = max_faces == 0 || nf <= max_faces ? 1 : (nf + max_faces - 1) / max_faces;
    for(std::size_t f = 0; f < nf; f += stride) sample.push_back(int(f));
  }

  double image_area(const Eigen::VectorXd& c, int f) const
  {
    std::complex<double> a(0, 0), b(0, 0);
    const std::complex<double>* p1 = &z1[std::size_t(f) * n];
    const std::complex<double>* p2 = &z2[std::size_t(f) * n];
    for(int k = 0; k < n; ++k) { a += c[k] * p1[k]; b += c[k] * p2[k]; }
    return 0.5 * (std::conj(a) * b).imag();
  }

  double operator()(const Eigen::VectorXd& c) const
  {
    const double cn2 = c.squaredNorm();
    if(!(cn2 > 0)) return std::numeric_limits<double>::max();
    if(check_neighbours) state.assign(m->nf, -1);
    else state.resize(m->nf);
    auto flipped = [&](int f) {
      if(state[f] < 0) state[f] = image_area(c, f) > 0 ? 0 : 1;
      return state[f] == 1;
    };
    double sw = 0, s1 = 0, s2 = 0;
    last_excluded = 0;
    for(int f : sample)
    {
      const double img = image_area(c, f);
      state[f] = img > 0 ? 0 : 1;
      bool ex = !(img > 0);
      for(int k = 0; k < 3 && !ex && check_neighbours; ++k)
      {
        const int o = m->face(m->face_he[f][k] ^ 1);
        if(o >= 0 && flipped(o)) ex = true;
      }
      if(ex) { ++last_excluded; continue; }
      const double l = std::log(img / (cn2 * area[f]));
      sw += area[f]; s1 += area[f] * l; s2 += area[f] * l * l;
    }
    if(!(sw > 0)) return std::numeric_limits<double>::max();
    const double mu = s1 / sw;
    return std::max(0., s2 / sw - mu * mu);
  }
};

} // namespace internal
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_HOLOMORPHIC_FORM_NUMERICS_H
