// SimOptions::stop_once_settled: a run ends at the first grid point where it has stayed in the
// ε-ball for the dwell and for twice its settling time. Checked against the same run to the horizon (the reference, an
// independent run): the same status and settling time, the stop at the first grid time at least
// a dwell after it, metrics that only accumulate (∫u², ITAE, total variation) no larger, on the
// scalar engine, the vector engine (asserted by SimResult::engine), `sampled` on both, and in a
// batch equal to the lone runs. And what it cannot see: a run that leaves the ball after the dwell.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "shipped_problems.hpp"
#include "sanitized_build.hpp"
#include "sim/simd_cpu.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"

namespace uchosma {
namespace {

using testing::shipped;

// The grid's corner and a few interior starts of the problem's box.
std::vector<std::vector<double>> starts(const Problem& p, int n) {
  std::vector<std::vector<double>> out;
  std::vector<double> corner;
  for (const auto& b : p.scenario.ic_box) corner.push_back(b.first);
  out.push_back(corner);
  for (int i = 0; i < n; ++i) {
    std::vector<double> ic;
    for (std::size_t d = 0; d < p.scenario.ic_box.size(); ++d) {
      const auto& b = p.scenario.ic_box[d];
      ic.push_back(b.first + (b.second - b.first) * std::fmod(0.37 * (i + 1) * (d + 1.3), 1.0));
    }
    out.push_back(ic);
  }
  return out;
}

// `stopped` is `full` cut at its settling time t_s plus max(dwell, 2 t_s), or all of it when
// that is beyond the horizon. Returns whether it was cut.
bool expect_cut(const SimResult& stopped, const SimResult& full, const SimOptions& o, const std::string& what) {
  EXPECT_EQ(full.status, SimStatus::settled) << what << ": the reference run must settle";
  EXPECT_EQ(stopped.status, SimStatus::settled) << what;
  EXPECT_EQ(stopped.engine, full.engine) << what;
  if (!full.settling_time || !stopped.settling_time) return false;
  EXPECT_EQ(*stopped.settling_time, *full.settling_time) << what;
  const double ts = *full.settling_time, dwell = std::max(o.effective_dwell(), 2.0 * ts), h = o.settings.step;
  if (ts + dwell > full.t_end + 1e-9) {  // it would stop after the horizon: the full run
    EXPECT_EQ(stopped.steps, full.steps) << what;
    EXPECT_EQ(stopped.itae, full.itae) << what;
    return false;
  }
  EXPECT_LT(stopped.steps, full.steps) << what;
  // The first grid point that long after ts (grid times k·h; 1e-9 s of slack for their rounding).
  EXPECT_GE(stopped.t_end - ts, dwell - 1e-9) << what;
  EXPECT_LT(stopped.t_end - h - ts, dwell + 1e-9) << what;
  EXPECT_EQ(stopped.peak_u, full.peak_u) << what << ": the peak is in the transient";
  EXPECT_LE(stopped.integral_u2, full.integral_u2) << what;
  EXPECT_LE(stopped.itae, full.itae) << what;
  EXPECT_LE(stopped.total_variation, full.total_variation) << what;
  return true;
}

// Each start run to the horizon and with stop_once_settled, on `engine`: expect_cut, and at least
// one start cut.
void expect_lone_runs_cut(const ClosedLoop& loop, const std::vector<std::vector<double>>& ics,
                          const SimOptions& o, SimEngine engine) {
  SimOptions stop = o;
  stop.stop_once_settled = true;
  int cut_runs = 0;
  for (std::size_t i = 0; i < ics.size(); ++i) {
    const SimResult full = simulate(loop, ics[i], o), cut = simulate(loop, ics[i], stop);
    EXPECT_EQ(cut.engine, engine);
    cut_runs += expect_cut(cut, full, o, "start " + std::to_string(i)) ? 1 : 0;
  }
  EXPECT_GT(cut_runs, 0) << "no start settled early enough to be cut";
}

SimOptions robot_arm_options(const Problem& p, SimulationMethod m, bool vector_lanes) {
  SimOptions o = sim_options_from_problem(p);
  o.settings.method = m;
  o.settings.step = 5e-4;  // uchosma-tune's automatic step for robot_arm
  o.vector_lanes = vector_lanes;
  return o;
}

TEST(StopOnceSettled, ScalarEngineCutsTheFullRunAtSettlingPlusTheDwell) {
  const Problem p = shipped("robot_arm");
  const ClosedLoop loop = make_closed_loop(p);
  for (SimulationMethod m : {SimulationMethod::euler, SimulationMethod::implicit}) {
    expect_lone_runs_cut(loop, starts(p, testing::full_or_light(4, 1)), robot_arm_options(p, m, false),
                         SimEngine::scalar_fixed_step);
  }
}

TEST(StopOnceSettled, VectorEngineCutsTheFullRunAndABatchEqualsItsLoneRuns) {
  if (!testing::cpu_runs_simd()) GTEST_SKIP() << "this build or CPU has no vector engine";
  const Problem p = shipped("robot_arm");
  const ClosedLoop loop = make_closed_loop(p);
  const auto ics = starts(p, testing::full_or_light(10, 3));
  for (SimulationMethod m : {SimulationMethod::euler, SimulationMethod::implicit}) {
    const SimOptions o = robot_arm_options(p, m, true);
    SimOptions stop = o;
    stop.stop_once_settled = true;
    std::vector<BatchJob> jobs;
    for (const auto& ic : ics) jobs.push_back({ic, nullptr});
    const BatchSummary batch = simulate_batch(loop, jobs, stop, 2);
    int cut_runs = 0;
    for (std::size_t i = 0; i < ics.size(); ++i) {
      const SimResult full = simulate(loop, ics[i], o);
      const SimResult lone = simulate(loop, ics[i], stop);
      ASSERT_EQ(full.engine, SimEngine::vector_lanes);
      cut_runs += expect_cut(lone, full, o, "vector, start " + std::to_string(i)) ? 1 : 0;
      const SimResult& b = batch.results[i];
      EXPECT_EQ(b.steps, lone.steps);
      EXPECT_EQ(b.settling_time, lone.settling_time);
      EXPECT_EQ(b.peak_u, lone.peak_u);
      EXPECT_EQ(b.itae, lone.itae);
      EXPECT_EQ(b.total_variation, lone.total_variation);
    }
    EXPECT_GT(cut_runs, 0) << "no start settled early enough to be cut";
  }
}

TEST(StopOnceSettled, SampledCutsTheFullRunOnBothEngines) {
  const Problem p = shipped("double_integrator");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sim_options_from_problem(p);
  o.settings.method = SimulationMethod::sampled;
  o.settings.sample_period = 1e-3;
  o.settings.step = 2.5e-4;
  o.horizon = 10.0;
  o.vector_lanes = false;
  expect_lone_runs_cut(loop, starts(p, 2), o, SimEngine::sampled);
  if (testing::cpu_runs_simd()) {  // sampled on the lanes
    o.vector_lanes = true;
    expect_lone_runs_cut(loop, starts(p, 2), o, SimEngine::vector_lanes);
  }
}

// What the option cannot see (simulate.hpp says so): a disturbance bump long after the run has
// settled, far above what the compensator rejects, pushes the state out of the ball again. The
// full run settles after the bump; the stopped one has ended before it, settled at its first
// entry.
TEST(StopOnceSettled, ALaterExitIsNotSeen) {
  const Problem p = parse_problem(R"toml(
name = "late_bump"
[plant]
kind = "chain"
order = 2
[disturbance]
d = "40*exp(-((t - 25)/0.1)^2)"
Delta = 0.5
[controller]
kind = "uchosma"
alpha = 0.5
k = [2.0, 3.0]
eta = [0.5, 0.5]
lambda = [2.0, 2.0]
mu = [1.0, 1.0]
delta0 = 1.0
[scenario]
ic_box = [[-1.0, 1.0], [-1.0, 1.0]]
grid = [2, 2]
horizon = 35.0
eps = 1e-3
dwell = 0.5
[simulation]
method = "implicit"
step = 1e-3
)toml", "late_bump.toml");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sim_options_from_problem(p);
  const SimResult full = simulate(loop, {1.0, 0.0}, o);
  o.stop_once_settled = true;
  const SimResult cut = simulate(loop, {1.0, 0.0}, o);
  ASSERT_EQ(full.status, SimStatus::settled);
  ASSERT_EQ(cut.status, SimStatus::settled);
  EXPECT_LT(*cut.settling_time, 12.0);
  EXPECT_LT(cut.t_end, 25.0);
  EXPECT_GT(*full.settling_time, 25.0);
}

}  // namespace
}  // namespace uchosma
