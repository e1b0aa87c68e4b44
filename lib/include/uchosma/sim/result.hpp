#pragma once
// Outcome and metrics of one simulated trajectory (docs/theory.md §10).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace uchosma {

/// How a run ended. Every value says whether the metrics are usable.
enum class SimStatus {
  settled,      ///< stayed in the ε-ball from settling_time to T_end, at least the dwell
                ///< (SimOptions::effective_dwell): all metrics usable
  not_settled,  ///< outside the ε-ball at T_end, or inside for less than the dwell (then
                ///< entered_at says since when): no settling time; other metrics usable
  diverged,     ///< non-finite value or |x| above the divergence limit: metrics up to that point
  work_limit,   ///< step budget spent before T_end: metrics up to that point, no settling time
  singular_input,  ///< the plant's input map is 0 at a finite state (no input gives the law's chain input:
                   ///< a chain's g = 0, a state_space plant's L_g L_f^(r-1) h = 0, the car's
                   ///< g1 = 0): stopped there, `message` says what and where; metrics up to it
};
std::string_view to_string(SimStatus s);
bool parse_sim_status(std::string_view text, SimStatus* out);

/// Which engine ran a trajectory: the scalar fixed-step engine (euler, implicit), the vector
/// engine (SIMD lanes: euler, implicit, sampled but CVODE), or the scalar sampled-data engine. Tests assert on it, so that a comparison
/// of the vector engine with the scalar one cannot silently compare scalar with scalar.
enum class SimEngine { scalar_fixed_step, vector_lanes, sampled };
std::string_view to_string(SimEngine e);

/// Decimated trajectory for output only (metrics are computed on the full step grid).
struct Trajectory {
  std::vector<double> t;
  std::vector<std::vector<double>> e;        ///< chain coordinates, per sample
  std::vector<std::vector<double>> x;        ///< physical state, per sample
  std::vector<std::vector<double>> u;        ///< actuator inputs, per sample
  std::vector<std::vector<double>> sigma;    ///< σ per loop (NaN where the law has none)
  std::vector<std::vector<double>> disturbance;           ///< true lumped disturbance per loop
  std::vector<std::vector<double>> disturbance_estimate;  ///< −v per loop (NaN where none)
};

/// The largest |dF/dt| of the lumped disturbance along one run (Plant::lumped_rate, exact at every
/// grid point the run observed) and where: its time and physical state.
struct LumpedRatePeak {
  double value = 0.0;      ///< sup over the grid points of |dF/dt|
  double t = 0.0;          ///< where: time
  std::vector<double> x;   ///< where: physical state (empty when no point had a finite rate)
};

/// sup |x_j| of every physical state along one run (SimOptions::state_bounds), over the grid
/// points before `late_from` and from it on (the last quarter of the horizon): whether the
/// directions the controller does not act on (a state_space plant's internal dynamics when its
/// relative degree is below its state dimension, docs/new-plant.md §7) stayed bounded, and whether
/// they were still growing at the end.
struct StateBounds {
  double late_from = 0.0;         ///< start of the late window (SimOptions::state_bounds_late_from)
  std::vector<double> sup_early;  ///< per state: sup over t < late_from of |x_j|
  std::vector<double> sup_late;   ///< per state: sup over t ≥ late_from (0 when not reached)
  bool reached_late = false;      ///< the run observed a point at t ≥ late_from
  std::vector<double> min, max;   ///< per state: min and max of x_j over the whole run
  /// The first state j whose late sup exceeds (1 + kStateGrowth) × its early sup + kStateFloor,
  /// or −1: the run was still growing in that direction at the end of the horizon.
  int growing_state() const;
  static constexpr double kStateGrowth = 0.01, kStateFloor = 1e-9;
};

struct SimResult {
  SimStatus status = SimStatus::not_settled;
  SimEngine engine = SimEngine::scalar_fixed_step;  ///< the engine that ran it
  std::optional<double> settling_time;  ///< t_s(ε); empty unless status == settled
  /// not_settled runs inside the ε-ball at T_end: the time they entered it for the last time,
  /// too late to confirm (T_end − entered_at < dwell). Empty otherwise.
  std::optional<double> entered_at;
  double t_end = 0.0;                   ///< time reached
  long long steps = 0;
  double peak_u = 0.0;                  ///< max over time and inputs of |u|
  double total_variation = 0.0;         ///< Σ_k Σ_j |u_j(t_{k+1}) − u_j(t_k)| (chattering)
  double integral_u2 = 0.0;             ///< ∫ Σ_j u_j² dt
  double itae = 0.0;                    ///< ∫ t · max_i |e_i| dt
  double sup_sigma_after_settling = 0.0;       ///< sup |σ| over [t_s, T_end] (0 if not settled)
  double disturbance_error_after_settling = 0.0;  ///< sup |(−v) − F| over [t_s, T_end]
  /// sup |dF/dt| and where, when SimOptions::lumped_rate asked for it and the plant has the form
  /// (Plant::has_lumped_rate; one loop): every engine tracks it.
  std::optional<LumpedRatePeak> lumped_rate;
  /// sup |x_j| per state before and in the last quarter of the horizon, when
  /// SimOptions::state_bounds asked for it (every engine tracks it).
  std::optional<StateBounds> state_bounds;
  std::string message;                  ///< why it stopped, for diverged / work_limit / singular_input / errors
  std::optional<Trajectory> trajectory; ///< when requested
};

/// "entered the ball at t s, too late to confirm" for a run with entered_at; empty otherwise.
std::string entry_note(const SimResult& r);

/// "settled at t s", "not settled (<entry_note>)", or the status.
std::string describe_settling(const SimResult& r);

/// Severity of an outcome: settled 0 < not_settled 1 < work_limit 2 < diverged 3 < singular_input 4
/// (the law cannot be applied at all).
int severity(SimStatus s);

/// True when a is a worse outcome than b: the more severe status, or both settled and a later.
bool worse_outcome(const SimResult& a, const SimResult& b);

}  // namespace uchosma
