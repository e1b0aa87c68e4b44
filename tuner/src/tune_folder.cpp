// uchosma-tune's output folder (uchosma/tune_folder.hpp): summary.json, the tune's files and the
// verification of the tuned gains.
#include "uchosma/tune_folder.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "uchosma/report/atomic_file.hpp"
#include "uchosma_verify/conditions_check.hpp"
#include "uchosma_verify/report_writer.hpp"

namespace uchosma {
namespace {

nlohmann::json time_or_null(const std::optional<double>& t) { return t ? nlohmann::json(*t) : nlohmann::json(); }

}  // namespace

std::string format_settling_time(double t) { return std::isfinite(t) ? fmt::format("{:.4g} s", t) : "not settled"; }

nlohmann::json to_json(const Problem& problem, const TuneOptions& options, const TuneSummary& ts) {
  const tuner::TuneResult& r = ts.details;
  nlohmann::json summary;
  summary["problem"] = problem.name;
  summary["optimizer"] = options.optimizer;
  summary["termination"] = std::string(to_string(ts.termination));
  summary["feasible"] = ts.feasible;
  summary["theta"] = ts.theta;
  summary["binding"] = nlohmann::json::array();
  for (const auto& b : ts.binding) summary["binding"].push_back(tuner::to_json(b));
  summary["worst_ic"] = ts.worst_ic;
  if (ts.minimum_time) summary["minimum_time"] = verifier::to_json(*ts.minimum_time);
  if (ts.Delta_estimate) {
    const DeltaEstimate& e = *ts.Delta_estimate;
    nlohmann::json rounds = nlohmann::json::array();
    for (const auto& r : e.rounds)
      rounds.push_back({{"Delta", r.Delta}, {"observed", r.observed ? nlohmann::json(*r.observed) : nlohmann::json(nullptr)}});
    summary["Delta_estimate"] = {{"margin", e.margin}, {"start_observed", e.start_observed}, {"rounds", rounds},
                                 {"consistent", e.consistent}, {"message", e.message},
                                 {"Delta", e.rounds.empty() ? nlohmann::json(nullptr) : nlohmann::json(e.rounds.back().Delta)}};
  }
  summary["stages"] = ts.stages;
  summary["evaluations"] = ts.evaluations;
  summary["budget"] = ts.budget;
  summary["stalled_evaluations"] = ts.stalled_evaluations;  // at the end, without improvement
  summary["search_stopped"] = {{"reason", r.search_stop.reason},
                               {"detail", r.search_stop.detail},
                               {"last_stage_converged", r.search_stop.last_stage_converged},
                               {"stalled_evaluations", r.search_stop.stalled_evaluations}};
  summary["simulations"] = ts.simulations;
  summary["runs_ended_once_settled"] = r.runs_ended_once_settled;  // search runs cut at settling + dwell
  summary["elapsed_seconds"] = ts.elapsed_seconds;
  summary["tune_step"] = r.tune_step;    // the objective's simulations and start_full
  summary["check_step"] = r.check_step;  // the acceptance scan and tuned_full: the problem's step
  summary["peak_corrections"] = r.peak_corrections;  // ρ per round (u_max constraint)
  summary["start_full"] = {{"objective", r.start_full.value}, {"peak_u", ts.start_peak_u},
                           {"worst_settling_time", time_or_null(ts.start_worst_settling_time)}};
  summary["tuned_full"] = {{"objective", r.best_full.value}, {"peak_u", ts.tuned_peak_u},
                           {"worst_settling_time", time_or_null(ts.tuned_worst_settling_time)}};
  return summary;
}

void write_tune_files(const std::filesystem::path& out, const Problem& problem, const TuneSummary& ts) {
  write_file_atomically(out / "history.csv", tuner::history_csv(ts.details));
  if (!ts.gains.empty())
    write_file_atomically(out / "gains.json", tuner::gains_json(problem, ts.gains).dump(2) + "\n");
}

TunedCheck verify_tuned(const Problem& problem, const TuneOptions& options, const TuneSummary& ts,
                        TunedVerification how, const std::filesystem::path& out,
                        const std::vector<VerifyCallback*>& callbacks, nlohmann::json* summary_json) {
  if (ts.gains.empty()) throw std::invalid_argument("uchosma::verify_tuned: the tune evaluated no gains");
  if (summary_json == nullptr) throw std::invalid_argument("uchosma::verify_tuned: summary_json is null");
  TunedCheck check;
  check.tuned = problem;
  check.tuned.controllers = ts.gains;
  VerifyOptions vo;
  vo.conditions_only = how != TunedVerification::full;
  vo.threads = options.threads;
  vo.seed = options.seed;
  // A lighter verification than uchosma-verify's default (the grid itself is complete): two
  // adversarial starts of 30 evaluations and the uniformity study up to R = 10^3.
  vo.adversarial_starts = 2;
  vo.adversarial_evaluations = 30;
  vo.uniformity_max_exponent = 3;
  vo.callbacks = callbacks;
  vo.scenario_runs = ts.details.scenario_runs;  // the acceptance scan of these gains: not run again
  VerifySummary& vs = check.summary;
  uchosma::verify(vo, check.tuned, &vs);
  const verifier::ConditionsCheck& cc = vs.details.conditions;
  bool ok = vs.conditions == verifier::ConditionsVerdict::holds;
  std::vector<std::string>& reasons = check.reasons;
  if (vs.conditions == verifier::ConditionsVerdict::fails) reasons.push_back("an analytic condition fails: " + cc.failing());
  if (vs.conditions == verifier::ConditionsVerdict::not_covered)
    reasons.push_back("no analytic result covers " + cc.uncovered() + ": the gains are not verified");
  nlohmann::json& summary = *summary_json;
  if (how == TunedVerification::full) {
    const verifier::VerificationResult& vr = vs.details;
    verifier::ReportSection binds{"Tuning: what binds",
                                  "Free parameters within 1 % of a bound of tuning.bounds and constraints within 1 % "
                                  "of their limit at the tuned gains (README.md, \"What binds\").",
                                  {}};
    for (const auto& b : ts.binding) binds.items.push_back(b.text);
    if (ts.binding.empty()) binds.items.push_back("nothing: every free parameter and constraint has room");
    if (!ts.worst_ic.empty())
      binds.items.push_back("worst initial condition of the tuning scan: " + nlohmann::json(ts.worst_ic).dump());
    // The gap to any controller is the verifier's own section (VerificationResult::minimum_time).
    if (!out.empty()) verifier::write_report(check.tuned, vr, out / "report", {binds});
    summary["verification"] = {{"verdict", std::string(to_string(vs.verdict))}, {"reasons", vs.reasons}};
    if (vs.verdict != Verdict::verified) {
      ok = false;
      for (const auto& x : vs.reasons) reasons.push_back(x);
    }
    if (problem.tuning.u_max > 0 && vs.peak_u > problem.tuning.u_max) {
      ok = false;
      reasons.push_back(fmt::format("peak |u| = {:.6g} > u_max = {:.6g} at the problem's step", vs.peak_u,
                                    problem.tuning.u_max));
    }
    summary["verification"]["peak_u"] = vs.peak_u;
    if (vs.worst_settling_time) summary["verification"]["worst_settling_time"] = *vs.worst_settling_time;
  } else if (!out.empty()) {
    write_file_atomically(out / "report" / "conditions.json", verifier::to_json(cc).dump(2) + "\n");
  }
  check.verified = ok;
  summary["verified"] = ok;
  return check;
}

}  // namespace uchosma
