// Fixed-step engines on the whole closed loop (docs/theory.md §11):
//   euler     explicit Euler on (x, z): x += h F(t, x, u(e, z)), z += h z'(e, z);
//   implicit  the super-twisting part of every loop that has one updated implicitly, the rest
//             explicit. With σ_k = e_n − I (or e_1 when there is no I), the lumped disturbance
//             F_k = e_n' − v_chain along the flow with the explicit chain input (unit input gain,
//             exact for chain plants), and w = σ_k + h (v_k + F_k):
//                 σ_{k+1} + h λ1 φ1(σ_{k+1}) + h² λ2 φ2(σ_{k+1}) = w,
//                 v_{k+1} = v_k − h λ2 φ2(σ_{k+1}),   I_{k+1} = I_k + h u0(e_k),
//             solved by the controller's implicit_step (controllers/implicit_super_twisting.hpp),
//             and the chain input u0 + (−λ1 φ1(σ_{k+1}) + v_{k+1}) applied to the plant (explicit
//             Euler for x). At σ_{k+1} = 0 the set-valued φ2 takes the selection that makes the
//             equation hold, v_{k+1} = v_k − w/h, written algebraically as −σ_k/h − F_k: the
//             rounded v_k − w/h leaves a residue of order ulp(v_k)/h that puts the state a
//             subnormal-sized step off the sliding set instead of on it. This predicts
//             σ_{k+1} = 0 exactly while |Ḟ| < λ2 μ1²/2 (what σ = e_n − I then is after the plant's
//             Euler step: rounding, or its O(h²) consistency error with a reference,
//             docs/theory.md §11), and the implicit positive-degree terms keep it stable for
//             huge σ. The last grid point's control (nothing is advanced from it)
//             is the implicit one of a step of the last step's size, as at every other point.
//
// One trajectory is a FixedStepLane. The batch engine runs a block of lanes in lockstep (grid
// point k of every lane, then k + 1), so time-only terms — r(t), r'(t), d(t) through
// Expression's per-thread (t, value) cache — are read once per step for the whole block, from
// their table on the grid (prepare_time_tables: evaluated once for every run on the grid).
// Each lane performs exactly the operations of a lone run, so results do not depend on blocking.
// A closed loop whose plant and law have lane models goes to the vector engine instead
// (sim/vector/vector_engine.hpp), for lone runs as for blocks.
#include <algorithm>
#include <cmath>
#include <exception>
#include <vector>

#include "sim/engine.hpp"
#include "sim/vector/vector_engine.hpp"

namespace uchosma::sim_detail {

namespace {

class FixedStepLane {
 public:
  FixedStepLane(const FixedStepLane&) = delete;  // the state pointers point into buf_
  FixedStepLane& operator=(const FixedStepLane&) = delete;
  FixedStepLane(FixedStepLane&&) = default;  // moving buf_ keeps its heap block
  FixedStepLane& operator=(FixedStepLane&&) = delete;
  FixedStepLane(const Layout& L, const SimOptions& opt, const TimeGrid& grid, bool implicit)
      : L_(L), opt_(opt), grid_(grid), metrics_(opt.eps, opt.effective_dwell(), L.n_err(), L.nu, L.loop_measured), rec_(L, opt, grid.h), rate_(L), bounds_(L, opt) {
    bool any_split = false;
    for (const LoopSlot& s : L.loops) any_split = any_split || s.split != nullptr;
    implicit_ = implicit && any_split;
    // One buffer for every per-lane vector: no allocation in the step loop.
    const int nl = L.nloops;
    buf_.assign(static_cast<std::size_t>(2 * L.nx + 3 * L.nz + 2 * L.ne + 4 * nl + L.nu +
                                          L.n_err() + (implicit_ ? L.nu + L.nx : 0)),
                0.0);
    double* p = buf_.data();
    auto take = [&p](int n) {
      double* q = p;
      p += n;
      return q;
    };
    x_ = take(L.nx);
    dx_ = take(L.nx);
    z_ = take(L.nz);
    dz_ = take(L.nz);
    znext_ = take(L.nz);
    e_ = take(L.ne);
    de_ = take(L.ne);
    vchain_ = take(nl);
    sigma_ = take(nl);
    u0_ = take(nl);
    F_ = take(nl);
    u_ = take(L.nu);
    err_ = take(L.n_err());
    if (implicit_) {
      u_ex_ = take(L.nu);
      dx_ex_ = take(L.nx);
    }
  }

