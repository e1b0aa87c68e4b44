#pragma once
// Plain-array entry points to sim/vector/lane_math.hpp for lane_math_test.cpp. Only
// lane_math_probe.cpp is compiled for the SIMD instruction set (-march=${UCHOSMA_SIMD}
// -ffp-contract=off, as lib/src/sim/vector/lane_kernels.cpp): the test itself, GoogleTest and
// the standard library's inline functions stay baseline code, so that a CPU without the ISA
// reaches the test's GTEST_SKIP (an inline function compiled with -march in the test file could
// be the copy the linker keeps for the whole test_sim binary). Each function reads and writes
// width() doubles (one batch).
#include "uchosma/controllers/comparison_laws.hpp"

namespace uchosma::lane_probe {

int width();
void sin_cos(const double* x, double* s, double* c);
void cbrt_positive(const double* x, double* r);
void pow_positive(const double* x, double p, double* r);
void sign(const double* x, double* r);
/// ⌈x⌋^p with the SignedPowerForm kind (as an int, Kind order) and integer n of lanes::signed_power.
void signed_power(int kind, int n, double p, const double* x, double* r);
void std_max(const double* a, const double* b, double* r);
/// xsimd::nearbyint (the sampled kernel's encoder rounding, lane_kernels.cpp).
void nearbyint(const double* x, double* r);
/// Levant's N_{i,r} and u (controllers/comparison_laws.hpp) on lanes: x holds g.r rows of width()
/// doubles (row j: the lanes' x_{j+1}).
void nested_hosm_norm(const NestedHosmLaw& g, int i, const double* x, double* r);
void nested_hosm_control(const NestedHosmLaw& g, const double* x, double* r);

}  // namespace uchosma::lane_probe
