// The pipeline on the tiny problem: exchange method, interruption + resume with the same seed
// ends where an uninterrupted run does, the same result for 1 and 2 threads, outputs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <limits>

#include "sanitized_build.hpp"
#include "tuner_test_util.hpp"
#include "uchosma/controllers/uchosma.hpp"
#include "uchosma/problem/gains_json.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma_tuner/backends.hpp"
#include "uchosma_tuner/tuner.hpp"

namespace uchosma::tuner {
namespace {

using testing::tiny_problem;

TuneOptions small_options() {
  TuneOptions o;
  o.budget = 30;
  o.seed = 5;
  o.threads = 1;
  o.tune_step = 2e-3;
  return o;
}

TEST(Tune, ImprovesTheTinyProblemAndChecksTheFullGrid) {
  const Problem p = tiny_problem();
  const TuneResult r = tune(p, small_options());
  EXPECT_TRUE(r.feasible);
  EXPECT_TRUE(r.termination == Termination::converged || r.termination == Termination::budget);
  EXPECT_EQ(r.full_size, 9u);  // the 3 x 3 grid (corners and centre are grid points)
  EXPECT_LT(r.best_full.value, r.start_full.value);
  EXPECT_LE(r.best_full.peak_u, p.tuning.u_max);
  EXPECT_LE(r.evaluations, 30);
  EXPECT_EQ(static_cast<long long>(r.log.size()), r.evaluations);
  // history.csv: header and one row per evaluation
  const std::string csv = history_csv(r);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "evaluation,round,objective,best_so_far,constraint_violation,feasible,simulations");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), r.evaluations + 1);
  // gains.json is the controller object and reads back to the same gains
  const nlohmann::json j = gains_json(p, r.specs);
  std::string err;
  const ControllerSpec back = controller_from_json(j, 2, &err);
  ASSERT_EQ(err, "");
  EXPECT_EQ(back.params.at("k"), r.specs[0].params.at("k"));
}

TEST(Tune, InterruptedAndResumedRunEndsWhereAnUninterruptedOneDoes) {
  const Problem p = tiny_problem();
  const TuneResult full = tune(p, small_options());

  std::atomic<bool> stop{false};
  TuneOptions o = small_options();
  o.stop = &stop;
  o.after_evaluation = [&](long long count) {
    if (count == 12) stop.store(true);
  };
  const TuneResult part = tune(p, o);
  ASSERT_EQ(part.termination, Termination::interrupted);
  EXPECT_EQ(part.evaluations, 12);
  EXPECT_FALSE(part.specs.empty()) << "the best gains so far are kept";

  TuneOptions r = small_options();
  r.resume = nlohmann::json::parse(part.checkpoint.dump());  // through text, as on disk
  const TuneResult resumed = tune(p, r);
  EXPECT_EQ(resumed.replayed, 12);
  EXPECT_EQ(resumed.termination, full.termination);
  EXPECT_EQ(resumed.evaluations, full.evaluations);
  EXPECT_EQ(resumed.theta, full.theta);
  EXPECT_EQ(resumed.best_full.value, full.best_full.value);
  ASSERT_EQ(resumed.log.size(), full.log.size());
  for (std::size_t i = 0; i < full.log.size(); ++i) EXPECT_EQ(resumed.log[i].eval.value, full.log[i].eval.value);
}

// Periodic checkpoints: every checkpoint_every evaluations with checkpoint_seconds = 0; with a
// long checkpoint_seconds only the first periodic one and the final one. The final checkpoint and
// the result are the same either way.
TEST(Tune, CheckpointSecondsThrottlesThePeriodicCheckpointsOnly) {
  const Problem p = tiny_problem();
  auto run = [&](double seconds, int* calls, nlohmann::json* last) {
    TuneOptions o = small_options();
    o.checkpoint_every = 5;
    o.checkpoint_seconds = seconds;
    o.on_checkpoint = [=](const nlohmann::json& c) {
      ++*calls;
      *last = c;
    };
    return tune(p, o);
  };
  int every = 0, throttled = 0;
  nlohmann::json last_every, last_throttled;
  const TuneResult a = run(0.0, &every, &last_every);
  const TuneResult b = run(1e9, &throttled, &last_throttled);
  ASSERT_GE(a.evaluations, 10);
  EXPECT_EQ(every, static_cast<int>(a.evaluations / 5) + 1);
  EXPECT_EQ(throttled, 2);
  EXPECT_EQ(last_every.dump(), last_throttled.dump());
  EXPECT_EQ(a.theta, b.theta);
  std::string why;
  TuneOptions bad = small_options();
  for (double s : {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    bad.checkpoint_seconds = s;
    EXPECT_FALSE(bad.IsValid(&why));
    EXPECT_THAT(why, ::testing::HasSubstr("checkpoint_seconds"));
  }
}

TEST(Tune, CheckpointOfAnotherSetUpIsRejected) {
  const Problem p = tiny_problem();
  TuneOptions o = small_options();
  o.budget = 6;
  const TuneResult a = tune(p, o);
  TuneOptions b = small_options();
  b.seed = 99;
  b.resume = a.checkpoint;
  try {
    (void)tune(p, b);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("'seed'"));
  }
}

