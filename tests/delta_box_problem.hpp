#pragma once
// A chain plant x1'' = f + u + d with [disturbance] Delta_box, shared by
// tests/plants/test_rate_box_bound.cpp and tests/verify/test_delta_box.cpp. `delta` is the Delta
// value as TOML (a number or "bound"); the scenario's horizon is `horizon`.
#include <string>

#include "uchosma/problem/problem_file.hpp"

namespace uchosma::testing {

inline Problem delta_box_problem(const std::string& f, const std::string& d, const std::string& box, double u_max,
                                 const std::string& delta, double horizon) {
  return parse_problem(R"toml(
name = "box"
[plant]
kind = "chain"
order = 2
f = ")toml" + f + R"toml("
g = "1"
[disturbance]
d = ")toml" + d + R"toml("
Delta = )toml" + delta + R"toml(
Delta_box = )toml" + box + R"toml(
Delta_u_max = )toml" + std::to_string(u_max) + R"toml(
[controller]
kind = "uchosma"
alpha = 0.5
k = [5.0, 6.0]
eta = [0.5, 0.5]
lambda = [7.0, 21.0]
mu = [1.0, 1.0]
[scenario]
ic_box = [[-1.0, 1.0], [-1.0, 1.0]]
grid = [2, 2]
horizon = )toml" + std::to_string(horizon) + R"toml(
[simulation]
method = "implicit"
step = 1e-3
)toml",
                       "box.toml");
}

}  // namespace uchosma::testing
