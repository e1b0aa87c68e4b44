// Lane-wise math of the vector engine (lib/src/sim/vector/lane_math.hpp, called through
// lane_math_probe.cpp, compiled with the kernels' SIMD flags) against independent computations:
// glibc's std::sin, std::cos, std::cbrt, std::pow, the long double sinl, cosl, cbrtl, the
// scalar engine's detail::cbrt_positive, std::max. The bounds asserted are a little above the errors measured
// (stated beside each, in ulps of the reference: the distance between the two doubles counted
// in representable numbers), over fixed seeds. Skipped on a CPU without the ISA.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "sim/lane_math_probe.hpp"
#include "sim/simd_cpu.hpp"
#include "uchosma/controllers/nested_hosm.hpp"
#include "uchosma/controllers/uchosma_law.hpp"
#include "uchosma/theory/alpha.hpp"

namespace uchosma {
namespace {

namespace P = lane_probe;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMedium = 823549.6653758251;  // 2^19 π/2: beyond it sin_cos takes libm
constexpr int kMaxW = 8;

using testing::cpu_runs_simd;

class LaneMath : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!cpu_runs_simd()) GTEST_SKIP() << "CPU without the vector engine's instruction set";
    w = P::width();
    ASSERT_GE(w, 1);
    ASSERT_LE(w, kMaxW);
  }
  int w = 0;
};

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

/// Distance between a and b in representable doubles (0 when equal, also for ±0; both NaN: 0).
double ulps(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b) ? 0.0 : kInf;
  auto ord = [](double x) {
    const auto u = static_cast<std::int64_t>(bits(x));
    return u < 0 ? std::numeric_limits<std::int64_t>::min() - u : u;
  };
  const std::int64_t d = ord(a) - ord(b);
  return static_cast<double>(d < 0 ? -d : d);
}

bool same_bits(double a, double b) { return bits(a) == bits(b); }

/// Applies sin_cos to xs (any length) batch by batch, padding the last batch with 0.
void sin_cos_all(int w, const std::vector<double>& xs, std::vector<double>& s,
                 std::vector<double>& c) {
  s.resize(xs.size());
  c.resize(xs.size());
  for (std::size_t i = 0; i < xs.size(); i += static_cast<std::size_t>(w)) {
    double in[kMaxW] = {}, so[kMaxW], co[kMaxW];
    const std::size_t n = std::min(xs.size() - i, static_cast<std::size_t>(w));
    std::copy_n(xs.begin() + static_cast<std::ptrdiff_t>(i), n, in);
    P::sin_cos(in, so, co);
    std::copy_n(so, n, s.begin() + static_cast<std::ptrdiff_t>(i));
    std::copy_n(co, n, c.begin() + static_cast<std::ptrdiff_t>(i));
  }
}

struct SinCosErr {
  double sin = 0, cos = 0;
};

SinCosErr sin_cos_error(int w, const std::vector<double>& xs) {
  std::vector<double> s, c;
  sin_cos_all(w, xs, s, c);
  SinCosErr e;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    e.sin = std::max(e.sin, ulps(s[i], std::sin(xs[i])));
    e.cos = std::max(e.cos, ulps(c[i], std::cos(xs[i])));
  }
  return e;
}

std::vector<double> uniform(std::uint64_t seed, double lo, double hi, std::size_t n) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> d(lo, hi);
  std::vector<double> v(n);
  for (auto& x : v) x = d(g);
  return v;
}

/// Positive x = 10^u, u uniform in [lo, hi].
std::vector<double> log_uniform(std::uint64_t seed, double lo, double hi, std::size_t n) {
  std::vector<double> v = uniform(seed, lo, hi, n);
  for (auto& x : v) x = std::pow(10.0, x);
  return v;
}

/// Random positive finite doubles, uniform in the bit pattern: every exponent incl. subnormals.
std::vector<double> positive_bits(std::uint64_t seed, std::size_t n) {
  std::mt19937_64 g(seed);
  std::uniform_int_distribution<std::uint64_t> d(1, bits(std::numeric_limits<double>::max()));
  std::vector<double> v(n);
  for (auto& x : v) x = std::bit_cast<double>(d(g));
  return v;
}

constexpr std::size_t kN = 1'000'000;

