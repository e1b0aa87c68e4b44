// Minimum-time lower bounds for chains of integrators (minimum_time.hpp, docs/theory.md §12).
#include "uchosma/theory/minimum_time.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace uchosma {
namespace {

void check(double A, const char* who) {
  if (!(A > 0.0) || !std::isfinite(A))
    throw std::invalid_argument(std::string(who) + ": the rate bound A = " + std::to_string(A) +
                                " must be finite and > 0");
}

// Order 3 (docs/theory.md §12, "Order 3"). With A = 1 (x = e/A) and the control +1, −1, +1 on
// arcs of lengths τ1, τ2, τ3 ≥ 0, write v = x3 + τ1 (the third coordinate after the first arc),
// C = x2 − x3²/2 (constant along a +1 arc) and K = x1 − C x3 − x3³/6. The last two arcs bring
// (x2, x3) to 0 iff τ3 = √(v² + C), τ2 = v + τ3, and then x1 ends at
//   r(v) = K + v³ + 2 C v + (v² + C)^{3/2},
// which increases on the admissible v ≥ v_lo = max(x3, √(−C) if C < 0). So the +1-first control
// exists iff r(v_lo) ≤ 0, its v is the one root of r, and its duration
//   T(v) = (v − x3) + (v + τ3) + τ3
// is nondecreasing in v. The −1-first control is the same for −x. Any bang-bang control with at most
// two switches that reaches the origin is the time-optimal one (§12), so T0 is the T of whichever
// sign has a root. Why this and not a general optimiser (as for orders ≥ 4, below): the
// reduction leaves one monotone equation, and bisection on it with every sign decision made only
// when it holds beyond a rounding allowance gives an interval that contains T0, in a few
// microseconds, which a local optimiser's tolerance cannot promise.
struct Order3 {
  double x1, x2, x3, C, K, v_lo;

  explicit Order3(double y1, double y2, double y3)
      : x1(y1), x2(y2), x3(y3), C(y2 - 0.5 * y3 * y3), K(y1 - C * y3 - y3 * y3 * y3 / 6.0),
        v_lo(C < 0.0 ? std::max(y3, std::sqrt(-C)) : y3) {}

  double r(double v) const {
    const double q = std::max(0.0, v * v + C);
    return K + v * v * v + 2.0 * C * v + q * std::sqrt(q);
  }
  // An allowance well above the rounding error of r(v) (each term is bounded, by Young's
  // inequality, by the sum below; the evaluation errs by a few ulps of it, plus underflow): then
  // r(v) − slack > 0 and r(v) + slack < 0 are true of the exact r.
  double slack(double v) const {
    const double a1 = std::abs(x1), a2 = std::abs(x2), a3 = std::abs(x3), av = std::abs(v), ac = std::abs(C);
    return 1e-12 * (a1 + a2 * std::sqrt(a2) + a3 * a3 * a3 + av * av * av + ac * std::sqrt(ac) + ac * av + std::abs(K)) +
           1e-300;
  }
  bool surely_negative(double v) const { return r(v) + slack(v) < 0.0; }
  bool surely_positive(double v) const { return r(v) - slack(v) > 0.0; }
  // T(v) from below and above: q = v² + C is perturbed by more than its rounding before the square
  // root (whose slope is unbounded at q = 0), the sum by more than its own rounding.
  double duration(double v, int side) const {
    const double q = v * v + C, dq = 1e-14 * (v * v + std::abs(C));
    const double tau3 = std::sqrt(std::max(0.0, q + side * dq));
    const double t = (v - x3) + (v + tau3) + tau3;
    return t + side * 1e-12 * (std::abs(v) + std::abs(x3) + tau3);
  }
};

// Bisection of [lo, hi] with `holds` true at lo and false at hi, to 10⁻¹⁵ of max(|lo|, |hi|, scale):
// the last point found where it holds and the first where it does not.
template <class Pred>
std::pair<double, double> bisect(double lo, double hi, double scale, Pred holds) {
  for (int i = 0; i < 200; ++i) {
    const double mid = lo + 0.5 * (hi - lo);
    if (!(mid > lo && mid < hi) || hi - lo <= 1e-15 * std::max({std::abs(lo), std::abs(hi), scale})) break;
    (holds(mid) ? lo : hi) = mid;
  }
  return {lo, hi};
}

}  // namespace