  /// Initial state from the initial condition (throws PlantDomainError when unreachable).
  void start(const double* ic) { initial_state(L_, ic, x_, z_); }

  /// Grid point k: observes it and, unless it is the last, advances to k + 1. Returns false
  /// once the run has ended (reached T, diverged or spent its step budget).
  bool step(long long k) {
    const Plant& plant = *L_.plant;
    const double t = grid_.t(k);
    const double h = k < grid_.K ? grid_.step(k) : 0.0;
    plant.chain_from_state(t, x_, e_);
    evaluate_laws(L_, e_, z_, vchain_, dz_, sigma_, u0_);
    // The last grid point (h = 0) takes its control from the implicit solve with the step that
    // led to it, like every other point, not from the explicit law (peak |u|, total variation).
    if (implicit_) implicit_update(t, k < grid_.K ? h : grid_.step(grid_.K - 1));
    for (int j = 0; j < L_.nu; ++j) u_[j] = 0.0;
    plant.actuator_from_chain(t, x_, vchain_, u_);
    saturate(opt_.settings.u_limit, L_.nu, u_);
    if (!finite_and_bounded()) {
      stop_failed_run(L_, t, x_, z_, u_, opt_.divergence_limit, &r_);
      return end(k, false);
    }
    plant.rhs(t, x_, u_, dx_);
    if (L_.need_disturbance && !implicit_) disturbance_from_flow(L_, t, x_, dx_, vchain_, de_, F_);
    if (rate_.active()) {
      double dF = 0.0;
      plant.lumped_rate(t, x_, dx_, &dF);
      rate_.observe(t, x_, dF);
    }
    if (bounds_.active()) bounds_.observe(t, x_);

    settling_coordinates(L_, e_, z_, F_, err_);
    double sigma_abs = 0.0, dist_err = 0.0;
    sliding_errors(L_, sigma_, z_, F_, &sigma_abs, &dist_err);
    metrics_.observe(t, h, err_, u_, sigma_abs, dist_err);
    const bool last = k == grid_.K || (opt_.stop_once_settled && metrics_.stops_at(t));
    if (rec_.wants(k) || last) rec_.record(t, e_, x_, u_, sigma_, F_, z_);

    if (last) return end(k, true);
    if (k >= opt_.settings.max_steps) {
      r_.status = SimStatus::work_limit;
      r_.message = "work limit of " + std::to_string(opt_.settings.max_steps) +
                   " steps reached at t = " + std::to_string(t);
      return end(k, false);
    }
    for (int i = 0; i < L_.nx; ++i) x_[i] += h * dx_[i];
    if (implicit_) {
      std::swap(z_, znext_);
    } else {
      for (int j = 0; j < L_.nz; ++j) z_[j] += h * dz_[j];
    }
    return true;
  }

  SimResult finish() {
    metrics_.finish(&r_, reached_end_);
    rec_.finish(&r_);
    rate_.finish(&r_);
    bounds_.finish(&r_);
    return std::move(r_);
  }

 private:
  // Lumped disturbance along the flow with the explicit chain input, then the implicit solve of
  // every super-twisting part (see the file comment).
  void implicit_update(double t, double h) {
    const Plant& plant = *L_.plant;
    plant.actuator_from_chain(t, x_, vchain_, u_ex_);
    saturate(opt_.settings.u_limit, L_.nu, u_ex_);
    plant.rhs(t, x_, u_ex_, dx_ex_);
    disturbance_from_flow(L_, t, x_, dx_ex_, vchain_, de_, F_);
    for (int j = 0; j < L_.nz; ++j) znext_[j] = z_[j] + h * dz_[j];
    if (!(h > 0.0)) return;
    for (int l = 0; l < L_.nloops; ++l) {
      const LoopSlot& s = L_.loops[l];
      if (s.split)
        s.controller->implicit_step(h, z_ + s.z_offset, u0_[l], sigma_[l], F_[l], &vchain_[l],
                                    znext_ + s.z_offset);
    }
  }

