#pragma once
// Lane-wise math on xsimd batches for the vector engine's kernels (lane_kernels.hpp), and
// ScalarOps for the lane type (math/scalar_ops.hpp), through which the models' templates run on
// lanes. Included only by files compiled with the SIMD ISA flags.
//
// Every function is lane-wise: a lane's result depends on that lane's argument only. That is why
// sin/cos are not xsimd's: its trigo_reducer picks its range reduction by `all(x <= bound)` over
// the whole batch, so the same x can come out one ulp apart depending on its neighbours (and then
// a batch's result would depend on how the jobs were blocked, i.e. on the thread count). sqrt
// is IEEE (exact); ∛ is the scalar engine's own algorithm on lanes (cbrt_positive); x^p is
// exp(p log x) by tables and polynomials, the logarithm carried in two doubles (pow_positive).
// Lanes outside the ranges these handle take the libm function one by one.
//
// sin_cos: SLEEF's deterministic (lane-wise) sincos, within 1 ulp.
#include <cmath>
#include <cstdint>
#include <limits>
#include <immintrin.h>
#include <sleef.h>
#include <xsimd/xsimd.hpp>

#include "uchosma/math/scalar_ops.hpp"

namespace uchosma::sim_detail::lanes {

using Vec = xsimd::batch<double>;
using Mask = Vec::batch_bool_type;
constexpr int W = static_cast<int>(Vec::size);

inline Vec load(const double* p) { return Vec::load_unaligned(p); }
inline void store(double* p, const Vec& v) { v.store_unaligned(p); }

/// std::max(a, b) lane by lane (a unless a < b: NaN in b gives a, as std::max does).
inline Vec std_max(const Vec& a, const Vec& b) { return xsimd::select(a < b, b, a); }

/// sign(x) ∈ {−1, 0, 1}; 0 for NaN (as the scalar comparisons x > 0, x < 0).
inline Vec sign(const Vec& x) {
  return xsimd::select(x > Vec(0.0), Vec(1.0), xsimd::select(x < Vec(0.0), Vec(-1.0), Vec(0.0)));
}

struct SinCos {
  Vec s, c;
};

/// sin x and cos x: SLEEF's deterministic entry point (Sleef_finz_sincos…_u10: ≤ 1 ulp, the range
/// reduction chosen lane by lane — the plain Sleef_sincos… and xsimd choose it per vector; bench/
/// README.md "SLEEF for the lane math" has the measurements).
inline SinCos sin_cos(const Vec& x) {
#if defined(__AVX512F__)  // the ISA xsimd::batch<double> is built for
  const Sleef___m512d_2 r = Sleef_finz_sincosd8_u10avx512f(x);
#else
  const Sleef___m256d_2 r = Sleef_finz_sincosd4_u10avx2(x);
#endif
  return {Vec(r.x), Vec(r.y)};
}

/// ∛x for x > 0: detail::cbrt_positive (uchosma_law.hpp, FreeBSD's s_cbrt.c) lane by lane, the
/// same operations, so the same value to the bit (xsimd's cbrt divides 64-bit integers by 3 one
/// lane at a time). hx/3 for hx < 2^32 is (hx · 0xAAAAAAAB) >> 33 exactly. Subnormal, infinite
/// and NaN lanes take std::cbrt, as in the scalar version.
inline Vec cbrt_positive(const Vec& x) {
  using U = xsimd::batch<std::uint64_t>;
  constexpr std::uint64_t B1 = 715094163u;
  const Vec P0(1.87595182427177009643), P1(-1.88497979543377169875), P2(1.621429720105354466140),
      P3(-0.758397934778766047437), P4(0.145996192886612446982);
  const U hx = (xsimd::bitwise_cast<U>(x) >> 32) & U(0x7fffffffu);
  const U third = (hx * U(0xAAAAAAABull)) >> 33;
  Vec t = xsimd::bitwise_cast<Vec>((third + U(B1)) << 32);
  Vec r = (t * t) * (t / x);
  t = t * ((P0 + r * (P1 + r * P2)) + ((r * r) * r) * (P3 + r * P4));
  t = xsimd::bitwise_cast<Vec>((xsimd::bitwise_cast<U>(t) + U(0x80000000u)) &
                               U(0xffffffffc0000000ull));
  const Vec sq = t * t;
  r = x / sq;
  const Vec w = t + t;
  r = (r - t) / (w + r);
  Vec res = t + t * r;
  // x = 0 is left out (its value is unspecified: signed_power selects 0 there, and the scratch
  // columns of a block are zeros).
  const Mask special =
      (!(x >= Vec(0x1p-1022)) && (x != Vec(0.0))) || !(x <= Vec(std::numeric_limits<double>::max()));
  if (xsimd::any(special)) {
    alignas(64) double xs[W], rs[W];
    x.store_unaligned(xs);
    res.store_unaligned(rs);
    for (int i = 0; i < W; ++i)
      if ((!(xs[i] >= 0x1p-1022) && xs[i] != 0.0) || !(xs[i] <= std::numeric_limits<double>::max()))
        rs[i] = std::cbrt(xs[i]);
    res = Vec::load_unaligned(rs);
  }
  return res;
}

/// a·b + c rounded once (xsimd 8.1's fma is a·b + c rounded twice on AVX-512: it has no
/// AVX-512 kernel for it, and -ffp-contract=off keeps GCC from fusing it).
inline Vec fma(const Vec& a, const Vec& b, const Vec& c) {
#if defined(__AVX512F__)
  return Vec(_mm512_fmadd_pd(a, b, c));
#else
  return Vec(_mm256_fmadd_pd(a, b, c));
#endif
}

using U64 = xsimd::batch<std::uint64_t>;

/// t[i] lane by lane for a table of 16 doubles (64-byte aligned) and i in [0, 16): two registers
/// and one permute on AVX-512 (latency 3, no memory access per lane), a gather on AVX2.
inline Vec lookup16(const double* t, const U64& i) {
#if defined(__AVX512F__)
  return Vec(_mm512_permutex2var_pd(_mm512_load_pd(t), xsimd::bitwise_cast<xsimd::batch<std::int64_t>>(i),
                                    _mm512_load_pd(t + 8)));
#else
  return Vec::gather(t, i);
#endif
}

/// Tables and coefficients of pow_positive, generated by lane_pow_tables.py in this folder (its
/// docstring says what each is).
namespace pow_tables {
// ---- generated by lane_pow_tables.py: do not edit by hand
// |r| <= 0.030303: log1p error <= 1.05e-18; |s| <= ln2/32: exp relative error <= 7.68e-20
alignas(64) inline constexpr double kInvC[16] = {
    0x1.6c16c16c16c17p+0, 0x1.5c9882b931057p+0, 0x1.4e5e0a72f0539p+0, 0x1.4141414141414p+0,
    0x1.3521cfb2b78c1p+0, 0x1.29e4129e4129ep+0, 0x1.1f7047dc11f70p+0, 0x1.15b1e5f75270dp+0,
    0x1.0c9714fbcda3bp+0, 0x1.0410410410410p+0, 0x1.f07c1f07c1f08p-1, 0x1.d41d41d41d41dp-1,
    0x1.bacf914c1bad0p-1, 0x1.a41a41a41a41ap-1, 0x1.8f9c18f9c18fap-1, 0x1.7d05f417d05f4p-1};
alignas(64) inline constexpr double kLogCHi[16] = {
    -0x1.68ac83e9c7000p-2, -0x1.3c25277333000p-2, -0x1.1178e8227e000p-2, -0x1.d1037f2656000p-3,
    -0x1.823c16551a000p-3, -0x1.365fcb015a000p-3, -0x1.da72763844000p-4, -0x1.4d3115d208000p-4,
    -0x1.894aa149f8000p-5, -0x1.0205658930000p-6, 0x1.f829b0e780000p-6, 0x1.6f0d28ae58000p-4,
    0x1.29552f8200000p-3, 0x1.9525a9cf46000p-3, 0x1.fb9186d5e4000p-3, 0x1.2e8e2bae12000p-2};
alignas(64) inline constexpr double kLogCLo[16] = {
    0x1.7acd66c548a30p-44, -0x1.83454b606bd5cp-46, -0x1.1e9b8ce2d07f2p-44, 0x1.8527e75b6f6e4p-47,
    -0x1.e02db9a631e83p-46, 0x1.fd720afb9691bp-44, -0x1.a79401fa71733p-46, 0x1.53e2582f4e1efp-48,
    -0x1.9a55a8be97661p-44, -0x1.60dd27c8e8417p-44, 0x1.97c267c7e09e4p-45, -0x1.4b2241b664613p-44,
    -0x1.5bd67f4471dfcp-44, -0x1.294937d9f158fp-44, -0x1.d6b2aab993c87p-47, -0x1.6791e99b72bd8p-45};
alignas(64) inline constexpr double kExp2[16] = {
    0x1.0000000000000p+0, 0x1.0b5586cf9890fp+0, 0x1.172b83c7d517bp+0, 0x1.2387a6e756238p+0,
    0x1.306fe0a31b715p+0, 0x1.3dea64c123422p+0, 0x1.4bfdad5362a27p+0, 0x1.5ab07dd485429p+0,
    0x1.6a09e667f3bcdp+0, 0x1.7a11473eb0187p+0, 0x1.8ace5422aa0dbp+0, 0x1.9c49182a3f090p+0,
    0x1.ae89f995ad3adp+0, 0x1.c199bdd85529cp+0, 0x1.d5818dcfba487p+0, 0x1.ea4afa2a490dap+0};
alignas(64) inline constexpr double kExp2Rest[16] = {
    0.0, 0x1.79aa65d837b6dp-54, -0x1.01b15eaa59348p-55, 0x1.68efde3a8a894p-54,
    0x1.34d754db0abb6p-55, 0x1.59f48a72a4c6dp-55, 0x1.690cebb7aafb0p-56, 0x1.063e1e21c5409p-54,
    -0x1.3b3efbf5e2228p-54, -0x1.b32dcb94da51dp-56, 0x1.db72fc1f0eab4p-55, 0x1.1affc2b91ce27p-56,
    0x1.c1a7792cb3387p-55, 0x1.36eae30af0cb3p-56, 0x1.4a385a63d07a7p-56, -0x1.ff7128fd391f0p-55};
alignas(64) inline constexpr double kQ[7] = {
    0x1.555555555554cp-2, -0x1.000000002586ep-2, 0x1.9999999a3594bp-3, -0x1.55554b60aff6cp-3,
    0x1.24923c362906dp-3, -0x1.005480fd1fc63p-3, 0x1.c7cc0e5895e97p-4};  // Q(r) = kQ[0] + kQ[1] r + …
alignas(64) inline constexpr double kP[5] = {
    0x1.5555555555556p-3, 0x1.555555551946fp-5, 0x1.11111110e1059p-7, 0x1.6c17bb5ec2209p-10,
    0x1.a01b0c3c83d6ep-13};  // P(s) = kP[0] + kP[1] s + …
inline constexpr double kLn2Hi = 0x1.62e42fefa3800p-1, kLn2Lo = 0x1.ef35793c76730p-45;
inline constexpr double kInvLn2x16 = 0x1.71547652b82fep+4;
inline constexpr double kLn2d16Hi = 0x1.62e42fefa39efp-5, kLn2d16Lo = 0x1.abc9e3b39803fp-60;
// ---- end of generated part
}  // namespace pow_tables

/// x^p for x > 0 as exp(p log x) with the logarithm carried in two doubles, so the error does not
/// grow with |p ln x| (measured ≤ 0.8 ulp of the exact value for |p ln x| < 700, ≤ 0.7 for
/// |p ln x| < 1: bench/README.md "The lane power"). Written for latency, as the law's powers form a chain
/// (⌈s⌋^p of s = x + η ⌈x⌋^q): no division, table lookups by permute, Estrin polynomials.
///   log x = k ln 2 + log c_i + log1p(r),  r = z/c_i − 1 (one fma), |r| ≤ 0.0303, z = x/2^k in
///           [0.6875, 1.375); log1p(r) − r = −r²/2 + r³ Q(r), Q of degree 6 (error ≤ 1.1e-18);
///           k ln 2 + log c_i is exact (both multiples of 2^-42), the rest is summed apart.
///   exp y = 2^(n/16) e^s,  n = round(16 y / ln 2),  |s| ≤ ln 2/32; e^s − 1 of degree 7
///           (relative error ≤ 7.7e-20); s includes the low parts of p log x and of n ln2/16,
///           and the rounding ρ_j of 2^(j/16) (≤ 2^-53) enters as e^s (1 + ρ_j) ≈ 1 + (e^s − 1) + ρ_j.
/// Lanes whose x is subnormal, infinite or NaN, or whose |p ln x| ≥ 700 (exp near its range),
/// take std::pow; x = 0 gives an unspecified value (signed_power selects 0 there).
inline Vec pow_positive(const Vec& x, double p) {
  namespace T = pow_tables;
  // x = 2^k z: k and z from the bits, i = z's subinterval (the top 4 bits after the offset)
  const U64 ix = xsimd::bitwise_cast<U64>(x);
  const U64 tmp = ix - U64(0x3fe6000000000000ull);
  const U64 i = (tmp >> 48) & U64(15);
  const Vec z = xsimd::bitwise_cast<Vec>(ix - (tmp & U64(0xfff0000000000000ull)));
  // k = tmp >> 52 as a signed number, without a 64-bit arithmetic shift (AVX2 has none): the
  // offset 2^63 makes tmp's order unsigned, and k + 2048 < 2^52 is converted exactly by bits.
  const U64 kb = (tmp + U64(0x8000000000000000ull)) >> 52;
  const Vec kd = xsimd::bitwise_cast<Vec>(kb | U64(0x4330000000000000ull)) - Vec(0x1p52 + 2048.0);
  const Vec r = fma(z, lookup16(T::kInvC, i), Vec(-1.0));
  const Vec w = fma(kd, Vec(T::kLn2Hi), lookup16(T::kLogCHi, i));  // exact
  const Vec hi = w + r;
  const Vec lo = ((w - hi) + r) + fma(kd, Vec(T::kLn2Lo), lookup16(T::kLogCLo, i));
  const Vec r2 = r * r, r3 = r2 * r, r4 = r2 * r2;
  const Vec q = fma(r4, fma(r2, Vec(T::kQ[6]), fma(Vec(T::kQ[5]), r, Vec(T::kQ[4]))),
                    fma(r2, fma(Vec(T::kQ[3]), r, Vec(T::kQ[2])), fma(Vec(T::kQ[1]), r, Vec(T::kQ[0]))));
  const Vec tail = fma(r3, q, fma(r2, Vec(-0.5), lo));
  // log x = lhi + llo (2Sum: hi and tail may cancel near x = 1), p log x = y + ylo
  const Vec lhi = hi + tail, bb = lhi - hi;
  const Vec llo = (hi - (lhi - bb)) + (tail - bb);
  const Vec y = Vec(p) * lhi;
  const Vec ylo = fma(Vec(p), lhi, -y) + Vec(p) * llo;
  // n = round(16 y / ln 2) by the shifter 1.5·2^52 (n's bits are kn's low bits)
  const Vec shifter(0x1.8p52);
  const Vec kn = fma(y, Vec(T::kInvLn2x16), shifter);
  const U64 ki = xsimd::bitwise_cast<U64>(kn);
  const Vec n = kn - shifter;
  // s = y + ylo − n ln2/16 (the low parts added to s, not to e^s − 1: ylo reaches |y| 2^-53)
  const Vec s = fma(n, Vec(-T::kLn2d16Hi), y) + fma(n, Vec(-T::kLn2d16Lo), ylo);
  const U64 j = ki & U64(15);
  // 2^(n/16) = 2^(n >> 4) · 2^(j/16): n >> 4 added to the exponent field (two's complement)
  const Vec scale = xsimd::bitwise_cast<Vec>(xsimd::bitwise_cast<U64>(lookup16(T::kExp2, j)) +
                                             ((ki << 48) & U64(0xfff0000000000000ull)));
  const Vec s2 = s * s, s3 = s2 * s, s4 = s2 * s2;
  const Vec P = fma(s4, Vec(T::kP[4]), fma(s2, fma(Vec(T::kP[3]), s, Vec(T::kP[2])), fma(Vec(T::kP[1]), s, Vec(T::kP[0]))));
  const Vec em1 = fma(s3, P, fma(s2, Vec(0.5), s + lookup16(T::kExp2Rest, j)));
  Vec res = fma(scale, em1, scale);
  const Mask special = (!(x >= Vec(0x1p-1022)) && (x != Vec(0.0))) ||
                       !(x <= Vec(std::numeric_limits<double>::max())) ||
                       !(xsimd::abs(y) < Vec(700.0));
  if (xsimd::any(special)) {
    alignas(64) double xs[W], ys[W], rs[W];
    x.store_unaligned(xs);
    y.store_unaligned(ys);
    res.store_unaligned(rs);
    for (int l = 0; l < W; ++l)
      if ((!(xs[l] >= 0x1p-1022) && xs[l] != 0.0) ||
          !(xs[l] <= std::numeric_limits<double>::max()) || !(std::abs(ys[l]) < 700.0))
        rs[l] = std::pow(xs[l], p);
    res = Vec::load_unaligned(rs);
  }
  return res;
}

/// `value` where x < 1e150 (x² does not overflow), else x^p by pow (computed only when a lane
/// needs it).
inline Vec huge_to_pow(const Vec& x, double p, const Vec& value) {
  const Mask huge = !(x < Vec(1e150));
  if (!xsimd::any(huge)) return value;
  return xsimd::select(huge, pow_positive(x, p), value);
}

/// ∛(x²) for x > 0 as the scalar SignedPowerForm computes it: 0 where x² underflows to 0
/// (|x| < 2^-537), which cbrt_positive leaves unspecified (NaN), so that ⌈x⌋^{2/3} and ⌈x⌋^{5/3}
/// of a tiny nonzero x are 0 on both engines.
inline Vec cbrt_of_square(const Vec& x) {
  const Vec xx = x * x;
  return xsimd::select(xx > Vec(0.0), cbrt_positive(xx), Vec(0.0));
}

/// |x|^p for x > 0 with the exponent kind resolved (SignedPowerForm::positive, lane by lane).
/// Kinds (SignedPowerForm::Kind order): one, half, third, quarter, three_quarters, two_thirds,
/// four_thirds, five_thirds, three_halves, integer, general.
inline Vec positive_power(int kind, int n, double p, const Vec& x) {
  switch (kind) {
    case 0: return x;
    case 1: return xsimd::sqrt(x);
    case 2: return cbrt_positive(x);
    case 3: return xsimd::sqrt(xsimd::sqrt(x));
    case 4: {
      const Vec r = xsimd::sqrt(x);
      return r * xsimd::sqrt(r);
    }
    case 5: return huge_to_pow(x, p, cbrt_of_square(x));
    case 6: return x * cbrt_positive(x);
    case 7: return huge_to_pow(x, p, x * cbrt_of_square(x));
    case 8: return x * xsimd::sqrt(x);
    case 9: {
      Vec r = x;
      for (int i = 1; i < n; ++i) r *= x;
      return r;
    }
    default: break;
  }
  return pow_positive(x, p);
}

/// ⌈x⌋^p = |x|^p sign(x); 0 at 0 and for NaN (as SignedPowerForm::operator()).
inline Vec signed_power(int kind, int n, double p, const Vec& x) {
  const Vec r = positive_power(kind, n, p, xsimd::abs(x));
  return xsimd::select(x > Vec(0.0), r, xsimd::select(x < Vec(0.0), -r, Vec(0.0)));
}

/// x^p for x ≥ 0 and p > 0: 0 at 0, NaN for NaN (ScalarOps<double>::pow, lane by lane).
inline Vec power(int kind, int n, double p, const Vec& x) {
  const Vec r = positive_power(kind, n, p, x);
  return xsimd::select(x > Vec(0.0), r, xsimd::select(x == Vec(0.0), Vec(0.0), x));
}

/// f(x) by the libm function on doubles, lane by lane: for the rare paths (the nested law's
/// overflow branch) where a lane must give exactly what the scalar code gives.
template <double (*f)(double)>
inline Vec each_lane(const Vec& x) {
  alignas(64) double xs[W];
  x.store_unaligned(xs);
  for (int i = 0; i < W; ++i) xs[i] = f(xs[i]);
  return Vec::load_unaligned(xs);
}
inline double libm_log(double x) { return std::log(x); }
inline double libm_exp(double x) { return std::exp(x); }

}  // namespace uchosma::sim_detail::lanes

