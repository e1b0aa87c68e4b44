// expr::IntervalScalar (expr/interval_scalar.hpp): every operation's result encloses the double
// operation at sampled points of random operand boxes (endpoints included), select with undecided
// masks takes the hull, and what has no enclosure says so instead of giving a number.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "uchosma/expr/interval_scalar.hpp"

namespace uchosma {
namespace {

using expr::IntervalMask;
using expr::IntervalScalar;
using IOps = ScalarOps<IntervalScalar>;
using DOps = ScalarOps<double>;

struct Box {
  double lo, hi;
};

// A random interval: centre in [−c, c], half-width a random fraction of `w` (sometimes 0).
Box random_box(std::mt19937_64& rng, double c, double w) {
  std::uniform_real_distribution<double> centre(-c, c), frac(0.0, 1.0);
  const double m = centre(rng), h = frac(rng) < 0.1 ? 0.0 : w * frac(rng);
  return {m - h, m + h};
}

// Points of the box: both endpoints and 6 inside.
std::vector<double> points(std::mt19937_64& rng, const Box& b) {
  std::vector<double> p;
  p.reserve(8);
  p.push_back(b.lo);
  p.push_back(b.hi);
  std::uniform_real_distribution<double> in(b.lo, b.hi);
  for (int i = 0; i < 6; ++i) p.push_back(b.lo == b.hi ? b.lo : in(rng));
  return p;
}

using Unary = std::function<IntervalScalar(const IntervalScalar&)>;
using UnaryD = std::function<double(double)>;
using Binary = std::function<IntervalScalar(const IntervalScalar&, const IntervalScalar&)>;
using BinaryD = std::function<double(double, double)>;

// The interval op's result holds the double op at every sampled point where the double result
// is finite, and is an enclosure there (no enclosure only where the double op could be NaN/inf:
// checked by the callers that know their domain).
void check_unary(const std::string& name, const Unary& f, const UnaryD& g, double c, double w) {
  std::mt19937_64 rng(11);
  int checked = 0;
  for (int k = 0; k < 400; ++k) {
    const Box b = random_box(rng, c, w);
    const IntervalScalar r = f(IntervalScalar(b.lo, b.hi));
    if (!r.enclosed()) continue;
    for (double x : points(rng, b)) {
      const double v = g(x);
      ASSERT_TRUE(r.contains(v)) << name << "(" << x << ") = " << v << " outside [" << r.lo() << ", " << r.hi()
                                 << "] for [" << b.lo << ", " << b.hi << "]";
      ++checked;
    }
  }
  EXPECT_GT(checked, 400) << name;  // enough boxes gave an enclosure (√, log, pow: those in their domain)
}

void check_binary(const std::string& name, const Binary& f, const BinaryD& g, double c, double w) {
  std::mt19937_64 rng(12);
  int checked = 0;
  for (int k = 0; k < 400; ++k) {
    const Box a = random_box(rng, c, w), b = random_box(rng, c, w);
    const IntervalScalar r = f(IntervalScalar(a.lo, a.hi), IntervalScalar(b.lo, b.hi));
    if (!r.enclosed()) continue;
    const std::vector<double> pa = points(rng, a), pb = points(rng, b);
    for (double x : pa)
      for (double y : pb) {
        const double v = g(x, y);
        ASSERT_TRUE(r.contains(v)) << name << "(" << x << ", " << y << ") = " << v << " outside [" << r.lo() << ", "
                                   << r.hi() << "]";
        ++checked;
      }
  }
  EXPECT_GT(checked, 10000) << name;
}

TEST(IntervalScalar, ArithmeticEnclosesThePointValues) {
  check_binary("+", [](auto& a, auto& b) { return a + b; }, [](double a, double b) { return a + b; }, 10, 3);
  check_binary("-", [](auto& a, auto& b) { return a - b; }, [](double a, double b) { return a - b; }, 10, 3);
  check_binary("*", [](auto& a, auto& b) { return a * b; }, [](double a, double b) { return a * b; }, 10, 3);
  check_binary("/", [](auto& a, auto& b) { return a / b; }, [](double a, double b) { return a / b; }, 10, 3);
  check_binary("max", [](auto& a, auto& b) { return IOps::max(a, b); }, [](double a, double b) { return DOps::max(a, b); },
               10, 3);
  check_unary("neg", [](auto& a) { return -a; }, [](double a) { return -a; }, 10, 3);
  // Mixed with a double constant, as the models write T(c) * x.
  check_unary("0.1*x", [](auto& a) { return IntervalScalar(0.1) * a; }, [](double a) { return 0.1 * a; }, 10, 3);
  IntervalScalar acc(1.0, 2.0);
  acc += IntervalScalar(0.5);
  acc *= IntervalScalar(-2.0);
  acc -= IntervalScalar(1.0);
  acc /= IntervalScalar(2.0);
  EXPECT_EQ(acc.lo(), -3.0);  // ((2 + 0.5)(−2) − 1) / 2 … ((1 + 0.5)(−2) − 1) / 2, exact in doubles
  EXPECT_EQ(acc.hi(), -2.0);
}

TEST(IntervalScalar, FunctionsEncloseThePointValues) {
  check_unary("abs", [](auto& a) { return IOps::abs(a); }, [](double a) { return DOps::abs(a); }, 5, 3);
  check_unary("sqrt", [](auto& a) { return IOps::sqrt(a); }, [](double a) { return DOps::sqrt(a); }, 5, 3);
  check_unary("sin", [](auto& a) { return IOps::sin(a); }, [](double a) { return DOps::sin(a); }, 20, 2);
  check_unary("cos", [](auto& a) { return IOps::cos(a); }, [](double a) { return DOps::cos(a); }, 20, 2);
  check_unary("tan", [](auto& a) { return IOps::tan(a); }, [](double a) { return DOps::tan(a); }, 1.2, 0.4);
  check_unary("tan(x, s, c)",
              [](auto& a) {
                IntervalScalar s, c;
                IOps::sin_cos(a, &s, &c);
                return IOps::tan(a, s, c);
              },
              [](double a) { return DOps::tan(a, std::sin(a), std::cos(a)); }, 1.2, 0.4);
  check_unary("sin_cos's cos",
              [](auto& a) {
                IntervalScalar s, c;
                IOps::sin_cos(a, &s, &c);
                return c;
              },
              [](double a) { return std::cos(a); }, 20, 2);
  check_unary("sign", [](auto& a) { return IOps::sign(a); }, [](double a) { return DOps::sign(a); }, 1, 1);
  check_unary("log", [](auto& a) { return IOps::log(a); }, [](double a) { return DOps::log(a); }, 5, 3);
  check_unary("exp", [](auto& a) { return IOps::exp(a); }, [](double a) { return DOps::exp(a); }, 5, 3);
  for (PowerForm f : {PowerForm{0, 1, 1.0}, PowerForm{1, 1, 0.5}, PowerForm{2, 1, 1.0 / 3}, PowerForm{4, 1, 0.75},
                      PowerForm{5, 1, 2.0 / 3}, PowerForm{7, 1, 5.0 / 3}, PowerForm{9, 3, 3.0}, PowerForm{9, 8, 8.0},
                      PowerForm{10, 1, 0.37}}) {
    const std::string name = std::string("signed_power kind ") + std::to_string(f.kind);
    check_unary(name, [f](auto& a) { return IOps::signed_power(f, a); },
                [f](double a) { return DOps::signed_power(f, a); }, 3, 2);
    check_unary(std::string("pow kind ") + std::to_string(f.kind), [f](auto& a) { return IOps::pow(f, a); },
                [f](double a) { return DOps::pow(f, a); }, 3, 2);
  }
}

// The comparison masks and select: where the mask is decided, select is the branch its points
// take; undecided, the hull, which holds select at every pair of points.
TEST(IntervalScalar, SelectWithUndecidedMasksTakesTheHull) {
  std::mt19937_64 rng(13);
  int undecided = 0, decided = 0;
  for (int k = 0; k < 400; ++k) {
    const Box a = random_box(rng, 2, 2), b = random_box(rng, 2, 2);
    const IntervalScalar ia(a.lo, a.hi), ib(b.lo, b.hi);
    const IntervalMask lt = ia < ib, le = ia <= ib, eq = ia == ib;
    (lt.certainly_true() || lt.certainly_false() ? decided : undecided)++;
    const IntervalScalar on_true = IOps::sin(ia), on_false = ia * ib;
    const IntervalScalar r = IOps::select(lt, on_true, on_false);
    const IntervalScalar r_or = IOps::select(lt || eq, on_true, on_false);
    const IntervalScalar r_and = IOps::select(le && !eq, on_true, on_false);
    ASSERT_TRUE(r.enclosed());
    for (double x : points(rng, a))
      for (double y : points(rng, b)) {
        // The mask is sound: a point's truth is one the mask allows.
        ASSERT_TRUE(x < y ? lt.can_true : lt.can_false);
        ASSERT_TRUE(x <= y ? le.can_true : le.can_false);
        ASSERT_TRUE(x == y ? eq.can_true : eq.can_false);
        ASSERT_TRUE((ia > ib).can_true || !(x > y));
        ASSERT_TRUE((ia >= ib).can_false || !(x < y));
        ASSERT_TRUE((ia != ib).can_true || x == y);
        ASSERT_TRUE(r.contains(DOps::select(x < y, std::sin(x), x * y)));
        ASSERT_TRUE(r_or.contains(DOps::select(x < y || x == y, std::sin(x), x * y)));
        ASSERT_TRUE(r_and.contains(DOps::select(x <= y && !(x == y), std::sin(x), x * y)));
      }
    if (lt.certainly_true()) {
      EXPECT_EQ(r.lo(), on_true.lo());
      EXPECT_EQ(r.hi(), on_true.hi());
    } else if (!lt.certainly_false()) {
      EXPECT_EQ(r.lo(), std::min(on_true.lo(), on_false.lo()));
      EXPECT_EQ(r.hi(), std::max(on_true.hi(), on_false.hi()));
      EXPECT_TRUE(IOps::any(lt));
      EXPECT_FALSE(IOps::all(lt));
    }
  }
  EXPECT_GT(undecided, 50);
  EXPECT_GT(decided, 50);
  // Equal points are certainly equal.
  EXPECT_TRUE((IntervalScalar(1.5) == IntervalScalar(1.5)).certainly_true());
  EXPECT_TRUE(IOps::all(IntervalScalar(1.0) < IntervalScalar(2.0, 3.0)));
  EXPECT_FALSE(IOps::any(IntervalScalar(4.0) < IntervalScalar(2.0, 3.0)));
}

// Division by an interval containing 0, √ and log below their domain, a pole of tan, an
// overflow and NaN constants give no enclosure; it propagates and compares undecided.
TEST(IntervalScalar, WhatHasNoEnclosureIsFlagged) {
  const IntervalScalar one(1.0), around0(-0.5, 0.5);
  EXPECT_FALSE((one / around0).enclosed());
  EXPECT_FALSE((one / IntervalScalar(0.0)).enclosed());
  EXPECT_FALSE((one / IntervalScalar(0.0, 2.0)).enclosed());
  EXPECT_TRUE((one / IntervalScalar(0.5, 2.0)).enclosed());
  EXPECT_FALSE(IOps::sqrt(IntervalScalar(-1.0, 4.0)).enclosed());
  EXPECT_FALSE(IOps::log(IntervalScalar(0.0, 4.0)).enclosed());
  EXPECT_FALSE(IOps::tan(IntervalScalar(1.5, 1.6)).enclosed());  // π/2 ≈ 1.5708 inside
  EXPECT_TRUE(IOps::tan(IntervalScalar(1.5, 1.57)).enclosed());
  EXPECT_FALSE(IOps::exp(IntervalScalar(700.0, 800.0)).enclosed());
  EXPECT_FALSE((IntervalScalar(1e300) * IntervalScalar(1e300)).enclosed());
  EXPECT_FALSE(IntervalScalar(std::numeric_limits<double>::quiet_NaN()).enclosed());
  EXPECT_FALSE(IntervalScalar(2.0, 1.0).enclosed());
  const IntervalScalar none = one / around0;
  EXPECT_FALSE((none + one).enclosed());
  EXPECT_FALSE((one * none).enclosed());
  EXPECT_FALSE(IOps::sin(none).enclosed());
  EXPECT_FALSE((-none).enclosed());
  const IntervalMask m = none < one;
  EXPECT_TRUE(m.can_true && m.can_false);
  EXPECT_TRUE(IOps::isfinite(one).certainly_true());
  EXPECT_TRUE(IOps::isnan(one).certainly_false());
  EXPECT_FALSE(IOps::isfinite(none).certainly_true());
  EXPECT_FALSE(IOps::isfinite(none).certainly_false());
  // select needs the branch it takes: an unneeded branch without enclosure does not matter.
  EXPECT_TRUE(IOps::select(IntervalMask::certainly(false), none, one).enclosed());
  EXPECT_FALSE(IOps::select(IntervalMask::undecided(), none, one).enclosed());
}

}  // namespace
}  // namespace uchosma
