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
/// True for the global NLopt algorithms (the pipeline runs them first).
bool is_global_backend(const std::string& name);

/// What a caller may set beyond the budget and the seed.
struct BackendSettings {
  unsigned population = 0;  ///< nlopt:GN_ISRES's population; 0 = NLopt's default, 20 (d + 1)
};

/// Runs back end `name` for at most `budget` evaluations from u0. Returns a one-line termination
/// message. Lets EvaluationStop{interrupted} through (after the solver returned); a spent
/// budget ends the run normally. Throws std::invalid_argument for an unknown name.
std::string run_backend(const std::string& name, Evaluator& evaluator, const std::vector<double>& u0,
                        long long budget, std::uint64_t seed, const BackendSettings& settings = {});

}  // namespace uchosma::tuner
