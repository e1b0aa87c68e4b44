#pragma once
// The operations generated expression code calls (expr/codegen.hpp), for T = double and, in a
// generated source compiled with UCHOSMA_CODEGEN_LANES, for the vector engine's lane type.
// Not compiled into the library: its text is the end of the prelude every generated source
// starts with (lib/CMakeLists.txt embeds scalar_ops.hpp, lane_math.hpp and this file).
//
// The double versions are muparser's own (muParserTemplateMagic.h: rint(x) = floor(x + 0.5),
// sign with sign(0) = sign(NaN) = 0; min and max as std::min and std::max, folded left to right
// as muparser's variadic Min and Max; sum from 0; avg = sum / n), so where muparser evaluates the
// same operations in the same order the compiled double value is the same to the bit. The lane
// versions are lane-wise (a lane's value depends on its own arguments only): arithmetic, sqrt,
// abs, floor and the selects are IEEE and give the double value exactly; the transcendental
// functions are SLEEF's deterministic Sleef_finz_*_u10 (≤ 1 ulp, range reduction chosen lane by
// lane, as sin_cos in lane_math.hpp).
#include <cmath>

namespace uchosma::expr_ops {

template <class T>
struct Ops;

template <>
struct Ops<double> {
  static double c(double v) { return v; }
  static double sin(double x) { return std::sin(x); }
  static double cos(double x) { return std::cos(x); }
  static double tan(double x) { return std::tan(x); }
  static double asin(double x) { return std::asin(x); }
  static double acos(double x) { return std::acos(x); }
  static double atan(double x) { return std::atan(x); }
  static double sinh(double x) { return std::sinh(x); }
  static double cosh(double x) { return std::cosh(x); }
  static double tanh(double x) { return std::tanh(x); }
  static double asinh(double x) { return std::asinh(x); }
  static double acosh(double x) { return std::acosh(x); }
  static double atanh(double x) { return std::atanh(x); }
  static double exp(double x) { return std::exp(x); }
  static double log(double x) { return std::log(x); }
  static double log2(double x) { return std::log2(x); }
  static double log10(double x) { return std::log10(x); }
  static double sqrt(double x) { return std::sqrt(x); }
  static double abs(double x) { return std::fabs(x); }
  static double sign(double x) { return x < 0 ? -1.0 : (x > 0 ? 1.0 : 0.0); }
  static double rint(double x) { return std::floor(x + 0.5); }
  static double atan2(double y, double x) { return std::atan2(y, x); }
  static double pow(double x, double y) { return std::pow(x, y); }
  static double min(double a, double b) { return b < a ? b : a; }
  static double max(double a, double b) { return a < b ? b : a; }
  // muparser's evaluation (ParserBase::ParseCmdCode): a comparison is the C++ bool as 1 or 0,
  // && and || take a nonzero double (NaN too) as true, and ?: takes the else branch iff c == 0.
  static double lt(double a, double b) { return a < b ? 1.0 : 0.0; }
  static double le(double a, double b) { return a <= b ? 1.0 : 0.0; }
  static double eq(double a, double b) { return a == b ? 1.0 : 0.0; }
  static double ne(double a, double b) { return a != b ? 1.0 : 0.0; }
  static double land(double a, double b) { return a != 0.0 && b != 0.0 ? 1.0 : 0.0; }
  static double lor(double a, double b) { return a != 0.0 || b != 0.0 ? 1.0 : 0.0; }
  static double cond(double c, double a, double b) { return c == 0.0 ? b : a; }
};

}  // namespace uchosma::expr_ops