// ---- sin_cos --------------------------------------------------------------------------------
// Measured max distance from glibc's std::sin / std::cos (themselves within ~0.5 ulp) over 10^6
// points each, sin / cos: [−π/4, π/4] 1 / 1; [−10, 10] 2 / 1; [−1e5, 1e5] 2 / 2;
// [−2^19 π/2, 2^19 π/2] 2 / 2; within 2^20 ulps of k π/2, |k| ≤ 2^19: 1 / 1. Asserted: ≤ 2.

TEST_F(LaneMath, SinCosWithinBoundOfLibmOnRanges) {
  struct Range {
    double lo, hi, bound;
  };
  const Range ranges[] = {
      {-std::numbers::pi / 4, std::numbers::pi / 4, 2.0},
      {-10.0, 10.0, 2.0},
      {-1e5, 1e5, 2.0},
      {-kMedium, kMedium, 2.0},
  };
  std::uint64_t seed = 1;
  for (const Range& r : ranges) {
    const SinCosErr e = sin_cos_error(w, uniform(seed++, r.lo, r.hi, kN));
    std::printf("sin_cos [%g, %g]: max %g ulps (sin), %g ulps (cos)\n", r.lo, r.hi, e.sin, e.cos);
    EXPECT_LE(e.sin, r.bound) << "[" << r.lo << ", " << r.hi << "]";
    EXPECT_LE(e.cos, r.bound) << "[" << r.lo << ", " << r.hi << "]";
  }
}

TEST_F(LaneMath, SinCosNearMultiplesOfHalfPi) {
  // x within ±2^20 ulps of the double nearest k π/2: the reduction cancels most of x there,
  // the result (sin or cos) is small, and its ulp error is what the three-part π/2 buys.
  std::mt19937_64 g(7);
  std::uniform_int_distribution<std::int64_t> k(-(1 << 19), 1 << 19);
  std::uniform_int_distribution<std::int64_t> off(-(1 << 20), 1 << 20);
  std::vector<double> xs(kN);
  for (auto& x : xs) {
    const double base = static_cast<double>(k(g)) * (std::numbers::pi / 2);
    x = std::bit_cast<double>(static_cast<std::uint64_t>(static_cast<std::int64_t>(bits(base)) +
                                                         off(g)));
    if (!(std::abs(x) <= kMedium)) x = base;
  }
  const SinCosErr e = sin_cos_error(w, xs);
  std::printf("sin_cos near k pi/2: max %g ulps (sin), %g ulps (cos)\n", e.sin, e.cos);
  EXPECT_LE(e.sin, 2.0);
  EXPECT_LE(e.cos, 2.0);
}

TEST_F(LaneMath, SinCosOfLargeArgumentsWithinAnUlp) {
  // SLEEF's deterministic sincos (u10) states ≤ 1 ulp for every finite argument, its exact range
  // reduction included: |x| > 2^19 π/2 log-uniform to 1e300, both signs, every other batch mixed
  // with small arguments, against glibc's long double sinl/cosl rounded to double.
  std::vector<double> xs = log_uniform(11, std::log10(kMedium), 300.0, kN);
  std::mt19937_64 g(12);
  std::uniform_real_distribution<double> small(-10.0, 10.0);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (i % 2) xs[i] = -xs[i];
    if (i % 3 == 0 && (i / static_cast<std::size_t>(w)) % 2) xs[i] = small(g);
  }
  xs.push_back(std::nextafter(kMedium, kInf));
  xs.push_back(-std::nextafter(kMedium, kInf));
  xs.push_back(std::numeric_limits<double>::max());
  std::vector<double> s, c;
  sin_cos_all(w, xs, s, c);
  double worst = 0.0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const long double x = xs[i];
    worst = std::max({worst, ulps(s[i], static_cast<double>(sinl(x))), ulps(c[i], static_cast<double>(cosl(x)))});
  }
  std::printf("sin_cos beyond 2^19 pi/2: max %g ulps of sinl/cosl\n", worst);
  EXPECT_LE(worst, 1.0);
}

