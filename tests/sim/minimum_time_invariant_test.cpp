// The minimum-time bound is a bound: on the shipped problems' grids no simulated run settles
// faster than the bound computed with that run's own peak |u| as the actuator limit (every run
// obeys its own peak, so the bound applies to it whatever the gains and the engine).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "sanitized_build.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma/theory/minimum_time.hpp"

namespace uchosma {
namespace {

void check_grid(const std::string& name, SimulationMethod method, double step) {
  const Problem p = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/" + name + ".toml");
  SimOptions o = sim_options_from_problem(p);
  o.settings.method = method;
  o.settings.step = step;
  const ClosedLoop loop = make_closed_loop(p);
  std::vector<BatchJob> jobs;
  // Under the sanitizers every 7th grid point (the same code, 1/7 of the runs).
  const std::size_t stride = testing::full_or_light<std::size_t>(1, 7);
  const auto ics = p.scenario.initial_conditions();
  for (std::size_t i = 0; i < ics.size(); i += stride) jobs.push_back({ics[i], nullptr});
  const BatchSummary s = simulate_batch(loop, jobs, o, 0);
  double largest = 0.0;
  int settled = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const SimResult& r = s.results[i];
    if (r.status != SimStatus::settled) continue;
    ++settled;
    const std::optional<double> A = p.plant->chain_rate_bound(0, r.peak_u, o.horizon);
    ASSERT_TRUE(A.has_value()) << name;
    const double bound = min_time_to_box(jobs[i].e0, *A, o.eps).time;
    largest = std::max(largest, bound);
    EXPECT_LE(bound, *r.settling_time) << name << " ic " << ::testing::PrintToString(jobs[i].e0);
  }
  EXPECT_GT(settled, static_cast<int>(jobs.size()) / 2) << name;
  EXPECT_GT(largest, 0.05) << name << ": the bound should say something";
}

TEST(MinimumTimeBound, NoRunOnTheRobotArmGridSettlesFaster) {
  check_grid("robot_arm", SimulationMethod::euler, 1e-4);
}

TEST(MinimumTimeBound, NoRunOnTheDoubleIntegratorGridSettlesFaster) {
  check_grid("double_integrator", SimulationMethod::implicit, 1e-3);
}

TEST(MinimumTimeBound, NoRunOnTheChain3GridSettlesFaster) {  // order 3: the switching-time bound
  check_grid("chain3", SimulationMethod::implicit, 1e-3);
}

}  // namespace
}  // namespace uchosma
