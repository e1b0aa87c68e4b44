#include "uchosma_verify/lemma1_test.hpp"

#include <fmt/format.h>
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "uchosma/controllers/implicit_super_twisting.hpp"
#include "uchosma/math/signed_power.hpp"
#include "uchosma/theory/conditions.hpp"
#include "uchosma/sim/cluster.hpp"

namespace uchosma::verifier {

std::string_view to_string(Perturbation p) {
  switch (p) {
    case Perturbation::zero: return "zero";
    case Perturbation::plus: return "+Delta";
    case Perturbation::minus: return "-Delta";
    case Perturbation::sign_sigma_rate: return "Delta*sign(dsigma/dt)";
    case Perturbation::sign_xi: return "Delta*sign(Xi)";
    case Perturbation::sign_sigma: return "Delta*sign(sigma)";
    case Perturbation::minus_sign_sigma: return "-Delta*sign(sigma)";
  }
  return "?";
}

const std::vector<Perturbation>& all_perturbations() {
  static const std::vector<Perturbation> all = {
      Perturbation::zero,    Perturbation::plus,       Perturbation::minus,
      Perturbation::sign_sigma_rate, Perturbation::sign_xi, Perturbation::sign_sigma,
      Perturbation::minus_sign_sigma};
  return all;
}

SigmaRunOptions lemma1_time_scales(const SuperTwistingGains& g, SigmaRunOptions opt) {
  const double tmax = lemma1_tmax(g.lambda1, g.lambda2);
  const double scale = std::min(tmax, 1.0 / g.lambda1);
  if (opt.step <= 0.0) opt.step = std::clamp(scale / 500.0, 1e-6, 1e-3);
  if (opt.horizon <= 0.0) opt.horizon = std::max(20.0 * tmax, 10.0);
  if (opt.dwell <= 0.0) opt.dwell = std::max(0.02 * opt.horizon, 100.0 * opt.step);
  return opt;
}

namespace {

double perturbation_value(const SuperTwistingGains& g, Perturbation p, double Delta, double sigma,
                          double xi) {
  switch (p) {
    case Perturbation::zero: return 0.0;
    case Perturbation::plus: return Delta;
    case Perturbation::minus: return -Delta;
    case Perturbation::sign_sigma_rate: return Delta * sign(-g.lambda1 * phi1(g, sigma) + xi);
    case Perturbation::sign_xi: return Delta * sign(xi);
    case Perturbation::sign_sigma: return Delta * sign(sigma);
    case Perturbation::minus_sign_sigma: return -Delta * sign(sigma);
  }
  return 0.0;
}

}  // namespace

SigmaRun simulate_sigma_subsystem(const SuperTwistingGains& g, std::array<double, 2> z0,
                                  Perturbation p, const SigmaRunOptions& opt) {
  SigmaRun run;
  run.z0 = z0;
  run.perturbation = p;
  const double h = opt.step;
  const double a = h * g.lambda1, b = h * h * g.lambda2;
  const long long n_steps = static_cast<long long>(std::ceil(opt.horizon / h));
  const long long dwell_steps = std::max<long long>(1, static_cast<long long>(std::ceil(opt.dwell / h)));
  double sigma = z0[0], xi = z0[1];
  long long at_origin_since = (sigma == 0.0 && xi == 0.0) ? 0 : -1;
  long long k = 0;
  for (; k < n_steps; ++k) {
    if (at_origin_since >= 0 && k - at_origin_since >= dwell_steps) break;
    const double delta = perturbation_value(g, p, opt.Delta, sigma, xi);
    const double w = sigma + h * xi + h * h * delta;
    if (!std::isfinite(w)) break;
    const auto step = solve_implicit_super_twisting(g, a, b, w);
    // At z = 0 the selection b φ2 = w gives Ξ + hδ − w/h = −σ/h: written that way it is exactly 0
    // once σ is, instead of a rounding residue that never vanishes.
    xi = step.z == 0.0 ? -sigma / h : xi + h * delta - h * g.lambda2 * step.phi2;
    sigma = step.z;
    if (!std::isfinite(sigma) || !std::isfinite(xi)) break;
    if (sigma == 0.0 && xi == 0.0) {
      if (at_origin_since < 0) at_origin_since = k + 1;
    } else {
      at_origin_since = -1;
    }
  }
  run.steps = k;
  run.converged = at_origin_since >= 0 && k - at_origin_since >= dwell_steps;
  run.time = run.converged ? at_origin_since * h : opt.horizon;
  return run;
}

Lemma1Result test_lemma1(const SuperTwistingGains& g, const Lemma1Options& opt) {
  Lemma1Result res;
  res.tmax = lemma1_tmax(g.lambda1, g.lambda2);
  SigmaRunOptions run_opt = opt.run;
  run_opt.Delta = opt.Delta;
  run_opt = lemma1_time_scales(g, run_opt);
  res.run = run_opt;

  std::vector<double> radii = opt.radii;
  if (radii.empty()) {
    for (int e = -3; e <= 8; ++e) radii.push_back(std::pow(10.0, e));
  }
  const int dirs = std::max(1, opt.directions);
  const double lr_lo = std::log10(*std::min_element(radii.begin(), radii.end()));
  const double lr_hi = std::log10(*std::max_element(radii.begin(), radii.end()));
  const auto& perturbations = all_perturbations();

  // One independent task per perturbation: its grid scan, then an NLopt global search over
  // (direction, log10 radius) and a local polish from the best point. DIRECT-L and Sbplx are
  // deterministic and the tasks are merged in a fixed order, so the result does not depend on
  // the number of threads.
  struct Task {
    SigmaRun best;
    bool have = false;
    int grid_runs = 0, search_runs = 0, not_converged = 0;
    void keep(const SigmaRun& r) {
      if (!r.converged) ++not_converged;
      if (!have || r.time > best.time) {
        best = r;
        have = true;
      }
    }
  };
  std::vector<Task> tasks(perturbations.size());
  auto polar = [](const std::array<double, 2>& z) {
    double th = std::atan2(z[1], z[0]);
    if (th < 0) th += 2.0 * std::numbers::pi;
    return std::array<double, 2>{th, std::log10(std::max(std::hypot(z[0], z[1]), 1e-300))};
  };
  auto run_task = [&](std::size_t ti) {
    Task& task = tasks[ti];
    const Perturbation p = perturbations[ti];
    auto run_at = [&](double th, double R) {
      return simulate_sigma_subsystem(g, {R * std::cos(th), R * std::sin(th)}, p, run_opt);
    };
    for (double R : radii) {
      for (int d = 0; d < dirs; ++d) {
        task.keep(run_at(2.0 * std::numbers::pi * d / dirs, R));
        ++task.grid_runs;
      }
    }
    // A run that does not converge within the horizon already attains the largest time the
    // search can find: no search is needed, and a search that finds one stops there.
    if (opt.search_evaluations <= 0 || !(lr_hi > lr_lo) || !task.best.converged) return;
    auto objective = [&](const std::vector<double>& q) {
      const SigmaRun r = run_at(q[0], std::pow(10.0, q[1]));
      ++task.search_runs;
      task.keep(r);
      if (!r.converged) throw nlopt::forced_stop();
      return r.time;
    };
    using Obj = decltype(objective);
    auto trampoline = [](const std::vector<double>& q, std::vector<double>&, void* data) {
      return (*static_cast<Obj*>(data))(q);
    };
    for (nlopt::algorithm alg : {nlopt::GN_DIRECT_L, nlopt::LN_SBPLX}) {
      if (!task.best.converged) break;
      const auto start = polar(task.best.z0);  // the local polish starts from the best so far
      std::vector<double> q = {start[0], std::clamp(start[1], lr_lo, lr_hi)};
      nlopt::opt o(alg, 2);
      o.set_lower_bounds({0.0, lr_lo});
      o.set_upper_bounds({2.0 * std::numbers::pi, lr_hi});
      o.set_max_objective(trampoline, &objective);
      const bool global = alg == nlopt::GN_DIRECT_L;
      o.set_maxeval(global ? opt.search_evaluations : std::max(10, opt.search_evaluations / 4));
      if (!global) o.set_xtol_rel(1e-6);
      double value = 0.0;
      try {
        o.optimize(q, value);
      } catch (const std::exception&) {
        // NLopt reports round-off and similar stops as exceptions; every run it made is
        // already recorded by keep().
      }
    }
  };
  // over the ranks of an MPI run too (docs/cluster.md); Task is plain data, sent as bytes
  cluster::distributed_for(tasks, opt.threads, run_task);

  for (const Task& task : tasks) {
    res.grid_runs += task.grid_runs;
    res.search_runs += task.search_runs;
    res.not_converged += task.not_converged;
    if (res.witness.steps == 0 || task.best.time > res.max_time) {
      res.max_time = task.best.time;
      res.witness = task.best;
    }
  }

  // A violation needs a convergence time beyond T_max by more than the time resolution.
  const double resolution = 2.0 * run_opt.step;
  res.verdict = res.max_time > res.tmax + resolution ? "violated" : "holds_in_tests";
  res.tried = fmt::format(
      "{} perturbations x {} radii (10^{:.0f}..10^{:.0f}) x {} directions, then {} NLopt runs "
      "(DIRECT-L + Sbplx); implicit steps h = {:.3g} s, horizon {:.3g} s, dwell {:.3g} s",
      all_perturbations().size(), radii.size(), lr_lo, lr_hi, dirs, res.search_runs,
      run_opt.step, run_opt.horizon, run_opt.dwell);
  const double band = 0.5 * g.lambda2 * g.mu1 * g.mu1;
  if (opt.Delta >= band) {
    res.tried += fmt::format(
        ". Note: Delta = {:.4g} >= lambda2 mu1^2 / 2 = {:.4g}: near sigma = 0 the discontinuous "
        "term of phi2 cannot overcome a constant perturbation of that size, so convergence is "
        "impossible (Lemma 1's lambda2 > 2 Delta is this condition only when mu1 = 1)",
        opt.Delta, band);
  }

  // Exact time-scaling symmetry: (λ1, λ2, Δ) → (cλ1, c²λ2, c²Δ), (σ0, Ξ0) → (σ0, cΞ0), t → t/c.
  const double c = opt.scaling_factor;
  ScalingCheck& sc = res.scaling;
  sc.c = c;
  sc.z0 = {1.0, -1.0};
  SuperTwistingGains gs = g;
  gs.lambda1 = c * g.lambda1;
  gs.lambda2 = c * c * g.lambda2;
  SigmaRunOptions base = run_opt;
  SigmaRunOptions scaled = run_opt;
  scaled.Delta = c * c * opt.Delta;
  scaled.step = run_opt.step / c;
  scaled.horizon = run_opt.horizon / c;
  scaled.dwell = run_opt.dwell / c;
  const SigmaRun r1 = simulate_sigma_subsystem(g, sc.z0, Perturbation::sign_sigma_rate, base);
  const SigmaRun r2 =
      simulate_sigma_subsystem(gs, {sc.z0[0], c * sc.z0[1]}, Perturbation::sign_sigma_rate, scaled);
  sc.time = r1.time;
  sc.time_scaled = r2.time;
  sc.relative_error = r1.time > 0 ? std::abs(r2.time - r1.time / c) / (r1.time / c) : 0.0;
  sc.tmax = res.tmax;
  sc.tmax_scaled = lemma1_tmax(gs.lambda1, gs.lambda2);
  return res;
}

}  // namespace uchosma::verifier
