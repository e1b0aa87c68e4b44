#pragma once
// UCHOSMA's nominal finite-time law u0 (paper eq. 9, docs/theory.md §3 and §9.2):
//   u0 = −Σ_{i=1..n} k_i ⌈s_i⌋^{p_i},   s_i = x_i + η_i ⌈x_i⌋^{q_i},   η_i = χ_i / k_i,
// with the exponents (p_i, q_i) of the chosen variant:
//   theorem      p_i = α_i,                       q_i = 1/α_i          (eq. 9, the default)
//   printed_4_1  p_i = α_i,                       q_i = α_i            (Sec. 4.1 as printed)
//   printed_4_2  p_1 = α_1, p_i = 1/α_i (i ≥ 2),  q_i = 1/α_i          (Sec. 4.2: (1/2, 5/3, 4/3))
//   printed_4_4  p_i = α_i,                       q_i = α_i            (Sec. 4.4.1 as printed; the
//                same law as printed_4_1, kept as its own name so problem files say what they copy)
// η = 0 gives Bhat–Bernstein's law (paper eq. 23): u = −Σ k_i ⌈x_i⌋^{α_i}.
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "uchosma/math/signed_power.hpp"

namespace uchosma {

enum class UchosmaVariant { theorem, printed_4_1, printed_4_2, printed_4_4 };
std::string_view to_string(UchosmaVariant v);
bool parse_uchosma_variant(std::string_view text, UchosmaVariant* out);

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

}  // namespace detail

/// ⌈x⌋^p for one fixed exponent, with the exponent's kind resolved once at construction, so the
/// hot path (the simulation's nominal law, evaluated at every step) avoids std::pow where a
/// cheaper exact form exists:
///   1 → x,  1/2 → √x,  1/3 → ∛x,  1/4 → √√x,  3/4 → √x·√√x,  2/3 → ∛(x²),  4/3 → x∛x,
///   5/3 → x∛(x²),  3/2 → x√x,  integers 2..8 → repeated products,  anything else → std::pow.
/// An exponent is of a kind when it equals the double nearest to the rational within 2 ulps
/// (1/α for α = 1/3 may come out as 3 ± 1 ulp). The value is within a few ulps of |x| raised to
/// the rational, as is std::pow(|x|, p): detail::cbrt_positive is within 0.667 ulps, and the double p = 1/3
/// itself differs from 1/3 by 1.9e-17, i.e. |ln x|·1.9e-17 relative (tests/sim/
/// fast_kernels_test.cpp checks every kind on |x| in [1e-12, 1e12] against both).
class SignedPowerForm {
 public:
  enum class Kind {
    one, half, third, quarter, three_quarters, two_thirds, four_thirds, five_thirds,
    three_halves, integer, general
  };
  SignedPowerForm() = default;
  explicit SignedPowerForm(double p);

  double exponent() const { return p_; }
  Kind kind() const { return kind_; }
  /// |x|^p for x > 0 (the unsigned kernel).
  double positive(double x) const {
    switch (kind_) {
      case Kind::one: return x;
      case Kind::half: return std::sqrt(x);
      case Kind::third: return detail::cbrt_positive(x);
      case Kind::quarter: return std::sqrt(std::sqrt(x));
      case Kind::three_quarters: {
        const double r = std::sqrt(x);
        return r * std::sqrt(r);
      }
      // ∛(x²) rather than (∛x)²: one cbrt rounding instead of a doubled one (x² < 1e300).
      case Kind::two_thirds: return x < 1e150 ? detail::cbrt_positive(x * x) : std::pow(x, p_);
      case Kind::four_thirds: return x * detail::cbrt_positive(x);
      case Kind::five_thirds: return x < 1e150 ? x * detail::cbrt_positive(x * x) : std::pow(x, p_);
      case Kind::three_halves: return x * std::sqrt(x);
      case Kind::integer: {
        double r = x;
        for (int i = 1; i < n_; ++i) r *= x;
        return r;
      }
      case Kind::general: break;
    }
    return std::pow(x, p_);
  }
  /// ⌈x⌋^p = |x|^p sign(x), 0 at 0 (as signed_power for p > 0).
  double operator()(double x) const {
    if (x > 0.0) return positive(x);
    if (x < 0.0) return -positive(-x);
    return 0.0;
  }

 private:
  double p_ = 1.0;
  Kind kind_ = Kind::one;
  int n_ = 1;
};

/// Gains of the nominal law. All vectors have length n.
struct NominalGains {
  UchosmaVariant variant = UchosmaVariant::theorem;
  std::vector<double> k;       ///< k_i > 0
  std::vector<double> eta;     ///< η_i = χ_i / k_i ≥ 0 (0 gives Bhat–Bernstein)
  std::vector<double> alpha;   ///< α_1..α_n, from alpha_recursion unless given explicitly
  /// Exponents p_i (outer) and q_i (inner) of the variant, filled by `finalize()`.
  std::vector<double> p, q;
  /// p and q with their kinds resolved (SignedPowerForm), filled by `finalize()`; used by
  /// nominal_control_compiled wherever they still match p and q.
  std::vector<SignedPowerForm> p_form, q_form;

  int n() const { return static_cast<int>(k.size()); }
  /// Fills p and q (and p_form, q_form) from alpha and variant. Call after setting the fields.
  void finalize();
  /// Lengths agree, k > 0, η ≥ 0, α ∈ (0,1), all finite; `why` names the field and index.
  bool IsValid(std::string* why) const;
};

/// s_i = x_i + η_i ⌈x_i⌋^{q_i}.
template <class T>
T nominal_surface(const NominalGains& g, int i, const T& x) {
  return x + g.eta[i] * signed_power(x, g.q[i]);
}

/// u0 = −Σ k_i ⌈s_i⌋^{p_i} on the chain coordinates x[0..n−1].
template <class T>
T nominal_control(const NominalGains& g, const T* x) {
  T u = T(0);
  for (int i = 0; i < g.n(); ++i) u -= g.k[i] * signed_power(nominal_surface(g, i, x[i]), g.p[i]);
  return u;
}

/// u0 = −Σ k_i ⌈s_i⌋^{p_i} on doubles with the exponent kinds of p_form / q_form (the value of
/// nominal_control<double> to a few ulps, without std::pow for the paper's exponents). A form
/// that no longer matches its exponent (p or q changed after finalize()) falls back to
/// signed_power, so stale forms cost speed, never correctness.
inline double nominal_control_compiled(const NominalGains& g, const double* x) {
  const int n = g.n();
  const bool forms = g.p_form.size() == g.p.size() && g.q_form.size() == g.q.size();
  double u = 0.0;
  for (int i = 0; i < n; ++i) {
    const double xi = x[i];
    const double inner = forms && g.q_form[i].exponent() == g.q[i] ? g.q_form[i](xi)
                                                                    : signed_power(xi, g.q[i]);
    const double s = xi + g.eta[i] * inner;
    const double outer = forms && g.p_form[i].exponent() == g.p[i] ? g.p_form[i](s)
                                                                    : signed_power(s, g.p[i]);
    u -= g.k[i] * outer;
  }
  return u;
}

}  // namespace uchosma
