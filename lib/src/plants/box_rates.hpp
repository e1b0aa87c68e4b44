#pragma once
// Plant::box_rates for the plants of expressions (chain, state_space): both have the flow
//   x_j' = drift_j + input_j (u + d)   and the chain's last rate   e_n' = a + b (u + d) − r^(n)(t),
// each one syntax tree over (t, x1..xn, u) enclosed by expr/interval.hpp. The built-in car and
// helicopter instantiate their model templates with expr::IntervalScalar instead, sharing the
// checks and the disturbance's enclosure here (model_box_disturbance).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "uchosma/expr/expression.hpp"
#include "uchosma/expr/interval_scalar.hpp"
#include "uchosma/plants/plant.hpp"

namespace uchosma {

/// One row of the flow: drift_j (an expression, or, when null, the state x_{next_state}) plus
/// input_j (null: 0) times (u + d).
struct FlowRow {
  const Expression* drift = nullptr;
  int next_state = 0;
  const Expression* input = nullptr;
};

/// The enclosures of the rows and of a + b (u + d) − ref_n (ref_n null: no reference) over the box
/// x, t in [0, t_hi], |u| ≤ u_max; nullopt with `why` (which expression, which box) otherwise.
std::optional<BoxRates> affine_box_rates(const std::vector<FlowRow>& rows, const Expression& d, const Expression& a,
                                         const Expression& b, const Expression* ref_n,
                                         const std::vector<expr::Interval>& x, double t_hi, double u_max,
                                         std::string* why);

/// "t in [0, t_hi], x1 in [lo, hi], ..." for messages.
std::string box_description(const std::vector<expr::Interval>& x, double t_hi);

/// For the plants whose box_rates instantiate their model template with expr::IntervalScalar (car,
/// helicopter): checks the box (n finite rows lo <= hi), t_hi and u_max, and encloses the
/// disturbance d (a tree over t, x1..xn) over t in [0, t_hi] and the box. nullopt with `why`
/// (starting with `plant`) otherwise.
std::optional<expr::IntervalScalar> model_box_disturbance(std::string_view plant, const Expression& d, int n,
                                                          const std::vector<expr::Interval>& x, double t_hi,
                                                          double u_max, std::string* why);

}  // namespace uchosma
