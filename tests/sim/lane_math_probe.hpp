#pragma once
// Plain-array entry points to sim/vector/lane_math.hpp for lane_math_test.cpp. Only
// lane_math_probe.cpp is compiled for the SIMD instruction set (-march=${UCHOSMA_SIMD}
// -ffp-contract=off, as lib/src/sim/vector/lane_kernels.cpp): the test itself, GoogleTest and
// the standard library's inline functions stay baseline code, so that a CPU without the ISA
// reaches the test's GTEST_SKIP (an inline function compiled with -march in the test file could
// be the copy the linker keeps for the whole test_sim binary). Each function reads and writes
// width() doubles (one batch).
#include "uchosma/controllers/comparison_laws.hpp"
#include "uchosma/controllers/uchosma_loop.hpp"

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

/// One closed-loop point of the vector engine's kernel on 2·width() lanes, either as one pair
/// (pair = true: sim/vector/lane_pair.hpp's Vec2) or as two single vectors: the plant's local
/// terms, chain coordinates, UCHOSMA's evaluate and implicit step (step h), actuator, x' and e'.
/// plant: 0 robot arm, 1 car, 2 helicopter (their models' default parameters except those given
/// below); rows of 2·width() doubles: x (nx rows), z (2 rows per loop), F (one per loop), d (one);
/// out: e, vchain, z_next, u, x', e' (ne + nl + 2 nl + nu + nx + ne rows). Returns the rows written.
int pair_point(int plant, bool pair, const UchosmaLaw& law, double h, const double* x, const double* z,
               const double* F, const double* d, double* out);

}  // namespace uchosma::lane_probe
