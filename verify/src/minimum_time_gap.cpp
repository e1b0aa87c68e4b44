// The minimum-time gap (minimum_time_gap.hpp).
#include "uchosma_verify/minimum_time_gap.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "uchosma/sim/parallel_for.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma/theory/minimum_time.hpp"

namespace uchosma::verifier {

MinimumTimeGap minimum_time_gap(const Problem& problem, double u_max, const std::vector<std::vector<double>>& ics,
                                const std::vector<double>& worst_ic, int threads) {
  MinimumTimeGap gap;
  gap.u_max = u_max;
  gap.worst_ic = worst_ic;
  if (!(u_max > 0.0)) {
    gap.why = "no actuator bound (tuning.u_max): any controller could settle arbitrarily fast";
    return gap;
  }
  const Plant& plant = *problem.plant;
  const auto loops = plant.loops();
  if (ics.empty() || ics.front().size() != static_cast<std::size_t>(plant.ic_dim())) {
    gap.why = "the initial conditions carry augmented (super-twisting) coordinates; the bound is stated for chains";
    return gap;
  }
  // The loops the metrics measure, as the simulation resolves them (empty: every loop).
  std::vector<int> measured = sim_options_from_problem(problem).measured_loops;
  if (measured.empty())
    for (std::size_t l = 0; l < loops.size(); ++l) measured.push_back(static_cast<int>(l));
  std::vector<int> offsets(loops.size(), 0);
  for (std::size_t l = 1; l < loops.size(); ++l) offsets[l] = offsets[l - 1] + loops[l - 1].order;
  // Per loop: the plant's state-independent rate bound, or else a reachable box per start.
  std::vector<bool> reachable;
  for (int l : measured) {
    const std::optional<double> A = plant.chain_rate_bound(l, u_max, problem.scenario.horizon);
    reachable.push_back(!A || !(*A > 0.0));
    gap.rate_bounds.push_back(A && *A > 0.0 ? *A : 0.0);
    gap.rate_sources.push_back(reachable.back() ? "reachable box" : "state-independent");
  }
  const bool physical = plant.physical_initial_conditions();
  const bool any_reachable = std::find(reachable.begin(), reachable.end(), true) != reachable.end();
  // The chain coordinates of an initial condition at t = 0, and its physical state where a
  // reachable box needs it.
  auto states_of = [&](const std::vector<double>& ic, std::vector<double>* x, std::vector<double>* e) {
    x->assign(static_cast<std::size_t>(plant.state_dim()), 0.0);
    e->assign(static_cast<std::size_t>(plant.chain_dim()), 0.0);
    if (physical) {
      *x = ic;
      plant.chain_from_state(0.0, x->data(), e->data());
    } else {
      *e = ic;
      if (any_reachable) plant.state_from_chain(0.0, e->data(), x->data());
    }
  };
  // One start's bound: the largest over the measured loops, each loop's box and method, or the
  // reason there is none. Pure, so the starts run in parallel and are reduced in order below.
  struct Outcome {
    double time = 0.0;
    std::vector<ReachableMinimumTime> boxes;
    std::vector<MinimumTimeMethod> methods;
    std::string failure;
  };
  // `any_order`: chains of order ≥ 4 with a state-independent A get the support-function bound
  // of the whole chain (milliseconds per start: for the two reported starts only, below).
  auto bound = [&](const std::vector<double>& ic, bool any_order) {
    Outcome out;
    std::vector<double> x, all;
    try {
      states_of(ic, &x, &all);
    } catch (const std::exception& ex) {
      out.failure = fmt::format("no physical state for the start {}: {}", nlohmann::json(ic).dump(), ex.what());
      return out;
    }
    out.boxes.assign(measured.size(), ReachableMinimumTime{});
    for (std::size_t m = 0; m < measured.size(); ++m) {
      const int l = measured[m];
      MinimumTimeBound b;
      if (reachable[m]) {
        ReachableMinimumTime r = reachable_minimum_time(plant, l, x, u_max, problem.scenario.eps, problem.scenario.horizon);
        if (!r.computed) {
          out.failure = fmt::format("plant '{}' states no bound on loop {}'s rate from the start {}: {}", plant.kind(),
                                    loops[static_cast<std::size_t>(l)].name, nlohmann::json(ic).dump(), r.why);
          return out;
        }
        b.time = r.time;
        b.method = r.method;
        out.boxes[m] = std::move(r);
      } else {
        const auto begin = all.begin() + offsets[static_cast<std::size_t>(l)];
        const std::vector<double> e(begin, begin + loops[static_cast<std::size_t>(l)].order);
        b = any_order && e.size() >= 4 ? min_time_to_box_any_order(e, gap.rate_bounds[m], problem.scenario.eps)
                                       : min_time_to_box(e, gap.rate_bounds[m], problem.scenario.eps);
      }
      out.methods.push_back(b.method);
      out.time = std::max(out.time, b.time);
    }
    return out;
  };
  // The worst case's start first, then the scenario's (a reachable box per start costs a few ms).
  const bool with_worst = worst_ic.size() == ics.front().size();
  std::vector<const std::vector<double>*> starts;
  if (with_worst) starts.push_back(&worst_ic);
  for (const auto& ic : ics) starts.push_back(&ic);
  std::vector<Outcome> outcomes(starts.size());
  parallel_for(starts.size(), threads, [&](std::size_t i) { outcomes[i] = bound(*starts[i], false); });
  std::string failure;  // the first start (in that order) and loop without a bound
  for (const Outcome& o : outcomes)
    if (failure.empty()) failure = o.failure;
  if (!failure.empty()) {
    MinimumTimeGap none;
    none.u_max = u_max;
    none.worst_ic = worst_ic;
    none.why = failure;
    return none;
  }
  // methods: the method of the bound for each loop (order 3 can, in principle, fall back per
  // initial condition to the order-2 bound; fallbacks counts those over `ics`).
  gap.methods.assign(measured.size(), "");
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    Outcome& o = outcomes[i];
    const bool scenario_start = !with_worst || i > 0;
    for (std::size_t m = 0; m < o.methods.size(); ++m) {
      if (o.methods[m] != MinimumTimeMethod::fallback_order2) gap.methods[m] = describe(o.methods[m]);
      else if (scenario_start) ++gap.fallbacks;
    }
    if (!scenario_start) {
      gap.at_worst_ic = o.time;
      gap.reachable_at_worst_ic = std::move(o.boxes);
    } else if (gap.hardest_ic.empty() || o.time > gap.over_scenario) {
      gap.over_scenario = o.time;
      gap.hardest_ic = *starts[i];
      gap.reachable_at_hardest_ic = std::move(o.boxes);
    }
  }
  // Orders ≥ 4 with a state-independent A: the two reported starts again with the whole chain's
  // bound (the hardest start stays the one the sub-chain bounds chose).
  bool high_order = false;
  for (std::size_t m = 0; m < measured.size(); ++m)
    high_order = high_order || (!reachable[m] && loops[static_cast<std::size_t>(measured[m])].order >= 4);
  if (high_order) {
    std::vector<const std::vector<double>*> two;
    if (with_worst) two.push_back(&worst_ic);
    two.push_back(&gap.hardest_ic);
    std::vector<Outcome> again(two.size());
    parallel_for(two.size(), threads, [&](std::size_t i) { again[i] = bound(*two[i], true); });
    if (with_worst) gap.at_worst_ic = std::max(gap.at_worst_ic, again.front().time);
    gap.over_scenario = std::max(gap.over_scenario, again.back().time);
    for (std::size_t m = 0; m < again.back().methods.size(); ++m)
      if (again.back().methods[m] == MinimumTimeMethod::support_function) gap.methods[m] = describe(again.back().methods[m]);
  }
  // A reachable loop's rate bound is its box's at the hardest start.
  for (std::size_t m = 0; m < measured.size(); ++m)
    if (reachable[m] && m < gap.reachable_at_hardest_ic.size()) gap.rate_bounds[m] = gap.reachable_at_hardest_ic[m].A;
  for (auto& m : gap.methods)
    if (m.empty()) m = describe(MinimumTimeMethod::fallback_order2);
  gap.computed = true;
  return gap;
}

