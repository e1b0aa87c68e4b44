#include "uchosma_tuner/tuner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "uchosma/problem/gains_json.hpp"
#include "uchosma/sim/summary.hpp"
#include "uchosma_tuner/backends.hpp"

namespace uchosma::tuner {
namespace {

// Factors of the u_max restoration (below), nearest first: the violations it is for are small.
constexpr double kRestoreScales[] = {0.9999, 0.9995, 0.999, 0.998, 0.995, 0.99, 0.98, 0.95};
constexpr int kCheckpointVersion = 3;  // 2: full-grid scans at the problem's step, ρ-corrected u_max;
                                        // 3: the start gains ("start") must match

nlohmann::json eval_to_json(const LogEntry& e) {
  nlohmann::json j;
  j["round"] = e.round;
  j["u"] = e.u;
  j["value"] = e.eval.value;
  j["constraints"] = e.eval.constraints;
  j["cases"] = e.eval.cases;
  if (!e.eval.residuals.empty()) j["residuals"] = e.eval.residuals;
  j["simulations"] = e.eval.simulations;
  j["peak_u"] = e.eval.peak_u;
  j["settled_fraction"] = e.eval.settled_fraction;
  j["best"] = e.best;
  return j;
}

LogEntry eval_from_json(const nlohmann::json& j) {
  LogEntry e;
  e.round = j.at("round").get<int>();
  e.u = j.at("u").get<std::vector<double>>();
  e.eval.value = j.at("value").get<double>();
  e.eval.constraints = j.at("constraints").get<std::vector<double>>();
  e.eval.cases = j.at("cases").get<std::vector<double>>();
  if (j.contains("residuals")) e.eval.residuals = j.at("residuals").get<std::vector<double>>();
  e.eval.simulations = j.at("simulations").get<long long>();
  e.eval.peak_u = j.at("peak_u").get<double>();
  e.eval.settled_fraction = j.at("settled_fraction").get<double>();
  e.best = j.at("best").get<double>();
  return e;
}

bool same_ic(const std::vector<double>& a, const std::vector<double>& b) { return a == b; }

}  // namespace

}  // namespace uchosma::tuner

namespace uchosma {

std::string_view to_string(Termination t) {
  switch (t) {
    case Termination::converged: return "converged";
    case Termination::budget: return "budget";
    case Termination::interrupted: return "interrupted";
    case Termination::infeasible: return "infeasible";
  }
  return "?";
}

std::optional<Termination> termination_from_string(std::string_view s) {
  for (Termination t : {Termination::converged, Termination::budget, Termination::interrupted, Termination::infeasible})
    if (to_string(t) == s) return t;
  return std::nullopt;
}

std::vector<std::string> TuneOptions::stages() const {
  if (optimizer == "default") return {"nlopt:GN_ISRES", "nlopt:LN_COBYLA"};
  std::vector<std::string> out;
  std::stringstream ss(optimizer);
  std::string part;
  while (std::getline(ss, part, '+')) out.push_back(part);
  return out;
}

bool TuneOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  const auto st = stages();
  if (st.empty() || st.size() > 2)
    return fail(fmt::format("optimizer = '{}': expected 'default', a back end or GLOBAL+LOCAL", optimizer));
  for (const auto& s : st) {
    if (!tuner::is_backend(s)) {
      std::string names;
      for (const auto& n : tuner::backend_names()) names += (names.empty() ? "" : ", ") + n;
      return fail(fmt::format("optimizer = '{}': unknown back end '{}' (known: default, {})", optimizer, s, names));
    }
  }
  if (st.size() == 2 && tuner::is_global_backend(st[1]))
    return fail(fmt::format("optimizer = '{}': the second stage must be a local method", optimizer));
  if (budget < 5) return fail(fmt::format("budget = {}: must be >= 5 evaluations", budget));
  if (threads < 0) return fail(fmt::format("threads = {}: must be >= 0", threads));
  if (!(tune_step >= 0) || !std::isfinite(tune_step))
    return fail(fmt::format("tune_step = {}: must be >= 0 (0 = automatic)", tune_step));
  if (max_rounds < 1) return fail(fmt::format("max_rounds = {}: must be >= 1", max_rounds));
  if (!(exchange_tolerance >= 0))
    return fail(fmt::format("exchange_tolerance = {}: must be >= 0", exchange_tolerance));
  if (add_per_round < 1) return fail(fmt::format("add_per_round = {}: must be >= 1", add_per_round));
  if (checkpoint_every < 1) return fail(fmt::format("checkpoint_every = {}: must be >= 1", checkpoint_every));
  return true;
}

}  // namespace uchosma

