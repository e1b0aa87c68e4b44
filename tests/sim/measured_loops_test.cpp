// SimOptions::measured_loops: the metrics of a multi-loop run restricted to some loops. On two
// independent chains, measuring one loop must give exactly the metrics of that chain run alone
// (an independent computation); measuring both is the default.
#include <gtest/gtest.h>

#include <stdexcept>

#include "sim/doubles.hpp"
#include "uchosma/problem/problem_file.hpp"

#include <filesystem>

namespace uchosma::testing {
namespace {

SimOptions opts(SimulationMethod m, std::vector<int> measured = {}) {
  SimOptions o = options(m, 1e-3, 30.0);
  if (m == SimulationMethod::sampled) o.settings.sample_period = 2e-3;
  o.measured_loops = std::move(measured);
  return o;
}

const ClosedLoop kBoth = make_loop(std::make_shared<TwoChainsDouble>(2, 1),
                                   {std::make_shared<LinearLaw>(std::vector<double>{2.0, 3.0}),
                                    std::make_shared<LinearLaw>(std::vector<double>{0.5})});
const ClosedLoop kA = make_loop(std::make_shared<ChainDouble>(2),
                                {std::make_shared<LinearLaw>(std::vector<double>{2.0, 3.0})});
const ClosedLoop kB = make_loop(std::make_shared<ChainDouble>(1),
                                {std::make_shared<LinearLaw>(std::vector<double>{0.5})});

// euler and implicit step each chain alone, so the runs agree to rounding; `sampled` integrates
// these test plants with its plant integrator (RK4 by default; CVODE, whose steps depend on the
// whole state, agrees to its tolerance, rtol 1e-9 over 15000 samples): agreement to 1e-6
// relative and the settling time within one step covers both.
void expect_same_metrics(const SimResult& got, const SimResult& alone, SimulationMethod m) {
  const double rel = m == SimulationMethod::sampled ? 1e-6 : 1e-12;
  const double dt = m == SimulationMethod::sampled ? 1e-3 : 0.0;
  ASSERT_EQ(got.status, alone.status) << name(m);
  ASSERT_TRUE(got.settling_time && alone.settling_time) << name(m);
  EXPECT_NEAR(*got.settling_time, *alone.settling_time, dt) << name(m);
  EXPECT_NEAR(got.peak_u, alone.peak_u, rel * alone.peak_u) << name(m);
  EXPECT_NEAR(got.integral_u2, alone.integral_u2, rel * alone.integral_u2) << name(m);
  EXPECT_NEAR(got.total_variation, alone.total_variation, rel * alone.total_variation) << name(m);
  EXPECT_NEAR(got.itae, alone.itae, rel * alone.itae) << name(m);
}

TEST(MeasuredLoops, OneLoopOfTwoIndependentChainsIsThatChainAlone) {
  for (SimulationMethod m : {SimulationMethod::euler, SimulationMethod::implicit, SimulationMethod::sampled}) {
    const SimResult a = simulate(kA, {1.0, 0.0}, opts(m));
    const SimResult b = simulate(kB, {2.0}, opts(m));
    ASSERT_NE(*a.settling_time, *b.settling_time);  // else the test could not tell them apart
    expect_same_metrics(simulate(kBoth, {1.0, 0.0, 2.0}, opts(m, {0})), a, m);
    expect_same_metrics(simulate(kBoth, {1.0, 0.0, 2.0}, opts(m, {1})), b, m);
    // Both loops listed = the default (every loop).
    const SimResult all = simulate(kBoth, {1.0, 0.0, 2.0}, opts(m));
    const SimResult listed = simulate(kBoth, {1.0, 0.0, 2.0}, opts(m, {1, 0}));
    EXPECT_EQ(*listed.settling_time, *all.settling_time) << name(m);
    EXPECT_EQ(*all.settling_time, std::max(*a.settling_time, *b.settling_time)) << name(m);
    EXPECT_EQ(listed.peak_u, all.peak_u) << name(m);
    EXPECT_EQ(listed.itae, all.itae) << name(m);
  }
}

TEST(MeasuredLoops, UnmeasuredLoopStillRunsAndCanDiverge) {
  // Divergence is about the whole state: an unstable unmeasured loop still ends the run.
  const ClosedLoop unstable = make_loop(std::make_shared<TwoChainsDouble>(2, 1),
                                        {std::make_shared<LinearLaw>(std::vector<double>{2.0, 3.0}),
                                         std::make_shared<LinearLaw>(std::vector<double>{-1.0})});
  SimOptions o = opts(SimulationMethod::euler, {0});
  o.divergence_limit = 1e3;
  EXPECT_EQ(simulate(unstable, {1.0, 0.0, 2.0}, o).status, SimStatus::diverged);
}

// Two loops driven by one shared input: no input belongs to one loop.
class SharedInputDouble final : public Plant {
 public:
  std::string_view kind() const override { return "shared_input_double"; }
  int state_dim() const override { return 2; }
  int input_dim() const override { return 1; }
  std::vector<LoopInfo> loops() const override { return {{"a", 1}, {"b", 1}}; }
  void state_from_chain(double, const double* e, double* x) const override { x[0] = e[0], x[1] = e[1]; }
  void chain_from_state(double, const double* x, double* e) const override { e[0] = x[0], e[1] = x[1]; }
  void actuator_from_chain(double, const double*, const double* v, double* u) const override { u[0] = v[0] + v[1]; }
  void rhs(double, const double*, const double* u, double* dx) const override { dx[0] = dx[1] = u[0]; }
  void chain_rate(double, const double*, const double* dx, double* de) const override { de[0] = dx[0], de[1] = dx[1]; }
  std::string describe() const override { return "shared input"; }
};

TEST(MeasuredLoops, MisuseIsRejected) {
  EXPECT_THROW(simulate(kBoth, {1.0, 0.0, 2.0}, opts(SimulationMethod::euler, {2})), std::invalid_argument);
  EXPECT_THROW(simulate(kBoth, {1.0, 0.0, 2.0}, opts(SimulationMethod::euler, {-1})), std::invalid_argument);
  const ClosedLoop shared = make_loop(std::make_shared<SharedInputDouble>(),
                                      {std::make_shared<LinearLaw>(std::vector<double>{1.0}),
                                       std::make_shared<LinearLaw>(std::vector<double>{1.0})});
  try {
    simulate(shared, {1.0, 1.0}, opts(SimulationMethod::euler, {0}));
    FAIL() << "accepted measured_loops on a plant with one input for two loops";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("one input per loop"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(simulate(shared, {1.0, 1.0}, opts(SimulationMethod::euler)));  // all loops: fine
}

TEST(MeasuredLoops, HelicopterPitchMeasuresThePitchCoordinatesAndVp) {
  const auto dir = std::filesystem::path(UCHOSMA_PROBLEMS_DIR);
  EXPECT_TRUE(sim_options_from_problem(load_problem(dir / "helicopter.toml")).measured_loops.empty());
  const Problem p = load_problem(dir / "helicopter_pitch.toml");
  SimOptions o = sim_options_from_problem(p);
  ASSERT_EQ(o.measured_loops, std::vector<int>{0});  // "pitch" is the plant's loop 0
  o.horizon = 4.0;
  o.record_trajectory = true;  // every step: the metrics are recomputed from it below
  const ClosedLoop loop = make_closed_loop(p);
  const std::vector<double> e0{0.5, -1.0, -0.5, 1.0};
  const SimResult r = simulate(loop, e0, o);
  SimOptions all = o;
  all.measured_loops.clear();
  const SimResult w = simulate(loop, e0, all);
  ASSERT_EQ(r.status, SimStatus::settled);
  ASSERT_EQ(w.status, SimStatus::settled);
  // Independent recomputation from the recorded run: the last time max(|e1|, |e2|) > eps, and
  // the peak of |V_p| = |u1|.
  const Trajectory& tr = *r.trajectory;
  double last_out = 0.0, peak_vp = 0.0;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    if (std::max(std::abs(tr.e[i][0]), std::abs(tr.e[i][1])) > o.eps) last_out = tr.t[i];
    peak_vp = std::max(peak_vp, std::abs(tr.u[i][0]));
  }
  EXPECT_NEAR(*r.settling_time, last_out, 1.5 * o.settings.step);
  EXPECT_EQ(r.peak_u, peak_vp);
  // sup |σ| after settling: the pitch loop's σ only.
  double sup_sigma = 0.0;
  for (std::size_t i = 0; i < tr.t.size(); ++i)
    if (tr.t[i] >= *r.settling_time) sup_sigma = std::max(sup_sigma, std::abs(tr.sigma[i][0]));
  EXPECT_EQ(r.sup_sigma_after_settling, sup_sigma);
  EXPECT_LE(*r.settling_time, *w.settling_time);
  EXPECT_LE(r.peak_u, w.peak_u);
}

}  // namespace
}  // namespace uchosma::testing
