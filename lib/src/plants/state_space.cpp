// `state_space` plant (lib/include/uchosma/plants/state_space.hpp): the normal form by GiNaC,
// and the plant on the derived expressions; the symbolic gradient of a lumped disturbance
// (plants/lumped_rate.hpp), which every plant with F = f + g d uses.
//
// One pipeline: text → syntax tree (expr/syntax_tree.hpp, the whitelist, over the state names)
// → GiNaC expression → Lie derivatives → syntax tree over t, x1..xN → text printed from that
// tree → Expression (muparser, and the same tree for compiled code). GiNaC never parses text.
#include "uchosma/plants/state_space.hpp"
#include "uchosma/plants/lumped_rate.hpp"

#include <ginac/ginac.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>

#include "plants/box_rates.hpp"
#include "uchosma/expr/codegen.hpp"
#include "uchosma/expr/syntax_tree.hpp"
#include "uchosma/plants/chain_model.hpp"
#include "uchosma/plants/state_space_model.hpp"

namespace uchosma {
namespace {

using expr::Fn;
using expr::Node;
using expr::Op;
using expr::Tree;

/// The exact rational value of a finite double (m · 2^e with an integer m of 53 bits), so that
/// GiNaC's zero test of L_g φ_k is exact arithmetic on the numbers of the file.
GiNaC::numeric exact(double v) {
  if (v == 0.0) return 0;
  int e = 0;
  const double m = std::frexp(v, &e);  // v = m 2^e, 0.5 ≤ |m| < 1
  const long long M = static_cast<long long>(std::ldexp(m, 53));
  e -= 53;
  GiNaC::numeric r(static_cast<long>(M));
  const GiNaC::numeric two(2);
  return e >= 0 ? r * two.power(e) : r / two.power(-e);
}

const char* operator_name(Op op) {
  switch (op) {
    case Op::lt: return "<";
    case Op::gt: return ">";
    case Op::le: return "<=";
    case Op::ge: return ">=";
    case Op::eq: return "==";
    case Op::ne: return "!=";
    case Op::land: return "&&";
    case Op::lor: return "||";
    case Op::cond: return "?:";
    default: return "?";
  }
}

/// A syntax tree over (t, states...) as a GiNaC expression. Functions and operators without a
/// symbolic form (min, max, rint; comparisons, &&, ||, ?:) are bad input: the Lie derivatives need smooth expressions (and abs, sign).
class ToGinac {
 public:
  ToGinac(const std::vector<GiNaC::realsymbol>& vars, std::string key, int index)
      : vars_(vars), key_(std::move(key)), index_(index) {}

  GiNaC::ex operator()(const Tree& tree) const {
    std::vector<GiNaC::ex> v(tree.nodes.size());
    for (std::size_t i = 0; i < tree.nodes.size(); ++i) v[i] = node(tree.nodes[i], v);
    return v.back();
  }

