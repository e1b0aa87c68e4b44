// Compiled with the SIMD flags of lane_kernels.cpp (tests/CMakeLists.txt); see
// lane_math_probe.hpp.
#include "sim/lane_math_probe.hpp"

#include "sim/vector/lane_math.hpp"

namespace uchosma::lane_probe {

namespace L = sim_detail::lanes;

int width() { return L::W; }

void sin_cos(const double* x, double* s, double* c) {
  const L::SinCos r = L::sin_cos(L::load(x));
  L::store(s, r.s);
  L::store(c, r.c);
}

void cbrt_positive(const double* x, double* r) { L::store(r, L::cbrt_positive(L::load(x))); }

void pow_positive(const double* x, double p, double* r) {
  L::store(r, L::pow_positive(L::load(x), p));
}

void sign(const double* x, double* r) { L::store(r, L::sign(L::load(x))); }

void signed_power(int kind, int n, double p, const double* x, double* r) {
  L::store(r, L::signed_power(kind, n, p, L::load(x)));
}

void std_max(const double* a, const double* b, double* r) {
  L::store(r, L::std_max(L::load(a), L::load(b)));
}

}  // namespace uchosma::lane_probe
