// uchosma-verify's analytic part: the warning for super-twisting gains that meet Theorem 1's
// conditions as printed (λ1 > 2√Δ, λ2 > 2Δ, the μ1 = 1 case) but not the classical conditions on
// the gains the law has, λ1 μ1 > 2√Δ and λ2 μ1²/2 > Δ (conditions_check.cpp). On
// problems/double_integrator.toml, Δ = 1: the bounds are 2√Δ = 2, 2Δ = 2 and Δ = 1.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "uchosma/controllers/registry.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma_verify/conditions_check.hpp"

namespace uchosma::verifier {
namespace {

Problem with_sta(std::vector<double> lambda, std::vector<double> mu) {
  Problem p = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/double_integrator.toml");  // Δ = 1
  p.controllers.at(0).params["lambda"] = std::move(lambda);
  p.controllers.at(0).params["mu"] = std::move(mu);
  return p;
}

std::vector<std::string> mu_warnings(const ConditionsCheck& c) {
  std::vector<std::string> out;
  for (const auto& w : c.warnings)
    if (w.find("mu1") != std::string::npos) out.push_back(w);
  return out;
}

using testing::HasSubstr;

TEST(ConditionsCheck, WarnsWhenTheMuScaledSuperTwistingConditionsFail) {
  // μ1 = 0.5, λ = (3, 3): λ1 μ1 = 1.5 <= 2 and λ2 μ1²/2 = 3 * 0.25 / 2 = 0.375 <= 1.
  const ConditionsCheck c = check_conditions(with_sta({3.0, 3.0}, {0.5, 1.0}));
  EXPECT_TRUE(c.all_hold()) << "Theorem 1 as printed holds: a warning, not a failed condition";
  const auto w = mu_warnings(c);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w[0], HasSubstr("loop 'x'"));
  EXPECT_THAT(w[0], HasSubstr("lambda1 mu1 = 1.5 <= 2 sqrt(Delta) = 2"));
  EXPECT_THAT(w[0], HasSubstr("lambda2 mu1^2/2 = 0.375 <= Delta = 1"));
  // In the JSON of --conditions-only too.
  const nlohmann::json j = to_json(c);
  ASSERT_TRUE(j.contains("warnings"));
  EXPECT_EQ(j["warnings"].size(), c.warnings.size());
}

// An undisturbed plant declares Delta = 0 (problems/README.md): the super-twisting bounds 2√Δ and
// 2Δ are 0, so the conditions hold for positive λ (they used to throw, an exit 2 of the program).
TEST(ConditionsCheck, DeltaZeroIsValidForAnUndisturbedPlant) {
  Problem p = with_sta({3.0, 3.0}, {1.0, 1.0});
  p.disturbance.Delta = 0.0;
  p.disturbance.d = "0";
  const ConditionsCheck c = check_conditions(p);
  EXPECT_TRUE(c.all_hold());
  for (const auto& cond : c.loops.at(0).report->conditions)
    if (cond.id == "sta_gain_1" || cond.id == "sta_gain_2") {
      EXPECT_EQ(cond.bound, 0.0) << cond.id;
      EXPECT_TRUE(cond.holds) << cond.id;
    }
  EXPECT_TRUE(mu_warnings(c).empty());
}

TEST(ConditionsCheck, NamesOnlyTheMuScaledConditionThatFails) {
  // μ1 = 0.9, λ = (3, 2.4): λ1 μ1 = 2.7 > 2 holds; λ2 μ1²/2 = 2.4 * 0.81 / 2 = 0.972 <= 1.
  const auto w = mu_warnings(check_conditions(with_sta({3.0, 2.4}, {0.9, 1.0})));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w[0], HasSubstr("lambda2 mu1^2/2 = 0.972 <= Delta = 1"));
  EXPECT_THAT(w[0], testing::Not(HasSubstr("lambda1 mu1 =")));
}

TEST(ConditionsCheck, NoMuWarningWhenTheyHoldOrTheoremOneAlreadyFails) {
  // μ1 = 1: the classical conditions are Theorem 1's (λ2/2 > Δ ⇔ λ2 > 2Δ).
  EXPECT_TRUE(mu_warnings(check_conditions(with_sta({3.0, 3.0}, {1.0, 1.0}))).empty());
  // μ1 = 2 > 1 only raises the effective gains.
  EXPECT_TRUE(mu_warnings(check_conditions(with_sta({3.0, 2.4}, {2.0, 1.0}))).empty());
  // λ1 = 1.5 < 2: Theorem 1's sta_gain_1 fails and is reported as a condition; no warning.
  const ConditionsCheck c = check_conditions(with_sta({1.5, 3.0}, {0.5, 1.0}));
  EXPECT_FALSE(c.all_hold());
  EXPECT_TRUE(mu_warnings(c).empty());
}