 private:
  GiNaC::ex node(const Node& n, const std::vector<GiNaC::ex>& v) const {
    auto arg = [&](std::size_t k) { return v[static_cast<std::size_t>(n.args[k])]; };
    switch (n.op) {
      case Op::number: return exact(n.value);
      case Op::variable: return vars_[static_cast<std::size_t>(n.var)];
      case Op::neg: return -arg(0);
      case Op::add: return arg(0) + arg(1);
      case Op::sub: return arg(0) - arg(1);
      case Op::mul: return arg(0) * arg(1);
      case Op::div: return arg(0) / arg(1);
      case Op::pow: return GiNaC::pow(arg(0), arg(1));
      case Op::lt:
      case Op::gt:
      case Op::le:
      case Op::ge:
      case Op::eq:
      case Op::ne:
      case Op::land:
      case Op::lor:
      case Op::cond:
        // piecewise: no derivative where the branch switches, so no Lie derivatives
        throw StateSpaceError(key_, index_,
                              std::string("the operator '") + operator_name(n.op) +
                                  "' has no symbolic derivative; a state_space plant's Lie derivatives and the "
                                  "lumped disturbance's rate need smooth functions (and abs, sign)");
      case Op::call: break;
    }
    const GiNaC::ex a = arg(0);
    switch (n.fn) {
      case Fn::sin: return GiNaC::sin(a);
      case Fn::cos: return GiNaC::cos(a);
      case Fn::tan: return GiNaC::tan(a);
      case Fn::asin: return GiNaC::asin(a);
      case Fn::acos: return GiNaC::acos(a);
      case Fn::atan: return GiNaC::atan(a);
      case Fn::sinh: return GiNaC::sinh(a);
      case Fn::cosh: return GiNaC::cosh(a);
      case Fn::tanh: return GiNaC::tanh(a);
      case Fn::asinh: return GiNaC::asinh(a);
      case Fn::acosh: return GiNaC::acosh(a);
      case Fn::atanh: return GiNaC::atanh(a);
      case Fn::exp: return GiNaC::exp(a);
      case Fn::log: return GiNaC::log(a);
      case Fn::log2: return GiNaC::log(a) / GiNaC::log(GiNaC::ex(2));
      case Fn::log10: return GiNaC::log(a) / GiNaC::log(GiNaC::ex(10));
      case Fn::sqrt: return GiNaC::sqrt(a);
      case Fn::abs: return GiNaC::abs(a);
      case Fn::sign: return GiNaC::csgn(a);
      case Fn::atan2: return GiNaC::atan2(a, arg(1));
      case Fn::pow: return GiNaC::pow(a, arg(1));
      case Fn::sum:
      case Fn::avg: {
        GiNaC::ex s = 0;
        for (std::size_t k = 0; k < n.args.size(); ++k) s += arg(k);
        return n.fn == Fn::sum ? s : s / static_cast<int>(n.args.size());
      }
      case Fn::rint:
      case Fn::min:
      case Fn::max: break;
    }
    std::string name;
    for (int i = 0; i < expr::kFunctionCount; ++i)
      if (expr::kFunctions[i].fn == n.fn) name = expr::kFunctions[i].name;
    throw StateSpaceError(key_, index_,
                          "function '" + name +
                              "' has no symbolic derivative; a state_space plant's Lie derivatives and the "
                              "lumped disturbance's rate need smooth functions (and abs, sign)");
  }

  const std::vector<GiNaC::realsymbol>& vars_;
  std::string key_;
  int index_;
};

/// Failure to turn a derived expression back into a syntax tree.
struct NotConvertible {
  std::string what;
};

std::string print(const Tree& tree, const std::vector<std::string>& names, int digits);

/// A GiNaC expression over (t, x1..xN) as a syntax tree (variables by index).
///
/// GiNaC orders the operands of a sum or a product by hash values that differ from one process
/// to the next (they mix in type-information addresses), so the operands are put in an order of
/// their own, by the text of their converted trees: the derived functions, their rounding and
/// the cache key of their compiled module (expr/codegen.hpp) are the same in every process.
class FromGinac {
 public:
  explicit FromGinac(const std::vector<GiNaC::realsymbol>& vars) : vars_(vars) {
    for (std::size_t i = 0; i < vars_.size(); ++i) {
      std::string v = "v";  // not "v" + to_string(i): g++ 12 -Wrestrict false positive
      v += std::to_string(i);
      names_.push_back(std::move(v));
    }
  }

  Tree operator()(const GiNaC::ex& e) {
    tree_ = Tree{};
    // Expanded (function arguments too): GiNaC's factored forms, such as c·(A)·(B) against
    // (−c)·(−A)·(B), depend on that order as well; a sum of products does not.
    build(GiNaC::expand(e, GiNaC::expand_options::expand_function_args));
    return std::move(tree_);
  }

 private:
  int add(Node n) {
    tree_.nodes.push_back(std::move(n));
    return static_cast<int>(tree_.nodes.size()) - 1;
  }
  int number(double v) {
    Node n;
    n.op = Op::number;
    n.value = v;
    if (v < 0) {  // a negative literal is the negation of a positive one (the grammar's form)
      n.value = -v;
      Node neg;
      neg.op = Op::neg;
      neg.args = {add(std::move(n))};
      return add(std::move(neg));
    }
    return add(std::move(n));
  }
  int op(Op o, std::vector<int> args) {
    Node n;
    n.op = o;
    n.args = std::move(args);
    return add(std::move(n));
  }
  int call(Fn fn, std::vector<int> args) {
    Node n;
    n.op = Op::call;
    n.fn = fn;
    n.args = std::move(args);
    return add(std::move(n));
  }

