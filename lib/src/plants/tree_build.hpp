#pragma once
// Building syntax trees (expr/syntax_tree.hpp) from the plants' expressions, for the interval
// bounds over boxes (lumped_rate_bound.cpp: dF/dt; box_rates.cpp: the flow and the chain's last
// rate). Variables: 0 = t, 1..n = x1..xn, n + 1 = u.
#include <stdexcept>
#include <string>

#include "uchosma/expr/expression.hpp"
#include "uchosma/expr/syntax_tree.hpp"

namespace uchosma::tree_build {

// Copies `in`'s nodes to the end of `out` (operands re-indexed); returns the new root's index.
inline int append(expr::Tree& out, const expr::Tree& in) {
  const int base = static_cast<int>(out.nodes.size());
  for (expr::Node n : in.nodes) {
    for (int& a : n.args) a += base;
    out.nodes.push_back(std::move(n));
  }
  return static_cast<int>(out.nodes.size()) - 1;
}

// "x<i>" (appended, not "x" + std::to_string: GCC 12's -Wrestrict false positive under -O2).
inline std::string state_name(int i) {
  std::string s = "x";
  s += std::to_string(i);
  return s;
}

inline int binary(expr::Tree& out, expr::Op op, int a, int b) {
  expr::Node n;
  n.op = op;
  n.args = {a, b};
  out.nodes.push_back(std::move(n));
  return static_cast<int>(out.nodes.size()) - 1;
}

inline int variable(expr::Tree& out, int index) {
  expr::Node n;
  n.op = expr::Op::variable;
  n.var = index;
  out.nodes.push_back(std::move(n));
  return static_cast<int>(out.nodes.size()) - 1;
}

// The tree of e, over t and x1..xn only (variable indices 0..n: n + 1 is u in the built trees).
// Throws std::invalid_argument naming `what` when e has no tree or uses another variable.
inline const expr::Tree& tree_of(const Expression& e, const std::string& what, int n) {
  const expr::Tree* t = e.syntax_tree();
  if (!t) throw std::invalid_argument(what + " = '" + e.text() + "' has no syntax tree (" + e.not_compiled_reason() + ")");
  for (const expr::Node& node : t->nodes)
    if (node.op == expr::Op::variable && (node.var < 0 || node.var > n))
      throw std::invalid_argument(what + " = '" + e.text() + "' uses a variable other than t, x1.." + state_name(n));
  return *t;
}

}  // namespace uchosma::tree_build