namespace {

nlohmann::json to_json(const std::vector<ReachableMinimumTime>& boxes, const std::vector<std::string>& sources) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t m = 0; m < boxes.size(); ++m) {
    if (m >= sources.size() || sources[m] != "reachable box") {
      out.push_back(nullptr);
      continue;
    }
    const ReachableMinimumTime& r = boxes[m];
    nlohmann::json box = nlohmann::json::array();
    for (const auto& i : r.box) box.push_back({i.lo, i.hi});
    out.push_back({{"bound", r.time}, {"T", r.T}, {"A", r.A}, {"clamped", r.clamped}, {"box", box}});
  }
  return out;
}

}  // namespace

nlohmann::json to_json(const MinimumTimeGap& g) {
  if (!g.computed) {
    nlohmann::json j = {{"computed", false}, {"why", g.why}};
    if (!g.u_max_source.empty()) j["u_max_source"] = g.u_max_source;
    return j;
  }
  nlohmann::json j = {{"computed", true},
          {"u_max", g.u_max},
          {"rate_bounds", g.rate_bounds},
          {"methods", g.methods},
          {"fallbacks", g.fallbacks},
          {"rate_sources", g.rate_sources},
          {"disturbance", "state-independent: sup |d| over the horizon added to the actuator authority (sampled); "
                          "reachable box: d enclosed with the rest of e_n' over the box (interval arithmetic)"},
          {"over_scenario_is", "the largest bound over the scenario's grid starts (initial_conditions)"},
          {"reachable_at_worst_ic", to_json(g.reachable_at_worst_ic, g.rate_sources)},
          {"reachable_at_hardest_ic", to_json(g.reachable_at_hardest_ic, g.rate_sources)},
          {"worst_ic", g.worst_ic},
          {"at_worst_ic", g.at_worst_ic},
          {"hardest_ic", g.hardest_ic},
          {"over_scenario", g.over_scenario}};
  if (!g.u_max_source.empty()) j["u_max_source"] = g.u_max_source;
  return j;
}

