#pragma once
// The implicit (backward Euler) update of the super-twisting part (docs/theory.md §11).
//
// One step of length h of  σ' = −λ1 φ1(σ) + Ξ,  Ξ' = −λ2 φ2(σ) + δ  taken implicitly in σ gives
//     z + a φ1(z) + b φ2(z) = w,    a = h λ1 G,  b = h² λ2 G,
// (G > 0 the input gain, 1 for chains), with w collecting the explicit terms. The left side is
// strictly increasing and set-valued at z = 0, where φ2 jumps by μ1²: if |w| ≤ b μ1²/2 the solution
// is z = 0 exactly and the sign selection s = w / (b μ1²/2) ∈ [−1, 1] makes the equation hold.
// That is what keeps the discrete loop on σ = 0 (no numerical chattering; docs/theory.md §11 says
// to what accuracy) while |δ| < λ2 μ1²/2, and what keeps it stable for huge σ, where the ⌈σ⌋^{3/2} and ⌈σ⌋² terms are
// stiff. With r = √|z| the equation is a quartic in r, solved by Newton's method safeguarded by
// bisection on a bracket [0, r_hi]. Written once over the scalar type (math/scalar_ops.hpp): on
// SIMD lanes every lane runs its own Newton iteration (a lane that has converged is frozen by a
// select), so a lane's value is the one the same template gives on doubles.
#include <cmath>
#include <limits>

#include "uchosma/controllers/super_twisting_law.hpp"