namespace uchosma::tuner {

std::vector<std::vector<double>> full_initial_conditions(const Problem& problem) {
  std::vector<std::vector<double>> out = problem.scenario.initial_conditions();
  // Corners of the box (the reduced set's) belong to the full set too.
  for (const auto& c : reduced_initial_conditions(problem)) {
    bool seen = false;
    for (const auto& e : out) seen = seen || same_ic(e, c);
    if (!seen) out.push_back(c);
  }
  return out;
}

std::vector<std::vector<double>> reduced_initial_conditions(const Problem& problem) {
  const auto& box = problem.scenario.ic_box;
  std::vector<std::vector<double>> out;
  auto add = [&](const std::vector<double>& x) {
    for (const auto& e : out)
      if (same_ic(e, x)) return;
    out.push_back(x);
  };
  if (!box.empty()) {
    const std::size_t n = box.size();
    for (std::size_t mask = 0; mask < (std::size_t{1} << n); ++mask) {
      std::vector<double> x(n);
      for (std::size_t i = 0; i < n; ++i) x[i] = (mask >> (n - 1 - i)) & 1 ? box[i].second : box[i].first;
      add(x);
    }
    std::vector<double> mid(n);
    for (std::size_t i = 0; i < n; ++i) mid[i] = 0.5 * (box[i].first + box[i].second);
    add(mid);
  }
  for (const auto& x : problem.scenario.ics) add(x);
  return out;
}

double automatic_tune_step(const Problem& problem) {
  const double h = problem.simulation.step;
  return std::max(h, std::min(5.0 * h, problem.scenario.horizon / 40000.0));
}

ScanResult scan(const SettlingObjective& objective, const std::vector<double>& theta,
                const std::vector<std::vector<double>>& ics) {
  const BatchSummary b = objective.simulate_at(theta, ics);
  const double T = objective.sim_options().horizon;
  const ScenarioOutcome o = summarize_runs(b.results, T);
  ScanResult s;
  s.simulations = static_cast<long long>(ics.size());
  double worst = 0.0;
  for (const SimResult& r : b.results) {
    s.costs.push_back(job_cost(r, T));
    s.peaks.push_back(r.peak_u);
    worst = std::max(worst, s.costs.back());
  }
  const int unsettled = o.cases - o.settled;
  s.value = settling_value(worst, unsettled, ics.size(), T);
  s.worst_index = o.worst;
  s.worst_settling = o.worst_settling_time;
  s.settled_fraction = o.settled_fraction;
  s.peak_u = o.peak_u;
  s.max_total_variation_rate = o.max_total_variation_rate;
  return s;
}

namespace {

/// The objective's aggregate (max c_j + T · unsettled fraction) over the ICs of `subset` found in
/// `ics`, from a scan of `ics`.
double subset_value(const ScanResult& s, const std::vector<std::vector<double>>& ics,
                    const std::vector<std::vector<double>>& subset, double T) {
  double worst = 0.0;
  int unsettled = 0, counted = 0;
  for (std::size_t i = 0; i < ics.size(); ++i) {
    bool in = false;
    for (const auto& a : subset) in = in || same_ic(a, ics[i]);
    if (!in) continue;
    ++counted;
    worst = std::max(worst, s.costs[i]);
    if (s.costs[i] >= T) ++unsettled;
  }
  return settling_value(worst, unsettled, static_cast<std::size_t>(counted), T);
}

}  // namespace

TuneResult tune(const Problem& problem, const TuneOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const SearchSpace space = SearchSpace::from_problem(problem, options.loops);
  const std::vector<std::string> stages = options.stages();

  SimOptions sim = sim_options_from_problem(problem);
  TuneResult result;
  result.tune_step = options.tune_step > 0 ? options.tune_step : automatic_tune_step(problem);
  sim.dwell = sim.effective_dwell();  // the problem step's dwell, also at the coarser tuning step
  sim.settings.step = result.tune_step;
  sim.disturbance_metrics = false;  // the objective needs none of them (first-order STA loops
                                    // switch them on themselves)
  // The full-grid scans run at the problem's step, as uchosma-verify does (tuner.hpp).
  SimOptions check_sim = sim;
  check_sim.settings.step = problem.simulation.step;
  result.check_step = check_sim.settings.step;
  const bool two_steps = check_sim.settings.step != sim.settings.step;
  const std::vector<std::vector<double>> full = full_initial_conditions(problem);
  std::vector<std::vector<double>> active = reduced_initial_conditions(problem);
  if (full.empty()) throw std::invalid_argument("scenario: no initial conditions (give ic_box or ics)");
  if (active.empty()) active = full;
  result.full_size = full.size();
  const double T = sim.horizon;

  nlohmann::json header;
  header["version"] = kCheckpointVersion;
  header["problem"] = problem.name;
  header["optimizer"] = options.optimizer;
  header["seed"] = options.seed;
  header["budget"] = options.budget;
  header["loops"] = options.loops;
  header["tune_step"] = result.tune_step;
  header["check_step"] = result.check_step;
  header["dimension"] = space.dimension();
  header["max_rounds"] = options.max_rounds;
  header["start"] = gains_json(problem, problem.controllers);  // [controller] or uchosma-tune --start

  std::vector<LogEntry> replay;
  if (options.resume) {
    const nlohmann::json& c = *options.resume;
    for (const char* key : {"version", "problem", "optimizer", "seed", "budget", "loops", "tune_step",
                            "check_step", "dimension", "max_rounds", "start"}) {
      if (c.contains(key) && c.at(key) == header.at(key)) continue;
      if (std::string_view(key) == "start" && c.contains(key))
        throw std::invalid_argument(
            "checkpoint: the start gains differ from this run's (the problem's [controller], or the gains "
            "file of --start): resume with the same problem file and --start");
      throw std::invalid_argument(fmt::format(
            "checkpoint: '{}' is {} in the checkpoint but {} in this run: resume with the same "
            "problem and options", key, c.contains(key) ? c.at(key).dump() : "missing", header.at(key).dump()));
    }
    for (const auto& e : c.at("evaluations")) replay.push_back(eval_from_json(e));
  }

  EvaluatorOptions eo;
  eo.budget = options.budget;
  eo.stop = options.stop;
  Evaluator ev(eo);
  ev.set_replay(std::move(replay));

  int round = 0;
  std::string stage_name;
  auto make_checkpoint = [&](bool complete) {
    nlohmann::json c = header;
    c["complete"] = complete;
    c["evaluations"] = nlohmann::json::array();
    for (const auto& e : ev.log()) c["evaluations"].push_back(eval_to_json(e));
    return c;
  };
  // Progress and checkpoints after each evaluation.
  EvaluatorOptions with_cb = eo;
  with_cb.on_evaluation = [&](long long count, const Evaluation&) {
    if (options.progress) {
      Progress p;
      p.evaluations = count;
      p.budget = options.budget;
      p.round = round;
      p.best = ev.best().value;
      p.best_feasible = ev.best_feasible();
      p.elapsed_seconds = elapsed();
      p.stage = stage_name;
      options.progress(p);
    }
    if (options.on_checkpoint && count % options.checkpoint_every == 0 && count > ev.replayed())
      options.on_checkpoint(make_checkpoint(false));
    if (options.after_evaluation) options.after_evaluation(count);
  };
  ev = Evaluator(with_cb);
  if (options.resume) {
    std::vector<LogEntry> r;
    for (const auto& e : options.resume->at("evaluations")) r.push_back(eval_from_json(e));
    ev.set_replay(std::move(r));
  }

  // The start gains on the full grid (at the tuning step: for the summary only).
  SettlingObjective start_obj(problem, space, active, sim, options.threads);
  result.constraint_names = start_obj.constraint_names();
  const std::vector<double> theta0 = space.start_theta();
  result.start_full = scan(start_obj, theta0, full);
  long long scan_sims = result.start_full.simulations;

  std::vector<double> u_cur = space.to_unit(theta0);
  bool have_best = false;
  bool best_feasible = false;
  bool interrupted = false, converged = false;
  const double tol = ev.feasibility_tolerance();

  struct Candidate {
    std::vector<double> theta;
    double active_value = 0.0;
    double full_value = 0.0;  ///< the exchange scan's full-grid value (tuning step)
  };
  std::vector<Candidate> pending;          // incumbents the exchange scan agreed with, in order
  std::vector<std::vector<double>> checked;  // θ scanned at the problem's step, in order
  struct Acceptance {
    bool ok = false, peak_ok = true;
    ScanResult scan;
  };
  // The acceptance scan of θ: the full grid at the problem's step; keeps the best gains (feasible
  // first, then by the full-grid value).
  SettlingObjective check_all(problem, space, full, check_sim, options.threads);
  const auto& tv_max = problem.tuning.max_total_variation;
  auto analytic_ok = [&](const std::vector<double>& theta) {  // Theorem 1's coupled conditions
    for (double g : check_all.analytic_constraints(theta))
      if (!(g <= tol)) return false;
    return true;
  };
  auto accept = [&](const std::vector<double>& theta) {
    Acceptance a;
    a.scan = scan(check_all, theta, full);
    scan_sims += a.scan.simulations;
    checked.push_back(theta);
    const double u_max = problem.tuning.u_max;
    a.peak_ok = u_max <= 0 || a.scan.peak_u <= u_max;
    const bool tv_ok = !tv_max || a.scan.max_total_variation_rate <= *tv_max;
    a.ok = analytic_ok(theta) && a.peak_ok && tv_ok;
    double active_value = 0.0;
    for (const auto& c : pending)
      if (c.theta == theta) active_value = c.active_value;
    if (!have_best || (a.ok && !best_feasible) || (a.ok == best_feasible && a.scan.value < result.best_full.value)) {
      result.theta = theta;
      result.best_full = a.scan;
      result.best_active = active_value;
      best_feasible = a.ok;
      have_best = true;
    }
    result.stages.push_back(fmt::format("acceptance: full grid at step {:g}: worst {}, peak |u| {:.6g}{}",
                                        check_sim.settings.step,
                                        std::isfinite(a.scan.worst_settling) ? fmt::format("{:.4g} s", a.scan.worst_settling)
                                                                             : std::string("not settled"),
                                        a.scan.peak_u,
                                        a.ok ? ": accepted" : (a.peak_ok ? ": fails a constraint" : ": above u_max")));
    return a;
  };

  for (round = 0; round < options.max_rounds; ++round) {
    if (ev.remaining() <= 0) break;
    SettlingObjective obj(problem, space, active, sim, options.threads);
    const SettlingObjective check_obj(problem, space, active, check_sim, options.threads);
    double rho = 1.0;
    if (problem.tuning.u_max > 0 && two_steps) {
      // Multi-fidelity u_max (tuner.hpp): ρ = peak at the problem's step / peak at the tuning
      // step, on the active set at the round's start gains.
      const std::vector<double> theta_cur = space.from_unit(u_cur);
      const double fine = check_obj.simulate_at(theta_cur, active).peak_u;
      const double coarse = obj.simulate_at(theta_cur, active).peak_u;
      scan_sims += 2 * static_cast<long long>(active.size());
      if (std::isfinite(fine) && std::isfinite(coarse) && fine > 0.0 && coarse > 0.0) rho = fine / coarse;
      obj.set_peak_correction(rho);
      result.stages.push_back(fmt::format("round {}: u_max constraint on peak |u| x {:.5g} (peak {:.6g} at step {:g} / "
                                          "{:.6g} at step {:g} on the active set)",
                                          round, rho, fine, check_sim.settings.step, coarse, sim.settings.step));
    }
    result.peak_corrections.push_back(rho);
    ev.set_objective(&obj, round);
    const long long remaining = ev.remaining();
    const bool last = round + 1 == options.max_rounds;
    const long long round_budget =
        last ? remaining : (round == 0 ? std::max<long long>(5, (options.budget * 3) / 5)
                                       : std::max<long long>(std::min<long long>(remaining, 10), remaining / 2));
    double round_start_value = 0.0;
    try {
      round_start_value = ev.evaluate(u_cur).value;  // the start of the round is always a candidate
      std::vector<std::string> run = stages;
      if (round > 0 && run.size() == 2) run.erase(run.begin());  // later rounds: local only
      if (round > 0 && run.size() == 1 && is_global_backend(run[0])) run = {"nlopt:LN_COBYLA"};
      long long left = round_budget - 1;
      for (std::size_t s = 0; s < run.size() && left > 0; ++s) {
        const long long b = s + 1 == run.size() ? left : std::max<long long>(1, (left * 7) / 10);
        stage_name = run[s];
        const long long before = ev.evaluations();
        const std::vector<double> from = ev.best_u();
        const std::string msg = run_backend(run[s], ev, from, b, options.seed + static_cast<std::uint64_t>(round));
        left -= ev.evaluations() - before;
        result.stages.push_back(fmt::format("round {}: {} ({} evaluations)", round, msg, ev.evaluations() - before));
      }
    } catch (const EvaluationStop& s) {
      if (s.reason == EvaluationStop::Reason::interrupted) interrupted = true;
    }
    if (!ev.has_incumbent()) break;
    const std::vector<double> u_best = ev.best_u();
    const std::vector<double> theta = space.from_unit(u_best);
    const Evaluation active_best = ev.best();
    u_cur = u_best;
    if (interrupted) {
      // Keep the round's incumbent if it beats what the scans found (judged on the active set).
      if (!have_best || (ev.best_feasible() && !best_feasible)) {
        result.theta = theta;
        result.best_active = active_best.value;
        best_feasible = ev.best_feasible();
        have_best = true;
      }
      break;
    }
    result.rounds = round + 1;
    const double u_max = problem.tuning.u_max;

    // 1. The exchange method's scan: the full grid at the tuning step, compared with the active
    //    set in the same scan; the peak |u| with the round's correction ρ.
    const ScanResult cs = scan(obj, theta, full);
    scan_sims += cs.simulations;
    const double active_value = subset_value(cs, full, active, T);
    const bool coarse_peak_ok = u_max <= 0 || rho * cs.peak_u <= u_max;
    std::vector<std::size_t> order(full.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cs.costs[a] > cs.costs[b]; });
    std::vector<std::vector<double>> to_add;
    auto add_ic = [&](std::size_t i) {
      if (static_cast<int>(to_add.size()) >= options.add_per_round) return false;
      for (const auto& a : active)
        if (same_ic(a, full[i])) return true;
      for (const auto& a : to_add)
        if (same_ic(a, full[i])) return true;
      to_add.push_back(full[i]);
      return true;
    };
    for (std::size_t i : order) {  // the worst new ICs by cost
      if (cs.costs[i] <= active_value * (1.0 + options.exchange_tolerance) + 1e-12 || !add_ic(i)) break;
    }
    auto add_by_peak = [&](const ScanResult& sr, double factor) {  // the new ICs above u_max, largest first
      std::vector<std::size_t> by_u(full.size());
      for (std::size_t i = 0; i < by_u.size(); ++i) by_u[i] = i;
      std::stable_sort(by_u.begin(), by_u.end(), [&](std::size_t a, std::size_t c) { return sr.peaks[a] > sr.peaks[c]; });
      for (std::size_t i : by_u)
        if (factor * sr.peaks[i] <= u_max || !add_ic(i)) break;
    };
    if (!coarse_peak_ok) add_by_peak(cs, rho);
    const bool final_round = last || ev.remaining() <= 0;
    if (!to_add.empty() && !final_round) {
      converged = false;
      for (auto& x : to_add) active.push_back(std::move(x));
      continue;
    }
    pending.push_back({theta, active_best.value, cs.value});
    const bool agrees = to_add.empty();
    // The full grid agrees with the active set. Spend what is left of the budget on another
    // local round from the incumbent while rounds still improve by more than 1 % (the
    // acceptance scan waits until the search stops: it costs h_tune/h full-grid scans).
    const bool improving = round == 0 || active_best.value < round_start_value * 0.99;
    if (agrees && improving && !final_round) {
      converged = true;
      continue;
    }

    // 2. Acceptance: the full grid at the problem's step, where uchosma-verify checks u_max and
    //    the total variation (the active set's values were estimates at the tuning step).
    const Acceptance a = accept(pending.back().theta);
    if (!a.ok && !a.peak_ok && two_steps && !final_round) {
      // u_max fails at the problem's step: the ICs above it join the active set (those not yet
      // in it), and the next round measures ρ on this incumbent.
      converged = false;
      add_by_peak(a.scan, 1.0);
      for (auto& x : to_add) active.push_back(std::move(x));
      continue;
    }
    converged = a.ok && agrees;
    break;
  }
  // No accepted gains yet: the earlier candidates, latest first (the search stopped on one that
  // fails at the problem's step).
  for (std::size_t k = pending.size(); k-- > 0 && !best_feasible && !interrupted;) {
    if (std::find(checked.begin(), checked.end(), pending[k].theta) != checked.end()) continue;
    (void)accept(pending[k].theta);
  }
  // Never worse than where the search started or passed: a min–max over a growing active set can
  // end on gains whose full-grid worst case is above an earlier incumbent's or the start's. The
  // start and the earlier incumbents whose full-grid value (tuning step) beats the accepted one
  // are scanned at the problem's step, best first; accept() keeps the best feasible.
  if (!interrupted) {
    std::vector<Candidate> better;
    better.push_back({theta0, 0.0, result.start_full.value});
    for (const auto& c : pending) better.push_back(c);
    std::stable_sort(better.begin(), better.end(),
                     [](const Candidate& a, const Candidate& b) { return a.full_value < b.full_value; });
    for (const auto& c : better) {
      if (have_best && best_feasible && !(c.full_value < result.best_full.value)) break;
      if (std::find(checked.begin(), checked.end(), c.theta) != checked.end()) continue;
      (void)accept(c.theta);
    }
  }

