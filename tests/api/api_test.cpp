// The public API (uchosma/tune.hpp, uchosma/verify.hpp): enums round-trip, callbacks stop the
// runs cleanly, a problem built in code equals the same problem read from its file, and the
// summaries' fields equal the JSON the programs write for the same run and seed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "sanitized_build.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/tune.hpp"
#include "uchosma/tune_folder.hpp"
#include "uchosma/verify.hpp"

namespace {

using namespace uchosma;
namespace fs = std::filesystem;

const std::string kTiny = std::string(UCHOSMA_TESTS_DIR) + "/tuner/tiny.toml";

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

/// Runs a program of the build tree; returns its exit code.
int run_program(const std::string& program, const std::string& args) {
  const std::string cmd = std::string(UCHOSMA_BINARY_DIR) + "/" + program + " " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// tests/tuner/tiny.toml, built in code field by field.
Problem tiny_in_code() {
  Problem p;
  p.name = "tiny";
  p.plant_spec = chain_plant(2);
  p.disturbance = {"0.5*sin(t)", 0.5};
  p.controllers = {uchosma_controller(0.5, {2.0, 3.0}, {0.5, 0.5}, {2.0, 2.0})};
  p.scenario.ic_box = {{-2.0, 2.0}, {-2.0, 2.0}};
  p.scenario.grid = {3, 3};
  p.scenario.horizon = 8.0;
  p.scenario.eps = 1e-3;
  p.simulation.method = SimulationMethod::implicit;
  p.simulation.step = 1e-3;
  p.tuning.free = {"k", "eta", "alpha", "lambda"};
  p.tuning.u_max = 60.0;
  p.tuning.hurwitz_margin = 0.1;
  p.tuning.bounds = {{"k", {0.5, 30.0}}, {"eta", {0.05, 0.99}}, {"alpha", {0.5, 0.9}}, {"lambda", {0.5, 40.0}}};
  complete_problem(p);
  return p;
}

TEST(Api, EnumsRoundTrip) {
  for (Verdict v : {Verdict::verified, Verdict::violated, Verdict::inconclusive}) {
    ASSERT_TRUE(verdict_from_string(to_string(v)));
    EXPECT_EQ(*verdict_from_string(to_string(v)), v);
  }
  for (Termination t : {Termination::converged, Termination::budget, Termination::interrupted, Termination::infeasible}) {
    ASSERT_TRUE(termination_from_string(to_string(t)));
    EXPECT_EQ(*termination_from_string(to_string(t)), t);
  }
  // The words are report.json's and summary.json's (README.md).
  EXPECT_EQ(to_string(Verdict::verified), "verified");
  EXPECT_EQ(to_string(Termination::budget), "budget");
  EXPECT_FALSE(verdict_from_string("holds"));
  EXPECT_FALSE(termination_from_string("stopped"));
}

TEST(Api, ProblemInCodeEqualsTheFile) {
  const Problem code = tiny_in_code();
  const Problem file = load_problem(kTiny);
  EXPECT_EQ(code.plant->chain_dim(), 2);
  EXPECT_EQ(code.scenario.initial_conditions(), file.scenario.initial_conditions());
  EXPECT_EQ(code.controllers[0].params, file.controllers[0].params);
  EXPECT_EQ(code.plant->describe(), file.plant->describe());
  EXPECT_TRUE(code.tuning.present);
  EXPECT_EQ(code.tuning.bounds, file.tuning.bounds);
  // Same conditions report from both producers.
  VerifyOptions o;
  o.conditions_only = true;
  VerifySummary a, b;
  verify(o, code, &a);
  verify(o, file, &b);
  EXPECT_EQ(verifier::to_json(a.details.conditions).dump(), verifier::to_json(b.details.conditions).dump());
}

TEST(Api, CompleteProblemNamesTheKey) {
  Problem p = tiny_in_code();
  p.plant = nullptr;
  p.scenario.ics = {{1.0, 2.0, 3.0}};
  try {
    complete_problem(p);
    FAIL() << "a 3-coordinate initial condition of a 2nd-order chain was accepted";
  } catch (const ProblemError& e) {
    EXPECT_EQ(e.key(), "scenario.ics");
  }
  Problem q = tiny_in_code();
  q.controllers.push_back(q.controllers[0]);  // two controllers for one loop
  EXPECT_THROW(complete_problem(q), ProblemError);
}

/// Stops after `after` evaluations (a tune) or when `stage` begins (a verification).
class StopAfter : public TuneCallback, public VerifyCallback {
 public:
  StopAfter(long long after, std::string stage) : after_(after), stage_(std::move(stage)) {}
  CallbackReturn operator()(const TuneProgress& p) override {
    ++calls;
    last_evaluations = p.evaluations;
    return p.evaluations >= after_ ? CallbackReturn::stop : CallbackReturn::continue_run;
  }
  CallbackReturn operator()(const VerifyProgress& p) override {
    ++calls;
    return p.stage == stage_ ? CallbackReturn::stop : CallbackReturn::continue_run;
  }
  int calls = 0;
  long long last_evaluations = 0;

 private:
  long long after_;
  std::string stage_;
};

TEST(Api, TuneCallbackStopsWithTheBestGains) {
  const Problem p = tiny_in_code();
  TuneOptions o;
  o.budget = 40;
  o.seed = 3;
  StopAfter stop(4, "");
  o.callbacks.push_back(&stop);
  TuneSummary s;
  tune(o, p, &s);
  EXPECT_EQ(s.termination, Termination::interrupted);
  EXPECT_EQ(s.evaluations, 4);  // called after every evaluation; the next one is not run
  EXPECT_EQ(stop.calls, 4);
  ASSERT_EQ(s.gains.size(), 1u);  // the best of the four
  EXPECT_EQ(s.gains[0].kind, "uchosma");
  EXPECT_EQ(s.details.log.size(), 4u);
  // The best is the best evaluation of the log (the evaluator's order: feasible first).
  double best_feasible = INFINITY;
  for (const auto& e : s.details.log)
    if (e.eval.violation() <= 1e-9) best_feasible = std::min(best_feasible, e.eval.value);
  if (std::isfinite(best_feasible)) {
    EXPECT_DOUBLE_EQ(s.details.log.back().best, best_feasible);
  }
}

TEST(Api, VerifyCallbackStops) {
  const Problem p = tiny_in_code();
  VerifyOptions o;
  o.lemma1 = false;
  StopAfter stop(0, "worst case: grid");
  o.callbacks.push_back(&stop);
  VerifySummary s;
  verify(o, p, &s);
  EXPECT_TRUE(s.interrupted);
  EXPECT_EQ(s.verdict, Verdict::inconclusive);
  // The grid's batch ran to its end; the adversarial search after it never started.
  EXPECT_EQ(s.details.worst_case.grid.size(), 9u);
  EXPECT_EQ(s.details.worst_case.adversarial_evaluations, 0);
  EXPECT_NE(s.BriefReport().find("inconclusive"), std::string::npos);
}

TEST(Api, ConditionsVerdictOfKnownGains) {
  // λ1 = 1 < 2 √Δ = 2 √0.5 = 1.414 (Lemma 1, docs/theory.md §5): violated, whatever else holds.
  Problem p = tiny_in_code();
  p.controllers = {uchosma_controller(0.5, {2.0, 3.0}, {0.5, 0.5}, {1.0, 2.0})};
  VerifyOptions o;
  o.conditions_only = true;
  VerifySummary s;
  verify(o, p, &s);
  EXPECT_EQ(s.conditions, ConditionsVerdict::fails);
  EXPECT_EQ(s.verdict, Verdict::violated);
  EXPECT_NE(s.FullReport().find("sta_gain_1"), std::string::npos);
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

// A path of this process's own under the temporary directory: ctest runs of other build trees
// on the same machine must not share it.
fs::path unique_temp_path(const std::string& stem) {
  return fs::temp_directory_path() / (stem + "." + std::to_string(::getpid()));
}

// uchosma-tune writes summary.json and gains.json from the same summary the API returns: the
// same run (options, seed) gives the same fields.
TEST(Api, TuneSummaryEqualsTheProgramsJson) {
  const fs::path out = unique_temp_path("uchosma_api_tune");
  fs::remove_all(out);
  const long long budget = uchosma::testing::full_or_light(30, 12);
  const int code = run_program("tuner/uchosma-tune", kTiny + " --budget " + std::to_string(budget) +
                                                        " --seed 3 --threads 2 --verify conditions --quiet --out " +
                                                        out.string());
  ASSERT_TRUE(code == 0 || code == 1 || code == 3) << code;
  TuneOptions o;
  o.budget = budget;
  o.seed = 3;
  o.threads = 1;  // the result does not depend on it
  TuneSummary s;
  tune(o, load_problem(kTiny), &s);
  const nlohmann::json j = read_json(out / "summary.json");
  EXPECT_EQ(j.at("termination"), std::string(to_string(s.termination)));
  EXPECT_EQ(j.at("feasible"), s.feasible);
  EXPECT_EQ(j.at("theta").get<std::vector<double>>(), s.theta);
  EXPECT_EQ(j.at("evaluations"), s.evaluations);
  EXPECT_EQ(j.at("simulations"), s.simulations);
  EXPECT_EQ(j.at("worst_ic").get<std::vector<double>>(), s.worst_ic);
  EXPECT_EQ(j.at("stages").get<std::vector<std::string>>(), s.stages);
  EXPECT_EQ(j.at("binding").size(), s.binding.size());
  EXPECT_EQ(j.at("start_full").at("peak_u"), s.start_peak_u);
  EXPECT_EQ(j.at("tuned_full").at("peak_u"), s.tuned_peak_u);
  if (s.tuned_worst_settling_time) {
    EXPECT_EQ(j.at("tuned_full").at("worst_settling_time"), *s.tuned_worst_settling_time);
  } else {
    EXPECT_TRUE(j.at("tuned_full").at("worst_settling_time").is_null());
  }
  ASSERT_FALSE(s.gains.empty());
  const nlohmann::json gains = read_json(out / "gains.json");
  EXPECT_EQ(gains.at("k").get<std::vector<double>>(), s.gains[0].params.at("k"));
  EXPECT_EQ(gains.at("lambda").get<std::vector<double>>(), s.gains[0].params.at("lambda"));
  fs::remove_all(out);
}

// uchosma-tune's final verification takes the grid's runs from the acceptance scan of the tuned
// gains (report.json worst_case.grid_runs = "given") and reports what a verification that runs the
// grid itself reports.
TEST(Api, TunedVerificationReusesTheAcceptanceScanAndEqualsOneThatRunsTheGrid) {
  const Problem p = load_problem(kTiny);
  TuneOptions o;
  o.budget = uchosma::testing::full_or_light(30, 12);
  o.seed = 3;
  o.threads = 2;
  TuneSummary s;
  tune(o, p, &s);
  ASSERT_FALSE(s.gains.empty());
  ASSERT_NE(s.details.scenario_runs, nullptr);
  EXPECT_EQ(s.details.scenario_runs->controllers, s.gains);
  TuneSummary runs_grid = s;
  runs_grid.details.scenario_runs = nullptr;
  nlohmann::json summary_reused = to_json(p, o, s), summary_fresh = to_json(p, o, runs_grid);
  const fs::path out = unique_temp_path("uchosma_api_tuned_report");
  const TunedCheck reused = verify_tuned(p, o, s, TunedVerification::full, out, {}, &summary_reused);
  const TunedCheck fresh = verify_tuned(p, o, runs_grid, TunedVerification::full, {}, {}, &summary_fresh);
  nlohmann::json a = verifier::to_json(reused.summary.details), b = verifier::to_json(fresh.summary.details);
  EXPECT_EQ(a["worst_case"]["grid_runs"], "given");
  EXPECT_EQ(b["worst_case"]["grid_runs"], "simulated");
  for (nlohmann::json* j : {&a, &b}) {
    j->erase("timing");
    (*j)["worst_case"].erase("grid_runs");
  }
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_EQ(summary_reused.dump(), summary_fresh.dump());
  EXPECT_EQ(reused.verified, fresh.verified);
  // The gap to any controller is the verifier's, with the problem's tuning.u_max as the tuner's
  // summary.json has it; the tuner adds "what binds" and no second gap section.
  ASSERT_TRUE(a["minimum_time"].is_object());
  EXPECT_EQ(a["minimum_time"]["u_max_source"], "tuning.u_max");
  EXPECT_EQ(a["minimum_time"]["u_max"], p.tuning.u_max);
  EXPECT_EQ(summary_reused["minimum_time"]["u_max"], p.tuning.u_max);
  std::ifstream md_file(out / "report" / "report.md");
  const std::string md((std::istreambuf_iterator<char>(md_file)), std::istreambuf_iterator<char>());
  EXPECT_EQ(count_of(md, "## The gap to any controller"), 1u) << md;
  EXPECT_EQ(md.find("Tuning: the gap"), std::string::npos);
  EXPECT_NE(md.find("## Tuning: what binds"), std::string::npos);
  fs::remove_all(out);
}

// uchosma-verify writes report.json (--json) from the summary's details: the same fields.
TEST(Api, VerifySummaryEqualsTheProgramsJson) {
  const fs::path json = unique_temp_path("uchosma_api_verify") += ".json";
  fs::remove(json);
  // Under the sanitizers (simulations 10–100× slower) the conditions-only run: the same fields.
  const bool full = !uchosma::testing::kSanitizedBuild;
  const int code = run_program("verify/uchosma-verify", kTiny + (full ? " --uniformity-max 1" : " --conditions-only") +
                                                            " --quiet --seed 5 --json " + json.string());
  VerifyOptions o;
  o.seed = 5;
  o.uniformity_max_exponent = 1;
  o.conditions_only = !full;
  VerifySummary s;
  verify(o, load_problem(kTiny), &s);
  EXPECT_EQ(code, s.verdict == Verdict::verified ? 0 : s.verdict == Verdict::violated ? 1 : 3);
  const nlohmann::json j = read_json(json);
  fs::remove(json);
  EXPECT_EQ(j.at("warnings").get<std::vector<std::string>>(), s.warnings);
  EXPECT_EQ(j.at("verdict"), std::string(full ? to_string(s.verdict) : verifier::to_string(s.conditions)));
  if (!full) return;
  EXPECT_EQ(j.at("reasons").get<std::vector<std::string>>(), s.reasons);
  EXPECT_EQ(j.at("interrupted"), s.interrupted);
  const auto& wc = j.at("worst_case");
  EXPECT_EQ(wc.at("ic").get<std::vector<double>>(), s.worst_ic);
  EXPECT_EQ(wc.at("peak_u"), s.peak_u);
  EXPECT_EQ(wc.at("settled_fraction"), s.settled_fraction);
  EXPECT_EQ(wc.at("max_total_variation_rate"), s.max_total_variation_rate);
  if (s.worst_settling_time) {
    EXPECT_EQ(wc.at("settling_time"), *s.worst_settling_time);
  } else {
    EXPECT_TRUE(wc.at("settling_time").is_null());
  }
}

}  // namespace
