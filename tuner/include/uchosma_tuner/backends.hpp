#pragma once
// Optimiser back ends behind one objective interface (objective.hpp). Every back end works on
// u ∈ [0, 1]^d through an Evaluator (budget, stop flag, incumbent, replay), starts from u0, and
// is deterministic for a given seed, so an interrupted run resumed from its checkpoint takes
// the same path. Names (for --optimizer):
//   nlopt:GN_DIRECT_L  global, deterministic (DIRECT-L); ignores u0
//   nlopt:GN_CRS2_LM   global, controlled random search (seeded)
//   nlopt:GN_ISRES     global, evolution strategy; handles the constraints natively (seeded)
//   nlopt:GN_MLSL      global multi-level single linkage with LN_BOBYQA local searches (seeded)
//   nlopt:LN_COBYLA    local, linear approximations; handles the constraints natively
//   nlopt:LN_BOBYQA    local, quadratic models
//   nlopt:LN_SBPLX     local, subplex
//     — algorithms without native constraint support run inside NLOPT_AUGLAG (augmented
//       Lagrangian) when the objective has constraints;
//   ipopt              local refiner: the epigraph reformulation min τ s.t. J_j(u) ≤ τ for the
//                      smooth per-case surrogates J_j, plus g_c(u) ≤ 0; forward-difference
//                      Jacobians, limited-memory Hessian
//   pagmo:cmaes        global, CMA-ES (covariance matrix adaptation evolution strategy; seeded)
//   pagmo:xnes         global, exponential natural evolution strategy (seeded)
//   pagmo:sade         global, self-adaptive differential evolution (jDE; seeded)
//     — pagmo2's, only in a build with UCHOSMA_PAGMO (backend_pagmo.cpp); box-bounded, so the
//       constraints enter through the fitness: feasible points rank by value before every
//       infeasible one, infeasible ones by their violation (the Evaluator's order);
//   ceres              local least-squares refiner on the objective's residuals (time-weighted
//                      state errors at sample times, constraint penalties), bounds [0, 1],
//                      central numeric differentiation
// The incumbent is always judged by the Evaluator on the true objective (value, feasibility),
// so a smooth-surrogate refiner can never return worse gains than it was given.
#include <cstdint>
#include <string>
#include <vector>

#include "uchosma_tuner/objective.hpp"

namespace uchosma::tuner {

/// Every back end name accepted by run_backend.
const std::vector<std::string>& backend_names();
bool is_backend(const std::string& name);
/// True for the global algorithms, NLopt's and pagmo2's (the pipeline runs them first).
bool is_global_backend(const std::string& name);

/// What a caller may set beyond the budget and the seed.
struct BackendSettings {
  /// nlopt:GN_ISRES's population (0 = NLopt's default, 20 (d + 1)) and pagmo's (0 = 4 + ⌊3 ln d⌋
  /// for CMA-ES and xNES, max(10, 2 (d + 1)) for DE).
  unsigned population = 0;
};

/// Why a back end run ended: its own convergence test, its evaluation (or iteration) limit, or
/// something else (a solver's failure status, NLopt's forced stop).
enum class StageStop { converged, budget, other };

struct StageOutcome {
  std::string message;  ///< one line: the back end, its result and what it means
  StageStop stop = StageStop::other;
};

/// Runs back end `name` for at most `budget` evaluations from u0. Returns the termination
/// (message and kind). Lets EvaluationStop{interrupted} through (after the solver returned); a spent
/// budget ends the run normally. Throws std::invalid_argument for an unknown name.
StageOutcome run_backend(const std::string& name, Evaluator& evaluator, const std::vector<double>& u0,
                         long long budget, std::uint64_t seed, const BackendSettings& settings = {});

}  // namespace uchosma::tuner
