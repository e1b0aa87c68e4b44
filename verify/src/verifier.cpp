#include "uchosma_verify/verifier.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "uchosma/controllers/registry.hpp"
#include "uchosma/controllers/uchosma.hpp"
#include "uchosma/sim/parallel_for.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma/sim/summary.hpp"
#include "uchosma/theory/hurwitz.hpp"
#include "pattern_search.hpp"
#include "sim_json.hpp"

namespace uchosma::verifier {

std::string_view to_string(UniformityVerdict v) {
  switch (v) {
    case UniformityVerdict::uniform: return "uniform";
    case UniformityVerdict::grows: return "grows";
    case UniformityVerdict::inconclusive: return "inconclusive";
  }
  return "?";
}


namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Simulates one IC, turning an exception (an IC the plant cannot reach, bad lengths) into a
/// `diverged` result with the message, so that a search never stops on one bad point.
SimResult simulate_case(const ClosedLoop& loop, const std::vector<double>& ic, const SimOptions& opt) {
  try {
    return simulate(loop, ic, opt);
  } catch (const std::exception& e) {
    SimResult r;
    r.status = SimStatus::diverged;
    r.message = e.what();
    return r;
  }
}

/// simulate_case on every IC, through simulate_batch so that the vector engine runs them as lanes
/// of a block (a batch job equals its lone run to the bit); a batch in which some IC throws (one
/// the plant cannot reach) is run IC by IC, so that IC alone is reported as diverged.
std::vector<SimResult> simulate_cases(const ClosedLoop& loop,
                                      const std::vector<std::vector<double>>& ics,
                                      const SimOptions& opt, int threads) {
  std::vector<BatchJob> jobs;
  jobs.reserve(ics.size());
  for (const auto& ic : ics) jobs.push_back({ic, nullptr});
  try {
    return simulate_batch(loop, jobs, opt, threads).results;
  } catch (const std::exception&) {
    std::vector<SimResult> out(ics.size());
    parallel_for(ics.size(), threads, [&](std::size_t i) { out[i] = simulate_case(loop, ics[i], opt); });
    return out;
  }
}

void report_progress(const VerifyOptions& o, const std::string& stage, double fraction) {
  if (o.progress) o.progress(stage, fraction);
}

bool stop_requested(const VerifyOptions& o) { return o.stop && o.stop->load(); }

// ---- closed-loop worst case --------------------------------------------------------------------

WorstCase closed_loop_worst_case(const Problem& problem, const ClosedLoop& loop,
                                 const SimOptions& sim, const VerifyOptions& o) {
  WorstCase wc;
  wc.disturbance = problem.disturbance.d;
  const ScenarioSettings& sc = problem.scenario;
  const auto ics = sc.initial_conditions();
  std::size_t grid_count = 0;
  if (!sc.ic_box.empty()) {
    wc.grid_shape = sc.grid;
    grid_count = std::accumulate(sc.grid.begin(), sc.grid.end(), std::size_t{1},
                                 [](std::size_t a, int g) { return a * static_cast<std::size_t>(g); });
  }
  std::vector<CaseResult> cases(ics.size());
  const GivenScenarioRuns* given = o.scenario_runs.get();
  wc.runs_given = given && given->controllers == problem.controllers && given->options == sim &&
                  given->ics == ics && given->results.size() == ics.size();
  if (wc.runs_given) {
    for (std::size_t i = 0; i < ics.size(); ++i) cases[i] = {ics[i], given->results[i]};
    report_progress(o, "worst case: grid", 1.0);
  }
  constexpr std::size_t kBatch = 256;
  for (std::size_t a = 0; a < ics.size() && !wc.runs_given; a += kBatch) {
    const std::size_t b = std::min(ics.size(), a + kBatch);
    const std::vector<std::vector<double>> part(ics.begin() + static_cast<long>(a),
                                                ics.begin() + static_cast<long>(b));
    std::vector<SimResult> results = simulate_cases(loop, part, sim, o.threads);
    for (std::size_t i = a; i < b; ++i) cases[i] = {ics[i], std::move(results[i - a])};
    report_progress(o, "worst case: grid", static_cast<double>(b) / static_cast<double>(ics.size()));
  }
  wc.grid.assign(cases.begin(), cases.begin() + static_cast<long>(grid_count));
  wc.explicit_ics.assign(cases.begin() + static_cast<long>(grid_count), cases.end());

  // Adversarial refinement: the batch pattern search (pattern_search.hpp) from each of the worst
  // grid cells, every round's points in one simulate_batch (lanes of the vector engine). The
  // result depends on the seed only, not on the thread count.
  const std::size_t dim = sc.ic_box.size();
  if (o.adversarial && grid_count > 0 && o.adversarial_starts > 0 && o.adversarial_evaluations > 0 &&
      !stop_requested(o)) {
    std::vector<std::size_t> order(grid_count);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return worse_outcome(wc.grid[a].result, wc.grid[b].result);
    });
    const std::size_t starts = std::min<std::size_t>(static_cast<std::size_t>(o.adversarial_starts), grid_count);
    SearchBox box{std::vector<double>(dim), std::vector<double>(dim), std::vector<double>(dim)};
    for (std::size_t j = 0; j < dim; ++j) {
      box.lo[j] = sc.ic_box[j].first;
      box.hi[j] = sc.ic_box[j].second;
      box.cell[j] = sc.grid[j] > 1 ? (box.hi[j] - box.lo[j]) / (sc.grid[j] - 1) : box.hi[j] - box.lo[j];
    }
    std::vector<std::vector<double>> start_x;
    std::vector<CaseResult> start_result;
    for (std::size_t s = 0; s < starts; ++s) {
      start_result.push_back(wc.grid[order[s]]);
      start_x.push_back(start_result.back().ic);
    }
    auto evaluate = [&](const std::vector<std::vector<double>>& points) {
      std::vector<SimResult> results = simulate_cases(loop, points, sim, o.threads);
      std::vector<CaseResult> out;
      out.reserve(points.size());
      for (std::size_t i = 0; i < points.size(); ++i) out.push_back({points[i], std::move(results[i])});
      return out;
    };
    auto worse = [](const CaseResult& a, const CaseResult& b) { return worse_outcome(a.result, b.result); };
    auto found = pattern_search(start_x, start_result, box, o.adversarial_evaluations, o.seed, evaluate,
                                worse, [&] { return stop_requested(o); });
    wc.adversarial.clear();
    int evaluations = 0;
    for (auto& a : found) {
      wc.adversarial.push_back(std::move(a.best));
      evaluations += a.evaluations;
    }
    wc.adversarial_evaluations = evaluations;
  }

  // The account (summarize_runs): statuses, settled fraction over grid + explicit ICs; the
  // adversarial cases compete for the worst, the peak |u|, the total variation rate and ∫u².
  std::vector<const CaseResult*> all;
  for (const auto* part : {&wc.grid, &wc.explicit_ics, &wc.adversarial})
    for (const CaseResult& c : *part) all.push_back(&c);
  std::vector<const SimResult*> runs;
  for (const CaseResult* c : all) runs.push_back(&c->result);
  const ScenarioOutcome account = summarize_runs(runs, sim.horizon, wc.grid.size() + wc.explicit_ics.size());
  wc.statuses = account.statuses;
  wc.settled_fraction = account.settled_fraction;
  wc.peak_u = account.peak_u;
  if (account.peak_u_index >= 0) wc.peak_u_ic = all[static_cast<std::size_t>(account.peak_u_index)]->ic;
  wc.max_total_variation_rate = account.max_total_variation_rate;
  wc.max_integral_u2 = account.max_integral_u2;
  const bool have_worst = account.worst >= 0;
  if (have_worst) wc.worst = *all[static_cast<std::size_t>(account.worst)];

  if (have_worst) {
    SimOptions rec = sim;
    rec.record_trajectory = true;
    rec.output_rate = std::min(1000.0, 4000.0 / sim.horizon);
    SimResult r = simulate_case(loop, wc.worst.ic, rec);
    if (r.trajectory) wc.worst_trajectory = std::move(*r.trajectory);
  }
  return wc;
}