  // u_max restoration: no accepted gains, and the best fails only u_max at the problem's step
  // (found on the disturbance-free helicopter pitch loop: a default run of 1500 evaluations ended
  // 0.01 % above u_max, its last rounds unable to regain feasibility on the grown active set).
  // u0 is linear in the k_i (SearchSpace::scale_nominal_part), so the nominal part is scaled
  // down by the first factor of kRestoreScales whose full-grid scan at the problem's step is
  // feasible; accept() keeps it.
  if (!interrupted && have_best && !best_feasible && problem.tuning.u_max > 0 &&
      result.best_full.peak_u > problem.tuning.u_max &&
      (!tv_max || result.best_full.max_total_variation_rate <= *tv_max) && analytic_ok(result.theta)) {
    const std::vector<double> base = result.theta;
    for (double factor : kRestoreScales) {
      const auto theta = space.scale_nominal_part(base, factor);
      // Smaller factors only lower the Hurwitz coefficients further.
      if (!theta || !analytic_ok(*theta)) break;
      result.stages.push_back(fmt::format("u_max restoration: nominal gains k x {:g}", factor));
      if (accept(*theta).ok) break;
    }
  }

  result.active_size = active.size();
  result.evaluations = ev.evaluations();
  result.replayed = ev.replayed();
  result.simulations = scan_sims;
  for (const auto& e : ev.log()) result.simulations += e.eval.simulations;
  result.log = ev.log();
  result.feasible = have_best && best_feasible;
  if (have_best) {
    result.specs = space.specs(result.theta);
    result.binding = what_binds(problem, space, start_obj, result.theta, result.best_full);
    const int w = result.best_full.worst_index;
    if (w >= 0 && static_cast<std::size_t>(w) < full.size()) result.worst_ic = full[static_cast<std::size_t>(w)];
  }
  result.termination = interrupted ? Termination::interrupted
                       : !result.feasible ? Termination::infeasible
                       : converged ? Termination::converged
                                   : Termination::budget;
  result.checkpoint = make_checkpoint(!interrupted);
  if (options.on_checkpoint) options.on_checkpoint(result.checkpoint);
  result.elapsed_seconds = elapsed();
  (void)T;
  return result;
}