namespace uchosma {

template <class T>
struct ImplicitStaStep {
  T z;     ///< the new σ
  T phi2;  ///< φ2 at z, with the set-valued selection at z = 0
  T phi1;  ///< φ1 at z
  int iterations = 0;  ///< Newton/bisection iterations run (on lanes: for the slowest lane)
};

/// Solves z + a φ1(z) + b φ2(z) = w for a ≥ 0, b > 0 (see above), lane by lane. w must be finite.
template <class T>
ImplicitStaStep<T> solve_implicit_sta(const StaLaw& g, double a, double b, const T& w) {
  using Ops = ScalarOps<T>;
  using Mask = typename Ops::Mask;
  const double jump = 0.5 * b * g.mu1 * g.mu1;
  const T target = Ops::abs(w);
  // |w| ≤ jump: z = 0, and φ2(0) ∈ [−μ1²/2, μ1²/2] is the selection with b φ2 = w.
  const Mask zero = target <= T(jump);
  const T phi2_zero = b > 0.0 ? w / T(b) : T(0.0);
  if (Ops::all(zero)) return {T(0.0), phi2_zero, T(0.0)};
  const T s = Ops::select(w > T(0.0), T(1.0), T(-1.0));
  // For z = s r², the corrected φ2's linear term is 2μ1μ2 z (sign s); the as-printed one uses |z|.
  const T lin_sign = g.corrected ? s : T(1.0);
  // f(r) = s·r² + a s (μ1 r + μ2 r³) + b (s μ1²/2 + 2 μ1 μ2 lin_sign r² + s 1.5 μ2² r⁴) − w,
  // written as s·(p(r) − e) with e = |w| − b μ1²/2 > 0 (the excess over the jump, formed once) and
  // p(r) = c2 r² + a (μ1 r + μ2 r³) + 1.5 b μ2² r⁴, increasing and convex on [0, ∞) for the
  // corrected form. Solving p(r) = e rather than p(r) + b μ1²/2 = |w| keeps the constant out of
  // every residual, whose rounding is then relative to the terms that depend on r.
  const T c2 = T(1.0) + T(2.0 * b * g.mu1 * g.mu2) * lin_sign * s;
  const T excess = target - T(jump);
  auto q = [&](const T& r) {
    const T r2 = r * r;
    return r2 * c2 + T(a) * (T(g.mu1) * r + T(g.mu2) * r2 * r) + T(1.5 * b * g.mu2 * g.mu2) * r2 * r2;
  };
  auto dq = [&](const T& r) {
    const T r2 = r * r;
    return T(2.0) * r * c2 + T(a) * (T(g.mu1) + T(3.0 * g.mu2) * r2) +
           T(6.0 * b * g.mu2 * g.mu2) * r2 * r;
  };
  auto min = [](const T& x, const T& y) { return Ops::select(y < x, y, x); };  // std::min
  // Bracket: p(0) = 0 < e; grow r_hi until p(r_hi) ≥ e. Each term of p alone bounds the root from
  // above, and so does the root of c2 r² + a μ1 r = e (p minus its r³, r⁴ terms, which are ≥ 0),
  // r_q = 2e / (a μ1 + √((a μ1)² + 4 c2 e)) for c2 > 0: within a relative μ2 r²/μ1 of the root
  // for small r, where the implicit step spends most of its calls.
  T lo(0.0);
  T hi = Ops::sqrt(target);
  if (g.mu2 > 0.0 && b > 0.0) hi = min(hi, Ops::sqrt(Ops::sqrt(target / T(1.5 * b * g.mu2 * g.mu2))));
  if (a * g.mu1 > 0.0) hi = min(hi, target / T(a * g.mu1));
  const T am(a * g.mu1);
  const T rq = T(2.0) * excess / (am + Ops::sqrt(am * am + T(4.0) * c2 * excess));
  hi = Ops::select(c2 > T(0.0) && excess > T(0.0) && rq > T(0.0), min(hi, rq), hi);
  hi = Ops::max(hi, T(1e-300));
  for (int i = 0; i < 2000; ++i) {
    const Mask grow = !zero && (q(hi) < excess);
    if (!Ops::any(grow)) break;
    hi = Ops::select(grow, hi * T(2.0), hi);
  }
  // Safeguarded Newton from r_hi: on the convex p the iterates then decrease monotonically to the
  // root (about half the iterations of a start at the bracket's midpoint); a step that leaves the
  // bracket (lo, hi) is a bisection. The tolerances are relative to r, which is √|σ| and so may
  // be far below 1.
  //   Converged is decided on the Newton step itself, before the bracket's safeguard: a step below
  // half an ulp of r rounds to r, which is then a bracket end, and taking the midpoint instead
  // threw the converged root away and bisected from 0 (up to ~30 iterations, on ~9 % of the
  // calls of a robot-arm run, and on lanes the slowest lane sets the chunk's count).
  //   For c2 > 0 every coefficient of p is ≥ 0, so r p''(r) ≤ 3 p'(r) and p'' is increasing:
  // Newton's next error is ≤ (3/2) δ²/r for a step δ near the root. A step with 1.5 δ² ≤ ε r²
  // therefore leaves the Newton point within one rounding of the root, and it is accepted without
  // a further iteration to confirm it.
  const T tol(4.0 * std::numeric_limits<double>::epsilon());
  const T eps(std::numeric_limits<double>::epsilon());
  const Mask convex = c2 > T(0.0);
  T r = hi;
  Mask done = zero;
  int iterations = 0;
  for (int it = 0; it < 200; ++it) {
    const T f = q(r) - excess;
    done = done || (f == T(0.0));  // an exact root: keep it (a bisection step would leave it)
    const Mask active = !done;
    if (!Ops::any(active)) break;
    ++iterations;
    const Mask above = f > T(0.0);
    hi = Ops::select(active && above, r, hi);
    lo = Ops::select(active && !above, r, lo);
    const T d = dq(r);
    const Mask has_newton = d > T(0.0);
    const T newton = r - f / d;
    const T delta = Ops::abs(newton - r);
    const Mask newton_converged =
        has_newton && (delta <= tol * r || (convex && T(1.5) * delta * delta <= eps * r * r));
    T next = Ops::select(has_newton && newton > lo && newton < hi, newton, T(0.5) * (lo + hi));
    next = Ops::select(newton_converged, newton, next);
    const Mask converged = newton_converged || Ops::abs(next - r) <= tol * r || hi - lo <= tol * hi;
    r = Ops::select(active, next, r);
    done = done || (active && converged);
  }
  const T z = s * r * r;
  T p1, p2;
  sta_phis(g, z, &p1, &p2);
  return {Ops::select(zero, T(0.0), z), Ops::select(zero, phi2_zero, p2), Ops::select(zero, T(0.0), p1),
          iterations};
}

/// The implicit step of one super-twisting part (docs/theory.md §11): with w = σ_k + h (v_k + F_k)
/// the new σ solves the equation above; v_{k+1} = v_k − h λ2 φ2(σ_{k+1}), written as −σ_k/h − F_k
/// at σ_{k+1} = 0 (the rounded v_k − w/h would leave the state a subnormal-sized step off the
/// sliding set), and the chain input u0 − λ1 φ1(σ_{k+1}) + v_{k+1}.
template <class T>
void sta_implicit_step(const StaLaw& g, double h, const T& sigma, const T& v, const T& F,
                       const T& u0, T* vchain, T* v_next) {
  const T w = sigma + T(h) * (v + F);
  const ImplicitStaStep<T> sol = solve_implicit_sta(g, h * g.lambda1, h * h * g.lambda2, w);
  const auto on_set = sol.z == T(0.0);
  const T v_set = -sigma / T(h) - F;
  // On the sliding set (every lane, once settled) v_{k+1} does not wait for φ2's division.
  *v_next = ScalarOps<T>::all(on_set) ? v_set
                                      : ScalarOps<T>::select(on_set, v_set, v - T(h * g.lambda2) * sol.phi2);
  *vchain = u0 - T(g.lambda1) * sol.phi1 + *v_next;
}

struct ImplicitSuperTwistingStep {
  double z = 0.0;     ///< the new σ
  double phi2 = 0.0;  ///< φ2 at z, with the set-valued selection at z = 0
  int iterations = 0;  ///< Newton/bisection iterations run
};

/// Solves z + a φ1(z) + b φ2(z) = w for a ≥ 0, b > 0 (see above). w must be finite.
inline ImplicitSuperTwistingStep solve_implicit_super_twisting(const SuperTwistingGains& g, double a,
                                                               double b, double w) {
  const ImplicitStaStep<double> s = solve_implicit_sta(g.law(), a, b, w);
  return {s.z, s.phi2, s.iterations};
}

}  // namespace uchosma