// ---- uniformity study ----------------------------------------------------------------------------

/// The slowest rate of s^n + Σ k_i η_i^{α_i} s^{i−1}: the linear law u0 tends to at infinity
/// for the theorem variant (docs/theory.md §8); 0 when it does not apply.
double linear_growth_rate(const ControllerSpec& spec, int n) {
  if (spec.kind != "uchosma") return 0.0;
  const auto controller = make_controller(spec, n);
  const auto* u = dynamic_cast<const UchosmaController*>(controller.get());
  if (u == nullptr || u->gains().nominal.variant != UchosmaVariant::theorem) return 0.0;
  const NominalGains& g = u->gains().nominal;
  std::vector<double> a(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) a[i] = g.k[i] * std::pow(g.eta[i], g.alpha[i]);
  return stability_margin(monic_from_paper_coefficients(a));
}

void fit_laws(UniformityStudy& u) {
  std::vector<double> lr, t;
  for (std::size_t i = 0; i < u.radii.size(); ++i) {
    if (std::isfinite(u.worst[i])) {
      lr.push_back(std::log10(u.radii[i]));
      t.push_back(u.worst[i]);
    }
  }
  const std::size_t m = t.size();
  if (m < 2) return;
  auto linear_fit = [&](const std::vector<double>& x, double* a, double* b, double* rms) {
    const double mx = std::accumulate(x.begin(), x.end(), 0.0) / m;
    const double mt = std::accumulate(t.begin(), t.end(), 0.0) / m;
    double sxx = 0, sxt = 0;
    for (std::size_t i = 0; i < m; ++i) {
      sxx += (x[i] - mx) * (x[i] - mx);
      sxt += (x[i] - mx) * (t[i] - mt);
    }
    *b = sxx > 0 ? sxt / sxx : 0.0;
    *a = mt - *b * mx;
    double ss = 0;
    for (std::size_t i = 0; i < m; ++i) ss += std::pow(t[i] - (*a + *b * x[i]), 2);
    *rms = std::sqrt(ss / m);
  };
  linear_fit(lr, &u.log_a, &u.log_b, &u.log_rms);
  // T ≈ a + c R^p: linear least squares in (a, c) for each p on a grid, keep the best.
  u.pow_rms = std::numeric_limits<double>::infinity();
  for (int k = -100; k <= 100; ++k) {
    const double p = k / 100.0;
    if (p == 0.0) continue;
    std::vector<double> x(m);
    for (std::size_t i = 0; i < m; ++i) x[i] = std::pow(10.0, p * lr[i]);
    double a, c, rms;
    linear_fit(x, &a, &c, &rms);
    if (rms < u.pow_rms - 1e-12) {
      u.pow_rms = rms;
      u.pow_a = a;
      u.pow_c = c;
      u.pow_p = p;
    }
  }
}

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