double min_time_to_origin_order2(double e1, double e2, double A) {
  check(A, "min_time_to_origin_order2");
  if (!std::isfinite(e1) || !std::isfinite(e2))
    throw std::invalid_argument("min_time_to_origin_order2: the state must be finite");
  const double s = e1 + e2 * std::abs(e2) / (2.0 * A);
  if (s > 0.0) return (e2 + 2.0 * std::sqrt(A * e1 + 0.5 * e2 * e2)) / A;
  if (s < 0.0) return (-e2 + 2.0 * std::sqrt(-A * e1 + 0.5 * e2 * e2)) / A;
  return std::abs(e2) / A;
}

TimeInterval min_time_to_origin_order3(double e1, double e2, double e3, double A) {
  check(A, "min_time_to_origin_order3");
  if (!std::isfinite(e1) || !std::isfinite(e2) || !std::isfinite(e3))
    throw std::invalid_argument("min_time_to_origin_order3: the state must be finite");
  constexpr double inf = std::numeric_limits<double>::infinity();
  TimeInterval out{inf, 0.0, false};
  bool some_sign = false;
  for (double sign : {1.0, -1.0}) {
    // What is certified is T0 of x as stored: ±e/A, C and K are rounded (a relative 10⁻¹⁶
    // perturbation of the state, the size of e's own rounding), the rest is covered by slack()
    // and duration().
    const Order3 p(sign * e1 / A, sign * e2 / A, sign * e3 / A);
    if (!std::isfinite(p.K) || !std::isfinite(p.v_lo)) return {0.0, inf, false};
    if (p.surely_positive(p.v_lo)) continue;  // r > 0 on the whole admissible range: no such control
    some_sign = true;
    // A v where r is surely positive (r grows like 2v³), then the two ends of the root's bracket.
    const double base = std::max(p.v_lo, 0.0);
    const double scale = std::max({std::abs(p.v_lo), std::abs(p.x3), std::sqrt(std::abs(p.C)), std::cbrt(std::abs(p.K)),
                                   std::numeric_limits<double>::min()});
    double width = scale;
    double hi = base + width;
    for (int i = 0; i < 2100 && !p.surely_positive(hi); ++i) hi = base + (width *= 2.0);
    if (!std::isfinite(hi) || !p.surely_positive(hi)) return {0.0, inf, false};
    const double lo = p.surely_negative(p.v_lo)
                          ? bisect(p.v_lo, hi, scale, [&](double v) { return p.surely_negative(v); }).first
                          : p.v_lo;
    const double hi_end = bisect(p.v_lo, hi, scale, [&](double v) { return !p.surely_positive(v); }).second;
    out.lower = std::min(out.lower, p.duration(lo, -1));
    out.upper = std::max(out.upper, p.duration(hi_end, +1));
  }
  if (!some_sign || !std::isfinite(out.lower) || !std::isfinite(out.upper)) return {0.0, inf, false};
  out.lower = std::max(0.0, out.lower);
  out.certified = true;
  return out;
}

double min_time_from_box(std::size_t order, double A, double eps) {
  check(A, "min_time_from_box");
  if (!(eps >= 0.0) || !std::isfinite(eps))
    throw std::invalid_argument("min_time_from_box: eps must be finite and >= 0");
  if (order < 1 || order > 3)
    throw std::invalid_argument("min_time_from_box: order " + std::to_string(order) + " (1, 2 or 3 expected)");
  // Tε = max of T0 over the box's vertices (docs/theory.md §12); T0(−y) = T0(y), so the vertices
  // with y_n = +ε suffice. Each T0 from above (order 3: the certified interval's upper end).
  std::vector<double> y(order, eps);
  double t = 0.0;
  for (unsigned mask = 0; mask < (1u << (order - 1)); ++mask) {
    for (std::size_t i = 0; i + 1 < order; ++i) y[i] = (mask >> i) & 1u ? -eps : eps;
    double ti = eps / A;  // order 1
    if (order == 2) ti = min_time_to_origin_order2(y[0], y[1], A);
    if (order == 3) {
      const TimeInterval t3 = min_time_to_origin_order3(y[0], y[1], y[2], A);
      if (!t3.certified) return std::numeric_limits<double>::infinity();
      ti = t3.upper;
    }
    t = std::max(t, ti);
  }
  return t;
}

