// Shared parts of the simulation engines: layout, law evaluation, metrics, trajectory recording
// (engine.hpp).
#include "sim/engine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/saturation.hpp"
#include "sim/vector/vector_engine.hpp"
#include "uchosma/expr/expression.hpp"
#include "uchosma/plants/lumped_rate.hpp"

namespace uchosma::sim_detail {

// ---- layout -----------------------------------------------------------------------------------
Layout make_layout(const ClosedLoop& loop, const SimOptions& opt) {
  if (!loop.plant) throw std::invalid_argument("ClosedLoop.plant is null");
  Layout L;
  L.plant = loop.plant.get();
  L.nx = L.plant->state_dim();
  L.nu = L.plant->input_dim();
  const std::vector<LoopInfo> infos = L.plant->loops();
  L.nloops = static_cast<int>(infos.size());
  if (loop.controllers.size() != infos.size())
    throw std::invalid_argument("ClosedLoop has " + std::to_string(loop.controllers.size()) +
                                " controllers for a plant with " + std::to_string(infos.size()) +
                                " loops");
  for (int l = 0; l < L.nloops; ++l) {
    const Controller* c = loop.controllers[static_cast<std::size_t>(l)].get();
    if (!c) throw std::invalid_argument("ClosedLoop.controllers[" + std::to_string(l) + "] is null");
    if (c->order() != infos[l].order)
      throw std::invalid_argument("controller " + std::string(c->kind()) + " has order " +
                                  std::to_string(c->order()) + " for loop '" + infos[l].name +
                                  "' of order " + std::to_string(infos[l].order));
    LoopSlot s;
    s.controller = c;
    s.order = infos[l].order;
    s.e_offset = L.ne;
    s.z_offset = L.nz;
    s.z_dim = c->internal_dim();
    s.aug = c->augmented_dim();
    s.split = c->super_twisting();
    s.has_estimate = s.split != nullptr;
    if (s.split) {
      if (s.split->sigma_state < 0 || s.split->sigma_state >= s.order || s.split->v_index < 0 ||
          s.split->v_index >= s.z_dim || s.split->integral_index >= s.z_dim)
        throw std::invalid_argument("controller " + std::string(c->kind()) +
                                    ": super_twisting() indices out of range");
      s.sigma_e = s.e_offset + s.split->sigma_state;
      s.integral_z = s.split->integral_index >= 0 ? s.z_offset + s.split->integral_index : -1;
      s.v_z = s.z_offset + s.split->v_index;
    }
    if (s.aug != 0 && (s.aug != 1 || !s.split || s.order != 1))
      throw std::invalid_argument("controller " + std::string(c->kind()) +
                                  ": augmented_dim() needs a first-order super-twisting loop");
    L.ne += s.order;
    L.nz += s.z_dim;
    L.n_aug += s.aug;
    L.loops.push_back(s);
  }
  if (L.ne != L.plant->chain_dim())
    throw std::invalid_argument("plant chain_dim() disagrees with its loops()");
  std::vector<char> measured(static_cast<std::size_t>(L.nloops), opt.measured_loops.empty() ? 1 : 0);
  for (int l : opt.measured_loops) {
    if (l < 0 || l >= L.nloops)
      throw std::invalid_argument("SimOptions.measured_loops: loop index " + std::to_string(l) +
                                  " out of range (the plant has " + std::to_string(L.nloops) + " loops)");
    measured[static_cast<std::size_t>(l)] = 1;
  }
  L.measure_all = std::find(measured.begin(), measured.end(), 0) == measured.end();
  if (!L.measure_all) {
    if (L.nu != L.nloops)
      throw std::invalid_argument("SimOptions.measured_loops: the plant has " + std::to_string(L.nu) +
                                  " inputs for " + std::to_string(L.nloops) +
                                  " loops; measuring some loops needs one input per loop");
    L.loop_measured = measured;
    L.err_measured.assign(static_cast<std::size_t>(L.n_err()), 0);
    int a = L.ne;
    for (int l = 0; l < L.nloops; ++l) {
      const LoopSlot& s = L.loops[static_cast<std::size_t>(l)];
      for (int i = 0; i < s.order; ++i) L.err_measured[static_cast<std::size_t>(s.e_offset + i)] = measured[l];
      if (s.aug == 1) L.err_measured[static_cast<std::size_t>(a++)] = measured[l];
    }
  }
  L.need_disturbance = opt.disturbance_metrics || opt.record_trajectory || L.n_aug > 0;
  L.track_rate = opt.lumped_rate && L.plant->has_lumped_rate() && L.nloops == 1;
  L.track_bounds = opt.state_bounds;
  L.vector = resolve_vector_models(L, opt);
  return L;
}

void initial_state(const Layout& L, const double* ic, double* x, double* z) {
  std::vector<double> e(ic, ic + L.ne);
  int a = L.ne;  // where the super-twisting coordinates start in ic
  if (L.plant->physical_initial_conditions()) {
    std::copy(ic, ic + L.nx, x);
    L.plant->chain_from_state(0.0, x, e.data());
    a = L.nx;
  } else {
    L.plant->state_from_chain(0.0, ic, x);
  }
  for (const LoopSlot& s : L.loops) s.controller->initial_internal(e.data() + s.e_offset, z + s.z_offset);
  if (L.n_aug == 0) return;
  // v(0) = z2(0) − F(0) on first-order super-twisting loops (paper eq. 5: z2 = v + F).
  std::vector<double> vchain(L.nloops), dz(L.nz), sigma(L.nloops), u0(L.nloops), F(L.nloops);
  evaluate_laws(L, e.data(), z, vchain.data(), dz.data(), sigma.data(), u0.data());
  L.plant->lumped_disturbance(0.0, x, vchain.data(), F.data());
  for (int l = 0; l < L.nloops; ++l) {
    const LoopSlot& s = L.loops[l];
    if (s.aug == 1) z[s.v_z] = ic[a++] - F[l];
  }
}

void evaluate_laws(const Layout& L, const double* e, const double* z, double* vchain, double* dz,
                   double* sigma, double* u0) {
  for (int l = 0; l < L.nloops; ++l) {
    const LoopSlot& s = L.loops[l];
    s.controller->evaluate(e + s.e_offset, z + s.z_offset, &vchain[l], dz + s.z_offset, &sigma[l],
                           &u0[l]);
  }
}

void disturbance_from_flow(const Layout& L, double t, const double* x, const double* dx,
                           const double* vchain, double* de, double* F) {
  L.plant->chain_rate(t, x, dx, de);
  for (int l = 0; l < L.nloops; ++l) {
    const LoopSlot& s = L.loops[l];
    F[l] = de[s.e_offset + s.order - 1] - vchain[l];
  }
}

void settling_coordinates(const Layout& L, const double* e, const double* z, const double* F,
                          double* err) {
  for (int i = 0; i < L.ne; ++i) err[i] = e[i];
  int a = L.ne;
  for (int l = 0; l < L.nloops; ++l)
    if (L.loops[l].aug == 1) err[a++] = z[L.loops[l].v_z] + F[l];
  if (!L.measure_all)
    for (int i = 0; i < L.n_err(); ++i)
      if (!L.err_measured[static_cast<std::size_t>(i)]) err[i] = 0.0;
}

void sliding_errors(const Layout& L, const double* sigma, const double* z, const double* F,
                    double* sigma_abs, double* dist_err) {
  *sigma_abs = 0.0;
  *dist_err = 0.0;
  for (int l = 0; l < L.nloops; ++l) {
    const LoopSlot& s = L.loops[l];
    if (!s.split || (!L.measure_all && !L.loop_measured[static_cast<std::size_t>(l)])) continue;
    *sigma_abs = std::max(*sigma_abs, std::abs(sigma[l]));
    if (L.need_disturbance) {
      const std::optional<double> est = s.controller->disturbance_estimate(z + s.z_offset);
      if (est) *dist_err = std::max(*dist_err, std::abs(*est - F[l]));
    }
  }
}

void saturate(const std::vector<double>& u_limit, int nu, double* u) {
  const int m = std::min<int>(nu, static_cast<int>(u_limit.size()));
  for (int j = 0; j < m; ++j)
    u[j] = saturate_input(u[j], u_limit[j]);
}

bool state_ok(const Layout& L, const double* x, const double* z, const double* u, double limit,
              std::string* why) {
  for (int i = 0; i < L.nx; ++i) {
    if (!std::isfinite(x[i])) {
      *why = "state x" + std::to_string(i + 1) + " is not finite";
      return false;
    }
    if (std::abs(x[i]) > limit) {
      *why = "|x" + std::to_string(i + 1) + "| = " + std::to_string(std::abs(x[i])) +
             " exceeds the divergence limit " + std::to_string(limit);
      return false;
    }
  }
  for (int j = 0; j < L.nz; ++j)
    if (!std::isfinite(z[j])) {
      *why = "controller internal state z" + std::to_string(j + 1) + " is not finite";
      return false;
    }
  for (int j = 0; j < L.nu; ++j)
    if (!std::isfinite(u[j])) {
      *why = "actuator input u" + std::to_string(j + 1) + " is not finite";
      return false;
    }
  return true;
}

void stop_failed_run(const Layout& L, double t, const double* x, const double* z, const double* u,
                     double limit, SimResult* r) {
  std::string why;
  state_ok(L, x, z, u, limit, &why);
  // Only a non-finite input from a finite state can be the input map's fault.
  bool input_finite = true, state_finite = true;
  for (int j = 0; j < L.nu; ++j) input_finite = input_finite && std::isfinite(u[j]);
  for (int i = 0; i < L.nx; ++i) state_finite = state_finite && std::isfinite(x[i]);
  const std::string singular = input_finite || !state_finite ? std::string() : L.plant->singular_input_map(t, x);
  r->status = singular.empty() ? SimStatus::diverged : SimStatus::singular_input;
  r->message = singular.empty() ? "diverged at t = " + std::to_string(t) + ": " + why
                                : "stopped at t = " + std::to_string(t) + ": " + why + ": " + singular;
}

// ---- metrics ----------------------------------------------------------------------------------
MetricsAccumulator::MetricsAccumulator(double eps, double dwell, int n_err, int nu,
                                       std::vector<char> u_measured)
    : eps_(eps), dwell_(dwell), n_err_(n_err), nu_(nu), u_prev_(static_cast<std::size_t>(nu), 0.0),
      u_measured_(std::move(u_measured)) {}

void MetricsAccumulator::observe(double t, double h, const double* err, const double* u,
                                 double sigma_abs, double dist_err) {
  observe_metrics(m_, true, t, h, eps_, err, n_err_, u, u_prev_.data(), nu_,
                  u_measured_.empty() ? nullptr : u_measured_.data(), have_prev_, sigma_abs, dist_err);
  have_prev_ = true;
}

void MetricsAccumulator::finish(SimResult* r, bool reached_end) const {
  MetricSums m;
  m.last_inside = m_.last_inside != 0.0;
  m.candidate_ts = m_.candidate_ts;
  m.sup_sigma = m_.sup_sigma;
  m.sup_dist = m_.sup_dist;
  m.peak_u = m_.peak_u;
  m.tv = m_.tv;
  m.iu2 = m_.iu2;
  m.itae = m_.itae;
  finish_metrics(m, r, reached_end, dwell_);
}

void finish_metrics(const MetricSums& m, SimResult* r, bool reached_end, double dwell) {
  r->peak_u = m.peak_u;
  r->total_variation = m.tv;
  r->integral_u2 = m.iu2;
  r->itae = m.itae;
  r->settling_time.reset();
  r->entered_at.reset();
  r->sup_sigma_after_settling = 0.0;
  r->disturbance_error_after_settling = 0.0;
  if (!reached_end) return;
  const bool confirmed = dwell_confirmed(m.candidate_ts, r->t_end, dwell);
  if (m.last_inside && !confirmed) {
    r->status = SimStatus::not_settled;
    r->entered_at = m.candidate_ts;
  } else if (m.last_inside) {
    r->status = SimStatus::settled;
    r->settling_time = m.candidate_ts;
    r->sup_sigma_after_settling = m.sup_sigma;
    r->disturbance_error_after_settling = m.sup_dist;
  } else {
    r->status = SimStatus::not_settled;
  }
}

// ---- trajectory -------------------------------------------------------------------------------
TrajectoryRecorder::TrajectoryRecorder(const Layout& L, const SimOptions& opt, double h)
    : L_(&L), active_(opt.record_trajectory) {
  if (active_ && opt.output_rate > 0.0)
    stride_ = std::max<long long>(1, std::llround(1.0 / (opt.output_rate * h)));
}

void TrajectoryRecorder::record(double t, const double* e, const double* x, const double* u,
                                const double* sigma, const double* F, const double* z) {
  if (!active_ || t == last_t_) return;
  last_t_ = t;
  const Layout& L = *L_;
  traj_.t.push_back(t);
  traj_.e.emplace_back(e, e + L.ne);
  traj_.x.emplace_back(x, x + L.nx);
  traj_.u.emplace_back(u, u + L.nu);
  traj_.sigma.emplace_back(sigma, sigma + L.nloops);
  traj_.disturbance.emplace_back(F, F + L.nloops);
  std::vector<double> est(static_cast<std::size_t>(L.nloops), kNaN);
  for (int l = 0; l < L.nloops; ++l) {
    const LoopSlot& s = L.loops[l];
    if (s.has_estimate) {
      const std::optional<double> d = s.controller->disturbance_estimate(z + s.z_offset);
      est[l] = d.value_or(kNaN);
    }
  }
  traj_.disturbance_estimate.push_back(std::move(est));
}

void TrajectoryRecorder::finish(SimResult* r) {
  if (active_) r->trajectory = std::move(traj_);
}

void prepare_time_tables(const Plant& plant, const TimeGrid& grid) {
  for (const Expression* e : plant.time_expressions()) e->time_table(grid);
  if (plant.lumped_rate_time_only()) plant.lumped_rate_slot().form->dt.time_table(grid);
}

}  // namespace uchosma::sim_detail