UniformityStudy uniformity_study(const Problem& problem, const std::vector<ControllerSpec>& controllers,
                                 const ClosedLoop& loop, const SimOptions& sim, const UniformityOptions& o) {
  auto stop_requested = [&o] { return o.stop != nullptr && o.stop->load(); };
  UniformityStudy u;
  const int dim = problem.plant->ic_dim() + (loop.controllers.empty() ? 0 : loop.controllers[0]->augmented_dim());
  // Directions: each axis, the diagonal and the alternating diagonal (max-norm radius R).
  std::vector<std::vector<double>> dirs;
  for (int j = 0; j < dim; ++j) {
    std::vector<double> d(dim, 0.0);
    d[j] = 1.0;
    dirs.push_back(d);
    u.directions.push_back(fmt::format("axis {}", j + 1));
  }
  if (dim > 1) {
    dirs.emplace_back(dim, 1.0);
    u.directions.push_back("diagonal (+,+,...)");
    std::vector<double> alt(dim);
    for (int j = 0; j < dim; ++j) alt[j] = j % 2 == 0 ? 1.0 : -1.0;
    dirs.push_back(alt);
    u.directions.push_back("diagonal (+,-,...)");
  }
  const int k_lo = -2, k_hi = std::max(k_lo, o.max_exponent);
  u.times.assign(dirs.size(), {});
  u.stopped = fmt::format("reached R = 10^{} (the study's upper limit)", k_hi);
  u.range_limited = false;
  bool beyond_horizon = false;  // a run that did not settle within the horizon: T(R) > horizon
  // Every radius and direction in one batch (lanes of the vector engine), read radius by radius.
  std::vector<std::vector<double>> ics;
  for (int k = k_lo; k <= k_hi; ++k)
    for (const auto& dir : dirs) {
      std::vector<double> ic(dim);
      for (int j = 0; j < dim; ++j) ic[j] = std::pow(10.0, k) * dir[j];
      ics.push_back(std::move(ic));
    }
  const std::vector<SimResult> all =
      stop_requested() ? std::vector<SimResult>{} : simulate_cases(loop, ics, sim, o.threads);
  for (int k = k_lo; k <= k_hi; ++k) {
    if (all.empty() || stop_requested()) {
      u.stopped = "interrupted";
      break;
    }
    const double R = std::pow(10.0, k);
    const std::vector<SimResult> runs(all.begin() + static_cast<long>((k - k_lo) * dirs.size()),
                                      all.begin() + static_cast<long>((k - k_lo + 1) * dirs.size()));
    u.radii.push_back(R);
    double worst = 0.0;
    std::string problem_here;
    for (std::size_t d = 0; d < dirs.size(); ++d) {
      const SimResult& r = runs[d];
      if (r.status == SimStatus::settled) {
        const double t = r.settling_time.value_or(kNaN);
        u.times[d].push_back(t);
        worst = std::max(worst, t);
      } else {
        u.times[d].push_back(kNaN);
        worst = kNaN;
        if (problem_here.empty()) {
          problem_here = fmt::format("{} along {}{}", to_string(r.status), u.directions[d],
                                     r.message.empty() ? "" : " (" + r.message + ")");
        }
      }
    }
    u.worst.push_back(std::isnan(worst) ? kNaN : worst);
    if (o.progress) o.progress(o.stage, static_cast<double>(k - k_lo + 1) / (k_hi - k_lo + 1));
    if (!problem_here.empty()) {
      // A run that leaves the divergence limit or the plant's domain ends the range of radii
      // the study can measure (docs/theory.md §10: |x| above divergence_limit, or an initial
      // condition the plant cannot take), and says nothing about T(R) itself; one that does not
      // settle within the horizon is a settling time above the horizon.
      bool range = true;
      for (const SimResult& r : runs) range = range && r.status != SimStatus::not_settled && r.status != SimStatus::work_limit;
      u.range_limited = range;
      beyond_horizon = !range;
      u.stopped = range ? fmt::format("stopped at R = 10^{}: {} (the divergence limit {:g} or the plant's domain "
                                      "ends the radii this study can measure)",
                                      k, problem_here, sim.divergence_limit)
                        : fmt::format("stopped at R = 10^{}: {} within the horizon {} s", k, problem_here,
                                      sim.horizon);
      break;
    }
  }
  fit_laws(u);
  if (!controllers.empty()) {
    u.lambda_min = linear_growth_rate(controllers[0], problem.plant->loops()[0].order);
    if (u.lambda_min > 0) u.predicted_slope = std::log(10.0) / u.lambda_min;
  }
  // Verdict over the settled radii (a radius where a run left the divergence limit or the
  // plant's domain ends the range and is not one of them):
  //   grows         a run did not settle within the horizon, or over the settled radii R ≥ 1 the
  //                 worst time rises by more than 2·max(5 % of its value, 20 steps) over the last
  //                 two decades — a law growing like b log10 R with b above that per decade;
  //   uniform       otherwise, with at least three settled radii R ≥ 1: bounded, and the bound is
  //                 the largest worst time (docs/theory.md §8, §13);
  //   inconclusive  fewer than three settled radii R ≥ 1 before the range ended.
  std::vector<double> big;
  double radius_max = 0.0;
  for (std::size_t i = 0; i < u.radii.size(); ++i)
    if (std::isfinite(u.worst[i])) {
      radius_max = u.radii[i];
      if (u.radii[i] >= 1.0) big.push_back(u.worst[i]);
    }
  u.settled_radius_max = radius_max;
  u.bound = kNaN;
  for (double t : u.worst)
    if (std::isfinite(t)) u.bound = std::isnan(u.bound) ? t : std::max(u.bound, t);
  const bool unsettled_somewhere = beyond_horizon;
  if (unsettled_somewhere) {
    u.verdict = UniformityVerdict::grows;
  } else if (big.size() >= 3) {
    const double first = big[big.size() - 3], last = big.back();
    const double tol = std::max(0.05 * last, 20.0 * sim.settings.step);
    const bool rising = last - first > 2.0 * tol;
    u.verdict = rising ? UniformityVerdict::grows : UniformityVerdict::uniform;
  } else {
    u.verdict = UniformityVerdict::inconclusive;
  }
  const std::string range_note =
      u.range_limited ? fmt::format("; beyond R = {:.3g} the study cannot measure: {}", radius_max, u.stopped) : "";
  if (u.verdict == UniformityVerdict::uniform) {
    u.law = fmt::format("bounded: T(R) stays below {:.4g} s for R = {:.3g} … {:.3g} along every direction{}",
                        u.bound, u.radii.front(), radius_max, range_note);
  } else if (u.verdict == UniformityVerdict::inconclusive) {
    u.law = fmt::format("too few radii R >= 1 settled to tell ({}): {}", big.size(), u.stopped);
  } else if (unsettled_somewhere) {
    u.law = fmt::format("unbounded within the horizon: {}", u.stopped);
  } else {
    u.law = fmt::format("T(R) ≈ {:.4g} + {:.4g}·log10 R (rms {:.3g} s); T(R) ≈ {:.4g} + {:.4g}·R^{:.2f} (rms {:.3g} s)",
                        u.log_a, u.log_b, u.log_rms, u.pow_a, u.pow_c, u.pow_p, u.pow_rms);
    if (u.predicted_slope > 0)
      u.law += fmt::format("; docs/theory.md §8 predicts {:.4g} s per decade (ln 10 / λ_min, λ_min = {:.4g})",
                           u.predicted_slope, u.lambda_min);
    u.law += range_note;
  }
  return u;
}

