// Search space: round trips, log scaling, Theorem 1's box conditions by parametrisation, and
// malformed [tuning] sections (parser and search space) with the messages users see.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>

#include "tuner_test_util.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/theory/alpha.hpp"
#include "uchosma_tuner/search_space.hpp"

namespace uchosma::tuner {
namespace {

using testing::tiny_problem;
using testing::tiny_with_tuning;
using ::testing::HasSubstr;

TEST(SearchSpace, CoordinatesOfTheTinyProblem) {
  const SearchSpace s = SearchSpace::from_problem(tiny_problem());
  // k (2), eta (2), alpha (1), lambda (2), in the fixed order k, eta, alpha, lambda.
  ASSERT_EQ(s.dimension(), 7);
  EXPECT_EQ(s.coordinates()[0].name, "k[1]");
  EXPECT_EQ(s.coordinates()[2].name, "eta[1]");
  EXPECT_EQ(s.coordinates()[4].name, "alpha");
  EXPECT_FALSE(s.coordinates()[4].log_scale);
  EXPECT_EQ(s.coordinates()[6].name, "lambda[2]");
  // sta_gain_1/2 by parametrisation: Delta = 0.5 -> lower bounds 2 sqrt(0.5) and 2 * 0.5 (+1e-3).
  EXPECT_NEAR(s.coordinates()[5].lo, 1.001 * 2.0 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(s.coordinates()[6].lo, 1.001 * 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.coordinates()[5].hi, 40.0);
}

TEST(SearchSpace, LogScaleMidpointIsTheGeometricMean) {
  const SearchSpace s = SearchSpace::from_problem(tiny_problem());
  const std::vector<double> theta = s.from_unit(std::vector<double>(7, 0.5));
  EXPECT_NEAR(theta[0], std::sqrt(0.5 * 30.0), 1e-12);          // k on a log scale
  EXPECT_NEAR(theta[2], std::sqrt(0.05 * 0.99), 1e-12);         // eta on a log scale
  EXPECT_NEAR(theta[4], 0.5 * (0.5 + 0.9), 1e-12);              // alpha linear
  const std::vector<double> lo = s.from_unit(std::vector<double>(7, 0.0));
  const std::vector<double> hi = s.from_unit(std::vector<double>(7, 1.0));
  for (int i = 0; i < 7; ++i) {
    EXPECT_DOUBLE_EQ(lo[i], s.coordinates()[i].lo);
    EXPECT_DOUBLE_EQ(hi[i], s.coordinates()[i].hi);
  }
}

TEST(SearchSpace, RoundTripsThetaUnitGainsSpec) {
  const Problem p = tiny_problem();
  const SearchSpace s = SearchSpace::from_problem(p);
  const std::vector<double> u{0.1, 0.9, 0.3, 0.7, 0.25, 0.6, 0.45};
  const std::vector<double> theta = s.from_unit(u);
  const std::vector<double> back = s.to_unit(theta);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(back[i], u[i], 1e-12);
  // θ -> spec -> gains -> θ
  const std::vector<ControllerSpec> specs = s.specs(theta);
  const UchosmaGains g = uchosma_gains_from_spec(specs[0], 2);
  EXPECT_EQ(s.theta_from_gains({g}), theta);
  // α_i always from the recursion of eq. (13).
  EXPECT_FALSE(g.alpha_explicit);
  EXPECT_EQ(g.nominal.alpha, alpha_recursion(2, theta[4]));
  // fixed parameters keep the problem's values
  EXPECT_DOUBLE_EQ(g.sta.mu1, 1.0);
  EXPECT_DOUBLE_EQ(g.delta0, 1.0);
}

TEST(SearchSpace, StartIsTheProblemsGains) {
  const SearchSpace s = SearchSpace::from_problem(tiny_problem());
  const std::vector<double> t = s.start_theta();
  EXPECT_EQ(t, (std::vector<double>{2.0, 3.0, 0.5, 0.5, 0.5, 2.0, 2.0}));
}

TEST(SearchSpace, ChiIsConvertedThroughTheNewK) {
  const Problem p = parse_problem(tiny_with_tuning("[tuning]\nfree = [\"k\", \"chi\"]\n"
                                                   "bounds = { k = [1.0, 10.0], chi = [0.1, 5.0] }\n"),
                                  "chi.toml");
  const SearchSpace s = SearchSpace::from_problem(p);
  ASSERT_EQ(s.dimension(), 4);
  const std::vector<double> theta{4.0, 5.0, 2.0, 1.0};  // k = (4, 5), chi = (2, 1)
  const UchosmaGains g = s.gains(theta)[0];
  EXPECT_DOUBLE_EQ(g.nominal.eta[0], 0.5);
  EXPECT_DOUBLE_EQ(g.nominal.eta[1], 0.2);
}

TEST(SearchSpace, ScalingTheNominalPartScalesKAndChiAndKeepsEta) {
  // k and chi free: both times s, so eta = chi / k is unchanged and u0 (linear in k at fixed eta)
  // is s u0; the other coordinates are untouched.
  const Problem p = parse_problem(
      tiny_with_tuning("[tuning]\nfree = [\"k\", \"chi\", \"lambda\"]\n"
                       "bounds = { k = [1.0, 10.0], chi = [0.1, 5.0], lambda = [0.5, 40.0] }\n"),
      "chi_scale.toml");
  const SearchSpace s = SearchSpace::from_problem(p);
  const std::vector<double> theta{4.0, 5.0, 2.0, 1.0, 3.0, 7.0};  // k, chi, lambda
  const auto scaled = s.scale_nominal_part(theta, 0.5);
  ASSERT_TRUE(scaled.has_value());
  EXPECT_EQ(*scaled, (std::vector<double>{2.0, 2.5, 1.0, 0.5, 3.0, 7.0}));
  const UchosmaGains before = s.gains(theta)[0], after = s.gains(*scaled)[0];
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(after.nominal.eta[i], before.nominal.eta[i]);
    EXPECT_DOUBLE_EQ(after.nominal.k[i], 0.5 * before.nominal.k[i]);
  }
  // A scaled value below its bound (k = 4 x 0.2 < 1), or k not free: nothing to scale.
  EXPECT_FALSE(s.scale_nominal_part(theta, 0.2).has_value());
  const SearchSpace no_k = SearchSpace::from_problem(
      parse_problem(tiny_with_tuning("[tuning]\nfree = [\"lambda\"]\nbounds = { lambda = [0.5, 40.0] }\n"), "l.toml"));
  EXPECT_FALSE(no_k.scale_nominal_part({3.0, 7.0}, 0.9).has_value());
  EXPECT_THROW((void)s.scale_nominal_part({1.0}, 0.9), std::invalid_argument);
}

TEST(SearchSpace, FixedSmallMuRaisesTheLambdaBounds) {
  // μ1 = 0.5 fixed: λ1 ≥ 1.001·2√Δ/μ1, λ2 ≥ 1.001·2Δ/μ1² (Δ = 0.5), above Theorem 1's.
  std::string text = tiny_with_tuning("[tuning]\nfree = [\"lambda\"]\nbounds = { lambda = [0.5, 40.0] }\n");
  text.replace(text.find("mu = [1.0, 1.0]"), 15, "mu = [0.5, 1.0]");
  const SearchSpace s = SearchSpace::from_problem(parse_problem(text, "mu_fixed.toml"));
  ASSERT_EQ(s.dimension(), 2);
  EXPECT_FALSE(s.mu_free());
  EXPECT_NEAR(s.coordinates()[0].lo, 1.001 * 2.0 * std::sqrt(0.5) / 0.5, 1e-12);
  EXPECT_NEAR(s.coordinates()[1].lo, 1.001 * 2.0 * 0.5 / 0.25, 1e-12);
}

TEST(SearchSpace, IntegralStartIsLinearInZeroToOneAndReachesTheGains) {
  const Problem p = parse_problem(tiny_with_tuning("[tuning]\nfree = [\"integral_start\"]\n"), "iota.toml");
  const SearchSpace s = SearchSpace::from_problem(p);
  ASSERT_EQ(s.dimension(), 1);
  const Coordinate& c = s.coordinates()[0];
  EXPECT_EQ(c.name, "integral_start");
  EXPECT_FALSE(c.log_scale);  // ι = 0 (the paper's I(0) = 0) must be reachable
  EXPECT_EQ(c.lo, 0.0);
  EXPECT_EQ(c.hi, 1.0);
  EXPECT_EQ(s.start_theta(), std::vector<double>{0.0});  // tiny.toml does not set it
  EXPECT_DOUBLE_EQ(s.from_unit({0.25})[0], 0.25);
  const std::vector<ControllerSpec> specs = s.specs({0.75});
  EXPECT_DOUBLE_EQ(uchosma_gains_from_spec(specs[0], 2).integral_start, 0.75);
}

struct Malformed {
  const char* name;
  const char* tuning;
  const char* message;
};

// How gtest prints a parameter beside the test name (instead of "24-byte object <...>").
void PrintTo(const Malformed& m, std::ostream* os) { *os << m.name << " (expects \"" << m.message << "\")"; }

class MalformedTuning : public ::testing::TestWithParam<Malformed> {};

TEST_P(MalformedTuning, IsRejectedWithAClearMessage) {
  const Malformed& m = GetParam();
  try {
    const Problem p = parse_problem(tiny_with_tuning(m.tuning), "bad.toml");
    (void)SearchSpace::from_problem(p);
    FAIL() << "accepted: " << m.tuning;
  } catch (const ProblemError& e) {
    EXPECT_THAT(e.what(), HasSubstr(m.message));
    EXPECT_THAT(e.what(), HasSubstr("bad.toml"));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Tuning, MalformedTuning,
    ::testing::Values(
        Malformed{"unknown_key", "[tuning]\nfree = [\"k\"]\numax = 3\n", "tuning.umax: unknown key"},
        Malformed{"unknown_free", "[tuning]\nfree = [\"kk\"]\n", "'kk' is not a parameter of the controller"},
        Malformed{"alphas_free", "[tuning]\nfree = [\"alphas\"]\n", "'alphas' cannot be free"},
        Malformed{"eta_and_chi", "[tuning]\nfree = [\"eta\", \"chi\"]\n", "'eta' and 'chi' are the same gains"},
        Malformed{"empty_free", "[tuning]\nfree = []\n", "tuning.free: no free parameters"},
        Malformed{"log_lo_zero", "[tuning]\nfree = [\"k\"]\nbounds = { k = [0.0, 5.0] }\n",
                  "tuning.bounds.k: lo must be > 0 (searched on a log scale)"},
        Malformed{"alpha_one", "[tuning]\nfree = [\"alpha\"]\nbounds = { alpha = [0.5, 1.0] }\n",
                  "tuning.bounds.alpha: must lie inside (0, 1)"},
        Malformed{"delta0_above_one", "[tuning]\nfree = [\"delta0\"]\nbounds = { delta0 = [0.5, 2.0] }\n",
                  "tuning.bounds.delta0: must lie inside (0, 1]"},
        Malformed{"integral_start_above_one",
                  "[tuning]\nfree = [\"integral_start\"]\nbounds = { integral_start = [0.0, 1.5] }\n",
                  "tuning.bounds.integral_start: must lie inside [0, 1]"},
        Malformed{"empty_range", "[tuning]\nfree = [\"k\"]\nbounds = { k = [2.0, 2.0] }\n",
                  "tuning.bounds.k: empty range"},
        Malformed{"reversed", "[tuning]\nfree = [\"k\"]\nbounds = { k = [3.0, 2.0] }\n", "lo > hi"},
        Malformed{"bounds_not_free", "[tuning]\nfree = [\"k\"]\nbounds = { mu = [0.5, 2.0] }\n",
                  "tuning.bounds.mu: bounds given but 'mu' is not in tuning.free"},
        Malformed{"bounds_arity", "[tuning]\nfree = [\"k\"]\nbounds = { k = [1.0, 2.0, 3.0] }\n",
                  "expected [lo, hi]"}),
    [](const ::testing::TestParamInfo<Malformed>& i) { return std::string(i.param.name); });

TEST(SearchSpace, MissingTuningSectionIsBadInput) {
  const Problem p = parse_problem(tiny_with_tuning(""), "none.toml");
  EXPECT_THROW((void)SearchSpace::from_problem(p), ProblemError);
}

TEST(SearchSpace, LambdaBoxBelowTheoremOneIsInfeasible) {
  // Delta = 0.5: 2 Delta = 1 > hi = 0.9 for lambda2.
  const Problem p = parse_problem(
      tiny_with_tuning("[tuning]\nfree = [\"lambda\"]\nbounds = { lambda = [0.1, 0.9] }\n"), "inf.toml");
  try {
    (void)SearchSpace::from_problem(p);
    FAIL();
  } catch (const InfeasibleError& e) {
    EXPECT_THAT(e.what(), HasSubstr("tuning.bounds.lambda"));
  }
}

TEST(SearchSpace, FixedLambdaViolatingTheoremOneIsInfeasible) {
  std::string text = tiny_with_tuning("[tuning]\nfree = [\"k\"]\n");
  text.replace(text.find("lambda = [2.0, 2.0]"), 19, "lambda = [1.0, 2.0]");  // 1 < 2 sqrt(0.5)
  EXPECT_THROW((void)SearchSpace::from_problem(parse_problem(text, "fixed.toml")), InfeasibleError);
}

TEST(SearchSpace, UnknownLoopIsBadInput) {
  EXPECT_THROW((void)SearchSpace::from_problem(tiny_problem(), {"pitch"}), ProblemError);
}

// ---- variant fixed_time (docs/theory.md §13) --------------------------------------------------

/// tiny.toml under variant fixed_time (k∞ = (1, 2), β = 4/3; no delta0) with the given [tuning].
Problem tiny_fixed_time(const std::string& tuning, const std::string& name = "ft.toml") {
  std::string text = tiny_with_tuning(tuning);
  text.replace(text.find("delta0 = 1.0"), 12, "variant = \"fixed_time\"\nk_inf = [1.0, 2.0]\nbeta = 1.3333333333333333");
  return parse_problem(text, name);
}

TEST(SearchSpaceFixedTime, KInfOnALogScaleAndBetaInsideItsRange) {
  const SearchSpace s = SearchSpace::from_problem(
      tiny_fixed_time("[tuning]\nfree = [\"k\", \"k_inf\", \"beta\"]\nbounds = { k = [0.5, 30.0], k_inf = [0.1, 10.0] }\n"));
  ASSERT_EQ(s.dimension(), 5);  // k (2), k_inf (2), beta, in the fixed order
  EXPECT_EQ(s.coordinates()[2].name, "k_inf[1]");
  EXPECT_TRUE(s.coordinates()[2].log_scale);
  const Coordinate& b = s.coordinates()[4];
  EXPECT_EQ(b.name, "beta");
  EXPECT_FALSE(b.log_scale);
  // Default bounds 1 + [0.05, 0.95] (β_max(2) − 1) = [1.05, 1.95].
  EXPECT_DOUBLE_EQ(b.lo, 1.05);
  EXPECT_DOUBLE_EQ(b.hi, 1.95);
  EXPECT_EQ(s.start_theta(), (std::vector<double>{2.0, 3.0, 1.0, 2.0, 4.0 / 3.0}));
  // θ → gains: β_1 from the recursion, β_1 = β / (1 + (1 − β)) = β / (2 − β).
  const std::vector<double> theta{2.0, 3.0, 0.5, 4.0, 1.5};
  const UchosmaGains g = s.gains(theta)[0];
  EXPECT_EQ(g.nominal.variant, UchosmaVariant::fixed_time);
  EXPECT_EQ(g.nominal.k_inf, (std::vector<double>{0.5, 4.0}));
  EXPECT_DOUBLE_EQ(g.beta, 1.5);
  EXPECT_NEAR(g.nominal.beta[0], 3.0, 1e-15);
  EXPECT_FALSE(g.beta_explicit);
  // θ → spec → gains → θ.
  const UchosmaGains back = uchosma_gains_from_spec(s.specs(theta)[0], 2);
  EXPECT_EQ(s.theta_from_gains({back}), theta);
  // Scaling the nominal part scales k and k∞ together (u0_ft is linear in both).
  const auto scaled = s.scale_nominal_part(theta, 0.5);
  ASSERT_TRUE(scaled.has_value());
  EXPECT_EQ(*scaled, (std::vector<double>{1.0, 1.5, 0.25, 2.0, 1.5}));
  // With k∞ fixed, scaling k alone would not scale u0_ft: refused.
  const SearchSpace k_only = SearchSpace::from_problem(tiny_fixed_time("[tuning]\nfree = [\"k\"]\n"));
  EXPECT_FALSE(k_only.scale_nominal_part(k_only.start_theta(), 0.5).has_value());
}

INSTANTIATE_TEST_SUITE_P(
    FixedTime, MalformedTuning,
    ::testing::Values(
        Malformed{"k_inf_on_theorem", "[tuning]\nfree = [\"k_inf\"]\nbounds = { k_inf = [0.1, 1.0] }\n",
                  "tuning.free: 'k_inf' belongs to variant \"fixed_time\" only"},
        Malformed{"beta_on_theorem", "[tuning]\nfree = [\"beta\"]\n", "tuning.free: 'beta' belongs to variant"}),
    [](const ::testing::TestParamInfo<Malformed>& i) { return std::string(i.param.name); });

TEST(SearchSpaceFixedTime, BadTuningOfTheVariantIsRejectedWithTheKey) {
  const auto message = [](const std::string& tuning) -> std::string {
    try {
      (void)SearchSpace::from_problem(tiny_fixed_time(tuning, "bad.toml"));
    } catch (const ProblemError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_THAT(message("[tuning]\nfree = [\"beta\"]\nbounds = { beta = [1.1, 2.0] }\n"),
              HasSubstr("tuning.bounds.beta: must lie inside (1, 2) for n = 2"));
  EXPECT_THAT(message("[tuning]\nfree = [\"beta\"]\nbounds = { beta = [1.0, 1.5] }\n"),
              HasSubstr("tuning.bounds.beta: must lie inside (1, 2)"));
  EXPECT_THAT(message("[tuning]\nfree = [\"delta0\"]\n"), HasSubstr("tuning.free: 'delta0'"));
  EXPECT_THAT(message("[tuning]\nfree = [\"k_inf\"]\nbounds = { k_inf = [0.0, 1.0] }\n"),
              HasSubstr("tuning.bounds.k_inf: lo must be > 0"));
}

}  // namespace
}  // namespace uchosma::tuner
