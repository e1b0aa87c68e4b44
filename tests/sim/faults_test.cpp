// Numerical faults (README.md "Reliability"): a NaN or inf anywhere in a simulation — plant
// right-hand side, disturbance, actuator map, controller — ends the run as `diverged` on every
// engine (as `singular_input` where the input map's g is 0) (euler, implicit, sampled with exact chain propagation and with CVODE); the work limit
// bounds every run; a CVODE failure is a status whose message names the SUNDIALS function, never an
// abort or an exception. Faults are injected through problem-file expressions, so the real plant,
// controller and engine code paths run.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"

namespace uchosma {
namespace {

struct Fault {
  const char* name;
  const char* f;
  const char* g;
  const char* d;
  double t_fault;  ///< time at which the fault starts (the run must stop there, within a step)
  SimStatus status = SimStatus::diverged;  ///< singular_input where g is 0 (Plant::singular_input_map)
};

// A double integrator under UCHOSMA control (the shipped double_integrator gains) whose plant
// breaks at t_fault; eps = 0.02 so that the healthy loop settles at h = 1e-3 within 6 s.
std::string chain_problem(const Fault& fault, const std::string& method) {
  return std::string("name = \"fault\"\n[plant]\nkind = \"chain\"\norder = 2\n") +
         "f = \"" + fault.f + "\"\ng = \"" + fault.g + "\"\n" +
         "[disturbance]\nd = \"" + fault.d + "\"\nDelta = 1.0\n"
         "[controller]\nkind = \"uchosma\"\nalpha = 0.5\nk = [5.0, 6.0]\neta = [0.5, 0.5]\n"
         "lambda = [4.4, 3.0]\nmu = [1.0, 1.0]\n"
         "[scenario]\nhorizon = 6.0\neps = 0.02\n"
         "[simulation]\nmethod = \"" + method + "\"\nstep = 1e-3\nsample_period = 2e-3\n";
}

const Fault kFaults[] = {
    {"nan_in_f", "t > 1 ? sqrt(-1) : 0", "1", "sin(t)", 1.0},
    {"inf_in_f", "t > 1 ? 1/0 : 0", "1", "sin(t)", 1.0},
    {"nan_in_d", "0", "1", "t > 1 ? log(-1) : sin(t)", 1.0},
    {"inf_in_d", "0", "1", "t > 1 ? -1/0 : sin(t)", 1.0},
    {"g_vanishes", "0", "t > 1 ? 0 : 1", "sin(t)", 1.0, SimStatus::singular_input},  // u = g^-1 (...) has no value
    {"nan_in_g", "0", "t > 1 ? 0/0 : 1", "sin(t)", 1.0},
    {"state_nan", "x1 > 10 ? sqrt(-1) : 0", "1", "t > 1 ? 1e9 : 0", 1.0},  // NaN after a kick
    {"finite_escape", "x2 * x2", "1", "t > 1 ? 1e4 : 0", 1.0},  // x2' = x2^2 blows up in finite time
};

struct EngineCase {
  const char* method;
  bool force_ode;  // sampled: integrate even a closed-form chain with `integrator`
  PlantIntegrator integrator;
  void apply(SimOptions& o) const {
    o.force_ode_solver = force_ode;
    o.settings.plant_integrator = integrator;
  }
  std::string name() const {
    return std::string(method) + (integrator == PlantIntegrator::cvode ? "_cvode" : force_ode ? "_rk4" : "");
  }
};
// sampled without force_ode: closed form where the plant allows it, else RK4 (the default);
// with it: RK4, and CVODE (the reference).
const EngineCase kEngines[] = {{"euler", false, PlantIntegrator::rk4},
                               {"implicit", false, PlantIntegrator::rk4},
                               {"sampled", false, PlantIntegrator::rk4},
                               {"sampled", true, PlantIntegrator::rk4},
                               {"sampled", true, PlantIntegrator::cvode}};

class Faults : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(Faults, NonFiniteValuesEndTheRunAtTheFault) {
  const Fault& fault = kFaults[std::get<0>(GetParam())];
  const EngineCase& eng = kEngines[std::get<1>(GetParam())];
  const Problem p = parse_problem(chain_problem(fault, eng.method), "fault.toml");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sim_options_from_problem(p);
  eng.apply(o);
  o.record_trajectory = true;
  SimResult r;
  ASSERT_NO_THROW(r = simulate(loop, {1.0, -1.0}, o)) << fault.name << " on " << eng.method;
  EXPECT_EQ(r.status, fault.status) << fault.name << " on " << eng.method << ": " << r.message;
  EXPECT_FALSE(r.settling_time.has_value());
  EXPECT_FALSE(r.message.empty());
  // It stops at the fault (the first step or sample after t_fault; CVODE may need a few more
  // internal steps), not at the horizon, and the reported metrics are finite.
  EXPECT_GE(r.t_end, fault.t_fault - 1e-9) << r.message;
  EXPECT_LT(r.t_end, o.horizon) << r.message;
  EXPECT_LE(r.steps, o.settings.max_steps);
  for (double m : {r.peak_u, r.total_variation, r.integral_u2, r.itae})
    EXPECT_TRUE(std::isfinite(m)) << fault.name << " on " << eng.method << ": metric " << m;
  ASSERT_TRUE(r.trajectory.has_value());
  ASSERT_FALSE(r.trajectory->t.empty());
}

std::string fault_case_name(const ::testing::TestParamInfo<std::tuple<int, int>>& info) {
  const EngineCase& eng = kEngines[std::get<1>(info.param)];
  return std::string(kFaults[std::get<0>(info.param)].name) + "_" + eng.name();
}

INSTANTIATE_TEST_SUITE_P(EveryEngine, Faults,
                         ::testing::Combine(::testing::Range(0, int(std::size(kFaults))),
                                            ::testing::Range(0, int(std::size(kEngines)))),
                         fault_case_name);

// The stiff, cheap loop of the tests above without a fault.
Problem healthy(const std::string& method) {
  return parse_problem(chain_problem({"healthy", "0", "1", "sin(t)", 0.0}, method), "ok.toml");
}

class WorkLimit : public ::testing::TestWithParam<int> {};

TEST_P(WorkLimit, BoundsEveryEngine) {
  const EngineCase& eng = kEngines[GetParam()];
  const Problem p = healthy(eng.method);
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sim_options_from_problem(p);
  eng.apply(o);
  o.settings.max_steps = 100;  // horizon / step = 6000
  const SimResult r = simulate(loop, {1.0, -1.0}, o);
  EXPECT_EQ(r.status, SimStatus::work_limit) << eng.method << ": " << r.message;
  EXPECT_LE(r.steps, 100);
  EXPECT_LT(r.t_end, o.horizon);
  EXPECT_NE(r.message.find("work limit"), std::string::npos) << r.message;
  EXPECT_FALSE(r.settling_time.has_value());
}

INSTANTIATE_TEST_SUITE_P(EveryEngine, WorkLimit, ::testing::Range(0, int(std::size(kEngines))));

TEST(Faults, HealthyLoopSettlesOnEveryEngine) {
  // The control case for the fault tests: without a fault the same loop settles, so a `diverged`
  // above is caused by the injected fault.
  for (const EngineCase& eng : kEngines) {
    const Problem p = healthy(eng.method);
    SimOptions o = sim_options_from_problem(p);
    eng.apply(o);
    const SimResult r = simulate(make_closed_loop(p), {1.0, -1.0}, o);
    EXPECT_EQ(r.status, SimStatus::settled) << eng.name() << ": "
                                            << r.message;
  }
}

TEST(Faults, DivergenceLimitStopsALargeState) {
  for (const EngineCase& eng : kEngines) {
    const Problem p = healthy(eng.method);
    SimOptions o = sim_options_from_problem(p);
    eng.apply(o);
    o.divergence_limit = 0.5;  // the initial condition is already outside
    const SimResult r = simulate(make_closed_loop(p), {1.0, -1.0}, o);
    EXPECT_EQ(r.status, SimStatus::diverged) << eng.method << ": " << r.message;
    EXPECT_EQ(r.steps, 0) << eng.method;
  }
}

// CVODE failures (sampled engine, nonlinear or forced-ODE plant): a status with the function name.
TEST(SundialsFailure, UnreachableToleranceIsAStatusNamingCVode) {
  const Problem p = healthy("sampled");
  SimOptions o = sim_options_from_problem(p);
  o.force_ode_solver = true;
  o.settings.plant_integrator = PlantIntegrator::cvode;
  o.ode_rtol = 1e-300;  // below machine precision: CVode returns CV_TOO_MUCH_ACC
  o.ode_atol = 1e-300;
  SimResult r;
  ASSERT_NO_THROW(r = simulate(make_closed_loop(p), {1.0, -1.0}, o));
  EXPECT_EQ(r.status, SimStatus::diverged) << r.message;
  EXPECT_NE(r.message.find("CVode"), std::string::npos) << r.message;
  EXPECT_LT(r.t_end, o.horizon);
}

TEST(SundialsFailure, RightHandSideNaNIsAStatusNamingCVode) {
  // The RHS returns NaN from t = 1 on: plant_rhs reports a recoverable error, CVODE retries with
  // smaller steps and gives up (CV_REPTD_RHSFUNC_ERR / CV_RHSFUNC_FAIL / CV_FIRST_RHSFUNC_ERR).
  const Problem p = parse_problem(
      chain_problem({"rhs_nan", "t > 1.0005 ? sqrt(-1) : 0", "1", "sin(t)", 1.0}, "sampled"),
      "rhs_nan.toml");
  SimOptions o = sim_options_from_problem(p);
  o.force_ode_solver = true;
  o.settings.plant_integrator = PlantIntegrator::cvode;
  SimResult r;
  ASSERT_NO_THROW(r = simulate(make_closed_loop(p), {1.0, -1.0}, o));
  EXPECT_EQ(r.status, SimStatus::diverged) << r.message;
  EXPECT_NE(r.message.find("CVode"), std::string::npos) << r.message;
  EXPECT_NEAR(r.t_end, 1.0005, 3e-3) << r.message;
}

TEST(SundialsFailure, BatchKeepsEveryOtherJobIntact) {
  // One job fails inside CVODE, the others do not; the batch reports each job's own status.
  const Problem p = parse_problem(
      chain_problem({"rhs_state_nan", "x1 > 3 ? sqrt(-1) : 0", "1", "sin(t)", 0.0}, "sampled"),
      "batch.toml");
  SimOptions o = sim_options_from_problem(p);
  o.force_ode_solver = true;
  o.settings.plant_integrator = PlantIntegrator::cvode;
  std::vector<BatchJob> jobs = {{{1.0, -1.0}, nullptr}, {{2.9, 100.0}, nullptr}, {{-1.0, 1.0}, nullptr}};
  BatchSummary s;
  ASSERT_NO_THROW(s = simulate_batch(make_closed_loop(p), jobs, o, 2));
  ASSERT_EQ(s.results.size(), 3u);
  EXPECT_EQ(s.results[0].status, SimStatus::settled) << s.results[0].message;
  EXPECT_EQ(s.results[1].status, SimStatus::diverged) << s.results[1].message;
  EXPECT_EQ(s.results[2].status, SimStatus::settled) << s.results[2].message;
  EXPECT_EQ(s.worst_job, 1);
  EXPECT_TRUE(std::isinf(s.worst_settling_time));
}

}  // namespace
}  // namespace uchosma