  int build(const GiNaC::ex& e) {
    if (GiNaC::is_a<GiNaC::numeric>(e)) {
      const GiNaC::numeric& v = GiNaC::ex_to<GiNaC::numeric>(e);
      if (!v.is_real()) throw NotConvertible{"a complex number"};
      return number(v.to_double());
    }
    if (GiNaC::is_a<GiNaC::symbol>(e)) {
      for (std::size_t i = 0; i < vars_.size(); ++i)
        if (e.is_equal(vars_[i])) {
          Node n;
          n.op = Op::variable;
          n.var = static_cast<int>(i);
          return add(std::move(n));
        }
      throw NotConvertible{"an unknown symbol"};
    }
    if (GiNaC::is_a<GiNaC::add>(e)) {
      std::vector<GiNaC::ex> terms;
      for (std::size_t k = 0; k < e.nops(); ++k) terms.push_back(e.op(k));
      terms = canonical(std::move(terms));
      int a = build(terms[0]);
      for (std::size_t k = 1; k < terms.size(); ++k) a = op(Op::add, {a, build(terms[k])});
      return a;
    }
    if (GiNaC::is_a<GiNaC::mul>(e)) {
      // A negative coefficient becomes a negation (exact): −(0.1·ω) rather than ω·(−0.1).
      const GiNaC::ex& c = e.op(e.nops() - 1);
      if (GiNaC::is_a<GiNaC::numeric>(c) && GiNaC::ex_to<GiNaC::numeric>(c).is_real() &&
          GiNaC::ex_to<GiNaC::numeric>(c).is_negative())
        return op(Op::neg, {build(-e)});
      // The coefficient first; factors with a negative integer exponent go to a denominator:
      // c·a·b / (d·e).
      const bool has_coefficient = GiNaC::is_a<GiNaC::numeric>(c);
      std::vector<GiNaC::ex> factors;
      for (std::size_t k = 0; k + (has_coefficient ? 1 : 0) < e.nops(); ++k) factors.push_back(e.op(k));
      factors = canonical(std::move(factors));
      if (has_coefficient) factors.insert(factors.begin(), c);
      std::vector<GiNaC::ex> num, den;
      for (const GiNaC::ex& f : factors) {
        if (GiNaC::is_a<GiNaC::power>(f) && GiNaC::is_a<GiNaC::numeric>(f.op(1)) &&
            GiNaC::ex_to<GiNaC::numeric>(f.op(1)).is_negative() &&
            GiNaC::ex_to<GiNaC::numeric>(f.op(1)).is_integer())
          den.push_back(GiNaC::pow(f.op(0), -f.op(1)));
        else
          num.push_back(f);
      }
      int a = num.empty() ? number(1.0) : build(num[0]);
      for (std::size_t k = 1; k < num.size(); ++k) a = op(Op::mul, {a, build(num[k])});
      for (const GiNaC::ex& d : den) a = op(Op::div, {a, build(d)});
      return a;
    }
    if (GiNaC::is_a<GiNaC::power>(e)) {
      const GiNaC::ex& b = e.op(0);
      const GiNaC::ex& x = e.op(1);
      if (GiNaC::is_a<GiNaC::numeric>(x)) {
        const GiNaC::numeric& k = GiNaC::ex_to<GiNaC::numeric>(x);
        if (k == GiNaC::numeric(1, 2)) return call(Fn::sqrt, {build(b)});
        if (k == -1) return op(Op::div, {number(1.0), build(b)});
        if (k.is_integer() && k.is_negative())
          return op(Op::div, {number(1.0), op(Op::pow, {build(b), number((-k).to_double())})});
      }
      return op(Op::pow, {build(b), build(x)});
    }
    if (GiNaC::is_a<GiNaC::function>(e)) {
      const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
      static const std::pair<const char*, Fn> kMap[] = {
          {"sin", Fn::sin},     {"cos", Fn::cos},     {"tan", Fn::tan},     {"asin", Fn::asin},
          {"acos", Fn::acos},   {"atan", Fn::atan},   {"sinh", Fn::sinh},   {"cosh", Fn::cosh},
          {"tanh", Fn::tanh},   {"asinh", Fn::asinh}, {"acosh", Fn::acosh}, {"atanh", Fn::atanh},
          {"exp", Fn::exp},     {"log", Fn::log},     {"abs", Fn::abs},     {"csgn", Fn::sign},
          {"atan2", Fn::atan2}};
      for (const auto& [gname, fn] : kMap)
        if (name == gname) {
          std::vector<int> args;
          for (std::size_t k = 0; k < e.nops(); ++k) args.push_back(build(e.op(k)));
          return call(fn, std::move(args));
        }
      throw NotConvertible{"the function '" + name + "'"};
    }
    if (GiNaC::is_a<GiNaC::fderivative>(e)) throw NotConvertible{"the derivative of a function that has none (sign)"};
    throw NotConvertible{"a term GiNaC made that the expression grammar has no form for"};
  }

