#pragma once
// Comparison runs (README.md "Comparing controllers"): several controllers on the same plant,
// scenario grid + ics and disturbance, one row each — the problem's own [controller] first
// ("uchosma (problem)"), the tuned controller when a gains file replaced it, then the [compare]
// entries or --compare names. With the uniformity study on, each row also carries its T(R) study
// (uniformity.hpp), so that e.g. a fixed-time row's `uniform` and a theorem row's `grows` show in
// one report.
#include <atomic>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "uchosma/problem/problem.hpp"
#include "uchosma/sim/result.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma_verify/uniformity.hpp"

namespace uchosma::verifier {

struct CaseResult;
struct WorstCase;

struct ComparisonRow {
  std::string label;                        ///< "uchosma (problem)", "uchosma (tuned)", LABEL or kind
  std::string source;                       ///< "problem", "tuned", "table" or "registry example"
  std::vector<ControllerSpec> controllers;  ///< one per loop
  std::vector<std::string> laws;            ///< Controller::describe() per loop
  bool continuous = true;                   ///< every loop's law is continuous in the state
  bool has_estimate = false;                ///< some loop has the u0 + u_D split with an estimate −v
  std::string error;                        ///< set when the row could not be run (then no numbers)
  // Over the scenario's grid + explicit ics (the same cases for every row):
  std::vector<double> worst_ic;             ///< initial condition of the worst case
  SimResult worst;                          ///< its result (status, settling time)
  int cases = 0;
  double settled_fraction = 0.0;
  std::map<std::string, int> statuses;
  double peak_u = 0.0;                      ///< max over cases of max_t |u|
  double max_total_variation_rate = 0.0;    ///< chattering: max over cases of TV(u) / time run
  double max_integral_u2 = 0.0;             ///< max over cases of ∫u² dt
  /// max over settled cases of sup_{t ≥ t_s} |(−v) − F|; empty when no loop has an estimate or
  /// no case settled.
  std::optional<double> disturbance_error;
  Trajectory trajectory;                    ///< recorded from Comparison::figure_ic
  /// The row's controllers are the verified ones and run_comparison was given the verifier's
  /// cases: they are reused (and its T(R) study, when the verifier's was given too), not rerun.
  bool reused = false;
  /// The uniformity study of this row's closed loop (the verifier's radii, directions and
  /// options); empty when no study was asked for or the row could not run.
  std::optional<UniformityStudy> uniformity;
};

struct Comparison {
  std::vector<double> figure_ic;            ///< IC of the figures: the first explicit ic, else the worst case's
  std::vector<ComparisonRow> rows;
};

/// The rows in order: the problem's [controller] (Problem::file_controllers), the verified
/// controllers when they differ from it (a gains file: "tuned"), then `entries`. `verified`, when
/// given, holds the grid + explicit-ic cases already simulated for problem.controllers (the
/// verifier's worst case) and is reused for that row. `uniformity`, when given, runs
/// uniformity_study on every row with its max_exponent and progress (stage "comparison: T(R) of
/// LABEL"; `threads` and `stop` are this function's); `verified_uniformity`, when given, is the
/// study already run on problem.controllers and is reused for that row. Never throws for numerical
/// outcomes; a row that cannot be built carries `error`; rows after a stop carry "interrupted".
Comparison run_comparison(const Problem& problem, const std::vector<ComparisonEntry>& entries,
                          const SimOptions& sim, int threads, const WorstCase* verified = nullptr,
                          const std::atomic<bool>* stop = nullptr,
                          const UniformityOptions* uniformity = nullptr,
                          const UniformityStudy* verified_uniformity = nullptr);

/// The report.json "comparison" object: {"figure_ic": [...], "rows": [{label, source, controllers,
/// laws, continuous, has_estimate, settling_time (null unless settled), status, ic, cases,
/// settled_fraction, statuses, peak_u, max_total_variation_rate, max_integral_u2,
/// disturbance_error_after_settling (null without an estimate), uniformity (the object of
/// to_json(UniformityStudy), null when no study ran)} or {..., error}]}.
nlohmann::json to_json(const Comparison& comparison);

/// One line per row for the terminal.
std::string format_comparison(const Comparison& comparison);

}  // namespace uchosma::verifier
