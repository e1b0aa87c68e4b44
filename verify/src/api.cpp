// uchosma::verify (uchosma/verify.hpp): the public entry point over verify_problem and
// check_conditions.
#include "uchosma/verify.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

namespace uchosma {
namespace {

/// Hands the verifier's progress reports to the callbacks one at a time. Worker threads report
/// "d of N done" after counting but before taking the lock, so reports can arrive out of order:
/// a stage's fraction never goes back (a stale report is dropped). A stop from any callback sets
/// the flag the verifier checks at its stop points (the flag SIGINT sets in the programs).
class ProgressRelay {
 public:
  ProgressRelay(const std::vector<VerifyCallback*>& callbacks, std::atomic<bool>* stop)
      : callbacks_(callbacks), stop_(stop), t0_(std::chrono::steady_clock::now()) {}

  void report(const std::string& stage, double fraction) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stage == last_.stage && fraction < last_.fraction) return;
    last_.stage = stage;
    last_.fraction = fraction;
    last_.elapsed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    for (VerifyCallback* c : callbacks_)
      if (c != nullptr && (*c)(last_) == CallbackReturn::stop) stop_->store(true);
  }

 private:
  const std::vector<VerifyCallback*>& callbacks_;
  std::atomic<bool>* stop_;
  std::chrono::steady_clock::time_point t0_;
  std::mutex mutex_;
  VerifyProgress last_;
};

}  // namespace

void verify(const VerifyOptions& options, const Problem& problem, VerifySummary* summary) {
  if (summary == nullptr) throw std::invalid_argument("uchosma::verify: summary is null");
  // Counts a caller passes (the Python module's keywords): a negative one would silently mean 0.
  const std::pair<const char*, int> counts[] = {
      {"adversarial_starts", options.adversarial_starts},
      {"adversarial_evaluations", options.adversarial_evaluations},
      {"lemma1_evaluations", options.lemma1_options.search_evaluations},
      {"uniformity_max_exponent", options.uniformity_max_exponent}};
  for (const auto& [name, value] : counts)
    if (value < 0) throw std::invalid_argument(std::string("uchosma::verify: ") + name + " = " + std::to_string(value) + " is negative");
  *summary = VerifySummary{};
  VerifySummary& s = *summary;
  s.conditions_only = options.conditions_only;
  if (options.conditions_only) {
    const auto t0 = std::chrono::steady_clock::now();
    // Delta = "estimate": the scenario's grid and ics give sup |dF/dt| (no adversarial search here).
    const bool estimate = problem.disturbance.Delta_estimate;
    std::optional<Problem> estimated;
    if (estimate) {
      s.details.delta_scenario = verifier::observe_scenario_rate(problem, options.threads);
      if (s.details.delta_scenario.observed) estimated = verifier::with_estimated_delta(problem, &s.details.delta_scenario);
    }
    if (estimate && !estimated)
      s.details.conditions.problem = problem.name;  // no Δ to check with (the verdict says why)
    else
      s.details.conditions = verifier::check_conditions(estimated ? *estimated : problem);
    if (estimated) {
      const verifier::ScenarioRate& ds = s.details.delta_scenario;
      s.details.conditions.warnings.push_back(fmt::format(
          "Delta estimated: {:.6g} = {:.6g} x the |dF/dt| = {:.6g} observed on the scenario's grid and ics "
          "(at t = {:.6g} s, from the {} case {})",
          ds.declared, ds.margin, *ds.observed, ds.t, ds.source, nlohmann::json(ds.ic).dump()));
    }
    s.conditions = s.details.conditions.verdict();
    s.verdict = s.conditions == ConditionsVerdict::holds   ? Verdict::verified
                : s.conditions == ConditionsVerdict::fails ? Verdict::violated
                                                           : Verdict::inconclusive;
    if (estimate && !estimated) {
      s.verdict = Verdict::inconclusive;
      s.reasons.push_back("Delta = \"estimate\" could not be estimated: " + s.details.delta_scenario.unavailable);
    }
    s.details.verdict = s.verdict;
    s.warnings = s.details.conditions.warnings;
    if (s.conditions == ConditionsVerdict::fails) s.reasons.push_back("conditions fail: " + s.details.conditions.failing());
    if (s.conditions == ConditionsVerdict::not_covered)
      s.reasons.push_back("no analytic result covers " + s.details.conditions.uncovered() +
                          "; its conditions are shown for reference only");
    s.details.reasons = s.reasons;
    s.elapsed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    s.details.elapsed_seconds = s.elapsed_seconds;
    return;
  }
  verifier::VerifyOptions run;
  static_cast<VerifyOptions&>(run) = options;
  std::atomic<bool> stop{false};
  ProgressRelay relay(options.callbacks, &stop);
  run.stop = &stop;
  if (!options.callbacks.empty())
    run.progress = [&relay](const std::string& stage, double fraction) { relay.report(stage, fraction); };
  s.details = verifier::verify_problem(problem, run);
  const verifier::VerificationResult& r = s.details;
  s.verdict = r.verdict;
  s.conditions = r.conditions.verdict();
  s.reasons = r.reasons;
  s.warnings = r.conditions.warnings;
  s.interrupted = r.interrupted;
  s.worst_settling_time = r.worst_case.worst.result.settling_time;
  s.worst_ic = r.worst_case.worst.ic;
  s.settled_fraction = r.worst_case.settled_fraction;
  s.peak_u = r.worst_case.peak_u;
  s.max_total_variation_rate = r.worst_case.max_total_variation_rate;
  s.elapsed_seconds = r.elapsed_seconds;
}

std::string VerifySummary::BriefReport() const {
  if (conditions_only)
    return fmt::format("{}: conditions {} ({:.1f} s)", to_string(verdict), verifier::to_string(conditions),
                       elapsed_seconds);
  return fmt::format("{}: worst-case settling time {} from {}, {:.0f}% settled, peak |u| {:.4g} ({:.1f} s)",
                     to_string(verdict),
                     worst_settling_time ? fmt::format("{:.4g} s", *worst_settling_time) : std::string("not settled"),
                     nlohmann::json(worst_ic).dump(), 100.0 * settled_fraction, peak_u, elapsed_seconds);
}

std::string VerifySummary::FullReport() const {
  return conditions_only ? verifier::format_table(details.conditions) : verifier::format_summary(details);
}

}  // namespace uchosma
