#pragma once
// Internals shared by the simulation engines (not installed): the layout of one closed loop, the
// explicit evaluation of the laws (Controller::evaluate), the metric accumulator and the
// trajectory recorder. The implicit step is the controller's own (Controller::implicit_step).
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <vector>

#include "sim/metrics_point.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma/sim/time_grid.hpp"

namespace uchosma::sim_detail {

struct VectorModels;  // sim/vector/vector_engine.hpp

/// One loop of the closed loop, with absolute offsets into e (chain coordinates) and z (all
/// controllers' internal states, loop after loop).
struct LoopSlot {
  const Controller* controller = nullptr;
  int order = 0;
  int e_offset = 0;
  int z_offset = 0;
  int z_dim = 0;
  int aug = 0;                 ///< augmented_dim(): 1 for first-order super-twisting loops
  const SuperTwistingSplit* split = nullptr;
  int sigma_e = -1;            ///< absolute index into e of the state σ is built from
  int integral_z = -1;         ///< absolute index into z of I, or −1
  int v_z = -1;                ///< absolute index into z of v
  bool has_estimate = false;
};

struct Layout {
  const Plant* plant = nullptr;
  int nx = 0, ne = 0, nu = 0, nz = 0, nloops = 0;
  int n_aug = 0;  ///< Σ augmented_dim: the initial condition has ne + n_aug entries
  std::vector<LoopSlot> loops;
  bool need_disturbance = false;  ///< F is needed at every step
  bool track_rate = false;        ///< SimOptions::lumped_rate on a plant with Plant::has_lumped_rate
  bool track_bounds = false;      ///< SimOptions::state_bounds
  /// SimOptions::measured_loops resolved: measure_all, or 1/0 per loop (and so per input: input l
  /// belongs to loop l, checked in make_layout) and per settling coordinate.
  bool measure_all = true;
  std::vector<char> loop_measured, err_measured;
  /// The plant's and the laws' lane models when the vector engine runs this closed loop under
  /// the options make_layout was given (resolve_vector_models), else null: resolved once per
  /// layout, not per run or block.
  std::shared_ptr<const VectorModels> vector;

