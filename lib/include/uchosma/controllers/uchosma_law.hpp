#pragma once
// UCHOSMA's nominal finite-time law u0 (paper eq. 9, docs/theory.md §3 and §9.2):
//   u0 = −Σ_{i=1..n} k_i ⌈s_i⌋^{p_i},   s_i = x_i + η_i ⌈x_i⌋^{q_i},   η_i = χ_i / k_i,
// with the exponents (p_i, q_i) of the chosen variant:
//   theorem      p_i = α_i,                       q_i = 1/α_i          (eq. 9, the default)
//   printed_4_1  p_i = α_i,                       q_i = α_i            (Sec. 4.1 as printed)
//   printed_4_2  p_1 = α_1, p_i = 1/α_i (i ≥ 2),  q_i = 1/α_i          (Sec. 4.2: (1/2, 5/3, 4/3))
//   printed_4_4  p_i = α_i,                       q_i = α_i            (Sec. 4.4.1 as printed; the
//                same law as printed_4_1, kept as its own name so problem files say what they copy)
//   fixed_time   p_i = α_i,                       q_i = 1/α_i          (docs/theory.md §13), plus
//                the high-degree part −Σ k∞_i ⌈x_i⌋^{β_i}, β_i from the recursion of eq. (13)
//                started at β_n = β ∈ (1, 1 + 1/(n − 1)) (controllers/fixed_time_law.hpp):
//                  u0_ft = −Σ k_i ⌈s_i⌋^{α_i} − Σ k∞_i ⌈x_i⌋^{β_i}
// η = 0 gives Bhat–Bernstein's law (paper eq. 23): u = −Σ k_i ⌈x_i⌋^{α_i}.
// The law is written once, nominal_law<T> over the scalar type (math/scalar_ops.hpp): the scalar
// engines, the vector engine, the controllers and the theory's fixed_time_law.hpp all evaluate
// this template (its terms, nominal_inner/nominal_outer and nominal_high_term, are the only place
// the formula is written).
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "uchosma/math/scalar_ops.hpp"

namespace uchosma {

enum class UchosmaVariant { theorem, printed_4_1, printed_4_2, printed_4_4, fixed_time };
std::string_view to_string(UchosmaVariant v);
bool parse_uchosma_variant(std::string_view text, UchosmaVariant* out);

/// ⌈x⌋^p for one fixed exponent, with the exponent's kind resolved once at construction, so the
/// hot path (the simulation's nominal law, evaluated at every step) avoids std::pow where a
/// cheaper exact form exists (detail::positive_power in math/scalar_ops.hpp lists them).
/// An exponent is of a kind when it equals the double nearest to the rational within 2 ulps
/// (1/α for α = 1/3 may come out as 3 ± 1 ulp). The value is within a few ulps of |x| raised to
/// the rational, as is std::pow(|x|, p): detail::cbrt_positive is within 0.667 ulps, and the
/// double p = 1/3 itself differs from 1/3 by 1.9e-17, i.e. |ln x|·1.9e-17 relative
/// (tests/sim/fast_kernels_test.cpp checks every kind on |x| in [1e-12, 1e12] against both).
class SignedPowerForm {
 public:
  using Kind = PowerKind;
  SignedPowerForm() = default;
  explicit SignedPowerForm(double p);

  double exponent() const { return form_.p; }
  Kind kind() const { return static_cast<Kind>(form_.kind); }
  /// The form as plain data (what the law templates read).
  const PowerForm& plain() const { return form_; }
  /// |x|^p for x > 0 (the unsigned kernel).
  double positive(double x) const { return detail::positive_power(form_, x); }
  /// ⌈x⌋^p = |x|^p sign(x), 0 at 0 (as signed_power for p > 0).
  double operator()(double x) const { return ScalarOps<double>::signed_power(form_, x); }

