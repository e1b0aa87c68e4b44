// The tuner bounds the quantity the verifier reports: total variation of u per second of
// simulated time (problems/README.md, `[tuning] max_total_variation`), in the objective's
// constraint and in the full-grid scan, checked against single simulations of the tiny problem.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "tuner_test_util.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma_tuner/objective.hpp"
#include "uchosma_tuner/tuner.hpp"

namespace uchosma::tuner {
namespace {

TEST(TotalVariationBound, IsPerSecondOfSimulatedTimeInTheObjectiveAndTheScan) {
  Problem problem = testing::tiny_problem();
  const SimOptions opt = sim_options_from_problem(problem);
  const auto ics = problem.scenario.initial_conditions();
  const ClosedLoop loop = make_closed_loop(problem);
  double rate = 0.0, raw = 0.0;  // the start gains' largest TV/t_end and TV over the ICs
  for (const auto& ic : ics) {
    const SimResult r = simulate(loop, ic, opt);
    ASSERT_GT(r.t_end, 0.0);
    rate = std::max(rate, r.total_variation / r.t_end);
    raw = std::max(raw, r.total_variation);
  }
  ASSERT_GT(rate, 0.0);
  ASSERT_GT(raw, 1.5 * rate);  // the 8 s horizon tells the two quantities apart

  problem.tuning.max_total_variation = 2.0 * rate;  // the start gains use half the bound
  const SearchSpace space = SearchSpace::from_problem(problem);
  SettlingObjective objective(problem, space, ics, opt, 1);
  const std::vector<double> theta = space.start_theta();
  const std::vector<std::string> names = objective.constraint_names();
  const auto at = std::find(names.begin(), names.end(), "total_variation");
  ASSERT_NE(at, names.end());
  const Evaluation ev = objective.evaluate(space.to_unit(theta), false);
  // rate / (2 rate) − 1; raw total variation would give raw / (2 rate) − 1 > −0.25.
  EXPECT_NEAR(ev.constraints[static_cast<std::size_t>(at - names.begin())], -0.5, 1e-6);

  const ScanResult s = scan(objective, theta, ics);
  EXPECT_NEAR(s.max_total_variation_rate, rate, 1e-6 * rate);
}

}  // namespace
}  // namespace uchosma::tuner
