#pragma once
// The operations a model (a plant or a control law) may use on its scalar type T, so that one
// template serves every engine: T = double here, T = a SIMD batch of doubles in the vector engine
// (lib/src/sim/vector/lane_math.hpp defines ScalarOps for it). A model written over T
//   - calls ScalarOps<T>::sin, cos, tan, sqrt, abs, signed_power, select, ... (never std:: or a
//     branch on a value of type T: a lane must not depend on its neighbours), and
//   - reads its parameters from plain structs of doubles and ints (no member functions: the SIMD
//     translation unit must not emit copies of inline functions other files also use).
// The idea is Drake's System<T> scalar conversion and Ceres' Jet: the model never knows which T.
#include <bit>
#include <cmath>
#include <cstdint>

namespace uchosma {

/// ⌈x⌋^p with the exponent's kind resolved once (SignedPowerForm, uchosma_law.hpp), as plain data.
struct PowerForm {
  int kind = 0;    ///< SignedPowerForm::Kind as an int
  int n = 1;       ///< the integer for Kind::integer
  double p = 1.0;  ///< the exponent (Kind::general, and the x ≥ 1e150 branches)
};

/// The kinds of PowerForm (the order of SignedPowerForm::Kind).
enum class PowerKind : int {
  one, half, third, quarter, three_quarters, two_thirds, four_thirds, five_thirds, three_halves,
  integer, general
};

namespace detail {

/// ∛x for x > 0, within 0.667 ulps: FreeBSD's s_cbrt.c (Bruce D. Evans; "Copyright (C) 1993 by
/// Sun Microsystems, Inc. All rights reserved. Developed at SunPro, a Sun Microsystems, Inc.
/// business. Permission to use, copy, modify, and distribute this software is freely granted,
/// provided that this notice is preserved."), as in musl. glibc's cbrt goes through frexp and
/// ldexp and cost ~3x std::pow in the simulation profile. Zero, subnormal, infinite and NaN
/// arguments go to std::cbrt.
inline double cbrt_positive(double x) {
  std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  const std::uint32_t hx = static_cast<std::uint32_t>(bits >> 32) & 0x7fffffffu;
  if (hx < 0x00100000u || hx >= 0x7ff00000u) return std::cbrt(x);
  constexpr std::uint32_t B1 = 715094163u;  // (1023 − 1023/3 − 0.03306235651)·2^20
  constexpr double P0 = 1.87595182427177009643, P1 = -1.88497979543377169875,
                   P2 = 1.621429720105354466140, P3 = -0.758397934778766047437,
                   P4 = 0.145996192886612446982;
  bits = static_cast<std::uint64_t>(hx / 3 + B1) << 32;  // ∛x to ~5 bits
  double t = std::bit_cast<double>(bits);
  double r = (t * t) * (t / x);  // polynomial step: ∛x to ~23 bits
  t = t * ((P0 + r * (P1 + r * P2)) + ((r * r) * r) * (P3 + r * P4));
  bits = (std::bit_cast<std::uint64_t>(t) + 0x80000000u) & 0xffffffffc0000000ull;  // round to 22 bits
  t = std::bit_cast<double>(bits);
  const double s = t * t;  // one Newton step to 53 bits (exact s and t·t: t has 22 bits)
  r = x / s;
  const double w = t + t;
  r = (r - t) / (w + r);
  return t + t * r;
}


/// |x|^p for x > 0 with the kind resolved:
///   1 → x,  1/2 → √x,  1/3 → ∛x,  1/4 → √√x,  3/4 → √x·√√x,  2/3 → ∛(x²),  4/3 → x∛x,
///   5/3 → x∛(x²),  3/2 → x√x,  integers 2..8 → repeated products,  anything else → std::pow.
/// ∛(x²) rather than (∛x)²: one cbrt rounding instead of a doubled one (x² < 1e300 only; 0 where
/// x² underflows, as std::pow gives to within its own rounding).
inline double positive_power(const PowerForm& f, double x) {
  switch (static_cast<PowerKind>(f.kind)) {
    case PowerKind::one: return x;
    case PowerKind::half: return std::sqrt(x);
    case PowerKind::third: return cbrt_positive(x);
    case PowerKind::quarter: return std::sqrt(std::sqrt(x));
    case PowerKind::three_quarters: {
      const double r = std::sqrt(x);
      return r * std::sqrt(r);
    }
    case PowerKind::two_thirds: return x < 1e150 ? cbrt_positive(x * x) : std::pow(x, f.p);
    case PowerKind::four_thirds: return x * cbrt_positive(x);
    case PowerKind::five_thirds: return x < 1e150 ? x * cbrt_positive(x * x) : std::pow(x, f.p);
    case PowerKind::three_halves: return x * std::sqrt(x);
    case PowerKind::integer: {
      double r = x;
      for (int i = 1; i < f.n; ++i) r *= x;
      return r;
    }
    case PowerKind::general: break;
  }
  return std::pow(x, f.p);
}

}  // namespace detail

template <class T>
struct ScalarOps;

template <>
struct ScalarOps<double> {
  using Mask = bool;
  static double select(bool m, double a, double b) { return m ? a : b; }
  static bool any(bool m) { return m; }
  static bool all(bool m) { return m; }
  static bool isfinite(double x) { return std::isfinite(x); }
  static bool isnan(double x) { return std::isnan(x); }
  static double abs(double x) { return std::abs(x); }
  static double sqrt(double x) { return std::sqrt(x); }
  static double sin(double x) { return std::sin(x); }
  static double cos(double x) { return std::cos(x); }
  static double tan(double x) { return std::tan(x); }
  static void sin_cos(double x, double* s, double* c) {
    *s = std::sin(x);
    *c = std::cos(x);
  }
  /// tan x where its sine and cosine are at hand: libm's tan on doubles (the more exact), their
  /// ratio on lanes (one range reduction for the three).
  static double tan(double x, double /*s*/, double /*c*/) { return std::tan(x); }
  /// std::max(a, b): a unless a < b (NaN in b gives a).
  static double max(double a, double b) { return a < b ? b : a; }
  /// sign(x) ∈ {−1, 0, 1}; 0 for NaN.
  static double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }
  /// ⌈x⌋^p = |x|^p sign(x); 0 at 0 and for NaN.
  static double signed_power(const PowerForm& f, double x) {
    if (x > 0.0) return detail::positive_power(f, x);
    if (x < 0.0) return -detail::positive_power(f, -x);
    return 0.0;
  }
  /// x^p for x ≥ 0 and p > 0, as std::pow: 0 at 0, NaN for NaN.
  static double pow(const PowerForm& f, double x) {
    return x > 0.0 ? detail::positive_power(f, x) : (x == 0.0 ? 0.0 : x);
  }
  static double log(double x) { return std::log(x); }
  static double exp(double x) { return std::exp(x); }
};

}  // namespace uchosma
