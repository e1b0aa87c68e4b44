#pragma once
// What no controller can beat (docs/theory.md §12): the minimum time to bring a chain of
// integrators of order n ≤ 2 with |e_n'| ≤ A (A bounds the last coordinate's rate over every
// admissible input, disturbance included) into the settling box max_i |e_i| ≤ ε.
//
// Order 2 (time-optimal bang-bang control, one switch on e1 = −e2|e2|/(2A)):
//   T0(e1, e2) = (e2 + 2√(A e1 + e2²/2))/A    when e1 + e2|e2|/(2A) > 0 (first e_2' = −A),
//              = (−e2 + 2√(−A e1 + e2²/2))/A  when it is < 0 (first e_2' = +A),
//              = |e2|/A                        on the switching curve.
// T0 is the time to the origin. From any y in the box T0(y) ≤ Tε = (ε + 2√(Aε + ε²/2))/A (in
// either formula ±y2 ≤ ε and ±A y1 + y2²/2 ≤ Aε + ε²/2), so a run that reaches the box at τ could
// reach the origin by τ + Tε: the time to the box is at least T0(e) − Tε. Order 1: (|e1| − ε)/A. Both are clamped at 0.
#include <optional>
#include <vector>

namespace uchosma {

/// T0 of the order-2 chain above (A > 0). Throws std::invalid_argument for A ≤ 0 or non-finite input.
double min_time_to_origin_order2(double e1, double e2, double A);

/// The lower bound on the time to the ε-box for a chain of order 1 or 2 (e.size()), or nothing
/// for higher orders (not computed). Throws std::invalid_argument for A ≤ 0, ε < 0.
std::optional<double> min_time_to_box(const std::vector<double>& e, double A, double eps);

}  // namespace uchosma