  int n_err() const { return ne + n_aug; }
  /// Entries of an initial condition (initial_state).
  int ic_dim() const { return plant->ic_dim() + n_aug; }
};

/// Builds and checks the layout for these options (measured loops, and whether the vector engine
/// runs it); throws std::invalid_argument for a malformed closed loop.
Layout make_layout(const ClosedLoop& loop, const SimOptions& opt);

/// Physical state x, internal state z from the initial condition ic (ic_dim() entries: chain
/// coordinates, or the physical state when Plant::physical_initial_conditions(), then the
/// super-twisting coordinates). Throws PlantDomainError from the plant when ic is unreachable.
void initial_state(const Layout& L, const double* ic, double* x, double* z);

/// Explicit evaluation of every law at (e, z): chain inputs vchain, internal rates dz, σ per loop
/// (NaN where the law has none), u0 per loop (0 where none).
void evaluate_laws(const Layout& L, const double* e, const double* z, double* vchain, double* dz,
                   double* sigma, double* u0);

/// F_l = e_{n_l}' − vchain_l along dx (the flow with the applied input).
void disturbance_from_flow(const Layout& L, double t, const double* x, const double* dx,
                           const double* vchain, double* de, double* F);

/// Settling coordinates: e followed by z2 = v + F for every augmented loop (0 for the
/// coordinates of loops that are not measured).
void settling_coordinates(const Layout& L, const double* e, const double* z, const double* F,
                          double* err);

/// Max over the measured super-twisting loops of |σ| and, when F is evaluated, of |(−v) − F|
/// (the disturbance estimate's error); 0 when there are none.
void sliding_errors(const Layout& L, const double* sigma, const double* z, const double* F,
                    double* sigma_abs, double* dist_err);

/// Clamps u to ±u_limit where a limit is set (0 = none).
void saturate(const std::vector<double>& u_limit, int nu, double* u);

/// True when x, z, u are finite and max |x| ≤ limit; otherwise fills `why`.
bool state_ok(const Layout& L, const double* x, const double* z, const double* u, double limit,
              std::string* why);

/// Ends a run at t whose x, z or u failed state_ok: SimStatus::singular_input when u is not
/// finite where the plant's input map is singular (Plant::singular_input_map says what and where),
/// else `diverged`, with the message.
void stop_failed_run(const Layout& L, double t, const double* x, const double* z, const double* u,
                     double limit, SimResult* r);

/// What MetricsAccumulator has gathered, and what the vector engine keeps per lane.
struct MetricSums {
  bool last_inside = false;
  double candidate_ts = 0.0;
  double sup_sigma = 0.0, sup_dist = 0.0;
  double peak_u = 0.0, tv = 0.0, iu2 = 0.0, itae = 0.0;
};

/// Fills the metric fields of r from the sums (MetricsAccumulator::finish), r->t_end already set:
/// settled only when inside the ball since candidate_ts with t_end − candidate_ts ≥ dwell.
void finish_metrics(const MetricSums& m, SimResult* r, bool reached_end, double dwell);
/// A run inside the ε-ball since candidate_ts has dwelt there long enough at time t (the test of
/// finish_metrics, with a relative slack for the rounding of grid times k·h; stop_confirmed
/// builds on it).
inline bool dwell_confirmed(double candidate_ts, double t, double dwell) {
  return t - candidate_ts >= dwell - 1e-12 * std::max(1.0, t);
}
/// Where SimOptions::stop_once_settled ends a run inside the ε-ball since candidate_ts: once it
/// has stayed there for the dwell and for twice the time it took to enter (a run that needed long
/// to settle must stay long to count). With the dwell alone, runs of poor gains that left the
/// ball again after it were counted settled: on robot_arm's default tune the search's
/// evaluations differed from full-horizon ones from the 25th on; with twice the entry time from
/// the 105th, among gains whose value is 20 times the incumbent's (bench/README.md).
inline bool stop_confirmed(double candidate_ts, double t, double dwell) {
  return dwell_confirmed(candidate_ts, t, std::max(dwell, 2.0 * candidate_ts));
}

/// Metrics of SimResult (settling: docs/theory.md §10), accumulated point by point on the
/// step grid.
class MetricsAccumulator {
 public:
  /// dwell: SimOptions::effective_dwell(); u_measured: 1/0 per input (Layout::loop_measured);
  /// empty = every input.
  MetricsAccumulator(double eps, double dwell, int n_err, int nu, std::vector<char> u_measured = {});
  /// Grid point at time t; h is the step to the next point (0 for the last one).
  /// sigma_abs / dist_err: max over loops of |σ| and |(−v) − F| (NaN-free; 0 when none).
  void observe(double t, double h, const double* err, const double* u, double sigma_abs,
               double dist_err);
  /// Fills the metric fields of r (r->t_end already set). `reached_end`: the run reached T_end
  /// (else the status is already set to diverged / work_limit and no settling time is reported).
  void finish(SimResult* r, bool reached_end) const;
  bool inside() const { return m_.last_inside != 0.0; }
  /// Inside the ε-ball at t for long enough that SimOptions::stop_once_settled ends the run
  /// (stop_confirmed).
  bool stops_at(double t) const { return inside() && stop_confirmed(m_.candidate_ts, t, dwell_); }

 private:
  double eps_, dwell_;
  int n_err_, nu_;
  bool have_prev_ = false;
  MetricLanes<double> m_;
  std::vector<double> u_prev_;
  std::vector<char> u_measured_;
};

/// The running sup of |dF/dt| along one run and where (SimResult::lumped_rate); NaN never wins.
class RateTracker {
 public:
  explicit RateTracker(const Layout& L) : active_(L.track_rate), nx_(L.nx) {}
  bool active() const { return active_; }
  /// The value that a new point has to exceed to be recorded.
  double best() const { return peak_.x.empty() ? -1.0 : peak_.value; }
  void observe(double t, const double* x, double rate) {
    const double a = std::abs(rate);
    if (!(a > best())) return;
    peak_.value = a;
    peak_.t = t;
    peak_.x.assign(x, x + nx_);
  }
  void finish(SimResult* r) const {
    if (active_) r->lumped_rate = peak_;
  }

