#pragma once
// The registry's comparison laws of order ≥ 2, each written once over the scalar type
// (math/scalar_ops.hpp) on its gains as plain data, and their loop models for the vector engine
// (the contract of UchosmaLoopModel and NominalLoopModel, controllers/uchosma_loop.hpp). The
// controller classes (linear.hpp, twisting.hpp, ctsmc.hpp, hostc.hpp, nested_hosm.hpp,
// quasi_continuous.hpp: where each law, its source and its conditions are documented) evaluate
// these templates on doubles, the vector engine on SIMD lanes (docs/theory.md §11).
//
// Powers: the scalar laws were written with std::pow, so their PowerForms are of kind general
// (ScalarOps<double>::signed_power is then std::pow, bit for bit as before; on lanes pow_positive,
// within an ulp). Discontinuities are ScalarOps::sign (0 at 0 and for NaN) and selects, so a
// lane takes the branch the scalar code takes on the same value.
#include <limits>

#include "uchosma/controllers/uchosma_law.hpp"
#include "uchosma/controllers/uchosma_loop.hpp"
#include "uchosma/math/scalar_ops.hpp"

namespace uchosma {

/// ⌈x⌋^p through std::pow (PowerKind::general), as the laws below were first written (what the
/// controllers fill the forms below with).
constexpr PowerForm pow_form(double p) { return PowerForm{static_cast<int>(PowerKind::general), 1, p}; }

// --- linear: u = −Σ k_i x_i (linear.hpp) ---
struct LinearLaw {
  int n = 0;
  double k[kMaxLawOrder] = {};
};
template <class T>
T linear_law(const LinearLaw& g, const T* x) {
  T u(0.0);
  for (int i = 0; i < g.n; ++i) u = u - T(g.k[i]) * x[i];
  return u;
}

// --- twisting: u = −K1 sign x1 − K2 sign x2 (twisting.hpp) ---
struct TwistingLaw {
  double K1 = 0.0, K2 = 0.0;
};
template <class T>
T twisting_law(const TwistingLaw& g, const T* x) {
  using Ops = ScalarOps<T>;
  return T(-g.K1) * Ops::sign(x[0]) - T(g.K2) * Ops::sign(x[1]);
}

// --- CTSMC (ctsmc.hpp): φ_L = x1 + α L^{−1/2} ⌈x2⌋^{3/2}, u = −k1 L^{2/3} ⌈φ_L⌋^{1/3} + w,
//     w' = −k2 L sign φ_L ---
struct CtsmcLaw {
  double surface_gain = 0.0;  ///< α / √L
  double control_gain = 0.0;  ///< −k1 ∛(L²)
  double rate_gain = 0.0;     ///< −k2 L
  PowerForm three_halves, third;  ///< pow_form(1.5), pow_form(1/3)
};
template <class T>
T ctsmc_surface(const CtsmcLaw& g, const T* x) {
  return x[0] + T(g.surface_gain) * ScalarOps<T>::signed_power(g.three_halves, x[1]);
}
template <class T>
T ctsmc_control(const CtsmcLaw& g, const T* x, const T& w) {
  return T(g.control_gain) * ScalarOps<T>::signed_power(g.third, ctsmc_surface(g, x)) + w;
}
template <class T>
T ctsmc_integrator_rate(const CtsmcLaw& g, const T* x) {
  return T(g.rate_gain) * ScalarOps<T>::sign(ctsmc_surface(g, x));
}

// --- HOSTC (hostc.hpp): u = −Σ k_i ⌈x_i⌋^{1/(n+2−i)} + w, w' = −k_{n+1} sign x1 ---
struct HostcLaw {
  int n = 0;
  double k[kMaxLawOrder] = {};
  PowerForm p[kMaxLawOrder];  ///< 1/(n+1−i), zero-based i
  double k_integral = 0.0;    ///< k_{n+1}
};
template <class T>
T hostc_control(const HostcLaw& g, const T* x, const T& w) {
  T u = w;
  for (int i = 0; i < g.n; ++i) u = u - T(g.k[i]) * ScalarOps<T>::signed_power(g.p[i], x[i]);
  return u;
}
template <class T>
T hostc_integrator_rate(const HostcLaw& g, const T* x) {
  return T(-g.k_integral) * ScalarOps<T>::sign(x[0]);
}

// --- quasi-continuous (quasi_continuous.hpp): u = −a (x2 + ⌈x1⌋^{1/2}) / (|x2| + |x1|^{1/2}),
//     0 where the denominator is not > 0 ---
struct QuasiContinuousLaw {
  double a = 0.0;
  PowerForm half;  ///< pow_form(0.5)
};
template <class T>
T quasi_continuous_control(const QuasiContinuousLaw& g, const T* x) {
  using Ops = ScalarOps<T>;
  const T den = Ops::abs(x[1]) + Ops::sqrt(Ops::abs(x[0]));
  const T u = T(-g.a) * (x[1] + Ops::signed_power(g.half, x[0])) / den;
  return Ops::select(den > T(0.0), u, T(0.0));
}

// --- Levant's nested r-sliding law (nested_hosm.hpp): u = −α Ψ_{r−1,r}, Ψ_0 = sign σ,
//     Ψ_i = sign(σ^(i) + β_i N_{i,r} Ψ_{i−1}) ---
constexpr int kNestedHosmLawOrder = 4;  ///< kNestedHosmMaxOrder (nested_hosm.hpp)
struct NestedHosmLaw {
  int r = 0;
  double alpha = 0.0;
  double beta[kNestedHosmLawOrder] = {};
  PowerForm first;                              ///< N_{1,r} = |σ|^{(r−1)/r}
  double term_exp[kNestedHosmLawOrder] = {};    ///< p/(r−j), p = lcm(1..r)
  PowerForm term[kNestedHosmLawOrder];          ///< the same exponents as forms
  double outer_exp[kNestedHosmLawOrder] = {};   ///< (r−i)/p, by i
  PowerForm outer[kNestedHosmLawOrder];
};
/// N_{i,r}(x) for 1 ≤ i ≤ r − 1. Overflow-safe: where the sum overflows it is evaluated in
/// logarithms (lane by lane, computed only when some lane needs it).
template <class T>
T nested_hosm_norm(const NestedHosmLaw& g, int i, const T* x) {
  using Ops = ScalarOps<T>;
  if (i == 1) return Ops::pow(g.first, Ops::abs(x[0]));
  T sum(0.0);
  for (int j = 0; j < i; ++j) sum = sum + Ops::pow(g.term[j], Ops::abs(x[j]));
  const T direct = Ops::pow(g.outer[i], sum);
  const auto finite = Ops::isfinite(sum);
  if (Ops::all(finite)) return direct;
  // log-sum-exp: N = exp(outer · (m + log Σ exp(a_j − m))), a_j = (p/(r−j)) log|x_j|.
  T m(-std::numeric_limits<double>::infinity());
  for (int j = 0; j < i; ++j) {
    const T a = T(g.term_exp[j]) * Ops::log(Ops::abs(x[j]));
    m = Ops::select(a > m, a, m);
  }
  T s(0.0);
  for (int j = 0; j < i; ++j) s = s + Ops::exp(T(g.term_exp[j]) * Ops::log(Ops::abs(x[j])) - m);
  return Ops::select(finite, direct, Ops::exp(T(g.outer_exp[i]) * (m + Ops::log(s))));
}
/// Ψ_{i,r}(x) ∈ {−1, 0, 1} for 0 ≤ i ≤ r − 1.
template <class T>
T nested_hosm_psi(const NestedHosmLaw& g, int i, const T* x) {
  using Ops = ScalarOps<T>;
  T psi = Ops::sign(x[0]);
  for (int k = 1; k <= i; ++k) psi = Ops::sign(x[k] + T(g.beta[k - 1]) * nested_hosm_norm(g, k, x) * psi);
  return psi;
}
template <class T>
T nested_hosm_control(const NestedHosmLaw& g, const T* x) {
  return T(-g.alpha) * nested_hosm_psi(g, g.r - 1, x);
}

// --- Loop models (the contract of UchosmaLoopModel, without a super-twisting part) ---

/// A law u = Law::control(g, e) without internal state.
template <class Law>
struct StaticLoopModel : WithoutSuperTwisting {
  using Params = typename Law::Params;
  static constexpr int nz = 0;
  template <class T>
  static void evaluate(const Params& g, const T* e, const T*, T* vchain, T*, T* sigma, T* u0) {
    *vchain = Law::control(g, e);
    no_split(sigma, u0);
  }
  template <class T>
  static T disturbance_estimate(const T*) {
    return T(0.0);
  }
};

/// A law u = Law::control(g, e, w) with its integrator w' = Law::rate(g, e), z = (w), w(0) = 0,
/// advanced by explicit Euler on both engines; −w estimates the disturbance (reported, not
/// measured: there is no σ).
template <class Law>
struct IntegralLoopModel : WithoutSuperTwisting {
  using Params = typename Law::Params;
  static constexpr int nz = 1;
  template <class T>
  static void evaluate(const Params& g, const T* e, const T* z, T* vchain, T* dz, T* sigma, T* u0) {
    *vchain = Law::control(g, e, z[0]);
    dz[0] = Law::rate(g, e);
    no_split(sigma, u0);
  }
  template <class T>
  static T disturbance_estimate(const T* z) {
    return -z[0];
  }
};

struct LinearForm {
  using Params = LinearLaw;
  template <class T> static T control(const LinearLaw& g, const T* e) { return linear_law(g, e); }
};
struct TwistingForm {
  using Params = TwistingLaw;
  template <class T> static T control(const TwistingLaw& g, const T* e) { return twisting_law(g, e); }
};
struct QuasiContinuousForm {
  using Params = QuasiContinuousLaw;
  template <class T> static T control(const QuasiContinuousLaw& g, const T* e) { return quasi_continuous_control(g, e); }
};
struct NestedHosmForm {
  using Params = NestedHosmLaw;
  template <class T> static T control(const NestedHosmLaw& g, const T* e) { return nested_hosm_control(g, e); }
};
struct CtsmcForm {
  using Params = CtsmcLaw;
  template <class T> static T control(const CtsmcLaw& g, const T* e, const T& w) { return ctsmc_control(g, e, w); }
  template <class T> static T rate(const CtsmcLaw& g, const T* e) { return ctsmc_integrator_rate(g, e); }
};
struct HostcForm {
  using Params = HostcLaw;
  template <class T> static T control(const HostcLaw& g, const T* e, const T& w) { return hostc_control(g, e, w); }
  template <class T> static T rate(const HostcLaw& g, const T* e) { return hostc_integrator_rate(g, e); }
};

using LinearLoopModel = StaticLoopModel<LinearForm>;
using TwistingLoopModel = StaticLoopModel<TwistingForm>;
using QuasiContinuousLoopModel = StaticLoopModel<QuasiContinuousForm>;
using NestedHosmLoopModel = StaticLoopModel<NestedHosmForm>;
using CtsmcLoopModel = IntegralLoopModel<CtsmcForm>;
using HostcLoopModel = IntegralLoopModel<HostcForm>;

}  // namespace uchosma
