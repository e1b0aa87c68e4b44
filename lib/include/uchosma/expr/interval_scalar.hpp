#pragma once
// An interval as the scalar type of a model (math/scalar_ops.hpp): instantiating a plant's
// template (car_model.hpp, helicopter_model.hpp, ...) with IntervalScalar evaluates the same
// equations the engines run over a box of states, times and inputs, giving an enclosure of every
// value they take there (Plant::box_rates; docs/theory.md §12, "Reachable boxes"). The model is
// written once; this is one more instance of it, not a second copy of its formulas.
//
// Semantics:
//   - A value is either an enclosure [lo, hi] (finite, lo ≤ hi) or "no enclosure" (enclosed() is
//     false): the result of a division by an interval containing 0, of √ or log reaching below
//     their domain, of a pole of tan, of an overflow, or of a NaN or infinite double. "No
//     enclosure" propagates through every operation, like NaN in doubles; the caller says which
//     quantity had none.
//   - + − × ÷ and √ are Boost.Interval's with directed rounding (rigorous); sin, cos, tan, exp, log
//     and the powers (std::pow, ∛ of scalar_ops.hpp) evaluate glibc's functions (in the directed
//     rounding modes where Boost does) and widen by kTranscendentalUlps ulps each way, as
//     expr/interval.hpp does (the margin covers glibc's stated errors; it is not a proof).
//   - Constants are the doubles the model computes (T(V / L) is the rounded quotient): the
//     enclosure is of the model with those constants, evaluated in real arithmetic, and so also
//     of its double instance (rounding to nearest lies between the directed roundings).
//   - Comparisons return an IntervalMask, tri-state: certainly true (every pair of points of the
//     operands satisfies it), certainly false (none does), or undecided. "No enclosure" compares
//     undecided.
//   - select(m, a, b) is a where m is certainly true, b where certainly false, and the hull of a
//     and b where undecided (no enclosure if the one it needs has none).
//   - any(m): m is possibly true (some point may satisfy it); all(m): m is certainly true. A
//     model's fast path on all(...) is then taken only where every point of the box takes it,
//     and a loop on any(...) runs while some point may still need it: both the conservative side.
//   - isfinite(x) is certainly true for an enclosure and undecided for "no enclosure"; isnan
//     the opposite.
// Enclosures overestimate where a variable occurs more than once (the dependency effect: x − x
// of [0, 1] is [−1, 1]); split the box to tighten them.
#include "uchosma/expr/interval.hpp"
#include "uchosma/math/scalar_ops.hpp"

namespace uchosma::expr {

/// The truth of a comparison over intervals: it may hold somewhere (can_true) and may fail
/// somewhere (can_false). Certainly true: {true, false}; certainly false: {false, true};
/// undecided: {true, true}.
struct IntervalMask {
  bool can_true = false, can_false = true;

  static constexpr IntervalMask certainly(bool v) { return {v, !v}; }
  static constexpr IntervalMask undecided() { return {true, true}; }
  constexpr bool certainly_true() const { return can_true && !can_false; }
  constexpr bool certainly_false() const { return !can_true && can_false; }
};

constexpr IntervalMask operator!(IntervalMask m) { return {m.can_false, m.can_true}; }
constexpr IntervalMask operator&&(IntervalMask a, IntervalMask b) {
  return {a.can_true && b.can_true, a.can_false || b.can_false};
}
constexpr IntervalMask operator||(IntervalMask a, IntervalMask b) {
  return {a.can_true || b.can_true, a.can_false && b.can_false};
}

class IntervalScalar {
 public:
  /// [0, 0].
  IntervalScalar() = default;
  /// [v, v]; no enclosure when v is NaN or infinite. Implicit, as a model's T(…) constants and
  /// mixed double–T arithmetic need.
  IntervalScalar(double v);  // NOLINT(google-explicit-constructor)
  /// [lo, hi]; no enclosure unless both are finite and lo ≤ hi.
  IntervalScalar(double lo, double hi);
  /// The interval of an expr::Interval (no enclosure unless finite and lo ≤ hi).
  explicit IntervalScalar(const Interval& i) : IntervalScalar(i.lo, i.hi) {}
  static IntervalScalar none();

