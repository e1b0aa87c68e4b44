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

void nearbyint(const double* x, double* r) { L::store(r, xsimd::nearbyint(L::load(x))); }

namespace {
void load_rows(int r, const double* x, L::Vec* v) {
  for (int j = 0; j < r; ++j) v[j] = L::load(x + j * L::W);
}
}  // namespace

void nested_hosm_norm(const NestedHosmLaw& g, int i, const double* x, double* r) {
  L::Vec v[kNestedHosmLawOrder];
  load_rows(g.r, x, v);
  L::store(r, uchosma::nested_hosm_norm(g, i, v));
}

void nested_hosm_control(const NestedHosmLaw& g, const double* x, double* r) {
  L::Vec v[kNestedHosmLawOrder];
  load_rows(g.r, x, v);
  L::store(r, uchosma::nested_hosm_control(g, v));
}

}  // namespace uchosma::lane_probe