TEST_F(LaneMath, SinCosOfInfAndNaNIsNaN) {
  const double xs[] = {kInf, -kInf, kNaN, -kNaN, 0.5, -0.0, 0.0, 1e300};
  for (int j = 0; j < 8; ++j) {
    double in[kMaxW], s[kMaxW], c[kMaxW];
    for (int i = 0; i < w; ++i) in[i] = xs[(i + j) % 8];
    P::sin_cos(in, s, c);
    for (int i = 0; i < w; ++i) {
      if (std::isfinite(in[i])) {
        EXPECT_EQ(ulps(s[i], std::sin(in[i])), 0.0) << in[i];
        EXPECT_EQ(ulps(c[i], std::cos(in[i])), 0.0) << in[i];
        continue;
      }
      EXPECT_TRUE(std::isnan(s[i])) << in[i];
      EXPECT_TRUE(std::isnan(c[i])) << in[i];
    }
  }
  // sin(±0) = ±0 (sign kept), cos(±0) = 1.
  double in[kMaxW], s[kMaxW], c[kMaxW];
  for (int i = 0; i < w; ++i) in[i] = i % 2 ? -0.0 : 0.0;
  P::sin_cos(in, s, c);
  for (int i = 0; i < w; ++i) {
    EXPECT_TRUE(same_bits(s[i], in[i])) << i;
    EXPECT_EQ(c[i], 1.0);
  }
}

TEST_F(LaneMath, SinSquaredPlusCosSquaredIsOne) {
  // |s² + c² − 1| in units of 2^-52 (one ulp above 1), s² + c² computed in long double.
  std::vector<double> xs = uniform(21, -1e5, 1e5, kN);
  std::vector<double> s, c;
  sin_cos_all(w, xs, s, c);
  long double worst = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const long double si = s[i], ci = c[i];
    worst = std::max(worst, std::abs(si * si + ci * ci - 1.0L) / 0x1p-52L);
  }
  std::printf("sin^2 + cos^2 - 1: max %Lg x 2^-52\n", worst);
  EXPECT_LE(worst, 1.5L);  // measured 1.35
}

// ---- lane independence ----------------------------------------------------------------------

/// Neighbours of every kind the functions treat apart: ordinary, huge (libm fallbacks; SLEEF's
/// plain sincos switches its range reduction for the whole vector there), NaN, ±inf, subnormal,
/// zero.
double neighbour(std::mt19937_64& g) {
  std::uniform_int_distribution<int> kind(0, 6);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  switch (kind(g)) {
    case 0: return u(g);
    case 1: return std::pow(10.0, 300.0 * std::abs(u(g)) / 10.0);
    case 2: return kNaN;
    case 3: return kInf;
    case 4: return -kInf;
    case 5: return 0x1p-1070 * std::abs(u(g));
    default: return 0.0;
  }
}

TEST_F(LaneMath, ALaneDoesNotDependOnItsNeighbours) {
  // The same x in every lane position, the other lanes random of every kind, gives the same
  // bits as a batch of x alone: a batch's results do not depend on how the jobs were blocked.
  std::mt19937_64 g(31);
  std::vector<double> xs = uniform(32, -2e6, 2e6, 2000);
  const std::vector<double> big = log_uniform(34, 6.0, 300.0, 500);  // SLEEF's own range switches
  for (std::size_t i = 0; i < big.size(); ++i) xs[i * 4] = i % 2 ? -big[i] : big[i];
  const std::vector<double> pos = log_uniform(33, -310.0, 308.0, 2000);
  std::size_t diffs = 0;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    double in[kMaxW], s0[kMaxW], c0[kMaxW], r0[kMaxW], q0[kMaxW];
    std::fill_n(in, w, xs[k]);
    P::sin_cos(in, s0, c0);
    std::fill_n(in, w, pos[k]);
    P::cbrt_positive(in, r0);
    P::pow_positive(in, 0.6, q0);
    for (int j = 0; j < w; ++j)
      for (int rep = 0; rep < 4; ++rep) {
        double s[kMaxW], c[kMaxW], r[kMaxW], q[kMaxW];
        for (int i = 0; i < w; ++i) in[i] = neighbour(g);
        in[j] = xs[k];
        P::sin_cos(in, s, c);
        diffs += !same_bits(s[j], s0[0]) + !same_bits(c[j], c0[0]);
        for (int i = 0; i < w; ++i) in[i] = std::abs(neighbour(g));
        in[j] = pos[k];
        P::cbrt_positive(in, r);
        P::pow_positive(in, 0.6, q);
        diffs += !same_bits(r[j], r0[0]) + !same_bits(q[j], q0[0]);
      }
  }
  EXPECT_EQ(diffs, 0u);
}

