// The objective interface and every back end: Theorem 1 constraints against check_theorem1, a toy
// problem with a known constrained optimum found by each back end, and on the tiny problem every
// back end lowers the objective from the start and keeps the constraints.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <tuple>

#include <fmt/format.h>

#include "tuner_test_util.hpp"
#include "uchosma/theory/conditions.hpp"
#include "uchosma_tuner/backends.hpp"
#include "uchosma_tuner/tuner.hpp"

namespace uchosma::tuner {
namespace {

using testing::tiny_problem;

SimOptions tiny_sim(const Problem& p) {
  SimOptions o = sim_options_from_problem(p);
  o.disturbance_metrics = false;
  return o;
}

TEST(SettlingObjective, ConstraintsAgreeWithCheckTheorem1) {
  const Problem p = tiny_problem();
  const SearchSpace s = SearchSpace::from_problem(p);
  const SettlingObjective obj(p, s, reduced_initial_conditions(p), tiny_sim(p), 1);
  ASSERT_EQ(obj.constraint_names(),
            (std::vector<std::string>{"gain_dominance[1]", "gain_dominance[2]", "hurwitz", "u_max"}));
  for (const std::vector<double>& u :
       {std::vector<double>{0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5}, std::vector<double>{0.1, 0.9, 1.0, 0.2, 0.0, 0.3, 0.3},
        std::vector<double>{0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0}}) {
    const std::vector<double> theta = s.from_unit(u);
    const UchosmaGains g = s.gains(theta)[0];
    const TheoremReport rep = check_theorem1(g, p.disturbance.Delta);
    const std::vector<double> c = obj.analytic_constraints(theta);
    // gain_dominance: k_i > chi_i Delta0^(1 - alpha_i)  <=>  eta_i Delta0^(1-alpha_i) < 1.
    for (int i = 0; i < 2; ++i) {
      const double lhs = g.nominal.eta[i] * std::pow(g.delta0, 1.0 - g.nominal.alpha[i]);
      EXPECT_NEAR(c[i], lhs - (1.0 - kStrictMargin), 1e-12);
    }
    bool dominance = true;
    for (const auto& cond : rep.conditions)
      if (cond.id == "gain_dominance") dominance = cond.holds;
    EXPECT_EQ(dominance, c[0] < 0 && c[1] < 0) << "the margin 1e-3 is not crossed in these points";
    // hurwitz: required margin (0.1) minus the margin check_theorem1 computes.
    EXPECT_NEAR(c[2], 0.1 - rep.hurwitz.margin, 1e-9);
  }
}

TEST(SettlingObjective, FixedTimeConstraintsAreItsTwoHurwitzConditions) {
  // Variant fixed_time (docs/theory.md §13): hurwitz_origin and hurwitz_infinity replace
  // gain_dominance and hurwitz; each is tuning.hurwitz_margin (0.1) minus the margin that
  // check_fixed_time reports.
  std::string text = testing::tiny_with_tuning(
      "[tuning]\nfree = [\"k\", \"k_inf\", \"beta\"]\nu_max = 60.0\nhurwitz_margin = 0.1\n"
      "bounds = { k = [0.5, 30.0], k_inf = [0.05, 20.0] }\n");
  text.replace(text.find("delta0 = 1.0"), 12, "variant = \"fixed_time\"\nk_inf = [1.0, 2.0]\nbeta = 1.3333333333333333");
  const Problem p = parse_problem(text, "ft.toml");
  const SearchSpace s = SearchSpace::from_problem(p);
  const SettlingObjective obj(p, s, reduced_initial_conditions(p), tiny_sim(p), 1);
  ASSERT_EQ(obj.constraint_names(), (std::vector<std::string>{"hurwitz_origin", "hurwitz_infinity", "u_max"}));
  for (const std::vector<double>& u : {std::vector<double>{0.5, 0.5, 0.5, 0.5, 0.5},
                                       std::vector<double>{0.0, 1.0, 1.0, 0.0, 0.9},
                                       std::vector<double>{1.0, 0.0, 0.0, 0.0, 0.1}}) {
    const std::vector<double> theta = s.from_unit(u);
    const TheoremReport rep = check_fixed_time(s.gains(theta)[0], p.disturbance.Delta);
    const std::vector<double> c = obj.analytic_constraints(theta);
    ASSERT_EQ(c.size(), 2u);
    for (const auto& cond : rep.conditions) {
      if (cond.id == "hurwitz_origin") {
        EXPECT_NEAR(c[0], 0.1 - cond.margin, 1e-9);
      } else if (cond.id == "hurwitz_infinity") {
        EXPECT_NEAR(c[1], 0.1 - cond.margin, 1e-9);
      } else if (cond.id == "beta_range" || cond.id == "beta_recursion") {
        EXPECT_TRUE(cond.holds) << cond.text;
      }
    }
  }
  // By hand at the start point: s² + 3 s + 2 = (s + 1)(s + 2), margin 1; s² + 2 s + 1, margin 1.
  const std::vector<double> c = obj.analytic_constraints(s.start_theta());
  EXPECT_NEAR(c[0], 0.1 - 1.0, 1e-7);
  EXPECT_NEAR(c[1], 0.1 - 1.0, 1e-6);  // a double root: the eigenvalues are ~1e-8 apart
}

TEST(SettlingObjective, MuScaledSuperTwistingConstraintsWhenMuIsFree) {
  // λ1 μ1 > 2√Δ and λ2 μ1²/2 > Δ (search_space.hpp), as 1.001·bound/λ − 1 ≤ 0; tiny's Δ = 0.5.
  const Problem p = parse_problem(testing::tiny_with_tuning(
                                      "[tuning]\nfree = [\"lambda\", \"mu\"]\n"
                                      "bounds = { lambda = [0.5, 40.0], mu = [0.2, 2.0] }\n"),
                                  "mu.toml");
  const SearchSpace s = SearchSpace::from_problem(p);
  ASSERT_TRUE(s.mu_free());
  const SettlingObjective obj(p, s, reduced_initial_conditions(p), tiny_sim(p), 1);
  ASSERT_EQ(obj.constraint_names(),
            (std::vector<std::string>{"gain_dominance[1]", "gain_dominance[2]", "hurwitz", "sta_gain_1_mu",
                                      "sta_gain_2_mu"}));
  for (const auto& [l1, l2, m1] : {std::tuple{3.0, 5.0, 0.5}, std::tuple{1.5, 1.2, 1.7}, std::tuple{2.0, 3.9, 0.5}}) {
    const std::vector<double> theta{l1, l2, m1, 1.0};  // lambda[1], lambda[2], mu[1], mu[2]
    const std::vector<double> c = obj.analytic_constraints(theta);
    ASSERT_EQ(c.size(), 5u);
    // μ1 < 1: the μ-scaled bounds 2√Δ/μ1, 2Δ/μ1²; μ1 ≥ 1: Theorem 1's 2√Δ, 2Δ.
    const double b1 = 2.0 * std::sqrt(0.5) / std::min(m1, 1.0), b2 = 2.0 * 0.5 / std::min(m1 * m1, 1.0);
    EXPECT_NEAR(c[3], 1.001 * b1 / l1 - 1.0, 1e-12);
    EXPECT_NEAR(c[4], 1.001 * b2 / l2 - 1.0, 1e-12);
  }
}

TEST(SettlingObjective, PeakCorrectionScalesTheUmaxConstraint) {
  const Problem p = tiny_problem();
  const SearchSpace s = SearchSpace::from_problem(p);
  const auto active = reduced_initial_conditions(p);
  SettlingObjective obj(p, s, active, tiny_sim(p), 1);
  EXPECT_EQ(obj.peak_correction(), 1.0);
  const std::vector<double> u(7, 0.5);
  // The peak over the active set, simulated directly.
  Problem q = p;
  q.controllers = s.specs(s.from_unit(u));
  std::vector<BatchJob> jobs;
  for (const auto& e0 : active) jobs.push_back(BatchJob{e0, nullptr});
  double peak = 0.0;
  for (const SimResult& r : simulate_batch(make_closed_loop(q), jobs, tiny_sim(p), 1).results)
    peak = std::max(peak, r.peak_u);
  ASSERT_GT(peak, 0.0);
  const double plain = obj.evaluate(u, false).constraints.back();
  EXPECT_NEAR(plain, peak / 60.0 - 1.0, 1e-12);  // tiny.toml: u_max = 60
  obj.set_peak_correction(1.25);
  const Evaluation e = obj.evaluate(u, false);
  EXPECT_NEAR(e.constraints.back(), 1.25 * peak / 60.0 - 1.0, 1e-12);
  EXPECT_EQ(e.peak_u, peak) << "peak_u stays the simulated value";
  EXPECT_THROW(obj.set_peak_correction(0.0), std::invalid_argument);
  EXPECT_THROW(obj.set_peak_correction(std::nan("")), std::invalid_argument);
}

TEST(SettlingObjective, PenaltiesRankAboveTheHorizon) {
  SimResult settled;
  settled.status = SimStatus::settled;
  settled.settling_time = 3.0;
  SimResult small, large, diverged;
  small.status = large.status = SimStatus::not_settled;
  small.itae = 0.1;
  large.itae = 100.0;
  diverged.status = SimStatus::diverged;
  const double T = 8.0;
  EXPECT_DOUBLE_EQ(job_cost(settled, T), 3.0);
  EXPECT_GT(job_cost(small, T), T);
  EXPECT_GT(job_cost(large, T), job_cost(small, T));
  EXPECT_GT(job_cost(diverged, T), job_cost(large, T));
}

// ---- a toy objective with a known answer -------------------------------------------------------
// min (u1 − 0.8)² + (u2 − 0.8)²  s.t.  u1 + u2 ≤ 1: the optimum is (0.5, 0.5), value 0.18.
class ToyObjective final : public Objective {
 public:
  int dimension() const override { return 2; }
  int num_constraints() const override { return 1; }
  int num_cases() const override { return 1; }
  std::vector<std::string> constraint_names() const override { return {"sum"}; }
  Evaluation evaluate(const std::vector<double>& u, bool want_residuals) override {
    Evaluation e;
    e.value = (u[0] - 0.8) * (u[0] - 0.8) + (u[1] - 0.8) * (u[1] - 0.8);
    e.constraints = {u[0] + u[1] - 1.0};
    e.cases = {e.value};
    if (want_residuals) e.residuals = {u[0] - 0.8, u[1] - 0.8, 10.0 * std::max(0.0, e.constraints[0])};
    return e;
  }
};

class EveryBackend : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryBackend, FindsTheToyOptimum) {
  ToyObjective toy;
  EvaluatorOptions eo;
  eo.budget = 3000;
  eo.feasibility_tolerance = 1e-4;
  Evaluator ev(eo);
  ev.set_objective(&toy, 0);
  const std::vector<double> u0{0.2, 0.3};
  ev.evaluate(u0);
  const std::string msg = run_backend(GetParam(), ev, u0, 2500, 7).message;
  ASSERT_TRUE(ev.best_feasible()) << msg;
  // Ceres solves a penalty problem: its optimum sits 0.0015 outside the constraint, so the
  // tracked feasible incumbent is close but not on it.
  const double tol = GetParam() == "ceres" ? 0.05 : 0.02;
  EXPECT_NEAR(ev.best_u()[0], 0.5, tol) << msg;
  EXPECT_NEAR(ev.best_u()[1], 0.5, tol) << msg;
  EXPECT_NEAR(ev.best().value, 0.18, 2 * tol) << msg;
  EXPECT_LE(ev.evaluations(), 2501);
}

TEST_P(EveryBackend, LowersTheObjectiveOnTheTinyProblemWithinConstraints) {
  const Problem p = tiny_problem();
  const SearchSpace s = SearchSpace::from_problem(p);
  SimOptions so = tiny_sim(p);
  so.horizon = 6.0;
  so.settings.step = 2e-3;
  SettlingObjective obj(p, s, reduced_initial_conditions(p), so, 1);
  EvaluatorOptions eo;
  eo.budget = 100;
  Evaluator ev(eo);
  ev.set_objective(&obj, 0);
  const std::vector<double> u0 = s.to_unit(s.start_theta());
  const Evaluation start = ev.evaluate(u0);
  ASSERT_LE(start.violation(), 0.0) << "the tiny problem's own gains are feasible";
  const std::string msg = run_backend(GetParam(), ev, u0, 99, 3).message;
  ASSERT_TRUE(ev.best_feasible()) << msg;
  EXPECT_LT(ev.best().value, start.value) << msg;
  const std::vector<double> theta = s.from_unit(ev.best_u());
  const TheoremReport rep = check_theorem1(s.gains(theta)[0], p.disturbance.Delta);
  EXPECT_TRUE(rep.all_hold()) << msg;
  EXPECT_GE(rep.hurwitz.margin, p.tuning.hurwitz_margin);
  EXPECT_LE(ev.best().peak_u, p.tuning.u_max);
}

INSTANTIATE_TEST_SUITE_P(Backends, EveryBackend, ::testing::ValuesIn(backend_names()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = i.param;
                           for (char& c : n)
                             if (c == ':') c = '_';
                           return n;
                         });

// ---- pagmo2's population back ends (built with UCHOSMA_PAGMO; EveryBackend above runs them on
// the toy and the tiny problem too) -------------------------------------------------------------
std::vector<std::string> population_backends() {
  std::vector<std::string> out;
  for (const auto& n : backend_names())
    if (n.rfind("pagmo:", 0) == 0) out.push_back(n);
  return out;
}

#define SKIP_WITHOUT_PAGMO()                                                                           \
  if (population_backends().empty())                                                                   \
  GTEST_SKIP() << "built without pagmo2 (UCHOSMA_PAGMO off: CMake did not find libpagmo-dev), so there " \
                  "is no population back end to test"

TEST(PopulationBackends, AreGlobalStages) {
  SKIP_WITHOUT_PAGMO();
  EXPECT_EQ(population_backends(), (std::vector<std::string>{"pagmo:cmaes", "pagmo:sade", "pagmo:xnes"}));
  for (const auto& n : population_backends()) EXPECT_TRUE(is_global_backend(n)) << n;
  TuneOptions o;
  o.optimizer = "pagmo:cmaes+nlopt:LN_COBYLA";
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.optimizer = "nlopt:LN_COBYLA+pagmo:cmaes";
  EXPECT_FALSE(o.IsValid(&why));
}

// The whole evaluation sequence, as the checkpoint's replay relies on it.
std::vector<std::vector<double>> path_of(const std::string& name, std::uint64_t seed, long long budget,
                                         StageOutcome* outcome = nullptr) {
  ToyObjective toy;
  EvaluatorOptions eo;
  eo.budget = budget + 1;
  eo.feasibility_tolerance = 1e-4;
  Evaluator ev(eo);
  ev.set_objective(&toy, 0);
  const std::vector<double> u0{0.2, 0.3};
  ev.evaluate(u0);
  const StageOutcome o = run_backend(name, ev, u0, budget, seed);
  if (outcome) *outcome = o;
  std::vector<std::vector<double>> path;
  for (const auto& e : ev.log()) path.push_back(e.u);
  return path;
}

TEST(PopulationBackends, SameSeedSamePathAnotherSeedAnother) {
  SKIP_WITHOUT_PAGMO();
  for (const auto& n : population_backends()) {
    const auto a = path_of(n, 11, 200), b = path_of(n, 11, 200), c = path_of(n, 12, 200);
    EXPECT_GT(a.size(), 20u) << n;
    EXPECT_EQ(a, b) << n;
    EXPECT_NE(a, c) << n << ": the seed draws the initial population";
  }
}

TEST(PopulationBackends, SayWhetherTheyConvergedOrRanOutOfGenerations) {
  SKIP_WITHOUT_PAGMO();
  for (const auto& n : population_backends()) {
    StageOutcome small, large;
    (void)path_of(n, 3, 20, &small);
    EXPECT_EQ(small.stop, StageStop::budget) << small.message;
    EXPECT_THAT(small.message, ::testing::HasSubstr("not converged"));
    // With room to spare the population contracts onto the optimum (0.5, 0.5) and stops by its
    // own tolerance, before the budget.
    const auto path = path_of(n, 3, 20000, &large);
    EXPECT_EQ(large.stop, StageStop::converged) << large.message;
    EXPECT_THAT(large.message, ::testing::HasSubstr("converged"));
    EXPECT_LT(path.size(), 20000u) << large.message;
    const auto& last = path.back();
    EXPECT_NEAR(last[0] + last[1], 1.0, 0.02) << n << ": the last sample lies on the active constraint";
  }
}

// ---- several global stages (TuneOptions::global_stages, local_starts) --------------------------
// round_search, the pipeline's round 0, runs GLOBAL+LOCAL on the toy with 2 or 3 independent
// global stages and either choice of local starts: it must still end at the optimum (0.5, 0.5).
TEST(RoundSearch, SeveralGlobalStagesReachTheToyOptimum) {
  for (const auto& global : backend_names()) {
    if (!is_global_backend(global)) continue;
    for (int g : {2, 3}) {
      for (const char* starts : {"best", "each_stage"}) {
        ToyObjective toy;
        EvaluatorOptions eo;
        eo.budget = 3000;
        eo.feasibility_tolerance = 1e-4;
        Evaluator ev(eo);
        ev.set_objective(&toy, 0);
        ev.evaluate({0.2, 0.3});
        std::vector<std::string> lines;
        lines.reserve(8);
        RoundHooks hooks;
        hooks.on_end = [&](const StageOutcome&, const std::string& line) { lines.push_back(line); };
        (void)round_search(ev, {global, "nlopt:LN_COBYLA"}, 2500, 7, RoundPlan{g, starts}, hooks);
        const std::string what = global + ", " + std::to_string(g) + " stages, " + starts;
        ASSERT_TRUE(ev.best_feasible()) << what;
        EXPECT_NEAR(ev.best_u()[0], 0.5, 0.02) << what;
        EXPECT_NEAR(ev.best_u()[1], 0.5, 0.02) << what;
        EXPECT_NEAR(ev.best().value, 0.18, 0.04) << what;
        EXPECT_LE(ev.evaluations(), 2501) << what;
        // One line per global stage, numbered, then the local stage(s).
        ASSERT_GE(lines.size(), static_cast<std::size_t>(g) + 1) << what;
        for (int k = 0; k < g; ++k)
          EXPECT_EQ(lines[static_cast<std::size_t>(k)].rfind(fmt::format("global stage {} of {}", k + 1, g), 0), 0u)
              << lines[static_cast<std::size_t>(k)];
        EXPECT_NE(lines[static_cast<std::size_t>(g)].find("LN_COBYLA"), std::string::npos) << lines[static_cast<std::size_t>(g)];
      }
    }
  }
}

TEST(RoundSearch, GlobalStageSeeds) {
  // Stage 0 keeps the run's seed (one stage is the pipeline as before); the others are distinct
  // from it, from each other and from the next seeds (no stage is stage 0 of a run seeded seed + g).
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    EXPECT_EQ(global_stage_seed(seed, 0), seed);
    for (int g = 1; g < 4; ++g) {
      const std::uint64_t s = global_stage_seed(seed, g);
      EXPECT_GT(s, 16u) << seed << " " << g;
      EXPECT_TRUE(seen.insert(s).second) << seed << " " << g;
    }
  }
}

TEST(Backends, UnknownNameIsRejected) {
  ToyObjective toy;
  Evaluator ev(EvaluatorOptions{});
  ev.set_objective(&toy, 0);
  EXPECT_THROW(run_backend("nlopt:LN_NOPE", ev, {0.5, 0.5}, 10, 1), std::invalid_argument);
  TuneOptions o;
  o.optimizer = "nlopt:LN_COBYLA+nlopt:GN_ISRES";
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, ::testing::HasSubstr("second stage must be a local method"));
}

}  // namespace
}  // namespace uchosma::tuner