// The search's runs end once settled (TuneOptions::stop_runs_once_settled): on the tiny problem no
// run leaves the ball after the dwell, so every evaluation's value, and so the whole search, is the
// one of full-horizon runs: the same gains, value and evaluations, with runs cut short.
TEST(Tune, RunsEndedOnceSettledGiveTheFullRunsResult) {
  const Problem p = tiny_problem();
  TuneOptions o = small_options();
  o.stop_runs_once_settled = false;
  const TuneResult full = tune(p, o);
  o.stop_runs_once_settled = true;
  const TuneResult cut = tune(p, o);
  EXPECT_EQ(full.runs_ended_once_settled, 0);
  EXPECT_GT(cut.runs_ended_once_settled, 0);
  EXPECT_EQ(cut.theta, full.theta);
  EXPECT_EQ(cut.best_full.value, full.best_full.value);
  EXPECT_EQ(cut.evaluations, full.evaluations);
  EXPECT_EQ(cut.simulations, full.simulations);
}

TEST(Tune, SameResultForOneAndTwoThreads) {
  const Problem p = tiny_problem();
  TuneOptions o = small_options();
  o.budget = 16;
  const TuneResult one = tune(p, o);
  o.threads = 2;
  const TuneResult two = tune(p, o);
  EXPECT_EQ(one.theta, two.theta);
  EXPECT_EQ(one.best_full.value, two.best_full.value);
  EXPECT_EQ(one.evaluations, two.evaluations);
}

// tiny.toml with a taller box in e2 (sigma(0) = e2(0) up to 10) and mu2 = 3: the first implicit
// super-twisting step from sigma(0) = -10 makes the peak |u| depend on the step (the start gains:
// 220.1 at the problem's step 1e-3, 211.7 at 4e-3), like robot_arm's.
Problem step_sensitive_problem(double u_max) {
  std::string text = testing::tiny_with_tuning(
      "[tuning]\nfree = [\"k\", \"eta\", \"alpha\", \"lambda\"]\nu_max = " + std::to_string(u_max) +
      "\nhurwitz_margin = 0.1\nbounds = { k = [0.5, 30.0], eta = [0.05, 0.99], alpha = [0.5, 0.9], "
      "lambda = [0.5, 40.0] }\n");
  text.replace(text.find("[[-2.0, 2.0], [-2.0, 2.0]]"), 26, "[[-2.0, 2.0], [-10.0, 10.0]]");
  text.replace(text.find("mu = [1.0, 1.0]"), 15, "mu = [1.0, 3.0]");
  return parse_problem(text, "step_sensitive.toml");
}

// Peak |u| over `ics` simulated directly (not through the tuner's scans) at step h.
double direct_peak(const Problem& p, const std::vector<ControllerSpec>& specs,
                   const std::vector<std::vector<double>>& ics, double h) {
  Problem q = p;
  q.controllers = specs;
  SimOptions o = sim_options_from_problem(q);
  o.settings.step = h;
  std::vector<BatchJob> jobs;
  for (const auto& e0 : ics) jobs.push_back(BatchJob{e0, nullptr});
  double peak = 0.0;
  for (const SimResult& r : simulate_batch(make_closed_loop(q), jobs, o, 1).results) peak = std::max(peak, r.peak_u);
  return peak;
}