// ---- cbrt_positive --------------------------------------------------------------------------

TEST_F(LaneMath, CbrtIsTheScalarEnginesToTheBit) {
  // Positive finite doubles uniform in the bit pattern (all exponents, ~0.05 % subnormal), more
  // subnormals, and the ends of the ranges: the same bits as detail::cbrt_positive. Normal x
  // take the lane algorithm: measured within 1 ulp of cbrtl (long double, rounded: the
  // reference; the algorithm is < 0.667 ulps) and within 3 of glibc's std::cbrt, which is
  // itself up to ~2.5 ulps off (e.g. ∛0x1.f46411e9ac8a9p-773); |r³/x − 1| ≤ 1.98·2^-52
  // measured. Subnormal x take std::cbrt: the same bits.
  std::vector<double> xs = positive_bits(41, kN);
  for (double x : {std::numeric_limits<double>::denorm_min(), 0x1p-1022,
                   std::nextafter(0x1p-1022, 0.0), std::nextafter(0x1p-1022, 1.0),
                   std::numeric_limits<double>::max(), 1.0, 8.0, 27.0, 0.125})
    xs.push_back(x);
  const std::vector<double> sub = uniform(42, 0.0, 0x1p-1022, 10000);
  xs.insert(xs.end(), sub.begin(), sub.end());
  std::size_t mismatches = 0, subnormal_mismatches = 0;
  double vs_libm = 0, vs_cbrtl = 0;
  long double cube = 0;
  for (std::size_t i = 0; i < xs.size(); i += static_cast<std::size_t>(w)) {
    double in[kMaxW], r[kMaxW];
    for (int j = 0; j < w; ++j)
      in[j] = xs[std::min(i + static_cast<std::size_t>(j), xs.size() - 1)];
    P::cbrt_positive(in, r);
    for (int j = 0; j < w; ++j) {
      if (in[j] == 0.0) continue;
      mismatches += !same_bits(r[j], detail::cbrt_positive(in[j]));
      if (in[j] < 0x1p-1022) {
        subnormal_mismatches += !same_bits(r[j], std::cbrt(in[j]));
        continue;
      }
      vs_libm = std::max(vs_libm, ulps(r[j], std::cbrt(in[j])));
      vs_cbrtl = std::max(
          vs_cbrtl, ulps(r[j], static_cast<double>(std::cbrt(static_cast<long double>(in[j])))));
      const long double rr = r[j];
      cube = std::max(cube, std::abs(rr * rr * rr / in[j] - 1.0L) / 0x1p-52L);
    }
  }
  std::printf("cbrt (normal x): max %g ulps of std::cbrt, %g of cbrtl; |r^3/x - 1| max %Lg x "
              "2^-52\n",
              vs_libm, vs_cbrtl, cube);
  EXPECT_EQ(mismatches, 0u);
  EXPECT_EQ(subnormal_mismatches, 0u);
  EXPECT_LE(vs_cbrtl, 1.0);
  EXPECT_LE(vs_libm, 3.0);
  EXPECT_LE(cube, 2.1L);  // 3 × 0.667 ulps of a mantissa near 1: 2·2^-52
}

