// Recursive-descent parser of the expression grammar (uchosma/expr/syntax_tree.hpp).
#include "uchosma/expr/syntax_tree.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>

namespace uchosma::expr {

const FunctionInfo kFunctions[] = {
    {"sin", Fn::sin, 1},     {"cos", Fn::cos, 1},     {"tan", Fn::tan, 1},
    {"asin", Fn::asin, 1},   {"acos", Fn::acos, 1},   {"atan", Fn::atan, 1},
    {"sinh", Fn::sinh, 1},   {"cosh", Fn::cosh, 1},   {"tanh", Fn::tanh, 1},
    {"asinh", Fn::asinh, 1}, {"acosh", Fn::acosh, 1}, {"atanh", Fn::atanh, 1},
    {"exp", Fn::exp, 1},     {"log", Fn::log, 1},     {"ln", Fn::log, 1},
    {"log2", Fn::log2, 1},   {"log10", Fn::log10, 1}, {"sqrt", Fn::sqrt, 1},
    {"abs", Fn::abs, 1},     {"sign", Fn::sign, 1},   {"rint", Fn::rint, 1},
    {"atan2", Fn::atan2, 2}, {"pow", Fn::pow, 2},     {"min", Fn::min, -1},
    {"max", Fn::max, -1},    {"sum", Fn::sum, -1},    {"avg", Fn::avg, -1},
};
const int kFunctionCount = static_cast<int>(sizeof(kFunctions) / sizeof(kFunctions[0]));

namespace {

struct Unsupported {
  std::string why;
};

bool is_id_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_id(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

class Parser {
 public:
  Parser(const std::string& text, const std::vector<std::string>& names) : s_(text), names_(names) {}

  Tree run() {
    cond(0);
    skip();
    if (at_ < s_.size()) fail("unsupported token", at_);
    return std::move(tree_);
  }

 private:
  [[noreturn]] void fail(const std::string& what, std::size_t pos) {
    std::string tok;
    if (pos < s_.size()) tok = s_.substr(pos, 1);
    throw Unsupported{what + (tok.empty() ? std::string() : " '" + tok + "'") + " at position " +
                      std::to_string(pos)};
  }
  void skip() {
    while (at_ < s_.size() && (s_[at_] == ' ' || s_[at_] == '\t' || s_[at_] == '\r' || s_[at_] == '\n'))
      ++at_;
  }
  bool eat(char c) {
    skip();
    if (at_ < s_.size() && s_[at_] == c) {
      ++at_;
      return true;
    }
    return false;
  }
  bool eat(const char* op) {
    skip();
    const std::size_t k = std::strlen(op);
    if (s_.compare(at_, k, op) == 0) {
      at_ += k;
      return true;
    }
    return false;
  }
  int add(Node n) {
    if (static_cast<int>(tree_.nodes.size()) >= kMaxNodes)
      throw Unsupported{"more than " + std::to_string(kMaxNodes) + " nodes"};
    // A node muparser's bytecode may fold to a constant: no variable, or a variable to a power
    // that may be 0 (muparser turns x^0 into the value 1; x^2 stays a power of x).
    bool folds = n.op == Op::number;
    if (n.op != Op::number && n.op != Op::variable) {
      folds = true;
      for (int a : n.args) folds = folds && constant_[static_cast<std::size_t>(a)];
      if (n.op == Op::pow && tree_.nodes[static_cast<std::size_t>(n.args[0])].op == Op::variable) {
        const Node& e = tree_.nodes[static_cast<std::size_t>(n.args[1])];
        folds = e.op == Op::number ? e.value == 0.0 : constant_[static_cast<std::size_t>(n.args[1])];
      }
    }
    constant_.push_back(folds);
    tree_.nodes.push_back(std::move(n));
    return static_cast<int>(tree_.nodes.size()) - 1;
  }
  int binary(Op op, int a, int b) {
    Node n;
    n.op = op;
    n.args = {a, b};
    return add(std::move(n));
  }
  void enter(int depth) {
    if (depth > kMaxDepth) throw Unsupported{"nesting deeper than " + std::to_string(kMaxDepth)};
  }

  // `depth` counts the nestings that recurse: parentheses, function arguments, exponents, the
  // branches of ?:.
  int cond(int depth) {
    const int c = or_(depth);
    skip();
    const std::size_t q = at_;
    if (!eat('?')) return c;
    enter(depth + 1);
    const int a = cond(depth + 1);
    if (!eat(':')) throw Unsupported{"'?' at position " + std::to_string(q) + " has no matching ':'"};
    const int b = cond(depth + 1);
    Node n;
    n.op = Op::cond;
    n.args = {c, a, b};
    return add(std::move(n));
  }
  int or_(int depth) {
    int a = and_(depth);
    for (;;) {
      skip();
      const std::size_t at = at_;
      if (!eat("||")) return a;
      a = logical(Op::lor, a, and_(depth), "||", at);
    }
  }
  int and_(int depth) {
    int a = compare(depth);
    for (;;) {
      skip();
      const std::size_t at = at_;
      if (!eat("&&")) return a;
      a = logical(Op::land, a, compare(depth), "&&", at);
    }
  }
  int logical(Op op, int a, int b, const char* name, std::size_t at) {
    if (constant_[static_cast<std::size_t>(a)] && constant_[static_cast<std::size_t>(b)])
      throw Unsupported{std::string("both operands of '") + name + "' at position " + std::to_string(at) +
                        " are constants, which muparser folds with its own rule (truncating to int)"};
    return binary(op, a, b);
  }
  int compare(int depth) {
    int a = sum(depth);
    for (;;) {
      // two-character operators first: "<=" is not '<' then '='
      if (eat("<=")) a = binary(Op::le, a, sum(depth));
      else if (eat(">=")) a = binary(Op::ge, a, sum(depth));
      else if (eat("==")) a = binary(Op::eq, a, sum(depth));
      else if (eat("!=")) a = binary(Op::ne, a, sum(depth));
      else if (eat('<')) a = binary(Op::lt, a, sum(depth));
      else if (eat('>')) a = binary(Op::gt, a, sum(depth));
      else return a;
    }
  }
  int sum(int depth) {
    int a = product(depth);
    for (;;) {
      if (eat('+')) a = binary(Op::add, a, product(depth));
      else if (eat('-')) a = binary(Op::sub, a, product(depth));
      else return a;
    }
  }
  int product(int depth) {
    int a = signed_(depth);
    for (;;) {
      if (eat('*')) a = binary(Op::mul, a, signed_(depth));
      else if (eat('/')) a = binary(Op::div, a, signed_(depth));
      else return a;
    }
  }
  int signed_(int depth) {
    if (eat('-')) {
      Node n;
      n.op = Op::neg;
      n.args = {power(depth)};
      return add(std::move(n));
    }
    eat('+');
    return power(depth);
  }
  int power(int depth) {
    const int a = primary(depth);
    if (eat('^')) {
      enter(depth + 1);
      return binary(Op::pow, a, signed_(depth + 1));
    }
    return a;
  }
  int primary(int depth) {
    skip();
    if (at_ >= s_.size()) fail("unexpected end", at_);
    const char c = s_[at_];
    if (c == '(') {
      ++at_;
      enter(depth + 1);
      const int a = cond(depth + 1);
      if (!eat(')')) fail("expected ')'", at_);
      return a;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
    if (is_id_start(c)) return name(depth);
    fail("unsupported token", at_);
  }
  int number() {
    const std::size_t b = at_;
    auto digits = [&] {
      std::size_t k = 0;
      while (at_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[at_]))) ++at_, ++k;
      return k;
    };
    std::size_t k = digits();
    if (at_ < s_.size() && s_[at_] == '.') {
      ++at_;
      k += digits();
    }
    if (k == 0) fail("unsupported token", b);
    if (at_ < s_.size() && (s_[at_] == 'e' || s_[at_] == 'E')) {
      ++at_;
      if (at_ < s_.size() && (s_[at_] == '+' || s_[at_] == '-')) ++at_;
      if (digits() == 0) fail("malformed number", b);
    }
    if (at_ < s_.size() && is_id(s_[at_])) fail("malformed number", b);
    Node n;
    n.op = Op::number;
    const auto r = std::from_chars(s_.data() + b, s_.data() + at_, n.value, std::chars_format::general);
    if (r.ec != std::errc() || r.ptr != s_.data() + at_ || !std::isfinite(n.value))
      fail("number out of range", b);
    return add(std::move(n));
  }
  int name(int depth) {
    const std::size_t b = at_;
    while (at_ < s_.size() && is_id(s_[at_])) ++at_;
    const std::string id = s_.substr(b, at_ - b);
    skip();
    if (at_ < s_.size() && s_[at_] == '(') {
      const FunctionInfo* f = nullptr;
      for (int i = 0; i < kFunctionCount; ++i)
        if (id == kFunctions[i].name) f = &kFunctions[i];
      if (!f) throw Unsupported{"function '" + id + "' at position " + std::to_string(b) + " is not in the whitelist"};
      ++at_;
      enter(depth + 1);
      Node n;
      n.op = Op::call;
      n.fn = f->fn;
      n.args.push_back(cond(depth + 1));
      while (eat(',')) n.args.push_back(cond(depth + 1));
      if (!eat(')')) fail("expected ')'", at_);
      if (f->arity >= 0 && static_cast<int>(n.args.size()) != f->arity)
        throw Unsupported{"function '" + id + "' at position " + std::to_string(b) + " takes " +
                          std::to_string(f->arity) + " arguments"};
      return add(std::move(n));
    }
    for (std::size_t i = 0; i < names_.size(); ++i)
      if (id == names_[i]) {
        Node n;
        n.op = Op::variable;
        n.var = static_cast<int>(i);
        return add(std::move(n));
      }
    Node n;
    n.op = Op::number;
    if (id == "pi" || id == "_pi") n.value = 3.14159265358979323846;
    else if (id == "_e") n.value = 2.71828182845904523536;
    else throw Unsupported{"unknown name '" + id + "' at position " + std::to_string(b)};
    return add(std::move(n));
  }

  const std::string& s_;
  const std::vector<std::string>& names_;
  std::size_t at_ = 0;
  Tree tree_;
  std::vector<bool> constant_;  ///< per node: muparser may fold it to a value (add)
};

}  // namespace

ParseOutcome parse_syntax_tree(const std::string& text, const std::vector<std::string>& names) {
  ParseOutcome out;
  try {
    out.tree = Parser(text, names).run();
    if (out.tree->nodes.empty()) {
      out.tree.reset();
      out.why = "empty expression";
    }
  } catch (const Unsupported& u) {
    out.why = u.why;
  }
  return out;
}

}  // namespace uchosma::expr