TEST(Tune, AcceptedGainsMeetUmaxAtTheProblemsStepNotOnlyAtTheTuningStep) {
  const double u_max = 215.0;
  const Problem p = step_sensitive_problem(u_max);
  const auto ics = p.scenario.initial_conditions();  // what uchosma-verify scans
  // The premise, measured directly: the start gains meet u_max at the tuning step only.
  ASSERT_LT(direct_peak(p, p.controllers, ics, 4e-3), u_max);
  ASSERT_GT(direct_peak(p, p.controllers, ics, 1e-3), u_max);

  TuneOptions o = small_options();
  o.tune_step = 4e-3;
  o.budget = 60;
  const TuneResult r = tune(p, o);
  ASSERT_TRUE(r.feasible) << r.BriefReport();
  EXPECT_EQ(r.check_step, 1e-3);
  EXPECT_EQ(r.tune_step, 4e-3);
  const double fine = direct_peak(p, r.specs, ics, 1e-3);
  EXPECT_LE(fine, u_max) << "the accepted gains exceed u_max at the problem's step";
  // The reported figure is the one at the problem's step.
  EXPECT_DOUBLE_EQ(r.best_full.peak_u, fine);
  ASSERT_FALSE(r.peak_corrections.empty());
  EXPECT_GT(r.peak_corrections[0], 1.0) << "the coarse step under-estimates the peak here";
}

TEST(Tune, NeverEndsWorseThanTheStartOnTheFullGrid) {
  // The search judges gains on its active set at the tuning step; the result must still never be
  // worse on the full grid at the problem's step than the start (worse: slower, or above u_max).
  // Here one round of ISRES at a tuning step of 10 h ends on an incumbent whose peak |u| the
  // coarse step under-estimates: above u_max at the problem's step (simulated directly below, so
  // the safeguard is needed; on the helicopter the same safeguard catches a slower result:
  // tuner/README.md). The tuner must then return the start, which meets u_max.
  const Problem p = tiny_problem();
  TuneOptions o = small_options();
  o.optimizer = "nlopt:GN_ISRES";
  o.budget = 40;
  o.max_rounds = 1;
  o.tune_step = 10.0 * p.simulation.step;
  const TuneResult r = tune(p, o);
  const SearchSpace space = SearchSpace::from_problem(p);
  const std::vector<double> theta0 = space.start_theta();
  const auto ics = full_initial_conditions(p);
  const double h = p.simulation.step;

  ASSERT_FALSE(r.log.empty());
  std::size_t incumbent = 0;
  for (std::size_t i = 1; i < r.log.size(); ++i)
    if (better(r.log[i].eval, r.log[incumbent].eval, 1e-9)) incumbent = i;
  const std::vector<double> theta_inc = space.from_unit(r.log[incumbent].u);
  ASSERT_NE(theta_inc, theta0);
  ASSERT_GT(direct_peak(p, space.specs(theta_inc), ics, h), p.tuning.u_max)
      << "the search's incumbent meets u_max: this case no longer needs the safeguard";
  ASSERT_LE(direct_peak(p, space.specs(theta0), ics, h), p.tuning.u_max);

  ASSERT_TRUE(r.feasible);
  EXPECT_EQ(r.theta, theta0);
  Problem q = p;
  std::vector<BatchJob> jobs;
  for (const auto& e0 : ics) jobs.push_back(BatchJob{e0, nullptr});
  EXPECT_DOUBLE_EQ(r.best_full.worst_settling,
                   simulate_batch(make_closed_loop(q), jobs, sim_options_from_problem(q), 1).worst_settling_time);
}

TEST(Tune, GainsJustAboveUmaxAreRestoredByScalingTheNominalPart) {
  // u_max a hair below the start gains' peak (measured directly, at the problem's step) and
  // COBYLA's smallest budget: its first steps are +0.1 along k1, k2, eta1, eta2 (unit
  // coordinates), which all raise the peak, so no evaluated gains meet u_max, the acceptance scan
  // of the best (the start) fails on u_max only, and the u_max restoration scales the nominal
  // gains k down by one of its factors until the full grid meets u_max. The result: feasible, at
  // or below u_max (simulated directly), the start's other coordinates unchanged.
  const Problem base = tiny_problem();
  const auto ics = base.scenario.initial_conditions();
  const double start_peak = direct_peak(base, base.controllers, ics, base.simulation.step);
  Problem p = base;
  p.tuning.u_max = 0.9995 * start_peak;
  TuneOptions o = small_options();
  o.tune_step = 0.0;  // the problem's step: one fidelity, no peak correction
  o.optimizer = "nlopt:LN_COBYLA";
  o.budget = 5;
  const TuneResult r = tune(p, o);
  bool restored = false;
  for (const auto& stage : r.stages) restored = restored || stage.find("u_max restoration") != std::string::npos;
  ASSERT_TRUE(restored) << "premise: the search itself found no gains within u_max\n" << r.BriefReport();
  ASSERT_TRUE(r.feasible) << r.BriefReport();
  EXPECT_LE(direct_peak(p, r.specs, ics, p.simulation.step), p.tuning.u_max);
  const SearchSpace space = SearchSpace::from_problem(p);
  const std::vector<double> start = space.start_theta();
  ASSERT_EQ(r.theta.size(), start.size());
  const double factor = r.theta[0] / start[0];
  EXPECT_LT(factor, 1.0);
  EXPECT_GE(factor, 0.95);
  EXPECT_NEAR(r.theta[1] / start[1], factor, 1e-12);  // both k_i by the same factor
  for (std::size_t i = 2; i < start.size(); ++i)  // (through the unit cube's log map: not bitwise)
    EXPECT_NEAR(r.theta[i], start[i], 1e-12 * std::abs(start[i])) << space.coordinates()[i].name;
}

