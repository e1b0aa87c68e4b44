// UCHOSMA's `integral_start` ι (I(0) = ι x_n(0)) in closed loop: ι = 1 without a disturbance
// starts and stays on σ = 0, so the loop is the nominal law's (Bhat–Bernstein's for η = 0) on
// every engine; ι < 1 has a reaching phase whose first control is u0 − λ1 φ1((1 − ι) x_n(0)).
#include <gtest/gtest.h>

#include <cmath>

#include "sim/doubles.hpp"
#include "uchosma/controllers/registry.hpp"
#include "uchosma/math/signed_power.hpp"

namespace uchosma::testing {
namespace {

std::shared_ptr<const Controller> uchosma_law(double iota) {
  ControllerSpec s{"uchosma", "", "", {{"alpha", {0.6}}, {"k", {3.0, 4.0}}, {"eta", {0.0, 0.0}},
                                       {"lambda", {4.0, 5.0}}, {"mu", {1.0, 2.0}}}};
  if (iota != 0.0) s.params["integral_start"] = {iota};
  return make_controller(s, 2);
}

std::shared_ptr<const Controller> bhat_bernstein_law() {
  return make_controller({"bhat_bernstein", "", "", {{"alpha", {0.6}}, {"k", {3.0, 4.0}}}}, 2);
}

SimResult run(std::shared_ptr<const Controller> c, SimulationMethod m, const std::vector<double>& e0,
              std::function<double(double)> d = {}) {
  SimOptions o = options(m, 1e-3, 6.0);
  if (m == SimulationMethod::sampled) o.settings.sample_period = 1e-3;
  o.record_trajectory = true;
  o.output_rate = 1000.0;
  return simulate(make_loop(std::make_shared<ChainDouble>(2, std::move(d)), {std::move(c)}), e0, o);
}

TEST(IntegralStart, OneWithoutDisturbanceIsTheNominalLoopOnEveryEngine) {
  // euler and implicit advance x_n and I by the same h·u0 while σ = 0 (then u_D = 0 and v' = 0),
  // so σ stays 0 to the bit and the run is Bhat–Bernstein's; the sampled engine integrates this
  // test plant between samples with its plant integrator (RK4 by default) and I by one step per
  // sample, so σ drifts by the integrator's error accumulated over 6000 samples (with CVODE at
  // rtol 1e-9 observed ≤ 4e-6) and the runs agree to that tolerance.
  for (SimulationMethod m : {SimulationMethod::euler, SimulationMethod::implicit, SimulationMethod::sampled}) {
    const bool exact = m != SimulationMethod::sampled;
    const double tol = exact ? 1e-12 : 1e-4;
    for (const std::vector<double>& e0 : {std::vector<double>{1.0, -2.0}, std::vector<double>{-0.4, 0.7}}) {
      const SimResult u = run(uchosma_law(1.0), m, e0);
      const SimResult b = run(bhat_bernstein_law(), m, e0);
      ASSERT_EQ(u.status, SimStatus::settled) << name(m);
      ASSERT_EQ(b.status, SimStatus::settled) << name(m);
      EXPECT_NEAR(*u.settling_time, *b.settling_time, exact ? 0.0 : 2.5e-3) << name(m);  // 0 or ≤ 2 steps
      EXPECT_NEAR(u.peak_u, b.peak_u, tol * b.peak_u) << name(m);
      const auto& ut = u.trajectory->e;
      const auto& bt = b.trajectory->e;
      ASSERT_EQ(ut.size(), bt.size());
      double worst = 0.0, worst_sigma = 0.0;
      for (std::size_t i = 0; i < ut.size(); ++i)
        for (int j = 0; j < 2; ++j) worst = std::max(worst, std::abs(ut[i][j] - bt[i][j]));
      for (const auto& s : u.trajectory->sigma) worst_sigma = std::max(worst_sigma, std::abs(s[0]));
      EXPECT_LE(worst, tol) << name(m);
      EXPECT_LE(worst_sigma, exact ? 0.0 : 1e-5) << name(m);  // never leaves σ = 0
    }
  }
}

TEST(IntegralStart, BelowOneTheFirstControlHasTheReachingTerm) {
  const std::vector<double> e0{1.0, -2.0};
  const double u0 = -3.0 * signed_power(1.0, 0.6 / (1.0 + 0.4)) - 4.0 * signed_power(-2.0, 0.6);
  for (double iota : {0.0, 0.5}) {
    const SimResult r = run(uchosma_law(iota), SimulationMethod::euler, e0);
    const double s0 = (1.0 - iota) * e0[1];
    const double phi1 = signed_power(s0, 0.5) + 2.0 * signed_power(s0, 1.5);
    EXPECT_NEAR(r.trajectory->u.front()[0], u0 - 4.0 * phi1, 1e-12) << iota;
    EXPECT_NEAR(r.trajectory->sigma.front()[0], s0, 1e-15) << iota;
  }
}

TEST(IntegralStart, OneStillRejectsAMatchedDisturbance) {
  // |d'| ≤ 0.5 ≤ Δ with λ = (4, 5) > (2√0.5, 2·0.5): Theorem 1's super-twisting part holds σ = 0
  // and the loop settles; v estimates −d.
  const auto d = [](double t) { return 0.5 * std::sin(t) + 0.2; };
  const SimResult r = run(uchosma_law(1.0), SimulationMethod::implicit, {1.0, -2.0}, d);
  ASSERT_EQ(r.status, SimStatus::settled);
  const auto& tr = *r.trajectory;
  const std::size_t last = tr.t.size() - 1;
  EXPECT_NEAR(tr.disturbance_estimate[last][0], tr.disturbance[last][0], 1e-2);
}

}  // namespace
}  // namespace uchosma::testing
