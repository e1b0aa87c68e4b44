// Metrics and statuses against closed forms of explicit Euler on x' = −k x (docs/theory.md §10).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim/doubles.hpp"
#include "uchosma/problem/problem_file.hpp"

namespace uchosma::testing {
namespace {

// x' = u, u = −k x, Euler: x_j = x0 (1 − kh)^j, u_j = −k x_j.
struct FirstOrder : ::testing::Test {
  double k = 2.0, h = 1e-3, T = 5.0, x0 = 3.0, eps = 1e-3;
  ClosedLoop loop = make_loop(std::make_shared<ChainDouble>(1),
                              {std::make_shared<LinearLaw>(std::vector<double>{2.0})});
  SimOptions opt = options(SimulationMethod::euler, 1e-3, 5.0, 1e-3);
};

TEST_F(FirstOrder, SettlingTimeIsTheFirstGridPointOfTheLastStretchInsideTheBall) {
  const SimResult r = simulate(loop, {x0}, opt);
  ASSERT_EQ(r.status, SimStatus::settled);
  // Smallest j with x0 q^j ≤ ε.
  const double q = 1.0 - k * h;
  long long j = 0;
  for (double x = x0; x > eps; x *= q) ++j;
  ASSERT_TRUE(r.settling_time.has_value());
  EXPECT_DOUBLE_EQ(*r.settling_time, static_cast<double>(j) * h);
  EXPECT_EQ(r.steps, 5000);
  EXPECT_DOUBLE_EQ(r.t_end, T);
}

TEST_F(FirstOrder, IntegralsPeakAndTotalVariationMatchTheGeometricSums) {
  const SimResult r = simulate(loop, {x0}, opt);
  const double q = 1.0 - k * h;
  const long long K = 5000;
  double iu2 = 0.0, itae = 0.0, x = x0;
  for (long long j = 0; j < K; ++j, x *= q) {
    iu2 += h * k * k * x * x;
    itae += h * (static_cast<double>(j) * h) * std::abs(x);
  }
  const double xK = x0 * std::pow(q, static_cast<double>(K));
  EXPECT_NEAR(r.integral_u2, iu2, 1e-10 * iu2);
  EXPECT_NEAR(r.itae, itae, 1e-10 * itae);
  EXPECT_DOUBLE_EQ(r.peak_u, k * x0);
  // u is monotone, so the total variation telescopes to |u_0 − u_K|.
  EXPECT_NEAR(r.total_variation, k * (x0 - xK), 1e-12);
  // Closed form of the geometric sum ∫u² ≈ h k² x0² (1 − q^{2K}) / (1 − q²).
  EXPECT_NEAR(r.integral_u2, h * k * k * x0 * x0 * (1 - std::pow(q, 2.0 * K)) / (1 - q * q), 1e-9);
}

TEST_F(FirstOrder, NotSettledWhenOutsideTheBallAtTheEnd) {
  opt.horizon = 1.0;  // x(1) ≈ 3 e^{−2} ≫ ε
  const SimResult r = simulate(loop, {x0}, opt);
  EXPECT_EQ(r.status, SimStatus::not_settled);
  EXPECT_FALSE(r.settling_time.has_value());
  EXPECT_EQ(r.sup_sigma_after_settling, 0.0);
}

TEST_F(FirstOrder, StartingInsideTheBallSettlesAtZero) {
  const SimResult r = simulate(loop, {0.5 * eps}, opt);
  ASSERT_EQ(r.status, SimStatus::settled);
  EXPECT_EQ(*r.settling_time, 0.0);
}

TEST_F(FirstOrder, WorkLimitStopsWithoutASettlingTime) {
  opt.settings.max_steps = 100;
  const SimResult r = simulate(loop, {x0}, opt);
  EXPECT_EQ(r.status, SimStatus::work_limit);
  EXPECT_FALSE(r.settling_time.has_value());
  EXPECT_EQ(r.steps, 100);
  EXPECT_NE(r.message.find("work limit"), std::string::npos);
}

// Settling needs a dwell: inside the ball for at least SimOptions::effective_dwell() before T.
TEST(Dwell, DefaultIsFivePercentOfTheHorizonAtLeastHundredStepsAtMostHalf) {
  SimOptions o = options(SimulationMethod::euler, 1e-3, 5.0);
  EXPECT_DOUBLE_EQ(o.effective_dwell(), 0.25);   // 5 % of 5 s
  o.horizon = 1.0;
  EXPECT_DOUBLE_EQ(o.effective_dwell(), 0.1);    // 100 steps of 1e-3 > 5 % of 1 s
  o.horizon = 0.15;
  EXPECT_DOUBLE_EQ(o.effective_dwell(), 0.075);  // 100 steps would be 2/3 of the horizon
  o.dwell = 0.03;
  EXPECT_DOUBLE_EQ(o.effective_dwell(), 0.03);   // given
  o.dwell = 0.0;
  EXPECT_DOUBLE_EQ(o.effective_dwell(), 0.0);
  std::string why;
  o.dwell = 0.15;  // the whole horizon
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("dwell"), std::string::npos) << why;
  o.dwell = std::nan("");
  EXPECT_FALSE(o.IsValid(&why));
}

TEST(Dwell, TheProblemsDwellReachesTheSimulation) {
  const std::string base = "name = \"lin\"\n[plant]\nkind = \"chain\"\norder = 1\n[controller]\nkind = \"linear\"\n"
                           "k = [1]\n[scenario]\nhorizon = 4.0\n";
  EXPECT_EQ(sim_options_from_problem(parse_problem(base + "dwell = 0.5\n", "mem.toml")).effective_dwell(), 0.5);
  // Absent: 5 % of the 4 s horizon (100 steps of the default 1e-4 s are less).
  EXPECT_DOUBLE_EQ(sim_options_from_problem(parse_problem(base, "mem.toml")).effective_dwell(), 0.2);
}

TEST_F(FirstOrder, EnteringTheBallWithinTheDwellIsNotSettledAndSaysWhen) {
  const double q = 1.0 - k * h;
  long long j = 0;
  for (double x = x0; x > eps; x *= q) ++j;
  const double entry = static_cast<double>(j) * h;  // ≈ 4.003 s, closed form as above
  // Horizon 0.2 s after the entry: inside at T, but for less than the 0.25 s default dwell.
  opt.horizon = entry + 0.2;
  ASSERT_DOUBLE_EQ(opt.effective_dwell(), 0.05 * opt.horizon > 0.1 ? 0.05 * opt.horizon : 0.1);
  ASSERT_GT(opt.effective_dwell(), 0.2);
  const SimResult late = simulate(loop, {x0}, opt);
  EXPECT_EQ(late.status, SimStatus::not_settled);
  EXPECT_FALSE(late.settling_time.has_value());
  ASSERT_TRUE(late.entered_at.has_value());
  EXPECT_DOUBLE_EQ(*late.entered_at, entry);
  EXPECT_EQ(late.sup_sigma_after_settling, 0.0);
  EXPECT_NE(describe_settling(late).find("too late to confirm"), std::string::npos) << describe_settling(late);
  // A dwell of 0.2 s (what the run had) or less confirms it: settled at the same time.
  for (double dwell : {0.2, 0.1, 0.0}) {
    opt.dwell = dwell;
    const SimResult r = simulate(loop, {x0}, opt);
    ASSERT_EQ(r.status, SimStatus::settled) << "dwell " << dwell;
    EXPECT_DOUBLE_EQ(*r.settling_time, entry);
    EXPECT_FALSE(r.entered_at.has_value());
  }
  // One step less than the dwell is too late.
  opt.dwell = 0.2 + h;
  EXPECT_EQ(simulate(loop, {x0}, opt).status, SimStatus::not_settled);
}

TEST_F(FirstOrder, ARunOutsideTheBallAtTheEndHasNoEntryTime) {
  opt.horizon = 1.0;
  const SimResult r = simulate(loop, {x0}, opt);
  EXPECT_EQ(r.status, SimStatus::not_settled);
  EXPECT_FALSE(r.entered_at.has_value());
}

// The rule is the engines' shared metric, but each engine feeds it: every method, from the
// entry time of its own run over a horizon long enough to confirm it.
TEST(Dwell, EveryMethodReportsALateEntryAsNotSettled) {
  const ClosedLoop loop = make_loop(std::make_shared<ChainDouble>(1),
                                    {std::make_shared<LinearLaw>(std::vector<double>{2.0})});
  for (SimulationMethod m : {SimulationMethod::euler, SimulationMethod::implicit, SimulationMethod::sampled}) {
    SimOptions o = options(m, 1e-3, 8.0);
    const SimResult full = simulate(loop, {3.0}, o);
    EXPECT_EQ(full.engine, m == SimulationMethod::sampled ? SimEngine::sampled : SimEngine::scalar_fixed_step);
    ASSERT_EQ(full.status, SimStatus::settled);
    const double entry = *full.settling_time;
    o.horizon = entry + 0.05;  // dwell: 100 steps = 0.1 s > 0.05 s
    const SimResult late = simulate(loop, {3.0}, o);
    EXPECT_EQ(late.status, SimStatus::not_settled) << name(m);
    ASSERT_TRUE(late.entered_at.has_value()) << name(m);
    EXPECT_DOUBLE_EQ(*late.entered_at, entry) << name(m);
    o.dwell = 0.05;
    const SimResult confirmed = simulate(loop, {3.0}, o);
    ASSERT_EQ(confirmed.status, SimStatus::settled) << name(m);
    EXPECT_DOUBLE_EQ(*confirmed.settling_time, entry) << name(m);
  }
}

TEST(Divergence, AboveTheLimitStopsEarlyWithStatusDiverged) {
  const ClosedLoop loop = make_loop(std::make_shared<UnstableDouble>(1.0),
                                    {std::make_shared<LinearLaw>(std::vector<double>{0.0})});
  SimOptions opt = options(SimulationMethod::euler, 1e-3, 100.0);
  opt.divergence_limit = 1e3;
  const SimResult r = simulate(loop, {1.0}, opt);
  EXPECT_EQ(r.status, SimStatus::diverged);
  EXPECT_FALSE(r.settling_time.has_value());
  // x_j = (1 + h)^j crosses 1e3 at j = ceil(ln 1e3 / ln 1.001): no work after that.
  EXPECT_EQ(r.steps, static_cast<long long>(std::ceil(std::log(1e3) / std::log(1.001))));
  EXPECT_NE(r.message.find("divergence limit"), std::string::npos);
}

TEST(Divergence, NonFiniteControlIsDiverged) {
  const ClosedLoop loop =
      make_loop(std::make_shared<ChainDouble>(1), {std::make_shared<NanLaw>()});
  for (SimulationMethod m : {SimulationMethod::euler, SimulationMethod::implicit,
                             SimulationMethod::sampled}) {
    const SimResult r = simulate(loop, {1.0}, options(m, 1e-3, 1.0));
    EXPECT_EQ(r.status, SimStatus::diverged);
    EXPECT_EQ(r.steps, 0);
    EXPECT_NE(r.message.find("not finite"), std::string::npos);
  }
}

TEST(Settling, UsesTheLastExitNotTheFirstEntry) {
  // Lightly damped oscillator: enters and leaves the ε-ball many times before it stays.
  const ClosedLoop loop = make_loop(std::make_shared<ChainDouble>(2),
                                    {std::make_shared<LinearLaw>(std::vector<double>{25.0, 0.5})});
  SimOptions opt = options(SimulationMethod::euler, 1e-3, 40.0, 0.05);
  opt.record_trajectory = true;  // every step
  const SimResult r = simulate(loop, {1.0, 0.0}, opt);
  ASSERT_EQ(r.status, SimStatus::settled);
  ASSERT_TRUE(r.trajectory);
  const Trajectory& tr = *r.trajectory;
  ASSERT_EQ(tr.t.size(), 40001u);
  // Independent computation from the full trajectory.
  std::size_t last_out = 0;
  bool any_out = false, first_in_found = false;
  double first_in = 0.0;
  for (std::size_t j = 0; j < tr.t.size(); ++j) {
    const bool in = std::max(std::abs(tr.e[j][0]), std::abs(tr.e[j][1])) <= opt.eps;
    if (!in) {
      last_out = j;
      any_out = true;
    } else if (!first_in_found) {
      first_in_found = true;
      first_in = tr.t[j];
    }
  }
  ASSERT_TRUE(any_out);
  EXPECT_DOUBLE_EQ(*r.settling_time, tr.t[last_out + 1]);
  EXPECT_GT(*r.settling_time, first_in + 1.0);
}

TEST(Trajectory, DecimatedToTheRequestedRateAndEndsAtTheHorizon) {
  const ClosedLoop loop = make_loop(std::make_shared<ChainDouble>(1),
                                    {std::make_shared<LinearLaw>(std::vector<double>{1.0})});
  SimOptions opt = options(SimulationMethod::euler, 1e-3, 2.0005);
  opt.record_trajectory = true;
  opt.output_rate = 100.0;  // every 10th step
  const SimResult r = simulate(loop, {1.0}, opt);
  ASSERT_TRUE(r.trajectory);
  EXPECT_EQ(r.steps, 2001);  // 2000 steps of 1e-3 and a last one of 5e-4
  EXPECT_EQ(r.trajectory->t.size(), 202u);
  EXPECT_DOUBLE_EQ(r.trajectory->t[1], 0.01);
  EXPECT_DOUBLE_EQ(r.trajectory->t.back(), 2.0005);
  // The metric is not affected by decimation.
  opt.record_trajectory = false;
  EXPECT_EQ(simulate(loop, {1.0}, opt).itae, r.itae);
}

TEST(Status, NamesRoundTrip) {
  for (SimStatus s : {SimStatus::settled, SimStatus::not_settled, SimStatus::diverged,
                      SimStatus::work_limit}) {
    SimStatus back = SimStatus::diverged;
    ASSERT_TRUE(parse_sim_status(to_string(s), &back));
    EXPECT_EQ(back, s);
  }
  SimStatus dummy;
  EXPECT_FALSE(parse_sim_status("settle", &dummy));
}

TEST(Options, InvalidOptionsNameTheField) {
  SimOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.settings.step = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("simulation.step"), std::string::npos);
  o = SimOptions{};
  o.eps = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("eps"), std::string::npos);
  o = SimOptions{};
  o.settings.method = SimulationMethod::sampled;
  o.settings.sample_period = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("sample_period"), std::string::npos);
  o = SimOptions{};
  o.settings.u_limit = {-1.0};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("u_limit[0]"), std::string::npos);
}