// ⌈x⌋^{2/3} and ⌈x⌋^{5/3} go through ∛(x²): where x² underflows to 0 for a nonzero x the scalar
// law gives 0 (std::cbrt(0)); the lanes gave NaN (cbrt_positive leaves 0 unspecified). Both
// engines must agree to the bit there, at the underflow boundary and on ordinary values.
TEST_F(LaneMath, TwoAndFiveThirdsPowersOfTinyArgumentsAreTheScalarLaws) {
  const double xs[] = {1e-170, -1e-170, 1e-200, -3e-250, 0x1p-538, std::nextafter(0x1p-537, 1.0),
                       1e-161, 1e-160, 0x1p-1074, -0x1p-1074, 0.0, -0.0, 0.7, -2.5, 1e100};
  const std::size_t n = sizeof xs / sizeof xs[0];
  for (const double p : {2.0 / 3.0, 5.0 / 3.0}) {
    const SignedPowerForm form(p);
    ASSERT_TRUE(form.kind() == SignedPowerForm::Kind::two_thirds ||
                form.kind() == SignedPowerForm::Kind::five_thirds);
    for (std::size_t i = 0; i < n; i += static_cast<std::size_t>(w)) {
      double in[kMaxW], r[kMaxW];
      for (int j = 0; j < w; ++j) in[j] = xs[std::min(i + static_cast<std::size_t>(j), n - 1)];
      P::signed_power(static_cast<int>(form.kind()), 1, p, in, r);
      for (int j = 0; j < w; ++j) {
        const double want = form(in[j]);
        EXPECT_FALSE(std::isnan(r[j])) << "p = " << p << ", x = " << in[j];
        EXPECT_TRUE(same_bits(r[j], want) || (r[j] == 0.0 && want == 0.0))
            << "p = " << p << ", x = " << in[j] << ": lanes " << r[j] << ", scalar " << want;
      }
    }
  }
  // Where x² underflows the value is 0 (a few hundred orders of magnitude below anything the
  // law adds it to), on both engines.
  EXPECT_EQ(SignedPowerForm(2.0 / 3.0)(1e-170), 0.0);
}

// Levant's nested law (controllers/comparison_laws.hpp) on lanes against the same template on
// doubles: N_{i,4} where the sum overflows (log-sum-exp, libm's log and exp lane by lane: the
// scalar value to the bit), at 0 (0), NaN (NaN), and of other arguments (pow on lanes within an
// ulp, PowWithinAnUlp; the bound allows 4 + |p ln x| ulps per power); u = −α Ψ of every case,
// exactly.
TEST_F(LaneMath, NestedHosmOnLanesIsTheScalarTemplate) {
  const NestedHosmLaw g = nested_hosm_law(4, 2.0, {0.5, 1.0, 3.0});
  // Columns: overflow in x1, x2 or x3, all three huge, 0, NaN, ordinary, negative ordinary.
  const double cases[8][4] = {{1e120, 2.0, -3.0, 1.0}, {0.5, -1e80, 1.0, 0.0}, {-0.1, 0.2, 1e60, -1.0},
                              {1e200, -1e150, 1e100, 5.0}, {0.0, 0.0, 0.0, 0.0}, {kNaN, 1.0, 2.0, 3.0},
                              {0.3, -1.7, 2.2, 0.4}, {-8.0, 4.0, -100.0, 2.0}};
  for (int first = 0; first < 8; first += w) {
    double x[4 * kMaxW];
    for (int j = 0; j < 4; ++j)
      for (int l = 0; l < w; ++l) x[j * w + l] = cases[std::min(first + l, 7)][j];
    for (int i = 1; i <= 3; ++i) {
      double r[kMaxW];
      P::nested_hosm_norm(g, i, x, r);
      for (int l = 0; l < w; ++l) {
        const double* c = cases[std::min(first + l, 7)];
        const double want = nested_hosm_norm(g, i, c);
        const std::string what = "N_" + std::to_string(i) + " of case " + std::to_string(std::min(first + l, 7));
        // The overflow path is taken for i ≥ 2 (N_1 is one power); x^p on lanes is within
        // ~|p ln x| ulps (lane_math.hpp), so the bound adds those of the terms and of the result.
        double sum = 0.0, ulps = 4.0 + std::abs(std::log(std::abs(want)));
        for (int j = 0; j < i; ++j) {
          sum += std::pow(std::abs(c[j]), g.term_exp[j]);
          if (c[j] != 0.0) ulps += std::abs(g.term_exp[j] * std::log(std::abs(c[j])));
        }
        if (std::isnan(want)) {
          EXPECT_TRUE(std::isnan(r[l])) << what;
        } else if ((i >= 2 && !std::isfinite(sum)) || want == 0.0) {
          EXPECT_TRUE(same_bits(r[l], want)) << what << ": lanes " << r[l] << ", scalar " << want;
        } else {
          EXPECT_LE(std::abs(r[l] - want), ulps * std::abs(want) * std::numeric_limits<double>::epsilon())
              << what << ": lanes " << r[l] << ", scalar " << want;
        }
      }
    }
    double u[kMaxW];
    P::nested_hosm_control(g, x, u);
    for (int l = 0; l < w; ++l)
      EXPECT_EQ(u[l], nested_hosm_control(g, cases[std::min(first + l, 7)])) << "u of case " << first + l;
  }
}

