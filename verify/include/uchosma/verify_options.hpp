#pragma once
// The options of uchosma::verify (uchosma/verify.hpp) and the progress callback it calls.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uchosma/callback.hpp"
#include "uchosma/problem/problem.hpp"
#include "uchosma/sim/result.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma_verify/lemma1_test.hpp"

namespace uchosma {

/// What a verification knows when it calls its callbacks.
struct VerifyProgress {
  std::string stage;             ///< "conditions", "lemma 1: LOOP", "worst case: grid", …, "done"
  double fraction = 0.0;         ///< of the stage, in [0, 1]; never decreases within a stage
  double elapsed_seconds = 0.0;  ///< since the verification started
};

/// Called at every stage's start and as its simulations complete (from one thread at a time,
/// possibly a worker: never concurrently). Returning CallbackReturn::stop ends the run at its
/// next stop point; the summary then says `interrupted` and the verdict is at best inconclusive.
class VerifyCallback {
 public:
  virtual ~VerifyCallback() = default;
  virtual CallbackReturn operator()(const VerifyProgress& progress) = 0;
};

/// Runs of a problem's scenario that a caller already has: its initial conditions (grid, then the
/// explicit ICs, in ScenarioSettings::initial_conditions order), each one's result, and what they
/// were run with: the controllers and the simulation options (the verifier's:
/// verifier::scenario_sim_options). uchosma-tune hands the acceptance scan of the gains it
/// verifies to its final verification this way, which then does not run the grid again.
struct GivenScenarioRuns {
  std::vector<ControllerSpec> controllers;
  SimOptions options;
  std::vector<std::vector<double>> ics;
  std::vector<SimResult> results;  ///< one per IC
};

/// README.md "Verifying by simulation" says what each stage tests; the defaults are
/// uchosma-verify's.
struct VerifyOptions {
  /// Only Theorem 1's / Lemma 1's analytic conditions (uchosma-verify --conditions-only): no
  /// simulation; the verdict is then the conditions' (holds → verified, fails → violated,
  /// not covered → inconclusive).
  bool conditions_only = false;
  int threads = 0;                  ///< 0 = all cores; results are the same for any count
  std::uint64_t seed = 1;           ///< seeds every randomised search
  bool lemma1 = true;               ///< run the Lemma 1 test on each super-twisting loop
  bool adversarial = true;          ///< adversarial refinement of the closed-loop worst case (a pattern search, batched)
  int adversarial_starts = 3;       ///< multi-start: the worst grid cells refined
  int adversarial_evaluations = 60; ///< simulations per start
  bool uniformity = true;           ///< run the T(R) study
  int uniformity_max_exponent = 6;  ///< R = 10^k for k = −2 … this (stops earlier if needed)
  verifier::Lemma1Options lemma1_options;  ///< Δ is taken from the problem
  /// Comparison rows beside the problem's controller (README.md "Comparing controllers"): set (e.g.
  /// from --compare) to run these; unset to run the problem's [compare] entries when it has a
  /// [compare] section.
  std::optional<std::vector<ComparisonEntry>> comparison;
  /// The worst case's grid and explicit-IC runs, when the caller has them (GivenScenarioRuns): used
  /// instead of simulating them when their controllers, options and initial conditions are the
  /// problem's (report.json worst_case.grid_runs = "given"), else ignored ("simulated"). That they
  /// are of the same plant, disturbance and reference is the caller's promise.
  std::shared_ptr<const GivenScenarioRuns> scenario_runs;
  /// Called in order; not owned. A stop from any of them stops the run.
  std::vector<VerifyCallback*> callbacks;
};

}  // namespace uchosma