  /// A finite enclosure (false: "no enclosure").
  bool enclosed() const { return ok_; }
  double lo() const { return lo_; }
  double hi() const { return hi_; }
  /// v lies in the enclosure (false without one).
  bool contains(double v) const { return ok_ && lo_ <= v && v <= hi_; }
  Interval interval() const { return {lo_, hi_}; }

  IntervalScalar& operator+=(const IntervalScalar& b);
  IntervalScalar& operator-=(const IntervalScalar& b);
  IntervalScalar& operator*=(const IntervalScalar& b);
  IntervalScalar& operator/=(const IntervalScalar& b);

 private:
  double lo_ = 0.0, hi_ = 0.0;
  bool ok_ = true;
};

IntervalScalar operator+(const IntervalScalar& a, const IntervalScalar& b);
IntervalScalar operator-(const IntervalScalar& a, const IntervalScalar& b);
IntervalScalar operator*(const IntervalScalar& a, const IntervalScalar& b);
/// No enclosure where b contains 0.
IntervalScalar operator/(const IntervalScalar& a, const IntervalScalar& b);
IntervalScalar operator-(const IntervalScalar& a);

IntervalMask operator<(const IntervalScalar& a, const IntervalScalar& b);
IntervalMask operator<=(const IntervalScalar& a, const IntervalScalar& b);
inline IntervalMask operator>(const IntervalScalar& a, const IntervalScalar& b) { return b < a; }
inline IntervalMask operator>=(const IntervalScalar& a, const IntervalScalar& b) { return b <= a; }
IntervalMask operator==(const IntervalScalar& a, const IntervalScalar& b);
inline IntervalMask operator!=(const IntervalScalar& a, const IntervalScalar& b) { return !(a == b); }

/// The smallest interval holding both (no enclosure if either has none).
IntervalScalar hull(const IntervalScalar& a, const IntervalScalar& b);

}  // namespace uchosma::expr

namespace uchosma {

/// ScalarOps over intervals: the semantics in the header comment above.
template <>
struct ScalarOps<expr::IntervalScalar> {
  using T = expr::IntervalScalar;
  using Mask = expr::IntervalMask;
  static T select(const Mask& m, const T& a, const T& b);
  static bool any(const Mask& m) { return m.can_true; }
  static bool all(const Mask& m) { return m.certainly_true(); }
  static Mask isfinite(const T& x) { return x.enclosed() ? Mask::certainly(true) : Mask::undecided(); }
  static Mask isnan(const T& x) { return x.enclosed() ? Mask::certainly(false) : Mask::undecided(); }
  static T abs(const T& x);
  /// No enclosure where x reaches below 0.
  static T sqrt(const T& x);
  static T sin(const T& x);
  static T cos(const T& x);
  /// No enclosure where x holds a pole.
  static T tan(const T& x);
  static void sin_cos(const T& x, T* s, T* c);
  /// tan x from x itself (the sine and cosine at hand are enclosures, whose ratio would be wider).
  static T tan(const T& x, const T& /*s*/, const T& /*c*/) { return tan(x); }
  static T max(const T& a, const T& b);
  static T sign(const T& x);
  /// ⌈x⌋^p, non-decreasing in x for p > 0 (no enclosure for an exponent ≤ 0).
  static T signed_power(const PowerForm& f, const T& x);
  /// x^p for x ≥ 0 and p > 0 (no enclosure where x reaches below 0 or for an exponent ≤ 0).
  static T pow(const PowerForm& f, const T& x);
  /// No enclosure where x reaches 0 or below.
  static T log(const T& x);
  static T exp(const T& x);
};

}  // namespace uchosma
