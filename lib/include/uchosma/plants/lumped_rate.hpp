#pragma once
// The rate of a lumped disturbance along the flow (docs/theory.md §1: Δ bounds |dF/dt|),
//   dF/dt = ∂F/∂t + Σ_j ∂F/∂x_j · x_j',          F = f + g d  over (t, x1..xn),
// with the partial derivatives found symbolically: the expressions' syntax trees (the whitelist,
// expr/syntax_tree.hpp) become GiNaC expressions, are differentiated and turned back into
// Expressions, the pipeline of the state_space plant (lib/src/plants/state_space.cpp).
#include <memory>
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

/// What a plant knows of its lumped disturbance's rate: the form of F = f + g d, or why it has
/// none (its F depends on the chain input v, an expression without a symbolic derivative, ...).
struct LumpedRateSlot {
  std::shared_ptr<const LumpedRateForm> form;
  std::string why = "the plant states no form of its lumped disturbance's rate";
  /// lumped_rate_form(f, g, d, n), or `why` from its ExpressionError (or GiNaC's error, e.g. on a
  /// constant 1/0, which the plant's own checks then report as bad input).
  static LumpedRateSlot of(const Expression& f, const Expression& g, const Expression& d, int n);
  static LumpedRateSlot none(std::string why);
};

}  // namespace uchosma
