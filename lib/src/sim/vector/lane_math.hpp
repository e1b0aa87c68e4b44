#pragma once
// Lane-wise math on xsimd batches for the vector Euler kernels (lane_kernels.hpp). Included only
// by lane_kernels.cpp (compiled with the SIMD ISA flags).
//
// Every function is lane-wise: a lane's result depends on that lane's argument only. That is why
// sin/cos are written here rather than taken from xsimd: xsimd's trigo_reducer picks its range
// reduction by `all(x <= bound)` over the whole batch, so the same x can come out one ulp
// apart depending on its neighbours (and then a batch's result would depend on how the jobs
// were blocked, i.e. on the thread count). xsimd's sqrt (IEEE, exact), cbrt, log, exp and pow
// are lane-wise (their any() tests only skip work; the result is a per-lane select).
//
// sin_cos: Cody–Waite reduction r = x − n π/2 in three parts with tails (fdlibm's
// __ieee754_rem_pio2 medium case, exact to ~2^-85 relative for |x| ≤ 2^19 π/2), then the Cephes
// polynomials on |r| ≤ π/4 (both within ~1 ulp); lanes with |x| > 2^19 π/2, inf or NaN take
// std::sin/std::cos one by one.
#include <cmath>
#include <xsimd/xsimd.hpp>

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

inline SinCos sin_cos(const Vec& x) {
  // π/2 in three 33-bit parts and their tails (fdlibm e_rem_pio2.c).
  const Vec pio2_1(1.57079632673412561417e+00), pio2_1t(6.07710050650619224932e-11);
  const Vec pio2_2(6.07710050630396597660e-11), pio2_2t(2.02226624879595063154e-21);
  const Vec pio2_3(2.02226624871116645580e-21), pio2_3t(8.47842766036889956997e-32);
  const Vec invpio2(6.36619772367581382433e-01);
  constexpr double kMedium = 823549.6653758251;  // 2^19 π/2
  const Vec fn = xsimd::nearbyint(x * invpio2);
  Vec r = x - fn * pio2_1;  // exact: fn·pio2_1 has ≤ 53 bits for |fn| < 2^20
  Vec w = fn * pio2_1t;
  Vec t = r;
  w = fn * pio2_2;
  r = t - w;
  w = fn * pio2_2t - ((t - r) - w);
  t = r;
  w = fn * pio2_3;
  r = t - w;
  w = fn * pio2_3t - ((t - r) - w);
  const Vec y = r - w;

  // Cephes sin.c / cos.c coefficients on [−π/4, π/4].
  const Vec z = y * y;
  Vec ps(1.58962301576546568060e-10);
  ps = ps * z + Vec(-2.50507477628578072866e-8);
  ps = ps * z + Vec(2.75573136213857245213e-6);
  ps = ps * z + Vec(-1.98412698295895385996e-4);
  ps = ps * z + Vec(8.33333333332211858878e-3);
  ps = ps * z + Vec(-1.66666666666666307295e-1);
  const Vec sin_r = y + y * z * ps;
  Vec pc(-1.13585365213876817300e-11);
  pc = pc * z + Vec(2.08757008419747316778e-9);
  pc = pc * z + Vec(-2.75573141792967388112e-7);
  pc = pc * z + Vec(2.48015872888517045348e-5);
  pc = pc * z + Vec(-1.38888888888730564116e-3);
  pc = pc * z + Vec(4.16666666666665929218e-2);
  const Vec cos_r = Vec(1.0) - Vec(0.5) * z + z * z * pc;

  // Quadrant n mod 4 (fn is an exact integer): sin x = (sin r, cos r, −sin r, −cos r),
  // cos x = (cos r, −sin r, −cos r, sin r).
  const Vec q = fn - Vec(4.0) * xsimd::floor(fn * Vec(0.25));
  const Mask odd = (q == Vec(1.0)) || (q == Vec(3.0));
  const Mask sin_neg = q >= Vec(2.0);
  const Mask cos_neg = (q == Vec(1.0)) || (q == Vec(2.0));
  Vec s = xsimd::select(odd, cos_r, sin_r);
  Vec c = xsimd::select(odd, sin_r, cos_r);
  s = xsimd::select(sin_neg, -s, s);
  c = xsimd::select(cos_neg, -c, c);

  const Mask large = !(xsimd::abs(x) <= Vec(kMedium));  // also inf and NaN
  if (xsimd::any(large)) {
    alignas(64) double xs[W], ss[W], cs[W];
    x.store_unaligned(xs);
    s.store_unaligned(ss);
    c.store_unaligned(cs);
    for (int i = 0; i < W; ++i)
      if (!(std::abs(xs[i]) <= kMedium)) {
        ss[i] = std::sin(xs[i]);
        cs[i] = std::cos(xs[i]);
      }
    s = Vec::load_unaligned(ss);
    c = Vec::load_unaligned(cs);
  }
  return {s, c};
}

/// |x|^p for x > 0 with the exponent kind resolved (SignedPowerForm::positive, lane by lane).
/// Kinds (SignedPowerForm::Kind order): one, half, third, quarter, three_quarters, two_thirds,
/// four_thirds, five_thirds, three_halves, integer, general.
inline Vec positive_power(int kind, int n, double p, const Vec& x) {
  switch (kind) {
    case 0: return x;
    case 1: return xsimd::sqrt(x);
    case 2: return xsimd::cbrt(x);
    case 3: return xsimd::sqrt(xsimd::sqrt(x));
    case 4: {
      const Vec r = xsimd::sqrt(x);
      return r * xsimd::sqrt(r);
    }
    case 5: return xsimd::select(x < Vec(1e150), xsimd::cbrt(x * x), xsimd::pow(x, Vec(p)));
    case 6: return x * xsimd::cbrt(x);
    case 7: return xsimd::select(x < Vec(1e150), x * xsimd::cbrt(x * x), xsimd::pow(x, Vec(p)));
    case 8: return x * xsimd::sqrt(x);
    case 9: {
      Vec r = x;
      for (int i = 1; i < n; ++i) r *= x;
      return r;
    }
    default: break;
  }
  return xsimd::pow(x, Vec(p));
}

/// ⌈x⌋^p = |x|^p sign(x); 0 at 0 and for NaN (as SignedPowerForm::operator()).
inline Vec signed_power(int kind, int n, double p, const Vec& x) {
  const Vec r = positive_power(kind, n, p, xsimd::abs(x));
  return xsimd::select(x > Vec(0.0), r, xsimd::select(x < Vec(0.0), -r, Vec(0.0)));
}

}  // namespace uchosma::sim_detail::lanes
