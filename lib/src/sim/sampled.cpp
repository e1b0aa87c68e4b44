// `sampled` engine (docs/theory.md §11): the controller runs every Ts = sample_period on the
// measured chain coordinates (e_1 of each loop optionally quantised to 2π / encoder_counts), its
// output is held (zero-order hold, after saturation to ±u_limit), its internal state advances by
// one explicit step of Ts, as on a real-time target. Between samples the plant is smooth:
//   - chain plants whose x_n' depends on (t, u) only (constant f, g; d = d(t)) are propagated
//     exactly: x_i(t+τ) = Σ_{m=0}^{n−i} x_{i+m} τ^m/m! + ∫_0^τ (τ−s)^{n−i}/(n−i)! x_n'(t+s) ds,
//     the integral by 5-point Gauss–Legendre quadrature (exact for polynomial d up to degree 9);
//   - every other plant by classical Runge–Kutta (RK4) in equal substeps of at most `step`
//     ([simulation] plant_integrator = "rk4", the default): the input is constant between samples
//     and the substeps end on them, so the plant's right-hand side is smooth over every substep
//     and the method keeps its order 4;
//   - or, as an independent check (plant_integrator = "cvode"), with CVODE (Adams, fixed-point
//     iteration), its memory created once per trajectory and reinitialised (CVodeReInit) at each
//     sample, where the input jumps: adaptive, but every restart begins with tiny steps, which
//     made it 5–14× the cost of RK4 at step = 10⁻⁴ (bench/README.md, "engines_table").
// Metrics are taken on the grid of `step` inside each sample period when step divides Ts (else
// at the samples only), with the true (unquantised) chain coordinates. RK4 and the closed form
// are sim/sampled_steps.hpp, which the vector engine runs on lanes (vector/vector_engine.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "sim/engine.hpp"
#include "sim/sampled_steps.hpp"
#include "sim/sundials.hpp"
#include "sim/vector/vector_engine.hpp"
#include "uchosma/plants/chain.hpp"

namespace uchosma::sim_detail {
namespace {

// x_n' independent of x (so the chain can be propagated in closed form between samples).
bool exactly_integrable(const Plant& plant) {
  const auto* chain = dynamic_cast<const ChainPlant*>(&plant);
  return chain != nullptr && chain->rate_independent_of_state();
}

/// Propagates a chain plant over [t0, t1] with the input held, in closed form.
class ExactChainPropagator {
 public:
  explicit ExactChainPropagator(const Plant& plant)
      : plant_(plant), n_(plant.state_dim()), dx_(n_), tmp_(n_) {}

  void advance(double t0, double t1, double* x, const double* u) {
    const double tau = t1 - t0;
    std::array<double, 5> s{}, a{};
    exact_chain_nodes(tau, s.data());
    for (int q = 0; q < 5; ++q) {
      plant_.rhs(t0 + s[q], x, u, dx_.data());
      a[q] = dx_[n_ - 1];
    }
    exact_chain_advance(n_, tau, s.data(), a.data(), x, tmp_.data());
  }

 private:
  const Plant& plant_;
  int n_;
  std::vector<double> dx_, tmp_;
};

/// Classical RK4 over [t0, t1] with the input held, in m = ⌈(t1 − t0)/step⌉ equal substeps. A
/// non-finite derivative makes the state non-finite, which the engine reports as diverged.
class Rk4Propagator {
 public:
  Rk4Propagator(const Plant& plant, double step)
      : plant_(plant), n_(plant.state_dim()), step_(step), k1_(n_), k2_(n_), k3_(n_), k4_(n_), y_(n_) {}

  void advance(double t0, double t1, double* x, const double* u) {
    const double span = t1 - t0;
    const long long m = rk4_substeps(span, step_);
    const double h = span / static_cast<double>(m);
    for (long long s = 0; s < m; ++s) {
      const double t = t0 + static_cast<double>(s) * h;
      plant_.rhs(t, x, u, k1_.data());
      rk4_substep(n_, t, h, x, k1_.data(), k2_.data(), k3_.data(), k4_.data(), y_.data(),
                  [&](int, double ts, const double* y, double* k) { plant_.rhs(ts, y, u, k); });
    }
  }

