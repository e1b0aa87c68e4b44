#include "uchosma_verify/lemma1_test.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "uchosma/theory/conditions.hpp"
#include "uchosma/sim/cluster.hpp"
#include "pattern_search.hpp"

namespace uchosma::verifier {

std::string_view to_string(Lemma1Verdict v) {
  switch (v) {
    case Lemma1Verdict::violated: return "violated";
    case Lemma1Verdict::holds_in_tests: return "holds_in_tests";
  }
  return "?";
}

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

SigmaRun simulate_sigma_subsystem(const SuperTwistingGains& g, std::array<double, 2> z0,
                                  Perturbation p, const SigmaRunOptions& opt) {
  return simulate_sigma_subsystem_batch(g, {z0}, p, opt).front();
}

std::vector<SigmaRun> simulate_sigma_subsystem_batch(const SuperTwistingGains& g,
                                                     const std::vector<std::array<double, 2>>& z0,
                                                     Perturbation p, const SigmaRunOptions& opt,
                                                     bool vector, SigmaEngine* engine) {
  const double h = opt.step;
  SigmaSubsystem model;
  model.law = g.law();
  model.perturbation = p;
  model.Delta = opt.Delta;
  model.h = h;
  model.n_steps = std::ceil(opt.horizon / h);
  model.dwell_steps = std::max(1.0, std::ceil(opt.dwell / h));
  std::vector<double> sigma0(z0.size()), xi0(z0.size());
  for (std::size_t i = 0; i < z0.size(); ++i) {
    sigma0[i] = z0[i][0];
    xi0[i] = z0[i][1];
  }
  std::vector<SigmaOutcome> out(z0.size());
  const SigmaEngine ran = run_sigma_subsystem(model, sigma0.data(), xi0.data(), z0.size(), out.data(), vector);
  if (engine != nullptr) *engine = ran;
  std::vector<SigmaRun> runs(z0.size());
  for (std::size_t i = 0; i < z0.size(); ++i) {
    SigmaRun& run = runs[i];
    run.z0 = z0[i];
    run.perturbation = p;
    run.steps = static_cast<long long>(out[i].steps);
    run.converged = out[i].converged;
    run.time = run.converged ? out[i].since * h : opt.horizon;
  }
  return runs;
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
  const int starts = std::max(1, opt.search_starts);

  // One independent task per perturbation: its grid scan in one batch, then the batch pattern
  // search (pattern_search.hpp) over (direction, log10 radius) from the grid's slowest points,
  // each round in one batch: the σ-subsystem runs on lanes. The search is seeded and the tasks
  // are merged in a fixed order, so the result does not depend on the number of threads.
  struct Task {
    SigmaRun best;
    bool have = false;
    int grid_runs = 0, search_runs = 0, not_converged = 0;
    SigmaEngine engine = SigmaEngine::scalar;
    void keep(const SigmaRun& r) {
      if (!r.converged) ++not_converged;
      if (!have || r.time > best.time) {
        best = r;
        have = true;
      }
    }
  };
  std::vector<Task> tasks(perturbations.size());
  auto run_task = [&](std::size_t ti) {
    Task& task = tasks[ti];
    const Perturbation p = perturbations[ti];
    // (direction, log10 radius) → (σ0, Ξ0)
    auto initial_state = [](double th, double R) {
      return std::array<double, 2>{R * std::cos(th), R * std::sin(th)};
    };
    std::vector<std::array<double, 2>> grid;
    std::vector<std::vector<double>> grid_q;
    for (double R : radii) {
      for (int d = 0; d < dirs; ++d) {
        const double th = 2.0 * std::numbers::pi * d / dirs;
        grid.push_back(initial_state(th, R));
        grid_q.push_back({th, std::log10(R)});
      }
    }
    const std::vector<SigmaRun> grid_runs = simulate_sigma_subsystem_batch(g, grid, p, run_opt, true, &task.engine);
    for (const SigmaRun& r : grid_runs) {
      task.keep(r);
      ++task.grid_runs;
    }
    // A run that does not converge within the horizon already attains the largest time the
    // search can find: no search is needed, and a search that finds one stops after its round.
    if (opt.search_evaluations <= 0 || !(lr_hi > lr_lo) || !task.best.converged) return;
    std::vector<std::size_t> order(grid_runs.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return grid_runs[a].time > grid_runs[b].time;
    });
    std::vector<std::vector<double>> start_q;
    std::vector<SigmaRun> start_run;
    for (std::size_t s = 0; s < std::min<std::size_t>(static_cast<std::size_t>(starts), order.size()); ++s) {
      start_q.push_back(grid_q[order[s]]);
      start_run.push_back(grid_runs[order[s]]);
    }
    const SearchBox box{{0.0, lr_lo},
                        {2.0 * std::numbers::pi, lr_hi},
                        {2.0 * std::numbers::pi / dirs,
                         (lr_hi - lr_lo) / std::max<double>(1.0, static_cast<double>(radii.size()) - 1.0)}};
    const int budget = (opt.search_evaluations + static_cast<int>(start_q.size()) - 1) /
                       static_cast<int>(start_q.size());
    auto evaluate = [&](const std::vector<std::vector<double>>& points) {
      std::vector<std::array<double, 2>> z0;
      for (const auto& q : points) z0.push_back(initial_state(q[0], std::pow(10.0, q[1])));
      std::vector<SigmaRun> runs = simulate_sigma_subsystem_batch(g, z0, p, run_opt, true, &task.engine);
      for (const SigmaRun& r : runs) {
        task.keep(r);
        ++task.search_runs;
      }
      return runs;
    };
    auto longer = [](const SigmaRun& a, const SigmaRun& b) { return a.time > b.time; };
    pattern_search(start_q, start_run, box, budget, opt.seed * perturbations.size() + ti, evaluate, longer,
                   [&] { return !task.best.converged; });
  };
  // over the ranks of an MPI run too (docs/cluster.md); Task is plain data, sent as bytes
  cluster::distributed_for(tasks, opt.threads, run_task);

  for (const Task& task : tasks) {
    res.grid_runs += task.grid_runs;
    res.search_runs += task.search_runs;
    res.not_converged += task.not_converged;
    res.engine = task.engine;
    if (res.witness.steps == 0 || task.best.time > res.max_time) {
      res.max_time = task.best.time;
      res.witness = task.best;
    }
  }
  res.lane_width = res.engine == SigmaEngine::lanes ? sigma_lane_width() : 1;

  // A violation needs a convergence time beyond T_max by more than the time resolution.
  const double resolution = 2.0 * run_opt.step;
  res.verdict = res.max_time > res.tmax + resolution ? Lemma1Verdict::violated : Lemma1Verdict::holds_in_tests;
  res.tried = fmt::format(
      "{} perturbations x {} radii (10^{:.0f}..10^{:.0f}) x {} directions, then {} pattern-search "
      "runs (up to {} starts per perturbation); implicit steps h = {:.3g} s, horizon {:.3g} s, "
      "dwell {:.3g} s",
      all_perturbations().size(), radii.size(), lr_lo, lr_hi, dirs, res.search_runs, starts,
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