  /// The operands in the order of their trees' texts (stable for equal texts).
  std::vector<GiNaC::ex> canonical(std::vector<GiNaC::ex> operands) const {
    std::vector<std::pair<std::string, GiNaC::ex>> keyed;
    for (GiNaC::ex& o : operands) {
      FromGinac sub(vars_);
      keyed.emplace_back(print(sub(o), names_, 17), std::move(o));
    }
    std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t k = 0; k < keyed.size(); ++k) operands[k] = std::move(keyed[k].second);
    return operands;
  }

  const std::vector<GiNaC::realsymbol>& vars_;
  std::vector<std::string> names_;
  Tree tree_;
};

/// Precedence of a printed node: 0 comparison, &&, ||, ?: (operands parenthesised), 1 sum,
/// 2 product, 3 negation, 4 power, 5 primary.
int level(const Node& n) {
  switch (n.op) {
    case Op::lt:
    case Op::gt:
    case Op::le:
    case Op::ge:
    case Op::eq:
    case Op::ne:
    case Op::land:
    case Op::lor:
    case Op::cond: return 0;
    case Op::add:
    case Op::sub: return 1;
    case Op::mul:
    case Op::div: return 2;
    case Op::neg: return 3;
    case Op::pow: return 4;
    default: return 5;
  }
}

/// A syntax tree printed in the expression grammar over the variable names `names`, numbers to
/// `digits` significant digits (17: muparser reads back the same doubles; fewer for reading). Every operand whose
/// precedence is not above its operator's is parenthesised, so the text parses back to the same
/// tree.
std::string print(const Tree& tree, const std::vector<std::string>& names, int digits = 17) {
  std::vector<std::string> s(tree.nodes.size());
  auto wrap = [&](int k, int min_level) {
    const std::size_t i = static_cast<std::size_t>(k);
    return level(tree.nodes[i]) >= min_level ? s[i] : "(" + s[i] + ")";
  };
  for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
    const Node& n = tree.nodes[i];
    switch (n.op) {
      case Op::number: {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.*g", digits, n.value);
        s[i] = buf;
        break;
      }
      case Op::variable: s[i] = names[static_cast<std::size_t>(n.var)]; break;
      case Op::neg: s[i] = "-" + wrap(n.args[0], 4); break;
      case Op::add: {
        const Node& b = tree.nodes[static_cast<std::size_t>(n.args[1])];
        // a + (−b) is printed a − b: the same double (negation is exact).
        s[i] = b.op == Op::neg ? wrap(n.args[0], 1) + " - " + wrap(b.args[0], 2)
                               : wrap(n.args[0], 1) + " + " + wrap(n.args[1], 2);
        break;
      }
      case Op::sub: s[i] = wrap(n.args[0], 1) + " - " + wrap(n.args[1], 2); break;
      case Op::mul: s[i] = wrap(n.args[0], 2) + "*" + wrap(n.args[1], 4); break;
      case Op::div: s[i] = wrap(n.args[0], 2) + "/" + wrap(n.args[1], 4); break;
      case Op::pow: s[i] = wrap(n.args[0], 5) + "^" + wrap(n.args[1], 5); break;
      case Op::lt:
      case Op::gt:
      case Op::le:
      case Op::ge:
      case Op::eq:
      case Op::ne:
      case Op::land:
      case Op::lor:  // (a state_space plant's d) every operand but a primary parenthesised
        s[i] = wrap(n.args[0], 5) + " " + operator_name(n.op) + " " + wrap(n.args[1], 5);
        break;
      case Op::cond: s[i] = wrap(n.args[0], 5) + " ? " + wrap(n.args[1], 5) + " : " + wrap(n.args[2], 5); break;
      case Op::call: {
        std::string name;
        for (int f = 0; f < expr::kFunctionCount && name.empty(); ++f)
          if (expr::kFunctions[f].fn == n.fn) name = expr::kFunctions[f].name;
        s[i] = name + "(";
        for (std::size_t k = 0; k < n.args.size(); ++k) s[i] += (k ? ", " : "") + wrap(n.args[k], 1);
        s[i] += ")";
        break;
      }
    }
  }
  return s.back();
}

bool reserved(const std::string& name) {
  if (name == "t" || name == "pi" || name == "_pi" || name == "_e") return true;
  for (int i = 0; i < expr::kFunctionCount; ++i)
    if (name == expr::kFunctions[i].name) return true;
  return false;
}

bool identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

