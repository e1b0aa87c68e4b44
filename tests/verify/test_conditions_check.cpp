// uchosma-verify's analytic part: the warning for super-twisting gains that meet Theorem 1's
// conditions as printed (λ1 > 2√Δ, λ2 > 2Δ, the μ1 = 1 case) but not the classical conditions on
// the gains the law has, λ1 μ1 > 2√Δ and λ2 μ1²/2 > Δ (conditions_check.cpp). Δ = 0.5 here, so
// the bounds are 2√Δ = 1.41421, 2Δ = 1 and Δ = 0.5.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "uchosma/problem/problem_file.hpp"
#include "uchosma_verify/conditions_check.hpp"

namespace uchosma::verify {
namespace {

Problem with_sta(const std::string& lambda, const std::string& mu) {
  return parse_problem(R"toml(
name = "mu_scaled"
[plant]
kind = "chain"
order = 2
[disturbance]
d = "0.5*sin(t)"
Delta = 0.5
[controller]
kind = "uchosma"
alpha = 0.5
k = [5.0, 6.0]
eta = [0.5, 0.5]
lambda = )toml" + lambda + R"toml(
mu = )toml" + mu + R"toml(
delta0 = 0.5
[scenario]
ics = [[1.0, 0.0]]
horizon = 2.0
[simulation]
step = 1e-3
)toml",
                       "mu_scaled.toml");
}

std::vector<std::string> mu_warnings(const ConditionsCheck& c) {
  std::vector<std::string> out;
  for (const auto& w : c.warnings)
    if (w.find("mu1") != std::string::npos) out.push_back(w);
  return out;
}

using testing::HasSubstr;

TEST(ConditionsCheck, WarnsWhenTheMuScaledSuperTwistingConditionsFail) {
  // μ1 = 0.5: λ1 μ1 = 1 <= 1.41421 and λ2 μ1²/2 = 2.5 * 0.25 / 2 = 0.3125 <= 0.5.
  const ConditionsCheck c = check_conditions(with_sta("[2.0, 2.5]", "[0.5, 1.0]"));
  EXPECT_TRUE(c.all_hold()) << "Theorem 1 as printed holds: a warning, not a failed condition";
  const auto w = mu_warnings(c);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w[0], HasSubstr("loop 'x'"));
  EXPECT_THAT(w[0], HasSubstr("lambda1 mu1 = 1 <= 2 sqrt(Delta) = 1.41421"));
  EXPECT_THAT(w[0], HasSubstr("lambda2 mu1^2/2 = 0.3125 <= Delta = 0.5"));
  // In the JSON of --conditions-only too.
  const nlohmann::json j = to_json(c);
  ASSERT_TRUE(j.contains("warnings"));
  EXPECT_EQ(j["warnings"].size(), c.warnings.size());
}

TEST(ConditionsCheck, NamesOnlyTheMuScaledConditionThatFails) {
  // μ1 = 0.9, λ = (2, 1.2): λ1 μ1 = 1.8 > 1.41421 holds; λ2 μ1²/2 = 1.2 * 0.81 / 2 = 0.486 <= 0.5.
  const auto w = mu_warnings(check_conditions(with_sta("[2.0, 1.2]", "[0.9, 1.0]")));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w[0], HasSubstr("lambda2 mu1^2/2 = 0.486 <= Delta = 0.5"));
  EXPECT_THAT(w[0], testing::Not(HasSubstr("lambda1 mu1 =")));
}

TEST(ConditionsCheck, NoMuWarningWhenTheyHoldOrTheoremOneAlreadyFails) {
  // μ1 = 1: the classical conditions are Theorem 1's (λ2/2 > Δ ⇔ λ2 > 2Δ).
  EXPECT_TRUE(mu_warnings(check_conditions(with_sta("[2.0, 2.5]", "[1.0, 1.0]"))).empty());
  // μ1 = 2 > 1 only raises the effective gains.
  EXPECT_TRUE(mu_warnings(check_conditions(with_sta("[2.0, 1.2]", "[2.0, 1.0]"))).empty());
  // λ1 = 1 < 1.41421: Theorem 1's sta_gain_1 fails and is reported as a condition; no warning.
  const ConditionsCheck c = check_conditions(with_sta("[1.0, 2.5]", "[0.5, 1.0]"));
  EXPECT_FALSE(c.all_hold());
  EXPECT_TRUE(mu_warnings(c).empty());
}

}  // namespace
}  // namespace uchosma::verify