nlohmann::json to_json(const UniformityStudy& u) {
  nlohmann::json times = nlohmann::json::array();
  for (const auto& row : u.times) {
    nlohmann::json jr = nlohmann::json::array();
    for (double t : row) jr.push_back(number_or_null(t));
    times.push_back(jr);
  }
  nlohmann::json worst = nlohmann::json::array();
  for (double t : u.worst) worst.push_back(number_or_null(t));
  return {{"radii", u.radii},
          {"settling_time", worst},
          {"directions", u.directions},
          {"times", times},
          {"verdict", std::string(to_string(u.verdict))},
          {"law", u.law},
          {"stopped", u.stopped},
          {"fit_log", {{"a", u.log_a}, {"b", u.log_b}, {"rms", u.log_rms}}},
          {"fit_power", {{"a", u.pow_a}, {"c", u.pow_c}, {"p", u.pow_p}, {"rms", number_or_null(u.pow_rms)}}},
          {"lambda_min", u.lambda_min},
          {"predicted_slope_per_decade", u.predicted_slope},
          {"bound", number_or_null(u.bound)},
          {"settled_radius_max", u.settled_radius_max},
          {"range_limited", u.range_limited}};
}

namespace {

nlohmann::json lemma1_json(const Lemma1Result& l, const std::string& loop) {
  return {{"loop", loop},
          {"verdict", std::string(to_string(l.verdict))},
          {"max_time", l.max_time},
          {"tmax", l.tmax},
          {"witness",
           {{"z0", {l.witness.z0[0], l.witness.z0[1]}},
            {"perturbation", std::string(to_string(l.witness.perturbation))},
            {"converged", l.witness.converged}}},
          {"tried", l.tried},
          {"grid_runs", l.grid_runs},
          {"search_runs", l.search_runs},
          {"not_converged", l.not_converged},
          {"engine", l.engine == SigmaEngine::lanes ? fmt::format("lanes ({} per instruction)", l.lane_width)
                                                    : std::string("scalar")},
          {"step", l.run.step},
          {"horizon", l.run.horizon},
          {"scaling",
           {{"c", l.scaling.c},
            {"z0", {l.scaling.z0[0], l.scaling.z0[1]}},
            {"time", l.scaling.time},
            {"time_scaled", l.scaling.time_scaled},
            {"relative_error", l.scaling.relative_error},
            {"tmax", l.scaling.tmax},
            {"tmax_scaled", l.scaling.tmax_scaled}}}};
}

/// The worst case's runs (grid, explicit ICs, adversarial), their initial conditions and parts.
struct ScenarioRuns {
  std::vector<const SimResult*> runs;
  std::vector<const std::vector<double>*> ics;
  std::vector<const char*> sources;
  explicit ScenarioRuns(const WorstCase& wc) {
    const std::pair<const std::vector<CaseResult>*, const char*> parts[] = {
        {&wc.grid, "grid"}, {&wc.explicit_ics, "explicit ics"}, {&wc.adversarial, "adversarial"}};
    for (const auto& [cases, source] : parts)
      for (const CaseResult& c : *cases) {
        runs.push_back(&c.result);
        ics.push_back(&c.ic);
        sources.push_back(source);
      }
  }
};

nlohmann::json case_json(const CaseResult& c) {
  return {{"ic", c.ic},
          {"status", std::string(to_string(c.result.status))},
          {"settling_time", settling_json(c.result)},
          {"entered_at", entered_json(c.result)},
          {"peak_u", c.result.peak_u}};
}

}  // namespace

