// The full verifier on small problems: uniformity verdicts (UCHOSMA's theorem variant grows like
// ln|x0|/λ_min, the uniform STA alone stays bounded), the settling map's shape, verdicts and exit
// codes, and thread-count invariance of the JSON result.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "uchosma/problem/problem_file.hpp"
#include "uchosma_verify/verifier.hpp"

namespace uchosma::verify {
namespace {

Problem double_integrator(const std::string& grid = "[3, 4]") {
  return parse_problem(R"toml(
name = "di"
[plant]
kind = "chain"
order = 2
[disturbance]
d = "sin(t)"
Delta = 0.5
[controller]
kind = "uchosma"
alpha = 0.5
k = [5.0, 6.0]
eta = [0.5, 0.5]
lambda = [6.0, 8.0]
mu = [1.0, 1.0]
delta0 = 0.5
[scenario]
ic_box = [[-2.0, 2.0], [-3.0, 3.0]]
grid = )toml" + grid + R"toml(
horizon = 15.0
eps = 1e-3
[simulation]
method = "implicit"
step = 5e-4
)toml",
                       "di.toml");
}

Problem uniform_sta() {
  return parse_problem(R"toml(
name = "usta"
[plant]
kind = "chain"
order = 1
[disturbance]
d = "0.5*sin(t)"
Delta = 0.5
[controller]
kind = "uniform_sta"
lambda = [3.0, 4.0]
mu = [1.0, 1.0]
[scenario]
ic_box = [[-1.0, 1.0], [-1.0, 1.0]]
grid = [3, 3]
horizon = 10.0
eps = 1e-3
[simulation]
method = "implicit"
step = 5e-4
)toml",
                       "usta.toml");
}

VerifyOptions quick() {
  VerifyOptions o;
  o.lemma1_options.radii = {1e-2, 1.0, 1e2, 1e4};
  o.lemma1_options.directions = 4;
  o.lemma1_options.search_evaluations = 30;
  o.adversarial_starts = 2;
  o.adversarial_evaluations = 15;
  o.uniformity_max_exponent = 5;
  return o;
}

TEST(Verifier, UniformityGrowsForTheTheoremVariantLikeItsLinearPart) {
  const VerificationResult r = verify_problem(double_integrator(), quick());
  ASSERT_TRUE(r.uniformity);
  const UniformityStudy& u = *r.uniformity;
  EXPECT_EQ(u.verdict, "grows") << u.law;
  // λ_min of s² + 6·0.5^{1/2} s + 5·0.5^{1/3}, computed here independently.
  const double a1 = 5.0 * std::cbrt(0.5), a2 = 6.0 * std::sqrt(0.5);
  const double disc = a2 * a2 / 4 - a1;
  const double lambda_min = disc >= 0 ? a2 / 2 - std::sqrt(disc) : a2 / 2;
  EXPECT_NEAR(u.lambda_min, lambda_min, 1e-9);
  // Growth per decade at large R: between ln(10)/λ_max and about ln(10)/λ_min (the slowest
  // mode dominates), and certainly positive.
  ASSERT_GE(u.radii.size(), 6u);
  const std::size_t n = u.worst.size();
  ASSERT_TRUE(std::isfinite(u.worst[n - 1]) && std::isfinite(u.worst[n - 3]));
  const double per_decade = (u.worst[n - 1] - u.worst[n - 3]) / 2.0;
  EXPECT_GT(per_decade, 0.5 * std::log(10.0) / (a2 / 2 + std::sqrt(std::max(disc, 0.0))));
  EXPECT_LT(per_decade, 1.5 * std::log(10.0) / lambda_min);
  EXPECT_GT(u.log_b, 0.0);
}

TEST(Verifier, UniformityIsBoundedForTheUniformSuperTwistingAlone) {
  const VerificationResult r = verify_problem(uniform_sta(), quick());
  ASSERT_TRUE(r.uniformity);
  EXPECT_EQ(r.uniformity->verdict, "uniform") << r.uniformity->law << " / " << r.uniformity->stopped;
  // Every radius up to 10^5 settled, so the bound covers eight decades.
  for (double t : r.uniformity->worst) EXPECT_TRUE(std::isfinite(t));
}

TEST(Verifier, SettlingMapHasTheGridsShapeAndTheWorstCaseIsTheWorst) {
  const VerificationResult r = verify_problem(double_integrator("[3, 4]"), quick());
  const WorstCase& wc = r.worst_case;
  ASSERT_EQ(wc.grid_shape, (std::vector<int>{3, 4}));
  ASSERT_EQ(wc.grid.size(), 12u);
  // Row-major, last coordinate fastest: cell (1, 2) is the 7th, at (0, 1).
  EXPECT_DOUBLE_EQ(wc.grid[6].ic[0], 0.0);
  EXPECT_DOUBLE_EQ(wc.grid[6].ic[1], 1.0);
  const auto j = to_json(r);
  EXPECT_EQ(j["worst_case"]["settling_map"].size(), 12u);
  for (const auto& c : wc.grid) {
    ASSERT_TRUE(c.result.settling_time);
    ASSERT_TRUE(wc.worst.result.settling_time);
    EXPECT_LE(*c.result.settling_time, *wc.worst.result.settling_time);
  }
  EXPECT_DOUBLE_EQ(wc.settled_fraction, 1.0);
  EXPECT_GT(wc.adversarial_evaluations, 0);
  EXPECT_FALSE(wc.worst_trajectory.t.empty());
}

