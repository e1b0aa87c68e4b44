// Levant's nested r-sliding controllers (kind nested_hosm, the paper's HODSMC of any order):
// closed forms at hand-computed points, the printed r = 2, 3, 4 formulas written out literally,
// the homogeneity of the law and of the reaching time, convergence of the chain σ^(r) = u + d,
// and the spec checks. Expected values come from the formulas of Levant 2003 (written here
// independently of the code under test) or from invariants, never from the code itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "uchosma/controllers/nested_hosm.hpp"
#include "uchosma/controllers/registry.hpp"

namespace uchosma {
namespace {

NestedHosmGains levant(int r, double alpha) { return NestedHosmGains{r, alpha, nested_hosm_default_beta(r)}; }

double sgn(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

// Levant 2003, Sec. 3, as printed (β = (1), (1, 2), (0.5, 1, 3)).
double printed_r2(double a, const double* s) { return -a * sgn(s[1] + std::sqrt(std::abs(s[0])) * sgn(s[0])); }
double printed_r3(double a, const double* s) {
  return -a * sgn(s[2] + 2.0 * std::pow(std::pow(std::abs(s[1]), 3) + s[0] * s[0], 1.0 / 6.0) *
                             sgn(s[1] + std::pow(std::abs(s[0]), 2.0 / 3.0) * sgn(s[0])));
}
double printed_r4(double a, const double* s) {
  const double inner = sgn(s[1] + 0.5 * std::pow(std::abs(s[0]), 0.75) * sgn(s[0]));
  const double mid = sgn(s[2] + std::pow(std::pow(s[1], 4) + std::pow(std::abs(s[0]), 3), 1.0 / 6.0) * inner);
  return -a * sgn(s[3] + 3.0 * std::pow(std::pow(s[2], 6) + std::pow(s[1], 4) + std::pow(std::abs(s[0]), 3), 1.0 / 12.0) * mid);
}

TEST(NestedHosm, LevantsBetaAndP) {
  EXPECT_TRUE(nested_hosm_default_beta(1).empty());
  EXPECT_EQ(nested_hosm_default_beta(2), (std::vector<double>{1.0}));
  EXPECT_EQ(nested_hosm_default_beta(3), (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(nested_hosm_default_beta(4), (std::vector<double>{0.5, 1.0, 3.0}));
  EXPECT_EQ(nested_hosm_p(1), 1);
  EXPECT_EQ(nested_hosm_p(2), 2);
  EXPECT_EQ(nested_hosm_p(3), 6);
  EXPECT_EQ(nested_hosm_p(4), 12);
}

TEST(NestedHosm, NormsAtHandComputedPoints) {
  // r = 3 at (σ, σ̇) = (8, −4): N1 = 8^(2/3) = 4, N2 = (|σ̇|³ + σ²)^(1/6) = (64 + 64)^(1/6) = 2^(7/6).
  const double x3[] = {8.0, -4.0, 100.0};
  EXPECT_NEAR(nested_hosm_norm(1, 3, x3), 4.0, 1e-14);
  EXPECT_NEAR(nested_hosm_norm(2, 3, x3), std::pow(2.0, 7.0 / 6.0), 1e-14);
  // r = 4 at (16, 8, 4): N1 = 16^(3/4) = 8, N2 = (|σ|³ + σ̇⁴)^(1/6) = (2·4096)^(1/6) = 2^(13/6),
  // N3 = (|σ|³ + σ̇⁴ + σ̈⁶)^(1/12) = (3·4096)^(1/12) = 2 · 3^(1/12).
  const double x4[] = {-16.0, 8.0, -4.0, 1.0};
  EXPECT_NEAR(nested_hosm_norm(1, 4, x4), 8.0, 1e-13);
  EXPECT_NEAR(nested_hosm_norm(2, 4, x4), std::pow(2.0, 13.0 / 6.0), 1e-13);
  EXPECT_NEAR(nested_hosm_norm(3, 4, x4), 2.0 * std::pow(3.0, 1.0 / 12.0), 1e-13);
  // r = 2: N1 = |σ|^(1/2).
  const double x2[] = {-9.0, 0.0};
  EXPECT_NEAR(nested_hosm_norm(1, 2, x2), 3.0, 1e-15);
  // Only σ .. σ^(i−1) enter N_i.
  const double y3[] = {8.0, -4.0, -1e6};
  EXPECT_EQ(nested_hosm_norm(2, 3, y3), nested_hosm_norm(2, 3, x3));
}

TEST(NestedHosm, NormDoesNotOverflow) {
  // |σ̇|³ overflows for |σ̇| = 1e120, yet N2 = (|σ̇|³ + σ²)^(1/6) ≈ |σ̇|^(1/2) = 1e60.
  const double x[] = {1.0, 1e120, 0.0};
  const double n = nested_hosm_norm(2, 3, x);
  EXPECT_TRUE(std::isfinite(n));
  EXPECT_NEAR(n / 1e60, 1.0, 1e-12);
  const double z[] = {0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(nested_hosm_norm(3, 4, z), 0.0);
}

TEST(NestedHosm, SignStructureAtHandComputedPoints) {
  const double a = 3.0;
  // r = 1: u = −α sign σ.
  {
    const auto g = levant(1, a);
    for (double s : {-2.0, 0.5}) EXPECT_EQ(nested_hosm_control(g, &s), -a * sgn(s));
    const double zero = 0.0;
    EXPECT_EQ(nested_hosm_control(g, &zero), 0.0);
  }
  // r = 2: σ̇ + |σ|^(1/2) sign σ at σ = 4: σ̇ = −1 → +1 (u = −α), σ̇ = −3 → −1 (u = +α),
  // σ̇ = −2 → exactly 0 (u = 0); at σ = 0 the sign of σ̇ decides.
  {
    const auto g = levant(2, a);
    const double p1[] = {4.0, -1.0}, p2[] = {4.0, -3.0}, p3[] = {4.0, -2.0}, p4[] = {0.0, -0.1}, p5[] = {-4.0, 1.9};
    EXPECT_EQ(nested_hosm_control(g, p1), -a);
    EXPECT_EQ(nested_hosm_control(g, p2), a);
    EXPECT_EQ(nested_hosm_control(g, p3), 0.0);
    EXPECT_EQ(nested_hosm_control(g, p4), a);
    EXPECT_EQ(nested_hosm_control(g, p5), a);  // 1.9 − 2 < 0
  }
  // r = 3 at (σ, σ̇) = (8, −4): Ψ1 = sign(−4 + 4) is 0 up to rounding, so move σ̇ off the surface:
  // σ̇ = −3 → Ψ1 = +1, and Ψ2 = sign(σ̈ + 2 N2) with N2 = (27 + 64)^(1/6) = 91^(1/6) = 2.1219…;
  // σ̈ = −4.2 → 2·2.1219 − 4.2 = 0.044 > 0 → u = −α; σ̈ = −4.3 → < 0 → u = +α.
  {
    const auto g = levant(3, a);
    const double n2 = std::pow(91.0, 1.0 / 6.0);
    ASSERT_GT(2.0 * n2 - 4.2, 0.0);
    ASSERT_LT(2.0 * n2 - 4.3, 0.0);
    const double q1[] = {8.0, -3.0, -4.2}, q2[] = {8.0, -3.0, -4.3};
    EXPECT_EQ(nested_hosm_control(g, q1), -a);
    EXPECT_EQ(nested_hosm_control(g, q2), a);
    EXPECT_EQ(nested_hosm_psi(g, 0, q1), 1.0);
    EXPECT_EQ(nested_hosm_psi(g, 1, q1), 1.0);
    // σ̇ = −5 → Ψ1 = −1 and the outer argument is σ̈ − 2 (125 + 64)^(1/6) = σ̈ − 2.3979…
    const double q3[] = {8.0, -5.0, 4.7}, q4[] = {8.0, -5.0, 4.9};
    EXPECT_EQ(nested_hosm_psi(g, 1, q3), -1.0);
    EXPECT_EQ(nested_hosm_control(g, q3), a);   // 4.7 − 4.796 < 0
    EXPECT_EQ(nested_hosm_control(g, q4), -a);  // 4.9 − 4.796 > 0
  }
  // The control is always one of −α, 0, α, and odd.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(-5.0, 5.0);
  for (int r = 1; r <= 4; ++r) {
    const auto g = levant(r, a);
    for (int k = 0; k < 200; ++k) {
      double x[4], nx[4];
      for (int i = 0; i < 4; ++i) nx[i] = -(x[i] = d(rng));
      const double u = nested_hosm_control(g, x);
      EXPECT_TRUE(u == a || u == -a || u == 0.0) << u;
      EXPECT_EQ(nested_hosm_control(g, nx), -u);
    }
  }
}

TEST(NestedHosm, GeneralRecursionIsLevantsPrintedLawForR2To4) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ex(-3.0, 3.0);
  std::uniform_int_distribution<int> coin(0, 1);
  int compared = 0;
  for (int k = 0; k < 3000; ++k) {
    double x[4];
    for (double& v : x) v = (coin(rng) ? 1.0 : -1.0) * std::pow(10.0, ex(rng));
    for (int r = 2; r <= 4; ++r) {
      const double alpha = 2.5;
      const double want = r == 2 ? printed_r2(alpha, x) : r == 3 ? printed_r3(alpha, x) : printed_r4(alpha, x);
      EXPECT_EQ(nested_hosm_control(levant(r, alpha), x), want)
          << "r = " << r << " at (" << x[0] << ", " << x[1] << ", " << x[2] << ", " << x[3] << ")";
      ++compared;
    }
  }
  EXPECT_EQ(compared, 9000);
}

TEST(NestedHosm, BetaEntersEachLevelOnItsOwn) {
  // r = 3 at (σ, σ̇, σ̈) = (1, 0, −1.5): N1 = 1, Ψ1 = sign(0 + β1) = 1, N2 = 1, and
  // Ψ2 = sign(−1.5 + β2): β2 = 2 → u = −α, β2 = 1 → u = +α; β1 only flips Ψ1 when σ̇ < −β1.
  const double x[] = {1.0, 0.0, -1.5};
  EXPECT_EQ(nested_hosm_control(NestedHosmGains{3, 1.0, {1.0, 2.0}}, x), -1.0);
  EXPECT_EQ(nested_hosm_control(NestedHosmGains{3, 1.0, {1.0, 1.0}}, x), 1.0);
  const double y[] = {1.0, -0.8, -1.5};
  EXPECT_EQ(nested_hosm_psi(NestedHosmGains{3, 1.0, {1.0, 2.0}}, 1, y), 1.0);
  EXPECT_EQ(nested_hosm_psi(NestedHosmGains{3, 1.0, {0.5, 2.0}}, 1, y), -1.0);
}

/// d_κ x: σ^(i) → κ^{r−i} σ^(i).
std::vector<double> dilate(const std::vector<double>& x, double kappa) {
  const int r = static_cast<int>(x.size());
  std::vector<double> y(x.size());
  for (int i = 0; i < r; ++i) y[static_cast<std::size_t>(i)] = std::pow(kappa, r - i) * x[static_cast<std::size_t>(i)];
  return y;
}

TEST(NestedHosm, ControlIsInvariantUnderTheDilation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-4.0, 4.0);
  for (int r = 1; r <= 4; ++r) {
    const auto g = levant(r, 1.7);
    int nonzero = 0;
    for (int k = 0; k < 500; ++k) {
      std::vector<double> x(static_cast<std::size_t>(r));
      for (double& v : x) v = d(rng);
      const double u = nested_hosm_control(g, x.data());
      nonzero += u != 0.0;
      for (double kappa : {1e-3, 0.5, 2.0, 7.0, 1e3}) {
        EXPECT_EQ(nested_hosm_control(g, dilate(x, kappa).data()), u) << "r = " << r << ", kappa = " << kappa;
      }
    }
    EXPECT_EQ(nonzero, 500);
  }
}

/// Explicit Euler on σ^(r) = u(σ, …) + d(t) from x0 with step h; returns the first time after which
/// the homogeneous norm max_i |σ^(i)|^{1/(r−i)} stays ≤ radius up to T (or +inf), and the state at T.
struct ChainRun {
  double reach_time = std::numeric_limits<double>::infinity();
  std::vector<double> final_state;
  std::vector<double> tail_sup;  ///< sup |σ^(i)| over the last fifth of the run
};

template <class Disturbance>
ChainRun run_chain(const NestedHosmGains& g, std::vector<double> x, double h, double T, double radius, Disturbance d) {
  const int r = g.r;
  ChainRun out;
  out.tail_sup.assign(x.size(), 0.0);
  const long steps = std::lround(T / h);
  double candidate = -1.0;
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * h;
    double nh = 0.0;
    for (int i = 0; i < r; ++i) nh = std::max(nh, std::pow(std::abs(x[static_cast<std::size_t>(i)]), 1.0 / (r - i)));
    if (nh > radius) candidate = -1.0;
    else if (candidate < 0.0) candidate = t;
    if (t >= 0.8 * T)
      for (std::size_t i = 0; i < x.size(); ++i) out.tail_sup[i] = std::max(out.tail_sup[i], std::abs(x[i]));
    if (k == steps) break;
    const double u = nested_hosm_control(g, x.data()) + d(t);
    for (int i = 0; i + 1 < r; ++i) x[static_cast<std::size_t>(i)] += h * x[static_cast<std::size_t>(i + 1)];
    x[static_cast<std::size_t>(r - 1)] += h * u;
  }
  if (candidate >= 0.0) out.reach_time = candidate;
  out.final_state = x;
  return out;
}

TEST(NestedHosm, ReachingTimeScalesWithTheDilation) {
  // If σ(t) solves σ^(r) = u(σ, …, σ^(r−1)), so does κ^r σ(t/κ) (u is invariant under d_κ): the
  // time to reach the homogeneous ball of radius κ ρ from d_κ x0 is κ times the time to reach
  // radius ρ from x0. With κ = 2 and the Euler step scaled by κ, the discrete runs agree up to
  // rounding at the switching surfaces, so the ratio is 2 to well under 1 %.
  const double kappa = 2.0, h = 2e-4, rho = 0.05;
  struct Case { int r; double alpha; std::vector<double> x0; };
  const std::vector<Case> cases = {{2, 1.0, {1.0, 0.5}}, {3, 6.0, {1.0, -0.5, 0.3}}, {3, 6.0, {-2.0, 1.0, 0.0}},
                                   {4, 20.0, {0.5, 0.2, -0.3, 0.1}}};
  for (const auto& c : cases) {
    const auto g = levant(c.r, c.alpha);
    const auto zero = [](double) { return 0.0; };
    const ChainRun a = run_chain(g, c.x0, h, 20.0, rho, zero);
    const ChainRun b = run_chain(g, dilate(c.x0, kappa), kappa * h, 40.0, kappa * rho, zero);
    ASSERT_TRUE(std::isfinite(a.reach_time)) << "r = " << c.r;
    ASSERT_GT(a.reach_time, 0.1);
    EXPECT_NEAR(b.reach_time / a.reach_time, kappa, 0.01 * kappa) << "r = " << c.r << ": " << a.reach_time << " vs " << b.reach_time;
  }
}

TEST(NestedHosm, ThirdOrderChainConvergesFromSeveralStartsWithAndWithoutDisturbance) {
  // σ''' = u + d, Levant's β = (1, 2). Unperturbed with α = 6, and under d = 2 + 0.2 sin t
  // (the car's disturbance, |d| ≤ 2.2) with α = 7. After convergence the accuracy is Levant's
  // |σ^(i)| = O(h^{3−i}): with h = 1e-4 we require |σ| < 1e-6, |σ̇| < 1e-3, |σ̈| < 0.1.
  const double h = 1e-4;
  const std::vector<std::vector<double>> starts = {{1.0, 0.0, 0.0}, {-3.0, 2.0, 1.0}, {0.0, 0.0, 2.0},
                                                   {5.0, -5.0, 0.0}, {-0.1, 0.3, -0.5}};
  for (int perturbed = 0; perturbed <= 1; ++perturbed) {
    const auto g = levant(3, perturbed ? 7.0 : 6.0);
    const auto d = [perturbed](double t) { return perturbed ? 2.0 + 0.2 * std::sin(t) : 0.0; };
    for (const auto& x0 : starts) {
      const ChainRun run = run_chain(g, x0, h, 25.0, 0.1, d);
      EXPECT_LT(run.reach_time, 20.0) << "perturbed " << perturbed << " from " << x0[0] << ", " << x0[1] << ", " << x0[2];
      EXPECT_LT(run.tail_sup[0], 1e-6) << perturbed;
      EXPECT_LT(run.tail_sup[1], 1e-3) << perturbed;
      EXPECT_LT(run.tail_sup[2], 0.1) << perturbed;
    }
  }
}

TEST(NestedHosm, SecondAndFourthOrderChainsConverge) {
  const auto zero = [](double) { return 0.0; };
  for (const auto& x0 : std::vector<std::vector<double>>{{2.0, 0.0}, {-1.0, 3.0}}) {
    const ChainRun run = run_chain(levant(2, 2.0), x0, 1e-4, 10.0, 0.02, zero);
    EXPECT_LT(run.reach_time, 8.0);
    EXPECT_LT(run.tail_sup[0], 1e-6);
  }
  for (const auto& x0 : std::vector<std::vector<double>>{{1.0, 0.0, 0.0, 0.0}, {-0.5, 0.5, 0.5, -0.5}}) {
    const ChainRun run = run_chain(levant(4, 20.0), x0, 1e-4, 30.0, 0.1, zero);
    EXPECT_LT(run.reach_time, 25.0);
    EXPECT_LT(run.tail_sup[0], 1e-6);
  }
}

TEST(NestedHosm, TooSmallAlphaDoesNotConverge) {
  // The other side of "α large enough": with Levant's β = (1, 2) the unperturbed third-order
  // chain from (1, 0, 0) is not brought to the origin by α = 2 (it oscillates with growing
  // amplitude), while α = 6 brings it there (previous test).
  const ChainRun run = run_chain(levant(3, 2.0), {1.0, 0.0, 0.0}, 1e-4, 20.0, 0.1, [](double) { return 0.0; });
  EXPECT_FALSE(std::isfinite(run.reach_time));
  EXPECT_GT(std::abs(run.final_state[0]), 1.0);
}

// ---- the registry entry and its checks ------------------------------------------------------

ControllerSpec spec(std::map<std::string, std::vector<double>> params) {
  return ControllerSpec{"nested_hosm", "", "", std::move(params)};
}

void expect_spec_error(const ControllerSpec& s, int n, const std::string& key, const std::string& fragment) {
  try {
    make_controller(s, n);
    ADD_FAILURE() << "accepted (n = " << n << ")";
  } catch (const ControllerSpecError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(NestedHosm, RegistryBuildsTheLawWithLevantsDefaultBeta) {
  const auto c = make_controller(spec({{"alpha", {7.0}}}), 3);
  EXPECT_EQ(c->kind(), "nested_hosm");
  EXPECT_EQ(c->order(), 3);
  EXPECT_FALSE(c->is_continuous());
  EXPECT_TRUE(c->is_odd());
  EXPECT_EQ(c->internal_dim(), 0);
  EXPECT_FALSE(c->nominal(nullptr).has_value());
  EXPECT_EQ(c->super_twisting(), nullptr);
  const double x[] = {8.0, -3.0, -4.3};
  EXPECT_EQ(c->control(x, nullptr), printed_r3(7.0, x));
  EXPECT_NE(c->describe().find("Levant"), std::string::npos);
  const auto* nh = dynamic_cast<const NestedHosmController*>(c.get());
  ASSERT_NE(nh, nullptr);
  EXPECT_EQ(nh->gains().beta, (std::vector<double>{1.0, 2.0}));
  // Explicit β replaces the default.
  const auto c2 = make_controller(spec({{"alpha", {1.0}}, {"beta", {1.0, 1.0}}}), 3);
  const double y[] = {1.0, 0.0, -1.5};
  EXPECT_EQ(c2->control(y, nullptr), 1.0);
  EXPECT_TRUE(make_controller(spec({{"alpha", {1.0}}}), 1) != nullptr);
}

TEST(NestedHosm, BadSpecsAreRejectedNamingTheKey) {
  expect_spec_error(spec({{"alpha", {0.0}}}), 3, "alpha", "must be > 0");
  expect_spec_error(spec({{"alpha", {-2.0}}}), 3, "alpha", "must be > 0");
  expect_spec_error(spec({{"alpha", {std::numeric_limits<double>::quiet_NaN()}}}), 3, "alpha", "not finite");
  expect_spec_error(spec({{"alpha", {std::numeric_limits<double>::infinity()}}}), 2, "alpha", "not finite");
  expect_spec_error(spec({}), 3, "alpha", "missing required parameter");
  expect_spec_error(spec({{"alpha", {1.0, 2.0}}}), 3, "alpha", "expected 1 value, got 2");
  expect_spec_error(spec({{"alpha", {5.0}}, {"beta", {1.0}}}), 3, "beta", "expected 2 values, got 1");
  expect_spec_error(spec({{"alpha", {5.0}}, {"beta", {1.0, 0.0}}}), 3, "beta", "entry 2 = 0 must be > 0");
  expect_spec_error(spec({{"alpha", {5.0}}, {"beta", {std::numeric_limits<double>::quiet_NaN(), 1.0}}}), 3, "beta",
                    "not finite");
  expect_spec_error(spec({{"alpha", {5.0}}, {"beta", {1.0}}}), 1, "beta", "expected 0 values, got 1");
  expect_spec_error(spec({{"alpha", {5.0}}, {"K", {1.0}}}), 3, "K", "unknown parameter");
  // Orders outside 1..4: no default β is known beyond Levant's list.
  expect_spec_error(spec({{"alpha", {5.0}}}), 5, "", "supports orders 1..4, not n = 5");
  expect_spec_error(spec({{"alpha", {5.0}}}), 0, "", "supports orders 1..4, not n = 0");
  ControllerSpec v = spec({{"alpha", {5.0}}});
  v.variant = "printed";
  expect_spec_error(v, 3, "variant", "has no variants");
  // The gains struct says what is wrong too.
  std::string why;
  EXPECT_FALSE((NestedHosmGains{3, 1.0, {1.0}}).IsValid(&why));
  EXPECT_NE(why.find("beta"), std::string::npos) << why;
  EXPECT_FALSE((NestedHosmGains{5, 1.0, {1.0, 1.0, 1.0, 1.0}}).IsValid(&why));
  EXPECT_NE(why.find("r = 5"), std::string::npos) << why;
  EXPECT_FALSE((NestedHosmGains{2, -1.0, {1.0}}).IsValid(&why));
  EXPECT_NE(why.find("alpha"), std::string::npos) << why;
  EXPECT_THROW(NestedHosmController(NestedHosmGains{2, 0.0, {1.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace uchosma
