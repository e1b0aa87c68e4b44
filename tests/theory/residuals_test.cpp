// Theorem 1's residuals (uchosma/theory/residuals.hpp): closed forms, and agreement with the
// conditions check's own predicates (value > bound) over seeded random gain sets.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "uchosma/controllers/uchosma.hpp"
#include "uchosma/theory/conditions.hpp"
#include "uchosma/theory/residuals.hpp"

namespace uchosma {
namespace {

UchosmaGains gains(std::vector<double> k, std::vector<double> eta, double alpha, double delta0,
                   std::vector<double> lambda, std::vector<double> mu) {
  ControllerSpec s;
  s.params = {{"alpha", {alpha}}, {"k", k}, {"eta", eta}, {"lambda", lambda}, {"mu", mu}, {"delta0", {delta0}}};
  return uchosma_gains_from_spec(s, static_cast<int>(k.size()));
}

const Condition& find(const TheoremReport& r, const std::string& id) {
  for (const auto& c : r.conditions)
    if (c.id == id) return c;
  throw std::runtime_error("no condition " + id);
}

TEST(Residuals, ClosedFormsOfADoubleIntegrator) {
  // k = (1, 2), η = (1, 0.5), Δ0 = 1: a_i = k_i (1 + η_i) = (2, 3), s² + 3s + 2 = (s + 1)(s + 2),
  // stability margin 1. Δ0 = 1 makes gain_dominance η_i − 1.
  const UchosmaGains g = gains({1.0, 2.0}, {1.0, 0.5}, 0.5, 1.0, {4.4, 3.0}, {1.0, 1.0});
  const auto r = theorem1_residuals(g, {0.0, 0.25});
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].id, "gain_dominance[1]");
  EXPECT_DOUBLE_EQ(r[0].g, 0.0);  // η_1 = 1: on the bound, does not hold
  EXPECT_DOUBLE_EQ(r[1].g, -0.5);
  EXPECT_EQ(r[2].id, "hurwitz");
  EXPECT_NEAR(r[2].g, 0.25 - 1.0, 1e-12);
  // With the strict margin the bound moves to 1 − strict.
  EXPECT_DOUBLE_EQ(theorem1_residuals(g, {0.01, 0.0})[1].g, 0.5 - 0.99);
  // Δ0 = 1/4, α_2 = 1/2: η_2 Δ0^{1/2} − 1 = 0.25 − 1.
  const UchosmaGains h = gains({1.0, 2.0}, {1.0, 0.5}, 0.5, 0.25, {4.4, 3.0}, {1.0, 1.0});
  EXPECT_DOUBLE_EQ(theorem1_residuals(h)[1].g, 0.5 * 0.5 - 1.0);
}