TEST(Verifier, VerdictsAndExitCodes) {
  // All conditions hold here (λ1 = 6 > 2√0.5, λ2 = 8 > 1, η = 0.5 < 1 at Δ0 = 0.5 ...) and the
  // scenario settles: with Lemma 1's test left out nothing else can object, so `verified`, 0.
  VerifyOptions no_lemma = quick();
  no_lemma.lemma1 = false;
  no_lemma.uniformity = false;
  const VerificationResult di = verify_problem(double_integrator(), no_lemma);
  ASSERT_EQ(di.conditions.verdict(), ConditionsVerdict::holds);
  ASSERT_EQ(di.worst_case.worst.result.status, SimStatus::settled);
  EXPECT_EQ(di.verdict, "verified");
  EXPECT_EQ(di.exit_code(), 0);
  // Lemma 1 claims one T_max for every initial condition. With μ2 = 0 (the standard algorithm)
  // the σ-subsystem is homogeneous, T(c² σ, c Ξ) = c T(σ, Ξ): from radius 10^4 (quick()'s largest)
  // it takes about 100 times as long as from radius 1, so no fixed T_max holds, whatever the
  // gains: the test must find it `violated`, and the verdict is `violated`, 1.
  Problem standard = double_integrator();
  standard.controllers.at(0).params["mu"] = {1.0, 0.0};
  VerifyOptions lemma_only = quick();
  lemma_only.uniformity = false;
  const VerificationResult st = verify_problem(standard, lemma_only);
  ASSERT_EQ(st.conditions.verdict(), ConditionsVerdict::holds);
  ASSERT_EQ(st.lemma1.size(), 1u);
  EXPECT_EQ(st.lemma1[0].verdict, "violated");
  EXPECT_EQ(st.verdict, "violated");
  EXPECT_EQ(st.exit_code(), 1);
  // A horizon too short to settle: inconclusive unless something is violated.
  Problem shortp = double_integrator();
  shortp.scenario.horizon = 0.5;
  VerifyOptions o = quick();
  o.lemma1 = false;
  o.uniformity = false;
  const VerificationResult s = verify_problem(shortp, o);
  EXPECT_EQ(s.verdict, "inconclusive");
  EXPECT_EQ(s.exit_code(), 3);
  EXPECT_NE(s.worst_case.worst.result.status, SimStatus::settled);
}

// The same settling runs under a law Theorem 1 does not cover: at best inconclusive, never
// verified; with eq. (9)'s law and the same options the verdict is `verified` (so the test is
// discriminating: only the coverage differs).
TEST(Verifier, ALawTheoremOneDoesNotCoverIsNeverVerified) {
  VerifyOptions o = quick();
  o.lemma1 = false;
  o.uniformity = false;
  o.adversarial_starts = 0;
  const VerificationResult theorem = verify_problem(double_integrator(), o);
  ASSERT_EQ(theorem.worst_case.worst.result.status, SimStatus::settled);
  EXPECT_EQ(theorem.verdict, "verified");

  Problem printed = double_integrator();
  printed.controllers.at(0).variant = "printed_4_1";
  const VerificationResult r = verify_problem(printed, o);
  ASSERT_EQ(r.worst_case.worst.result.status, SimStatus::settled) << "the printed law settles here too";
  EXPECT_EQ(r.verdict, "inconclusive");
  EXPECT_EQ(r.exit_code(), 3);
  bool named = false;
  for (const auto& reason : r.reasons) named = named || reason.find("no analytic result covers loop x") != std::string::npos;
  EXPECT_TRUE(named) << to_json(r)["reasons"].dump();
  EXPECT_EQ(to_json(r)["verdict"], "inconclusive");
}

// Lemma 1's test on a law Lemma 1 does not cover (the printed φ2 with μ2 > 0, whose v-equation
// has an equilibrium off σ = 0, so convergence fails from some starts): it runs and is reported,
// but its `violated` decides nothing; the verdict is the uncovered law's `inconclusive`.
TEST(Verifier, LemmaOnesTestOnALawItDoesNotCoverDecidesNothing) {
  Problem printed = double_integrator();
  printed.controllers.at(0).phi2 = "as_printed";
  VerifyOptions o = quick();
  o.uniformity = false;
  o.adversarial_starts = 0;
  const VerificationResult r = verify_problem(printed, o);
  ASSERT_EQ(r.lemma1.size(), 1u);
  ASSERT_EQ(r.lemma1[0].verdict, "violated") << "the premise: the printed law fails Lemma 1's test";
  EXPECT_NE(r.lemma1_not_covered.at(0).find("as_printed"), std::string::npos);
  for (const auto& reason : r.reasons) EXPECT_EQ(reason.find("Lemma 1's T_max"), std::string::npos) << reason;
  EXPECT_NE(r.verdict, "violated");
  EXPECT_EQ(to_json(r)["lemma1_tests"][0]["not_covered"].get<std::string>(), r.lemma1_not_covered[0]);
}

TEST(Verifier, SameJsonForAnyThreadCount) {
  VerifyOptions o1 = quick(), o2 = quick();
  o1.threads = 1;
  o2.threads = 3;
  auto j1 = to_json(verify_problem(double_integrator(), o1));
  auto j2 = to_json(verify_problem(double_integrator(), o2));
  j1.erase("timing");
  j2.erase("timing");
  EXPECT_EQ(j1.dump(), j2.dump());
}

}  // namespace
}  // namespace uchosma::verify
