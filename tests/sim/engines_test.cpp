// Engines against closed forms, symmetries and each other, on test doubles.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <cmath>
#include <cstring>

#include "sim/doubles.hpp"
#include "../../lib/src/sim/engine.hpp"  // white-box: the fast φ
#include "uchosma/controllers/implicit_super_twisting.hpp"

namespace uchosma::testing {
namespace {


SuperTwistingGains sta_gains(double l1, double l2, double m1, double m2) {
  SuperTwistingGains g;
  g.lambda1 = l1;
  g.lambda2 = l2;
  g.mu1 = m1;
  g.mu2 = m2;
  return g;
}

// Final state of a run recorded at its last point.
std::vector<double> final_state(const ClosedLoop& loop, const std::vector<double>& e0,
                                SimOptions opt) {
  opt.record_trajectory = true;
  opt.output_rate = 1.0 / opt.horizon;
  const SimResult r = simulate(loop, e0, opt);
  EXPECT_TRUE(r.trajectory.has_value());
  return r.trajectory->x.back();
}

// ---- double integrator under linear feedback vs the matrix exponential -----------------------
struct DoubleIntegrator : ::testing::Test {
  // x'' = −2x − 3x': eigenvalues −1, −2.
  ClosedLoop loop = make_loop(std::make_shared<ChainDouble>(2),
                              {std::make_shared<LinearLaw>(std::vector<double>{2.0, 3.0})});
  std::vector<double> x0 = {1.0, -0.5};
  double T = 2.0;

