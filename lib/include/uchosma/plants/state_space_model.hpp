#pragma once
// The `state_space` plant's equations (state_space.hpp, docs/new-plant.md §7) written once over
// the scalar type (math/scalar_ops.hpp) for every engine. The normal form's functions at (t, x)
// — f_1..f_N, g_1..g_N, d, φ_1..φ_r, b, ∂φ_k/∂t, ∂φ_k/∂x_j — come from muparser on the scalar
// engine and from one compiled function (expr/codegen.hpp, the same pipeline as a chain plant's
// f, g, d) on the vector engine; the time-only terms tt are the reference r, r', ..., r^(r) at t
// (zeros without a reference).
//   e_k  = φ_k − r^(k−1)                          k = 1..r   (ChainEquations::chain on φ)
//   u    = (v + r^(r)) / b                         (ChainEquations::actuator: NaN where b = 0)
//   x'_i = f_i + g_i (u + d)                       i = 1..N
//   e'_k = ∂φ_k/∂t + Σ_j ∂φ_k/∂x_j x'_j − r^(k)
#include "uchosma/plants/chain_model.hpp"

namespace uchosma {

/// The order of the compiled function's outputs for N states and relative degree r.
struct StateSpaceLayout {
  int n = 0, r = 0;
  int f(int i) const { return i; }
  int g(int i) const { return n + i; }
  int d() const { return 2 * n; }
  int phi(int k) const { return 2 * n + 1 + k; }  ///< φ_{k+1}, k = 0..r−1
  int b() const { return 2 * n + 1 + r; }
  int dphi_dt(int k) const { return 2 * n + 2 + r + k; }
  int dphi_dx(int k, int j) const { return 2 * n + 2 + 2 * r + k * n + j; }
  int count() const { return 2 * n + 2 + 2 * r + r * n; }
};

struct StateSpaceEquations {
  template <class T>
  static void rhs(int n, const T* f, const T* g, const T& d, const T& u, T* dx) {
    const T w = u + d;
    for (int i = 0; i < n; ++i) dx[i] = f[i] + g[i] * w;
  }
  /// e'_k from φ_k's gradient (dt, dx_row over n states) along the flow dx, less r^(k) = rk.
  template <class T>
  static T chain_rate(int n, const T& dt, const T* grad, const T* dx, double rk) {
    T s = dt;
    for (int j = 0; j < n; ++j) s += grad[j] * dx[j];
    return s - T(rk);
  }
};

/// The most states a state_space plant has on the vector engine: the lane model's state is
/// padded to it (rows past N stay 0), so one model per relative degree serves every N.
constexpr int kMaxLaneStateSpaceStates = 4;

/// The lane model's parameters: the compiled normal form and the plant's number of states N.
struct StateSpaceLaneParams {
  ChainFunctions fn;
  int n = 0;
};

/// The lane model of a state_space plant of relative degree R (the vector engine instantiates it
/// for R = kMinLaneChainOrder..kMaxLaneChainOrder) and N ≤ kMaxLaneStateSpaceStates states.
template <int R>
struct StateSpaceModel {
  static constexpr int nx = kMaxLaneStateSpaceStates, ne = R, nu = 1, nd = 1, n_time = R + 1, nloops = 1;
  static constexpr int loop_order[nloops] = {R};
  static constexpr int loop_offset[nloops] = {0};
  static constexpr int max_outputs = 2 * nx + 2 + 2 * R + R * nx;

  using Params = StateSpaceLaneParams;
  template <class T>
  struct Local {
    T f[nx], g[nx], d, phi[R], b, dphi_dt[R], dphi_dx[R][nx];
  };

  template <class T>
  static Local<T> local(const Params& p, double t, const T* x) {
    const StateSpaceLayout L{p.n, R};
    Local<T> l;
    auto fill = [&](auto value) {
      for (int i = 0; i < nx; ++i) {
        l.f[i] = i < p.n ? value(L.f(i)) : T(0.0);
        l.g[i] = i < p.n ? value(L.g(i)) : T(0.0);
      }
      l.d = value(L.d());
      l.b = value(L.b());
      for (int k = 0; k < R; ++k) {
        l.phi[k] = value(L.phi(k));
        l.dphi_dt[k] = value(L.dphi_dt(k));
        for (int j = 0; j < nx; ++j) l.dphi_dx[k][j] = j < p.n ? value(L.dphi_dx(k, j)) : T(0.0);
      }
    };
    if constexpr (sizeof(T) == sizeof(double)) {
      double out[max_outputs];
      p.fn.scalar(t, x, out);
      fill([&](int k) { return T(out[k]); });
    } else {
      constexpr int W = static_cast<int>(sizeof(T) / sizeof(double));
      alignas(64) double xs[nx * W], out[max_outputs * W];
      for (int i = 0; i < nx; ++i) x[i].store_unaligned(xs + i * W);
      p.fn.lanes(t, xs, out);
      fill([&](int k) { return T::load_unaligned(out + k * W); });
    }
    return l;
  }
  template <class T>
  static void chain(const Params&, const double* tt, const Local<T>& l, const T*, T* e) {
    ChainEquations::chain(R, tt, l.phi, e);
  }
  template <class T>
  static void actuator(const Params&, const double* tt, const Local<T>& l, const T*, const T* v, T* u) {
    u[0] = ChainEquations::actuator(l.b, v[0], tt[R]);
  }
  template <class T>
  static void rhs(const Params& p, const double*, const Local<T>& l, const T*, const T* u,
                  const T* /*d: in l*/, T* dx) {
    for (int i = 0; i < nx; ++i) dx[i] = T(0.0);  // the padding rows stay at 0
    StateSpaceEquations::rhs(p.n, l.f, l.g, l.d, u[0], dx);
  }
  template <class T>
  static void chain_rate(const Params& p, const double* tt, const Local<T>& l, const T*, const T* dx,
                         T* de) {
    for (int k = 0; k < R; ++k)
      de[k] = StateSpaceEquations::chain_rate(p.n, l.dphi_dt[k], l.dphi_dx[k], dx, tt[k + 1]);
  }
};

}  // namespace uchosma
