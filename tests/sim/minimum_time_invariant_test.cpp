// The minimum-time bound is a bound: on the shipped problems' grids no simulated run settles
// faster than the bound computed with that run's own peak |u| as the actuator limit (every run
// obeys its own peak, so the bound applies to it whatever the gains and the engine). Plants whose
// rate depends on the state (mass_spring_friction's f(x), pendulum_motor's normal form) get the
// bound through each run's own reachable box (plants/reachable_bound.hpp), which must contain the
// run's recorded states up to the box's horizon T; so do the car and the helicopter, whose boxes
// come from their model templates over intervals.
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

void check_grid(const std::string& name, SimulationMethod method, double step, double says_something = 0.05) {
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
  // The bound assumes |u_j| <= u_max for every input: where the metrics measure some loops only
  // (helicopter_pitch), each run's peak over every input comes from the same run measuring all.
  SimOptions every_input = o;
  every_input.measured_loops.clear();
  const BatchSummary all = o.measured_loops.empty() ? s : simulate_batch(loop, jobs, every_input, 0);
  const auto loops = p.plant->loops();
  std::vector<int> measured = o.measured_loops;
  if (measured.empty())
    for (std::size_t l = 0; l < loops.size(); ++l) measured.push_back(static_cast<int>(l));
  double largest = 0.0;
  int settled = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const SimResult& r = s.results[i];
    if (r.status != SimStatus::settled) continue;
    ++settled;
    const double u = all.results[i].peak_u;
    ASSERT_GE(u, r.peak_u) << name;
    double bound = 0.0;  // the measured loop that needs longest decides (its settling is in r's)
    for (int l : measured) {
      const std::optional<double> A = p.plant->chain_rate_bound(l, u, o.horizon);
      if (A) {
        int offset = 0;
        for (int k = 0; k < l; ++k) offset += loops[static_cast<std::size_t>(k)].order;
        const std::vector<double> e(jobs[i].e0.begin() + offset,
                                    jobs[i].e0.begin() + offset + loops[static_cast<std::size_t>(l)].order);
        bound = std::max(bound, min_time_to_box(e, *A, o.eps).time);
      } else {  // a reachable box from the run's physical start
        std::vector<double> x0(static_cast<std::size_t>(p.plant->state_dim()));
        if (p.plant->physical_initial_conditions()) x0 = jobs[i].e0;
        else p.plant->state_from_chain(0.0, jobs[i].e0.data(), x0.data());
        const ReachableMinimumTime b = reachable_minimum_time(*p.plant, l, x0, u, o.eps, o.horizon);
        ASSERT_TRUE(b.computed) << name << ": " << b.why;
        bound = std::max(bound, b.time);
      }
    }
    largest = std::max(largest, bound);
    EXPECT_LE(bound, *r.settling_time) << name << " ic " << ::testing::PrintToString(jobs[i].e0);
  }
  EXPECT_GT(settled, static_cast<int>(jobs.size()) / 2) << name;
  EXPECT_GT(largest, says_something) << name << ": the bound should say something";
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

// The car and the helicopter: reachable boxes through their model templates over intervals
// (Plant::box_rates; docs/theory.md §12, "The car and the helicopter"). helicopter_pitch measures
// the pitch loop only; helicopter both loops (the longer bound decides).
TEST(MinimumTimeBound, NoRunOnTheCarGridSettlesFaster) {
  check_grid("car", SimulationMethod::implicit, 1e-4);  // the problem's step: at 5e-4 fewer than half settle
}

TEST(MinimumTimeBound, NoRunOnTheHelicopterGridsSettlesFaster) {
  check_grid("helicopter_pitch", SimulationMethod::implicit, 1e-3, 0.03);
  check_grid("helicopter", SimulationMethod::implicit, 1e-3, 0.03);
}

TEST(MinimumTimeBound, TheReachableBoxContainsTheCarAndHelicopterRuns) {
  for (std::size_t i : {0u, 31u, 124u, 125u}) check_box_contains_run("car", i);  // corners, inside, the paper's start
  for (std::size_t i : {0u, 13u, 80u, 81u}) check_box_contains_run("helicopter", i);  // corners, inside, the explicit start
}

TEST(MinimumTimeBound, NoRunOnTheChain3GridSettlesFaster) {  // order 3: the switching-time bound
  check_grid("chain3", SimulationMethod::implicit, 1e-3);
}

}  // namespace
}  // namespace uchosma
