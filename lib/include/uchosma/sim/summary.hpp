#pragma once
// One scenario's runs in one account (README.md "Verifying by simulation", item 2): the worst
// outcome by the one outcome order (worse_outcome, result.hpp), the settled fraction and status
// counts, peak |u| and where, chattering as total variation of u per second, ∫u² dt and the
// disturbance-estimate error over settled runs. simulate_batch, the tuner's scans, the
// verifier's worst case and the comparison rows all aggregate through summarize_runs.
#include <cstddef>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "uchosma/sim/result.hpp"

namespace uchosma {

struct ScenarioOutcome {
  int cases = 0;                   ///< runs counted (statuses, settled fraction, estimate error)
  int settled = 0;                 ///< counted runs with status settled
  double settled_fraction = 0.0;   ///< settled / cases; 0 without runs
  std::map<std::string, int> statuses;  ///< count per status name (to_string) over counted runs
  /// Index of the worst run: the first run no other run is worse than (worse_outcome), so
  /// ties go to the lowest index; −1 without runs.
  int worst = -1;
  /// Largest settling time when every run settled, +inf when one did not; 0 without runs.
  double worst_settling_time = 0.0;
  double peak_u = 0.0;             ///< max over runs of peak |u| (NaN peaks are skipped)
  int peak_u_index = -1;           ///< lowest index attaining peak_u; −1 when no run has a number
  double max_total_variation_rate = 0.0;  ///< max over runs of total_variation_rate
  double max_integral_u2 = 0.0;    ///< max over runs of ∫ Σ u_j² dt
  /// max over counted settled runs of sup_{t ≥ t_s} |(−v) − F|; empty when none settled.
  std::optional<double> disturbance_error;
};

/// The largest SimResult::lumped_rate over runs, the index of its run (ties to the lowest) and how
/// many runs had one.
struct RunsRatePeak {
  LumpedRatePeak peak;
  int index = -1;
  int runs = 0;
};
/// Empty when no run (none null) has a lumped_rate with a finite point.
std::optional<RunsRatePeak> lumped_rate_peak(const std::vector<const SimResult*>& runs);

/// The time a run covered: t_end, or `horizon` for a run that reports no time (t_end ≤ 0, e.g. an
/// initial condition that could not be simulated).
double time_run(const SimResult& r, double horizon);

/// Chattering as README.md reports it: Σ_k Σ_j |Δu_j| / time_run (total variation per second).
double total_variation_rate(const SimResult& r, double horizon);

/// The account of `runs` (none null). Only the first `counted` runs (all when counted exceeds
/// the size) enter cases, settled, statuses and the estimate error; every run competes for the
/// worst, the peak, the total variation rate and ∫u² (the verifier's adversarial cases).
/// NaN-free: NaN values never win a maximum.
ScenarioOutcome summarize_runs(const std::vector<const SimResult*>& runs, double horizon,
                               std::size_t counted = std::numeric_limits<std::size_t>::max());

/// summarize_runs over every run of `runs`.
ScenarioOutcome summarize_runs(const std::vector<SimResult>& runs, double horizon);

}  // namespace uchosma
