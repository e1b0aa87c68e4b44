#pragma once
// The tuning pipeline of uchosma-tune (tuner/README.md): search space → objective over a reduced
// scenario → back ends (global NLopt, then local refinement) → exchange method for the min–max over
// the full initial-condition grid → best gains, history, checkpoint.
//
// Reduced scenario (for speed, said in the summary): the active set starts as the corners and the
// centre of the problem's ic_box plus its explicit `ics` (all ICs when there is no box), and the
// objective's simulations use step h_tune = max(h, min(5 h, T/40000)) (the problem's step when
// that is coarser).
//
// Why two steps. The peak |u| depends on the step: it comes from the first implicit
// super-twisting steps from a large σ(0), where a coarse step pulls σ towards 0 within the step
// (robot_arm, Theorem-1 start gains: 75 656 at 5e-4, 80 960 at 1e-4), while settling times agree
// within 1 %. uchosma-verify checks u_max at the problem's step h, so the tuner must too.
// Multi-fidelity u_max: at the start of each round the round's start gains are simulated on the
// active set at h and at h_tune, and the objective's u_max constraint uses ρ = peak(h)/peak(h_tune)
// times its peak at h_tune (SettlingObjective::set_peak_correction), so the optimiser aims at the
// constraint at h while simulating at h_tune.
// Exchange method: after each round the incumbent is scanned on the FULL grid at h_tune
// (scenario.initial_conditions(), corners included); if its worst exceeds the worst over the
// active ICs in the same scan by more than `exchange_tolerance` (relative), or ρ·peak exceeds
// u_max, the `add_per_round` worst new ICs (by cost, then by peak) join the active set and a
// local round starts from the incumbent.
// Acceptance: when the exchange scan finds nothing new (or in the last round), the incumbent is
// scanned on the full grid at h — the verifier's grid and step — and is a usable result only if
// u_max and the total-variation bound hold there (with the analytic constraints). If u_max fails
// at h, the ICs above it join the active set and the next round re-measures ρ on this incumbent.
// The best gains are chosen by their full-grid worst case at h (feasible first); start_full is at
// h_tune (for the summary only).
// u_max restoration: when no gains were accepted and the best fail only u_max at h, the nominal
// part is scaled down (u0 is linear in the k_i at fixed η_i: SearchSpace::scale_nominal_part) by
// the first of 0.9999, 0.9995, …, 0.95 whose full-grid scan at h meets u_max, so a search that
// ends a hair above the bound still returns usable gains.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "uchosma/problem/problem.hpp"
#include "uchosma/tune_options.hpp"
#include "uchosma/verify_options.hpp"
#include "uchosma_tuner/backends.hpp"
#include "uchosma_tuner/binding.hpp"
#include "uchosma_tuner/objective.hpp"
#include "uchosma_tuner/search_space.hpp"