SimOptions scenario_sim_options(const Problem& problem) {
  SimOptions sim = sim_options_from_problem(problem);
  sim.record_trajectory = false;
  sim.lumped_rate = true;
  sim.state_bounds = problem.plant->internal_dynamics_dim() > 0 || !problem.disturbance.Delta_box.empty();
  return sim;
}

MinimumTimeGap scenario_minimum_time(const Problem& problem, const WorstCase& wc, int threads) {
  const bool stated = problem.tuning.u_max > 0.0;
  // Without an actuator bound, the input these gains used: no controller whose input stays within
  // it settles faster (docs/theory.md §12).
  const double u_max = stated ? problem.tuning.u_max : wc.peak_u;
  MinimumTimeGap gap;
  if (!stated && !(std::isfinite(u_max) && u_max > 0.0)) {
    gap.u_max = u_max;
    gap.worst_ic = wc.worst.ic;
    gap.why = fmt::format("no tuning.u_max and the gains' peak |u| over the scenario is {:.6g}: no actuator bound to "
                          "state a minimum time with", u_max);
  } else {
    try {
      gap = minimum_time_gap(problem, u_max, problem.scenario.initial_conditions(), wc.worst.ic, threads);
    } catch (const std::exception& ex) {
      gap = MinimumTimeGap{};
      gap.u_max = u_max;
      gap.worst_ic = wc.worst.ic;
      gap.why = ex.what();
    }
  }
  gap.u_max_source = stated ? "tuning.u_max" : "the gains' peak |u|";
  return gap;
}

