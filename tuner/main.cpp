// uchosma-tune: gains that minimise the worst-case settling time under Theorem 1 (tuner/README.md).
// See README.md "Tuning gains" for options, outputs and exit codes.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "uchosma/cli/input_error.hpp"
#include "uchosma/cli/parse_command_line.hpp"
#include "uchosma/cli/program.hpp"
#include "uchosma/controllers/registry.hpp"
#include "uchosma/plants/registry.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/report/atomic_file.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma/theory/minimum_time.hpp"
#include "uchosma_tuner/backends.hpp"
#include "uchosma_tuner/tuner.hpp"
#include "uchosma_verify/conditions_check.hpp"
#include "uchosma_verify/report_writer.hpp"
#include "uchosma_verify/verifier.hpp"
#include "uchosma/tune.hpp"
#include "uchosma/tune_folder.hpp"
#include "uchosma/verify.hpp"

namespace {

using namespace uchosma;
using namespace uchosma::tuner;

constexpr int kExitTunedVerified = 0;
constexpr int kExitVerificationFails = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitNoFeasibleGains = 3;
constexpr int kExitInterrupted = 130;

std::atomic<bool> g_stop{false};
// under MPI the ranks agree on g_stop at every batch (uchosma/sim/cluster.hpp)
std::atomic<bool>* g_signal = &g_stop;
extern "C" void on_signal(int) { g_signal->store(true); }

struct Options {
  std::string problem;
  std::string optimizer = "default";
  long long budget = 1000;
  std::string out = "tune_out";
  unsigned long long seed = 1;
  int threads = 0;
  bool resume = false;
  bool quiet = false;
  std::vector<std::string> loops;
  double tune_step = 0.0;
  bool stop_runs_once_settled = false;
  std::string verify = "full";
  std::string start;  ///< gains file to start from instead of the problem's [controller]
  int global_stages = uchosma::TuneOptions{}.global_stages;
  std::string local_starts = uchosma::TuneOptions{}.local_starts;
};

/// SIGINT/SIGTERM stop the search through the callback (the best gains so far are kept); the
/// progress line only on a terminal.
class TuneProgressLine : public TuneCallback {
 public:
  explicit TuneProgressLine(bool show) : show_(show) {}
  CallbackReturn operator()(const TuneProgress& p) override {
    if (show_) {
      std::fprintf(stderr, "\r[%s] round %d  evaluations %lld/%lld  best %.4g%s  elapsed %.0f s  remaining %lld   ",
                   p.stage.c_str(), p.round, p.evaluations, p.budget, p.best,
                   p.best_feasible ? "" : " (infeasible)", p.elapsed_seconds, p.budget - p.evaluations);
      std::fflush(stderr);
    }
    return g_stop.load() ? CallbackReturn::stop : CallbackReturn::continue_run;
  }

 private:
  bool show_;
};

class VerifyProgressLine : public VerifyCallback {
 public:
  explicit VerifyProgressLine(bool show) : show_(show) {}
  CallbackReturn operator()(const VerifyProgress& p) override {
    if (show_) {
      std::fprintf(stderr, "\rverifying: %-30s %3.0f%%   ", p.stage.c_str(), 100.0 * p.fraction);
      std::fflush(stderr);
    }
    return g_stop.load() ? CallbackReturn::stop : CallbackReturn::continue_run;
  }

