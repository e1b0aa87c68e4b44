// The minimum-time bound through a reachable box (plants/reachable_bound.hpp, docs/theory.md §12,
// "Reachable boxes"): on chain plants whose f, g, d are constants it matches the closed form with
// the exact rate bound computed here by hand; where the box cannot be certified it says why
// instead of giving a number.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "uchosma/expr/expression.hpp"
#include "uchosma/plants/chain.hpp"
#include "uchosma/plants/reachable_bound.hpp"
#include "uchosma/theory/minimum_time.hpp"

namespace uchosma {
namespace {

ChainPlant chain(int n, const std::string& f, const std::string& g, const std::string& d) {
  return ChainPlant(n, Expression(f, n), Expression(g, n), Expression(d, n));
}

// Order 2, f = 0.5, g = 2, d = 0.1, |u| ≤ 10: e2' ∈ 0.5 + 2 (u + 0.1), so A = 0.5 + 2 · 10.1 = 20.7
// exactly, and the bound is T0(e) − Tε of docs/theory.md §12 written out here.
TEST(ReachableMinimumTime, MatchesTheClosedFormOnAConstantChainOfOrderTwo) {
  const ChainPlant p = chain(2, "0.5", "2", "0.1");
  const double A = 20.7, eps = 1e-3, u_max = 10.0;
  for (const std::vector<double>& x0 : {std::vector<double>{1.0, 0.0}, {-0.7, 0.4}, {0.2, -1.5}}) {
    const double e1 = x0[0], e2 = x0[1];
    const double s = e1 + e2 * std::abs(e2) / (2 * A);
    const double T0 = s > 0 ? (e2 + 2 * std::sqrt(A * e1 + e2 * e2 / 2)) / A : (-e2 + 2 * std::sqrt(-A * e1 + e2 * e2 / 2)) / A;
    const double Teps = (eps + 2 * std::sqrt(A * eps + eps * eps / 2)) / A;
    const double expected = T0 - Teps;
    const ReachableMinimumTime r = reachable_minimum_time(p, 0, x0, u_max, eps, 10.0);
    ASSERT_TRUE(r.computed) << r.why;
    EXPECT_LE(r.time, expected * (1 + 1e-12));
    EXPECT_GE(r.time, expected * (1 - 1e-9));
    EXPECT_GE(r.A, A);
    EXPECT_LE(r.A, A * (1 + 1e-12));
    EXPECT_LE(r.time, r.T);
    // The state-independent path (sampled sups raised by 10⁻³) is a little weaker, and close.
    const double old = min_time_to_box(x0, *p.chain_rate_bound(0, u_max, 10.0), eps).time;
    EXPECT_LE(old, r.time);
    EXPECT_GE(old, r.time * (1 - 2e-3));
  }
}

// Order 3 from rest: T0(d, 0, 0) = 4 (|d| / (2A))^{1/3} (docs/theory.md §12); e3' = 1 + 3 (u + 0.5)
// over |u| ≤ 5 lies in [−13.5, 17.5], so A = 17.5.
TEST(ReachableMinimumTime, MatchesTheRestToRestTimeOfOrderThree) {
  const ChainPlant p = chain(3, "1", "3", "0.5");
  const double A = 17.5, eps = 1e-3;
  const double expected = 4 * std::cbrt(2.0 / (2 * A)) - min_time_from_box(3, A, eps);
  const ReachableMinimumTime r = reachable_minimum_time(p, 0, {2.0, 0.0, 0.0}, 5.0, eps, 10.0);
  ASSERT_TRUE(r.computed) << r.why;
  EXPECT_EQ(r.method, MinimumTimeMethod::switching_times);
  EXPECT_LE(r.time, expected * (1 + 1e-9));
  EXPECT_GE(r.time, expected * (1 - 1e-6));
}

// The certified box contains x0 ± T·D for the D of the box itself (what makes it invariant).
TEST(ReachableMinimumTime, TheCertifiedBoxContainsItsOwnReach) {
  const ChainPlant p = chain(2, "(-2*x1 - 0.5*x2 - 0.3*tanh(x2/0.5))", "1", "1");
  const std::vector<double> x0{0.5, -1.0};
  const double T = 0.3, u_max = 50.0;
  std::string why;
  const auto box = certify_reachable_box(p, 0, x0, T, u_max, &why);
  ASSERT_TRUE(box) << why;
  const std::optional<BoxRates> rates = p.box_rates(0, *box, T, u_max, &why);
  ASSERT_TRUE(rates) << why;
  for (std::size_t j = 0; j < 2; ++j) {
    const double D = std::max(std::abs(rates->dx[j].lo), std::abs(rates->dx[j].hi));
    EXPECT_LE((*box)[j].lo, x0[j] - T * D);
    EXPECT_GE((*box)[j].hi, x0[j] + T * D);
  }
  // |x2'| ≤ |f| + 50 + 1 on the box, so x2 moves at least T · 50 · ... : the box is wider than u_max T.
  EXPECT_GT((*box)[1].hi - (*box)[1].lo, 2 * T * 49.0);
}

// x2' = x2³ + u: over a long horizon the reachable box cannot close (the flow outgrows every box),
// and certification says so instead of returning a box.
TEST(ReachableMinimumTime, CertificationFailsWhereTheFlowOutgrowsEveryBox) {
  const ChainPlant p = chain(2, "x2^3", "1", "0");
  std::string why;
  EXPECT_FALSE(certify_reachable_box(p, 0, {0.0, 10.0}, 100.0, 1.0, &why));
  EXPECT_TRUE(why.find("did not close") != std::string::npos || why.find("without bound") != std::string::npos) << why;
  // A short enough T still certifies, and the bound computed with it is a number ≤ T.
  const ReachableMinimumTime r = reachable_minimum_time(p, 0, {0.0, 10.0}, 1.0, 1e-3, 10.0);
  ASSERT_TRUE(r.computed) << r.why;
  EXPECT_LE(r.time, r.T);
  EXPECT_TRUE(certify_reachable_box(p, 0, {0.0, 10.0}, r.T, 1.0, &why)) << why;
}

// f = 1/x1 has no enclosure at x1 = 0: no bound, with the reason.
TEST(ReachableMinimumTime, NoBoundWhereTheFlowHasNoEnclosure) {
  const ChainPlant p = chain(2, "1/x1", "1", "0");
  const ReachableMinimumTime r = reachable_minimum_time(p, 0, {0.0, 1.0}, 1.0, 1e-3, 10.0);
  EXPECT_FALSE(r.computed);
  EXPECT_NE(r.why.find("no finite enclosure"), std::string::npos) << r.why;
}

}  // namespace
}  // namespace uchosma