TEST(Tune, WithMuFreeTheResultKeepsTheMuScaledSuperTwistingConditions) {
  const Problem p = parse_problem(testing::tiny_with_tuning(
                                      "[tuning]\nfree = [\"k\", \"lambda\", \"mu\"]\nu_max = 60.0\n"
                                      "bounds = { k = [0.5, 30.0], lambda = [0.5, 40.0], mu = [0.1, 2.0] }\n"),
                                  "mu_free.toml");
  const TuneResult r = tune(p, small_options());
  ASSERT_TRUE(r.feasible) << r.BriefReport();
  const UchosmaGains g = uchosma_gains_from_spec(r.specs[0], 2);
  const double Delta = p.disturbance.Delta;
  EXPECT_GT(g.sta.lambda1 * g.sta.mu1, 2.0 * std::sqrt(Delta));
  EXPECT_GT(g.sta.lambda2 * g.sta.mu1 * g.sta.mu1 / 2.0, Delta);
  EXPECT_GT(g.sta.lambda1, 2.0 * std::sqrt(Delta));  // and Theorem 1 as printed
  EXPECT_GT(g.sta.lambda2, 2.0 * Delta);
}

TEST(Tune, ReducedScenarioIsCornersCentreAndIcs) {
  const Problem p = tiny_problem();
  const auto red = reduced_initial_conditions(p);
  ASSERT_EQ(red.size(), 5u);
  EXPECT_EQ(red[0], (std::vector<double>{-2.0, -2.0}));
  EXPECT_EQ(red[3], (std::vector<double>{2.0, 2.0}));
  EXPECT_EQ(red[4], (std::vector<double>{0.0, 0.0}));
  EXPECT_DOUBLE_EQ(automatic_tune_step(p), 1e-3);  // max(h, min(5h, 8/40000)) with h = 1e-3
}

TEST(Tune, SaysWhyTheSearchStopped) {
  const Problem p = testing::tiny_problem();
  TuneOptions o = small_options();
  o.budget = 5;
  const TuneResult spent = tune(p, o);
  EXPECT_EQ(spent.evaluations, 5);
  EXPECT_EQ(spent.search_stop.reason, "budget");
  EXPECT_THAT(spent.search_stop.detail, ::testing::HasSubstr("all 5 evaluations spent"));
  EXPECT_THAT(spent.BriefReport(), ::testing::HasSubstr("search stopped: budget"));

  std::atomic<bool> stop{false};
  o = small_options();
  o.stop = &stop;
  o.after_evaluation = [&](long long count) {
    if (count == 7) stop.store(true);
  };
  EXPECT_EQ(tune(p, o).search_stop.reason, "interrupted");

  // With a budget to spare the rounds stop on their own: a round from the incumbent that gains
  // less than 1 %, which the detail shows with the two values.
  // (358 of 400 evaluations, 3 rounds, in the Release suite; a smaller budget under the
  // sanitizers, where any of the three outcomes below may occur and each is checked.)
  o = small_options();
  o.budget = uchosma::testing::full_or_light(400, 60);
  const TuneResult r = tune(p, o);
  if (!uchosma::testing::kSanitizedBuild) {
    ASSERT_LT(r.evaluations, o.budget);
  }
  // A stalled last round is `converged` even when it was also the last round allowed.
  if (r.evaluations >= o.budget) {
    EXPECT_EQ(r.search_stop.reason, "budget") << r.search_stop.detail;
  } else if (r.search_stop.reason == "converged") {
    EXPECT_THAT(r.search_stop.detail, ::testing::HasSubstr("by less than 1 %"));
  } else {
    EXPECT_EQ(r.search_stop.reason, "round_limit") << r.search_stop.detail;
    EXPECT_EQ(r.rounds, o.max_rounds);
  }
  if (!uchosma::testing::kSanitizedBuild) {
    EXPECT_EQ(r.search_stop.reason, "converged") << r.search_stop.detail;
    EXPECT_LT(r.rounds, o.max_rounds);
  }
  EXPECT_EQ(r.search_stop.stalled_evaluations, r.stalled_evaluations);
}