TEST_F(LaneMath, CbrtOfInfAndNaNIsLibm) {
  double in[kMaxW], r[kMaxW];
  const double xs[] = {kInf, kNaN, 2.0, 0x1p-1074};
  for (int i = 0; i < w; ++i) in[i] = xs[i % 4];
  P::cbrt_positive(in, r);
  for (int i = 0; i < w; ++i) {
    if (std::isnan(in[i])) {
      EXPECT_TRUE(std::isnan(r[i]));
    } else {
      EXPECT_TRUE(same_bits(r[i], detail::cbrt_positive(in[i]))) << in[i];
      if (in[i] != 2.0) {
        EXPECT_TRUE(same_bits(r[i], std::cbrt(in[i]))) << in[i];
      }
    }
  }
}

// ---- pow_positive ---------------------------------------------------------------------------
// exp(p log x) with the logarithm in two doubles (lane_math.hpp), so the error does not grow with
// |p ln x|. Measured over 10^6 log-uniform x in [1e-300, 1e300] per exponent (the test draws
// 250 000), against the long
// double powl rounded (the rounding itself is ≤ 0.5 ulp, so "1 ulp" here is ≤ 0.5 + the error):
// at most 1 ulp of powl and of std::pow for every exponent below, also with x in [1e-3, 1e3]
// (bench/README.md "The lane power": ≤ 0.8 ulp of the exact value). Asserted: ≤ 1 ulp of powl,
// ≤ 2 of std::pow (glibc's own error is ≤ 0.52). Lanes with |p ln x| within 1 of the fallback
// threshold 700 are left out: there the lane and the libm paths meet.

TEST_F(LaneMath, PowWithinAnUlp) {
  const double ps[] = {0.6, 1.0 / 3, 2.0 / 3, 0.75, 1.5, 5.0 / 3, 4.0 / 3, 0.6552777, 1.0 / 0.4873, 3.7, 0.05};
  std::uint64_t seed = 51;
  for (double p : ps) {
    const std::vector<double> xs = log_uniform(seed++, -300.0, 300.0, kN / 4);
    double worst = 0, worst_libm = 0;
    std::size_t fallback_mismatch = 0, checked = 0;
    for (std::size_t i = 0; i < xs.size(); i += static_cast<std::size_t>(w)) {
      double in[kMaxW], r[kMaxW];
      for (int j = 0; j < w; ++j) in[j] = xs[i + static_cast<std::size_t>(j)];
      P::pow_positive(in, p, r);
      for (int j = 0; j < w; ++j) {
        const double ref = std::pow(in[j], p);
        const double y = std::abs(p * std::log(in[j]));
        if (!(y < 699.0)) {  // near or past the fallback threshold |p log x| ≥ 700
          if (y > 701.0) fallback_mismatch += !same_bits(r[j], ref);
          continue;
        }
        ++checked;
        worst = std::max(worst, ulps(r[j], static_cast<double>(std::pow(static_cast<long double>(in[j]),
                                                                         static_cast<long double>(p)))));
        worst_libm = std::max(worst_libm, ulps(r[j], ref));
      }
    }
    std::printf("pow p=%.17g: max %g ulps of powl, %g of std::pow (%zu values)\n", p, worst, worst_libm, checked);
    EXPECT_GT(checked, kN / 40) << p;  // p = 3.7: |ln x| < 189, 27 % of the range
    EXPECT_EQ(fallback_mismatch, 0u) << p;
    EXPECT_LE(worst, 1.0) << p;
    EXPECT_LE(worst_libm, 2.0) << p;
  }
}

