#pragma once
// The grid every fixed-step engine steps on (docs/theory.md §11): K steps of h up to the horizon
// T, the last one shorter when T is not a multiple of h. Header-only, so that expressions
// (expr/expression.hpp, TimeTable) tabulate on exactly the t(k) the engines compute.
#include <algorithm>
#include <cmath>

namespace uchosma {

/// Number of grid steps for horizon T and step h, and the time of grid point k.
struct TimeGrid {
  double h = 0, T = 0;
  long long K = 0;
  TimeGrid(double horizon, double step) : h(step), T(horizon) {
    const double n = horizon / step;
    const long long r = std::llround(n);
    K = std::abs(n - static_cast<double>(r)) <= 1e-9 * std::max(1.0, n)
            ? r
            : static_cast<long long>(std::ceil(n));
    if (K < 1) K = 1;
  }
  double t(long long k) const { return k >= K ? T : static_cast<double>(k) * h; }
  double step(long long k) const { return t(k + 1) - t(k); }
};

}  // namespace uchosma
