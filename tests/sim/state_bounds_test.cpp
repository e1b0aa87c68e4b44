// SimResult::state_bounds (sup |x_j| before and in the last quarter of the horizon) on every
// engine, against the same sup taken from the trajectory recorded at every step; a batch equals
// its lone runs; a state_space plant's internal dynamics z' = a z + y, whose growth after y has
// settled is the closed form e^{a t} (so the late/early ratio is e^{a T/4}); and the lumped rate
// on the sampled engine (the robot arm's closed form |dF/dt|(0) = 8).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../internal_dynamics_problem.hpp"
#include "../sanitized_build.hpp"
#include "sim/simd_cpu.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"

namespace uchosma {
namespace {

Problem internal_problem(const std::string& a) { return testing::internal_dynamics_problem(a); }

/// The sups of the recorded trajectory (every step), split as the tracker splits them.
void sups_of_trajectory(const SimResult& r, double late_from, std::vector<double>* early, std::vector<double>* late,
                        std::vector<double>* lo, std::vector<double>* hi) {
  const Trajectory& tr = *r.trajectory;
  const std::size_t n = tr.x.front().size();
  early->assign(n, 0.0);
  late->assign(n, 0.0);
  lo->assign(n, INFINITY);
  hi->assign(n, -INFINITY);
  for (std::size_t k = 0; k < tr.t.size(); ++k)
    for (std::size_t j = 0; j < n; ++j) {
      double& s = tr.t[k] < late_from ? (*early)[j] : (*late)[j];
      s = std::max(s, std::abs(tr.x[k][j]));
      (*lo)[j] = std::min((*lo)[j], tr.x[k][j]);
      (*hi)[j] = std::max((*hi)[j], tr.x[k][j]);
    }
}

void expect_bounds_match_trajectory(const ClosedLoop& loop, const std::vector<double>& ic, SimOptions o,
                                    SimEngine engine) {
  o.state_bounds = true;
  o.record_trajectory = true;
  o.output_rate = 0.0;  // every step
  const SimResult r = simulate(loop, ic, o);
  ASSERT_EQ(r.engine, engine);
  ASSERT_TRUE(r.status == SimStatus::settled || r.status == SimStatus::not_settled) << r.message;  // to T
  ASSERT_TRUE(r.state_bounds.has_value());
  const StateBounds& b = *r.state_bounds;
  EXPECT_EQ(b.late_from, 0.75 * o.horizon);
  EXPECT_TRUE(b.reached_late);
  std::vector<double> early, late, lo, hi;
  sups_of_trajectory(r, b.late_from, &early, &late, &lo, &hi);
  EXPECT_EQ(b.sup_early, early);
  EXPECT_EQ(b.sup_late, late);
  EXPECT_EQ(b.min, lo);
  EXPECT_EQ(b.max, hi);
  // The initial state is one of the points before late_from.
  for (std::size_t j = 0; j < early.size(); ++j) EXPECT_GE(b.sup_early[j], std::abs(r.trajectory->x[0][j]));
}

TEST(StateBounds, EveryScalarEngineTracksTheTrajectorysSups) {
  const Problem p = internal_problem("-1");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sim_options_from_problem(p);
  o.horizon = testing::full_or_light(4.0, 2.0);
  o.vector_lanes = false;
  const std::vector<double> ic{0.5, -0.2, 0.8};
  for (SimulationMethod m : {SimulationMethod::euler, SimulationMethod::implicit}) {
    o.settings.method = m;
    expect_bounds_match_trajectory(loop, ic, o, SimEngine::scalar_fixed_step);
  }
  o.settings.method = SimulationMethod::sampled;
  o.settings.sample_period = 1e-3;
  expect_bounds_match_trajectory(loop, ic, o, SimEngine::sampled);
}

TEST(StateBounds, TheVectorEngineTracksTheTrajectorysSups) {
  if (!testing::cpu_runs_simd()) GTEST_SKIP() << "this build or CPU has no vector engine";
  const Problem p = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/robot_arm.toml");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sim_options_from_problem(p);
  o.horizon = testing::full_or_light(3.0, 1.5);
  o.settings.step = 1e-4;
  for (SimulationMethod m : {SimulationMethod::euler, SimulationMethod::implicit}) {
    o.settings.method = m;
    expect_bounds_match_trajectory(loop, {0.8, -0.5}, o, SimEngine::vector_lanes);
  }
}

TEST(StateBounds, ABatchEqualsItsLoneRuns) {
  const Problem p = internal_problem("0.5");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sim_options_from_problem(p);
  o.horizon = testing::full_or_light(4.0, 2.0);
  o.state_bounds = true;
  std::vector<BatchJob> jobs;
  for (double y : {-0.5, 0.5})
    for (double z : {0.5, 1.0}) jobs.push_back({{y, 0.1, z}, nullptr});
  const BatchSummary s = simulate_batch(loop, jobs, o, 2);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const SimResult lone = simulate(loop, jobs[i].e0, o);
    ASSERT_TRUE(s.results[i].state_bounds && lone.state_bounds);
    EXPECT_EQ(s.results[i].state_bounds->sup_early, lone.state_bounds->sup_early);
    EXPECT_EQ(s.results[i].state_bounds->sup_late, lone.state_bounds->sup_late);
    EXPECT_EQ(s.results[i].state_bounds->min, lone.state_bounds->min);
    EXPECT_EQ(s.results[i].state_bounds->max, lone.state_bounds->max);
  }
}

// Once y has settled (inside ε = 1e-3 well before 3T/4), z' = a z + y is z' ≈ a z: explicit
// Euler multiplies z by (1 + a h) per step, so with z > 0 and growing the late sup is z(T) and
// the early sup z(3T/4 − h): their ratio is (1 + a h)^(T/4h) ≈ e^{a T/4} (relative 3e-4 at
// a = 0.5, h = 1e-3, T = 10), up to y's residue.
TEST(StateBounds, UnstableInternalDynamicsGrowAsTheirClosedForm) {
  const Problem p = internal_problem("0.5");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sim_options_from_problem(p);
  o.state_bounds = true;
  const double T = o.horizon, h = o.settings.step;
  const SimResult r = simulate(loop, {0.5, 0.0, 1.0}, o);
  ASSERT_EQ(r.status, SimStatus::settled) << r.message;
  ASSERT_TRUE(r.state_bounds.has_value());
  const StateBounds& b = *r.state_bounds;
  EXPECT_EQ(b.growing_state(), 2);
  const double ratio = b.sup_late[2] / b.sup_early[2];
  EXPECT_NEAR(ratio, std::pow(1.0 + 0.5 * h, std::round(T / 4 / h)), 2e-3 * ratio);
  EXPECT_NEAR(ratio, std::exp(0.5 * T / 4), 3e-3 * ratio);
  // The chain states settle: their late sups are within the ball.
  EXPECT_LE(b.sup_late[0], o.eps);
  EXPECT_LE(b.sup_late[1], o.eps);
}

TEST(StateBounds, StableAndMarginalInternalDynamicsAreNotGrowing) {
  for (const char* a : {"-1", "0"}) {
    const Problem p = internal_problem(a);
    const ClosedLoop loop = make_closed_loop(p);
    SimOptions o = sim_options_from_problem(p);
    o.state_bounds = true;
    const SimResult r = simulate(loop, {0.5, 0.0, 1.0}, o);
    ASSERT_EQ(r.status, SimStatus::settled) << a << ": " << r.message;
    ASSERT_TRUE(r.state_bounds.has_value());
    EXPECT_EQ(r.state_bounds->growing_state(), -1) << a;
    // z' = −z + y decays (late sup far below z(0) = 1); z' = y ends at a constant.
    if (std::string(a) == "-1") EXPECT_LT(r.state_bounds->sup_late[2], 0.01);
    else EXPECT_GT(r.state_bounds->sup_late[2], 0.01);
  }
}

TEST(StateBounds, OffByDefault) {
  const Problem p = internal_problem("-1");
  const SimResult r = simulate(make_closed_loop(p), {0.5, 0.0, 1.0}, sim_options_from_problem(p));
  EXPECT_FALSE(r.state_bounds.has_value());
}

// problems/robot_arm.toml: F = d = 2 + 4 sin(t/2) + 0.6 sin(10 t), dF/dt = 2 cos(t/2) + 6 cos(10 t),
// sup 8 at t = 0 (tests/verify/test_scenario_rate.cpp), now on the sampled engine too: on the
// scalar engine and, where the CPU runs them, on the lanes.
TEST(StateBounds, TheSampledEngineTracksTheLumpedRate) {
  const Problem p = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/robot_arm.toml");
  SimOptions o = sim_options_from_problem(p);
  o.settings.method = SimulationMethod::sampled;
  o.settings.sample_period = 1e-3;
  o.settings.step = 1e-3;
  o.horizon = 0.5;
  o.lumped_rate = true;
  for (const bool lanes : {false, true}) {
    if (lanes && !testing::cpu_runs_simd()) continue;
    o.vector_lanes = lanes;
    const SimResult r = simulate(make_closed_loop(p), {0.5, 0.0}, o);
    ASSERT_EQ(r.engine, lanes ? SimEngine::vector_lanes : SimEngine::sampled);
    ASSERT_TRUE(r.lumped_rate.has_value());
    EXPECT_NEAR(r.lumped_rate->value, 8.0, 1e-12);
    EXPECT_EQ(r.lumped_rate->t, 0.0);
  }
}

}  // namespace
}  // namespace uchosma
