#pragma once
// A state_space plant with internal dynamics, shared by tests/sim/state_bounds_test.cpp and
// tests/verify/test_internal_dynamics.cpp: y'' = u + d with an internal state z' = a z + y that no
// loop controls (relative degree 2 of 3 states). Once y has settled, z follows e^{a t}.
#include <string>

#include "uchosma/problem/problem_file.hpp"

namespace uchosma::testing {

inline Problem internal_dynamics_problem(const std::string& a) {
  return parse_problem(R"toml(
name = "internal"
[plant]
kind = "state_space"
states = ["y", "w", "z"]
f = ["w", "0", ")toml" + a + R"toml(*z + y"]
g = ["0", "1", "0"]
output = "y"
[disturbance]
d = "0.5*sin(2*t)"
Delta = 2.0
[controller]
kind = "uchosma"
alpha = 0.5
k = [5.0, 6.0]
eta = [0.5, 0.5]
lambda = [6.0, 11.0]
mu = [1.0, 1.0]
delta0 = 0.5
[scenario]
ic_box = [[-0.5, 0.5], [-0.5, 0.5], [0.5, 1.0]]
grid = [2, 2, 2]
horizon = 10.0
eps = 1e-3
[simulation]
method = "implicit"
step = 1e-3
)toml",
                       "internal.toml");
}

}  // namespace uchosma::testing
