#pragma once
// uchosma::verify: the verifier as a library, options in, summary out (README.md "Library").
//
//   uchosma::VerifySummary summary;
//   uchosma::verify(uchosma::VerifyOptions{}, problem, &summary);
//   std::cout << summary.FullReport();
//
// uchosma-verify is a thin user of this function: it writes to_json(summary.details) as
// report.json / --json and prints FullReport(), and maps the verdict to its exit code.
#include <optional>
#include <string>
#include <vector>

#include "uchosma/problem/problem.hpp"
#include "uchosma/verdict.hpp"
#include "uchosma/verify_options.hpp"
#include "uchosma_verify/conditions_check.hpp"
#include "uchosma_verify/verifier.hpp"

namespace uchosma {

using verifier::ConditionsVerdict;  // holds, fails, not_covered (conditions_check.hpp)

/// What a verification found. The scalar fields are the ones report.json names the same way;
/// `details` holds everything (report.json is verifier::to_json(details)).
struct VerifySummary {
  Verdict verdict = Verdict::inconclusive;
  ConditionsVerdict conditions = ConditionsVerdict::not_covered;  ///< Theorem 1 / Lemma 1 conditions
  std::vector<std::string> reasons;     ///< why the verdict is not `verified`, one line each
  std::vector<std::string> warnings;    ///< the condition checker's warnings (e.g. Δ below the observed rate)
  bool interrupted = false;             ///< a callback returned stop
  /// Worst case over the scenario (empty/absent after conditions_only).
  std::optional<double> worst_settling_time;  ///< absent when the worst case did not settle
  std::vector<double> worst_ic;
  double settled_fraction = 0.0;
  double peak_u = 0.0;
  double max_total_variation_rate = 0.0;
  double elapsed_seconds = 0.0;
  bool conditions_only = false;         ///< the run's VerifyOptions::conditions_only
  /// Everything the run computed. After conditions_only only `details.conditions` is set.
  verifier::VerificationResult details;

  /// One line: verdict, worst case, peak |u|, time.
  std::string BriefReport() const;
  /// What uchosma-verify prints: the conditions table (conditions_only) or the summary of every
  /// stage, ending with the verdict line.
  std::string FullReport() const;
};

/// Verifies `problem` (built in code or by load_problem). Throws ControllerSpecError /
/// std::invalid_argument for a problem or options it cannot run; numerical outcomes (a case that
/// diverges, a violated bound) are in the summary. `summary` must not be null.
void verify(const VerifyOptions& options, const Problem& problem, VerifySummary* summary);

}  // namespace uchosma