bool have_pagmo() {
  for (const auto& n : backend_names())
    if (n == "pagmo:cmaes") return true;
  return false;
}

TEST(Tune, APopulationStageResumesWhereItWasInterruptedAndIgnoresTheThreadCount) {
  if (!have_pagmo()) GTEST_SKIP() << "built without pagmo2 (UCHOSMA_PAGMO off: CMake did not find libpagmo-dev)";
  const Problem p = tiny_problem();
  for (const char* optimizer : {"pagmo:cmaes+nlopt:LN_COBYLA", "pagmo:sade+nlopt:LN_COBYLA"}) {
    TuneOptions o = small_options();
    o.optimizer = optimizer;
    o.budget = 40;
    const TuneResult full = tune(p, o);
    EXPECT_TRUE(full.feasible) << optimizer;
    EXPECT_LT(full.best_full.value, full.start_full.value) << optimizer;
    const std::string global = std::string(optimizer).substr(0, std::string(optimizer).find('+'));
    EXPECT_EQ(full.stages.at(1).rfind("round 0: " + global + ":", 0), 0u) << full.stages.at(1);

    TuneOptions two = o;
    two.threads = 2;
    const TuneResult t = tune(p, two);
    EXPECT_EQ(t.theta, full.theta) << optimizer;
    EXPECT_EQ(t.evaluations, full.evaluations) << optimizer;

    // Interrupted inside the population stage: evaluations 2-10 (the start, then a population of
    // 5 for one generation: the stage's 11 of the round's 24 evaluations).
    std::atomic<bool> stop{false};
    TuneOptions part_o = o;
    part_o.stop = &stop;
    part_o.after_evaluation = [&](long long count) {
      if (count == 6) stop.store(true);
    };
    const TuneResult part = tune(p, part_o);
    ASSERT_EQ(part.termination, Termination::interrupted) << optimizer;
    TuneOptions resume = o;
    resume.resume = nlohmann::json::parse(part.checkpoint.dump());
    const TuneResult resumed = tune(p, resume);
    EXPECT_EQ(resumed.replayed, 6) << optimizer;
    EXPECT_EQ(resumed.theta, full.theta) << optimizer;
    ASSERT_EQ(resumed.log.size(), full.log.size()) << optimizer;
    for (std::size_t i = 0; i < full.log.size(); ++i) EXPECT_EQ(resumed.log[i].u, full.log[i].u) << optimizer << " " << i;
  }
}

}  // namespace
}  // namespace uchosma::tuner