std::string TuneResult::BriefReport() const {
  auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("not settled"); };
  return fmt::format(
      "termination {}; on the full grid ({} ICs): start at step {:g}: worst-case settling time {}, peak |u| {:.4g} "
      "-> tuned at step {:g} (the problem's): worst-case settling time {}, peak |u| {:.4g} (objective {:.4g} -> "
      "{:.4g}); {} rounds, active set {} ICs, {} evaluations ({} replayed), {} simulations, {:.1f} s",
      to_string(termination), full_size, tune_step, num(start_full.worst_settling), start_full.peak_u, check_step,
      num(best_full.worst_settling), best_full.peak_u, start_full.value, best_full.value,
      rounds, active_size, evaluations, replayed, simulations, elapsed_seconds);
}

std::string history_csv(const TuneResult& result) {
  std::string out = "evaluation,round,objective,best_so_far,constraint_violation,feasible,simulations\n";
  for (std::size_t i = 0; i < result.log.size(); ++i) {
    const LogEntry& e = result.log[i];
    const double v = e.eval.violation();
    out += fmt::format("{},{},{:.10g},{:.10g},{:.6g},{},{}\n", i + 1, e.round, e.eval.value, e.best, v,
                       v <= 1e-9 ? 1 : 0, e.eval.simulations);
  }
  return out;
}

nlohmann::json gains_json(const Problem& problem, const std::vector<ControllerSpec>& specs) {
  const auto loops = problem.plant->loops();
  if (loops.size() == 1) return controller_to_json(specs.at(0), loops[0].order);
  nlohmann::json j;
  j["controllers"] = nlohmann::json::array();
  for (std::size_t l = 0; l < loops.size(); ++l) j["controllers"].push_back(controller_to_json(specs.at(l), loops[l].order));
  return j;
}

}  // namespace uchosma::tuner
