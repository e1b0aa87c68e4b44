#pragma once
// The implicit (backward Euler) update of the super-twisting part (docs/theory.md §11).
//
// One step of length h of  σ' = −λ1 φ1(σ) + Ξ,  Ξ' = −λ2 φ2(σ) + δ  taken implicitly in σ gives
//     z + a φ1(z) + b φ2(z) = w,    a = h λ1 G,  b = h² λ2 G,
// (G > 0 the input gain, 1 for chains), with w collecting the explicit terms. The left side is
// strictly increasing and set-valued at z = 0, where φ2 jumps by μ1²: if |w| ≤ b μ1²/2 the solution
// is z = 0 exactly and the sign selection s = w / (b μ1²/2) ∈ [−1, 1] makes the equation hold.
// That is what keeps the discrete loop exactly at σ = 0 (no numerical chattering) while
// |δ| < λ2 μ1²/2, and what keeps it stable for huge σ, where the ⌈σ⌋^{3/2} and ⌈σ⌋² terms are
// stiff. With r = √|z| the equation is a quartic in r, solved by Newton's method safeguarded by
// bisection on a bracket [0, r_hi].
#include "uchosma/controllers/super_twisting_law.hpp"

namespace uchosma {

struct ImplicitSuperTwistingStep {
  double z = 0.0;     ///< the new σ
  double phi2 = 0.0;  ///< φ2 at z, with the set-valued selection at z = 0
};

/// Solves z + a φ1(z) + b φ2(z) = w for a ≥ 0, b > 0 (see above). w must be finite.
ImplicitSuperTwistingStep solve_implicit_super_twisting(const SuperTwistingGains& g, double a,
                                                        double b, double w);

}  // namespace uchosma
