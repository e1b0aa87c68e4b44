#pragma once
// The options of uchosma::tune (uchosma/tune.hpp), its progress callback and how a tune ends.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "uchosma/callback.hpp"

namespace uchosma {

/// What a tune knows when it calls its callbacks: after every objective evaluation.
struct TuneProgress {
  long long evaluations = 0, budget = 0;
  int round = 0;            ///< exchange round (tuner/README.md)
  double best = 0.0;        ///< incumbent of the round (active set), objective value
  bool best_feasible = false;
  double elapsed_seconds = 0.0;
  std::string stage;        ///< the back end running, e.g. "nlopt:GN_ISRES"
};

/// Called after every evaluation, on the calling thread. Returning CallbackReturn::stop ends the
/// tune before the next evaluation, exactly as SIGINT does to uchosma-tune: the summary's
/// termination is `interrupted` and it holds the best gains so far and a checkpoint.
class TuneCallback {
 public:
  virtual ~TuneCallback() = default;
  virtual CallbackReturn operator()(const TuneProgress& progress) = 0;
};

/// How a tune ended. Every value says whether the gains are usable.
enum class Termination {
  converged,    ///< the exchange method converged: full-grid worst = active worst; gains usable
  budget,       ///< budget or round limit reached before convergence; best gains so far, usable
  interrupted,  ///< a callback (or SIGINT) stopped it: best gains so far (usable if feasible) and a checkpoint
  infeasible,   ///< no evaluated gains satisfied the constraints: not usable
};
/// "converged", "budget", "interrupted", "infeasible": the words of summary.json.
std::string_view to_string(Termination t);
/// The inverse of to_string; nullopt for any other word.
std::optional<Termination> termination_from_string(std::string_view s);

/// README.md "Tuning gains" says what each does; the defaults are uchosma-tune's.
struct TuneOptions {
  /// "default" (nlopt:GN_ISRES then nlopt:LN_COBYLA), one back end name, or "GLOBAL+LOCAL".
  std::string optimizer = "default";
  long long budget = 1000;         ///< objective evaluations in total (all rounds)
  std::uint64_t seed = 1;
  int threads = 0;                 ///< simulation threads (0 = all cores); results do not depend on it
  std::vector<std::string> loops;  ///< loops to tune (empty: every uchosma loop)
  double tune_step = 0.0;          ///< simulation step while tuning; 0 = automatic (tuner/README.md)
  int max_rounds = 4;              ///< exchange rounds
  double exchange_tolerance = 0.02;
  int add_per_round = 3;
  /// Opt-in: the search's evaluations end each run once it has stayed in the ε-ball for the
  /// dwell and twice its settling time (SimOptions::stop_once_settled) instead of simulating the
  /// rest of the horizon; the acceptance scans and the verification always run the full horizon,
  /// so the reported result is the full runs'. Off by default: the cut runs' values differ from
  /// full runs' for poor gains, which moved the search, measured worse on 2 of 3 seeds
  /// (tuner/README.md). Ignored with the ipopt back end, whose constraints use every run's ITAE,
  /// and with a max_total_variation constraint (a rate over the whole run).
  bool stop_runs_once_settled = false;
  /// Round 0 of a GLOBAL+LOCAL pipeline: independent global stages, each with its own seed
  /// (derived from `seed`) and 1/global_stages of the global share (tuner/README.md, "The default
  /// pipeline"). 1 = one global stage, seeded with `seed`.
  int global_stages = 1;
  /// Where round 0's local stage starts: "best" (the best distinct points of all the global
  /// stages together) or "each_stage" (the best point of each global stage).
  std::string local_starts = "best";
  /// Called with the checkpoint every `checkpoint_every` evaluations, at most once per
  /// `checkpoint_seconds` of wall time (the first one always), and at the end and on an interrupt
  /// (uchosma-tune writes it to DIR/checkpoint.json). The checkpoint holds the whole evaluation
  /// log, so writing it every 10 evaluations of a fast problem cost ~2 % of the run (robot_arm);
  /// a hard kill loses at most the evaluations of the last `checkpoint_seconds`, which --resume
  /// runs again. 0 = every checkpoint_every evaluations.
  std::function<void(const nlohmann::json&)> on_checkpoint;
  int checkpoint_every = 10;
  double checkpoint_seconds = 1.0;
  std::optional<nlohmann::json> resume;  ///< a checkpoint of an earlier run of the same set-up
  /// Called in order; not owned. A stop from any of them stops the run.
  std::vector<TuneCallback*> callbacks;

  bool IsValid(std::string* why) const;  ///< names the field, its value and the rule
  /// The back ends of the pipeline, in order ("default" expanded).
  std::vector<std::string> stages() const;
};

}  // namespace uchosma