TEST(Misuse, WrongInitialConditionLengthOrBadOptionsThrow) {
  const ClosedLoop loop = make_loop(std::make_shared<ChainDouble>(2),
                                    {std::make_shared<LinearLaw>(std::vector<double>{1.0, 1.0})});
  const SimOptions opt = options(SimulationMethod::euler, 1e-3, 1.0);
  EXPECT_THROW(simulate(loop, {1.0}, opt), std::invalid_argument);
  EXPECT_THROW(simulate(loop, {1.0, std::nan("")}, opt), std::invalid_argument);
  SimOptions bad = opt;
  bad.horizon = 0.0;
  EXPECT_THROW(simulate(loop, {1.0, 0.0}, bad), std::invalid_argument);
  // Controller order different from the loop's.
  const ClosedLoop wrong = make_loop(std::make_shared<ChainDouble>(2),
                                     {std::make_shared<LinearLaw>(std::vector<double>{1.0})});
  EXPECT_THROW(simulate(wrong, {1.0, 0.0}, opt), std::invalid_argument);
  const ClosedLoop missing = make_loop(std::make_shared<TwoChainsDouble>(1, 1),
                                       {std::make_shared<LinearLaw>(std::vector<double>{1.0})});
  EXPECT_THROW(simulate(missing, {1.0, 0.0}, opt), std::invalid_argument);
}

TEST(Saturation, PeakInputNeverExceedsTheLimit) {
  const ClosedLoop loop = make_loop(std::make_shared<ChainDouble>(2),
                                    {std::make_shared<LinearLaw>(std::vector<double>{4.0, 4.0})});
  for (SimulationMethod m : {SimulationMethod::euler, SimulationMethod::sampled}) {
    SimOptions opt = options(m, 1e-3, 10.0);
    opt.settings.sample_period = 1e-3;
    opt.settings.u_limit = {2.5};
    const SimResult r = simulate(loop, {10.0, 0.0}, opt);
    EXPECT_EQ(r.peak_u, 2.5);
    opt.settings.u_limit.clear();
    EXPECT_EQ(simulate(loop, {10.0, 0.0}, opt).peak_u, 40.0);
  }
}

}  // namespace
}  // namespace uchosma::testing
