// The minimum-time bound is a bound: on the shipped problems' grids no simulated run settles
// faster than the bound computed with that run's own peak |u| as the actuator limit (every run
// obeys its own peak, so the bound applies to it whatever the gains and the engine). Plants whose
// rate depends on the state (mass_spring_friction's f(x), pendulum_motor's normal form) get the
// bound through each run's own reachable box (plants/reachable_bound.hpp), which must contain the
// run's recorded states up to the box's horizon T.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "sanitized_build.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/plants/reachable_bound.hpp"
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
    double bound = 0.0;
    if (A) {
      bound = min_time_to_box(jobs[i].e0, *A, o.eps).time;
    } else {  // a reachable box from the run's physical start
      std::vector<double> x0(static_cast<std::size_t>(p.plant->state_dim()));
      if (p.plant->physical_initial_conditions()) x0 = jobs[i].e0;
      else p.plant->state_from_chain(0.0, jobs[i].e0.data(), x0.data());
      const ReachableMinimumTime b = reachable_minimum_time(*p.plant, 0, x0, r.peak_u, o.eps, o.horizon);
      ASSERT_TRUE(b.computed) << name << ": " << b.why;
      bound = b.time;
    }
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

TEST(MinimumTimeBound, NoRunOnTheMassSpringFrictionGridSettlesFaster) {  // f depends on x2
  check_grid("mass_spring_friction", SimulationMethod::implicit, 1e-3);
}

TEST(MinimumTimeBound, NoRunOnThePendulumMotorGridSettlesFaster) {  // state_space, order 3
  check_grid("pendulum_motor", SimulationMethod::implicit, 1e-3);
}

// Every recorded state of a run up to T lies in the box certified for its start, T and its own
// peak |u| (the first-exit argument of docs/theory.md §12, checked on samples).
void check_box_contains_run(const std::string& name, std::size_t ic_index) {
  const Problem p = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/" + name + ".toml");
  SimOptions o = sim_options_from_problem(p);
  o.settings.method = SimulationMethod::implicit;
  o.settings.step = 1e-3;
  o.record_trajectory = true;
  const ClosedLoop loop = make_closed_loop(p);
  const auto ics = p.scenario.initial_conditions();
  ASSERT_LT(ic_index, ics.size());
  const SimResult r = simulate(loop, ics[ic_index], o);
  ASSERT_TRUE(r.trajectory.has_value());
  const Trajectory& tr = *r.trajectory;
  ASSERT_FALSE(tr.x.empty());
  const std::vector<double>& x0 = tr.x.front();
  const ReachableMinimumTime b = reachable_minimum_time(*p.plant, 0, x0, r.peak_u, o.eps, o.horizon);
  ASSERT_TRUE(b.computed) << b.why;
  ASSERT_GT(b.T, 0.0) << name << " from " << ::testing::PrintToString(x0);
  int checked = 0;
  for (std::size_t k = 0; k < tr.t.size() && tr.t[k] <= b.T; ++k, ++checked)
    for (std::size_t j = 0; j < x0.size(); ++j) {
      EXPECT_GE(tr.x[k][j], b.box[j].lo) << name << " t " << tr.t[k] << " x" << j + 1;
      EXPECT_LE(tr.x[k][j], b.box[j].hi) << name << " t " << tr.t[k] << " x" << j + 1;
    }
  EXPECT_GT(checked, 10) << name;
  // And the bound is no more than the run's own settling time.
  if (r.status == SimStatus::settled) {
    EXPECT_LE(b.time, *r.settling_time);
  }
}

TEST(MinimumTimeBound, TheReachableBoxContainsTheMassSpringFrictionRuns) {
  for (std::size_t i : {0u, 4u, 24u}) check_box_contains_run("mass_spring_friction", i);  // corners
}

TEST(MinimumTimeBound, TheReachableBoxContainsThePendulumMotorRuns) {
  for (std::size_t i : {0u, 8u, 26u}) check_box_contains_run("pendulum_motor", i);  // corners
}

TEST(MinimumTimeBound, NoRunOnTheChain3GridSettlesFaster) {  // order 3: the switching-time bound
  check_grid("chain3", SimulationMethod::implicit, 1e-3);
}

}  // namespace
}  // namespace uchosma