const char* describe(MinimumTimeMethod method) {
  switch (method) {
    case MinimumTimeMethod::closed_form: return "closed form";
    case MinimumTimeMethod::switching_times: return "order-3 switching times";
    case MinimumTimeMethod::sub_chain: return "order-3 bound of the last three coordinates";
    case MinimumTimeMethod::fallback_order2: return "order-2 bound of the last two coordinates (order 3 not certified)";
    case MinimumTimeMethod::support_function: return "support-function bound of the whole chain";
  }
  return "?";
}

MinimumTimeBound min_time_to_box(const std::vector<double>& e, double A, double eps) {
  check(A, "min_time_to_box");
  if (!(eps >= 0.0) || !std::isfinite(eps)) throw std::invalid_argument("min_time_to_box: eps must be finite and >= 0");
  if (e.empty()) throw std::invalid_argument("min_time_to_box: the state is empty (order >= 1 expected)");
  for (double x : e)
    if (!std::isfinite(x)) throw std::invalid_argument("min_time_to_box: the state must be finite");
  const std::size_t n = e.size();
  // A chain of order n holds its last m coordinates as a chain of order m with the same A, and in
  // the ε-box so are they: each such sub-chain's bound is a bound (docs/theory.md §12). Take the
  // largest over m = 1, 2, 3 (near the box a lower order can give more: its Tε is smaller).
  MinimumTimeBound out;
  out.time = std::max(0.0, std::abs(e[n - 1]) / A - min_time_from_box(1, A, eps));  // order 1: T0 = |e1|/A
  if (n >= 2)
    out.time = std::max(out.time, min_time_to_origin_order2(e[n - 2], e[n - 1], A) - min_time_from_box(2, A, eps));
  if (n >= 3) {
    const TimeInterval t0 = min_time_to_origin_order3(e[n - 3], e[n - 2], e[n - 1], A);
    const double t_eps = min_time_from_box(3, A, eps);
    if (t0.certified && std::isfinite(t_eps)) {
      out.time = std::max(out.time, t0.lower - t_eps);
      out.method = n == 3 ? MinimumTimeMethod::switching_times : MinimumTimeMethod::sub_chain;
    } else {
      out.method = MinimumTimeMethod::fallback_order2;
    }
  }
  return out;
}

namespace {

// The support-function bound (minimum_time.hpp, docs/theory.md §12, "Any order"). Why NLopt: the
// costate is found by a local optimiser over the n − 1 roots of its polynomial; any costate it
// returns certifies its t, so its tolerance costs tightness only, never validity.
struct SupportBound {
  const std::vector<double>& x;
  double A, eps;
  int n;

  static constexpr int kMaxOrder = 16;

  // q_λ(τ) = Σ_k c_k τ^k with c_k = λ_{n−1−k} (−1)^k / k! (0-based λ).
  void coefficients(const double* lam, double* c) const {  // c: kMaxOrder entries
    double f = 1.0;
    for (int k = 0; k < n; ++k) {
      if (k > 1) f *= k;
      c[k] = lam[n - 1 - k] * (k % 2 ? -1.0 : 1.0) / f;
    }
  }

