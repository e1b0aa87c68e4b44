// Interval evaluation of the syntax tree (uchosma/expr/interval.hpp) with Boost.Interval.
#include "uchosma/expr/interval.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "expr/boost_interval.hpp"

namespace uchosma::expr {

namespace {

namespace bi = boost::numeric;
using boost_interval::I;
using boost_interval::widen;

struct NoEnclosure {
  std::string why;
};

[[noreturn]] void fail(const std::string& why) { throw NoEnclosure{why}; }

std::string show(const I& x) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.6g, %.6g]", x.lower(), x.upper());
  return buf;
}

I finite(const I& x, const char* what) {
  if (!std::isfinite(x.lower()) || !std::isfinite(x.upper()) || bi::empty(x))
    fail(std::string(what) + " has no finite enclosure on this box");
  return x;
}

I within(const I& x, double lo, double hi, const char* fn) {
  if (x.lower() < lo || x.upper() > hi)
    fail(std::string(fn) + " of " + show(x) + ": the argument leaves the domain [" + std::to_string(lo) + ", " +
         std::to_string(hi) + "]");
  return x;
}

I positive(const I& x, const char* fn) {
  if (!(x.lower() > 0.0)) fail(std::string(fn) + " of " + show(x) + ": the argument reaches 0 or below");
  return x;
}

// Monotone non-decreasing functions of one argument (sign, rint: piecewise constant).
template <class F>
I monotone(const I& x, F f) {
  return I(f(x.lower()), f(x.upper()));
}

I power(const I& x, const I& y, const Node* exponent_node) {
  // An integer constant exponent: Boost's exact power (x^2 of [-1, 2] is [0, 4], not [-2, 4]).
  if (exponent_node && exponent_node->op == Op::number) {
    const double e = exponent_node->value;
    if (e == std::rint(e) && std::abs(e) <= 1024) {
      const int n = static_cast<int>(e);
      if (n < 0 && bi::zero_in(x)) fail("x^" + std::to_string(n) + " of " + show(x) + ": the base reaches 0");
      return finite(bi::pow(x, n), "a power");
    }
    if (x.lower() >= 0.0 && e > 0.0) {  // x^e increasing on x ≥ 0
      const double lo = std::pow(x.lower(), e), hi = std::pow(x.upper(), e);
      return widen(I(lo, hi));
    }
  }
  // General case exp(y log x), x > 0.
  positive(x, "a power with a non-integer exponent (base)");
  return finite(widen(bi::exp(widen(bi::log(x)) * y)), "a power");
}

I call(Fn fn, const std::vector<I>& a, const Node& n, const Tree& tree) {
  switch (fn) {
    case Fn::sin: return widen(bi::sin(a[0]));
    case Fn::cos: return widen(bi::cos(a[0]));
    case Fn::tan: return finite(widen(bi::tan(a[0])), "tan (a pole inside the box)");
    case Fn::asin: return widen(bi::asin(within(a[0], -1.0, 1.0, "asin")));
    case Fn::acos: return widen(bi::acos(within(a[0], -1.0, 1.0, "acos")));
    case Fn::atan: return widen(bi::atan(a[0]));
    case Fn::sinh: return finite(widen(bi::sinh(a[0])), "sinh");
    case Fn::cosh: return finite(widen(bi::cosh(a[0])), "cosh");
    case Fn::tanh: return widen(bi::tanh(a[0]));
    case Fn::asinh: return widen(bi::asinh(a[0]));
    case Fn::acosh:
      return widen(bi::acosh(within(a[0], 1.0, std::numeric_limits<double>::infinity(), "acosh")));
    case Fn::atanh: {
      if (!(a[0].lower() > -1.0 && a[0].upper() < 1.0)) fail("atanh of " + show(a[0]) + ": reaches ±1");
      return widen(bi::atanh(a[0]));
    }
    case Fn::exp: return finite(widen(bi::exp(a[0])), "exp");
    case Fn::log: return widen(bi::log(positive(a[0], "log")));
    case Fn::log2: return widen(bi::log(positive(a[0], "log2")) / I(std::numbers::ln2));
    case Fn::log10: return widen(bi::log(positive(a[0], "log10")) / I(std::numbers::ln10));
    case Fn::sqrt:
      if (a[0].lower() < 0.0) fail("sqrt of " + show(a[0]) + ": the argument reaches below 0");
      return bi::sqrt(a[0]);
    case Fn::abs: return bi::abs(a[0]);
    case Fn::sign: return monotone(a[0], [](double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); });
    case Fn::rint: return monotone(a[0], [](double v) { return std::floor(v + 0.5); });
    case Fn::atan2: return I(-std::numbers::pi, std::numbers::pi);  // its whole range: an enclosure
    case Fn::pow: return power(a[0], a[1], &tree.nodes[static_cast<std::size_t>(n.args[1])]);
    case Fn::min: {
      I r = a[0];
      for (std::size_t i = 1; i < a.size(); ++i) r = bi::min(r, a[i]);
      return r;
    }
    case Fn::max: {
      I r = a[0];
      for (std::size_t i = 1; i < a.size(); ++i) r = bi::max(r, a[i]);
      return r;
    }
    case Fn::sum:
    case Fn::avg: {
      I r = a[0];
      for (std::size_t i = 1; i < a.size(); ++i) r += a[i];
      return fn == Fn::avg ? r / I(static_cast<double>(a.size())) : r;
    }
  }
  fail("a function without an interval form");
}

}  // namespace

std::optional<Interval> evaluate_interval(const Tree& tree, const std::vector<Interval>& vars, std::string* why) {
  try {
    std::vector<I> v;
    v.reserve(tree.nodes.size());
    std::vector<I> args;
    for (const Node& n : tree.nodes) {
      auto arg = [&](int i) -> const I& { return v[static_cast<std::size_t>(n.args[static_cast<std::size_t>(i)])]; };
      switch (n.op) {
        case Op::number: v.emplace_back(n.value, n.value); break;
        case Op::variable: {
          if (n.var < 0 || n.var >= static_cast<int>(vars.size())) fail("a variable outside the box");
          const Interval& b = vars[static_cast<std::size_t>(n.var)];
          if (!(b.lo <= b.hi)) fail("a variable's interval is empty or NaN");
          v.emplace_back(b.lo, b.hi);
          break;
        }
        case Op::neg: v.push_back(-arg(0)); break;
        case Op::add: v.push_back(arg(0) + arg(1)); break;
        case Op::sub: v.push_back(arg(0) - arg(1)); break;
        case Op::mul: v.push_back(arg(0) * arg(1)); break;
        case Op::div:
          if (bi::zero_in(arg(1))) fail("a division by " + show(arg(1)) + ", which contains 0");
          v.push_back(arg(0) / arg(1));
          break;
        case Op::pow: v.push_back(power(arg(0), arg(1), &tree.nodes[static_cast<std::size_t>(n.args[1])])); break;
        case Op::call: {
          args.clear();
          for (int i = 0; i < static_cast<int>(n.args.size()); ++i) args.push_back(arg(i));
          v.push_back(call(n.fn, args, n, tree));
          break;
        }
        default: fail("an operation without an interval form");
      }
      finite(v.back(), "a subexpression");
    }
    if (v.empty()) fail("an empty expression");
    return Interval{v.back().lower(), v.back().upper()};
  } catch (const NoEnclosure& e) {
    if (why) *why = e.why;
    return std::nullopt;
  }
}

}  // namespace uchosma::expr
