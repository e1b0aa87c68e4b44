// The gap to any controller (gap.hpp) on problems/chain3.toml, a loop of order 3: computed with
// the order-3 switching-time bound, which says more than the order-2 bound of (e2, e3) alone.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "uchosma/plants/plant.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/theory/minimum_time.hpp"
#include "uchosma_tuner/gap.hpp"

namespace uchosma::tuner {
namespace {

TEST(MinimumTimeGap, OrderThreeIsComputedWithTheSwitchingTimeBound) {
  const Problem p = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/chain3.toml");
  const std::vector<std::vector<double>> ics = p.scenario.initial_conditions();
  ASSERT_EQ(ics.size(), 125u);
  const MinimumTimeGap g = minimum_time_gap(p, 200.0, ics, ics[7]);
  ASSERT_TRUE(g.computed) << g.why;
  ASSERT_EQ(g.methods.size(), 1u);
  EXPECT_EQ(g.methods[0], describe(MinimumTimeMethod::switching_times));
  EXPECT_EQ(g.fallbacks, 0);
  // A = sup|g| (u_max + sup|d|) for f = 0, g = 1, d = 0.2 sin t: at least 200.2.
  ASSERT_EQ(g.rate_bounds.size(), 1u);
  EXPECT_GE(g.rate_bounds[0], 200.2);
  EXPECT_LT(g.rate_bounds[0], 200.2 * 1.01);
  // Order 3 beats the order-2 sub-chain's bound where the box's corners are hardest.
  const double A = g.rate_bounds[0], eps = p.scenario.eps;
  double order2 = 0.0;
  for (const auto& ic : ics) order2 = std::max(order2, min_time_to_box({ic[1], ic[2]}, A, eps).time);
  EXPECT_GT(g.over_scenario, 1.5 * order2);
  EXPECT_EQ(g.hardest_ic.size(), 3u);
  EXPECT_GT(g.at_worst_ic, 0.0);
  EXPECT_LE(g.at_worst_ic, g.over_scenario);
  const nlohmann::json j = to_json(g);
  EXPECT_EQ(j["methods"][0], describe(MinimumTimeMethod::switching_times));
}

// mass_spring_friction (f depends on x2) and pendulum_motor (state_space, physical starts): the
// bound through each start's reachable box, largest over the grid starts; and the car, whose
// equations have no interval form, says so.
TEST(MinimumTimeGap, StateDependentPlantsGetTheReachableBoxBound) {
  for (const char* name : {"mass_spring_friction", "pendulum_motor"}) {
    const Problem p = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/" + name + ".toml");
    const std::vector<std::vector<double>> ics = p.scenario.initial_conditions();
    const MinimumTimeGap g = minimum_time_gap(p, p.tuning.u_max, ics, ics.front());
    ASSERT_TRUE(g.computed) << name << ": " << g.why;
    ASSERT_EQ(g.rate_sources.size(), 1u);
    EXPECT_EQ(g.rate_sources[0], "reachable box");
    ASSERT_EQ(g.reachable_at_hardest_ic.size(), 1u);
    const ReachableMinimumTime& h = g.reachable_at_hardest_ic[0];
    EXPECT_EQ(h.time, g.over_scenario);
    EXPECT_LE(h.time, h.T);
    EXPECT_EQ(g.rate_bounds[0], h.A);
    // |e_n'| can reach at least the actuator's authority u_max |g| minus the drift at the start.
    EXPECT_GT(h.A, 0.5 * p.tuning.u_max) << name;
    EXPECT_GT(g.over_scenario, 0.05) << name;
    EXPECT_LE(g.at_worst_ic, g.over_scenario);
    const nlohmann::json j = to_json(g);
    EXPECT_EQ(j["rate_sources"][0], "reachable box");
    EXPECT_EQ(j["reachable_at_hardest_ic"][0]["box"].size(), p.plant->state_dim());
  }
  const Problem car = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/car.toml");
  const std::vector<std::vector<double>> ics = car.scenario.initial_conditions();
  const MinimumTimeGap g = minimum_time_gap(car, 10.0, ics, ics.front());
  EXPECT_FALSE(g.computed);
  EXPECT_NE(g.why.find("no interval form"), std::string::npos) << g.why;
}

}  // namespace
}  // namespace uchosma::tuner
