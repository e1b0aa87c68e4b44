#pragma once
// The gap to any controller (docs/theory.md §12): beside a tuned or verified worst case, the time
// no controller whose inputs obey |u_j| ≤ u_max can beat from the same initial condition, and the
// largest such time over the scenario's initial conditions. uchosma-tune and uchosma-verify both
// report it (README.md, "The gap to any controller"). Per loop, the plant's
// Plant::chain_rate_bound A_l (actuator authority plus sup |d|: the disturbance can at most add its
// own size) and theory/minimum_time.hpp's bound for its chain; the loop that needs longest decides.
// Loops whose plant states a state-independent rate bound (chain plants with f, g, d in t alone,
// the robot arm) use it for every start; the others (chain plants with f(x), state_space plants,
// the car and the helicopter) get a rate bound per start from a certified reachable box
// (plants/reachable_bound.hpp, docs/theory.md §12, "Reachable boxes"). Exact time-optimal bounds
// for orders 1 to 3, the last three coordinates' bound for higher orders, and at the two reported
// starts (worst and hardest) the support-function bound of the whole chain (`methods`); otherwise
// `why` says what is missing (e.g. a start whose box has no enclosure of the flow).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "uchosma/plants/reachable_bound.hpp"
#include "uchosma/problem/problem.hpp"

namespace uchosma::verifier {

struct MinimumTimeGap {
  bool computed = false;
  std::string why;                 ///< when not computed
  double u_max = 0.0;
  /// Where u_max comes from, set by the caller: "tuning.u_max" or, in uchosma-verify for a
  /// problem without one, "the gains' peak |u|" (empty: not said).
  std::string u_max_source;
  std::vector<double> rate_bounds; ///< A_l per measured loop (a reachable loop: its box's A at hardest_ic)
  std::vector<std::string> rate_sources; ///< per measured loop: "state-independent" or "reachable box"
  std::vector<std::string> methods; ///< per measured loop, how its bound was obtained (describe())
  int fallbacks = 0;               ///< (initial condition, loop) pairs where order 3 was not certified
                                   ///< and the weaker order-2 bound was used
  std::vector<double> worst_ic;    ///< the gains' worst initial condition
  double at_worst_ic = 0.0;        ///< no controller settles faster from worst_ic
  std::vector<double> hardest_ic;  ///< the scenario's initial condition that needs longest
  double over_scenario = 0.0;      ///< the bound from hardest_ic: the largest over the grid starts
  /// Per measured loop, the reachable box (T, A, box) behind the bound (reachable loops only).
  std::vector<ReachableMinimumTime> reachable_at_worst_ic, reachable_at_hardest_ic;
};

/// The bound for `ics` (the scenario's full set) and the gains' worst initial condition. The
/// starts' bounds run on `threads` threads (0: every core); the result does not depend on it.
MinimumTimeGap minimum_time_gap(const Problem& problem, double u_max, const std::vector<std::vector<double>>& ics,
                                const std::vector<double>& worst_ic, int threads = 1);

nlohmann::json to_json(const MinimumTimeGap& g);

/// One line beside the worst case (`worst_settling`, already formatted, e.g. "4.123 s"):
/// "worst case X from [..]; any controller with |u| <= U needs >= T s from there, and >= T2 s
/// from the scenario's hardest start [..] (rate bounds)", or why the bound was not computed.
std::string describe(const MinimumTimeGap& g, const std::string& worst_settling);

}  // namespace uchosma::verifier
