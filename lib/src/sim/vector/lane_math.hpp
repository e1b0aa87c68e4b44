#pragma once
// Lane-wise math on xsimd batches for the vector engine's kernels (lane_kernels.hpp), and
// ScalarOps for the lane type (math/scalar_ops.hpp), through which the models' templates run on
// lanes. Included only by files compiled with the SIMD ISA flags.
//
// Every function is lane-wise: a lane's result depends on that lane's argument only. That is why
// sin/cos are not xsimd's: its trigo_reducer picks its range reduction by `all(x <= bound)` over
// the whole batch, so the same x can come out one ulp apart depending on its neighbours (and then
// a batch's result would depend on how the jobs were blocked, i.e. on the thread count). sqrt is IEEE (exact); ∛ is the scalar engine's own
// algorithm on lanes (cbrt_positive); x^p is exp(p log x) with fdlibm's log and exp
// (pow_positive). Lanes outside the ranges these handle take the libm function one by one.
//
// sin_cos: SLEEF's deterministic (lane-wise) sincos, within 1 ulp.
#include <cmath>
#include <cstdint>
#include <limits>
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

/// x^p for x > 0 as exp(p log x) (fdlibm's e_log.c and e_exp.c on lanes: one division each;
/// xsimd's pow costs about twice as much). The error is that of rounding p log x, ~|p ln x|
/// ulps (within a few ulps of std::pow for the law's arguments). Lanes whose x is subnormal,
/// infinite or NaN, or whose |p ln x| ≥ 700 (exp near its range), take std::pow; x = 0 gives an
/// unspecified value (signed_power selects 0 there).
inline Vec pow_positive(const Vec& x, double p) {
  using U = xsimd::batch<std::uint64_t>;
  using I = xsimd::batch<std::int64_t>;
  // log x = k ln 2 + log m, m in [√2/2, √2)
  const U ix = xsimd::bitwise_cast<U>(x);
  U hx = (ix >> 32) + U(0x3ff00000u - 0x3fe6a09eu);
  const I k = xsimd::bitwise_cast<I>(hx >> 20) - I(0x3ff);
  hx = (hx & U(0x000fffffu)) + U(0x3fe6a09eu);
  const Vec m = xsimd::bitwise_cast<Vec>((hx << 32) | (ix & U(0xffffffffu)));
  const Vec f = m - Vec(1.0);
  const Vec hfsq = Vec(0.5) * f * f;
  const Vec s = f / (Vec(2.0) + f);
  const Vec z = s * s, w = z * z;
  const Vec t1 = w * (Vec(3.999999999940941908e-01) +
                      w * (Vec(2.222219843214978396e-01) + w * Vec(1.531383769920937332e-01)));
  const Vec t2 = z * (Vec(6.666666666666735130e-01) +
                      w * (Vec(2.857142874366239149e-01) +
                           w * (Vec(1.818357216161805012e-01) + w * Vec(1.479819860511658591e-01))));
  const Vec R = t2 + t1;
  const Vec dk = xsimd::to_float(k);
  const Vec ln2_hi(6.93147180369123816490e-01), ln2_lo(1.90821492927058770002e-10);
  const Vec logx = s * (hfsq + R) + dk * ln2_lo - hfsq + f + dk * ln2_hi;
  // exp y = 2^n exp r, r = y − n ln 2 in two parts
  const Vec y = Vec(p) * logx;
  const Vec n = xsimd::nearbyint(y * Vec(1.44269504088896338700e+00));
  const Vec hi = y - n * ln2_hi, lo = n * ln2_lo;
  const Vec r = hi - lo;
  const Vec rr = r * r;
  const Vec c = r - rr * (Vec(1.66666666666666019037e-01) +
                          rr * (Vec(-2.77777777770155933842e-03) +
                                rr * (Vec(6.61375632143793436117e-05) +
                                      rr * (Vec(-1.65339022054652515390e-06) +
                                            rr * Vec(4.13813679705723846039e-08)))));
  const Vec er = Vec(1.0) - ((lo - (r * c) / (Vec(2.0) - c)) - hi);
  const U scale = xsimd::bitwise_cast<U>(xsimd::to_int(n) + I(1023)) << 52;
  Vec res = er * xsimd::bitwise_cast<Vec>(scale);
  const Mask special = (!(x >= Vec(0x1p-1022)) && (x != Vec(0.0))) ||
                       !(x <= Vec(std::numeric_limits<double>::max())) ||
                       !(xsimd::abs(y) < Vec(700.0));
  if (xsimd::any(special)) {
    alignas(64) double xs[W], ys[W], rs[W];
    x.store_unaligned(xs);
    y.store_unaligned(ys);
    res.store_unaligned(rs);
    for (int i = 0; i < W; ++i)
      if ((!(xs[i] >= 0x1p-1022) && xs[i] != 0.0) ||
          !(xs[i] <= std::numeric_limits<double>::max()) || !(std::abs(ys[i]) < 700.0))
        rs[i] = std::pow(xs[i], p);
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
