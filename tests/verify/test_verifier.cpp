// The full verifier on small problems: uniformity verdicts (UCHOSMA's theorem variant grows like
// ln|x0|/λ_min, the uniform STA alone stays bounded), the settling map's shape, verdicts and exit
// codes, and thread-count invariance of the JSON result.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sanitized_build.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma_verify/verifier.hpp"

namespace uchosma::verifier {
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
  // Under the sanitizers Lemma 1's test without its largest radius (its slowest runs) and a
  // shorter search: the same code paths.
  o.lemma1_options.radii = testing::full_or_light<std::vector<double>>({1e-2, 1.0, 1e2, 1e4}, {1e-2, 1.0, 1e2});
  o.lemma1_options.directions = 4;
  o.lemma1_options.search_evaluations = testing::full_or_light(30, 10);
  o.adversarial_starts = 2;
  o.adversarial_evaluations = 15;
  o.uniformity_max_exponent = 5;
  return o;
}

TEST(Verifier, UniformityGrowsForTheTheoremVariantLikeItsLinearPart) {
  const VerificationResult r = verify_problem(double_integrator(), quick());
  ASSERT_TRUE(r.uniformity);
  const UniformityStudy& u = *r.uniformity;
  EXPECT_EQ(u.verdict, UniformityVerdict::grows) << u.law;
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
  EXPECT_EQ(r.uniformity->verdict, UniformityVerdict::uniform) << r.uniformity->law << " / " << r.uniformity->stopped;
  // Every radius up to 10^5 settled, so the bound covers eight decades.
  for (double t : r.uniformity->worst) EXPECT_TRUE(std::isfinite(t));
}

// The double integrator above under variant fixed_time (docs/theory.md §13): the same low part
// and u_D, plus −0.1 ⌈x_1⌋^2 − 0.5 ⌈x_2⌋^(4/3) (β = 4/3; s² + 0.5 s + 0.1 is Hurwitz, so n = 2's
// conditions hold). From x_1 = 10^5 the high part oscillates at √(2·0.1·10^5) = 141 rad/s,
// h·141 = 0.07 at the problem's step.
Problem fixed_time_double_integrator() {
  Problem p = double_integrator("[2, 2]");
  ControllerSpec& c = p.controllers.at(0);
  c.variant = "fixed_time";
  c.params.erase("delta0");
  c.params["k_inf"] = {0.1, 0.5};
  c.params["beta"] = {4.0 / 3.0};
  return p;
}

VerifyOptions uniformity_only() {
  VerifyOptions o = quick();
  o.lemma1 = false;
  o.adversarial_starts = 0;
  return o;
}

TEST(Verifier, UniformityIsBoundedForTheFixedTimeVariantAndGrowsForTheTheoremVariant) {
  const VerificationResult th = verify_problem(double_integrator("[2, 2]"), uniformity_only());
  const VerificationResult ft = verify_problem(fixed_time_double_integrator(), uniformity_only());
  ASSERT_TRUE(th.uniformity && ft.uniformity);
  const UniformityStudy &a = *th.uniformity, &b = *ft.uniformity;
  EXPECT_EQ(ft.conditions.verdict(), ConditionsVerdict::holds);
  EXPECT_EQ(a.verdict, UniformityVerdict::grows) << a.law;
  EXPECT_EQ(b.verdict, UniformityVerdict::uniform) << b.law << " / " << b.stopped;
  ASSERT_EQ(b.radii.size(), 8u);  // 10^-2 … 10^5, every one settled
  for (double t : b.worst) EXPECT_TRUE(std::isfinite(t));
  EXPECT_FALSE(b.range_limited);
  EXPECT_EQ(b.settled_radius_max, 1e5);
  // The theorem variant's last two decades cost at least the linear asymptote's slowest
  // growth, 2 · ln(10)/λ_max (s² + a2 s + a1 of the test above); the fixed-time variant's cost
  // less than a tenth of that, and its bound is the largest time measured.
  const double a1 = 5.0 * std::cbrt(0.5), a2 = 6.0 * std::sqrt(0.5);
  const double disc = a2 * a2 / 4 - a1;
  const double lambda_max = a2 / 2 + std::sqrt(std::max(disc, 0.0));
  const double theorem_rise = a.worst[7] - a.worst[5];  // R = 10^3 → 10^5
  EXPECT_GT(theorem_rise, 2.0 * std::log(10.0) / lambda_max);
  EXPECT_LT(b.worst[7] - b.worst[5], 0.1 * theorem_rise);
  EXPECT_DOUBLE_EQ(b.bound, *std::max_element(b.worst.begin(), b.worst.end()));
  EXPECT_LT(b.worst[7], a.worst[7]);
  EXPECT_EQ(to_json(ft)["uniformity"]["verdict"], "uniform");
  EXPECT_EQ(to_json(ft)["uniformity"]["bound"], b.bound);
  // No §8 prediction for the fixed-time law: it is not linear at infinity.
  EXPECT_EQ(b.lambda_min, 0.0);
}

