// The verifier's sup |dF/dt| over the whole scenario (ScenarioRate, report.json's Delta.scenario)
// against closed forms, and its warning with the super-twisting conditions recomputed at the
// observed value when the declared Δ is below it (and not otherwise).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../sanitized_build.hpp"
#include "scenario_only.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma_verify/verifier.hpp"

namespace uchosma::verifier {
namespace {

// problems/robot_arm.toml: with the exact linearisation F = d = 2 + 4 sin(t/2) + 0.6 sin(10 t),
// so dF/dt = 2 cos(t/2) + 6 cos(10 t), whose sup 2 + 6 = 8 (the file's Δ) is attained at t = 0
// only, the first grid point of every run: the observed value is 8 up to rounding, at t = 0.
TEST(ScenarioRate, RobotArmObservesItsClosedFormDelta) {
  Problem p = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/robot_arm.toml");
  p.scenario.grid = {3, 3};
  p.scenario.horizon = testing::full_or_light(2.0, 0.5);
  p.simulation.step = 1e-3;
  const VerificationResult r = verify_problem(p, scenario_only());
  const ScenarioRate& s = r.delta_scenario;
  ASSERT_TRUE(s.observed.has_value()) << s.unavailable;
  EXPECT_NEAR(*s.observed, 8.0, 1e-12);
  EXPECT_EQ(s.t, 0.0);
  EXPECT_EQ(s.source, "grid");
  EXPECT_EQ(s.runs, 9 + 2 + static_cast<int>(r.worst_case.adversarial.size()));
  EXPECT_FALSE(s.too_small());
  EXPECT_TRUE(s.sta_gain_observed.empty());
  const nlohmann::json j = to_json(r);
  EXPECT_NEAR(j["Delta"]["scenario"]["observed"].get<double>(), 8.0, 1e-12);
  EXPECT_EQ(j["Delta"]["scenario"]["declared"].get<double>(), 8.0);
  EXPECT_NE(format_summary(r).find("observed over the scenario 8"), std::string::npos) << format_summary(r);
}

Problem chain(const std::string& Delta) {
  return parse_problem(R"toml(
name = "rate"
[plant]
kind = "chain"
order = 2
[disturbance]
d = "2*sin(3*t)"
Delta = )toml" + Delta + R"toml(
[controller]
kind = "uchosma"
alpha = 0.5
k = [5.0, 6.0]
eta = [0.5, 0.5]
lambda = [6.0, 11.0]
mu = [1.0, 1.0]
delta0 = 0.5
[scenario]
ic_box = [[-1.0, 1.0], [-1.0, 1.0]]
grid = [2, 2]
horizon = 3.0
eps = 1e-3
[simulation]
method = "implicit"
step = 1e-3
)toml",
                       "rate.toml");
}

// d = 2 sin 3t on a chain with f = 0, g = 1: F = d, dF/dt = 6 cos 3t, sup 6 at t = 0. Declared
// Δ = 5 is too small: warned, and Lemma 1's conditions at Δ = 6 give sta_gain_1: λ1 = 6 > 2√6
// (holds), sta_gain_2: λ2 = 11 < 2·6 = 12 (fails, though 11 > 2·5 holds at the declared value).
TEST(ScenarioRate, WarnsAndRecomputesWhenTheDeclaredDeltaIsTooSmall) {
  const VerificationResult r = verify_problem(chain("5.0"), scenario_only());
  const ScenarioRate& s = r.delta_scenario;
  ASSERT_TRUE(s.observed.has_value()) << s.unavailable;
  EXPECT_NEAR(*s.observed, 6.0, 1e-12);
  EXPECT_TRUE(s.too_small());
  ASSERT_EQ(s.sta_gain_observed.size(), 1u);
  const auto& conds = s.sta_gain_observed[0].second;
  ASSERT_EQ(conds.size(), 2u);
  EXPECT_EQ(conds[0].id, "sta_gain_1");
  EXPECT_TRUE(conds[0].holds);
  EXPECT_NEAR(conds[0].bound, 2 * std::sqrt(6.0), 1e-9);
  EXPECT_EQ(conds[1].id, "sta_gain_2");
  EXPECT_FALSE(conds[1].holds);
  EXPECT_NEAR(conds[1].bound, 12.0, 1e-9);
  bool warned = false;
  for (const auto& w : r.conditions.warnings)
    warned = warned || (w.find("observed over the scenario") != std::string::npos &&
                        w.find("these fail: sta_gain_2 (loop x") != std::string::npos);
  EXPECT_TRUE(warned);
  EXPECT_NE(format_summary(r).find("WARNING: declared Delta is too small"), std::string::npos);
  EXPECT_TRUE(to_json(r)["Delta"]["scenario"]["too_small"].get<bool>());

  const VerificationResult ok = verify_problem(chain("6.5"), scenario_only());
  EXPECT_FALSE(ok.delta_scenario.too_small());
  EXPECT_TRUE(ok.delta_scenario.sta_gain_observed.empty());
  for (const auto& w : ok.conditions.warnings) EXPECT_EQ(w.find("observed over the scenario"), std::string::npos) << w;
}

// Delta = "estimate" with Delta_margin = 2: Δ = 2 × 6 = 12, which the conditions use (sta_gain_2:
// λ2 = 11 < 2·12 fails), and the report says it was estimated.
TEST(ScenarioRate, EstimateUsesTheObservedSupTimesTheMargin) {
  Problem p = chain("\"estimate\"\nDelta_margin = 2.0");
  ASSERT_TRUE(p.disturbance.Delta_estimate);
  EXPECT_EQ(p.disturbance.Delta_margin, 2.0);
  const VerificationResult r = verify_problem(p, scenario_only());
  const ScenarioRate& s = r.delta_scenario;
  ASSERT_TRUE(s.observed.has_value()) << s.unavailable;
  EXPECT_TRUE(s.estimated);
  EXPECT_NEAR(*s.observed, 6.0, 1e-12);
  EXPECT_NEAR(s.declared, 12.0, 1e-11);
  EXPECT_FALSE(s.too_small());
  EXPECT_NEAR(r.conditions.delta.declared, 12.0, 1e-11);
  bool sta2 = false;
  for (const auto& c : r.conditions.loops.at(0).report->conditions)
    if (c.id == "sta_gain_2") {
      sta2 = true;
      EXPECT_FALSE(c.holds);
      EXPECT_NEAR(c.bound, 24.0, 1e-9);
    }
  EXPECT_TRUE(sta2);
  const nlohmann::json j = to_json(r)["Delta"]["scenario"];
  EXPECT_TRUE(j["estimated"].get<bool>());
  EXPECT_EQ(j["margin"].get<double>(), 2.0);
  EXPECT_NE(format_summary(r).find("estimated (observed x 2)"), std::string::npos) << format_summary(r);
}

// The sampled method observes the rate too (on either engine): dF/dt = 6 cos 3t does not depend
// on the state, so the sup is 6 at t = 0 whatever the method, and the estimate is 2 × 6 again.
TEST(ScenarioRate, TheSampledMethodObservesTheSameRate) {
  Problem p = chain("\"estimate\"\nDelta_margin = 2.0");
  p.simulation.method = SimulationMethod::sampled;
  p.simulation.sample_period = 1e-3;
  const VerificationResult r = verify_problem(p, scenario_only());
  // The scalar sampled engine, or the vector engine's sampled lanes where the CPU runs them.
  const SimEngine engine = r.worst_case.worst.result.engine;
  ASSERT_TRUE(engine == SimEngine::sampled || engine == SimEngine::vector_lanes) << to_string(engine);
  const ScenarioRate& s = r.delta_scenario;
  ASSERT_TRUE(s.observed.has_value()) << s.unavailable;
  EXPECT_NEAR(*s.observed, 6.0, 1e-12);
  EXPECT_EQ(s.t, 0.0);
  EXPECT_NEAR(s.declared, 12.0, 1e-11);
}

TEST(ScenarioRate, APlantWithoutAFormSaysWhy) {
  Problem p = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/helicopter.toml");
  p.scenario.grid = std::vector<int>(p.scenario.grid.size(), 2);
  p.scenario.horizon = 0.5;
  p.scenario.ics.clear();
  VerifyOptions o = scenario_only();
  o.adversarial = false;
  const VerificationResult r = verify_problem(p, o);
  EXPECT_FALSE(r.delta_scenario.observed.has_value());
  EXPECT_NE(r.delta_scenario.unavailable.find("chain inputs"), std::string::npos);
  EXPECT_TRUE(to_json(r)["Delta"]["scenario"]["observed"].is_null());
}

}  // namespace
}  // namespace uchosma::verifier