 private:
  bool active_ = false;
  int nx_ = 0;
  LumpedRatePeak peak_;
};

/// sup |x_j| per state before and after SimOptions::state_bounds_late_from, and each state's min
/// and max over the whole run (SimResult::state_bounds), over the points a run observed as finite
/// and bounded. Both are kept: the windowed sups say whether a state still grows, the range
/// whether the run stayed in a box off the origin (Delta_box).
class BoundsTracker {
 public:
  BoundsTracker(const Layout& L, const SimOptions& opt) : active_(L.track_bounds) {
    if (!active_) return;
    b_.late_from = opt.state_bounds_late_from();
    b_.sup_early.assign(static_cast<std::size_t>(L.nx), 0.0);
    b_.sup_late.assign(static_cast<std::size_t>(L.nx), 0.0);
    b_.min.assign(static_cast<std::size_t>(L.nx), std::numeric_limits<double>::infinity());
    b_.max.assign(static_cast<std::size_t>(L.nx), -std::numeric_limits<double>::infinity());
  }
  bool active() const { return active_; }
  /// x_j = x[j * stride] (stride: the vector engine's row length).
  void observe(double t, const double* x, std::size_t stride = 1) {
    const bool late = t >= b_.late_from;
    b_.reached_late = b_.reached_late || late;
    std::vector<double>& sup = late ? b_.sup_late : b_.sup_early;
    for (std::size_t j = 0; j < sup.size(); ++j) {
      const double v = x[j * stride];
      sup[j] = std::max(sup[j], std::abs(v));
      b_.min[j] = std::min(b_.min[j], v);
      b_.max[j] = std::max(b_.max[j], v);
    }
  }
  void finish(SimResult* r) const {
    if (active_) r->state_bounds = b_;
  }

 private:
  bool active_ = false;
  StateBounds b_;
};

/// Records every `stride`-th grid point (and the last) when requested.
class TrajectoryRecorder {
 public:
  TrajectoryRecorder(const Layout& L, const SimOptions& opt, double h);
  bool active() const { return active_; }
  bool wants(long long k) const { return active_ && k % stride_ == 0; }
  void record(double t, const double* e, const double* x, const double* u, const double* sigma,
              const double* F, const double* z);
  void finish(SimResult* r);

 private:
  const Layout* L_;
  bool active_ = false;
  long long stride_ = 1;
  double last_t_ = -1.0;
  Trajectory traj_;
};

/// Makes sure the plant's time-only expressions (Plant::time_expressions, and a time-only lumped
/// rate's ∂F/∂t) have their tables on `grid` (Expression::time_table): built by the first run on
/// the grid, then read by the plant's own evaluations at the grid points, in every run.
void prepare_time_tables(const Plant& plant, const TimeGrid& grid);

/// `sampled`'s grid (run_sampled, docs/theory.md §11): the metrics' points every Ts/sub, sub =
/// Ts/step when step divides Ts (else 1: the samples only); the controller runs when k % sub = 0.
struct SampledGrid {
  long long sub = 1;
  TimeGrid grid;
};
SampledGrid sampled_grid(const SimOptions& opt);
/// RK4's equal substeps over a span between grid points: ⌈span/step⌉ (at least 1).
long long rk4_substeps(double span, double step);
/// `sampled` propagates this plant in closed form (a chain whose x_n' depends on (t, u) only).
bool sampled_exactly_integrable(const Layout& L, const SimOptions& opt);

/// The engines (simulate() validates and dispatches).
SimResult run_fixed_step(const Layout& L, const std::vector<double>& ic, const SimOptions& opt,
                         bool implicit);
SimResult run_sampled(const Layout& L, const std::vector<double>& ic, const SimOptions& opt);
/// `euler` / `implicit` on a block of initial conditions in lockstep (one grid point of every
/// lane, then the next), so time-only terms are computed once per step for the block. Lane i
/// writes *results[i], or errors[i] when it throws; results equal run_fixed_step's lane by lane.
void run_fixed_step_block(const Layout& L, const std::vector<const double*>& ics,
                          const SimOptions& opt, bool implicit, SimResult* const* results,
                          std::exception_ptr* errors);

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace uchosma::sim_detail
