#pragma once
// Entry points of the individual back ends (backends.cpp dispatches by name).
#include <cstdint>
#include <string>
#include <vector>

#include "uchosma_tuner/backends.hpp"

namespace uchosma::tuner::detail {

std::vector<std::string> nlopt_names();
StageOutcome run_nlopt(const std::string& algorithm, Evaluator& ev, const std::vector<double>& u0,
                      long long budget, std::uint64_t seed, unsigned population);
StageOutcome run_ipopt(Evaluator& ev, const std::vector<double>& u0, long long budget);
StageOutcome run_ceres(Evaluator& ev, const std::vector<double>& u0, long long budget);
#ifdef UCHOSMA_HAVE_PAGMO
std::vector<std::string> pagmo_names();
StageOutcome run_pagmo(const std::string& algorithm, Evaluator& ev, const std::vector<double>& u0,
                       long long budget, std::uint64_t seed, unsigned population);
#endif

}  // namespace uchosma::tuner::detail