  // ∫_a^b |q| from above, for scale = Σ |c_k| t^{k+1} (which bounds ∫₀ᵗ |q|): on a piece where q
  // keeps its sign (its Taylor expansion at the midpoint m says so beyond the rounding of that
  // expansion) the integral of q itself; a piece whose crude bound 2w·max|q| is below 10⁻¹³ of the
  // scale, or once `budget` pieces are spent, that bound; else its two halves. Only the pieces
  // next to q's ≤ n − 1 roots are split, so a few hundred pieces do.
  double abs_integral(const double* c, double a, double b, double scale, int* budget) const {
    const double m = 0.5 * (a + b), w = 0.5 * (b - a);
    double d[kMaxOrder] = {};
    for (int k = 0; k < n; ++k) d[k] = c[k];
    for (int j = 0; j + 1 < n; ++j)  // Taylor shift: d_k = q^(k)(m)/k!
      for (int k = n - 2; k >= j; --k) d[k] += m * d[k + 1];
    double R = 0.0, wk = 1.0, S = 0.0, mk = 1.0;
    for (int k = 0; k < n; ++k) {
      S += std::abs(c[k]) * mk;  // bounds the terms of the shift (its rounding is ≤ n² ulps of S)
      mk *= std::abs(m);
      if (k > 0) {
        wk *= w;
        R += std::abs(d[k]) * wk;
      }
    }
    const double err = 1e-14 * S;
    const double crude = 2.0 * w * (std::abs(d[0]) + R + err) * (1.0 + 1e-12);
    if (std::abs(d[0]) > R * (1.0 + 1e-12) + err + 1e-300) {
      double sum = 0.0, mag = 0.0, wp = w;
      for (int k = 0; k < n; ++k, wp *= w) {
        const double term = 2.0 * d[k] * wp / (k + 1);
        if (k % 2 == 0) sum += term;
        mag += std::abs(term);
      }
      return std::min(crude, std::abs(sum) + 1e-13 * mag + 2.0 * w * err);
    }
    if (crude <= 1e-13 * scale || --*budget <= 0 || !(w > 0.0)) return crude;
    return abs_integral(c, a, m, scale, budget) + abs_integral(c, m, b, scale, budget);
  }

  // H_t(λ) from above.
  double H(const double* lam, double t) const {
    double c[kMaxOrder] = {};
    coefficients(lam, c);
    double mag = 0.0, tk = t;
    for (int k = 0; k < n; ++k, tk *= t) mag += std::abs(c[k]) * tk;
    double box = 0.0;
    for (int j = 0; j < n; ++j) {
      double f = 1.0, tp = 1.0;  // t^{j−i}/(j−i)! for i = j, j−1, …
      for (int i = j; i >= 0; --i) {
        box += std::abs(lam[i]) * tp / f;
        tp *= t;
        f *= (j - i + 1);
      }
    }
    int budget = 4096;
    return A * abs_integral(c, 0.0, t, mag, &budget) + eps * box + 1e-12 * (A * mag + eps * box) + 1e-300;
  }

  // λ·e − H_t(λ), less the dot product's rounding: > 0 proves the box out of reach within t.
  double margin(const double* lam, double t) const {
    double dot = 0.0, mag = 0.0;
    for (int i = 0; i < n; ++i) {
      dot += lam[i] * x[static_cast<std::size_t>(i)];
      mag += std::abs(lam[i] * x[static_cast<std::size_t>(i)]);
    }
    return dot - 1e-14 * n * mag - H(lam, t);
  }

  // λ of the costate polynomial q_λ = σ Π_k (τ − r_k) (c_k = λ_{n−1−k} (−1)^k / k!): at the
  // optimum its roots are the optimal control's switching times counted back from the end, in
  // [0, t] (docs/theory.md §12, "Any order"), so the search runs over them.
  void costate(const double* r, double sigma, double* lam) const {
    double c[kMaxOrder] = {};
    c[0] = sigma;
    for (int k = 0; k + 1 < n; ++k) {  // multiply by (τ − r_k)
      for (int j = k + 1; j > 0; --j) c[j] = c[j - 1] - r[k] * c[j];
      c[0] = -r[k] * c[0];
    }
    double f = 1.0;
    for (int k = 0; k < n; ++k) {
      if (k > 1) f *= k;
      lam[n - 1 - k] = c[k] * f * (k % 2 ? -1.0 : 1.0);
    }
  }
  double scaled_margin(const double* r, double sigma, double t, double* lam) const {
    costate(r, sigma, lam);
    double norm = 0.0;
    for (int i = 0; i < n; ++i) norm += std::abs(lam[i]);
    const double v = margin(lam, t);
    return norm > 0.0 && std::isfinite(v) ? v / norm : -std::numeric_limits<double>::max();
  }