TEST(Verifier, TheDivergenceLimitEndsTheUniformityRangeAndDecidesNothing) {
  // Along axis 1 the energy k∞_1 |x_1|³/3 + x_2²/2 of the high part bounds |x_2| by about
  // √(2/3 · 0.1) R^(3/2): 8.2·10^6 from R = 10^5, 2.6·10^5 from R = 10^4. divergence_limit =
  // 10^6 therefore stops the runs from R = 10^5 and lets those from 10^4 settle: the study ends
  // there, and with R = 10^2, 10^3, 10^4 settled (8.1, 8.6, 8.9 s: the times level off) the
  // verdict is still `uniform`.
  Problem p = fixed_time_double_integrator();
  p.scenario.divergence_limit = 1e6;
  const VerificationResult r = verify_problem(p, uniformity_only());
  ASSERT_TRUE(r.uniformity);
  const UniformityStudy& u = *r.uniformity;
  EXPECT_TRUE(u.range_limited) << u.stopped;
  EXPECT_NE(u.stopped.find("divergence limit"), std::string::npos) << u.stopped;
  EXPECT_EQ(u.settled_radius_max, 1e4);
  EXPECT_EQ(u.radii.back(), 1e5);
  EXPECT_EQ(u.verdict, UniformityVerdict::uniform) << u.law;
  EXPECT_NE(u.law.find("cannot measure"), std::string::npos) << u.law;
  // With the limit at 50 the runs from R = 100 stop (|x_2| up to 2.6·10^2) and only R ≤ 10
  // settle: too few radii R ≥ 1 to tell.
  p.scenario.divergence_limit = 50.0;
  const VerificationResult few = verify_problem(p, uniformity_only());
  ASSERT_TRUE(few.uniformity);
  EXPECT_EQ(few.uniformity->verdict, UniformityVerdict::inconclusive) << few.uniformity->law;
  // A horizon too short is a settling time above it: `grows`, not a range limit.
  Problem shortp = fixed_time_double_integrator();
  shortp.scenario.horizon = 3.0;
  const VerificationResult s = verify_problem(shortp, uniformity_only());
  ASSERT_TRUE(s.uniformity);
  EXPECT_FALSE(s.uniformity->range_limited);
  EXPECT_EQ(s.uniformity->verdict, UniformityVerdict::grows) << s.uniformity->law;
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
  EXPECT_EQ(di.verdict, Verdict::verified);
  // Lemma 1 claims one T_max for every initial condition. With μ2 = 0 (the standard algorithm)
  // the σ-subsystem is homogeneous, T(c² σ, c Ξ) = c T(σ, Ξ): from radius 10^4 (quick()'s largest;
  // 10^2 under the sanitizers) it takes about 100 (10) times as long as from radius 1, so no fixed T_max holds, whatever the
  // gains: the test must find it `violated`, and the verdict is `violated`, 1.
  Problem standard = double_integrator();
  standard.controllers.at(0).params["mu"] = {1.0, 0.0};
  VerifyOptions lemma_only = quick();
  lemma_only.uniformity = false;
  const VerificationResult st = verify_problem(standard, lemma_only);
  ASSERT_EQ(st.conditions.verdict(), ConditionsVerdict::holds);
  ASSERT_EQ(st.lemma1.size(), 1u);
  EXPECT_EQ(st.lemma1[0].verdict, Lemma1Verdict::violated);
  EXPECT_EQ(st.verdict, Verdict::violated);
  // A horizon too short to settle: inconclusive unless something is violated.
  Problem shortp = double_integrator();
  shortp.scenario.horizon = 0.5;
  VerifyOptions o = quick();
  o.lemma1 = false;
  o.uniformity = false;
  const VerificationResult s = verify_problem(shortp, o);
  EXPECT_EQ(s.verdict, Verdict::inconclusive);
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
  EXPECT_EQ(theorem.verdict, Verdict::verified);

  Problem printed = double_integrator();
  printed.controllers.at(0).variant = "printed_4_1";
  const VerificationResult r = verify_problem(printed, o);
  ASSERT_EQ(r.worst_case.worst.result.status, SimStatus::settled) << "the printed law settles here too";
  EXPECT_EQ(r.verdict, Verdict::inconclusive);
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
  ASSERT_EQ(r.lemma1[0].verdict, Lemma1Verdict::violated) << "the premise: the printed law fails Lemma 1's test";
  EXPECT_NE(r.lemma1_not_covered.at(0).find("as_printed"), std::string::npos);
  for (const auto& reason : r.reasons) EXPECT_EQ(reason.find("Lemma 1's T_max"), std::string::npos) << reason;
  EXPECT_NE(r.verdict, Verdict::violated);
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


// The runs a caller hands over (uchosma-tune's acceptance scan) stand for the grid's: computed
// here independently, one lone simulate() per IC, they give the report the verifier's own batched
// runs give; a poisoned value shows they are the ones used; runs of other gains, options or ICs
// are ignored.
TEST(Verifier, GivenScenarioRunsStandForTheGridWhenTheyAreOfTheSameControllersOptionsAndIcs) {
  const Problem p = double_integrator();
  VerifyOptions o = quick();
  o.uniformity = false;
  o.lemma1 = false;
  nlohmann::json fresh = to_json(verify_problem(p, o));
  EXPECT_EQ(fresh["worst_case"]["grid_runs"], "simulated");

  auto runs_of = [](const Problem& q, const SimOptions& opt) {
    auto g = std::make_shared<GivenScenarioRuns>();
    g->controllers = q.controllers;
    g->options = opt;
    g->ics = q.scenario.initial_conditions();
    const ClosedLoop loop = make_closed_loop(q);
    for (const auto& ic : g->ics) g->results.push_back(simulate(loop, ic, opt));
    return g;
  };
  auto without = [](nlohmann::json j) {
    j.erase("timing");
    j["worst_case"].erase("grid_runs");
    return j;
  };
  const auto given = runs_of(p, scenario_sim_options(p));
  ASSERT_EQ(given->results.size(), 3u * 4u);
  o.scenario_runs = given;
  const nlohmann::json reused = to_json(verify_problem(p, o));
  EXPECT_EQ(reused["worst_case"]["grid_runs"], "given");
  EXPECT_EQ(without(reused).dump(), without(fresh).dump());

  // Poisoned: the first grid point's settling time is made the worst; the report shows it.
  auto poisoned = std::make_shared<GivenScenarioRuns>(*given);
  const double horizon = p.scenario.horizon;
  poisoned->results[0].settling_time = 0.9 * horizon;
  o.scenario_runs = poisoned;
  const nlohmann::json shows = to_json(verify_problem(p, o));
  EXPECT_EQ(shows["worst_case"]["grid_runs"], "given");
  EXPECT_EQ(shows["worst_case"]["settling_map"][0].get<double>(), 0.9 * horizon);
  EXPECT_NE(fresh["worst_case"]["settling_map"][0].get<double>(), 0.9 * horizon);

  // Of other gains, other options, other ICs: not used.
  Problem other = p;
  other.controllers[0].params["k"] = {7.0, 6.0};
  SimOptions coarser = scenario_sim_options(p);
  coarser.settings.step *= 2.0;
  auto fewer = std::make_shared<GivenScenarioRuns>(*poisoned);
  fewer->ics.pop_back();
  fewer->results.pop_back();
  for (const auto& g : {runs_of(other, scenario_sim_options(p)), runs_of(p, coarser), fewer}) {
    o.scenario_runs = g;
    const nlohmann::json ignored = to_json(verify_problem(p, o));
    EXPECT_EQ(ignored["worst_case"]["grid_runs"], "simulated");
    EXPECT_EQ(without(ignored).dump(), without(fresh).dump());
  }
}

}  // namespace
}  // namespace uchosma::verifier
