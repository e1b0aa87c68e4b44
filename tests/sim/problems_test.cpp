// The engines on the shipped problems and the real controller/plant libraries: the paper's
// plants converge under the paper's gains from the paper's initial conditions; sampled-data
// propagation exact vs CVODE; quantisation; the engine's fast path is taken for UCHOSMA.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../../lib/src/sim/engine.hpp"  // white-box: which path the layout chose
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"

namespace uchosma {
namespace {

Problem shipped(const std::string& name) {
  return load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/" + name + ".toml");
}

struct PaperCase {
  std::string problem;
  double step;     ///< coarser than the file's 1e-4 where it keeps the test fast
  double horizon;  ///< 0 = the file's
};

class PaperPlants : public ::testing::TestWithParam<PaperCase> {};

TEST_P(PaperPlants, ConvergeFromThePapersInitialConditionsUnderThePapersGains) {
  const PaperCase& pc = GetParam();
  const Problem p = shipped(pc.problem);
  ASSERT_FALSE(p.scenario.ics.empty());
  const ClosedLoop loop = make_closed_loop(p);
  EXPECT_EQ(loop.controllers.size(), p.plant->loops().size());
  SimOptions o = sim_options_from_problem(p);
  o.settings.step = pc.step;
  if (pc.horizon > 0) o.horizon = pc.horizon;
  o.record_trajectory = true;
  o.output_rate = 100.0;
  std::vector<BatchJob> jobs;
  for (const auto& ic : p.scenario.ics) jobs.push_back({ic, nullptr});
  const BatchSummary s = simulate_batch(loop, jobs, o, 2);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const SimResult& r = s.results[i];
    EXPECT_EQ(r.status, SimStatus::settled) << pc.problem << " ic " << i << ": " << r.message;
    EXPECT_LT(r.settling_time.value_or(1e9), o.horizon);
    // After settling −v tracks the lumped disturbance (paper Fig. 6), here within 10 % of its
    // size (measured 8 % on robot_arm, 7 % on helicopter). Not exactly: robot_arm's gains give
    // λ2 μ1²/2 = 6 < Δ = 8 (docs/theory.md §9.5), so σ is not held at 0 everywhere.
    double sup_F = 0.0;
    const Trajectory& tr = *r.trajectory;
    for (std::size_t j = 0; j < tr.t.size(); ++j)
      if (tr.t[j] >= r.settling_time.value_or(0.0))
        for (double F : tr.disturbance[j]) sup_F = std::max(sup_F, std::abs(F));
    EXPECT_LT(r.disturbance_error_after_settling, 0.1 * std::max(sup_F, 1.0)) << pc.problem;
  }
  EXPECT_EQ(s.settled_fraction, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Shipped, PaperPlants,
                         ::testing::Values(PaperCase{"robot_arm", 2e-4, 12.0},
                                           // The paper's start enters the ball at 19.4 s of the file's 20:
                                           // 25 s confirms it (the dwell is 5 % of the horizon).
                                           PaperCase{"car", 2e-4, 25.0},
                                           PaperCase{"helicopter", 1e-4, 3.0},
                                           PaperCase{"uniform_sta", 1e-4, 4.0}),
                         [](const auto& info) { return info.param.problem; });

TEST(PaperPlants, HelicopterHasTwoLoopsEachWithItsController) {
  const Problem p = shipped("helicopter");
  const ClosedLoop loop = make_closed_loop(p);
  ASSERT_EQ(loop.controllers.size(), 2u);
  EXPECT_EQ(loop.plant->loops().size(), 2u);
  EXPECT_EQ(loop.plant->chain_dim(), 4);
}

TEST(PaperPlants, RobotArmUnderTheSampledEngineWithCvodeConverges) {
  Problem p = shipped("robot_arm");
  SimOptions o = sim_options_from_problem(p);
  o.settings.method = SimulationMethod::sampled;
  o.settings.step = 2.5e-4;  // metrics at the samples
  o.horizon = 12.0;
  const SimResult r = simulate(make_closed_loop(p), p.scenario.ics[0], o);
  EXPECT_EQ(r.status, SimStatus::settled) << r.message;
  // Same loop under euler at h = Ts: settling times close (both first order in h).
  o.settings.method = SimulationMethod::euler;
  const SimResult e = simulate(make_closed_loop(p), p.scenario.ics[0], o);
  ASSERT_EQ(e.status, SimStatus::settled);
  EXPECT_NEAR(*r.settling_time, *e.settling_time, 0.02 * *e.settling_time);
}

TEST(Sampled, ExactChainPropagationAgreesWithCvode) {
  // double_integrator.toml: chain, f = 0, g = 1, d = sin t — propagated in closed form between
  // samples (Gauss–Legendre for ∫ d); CVODE is an independent method for the same ZOH system.
  const Problem p = shipped("double_integrator");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sim_options_from_problem(p);
  o.settings.method = SimulationMethod::sampled;
  o.settings.sample_period = 1e-3;
  o.settings.step = 1e-3;
  o.horizon = 3.0;
  o.record_trajectory = true;
  o.output_rate = 10.0;
  const SimResult exact = simulate(loop, {4.0, -2.0}, o);
  o.force_ode_solver = true;
  const SimResult ode = simulate(loop, {4.0, -2.0}, o);
  ASSERT_EQ(exact.trajectory->t.size(), ode.trajectory->t.size());
  double worst = 0.0;
  for (std::size_t j = 0; j < exact.trajectory->t.size(); ++j)
    for (int i = 0; i < 2; ++i)
      worst = std::max(worst, std::abs(exact.trajectory->x[j][i] - ode.trajectory->x[j][i]));
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(exact.integral_u2, ode.integral_u2, 1e-6 * exact.integral_u2);
}

TEST(Sampled, QuantisedAnglesLimitTheAccuracyToTheEncoderResolution) {
  const Problem p = shipped("double_integrator");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sim_options_from_problem(p);
  o.settings.method = SimulationMethod::sampled;
  o.settings.sample_period = 1e-3;
  o.settings.step = 1e-3;
  o.horizon = 12.0;
  o.eps = 0.05;
  const SimResult clean = simulate(loop, {2.0, 0.0}, o);
  o.settings.encoder_counts = {64};  // q = 2π/64 ≈ 0.098 rad: coarse on purpose
  const SimResult coarse = simulate(loop, {2.0, 0.0}, o);
  EXPECT_EQ(clean.status, SimStatus::settled);
  // The controller sees e1 only to within q/2, so the loop cannot hold |e1| ≤ 0.05 < q/2 … but
  // stays in a neighbourhood of a few q.
  EXPECT_NE(clean.itae, coarse.itae);
  o.eps = 3 * 2 * 3.14159265358979 / 64;
  EXPECT_EQ(simulate(loop, {2.0, 0.0}, o).status, SimStatus::settled);
}

TEST(LaneModels, DeclaredByThePlantsAndLawsThatHaveThem) {
  struct Case {
    const char* problem;
    LanePlant::Kind plant;
    LaneLaw::Kind law;
  };
  for (const Case& c : {Case{"robot_arm", LanePlant::Kind::robot_arm, LaneLaw::Kind::uchosma},
                        Case{"car", LanePlant::Kind::car, LaneLaw::Kind::uchosma},
                        Case{"helicopter", LanePlant::Kind::helicopter, LaneLaw::Kind::uchosma},
                        Case{"uniform_sta", LanePlant::Kind::chain, LaneLaw::Kind::super_twisting}}) {
    const Problem p = shipped(c.problem);
    const ClosedLoop loop = make_closed_loop(p);
    EXPECT_EQ(loop.plant->lane_plant().kind, c.plant) << c.problem;
    for (const auto& ctl : loop.controllers) EXPECT_EQ(ctl->lane_law().kind, c.law) << c.problem;
  }
}

TEST(Implicit, AgreesWithEulerOnThePaperRobotArm) {
  // Two methods, same loop: settling times within 2 % (the STA part is discretised differently).
  const Problem p = shipped("robot_arm");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sim_options_from_problem(p);
  o.horizon = 12.0;
  o.settings.step = 2e-4;
  o.settings.method = SimulationMethod::euler;
  const SimResult e = simulate(loop, p.scenario.ics[0], o);
  o.settings.method = SimulationMethod::implicit;
  const SimResult i = simulate(loop, p.scenario.ics[0], o);
  ASSERT_EQ(e.status, SimStatus::settled);
  ASSERT_EQ(i.status, SimStatus::settled);
  EXPECT_NEAR(*e.settling_time, *i.settling_time, 0.02 * *i.settling_time);
  // Halving the step: settling time moves by less than 1 %.
  o.settings.step = 1e-4;
  const SimResult i2 = simulate(loop, p.scenario.ics[0], o);
  EXPECT_NEAR(*i2.settling_time, *i.settling_time, 0.01 * *i.settling_time);
}

}  // namespace
}  // namespace uchosma