/// L_g φ ≡ 0, decided on the expanded and normalised form (exact rationals; transcendental
/// identities such as sin² + cos² = 1 are not used, so such a zero is not seen).
bool identically_zero(const GiNaC::ex& e) { return GiNaC::normal(GiNaC::expand(e)).is_zero(); }

}  // namespace

StateSpaceNormalForm state_space_normal_form(const StateSpaceInput& in) {
  const int n = static_cast<int>(in.states.size());
  if (n == 0) throw StateSpaceError("states", -1, "must list at least one state");
  if (n > 64) throw StateSpaceError("states", -1, "at most 64 states, got " + std::to_string(n));
  std::set<std::string> seen;
  for (int i = 0; i < n; ++i) {
    const std::string& s = in.states[static_cast<std::size_t>(i)];
    if (!identifier(s))
      throw StateSpaceError("states", i, "'" + s + "' is not a name (letters, digits and _, not starting with a digit)");
    if (reserved(s))
      throw StateSpaceError("states", i, "'" + s + "' is reserved (t, pi, _pi, _e and the function names)");
    if (!seen.insert(s).second) throw StateSpaceError("states", i, "'" + s + "' is listed twice");
  }
  for (const auto* key : {"f", "g"}) {
    const auto& v = std::string(key) == "f" ? in.f : in.g;
    if (static_cast<int>(v.size()) != n)
      throw StateSpaceError(key, -1, "expected " + std::to_string(n) + " expressions (one per state), got " +
                                         std::to_string(v.size()));
  }

  // Variables of the file's expressions (t, then the state names) and of the derived ones.
  std::vector<std::string> user_names{"t"}, x_names{"t"};
  std::vector<GiNaC::realsymbol> vars{GiNaC::realsymbol("t")};
  for (int i = 0; i < n; ++i) {
    user_names.push_back(in.states[static_cast<std::size_t>(i)]);
    std::string x = "x";  // not "x" + to_string(i + 1): g++ 12 -Wrestrict false positive
    x += std::to_string(i + 1);
    x_names.push_back(std::move(x));
    vars.emplace_back(in.states[static_cast<std::size_t>(i)]);
  }
  auto parse = [&](const std::string& text, const std::string& key, int index) -> Tree {
    if (text.find_first_not_of(" \t\r\n") == std::string::npos)
      throw StateSpaceError(key, index, "empty expression");
    expr::ParseOutcome p = expr::parse_syntax_tree(text, user_names);
    if (!p.tree) {
      std::string names;
      for (const auto& s : user_names) names += (names.empty() ? "" : ", ") + s;
      throw StateSpaceError(key, index, "'" + text + "': " + p.why + " (variables: " + names + ")");
    }
    return std::move(*p.tree);
  };
  // The derived functions as Expressions over t, x1..xN, through the syntax tree and its text.
  FromGinac from(vars);
  auto expression = [&](const GiNaC::ex& e, const std::string& what) {
    Tree tree;
    try {
      tree = from(e);
    } catch (const NotConvertible& c) {
      throw StateSpaceError("output", -1, what + " contains " + c.what + ", which has no form in the expression grammar");
    }
    return Expression(print(tree, x_names), n);
  };
  auto user_text = [&](const GiNaC::ex& e) {
    try {
      return print(from(e), user_names, 10);
    } catch (const NotConvertible&) {
      std::ostringstream s;
      s << e;
      return s.str();
    }
  };

  StateSpaceNormalForm out;
  std::vector<GiNaC::ex> f(static_cast<std::size_t>(n)), g(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    f[k] = ToGinac(vars, "f", i)(parse(in.f[k], "f", i));
    g[k] = ToGinac(vars, "g", i)(parse(in.g[k], "g", i));
  }
  const GiNaC::ex h = ToGinac(vars, "output", -1)(parse(in.output, "output", -1));
  const Tree d_tree = parse(in.disturbance, "d", -1);
  out.d = Expression(print(d_tree, x_names), n);

  auto lie = [&](const GiNaC::ex& phi, const std::vector<GiNaC::ex>& v) {
    GiNaC::ex s = 0;
    for (int j = 0; j < n; ++j) s += phi.diff(vars[static_cast<std::size_t>(j + 1)]) * v[static_cast<std::size_t>(j)];
    return s;
  };
  std::vector<GiNaC::ex> phi{h};
  GiNaC::ex b;
  int r = 0;
  for (int k = 1; k <= n && r == 0; ++k) {
    const GiNaC::ex lg = lie(phi.back(), g);
    if (!identically_zero(lg)) {
      r = k;
      b = lg;
    }
    phi.push_back(phi.back().diff(vars[0]) + lie(phi.back(), f));
  }
  if (r == 0)
    throw StateSpaceError("output", -1,
                          "the relative degree is undefined: L_g L_f^k h = 0 for k = 0.." + std::to_string(n - 1) +
                              " (the input never reaches the output within " + std::to_string(n) +
                              " derivatives)");
  out.relative_degree = r;
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    out.f.push_back(expression(f[k], "f[" + std::to_string(i + 1) + "]"));
    out.g.push_back(expression(g[k], "g[" + std::to_string(i + 1) + "]"));
  }
  for (int k = 0; k <= r; ++k) {
    const std::string what = k == 0 ? "the output h" : "L_f^" + std::to_string(k) + " h";
    out.phi.push_back(expression(phi[static_cast<std::size_t>(k)], what));
    out.phi_text.push_back(user_text(phi[static_cast<std::size_t>(k)]));
  }
  out.b = expression(b, "L_g L_f^" + std::to_string(r - 1) + " h");
  out.b_text = user_text(b);
  for (int k = 0; k < r; ++k) {
    const GiNaC::ex& p = phi[static_cast<std::size_t>(k)];
    const std::string what = "the gradient of L_f^" + std::to_string(k) + " h";
    out.dphi_dt.push_back(expression(p.diff(vars[0]), what));
    std::vector<Expression> row;
    for (int j = 0; j < n; ++j) row.push_back(expression(p.diff(vars[static_cast<std::size_t>(j + 1)]), what));
    out.dphi_dx.push_back(std::move(row));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
struct StateSpacePlant::Compiled {
  std::once_flag once;
  expr::ChainOutcome outcome;
};

StateSpacePlant::StateSpacePlant(std::vector<std::string> states, StateSpaceNormalForm form,
                                 std::vector<Expression> reference)
    : states_(std::move(states)), n_(static_cast<int>(states_.size())), r_(form.relative_degree),
      form_(std::move(form)), reference_(std::move(reference)), compiled_(std::make_shared<Compiled>()) {
  if (r_ < 1 || r_ > n_) throw std::invalid_argument("state_space: relative degree out of range");
  rate_ = LumpedRateSlot::of(form_.phi[static_cast<std::size_t>(r_)], form_.b, form_.d, n_);  // F = a + b d
  if (rate_.form) rate_.flow = std::make_shared<const LumpedRateFlow>(LumpedRateFlow{form_.f, form_.g, form_.d});
  if (!reference_.empty()) {
    if (static_cast<int>(reference_.size()) != r_ + 1)
      throw std::invalid_argument("state_space: reference needs " + std::to_string(r_ + 1) +
                                  " expressions [r, r', ..., r^(r)], got " + std::to_string(reference_.size()));
    for (const Expression& e : reference_)
      if (e.depends_on_state())
        throw std::invalid_argument("state_space: reference '" + e.text() + "' must depend on t only");
  }
}

void StateSpacePlant::chain_from_state(double t, const double* x, double* e) const {
  double phi[64], tt[64];
  for (int k = 0; k < r_; ++k) {
    phi[k] = form_.phi[static_cast<std::size_t>(k)](t, x);
    tt[k] = ref(k, t);
  }
  ChainEquations::chain(r_, tt, phi, e);
}

void StateSpacePlant::state_from_chain(double t, const double* e, double* x) const {
  Eigen::VectorXd X = Eigen::VectorXd::Zero(n_), R(r_);
  Eigen::MatrixXd J(r_, n_);
  for (int it = 0; it < 50; ++it) {
    for (int k = 0; k < r_; ++k) R(k) = form_.phi[static_cast<std::size_t>(k)](t, X.data()) - ref(k, t) - e[k];
    if (!R.allFinite()) break;
    if (R.lpNorm<Eigen::Infinity>() <= 1e-12 * (1.0 + Eigen::Map<const Eigen::VectorXd>(e, r_).lpNorm<Eigen::Infinity>())) {
      for (int i = 0; i < n_; ++i) x[i] = X(i);
      return;
    }
    for (int k = 0; k < r_; ++k)
      for (int j = 0; j < n_; ++j) J(k, j) = form_.dphi_dx[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)](t, X.data());
    X -= J.completeOrthogonalDecomposition().solve(R);  // the smallest step
  }
  throw PlantDomainError("state_space: no physical state found for the chain coordinates (Gauss-Newton "
                         "from x = 0 did not converge); give initial conditions as physical states");
}

