// The engines on the shipped problems and the real controller/plant libraries: the paper's
// plants converge under the paper's gains from the paper's initial conditions; sampled-data
// propagation exact vs RK4 vs CVODE, RK4's order; quantisation; the engine's fast path is taken
// for UCHOSMA.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "shipped_problems.hpp"
#include "../../lib/src/sim/engine.hpp"  // white-box: which path the layout chose
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"

namespace uchosma {
namespace {

using testing::shipped;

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

TEST(PaperPlants, RobotArmUnderTheSampledEngineConverges) {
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

// double_integrator.toml: chain, f = 0, g = 1, d = sin t — propagated in closed form between
// samples (Gauss–Legendre for ∫ d); RK4 (the default integrator) and CVODE, forced on the same ZOH
// system, are independent methods for it.
class SampledExactChain : public ::testing::TestWithParam<PlantIntegrator> {};

TEST_P(SampledExactChain, ClosedFormAgreesWithTheIntegrator) {
  const Problem p = shipped("double_integrator");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sim_options_from_problem(p);
  EXPECT_EQ(o.settings.plant_integrator, PlantIntegrator::rk4);  // the default
  o.settings.method = SimulationMethod::sampled;
  o.settings.sample_period = 1e-3;
  o.settings.step = 1e-3;
  o.horizon = 3.0;
  o.record_trajectory = true;
  o.output_rate = 10.0;
  const SimResult exact = simulate(loop, {4.0, -2.0}, o);
  o.force_ode_solver = true;
  o.settings.plant_integrator = GetParam();
  const SimResult ode = simulate(loop, {4.0, -2.0}, o);
  ASSERT_EQ(exact.trajectory->t.size(), ode.trajectory->t.size());
  double worst = 0.0;
  for (std::size_t j = 0; j < exact.trajectory->t.size(); ++j)
    for (int i = 0; i < 2; ++i) worst = std::max(worst, std::abs(exact.trajectory->x[j][i] - ode.trajectory->x[j][i]));
  // RK4's error on sin t over h = 1e-3 is ~h⁴/120 per step; CVODE's is its tolerance, rtol 1e-9.
  EXPECT_LT(worst, GetParam() == PlantIntegrator::rk4 ? 1e-9 : 1e-6);
  EXPECT_GT(worst, 0.0);  // a different method: not the closed form again
  EXPECT_NEAR(exact.integral_u2, ode.integral_u2, 1e-6 * exact.integral_u2);
}

INSTANTIATE_TEST_SUITE_P(Integrators, SampledExactChain,
                         ::testing::Values(PlantIntegrator::rk4, PlantIntegrator::cvode));

// The nonlinear shipped plants (no closed form between samples), over the first 1.5 s, while the
// states are far from the origin (near it the sliding mode amplifies any 10⁻¹⁰ difference into
// ~10⁻⁶ chattering offsets, which says nothing about the integrators): RK4 at the problem's step
// against RK4 at a quarter of it (the same sampled loop: the samples do not move), and against
// CVODE at rtol 10⁻¹², atol 10⁻¹⁴. Measured: RK4 against itself 10⁻¹³–4·10⁻¹¹, CVODE against RK4
// 4·10⁻⁹–2·10⁻⁷ (mass_spring_friction): restarted at every sample, CVODE is the less accurate.
class SampledRk4 : public ::testing::TestWithParam<const char*> {};

TEST_P(SampledRk4, ConvergesAndAgreesWithCvodeOnAShippedPlant) {
  const Problem p = shipped(GetParam());
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sim_options_from_problem(p);
  o.settings.method = SimulationMethod::sampled;
  o.horizon = 1.5;
  o.dwell = 0.1;
  o.record_trajectory = true;
  o.output_rate = 20.0;
  const std::vector<double> ic = p.scenario.initial_conditions().front();
  o.settings.plant_integrator = PlantIntegrator::rk4;
  const SimResult a = simulate(loop, ic, o);
  SimOptions fine = o;
  fine.settings.step = o.settings.step / 4;
  const SimResult c = simulate(loop, ic, fine);
  o.settings.plant_integrator = PlantIntegrator::cvode;
  o.ode_rtol = 1e-12;
  o.ode_atol = 1e-14;
  const SimResult b = simulate(loop, ic, o);
  ASSERT_EQ(a.status, b.status) << a.message << " / " << b.message;
  ASSERT_EQ(a.status, c.status) << a.message << " / " << c.message;
  ASSERT_EQ(a.trajectory->t.size(), b.trajectory->t.size());
  ASSERT_EQ(a.trajectory->t.size(), c.trajectory->t.size());
  double self = 0.0, cvode = 0.0, scale = 1.0;
  for (std::size_t j = 0; j < a.trajectory->t.size(); ++j)
    for (std::size_t i = 0; i < a.trajectory->x[j].size(); ++i) {
      self = std::max(self, std::abs(a.trajectory->x[j][i] - c.trajectory->x[j][i]));
      cvode = std::max(cvode, std::abs(c.trajectory->x[j][i] - b.trajectory->x[j][i]));
      scale = std::max(scale, std::abs(c.trajectory->x[j][i]));
    }
  EXPECT_LT(self, 1e-9 * scale) << GetParam();
  EXPECT_LT(cvode, 1e-6 * scale) << GetParam();
  EXPECT_NEAR(a.peak_u, b.peak_u, 1e-6 * b.peak_u) << GetParam();
  EXPECT_NEAR(a.integral_u2, b.integral_u2, 1e-6 * b.integral_u2) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Shipped, SampledRk4,
                         ::testing::Values("car", "helicopter_pitch", "mass_spring_friction", "pendulum_motor"));

TEST(Sampled, Rk4IsFourthOrderBetweenSamples) {
  // A pendulum with a linear feedback sampled every 0.05 s: the held-input system is the same
  // for every substep count, so the final state's error against CVODE at rtol 1e-13 falls by
  // 2⁴ = 16 when the substep halves.
  const std::string text = "name = \"pend\"\n[plant]\nkind = \"chain\"\norder = 2\n"
                           "f = \"-9.81*sin(x1) - 0.2*x2\"\ng = \"1 + 0.5*cos(x1)\"\n"
                           "[controller]\nkind = \"linear\"\nk = [4.0, 3.0]\n"
                           "[scenario]\nics = [[1.2, 0.0]]\nhorizon = 1.0\n"
                           "[simulation]\nmethod = \"sampled\"\nsample_period = 0.05\nstep = 0.05\n";
  const Problem p = parse_problem(text, "pend.toml");
  const ClosedLoop loop = make_closed_loop(p);
  auto final_state = [&](double step, PlantIntegrator how) {
    SimOptions o = sim_options_from_problem(p);
    o.settings.step = step;
    o.settings.plant_integrator = how;
    o.ode_rtol = 1e-13;
    o.ode_atol = 1e-15;
    o.record_trajectory = true;
    const SimResult r = simulate(loop, p.scenario.ics[0], o);
    return std::vector<double>(r.trajectory->x.back().begin(), r.trajectory->x.back().begin() + 2);
  };
  const std::vector<double> ref = final_state(0.05, PlantIntegrator::cvode);
  auto error = [&](double step) {
    const std::vector<double> x = final_state(step, PlantIntegrator::rk4);
    return std::max(std::abs(x[0] - ref[0]), std::abs(x[1] - ref[1]));
  };
  const double e1 = error(0.05), e2 = error(0.025), e3 = error(0.0125);
  EXPECT_GT(e3, 1e-12);  // above CVODE's own error, so the ratios measure RK4
  EXPECT_NEAR(e1 / e2, 16.0, 4.0);
  EXPECT_NEAR(e2 / e3, 16.0, 4.0);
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
