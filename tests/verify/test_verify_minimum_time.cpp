// The gap to any controller as uchosma-verify reports it (VerificationResult::minimum_time,
// report.json "minimum_time", docs/theory.md §12): on a double integrator, the bound at the worst
// start against the time-optimal bang-bang time computed here from its closed form, with
// tuning.u_max and, without one, with the gains' own peak |u|; on shipped problems, the bound
// never above the verified worst case; and a plant that states no rate bound, where the bound is
// not computed, says why, and the verification still ends with its verdict.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "sanitized_build.hpp"
#include "scenario_only.hpp"
#include "shipped_problems.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma_verify/verifier.hpp"

namespace uchosma::verifier {
namespace {

// x1' = x2, x2' = u + d with the constant d = 0.5 (a known sup |d|), under the law of
// tests/verify/test_verifier.cpp's double integrator.
Problem double_integrator(const std::string& tuning) {
  return parse_problem(R"toml(
name = "di_gap"
[plant]
kind = "chain"
order = 2
[disturbance]
d = "0.5"
Delta = 0.1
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
grid = [3, 3]
horizon = 15.0
eps = 1e-3
[simulation]
method = "implicit"
step = 1e-3
)toml" + tuning,
                       "di_gap.toml");
}

// The time-optimal bang-bang time of x'' = w, |w| <= A, from (e1, e2) to the origin: one switch
// on e1 = -e2|e2|/(2A) (Pontryagin's classic double integrator).
double bang_bang_time(double e1, double e2, double A) {
  const double s = e1 + e2 * std::abs(e2) / (2 * A);
  if (s > 0) return (e2 + 2 * std::sqrt(A * e1 + e2 * e2 / 2)) / A;
  if (s < 0) return (-e2 + 2 * std::sqrt(-A * e1 + e2 * e2 / 2)) / A;
  return std::abs(e2) / A;
}

// No run reaches the box max |e_i| <= eps sooner than the time to the origin less the time from
// the box's hardest vertex (eps, eps) (docs/theory.md §12), nor sooner than e2 alone can reach
// [-eps, eps] at rate A.
double time_to_box(double e1, double e2, double A, double eps) {
  return std::max({0.0, bang_bang_time(e1, e2, A) - bang_bang_time(eps, eps, A), (std::abs(e2) - eps) / A});
}

// A for f = 0, g = 1, constant d: u_max + sup |d|, each sampled sup raised by 10^-3 as the plant
// states it (docs/theory.md §12: sup |g| (u_max + sup |d|)).
double rate_bound(double u_max, double d) { return 1.001 * (u_max + 1.001 * d); }

void expect_closed_form(const VerificationResult& r, double u_max, const std::string& source) {
  ASSERT_TRUE(r.minimum_time);
  const MinimumTimeGap& g = *r.minimum_time;
  ASSERT_TRUE(g.computed) << g.why;
  EXPECT_EQ(g.u_max_source, source);
  EXPECT_EQ(g.u_max, u_max);
  const double A = rate_bound(u_max, 0.5);
  ASSERT_EQ(g.rate_bounds.size(), 1u);
  EXPECT_NEAR(g.rate_bounds[0], A, 1e-12 * A);
  const std::vector<double>& ic = r.worst_case.worst.ic;
  ASSERT_EQ(ic.size(), 2u);
  EXPECT_EQ(g.worst_ic, ic);
  const double expected = time_to_box(ic[0], ic[1], A, 1e-3);
  EXPECT_GT(expected, 0.0);
  const nlohmann::json j = to_json(r)["minimum_time"];
  EXPECT_EQ(j["computed"], true);
  EXPECT_EQ(j["u_max_source"], source);
  EXPECT_NEAR(j["at_worst_ic"].get<double>(), expected, 1e-12 * expected);
  // Over the grid starts: the largest closed-form time, from the grid's hardest start.
  double hardest = 0.0;
  for (double e1 : {-2.0, 0.0, 2.0})
    for (double e2 : {-3.0, 0.0, 3.0}) hardest = std::max(hardest, time_to_box(e1, e2, A, 1e-3));
  EXPECT_NEAR(j["over_scenario"].get<double>(), hardest, 1e-12 * hardest);
  // And no more than these gains took.
  ASSERT_TRUE(r.worst_case.worst.result.settling_time);
  EXPECT_LE(g.at_worst_ic, *r.worst_case.worst.result.settling_time);
}

TEST(VerifyMinimumTime, DoubleIntegratorWithTuningUmaxIsTheBangBangTime) {
  const VerificationResult r = verify_problem(double_integrator("[tuning]\nu_max = 80.0\n"), scenario_only());
  ASSERT_LE(r.worst_case.peak_u, 80.0);  // the gains are among the controllers the bound speaks of
  expect_closed_form(r, 80.0, "tuning.u_max");
  EXPECT_TRUE(r.stage_seconds.count("minimum_time"));
}

TEST(VerifyMinimumTime, WithoutTuningUmaxTheGainsPeakIsTheBound) {
  const VerificationResult r = verify_problem(double_integrator(""), scenario_only());
  ASSERT_GT(r.worst_case.peak_u, 0.0);
  expect_closed_form(r, r.worst_case.peak_u, "the gains' peak |u|");
  const std::string line = format_summary(r);
  EXPECT_NE(line.find("any controller with |u| <= "), std::string::npos) << line;
  EXPECT_NE(line.find("(the gains' peak |u|)"), std::string::npos) << line;
}

// The gains are a controller whose input stays within their own peak |u| (and, for the shipped
// problems below, within tuning.u_max): the bound from the worst case's start is at most its
// settling time, and the bound over the grid starts at most the slowest grid run's.
TEST(VerifyMinimumTime, TheBoundNeverExceedsTheVerifiedWorstCase) {
  VerifyOptions o = scenario_only();
  o.adversarial_starts = testing::full_or_light(2, 1);
  o.adversarial_evaluations = testing::full_or_light(6, 3);
  // uniform_sta's starts carry the super-twisting coordinate (order 1, two initial values): the
  // bound is stated for chains, and is not computed there.
  const struct {
    const char* name;
    bool computed;
  } cases[] = {{"mass_spring_friction", true}, {"chain3", true}, {"uniform_sta", false}};
  // Under the sanitizers the box's corners only (chain3's 125 runs of 2.5·10^5 steps are the cost):
  // the bound over those starts is still at most their slowest run.
  const int points = testing::full_or_light(1000, 2);
  for (const auto& [name, computed] : cases) {
    Problem p = testing::shipped(name);
    for (int& g : p.scenario.grid) g = std::min(g, points);
    const VerificationResult r = verify_problem(p, o);
    ASSERT_TRUE(r.minimum_time) << name;
    const MinimumTimeGap& g = *r.minimum_time;
    if (p.tuning.u_max > 0) {
      EXPECT_EQ(g.u_max_source, "tuning.u_max") << name;
      ASSERT_LE(r.worst_case.peak_u, p.tuning.u_max) << name << ": the bound speaks of inputs within u_max";
    } else {
      EXPECT_EQ(g.u_max_source, "the gains' peak |u|") << name;
      EXPECT_EQ(g.u_max, r.worst_case.peak_u) << name;
    }
    ASSERT_EQ(g.computed, computed) << name << ": " << g.why;
    if (!computed) {
      EXPECT_NE(g.why.find("augmented"), std::string::npos) << g.why;
      continue;
    }
    EXPECT_GT(g.at_worst_ic, 0.0) << name;
    const auto& worst = r.worst_case.worst.result;
    ASSERT_TRUE(worst.settling_time) << name << ": " << describe_settling(worst);
    EXPECT_LE(g.at_worst_ic, *worst.settling_time) << name;
    double slowest_grid = 0.0;
    for (const auto& c : r.worst_case.grid)
      if (c.result.settling_time) slowest_grid = std::max(slowest_grid, *c.result.settling_time);
    for (const auto& c : r.worst_case.explicit_ics)
      if (c.result.settling_time) slowest_grid = std::max(slowest_grid, *c.result.settling_time);
    EXPECT_LE(g.over_scenario, slowest_grid) << name;
  }
}

// The problem's plant with the Plant defaults for chain_rate_bound and box_rates: a plant written
// without them (docs/new-plant.md) states no bound on its chain's rate.
class NoBoundPlant : public Plant {
 public:
  explicit NoBoundPlant(std::shared_ptr<const Plant> p) : p_(std::move(p)) {}
  std::string_view kind() const override { return "no_bound"; }
  int state_dim() const override { return p_->state_dim(); }
  int input_dim() const override { return p_->input_dim(); }
  std::vector<LoopInfo> loops() const override { return p_->loops(); }
  void state_from_chain(double t, const double* e, double* x) const override { p_->state_from_chain(t, e, x); }
  void chain_from_state(double t, const double* x, double* e) const override { p_->chain_from_state(t, x, e); }
  void actuator_from_chain(double t, const double* x, const double* v, double* u) const override {
    p_->actuator_from_chain(t, x, v, u);
  }
  void rhs(double t, const double* x, const double* u, double* dx) const override { p_->rhs(t, x, u, dx); }
  void chain_rate(double t, const double* x, const double* dx, double* de) const override {
    p_->chain_rate(t, x, dx, de);
  }
  void lumped_disturbance(double t, const double* x, const double* v, double* F) const override {
    p_->lumped_disturbance(t, x, v, F);
  }
  std::string describe() const override { return p_->describe(); }

