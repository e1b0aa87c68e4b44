#pragma once
// The minimum-time bound (theory/minimum_time.hpp) for plants whose chain's last rate depends on
// the state, by a reachable box (docs/theory.md §12, "Reachable boxes"): if every trajectory that
// starts at x0 with |u_j| ≤ u_max stays in a box B on [0, T], then |e_n'| ≤ A(B) there, and the
// chain bound T0(e) − Tε computed with A(B), clamped to T, is a bound from x0.
// B is certified when x0 ± T·D ⊂ B, D_j ≥ |x_j'| over B × [0, T] × |u| ≤ u_max by interval
// arithmetic (Plant::box_rates): before a trajectory first leaves B its derivative is within D,
// so it is inside x0 ± tD, strictly inside B; it never leaves.
#include <optional>
#include <string>
#include <vector>

#include "uchosma/expr/interval.hpp"
#include "uchosma/theory/minimum_time.hpp"

namespace uchosma {

class Plant;

/// A box that every trajectory from x0 (a physical state) with |u_j| ≤ u_max stays in on
/// [0, T], found by enlarging [x0, x0] to x0 ± 1.25·T·D (at most 60 times) until x0 ± T·D lies
/// inside, then shrunk to x0 ± T·D(B) while that still certifies (at most 20 times); nullopt with
/// `why` when it does not close (T too long for the plant's growth) or the plant has no
/// enclosure of its flow (Plant::box_rates).
std::optional<std::vector<expr::Interval>> certify_reachable_box(const Plant& plant, int loop,
                                                                 const std::vector<double>& x0, double T,
                                                                 double u_max, std::string* why);

struct ReachableMinimumTime {
  bool computed = false;
  std::string why;              ///< when not computed
  double time = 0.0;            ///< no run from x0 with |u_j| ≤ u_max reaches the ε-box sooner
  double T = 0.0;               ///< the certified horizon the bound was computed for
  double A = 0.0;               ///< the rate bound over the box on [0, T]
  bool clamped = false;         ///< the chain bound with A was ≥ T, so the bound is T
  std::vector<expr::Interval> box;  ///< the certified box
  MinimumTimeMethod method = MinimumTimeMethod::closed_form;
  int tried = 0;                ///< candidate horizons T tried
};

/// The bound from physical state x0 for loop `loop` (its chain coordinates at t = 0), the
/// largest over candidate horizons T ≤ horizon: starting from the chain bound with A at x0
/// alone, halving T until a box is certified, then a geometric bisection (12 steps) between the
/// longest T whose chain bound reached T and the shortest that did not. Every candidate's bound
/// is valid; the largest is kept. computed = false with `why` when no T down to 2⁻⁴⁰ of the first
/// certifies a box.
ReachableMinimumTime reachable_minimum_time(const Plant& plant, int loop, const std::vector<double>& x0,
                                            double u_max, double eps, double horizon);

}  // namespace uchosma