void StateSpacePlant::actuator_from_chain(double t, const double* x, const double* v, double* u) const {
  u[0] = ChainEquations::actuator(form_.b(t, x), v[0], ref(r_, t));
}

void StateSpacePlant::rhs(double t, const double* x, const double* u, double* dx) const {
  double f[64], g[64];
  for (int i = 0; i < n_; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    f[i] = form_.f[k](t, x);
    g[i] = form_.g[k](t, x);
  }
  StateSpaceEquations::rhs(n_, f, g, form_.d(t, x), u[0], dx);
}

void StateSpacePlant::chain_rate(double t, const double* x, const double* dx, double* de) const {
  double grad[64];
  for (int k = 0; k < r_; ++k) {
    const std::size_t K = static_cast<std::size_t>(k);
    for (int j = 0; j < n_; ++j) grad[j] = form_.dphi_dx[K][static_cast<std::size_t>(j)](t, x);
    de[k] = StateSpaceEquations::chain_rate(n_, form_.dphi_dt[K](t, x), grad, dx, ref(k + 1, t));
  }
}

std::optional<BoxRates> StateSpacePlant::box_rates(int /*loop*/, const std::vector<expr::Interval>& x, double t_hi,
                                                   double u_max, std::string* why) const {
  std::vector<FlowRow> rows;
  for (int j = 0; j < n_; ++j)
    rows.push_back(FlowRow{&form_.f[static_cast<std::size_t>(j)], 0, &form_.g[static_cast<std::size_t>(j)]});
  return affine_box_rates(rows, form_.d, form_.phi[static_cast<std::size_t>(r_)], form_.b,
                          reference_.empty() ? nullptr : &reference_.back(), x, t_hi, u_max, why);
}

