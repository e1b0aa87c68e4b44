#pragma once
// uchosma-tune's output folder as a library (README.md "Tuning gains", "Outputs"): the files a
// tune writes, summary.json's object, and the verification of the tuned gains that ends the
// program's run. uchosma-tune and the Python module (docs/python.md) both write their folders
// with these functions, so the two write the same files.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "uchosma/problem/problem.hpp"
#include "uchosma/tune.hpp"
#include "uchosma/verify.hpp"

namespace uchosma {

/// "T s" (4 significant digits), or "not settled" when t is not finite: how uchosma-tune prints a
/// settling time.
std::string format_settling_time(double t);

/// summary.json of a tune without its verification ("verification", "verified": verify_tuned
/// adds them): problem, optimizer, termination, feasible, theta, binding, worst_ic,
/// minimum_time, stages, evaluations, budget, stalled_evaluations, simulations,
/// elapsed_seconds, tune_step, check_step, peak_corrections, start_full, tuned_full.
nlohmann::json to_json(const Problem& problem, const TuneOptions& options, const TuneSummary& summary);

/// Writes out/history.csv and, when gains were evaluated, out/gains.json (each atomically).
void write_tune_files(const std::filesystem::path& out, const Problem& problem, const TuneSummary& summary);

/// The verification that ends uchosma-tune (its --verify option).
enum class TunedVerification {
  conditions,  ///< Theorem 1 / Lemma 1 conditions only; out/report/conditions.json
  full,        ///< uchosma::verify, lighter than uchosma-verify's default; report in out/report/
};

/// What verify_tuned found.
struct TunedCheck {
  VerifySummary summary;             ///< the verification of the tuned gains
  Problem tuned;                     ///< the problem with the tuned gains
  bool verified = false;             ///< summary.json "verified"
  std::vector<std::string> reasons;  ///< why not verified, one line each
};

/// Verifies `summary`'s gains on `problem`'s own scenario and step as uchosma-tune does (threads
/// and seed from `options`; for `full` two adversarial starts of 30 evaluations and the
/// uniformity study up to R = 10^3), writes out/report/ (nothing when `out` is empty) and adds
/// "verification" (full only) and "verified" to `summary_json` (the object of to_json).
/// `callbacks` as in VerifyOptions. The summary must hold gains (summary.gains not empty).
TunedCheck verify_tuned(const Problem& problem, const TuneOptions& options, const TuneSummary& summary,
                        TunedVerification how, const std::filesystem::path& out,
                        const std::vector<VerifyCallback*>& callbacks, nlohmann::json* summary_json);

}  // namespace uchosma