 private:
  const Plant& plant_;
  int n_;
  double step_;
  std::vector<double> k1_, k2_, k3_, k4_, y_;
};

struct RhsData {
  const Plant* plant = nullptr;
  const double* u = nullptr;
  int n = 0;
  std::exception_ptr error;
};

// No C++ exception may cross this C callback: store it, stop CVODE (−1), rethrow after.
int plant_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<RhsData*>(user);
  try {
    const double* yy = N_VGetArrayPointer(y);
    double* dy = N_VGetArrayPointer(ydot);
    d->plant->rhs(t, yy, d->u, dy);
    for (int i = 0; i < d->n; ++i)
      if (!std::isfinite(dy[i])) return 1;  // recoverable: CVODE retries with a smaller step
    return 0;
  } catch (...) {
    d->error = std::current_exception();
    return -1;
  }
}

void capture_error(int /*code*/, const char* module, const char* function, char* msg, void* data) {
  try {
    *static_cast<std::string*>(data) = std::string(module) + " " + function + ": " + msg;
  } catch (...) {
  }
}

/// CVODE between samples; memory created once, reinitialised at every sample.
class CvodeIntegrator {
 public:
  CvodeIntegrator(const Plant& plant, double rtol, double atol)
      : n_(plant.state_dim()), y_(n_, ctx_.get()), nls_(y_.get(), ctx_.get()),
        mem_(CV_ADAMS, ctx_.get()) {
    data_.plant = &plant;
    data_.n = n_;
    for (int i = 0; i < n_; ++i) y_.data()[i] = 0.0;
    check_sundials(CVodeInit(mem_.get(), plant_rhs, 0.0, y_.get()), "CVodeInit");
    check_sundials(CVodeSStolerances(mem_.get(), rtol, atol), "CVodeSStolerances");
    check_sundials(CVodeSetUserData(mem_.get(), &data_), "CVodeSetUserData");
    check_sundials(CVodeSetNonlinearSolver(mem_.get(), nls_.get()), "CVodeSetNonlinearSolver");
    check_sundials(CVodeSetErrHandlerFn(mem_.get(), capture_error, &last_error_),
                   "CVodeSetErrHandlerFn");
    check_sundials(CVodeSetMaxNumSteps(mem_.get(), 100000), "CVodeSetMaxNumSteps");
  }

  /// New sample: state x at t0, input u held until t_stop.
  void restart(double t0, double t_stop, const double* x, const double* u) {
    data_.u = u;
    for (int i = 0; i < n_; ++i) y_.data()[i] = x[i];
    check_sundials(CVodeReInit(mem_.get(), t0, y_.get()), "CVodeReInit");
    check_sundials(CVodeSetStopTime(mem_.get(), t_stop), "CVodeSetStopTime");
  }

  /// Integrates to t1 (≤ t_stop); false with a message when CVODE fails (the trajectory is then
  /// reported as diverged). Rethrows an exception raised by the plant inside the callback.
  bool advance(double t1, double* x, std::string* why) {
    sunrealtype tret = 0.0;
    const int flag = CVode(mem_.get(), t1, y_.get(), &tret, CV_NORMAL);
    if (data_.error) {
      std::exception_ptr e = data_.error;
      data_.error = nullptr;
      std::rethrow_exception(e);
    }
    if (flag < 0) {
      char* name = CVodeGetReturnFlagName(flag);
      *why = std::string("CVode failed (") + (name ? name : "?") + ")" +
             (last_error_.empty() ? "" : ": " + last_error_);
      free(name);
      return false;
    }
    for (int i = 0; i < n_; ++i) x[i] = y_.data()[i];
    return true;
  }

 private:
  int n_;
  SunContext ctx_;
  SerialVector y_;
  FixedPointSolver nls_;
  CvodeMemory mem_;  // destroyed first (members are destroyed in reverse order)
  RhsData data_;
  std::string last_error_;
};

}  // namespace

void exact_chain_nodes(double tau, double* s) {
  for (int q = 0; q < 5; ++q) s[q] = 0.5 * tau * (kGaussLegendreNode[q] + 1.0);
}

SampledGrid sampled_grid(const SimOptions& opt) {
  const double Ts = opt.settings.sample_period;
  long long sub = 1;
  if (opt.settings.step < Ts) {
    const long long m = std::llround(Ts / opt.settings.step);
    if (m >= 1 && std::abs(static_cast<double>(m) * opt.settings.step - Ts) <= 1e-9 * Ts) sub = m;
  }
  return {sub, TimeGrid(opt.horizon, Ts / static_cast<double>(sub))};
}

long long rk4_substeps(double span, double step) {
  return std::max(1LL, static_cast<long long>(std::ceil(span / step * (1.0 - 1e-12))));
}

bool sampled_exactly_integrable(const Layout& L, const SimOptions& opt) {
  return !opt.force_ode_solver && exactly_integrable(*L.plant);
}