std::string describe(const MinimumTimeGap& gap, const std::string& worst_settling) {
  if (!gap.computed) return "minimum-time bound not computed: " + gap.why;
  bool reachable = false;
  for (const std::string& r : gap.rate_sources) reachable = reachable || r == "reachable box";
  std::string rates;
  if (!reachable) {
    rates = fmt::format("rate bound{} {}: actuator authority plus sup |d|", gap.rate_bounds.size() > 1 ? "s" : "",
                        nlohmann::json(gap.rate_bounds).dump());
  } else {  // per start: |e_n'| over the box the runs from there cannot leave on [0, T]
    auto at = [](const std::vector<ReachableMinimumTime>& v) {
      for (const auto& r : v)
        if (!r.box.empty()) return fmt::format("A = {:.6g} on [0, {:.4g} s]", r.A, r.T);
      return std::string("-");
    };
    rates = fmt::format("rate bounds over each start's reachable box, interval arithmetic: {} from the worst case's "
                        "start, {} from the hardest",
                        at(gap.reachable_at_worst_ic), at(gap.reachable_at_hardest_ic));
  }
  // The u_max the problem states goes unsaid; one taken from the run is named.
  const std::string source =
      gap.u_max_source.empty() || gap.u_max_source == "tuning.u_max" ? "" : " (" + gap.u_max_source + ")";
  std::string text = fmt::format(
      "worst case {} from {}; any controller with |u| <= {:.6g}{} needs >= {:.4g} s from there, and >= {:.4g} s "
      "from the scenario's hardest start {} ({})",
      worst_settling, nlohmann::json(gap.worst_ic).dump(), gap.u_max, source, gap.at_worst_ic, gap.over_scenario,
      nlohmann::json(gap.hardest_ic).dump(), rates);
  // Say how the bound was obtained where it is not the closed form of orders 1 and 2.
  std::string how;
  for (const std::string& m : gap.methods)
    if (m != describe(MinimumTimeMethod::closed_form) && how.find(m) == std::string::npos)
      how += (how.empty() ? "" : "; ") + m;
  if (gap.fallbacks > 0)
    how += fmt::format("{}{} initial condition(s) fell back to the order-2 bound", how.empty() ? "" : "; ",
                       gap.fallbacks);
  if (!how.empty()) text += " [" + how + "]";
  return text;
}

}  // namespace uchosma::verifier
