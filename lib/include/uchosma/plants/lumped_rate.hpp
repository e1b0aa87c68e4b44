#pragma once
// The rate of a lumped disturbance along the flow (docs/theory.md §1: Δ bounds |dF/dt|),
//   dF/dt = ∂F/∂t + Σ_j ∂F/∂x_j · x_j',          F = f + g d  over (t, x1..xn),
// with the partial derivatives found symbolically: the expressions' syntax trees (the whitelist,
// expr/syntax_tree.hpp) become GiNaC expressions, are differentiated and turned back into
// Expressions, the pipeline of the state_space plant (lib/src/plants/state_space.cpp).
#include <memory>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "uchosma/expr/expression.hpp"

namespace uchosma {

struct LumpedRateForm {
  Expression dt;               ///< ∂F/∂t
  std::vector<Expression> dx;  ///< ∂F/∂x_j, j = 1..n (only those in `active` are evaluated)
  std::vector<int> active;     ///< the j (0-based) whose ∂F/∂x_j is not identically 0
  bool dt_zero = true;         ///< ∂F/∂t ≡ 0
  /// dF/dt depends on t alone: every ∂F/∂x_j ≡ 0 and ∂F/∂t does not use the state.
  bool time_only() const { return active.empty() && !dt.depends_on_state(); }
  /// dF/dt at (t, x) along the flow dx (x, dx: n entries; unused when time_only()).
  double operator()(double t, const double* x, const double* dx) const;
};

/// The form of F = f + g·d, each an Expression over t, x1..x{n}. Throws ExpressionError when an
/// expression has no syntax tree, uses a function without a symbolic derivative (min, max, rint,
/// sign's derivative) or a derivative has no form in the expression grammar.
LumpedRateForm lumped_rate_form(const Expression& f, const Expression& g, const Expression& d, int n);

/// The plant's flow x' = drift(t, x) + input(t, x) (u + d(t, x)) with one input u, as expressions
/// over t, x1..xn: what a bound of dF/dt over a box needs besides the form (the chain plant:
/// drift = (x2, ..., xn, f), input = (0, ..., 0, g); the state_space plant: its f and g).
struct LumpedRateFlow {
  std::vector<Expression> drift, input;  ///< n each
  Expression d;
};

/// What a plant knows of its lumped disturbance's rate: the form of F = f + g d, or why it has
/// none (its F depends on the chain input v, an expression without a symbolic derivative, ...).
struct LumpedRateSlot {
  std::shared_ptr<const LumpedRateForm> form;
  std::shared_ptr<const LumpedRateFlow> flow;  ///< set with `form` by plants of expressions
  std::string why = "the plant states no form of its lumped disturbance's rate";
  /// lumped_rate_form(f, g, d, n), or `why` from its ExpressionError (or GiNaC's error, e.g. on a
  /// constant 1/0, which the plant's own checks then report as bad input).
  static LumpedRateSlot of(const Expression& f, const Expression& g, const Expression& d, int n);
  static LumpedRateSlot none(std::string why);
};

/// A box of states, times and inputs (problems/README.md, `Delta_box`).
struct RateBox {
  std::vector<std::pair<double, double>> x;  ///< [lo, hi] per state x1..xn
  double t_lo = 0.0, t_hi = 0.0;
  double u_max = 0.0;                        ///< |u| ≤ u_max
  int max_cells = 4096;                      ///< cells the box is split into, at most
};

/// A bound of |dF/dt| over a RateBox by interval arithmetic (expr/interval.hpp), with a value the
/// rate does take there, so that the user sees how tight it is.
struct RateBoxBound {
  double bound = 0.0;   ///< ≥ |dF/dt| at every point of the box, every t and every |u| ≤ u_max
  int cells = 0;        ///< the box was split into this many cells (the splits per dimension)
  std::vector<int> splits;  ///< per state, then t (1 where the rate does not depend on it)
  double attained = 0.0;    ///< max of |dF/dt| over the cells' centres and u = ±u_max (to rounding)
  std::vector<double> attained_x;
  double attained_t = 0.0, attained_u = 0.0;
};

/// dF/dt = ∂F/∂t + Σ_j ∂F/∂x_j (drift_j + input_j (u + d)) over the box, split into equal cells
/// along the states and t it depends on (about max_cells in all), each enclosed by interval
/// arithmetic: the bound is the largest |·| over the cells. nullopt with `why` when the slot has
/// no form or flow, a derivative or the flow has no syntax tree, or a cell has no finite
/// enclosure (a division by an interval containing 0, ...).
std::optional<RateBoxBound> lumped_rate_box_bound(const LumpedRateSlot& slot, const RateBox& box, std::string* why);

}  // namespace uchosma