SimResult run_sampled(const Layout& L, const std::vector<double>& ic, const SimOptions& opt) {
  if (vector_engine_applies(L)) return run_vector_lone(L, ic, opt, false);  // RK4 on lanes: the same steps
  const Plant& plant = *L.plant;
  const SampledGrid sg = sampled_grid(opt);
  const long long sub = sg.sub;
  const TimeGrid& grid = sg.grid;
  prepare_time_tables(plant, grid);  // read at the grid points (the RK4 substeps evaluate directly)
  const int nl = L.nloops;
  std::vector<double> x(L.nx), z(L.nz), znext(L.nz), e(L.ne), em(L.ne), de(L.ne), vchain(nl),
      dz(L.nz), sigma_c(nl), sigma(nl), u0(nl), u(L.nu), dx(L.nx), F(nl, 0.0), err(L.n_err());
  initial_state(L, ic.data(), x.data(), z.data());

  const bool exact = sampled_exactly_integrable(L, opt);
  std::unique_ptr<ExactChainPropagator> prop;
  std::unique_ptr<Rk4Propagator> rk4;
  std::unique_ptr<CvodeIntegrator> ode;
  if (exact) prop = std::make_unique<ExactChainPropagator>(plant);
  else if (opt.settings.plant_integrator == PlantIntegrator::rk4)
    rk4 = std::make_unique<Rk4Propagator>(plant, opt.settings.step);
  else ode = std::make_unique<CvodeIntegrator>(plant, opt.ode_rtol, opt.ode_atol);

  const std::vector<double>& counts = opt.settings.encoder_counts;
  MetricsAccumulator metrics(opt.eps, opt.effective_dwell(), L.n_err(), L.nu, L.loop_measured);
  TrajectoryRecorder rec(L, opt, grid.h);
  RateTracker rate(L);
  BoundsTracker bounds(L, opt);
  SimResult r;
  long long k = 0;
  bool reached_end = false;
  for (;; ++k) {
    const double t = grid.t(k);
    const double h = k < grid.K ? grid.step(k) : 0.0;
    plant.chain_from_state(t, x.data(), e.data());
    const bool sample = k % sub == 0;
    if (sample) {
      // The controller sees the (quantised) measurement.
      em = e;
      for (int l = 0; l < nl && l < static_cast<int>(counts.size()); ++l)
        if (counts[l] > 0.0) {
          const double q = 2.0 * std::numbers::pi / counts[l];
          double& e1 = em[L.loops[l].e_offset];
          e1 = q * std::nearbyint(e1 / q);
        }
      evaluate_laws(L, em.data(), z.data(), vchain.data(), dz.data(), sigma_c.data(), u0.data());
      for (int j = 0; j < L.nu; ++j) u[j] = 0.0;
      plant.actuator_from_chain(t, x.data(), vchain.data(), u.data());
      saturate(opt.settings.u_limit, L.nu, u.data());
      const double t_next = grid.t(std::min(k + sub, grid.K));
      for (int j = 0; j < L.nz; ++j) znext[j] = z[j] + (t_next - t) * dz[j];
      if (ode && k < grid.K) ode->restart(t, t_next, x.data(), u.data());
    }
    std::string why;
    if (!state_ok(L, x.data(), z.data(), u.data(), opt.divergence_limit, &why)) {
      stop_failed_run(L, t, x.data(), z.data(), u.data(), opt.divergence_limit, &r);
      break;
    }
    // σ of the true state with the controller's current I (equal to the controller's σ at the
    // samples without quantisation).
    for (int l = 0; l < nl; ++l) {
      const LoopSlot& s = L.loops[l];
      sigma[l] = s.split ? e[s.sigma_e] - (s.integral_z >= 0 ? z[s.integral_z] : 0.0) : kNaN;
    }
    if (L.need_disturbance || rate.active()) plant.rhs(t, x.data(), u.data(), dx.data());
    if (L.need_disturbance) disturbance_from_flow(L, t, x.data(), dx.data(), vchain.data(), de.data(), F.data());
    // The rate along the flow with the held input, the one the plant sees.
    if (rate.active()) {
      double dF = 0.0;
      plant.lumped_rate(t, x.data(), dx.data(), &dF);
      rate.observe(t, x.data(), dF);
    }
    if (bounds.active()) bounds.observe(t, x.data());
    settling_coordinates(L, e.data(), z.data(), F.data(), err.data());
    double sigma_abs = 0.0, dist_err = 0.0;
    sliding_errors(L, sigma.data(), z.data(), F.data(), &sigma_abs, &dist_err);
    metrics.observe(t, h, err.data(), u.data(), sigma_abs, dist_err);
    const bool last = k == grid.K || (opt.stop_once_settled && metrics.stops_at(t));
    if (rec.wants(k) || last)
      rec.record(t, e.data(), x.data(), u.data(), sigma.data(), F.data(), z.data());
    if (last) {
      reached_end = true;
      break;
    }
    if (k >= opt.settings.max_steps) {
      r.status = SimStatus::work_limit;
      r.message = "work limit of " + std::to_string(opt.settings.max_steps) +
                  " steps reached at t = " + std::to_string(t);
      break;
    }
    const double t1 = grid.t(k + 1);
    if (prop) {
      prop->advance(t, t1, x.data(), u.data());
    } else if (rk4) {
      rk4->advance(t, t1, x.data(), u.data());
    } else if (!ode->advance(t1, x.data(), &why)) {
      r.status = SimStatus::diverged;
      r.message = "at t = " + std::to_string(t) + ": " + why;
      ++k;
      break;
    }
    if ((k + 1) % sub == 0 || k + 1 == grid.K) z.swap(znext);
  }
  r.engine = SimEngine::sampled;
  r.steps = k;
  r.t_end = grid.t(k);
  metrics.finish(&r, reached_end);
  rec.finish(&r);
  rate.finish(&r);
  bounds.finish(&r);
  return r;
}

}  // namespace uchosma::sim_detail