TEST_F(LaneMath, PowFallbackRangesAreLibmExactly) {
  // Subnormal, infinite and NaN x, and |p log x| ≥ 700, take std::pow lane by lane.
  const double ps[] = {0.6, 5.0 / 3, 1.5, 3.7};
  std::mt19937_64 g(61);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t mismatches = 0;
  for (double p : ps)
    for (int k = 0; k < 20000; ++k) {
      double in[kMaxW], r[kMaxW];
      for (int j = 0; j < w; ++j) {
        switch ((k + j) % 5) {
          case 0: in[j] = 0x1p-1022 * u(g); break;                        // subnormal
          case 1: in[j] = std::exp((700.0 + 10.0 * u(g)) / p); break;     // p log x > 700
          case 2: in[j] = std::exp(-(700.0 + 10.0 * u(g)) / p); break;    // p log x < −700
          case 3: in[j] = u(g) < 0.5 ? kInf : kNaN; break;
          default: in[j] = std::pow(10.0, 20.0 * u(g) - 10.0); break;     // ordinary
        }
      }
      P::pow_positive(in, p, r);
      for (int j = 0; j < w; ++j) {
        const bool fallback = !(in[j] >= 0x1p-1022) || std::isinf(in[j]) ||
                              std::abs(p * std::log(in[j])) >= 700.0001;
        if (fallback && in[j] != 0.0 && !same_bits(r[j], std::pow(in[j], p)) &&
            !(std::isnan(r[j]) && std::isnan(std::pow(in[j], p))))
          ++mismatches;
      }
    }
  EXPECT_EQ(mismatches, 0u);
}

// ---- sign, std_max --------------------------------------------------------------------------

TEST_F(LaneMath, SignOfSpecialValues) {
  // sign(±0) = +0, sign(NaN) = +0 (as the scalar comparisons x > 0, x < 0), ±inf and
  // subnormals ±1.
  const double xs[] = {0.0, -0.0, kNaN, -kNaN, kInf, -kInf, 0x1p-1074, -0x1p-1074, 3.0, -2.5};
  const double want[] = {0.0, 0.0, 0.0, 0.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0};
  for (int j = 0; j < 10; ++j) {
    double in[kMaxW], r[kMaxW];
    for (int i = 0; i < w; ++i) in[i] = xs[(i + j) % 10];
    P::sign(in, r);
    for (int i = 0; i < w; ++i) EXPECT_TRUE(same_bits(r[i], want[(i + j) % 10])) << in[i];
  }
}

TEST_F(LaneMath, StdMaxIsStdMaxToTheBitIncludingNaNAndSignedZeros) {
  // std::max(a, b) = a unless a < b: max(a, NaN) = a, max(NaN, b) = NaN, max(+0, −0) = +0,
  // max(−0, +0) = −0.
  const double vals[] = {0.0, -0.0, kNaN, kInf, -kInf, 1.0, -1.0, 0x1p-1074, 1e300};
  constexpr int n = 9;
  std::size_t mismatches = 0;
  for (int a = 0; a < n; ++a)
    for (int b0 = 0; b0 < n; b0 += 1) {
      double x[kMaxW], y[kMaxW], r[kMaxW];
      for (int i = 0; i < w; ++i) {
        x[i] = vals[a];
        y[i] = vals[(b0 + i) % n];
      }
      P::std_max(x, y, r);
      for (int i = 0; i < w; ++i) mismatches += !same_bits(r[i], std::max(x[i], y[i]));
    }
  EXPECT_EQ(mismatches, 0u);
}

// The sampled kernel quantises e_1 as q · nearbyint(e_1 / q) on lanes, run_sampled with
// std::nearbyint: the two must round alike, halves to even included (0.5 → 0, 1.5 → 2, −2.5 → −2),
// signed zeros, the largest non-integers and random values at every scale.
TEST_F(LaneMath, NearbyintIsStdNearbyintToTheBit) {
  std::vector<double> vals = {0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.49999999999999994,
                              4503599627370495.5, -4503599627370495.5, 4503599627370497.0, 1e300,
                              kInf, -kInf, 0x1p-1074};
  vals.reserve(vals.size() + 4096);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 2048; ++i) vals.push_back(u(rng) * std::pow(10.0, (i % 12) - 2));
  for (int i = 0; i < 2048; ++i) vals.push_back(std::floor(u(rng) * 1000.0) + 0.5);  // exact halves
  std::size_t mismatches = 0;
  for (std::size_t k = 0; k + static_cast<std::size_t>(w) <= vals.size(); k += static_cast<std::size_t>(w)) {
    double r[kMaxW];
    P::nearbyint(vals.data() + k, r);
    for (int i = 0; i < w; ++i) mismatches += !same_bits(r[i], std::nearbyint(vals[k + static_cast<std::size_t>(i)]));
  }
  EXPECT_EQ(mismatches, 0u);
}

