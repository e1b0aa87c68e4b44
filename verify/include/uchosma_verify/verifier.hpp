#pragma once
// The full verifier (README.md "Verifying by simulation", docs/theory.md §9): conditions, Lemma 1
// test, closed-loop worst case over the scenario (grid, then a batched adversarial pattern search),
// uniformity study T(R), verdict. report_writer.hpp turns a VerificationResult into report.json /
// report.md / report.html.
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "uchosma/problem/problem.hpp"
#include "uchosma/sim/result.hpp"
#include "uchosma/verdict.hpp"
#include "uchosma/verify_options.hpp"
#include "uchosma_verify/comparison.hpp"
#include "uchosma_verify/conditions_check.hpp"
#include "uchosma_verify/internal_dynamics.hpp"
#include "uchosma_verify/lemma1_test.hpp"
#include "uchosma_verify/minimum_time_gap.hpp"
#include "uchosma_verify/uniformity.hpp"

namespace uchosma::verifier {

/// The public options (uchosma/verify_options.hpp) plus how a run is driven from inside:
/// uchosma::verify fills `progress` and `stop` from the options' callbacks (verify_problem itself
/// ignores `callbacks` and `conditions_only`, which uchosma::verify handles); tests set them
/// directly.
struct VerifyOptions : uchosma::VerifyOptions {
  /// Progress callback (stage name, fraction done in [0, 1]); may be empty. Called from worker
  /// threads too, possibly out of order.
  std::function<void(const std::string&, double)> progress;
  /// Set to true from outside (a callback's stop, a signal handler) to stop early with what is
  /// done so far.
  const std::atomic<bool>* stop = nullptr;
};

/// One evaluated initial condition of the closed loop (no trajectory).
struct CaseResult {
  std::vector<double> ic;
  SimResult result;
};

struct WorstCase {
  std::vector<int> grid_shape;          ///< points per chain coordinate (empty: no grid)
  std::vector<CaseResult> grid;         ///< grid cases, row-major (last coordinate fastest)
  std::vector<CaseResult> explicit_ics; ///< the problem's `ics`
  std::vector<CaseResult> adversarial;  ///< best case of each adversarial start
  int adversarial_evaluations = 0;      ///< simulations spent by the adversarial refinement
  /// The grid and explicit-IC runs came from VerifyOptions::scenario_runs (not simulated here).
  bool runs_given = false;
  std::string disturbance;              ///< the disturbance of the scenario (expression)
  // The account of the cases (summarize_runs, uchosma/sim/summary.hpp). The worst case, peak |u|,
  // the total variation rate and ∫u² are over everything above; statuses and the settled fraction
  // over grid + explicit ICs.
  CaseResult worst;
  double settled_fraction = 0.0;        ///< over grid + explicit ICs
  std::map<std::string, int> statuses;  ///< count per status name
  double peak_u = 0.0;
  std::vector<double> peak_u_ic;
  double max_total_variation_rate = 0.0;  ///< max over cases of total variation / time run
  double max_integral_u2 = 0.0;
  Trajectory worst_trajectory;          ///< recorded re-run of the worst case (decimated)
};

struct VerificationResult {
  ConditionsCheck conditions;
  std::vector<Lemma1Result> lemma1;   ///< per loop with a super-twisting part (same order)
  std::vector<std::string> lemma1_loops;
  /// Per Lemma 1 test: why Lemma 1 does not cover that loop's super-twisting law (empty when it
  /// does). The test still runs, for reference; its verdict then decides nothing.
  std::vector<std::string> lemma1_not_covered;
  WorstCase worst_case;
  ScenarioRate delta_scenario;
  /// Whether the physical state stayed bounded over the worst case's runs, for plants with
  /// internal dynamics (Plant::internal_dynamics_dim > 0); empty otherwise.
  std::optional<InternalDynamics> internal_dynamics;
  /// The gap to any controller beside the worst case (docs/theory.md §12): with tuning.u_max, or
  /// the peak |u| of the worst case's runs when the problem has none (u_max_source says which).
  /// computed = false with `why` when there is no bound; absent when the worst case did not run
  /// or the run was interrupted before it.
  std::optional<MinimumTimeGap> minimum_time;
  std::optional<UniformityStudy> uniformity;
  std::optional<Comparison> comparison;  ///< when a comparison was asked for (not in the verdict)
  Verdict verdict = Verdict::inconclusive;
  std::vector<std::string> reasons;   ///< why, one line each
  bool interrupted = false;           ///< stopped early through VerifyOptions::stop
  double elapsed_seconds = 0.0;
  std::map<std::string, double> stage_seconds;  ///< wall time per stage (reported under "timing")
};

/// The options of the worst case's runs (grid, explicit ICs, adversarial): the problem's, with
/// sup |dF/dt| tracked, and sup |x| for plants with internal dynamics or a Delta_box.
SimOptions scenario_sim_options(const Problem& problem);

/// Runs the whole verification of a loaded problem. Throws for misuse only; numerical outcomes
/// are in the result.
VerificationResult verify_problem(const Problem& problem, const VerifyOptions& options);

/// The gap to any controller for a verified worst case (VerificationResult::minimum_time): u_max
/// is the problem's tuning.u_max when > 0, else `wc.peak_u`; the starts are the scenario's grid
/// and explicit ics, and wc.worst.ic, on `threads` threads. Never throws: a failure is `why`.
MinimumTimeGap scenario_minimum_time(const Problem& problem, const WorstCase& wc, int threads = 1);

/// The report.json object (extends to_json(ConditionsCheck) with lemma1_test, worst_case,
/// minimum_time, uniformity, verdict, reasons; README.md documents every field). Timings are under "timing"
/// so that everything else is byte-identical for the same problem, seed and any thread count.
nlohmann::json to_json(const VerificationResult& result);

/// A few lines for the terminal: conditions, Lemma 1, worst case, uniformity, verdict.
std::string format_summary(const VerificationResult& result);

}  // namespace uchosma::verifier
