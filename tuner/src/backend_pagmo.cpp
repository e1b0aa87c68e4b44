// pagmo2 population back ends (backends.hpp): pagmo:cmaes, pagmo:xnes, pagmo:sade. Built only
// with UCHOSMA_PAGMO (CMake finds Debian's libpagmo-dev).
//
// The fitness is the Evaluator's incumbent order (objective.hpp, `better`) as one number:
//   value                        feasible (violation ≤ the evaluator's feasibility tolerance)
//   kInfeasible (1 + violation)  otherwise
// so every feasible point ranks before every infeasible one (the objective's values are far
// below kInfeasible: settling times and penalties of at most 3 T) and infeasible points rank by
// their violation. CMA-ES and xNES use only the ranks of a generation and DE only pairwise
// comparisons, so the large constant does not distort their steps.
//
// Evaluations run one after another on the caller's thread (the problem declares
// thread_safety::none, so pagmo never evaluates in parallel): each evaluation is already a batch
// over the active initial conditions on all simulation threads, and the order of evaluations,
// hence the result, does not depend on the thread count. EvaluationStop (budget, interrupt)
// propagates through pagmo's evolve unchanged; run_backend turns a spent budget into an outcome.
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/threading.hpp>
#include <pagmo/types.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include "backends_internal.hpp"

namespace uchosma::tuner::detail {
namespace {

constexpr double kInfeasible = 1e12;
// The population's initial spread: a third of the unit cube's side, within the quarter to a
// third of the range that CMA-ES's authors recommend for σ0.
constexpr double kSigma0 = 0.3;
// Convergence: the population's fitness spread below kFtol, or its step size below kXtol (unit
// cube). kXtol is the local stages' relative step 10⁻⁴ (backend_nlopt.cpp); the settling times
// are resolved to one tuning step, so a finer search spends evaluations on a flat surface.
constexpr double kFtol = 1e-6;
constexpr double kXtol = 1e-4;

double rank_fitness(const Evaluation& e, double feasibility_tolerance) {
  const double v = e.violation();
  return v <= feasibility_tolerance ? e.value : kInfeasible * (1.0 + v);
}

struct UnitCubeProblem {
  Evaluator* ev = nullptr;
  unsigned d = 0;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    return {rank_fitness(ev->evaluate(x), ev->feasibility_tolerance())};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(d, 0.0), pagmo::vector_double(d, 1.0)};
  }
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::none; }
  std::string get_name() const { return "uchosma settling objective on the unit cube"; }
};

// The smallest population each algorithm accepts (pagmo checks it in evolve).
unsigned min_population(const std::string& algorithm) { return algorithm == "sade" ? 7u : 5u; }

// The default population: CMA-ES's λ = 4 + ⌊3 ln d⌋ (10 for 9 gains) for the evolution
// strategies; 2 (d + 1) for DE, whose mutation needs several distinct partners.
unsigned default_population(const std::string& algorithm, unsigned d) {
  if (algorithm == "sade") return std::max(10u, 2u * (d + 1));
  return 4u + static_cast<unsigned>(std::floor(3.0 * std::log(static_cast<double>(d))));
}

pagmo::algorithm make(const std::string& algorithm, unsigned generations, std::uint64_t seed) {
  const auto s = static_cast<unsigned>(seed & 0xffffffffu);
  if (algorithm == "cmaes")
    return pagmo::algorithm(pagmo::cmaes(generations, -1, -1, -1, -1, kSigma0, kFtol, kXtol, false, true, s));
  if (algorithm == "xnes")
    return pagmo::algorithm(pagmo::xnes(generations, -1, -1, -1, kSigma0, kFtol, kXtol, false, true, s));
  if (algorithm == "sade") return pagmo::algorithm(pagmo::sade(generations, 2u, 1u, kFtol, kXtol, false, s));
  throw std::invalid_argument("unknown pagmo algorithm '" + algorithm + "'");
}

}  // namespace

std::vector<std::string> pagmo_names() { return {"pagmo:cmaes", "pagmo:sade", "pagmo:xnes"}; }

StageOutcome run_pagmo(const std::string& algorithm, Evaluator& ev, const std::vector<double>& u0,
                       long long budget, std::uint64_t seed, unsigned population) {
  const unsigned d = static_cast<unsigned>(u0.size());
  unsigned lambda = population > 0 ? population : default_population(algorithm, d);
  lambda = std::max(lambda, min_population(algorithm));
  // At least one generation after the initial population; a smaller budget shrinks the
  // population (down to the algorithm's minimum; below that the budget ends the run).
  if (budget < 2LL * lambda)
    lambda = std::max(min_population(algorithm), static_cast<unsigned>(std::max<long long>(budget / 2, 1)));
  const auto generations = static_cast<unsigned>(std::max<long long>(1, (budget - lambda) / lambda));
  pagmo::algorithm algo = make(algorithm, generations, seed);

  // The initial population: u0 (the caller's start, usually the last point evaluated, so it
  // costs nothing), then λ − 1 points uniform in the cube from the seed.
  pagmo::problem prob(UnitCubeProblem{&ev, d});
  pagmo::population pop(prob, 0u, static_cast<unsigned>(seed & 0xffffffffu));
  pop.push_back(u0);
  std::mt19937_64 rng(seed);
  for (unsigned i = 1; i < lambda; ++i) {
    pagmo::vector_double x(d);
    for (double& xi : x) xi = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1), portable
    pop.push_back(x);
  }
  pop = algo.evolve(pop);
  // Fitness calls, the cached start included (the evaluator answers a repeated point for free).
  const auto used = static_cast<long long>(pop.get_problem().get_fevals());
  const long long planned = static_cast<long long>(lambda) * (1 + generations);
  StageOutcome out;
  if (used < planned) {
    out.stop = StageStop::converged;
    out.message = fmt::format("pagmo:{}: converged (population's fitness spread < {:g} or step < {:g}) after {} "
                              "generations of {}",
                              algorithm, kFtol, kXtol, (used - lambda) / lambda, lambda);
  } else {
    out.stop = StageStop::budget;
    out.message =
        fmt::format("pagmo:{}: generation limit ({} generations of {}), not converged", algorithm, generations, lambda);
  }
  return out;
}

}  // namespace uchosma::tuner::detail