#ifdef UCHOSMA_CODEGEN_LANES
namespace uchosma::expr_ops {

#if defined(__AVX512F__)
#define UCHOSMA_SLEEF1(name) Vec(Sleef_finz_##name##d8_u10avx512f(x))
#define UCHOSMA_SLEEF2(name) Vec(Sleef_finz_##name##d8_u10avx512f(a, b))
#else
#define UCHOSMA_SLEEF1(name) Vec(Sleef_finz_##name##d4_u10avx2(x))
#define UCHOSMA_SLEEF2(name) Vec(Sleef_finz_##name##d4_u10avx2(a, b))
#endif

template <>
struct Ops<sim_detail::lanes::Vec> {
  using Vec = sim_detail::lanes::Vec;
  static Vec c(double v) { return Vec(v); }
  static Vec sin(const Vec& x) { return sim_detail::lanes::sin_cos(x).s; }
  static Vec cos(const Vec& x) { return sim_detail::lanes::sin_cos(x).c; }
  static Vec tan(const Vec& x) { return UCHOSMA_SLEEF1(tan); }
  static Vec asin(const Vec& x) { return UCHOSMA_SLEEF1(asin); }
  static Vec acos(const Vec& x) { return UCHOSMA_SLEEF1(acos); }
  static Vec atan(const Vec& x) { return UCHOSMA_SLEEF1(atan); }
  static Vec sinh(const Vec& x) { return UCHOSMA_SLEEF1(sinh); }
  static Vec cosh(const Vec& x) { return UCHOSMA_SLEEF1(cosh); }
  static Vec tanh(const Vec& x) { return UCHOSMA_SLEEF1(tanh); }
  static Vec asinh(const Vec& x) { return UCHOSMA_SLEEF1(asinh); }
  static Vec acosh(const Vec& x) { return UCHOSMA_SLEEF1(acosh); }
  static Vec atanh(const Vec& x) { return UCHOSMA_SLEEF1(atanh); }
  static Vec exp(const Vec& x) { return UCHOSMA_SLEEF1(exp); }
  static Vec log(const Vec& x) { return UCHOSMA_SLEEF1(log); }
  static Vec log2(const Vec& x) { return UCHOSMA_SLEEF1(log2); }
  static Vec log10(const Vec& x) { return UCHOSMA_SLEEF1(log10); }
  static Vec sqrt(const Vec& x) { return xsimd::sqrt(x); }
  static Vec abs(const Vec& x) { return xsimd::abs(x); }
  static Vec sign(const Vec& x) {
    return xsimd::select(x < Vec(0.0), Vec(-1.0), xsimd::select(x > Vec(0.0), Vec(1.0), Vec(0.0)));
  }
  static Vec rint(const Vec& x) { return xsimd::floor(x + Vec(0.5)); }
  static Vec atan2(const Vec& a, const Vec& b) { return UCHOSMA_SLEEF2(atan2); }
  static Vec pow(const Vec& a, const Vec& b) { return UCHOSMA_SLEEF2(pow); }
  static Vec min(const Vec& a, const Vec& b) { return xsimd::select(b < a, b, a); }
  static Vec max(const Vec& a, const Vec& b) { return xsimd::select(a < b, b, a); }
  // The double versions lane by lane; the ordered compares (false for NaN) and the negation of
  // == for != and for "nonzero", so that NaN is unequal and true as in C++.
  static Vec lt(const Vec& a, const Vec& b) { return xsimd::select(a < b, Vec(1.0), Vec(0.0)); }
  static Vec le(const Vec& a, const Vec& b) { return xsimd::select(a <= b, Vec(1.0), Vec(0.0)); }
  static Vec eq(const Vec& a, const Vec& b) { return xsimd::select(a == b, Vec(1.0), Vec(0.0)); }
  static Vec ne(const Vec& a, const Vec& b) { return xsimd::select(a == b, Vec(0.0), Vec(1.0)); }
  static Vec land(const Vec& a, const Vec& b) {
    return xsimd::select((a == Vec(0.0)) | (b == Vec(0.0)), Vec(0.0), Vec(1.0));
  }
  static Vec lor(const Vec& a, const Vec& b) {
    return xsimd::select((a == Vec(0.0)) & (b == Vec(0.0)), Vec(0.0), Vec(1.0));
  }
  static Vec cond(const Vec& c, const Vec& a, const Vec& b) { return xsimd::select(c == Vec(0.0), b, a); }
};

#undef UCHOSMA_SLEEF1
#undef UCHOSMA_SLEEF2

}  // namespace uchosma::expr_ops
#endif