namespace uchosma::tuner {
namespace {

// Each NLopt stage says why it stopped (tuner/README.md "Why a stage stopped"): COBYLA given
// fewer evaluations than its first simplex needs (d + 1 = 8 for the tiny problem's seven free
// gains: k, η, α, λ) stops on its evaluation limit, which the stage line must say, never
// "converged".
TEST(Tune, AStageThatRanOutOfEvaluationsSaysSo) {
  const Problem p = testing::tiny_problem();
  TuneOptions o = small_options();
  o.optimizer = "nlopt:LN_COBYLA";
  o.budget = 5;  // the smallest budget the tuner takes
  const TuneResult r = tune(p, o);
  bool seen = false;
  for (const std::string& s : r.stages) {
    if (s.find("LN_COBYLA") == std::string::npos) continue;
    seen = true;
    EXPECT_NE(s.find("nlopt result 5 (evaluation limit, not converged)"), std::string::npos) << s;
    EXPECT_EQ(s.find("converged:"), std::string::npos) << s;
  }
  EXPECT_TRUE(seen) << "no COBYLA stage ran";
}

LogEntry entry(std::vector<double> u, double value, double violation) {
  LogEntry e;
  e.u = std::move(u);
  e.eval.value = value;
  if (violation > 0) e.eval.constraints = {violation};
  return e;
}

TEST(DistinctStarts, BestFirstFeasibleFirstAndFarApart) {
  // RMS distances in the unit square: a–b 0.05, a–c 0.4, a–d ≈ 0.566, c–d 0.2.
  const std::vector<LogEntry> log{
      entry({0.9, 0.9}, 0.1, 0.0),   // 0: before `first`: never chosen, although the best
      entry({0.1, 0.1}, 1.0, 0.0),   // 1: a
      entry({0.15, 0.05}, 0.5, 0.0), // 2: b, better than a but 0.05 from it
      entry({0.5, 0.5}, 2.0, 0.0),   // 3: c
      entry({0.7, 0.7}, 0.2, 0.3),   // 4: d: the lowest value, but infeasible
  };
  using Starts = std::vector<std::vector<double>>;
  EXPECT_EQ(distinct_starts(log, 1, 2, 0.15, 1e-9), (Starts{{0.15, 0.05}, {0.5, 0.5}}));  // b, then c (a too close)
  EXPECT_EQ(distinct_starts(log, 1, 3, 0.15, 1e-9), (Starts{{0.15, 0.05}, {0.5, 0.5}, {0.7, 0.7}}));
  EXPECT_EQ(distinct_starts(log, 1, 4, 0.01, 1e-9),
            (Starts{{0.15, 0.05}, {0.1, 0.1}, {0.5, 0.5}, {0.7, 0.7}}));  // all, feasible by value
  EXPECT_EQ(distinct_starts(log, 1, 3, 0.3, 1e-9), (Starts{{0.15, 0.05}, {0.5, 0.5}}));  // d is 0.2 from c
  EXPECT_EQ(distinct_starts(log, 5, 2, 0.15, 1e-9), Starts{});
}

TEST(Tune, TheDefaultPipelineRefinesTwoDistinctPointsOfTheGlobalStage) {
  const Problem p = testing::tiny_problem();
  TuneOptions o = small_options();
  auto round0_stages = [](const TuneResult& r) {
    std::vector<std::string> out;
    for (const std::string& s : r.stages)
      if (s.rfind("round 0: ", 0) == 0 && s.find("u_max constraint") == std::string::npos) out.push_back(s);
    return out;
  };
  // 7 free gains: two starts need 2 · 4 (7 + 1) = 64 evaluations after the global stage. Budget
  // 60 (round 0: 36, global stage 17) leaves 18: one start, the global stage's best.
  o.budget = 60;
  const std::vector<std::string> small = round0_stages(tune(p, o));
  ASSERT_EQ(small.size(), 2u) << ::testing::PrintToString(small);
  EXPECT_EQ(small[1].rfind("round 0: LN_COBYLA", 0), 0u) << small[1];
  // Budget 250 (round 0: 150, global stage 74) leaves 75: two starts.
  o.budget = 250;
  const TuneResult r = tune(p, o);
  const std::vector<std::string> round0 = round0_stages(r);
  ASSERT_EQ(round0.size(), 3u) << ::testing::PrintToString(r.stages);
  EXPECT_NE(round0[0].find("GN_ISRES"), std::string::npos) << round0[0];
  EXPECT_EQ(round0[1].rfind("round 0: start 1: LN_COBYLA", 0), 0u) << round0[1];
  EXPECT_EQ(round0[2].rfind("round 0: start 2: LN_COBYLA", 0), 0u) << round0[2];
  EXPECT_EQ(r.budget, 250);
  EXPECT_LE(r.evaluations, 250);
  // The log: the round's start, the global stage's n1 evaluations, then each local stage, whose
  // first evaluation is its start. Both starts are points of the global stage, at least 0.15
  // apart (RMS, unit cube), and the first is the global stage's best.
  auto count = [](const std::string& s) { return std::stoll(s.substr(s.rfind('(') + 1)); };
  const long long n1 = count(round0[0]), n2 = count(round0[1]);
  ASSERT_GT(n1, 0);
  ASSERT_LT(1 + n1 + n2, static_cast<long long>(r.log.size()));
  const std::vector<double>& a = r.log[static_cast<std::size_t>(1 + n1)].u;
  const std::vector<double>& b = r.log[static_cast<std::size_t>(1 + n1 + n2)].u;
  auto in_global = [&](const std::vector<double>& u) {
    for (long long i = 1; i <= n1; ++i)
      if (r.log[static_cast<std::size_t>(i)].u == u) return true;
    return false;
  };
  EXPECT_TRUE(in_global(a));
  EXPECT_TRUE(in_global(b));
  double d2 = 0.0;
  for (std::size_t j = 0; j < a.size(); ++j) d2 += (a[j] - b[j]) * (a[j] - b[j]);
  EXPECT_GE(std::sqrt(d2 / static_cast<double>(a.size())), 0.15);
  for (long long i = 1; i <= n1; ++i) {
    const Evaluation& e = r.log[static_cast<std::size_t>(i)].eval;
    if (e.violation() <= 1e-9) {
      EXPECT_GE(e.value, r.log[static_cast<std::size_t>(1 + n1)].eval.value);
    }
  }
}

TEST(Tune, StalledEvaluationsCountTheLastRoundsEvaluationsWithoutImprovement) {
  const Problem p = testing::tiny_problem();
  const TuneResult r = tune(p, small_options());
  ASSERT_FALSE(r.log.empty());
  // From history.csv's columns: the trailing rows of the last round whose best_so_far equals the
  // last row's, not counting the first of them (where the best was reached).
  long long expected = 0;
  for (std::size_t i = r.log.size() - 1; i > 0; --i) {
    if (r.log[i - 1].round != r.log.back().round || r.log[i - 1].best != r.log.back().best) break;
    ++expected;
  }
  EXPECT_EQ(r.stalled_evaluations, expected);
  EXPECT_LT(r.stalled_evaluations, r.evaluations);
}


}  // namespace
}  // namespace uchosma::tuner