  // The cheap test of state_ok (no message): finite x, z, u and max |x| ≤ the limit.
  bool finite_and_bounded() const {
    const double limit = opt_.divergence_limit;
    for (int i = 0; i < L_.nx; ++i)
      if (!(std::abs(x_[i]) <= limit)) return false;
    for (int j = 0; j < L_.nz; ++j)
      if (!std::isfinite(z_[j])) return false;
    for (int j = 0; j < L_.nu; ++j)
      if (!std::isfinite(u_[j])) return false;
    return true;
  }

  bool end(long long k, bool reached_end) {
    reached_end_ = reached_end;
    r_.steps = k;
    r_.t_end = grid_.t(k);
    return false;
  }

  const Layout& L_;
  const SimOptions& opt_;
  const TimeGrid& grid_;
  bool implicit_ = false;
  std::vector<double> buf_;
  double *x_, *dx_, *z_, *dz_, *znext_, *e_, *de_, *vchain_, *sigma_, *u0_, *F_, *u_, *err_;
  double* u_ex_ = nullptr;
  double* dx_ex_ = nullptr;
  MetricsAccumulator metrics_;
  TrajectoryRecorder rec_;
  RateTracker rate_;
  BoundsTracker bounds_;
  SimResult r_;
  bool reached_end_ = false;
};

}  // namespace

SimResult run_fixed_step(const Layout& L, const std::vector<double>& ic, const SimOptions& opt,
                         bool implicit) {
  if (vector_engine_applies(L)) return run_vector_lone(L, ic, opt, implicit);
  const TimeGrid grid(opt.horizon, opt.settings.step);
  prepare_time_tables(*L.plant, grid);
  FixedStepLane lane(L, opt, grid, implicit);
  lane.start(ic.data());
  for (long long k = 0; lane.step(k); ++k) {
  }
  return lane.finish();
}

void run_fixed_step_block(const Layout& L, const std::vector<const double*>& ics,
                          const SimOptions& opt, bool implicit, SimResult* const* results,
                          std::exception_ptr* errors) {
  if (vector_engine_applies(L)) {
    run_vector_block(L, ics, opt, implicit, results, errors);
    return;
  }
  const std::size_t n = ics.size();
  if (opt.settings.method == SimulationMethod::sampled) {  // a block the vector engine does not run
    for (std::size_t i = 0; i < n; ++i) {
      try {
        *results[i] = run_sampled(L, std::vector<double>(ics[i], ics[i] + L.ic_dim()), opt);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
    return;
  }
  const TimeGrid grid(opt.horizon, opt.settings.step);
  prepare_time_tables(*L.plant, grid);
  std::vector<FixedStepLane> lanes;
  lanes.reserve(n);
  std::vector<std::size_t> active;  // lanes still running, in job order
  for (std::size_t i = 0; i < n; ++i) {
    lanes.emplace_back(L, opt, grid, implicit);
    try {
      lanes[i].start(ics[i]);
      active.push_back(i);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  }
  // A lane that has ended does no more work; the others go on in lockstep.
  for (long long k = 0; !active.empty(); ++k) {
    std::size_t kept = 0;
    for (std::size_t a = 0; a < active.size(); ++a) {
      const std::size_t i = active[a];
      bool running = false;
      try {
        running = lanes[i].step(k);
        if (!running) *results[i] = lanes[i].finish();
      } catch (...) {
        errors[i] = std::current_exception();
      }
      if (running) active[kept++] = i;
    }
    active.resize(kept);
  }
}

}  // namespace uchosma::sim_detail
