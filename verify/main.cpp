// uchosma-verify: checks Theorem 1 / Lemma 1 conditions of a problem's gains and tests
// the bounds by simulation. See README.md for options, output formats and exit codes.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <exception>
#include <iostream>
#include <string>

#include "exit_codes.hpp"
#include "uchosma/cli/input_error.hpp"
#include "uchosma/cli/parse_command_line.hpp"
#include "uchosma/cli/program.hpp"
#include "uchosma/controllers/registry.hpp"
#include "uchosma/plants/registry.hpp"
#include "uchosma/problem/comparison.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/report/atomic_file.hpp"
#include "uchosma_verify/conditions_check.hpp"
#include "uchosma_verify/report_writer.hpp"
#include "uchosma_verify/verifier.hpp"
#include "uchosma/verify.hpp"

namespace {

using namespace uchosma;
using namespace uchosma::verifier;

struct Options {
  std::string problem;
  std::string gains;
  bool conditions_only = false;
  std::string json;
  std::string out;
  int threads = 0;
  unsigned long long seed = 1;
  bool quiet = false;
  std::string compare;  ///< --compare: comma-separated labels or kinds
  int uniformity_max = 6;  ///< --uniformity-max K: the study's radii R = 10^-2 … 10^K
  int lemma1_evaluations = uchosma::verifier::Lemma1Options{}.search_evaluations;  ///< --lemma1-evaluations
  int adversarial_evaluations = uchosma::VerifyOptions{}.adversarial_evaluations;  ///< --adversarial-evaluations
};

/// --compare LIST: the rows, resolved before anything runs (a bad name is bad input, exit 2).
std::optional<std::vector<ComparisonEntry>> comparison_option(const Problem& problem, const Options& opt) {
  if (opt.compare.empty()) return std::nullopt;
  if (opt.conditions_only) throw std::invalid_argument("--compare: needs the full verification, not --conditions-only");
  std::vector<std::string> names;
  std::stringstream ss(opt.compare);
  for (std::string item; std::getline(ss, item, ',');) names.push_back(item);
  try {
    return resolve_comparison(problem, names);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--compare: ") + e.what());
  }
}

std::atomic<bool> g_stop{false};

// under MPI the ranks agree on g_stop at every batch (uchosma/sim/cluster.hpp)
std::atomic<bool>* g_signal = &g_stop;
extern "C" void on_signal(int) { g_signal->store(true); }

/// The exit code of a verdict (README.md "Exit codes"): the program's, not the library's.
int exit_code(Verdict v) {
  switch (v) {
    case Verdict::verified: return kExitVerified;
    case Verdict::violated: return kExitViolated;
    case Verdict::inconclusive: break;
  }
  return kExitInconclusive;
}

/// SIGINT/SIGTERM stop the run through the callback; the progress line only on a terminal.
class ProgressLine : public VerifyCallback {
 public:
  explicit ProgressLine(bool show) : show_(show) {}
  CallbackReturn operator()(const VerifyProgress& p) override {
    if (show_) {
      std::fprintf(stderr, "\r\033[Kuchosma-verify: %s %3.0f%%", p.stage.c_str(), 100.0 * p.fraction);
      if (p.stage == "done") std::fprintf(stderr, "\n");
      std::fflush(stderr);
    }
    return g_stop.load() ? CallbackReturn::stop : CallbackReturn::continue_run;
  }