// ---- two chunks per pass (sim/vector/lane_pair.hpp) ------------------------------------------
// The kernel's closed-loop point on a pair of vectors against the same point on each vector
// alone: every output lane to the bit, for the arm, the car and the helicopter under UCHOSMA with
// general exponents and the implicit step, over random states that take both branches of the
// implicit solve (|w| below and above the jump), zeros, and a NaN or huge lane among finite ones
// (the solve's loops then run for the other half's lanes too, which must change nothing).
TEST_F(LaneMath, PairsGiveEveryLaneItsSingleVectorValue) {
  const int W2 = 2 * w;
  std::mt19937_64 g(97);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::size_t compared = 0, finite = 0, mismatches = 0;
  for (int plant = 0; plant < 3; ++plant) {
    const int n = plant == 1 ? 3 : 2, nx = 4 - (plant == 0 ? 2 : 0), nl = plant == 2 ? 2 : 1;
    NominalGains ng;
    ng.k = n == 3 ? std::vector<double>{12.0, 9.0, 4.0} : std::vector<double>{9.0, 5.0};
    ng.eta = n == 3 ? std::vector<double>{0.5, 0.8, 0.3} : std::vector<double>{1.2, 0.7};
    ng.alpha = alpha_recursion(n, 0.6552777);
    ng.finalize();
    SuperTwistingGains sg;
    sg.lambda1 = 6.5;
    sg.lambda2 = 17.0;
    sg.mu1 = 1.3;
    sg.mu2 = 0.8;
    const UchosmaLaw law{ng.law(), sg.law()};
    for (int trial = 0; trial < 3000; ++trial) {
      const double scale = std::pow(10.0, 4.0 * u(g));  // states from 1e-4 to 1e4
      std::vector<double> x(static_cast<std::size_t>(nx * W2)), z(static_cast<std::size_t>(2 * nl * W2)),
          F(static_cast<std::size_t>(nl * W2)), d(static_cast<std::size_t>(W2));
      for (double& v : x) v = scale * u(g);
      for (double& v : z) v = (trial % 3 == 0 ? 1e-6 : scale) * u(g);  // σ near 0: the zero branch
      for (double& v : F) v = 3.0 * u(g);
      for (double& v : d) v = u(g);
      const int odd = static_cast<int>(g() % static_cast<std::uint64_t>(W2));
      switch (trial % 5) {
        case 1: x[static_cast<std::size_t>(odd)] = kNaN; break;
        case 2: x[static_cast<std::size_t>(odd)] = 1e200; break;
        case 3: for (int i = 0; i < nx; ++i) x[static_cast<std::size_t>(i * W2 + odd)] = 0.0; break;
        default: break;
      }
      std::vector<double> a(static_cast<std::size_t>(24 * W2)), b(a.size());
      const int rows = P::pair_point(plant, true, law, 1e-4, x.data(), z.data(), F.data(), d.data(), a.data());
      ASSERT_EQ(P::pair_point(plant, false, law, 1e-4, x.data(), z.data(), F.data(), d.data(), b.data()), rows);
      for (int k = 0; k < rows * W2; ++k) {
        ++compared;
        finite += std::isfinite(b[static_cast<std::size_t>(k)]);
        if (!same_bits(a[static_cast<std::size_t>(k)], b[static_cast<std::size_t>(k)]) &&
            !(std::isnan(a[static_cast<std::size_t>(k)]) && std::isnan(b[static_cast<std::size_t>(k)])))
          ++mismatches;
      }
    }
  }
  EXPECT_EQ(mismatches, 0u) << "of " << compared;
  EXPECT_GT(finite, compared * 3 / 4);  // the comparison is of numbers, not of NaNs
}

}  // namespace
}  // namespace uchosma
