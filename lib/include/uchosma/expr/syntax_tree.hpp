#pragma once
// The syntax tree of an expression (problems/README.md "Expressions"): what the code generator
// (expr/codegen.hpp) sees, never the text. The grammar is the part of muparser's that the tree
// covers, with a whitelist of functions, with muparser's precedence and associativity
// (muParserDef.h: ?: lowest, then ||, &&, the comparisons, +-, */, unary sign, ^):
//   cond    := or ('?' cond ':' cond)?       right-associative: a ? b : c ? d : e = a ? b : (c ? d : e)
//   or      := and ('||' and)*
//   and     := compare ('&&' compare)*
//   compare := sum (('<' | '>' | '<=' | '>=' | '==' | '!=') sum)*   one level, left to right:
//                                            3 > 2 > 1 = (3 > 2) > 1 = 0, 2 == 2 < 3 = 1
//   sum     := product (('+' | '-') product)*
//   product := signed (('*' | '/') signed)*
//   signed  := ('-' | '+')? power            -2^2 = -(2^2), as muparser
//   power   := primary ('^' signed)?         right-associative: 2^3^2 = 2^9, 2^-1 = 0.5
//   primary := number | name | function '(' cond (',' cond)* ')' | '(' cond ')'
// with number := digits ['.' digits] [('e'|'E') ['+'|'-'] digits] (or '.' digits ...), names t,
// x1..xn and the extra variables, the constants pi and _pi (π) and _e (e), and the functions of
// `kFunctions`. As in muparser, a comparison is 1 or 0 (false for a NaN operand, except !=), &&
// and || are 1 or 0 with every nonzero operand true (NaN included), and c ? a : b is a unless
// c == 0 (a NaN condition selects a). An expression muparser accepts but the tree does not keeps
// running through muparser only (parse_syntax_tree returns no tree and says why): nesting deeper
// than kMaxDepth, more than kMaxNodes nodes, and && or || between two operands without a
// variable (muparser folds those at parse time truncating to int, 0.5 && 1 = 0, where its
// evaluation of the same operator on values gives 1).
#include <optional>
#include <string>
#include <vector>

namespace uchosma::expr {

enum class Fn {
  sin, cos, tan, asin, acos, atan, sinh, cosh, tanh, asinh, acosh, atanh, exp, log, log2, log10,
  sqrt, abs, sign, rint, atan2, pow, min, max, sum, avg
};

/// The whitelist: name, function, number of arguments (−1: one or more).
struct FunctionInfo {
  const char* name;
  Fn fn;
  int arity;
};
extern const FunctionInfo kFunctions[];
extern const int kFunctionCount;

enum class Op {
  number, variable, neg, add, sub, mul, div, pow, call,
  lt, gt, le, ge, eq, ne,  ///< comparisons: 1 or 0
  land, lor,               ///< && and ||: 1 or 0
  cond                     ///< args {c, a, b}: c ? a : b
};

struct Node {
  Op op = Op::number;
  double value = 0;       ///< Op::number
  int var = 0;            ///< Op::variable: index in the variable list (t, x1..xn, extra...)
  Fn fn = Fn::sin;        ///< Op::call
  std::vector<int> args;  ///< operands (indices into Tree::nodes, each below this node's index)
};

/// Nodes in evaluation order: every operand comes before the node that uses it; the last node
/// is the root.
struct Tree {
  std::vector<Node> nodes;
};

/// Nesting (parentheses, function arguments, exponents, the branches of ?:) and size the tree takes.
constexpr int kMaxDepth = 100;
constexpr int kMaxNodes = 20000;

struct ParseOutcome {
  std::optional<Tree> tree;
  std::string why;  ///< when there is no tree: "unsupported token '<' at position 3", ...
};

/// Parses `text` over the variables `names` (t, x1..xn, extra..., in binding order).
ParseOutcome parse_syntax_tree(const std::string& text, const std::vector<std::string>& names);

}  // namespace uchosma::expr
