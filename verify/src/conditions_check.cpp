#include "uchosma_verify/conditions_check.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "uchosma/controllers/registry.hpp"
#include "uchosma/controllers/uchosma.hpp"
#include "uchosma/plants/state_space.hpp"
#include "uchosma/problem/gains_json.hpp"
#include "uchosma/sim/summary.hpp"
#include "uchosma/theory/residuals.hpp"

namespace uchosma::verifier {

std::string_view to_string(ConditionsVerdict v) {
  switch (v) {
    case ConditionsVerdict::holds: return "holds";
    case ConditionsVerdict::fails: return "fails";
    case ConditionsVerdict::not_covered: return "not_covered";
  }
  return "?";
}

std::string LoopConditions::not_covered() const {
  if (!report) return note;
  return report->not_covered.value_or("");
}

bool ConditionsCheck::all_hold() const {
  return std::all_of(loops.begin(), loops.end(), [](const LoopConditions& l) {
    return !l.report || l.report->all_hold();
  });
}

ConditionsVerdict ConditionsCheck::verdict() const {
  bool covered = true;
  for (const auto& l : loops) {
    if (!l.applies()) covered = false;
    else if (!l.report->all_hold()) return ConditionsVerdict::fails;
  }
  return covered ? ConditionsVerdict::holds : ConditionsVerdict::not_covered;
}

std::string ConditionsCheck::failing() const {
  std::string out;
  for (const auto& l : loops) {
    if (!l.applies()) continue;
    for (const auto& c : l.report->conditions)
      if (!c.holds) out += fmt::format("{}{} (loop {})", out.empty() ? "" : ", ", c.id, l.loop);
  }
  return out;
}

std::string ConditionsCheck::uncovered() const {
  std::string out;
  for (const auto& l : loops)
    if (!l.applies()) out += fmt::format("{}loop {} ({})", out.empty() ? "" : "; ", l.loop, l.not_covered());
  return out;
}

DeltaObservation observe_delta(const Problem& problem, int samples) {
  DeltaObservation obs;
  obs.declared = problem.disturbance.Delta;
  const Plant& plant = *problem.plant;
  const int nx = plant.state_dim();
  const auto loops = plant.loops();
  const int nl = static_cast<int>(loops.size());
  const std::vector<double> e0(plant.chain_dim(), 0.0);
  std::vector<double> x(nx), v(nl), F(nl);

  // F_l(t) on e = 0 with the chain input that holds e there (v = −F, found by a few fixed-point
  // sweeps: F depends on v only through model mismatch).
  auto lumped_at = [&](double t, std::vector<double>& out) {
    plant.state_from_chain(t, e0.data(), x.data());
    std::fill(v.begin(), v.end(), 0.0);
    for (int it = 0; it < 4; ++it) {
      plant.lumped_disturbance(t, x.data(), v.data(), out.data());
      for (int l = 0; l < nl; ++l) v[l] = -out[l];
    }
  };

  const double T = problem.scenario.horizon;
  samples = std::max(samples, 3);
  const double dt = T / (samples - 1);
  const double h = std::min(1e-5, dt / 4);
  std::vector<double> Fp(nl), Fm(nl);
  double worst = 0.0;
  for (int s = 0; s < samples; ++s) {
    const double t = s * dt;
    // One-sided at t = 0 (the problem starts there), central elsewhere.
    const double tm = std::max(0.0, t - h), tp = t + h;
    lumped_at(tp, Fp);
    lumped_at(tm, Fm);
    for (int l = 0; l < nl; ++l) {
      const double rate = (Fp[l] - Fm[l]) / (tp - tm);
      if (std::isfinite(rate)) worst = std::max(worst, std::abs(rate));
    }
  }
  obs.observed = worst;
  obs.samples = samples;
  return obs;
}

ScenarioRate scenario_rate(const Problem& problem, const ClosedLoop& loop, const std::vector<const SimResult*>& runs,
                           const std::vector<const std::vector<double>*>& ics, const std::vector<const char*>& sources) {
  ScenarioRate s;
  s.declared = problem.disturbance.Delta;
  if (!loop.plant->has_lumped_rate()) {
    s.unavailable = loop.plant->lumped_rate_unavailable();
    return s;
  }
  const std::optional<RunsRatePeak> peak = lumped_rate_peak(runs);
  if (!peak) {
    s.unavailable = "no run observed it (none was simulated, or none reached a finite point)";
    return s;
  }
  const std::size_t i = static_cast<std::size_t>(peak->index);
  s.observed = peak->peak.value;
  s.t = peak->peak.t;
  s.x = peak->peak.x;
  s.ic = *ics[i];
  s.source = sources[i];
  s.runs = peak->runs;
  if (!s.too_small()) return s;
  const auto loops = problem.plant->loops();
  for (std::size_t l = 0; l < loop.controllers.size(); ++l)
    if (const SuperTwistingSplit* st = loop.controllers[l]->super_twisting())
      s.sta_gain_observed.emplace_back(loops[l].name, check_lemma1(st->gains, *s.observed).conditions);
  return s;
}

ScenarioRate observe_scenario_rate(const Problem& problem, int threads) {
  const ClosedLoop loop = make_closed_loop(problem);
  SimOptions o = sim_options_from_problem(problem);
  o.lumped_rate = true;
  const std::vector<std::vector<double>> ics = problem.scenario.initial_conditions();
  std::vector<BatchJob> jobs;
  for (const auto& ic : ics) jobs.push_back({ic, nullptr});
  const BatchSummary batch = simulate_batch(loop, jobs, o, threads);
  std::vector<const SimResult*> runs;
  std::vector<const std::vector<double>*> from;
  const std::size_t grid = problem.scenario.ic_box.empty() ? 0 : ics.size() - problem.scenario.ics.size();
  std::vector<const char*> sources;
  for (std::size_t i = 0; i < ics.size(); ++i) {
    runs.push_back(&batch.results[i]);
    from.push_back(&ics[i]);
    sources.push_back(i < grid ? "grid" : "explicit ics");
  }
  return scenario_rate(problem, loop, runs, from, sources);
}

Problem with_estimated_delta(const Problem& problem, ScenarioRate* rate) {
  if (!rate->observed)
    throw std::runtime_error("Delta = \"estimate\": the lumped disturbance's rate was not observed: " + rate->unavailable);
  Problem p = problem;
  p.disturbance.Delta = *rate->observed * problem.disturbance.Delta_margin;
  rate->estimated = true;
  rate->margin = problem.disturbance.Delta_margin;
  rate->declared = p.disturbance.Delta;
  rate->sta_gain_observed.clear();
  return p;
}

nlohmann::json to_json(const ScenarioRate& s) {
  nlohmann::json j = {{"declared", s.declared},
                      {"observed", s.observed ? nlohmann::json(*s.observed) : nlohmann::json(nullptr)},
                      {"estimated", s.estimated},
                      {"too_small", s.too_small()}};
  if (s.estimated) j["margin"] = s.margin;
  if (!s.observed) {
    j["unavailable"] = s.unavailable;
    return j;
  }
  j["t"] = s.t;
  j["x"] = s.x;
  j["ic"] = s.ic;
  j["source"] = s.source;
  j["runs"] = s.runs;
  nlohmann::json loops = nlohmann::json::array();
  for (const auto& [name, conds] : s.sta_gain_observed) {
    nlohmann::json cs = nlohmann::json::array();
    for (const Condition& c : conds)
      cs.push_back({{"id", c.id}, {"holds", c.holds}, {"value", c.value}, {"bound", c.bound},
                    {"margin", c.margin}, {"text", c.text}});
    loops.push_back({{"loop", name}, {"conditions", cs}});
  }
  j["sta_gain_observed"] = loops;
  return j;
}

namespace {

// The super-twisting conditions on the gains the law has (not a Theorem 1 condition, so a
// warning): φ1 ≈ μ1⌈σ⌋^{1/2} near σ = 0 and φ2's discontinuous term is (μ1²/2) sign σ, so the
// effective super-twisting gains are λ1 μ1 and λ2 μ1²/2, and the classical conditions are
// λ1 μ1 > 2√Δ and λ2 μ1²/2 > Δ. Theorem 1 states them for μ1 = 1 (λ1 > 2√Δ, λ2 > 2Δ); with
// μ1 < 1 they can fail while Theorem 1's hold, and σ need not converge (found on a tune with μ
// free: tuner/README.md; the tuner enforces them). Empty when they hold or Theorem 1's fail
// (those are reported as conditions already).
std::optional<std::string> mu_scaled_warning(const std::string& loop, const SuperTwistingGains& g, double Delta) {
  const std::vector<Residual> rs = super_twisting_residuals(g, Delta);
  if (!(residual(rs, "sta_gain_1") < 0.0) || !(residual(rs, "sta_gain_2") < 0.0)) return std::nullopt;
  const double bound1 = 2.0 * std::sqrt(Delta);
  const double k1 = g.lambda1 * g.mu1, k2 = g.lambda2 * g.mu1 * g.mu1 / 2.0;
  std::vector<std::string> fails;
  if (!(residual(rs, "sta_gain_1_mu") < 0.0))
    fails.push_back(fmt::format("lambda1 mu1 = {:.6g} <= 2 sqrt(Delta) = {:.6g}", k1, bound1));
  if (!(residual(rs, "sta_gain_2_mu") < 0.0))
    fails.push_back(fmt::format("lambda2 mu1^2/2 = {:.6g} <= Delta = {:.6g}", k2, Delta));
  if (fails.empty()) return std::nullopt;
  std::string list = fails[0];
  if (fails.size() > 1) list += " and " + fails[1];
  return fmt::format(
      "loop '{}': mu1 = {:.6g}: the super-twisting gains the law has fail the classical conditions "
      "({}); Theorem 1 states them for mu1 = 1, and its own conditions hold, but sigma need not "
      "converge: the Lemma 1 test decides",
      loop, g.mu1, list);
}

/// A state_space plant's relative degree r holds where b = L_g L_f^{r−1} h ≠ 0: b at t = 0 over
/// the scenario's initial conditions and the corners of its box. A zero, a non-finite value or a
/// change of sign (b is continuous, so it vanishes in between) means r is not constant over the
/// scenario: reported, not guessed (lib/src/plants/KEYS.md "state_space").
std::optional<std::string> relative_degree_warning(const Problem& problem) {
  const auto* ss = dynamic_cast<const StateSpacePlant*>(problem.plant.get());
  if (!ss) return std::nullopt;
  const int n = ss->state_dim();
  std::vector<std::vector<double>> points = problem.scenario.initial_conditions();
  const auto& box = problem.scenario.ic_box;
  if (static_cast<int>(box.size()) >= n && n <= 12)
    for (int c = 0; c < (1 << n); ++c) {
      std::vector<double> x(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = (c >> i) & 1 ? box[static_cast<std::size_t>(i)].second : box[static_cast<std::size_t>(i)].first;
      points.push_back(std::move(x));
    }
  const std::vector<double>* pos = nullptr;
  const std::vector<double>* neg = nullptr;
  double bpos = 0, bneg = 0;
  auto at = [&](const std::vector<double>& x) { return fmt::format("[{:.4g}]", fmt::join(x.begin(), x.begin() + n, ", ")); };
  const std::string what = fmt::format("L_g L_f^{} h (the input gain of relative degree {})", ss->relative_degree() - 1,
                                       ss->relative_degree());
  for (const auto& x : points) {
    if (static_cast<int>(x.size()) < n) continue;
    const double b = ss->input_gain(0.0, x.data());
    if (!std::isfinite(b) || b == 0.0)
      return fmt::format("{} is {} at the initial condition {}: the relative degree is not {} there", what, b, at(x),
                         ss->relative_degree());
    if (b > 0 && !pos) pos = &x, bpos = b;
    if (b < 0 && !neg) neg = &x, bneg = b;
  }
  if (pos && neg)
    return fmt::format("{} changes sign over the scenario ({:.4g} at {}, {:.4g} at {}), so it vanishes in between: "
                       "the relative degree is not constant on the scenario's box",
                       what, bpos, at(*pos), bneg, at(*neg));
  return std::nullopt;
}

}  // namespace

std::optional<DeltaBoxCheck> check_delta_box(const Problem& problem) {
  const DisturbanceSettings& ds = problem.disturbance;
  if (ds.Delta_box.empty()) return std::nullopt;
  DeltaBoxCheck c;
  c.box = ds.Delta_box;
  c.states = problem.plant->state_names();
  c.t_hi = problem.scenario.horizon;
  c.u_max = ds.Delta_u_max;
  c.is_Delta = ds.Delta_bound;
  RateBox box;
  box.x = c.box;
  box.t_hi = c.t_hi;
  box.u_max = c.u_max;
  c.bound = lumped_rate_box_bound(problem.plant->lumped_rate_slot(), box, &c.unavailable);
  return c;
}

void check_runs_inside(DeltaBoxCheck* box, const std::vector<const SimResult*>& runs, double peak_u) {
  const std::size_t n = box->box.size();
  std::vector<double> lo(n, std::numeric_limits<double>::infinity()), hi(n, -std::numeric_limits<double>::infinity());
  bool tracked = false;
  for (const SimResult* r : runs)
    if (r->state_bounds && r->state_bounds->min.size() == n) {
      tracked = true;
      for (std::size_t j = 0; j < n; ++j) {
        lo[j] = std::min(lo[j], r->state_bounds->min[j]);
        hi[j] = std::max(hi[j], r->state_bounds->max[j]);
      }
    }
  if (!tracked) return;
  box->runs_inside = "yes";
  box->runs_note.clear();
  if (peak_u > box->u_max) {
    box->runs_inside = "no";
    box->runs_note = fmt::format("peak |u| = {:.6g} exceeds Delta_u_max = {:.6g}", peak_u, box->u_max);
    return;
  }
  for (std::size_t j = 0; j < n; ++j) {
    const auto [blo, bhi] = box->box[j];
    const std::string name = j < box->states.size() ? box->states[j] : fmt::format("x{}", j + 1);
    if (lo[j] < blo || hi[j] > bhi) {
      box->runs_inside = "no";
      box->runs_note = fmt::format("{} ranged over [{:.6g}, {:.6g}] in the runs, outside [{:.6g}, {:.6g}]", name, lo[j],
                                   hi[j], blo, bhi);
      return;
    }
  }
}

ConditionsCheck check_conditions(const Problem& problem) {
  ConditionsCheck check;
  check.problem = problem.name;
  const auto loops = problem.plant->loops();
  const double Delta = problem.disturbance.Delta;
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const ControllerSpec& spec = problem.controllers.at(l);
    LoopConditions lc;
    lc.loop = loops[l].name;
    lc.order = loops[l].order;
    lc.kind = spec.kind;
    lc.controller = controller_to_json(spec, loops[l].order);
    const auto controller = make_controller(spec, loops[l].order);
    if (const auto* u = dynamic_cast<const UchosmaController*>(controller.get())) {
      lc.report = check_uchosma(u->gains(), Delta);  // Theorem 1, or §13 for variant fixed_time
      if (auto w = mu_scaled_warning(lc.loop, u->gains().sta, Delta)) check.warnings.push_back(*w);
    } else if (const SuperTwistingSplit* st = controller->super_twisting();
               st != nullptr && controller->augmented_dim() == 1) {
      lc.report = check_lemma1(st->gains, Delta);
      if (auto w = mu_scaled_warning(lc.loop, st->gains, Delta)) check.warnings.push_back(*w);
    } else {
      lc.note = fmt::format(
          "kind '{}' has no analytic conditions in Theorem 1 or Lemma 1; only simulation "
          "can assess it",
          spec.kind);
    }
    check.loops.push_back(std::move(lc));
  }
  if (dynamic_cast<const StateSpacePlant*>(problem.plant.get())) check.normal_form = problem.plant->describe();
  if (auto w = relative_degree_warning(problem)) check.warnings.push_back(*w);
  check.delta = observe_delta(problem);
  check.delta_box = check_delta_box(problem);
  if (const auto& b = check.delta_box; b && b->bound && !b->is_Delta) {
    const RateBoxBound& rb = *b->bound;
    if (problem.disturbance.Delta < rb.attained * (1.0 - 1e-9))
      check.warnings.push_back(fmt::format(
          "declared Delta = {:.6g} is below |dF/dt| = {:.6g}, a value the rate takes in Delta_box (t = {:.6g}, x = {}, "
          "u = {:.6g}): Assumption 2 fails wherever the loop comes near it",
          problem.disturbance.Delta, rb.attained, rb.attained_t, nlohmann::json(rb.attained_x).dump(), rb.attained_u));
    else if (problem.disturbance.Delta < rb.bound)
      check.warnings.push_back(fmt::format(
          "declared Delta = {:.6g} is below the interval bound {:.6g} of |dF/dt| over Delta_box (the rate reaches "
          "{:.6g} there): the box does not prove it",
          problem.disturbance.Delta, rb.bound, rb.attained));
  }
  if (check.delta.too_small()) {
    check.warnings.push_back(fmt::format(
        "declared Delta = {:.6g} is below the disturbance rate observed on the reference "
        "trajectory ({:.6g}); the super-twisting conditions are then checked against a bound "
        "that does not hold",
        check.delta.declared, check.delta.observed));
  }
  return check;
}

namespace {

nlohmann::json condition_json(const Condition& c) {
  return {{"id", c.id},       {"holds", c.holds}, {"value", c.value},
          {"bound", c.bound}, {"margin", c.margin}, {"text", c.text}};
}

nlohmann::json loop_json(const LoopConditions& l) {
  nlohmann::json j;
  j["loop"] = l.loop;
  j["controller"] = l.controller;
  j["conditions"] = nlohmann::json::array();
  if (l.report) {
    for (const auto& c : l.report->conditions) j["conditions"].push_back(condition_json(c));
    if (!l.report->hurwitz.coefficients.empty()) {
      j["hurwitz"] = {{"coefficients", l.report->hurwitz.coefficients},
                      {"holds", l.report->hurwitz.holds},
                      {"margin", l.report->hurwitz.margin}};
    }
    j["tmax_lemma1"] = l.report->tmax_lemma1;
    j["result"] = l.report->result;
    j["notes"] = l.report->notes;
    j["holds"] = l.report->all_hold();
  } else {
    j["result"] = nullptr;
    j["notes"] = nlohmann::json::array({l.note});
    j["holds"] = true;
  }
  j["applies"] = l.applies();
  j["not_covered"] = l.applies() ? nlohmann::json(nullptr) : nlohmann::json(l.not_covered());
  return j;
}

}  // namespace

nlohmann::json to_json(const ConditionsCheck& check) {
  nlohmann::json j;
  j["problem"] = check.problem;
  nlohmann::json loops = nlohmann::json::array();
  for (const auto& l : check.loops) loops.push_back(loop_json(l));
  if (!check.loops.empty()) {
    for (const char* key : {"controller", "conditions", "hurwitz", "tmax_lemma1", "result", "notes"}) {
      if (loops[0].contains(key)) j[key] = loops[0][key];
    }
  }
  j["Delta"] = {{"declared", check.delta.declared}, {"observed", check.delta.observed},
                {"samples", check.delta.samples}};
  if (const auto& b = check.delta_box) {
    nlohmann::json jb = {{"box", b->box},
                         {"t", {0.0, b->t_hi}},
                         {"u_max", b->u_max},
                         {"is_Delta", b->is_Delta},
                         {"runs_inside", b->runs_inside.empty() ? nlohmann::json(nullptr) : nlohmann::json(b->runs_inside)},
                         {"runs_note", b->runs_note}};
    if (b->bound)
      jb.update({{"bound", b->bound->bound},
                 {"cells", b->bound->cells},
                 {"splits", b->bound->splits},
                 {"attained", b->bound->attained},
                 {"attained_at", {{"t", b->bound->attained_t}, {"x", b->bound->attained_x}, {"u", b->bound->attained_u}}},
                 {"unavailable", nullptr}});
    else
      jb.update({{"bound", nullptr}, {"unavailable", b->unavailable}});
    j["Delta"]["box"] = jb;
  }
  j["loops"] = loops;
  j["warnings"] = check.warnings;
  if (!check.normal_form.empty()) j["normal_form"] = check.normal_form;
  j["holds"] = check.all_hold();
  j["applies"] = std::all_of(check.loops.begin(), check.loops.end(),
                             [](const LoopConditions& l) { return l.applies(); });
  j["verdict"] = std::string(to_string(check.verdict()));
  return j;
}

std::string describe(const DeltaBoxCheck& b) {
  std::string box;
  for (std::size_t j = 0; j < b.box.size(); ++j)
    box += fmt::format("{}{} in [{:.6g}, {:.6g}]", j ? ", " : "", j < b.states.size() ? b.states[j] : fmt::format("x{}", j + 1),
                       b.box[j].first, b.box[j].second);
  std::string out = fmt::format("Delta box ({}, t in [0, {:.6g}], |u| <= {:.6g}): ", box, b.t_hi, b.u_max);
  if (!b.bound) return out + "no interval bound: " + b.unavailable;
  const RateBoxBound& r = *b.bound;
  out += fmt::format("|dF/dt| <= {:.6g} by interval arithmetic over {} cells{}; it reaches {:.6g} (t = {:.6g}, x = {}, u = {:.6g})",
                     r.bound, r.cells, b.is_Delta ? " (the declared Delta = \"bound\")" : "", r.attained, r.attained_t,
                     nlohmann::json(r.attained_x).dump(), r.attained_u);
  if (!b.runs_inside.empty())
    out += "; the runs stayed in the box: " + b.runs_inside + (b.runs_note.empty() ? "" : " (" + b.runs_note + ")");
  return out;
}

std::string format_table(const ConditionsCheck& check) {
  std::ostringstream out;
  out << fmt::format("Problem {}: Theorem 1 / Lemma 1 conditions\n", check.problem);
  if (!check.normal_form.empty()) out << "plant: " << check.normal_form << "\n";
  for (const auto& l : check.loops) {
    out << fmt::format("\nloop {} (order {}, controller {})\n", l.loop, l.order, l.kind);
    if (!l.report) {
      out << "  " << l.note << "\n";
      continue;
    }
    out << "  conditions of " << l.report->result << "\n";
    if (!l.applies())
      out << "  NOT COVERED: " << l.not_covered()
          << ".\n  The conditions below are shown for reference only: they certify nothing for this law.\n";
    out << fmt::format("  {:<16} {:<6} {:>12} {:>12} {:>12}\n", "condition", "holds", "value",
                       "bound", "margin");
    for (const auto& c : l.report->conditions) {
      out << fmt::format("  {:<16} {:<6} {:>12.6g} {:>12.6g} {:>12.6g}\n", c.id,
                         c.holds ? "yes" : "NO", c.value, c.bound, c.margin);
      out << "      " << c.text << "\n";
    }
    if (!l.report->hurwitz.coefficients.empty()) {
      std::string coeffs;
      for (double a : l.report->hurwitz.coefficients) coeffs += fmt::format(" {:.6g}", a);
      out << fmt::format("  Hurwitz coefficients a_1..a_n:{}  (margin {:.6g})\n", coeffs,
                         l.report->hurwitz.margin);
    }
    out << fmt::format(
        "  Lemma 1 T_max as printed: {:.6g} s (a claim of the paper, tested by the full "
        "verifier, not a proven bound)\n",
        l.report->tmax_lemma1);
    for (const auto& n : l.report->notes) out << "  note: " << n << "\n";
  }
  out << fmt::format(
      "\nDelta: declared {:.6g}, observed on the reference trajectory {:.6g} ({} samples)\n",
      check.delta.declared, check.delta.observed, check.delta.samples);
  if (const auto& b = check.delta_box) out << describe(*b) << "\n";
  for (const auto& w : check.warnings) out << "warning: " << w << "\n";
  switch (check.verdict()) {
    case ConditionsVerdict::holds: out << "verdict: every analytic condition holds\n"; break;
    case ConditionsVerdict::fails: out << "verdict: at least one condition FAILS\n"; break;
    case ConditionsVerdict::not_covered: {
      std::string names;
      for (const auto& l : check.loops)
        if (!l.applies()) names += (names.empty() ? "" : ", ") + l.loop;
      out << "verdict: NOT COVERED: no analytic result (Theorem 1, Lemma 1, docs/theory.md §13) covers the law of loop "
          << names << " (see above); nothing is certified analytically\n";
      break;
    }
  }
  return out.str();
}

}  // namespace uchosma::verifier
