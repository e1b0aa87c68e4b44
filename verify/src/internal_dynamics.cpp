#include "uchosma_verify/internal_dynamics.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace uchosma::verifier {

std::string_view to_string(InternalVerdict v) {
  switch (v) {
    case InternalVerdict::bounded: return "bounded";
    case InternalVerdict::growing: return "growing";
    case InternalVerdict::diverged: return "diverged";
  }
  return "?";
}

std::optional<InternalDynamics> internal_dynamics(const Problem& problem, const std::vector<const SimResult*>& runs,
                                                  const std::vector<const std::vector<double>*>& ics,
                                                  const std::vector<const char*>& sources) {
  const int dim = problem.plant->internal_dynamics_dim();
  if (dim <= 0) return std::nullopt;
  InternalDynamics d;
  d.dim = dim;
  d.states = problem.plant->state_names();
  const std::size_t n = d.states.size();
  d.sup.assign(n, 0.0);
  d.sup_late.assign(n, 0.0);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const SimResult& r = *runs[i];
    if (!r.state_bounds || r.state_bounds->sup_early.size() != n) continue;
    const StateBounds& b = *r.state_bounds;
    ++d.runs;
    d.late_from = b.late_from;
    for (std::size_t j = 0; j < n; ++j) {
      d.sup[j] = std::max({d.sup[j], b.sup_early[j], b.sup_late[j]});
      d.sup_late[j] = std::max(d.sup_late[j], b.sup_late[j]);
    }
    if (r.status == SimStatus::diverged) ++d.diverged;
    const int j = b.growing_state();
    if (j < 0) continue;
    ++d.growing_runs;
    if (!d.growth)
      d.growth = InternalDynamics::Growth{j, *ics[i], sources[i], b.sup_early[static_cast<std::size_t>(j)],
                                          b.sup_late[static_cast<std::size_t>(j)]};
  }
  if (d.runs == 0) return std::nullopt;
  d.verdict = d.diverged > 0 ? InternalVerdict::diverged
                             : (d.growing_runs > 0 ? InternalVerdict::growing : InternalVerdict::bounded);
  return d;
}

std::string InternalDynamics::describe() const {
  std::string out = fmt::format("internal dynamics (dimension {}), {} runs of the scenario: ", dim, runs);
  if (verdict == InternalVerdict::bounded) out += "stayed bounded";
  if (diverged > 0) out += fmt::format("diverged in {} of them", diverged);
  if (growth) {
    if (diverged > 0) out += "; ";
    out += fmt::format("still growing at the end of the horizon in {} of them (first |{}| from {:.6g} before "
                       "t = {:.6g} s to {:.6g} after, the {} case {})",
                       growing_runs, states[static_cast<std::size_t>(growth->state)], growth->early, late_from,
                       growth->late, growth->source, nlohmann::json(growth->ic).dump());
  }
  for (std::size_t j = 0; j < states.size(); ++j)
    out += fmt::format("{}sup |{}| = {:.6g}", j ? ", " : "; ", states[j], sup[j]);
  return out;
}

nlohmann::json to_json(const InternalDynamics& d) {
  nlohmann::json growth = nullptr;
  if (d.growth)
    growth = {{"state", d.states[static_cast<std::size_t>(d.growth->state)]},
              {"ic", d.growth->ic},
              {"source", d.growth->source},
              {"sup_before", d.growth->early},
              {"sup_late", d.growth->late}};
  return {{"dimension", d.dim},      {"verdict", std::string(to_string(d.verdict))},
          {"states", d.states},      {"sup", d.sup},
          {"sup_late", d.sup_late},  {"late_from", d.late_from},
          {"runs", d.runs},          {"diverged_runs", d.diverged},
          {"growing_runs", d.growing_runs}, {"first_growing", growth}};
}

}  // namespace uchosma::verifier
