#pragma once
// Lemma 1's (σ, Ξ) subsystem (paper eqs. 5, 16d–16e; docs/theory.md §7), the model the verifier's
// Lemma 1 test runs:
//   σ' = −λ1 φ1(σ) + Ξ,    Ξ' = −λ2 φ2(σ) + δ,    δ a function of the state with |δ| ≤ Δ,
// in implicit steps of length h (backward Euler in σ, docs/theory.md §11: solve_implicit_sta),
// which reach (σ, Ξ) = (0, 0) exactly and stay there while |δ| ≤ λ2 μ1²/2.
//
// Written once, sigma_subsystem_step<T> over the scalar type (math/scalar_ops.hpp): the scalar
// path runs it on doubles, the vector path (run_sigma_subsystem) on SIMD lanes, one initial point
// per lane. Every operation is lane-wise (selects, no branch on a lane's value) and uses only
// +, −, ×, ÷ and √ (exact IEEE operations, compiled without contraction on both paths), so a lane
// gives the run the double path gives to the bit, whatever its neighbours.
#include <cstddef>

#include "uchosma/controllers/implicit_super_twisting.hpp"
#include "uchosma/math/scalar_ops.hpp"

namespace uchosma {

/// The perturbation δ of a run, a function of the current state.
enum class SigmaPerturbation : int {
  zero,                ///< δ = 0
  plus,                ///< δ = +Δ
  minus,               ///< δ = −Δ
  sign_sigma_rate,     ///< δ = Δ sign(σ'), σ' = −λ1 φ1(σ) + Ξ
  sign_xi,             ///< δ = Δ sign(Ξ)
  sign_sigma,          ///< δ = Δ sign(σ)
  minus_sign_sigma,    ///< δ = −Δ sign(σ)
};

/// One run's model and its stopping rule, as plain data: at most n_steps steps of length h; the
/// run has converged once the state has been exactly (0, 0) for dwell_steps steps.
struct SigmaSubsystem {
  StaLaw law;
  SigmaPerturbation perturbation = SigmaPerturbation::zero;
  double Delta = 0.0;
  double h = 0.0;
  double n_steps = 0.0;      ///< an integer (a double: the lanes count steps in doubles, exactly)
  double dwell_steps = 1.0;  ///< an integer ≥ 1
};

/// The state of a run (of each lane): σ, Ξ, the steps taken k, and the step index since which the
/// state is at the origin (−1 when it is not).
template <class T>
struct SigmaState {
  T sigma, xi, k, since;
};

template <class T>
SigmaState<T> sigma_initial_state(const T& sigma0, const T& xi0) {
  using Ops = ScalarOps<T>;
  const T at_origin = Ops::select(sigma0 == T(0.0) && xi0 == T(0.0), T(0.0), T(-1.0));
  return {sigma0, xi0, T(0.0), at_origin};
}

/// δ at the state (σ, Ξ).
template <class T>
T sigma_perturbation(const SigmaSubsystem& s, const T& sigma, const T& xi) {
  using Ops = ScalarOps<T>;
  switch (s.perturbation) {
    case SigmaPerturbation::zero: return T(0.0);
    case SigmaPerturbation::plus: return T(s.Delta);
    case SigmaPerturbation::minus: return T(-s.Delta);
    case SigmaPerturbation::sign_sigma_rate: {
      T p1, p2;
      sta_phis(s.law, sigma, &p1, &p2);
      return T(s.Delta) * Ops::sign(T(-s.law.lambda1) * p1 + xi);
    }
    case SigmaPerturbation::sign_xi: return T(s.Delta) * Ops::sign(xi);
    case SigmaPerturbation::sign_sigma: return T(s.Delta) * Ops::sign(sigma);
    case SigmaPerturbation::minus_sign_sigma: return T(-s.Delta) * Ops::sign(sigma);
  }
  return T(0.0);
}

/// One implicit step of the lanes in `running`; returns the lanes still running after it. A lane
/// stops (and is left as it is) when it has taken n_steps steps, when it has dwelt at the origin
/// for dwell_steps steps (converged), or when the step would give a value that is not finite (the
/// step is then not counted).
template <class T>
typename ScalarOps<T>::Mask sigma_subsystem_step(const SigmaSubsystem& s, SigmaState<T>* st,
                                                 typename ScalarOps<T>::Mask running) {
  using Ops = ScalarOps<T>;
  using Mask = typename Ops::Mask;
  const double h = s.h;
  const Mask dwelt = st->since >= T(0.0) && st->k - st->since >= T(s.dwell_steps);
  running = running && st->k < T(s.n_steps) && !dwelt;
  if (!Ops::any(running)) return running;
  const T delta = sigma_perturbation(s, st->sigma, st->xi);
  T w = st->sigma + T(h) * st->xi + T(h * h) * delta;
  running = running && Ops::isfinite(w);
  w = Ops::select(running, w, T(0.0));  // the solver needs a finite w in every lane
  const ImplicitStaStep<T> step = solve_implicit_sta(s.law, h * s.law.lambda1, h * h * s.law.lambda2, w);
  // At z = 0 the selection b φ2 = w gives Ξ + hδ − w/h = −σ/h: written that way it is exactly 0
  // once σ is, instead of a rounding residue that never vanishes.
  const T xi = Ops::select(step.z == T(0.0), -st->sigma / T(h),
                           st->xi + T(h) * delta - T(h * s.law.lambda2) * step.phi2);
  const T sigma = step.z;
  running = running && Ops::isfinite(sigma) && Ops::isfinite(xi);
  st->sigma = Ops::select(running, sigma, st->sigma);
  st->xi = Ops::select(running, xi, st->xi);
  const T k_next = st->k + T(1.0);
  const Mask origin = sigma == T(0.0) && xi == T(0.0);
  const T since = Ops::select(origin, Ops::select(st->since < T(0.0), k_next, st->since), T(-1.0));
  st->since = Ops::select(running, since, st->since);
  st->k = Ops::select(running, k_next, st->k);
  return running;
}

/// How a run ended.
struct SigmaOutcome {
  double steps = 0.0;   ///< steps taken
  double since = -1.0;  ///< step index since which the state is at the origin, −1 if it is not
  bool converged = false;  ///< at the origin for dwell_steps steps: converged at time since·h
};

/// Which path ran a batch: the SIMD lanes (lane_width runs per instruction), or doubles.
enum class SigmaEngine { scalar, lanes };

/// Runs the model from n initial points (σ0[i], Ξ0[i]) into out[i]. On the lanes when `vector`
/// is true, the build has the vector engine's kernels and the CPU runs them; else on doubles.
/// The outcome is the same on both paths, for any n and any order of the points.
SigmaEngine run_sigma_subsystem(const SigmaSubsystem& s, const double* sigma0, const double* xi0,
                                std::size_t n, SigmaOutcome* out, bool vector = true);

/// Runs per SIMD instruction on the lane path (1 without it).
int sigma_lane_width();

}  // namespace uchosma