  Eigen::Vector2d exact(double t) const {
    Eigen::Matrix2d A;
    A << 0, 1, -2, -3;
    return (A * t).exp() * Eigen::Vector2d(x0[0], x0[1]);
  }
  double error(SimulationMethod m, double h, double Ts = 0.0) const {
    SimOptions o = options(m, h, T);
    if (Ts > 0) o.settings.sample_period = Ts;
    const std::vector<double> x = final_state(loop, x0, o);
    const Eigen::Vector2d ex = exact(T);
    return std::max(std::abs(x[0] - ex[0]), std::abs(x[1] - ex[1]));
  }
};

TEST_F(DoubleIntegrator, EulerConvergesToTheMatrixExponentialAtFirstOrder) {
  // Hand check of the 2×2 closed form: x1(t) = (2 x1 + x2) e^{−t} − (x1 + x2) e^{−2t}.
  const Eigen::Vector2d ex = exact(T);
  EXPECT_NEAR(ex[0], (2 * x0[0] + x0[1]) * std::exp(-T) - (x0[0] + x0[1]) * std::exp(-2 * T),
              1e-14);
  const double e1 = error(SimulationMethod::euler, 1e-3);
  const double e2 = error(SimulationMethod::euler, 5e-4);
  const double e3 = error(SimulationMethod::euler, 2.5e-4);
  EXPECT_LT(e1, 1e-3);
  // First order: halving h halves the error (ratio 2 ± 5 %).
  EXPECT_NEAR(e1 / e2, 2.0, 0.1);
  EXPECT_NEAR(e2 / e3, 2.0, 0.1);
}

TEST_F(DoubleIntegrator, SampledWithExactHoldTendsToTheContinuousSolution) {
  // Zero-order hold at Ts is first-order accurate in Ts as well, and the RK4 propagation
  // between samples is far more accurate than that.
  const double e1 = error(SimulationMethod::sampled, 1e-3, 1e-3);
  const double e2 = error(SimulationMethod::sampled, 5e-4, 5e-4);
  EXPECT_LT(e1, 1e-3);
  EXPECT_NEAR(e1 / e2, 2.0, 0.1);
}

TEST_F(DoubleIntegrator, SampledTendsToEulerAsTheSamplePeriodShrinks) {
  // Both are O(h) from the exact solution, so their difference is O(h) too.
  auto diff = [&](double h) {
    SimOptions se = options(SimulationMethod::euler, h, T);
    SimOptions ss = options(SimulationMethod::sampled, h, T);
    ss.settings.sample_period = h;
    const std::vector<double> a = final_state(loop, x0, se), b = final_state(loop, x0, ss);
    return std::max(std::abs(a[0] - b[0]), std::abs(a[1] - b[1]));
  };
  const double d1 = diff(2e-3), d2 = diff(1e-3), d3 = diff(5e-4);
  EXPECT_LT(d3, d2);
  EXPECT_LT(d2, d1);
  EXPECT_NEAR(d1 / d2, 2.0, 0.2);
  EXPECT_NEAR(d2 / d3, 2.0, 0.2);
}

TEST_F(DoubleIntegrator, SettlingTimeAgreesWithTheExactSolutionAndHalvingTheStep) {
  const double eps = 1e-3;
  // Exact settling time from the closed form on a fine grid (the last exit from the ball).
  double ts_exact = 0.0;
  const double dt = 1e-5;
  for (double t = 0; t <= 20.0; t += dt) {
    const Eigen::Vector2d x = exact(t);
    if (std::max(std::abs(x[0]), std::abs(x[1])) > eps) ts_exact = t + dt;
  }
  SimOptions o = options(SimulationMethod::euler, 1e-3, 20.0, eps);
  const SimResult a = simulate(loop, x0, o);
  o.settings.step = 5e-4;
  const SimResult b = simulate(loop, x0, o);
  ASSERT_EQ(a.status, SimStatus::settled);
  ASSERT_EQ(b.status, SimStatus::settled);
  // Stated tolerance: the settling time moves by O(h) when h halves (here ≤ 5 h).
  EXPECT_NEAR(*a.settling_time, *b.settling_time, 5 * 1e-3);
  EXPECT_NEAR(*b.settling_time, ts_exact, 5 * 5e-4);
}

// ---- implicit super-twisting solve (the shared one the implicit engine uses) --------------------
// φ1, φ2 written out with std::pow (docs/theory.md §4), independent of sta_phis' √ forms.
double phi1_pow(const SuperTwistingGains& g, double z) {
  const double sg = z > 0 ? 1.0 : (z < 0 ? -1.0 : 0.0), a = std::abs(z);
  return sg * (g.mu1 * std::pow(a, 0.5) + g.mu2 * std::pow(a, 1.5));
}
double phi2_pow(const SuperTwistingGains& g, double z) {
  const double sg = z > 0 ? 1.0 : (z < 0 ? -1.0 : 0.0), a = std::abs(z);
  const double lin = g.phi2 == Phi2Form::corrected ? z : a;
  return 0.5 * g.mu1 * g.mu1 * sg + 2.0 * g.mu1 * g.mu2 * lin + 1.5 * g.mu2 * g.mu2 * sg * a * a;
}

TEST(ImplicitSolve, SolvesTheMonotoneEquationAndIsSetValuedAtZero) {
  for (bool corrected : {true, false}) {
    SuperTwistingGains g = sta_gains(4.4, 3.0, 2.0, 4.0);
    g.phi2 = corrected ? Phi2Form::corrected : Phi2Form::as_printed;
    const double h = 1e-3, a = h * g.lambda1, b = h * h * g.lambda2;
    const double jump = 0.5 * b * g.mu1 * g.mu1;
    for (double w : {1e-12, -1e-9, 5e-6, -5e-6, 1e-3, -0.7, 3.0, -1e4, 1e9}) {
      const auto s = solve_implicit_super_twisting(g, a, b, w);
      if (std::abs(w) <= jump) {
        EXPECT_EQ(s.z, 0.0);
        EXPECT_NEAR(b * s.phi2, w, 1e-20);
      } else {
        const double p1 = phi1_pow(g, s.z), p2 = phi2_pow(g, s.z);
        EXPECT_NE(s.z, 0.0);
        EXPECT_EQ(std::signbit(s.z), std::signbit(w));
        EXPECT_NEAR(s.z + a * p1 + b * p2, w, 1e-13 * std::max(1.0, std::abs(w))) << w;
      }
    }
  }
}

TEST(ImplicitSolve, PhisAgainstTheirPowForms) {
  const StaLaw g = sta_gains(1.0, 1.0, 1.0, 1.0).law();
  double p1, p2;
  sta_phis(g, 0.25, &p1, &p2);
  EXPECT_DOUBLE_EQ(p1, 0.625);  // docs/theory.md §4 check values
  EXPECT_DOUBLE_EQ(p2, 1.09375);
  sta_phis(g, -0.25, &p1, &p2);
  EXPECT_DOUBLE_EQ(p2, -1.09375);
  for (bool corrected : {true, false}) {
    SuperTwistingGains g2 = sta_gains(3.0, 2.0, 2.0, 4.0);
    g2.phi2 = corrected ? Phi2Form::corrected : Phi2Form::as_printed;
    for (double s : {-30.0, -1.0, -1e-7, 0.0, 2e-5, 0.3, 17.0}) {
      sta_phis(g2.law(), s, &p1, &p2);
      EXPECT_NEAR(p1, phi1_pow(g2, s), 1e-12 * (1 + std::abs(p1))) << s;
      EXPECT_NEAR(p2, phi2_pow(g2, s), 1e-12 * (1 + std::abs(p2))) << s;
    }
  }
}

// ---- super-twisting loops ---------------------------------------------------------------------
ClosedLoop sta_loop(SuperTwistingGains g, std::function<double(double)> d = {}, bool split = true) {
  return make_loop(std::make_shared<ChainDouble>(1, std::move(d)),
                   {std::make_shared<UniformStaDouble>(g, split)});
}

double settle(const ClosedLoop& loop, std::vector<double> ic, SimOptions o) {
  const SimResult r = simulate(loop, ic, o);
  EXPECT_EQ(r.status, SimStatus::settled) << r.message;
  return r.settling_time.value_or(-1.0);
}

TEST(SuperTwisting, HomogeneityOfTheStandardAlgorithm) {
  // Standard STA (μ1 = 1, μ2 = 0), no disturbance: (z1, z2, t) → (κ² z1, κ z2, κ t) maps
  // solutions to solutions, and the implicit discretisation keeps the symmetry exactly when
  // h → κ h. It reaches z = 0 exactly, so ε = 1e-12 measures the time to reach the origin.
  const ClosedLoop loop = sta_loop(sta_gains(1.5, 1.1, 1.0, 0.0));
  const double h = 1e-4;
  const std::vector<double> z0 = {0.8, -0.3};
  const double T1 = settle(loop, z0, options(SimulationMethod::implicit, h, 20.0, 1e-12));
  ASSERT_GT(T1, 0.5);
  for (double kappa : {2.0, 3.0}) {
    const double Tk = settle(loop, {kappa * kappa * z0[0], kappa * z0[1]},
                             options(SimulationMethod::implicit, kappa * h, 20.0 * kappa, 1e-12));
    EXPECT_NEAR(Tk, kappa * T1, 1.01 * kappa * h) << "kappa " << kappa;
  }
  // Continuous-time law (same h for both, explicit Euler, ε scaled with the z1 weight κ²):
  // the settling time scales by κ within a few steps.
  const double Te = settle(loop, z0, options(SimulationMethod::euler, h, 20.0, 1e-4));
  const double Te2 = settle(loop, {4 * z0[0], 2 * z0[1]}, options(SimulationMethod::euler, h, 40.0, 4e-4));
  EXPECT_NEAR(Te2, 2 * Te, 0.05 * Te);
}

TEST(SuperTwisting, TimeScalingDividesTheSettlingTimeByC) {
  // (λ1, λ2, Δ) → (c λ1, c² λ2, c² Δ): σ̃(t) = σ(ct), z̃2 = c z2(ct), F̃(t) = c F(ct). With
  // h → h/c the implicit discretisation is equivalent step by step.
  const SuperTwistingGains g = sta_gains(4.4, 3.0, 2.0, 4.0);
  const double c = 2.5, h = 1e-4;
  const ClosedLoop base = sta_loop(g, [](double t) { return 0.4 * std::sin(t); });
  const ClosedLoop scaled = sta_loop(sta_gains(c * g.lambda1, c * c * g.lambda2, g.mu1, g.mu2),
                                     [c](double t) { return c * 0.4 * std::sin(c * t); });
  SimOptions o = options(SimulationMethod::implicit, h, 10.0, 1e-3);
  o.record_trajectory = true;
  SimOptions os = options(SimulationMethod::implicit, h / c, 10.0 / c, 1e-3);
  os.record_trajectory = true;
  const std::vector<double> z0 = {3.0, -1.0};
  const SimResult a = simulate(base, z0, o);
  const SimResult b = simulate(scaled, {z0[0], c * z0[1]}, os);
  ASSERT_EQ(a.trajectory->t.size(), b.trajectory->t.size());
  for (std::size_t j = 0; j < a.trajectory->t.size(); j += 997) {
    EXPECT_NEAR(b.trajectory->t[j], a.trajectory->t[j] / c, 1e-12);
    EXPECT_NEAR(b.trajectory->e[j][0], a.trajectory->e[j][0], 1e-9);
    EXPECT_NEAR(b.trajectory->disturbance_estimate[j][0],
                c * a.trajectory->disturbance_estimate[j][0], 1e-8);
  }
  // Settling times without disturbance (exact zero reached, ε = 1e-12): T/c exactly.
  const ClosedLoop base0 = sta_loop(g);
  const ClosedLoop scaled0 = sta_loop(sta_gains(c * g.lambda1, c * c * g.lambda2, g.mu1, g.mu2));
  const double T = settle(base0, z0, options(SimulationMethod::implicit, h, 10.0, 1e-12));
  const double Tc =
      settle(scaled0, {z0[0], c * z0[1]}, options(SimulationMethod::implicit, h / c, 10.0 / c, 1e-12));
  EXPECT_NEAR(Tc, T / c, 1.01 * h / c);
  // Explicit Euler with the same h (not step-equivalent): T/c within 2 %.
  // ε above the O(h λ2 μ1²) chattering of v, scaled like z2 (so z1 counts at 1e-2 · c).
  const double Te = settle(base0, z0, options(SimulationMethod::euler, h / 10, 10.0, 1e-2));
  const double Tec = settle(scaled0, {z0[0], c * z0[1]},
                            options(SimulationMethod::euler, h / 10, 10.0, c * 1e-2));
  EXPECT_NEAR(Tec, Te / c, 0.02 * Te / c);
}

TEST(SuperTwisting, ImplicitStaysExactlyOnTheSlidingSetWhileTheDisturbanceRateIsBelowTheJump) {
  // |Ḟ| ≤ 0.5 < λ2 μ1²/2 = 1.5: once σ = 0 the implicit update keeps it there (no chattering).
  const SuperTwistingGains g = sta_gains(1.5, 3.0, 1.0, 0.5);
  const ClosedLoop loop = sta_loop(g, [](double t) { return 0.5 * std::sin(t); });
  SimOptions o = options(SimulationMethod::implicit, 1e-3, 15.0, 1e-3);
  o.record_trajectory = true;
  const std::vector<double> z0 = {2.0, 0.5};
  const SimResult imp = simulate(loop, z0, o);
  ASSERT_EQ(imp.status, SimStatus::settled);
  // The sliding set (σ = 0, v = −F) is reached in finite time; from then on σ stays at zero up to
  // rounding (1e-20 here), and −v tracks F with the one-step lag of the discretisation, h |Ḟ|.
  const Trajectory& tr = *imp.trajectory;
  std::size_t last_off = 0;
  for (std::size_t j = 0; j < tr.t.size(); ++j)
    if (std::abs(tr.sigma[j][0]) > 1e-14) last_off = j;
  EXPECT_LT(tr.t[last_off], 3.0);
  double est_err = 0.0;
  for (std::size_t j = last_off + 1; j < tr.t.size(); ++j)
    est_err = std::max(est_err, std::abs(tr.disturbance_estimate[j][0] - tr.disturbance[j][0]));
  EXPECT_LE(est_err, 1e-3 * 0.5 + 1e-12);
  EXPECT_GT(est_err, 1e-3 * 0.5 * 0.9);
  // Explicit Euler on the same loop chatters: σ never stays at zero.
  o.settings.method = SimulationMethod::euler;
  const SimResult exp = simulate(loop, z0, o);
  double chatter = 0.0;
  for (std::size_t j = 0; j < exp.trajectory->t.size(); ++j)
    if (exp.trajectory->t[j] > 3.0) chatter = std::max(chatter, std::abs(exp.trajectory->sigma[j][0]));
  EXPECT_GT(chatter, 1e-8);
  EXPECT_LT(chatter, 1e-4);
}

TEST(SuperTwisting, ImplicitTakesTheLastSamplesControlFromTheImplicitStepToo) {
  // The control at t = T of a run ending there equals the control at t = T of a run going on
  // past it: the last grid point is no different from the others (it used to take the explicit
  // law, which in the sliding regime differs by about h |Ḟ| through v).
  const SuperTwistingGains g = sta_gains(1.5, 3.0, 1.0, 0.5);
  const ClosedLoop loop = sta_loop(g, [](double t) { return 0.5 * std::sin(t); });
  const double h = 1e-3;
  SimOptions o = options(SimulationMethod::implicit, h, 10.0, 1e-3);
  o.record_trajectory = true;
  const std::vector<double> z0 = {2.0, 0.5};
  const SimResult shorter = simulate(loop, z0, o);
  o.horizon = 10.0 + 20 * h;
  const SimResult longer = simulate(loop, z0, o);
  const Trajectory& a = *shorter.trajectory;
  const Trajectory& b = *longer.trajectory;
  ASSERT_EQ(a.t.size(), 10001u);
  ASSERT_GT(b.t.size(), a.t.size());
  const std::size_t K = a.t.size() - 1;
  ASSERT_EQ(b.t[K], a.t[K]);
  EXPECT_EQ(a.u[K][0], b.u[K][0]);
  // The explicit law at the same point would differ (the test can fail): −λ1 φ1(σ_K) + v_K.
  EXPECT_NE(a.u[K][0], -g.lambda1 * phi1(g, a.sigma[K][0]) - a.disturbance_estimate[K][0]);
  // Total variation and peak |u| of the shorter run are those of its recorded controls.
  double tv = 0.0, peak = 0.0;
  for (std::size_t j = 0; j <= K; ++j) {
    peak = std::max(peak, std::abs(a.u[j][0]));
    if (j > 0) tv += std::abs(a.u[j][0] - a.u[j - 1][0]);
  }
  EXPECT_EQ(shorter.peak_u, peak);
  EXPECT_NEAR(shorter.total_variation, tv, 1e-12 * tv);
}

TEST(SuperTwisting, ExplicitEulerDivergesFromAHugeStateWhereImplicitConverges) {
  // Uniform STA with the paper's Sec. 4.1 gains; at |σ| = 1e6 the ⌈σ⌋^{3/2}, ⌈σ⌋² terms are stiff:
  // h λ1 μ2 |σ|^{1/2} ≈ 18 ≫ 2.
  const ClosedLoop loop = sta_loop(sta_gains(4.4, 3.0, 2.0, 4.0));
  SimOptions o = options(SimulationMethod::euler, 1e-3, 10.0, 1e-3);
  const SimResult ex = simulate(loop, {1e6, 0.0}, o);
  EXPECT_EQ(ex.status, SimStatus::diverged);
  EXPECT_FALSE(ex.settling_time.has_value());
  EXPECT_LT(ex.steps, 100);  // stops as soon as it is known
  o.settings.method = SimulationMethod::implicit;
  const SimResult im = simulate(loop, {1e6, 0.0}, o);
  EXPECT_EQ(im.status, SimStatus::settled) << im.message;
  EXPECT_LT(*im.settling_time, 5.0);
}

TEST(SuperTwisting, FastPathAgreesWithTheGenericPath) {
  // The engine evaluates u_D from super_twisting() itself; hiding the split forces control().
  const SuperTwistingGains g = sta_gains(4.4, 3.0, 2.0, 4.0);
  auto d = [](double t) { return 2 + 4 * std::sin(t / 2) + 0.6 * std::sin(10 * t); };
  const ClosedLoop two = make_loop(std::make_shared<ChainDouble>(2, d),
                                   {std::make_shared<SplitLawDouble>(std::vector<double>{5, 6},
                                                                     std::vector<double>{1.0 / 3, 0.5}, g)});
  const SimResult a = simulate(two, {1.0, -2.0}, options(SimulationMethod::euler, 1e-4, 5.0));
  ASSERT_EQ(a.status, SimStatus::settled);
  // Same loop through UniformStaDouble with and without the split (first-order, IC (z1, z2)).
  // Before σ reaches zero the loop is smooth, so the two paths agree to rounding; afterwards
  // the discontinuous φ2 turns rounding differences into different chattering patterns, so only
  // averaged quantities are compared there.
  SimOptions o = options(SimulationMethod::euler, 1e-4, 0.3);
  o.record_trajectory = true;
  const SimResult fast = simulate(sta_loop(g, d), {1.0, 2.0}, o);
  // Without the split the IC is z1 only and v(0) = 0, i.e. z2(0) = F(0) = d(0) = 2.
  const SimResult slow = simulate(sta_loop(g, d, false), {1.0}, o);
  ASSERT_EQ(fast.trajectory->t.size(), slow.trajectory->t.size());
  for (std::size_t j = 0; j < fast.trajectory->t.size(); ++j) {
    EXPECT_NEAR(fast.trajectory->x[j][0], slow.trajectory->x[j][0], 1e-12);
    EXPECT_NEAR(fast.trajectory->u[j][0], slow.trajectory->u[j][0], 1e-9);
  }
  o.horizon = 5.0;
  o.record_trajectory = false;
  const SimResult fast5 = simulate(sta_loop(g, d), {1.0, 2.0}, o);
  const SimResult slow5 = simulate(sta_loop(g, d, false), {1.0}, o);
  EXPECT_NEAR(fast5.integral_u2, slow5.integral_u2, 1e-6 * slow5.integral_u2);
  EXPECT_NEAR(fast5.peak_u, slow5.peak_u, 1e-9 * slow5.peak_u);
}

TEST(SuperTwisting, AugmentedCoordinateCountsForSettling) {
  // z2 = v + F starts far from 0 while z1 = 0: the run is not settled at t = 0.
  const ClosedLoop loop = sta_loop(sta_gains(1.5, 1.1, 1.0, 0.0));
  const SimResult r = simulate(loop, {0.0, 1.0}, options(SimulationMethod::implicit, 1e-4, 10.0));
  ASSERT_EQ(r.status, SimStatus::settled);
  EXPECT_GT(*r.settling_time, 0.1);
}

// ---- batch ------------------------------------------------------------------------------------
bool identical(const SimResult& a, const SimResult& b) {
  auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  return a.status == b.status && a.settling_time == b.settling_time && a.steps == b.steps &&
         same(a.t_end, b.t_end) && same(a.peak_u, b.peak_u) &&
         same(a.total_variation, b.total_variation) && same(a.integral_u2, b.integral_u2) &&
         same(a.itae, b.itae) && same(a.sup_sigma_after_settling, b.sup_sigma_after_settling) &&
         same(a.disturbance_error_after_settling, b.disturbance_error_after_settling) &&
         a.message == b.message;
}

TEST(Batch, ResultsAreIdenticalForAnyThreadCountAndTheAggregateNamesTheWorstJob) {
  const SuperTwistingGains g = sta_gains(4.4, 3.0, 2.0, 4.0);
  const ClosedLoop loop = make_loop(
      std::make_shared<ChainDouble>(2, [](double t) { return 0.5 * std::sin(t); }),
      {std::make_shared<SplitLawDouble>(std::vector<double>{5, 6}, std::vector<double>{1.0 / 3, 0.5}, g)});
  std::vector<BatchJob> jobs;
  for (double a : {-3.0, -1.0, 0.5, 2.0})
    for (double b : {-2.0, 0.0, 1.5}) jobs.push_back({{a, b}, nullptr});
  // A job with its own loop that diverges (unstable plant, no control).
  auto unstable = std::make_shared<ClosedLoop>(make_loop(
      std::make_shared<UnstableDouble>(5.0), {std::make_shared<LinearLaw>(std::vector<double>{0.0})}));
  jobs.push_back({{1.0}, unstable});
  SimOptions o = options(SimulationMethod::euler, 1e-3, 6.0);
  o.divergence_limit = 1e6;
  const BatchSummary s1 = simulate_batch(loop, jobs, o, 1);
  const BatchSummary s2 = simulate_batch(loop, jobs, o, 2);
  const BatchSummary s3 = simulate_batch(loop, jobs, o, 3);
  ASSERT_EQ(s1.results.size(), jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    EXPECT_TRUE(identical(s1.results[i], s2.results[i])) << i;
    EXPECT_TRUE(identical(s1.results[i], s3.results[i])) << i;
    // and identical to a single simulate() call
    const ClosedLoop& cl = jobs[i].loop ? *jobs[i].loop : loop;
    EXPECT_TRUE(identical(s1.results[i], simulate(cl, jobs[i].e0, o))) << i;
  }
  EXPECT_EQ(s1.worst_job, static_cast<int>(jobs.size()) - 1);
  EXPECT_TRUE(std::isinf(s1.worst_settling_time));
  EXPECT_NEAR(s1.settled_fraction, 12.0 / 13.0, 1e-15);
  EXPECT_EQ(s1.worst_job, s3.worst_job);
  EXPECT_EQ(s1.peak_u_job, s2.peak_u_job);

  // Without the diverging job: the worst settling time is the max over jobs, at its job.
  jobs.pop_back();
  const BatchSummary s = simulate_batch(loop, jobs, o, 2);
  double worst = 0.0;
  int worst_job = -1;
  double peak = 0.0;
  int peak_job = -1;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    ASSERT_EQ(s.results[i].status, SimStatus::settled);
    if (*s.results[i].settling_time > worst) worst = *s.results[i].settling_time, worst_job = static_cast<int>(i);
    if (s.results[i].peak_u > peak) peak = s.results[i].peak_u, peak_job = static_cast<int>(i);
  }
  EXPECT_EQ(s.worst_settling_time, worst);
  EXPECT_EQ(s.worst_job, worst_job);
  EXPECT_EQ(s.peak_u, peak);
  EXPECT_EQ(s.peak_u_job, peak_job);
  EXPECT_EQ(s.settled_fraction, 1.0);
}

TEST(Batch, MultiLoopLayoutKeepsLoopsApart) {
  // Two independent loops: each settles as it would alone.
  const ClosedLoop both = make_loop(std::make_shared<TwoChainsDouble>(2, 1),
                                    {std::make_shared<LinearLaw>(std::vector<double>{2.0, 3.0}),
                                     std::make_shared<LinearLaw>(std::vector<double>{0.5})});
  const ClosedLoop a = make_loop(std::make_shared<ChainDouble>(2),
                                 {std::make_shared<LinearLaw>(std::vector<double>{2.0, 3.0})});
  const ClosedLoop b = make_loop(std::make_shared<ChainDouble>(1),
                                 {std::make_shared<LinearLaw>(std::vector<double>{0.5})});
  const SimOptions o = options(SimulationMethod::euler, 1e-3, 30.0);
  const SimResult rab = simulate(both, {1.0, 0.0, 2.0}, o);
  const SimResult ra = simulate(a, {1.0, 0.0}, o);
  const SimResult rb = simulate(b, {2.0}, o);
  EXPECT_EQ(*rab.settling_time, std::max(*ra.settling_time, *rb.settling_time));
  EXPECT_NEAR(rab.integral_u2, ra.integral_u2 + rb.integral_u2, 1e-12);
}

}  // namespace
}  // namespace uchosma::testing