namespace uchosma {

/// The models' operations on SIMD lanes (the lane-wise functions above).
template <>
struct ScalarOps<sim_detail::lanes::Vec> {
  using Vec = sim_detail::lanes::Vec;
  using Mask = sim_detail::lanes::Mask;
  static Vec select(const Mask& m, const Vec& a, const Vec& b) { return xsimd::select(m, a, b); }
  static bool any(const Mask& m) { return xsimd::any(m); }
  static bool all(const Mask& m) { return xsimd::all(m); }
  static Mask isfinite(const Vec& x) { return xsimd::isfinite(x); }
  static Mask isnan(const Vec& x) { return xsimd::isnan(x); }
  static Vec abs(const Vec& x) { return xsimd::abs(x); }
  static Vec sqrt(const Vec& x) { return xsimd::sqrt(x); }
  static Vec sin(const Vec& x) { return sim_detail::lanes::sin_cos(x).s; }
  static Vec cos(const Vec& x) { return sim_detail::lanes::sin_cos(x).c; }
  static void sin_cos(const Vec& x, Vec* s, Vec* c) {
    const sim_detail::lanes::SinCos r = sim_detail::lanes::sin_cos(x);
    *s = r.s;
    *c = r.c;
  }
  static Vec tan(const Vec& x) {
    const sim_detail::lanes::SinCos r = sim_detail::lanes::sin_cos(x);
    return r.s / r.c;
  }
  /// tan x from its sine and cosine already computed (one reduction for the three).
  static Vec tan(const Vec&, const Vec& s, const Vec& c) { return s / c; }
  static Vec max(const Vec& a, const Vec& b) { return sim_detail::lanes::std_max(a, b); }
  static Vec sign(const Vec& x) { return sim_detail::lanes::sign(x); }
  static Vec signed_power(const PowerForm& f, const Vec& x) {
    return sim_detail::lanes::signed_power(f.kind, f.n, f.p, x);
  }
  static Vec pow(const PowerForm& f, const Vec& x) { return sim_detail::lanes::power(f.kind, f.n, f.p, x); }
  static Vec log(const Vec& x) { return sim_detail::lanes::each_lane<sim_detail::lanes::libm_log>(x); }
  static Vec exp(const Vec& x) { return sim_detail::lanes::each_lane<sim_detail::lanes::libm_exp>(x); }
};

}  // namespace uchosma
