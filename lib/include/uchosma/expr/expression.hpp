#pragma once
// Expressions in problem files (muparser): functions of t and the plant state x1..xn, e.g.
// "2 + 4*sin(t/2) + 0.6*sin(10*t)" or "-0.5*x2 - 2*sign(x2)".
//
// An Expression is immutable and safe to evaluate from many threads at once: each thread gets
// its own compiled muparser instance on first use (muparser binds variables by address).
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace uchosma {

namespace expr {
struct Tree;
}

/// Parse failure; what() is "reason" and the caller adds file/key context.
class ExpressionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class Expression {
 public:
  Expression();  ///< the constant 0
  /// Compiles `text` over variables `t, x1..x{n_states}` (and any `extra_variables`, bound in
  /// that order after x). Throws ExpressionError for a syntax error, an unknown variable or
  /// function, or an empty text; the message quotes the offending token and its position.
  Expression(const std::string& text, int n_states,
             const std::vector<std::string>& extra_variables = {});

  /// Value at time t and state x (x has n_states entries, extra has extra_variables.size()).
  double operator()(double t, const double* x, const double* extra = nullptr) const;
  /// Value when the expression depends on t only.
  double at_time(double t) const { return (*this)(t, nullptr); }

  const std::string& text() const;
  int n_states() const;
  /// True if the text uses x1..xn (not a function of t alone).
  bool depends_on_state() const;
  /// True if the text uses t.
  bool depends_on_time() const;
  /// The syntax tree (expr/syntax_tree.hpp) that compiled code is generated from, or null when
  /// the text uses what the tree does not cover (then it runs through muparser only, and
  /// not_compiled_reason() says why).
  const expr::Tree* syntax_tree() const;
  const std::string& not_compiled_reason() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace uchosma