 private:
  std::shared_ptr<const Plant> p_;
};

TEST(VerifyMinimumTime, APlantWithoutABoundIsReportedNotComputedAndTheVerdictStands) {
  Problem p = double_integrator("[tuning]\nu_max = 80.0\n");
  const VerificationResult reference = verify_problem(p, scenario_only());
  p.plant = std::make_shared<NoBoundPlant>(p.plant);
  const VerificationResult r = verify_problem(p, scenario_only());
  ASSERT_TRUE(r.minimum_time);
  EXPECT_FALSE(r.minimum_time->computed);
  EXPECT_NE(r.minimum_time->why.find("no interval form"), std::string::npos) << r.minimum_time->why;
  const nlohmann::json j = to_json(r);
  EXPECT_EQ(j["minimum_time"]["computed"], false);
  EXPECT_EQ(j["minimum_time"]["why"], r.minimum_time->why);
  EXPECT_EQ(j["minimum_time"]["u_max_source"], "tuning.u_max");
  // The rest of the verification is that of the plant it wraps.
  EXPECT_EQ(r.verdict, reference.verdict);
  EXPECT_EQ(r.worst_case.statuses, reference.worst_case.statuses);
  ASSERT_TRUE(r.worst_case.worst.result.settling_time && reference.worst_case.worst.result.settling_time);
  // The wrapper has no vector-engine form: the scalar engine's runs, equal up to a step or two.
  EXPECT_NEAR(*r.worst_case.worst.result.settling_time, *reference.worst_case.worst.result.settling_time, 2e-3);
  EXPECT_NE(format_summary(r).find("minimum-time bound not computed: "), std::string::npos);
}

// Interrupted before the worst case: nothing to compare with, so no bound at all.
TEST(VerifyMinimumTime, AbsentWhenStoppedBeforeTheWorstCase) {
  std::atomic<bool> stop{true};
  VerifyOptions o = scenario_only();
  o.stop = &stop;
  const VerificationResult r = verify_problem(double_integrator("[tuning]\nu_max = 80.0\n"), o);
  EXPECT_TRUE(r.interrupted);
  EXPECT_FALSE(r.minimum_time);
  EXPECT_TRUE(to_json(r)["minimum_time"].is_null());
}

}  // namespace
}  // namespace uchosma::verifier
