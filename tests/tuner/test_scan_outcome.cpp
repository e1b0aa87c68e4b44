// The tuner's full-grid scan names its worst initial condition by the verifier's outcome order
// (README.md "Verifying by simulation", item 2): the most severe status (diverged > work_limit >
// not_settled > settled), settled ones by the later settling time, ties to the first IC — not
// by the objective's cost c_j, which also ranks unsettled runs by their ITAE.
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "tuner_test_util.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma_tuner/objective.hpp"
#include "uchosma_tuner/tuner.hpp"

namespace uchosma::tuner {
namespace {

TEST(ScanOutcome, WorstIcIsTheFirstOfTheMostSevereStatus) {
  Problem problem = testing::tiny_problem();
  problem.scenario.horizon = 2.5;  // too short for the start gains from most of the box
  const SimOptions opt = sim_options_from_problem(problem);
  const auto ics = problem.scenario.initial_conditions();
  const ClosedLoop loop = make_closed_loop(problem);
  const std::map<SimStatus, int> rank = {{SimStatus::settled, 0}, {SimStatus::not_settled, 1},
                                         {SimStatus::work_limit, 2}, {SimStatus::diverged, 3}};
  int expected = -1, top = -1, unsettled = 0, by_cost = -1;
  double latest = 0.0, max_cost = -1.0;
  for (std::size_t i = 0; i < ics.size(); ++i) {
    const SimResult r = simulate(loop, ics[i], opt);
    const int k = rank.at(r.status);
    const double ts = r.settling_time.value_or(0.0);
    if (k > top || (k == 0 && top == 0 && ts > latest)) top = k, latest = ts, expected = static_cast<int>(i);
    if (r.status != SimStatus::settled) ++unsettled;
    const double c = job_cost(r, opt.horizon);
    if (c > max_cost) max_cost = c, by_cost = static_cast<int>(i);
  }
  ASSERT_GE(unsettled, 2);  // several unsettled ICs: the order among them matters
  // The premise: here the cost order (largest c_j) would name another IC than the outcome order.
  ASSERT_NE(by_cost, expected) << "the scenario no longer tells the two orders apart";
  const SearchSpace space = SearchSpace::from_problem(problem);
  SettlingObjective objective(problem, space, ics, opt, 1);
  const ScanResult s = scan(objective, space.start_theta(), ics);
  EXPECT_EQ(s.worst_index, expected);
  EXPECT_EQ(s.settled_fraction, static_cast<double>(static_cast<int>(ics.size()) - unsettled) / ics.size());
}

}  // namespace
}  // namespace uchosma::tuner
