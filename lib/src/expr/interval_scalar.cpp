// IntervalScalar and its ScalarOps (uchosma/expr/interval_scalar.hpp) over Boost.Interval
// (expr/boost_interval.hpp, as expr/interval.cpp).
#include "uchosma/expr/interval_scalar.hpp"

#include <algorithm>
#include <cmath>

#include "expr/boost_interval.hpp"

namespace uchosma::expr {

namespace {

namespace bi = boost::numeric;
using boost_interval::I;
using boost_interval::widen;

I boost_of(const IntervalScalar& x) { return I(x.lo(), x.hi()); }

// An enclosure where Boost's result is finite and not empty, else none (an overflow, a pole).
IntervalScalar from(const I& x) {
  if (bi::empty(x) || !std::isfinite(x.lower()) || !std::isfinite(x.upper())) return IntervalScalar::none();
  return {x.lower(), x.upper()};
}

template <class F>
IntervalScalar unary(const IntervalScalar& x, F f) {
  return x.enclosed() ? from(f(boost_of(x))) : IntervalScalar::none();
}

template <class F>
IntervalScalar binary(const IntervalScalar& a, const IntervalScalar& b, F f) {
  return a.enclosed() && b.enclosed() ? from(f(boost_of(a), boost_of(b))) : IntervalScalar::none();
}

// ⌈v⌋^p at one point, enclosed: for integer exponents the repeated products of
// detail::positive_power with directed rounding (so the double instance's n − 1 roundings are
// inside too), else detail::positive_power (√, ∛ within 0.667 ulps, std::pow) widened by
// kTranscendentalUlps. Odd in v.
I signed_power_at(const PowerForm& f, double v) {
  if (v == 0.0) return I(0.0, 0.0);
  const double m = std::abs(v);
  I r;
  if (static_cast<PowerKind>(f.kind) == PowerKind::integer) {
    r = I(m, m);
    for (int i = 1; i < f.n; ++i) r = r * I(m, m);
  } else if (static_cast<PowerKind>(f.kind) == PowerKind::one) {
    r = I(m, m);
  } else {
    const double p = detail::positive_power(f, m);
    r = widen(I(p, p));
    if (r.lower() < 0.0) r = I(0.0, r.upper());  // |v|^p ≥ 0: the widening need not cross 0
  }
  return v > 0.0 ? r : -r;
}

// The exponent is positive (the powers are then non-decreasing on x ≥ 0).
bool positive_exponent(const PowerForm& f) {
  switch (static_cast<PowerKind>(f.kind)) {
    case PowerKind::integer: return f.n >= 1;
    case PowerKind::general: return f.p > 0.0;
    default: return true;
  }
}

}  // namespace

IntervalScalar::IntervalScalar(double v) : lo_(v), hi_(v), ok_(std::isfinite(v)) {}

IntervalScalar::IntervalScalar(double lo, double hi)
    : lo_(lo), hi_(hi), ok_(std::isfinite(lo) && std::isfinite(hi) && lo <= hi) {}

IntervalScalar IntervalScalar::none() {
  IntervalScalar r;
  r.ok_ = false;
  return r;
}

IntervalScalar& IntervalScalar::operator+=(const IntervalScalar& b) { return *this = *this + b; }
IntervalScalar& IntervalScalar::operator-=(const IntervalScalar& b) { return *this = *this - b; }
IntervalScalar& IntervalScalar::operator*=(const IntervalScalar& b) { return *this = *this * b; }
IntervalScalar& IntervalScalar::operator/=(const IntervalScalar& b) { return *this = *this / b; }

IntervalScalar operator+(const IntervalScalar& a, const IntervalScalar& b) {
  return binary(a, b, [](const I& x, const I& y) { return x + y; });
}
IntervalScalar operator-(const IntervalScalar& a, const IntervalScalar& b) {
  return binary(a, b, [](const I& x, const I& y) { return x - y; });
}
IntervalScalar operator*(const IntervalScalar& a, const IntervalScalar& b) {
  return binary(a, b, [](const I& x, const I& y) { return x * y; });
}
IntervalScalar operator/(const IntervalScalar& a, const IntervalScalar& b) {
  if (!b.enclosed() || (b.lo() <= 0.0 && b.hi() >= 0.0)) return IntervalScalar::none();
  return binary(a, b, [](const I& x, const I& y) { return x / y; });
}
IntervalScalar operator-(const IntervalScalar& a) {
  return a.enclosed() ? IntervalScalar(-a.hi(), -a.lo()) : IntervalScalar::none();
}

IntervalMask operator<(const IntervalScalar& a, const IntervalScalar& b) {
  if (!a.enclosed() || !b.enclosed()) return IntervalMask::undecided();
  return {a.lo() < b.hi(), a.hi() >= b.lo()};
}
IntervalMask operator<=(const IntervalScalar& a, const IntervalScalar& b) {
  if (!a.enclosed() || !b.enclosed()) return IntervalMask::undecided();
  return {a.lo() <= b.hi(), a.hi() > b.lo()};
}
IntervalMask operator==(const IntervalScalar& a, const IntervalScalar& b) {
  if (!a.enclosed() || !b.enclosed()) return IntervalMask::undecided();
  const bool overlap = a.lo() <= b.hi() && b.lo() <= a.hi();
  const bool same_point = a.lo() == a.hi() && b.lo() == b.hi() && a.lo() == b.lo();
  return {overlap, !same_point};
}

IntervalScalar hull(const IntervalScalar& a, const IntervalScalar& b) {
  if (!a.enclosed() || !b.enclosed()) return IntervalScalar::none();
  return {std::min(a.lo(), b.lo()), std::max(a.hi(), b.hi())};
}

}  // namespace uchosma::expr

