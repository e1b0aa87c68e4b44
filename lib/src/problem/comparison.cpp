// Comparison rows: [compare.LABEL] tables or registry examples by kind (comparison.hpp).
#include "uchosma/problem/comparison.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "problem/detail.hpp"

namespace uchosma {

std::optional<ComparisonEntry> resolve_comparison_name(const Problem& problem, const std::string& name,
                                                       std::string* why) {
  for (const auto& e : problem.compare.tables) {
    if (e.label == name) return e;
  }
  const ControllerKindInfo* info = find_controller_kind(name);
  if (!info) {
    std::vector<std::string> known;
    for (const auto& e : problem.compare.tables) known.push_back(e.label);
    for (const auto& k : controller_registry()) {
      if (std::find(known.begin(), known.end(), k.kind) == known.end()) known.push_back(k.kind);
    }
    *why = "'" + name + "' is neither a [compare." + name + "] table of the problem nor a controller kind" +
           problem_detail::suggestion(name, known, "labels and kinds");
    return std::nullopt;
  }
  ComparisonEntry e;
  e.label = name;
  e.example_gains = true;
  for (const LoopInfo& loop : problem.plant->loops()) {
    ControllerSpec spec = info->example ? info->example(loop.order) : ControllerSpec{"", "", "", {}};
    if (spec.kind.empty()) {
      *why = "controller kind '" + name + "' has no example gains for a loop of order " +
             std::to_string(loop.order) + " (loop '" + loop.name + "'); give a [compare." + name +
             "] table with its gains";
      return std::nullopt;
    }
    e.controllers.push_back(std::move(spec));
  }
  return e;
}

std::vector<ComparisonEntry> resolve_comparison(const Problem& problem, const std::vector<std::string>& names) {
  std::vector<ComparisonEntry> out;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string where = "entry " + std::to_string(i + 1) + " ('" + names[i] + "'): ";
    if (names[i].empty()) throw std::invalid_argument(where + "empty name");
    if (!seen.insert(names[i]).second) throw std::invalid_argument(where + "listed twice");
    std::string why;
    auto e = resolve_comparison_name(problem, names[i], &why);
    if (!e) throw std::invalid_argument(where + why);
    out.push_back(std::move(*e));
  }
  return out;
}

bool same_controller(const ControllerSpec& a, const ControllerSpec& b) {
  return a.kind == b.kind && a.variant == b.variant && a.phi2 == b.phi2 && a.params == b.params;
}

}  // namespace uchosma
