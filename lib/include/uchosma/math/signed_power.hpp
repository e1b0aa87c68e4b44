#pragma once
// Signed power ⌈x⌋^p := |x|^p sign(x) (docs/theory.md §1), written once for any scalar type
// (double, SIMD lanes, ceres::Jet) through argument-dependent lookup of abs/pow.
#include <cmath>

namespace uchosma {

/// ⌈x⌋^p = |x|^p sign(x); ⌈0⌋^p = 0 for p > 0, and sign(x) for p = 0.
template <class T>
T signed_power(const T& x, double p) {
  using std::abs;
  using std::pow;
  if (x > T(0)) return pow(x, p);
  if (x < T(0)) return -pow(-x, p);
  return T(0);
}

/// sign(x) ∈ {−1, 0, 1} (the single-valued selection used when evaluating a law at x = 0).
template <class T>
T sign(const T& x) {
  if (x > T(0)) return T(1);
  if (x < T(0)) return T(-1);
  return T(0);
}

}  // namespace uchosma
