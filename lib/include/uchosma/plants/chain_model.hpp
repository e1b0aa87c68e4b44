#pragma once
// The chain plant's equations (chain.hpp, paper eq. 8) written once over the scalar type
// (math/scalar_ops.hpp) for every engine. f, g, d at (t, x) come in Local (the scalar engine
// evaluates them through muparser, the vector engine through the compiled expressions,
// expr/codegen.hpp); the time-only terms tt are the reference r, r', ..., r^(n) at t (zeros
// without a reference).
//   e_i = x_i − r^(i−1)                                  i = 1..n
//   u   = (v + r^(n)) / g        (NaN where g = 0 or g is not finite: the run stops as singular_input)
//   x'  = (x2, ..., xn, f + g (u + d))
//   e'_i = x'_i − r^(i)
#include <limits>

#include "uchosma/math/scalar_ops.hpp"

namespace uchosma {

/// Entry points of a chain plant's compiled f, g, d (expr/codegen.hpp): plain function pointers.
///   scalar(t, x, out): out = (f, g, d) at (t, x), x has n entries;
///   lanes(t, x, out):  the same for `width` lanes at once, x in n rows of `width` doubles, out
///                      in 3 rows (f, g, d) of `width`.
struct ChainFunctions {
  void (*scalar)(double t, const double* x, double* out) = nullptr;
  void (*lanes)(double t, const double* x, double* out) = nullptr;
  int width = 0;
};

/// The lane model's parameters (the same for every order).
struct ChainLaneParams {
  ChainFunctions fn;
};

/// The orders the vector engine has chain kernels for.
constexpr int kMinLaneChainOrder = 1, kMaxLaneChainOrder = 6;

/// The equations for any order n (the scalar ChainPlant: n up to 64).
struct ChainEquations {
  template <class T>
  struct Local {
    T f, g, d;
  };
  template <class T>
  static void chain(int n, const double* tt, const T* x, T* e) {
    for (int i = 0; i < n; ++i) e[i] = x[i] - T(tt[i]);
  }
  template <class T>
  static T actuator(const T& g, const T& v, double rn) {
    using O = ScalarOps<T>;
    const auto bad = !O::isfinite(g) || g == T(0.0);
    return O::select(bad, T(std::numeric_limits<double>::quiet_NaN()), (v + T(rn)) / g);
  }
  template <class T>
  static void rhs(int n, const Local<T>& l, const T* x, const T* u, T* dx) {
    for (int i = 0; i + 1 < n; ++i) dx[i] = x[i + 1];
    dx[n - 1] = l.f + l.g * (u[0] + l.d);
  }
  template <class T>
  static void chain_rate(int n, const double* tt, const T* dx, T* de) {
    for (int i = 0; i < n; ++i) de[i] = dx[i] - T(tt[i + 1]);
  }
};

/// The lane model of a chain of order N (the vector engine instantiates it for N = 1..6).
/// Storing x to memory for the compiled lanes function is the one cost the other plants do not
/// have (an indirect call per W lanes).
template <int N>
struct ChainModel {
  static constexpr int nx = N, ne = N, nu = 1, nd = 1, n_time = N + 1, nloops = 1;
  static constexpr int loop_order[nloops] = {N};
  static constexpr int loop_offset[nloops] = {0};

  using Params = ChainLaneParams;
  template <class T>
  using Local = ChainEquations::Local<T>;

  template <class T>
  static Local<T> local(const Params& p, double t, const T* x) {
    if constexpr (sizeof(T) == sizeof(double)) {
      double out[3];
      p.fn.scalar(t, x, out);
      return {out[0], out[1], out[2]};
    } else {
      constexpr int W = static_cast<int>(sizeof(T) / sizeof(double));
      alignas(64) double xs[N * W], out[3 * W];
      for (int i = 0; i < N; ++i) x[i].store_unaligned(xs + i * W);
      p.fn.lanes(t, xs, out);
      return {T::load_unaligned(out), T::load_unaligned(out + W), T::load_unaligned(out + 2 * W)};
    }
  }
  template <class T>
  static void chain(const Params&, const double* tt, const Local<T>&, const T* x, T* e) {
    ChainEquations::chain(N, tt, x, e);
  }
  template <class T>
  static void actuator(const Params&, const double* tt, const Local<T>& l, const T*, const T* v, T* u) {
    u[0] = ChainEquations::actuator(l.g, v[0], tt[N]);
  }
  template <class T>
  static void rhs(const Params&, const double*, const Local<T>& l, const T* x, const T* u,
                  const T* /*d: in l*/, T* dx) {
    ChainEquations::rhs(N, l, x, u, dx);
  }
  template <class T>
  static void chain_rate(const Params&, const double* tt, const Local<T>&, const T*, const T* dx,
                         T* de) {
    ChainEquations::chain_rate(N, tt, dx, de);
  }
};

}  // namespace uchosma