std::vector<const Expression*> StateSpacePlant::time_expressions() const {
  std::vector<const Expression*> out{&form_.d};
  for (const Expression& r : reference_) out.push_back(&r);
  return out;
}

LanePlant StateSpacePlant::lane_plant() const {
  LanePlant l;
  if (r_ < kMinLaneChainOrder || r_ > kMaxLaneChainOrder || n_ > kMaxLaneStateSpaceStates) return l;
  Compiled& c = *compiled_;
  std::call_once(c.once, [&] {
    // One function for every value the lane model reads, in StateSpaceLayout's order.
    const StateSpaceLayout L{n_, r_};
    std::vector<expr::NamedExpression> out(static_cast<std::size_t>(L.count()));
    auto put = [&](int at, std::string name, const Expression& e) {
      out[static_cast<std::size_t>(at)] = {std::move(name), &e};
    };
    auto num = [](const char* base, int i) {
      std::string s = base;  // not base + to_string(i): g++ 12 -Wrestrict false positive
      s += std::to_string(i + 1);
      return s;
    };
    for (int i = 0; i < n_; ++i) {
      put(L.f(i), num("f", i), form_.f[static_cast<std::size_t>(i)]);
      put(L.g(i), num("g", i), form_.g[static_cast<std::size_t>(i)]);
    }
    put(L.d(), "d", form_.d);
    put(L.b(), "b", form_.b);
    for (int k = 0; k < r_; ++k) {
      const std::size_t K = static_cast<std::size_t>(k);
      put(L.phi(k), num("phi", k), form_.phi[K]);
      put(L.dphi_dt(k), num("phi", k) + "_dt", form_.dphi_dt[K]);
      for (int j = 0; j < n_; ++j)
        put(L.dphi_dx(k, j), num("phi", k) + num("_dx", j), form_.dphi_dx[K][static_cast<std::size_t>(j)]);
    }
    c.outcome = expr::compile_functions("the normal form of a state_space plant of " + std::to_string(n_) +
                                            " states, relative degree " + std::to_string(r_),
                                        n_, out);
    if (c.outcome.ok || !expr::compilation_enabled()) return;
    static std::mutex m;  // one notice per reason and process
    static std::set<std::string> told;
    std::lock_guard<std::mutex> lock(m);
    if (told.insert(c.outcome.why).second)
      std::cerr << "uchosma: state_space plant expressions run through muparser on the scalar engine ("
                << c.outcome.why << ")\n";
  });
  if (!c.outcome.ok) return l;
  l.kind = LanePlant::Kind::state_space;
  l.state_space.fn = c.outcome.fn;
  l.state_space.n = n_;
  l.chain_order = r_;
  for (const Expression& e : reference_) l.time_terms.push_back(&e);
  return l;
}