namespace uchosma {

using expr::IntervalScalar;
using expr::boost_interval::I;
using expr::boost_interval::widen;
namespace bi = boost::numeric;

IntervalScalar ScalarOps<IntervalScalar>::select(const Mask& m, const T& a, const T& b) {
  if (m.certainly_true()) return a;
  if (m.certainly_false()) return b;
  return expr::hull(a, b);
}

IntervalScalar ScalarOps<IntervalScalar>::abs(const T& x) {
  return expr::unary(x, [](const I& v) { return bi::abs(v); });
}

IntervalScalar ScalarOps<IntervalScalar>::sqrt(const T& x) {
  if (!x.enclosed() || x.lo() < 0.0) return T::none();
  return expr::unary(x, [](const I& v) { return bi::sqrt(v); });
}

IntervalScalar ScalarOps<IntervalScalar>::sin(const T& x) {
  return expr::unary(x, [](const I& v) { return widen(bi::sin(v)); });
}

IntervalScalar ScalarOps<IntervalScalar>::cos(const T& x) {
  return expr::unary(x, [](const I& v) { return widen(bi::cos(v)); });
}

IntervalScalar ScalarOps<IntervalScalar>::tan(const T& x) {
  // Boost gives the whole line where x holds a pole: no enclosure.
  return expr::unary(x, [](const I& v) { return widen(bi::tan(v)); });
}

void ScalarOps<IntervalScalar>::sin_cos(const T& x, T* s, T* c) {
  *s = sin(x);
  *c = cos(x);
}

IntervalScalar ScalarOps<IntervalScalar>::max(const T& a, const T& b) {
  return expr::binary(a, b, [](const I& x, const I& y) { return bi::max(x, y); });
}

IntervalScalar ScalarOps<IntervalScalar>::sign(const T& x) {
  if (!x.enclosed()) return T::none();
  auto s = [](double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); };
  return {s(x.lo()), s(x.hi())};  // non-decreasing
}

IntervalScalar ScalarOps<IntervalScalar>::signed_power(const PowerForm& f, const T& x) {
  if (!x.enclosed() || !expr::positive_exponent(f)) return T::none();
  const I lo = expr::signed_power_at(f, x.lo()), hi = expr::signed_power_at(f, x.hi());
  return expr::from(I(lo.lower(), hi.upper()));  // non-decreasing
}

IntervalScalar ScalarOps<IntervalScalar>::pow(const PowerForm& f, const T& x) {
  if (!x.enclosed() || x.lo() < 0.0) return T::none();
  return signed_power(f, x);  // = x^p on x ≥ 0
}

IntervalScalar ScalarOps<IntervalScalar>::log(const T& x) {
  if (!x.enclosed() || !(x.lo() > 0.0)) return T::none();
  return expr::unary(x, [](const I& v) { return widen(bi::log(v)); });
}

IntervalScalar ScalarOps<IntervalScalar>::exp(const T& x) {
  return expr::unary(x, [](const I& v) { return widen(bi::exp(v)); });
}

}  // namespace uchosma
