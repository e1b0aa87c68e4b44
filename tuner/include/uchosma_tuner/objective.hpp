#pragma once
// The ONE objective interface every back end uses (as ensmallen's optimisers do): a function of
// u ∈ [0, 1]^d (search_space.hpp maps u to gains) that returns, in one evaluation,
//   value        what is minimised: the worst-case settling time over the active scenario jobs
//   constraints  g_c(u) ≤ 0 is feasible
//   cases        per active job a smooth surrogate J_j (Ipopt's epigraph: min τ s.t. J_j ≤ τ)
//   residuals    (on request) least-squares residuals, Σ r² a smooth surrogate (Ceres)
// Test problems with known optima implement the same interface (tests/tuner/).
//
// SettlingObjective, the tuner's objective for a problem:
//   value = max_j c_j + T · (fraction of jobs not settled), with per job
//     c_j = t_s                         settled
//     c_j = T (1 + r_j/2)               not_settled / work_limit, r_j = ITAE_j / (ITAE_j + T²/2)
//     c_j = 2 T                         diverged / singular_input
//   so every unsettled candidate scores above the horizon T, and among those fewer unsettled
//   jobs and smaller remaining error (ITAE = ∫ t max_i |e_i| dt, small when the error is small)
//   rank better.
//   Constraints (all scaled to be dimensionless, ≤ 0 feasible) — CONSTRAINTS, because each
//   couples several coordinates (or needs a simulation), so no box can express them:
//     gain_dominance  η_i Δ0^{1−α_i} − (1 − 1e-3) ≤ 0 per loop and i  (k_i > χ_i Δ0^{1−α_i}
//                     divided by k_i; couples η, α, Δ0)
//     hurwitz         m_req − margin ≤ 0 per loop, m_req = max(hurwitz_margin, 1e-6), margin =
//                     −max Re(root) of s^n + Σ a_i s^{i−1}, a_i = k_i Δ0^{α_i−1} + χ_i
//     hurwitz_origin, hurwitz_infinity   instead of both above for a loop of variant fixed_time
//                     (docs/theory.md §13): m_req − margin of s^n + k_n s^{n−1} + … + k_1, and
//                     the same with the k∞_i; β_range and β_recursion hold by parametrisation
//     u_max           ρ · peak|u| / u_max − 1 ≤ 0 over the active jobs      (when u_max > 0)
//                     ρ = peak_correction(): 1 unless the tuner sets the measured ratio of the
//                     peak at the problem's step to the peak at the (coarser) tuning step
//                     (tuner.hpp, "multi-fidelity u_max")
//     total_variation max_j (TV_j / t_end_j) / max_total_variation − 1 ≤ 0  (when given; TV per
//                     second of simulated time, as the verifier reports it: total_variation_rate)
//   PARAMETRISATION (search_space.hpp): sta_gain_1 and sta_gain_2 (lower bounds of λ1, λ2),
//   chi_positive (log scale), alpha_range (α bounds in (0,1)), the α_i recursion (α_i are always
//   computed from α_n).
//   cases:     J_j = ITAE_j / max(‖e0_j‖∞, ε) (time-weighted error integral, per unit of size)
//   residuals: r_{j,k,i} = sqrt(t_k Δt) e_i(t_k) / max(‖e0_j‖∞, ε) at sample times t_k, plus
//              10·max(0, g_c) per constraint (a penalty: Ceres has bounds only)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "uchosma/problem/problem.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma_tuner/search_space.hpp"

namespace uchosma::tuner {

struct Evaluation {
  double value = 0.0;
  std::vector<double> constraints;
  std::vector<double> cases;
  std::vector<double> residuals;   ///< empty unless requested
  long long simulations = 0;       ///< trajectories simulated for this evaluation
  long long ended_once_settled = 0;  ///< of them, ended before the horizon (SimOptions::stop_once_settled)
  double peak_u = 0.0;             ///< diagnostics (0 for test objectives)
  double settled_fraction = 1.0;
  /// max(0, max_c g_c): 0 when feasible.
  double violation() const;
};

class Objective {
 public:
  virtual ~Objective() = default;
  virtual int dimension() const = 0;
  virtual int num_constraints() const = 0;
  virtual int num_cases() const = 0;
  virtual std::vector<std::string> constraint_names() const = 0;
  /// Evaluates at u ∈ [0,1]^d. Never throws for numerical outcomes (penalties instead).
  virtual Evaluation evaluate(const std::vector<double>& u, bool want_residuals) = 0;
};

/// The per-job cost c_j above (exposed for the exchange method's ranking and for tests).
double job_cost(const SimResult& r, double horizon);

/// The value above from its parts: max_j c_j + T · unsettled / jobs (jobs counted as at least 1).
double settling_value(double max_cost, int unsettled, std::size_t jobs, double horizon);

class SettlingObjective final : public Objective {
 public:
  /// `active` are initial conditions in chain coordinates; `opt` the simulation options of the
  /// tuning scenario (tuner.hpp reduces the step/grid). Throws std::invalid_argument for misuse.
  SettlingObjective(const Problem& problem, const SearchSpace& space,
                    std::vector<std::vector<double>> active, SimOptions opt, int threads);

