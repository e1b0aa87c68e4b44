// The batch engine's lockstep blocks (several trajectories per thread advanced one grid point at
// a time, sharing the time-only terms) give every job exactly the result of a lone simulate():
// same status, steps, settling time and metrics to the bit, for euler and implicit, for any
// thread count, with jobs that diverge early or throw in the middle of a block.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "shipped_problems.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"

namespace uchosma {
namespace {

using testing::shipped;


class LockstepBatch : public ::testing::TestWithParam<SimulationMethod> {};

TEST_P(LockstepBatch, EveryJobEqualsALoneRunForAnyThreadCount) {
  for (const std::string name : {"robot_arm", "car"}) {
    const Problem p = shipped(name);
    const ClosedLoop loop = make_closed_loop(p);
    SimOptions o = sim_options_from_problem(p);
    o.settings.method = GetParam();
    o.settings.step = 1e-3;
    o.horizon = 1.5;
    o.divergence_limit = 150.0;  // the arm's largest starts cross it: lanes that end early
    std::vector<BatchJob> jobs;
    const auto& box = p.scenario.ic_box;
    for (int i = 0; i < 37; ++i) {  // not a multiple of the block size
      std::vector<double> ic;
      for (std::size_t d = 0; d < box.size(); ++d) {
        const double f = std::fmod(0.37 * (i + 1) * (d + 1.3), 1.0);
        ic.push_back(box[d].first + (box[d].second - box[d].first) * f);
      }
      jobs.push_back({ic, nullptr});
    }
    for (int threads : {1, 2, 3}) {
      const BatchSummary s = simulate_batch(loop, jobs, o, threads);
      ASSERT_EQ(s.results.size(), jobs.size());
      for (std::size_t i = 0; i < jobs.size(); ++i)
        testing::expect_same_results(s.results[i], simulate(loop, jobs[i].e0, o),
                    name + " job " + std::to_string(i) + " threads " + std::to_string(threads));
    }
  }
}

TEST_P(LockstepBatch, AJobThatThrowsInABlockRethrowsAfterTheOthersRan) {
  const Problem p = shipped("robot_arm");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sim_options_from_problem(p);
  o.settings.method = GetParam();
  o.settings.step = 1e-3;
  o.horizon = 0.2;
  std::vector<BatchJob> jobs(20, BatchJob{{1.0, -2.0}, nullptr});
  jobs[5].e0 = {1.0};                // wrong length: std::invalid_argument
  jobs[9].e0 = {NAN, 0.0};           // not finite
  try {
    simulate_batch(loop, jobs, o, 1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("has 1 entries"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, LockstepBatch,
                         ::testing::Values(SimulationMethod::euler, SimulationMethod::implicit),
                         [](const auto& info) {
                           return info.param == SimulationMethod::euler ? std::string("euler")
                                                                        : std::string("implicit");
                         });

}  // namespace
}  // namespace uchosma
