#pragma once
// Interval evaluation of a syntax tree (expr/syntax_tree.hpp): an enclosure [lo, hi] of the
// values an expression takes over a box of its variables, for bounds such as Δ ≥ |dF/dt| over a
// box of states, times and inputs (plants/lumped_rate.hpp, docs/theory.md §1). Arithmetic
// (+ − × ÷, √, integer powers) is Boost.Interval's with directed rounding, so those enclosures
// are rigorous; the transcendental functions are Boost's range logic over glibc's functions
// evaluated in the directed rounding modes, then widened by kTranscendentalUlps ulps each way
// (glibc states ≤ 1–2 ulp for them; the widening is our margin, not a proof). Enclosures
// overestimate where a variable occurs more than once (the dependency effect): split the box
// into cells (lumped_rate_box_bound) to tighten them.
#include <optional>
#include <string>
#include <vector>

#include "uchosma/expr/syntax_tree.hpp"

namespace uchosma::expr {

struct Interval {
  double lo = 0.0, hi = 0.0;
};

constexpr int kTranscendentalUlps = 4;

/// The enclosure of `tree` over vars[i] = the interval of variable i (t, x1..xn, extra...), or
/// nullopt with `why` where the tree has no finite enclosure on that box: a division by an
/// interval containing 0, log, √, asin, acos, acosh or atanh reaching outside their domain, a
/// pole of tan, a power of an interval reaching below 0 with a non-integer exponent, an
/// overflow. The value at any point of the box lies in the result.
std::optional<Interval> evaluate_interval(const Tree& tree, const std::vector<Interval>& vars, std::string* why);

}  // namespace uchosma::expr