  int dimension() const override { return space_->dimension(); }
  int num_constraints() const override { return static_cast<int>(names_.size()); }
  int num_cases() const override { return static_cast<int>(active_.size()); }
  std::vector<std::string> constraint_names() const override { return names_; }
  Evaluation evaluate(const std::vector<double>& u, bool want_residuals) override;

  /// The Hurwitz margin the `hurwitz` constraint requires: tuning.hurwitz_margin, at least 10⁻⁶.
  double required_hurwitz_margin() const;
  /// Theorem 1's analytic constraints only (no simulation), in constraint order.
  std::vector<double> analytic_constraints(const std::vector<double>& theta) const;
  /// The batch over `ics` for gains θ (used by the full-grid scans of the exchange method).
  BatchSummary simulate_at(const std::vector<double>& theta,
                           const std::vector<std::vector<double>>& ics) const;
  const std::vector<std::vector<double>>& active() const { return active_; }
  const SimOptions& sim_options() const { return opt_; }
  /// ρ > 0 multiplying the simulated peak |u| in the u_max constraint (default 1). Throws
  /// std::invalid_argument for a non-positive or non-finite ρ.
  void set_peak_correction(double rho);
  double peak_correction() const { return peak_correction_; }

 private:
  const Problem* problem_;
  const SearchSpace* space_;
  std::vector<std::vector<double>> active_;
  SimOptions opt_;
  int threads_;
  double peak_correction_ = 1.0;
  std::vector<std::string> names_;
  int n_analytic_ = 0;
};

/// Why an evaluation was refused (thrown by Evaluator::evaluate through the back ends, which
/// catch it at their C boundary and rethrow it after the solver call).
struct EvaluationStop {
  enum class Reason { budget, interrupted } reason;
};

struct EvaluatorOptions {
  long long budget = 400;                    ///< evaluations in total (all rounds)
  const std::atomic<bool>* stop = nullptr;   ///< set from a signal handler: stop at next call
  double feasibility_tolerance = 1e-9;       ///< violation ≤ this counts as feasible
  /// Called after every new evaluation (count, value, best so far); may be empty.
  std::function<void(long long, const Evaluation&)> on_evaluation;
};

/// The incumbent's order: a feasible evaluation (violation ≤ `feasibility_tolerance`) beats an
/// infeasible one; two feasible ones rank by value, two infeasible ones by violation.
bool better(const Evaluation& a, const Evaluation& b, double feasibility_tolerance);

/// One logged evaluation (history.csv, checkpoint.json; also the replay log of --resume).
struct LogEntry {
  int round = 0;
  std::vector<double> u;
  Evaluation eval;
  double best = 0.0;  ///< best feasible value so far in this round (or the least violation's)
};

/// Counts evaluations against the budget, honours the stop flag, keeps the incumbent (best
/// feasible, else least violation) and the log. With a replay log (checkpoint of an interrupted
/// run) the first evaluations are answered from it without simulating: since every back end is
/// deterministic for a given seed, a resumed run then takes exactly the path of an
/// uninterrupted one.
class Evaluator {
 public:
  explicit Evaluator(EvaluatorOptions options) : options_(std::move(options)) {}

  void set_objective(Objective* objective, int round);
  Objective& objective() { return *objective_; }
  /// Throws EvaluationStop when the budget is spent or the stop flag is set.
  const Evaluation& evaluate(const std::vector<double>& u, bool want_residuals = false);

  bool has_incumbent() const { return has_best_; }
  const std::vector<double>& best_u() const { return best_u_; }
  const Evaluation& best() const { return best_eval_; }
  bool best_feasible() const { return has_best_ && best_eval_.violation() <= options_.feasibility_tolerance; }

  long long evaluations() const { return static_cast<long long>(log_.size()); }
  long long remaining() const {
    return std::min(options_.budget, stage_limit_) - evaluations();
  }
  /// Limits the current stage (one back end run) to `evaluations` more evaluations; reaching it
  /// throws EvaluationStop{budget} like the total budget does.
  void set_stage_budget(long long evaluations_more) { stage_limit_ = evaluations() + evaluations_more; }
  void clear_stage_budget() { stage_limit_ = options_.budget; }
  long long budget() const { return options_.budget; }
  long long simulations() const { return simulations_; }
  const std::vector<LogEntry>& log() const { return log_; }
  void set_replay(std::vector<LogEntry> replay) { replay_ = std::move(replay); }
  bool replay_diverged() const { return replay_diverged_; }
  long long replayed() const { return replayed_; }
  double feasibility_tolerance() const { return options_.feasibility_tolerance; }
  bool stop_requested() const { return options_.stop && options_.stop->load(); }

 private:
  EvaluatorOptions options_;
  Objective* objective_ = nullptr;
  int round_ = 0;
  long long stage_limit_ = 1LL << 60;
  std::vector<LogEntry> log_;
  std::vector<LogEntry> replay_;
  bool replay_diverged_ = false;
  long long replayed_ = 0;
  long long simulations_ = 0;
  bool has_best_ = false;
  std::vector<double> best_u_;
  Evaluation best_eval_;
  std::vector<double> last_u_;
  bool last_residuals_ = false;
  Evaluation last_eval_;
};

}  // namespace uchosma::tuner