namespace uchosma::tuner {
namespace {

TuneOptions with_global_stages(int g, const char* local_starts) {
  TuneOptions o;
  o.budget = 30;
  o.seed = 5;
  o.threads = 1;
  o.tune_step = 2e-3;
  o.global_stages = g;
  o.local_starts = local_starts;
  return o;
}

// Several global stages (tuner/README.md, "The default pipeline"): resumable from a checkpoint
// taken inside the second global stage, and the same for 1 and 2 threads.
TEST(Tune, SeveralGlobalStagesResumeAndIgnoreTheThreadCount) {
  const Problem p = tiny_problem();
  for (const char* starts : {"best", "each_stage"}) {
    // Budget 30: round 0 has 18, its global share 8 (4 per stage); evaluation 7 is in the second.
    const TuneOptions o = with_global_stages(2, starts);
    const TuneResult full = tune(p, o);
    EXPECT_TRUE(full.feasible) << starts;
    TuneOptions two = o;
    two.threads = 2;
    const TuneResult t = tune(p, two);
    EXPECT_EQ(t.theta, full.theta) << starts;
    ASSERT_EQ(t.log.size(), full.log.size()) << starts;
    for (std::size_t i = 0; i < full.log.size(); ++i) EXPECT_EQ(t.log[i].u, full.log[i].u) << starts << " " << i;

    std::atomic<bool> stop{false};
    TuneOptions part_o = o;
    part_o.stop = &stop;
    part_o.after_evaluation = [&](long long count) {
      if (count == 7) stop.store(true);
    };
    const TuneResult part = tune(p, part_o);
    ASSERT_EQ(part.termination, Termination::interrupted) << starts;
    TuneOptions resume = o;
    resume.resume = nlohmann::json::parse(part.checkpoint.dump());
    const TuneResult resumed = tune(p, resume);
    EXPECT_EQ(resumed.replayed, 7) << starts;
    EXPECT_EQ(resumed.theta, full.theta) << starts;
    EXPECT_EQ(resumed.best_full.value, full.best_full.value) << starts;
    ASSERT_EQ(resumed.log.size(), full.log.size()) << starts;
    for (std::size_t i = 0; i < full.log.size(); ++i) EXPECT_EQ(resumed.log[i].u, full.log[i].u) << starts << " " << i;

    // Another number of stages is another path: its checkpoint is rejected.
    TuneOptions other = with_global_stages(3, starts);
    other.resume = part.checkpoint;
    try {
      (void)tune(p, other);
      ADD_FAILURE() << "a checkpoint of 2 global stages resumed a run of 3";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("'global_stages'"));
    }
  }
}

// A checkpoint written before global_stages and local_starts existed (no such keys) is one
// global stage and "best": it resumes a run with those settings.
TEST(Tune, ACheckpointWithoutGlobalStagesIsOneStage) {
  const Problem p = tiny_problem();
  TuneOptions o = with_global_stages(1, "best");
  o.budget = 6;
  nlohmann::json c = tune(p, o).checkpoint;
  TuneOptions r = o;
  r.resume = c;
  const long long replayed = tune(p, r).replayed;
  EXPECT_GT(replayed, 0);
  c.erase("global_stages");
  c.erase("local_starts");
  r.resume = c;
  EXPECT_EQ(tune(p, r).replayed, replayed);
  r = with_global_stages(2, "best");
  r.budget = 6;
  r.resume = c;
  EXPECT_THROW((void)tune(p, r), std::invalid_argument);
}

TEST(Tune, GlobalStagesOptionsAreChecked) {
  std::string why;
  TuneOptions o;
  o.global_stages = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, ::testing::HasSubstr("global_stages = 0"));
  o.global_stages = 2;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.optimizer = "nlopt:LN_COBYLA";  // no global stage to repeat
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, ::testing::HasSubstr("needs a GLOBAL+LOCAL optimizer"));
  o.optimizer = "default";
  o.local_starts = "all";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, ::testing::HasSubstr("local_starts = 'all'"));
}