 private:
  PowerForm form_;
};

/// Largest order the law's plain-data form holds (chains of order up to 8).
constexpr int kMaxLawOrder = 8;

/// The nominal law as plain data: what nominal_law<T> reads (NominalGains::law fills it).
struct NominalLaw {
  int n = 0;
  double k[kMaxLawOrder] = {}, eta[kMaxLawOrder] = {};
  PowerForm p[kMaxLawOrder], q[kMaxLawOrder];
  /// Terms of the high-degree part (docs/theory.md §13): n for variant fixed_time, 0 otherwise
  /// (then k_inf and beta are unused and the law is u0 of eq. 9 bit for bit).
  int n_high = 0;
  double k_inf[kMaxLawOrder] = {};
  PowerForm beta[kMaxLawOrder];
};

/// The inner part of term i of the low-degree part: s_i = x_i + η_i ⌈x_i⌋^{q_i}.
template <class T>
T nominal_inner(const NominalLaw& g, int i, const T& xi) {
  return xi + T(g.eta[i]) * ScalarOps<T>::signed_power(g.q[i], xi);
}

/// Term i of the low-degree part from its inner part: k_i ⌈s_i⌋^{p_i}.
template <class T>
T nominal_outer(const NominalLaw& g, int i, const T& si) {
  return T(g.k[i]) * ScalarOps<T>::signed_power(g.p[i], si);
}

/// The low-degree part alone: −Σ k_i ⌈s_i⌋^{p_i}, the inner parts s_i of every term first, then
/// the outer powers. Each term is a chain of two dependent powers, the terms are independent:
/// issued term after term, a term's second power waits for its first before the next term's first
/// is reached, while side by side the core overlaps the terms' powers (the vector engine's
/// single-vector step, which the tuner's evaluations run, is bound by this chain). The same
/// operations in the same order of summation, so the same value.
template <class T>
T nominal_low_part(const NominalLaw& g, const T* x) {
  T s[kMaxLawOrder];
  for (int i = 0; i < g.n; ++i) s[i] = nominal_inner(g, i, x[i]);
  T u(0.0);
  for (int i = 0; i < g.n; ++i) u = u - nominal_outer(g, i, s[i]);
  return u;
}

/// Term i of the high-degree part: k∞_i ⌈x_i⌋^{β_i} (docs/theory.md §13).
template <class T>
T nominal_high_term(const NominalLaw& g, int i, const T& xi) {
  return T(g.k_inf[i]) * ScalarOps<T>::signed_power(g.beta[i], xi);
}

/// u0 = −Σ k_i ⌈s_i⌋^{p_i} − Σ_{i ≤ n_high} k∞_i ⌈x_i⌋^{β_i} on the chain coordinates x[0..n−1]
/// (the second sum is empty except for variant fixed_time).
template <class T>
T nominal_law(const NominalLaw& g, const T* x) {
  T u = nominal_low_part(g, x);
  for (int i = 0; i < g.n_high; ++i) u = u - nominal_high_term(g, i, x[i]);
  return u;
}

/// The high-degree part alone: −Σ_{i ≤ n_high} k∞_i ⌈x_i⌋^{β_i} (0 unless fixed_time).
template <class T>
T nominal_high_part(const NominalLaw& g, const T* x) {
  T u(0.0);
  for (int i = 0; i < g.n_high; ++i) u = u - nominal_high_term(g, i, x[i]);
  return u;
}

/// Gains of the nominal law. All vectors have length n.
struct NominalGains {
  UchosmaVariant variant = UchosmaVariant::theorem;
  std::vector<double> k;       ///< k_i > 0
  std::vector<double> eta;     ///< η_i = χ_i / k_i ≥ 0 (0 gives Bhat–Bernstein)
  std::vector<double> alpha;   ///< α_1..α_n, from alpha_recursion unless given explicitly
  /// Exponents p_i (outer) and q_i (inner) of the variant, filled by `finalize()`.
  std::vector<double> p, q;
  /// The high-degree part of variant fixed_time (docs/theory.md §13); empty for every other
  /// variant.
  std::vector<double> k_inf;  ///< k∞_i ≥ 0
  std::vector<double> beta;   ///< β_1..β_n > 1, from beta_recursion unless given explicitly

  int n() const { return static_cast<int>(k.size()); }
  bool fixed_time() const { return variant == UchosmaVariant::fixed_time; }
  /// Fills p and q from alpha and variant. Call after setting the fields.
  void finalize();
  /// Lengths agree (n ≤ kMaxLawOrder), k > 0, η ≥ 0, α ∈ (0,1), all finite; for fixed_time
  /// also k∞ ≥ 0 and β_i > 1 (n of each), for the other variants no k∞ or β; `why` names the
  /// field and index.
  bool IsValid(std::string* why) const;
  /// The law as plain data, with the exponents' kinds resolved (valid gains only).
  NominalLaw law() const;
};

/// u0 of valid gains (nominal_law on doubles).
inline double nominal_control(const NominalGains& g, const double* x) {
  const NominalLaw law = g.law();
  return nominal_law(law, x);
}

}  // namespace uchosma