TEST(Residuals, SuperTwistingClosedFormsAndTheMuScaledBounds) {
  const double Delta = 4.0;  // 2√Δ = 4, 2Δ = 8
  SuperTwistingGains st;
  st.lambda1 = 6.0;
  st.lambda2 = 10.0;
  st.mu1 = 0.5;
  st.mu2 = 1.0;
  const auto r = super_twisting_residuals(st, Delta);
  EXPECT_DOUBLE_EQ(residual(r, "sta_gain_1"), 4.0 / 6.0 - 1.0);
  EXPECT_DOUBLE_EQ(residual(r, "sta_gain_2"), 8.0 / 10.0 - 1.0);
  // μ1 = 1/2: λ1 μ1 = 3 < 2√Δ = 4 and λ2 μ1²/2 = 1.25 < Δ = 4 — both fail.
  EXPECT_DOUBLE_EQ(residual(r, "sta_gain_1_mu"), 8.0 / 6.0 - 1.0);
  EXPECT_DOUBLE_EQ(residual(r, "sta_gain_2_mu"), 32.0 / 10.0 - 1.0);
  // μ1 ≥ 1: the μ-scaled bounds are Theorem 1's.
  st.mu1 = 2.0;
  const auto q = super_twisting_residuals(st, Delta, {0.001, 0.0});
  EXPECT_DOUBLE_EQ(residual(q, "sta_gain_1_mu"), residual(q, "sta_gain_1"));
  EXPECT_DOUBLE_EQ(residual(q, "sta_gain_1"), 1.001 * 4.0 / 6.0 - 1.0);
  // Gains that are not positive never hold (a plain ratio would be negative).
  st.lambda1 = -6.0;
  st.mu1 = 0.0;
  const auto bad = super_twisting_residuals(st, Delta);
  EXPECT_EQ(residual(bad, "sta_gain_1"), std::numeric_limits<double>::infinity());
  EXPECT_EQ(residual(bad, "sta_gain_2_mu"), std::numeric_limits<double>::infinity());
  EXPECT_THROW(super_twisting_residuals(st, -1.0), std::invalid_argument);
  EXPECT_THROW(super_twisting_residuals(st, std::numeric_limits<double>::infinity()), std::invalid_argument);
  // Δ = 0 (an undisturbed plant): every bound is 0, so positive gains hold with residual −1.
  st.lambda1 = 6.0;
  st.mu1 = 0.5;
  const auto zero = super_twisting_residuals(st, 0.0);
  for (const char* id : {"sta_gain_1", "sta_gain_2", "sta_gain_1_mu", "sta_gain_2_mu"})
    EXPECT_EQ(residual(zero, id), -1.0) << id;
  EXPECT_THROW(residual(bad, "hurwitz"), std::out_of_range);
}

TEST(Residuals, AgreeWithTheConditionsChecksComparisons) {
  // The check's verdicts, from the residuals, against its own value > bound figures.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int held = 0, failed = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + trial % 4;
    std::vector<double> k(static_cast<std::size_t>(n)), eta(k.size());
    for (std::size_t i = 0; i < k.size(); ++i) {
      k[i] = 0.1 + 10.0 * U(rng);
      eta[i] = 1.5 * U(rng);
    }
    const double delta0 = 0.05 + 0.95 * U(rng), Delta = 0.1 + 5.0 * U(rng);
    const UchosmaGains g = gains(k, eta, 0.55 + 0.4 * U(rng), delta0, {6.0 * U(rng) + 1e-3, 12.0 * U(rng) + 1e-3},
                                 {0.2 + U(rng), U(rng)});
    const TheoremReport rep = check_theorem1(g, Delta);
    for (const char* id : {"sta_gain_1", "sta_gain_2", "gain_dominance"}) {
      const Condition& c = find(rep, id);
      EXPECT_EQ(c.holds, c.value > c.bound) << id << " trial " << trial;
      (c.holds ? held : failed) += 1;
    }
    const Condition& h = find(rep, "hurwitz");
    EXPECT_EQ(h.holds, h.margin > 0.0) << "trial " << trial;
  }
  EXPECT_GT(held, 100);  // both verdicts occur
  EXPECT_GT(failed, 100);
}

TEST(Residuals, FixedTimeHasTheTwoHurwitzPolynomials) {
  // k = (2, 3): s² + 3s + 2, margin 1; k∞ = (1, 2): s² + 2s + 1, margin 1 (double root).
  ControllerSpec s;
  s.variant = "fixed_time";
  s.params = {{"alpha", {0.8}}, {"k", {2.0, 3.0}}, {"eta", {0.5, 0.5}}, {"lambda", {4.4, 3.0}},
              {"mu", {1.0, 1.0}}, {"k_inf", {1.0, 2.0}}, {"beta", {1.5}}};
  const UchosmaGains g = uchosma_gains_from_spec(s, 2);
  const auto r = nominal_residuals(g, {0.0, 0.5});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].id, "hurwitz_origin");
  EXPECT_NEAR(r[0].g, 0.5 - 1.0, 1e-12);
  EXPECT_EQ(r[1].id, "hurwitz_infinity");
  EXPECT_NEAR(r[1].g, 0.5 - 1.0, 1e-6);  // a double root: the eigenvalues split by ~√ε
  EXPECT_EQ(theorem1_residuals(g).size(), 3u);  // Theorem 1's, whatever the variant
}

}  // namespace
}  // namespace uchosma
