#pragma once
// The plant's propagation between grid points of `sampled` (docs/theory.md §11), written once over
// the scalar type for both engines: run_sampled (sampled.cpp) on doubles, the vector engine's
// kernels (vector/lane_kernels.cpp) on lanes. The input is held, so the caller's right-hand side
// closes over it. Plain templates only: each engine instantiates its own copy.

namespace uchosma::sim_detail {

/// One classical RK4 substep [t, t + h] of n states from x with k1 = x'(t, x) given: rhs(stage,
/// t_s, y, k) writes x'(t_s, y) for stage 1 (t + h/2, twice) and 2 (t + h). Writes x(t + h) to x.
template <class T, class Rhs>
void rk4_substep(int n, double t, double h, T* x, const T* k1, T* k2, T* k3, T* k4, T* y, Rhs&& rhs) {
  for (int i = 0; i < n; ++i) y[i] = x[i] + T(0.5 * h) * k1[i];
  rhs(1, t + 0.5 * h, y, k2);
  for (int i = 0; i < n; ++i) y[i] = x[i] + T(0.5 * h) * k2[i];
  rhs(1, t + 0.5 * h, y, k3);
  for (int i = 0; i < n; ++i) y[i] = x[i] + T(h) * k3[i];
  rhs(2, t + h, y, k4);
  for (int i = 0; i < n; ++i) x[i] = x[i] + T(h / 6.0) * (k1[i] + T(2.0) * k2[i] + T(2.0) * k3[i] + k4[i]);
}

/// 5-point Gauss–Legendre nodes and weights on [−1, 1].
inline constexpr double kGaussLegendreNode[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                                 0.5384693101056831, 0.9061798459386640};
inline constexpr double kGaussLegendreWeight[5] = {0.2369268850561891, 0.4786286704993665,
                                                   0.5688888888888889, 0.4786286704993665,
                                                   0.2369268850561891};

/// The nodes t0 + s_q of exact_chain_advance over [t0, t0 + tau] (sampled.cpp; not inline: the
/// SIMD translation unit must not get a copy of a function on doubles, lane_kernels.hpp).
void exact_chain_nodes(double tau, double* s);

/// A chain of order n whose x_n' = a(t) depends on (t, u) only, over [t0, t0 + tau] in closed
/// form: x_i(t0+τ) = Σ_{m=0}^{n−i} x_{i+m} τ^m/m! + ∫_0^τ (τ−s)^{n−i}/(n−i)! a(t0+s) ds, the
/// integral by 5-point Gauss–Legendre (exact for polynomial a up to degree 9). a[q] = x_n' at
/// node q (exact_chain_nodes); tmp: n scratch values.
template <class T>
void exact_chain_advance(int n, double tau, const double* s, const T* a, T* x, T* tmp) {
  for (int i = 0; i < n; ++i) {
    const int order = n - 1 - i;  // ∫ (τ−s)^order / order! a(s) ds
    T taylor(0.0);
    double pw = 1.0;
    for (int m = 0; m <= order; ++m) {
      taylor = taylor + x[i + m] * T(pw);
      pw *= tau / (m + 1);
    }
    T integral(0.0);
    for (int q = 0; q < 5; ++q) {
      double kern = 1.0;
      for (int m = 1; m <= order; ++m) kern *= (tau - s[q]) / m;
      integral = integral + T(kGaussLegendreWeight[q] * kern) * a[q];
    }
    tmp[i] = taylor + T(0.5 * tau) * integral;
  }
  for (int i = 0; i < n; ++i) x[i] = tmp[i];
}

}  // namespace uchosma::sim_detail
