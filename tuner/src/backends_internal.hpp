#pragma once
// Entry points of the individual back ends (backends.cpp dispatches by name).
#include <cstdint>
#include <string>
#include <vector>

#include "uchosma_tuner/objective.hpp"

namespace uchosma::tuner::detail {

std::vector<std::string> nlopt_names();
std::string run_nlopt(const std::string& algorithm, Evaluator& ev, const std::vector<double>& u0,
                      long long budget, std::uint64_t seed, unsigned population);
std::string run_ipopt(Evaluator& ev, const std::vector<double>& u0, long long budget);
std::string run_ceres(Evaluator& ev, const std::vector<double>& u0, long long budget);

}  // namespace uchosma::tuner::detail
