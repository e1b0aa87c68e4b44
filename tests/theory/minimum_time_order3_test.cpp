// The order-3 minimum time (theory/minimum_time.hpp, docs/theory.md §12 "Order 3") against
// computations of its own: states built backward from the origin by a known two-switch control,
// a brute-force search over the switching times, the rest-to-rest closed form, the order-2
// closed form where the order-3 optimum has one switch, the scaling laws, the symmetry, the sup
// over the box, the sub-chain bounds and bad input.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "uchosma/theory/minimum_time.hpp"

namespace uchosma {
namespace {

using State = std::array<double, 3>;

// e1' = e2, e2' = e3, e3' = w with w constant for time t (t < 0: backward), exactly.
State propagate(const State& x, double w, double t) {
  return {x[0] + x[1] * t + x[2] * t * t / 2 + w * t * t * t / 6, x[1] + x[2] * t + w * t * t / 2, x[2] + w * t};
}

// The state from which +sA for t1, −sA for t2, +sA for t3 ends at the origin (run backward).
State start_of(double s, double A, double t1, double t2, double t3) {
  return propagate(propagate(propagate({0, 0, 0}, s * A, -t3), -s * A, -t2), s * A, -t1);
}

// Brute force, by code of its own: for each first sign s and a grid of first-arc lengths t1, the
// second arc t2 is found by scanning [0, t_max] for a sign change of e2 at the end (t3 makes e3
// end at 0), refined by bisection; the end value of e1 along t1 is scanned for sign changes and
// refined by bisection in t1. The shortest total over all such controls.
double brute_force_time(const State& e, double A, double t_max) {
  double best = std::numeric_limits<double>::infinity();
  for (double s : {1.0, -1.0}) {
    // For a given t1: the end state after t2 (and the t3 that zeroes e3), or NaN if t3 < 0.
    auto end_after = [&](double t1, double t2, double* total) {
      const State a = propagate(propagate(e, s * A, t1), -s * A, t2);
      const double t3 = -a[2] / (s * A);
      if (t3 < 0) return State{NAN, NAN, NAN};
      if (total) *total = t1 + t2 + t3;
      return propagate(a, s * A, t3);
    };
    // The first t2 with e2 = 0 at the end, or NaN.
    auto second_arc = [&](double t1) {
      const int m = 3000;
      double prev_t = 0, prev = end_after(t1, 0, nullptr)[1];
      if (prev == 0) return 0.0;
      for (int j = 1; j <= m; ++j) {
        const double t = t_max * j / m, g = end_after(t1, t, nullptr)[1];
        if (std::isfinite(prev) && std::isfinite(g) && (prev < 0) != (g < 0)) {
          double lo = prev_t, hi = t;
          for (int k = 0; k < 100; ++k) {
            const double mid = 0.5 * (lo + hi);
            ((end_after(t1, mid, nullptr)[1] < 0) == (prev < 0) ? lo : hi) = mid;
          }
          return 0.5 * (lo + hi);
        }
        prev_t = t;
        prev = g;
      }
      return double(NAN);
    };
    auto e1_end = [&](double t1, double* total) {
      const double t2 = second_arc(t1);
      return std::isfinite(t2) ? end_after(t1, t2, total)[0] : double(NAN);
    };
    const int n = 1500;
    double prev_t = 0, prev = e1_end(0, nullptr);
    for (int i = 1; i <= n; ++i) {
      const double t1 = t_max * i / n, h = e1_end(t1, nullptr);
      if (std::isfinite(prev) && std::isfinite(h) && (prev < 0) != (h < 0)) {
        double lo = prev_t, hi = t1;
        for (int k = 0; k < 60; ++k) {
          const double mid = 0.5 * (lo + hi), hm = e1_end(mid, nullptr);
          ((std::isfinite(hm) && (hm < 0) == (prev < 0)) ? lo : hi) = mid;
        }
        // Accept only a control that ends at the origin (not a jump between branches of t2).
        double total = NAN;
        const double end1 = e1_end(0.5 * (lo + hi), &total);
        const double scale = 1 + std::abs(e[0]) + std::abs(e[1]) + std::abs(e[2]);
        if (std::isfinite(total) && std::abs(end1) < 1e-8 * scale) best = std::min(best, total);
      }
      prev_t = t1;
      prev = h;
    }
  }
  return best;
}

TEST(MinimumTimeOrder3, StatesBuiltBackwardByATwoSwitchControlTakeItsDuration) {
  // Any bang-bang control with at most two switches that reaches the origin is the time-optimal
  // one (§12), so T0 of its start is its duration, whatever the lengths and the first sign.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> len(0.0, 2.0);
  for (int i = 0; i < 200; ++i) {
    const double s = i % 2 ? 1.0 : -1.0, A = 0.5 + len(rng);
    double t[3] = {len(rng), len(rng), len(rng)};
    if (i % 5 == 0) t[i % 3] = 0.0;  // one or two arcs
    const State e = start_of(s, A, t[0], t[1], t[2]);
    const double T = t[0] + t[1] + t[2];
    const TimeInterval I = min_time_to_origin_order3(e[0], e[1], e[2], A);
    ASSERT_TRUE(I.certified);
    EXPECT_LE(I.lower, T * (1 + 1e-12) + 1e-12) << i;
    EXPECT_GE(I.upper, T * (1 - 1e-12) - 1e-12) << i;
    // Tight, except where the last arc nearly vanishes (T's slope in the root is unbounded there).
    EXPECT_NEAR(I.lower, T, 1e-6 * (1 + T)) << i;
    EXPECT_NEAR(I.upper, T, 2e-3 * (1 + T)) << i;  // looser where r is flat (two arcs of one sign)
  }
}

TEST(MinimumTimeOrder3, MatchesABruteForceSearchOverTheSwitchingTimes) {
  const double A = 1.5;
  for (const State& e : std::vector<State>{{1.0, 0.0, 0.0},
                                           {-2.0, 1.5, 0.5},
                                           {0.5, -3.0, 1.0},
                                           {5.0, 5.0, 5.0},
                                           {-5.0, 5.0, -5.0},
                                           {0.0, 0.0, 2.0},
                                           {3.0, -1.0, -2.0},
                                           {-0.3, 0.2, 0.1}}) {
    const double bf = brute_force_time(e, A, 25.0);
    ASSERT_TRUE(std::isfinite(bf));
    const TimeInterval I = min_time_to_origin_order3(e[0], e[1], e[2], A);
    ASSERT_TRUE(I.certified);
    EXPECT_NEAR(I.lower, bf, 1e-6 * (1 + bf)) << e[0] << ", " << e[1] << ", " << e[2];
    EXPECT_LE(I.lower, bf + 1e-9) << e[0] << ", " << e[1] << ", " << e[2];
    EXPECT_GE(I.upper, bf - 1e-9);
  }
}

TEST(MinimumTimeOrder3, RestToRestClosedForm) {
  // From (d, 0, 0) to rest at 0: jerk ∓A, ±A, ∓A for t, 2t, t moves e1 by 2 A t³ (the e2 profile
  // is a symmetric double hump), so T0 = 4t = 4 (|d|/(2A))^{1/3}. The schedule is checked here.
  const double A = 2.0, d = 3.0, t = std::cbrt(d / (2 * A));
  const State end = propagate(propagate(propagate({d, 0, 0}, -A, t), A, 2 * t), -A, t);
  for (double x : end) EXPECT_NEAR(x, 0.0, 1e-12);
  for (double sign : {1.0, -1.0}) {
    const TimeInterval I = min_time_to_origin_order3(sign * d, 0.0, 0.0, A);
    EXPECT_NEAR(I.lower, 4 * t, 1e-9);
    EXPECT_LE(I.lower, 4 * t);
    EXPECT_GE(I.upper, 4 * t);
  }
}

TEST(MinimumTimeOrder3, OneSwitchOptimaMatchTheOrderTwoClosedForm) {
  // A start whose optimum has no first arc: (e2, e3) goes to (0, 0) by the order-2 optimum, which
  // ends e1 at 0 as well; order 3 then takes exactly the order-2 closed form's time. Elsewhere
  // order 3 takes at least as long as the sub-chain (e2, e3).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> len(0.0, 2.0), coord(-4.0, 4.0);
  const double A = 3.0;
  for (int i = 0; i < 50; ++i) {
    const double s = i % 2 ? 1.0 : -1.0, t2 = len(rng), t3 = len(rng);
    const State e = start_of(s, A, 0.0, t2, t3);
    EXPECT_NEAR(min_time_to_origin_order2(e[1], e[2], A), t2 + t3, 1e-12 * (1 + t2 + t3));
    EXPECT_NEAR(min_time_to_origin_order3(e[0], e[1], e[2], A).lower, t2 + t3, 1e-7 * (1 + t2 + t3));
    const State f = {coord(rng), coord(rng), coord(rng)};
    EXPECT_GE(min_time_to_origin_order3(f[0], f[1], f[2], A).lower,
              min_time_to_origin_order2(f[1], f[2], A) * (1 - 1e-9));
  }
}

TEST(MinimumTimeOrder3, ScalingLawsAndSymmetry) {
  // x(t) solves the chain with |w| ≤ A iff x/c solves it with |w| ≤ A/c: T0(c e; c A) = T0(e; A).
  // x(t) solves it iff (c³x1, c²x2, c x3)(t/c) does, with the same A: T0 of that state = c T0(e).
  const double A = 1.7;
  for (const State& e : std::vector<State>{{1.3, -0.7, 0.4}, {-2.0, 0.1, 3.0}, {0.2, 2.0, -1.0}}) {
    const double T = min_time_to_origin_order3(e[0], e[1], e[2], A).lower;
    for (double c : {0.3, 4.0}) {
      EXPECT_NEAR(min_time_to_origin_order3(c * e[0], c * e[1], c * e[2], c * A).lower, T, 1e-8 * T);
      EXPECT_NEAR(min_time_to_origin_order3(c * c * c * e[0], c * c * e[1], c * e[2], A).lower, c * T, 1e-8 * c * T);
      EXPECT_NEAR(min_time_to_box({c * e[0], c * e[1], c * e[2]}, c * A, c * 1e-2).time,
                  min_time_to_box({e[0], e[1], e[2]}, A, 1e-2).time, 1e-8 * T);
    }
    const TimeInterval p = min_time_to_origin_order3(e[0], e[1], e[2], A);
    const TimeInterval m = min_time_to_origin_order3(-e[0], -e[1], -e[2], A);
    EXPECT_EQ(p.lower, m.lower);
    EXPECT_EQ(p.upper, m.upper);
  }
  const TimeInterval zero = min_time_to_origin_order3(0.0, 0.0, 0.0, A);
  EXPECT_TRUE(zero.certified);
  EXPECT_EQ(zero.lower, 0.0);
  EXPECT_LT(zero.upper, 1e-50);
}

TEST(MinimumTimeOrder3, TheBoxBoundUsesTheLargestTimeFromAVertex) {
  const double A = 4.0, eps = 0.05;
  const double t_eps = min_time_from_box(3, A, eps);
  // The largest brute-force time over the vertices (y3 = ε; −y by symmetry) is Tε, and no sampled
  // point of the box needs longer.
  double vertex_max = 0.0;
  for (double y1 : {-eps, eps})
    for (double y2 : {-eps, eps}) vertex_max = std::max(vertex_max, brute_force_time({y1, y2, eps}, A, 2.0));
  EXPECT_NEAR(t_eps, vertex_max, 1e-6);
  EXPECT_GE(t_eps, vertex_max - 1e-9);
  const int m = 8;
  for (int i = 0; i <= m; ++i)
    for (int j = 0; j <= m; ++j)
      for (int k = 0; k <= m; ++k) {
        const double y1 = eps * (2.0 * i / m - 1), y2 = eps * (2.0 * j / m - 1), y3 = eps * (2.0 * k / m - 1);
        EXPECT_LE(min_time_to_origin_order3(y1, y2, y3, A).lower, t_eps);
      }
  // The box bound is T0 − Tε, or the sub-chains' when larger, never negative.
  const std::vector<double> e = {3.0, -1.0, 2.0};
  const MinimumTimeBound b = min_time_to_box(e, A, eps);
  EXPECT_EQ(b.method, MinimumTimeMethod::switching_times);
  EXPECT_NEAR(b.time, brute_force_time({3.0, -1.0, 2.0}, A, 10.0) - vertex_max, 1e-6);
  EXPECT_EQ(min_time_to_box({0.5 * eps, -eps, eps}, A, eps).time, 0.0);  // inside
  // Near the box the order-1 sub-chain can say more than order 3 (its Tε = ε/A is smaller).
  const std::vector<double> near = {0.0, 0.0, 0.2};
  EXPECT_NEAR(min_time_to_box(near, A, eps).time, (0.2 - eps) / A, 1e-15);
}

TEST(MinimumTimeOrder3, HigherOrdersUseTheLastThreeCoordinates) {
  const double A = 2.0, eps = 1e-3;
  const MinimumTimeBound b4 = min_time_to_box({7.0, 1.0, -2.0, 0.5}, A, eps);
  EXPECT_EQ(b4.method, MinimumTimeMethod::sub_chain);
  EXPECT_EQ(b4.time, min_time_to_box({1.0, -2.0, 0.5}, A, eps).time);
  EXPECT_GT(b4.time, 0.0);
}

TEST(MinimumTimeOrder3, BadInputIsRejected) {
  EXPECT_THROW(min_time_to_origin_order3(1.0, 0.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(min_time_to_origin_order3(1.0, 0.0, 0.0, -1.0), std::invalid_argument);
  EXPECT_THROW(min_time_to_origin_order3(NAN, 0.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(min_time_to_origin_order3(0.0, INFINITY, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(min_time_to_box({}, 1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(min_time_to_box({1.0, NAN, 0.0}, 1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(min_time_to_box({1.0, 0.0, 0.0}, NAN, 0.1), std::invalid_argument);
  EXPECT_THROW(min_time_to_box({1.0, 0.0, 0.0}, 1.0, NAN), std::invalid_argument);
  EXPECT_THROW(min_time_from_box(4, 1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(min_time_from_box(0, 1.0, 0.1), std::invalid_argument);
  // Overflowing states are not certified, and the box bound falls back to order 2.
  const TimeInterval huge = min_time_to_origin_order3(1e300, 1e300, 1e300, 1e-300);
  EXPECT_FALSE(huge.certified);
  EXPECT_EQ(min_time_to_box({1e300, 1e300, 1e300}, 1e-300, 1.0).method, MinimumTimeMethod::fallback_order2);
}

}  // namespace
}  // namespace uchosma
