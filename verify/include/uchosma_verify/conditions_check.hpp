#pragma once
// The analytic part of the verifier (`uchosma-verify --conditions-only`): every Theorem 1 /
// Lemma 1 condition of each loop's controller (for UCHOSMA's variant fixed_time the conditions of
// docs/theory.md §13 with Lemma 1's), the Hurwitz test, Lemma 1's claimed T_max, and a
// sampled estimate of the lumped-disturbance rate beside the declared Δ.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "uchosma/problem/problem.hpp"
#include "uchosma/sim/result.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma/theory/conditions.hpp"

namespace uchosma::verifier {

/// The lumped-disturbance rate observed on the reference trajectory (chain coordinates e = 0),
/// where the loop sits once it has converged: max over a grid of t ∈ [0, horizon] of |dF_l/dt|,
/// by central differences. It is a lower bound of the sup over the whole scenario (F may also
/// depend on the state away from e = 0), so a declared Δ below it is certainly too small.
struct DeltaObservation {
  double declared = 0.0;
  double observed = 0.0;   ///< max over loops
  int samples = 0;
  bool too_small() const { return declared < observed * (1.0 - 1e-6); }
};

/// The lumped disturbance's rate over the whole scenario (docs/theory.md §1: Δ bounds |dF/dt|):
/// the sup of |dF/dt| = |∂F/∂t + ∇_x F · x'| over every step of every run of the worst-case
/// search (grid, explicit ICs, adversarial runs), evaluated exactly from the plant's symbolic
/// gradient (Plant::lumped_rate), where it happened, and the declared Δ beside it. Values taken
/// on the runs, so a lower bound of the sup over every state: a declared Δ below it is too small.
struct ScenarioRate {
  double declared = 0.0;
  std::optional<double> observed;  ///< empty when unavailable
  std::string unavailable;         ///< why there is no observed value
  double t = 0.0;                  ///< where: time
  std::vector<double> x;           ///< where: physical state
  std::vector<double> ic;          ///< the run's initial condition
  std::string source;              ///< "grid", "explicit ics" or "adversarial"
  int runs = 0;                    ///< runs that reported a rate
  /// Lemma 1's sta_gain_* conditions recomputed with Δ = observed, per loop with a super-twisting
  /// part (filled when too_small()).
  std::vector<std::pair<std::string, std::vector<Condition>>> sta_gain_observed;
  /// `Delta = "estimate"`: declared is observed × margin (with_estimated_delta).
  bool estimated = false;
  double margin = 0.0;
  bool too_small() const { return observed && declared < *observed * (1.0 - 1e-6); }
};

/// ScenarioRate of `runs` (run i from initial condition ics[i], part sources[i]): the largest
/// SimResult::lumped_rate, ties to the first run; `unavailable` says why when there is none.
/// sta_gain_observed is filled when the declared Δ is too small.
ScenarioRate scenario_rate(const Problem& problem, const ClosedLoop& loop, const std::vector<const SimResult*>& runs,
                           const std::vector<const std::vector<double>*>& ics, const std::vector<const char*>& sources);

/// The scenario's grid and `ics` simulated with the rate tracked (SimOptions::lumped_rate), at the
/// problem's controllers: the estimate where the full verifier's worst case does not run (the
/// conditions-only check, the tuner).
ScenarioRate observe_scenario_rate(const Problem& problem, int threads);

/// `Delta = "estimate"`: `problem` with Delta = rate's observed value × Delta_margin; marks `rate`
/// as the estimate (declared = that Δ). Throws std::runtime_error when nothing was observed.
Problem with_estimated_delta(const Problem& problem, ScenarioRate* rate);

/// report.json's Delta.scenario (README.md).
nlohmann::json to_json(const ScenarioRate& rate);

/// What the analytic conditions say, all loops together (README.md, "What Theorem 1 covers"):
///   holds        every loop's law is covered by Theorem 1, Lemma 1 or (variant fixed_time, n ≤ 2)
///                the result of docs/theory.md §13, and every condition holds;
///   fails        a condition of a covered loop fails;
///   not_covered  none fails, but some loop's law is not covered (a printed variant, the printed
///                φ2, a kind without analytic conditions): nothing is certified for it.
enum class ConditionsVerdict { holds, fails, not_covered };
std::string_view to_string(ConditionsVerdict v);

/// Conditions of one loop.
struct LoopConditions {
  std::string loop;                 ///< loop name ("x", "pitch", "yaw")
  int order = 0;
  std::string kind;                 ///< controller kind
  nlohmann::json controller;        ///< the `controller` object (gains-file shape)
  std::optional<TheoremReport> report;  ///< empty for laws without analytic conditions
  std::string note;                 ///< why there are no conditions, when report is empty
  /// A covering result exists (report present, and it applies to this law).
  bool applies() const { return report && report->applies(); }
  /// Why no result covers this loop's law (empty when one does).
  std::string not_covered() const;
};

/// |dF/dt| bounded over the file's `Delta_box` (t in [0, horizon], |u| ≤ Delta_u_max) by interval
/// arithmetic (lumped_rate_box_bound): a bound over that box only, with a value the rate takes
/// there. The full verifier adds whether its runs stayed in the box.
struct DeltaBoxCheck {
  std::vector<std::pair<double, double>> box;
  std::vector<std::string> states;
  double t_hi = 0.0, u_max = 0.0;
  std::optional<RateBoxBound> bound;  ///< empty when unavailable
  std::string unavailable;            ///< why
  bool is_Delta = false;              ///< Delta = "bound": the declared Δ is this bound
  /// Set by the full verifier from the runs' min and max of every state and their peak |u|:
  /// "yes" (every x_j within [lo_j, hi_j] and peak |u| ≤ u_max) or "no"; empty without the runs.
  std::string runs_inside;
  std::string runs_note;  ///< which state (its range over the runs) or the input, when "no"
};

struct ConditionsCheck {
  std::string problem;
  std::vector<LoopConditions> loops;
  DeltaObservation delta;
  std::optional<DeltaBoxCheck> delta_box;  ///< with `Delta_box` only
  std::vector<std::string> warnings;
  /// A state_space plant's normal form as derived (Plant::describe(): relative degree, the chain
  /// coordinates L_f^(k-1) h, f = L_f^r h and g = L_g L_f^(r-1) h); empty for the other kinds.
  std::string normal_form;
  /// Every analytic condition shown holds, covered or not (vacuously true for a loop without
  /// any). What they are worth is `verdict()`.
  bool all_hold() const;
  ConditionsVerdict verdict() const;
  /// "condition id (loop name)" of every failing condition of a covered loop, comma-separated.
  std::string failing() const;
  /// "loop NAME (why)" of every loop whose law no result covers, semicolon-separated.
  std::string uncovered() const;
};

/// Checks a loaded problem. Throws ControllerSpecError if a controller spec is invalid.
ConditionsCheck check_conditions(const Problem& problem);

/// Samples the lumped disturbance rate as described at DeltaObservation.
DeltaObservation observe_delta(const Problem& problem, int samples = 20001);

/// The DeltaBoxCheck of a problem with `Delta_box` (empty without).
std::optional<DeltaBoxCheck> check_delta_box(const Problem& problem);

/// DeltaBoxCheck::runs_inside from the runs' state ranges (SimResult::state_bounds min, max) and
/// the scenario's peak |u|.
void check_runs_inside(DeltaBoxCheck* box, const std::vector<const SimResult*>& runs, double peak_u);

/// One line: the box, the bound, the value reached, and whether the runs stayed inside.
std::string describe(const DeltaBoxCheck& box);

/// JSON as documented in README.md: the first loop's fields at top level
/// (problem, controller, conditions, hurwitz, tmax_lemma1, Delta), and "loops" with every loop.
nlohmann::json to_json(const ConditionsCheck& check);

/// Human-readable table of every condition, with a verdict line.
std::string format_table(const ConditionsCheck& check);

}  // namespace uchosma::verifier