// The verdict: a law no result covers is `not_covered` whatever its reference conditions say;
// only a covered loop's failing condition makes it `fails`.
TEST(ConditionsCheck, VerdictOfALawTheoremOneDoesNotCover) {
  Problem covered = with_sta({3.0, 3.0}, {1.0, 1.0});
  EXPECT_EQ(check_conditions(covered).verdict(), ConditionsVerdict::holds);

  Problem printed = covered;
  printed.controllers.at(0).variant = "printed_4_1";
  const ConditionsCheck c = check_conditions(printed);
  EXPECT_TRUE(c.all_hold()) << "the conditions shown hold";
  EXPECT_EQ(c.verdict(), ConditionsVerdict::not_covered);
  ASSERT_EQ(c.loops.size(), 1u);
  EXPECT_FALSE(c.loops[0].applies());
  EXPECT_THAT(c.uncovered(), HasSubstr("loop x (variant \"printed_4_1\""));
  const nlohmann::json j = to_json(c);
  EXPECT_EQ(j["verdict"], "not_covered");
  EXPECT_EQ(j["applies"], false);
  EXPECT_EQ(j["holds"], true);
  EXPECT_EQ(j["loops"][0]["applies"], false);
  EXPECT_THAT(j["loops"][0]["not_covered"].get<std::string>(), HasSubstr("printed_4_1"));
  const std::string table = format_table(c);
  EXPECT_THAT(table, HasSubstr("NOT COVERED: variant \"printed_4_1\""));
  EXPECT_THAT(table, HasSubstr("verdict: NOT COVERED"));
  EXPECT_THAT(table, testing::Not(HasSubstr("every analytic condition holds")));

  // Failing reference conditions of an uncovered law are not a violation of the theorem.
  Problem printed_failing = with_sta({1.5, 3.0}, {1.0, 1.0});  // λ1 = 1.5 < 2√Δ = 2
  printed_failing.controllers.at(0).variant = "printed_4_2";
  const ConditionsCheck f = check_conditions(printed_failing);
  EXPECT_FALSE(f.all_hold());
  EXPECT_EQ(f.verdict(), ConditionsVerdict::not_covered);
  EXPECT_EQ(f.failing(), "");
  // The same gains under eq. (9): a real failure, named.
  const ConditionsCheck t = check_conditions(with_sta({1.5, 3.0}, {1.0, 1.0}));
  EXPECT_EQ(t.verdict(), ConditionsVerdict::fails);
  EXPECT_EQ(t.failing(), "sta_gain_1 (loop x)");
  EXPECT_EQ(to_json(t)["verdict"], "fails");

  // The printed φ2 is another law too.
  Problem phi2 = covered;
  phi2.controllers.at(0).phi2 = "as_printed";
  EXPECT_EQ(check_conditions(phi2).verdict(), ConditionsVerdict::not_covered);
}

TEST(ConditionsCheck, AKindWithoutConditionsIsNotCovered) {
  Problem p = with_sta({3.0, 3.0}, {1.0, 1.0});
  p.controllers.at(0) = find_controller_kind("linear")->example(2);
  const ConditionsCheck c = check_conditions(p);
  ASSERT_FALSE(c.loops.at(0).report.has_value());
  EXPECT_EQ(c.verdict(), ConditionsVerdict::not_covered);
  EXPECT_THAT(c.uncovered(), HasSubstr("kind 'linear' has no analytic conditions"));
}

// Variant fixed_time (docs/theory.md §13): its own condition ids, covered for n = 2 and not for
// n = 3, where a passing check must not read as "holds".
TEST(ConditionsCheck, FixedTimeVariantIsCoveredForOrderTwoOnly) {
  Problem p = with_sta({3.0, 3.0}, {1.0, 1.0});  // Δ = 1: λ = (3, 3) > (2, 2)
  ControllerSpec& c = p.controllers.at(0);
  c.variant = "fixed_time";
  c.params.erase("delta0");
  c.params["k_inf"] = {1.0, 1.0};
  c.params["beta"] = {4.0 / 3.0};
  const ConditionsCheck two = check_conditions(p);
  ASSERT_EQ(two.loops.size(), 1u);
  EXPECT_TRUE(two.loops[0].applies());
  EXPECT_EQ(two.verdict(), ConditionsVerdict::holds);
  const nlohmann::json j = to_json(two);
  EXPECT_EQ(j["verdict"], "holds");
  EXPECT_THAT(j["result"].get<std::string>(), HasSubstr("§13"));
  EXPECT_EQ(j["conditions"].size(), 8u);
  EXPECT_EQ(j["conditions"][7]["id"], "hurwitz_infinity");
  EXPECT_THAT(format_table(two), HasSubstr("conditions of the fixed-time result of docs/theory.md §13"));
  // k∞ = 0 is the finite-time law: a covered loop whose hurwitz_infinity fails.
  c.params["k_inf"] = {0.0, 0.0};
  const ConditionsCheck zero = check_conditions(p);
  EXPECT_EQ(zero.verdict(), ConditionsVerdict::fails);
  EXPECT_EQ(zero.failing(), "hurwitz_infinity (loop x)");

  Problem three = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/chain3.toml");
  ControllerSpec& c3 = three.controllers.at(0);
  c3.variant = "fixed_time";
  c3.params.erase("delta0");
  c3.params["k"] = {6.0, 11.0, 6.0};
  c3.params["k_inf"] = {6.0, 11.0, 6.0};
  c3.params["beta"] = {1.25};
  const ConditionsCheck t = check_conditions(three);
  EXPECT_TRUE(t.all_hold());
  EXPECT_EQ(t.verdict(), ConditionsVerdict::not_covered);
  EXPECT_THAT(t.uncovered(), HasSubstr("n = 3"));
  EXPECT_THAT(format_table(t), HasSubstr("verdict: NOT COVERED"));
  EXPECT_THAT(format_table(t), testing::Not(HasSubstr("every analytic condition holds")));
}

}  // namespace
}  // namespace uchosma::verifier
