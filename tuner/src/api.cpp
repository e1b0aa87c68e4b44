// uchosma::tune (uchosma/tune.hpp): the public entry point over the tuning pipeline (tuner.hpp).
#include "uchosma/tune.hpp"

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <stdexcept>

#include "uchosma/tune_folder.hpp"
#include "uchosma_verify/conditions_check.hpp"

namespace uchosma {
namespace {

std::optional<double> settled(double t) { return std::isfinite(t) ? std::optional<double>(t) : std::nullopt; }

void tune_once(const TuneOptions& options, const Problem& problem, TuneSummary* summary) {
  *summary = TuneSummary{};
  tuner::TuneOptions run;
  static_cast<TuneOptions&>(run) = options;
  // A callback's stop sets the flag the evaluator checks before every evaluation: the one SIGINT
  // sets in uchosma-tune, so a stopped tune ends like an interrupted one (best gains, checkpoint).
  std::atomic<bool> stop{false};
  run.stop = &stop;
  if (!options.callbacks.empty())
    run.progress = [&](const TuneProgress& p) {
      for (TuneCallback* c : options.callbacks)
        if (c != nullptr && (*c)(p) == CallbackReturn::stop) stop.store(true);
    };
  TuneSummary& s = *summary;
  s.details = tuner::tune(problem, run);
  const tuner::TuneResult& r = s.details;
  s.termination = r.termination;
  s.feasible = r.feasible;
  s.gains = r.specs;
  s.theta = r.theta;
  s.start_worst_settling_time = settled(r.start_full.worst_settling);
  s.tuned_worst_settling_time = settled(r.best_full.worst_settling);
  s.start_peak_u = r.start_full.peak_u;
  s.tuned_peak_u = r.best_full.peak_u;
  s.worst_ic = r.worst_ic;
  s.binding = r.binding;
  // The gap to any controller with the same actuator bound (uchosma_verify/minimum_time_gap.hpp),
  // beside the tuned worst case.
  if (!r.worst_ic.empty()) {
    s.minimum_time = verifier::minimum_time_gap(problem, problem.tuning.u_max, tuner::full_initial_conditions(problem),
                                                r.worst_ic, options.threads);
    s.minimum_time->u_max_source = "tuning.u_max";
  }
  s.stages = r.stages;
  s.evaluations = r.evaluations;
  s.budget = r.budget;
  s.stalled_evaluations = r.stalled_evaluations;
  s.simulations = r.simulations;
  s.rounds = r.rounds;
  s.elapsed_seconds = r.elapsed_seconds;
}

/// sup |dF/dt| over the scenario's grid and ics at `problem`'s controllers.
double observed_rate(const Problem& problem, int threads) {
  const verifier::ScenarioRate r = verifier::observe_scenario_rate(problem, threads);
  if (!r.observed) throw std::invalid_argument("Delta = \"estimate\": the lumped disturbance's rate was not observed: " + r.unavailable);
  return *r.observed;
}

}  // namespace

void tune(const TuneOptions& options, const Problem& problem, TuneSummary* summary) {
  if (summary == nullptr) throw std::invalid_argument("uchosma::tune: summary is null");
  if (!problem.disturbance.Delta_estimate) return tune_once(options, problem, summary);
  // Delta = "estimate": the fixed point Δ = margin × sup |dF/dt| at the gains tuned for Δ.
  DeltaEstimate est;
  est.margin = problem.disturbance.Delta_margin;
  est.start_observed = observed_rate(problem, options.threads);
  Problem p = problem;
  double Delta = est.margin * est.start_observed;
  for (int k = 1;; ++k) {
    p.disturbance.Delta = Delta;
    TuneOptions round_options = options;
    if (k > 1) round_options.resume.reset();  // a checkpoint is of the first round's set-up
    tune_once(round_options, p, summary);
    DeltaEstimate::Round round{Delta, std::nullopt};
    if (!summary->usable()) {
      est.rounds.push_back(round);
      est.message = fmt::format("round {} found no usable gains for Delta = {:.6g}", k, Delta);
      break;
    }
    Problem q = p;
    q.controllers = summary->gains;
    round.observed = observed_rate(q, options.threads);
    est.rounds.push_back(round);
    const double need = est.margin * *round.observed;
    if (Delta >= need * (1.0 - 1e-9)) {
      est.consistent = true;
      break;
    }
    if (summary->termination == tuner::Termination::interrupted || k == DeltaEstimate::kDeltaRounds) {
      est.message = fmt::format(
          "Delta did not settle{}: the gains tuned for Delta = {:.6g} give |dF/dt| = {:.6g} on the scenario, "
          "so the estimate there is {:.6g}; give Delta a number, or a larger Delta_margin",
          summary->termination == tuner::Termination::interrupted ? " (interrupted)"
                                                                   : fmt::format(" in {} rounds", k),
          Delta, *round.observed, need);
      break;
    }
    Delta = need;
  }
  summary->Delta_estimate = std::move(est);
}

std::string TuneSummary::BriefReport() const { return details.BriefReport(); }

std::string TuneSummary::MinimumTimeReport() const {
  if (!minimum_time) return "";
  return verifier::describe(*minimum_time, format_settling_time(details.best_full.worst_settling));
}

std::string TuneSummary::DeltaEstimateReport() const {
  if (!Delta_estimate) return "";
  const DeltaEstimate& e = *Delta_estimate;
  std::string out = fmt::format("Delta estimated (Delta = \"estimate\", margin {:.6g}): |dF/dt| = {:.6g} at the start gains",
                                e.margin, e.start_observed);
  for (std::size_t k = 0; k < e.rounds.size(); ++k)
    out += fmt::format("; round {} tuned for Delta = {:.6g}{}", k + 1, e.rounds[k].Delta,
                       e.rounds[k].observed ? fmt::format(", its gains give {:.6g}", *e.rounds[k].observed) : "");
  return out + (e.consistent ? " (consistent)" : "; " + e.message);
}

std::string TuneSummary::FullReport() const {
  std::string out = BriefReport() + "\n";
  if (Delta_estimate) out += DeltaEstimateReport() + "\n";
  for (const auto& st : stages) out += "  " + st + "\n";
  for (const auto& b : binding) out += "binds: " + b.text + "\n";
  if (!worst_ic.empty()) out += "worst case over the full grid from " + nlohmann::json(worst_ic).dump() + "\n";
  if (const std::string gap = MinimumTimeReport(); !gap.empty()) out += gap + "\n";
  return out;
}

}  // namespace uchosma
