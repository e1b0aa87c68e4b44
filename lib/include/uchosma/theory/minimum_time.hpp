#pragma once
// What no controller can beat (docs/theory.md §12): the minimum time to bring a chain of
// integrators e1' = e2, …, e_n' = w with |w| ≤ A (A bounds the last coordinate's rate over every
// admissible input, disturbance included) into the settling box max_i |e_i| ≤ ε.
//
// T0(e) is the time to the origin. Its sublevel sets {T0 ≤ t} are convex (the states the origin
// can be reached from within t, for a linear system with a convex input set), so over the box T0 is
// largest at a vertex: Tε = max of T0 over the box's vertices. A run that reaches the box at τ
// could reach the origin by τ + Tε, so the time to the box is at least T0(e) − Tε (clamped at 0).
//
// Order 1: T0 = |e1|/A. Order 2 (time-optimal bang-bang control, one switch on e1 = −e2|e2|/(2A)):
//   T0(e1, e2) = (e2 + 2√(A e1 + e2²/2))/A    when e1 + e2|e2|/(2A) > 0 (first e_2' = −A),
//              = (−e2 + 2√(−A e1 + e2²/2))/A  when it is < 0 (first e_2' = +A),
//              = |e2|/A                        on the switching curve.
// Order 3: bang-bang with at most two switches, the switching times from one monotone scalar
// equation (docs/theory.md §12, "Order 3"), solved by bisection into a certified interval.
// Order n ≥ 4: the order-3 bound of the last three coordinates (a sub-chain with the same A), or
// the support-function bound of the whole chain (min_time_to_box_any_order, slower; below).
#include <cstddef>
#include <vector>

namespace uchosma {

/// T0 of the order-2 chain above (A > 0). Throws std::invalid_argument for A ≤ 0 or non-finite input.
double min_time_to_origin_order2(double e1, double e2, double A);

/// An interval [lower, upper] that contains T0 of the order-3 chain, or certified = false when
/// the floating-point evaluation could not certify one (overflow); then lower = 0, upper = ∞.
/// Throws std::invalid_argument for A ≤ 0 or non-finite input.
struct TimeInterval {
  double lower = 0.0;
  double upper = 0.0;
  bool certified = false;
};
TimeInterval min_time_to_origin_order3(double e1, double e2, double e3, double A);

/// Tε of a chain of order 1, 2 or 3: an upper bound on T0 over the box max_i |y_i| ≤ ε, the
/// largest T0 over its vertices (∞ when order 3 cannot be certified). Throws
/// std::invalid_argument for A ≤ 0, ε < 0 or non-finite, another order.
double min_time_from_box(std::size_t order, double A, double eps);

/// How min_time_to_box obtained its bound.
enum class MinimumTimeMethod {
  closed_form,      ///< orders 1 and 2
  switching_times,  ///< order 3: the two-switch bang-bang control's certified interval
  sub_chain,        ///< order ≥ 4: the order-3 bound of (e_{n−2}, e_{n−1}, e_n) (weaker)
  fallback_order2,  ///< order 3 not certified: the order-2 bound of (e2, e3) (weaker)
  support_function, ///< any order: a costate λ that separates e from the states that reach the box
};
/// A short English description ("closed form", "order-3 switching times", …).
const char* describe(MinimumTimeMethod method);

struct MinimumTimeBound {
  double time = 0.0;  ///< no run with |e_n'| ≤ A reaches the ε-box sooner; ≥ 0
  MinimumTimeMethod method = MinimumTimeMethod::closed_form;
};

/// The lower bound on the time to the ε-box for a chain of order e.size() ≥ 1. Throws
/// std::invalid_argument for A ≤ 0, ε < 0 or non-finite, an empty or non-finite state.
MinimumTimeBound min_time_to_box(const std::vector<double>& e, double A, double eps);

/// The time to the ε-box from e (order n = e.size() ≥ 1) certified by a costate (docs/theory.md
/// §12, "Any order"): for λ ∈ ℝⁿ and t ≥ 0,
///   H_t(λ) = A ∫₀ᵗ |q_λ(τ)| dτ + ε Σ_j Σ_{i≤j} |λ_i| t^{j−i}/(j−i)!,
///   q_λ(τ) = Σ_i λ_i (−τ)^{n−i}/(n−i)!,
/// bounds λ·y over every state y that some input with |e_n'| ≤ A brings into the box within t, so
/// λ·e > H_t(λ) proves that e needs longer than t. H_t increases with t: the bound is the largest
/// t (by bisection) for which a λ with λ·e > H_t(λ) beyond a rounding allowance is found, searched
/// (NLopt's subplex) over the costates q_λ = ±Π (τ − r_k) with roots r_k in [0, t], the form the
/// optimal costate has. Without ε this is T0 exactly at the optimal λ (convex duality); the
/// optimiser's tolerance leaves it a little below. 10–70 ms per state (the other bounds take
/// microseconds). Never below min_time_to_box's bound, which it starts from. Throws as
/// min_time_to_box, and for an order above 16.
MinimumTimeBound min_time_to_box_any_order(const std::vector<double>& e, double A, double eps);

}  // namespace uchosma
