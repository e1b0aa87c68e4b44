#pragma once
// uchosma::tune: the gain search as a library, options in, summary out (README.md "Library",
// tuner/README.md for how it works).
//
//   uchosma::TuneOptions options;
//   options.budget = 100;
//   uchosma::TuneSummary summary;
//   uchosma::tune(options, problem, &summary);
//   if (summary.usable()) problem.controllers = summary.gains;
//
// uchosma-tune is a thin user: it writes gains.json, history.csv, checkpoint.json and
// summary.json from the summary, then verifies the gains with uchosma::verify.
#include <optional>
#include <string>
#include <vector>

#include "uchosma/problem/problem.hpp"
#include "uchosma/tune_options.hpp"
#include "uchosma_verify/minimum_time_gap.hpp"
#include "uchosma_tuner/tuner.hpp"

namespace uchosma {

/// `Delta = "estimate"` (problems/README.md): Δ = the sup of |dF/dt| over the scenario's grid and
/// ics times the margin, observed at the start gains, then re-observed at each round's tuned gains
/// (the rate depends on the closed loop) until the Δ a round was tuned for covers the estimate at
/// its result, at most kDeltaRounds rounds.
struct DeltaEstimate {
  static constexpr int kDeltaRounds = 4;
  double margin = 1.5;
  double start_observed = 0.0;   ///< sup |dF/dt| at the start gains
  struct Round {
    double Delta = 0.0;          ///< the Δ this round tuned for
    std::optional<double> observed;  ///< sup |dF/dt| at its tuned gains (empty: no usable gains)
  };
  std::vector<Round> rounds;
  bool consistent = false;       ///< the last round's Δ ≥ margin × the rate at its gains
  std::string message;           ///< why it stopped when not consistent
};

/// What a tune found. The scalar fields are those of summary.json under the same names;
/// `details` holds everything (the log, the checkpoint, per-IC scans).
struct TuneSummary {
  Termination termination = Termination::infeasible;
  /// The best gains satisfy Theorem 1's coupled conditions and, on the full grid at the problem's
  /// step, u_max and the total-variation bound.
  bool feasible = false;
  std::vector<ControllerSpec> gains;  ///< the problem's controllers with the best gains (empty: none evaluated)
  std::vector<double> theta;          ///< the same, as the search space's parameters
  /// Full-grid worst-case settling times (absent: a case did not settle) and peaks |u|: the start
  /// gains at the tuning step, the tuned ones at the problem's step (summary.json start_full,
  /// tuned_full).
  std::optional<double> start_worst_settling_time, tuned_worst_settling_time;
  double start_peak_u = 0.0, tuned_peak_u = 0.0;
  std::vector<double> worst_ic;        ///< the tuned gains' worst initial condition
  std::vector<tuner::Binding> binding; ///< what binds at the result (tuner/README.md "What binds")
  /// The time no controller with |u| ≤ u_max can beat (docs/theory.md §12); computed = false with
  /// `why` when it cannot be, absent when no gains were evaluated.
  std::optional<verifier::MinimumTimeGap> minimum_time;
  std::vector<std::string> stages;     ///< what each back end and scan reported, in order
  long long evaluations = 0, simulations = 0;
  long long budget = 0;               ///< the options' budget: what the search could spend
  long long stalled_evaluations = 0;  ///< evaluations at the end without improvement (last round)
  int rounds = 0;
  double elapsed_seconds = 0.0;
  tuner::TuneResult details;
  std::optional<DeltaEstimate> Delta_estimate;  ///< when the problem says Delta = "estimate"

  /// The gains can be used: feasible, whether the run converged, ran out of budget or was stopped.
  bool usable() const { return feasible; }
  /// One paragraph: termination, start and tuned worst case, rounds, evaluations, time (the
  /// line uchosma-tune prints after "uchosma-tune: ").
  std::string BriefReport() const;
  /// BriefReport, then each stage, what binds, the worst initial condition and the gap to any
  /// controller, one per line.
  std::string FullReport() const;
  /// Delta = "estimate": the observed rates and each round's Δ in one line ("" otherwise).
  std::string DeltaEstimateReport() const;
  /// The gap to any controller in one line ("" when no gains were evaluated).
  std::string MinimumTimeReport() const;
};

/// Tunes `problem`'s free parameters ([tuning], problems/README.md) from its controllers. Throws
/// ProblemError (bad [tuning]), tuner::InfeasibleError (Theorem 1 impossible in the box),
/// std::invalid_argument (invalid options, a checkpoint of another set-up). `summary` must not
/// be null.
void tune(const TuneOptions& options, const Problem& problem, TuneSummary* summary);

}  // namespace uchosma