VerificationResult verify_problem(const Problem& given, const VerifyOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  VerificationResult res;
  auto stage_start = t0;
  auto end_stage = [&](const std::string& name) {
    const auto now = std::chrono::steady_clock::now();
    res.stage_seconds[name] += std::chrono::duration<double>(now - stage_start).count();
    stage_start = now;
  };
  const ClosedLoop loop = make_closed_loop(given);  // the closed loop does not depend on Δ
  SimOptions sim = sim_options_from_problem(given);
  sim.record_trajectory = false;
  // The worst case over the scenario; its runs also give sup |dF/dt| (ScenarioRate).
  auto worst_case_stage = [&](const Problem& p) {
    if (!stop_requested(o)) {
      report_progress(o, "worst case: grid", 0.0);
      res.worst_case = closed_loop_worst_case(p, loop, scenario_sim_options(p), o);
    }
    const ScenarioRuns runs(res.worst_case);
    res.delta_scenario = scenario_rate(p, loop, runs.runs, runs.ics, runs.sources);
    res.internal_dynamics = internal_dynamics(p, runs.runs, runs.ics, runs.sources);
    end_stage("worst_case");
  };
  // Delta = "estimate" (problems/README.md): the worst case first, and every later stage uses
  // Δ = its observed sup × Delta_margin.
  Problem estimated;
  const bool estimate = given.disturbance.Delta_estimate;
  if (estimate) {
    worst_case_stage(given);
    if (res.delta_scenario.observed) estimated = with_estimated_delta(given, &res.delta_scenario);
  }
  const Problem& problem = estimate && res.delta_scenario.observed ? estimated : given;
  report_progress(o, "conditions", 0.0);
  // Without an estimate (interrupted first, no run reported a rate) there is no Δ to check with:
  // no conditions and no Lemma 1 test, and the verdict says why (below).
  const bool no_delta = estimate && !res.delta_scenario.observed;
  if (no_delta)
    res.conditions.problem = given.name;
  else
    res.conditions = check_conditions(problem);
  end_stage("conditions");

  // Lemma 1 on every loop with a super-twisting part.
  const auto loops = problem.plant->loops();
  for (std::size_t l = 0; l < loop.controllers.size() && o.lemma1 && !no_delta; ++l) {
    const SuperTwistingSplit* st = loop.controllers[l]->super_twisting();
    if (st == nullptr || stop_requested(o)) continue;
    report_progress(o, "lemma 1: " + loops[l].name, 0.0);
    Lemma1Options lo = o.lemma1_options;
    lo.Delta = problem.disturbance.Delta;
    lo.threads = o.threads;
    lo.seed = o.seed;
    res.lemma1.push_back(test_lemma1(st->gains, lo));
    res.lemma1_loops.push_back(loops[l].name);
    res.lemma1_not_covered.push_back(lemma1_not_covered(st->gains).value_or(""));
  }
  end_stage("lemma1");

  if (!estimate) worst_case_stage(problem);
  // The gap to any controller beside the worst case (README.md, "The gap to any controller").
  if (!stop_requested(o) && !res.worst_case.worst.ic.empty()) {
    report_progress(o, "minimum time", 0.0);
    res.minimum_time = scenario_minimum_time(problem, res.worst_case, o.threads);
  }
  end_stage("minimum_time");
  UniformityOptions uo;
  uo.max_exponent = o.uniformity_max_exponent;
  uo.threads = o.threads;
  uo.stop = o.stop;
  uo.progress = o.progress;
  if (o.uniformity && !stop_requested(o)) {
    report_progress(o, "uniformity", 0.0);
    res.uniformity = uniformity_study(problem, problem.controllers, loop, sim, uo);
  }
  end_stage("uniformity");
  // Comparison rows (README.md "Comparing controllers"): reported beside the verdict, never in it.
  // With the uniformity study on, every row gets its own (the same radii and directions; the
  // verified controllers' row reuses res.uniformity).
  if (!stop_requested(o) && (o.comparison || problem.compare.present)) {
    report_progress(o, "comparison", 0.0);
    res.comparison = run_comparison(problem, o.comparison ? *o.comparison : problem.compare.entries, sim,
                                    o.threads, &res.worst_case, o.stop, o.uniformity ? &uo : nullptr,
                                    res.uniformity ? &*res.uniformity : nullptr);
    end_stage("comparison");
  }
  res.interrupted = stop_requested(o);

  // Verdict: analytic conditions and Lemma 1's bound decide "violated"; a scenario case that
  // does not settle (or diverges) makes an otherwise clean run "inconclusive". The uniformity
  // finding is reported beside the verdict, not in it (docs/theory.md §8: the theorem variant is
  // finite-time but not fixed-time, so "grows" is the expected, documented behaviour).
  // The conditions of a law no result covers are shown for reference and decide nothing; such
  // a law is at best "inconclusive" (README.md, "What Theorem 1 covers").
  for (const auto& lc : res.conditions.loops) {
    if (!lc.applies()) continue;
    for (const auto& c : lc.report->conditions) {
      if (!c.holds) res.reasons.push_back(fmt::format("condition {} fails on loop {}: {}", c.id, lc.loop, c.text));
    }
  }
  for (std::size_t i = 0; i < res.lemma1.size(); ++i) {
    const Lemma1Result& l = res.lemma1[i];
    if (l.verdict == Lemma1Verdict::violated && res.lemma1_not_covered[i].empty()) {
      res.reasons.push_back(fmt::format(
          "Lemma 1's T_max = {:.4g} s is violated on loop {}: {} {:.4g} s from "
          "(sigma, Xi) = ({:.4g}, {:.4g}) under delta = {}",
          l.tmax, res.lemma1_loops[i],
          l.witness.converged ? "convergence takes" : "no convergence within the horizon of",
          l.max_time, l.witness.z0[0], l.witness.z0[1], to_string(l.witness.perturbation)));
    }
  }
  // A declared Δ below the rate observed on the scenario's runs: Assumption 2 is false for it. A
  // warning, with the super-twisting conditions at the observed value (a condition failing there
  // fails at every valid Δ); the verdict stays that of the declared Δ (README.md).
  const ScenarioRate& ds = res.delta_scenario;
  if (ds.too_small()) {
    std::string failing;
    for (const auto& [name, conds] : ds.sta_gain_observed)
      for (const Condition& c : conds)
        if (!c.holds) failing += fmt::format("{}{} (loop {}, margin {:.4g})", failing.empty() ? "" : ", ", c.id, name, c.margin);
    res.conditions.warnings.push_back(fmt::format(
        "declared Delta = {:.6g} is below the lumped disturbance rate |dF/dt| = {:.6g} observed over the "
        "scenario (at t = {:.6g} s, x = {}, from the {} case {}): Assumption 2 does not hold for it; at the "
        "observed value {}",
        ds.declared, *ds.observed, ds.t, nlohmann::json(ds.x).dump(), ds.source, nlohmann::json(ds.ic).dump(),
        failing.empty() ? "the super-twisting conditions hold" : "these fail: " + failing));
  }
  // Whether the worst case's runs stayed in Delta_box, where the interval bound holds.
  if (res.conditions.delta_box) {
    const ScenarioRuns runs(res.worst_case);
    check_runs_inside(&*res.conditions.delta_box, runs.runs, res.worst_case.peak_u);
    if (res.conditions.delta_box->runs_inside == "no")
      res.conditions.warnings.push_back("the runs left Delta_box, where the interval bound of |dF/dt| holds: " +
                                        res.conditions.delta_box->runs_note);
  }
  const bool violated = !res.reasons.empty();
  // Internal dynamics the controller does not act on (docs/new-plant.md §7): a run still growing
  // at the end of the horizon makes the verdict inconclusive (a run that diverged already does,
  // as an unsettled worst case).
  const bool internal_growing =
      res.internal_dynamics && res.internal_dynamics->verdict == InternalVerdict::growing;
  if (res.internal_dynamics && res.internal_dynamics->verdict != InternalVerdict::bounded)
    res.conditions.warnings.push_back(res.internal_dynamics->describe());
  if (internal_growing)
    res.reasons.push_back(fmt::format("the internal dynamics were still growing at the end of the horizon in {} of {} "
                                      "runs (see the internal dynamics line)",
                                      res.internal_dynamics->growing_runs, res.internal_dynamics->runs));
  const WorstCase& wc = res.worst_case;
  const bool unsettled = wc.worst.result.status != SimStatus::settled;
  if (unsettled) {
    res.reasons.push_back(fmt::format("the scenario does not settle everywhere: worst case {} from {}",
                                      describe_settling(wc.worst.result),
                                      nlohmann::json(wc.worst.ic).dump()));
  }
  const bool uncovered = res.conditions.verdict() == ConditionsVerdict::not_covered;
  if (uncovered) {
    res.reasons.push_back("no analytic result covers " + res.conditions.uncovered() +
                          ": the simulations stand alone, nothing is certified");
  }
  if (no_delta)
    res.reasons.push_back("Delta = \"estimate\" could not be estimated (" + ds.unavailable +
                          "): the conditions and Lemma 1 were not checked");
  if (res.interrupted) res.reasons.push_back("interrupted before every stage ran");
  res.verdict = violated ? Verdict::violated
                         : (unsettled || res.interrupted || uncovered || no_delta || internal_growing ? Verdict::inconclusive
                                                                                       : Verdict::verified);
  res.elapsed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report_progress(o, "done", 1.0);
  return res;
}

