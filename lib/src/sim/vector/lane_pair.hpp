#pragma once
// Two lane vectors as one scalar type, Vec2 (2W lanes), for the vector engine's kernels: the
// models' templates instantiated on it run two chunks in one pass with their instructions
// interleaved, so that the long chains of dependent operations of one chunk (the law's powers
// ⌈x⌋^q → ⌈s⌋^p, the implicit super-twisting solve) overlap with the other's instead of waiting
// on their latency (bench/README.md "Two chunks per pass"). Lane i of a pair is lane i of `a`
// (i < W) or lane i − W of `b`, and every operation is the lane type's on each half: all of
// lane_math.hpp is lane-wise, so a lane's value is the one it gets in a single vector, to the bit.
// A loop that runs while any lane needs it (the implicit solve's Newton iterations) runs while
// any of the 2W lanes does; its updates are masked per lane, so the extra rounds change nothing.
// Included only by files compiled with the SIMD ISA flags.
#include "sim/vector/lane_math.hpp"

namespace uchosma::sim_detail::lanes {

struct Mask2 {
  Mask a, b;
};
inline Mask2 operator&&(const Mask2& x, const Mask2& y) { return {x.a && y.a, x.b && y.b}; }
inline Mask2 operator||(const Mask2& x, const Mask2& y) { return {x.a || y.a, x.b || y.b}; }
inline Mask2 operator!(const Mask2& x) { return {!x.a, !x.b}; }

struct Vec2 {
  Vec a, b;
  Vec2() = default;
  Vec2(double v) : a(v), b(v) {}  // NOLINT(google-explicit-constructor): as Vec's
  Vec2(const Vec& x, const Vec& y) : a(x), b(y) {}
};

#define UCHOSMA_PAIR_BINARY(op)                                                                 \
  inline Vec2 operator op(const Vec2& x, const Vec2& y) { return {x.a op y.a, x.b op y.b}; }  \
  inline Vec2& operator op##=(Vec2& x, const Vec2& y) { return x = x op y; }
UCHOSMA_PAIR_BINARY(+)
UCHOSMA_PAIR_BINARY(-)
UCHOSMA_PAIR_BINARY(*)
UCHOSMA_PAIR_BINARY(/)
#undef UCHOSMA_PAIR_BINARY
inline Vec2 operator-(const Vec2& x) { return {-x.a, -x.b}; }

#define UCHOSMA_PAIR_COMPARE(op) \
  inline Mask2 operator op(const Vec2& x, const Vec2& y) { return {x.a op y.a, x.b op y.b}; }
UCHOSMA_PAIR_COMPARE(<)
UCHOSMA_PAIR_COMPARE(<=)
UCHOSMA_PAIR_COMPARE(>)
UCHOSMA_PAIR_COMPARE(>=)
UCHOSMA_PAIR_COMPARE(==)
UCHOSMA_PAIR_COMPARE(!=)
#undef UCHOSMA_PAIR_COMPARE

/// The lane type of W (Vec) or 2W (Vec2) doubles from a row, and back.
template <class V>
V load_lanes(const double* p);
template <>
inline Vec load_lanes<Vec>(const double* p) {
  return load(p);
}
template <>
inline Vec2 load_lanes<Vec2>(const double* p) {
  return {load(p), load(p + W)};
}
inline void store_lanes(double* p, const Vec& v) { store(p, v); }
inline void store_lanes(double* p, const Vec2& v) {
  store(p, v.a);
  store(p + W, v.b);
}

}  // namespace uchosma::sim_detail::lanes

namespace uchosma {

/// The models' operations on a pair: ScalarOps<Vec> on each half.
template <>
struct ScalarOps<sim_detail::lanes::Vec2> {
  using V = sim_detail::lanes::Vec2;
  using Mask = sim_detail::lanes::Mask2;
  using L = ScalarOps<sim_detail::lanes::Vec>;
  static V select(const Mask& m, const V& x, const V& y) { return {L::select(m.a, x.a, y.a), L::select(m.b, x.b, y.b)}; }
  static bool any(const Mask& m) { return L::any(m.a) || L::any(m.b); }
  static bool all(const Mask& m) { return L::all(m.a) && L::all(m.b); }
  static Mask isfinite(const V& x) { return {L::isfinite(x.a), L::isfinite(x.b)}; }
  static Mask isnan(const V& x) { return {L::isnan(x.a), L::isnan(x.b)}; }
  static V abs(const V& x) { return {L::abs(x.a), L::abs(x.b)}; }
  static V sqrt(const V& x) { return {L::sqrt(x.a), L::sqrt(x.b)}; }
  static V sin(const V& x) { return {L::sin(x.a), L::sin(x.b)}; }
  static V cos(const V& x) { return {L::cos(x.a), L::cos(x.b)}; }
  static void sin_cos(const V& x, V* s, V* c) {
    L::sin_cos(x.a, &s->a, &c->a);
    L::sin_cos(x.b, &s->b, &c->b);
  }
  static V tan(const V& x) { return {L::tan(x.a), L::tan(x.b)}; }
  static V tan(const V& x, const V& s, const V& c) { return {L::tan(x.a, s.a, c.a), L::tan(x.b, s.b, c.b)}; }
  static V max(const V& x, const V& y) { return {L::max(x.a, y.a), L::max(x.b, y.b)}; }
  static V sign(const V& x) { return {L::sign(x.a), L::sign(x.b)}; }
  static V signed_power(const PowerForm& f, const V& x) { return {L::signed_power(f, x.a), L::signed_power(f, x.b)}; }
  static V pow(const PowerForm& f, const V& x) { return {L::pow(f, x.a), L::pow(f, x.b)}; }
  static V log(const V& x) { return {L::log(x.a), L::log(x.b)}; }
  static V exp(const V& x) { return {L::exp(x.a), L::exp(x.b)}; }
};

}  // namespace uchosma
