// The gap to any controller (uchosma_verify/minimum_time_gap.hpp) on problems/chain3.toml, a loop
// of order 3: computed with the order-3 switching-time bound, which says more than the order-2
// bound of (e2, e3) alone.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sanitized_build.hpp"
#include "uchosma/plants/plant.hpp"
#include "uchosma/plants/reachable_bound.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma/theory/minimum_time.hpp"
#include "uchosma_verify/minimum_time_gap.hpp"

namespace uchosma::verifier {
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

// mass_spring_friction (f depends on x2), pendulum_motor (state_space, physical starts), the car
// and the helicopter's pitch loop (their model templates over intervals): the bound through each
// start's reachable box, largest over the grid starts.
TEST(MinimumTimeGap, StateDependentPlantsGetTheReachableBoxBound) {
  for (const char* name : {"mass_spring_friction", "pendulum_motor", "car", "helicopter_pitch"}) {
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
    EXPECT_GT(g.over_scenario, 0.02) << name;
    EXPECT_LE(g.at_worst_ic, g.over_scenario);
    const nlohmann::json j = to_json(g);
    EXPECT_EQ(j["rate_sources"][0], "reachable box");
    EXPECT_EQ(j["reachable_at_hardest_ic"][0]["box"].size(), p.plant->state_dim());
    // The starts run in parallel and are reduced in order: the same bound on two threads.
    EXPECT_EQ(to_json(minimum_time_gap(p, p.tuning.u_max, ics, ics.front(), 2)).dump(), j.dump()) << name;
  }
}

// No box around the start beats the rate at the start itself, so the bound is at most the chain
// bound with that rate, computed here by hand from the equations (car.hpp, helicopter.hpp):
//   car at the paper's start x = 0 (e = (−5, −5, 0)): cos ψ = 1, sin ψ = 0, ω = 0, A = 1, so
//     f = −V³ G^(3) = 10³ · a w³ = 1.25 and g1 = V A V/L = 20; e3' = f + g1 u + d with
//     d = 2 + 0.2 sin t ≤ 2.2: sup = 1.25 + 20 · 8.2 + 2.2;
//   helicopter at x = (0.3, 0, 0.3, 0): x2' = (G cos 0.3 + K_pp V_p + K_py V_y) / J_p with
//     G = (M_y d2 − M_p d1) g: sup = (G cos 0.3 + (K_pp + K_py) u_max) / J_p.
TEST(MinimumTimeGap, TheReachableBoundIsAtMostTheChainBoundWithTheRateAtTheStart) {
  const double G = (0.667 * 0.186 - 0.633 * 0.186) * 9.8;
  const struct {
    const char* name;
    std::vector<double> start, e;  // the problem's start (chain coordinates), the loop's part
    double A;
  } cases[] = {{"car", {-5.0, -5.0, 0.0}, {-5.0, -5.0, 0.0}, 1.25 + 20.0 * 8.2 + 2.2},
               {"helicopter_pitch", {0.3, 0.0, 0.3, 0.0}, {0.3, 0.0},
                (G * std::cos(0.3) + (0.204 + 0.0068) * 4.7167) / 0.0384}};
  for (const auto& c : cases) {
    const Problem p = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/" + c.name + ".toml");
    std::vector<double> x(4);
    p.plant->state_from_chain(0.0, c.start.data(), x.data());
    const ReachableMinimumTime r =
        reachable_minimum_time(*p.plant, 0, x, p.tuning.u_max, p.scenario.eps, p.scenario.horizon);
    ASSERT_TRUE(r.computed) << c.name << ": " << r.why;
    EXPECT_GE(r.A, c.A * (1 - 1e-9)) << c.name;  // the box holds the start
    const double at_start = min_time_to_box(c.e, c.A, p.scenario.eps).time;
    EXPECT_LE(r.time, at_start * (1 + 1e-9)) << c.name;
    EXPECT_GT(r.time, 0.0) << c.name;
    RecordProperty(std::string(c.name) + "_bound_and_at_start", std::to_string(r.time) + " " + std::to_string(at_start));
  }
}


// Order 4 (docs/theory.md §12, "Any order"): at the reported starts the whole chain's
// support-function bound, which says more than the last three coordinates' bound, and which no
// simulated run beats: a linear law with a quadruple pole at −1 from the box's corners, each
// start's bound computed with that run's own peak |u|.
TEST(MinimumTimeGap, OrderFourGetsTheWholeChainsBoundAndNoRunBeatsIt) {
  const Problem p = parse_problem(R"toml(
name = "chain4"
[plant]
kind = "chain"
order = 4
[controller]
kind = "linear"
k = [1.0, 4.0, 6.0, 4.0]
[scenario]
ic_box = [[-1.0, 1.0], [-1.0, 1.0], [-1.0, 1.0], [-1.0, 1.0]]
grid = [2, 2, 2, 2]
horizon = 30.0
eps = 1e-2
[simulation]
method = "euler"
step = 1e-3
)toml",
                                  "chain4.toml");
  const ClosedLoop loop = make_closed_loop(p);
  const SimOptions opt = sim_options_from_problem(p);
  const std::vector<std::vector<double>> ics = p.scenario.initial_conditions();
  ASSERT_EQ(ics.size(), 16u);
  const std::size_t runs = uchosma::testing::full_or_light<std::size_t>(16, 4);
  for (std::size_t i = 0; i < runs; ++i) {
    const SimResult r = simulate(loop, ics[i], opt);
    ASSERT_EQ(r.status, SimStatus::settled) << i;
    const MinimumTimeGap g = minimum_time_gap(p, r.peak_u, {ics[i]}, ics[i]);
    ASSERT_TRUE(g.computed) << g.why;
    ASSERT_EQ(g.methods.size(), 1u);
    EXPECT_EQ(g.methods[0], describe(MinimumTimeMethod::support_function)) << i;
    EXPECT_LE(g.at_worst_ic, *r.settling_time) << i;
    EXPECT_EQ(g.at_worst_ic, g.over_scenario);
    const double sub_chain = min_time_to_box(ics[i], g.rate_bounds[0], p.scenario.eps).time;
    EXPECT_GT(g.at_worst_ic, 1.05 * sub_chain) << i;
  }
}

}  // namespace
}  // namespace uchosma::verifier
