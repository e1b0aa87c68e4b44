#include "uchosma_tuner/backends.hpp"

#include <algorithm>
#include <stdexcept>

#include "backends_internal.hpp"

namespace uchosma::tuner {

const std::vector<std::string>& backend_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = detail::nlopt_names();
    n.push_back("ipopt");
    n.push_back("ceres");
#ifdef UCHOSMA_HAVE_PAGMO
    for (auto& p : detail::pagmo_names()) n.push_back(std::move(p));
#endif
    return n;
  }();
  return names;
}

bool is_backend(const std::string& name) {
  const auto& n = backend_names();
  return std::find(n.begin(), n.end(), name) != n.end();
}

bool is_global_backend(const std::string& name) {
  return name.rfind("nlopt:G", 0) == 0 || name.rfind("pagmo:", 0) == 0;
}

StageOutcome run_backend(const std::string& name, Evaluator& evaluator, const std::vector<double>& u0,
                         long long budget, std::uint64_t seed, const BackendSettings& settings) {
  if (!is_backend(name)) throw std::invalid_argument("unknown optimizer '" + name + "'");
  evaluator.set_stage_budget(budget);
  StageOutcome outcome;
  try {
    if (name == "ipopt") outcome = detail::run_ipopt(evaluator, u0, budget);
    else if (name == "ceres") outcome = detail::run_ceres(evaluator, u0, budget);
#ifdef UCHOSMA_HAVE_PAGMO
    else if (name.rfind("pagmo:", 0) == 0)
      outcome = detail::run_pagmo(name.substr(6), evaluator, u0, budget, seed, settings.population);
#endif
    else outcome = detail::run_nlopt(name.substr(6), evaluator, u0, budget, seed, settings.population);
  } catch (const EvaluationStop& s) {
    evaluator.clear_stage_budget();
    if (s.reason == EvaluationStop::Reason::interrupted) throw;
    outcome = {name + ": evaluation budget spent", StageStop::budget};
  }
  evaluator.clear_stage_budget();
  return outcome;
}

}  // namespace uchosma::tuner