 private:
  bool show_;
};

int run(const Options& opt) {
  Problem problem = load_problem(opt.problem);
  if (!opt.gains.empty()) apply_gains_file(problem, opt.gains);

  uchosma::VerifyOptions vo;
  vo.conditions_only = opt.conditions_only;
  vo.comparison = comparison_option(problem, opt);  // --compare is bad input with --conditions-only
  vo.threads = opt.threads;
  vo.seed = opt.seed;
  vo.uniformity_max_exponent = opt.uniformity_max;
  vo.lemma1_options.search_evaluations = opt.lemma1_evaluations;
  vo.adversarial_evaluations = opt.adversarial_evaluations;
  ProgressLine line(!opt.quiet && ::isatty(STDERR_FILENO));
  vo.callbacks.push_back(&line);
  if (!opt.conditions_only) {
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
  }
  VerifySummary summary;
  uchosma::verify(vo, problem, &summary);
  const int code = exit_code(summary.verdict);
  if (opt.conditions_only) {
    const ConditionsCheck& check = summary.details.conditions;
    nlohmann::json j = to_json(check);
    if (problem.disturbance.Delta_estimate) j["Delta"]["scenario"] = to_json(summary.details.delta_scenario);
    if (!opt.json.empty()) write_file_atomically(opt.json, j.dump(2) + "\n");
    if (!opt.quiet) std::cout << summary.FullReport() << std::flush;
    for (const auto& w : summary.warnings) std::cerr << "uchosma-verify: warning: " << w << "\n";
    if (summary.conditions == ConditionsVerdict::not_covered)
      std::cerr << "uchosma-verify: not covered: " << summary.reasons.at(0) << "\n";
    else if (summary.conditions == ConditionsVerdict::fails)
      std::cerr << "uchosma-verify: " << summary.reasons.at(0) << "\n";
    return code;
  }
  if (!opt.out.empty()) {
    const ReportFiles files = write_report(problem, summary.details, opt.out);
    if (!opt.quiet) std::cout << "report: " << files.html.string() << "\n";
  }
  if (!opt.json.empty()) write_file_atomically(opt.json, to_json(summary.details).dump(2) + "\n");
  if (!opt.quiet) std::cout << summary.FullReport() << std::flush;
  for (const auto& w : summary.warnings) std::cerr << "uchosma-verify: warning: " << w << "\n";
  if (summary.verdict != Verdict::verified) {
    for (const auto& reason : summary.reasons) std::cerr << "uchosma-verify: " << reason << "\n";
  }
  return code;
}

}  // namespace

int program_main(int argc, char** argv) {
  Options opt;
  CLI::App app{
      "uchosma-verify: check every Theorem 1 / Lemma 1 condition of a problem's controller\n"
      "gains (value, bound, margin, verdict), then test the claims by simulation: Lemma 1's\n"
      "T_max on the sigma-subsystem (grid + pattern search), the closed-loop worst case over the\n"
      "scenario (grid + adversarial refinement), and how settling time grows with |x0|.\n\n"
      "Exit codes: 0 verified (every condition holds, no bound violated in the tests),\n"
      "1 violated (stderr says which), 2 bad input (message on stderr, nothing written),\n"
      "3 inconclusive (a case does not settle within the horizon, the run was interrupted, or\n"
      "no analytic result covers a loop's law: a printed variant, phi2 = \"as_printed\", a kind\n"
      "without conditions; its conditions are then shown for reference only)."};
  app.add_option("PROBLEM", opt.problem, "problem file (TOML, see problems/README.md)")
      ->required();
  app.add_option("--gains", opt.gains,
                 "gains file (JSON: the `controller` object of --json output, as written by "
                 "uchosma-tune) replacing the problem's [controller]");
  app.add_flag("--conditions-only", opt.conditions_only,
               "check the analytic conditions only (no simulation)");
  app.add_option("--json", opt.json, "write the result as JSON to this file");
  app.add_option("--out", opt.out, "report folder (full verification)");
  app.add_option("--threads", opt.threads, "worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--seed", opt.seed, "seed of the adversarial searches");
  app.add_flag("--quiet", opt.quiet, "print no table and no progress");
  app.add_option("--compare", opt.compare,
                 "comparison rows beside the problem's controller, comma separated: labels of "
                 "[compare.LABEL] tables or controller kinds (a kind without a table runs with the "
                 "registry's example gains); default: the problem's [compare] section");
  app.add_option("--uniformity-max", opt.uniformity_max,
                 "largest exponent K of the uniformity study's radii R = 10^-2 ... 10^K (default 6; "
                 "the study stops earlier where a run leaves the divergence limit or the plant's domain)")
      ->check(CLI::Range(0, 12));
  app.add_option("--lemma1-evaluations", opt.lemma1_evaluations,
                 "simulations of the Lemma 1 pattern search per perturbation, after its grid (default " +
                     std::to_string(opt.lemma1_evaluations) + "; 0 = the grid only)")
      ->check(CLI::Range(0, 100000000));
  app.add_option("--adversarial-evaluations", opt.adversarial_evaluations,
                 "simulations of the closed-loop worst case's adversarial search per start, after the "
                 "grid (default " + std::to_string(opt.adversarial_evaluations) + "; 0 = the grid only)")
      ->check(CLI::Range(0, 100000000));
  if (const auto code = uchosma::cli::parse_command_line(app, argc, argv, kExitBadInput)) return *code;
  try {
    return run(opt);
  } catch (const std::exception& e) {
    std::cerr << uchosma::cli::input_error_message(e, "uchosma-verify", opt.problem)
                     .value_or(std::string("uchosma-verify: ") + e.what())
              << "\n";
  }
  return kExitBadInput;
}

int main(int argc, char** argv) {
  return uchosma::cli::run_program(argc, argv, program_main, &g_signal, &g_stop);
}