void StateSpacePlant::lumped_disturbance(double t, const double* x, const double* /*v*/, double* F) const {
  F[0] = form_.phi[static_cast<std::size_t>(r_)](t, x) + form_.b(t, x) * form_.d(t, x);
}

std::string StateSpacePlant::singular_input_map(double t, const double* x) const {
  return singular_where("L_g L_f^" + std::to_string(r_ - 1) + " h", form_.b(t, x), t, x);
}

std::string StateSpacePlant::describe() const {
  std::ostringstream s;
  s << "state_space plant of " << n_ << " states (";
  for (int i = 0; i < n_; ++i) s << (i ? ", " : "") << states_[static_cast<std::size_t>(i)];
  s << "), relative degree " << r_ << ": e_k = L_f^(k-1) h" << (reference_.empty() ? "" : " - r^(k-1)")
    << ", k = 1.." << r_ << " with";
  for (int k = 0; k < r_; ++k) s << (k ? "," : "") << " L_f^" << k << " h = " << form_.phi_text[static_cast<std::size_t>(k)];
  s << "; chain f = L_f^" << r_ << " h = " << form_.phi_text[static_cast<std::size_t>(r_)] << ", g = L_g L_f^"
    << r_ - 1 << " h = " << form_.b_text << "; actuator u = g^-1 (v" << (reference_.empty() ? "" : " + r^(r)")
    << "); lumped disturbance F = f + g d";
  if (r_ < n_) s << "; internal dynamics of dimension " << n_ - r_ << " are not controlled";
  return s.str();
}


// ---------------------------------------------------------------------------------------------
double LumpedRateForm::operator()(double t, const double* x, const double* dx) const {
  double s = dt_zero ? 0.0 : dt(t, x);
  for (int j : active) s += this->dx[static_cast<std::size_t>(j)](t, x) * dx[j];
  return s;
}

LumpedRateSlot LumpedRateSlot::of(const Expression& f, const Expression& g, const Expression& d, int n) {
  LumpedRateSlot s;
  try {
    s.form = std::make_shared<const LumpedRateForm>(lumped_rate_form(f, g, d, n));
    s.why.clear();
  } catch (const ExpressionError& e) {
    s.why = e.what();
  } catch (const std::exception& e) {  // GiNaC's own (e.g. a constant 1/0): the plant reports it
    s.why = std::string("the lumped disturbance's rate: ") + e.what();
  }
  return s;
}

LumpedRateSlot LumpedRateSlot::none(std::string why) {
  LumpedRateSlot s;
  s.why = std::move(why);
  return s;
}

LumpedRateForm lumped_rate_form(const Expression& f, const Expression& g, const Expression& d, int n) {
  std::vector<std::string> names{"t"};
  std::vector<GiNaC::realsymbol> vars{GiNaC::realsymbol("t")};
  for (int i = 0; i < n; ++i) {
    std::string x = "x";
    x += std::to_string(i + 1);
    names.push_back(x);
    vars.emplace_back(x);
  }
  auto symbolic = [&](const Expression& e, const char* key) -> GiNaC::ex {
    const Tree* tree = e.syntax_tree();
    if (!tree)
      throw ExpressionError("the lumped disturbance's rate: " + std::string(key) + " = '" + e.text() +
                            "' has no syntax tree (" + e.not_compiled_reason() + ")");
    try {
      return ToGinac(vars, key, -1)(*tree);
    } catch (const StateSpaceError& err) {
      throw ExpressionError("the lumped disturbance's rate: " + std::string(key) + " = '" + e.text() + "': " + err.what());
    }
  };
  const GiNaC::ex F = symbolic(f, "f") + symbolic(g, "g") * symbolic(d, "d");
  FromGinac from(vars);
  auto expression = [&](const GiNaC::ex& e) {
    try {
      return Expression(print(from(e), names), n);
    } catch (const NotConvertible& c) {
      throw ExpressionError("the lumped disturbance's rate contains " + c.what +
                            ", which has no form in the expression grammar");
    }
  };
  LumpedRateForm out;
  const GiNaC::ex Ft = F.diff(vars[0]);
  out.dt_zero = identically_zero(Ft);
  out.dt = out.dt_zero ? Expression() : expression(Ft);
  for (int j = 0; j < n; ++j) {
    const GiNaC::ex Fx = F.diff(vars[static_cast<std::size_t>(j + 1)]);
    const bool zero = identically_zero(Fx);
    out.dx.push_back(zero ? Expression() : expression(Fx));
    if (!zero) out.active.push_back(j);
  }
  return out;
}

}  // namespace uchosma
