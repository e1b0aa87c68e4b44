#pragma once
// Comparison rows (README.md "Comparing controllers"): which controllers a comparison run puts
// beside the problem's own. A name is the LABEL of a [compare.LABEL] table of the problem, or a
// controller kind, which then runs with the registry's example gains for each loop's order (the
// report says so).
#include <optional>
#include <string>
#include <vector>

#include "uchosma/problem/problem.hpp"

namespace uchosma {

/// The row named `name`: the problem's [compare.NAME] table when it has one, else the registry's
/// example of kind NAME for every loop. nullopt, with the reason in `why`, when it is neither (or
/// the kind has no example for a loop's order).
std::optional<ComparisonEntry> resolve_comparison_name(const Problem& problem, const std::string& name,
                                                       std::string* why);

/// Resolves a list of names (e.g. `uchosma-verify --compare a,b`), in order. Throws
/// std::invalid_argument naming the entry and the reason; a name listed twice is an error too.
std::vector<ComparisonEntry> resolve_comparison(const Problem& problem,
                                                const std::vector<std::string>& names);

/// True when two specs describe the same law and gains (the tuned row is shown only when the
/// verified controllers differ from the file's [controller]).
bool same_controller(const ControllerSpec& a, const ControllerSpec& b);

}  // namespace uchosma
