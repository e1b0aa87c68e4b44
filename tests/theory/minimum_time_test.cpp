// Minimum-time bounds (theory/minimum_time.hpp) against independent computations: the
// bang-bang feedback simulated with a fine step, a search over one-switch open-loop controls,
// the time-scaling symmetry, and the box correction.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "uchosma/theory/minimum_time.hpp"

namespace uchosma {
namespace {

// Time for e'' = u, u = −A sign(e1 + e2|e2|/(2A)) (the time-optimal feedback) to bring (e1, e2)
// within r of the origin, integrated exactly over steps of h with u held (e' and e'' exact for a
// constant input), so the error is the switching's: O(h).
double bang_bang_time(double e1, double e2, double A, double h, double r) {
  double t = 0.0;
  while (std::hypot(e1, e2) > r && t < 100.0) {
    const double s = e1 + e2 * std::abs(e2) / (2.0 * A);
    const double u = s > 0 ? -A : (s < 0 ? A : (e2 > 0 ? -A : A));
    e1 += h * e2 + 0.5 * h * h * u;
    e2 += h * u;
    t += h;
  }
  return t;
}

// Shortest τ1 + τ2 of the open-loop controls +σA for τ1 then −σA for τ2 (σ = ±1) that end at the
// origin, by a fine search over τ1: τ2 = τ1 + σ e2/A zeroes the velocity, and the position error
// e1 + e2 (τ1 + τ2) + σA (τ1²/2 + τ1 τ2 − τ2²/2) is driven to 0 by bisection on τ1.
double one_switch_time(double e1, double e2, double A) {
  double best = INFINITY;
  for (double sg : {1.0, -1.0}) {
    auto tau2 = [&](double t1) { return t1 + sg * e2 / A; };
    auto err = [&](double t1) {
      const double t2 = tau2(t1);
      return e1 + e2 * (t1 + t2) + sg * A * (0.5 * t1 * t1 + t1 * t2 - 0.5 * t2 * t2);
    };
    double lo = std::max(0.0, -sg * e2 / A), hi = lo + 100.0;
    if (err(lo) * err(hi) > 0) continue;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (err(lo) * err(mid) <= 0 ? hi : lo) = mid;
    }
    if (tau2(lo) >= 0) best = std::min(best, lo + tau2(lo));
  }
  return best;
}

TEST(MinimumTime, OrderTwoMatchesTheSimulatedBangBangAndTheOneSwitchSearch) {
  const double A = 3.0;
  for (const auto& e : std::vector<std::vector<double>>{{1.0, 0.0}, {-2.0, 1.5}, {0.5, -3.0}, {-4.0, -1.0},
                                                        {3.0, 2.0}, {0.0, 1.0}, {-0.1, 0.3}}) {
    const double T = min_time_to_origin_order2(e[0], e[1], A);
    EXPECT_NEAR(T, one_switch_time(e[0], e[1], A), 1e-9) << e[0] << ", " << e[1];
    EXPECT_NEAR(T, bang_bang_time(e[0], e[1], A, 1e-5, 1e-4), 2e-3) << e[0] << ", " << e[1];
  }
}

TEST(MinimumTime, SymmetryScalingAndTheSwitchingCurve) {
  const double A = 2.0;
  for (double c : {0.5, 3.0}) {
    // (c² e1, c e2) with the same A takes c times as long; −e as long as e.
    EXPECT_NEAR(min_time_to_origin_order2(c * c * 1.3, c * -0.7, A), c * min_time_to_origin_order2(1.3, -0.7, A),
                1e-12);
  }
  EXPECT_DOUBLE_EQ(min_time_to_origin_order2(-1.3, 0.7, A), min_time_to_origin_order2(1.3, -0.7, A));
  // On the switching curve e1 = −e2|e2|/(2A) one arc of −A sign(e2) suffices: |e2|/A.
  EXPECT_NEAR(min_time_to_origin_order2(-4.0 / 4.0, 2.0, A), 1.0, 1e-12);
}

TEST(MinimumTime, TheBoxBoundIsBelowTheTimeToTheOriginAndTheTimeFromTheBoxCorner) {
  const double A = 5.0, eps = 1e-2;
  const double t_eps = (eps + 2.0 * std::sqrt(A * eps + 0.5 * eps * eps)) / A;
  // Every point of the box reaches the origin within t_eps (sampled over the box).
  for (double y1 = -eps; y1 <= eps; y1 += eps / 20)
    for (double y2 = -eps; y2 <= eps; y2 += eps / 20) EXPECT_LE(min_time_to_origin_order2(y1, y2, A), t_eps + 1e-15);
  const std::vector<double> e = {3.0, -1.0};
  EXPECT_NEAR(min_time_from_box(2, A, eps), t_eps, 1e-15);  // the vertex maximum is the closed form
  const MinimumTimeBound T = min_time_to_box(e, A, eps);
  EXPECT_NEAR(T.time, min_time_to_origin_order2(3.0, -1.0, A) - t_eps, 1e-12);
  EXPECT_EQ(T.method, MinimumTimeMethod::closed_form);
  EXPECT_EQ(min_time_to_box({0.5 * eps, 0.0}, A, eps).time, 0.0);  // already inside
  EXPECT_NEAR(min_time_to_box({2.0}, 4.0, 0.1).time, 1.9 / 4.0, 1e-15);  // order 1: (|e1| − ε)/A
  EXPECT_THROW(min_time_to_origin_order2(1.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(min_time_to_box({1.0}, 1.0, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace uchosma
