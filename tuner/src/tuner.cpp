#include "uchosma_tuner/tuner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "uchosma/problem/gains_json.hpp"
#include "uchosma/sim/summary.hpp"
#include "uchosma_tuner/backends.hpp"
#include "uchosma_verify/verifier.hpp"

namespace uchosma::tuner {
namespace {

// Factors of the u_max restoration (below), nearest first: the violations it is for are small.
constexpr double kRestoreScales[] = {0.9999, 0.9995, 0.999, 0.998, 0.995, 0.99, 0.98, 0.95};
constexpr int kCheckpointVersion = 4;  // 2: full-grid scans at the problem's step, ρ-corrected u_max;
                                        // 3: the start gains ("start") must match; 4: multi-start,
                                        // ISRES population and local tolerance (another path)

// Round 0 of a GLOBAL+LOCAL pipeline (tuner/README.md, "The default pipeline"): the global stage
// spends kGlobalShare % of the round's evaluations, then the local stage runs from the
// kMultiStarts best points of the global stage that lie at least kMultiStartDistance apart (RMS
// distance in the unit cube, i.e. 15 % of every bound's range), sharing the rest.
constexpr long long kGlobalShare = 50;
constexpr int kMultiStarts = 2;
constexpr double kMultiStartDistance = 0.15;
// ... when each start gets at least 4 (d + 1) evaluations (COBYLA's first simplex alone takes
// d + 1); smaller budgets refine the global stage's best only.
long long min_local_evaluations(int dimension) { return 4LL * (dimension + 1); }
// The global stage's ISRES population. NLopt's default, 20 (d + 1), is 200 for 9 gains: more
// than the whole global stage of a default run, which then samples one generation at random.
// 20 (2 (d + 1) beyond 9 gains) gives it generations to evolve.
unsigned isres_population(int dimension) { return std::max(20u, 2u * static_cast<unsigned>(dimension + 1)); }

// RMS distance in the unit cube.
double rms_distance(const std::vector<double>& a, const std::vector<double>& b) {
  double d2 = 0.0;
  for (std::size_t j = 0; j < a.size(); ++j) d2 += (a[j] - b[j]) * (a[j] - b[j]);
  return std::sqrt(d2 / static_cast<double>(a.size()));
}

// The best entry of log[first, last) (Evaluator order: feasible first, then by value).
std::size_t best_entry(const std::vector<LogEntry>& log, std::size_t first, std::size_t last, double tolerance) {
  std::size_t best = first;
  for (std::size_t i = first + 1; i < last; ++i)
    if (better(log[i].eval, log[best].eval, tolerance)) best = i;
  return best;
}

nlohmann::json eval_to_json(const LogEntry& e) {
  nlohmann::json j;
  j["round"] = e.round;
  j["u"] = e.u;
  j["value"] = e.eval.value;
  j["constraints"] = e.eval.constraints;
  j["cases"] = e.eval.cases;
  if (!e.eval.residuals.empty()) j["residuals"] = e.eval.residuals;
  j["simulations"] = e.eval.simulations;
  j["ended_once_settled"] = e.eval.ended_once_settled;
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
  e.eval.ended_once_settled = j.value("ended_once_settled", 0LL);  // absent before it existed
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
  if (!(checkpoint_seconds >= 0.0) || !std::isfinite(checkpoint_seconds))
    return fail(fmt::format("checkpoint_seconds = {}: must be finite and >= 0", checkpoint_seconds));
  if (global_stages < 1 || global_stages > 16)
    return fail(fmt::format("global_stages = {}: must be between 1 and 16", global_stages));
  if (global_stages > 1 && !(st.size() == 2 && tuner::is_global_backend(st[0])))
    return fail(fmt::format("global_stages = {}: needs a GLOBAL+LOCAL optimizer ('default' or e.g. "
                            "nlopt:GN_ISRES+nlopt:LN_COBYLA), not '{}'", global_stages, optimizer));
  if (local_starts != "best" && local_starts != "each_stage")
    return fail(fmt::format("local_starts = '{}': expected 'best' or 'each_stage'", local_starts));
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
                const std::vector<std::vector<double>>& ics, std::vector<SimResult>* runs) {
  BatchSummary b = objective.simulate_at(theta, ics);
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
  if (runs) *runs = std::move(b.results);
  return s;
}

std::vector<std::vector<double>> distinct_starts(const std::vector<LogEntry>& log, std::size_t first, int count,
                                                 double min_distance, double feasibility_tolerance) {
  std::vector<std::size_t> order;
  for (std::size_t i = first; i < log.size(); ++i) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return better(log[a].eval, log[b].eval, feasibility_tolerance);
  });
  std::vector<std::vector<double>> starts;
  for (std::size_t i : order) {
    if (static_cast<int>(starts.size()) >= count) break;
    const std::vector<double>& u = log[i].u;
    bool far = true;
    for (const auto& c : starts) {
      double d2 = 0.0;
      for (std::size_t j = 0; j < u.size(); ++j) d2 += (c[j] - u[j]) * (c[j] - u[j]);
      far = far && std::sqrt(d2 / static_cast<double>(u.size())) >= min_distance;
    }
    if (far) starts.push_back(u);
  }
  return starts;
}