namespace uchosma::tuner {

using Progress = TuneProgress;
using uchosma::Termination;

/// The public options (uchosma/tune_options.hpp) plus how a run is driven from inside:
/// uchosma::tune fills `stop` and `progress` from the options' callbacks (tune() below ignores
/// `callbacks`, which uchosma::tune handles); tests set them directly.
struct TuneOptions : uchosma::TuneOptions {
  const std::atomic<bool>* stop = nullptr;        ///< set: stop at the next evaluation, keep the best
  std::function<void(const Progress&)> progress;  ///< after every evaluation
  /// Test hook: called after every evaluation with the count (e.g. to set the stop flag).
  std::function<void(long long)> after_evaluation;
};

/// The starts of a multi-start local stage: up to `count` points of log[first..], best first in
/// the evaluator's order (feasible first, then by value; infeasible ones by violation), each at
/// RMS distance >= min_distance (unit cube) from every point already chosen.
std::vector<std::vector<double>> distinct_starts(const std::vector<LogEntry>& log, std::size_t first, int count,
                                                 double min_distance, double feasibility_tolerance);

/// How a round's back ends run (TuneOptions::global_stages, local_starts).
struct RoundPlan {
  int global_stages = 1;              ///< independent runs of a first, global stage
  std::string local_starts = "best";  ///< "best" or "each_stage"
};

/// Hooks of round_search: before each back end run (its name) and after it (its outcome and one
/// line: which run, the back end's message, its evaluations).
struct RoundHooks {
  std::function<void(const std::string&)> on_begin;
  std::function<void(const StageOutcome&, const std::string&)> on_end;
};

/// One round's back ends `run` (one, or GLOBAL then LOCAL) on `ev` from its incumbent, within
/// `left` evaluations (tuner/README.md, "The default pipeline"): the global stage
/// plan.global_stages times from the incumbent, run g seeded global_stage_seed(seed, g) with an
/// equal part of half of `left`; then the local stage from the starts plan.local_starts names,
/// sharing the rest. Returns the last run's outcome; lets EvaluationStop through.
StageOutcome round_search(Evaluator& ev, const std::vector<std::string>& run, long long left, std::uint64_t seed,
                          const RoundPlan& plan, const RoundHooks& hooks = {});

/// The seed of global stage g (0-based) of round_search: `seed` for g = 0, else a splitmix64
/// mix of seed and g (no stage shares a seed with stage 0 of a run seeded seed + g).
std::uint64_t global_stage_seed(std::uint64_t seed, int g);

struct ScanResult {
  double value = 0.0;           ///< aggregate as the objective: max c_j + T · unsettled fraction
  double worst_settling = 0.0;  ///< max t_s over settled ICs (+inf when one did not settle)
  int worst_index = -1;         ///< the worst IC by the one outcome order (worse_outcome)
  double settled_fraction = 0.0;
  double peak_u = 0.0;
  double max_total_variation_rate = 0.0;  ///< max over ICs of TV(u) per second (total_variation_rate)
  std::vector<double> costs;    ///< c_j per IC
  std::vector<double> peaks;    ///< peak |u| per IC
  long long simulations = 0;
};

/// Why the search stopped, beside the exchange method's Termination (tuner/README.md, "Why the
/// search stopped"): `reason` is
///   "budget"       every evaluation of --budget spent
///   "converged"    a round from the incumbent improved the active set's objective by < 1 % and
///                  the full grid added nothing new
///   "round_limit"  max_rounds reached before either
///   "interrupted"  SIGINT/SIGTERM (or the stop flag)
///   "other"        none of these (e.g. no incumbent)
/// and `detail` one sentence with the figures and the last back end's own outcome.
struct SearchStop {
  std::string reason, detail;
  bool last_stage_converged = false;  ///< the last back end met its own tolerance
  long long stalled_evaluations = 0;  ///< TuneResult::stalled_evaluations
};

struct TuneResult {
  Termination termination = Termination::infeasible;
  std::vector<double> theta;                 ///< best gains (physical values, search-space order)
  std::vector<ControllerSpec> specs;         ///< the problem's controllers with them
  bool feasible = false;                     ///< analytic + full-grid actuator/TV constraints
  ScanResult start_full;                     ///< the start gains on the full grid at tune_step
  ScanResult best_full;                      ///< the best gains on the full grid at check_step
  double best_active = 0.0;                  ///< the best gains' objective on their active set
  int rounds = 0;
  std::size_t active_size = 0, full_size = 0;
  long long evaluations = 0, simulations = 0, replayed = 0;
  /// The search's runs that ended once settled (TuneOptions::stop_runs_once_settled), of `simulations`.
  long long runs_ended_once_settled = 0;
  long long budget = 0;                      ///< TuneOptions::budget: what the search may spend
  /// How long the search had stalled when it stopped: the evaluations at the end over which the
  /// last round's best did not improve.
  long long stalled_evaluations = 0;
  SearchStop search_stop;
  double elapsed_seconds = 0.0;
  double tune_step = 0.0;                    ///< the objective's simulation step
  double check_step = 0.0;                   ///< the full-grid scans' step: the problem's
  std::vector<double> peak_corrections;      ///< ρ of each round (1 when the steps agree)
  std::vector<std::string> stages;           ///< what each back end run reported
  std::vector<std::string> constraint_names;
  std::vector<Binding> binding;              ///< what binds at the best gains (binding.hpp)
  std::vector<double> worst_ic;              ///< the best gains' worst initial condition (full grid)
  /// best_full's runs of the scenario's ICs (the verifier's options, GivenScenarioRuns), which the
  /// final verification reuses instead of running the grid again; null when the best gains were
  /// not scanned (an interrupted search).
  std::shared_ptr<const GivenScenarioRuns> scenario_runs;
  std::vector<LogEntry> log;
  nlohmann::json checkpoint;                 ///< the last checkpoint (also written on interrupt)
  std::string BriefReport() const;
};

/// The full and the reduced initial-condition sets of the tuning scenario.
std::vector<std::vector<double>> full_initial_conditions(const Problem& problem);
std::vector<std::vector<double>> reduced_initial_conditions(const Problem& problem);
double automatic_tune_step(const Problem& problem);

/// Scans `ics` with the gains θ (objective.hpp's aggregation); `runs`, when not null, receives
/// every IC's result.
ScanResult scan(const SettlingObjective& objective, const std::vector<double>& theta,
                const std::vector<std::vector<double>>& ics, std::vector<SimResult>* runs = nullptr);

/// Runs the pipeline. Throws ProblemError (bad [tuning]), InfeasibleError (Theorem 1's box
/// conditions impossible), std::invalid_argument (invalid options or a checkpoint of another
/// set-up).
TuneResult tune(const Problem& problem, const TuneOptions& options);

/// history.csv: evaluation,round,objective,best_so_far,constraint_violation,feasible,simulations.
std::string history_csv(const TuneResult& result);
/// gains.json: the `controller` object (one loop) or {"controllers": [...]} (several loops).
nlohmann::json gains_json(const Problem& problem, const std::vector<ControllerSpec>& specs);

}  // namespace uchosma::tuner
