// The minimum-time gap (gap.hpp).
#include "uchosma_tuner/gap.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "uchosma/sim/simulate.hpp"
#include "uchosma/theory/minimum_time.hpp"

namespace uchosma::tuner {

MinimumTimeGap minimum_time_gap(const Problem& problem, double u_max, const std::vector<std::vector<double>>& ics,
                                const std::vector<double>& worst_ic) {
  MinimumTimeGap gap;
  gap.u_max = u_max;
  gap.worst_ic = worst_ic;
  if (!(u_max > 0.0)) {
    gap.why = "no actuator bound (tuning.u_max): any controller could settle arbitrarily fast";
    return gap;
  }
  const Plant& plant = *problem.plant;
  const auto loops = plant.loops();
  if (plant.physical_initial_conditions()) {
    gap.why = "the initial conditions are physical states; the bound is stated for chain coordinates";
    return gap;
  }
  if (ics.empty() || ics.front().size() != static_cast<std::size_t>(plant.chain_dim())) {
    gap.why = "the initial conditions carry augmented (super-twisting) coordinates; the bound is stated for chains";
    return gap;
  }
  // The loops the metrics measure, as the simulation resolves them (empty: every loop).
  std::vector<int> measured = sim_options_from_problem(problem).measured_loops;
  if (measured.empty())
    for (std::size_t l = 0; l < loops.size(); ++l) measured.push_back(static_cast<int>(l));
  std::vector<int> offsets(loops.size(), 0);
  for (std::size_t l = 1; l < loops.size(); ++l) offsets[l] = offsets[l - 1] + loops[l - 1].order;
  for (int l : measured) {
    const std::optional<double> A = plant.chain_rate_bound(l, u_max, problem.scenario.horizon);
    if (!A || !(*A > 0.0)) {
      gap.why = fmt::format("plant '{}' states no bound on loop {}'s rate (state-dependent terms or coupled loops)",
                            plant.kind(), loops[static_cast<std::size_t>(l)].name);
      return gap;
    }
    gap.rate_bounds.push_back(*A);
  }
  // methods: the method of the bound for each loop (order 3 can, in principle, fall back per
  // initial condition to the order-2 bound; fallbacks counts those over `ics`).
  gap.methods.assign(measured.size(), "");
  auto bound = [&](const std::vector<double>& ic, bool tally) {
    double t = 0.0;
    for (std::size_t m = 0; m < measured.size(); ++m) {
      const int l = measured[m];
      const auto begin = ic.begin() + offsets[static_cast<std::size_t>(l)];
      const std::vector<double> e(begin, begin + loops[static_cast<std::size_t>(l)].order);
      const MinimumTimeBound b = min_time_to_box(e, gap.rate_bounds[m], problem.scenario.eps);
      if (b.method != MinimumTimeMethod::fallback_order2) gap.methods[m] = describe(b.method);
      else if (tally) ++gap.fallbacks;
      t = std::max(t, b.time);
    }
    return t;
  };
  if (worst_ic.size() == ics.front().size()) gap.at_worst_ic = bound(worst_ic, false);
  for (const auto& ic : ics) {
    const double t = bound(ic, true);
    if (gap.hardest_ic.empty() || t > gap.over_scenario) {
      gap.over_scenario = t;
      gap.hardest_ic = ic;
    }
  }
  for (auto& m : gap.methods)
    if (m.empty()) m = describe(MinimumTimeMethod::fallback_order2);
  gap.computed = true;
  return gap;
}

nlohmann::json to_json(const MinimumTimeGap& g) {
  if (!g.computed) return {{"computed", false}, {"why", g.why}};
  return {{"computed", true},
          {"u_max", g.u_max},
          {"rate_bounds", g.rate_bounds},
          {"methods", g.methods},
          {"fallbacks", g.fallbacks},
          {"disturbance", "sup |d| over the horizon added to the actuator authority (sampled)"},
          {"worst_ic", g.worst_ic},
          {"at_worst_ic", g.at_worst_ic},
          {"hardest_ic", g.hardest_ic},
          {"over_scenario", g.over_scenario}};
}

}  // namespace uchosma::tuner