std::uint64_t global_stage_seed(std::uint64_t seed, int g) {
  // Stage 0 keeps the run's seed, so one stage is the pipeline as before; the others must not
  // be stage 0 of a run seeded seed + g (that would couple the seeds one compares).
  if (g == 0) return seed;
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(g);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

namespace {

/// Where the local stage after the global stage(s) starts, `left` evaluations for all: the
/// kMultiStarts best points of the global stages (the `ranges` of the log, their start u0 left
/// out) that lie kMultiStartDistance apart ("best"; the incumbent when `left` does not give each
/// min_local_evaluations), or the best point of each global stage, best
/// first, without those nearer than kMultiStartDistance to an earlier one and as many as get
/// min_local_evaluations each ("each_stage"; the incumbent when one is left).
std::vector<std::vector<double>> local_starts(const Evaluator& ev, const RoundPlan& plan, const std::vector<double>& u0,
                                              const std::vector<std::pair<std::size_t, std::size_t>>& ranges,
                                              long long left, int d) {
  const double tol = ev.feasibility_tolerance();
  // The global stages' points without their start u0: each stage begins with it (ISRES's first
  // individual is u0), but only the first stage's is not logged again (the Evaluator returns a
  // repeat of its last point without logging it), so with one stage u0 is never a candidate.
  std::vector<LogEntry> log;
  std::vector<std::pair<std::size_t, std::size_t>> kept;
  for (const auto& [first, last] : ranges) {
    const std::size_t from = log.size();
    for (std::size_t i = first; i < last; ++i)
      if (ev.log()[i].u != u0) log.push_back(ev.log()[i]);
    kept.emplace_back(from, log.size());
  }
  if (plan.local_starts != "each_stage")
    return left >= kMultiStarts * min_local_evaluations(d) && !log.empty()
               ? distinct_starts(log, 0, kMultiStarts, kMultiStartDistance, tol)
               : std::vector<std::vector<double>>{ev.best_u()};
  std::vector<std::size_t> bests;
  for (const auto& [first, last] : kept)
    if (last > first) bests.push_back(best_entry(log, first, last, tol));
  std::stable_sort(bests.begin(), bests.end(),
                   [&](std::size_t a, std::size_t b) { return better(log[a].eval, log[b].eval, tol); });
  std::vector<std::vector<double>> starts;
  for (std::size_t i : bests) {
    bool far = true;
    for (const auto& c : starts) far = far && rms_distance(c, log[i].u) >= kMultiStartDistance;
    if (far) starts.push_back(log[i].u);
  }
  while (starts.size() > 1 && left < static_cast<long long>(starts.size()) * min_local_evaluations(d))
    starts.pop_back();
  if (starts.size() <= 1) starts = {ev.best_u()};
  return starts;
}

}  // namespace

StageOutcome round_search(Evaluator& ev, const std::vector<std::string>& run, long long left, std::uint64_t seed,
                          const RoundPlan& plan, const RoundHooks& hooks) {
  StageOutcome last_outcome;
  const std::vector<double> u0 = ev.best_u();  // every global stage's start
  const int d = ev.objective().dimension();
  // [first, last) of each global stage's evaluations in the log.
  std::vector<std::pair<std::size_t, std::size_t>> global_ranges;
  for (std::size_t s = 0; s < run.size() && left > 0; ++s) {
    if (hooks.on_begin) hooks.on_begin(run[s]);
    const bool global_first = s + 1 < run.size();
    // The global stage, several times: independent runs from the same start, each with its own
    // seed and an equal part of the global share (tuner/README.md, "The default pipeline").
    const int repeats = global_first ? std::max(1, plan.global_stages) : 1;
    std::vector<std::vector<double>> starts(static_cast<std::size_t>(repeats), s == 0 ? u0 : ev.best_u());
    // After a global stage, the local one runs from several of its best points (multi-start):
    // the surface has local minima a single start ends in (tuner/README.md).
    if (s > 0 && is_global_backend(run[s - 1])) starts = local_starts(ev, plan, u0, global_ranges, left, d);
    const long long global_total = std::max<long long>(1, (left * kGlobalShare) / 100);
    long long global_spent = 0;
    for (std::size_t q = 0; q < starts.size() && left > 0; ++q) {
      const long long b = global_first ? std::max<long long>(1, (global_total - global_spent) /
                                                                    (repeats - static_cast<long long>(q)))
                                       : left / static_cast<long long>(starts.size() - q);
      const long long before = ev.evaluations();
      const std::size_t log_before = ev.log().size();
      // The population is the pipeline's choice for ISRES only; pagmo's keep their defaults.
      const BackendSettings settings{run[s] == "nlopt:GN_ISRES" ? isres_population(d) : 0u};
      const std::uint64_t stage_seed = global_first ? global_stage_seed(seed, static_cast<int>(q)) : seed;
      last_outcome = run_backend(run[s], ev, starts[q], b, stage_seed, settings);
      const long long used = ev.evaluations() - before;
      left -= used;
      if (global_first) {
        global_spent += used;
        global_ranges.emplace_back(log_before, ev.log().size());
      }
      std::string label;
      if (starts.size() > 1)
        label = global_first ? fmt::format("global stage {} of {} (seed {}): ", q + 1, starts.size(), stage_seed)
                             : fmt::format("start {}: ", q + 1);
      if (hooks.on_end) hooks.on_end(last_outcome, fmt::format("{}{} ({} evaluations)", label, last_outcome.message, used));
    }
  }
  return last_outcome;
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

/// The objective's simulation options: the tuning step, the problem step's dwell.
SimOptions tuning_sim(const Problem& problem, double tune_step, const TuneOptions& options) {
  SimOptions sim = sim_options_from_problem(problem);
  sim.dwell = sim.effective_dwell();  // the problem step's dwell, also at the coarser tuning step
  sim.settings.step = tune_step;
  const auto stages = options.stages();
  const bool uses_itae = std::find(stages.begin(), stages.end(), "ipopt") != stages.end();
  sim.stop_once_settled = options.stop_runs_once_settled && !uses_itae && !problem.tuning.max_total_variation;
  sim.disturbance_metrics = false;  // the objective needs none of them (first-order STA loops
                                    // switch them on themselves)
  return sim;
}

/// An incumbent the exchange scan agreed with.
struct Candidate {
  std::vector<double> theta;
  double active_value = 0.0;
  double full_value = 0.0;  ///< the exchange scan's full-grid value (tuning step)
};

/// The acceptance scan's verdict on θ.
struct Acceptance {
  bool ok = false, peak_ok = true;
  ScanResult scan;
};

/// What one round's search ended with.
struct RoundSearch {
  bool interrupted = false;
  double start_value = 0.0;  ///< the objective at the round's start gains
};

/// One run of the pipeline (tuner.hpp). The state the steps share is here; each step is a
/// member function: a round's search (search_round), the exchange step (exchange_step), the
/// acceptance scan (accept), the rescans of earlier candidates (rescan_candidates) and the u_max
/// restoration (restore_u_max); run() is the round loop that calls them.
class Pipeline {
 public:
  Pipeline(const Problem& problem, const TuneOptions& options)
      : problem_(problem),
        options_(options),
        space_(SearchSpace::from_problem(problem, options.loops)),
        stages_(options.stages()),
        sim_(tuning_sim(problem, options.tune_step > 0 ? options.tune_step : automatic_tune_step(problem), options)),
        check_sim_(verifier::scenario_sim_options(problem)),
        two_steps_(check_sim_.settings.step != sim_.settings.step),
        full_(full_initial_conditions(problem)),
        active_(reduced_initial_conditions(problem)),
        ev_(EvaluatorOptions{}),
        t0_(std::chrono::steady_clock::now()) {
    result_.tune_step = sim_.settings.step;
    result_.check_step = check_sim_.settings.step;
    if (full_.empty()) throw std::invalid_argument("scenario: no initial conditions (give ic_box or ics)");
    if (active_.empty()) active_ = full_;
    result_.full_size = full_.size();
    header_ = checkpoint_header();
    check_resume();
    EvaluatorOptions eo;
    eo.budget = options.budget;
    eo.stop = options.stop;
    // Progress and checkpoints after each evaluation.
    eo.on_evaluation = [this](long long count, const Evaluation&) { after_evaluation(count); };
    ev_ = Evaluator(eo);
    if (options.resume) {
      std::vector<LogEntry> r;
      for (const auto& e : options.resume->at("evaluations")) r.push_back(eval_from_json(e));
      ev_.set_replay(std::move(r));
    }
  }

  TuneResult run();

 private:
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  double horizon() const { return sim_.horizon; }

  nlohmann::json checkpoint_header() const {
    nlohmann::json header;
    header["version"] = kCheckpointVersion;
    header["problem"] = problem_.name;
    header["optimizer"] = options_.optimizer;
    header["seed"] = options_.seed;
    header["budget"] = options_.budget;
    header["loops"] = options_.loops;
    header["tune_step"] = result_.tune_step;
    header["check_step"] = result_.check_step;
    header["dimension"] = space_.dimension();
    header["max_rounds"] = options_.max_rounds;
    header["global_stages"] = options_.global_stages;
    header["local_starts"] = options_.local_starts;
    header["start"] = gains_json(problem_, problem_.controllers);  // [controller] or uchosma-tune --start
    return header;
  }

  /// A checkpoint of another set-up is bad input; its evaluations must parse.
  void check_resume() const {
    if (!options_.resume) return;
    const nlohmann::json& c = *options_.resume;
    // A checkpoint without global_stages / local_starts predates them: one stage, "best".
    const nlohmann::json defaults = {{"global_stages", 1}, {"local_starts", "best"}};
    for (const char* key : {"version", "problem", "optimizer", "seed", "budget", "loops", "tune_step",
                            "check_step", "dimension", "max_rounds", "global_stages", "local_starts", "start"}) {
      if (c.contains(key) && c.at(key) == header_.at(key)) continue;
      if (!c.contains(key) && defaults.contains(key) && defaults.at(key) == header_.at(key)) continue;
      if (std::string_view(key) == "start" && c.contains(key))
        throw std::invalid_argument(
            "checkpoint: the start gains differ from this run's (the problem's [controller], or the gains "
            "file of --start): resume with the same problem file and --start");
      throw std::invalid_argument(fmt::format(
          "checkpoint: '{}' is {} in the checkpoint but {} in this run: resume with the same "
          "problem and options", key, c.contains(key) ? c.at(key).dump() : "missing", header_.at(key).dump()));
    }
    for (const auto& e : c.at("evaluations")) (void)eval_from_json(e);
  }

  nlohmann::json make_checkpoint(bool complete) const {
    nlohmann::json c = header_;
    c["complete"] = complete;
    c["evaluations"] = nlohmann::json::array();
    for (const auto& e : ev_.log()) c["evaluations"].push_back(eval_to_json(e));
    return c;
  }

  void after_evaluation(long long count) {
    if (options_.progress) {
      Progress p;
      p.evaluations = count;
      p.budget = options_.budget;
      p.round = round_;
      p.best = ev_.best().value;
      p.best_feasible = ev_.best_feasible();
      p.elapsed_seconds = elapsed();
      p.stage = stage_name_;
      options_.progress(p);
    }
    if (options_.on_checkpoint && count % options_.checkpoint_every == 0 && count > ev_.replayed() &&
        (last_checkpoint_ < 0.0 || elapsed() - last_checkpoint_ >= options_.checkpoint_seconds)) {
      last_checkpoint_ = elapsed();
      options_.on_checkpoint(make_checkpoint(false));
    }
    if (options_.after_evaluation) options_.after_evaluation(count);
  }

  /// Theorem 1's coupled conditions at θ.
  bool analytic_ok(const std::vector<double>& theta) const {
    for (double g : check_all_->analytic_constraints(theta))
      if (!(g <= ev_.feasibility_tolerance())) return false;
    return true;
  }

  /// Multi-fidelity u_max (tuner.hpp): ρ = peak at the problem's step / peak at the tuning step,
  /// on the active set at the round's start gains.
  double peak_correction(SettlingObjective& obj, const SettlingObjective& check_obj) {
    const std::vector<double> theta_cur = space_.from_unit(u_cur_);
    const double fine = check_obj.simulate_at(theta_cur, active_).peak_u;
    const double coarse = obj.simulate_at(theta_cur, active_).peak_u;
    scan_sims_ += 2 * static_cast<long long>(active_.size());
    double rho = 1.0;
    if (std::isfinite(fine) && std::isfinite(coarse) && fine > 0.0 && coarse > 0.0) rho = fine / coarse;
    obj.set_peak_correction(rho);
    result_.stages.push_back(fmt::format("round {}: u_max constraint on peak |u| x {:.5g} (peak {:.6g} at step {:g} / "
                                         "{:.6g} at step {:g} on the active set)",
                                         round_, rho, fine, check_sim_.settings.step, coarse, sim_.settings.step));
    return rho;
  }

  /// The back ends of one round from u_cur_, within `round_budget` evaluations (the first is the
  /// round's start, always a candidate).
  RoundSearch search_round(long long round_budget) {
    RoundSearch out;
    try {
      out.start_value = ev_.evaluate(u_cur_).value;
      std::vector<std::string> run = stages_;
      if (round_ > 0 && run.size() == 2) run.erase(run.begin());  // later rounds: local only
      if (round_ > 0 && run.size() == 1 && is_global_backend(run[0])) run = {"nlopt:LN_COBYLA"};
      long long left = round_budget - 1;
      const std::uint64_t seed = options_.seed + static_cast<std::uint64_t>(round_);
      const RoundPlan plan{round_ == 0 ? options_.global_stages : 1, options_.local_starts};
      RoundHooks hooks;
      hooks.on_begin = [this](const std::string& name) { stage_name_ = name; };
      hooks.on_end = [this](const StageOutcome& outcome, const std::string& line) {
        last_stage_ = outcome;  // also when a later run is interrupted
        result_.stages.push_back(fmt::format("round {}: {}", round_, line));
      };
      (void)round_search(ev_, run, left, seed, plan, hooks);
    } catch (const EvaluationStop& s) {
      if (s.reason == EvaluationStop::Reason::interrupted) out.interrupted = true;
    }
    return out;
  }

  /// Adds to `to_add` the IC full_[i] unless it is active or already there; false once
  /// `add_per_round` are chosen.
  bool add_ic(std::vector<std::vector<double>>& to_add, std::size_t i) const {
    if (static_cast<int>(to_add.size()) >= options_.add_per_round) return false;
    for (const auto& a : active_)
      if (same_ic(a, full_[i])) return true;
    for (const auto& a : to_add)
      if (same_ic(a, full_[i])) return true;
    to_add.push_back(full_[i]);
    return true;
  }

  /// The new ICs above u_max in a scan (its peaks times `factor`), largest first.
  void add_by_peak(std::vector<std::vector<double>>& to_add, const ScanResult& sr, double factor) const {
    std::vector<std::size_t> by_u(full_.size());
    for (std::size_t i = 0; i < by_u.size(); ++i) by_u[i] = i;
    std::stable_sort(by_u.begin(), by_u.end(), [&](std::size_t a, std::size_t c) { return sr.peaks[a] > sr.peaks[c]; });
    for (std::size_t i : by_u)
      if (factor * sr.peaks[i] <= problem_.tuning.u_max || !add_ic(to_add, i)) break;
  }

  /// The exchange step: the ICs of the full-grid scan `cs` (tuning step) that join the active set
  /// — the worst new ones by cost when the full worst exceeds the active one by more than the
  /// tolerance, and those above u_max (peak × ρ).
  std::vector<std::vector<double>> exchange_step(const ScanResult& cs, double active_value, double rho) const {
    std::vector<std::size_t> order(full_.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cs.costs[a] > cs.costs[b]; });
    std::vector<std::vector<double>> to_add;
    for (std::size_t i : order) {  // the worst new ICs by cost
      if (cs.costs[i] <= active_value * (1.0 + options_.exchange_tolerance) + 1e-12 || !add_ic(to_add, i)) break;
    }
    const double u_max = problem_.tuning.u_max;
    const bool coarse_peak_ok = u_max <= 0 || rho * cs.peak_u <= u_max;
    if (!coarse_peak_ok) add_by_peak(to_add, cs, rho);
    return to_add;
  }

  /// The acceptance scan of θ: the full grid at the problem's step; keeps the best gains (feasible
  /// first, then by the full-grid value).
  Acceptance accept(const std::vector<double>& theta) {
    Acceptance a;
    std::vector<SimResult> runs;
    a.scan = scan(*check_all_, theta, full_, &runs);
    scan_sims_ += a.scan.simulations;
    checked_.push_back(theta);
    const double u_max = problem_.tuning.u_max;
    const auto& tv_max = problem_.tuning.max_total_variation;
    a.peak_ok = u_max <= 0 || a.scan.peak_u <= u_max;
    const bool tv_ok = !tv_max || a.scan.max_total_variation_rate <= *tv_max;
    a.ok = analytic_ok(theta) && a.peak_ok && tv_ok;
    double active_value = 0.0;
    for (const auto& c : pending_)
      if (c.theta == theta) active_value = c.active_value;
    if (!have_best_ || (a.ok && !best_feasible_) || (a.ok == best_feasible_ && a.scan.value < result_.best_full.value)) {
      result_.theta = theta;
      result_.best_full = a.scan;
      best_runs_ = std::move(runs);
      result_.best_active = active_value;
      best_feasible_ = a.ok;
      have_best_ = true;
    }
    result_.stages.push_back(fmt::format("acceptance: full grid at step {:g}: worst {}, peak |u| {:.6g}{}",
                                         check_sim_.settings.step,
                                         std::isfinite(a.scan.worst_settling) ? fmt::format("{:.4g} s", a.scan.worst_settling)
                                                                              : std::string("not settled"),
                                         a.scan.peak_u,
                                         a.ok ? ": accepted" : (a.peak_ok ? ": fails a constraint" : ": above u_max")));
    return a;
  }

  /// The best gains' acceptance scan as the verifier's scenario runs: the scenario's own ICs,
  /// which come first in full_ (full_initial_conditions).
  std::shared_ptr<const GivenScenarioRuns> scenario_runs() {
    const std::vector<std::vector<double>> ics = problem_.scenario.initial_conditions();
    if (best_runs_.size() != full_.size() || ics.size() > full_.size()) return nullptr;
    auto g = std::make_shared<GivenScenarioRuns>();
    g->controllers = result_.specs;
    g->options = check_sim_;
    g->ics = ics;
    g->results.assign(std::make_move_iterator(best_runs_.begin()),
                      std::make_move_iterator(best_runs_.begin() + static_cast<long>(ics.size())));
    best_runs_.clear();
    return g;
  }

  bool was_checked(const std::vector<double>& theta) const {
    return std::find(checked_.begin(), checked_.end(), theta) != checked_.end();
  }

  /// After the rounds: no accepted gains yet, the earlier candidates, latest first (the search
  /// stopped on one that fails at the problem's step). Then never worse than where the search
  /// started or passed: a min–max over a growing active set can end on gains whose full-grid
  /// worst case is above an earlier incumbent's or the start's. The start and the earlier
  /// incumbents whose full-grid value (tuning step) beats the accepted one are scanned at the
  /// problem's step, best first; accept() keeps the best feasible.
  void rescan_candidates(const std::vector<double>& theta0) {
    for (std::size_t k = pending_.size(); k-- > 0 && !best_feasible_;) {
      if (was_checked(pending_[k].theta)) continue;
      (void)accept(pending_[k].theta);
    }
    std::vector<Candidate> by_full_value;
    by_full_value.push_back({theta0, 0.0, result_.start_full.value});
    for (const auto& c : pending_) by_full_value.push_back(c);
    std::stable_sort(by_full_value.begin(), by_full_value.end(),
                     [](const Candidate& a, const Candidate& b) { return a.full_value < b.full_value; });
    for (const auto& c : by_full_value) {
      if (have_best_ && best_feasible_ && !(c.full_value < result_.best_full.value)) break;
      if (was_checked(c.theta)) continue;
      (void)accept(c.theta);
    }
  }

  /// u_max restoration: no accepted gains, and the best fails only u_max at the problem's step
  /// (found on the disturbance-free helicopter pitch loop: a default run of 1500 evaluations ended
  /// 0.01 % above u_max, its last rounds unable to regain feasibility on the grown active set).
  /// u0 is linear in the k_i (SearchSpace::scale_nominal_part), so the nominal part is scaled
  /// down by the first factor of kRestoreScales whose full-grid scan at the problem's step is
  /// feasible; accept() keeps it.
  void restore_u_max() {
    const auto& tv_max = problem_.tuning.max_total_variation;
    if (!have_best_ || best_feasible_ || !(problem_.tuning.u_max > 0) ||
        !(result_.best_full.peak_u > problem_.tuning.u_max) ||
        (tv_max && !(result_.best_full.max_total_variation_rate <= *tv_max)) || !analytic_ok(result_.theta))
      return;
    const std::vector<double> base = result_.theta;
    for (double factor : kRestoreScales) {
      const auto theta = space_.scale_nominal_part(base, factor);
      // Smaller factors only lower the Hurwitz coefficients further.
      if (!theta || !analytic_ok(*theta)) break;
      result_.stages.push_back(fmt::format("u_max restoration: nominal gains k x {:g}", factor));
      if (accept(*theta).ok) break;
    }
  }

  const Problem& problem_;
  const TuneOptions& options_;
  const SearchSpace space_;
  const std::vector<std::string> stages_;
  /// The objective's (tuning step), and the full-grid scans': the verifier's (problem step, whole
  /// horizon), so that the accepted gains' scan is the final verification's grid
  /// (GivenScenarioRuns); the objective's other settings only save time and change no settling time.
  const SimOptions sim_, check_sim_;
  const bool two_steps_;
  const std::vector<std::vector<double>> full_;
  std::vector<std::vector<double>> active_;
  nlohmann::json header_;
  Evaluator ev_;
  const std::chrono::steady_clock::time_point t0_;
  int round_ = 0;
  std::string stage_name_;
  TuneResult result_;
  std::optional<SettlingObjective> check_all_;  ///< the acceptance scans' objective (full grid, problem step)
  std::vector<SimResult> best_runs_;           ///< result_.best_full's runs (full_, in order)
  double last_checkpoint_ = -1.0;              ///< elapsed() at the last periodic checkpoint
  std::vector<double> u_cur_;                    ///< where the next round starts (unit cube)
  long long scan_sims_ = 0;
  bool have_best_ = false, best_feasible_ = false;
  std::vector<Candidate> pending_;               ///< incumbents the exchange scan agreed with, in order
  std::vector<std::vector<double>> checked_;     ///< θ scanned at the problem's step, in order
  StageOutcome last_stage_;                      ///< the last back end run's outcome
  std::optional<std::pair<double, double>> stalled_round_;  ///< a round's start and best value when it
                                                            ///< improved by less than 1 %

  /// Why the search stopped (TuneResult::search_stop), from how the round loop ended.
  void explain_stop(bool interrupted, bool round_limit);
};

void Pipeline::explain_stop(bool interrupted, bool round_limit) {
  SearchStop& s = result_.search_stop;
  const std::string last = last_stage_.message.empty() ? std::string("none") : last_stage_.message;
  if (interrupted) {
    s.reason = "interrupted";
    s.detail = fmt::format("stopped by a signal after {} of {} evaluations; the best gains so far are kept",
                           ev_.evaluations(), options_.budget);
  } else if (ev_.evaluations() >= options_.budget) {
    s.reason = "budget";
    s.detail = fmt::format("all {} evaluations spent; the last stage: {}{}", options_.budget, last,
                           last_stage_.stop == StageStop::converged ? "" : " (a larger --budget may find better gains)");
  } else if (stalled_round_) {
    s.reason = "converged";
    s.detail = fmt::format("round {} improved the objective on the active set by less than 1 % ({:.6g} -> {:.6g}), "
                           "with nothing new on the full grid; the last stage: {}",
                           result_.rounds - 1, stalled_round_->first, stalled_round_->second, last);
  } else if (round_limit) {
    s.reason = "round_limit";
    s.detail = fmt::format("max_rounds = {} reached after {} of {} evaluations; the last stage: {}",
                           options_.max_rounds, ev_.evaluations(), options_.budget, last);
  } else {
    s.reason = "other";
    s.detail = fmt::format("the search ended after {} of {} evaluations; the last stage: {}", ev_.evaluations(),
                           options_.budget, last);
  }
  s.last_stage_converged = last_stage_.stop == StageStop::converged;
  s.stalled_evaluations = result_.stalled_evaluations;
}

TuneResult Pipeline::run() {
  // The start gains on the full grid (at the tuning step: for the summary only).
  SettlingObjective start_obj(problem_, space_, active_, sim_, options_.threads);
  result_.constraint_names = start_obj.constraint_names();
  const std::vector<double> theta0 = space_.start_theta();
  result_.start_full = scan(start_obj, theta0, full_);
  scan_sims_ = result_.start_full.simulations;
  u_cur_ = space_.to_unit(theta0);
  check_all_.emplace(problem_, space_, full_, check_sim_, options_.threads);
  bool interrupted = false, converged = false, round_limit = false;

  for (round_ = 0; round_ < options_.max_rounds; ++round_) {
    if (ev_.remaining() <= 0) break;
    stalled_round_.reset();
    SettlingObjective obj(problem_, space_, active_, sim_, options_.threads);
    const SettlingObjective check_obj(problem_, space_, active_, check_sim_, options_.threads);
    const double rho = problem_.tuning.u_max > 0 && two_steps_ ? peak_correction(obj, check_obj) : 1.0;
    result_.peak_corrections.push_back(rho);
    ev_.set_objective(&obj, round_);
    const long long remaining = ev_.remaining();
    const bool last = round_ + 1 == options_.max_rounds;
    const long long round_budget =
        last ? remaining : (round_ == 0 ? std::max<long long>(5, (options_.budget * 3) / 5)
                                        : std::max<long long>(std::min<long long>(remaining, 10), remaining / 2));
    const RoundSearch rs = search_round(round_budget);
    interrupted = rs.interrupted;
    if (!ev_.has_incumbent()) break;
    const std::vector<double> u_best = ev_.best_u();
    const std::vector<double> theta = space_.from_unit(u_best);
    const Evaluation active_best = ev_.best();
    u_cur_ = u_best;
    if (interrupted) {
      // Keep the round's incumbent if it beats what the scans found (judged on the active set).
      if (!have_best_ || (ev_.best_feasible() && !best_feasible_)) {
        result_.theta = theta;
        best_runs_.clear();  // not scanned
        result_.best_active = active_best.value;
        best_feasible_ = ev_.best_feasible();
        have_best_ = true;
      }
      break;
    }
    result_.rounds = round_ + 1;

    // 1. The exchange method's scan: the full grid at the tuning step, compared with the active
    //    set in the same scan; the peak |u| with the round's correction ρ.
    const ScanResult cs = scan(obj, theta, full_);
    scan_sims_ += cs.simulations;
    const double active_value = subset_value(cs, full_, active_, horizon());
    std::vector<std::vector<double>> to_add = exchange_step(cs, active_value, rho);
    const bool final_round = last || ev_.remaining() <= 0;
    round_limit = last;
    if (!to_add.empty() && !final_round) {
      converged = false;
      for (auto& x : to_add) active_.push_back(std::move(x));
      continue;
    }
    pending_.push_back({theta, active_best.value, cs.value});
    const bool agrees = to_add.empty();
    // The full grid agrees with the active set. Spend what is left of the budget on another
    // local round from the incumbent while rounds still improve by more than 1 % (the
    // acceptance scan waits until the search stops: it costs h_tune/h full-grid scans).
    const bool improving = round_ == 0 || active_best.value < rs.start_value * 0.99;
    if (!improving) stalled_round_ = std::pair{rs.start_value, active_best.value};
    if (agrees && improving && !final_round) {
      converged = true;
      continue;
    }

    // 2. Acceptance: the full grid at the problem's step, where uchosma-verify checks u_max and
    //    the total variation (the active set's values were estimates at the tuning step).
    const Acceptance a = accept(pending_.back().theta);
    if (!a.ok && !a.peak_ok && two_steps_ && !final_round) {
      // u_max fails at the problem's step: the ICs above it join the active set (those not yet
      // in it), and the next round measures ρ on this incumbent.
      converged = false;
      add_by_peak(to_add, a.scan, 1.0);
      for (auto& x : to_add) active_.push_back(std::move(x));
      continue;
    }
    converged = a.ok && agrees;
    break;
  }
  if (!interrupted) {
    rescan_candidates(theta0);
    restore_u_max();
  }

  result_.active_size = active_.size();
  result_.evaluations = ev_.evaluations();
  result_.budget = options_.budget;
  {
    const std::vector<LogEntry>& lg = ev_.log();
    std::size_t k = lg.size();
    while (k > 1 && lg[k - 1].round == lg[k - 2].round && lg[k - 1].best == lg[k - 2].best) --k;
    result_.stalled_evaluations = static_cast<long long>(lg.size() - k);
  }
  explain_stop(interrupted, round_limit);
  result_.replayed = ev_.replayed();
  result_.simulations = scan_sims_;
  for (const auto& e : ev_.log()) {
    result_.simulations += e.eval.simulations;
    result_.runs_ended_once_settled += e.eval.ended_once_settled;
  }
  result_.log = ev_.log();
  result_.feasible = have_best_ && best_feasible_;
  if (have_best_) {
    result_.specs = space_.specs(result_.theta);
    result_.binding = what_binds(problem_, space_, start_obj, result_.theta, result_.best_full);
    const int w = result_.best_full.worst_index;
    if (w >= 0 && static_cast<std::size_t>(w) < full_.size()) result_.worst_ic = full_[static_cast<std::size_t>(w)];
    result_.scenario_runs = scenario_runs();
  }
  result_.termination = interrupted ? Termination::interrupted
                        : !result_.feasible ? Termination::infeasible
                        : converged ? Termination::converged
                                    : Termination::budget;
  result_.checkpoint = make_checkpoint(!interrupted);
  if (options_.on_checkpoint) options_.on_checkpoint(result_.checkpoint);
  result_.elapsed_seconds = elapsed();
  return std::move(result_);
}

}  // namespace

TuneResult tune(const Problem& problem, const TuneOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  return Pipeline(problem, options).run();
}

std::string TuneResult::BriefReport() const {
  auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("not settled"); };
  return fmt::format(
      "termination {}; on the full grid ({} ICs): start at step {:g}: worst-case settling time {}, peak |u| {:.4g} "
      "-> tuned at step {:g} (the problem's): worst-case settling time {}, peak |u| {:.4g} (objective {:.4g} -> "
      "{:.4g}); {} rounds, active set {} ICs, {} of {} evaluations ({} replayed; the last round's best unchanged "
      "over its last {}), {} simulations, {:.1f} s; search stopped: {} ({})",
      to_string(termination), full_size, tune_step, num(start_full.worst_settling), start_full.peak_u, check_step,
      num(best_full.worst_settling), best_full.peak_u, start_full.value, best_full.value,
      rounds, active_size, evaluations, budget, replayed, stalled_evaluations, simulations, elapsed_seconds,
      search_stop.reason, search_stop.detail);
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