nlohmann::json to_json(const VerificationResult& r) {
  nlohmann::json j = to_json(r.conditions);
  nlohmann::json all = nlohmann::json::array();
  for (std::size_t i = 0; i < r.lemma1.size(); ++i) {
    all.push_back(lemma1_json(r.lemma1[i], r.lemma1_loops[i]));
    const std::string why = i < r.lemma1_not_covered.size() ? r.lemma1_not_covered[i] : "";
    all.back()["not_covered"] = why.empty() ? nlohmann::json(nullptr) : nlohmann::json(why);
  }
  j["lemma1_test"] = all.empty() ? nlohmann::json(nullptr) : all[0];
  j["lemma1_tests"] = all;

  const WorstCase& wc = r.worst_case;
  nlohmann::json map = nlohmann::json::array();
  for (const auto& c : wc.grid) map.push_back(settling_json(c.result));
  nlohmann::json adversarial = nlohmann::json::array();
  for (const auto& c : wc.adversarial) adversarial.push_back(case_json(c));
  nlohmann::json explicit_ics = nlohmann::json::array();
  for (const auto& c : wc.explicit_ics) explicit_ics.push_back(case_json(c));
  j["worst_case"] = {{"settling_time", settling_json(wc.worst.result)},
                     {"entered_at", entered_json(wc.worst.result)},
                     {"ic", wc.worst.ic},
                     {"status", std::string(to_string(wc.worst.result.status))},
                     {"disturbance", wc.disturbance},
                     {"settled_fraction", wc.settled_fraction},
                     {"statuses", wc.statuses},
                     {"peak_u", wc.peak_u},
                     {"peak_u_ic", wc.peak_u_ic},
                     {"max_total_variation_rate", wc.max_total_variation_rate},
                     {"max_integral_u2", wc.max_integral_u2},
                     {"adversarial_evaluations", wc.adversarial_evaluations},
                     {"adversarial", adversarial},
                     {"explicit_ics", explicit_ics},
                     {"grid_shape", wc.grid_shape},
                     {"grid_runs", wc.runs_given ? "given" : "simulated"},
                     {"settling_map", map}};
  j["minimum_time"] = r.minimum_time ? to_json(*r.minimum_time) : nlohmann::json(nullptr);
  j["Delta"]["scenario"] = to_json(r.delta_scenario);
  j["internal_dynamics"] = r.internal_dynamics ? to_json(*r.internal_dynamics) : nlohmann::json(nullptr);
  j["uniformity"] = r.uniformity ? to_json(*r.uniformity) : nlohmann::json(nullptr);
  j["comparison"] = r.comparison ? to_json(*r.comparison) : nlohmann::json(nullptr);
  j["verdict"] = std::string(to_string(r.verdict));
  j["reasons"] = r.reasons;
  j["interrupted"] = r.interrupted;
  j["timing"] = {{"elapsed_seconds", r.elapsed_seconds}, {"stages", r.stage_seconds}};
  return j;
}

