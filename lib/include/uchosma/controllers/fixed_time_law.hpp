#pragma once
// A fixed-time nominal law: UCHOSMA's u0 (variant `theorem`, docs/theory.md §3) plus a
// positive-degree part that dominates it far from the origin (docs/theory.md §13):
//
//   u0_ft = −Σ_{i=1..n} k_i ⌈s_i⌋^{α_i}  −  Σ_{i=1..n} k∞_i ⌈x_i⌋^{β_i},
//   s_i = x_i + η_i ⌈x_i⌋^{1/α_i},
//   α_i = α / (1 + (n − i)(1 − α)),  α ∈ (0, 1)         (eq. 13, theory/alpha.hpp)
//   β_i = β / (1 + (n − i)(1 − β)),  β ∈ (1, 1 + 1/(n − 1))  (the same recursion with β_n = β;
//                                    no upper limit for n = 1; theory/fixed_time.hpp)
//
// With η = 0 the first sum is Bhat and Bernstein's homogeneous finite-time law; the second sum
// is the same law with exponents above 1. The sum is homogeneous in the bi-limit in the sense of
// Andrieu, Praly and Astolfi (2008), "Homogeneous approximation, recursive observer design, and
// output feedback", SIAM J. Control Optim. 47(4), Definitions 2.1, 2.3 and 2.5:
//   near 0   weights r0_i = α/α_i, degree α − 1 < 0, approximation −Σ k_i ⌈x_i⌋^{α_i};
//   near ∞   weights r∞_i = β/β_i, degree β − 1 > 0, approximation −Σ k∞_i ⌈x_i⌋^{β_i}
// (η drops out of both approximations). Their Theorem 2.20 (a Lyapunov function for a
// bi-limit homogeneous field whose origin is globally asymptotically stable together with the
// origins of both approximations) gives, with these degrees and the argument of
// docs/theory.md §13, a settling time bounded uniformly in the initial condition, but no
// formula for the bound. What is proven for which order n (all of it for n ≤ 2), and what the
// checker verifies, is in docs/theory.md §13 and lib/include/uchosma/theory/fixed_time.hpp.
//
// Basin, Shtessel and Aldukali (2016, "Continuous finite- and fixed-time regulators") are the
// usual reference for the η = 0 form; their statement could not be consulted (docs/theory.md
// §13), so nothing here relies on it.
//
// The formula exists once: nominal_law<T> of uchosma_law.hpp (its terms nominal_inner,
// nominal_outer and nominal_high_term), on the plain data NominalLaw with the high-degree part filled (variant
// fixed_time). The functions below are the theory's view of it on FixedTimeGains (vectors, one
// entry per chain coordinate): each converts the gains to that plain data and calls the same
// template the simulation engines run, for any scalar type with ScalarOps<T>
// (math/scalar_ops.hpp: doubles, SIMD lanes, dual numbers in tests/theory/fixed_time_test.cpp).
#include <string>
#include <vector>

#include "uchosma/controllers/uchosma_law.hpp"

namespace uchosma {

/// Gains of the fixed-time law. All vectors have length n.
struct FixedTimeGains {
  // Low-degree part: UCHOSMA's u0 of eq. (9).
  std::vector<double> k;      ///< k_i > 0
  std::vector<double> eta;    ///< η_i ≥ 0 (0 gives Bhat–Bernstein's law near the origin)
  std::vector<double> alpha;  ///< α_1..α_n ∈ (0, 1), from alpha_recursion
  // High-degree part: no η (the result's law has none; see docs/theory.md §13).
  std::vector<double> k_inf;  ///< k∞_i ≥ 0 (all 0: the finite-time law alone)
  std::vector<double> beta;   ///< β_1..β_n > 1, from beta_recursion

  int n() const { return static_cast<int>(k.size()); }

  /// Lengths agree (1 ≤ n ≤ kMaxLawOrder), every entry finite, k > 0, η ≥ 0, α ∈ (0, 1),
  /// k∞ ≥ 0, β > 1; `why` (may be null) names the field and the 1-based index (the checks of
  /// NominalGains::IsValid for variant fixed_time). Whether the gains satisfy the fixed-time
  /// result is a separate question: fixed_time_conditions (theory/fixed_time.hpp).
  bool IsValid(std::string* why) const;
};

/// The same gains as UCHOSMA's nominal gains of variant fixed_time (finalized). Throws
/// std::invalid_argument when the gains are not valid (the message says why).
NominalGains nominal_gains(const FixedTimeGains& g);

/// The inverse, for the checker: the fixed-time gains of nominal gains of variant fixed_time.
/// Throws std::invalid_argument for another variant.
FixedTimeGains fixed_time_gains(const NominalGains& g);

/// The law as the plain data nominal_law<T> reads (valid gains; throws otherwise).
inline NominalLaw fixed_time_law(const FixedTimeGains& g) { return nominal_gains(g).law(); }

/// The low-degree part −Σ k_i ⌈s_i⌋^{α_i}, s_i = x_i + η_i ⌈x_i⌋^{1/α_i} (UCHOSMA's u0, variant
/// `theorem`), on the chain coordinates x[0..n−1].
template <class T>
T fixed_time_low_part(const FixedTimeGains& g, const T* x) {
  return nominal_low_part(fixed_time_law(g), x);
}

/// The high-degree part on its own: −Σ k∞_i ⌈x_i⌋^{β_i}. Homogeneous: with r∞_i = β/β_i
/// (β = β_n), u(λ^{r∞_1} x_1, …, λ^{r∞_n} x_n) = λ^β u(x) for every λ > 0.
template <class T>
T fixed_time_high_part(const FixedTimeGains& g, const T* x) {
  return nominal_high_part(fixed_time_law(g), x);
}

/// u0_ft = low-degree part + high-degree part, on the chain coordinates e[0..n−1]: exactly
/// nominal_law, what every engine evaluates for variant fixed_time.
template <class T>
T u0_ft(const FixedTimeGains& g, const T* e) {
  return nominal_law(fixed_time_law(g), e);
}

}  // namespace uchosma