 private:
  bool show_;
};

int run(const Options& opt) {
  namespace fs = std::filesystem;
  Problem problem = load_problem(opt.problem);
  if (!opt.start.empty()) apply_gains_file(problem, opt.start);  // --start: the search's start gains
  const fs::path out(opt.out);
  const bool progress = !opt.quiet && isatty(STDERR_FILENO);

  uchosma::TuneOptions to;
  to.optimizer = opt.optimizer;
  to.budget = opt.budget;
  to.seed = opt.seed;
  to.threads = opt.threads;
  to.loops = opt.loops;
  to.tune_step = opt.tune_step;
  to.stop_runs_once_settled = opt.stop_runs_once_settled;
  to.global_stages = opt.global_stages;
  to.local_starts = opt.local_starts;
  TuneProgressLine line(progress);
  to.callbacks.push_back(&line);
  std::string why;
  if (!to.IsValid(&why)) {
    std::cerr << "uchosma-tune: " << why << "\n";
    return kExitBadInput;
  }
  if (opt.resume) {
    const fs::path cp = out / "checkpoint.json";
    std::ifstream in(cp);
    if (!in) {
      std::cerr << "uchosma-tune: --resume: cannot open " << cp.string() << "\n";
      return kExitBadInput;
    }
    try {
      to.resume = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
      std::cerr << "uchosma-tune: " << cp.string() << ": " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  to.on_checkpoint = [&](const nlohmann::json& c) {
    write_file_atomically(out / "checkpoint.json", c.dump() + "\n");
  };
  if (!opt.quiet) {
    std::cerr << fmt::format(
        "uchosma-tune: {}: tuning on a reduced scenario ({} of {} ICs active at first: box corners, "
        "centre and the explicit ics; step {:g} s instead of {:g} s); the exchange method checks the "
        "full grid, and gains are accepted on the full grid at the problem's step\n",
        problem.name, reduced_initial_conditions(problem).size(), full_initial_conditions(problem).size(),
        to.tune_step > 0 ? to.tune_step : automatic_tune_step(problem), problem.simulation.step);
  }
  // A law no analytic result covers (Theorem 1, Lemma 1, docs/theory.md §13 for fixed_time) can
  // be tuned (the search is the same), but never ends "verified": say so before the search, not
  // only after it.
  // Which result covers a law does not depend on Δ: with Delta = "estimate" (not yet known) the
  // check runs at Δ = 1.
  Problem coverage = problem;
  if (coverage.disturbance.Delta_estimate) coverage.disturbance.Delta = 1.0;
  if (const verifier::ConditionsCheck start = verifier::check_conditions(coverage);
      start.verdict() == verifier::ConditionsVerdict::not_covered) {
    std::cerr << "uchosma-tune: warning: no analytic result covers " << start.uncovered()
              << "; the tuned gains cannot be verified (exit 1 at best)\n";
  }
  TuneSummary ts;
  uchosma::tune(to, problem, &ts);
  const TuneResult& r = ts.details;
  if (progress) std::fputs("\n", stderr);

  // Outputs (every file atomically).
  write_tune_files(out, problem, ts);
  nlohmann::json summary = to_json(problem, to, ts);
  const std::string gap_text = ts.MinimumTimeReport();
  if (!opt.quiet) std::cout << "uchosma-tune: " << ts.BriefReport() << "\n";
  if (!opt.quiet && ts.Delta_estimate) std::cout << "uchosma-tune: " << ts.DeltaEstimateReport() << "\n";
  if (ts.Delta_estimate && !ts.Delta_estimate->consistent)
    std::cerr << "uchosma-tune: warning: " << ts.Delta_estimate->message << "\n";
  for (const auto& s : ts.stages)
    if (!opt.quiet) std::cout << "  " << s << "\n";
  // What binds at the result, so that a user knows whether more search or a wider box can help.
  if (!opt.quiet) {
    for (const auto& b : ts.binding) std::cerr << "uchosma-tune: binds: " << b.text << "\n";
    if (!ts.worst_ic.empty())
      std::cerr << "uchosma-tune: worst case over the full grid from " << nlohmann::json(ts.worst_ic).dump() << "\n";
    if (!gap_text.empty()) std::cerr << "uchosma-tune: " << gap_text << "\n";
  }

  if (ts.termination == Termination::interrupted) {
    write_file_atomically(out / "summary.json", summary.dump(2) + "\n");
    std::cerr << "uchosma-tune: interrupted: best gains so far in " << (out / "gains.json").string()
              << ", checkpoint in " << (out / "checkpoint.json").string() << "; --resume continues\n";
    return kExitInterrupted;
  }
  if (!ts.feasible) {
    write_file_atomically(out / "summary.json", summary.dump(2) + "\n");
    std::cerr << "uchosma-tune: no feasible gains found within the budget (constraints: ";
    for (std::size_t i = 0; i < r.constraint_names.size(); ++i) std::cerr << (i ? ", " : "") << r.constraint_names[i];
    std::cerr << "); the least-violating gains are in " << (out / "gains.json").string() << "\n";
    return kExitNoFeasibleGains;
  }

  // Verification of the tuned gains on the problem's own scenario and step.
  const bool full = opt.verify == "full";
  VerifyProgressLine verify_line(progress);
  const TunedCheck check = verify_tuned(problem, to, ts, full ? TunedVerification::full : TunedVerification::conditions,
                                        out, {&verify_line}, &summary);
  const VerifySummary& vs = check.summary;
  const bool ok = check.verified;
  const std::vector<std::string>& reasons = check.reasons;
  if (full) {
    if (progress) std::fputs("\n", stderr);
    const auto& wc = vs.details.worst_case;
    if (!opt.quiet) {
      std::cout << fmt::format("verification ({} ICs at step {:g} s, adversarial search): {}; worst-case "
                               "settling time {}; peak |u| {:.4g}; report in {}\n",
                               wc.grid.size() + wc.explicit_ics.size(), problem.simulation.step, to_string(vs.verdict),
                               vs.worst_settling_time ? format_settling_time(*vs.worst_settling_time) : "not settled",
                               vs.peak_u, (out / "report").string());
    }
  } else if (!opt.quiet) {
    std::cout << vs.FullReport() << std::flush;
  }
  write_file_atomically(out / "summary.json", summary.dump(2) + "\n");
  if (!ok) {
    for (const auto& x : reasons) std::cerr << "uchosma-tune: verification: " << x << "\n";
    return kExitVerificationFails;
  }
  return kExitTunedVerified;
}

}  // namespace

int program_main(int argc, char** argv) {
  Options opt;
  std::string backends;
  for (const auto& n : backend_names()) backends += "\n    " + n;
  CLI::App app{
      "uchosma-tune: gains for a problem's UCHOSMA controller that minimise the worst-case\n"
      "settling time over its scenario under Theorem 1 (lambda1 > 2 sqrt(Delta), lambda2 > 2 Delta\n"
      "and 0 < alpha < 1 by the search box; k_i > chi_i Delta0^(1-alpha_i), the Hurwitz margin,\n"
      "peak |u| <= u_max and the total-variation bound as constraints), then verifies them.\n"
      "The free parameters, bounds and constraints come from the problem's [tuning] section.\n\n"
      "Outputs in --out DIR: gains.json (the `controller` object read by uchosma-verify --gains and\n"
      "uchosma-sim --gains), history.csv, checkpoint.json, summary.json and report/ (the verifier's\n"
      "report on the tuned gains). Every file is written atomically.\n\n"
      "Exit codes: 0 tuned and verified; 1 tuned but verification fails (stderr says why; always\n"
      "for a law Theorem 1 does not cover, e.g. a printed variant or phi2 = \"as_printed\");\n"
      "2 bad input (problem file, [tuning] section, option, checkpoint); 3 no feasible gains found;\n"
      "130 interrupted by SIGINT/SIGTERM (best gains and checkpoint written; --resume continues)."};
  app.add_option("PROBLEM", opt.problem, "problem file (TOML, see problems/README.md)")->required();
  app.add_option("--optimizer", opt.optimizer,
                 "'default' (nlopt:GN_ISRES global, then nlopt:LN_COBYLA local), one back end, or "
                 "GLOBAL+LOCAL (e.g. nlopt:GN_DIRECT_L+ipopt). Back ends:" + backends)
      ->capture_default_str();
  app.add_option("--budget", opt.budget, "objective evaluations in total (one evaluation simulates the active ICs)")
      ->capture_default_str();
  app.add_option("--global-stages", opt.global_stages,
                 "round 0 of a GLOBAL+LOCAL optimizer: G independent global stages, each with its own seed "
                 "(derived from --seed) and 1/G of the global share, before the local stage")
      ->capture_default_str();
  app.add_option("--local-starts", opt.local_starts,
                 "where round 0's local stage starts: 'best' (the two best points of the global stages that "
                 "lie 0.15 apart) or 'each_stage' (the best point of each global stage)")
      ->check(CLI::IsMember({"best", "each_stage"}))->capture_default_str();
  app.add_option("--out", opt.out, "output folder (created if missing)")->capture_default_str();
  app.add_option("--seed", opt.seed, "seed of the randomised back ends and the verifier's searches")
      ->capture_default_str();
  app.add_option("--threads", opt.threads, "simulation threads (0 = all cores); results do not depend on it")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_flag("--resume", opt.resume,
               "continue from DIR/checkpoint.json (same problem, optimizer, budget and seed): the run ends "
               "where an uninterrupted one does");
  app.add_flag("--quiet", opt.quiet, "no progress on stderr and no summary on stdout");
  app.add_option("--loops", opt.loops, "loops to tune (default: every uchosma loop), e.g. --loops pitch")
      ->delimiter(',');
  app.add_option("--tune-step", opt.tune_step,
                 "simulation step while tuning [s] (default: max(h, min(5 h, horizon/40000)), h the problem's step)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--stop-runs-once-settled", opt.stop_runs_once_settled,
               "end each run of the search once it has stayed in the eps-ball for the dwell and twice its "
               "settling time, instead of at the horizon (the acceptance scan and the verification always run "
               "the full horizon): faster (robot_arm 1.3x less CPU), but runs of poor gains that leave the ball "
               "later are counted settled, which moves the search (measured worse on 2 of 3 seeds; "
               "tuner/README.md)");
  app.add_option("--verify", opt.verify,
                 "final verification: 'full' (uchosma-verify's full verification, report in DIR/report) or "
                 "'conditions' (Theorem 1 conditions only, DIR/report/conditions.json)")
      ->check(CLI::IsMember({"full", "conditions"}))->capture_default_str();
  app.add_option("--start", opt.start,
                 "start the search from these gains instead of the problem's [controller]: a gains file "
                 "(JSON, the shape of DIR/gains.json, e.g. an earlier run's result or gains found by another "
                 "tool); the summary's 'start' is then these gains. Start values outside the [tuning] bounds "
                 "are clamped to them");
  if (const auto code = uchosma::cli::parse_command_line(app, argc, argv, kExitBadInput)) return *code;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    return run(opt);
  } catch (const InfeasibleError& e) {
    std::cerr << "uchosma-tune: " << opt.problem << ": no feasible gains: " << e.what() << "\n";
    return kExitNoFeasibleGains;
  } catch (const std::exception& e) {
    const auto message = uchosma::cli::input_error_message(e, "uchosma-tune", opt.problem);
    std::cerr << message.value_or(std::string("uchosma-tune: ") + e.what()) << "\n";
    // anything but bad input (input files, std::invalid_argument from the tuner's checks)
    if (!message && !dynamic_cast<const std::invalid_argument*>(&e)) return kExitVerificationFails;
  }
  return kExitBadInput;
}

int main(int argc, char** argv) {
  return uchosma::cli::run_program(argc, argv, program_main, &g_signal, &g_stop);
}