  // Roots r ∈ [0, t]^{n−1} and a sign σ whose costate has margin > 0 at t, searched from `roots`
  // (kept when found), or false.
  bool certify(double t, double sigma, std::vector<double>* roots, int max_evaluations) const {
    double lam[kMaxOrder];
    if (n == 1) return scaled_margin(nullptr, sigma, t, lam) > 0.0;
    for (double& r : *roots) r = std::clamp(r, 0.0, t);
    if (scaled_margin(roots->data(), sigma, t, lam) > 0.0) return true;
    nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(n - 1));
    opt.set_lower_bounds(std::vector<double>(static_cast<std::size_t>(n - 1), 0.0));
    opt.set_upper_bounds(std::vector<double>(static_cast<std::size_t>(n - 1), t));
    struct Data {
      const SupportBound* self;
      double t, sigma;
    } data{this, t, sigma};
    opt.set_max_objective(
        [](unsigned, const double* r, double*, void* p) {
          const auto* d = static_cast<const Data*>(p);
          double l[kMaxOrder];
          return d->self->scaled_margin(r, d->sigma, d->t, l);
        },
        &data);
    opt.set_stopval(std::numeric_limits<double>::min());
    opt.set_maxeval(max_evaluations);
    opt.set_xtol_abs(1e-13 * t);
    opt.set_initial_step(0.1 * t);
    std::vector<double> r = *roots;
    double value = 0.0;
    try {
      opt.optimize(r, value);
    } catch (const std::exception&) {  // a roundoff-limited stop: the point reached still counts
    }
    if (!(scaled_margin(r.data(), sigma, t, lam) > 0.0)) return false;
    *roots = r;
    return true;
  }
};

}  // namespace

MinimumTimeBound min_time_to_box_any_order(const std::vector<double>& e, double A, double eps) {
  MinimumTimeBound out = min_time_to_box(e, A, eps);  // checks the arguments
  const int n = static_cast<int>(e.size());
  if (n > SupportBound::kMaxOrder)
    throw std::invalid_argument("min_time_to_box_any_order: order " + std::to_string(n) + " (at most 16)");
  const SupportBound sb{e, A, eps, n};
  double peak = 0.0;
  for (double v : e) peak = std::max(peak, std::abs(v));
  if (!(peak > eps)) return out;  // in the box
  // Per sign σ of the costate, roots spread over [0, t] to start with, then the last ones found
  // (scaled with t).
  std::vector<double> roots[2];
  double roots_t[2] = {0.0, 0.0};
  auto certified = [&](double t) {
    for (int s = 0; s < 2; ++s) {
      std::vector<double>& r = roots[s];
      if (r.empty()) {
        r.resize(static_cast<std::size_t>(n - 1));
        for (int k = 0; k + 1 < n; ++k) r[static_cast<std::size_t>(k)] = t * (k + 1) / n;
      } else {
        for (double& v : r) v *= t / roots_t[s];
      }
      roots_t[s] = t;
      if (sb.certify(t, s == 0 ? 1.0 : -1.0, &r, 400)) return true;
    }
    return false;
  };
  // lo certified (or 0), hi not; then bisection to 1e-10 relative.
  double lo = 0.0, hi = std::max(out.time, peak / A);
  if (out.time > 0.0 && certified(out.time)) lo = out.time;
  hi = std::max(hi, 2.0 * lo);
  for (int i = 0; i < 200 && certified(hi); ++i) {
    lo = hi;
    hi *= 2.0;
  }
  for (int i = 0; i < 60 && hi - lo > 1e-10 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (certified(mid) ? lo : hi) = mid;
  }
  if (lo > out.time) {
    out.time = lo;
    out.method = MinimumTimeMethod::support_function;
  }
  return out;
}

}  // namespace uchosma

