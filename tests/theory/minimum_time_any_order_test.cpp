// The support-function bound of any order (theory/minimum_time.hpp min_time_to_box_any_order,
// docs/theory.md §12 "Any order") against times computed otherwise: the order-2 closed form, the
// order-3 certified interval, states of order 4 and 5 built backward from the origin by a known
// bang-bang control with n − 1 switches (time-optimal, so its duration is T0), the first entry
// into the box along that control, the time-scaling law and a state in the box.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "uchosma/theory/minimum_time.hpp"

namespace uchosma {
namespace {

// e_i' = e_{i+1}, e_n' = w with w constant for time t (t < 0: backward), exactly:
// e_i(t) = Σ_{k ≥ 0} e_{i+k} t^k / k! + w t^{n−i} / (n−i)! (0-based i).
std::vector<double> propagate(const std::vector<double>& x, double w, double t) {
  const std::size_t n = x.size();
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i) {
    double sum = 0.0, term = 1.0;
    for (std::size_t k = 0; i + k < n; ++k) {
      sum += x[i + k] * term;
      term *= t / static_cast<double>(k + 1);
    }
    y[i] = sum + w * term;  // term = t^{n−i}/(n−i)!
  }
  return y;
}

// The state from which the arcs sign·(−1)^k A for durations[k] end at the origin.
std::vector<double> start_of(std::size_t n, double sign, double A, const std::vector<double>& durations) {
  std::vector<double> x(n, 0.0);
  for (std::size_t k = durations.size(); k-- > 0;)
    x = propagate(x, (k % 2 ? -sign : sign) * A, -durations[k]);
  return x;
}

TEST(MinimumTimeAnyOrder, OrderTwoAndThreeMatchTheirExactTimes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    const double A = std::exp(U(rng));
    const double e1 = U(rng), e2 = U(rng), e3 = U(rng);
    const double T2 = min_time_to_origin_order2(e1, e2, A);
    const double b2 = min_time_to_box_any_order({e1, e2}, A, 0.0).time;
    EXPECT_LE(b2, T2 * (1 + 1e-9)) << trial;
    EXPECT_GE(b2, T2 * (1 - 1e-6)) << trial;
    const TimeInterval T3 = min_time_to_origin_order3(e1, e2, e3, A);
    ASSERT_TRUE(T3.certified);
    const double b3 = min_time_to_box_any_order({e1, e2, e3}, A, 0.0).time;
    EXPECT_LE(b3, T3.upper * (1 + 1e-9)) << trial;
    EXPECT_GE(b3, T3.lower * (1 - 1e-6)) << trial;
  }
}

TEST(MinimumTimeAnyOrder, StatesBuiltBackwardByABangBangControlOfOrderFourAndFiveTakeItsDuration) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> D(0.05, 2.0);
  for (std::size_t n : {4u, 5u}) {
    for (int trial = 0; trial < 6; ++trial) {
      const double A = 0.5 + D(rng), sign = trial % 2 ? -1.0 : 1.0;
      std::vector<double> durations(n);
      double T0 = 0.0;
      for (double& d : durations) T0 += (d = D(rng));
      const std::vector<double> e = start_of(n, sign, A, durations);
      const MinimumTimeBound b = min_time_to_box_any_order(e, A, 0.0);
      EXPECT_LE(b.time, T0 * (1 + 1e-9)) << n << " " << trial;
      EXPECT_GE(b.time, T0 * (1 - 1e-4)) << n << " " << trial;
      EXPECT_EQ(b.method, MinimumTimeMethod::support_function);
      // The last three coordinates alone say less.
      EXPECT_LT(min_time_to_box(e, A, 0.0).time, b.time);
    }
  }
}

TEST(MinimumTimeAnyOrder, WithABoxNeverAfterTheKnownControlsFirstEntry) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> D(0.1, 1.5);
  const std::size_t n = 4;
  const double A = 2.0, eps = 1e-2;
  for (int trial = 0; trial < 4; ++trial) {
    std::vector<double> durations(n);
    for (double& d : durations) d = D(rng);
    const std::vector<double> e = start_of(n, 1.0, A, durations);
    // First entry into max |e_i| ≤ ε along the known control, sampled (a sample inside is at or
    // after the first entry).
    double entry = -1.0, t = 0.0;
    std::vector<double> x = e;
    for (std::size_t k = 0; k < n && entry < 0.0; ++k) {
      const double w = (k % 2 ? -1.0 : 1.0) * A, dt = durations[k] / 20000.0;
      for (int s = 0; s < 20000 && entry < 0.0; ++s) {
        x = propagate(x, w, dt);
        t += dt;
        double peak = 0.0;
        for (double v : x) peak = std::max(peak, std::abs(v));
        if (peak <= eps) entry = t;
      }
    }
    ASSERT_GT(entry, 0.0);
    const double b = min_time_to_box_any_order(e, A, eps).time;
    EXPECT_LE(b, entry) << trial;
    EXPECT_GT(b, 0.5 * entry) << trial;  // and not vacuous
  }
}

TEST(MinimumTimeAnyOrder, TimeScalingAndTheBox) {
  // e(t) ↦ (c^n e_1, c^{n−1} e_2, …, c e_n) with t ↦ c t: the time scales by c (A, ε as well).
  const std::vector<double> e = {3.0, -1.0, 0.5, 2.0};
  const double A = 1.5, T = min_time_to_box_any_order(e, A, 0.0).time;
  for (double c : {0.5, 3.0}) {
    std::vector<double> y = e;
    for (std::size_t i = 0; i < y.size(); ++i) y[i] *= std::pow(c, static_cast<double>(y.size() - i));
    EXPECT_NEAR(min_time_to_box_any_order(y, A, 0.0).time, c * T, 2e-4 * c * T);
  }
  EXPECT_EQ(min_time_to_box_any_order({1e-3, -1e-3, 0.0, 1e-3}, A, 1e-2).time, 0.0);
  EXPECT_THROW(min_time_to_box_any_order({1.0, 2.0}, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(min_time_to_box_any_order(std::vector<double>(17, 1.0), 1.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace uchosma
