#pragma once
// One closed-loop simulation and batch evaluation over (initial condition, disturbance) jobs.
// Engines (docs/theory.md §11): `euler` (explicit, whole loop), `implicit` (super-twisting part
// implicit, rest explicit), `sampled` (controller every Ts with zero-order hold, plant integrated
// exactly for chains and with SUNDIALS for nonlinear plants). No adaptive solver runs on the raw
// discontinuous loop: it stalls (ARKODE hits 10^7 steps before t = 8 on the Sec. 4.1 loop).
#include <memory>
#include <vector>

#include "uchosma/controllers/controller.hpp"
#include "uchosma/plants/plant.hpp"
#include "uchosma/problem/problem.hpp"
#include "uchosma/sim/result.hpp"

namespace uchosma {

/// Everything one simulation needs; the models are shared, immutable.
struct ClosedLoop {
  std::shared_ptr<const Plant> plant;
  std::vector<std::shared_ptr<const Controller>> controllers;  ///< one per plant loop
};

/// Builds the closed loop of a problem (plant + one controller per loop). Throws
/// ControllerSpecError when a spec cannot be built for its loop.
ClosedLoop make_closed_loop(const Problem& problem);

struct SimOptions {
  SimulationSettings settings;
  double horizon = 20.0;
  double eps = 1e-3;
  double divergence_limit = 1e12;
  /// A run is settled only when it stays in the ε-ball for at least `dwell` seconds before the
  /// horizon; one inside at T_end that entered later is not_settled, with SimResult::entered_at.
  /// < 0 = the default (effective_dwell); 0 = inside at the last grid point suffices.
  double dwell = -1.0;
  /// End a run at the first grid point where it has stayed in the ε-ball for the dwell and for
  /// twice its settling time (status settled, t_end there), instead of at the horizon. Its
  /// settling time is then the full run's provided the run would not leave the ball again later,
  /// which a stopped run cannot see; its ∫u², ITAE and total variation cover [0, t_end] only. For searches that check their result
  /// on the full horizon afterwards (uchosma-tune's evaluations, tuner/README.md); off by default.
  bool stop_once_settled = false;
  double output_rate = 0.0;      ///< samples per second of the recorded trajectory; 0 = every step
  bool record_trajectory = false;
  /// Evaluate the true lumped disturbance F at every step (one extra Plant::chain_rate per step).
  /// Needed for disturbance_error_after_settling, the trajectory's disturbance column and the
  /// settling of z2 = v + F on first-order super-twisting loops (always on for those).
  bool disturbance_metrics = true;
  /// Track sup |dF/dt| of the lumped disturbance and where (SimResult::lumped_rate) along every
  /// run of every engine (the sampled one along the flow with the held input), where the plant has the form (Plant::has_lumped_rate): one
  /// evaluation of its symbolic gradient per step (per step for all lanes at once when the rate
  /// depends on t alone). Off by default: the verifier turns it on.
  bool lumped_rate = false;
  /// Track sup |x_j| of every physical state before and in the last quarter of the horizon
  /// (SimResult::state_bounds), on every engine: one pass over x per step. Off by default: the
  /// verifier turns it on for plants with internal dynamics (Plant::internal_dynamics_dim).
  bool state_bounds = false;
  /// Where the late window of state_bounds starts: 3/4 of the horizon.
  double state_bounds_late_from() const { return 0.75 * horizon; }
  /// `sampled`: integrate chain plants with settings.plant_integrator (RK4 or CVODE) even when
  /// they could be propagated exactly (tests compare them).
  bool force_ode_solver = false;
  /// Run the vector engine (SIMD across the trajectories of a block; vector cos/sin/∛/pow, within
  /// a few ulps of glibc's) where it applies (runs_on_vector_engine). false forces the scalar
  /// engines (tests compare the two). Ignored where it does not apply.
  bool vector_lanes = true;
  /// Loops the metrics measure (indices into Plant::loops(); empty = every loop): settling time
  /// and ITAE over their chain coordinates (and z2 of a first-order super-twisting loop), peak
  /// |u|, ∫u² and total variation over their inputs, input l belonging to loop l (a plant with as
  /// many inputs as loops, else std::invalid_argument). The dynamics are the whole loop's.
  std::vector<int> measured_loops;
  double ode_rtol = 1e-9;        ///< CVODE tolerances (`sampled`, plant_integrator = cvode)
  double ode_atol = 1e-12;

  bool operator==(const SimOptions&) const = default;
  bool IsValid(std::string* why) const;
  /// `dwell`, or when it is < 0 the default: 5 % of the horizon and at least 100 steps (of
  /// `settings.step`), at most half the horizon.
  double effective_dwell() const;
};

/// Options from a problem's [simulation] and [scenario] sections.
SimOptions sim_options_from_problem(const Problem& problem);

/// Simulates one initial condition e0 (chain coordinates). Never throws for numerical outcomes
/// (they are statuses); throws std::invalid_argument for misuse (wrong lengths, invalid options).
SimResult simulate(const ClosedLoop& loop, const std::vector<double>& e0, const SimOptions& opt);

/// True when simulate/simulate_batch run this closed loop with these options on the vector
/// engine: opt.vector_lanes; `euler`, `implicit`, or `sampled` other than with CVODE; a plant
/// and laws with lane models (docs/theory.md §11, lib/src/sim/vector/vector_engine.hpp); a build
/// with the SIMD kernels and a CPU that runs them. Throws std::invalid_argument for a malformed
/// loop.
bool runs_on_vector_engine(const ClosedLoop& loop, const SimOptions& opt);

struct BatchJob {
  std::vector<double> e0;
  /// Optional replacement closed loop for this job (e.g. another disturbance); null = default.
  std::shared_ptr<const ClosedLoop> loop;
};

/// The jobs' results and the parts of their account (summarize_runs, summary.hpp) that callers
/// of simulate_batch read.
struct BatchSummary {
  std::vector<SimResult> results;   ///< per job, in job order
  double worst_settling_time = 0.0; ///< over settled jobs; +inf if any job did not settle
  int worst_job = -1;               ///< job with the worst outcome (worse_outcome; lowest index on ties)
  double settled_fraction = 0.0;
  double peak_u = 0.0;
  int peak_u_job = -1;               ///< lowest job attaining peak_u
};

/// Evaluates every job on a pool of `threads` threads (0 = hardware concurrency). Results are
/// identical for any thread count.
BatchSummary simulate_batch(const ClosedLoop& loop, const std::vector<BatchJob>& jobs,
                            const SimOptions& opt, int threads = 0);

}  // namespace uchosma