std::string format_summary(const VerificationResult& r) {
  std::string out = fmt::format("Problem {}\n", r.conditions.problem);
  int failed = 0, total = 0;
  for (const auto& lc : r.conditions.loops) {
    if (!lc.applies()) continue;
    for (const auto& c : lc.report->conditions) {
      ++total;
      if (!c.holds) ++failed;
    }
  }
  out += fmt::format("  conditions: {} of {} hold\n", total - failed, total);
  if (r.conditions.verdict() == ConditionsVerdict::not_covered)
    out += fmt::format("  not covered: {} (conditions shown for reference only)\n", r.conditions.uncovered());
  for (std::size_t i = 0; i < r.lemma1.size(); ++i) {
    const Lemma1Result& l = r.lemma1[i];
    out += fmt::format("  Lemma 1 ({}): {} — {} {:.4g} s vs T_max {:.4g} s (from ({:.3g}, {:.3g}), "
                       "delta = {}; {} of {} runs did not converge)\n",
                       r.lemma1_loops[i], to_string(l.verdict),
                       l.witness.converged ? "largest convergence time" : "no convergence within the horizon",
                       l.max_time, l.tmax, l.witness.z0[0], l.witness.z0[1],
                       to_string(l.witness.perturbation), l.not_converged, l.grid_runs + l.search_runs);
  }
  const WorstCase& wc = r.worst_case;
  out += fmt::format("  worst case: {} from {} ({} of the scenario settled; {} adversarial runs)\n",
                     wc.worst.result.settling_time
                         ? fmt::format("settles at {:.4g} s", *wc.worst.result.settling_time)
                         : describe_settling(wc.worst.result),
                     nlohmann::json(wc.worst.ic).dump(), fmt::format("{:.0f}%", 100 * wc.settled_fraction),
                     wc.adversarial_evaluations);
  out += fmt::format("  peak |u| = {:.4g} at {}; chattering: total variation up to {:.4g} per s\n",
                     wc.peak_u, nlohmann::json(wc.peak_u_ic).dump(), wc.max_total_variation_rate);
  if (r.minimum_time)
    out += fmt::format("  {}\n", describe(*r.minimum_time, wc.worst.result.settling_time
                                                             ? fmt::format("{:.4g} s", *wc.worst.result.settling_time)
                                                             : describe_settling(wc.worst.result)));
  if (r.minimum_time && r.minimum_time->computed && wc.peak_u > r.minimum_time->u_max)
    out += fmt::format("    these gains' peak |u| = {:.4g} exceeds u_max = {:.6g}: the bound is not one on them\n", wc.peak_u,
                       r.minimum_time->u_max);
  const ScenarioRate& ds = r.delta_scenario;
  if (ds.observed)
    out += fmt::format("  Delta: {} {:.6g}, |dF/dt| observed over the scenario {:.6g} (at t = {:.6g} s, x = {}, "
                       "{} case {}){}\n",
                       ds.estimated ? fmt::format("estimated (observed x {:.6g})", ds.margin) : std::string("declared"),
                       ds.declared, *ds.observed, ds.t, nlohmann::json(ds.x).dump(), ds.source,
                       nlohmann::json(ds.ic).dump(), ds.too_small() ? " — WARNING: declared Delta is too small" : "");
  else
    out += fmt::format("  Delta: declared {:.6g}; |dF/dt| over the scenario not observed: {}\n", ds.declared, ds.unavailable);
  for (const auto& [name, conds] : ds.sta_gain_observed)
    for (const Condition& c : conds)
      out += fmt::format("    with the observed Delta, {} ({}): {} (margin {:.4g})\n", c.id, name,
                         c.holds ? "holds" : "FAILS", c.margin);
  if (r.conditions.delta_box) out += "  " + describe(*r.conditions.delta_box) + "\n";
  if (r.internal_dynamics) out += "  " + r.internal_dynamics->describe() + "\n";
  if (r.uniformity) out += fmt::format("  uniformity: {} — {}\n", to_string(r.uniformity->verdict), r.uniformity->law);
  if (r.comparison) out += format_comparison(*r.comparison);
  out += fmt::format("verdict: {} ({:.1f} s)\n", to_string(r.verdict), r.elapsed_seconds);
  return out;
}

}  // namespace uchosma::verifier

namespace uchosma {

std::string_view to_string(Verdict v) {
  switch (v) {
    case Verdict::verified: return "verified";
    case Verdict::violated: return "violated";
    case Verdict::inconclusive: return "inconclusive";
  }
  return "?";
}

std::optional<Verdict> verdict_from_string(std::string_view s) {
  for (Verdict v : {Verdict::verified, Verdict::violated, Verdict::inconclusive})
    if (to_string(v) == s) return v;
  return std::nullopt;
}

}  // namespace uchosma