// Round 0 with 3 global stages on the tiny problem: three ISRES runs with the seeds
// global_stage_seed gives, an equal part of the global share each, from the same start; with
// "each_stage" the local stage starts from the best point of each (those 0.15 apart).
TEST(Tune, ThreeGlobalStagesThenTheBestOfEach) {
  const Problem p = tiny_problem();
  TuneOptions o = with_global_stages(3, "each_stage");
  o.budget = 250;  // round 0: 150; global share 74: 24, 25, 25; local 75 (>= 2 · 4 (7 + 1))
  const TuneResult r = tune(p, o);
  std::vector<std::string> round0;
  round0.reserve(r.stages.size());
  for (const std::string& s : r.stages)
    if (s.rfind("round 0: ", 0) == 0 && s.find("u_max constraint") == std::string::npos) round0.push_back(s);
  ASSERT_GE(round0.size(), 4u) << ::testing::PrintToString(r.stages);
  auto count = [](const std::string& s) { return std::stoll(s.substr(s.rfind('(') + 1)); };
  std::vector<std::pair<std::size_t, std::size_t>> ranges;
  ranges.reserve(3);
  std::size_t at = 1;  // after the round's start
  for (int g = 0; g < 3; ++g) {
    const std::string& line = round0[static_cast<std::size_t>(g)];
    EXPECT_EQ(line.rfind(fmt::format("round 0: global stage {} of 3 (seed {}): GN_ISRES", g + 1,
                                     global_stage_seed(5, g)), 0), 0u) << line;
    // Stage g gets (74 - what the earlier ones used) / (3 - g); ISRES may stop a generation early.
    const auto n = static_cast<std::size_t>(count(line));
    EXPECT_GE(n, 20u) << line;
    EXPECT_LE(n, 28u) << line;
    ranges.emplace_back(at, at + n);
    at += n;
  }
  EXPECT_LE(at - 1, 74u) << "the global share";
  // Independent runs from the same start: ISRES's first point is the start, its next ones are
  // drawn from the stage's seed, so the stages' second points differ.
  EXPECT_NE(r.log[ranges[0].first + 1].u, r.log[ranges[1].first + 1].u);
  EXPECT_NE(r.log[ranges[1].first + 1].u, r.log[ranges[2].first + 1].u);
  // Stages 2 and 3 begin with the round's start (log[0]), which stage 1's log does not repeat.
  EXPECT_EQ(r.log[ranges[1].first].u, r.log[0].u);
  EXPECT_EQ(r.log[ranges[2].first].u, r.log[0].u);
  // The local starts: the feasible best of each stage (by value) other than the round's start,
  // best first, 0.15 apart.
  std::vector<std::pair<double, std::vector<double>>> bests;
  bests.reserve(3);
  for (const auto& [first, last] : ranges) {
    double v = std::numeric_limits<double>::infinity();
    std::vector<double> u;
    for (std::size_t i = first; i < last; ++i)
      if (r.log[i].u != r.log[0].u && r.log[i].eval.violation() <= 1e-9 && r.log[i].eval.value < v)
        v = r.log[i].eval.value, u = r.log[i].u;
    ASSERT_FALSE(u.empty()) << "a global stage of the tiny problem with no feasible point";
    bests.emplace_back(v, u);
  }
  std::stable_sort(bests.begin(), bests.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::vector<double>> expected;
  expected.reserve(3);
  for (const auto& [v, u] : bests) {
    bool far = true;
    for (const auto& c : expected) {
      double d2 = 0.0;
      for (std::size_t j = 0; j < u.size(); ++j) d2 += (c[j] - u[j]) * (c[j] - u[j]);
      far = far && std::sqrt(d2 / static_cast<double>(u.size())) >= 0.15;
    }
    if (far) expected.push_back(u);
  }
  ASSERT_GE(expected.size(), 2u) << "the test needs stages that end apart";
  if (expected.size() > 2) expected.resize(2);  // 75 evaluations: two starts of 4 (7 + 1) = 32
  ASSERT_EQ(round0.size(), 3 + expected.size()) << ::testing::PrintToString(round0);
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(round0[3 + k].rfind(fmt::format("round 0: start {}: LN_COBYLA", k + 1), 0), 0u) << round0[3 + k];
    EXPECT_EQ(r.log[at].u, expected[k]) << "start " << k + 1 << " is the local stage's first evaluation";
    at += static_cast<std::size_t>(count(round0[3 + k]));
  }
  EXPECT_LE(r.evaluations, 250);
}

}  // namespace
}  // namespace uchosma::tuner
