#pragma once
// Expressions in problem files (muparser): functions of t and the plant state x1..xn, e.g.
// "2 + 4*sin(t/2) + 0.6*sin(10*t)" or "-0.5*x2 - 2*sign(x2)".
//
// An Expression is immutable and safe to evaluate from many threads at once: each thread gets
// its own compiled muparser instance on first use (muparser binds variables by address).
//
// An expression of t alone is tabulated on the engines' time grid (TimeTable, time_table()):
// every simulation of a tune or verify stage steps on the same t_k, so its values there are
// computed once and shared by every run, block and thread (docs/theory.md §11).
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "uchosma/sim/time_grid.hpp"

namespace uchosma {

namespace expr {
struct Tree;
}

/// Parse failure; what() is "reason" and the caller adds file/key context.
class ExpressionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A time-only expression's values at the points t(k), k = 0..K, of one TimeGrid: the same
/// evaluation as at_time(grid.t(k)), done once beforehand (so bit-identical). Where the evaluation
/// threw, the table ends: valid() is that k, and a caller evaluates directly from there on, so it
/// throws the same error at the same step as without a table, never earlier. Immutable.
class TimeTable {
 public:
  /// Evaluates eval(grid.t(k)) for k = 0, 1, ..., K, stopping at the first k where it throws.
  template <class Eval>
  TimeTable(const TimeGrid& grid, const Eval& eval) : grid_(grid) {
    values_.reserve(static_cast<std::size_t>(grid.K + 1));
    try {
      for (long long k = 0; k <= grid.K; ++k) values_.push_back(eval(grid.t(k)));
    } catch (...) {  // the caller's own evaluation at this k throws it again (see above)
    }
  }
  const TimeGrid& grid() const { return grid_; }
  /// Points k < valid() have a value: K + 1 when no evaluation threw.
  long long valid() const { return static_cast<long long>(values_.size()); }
  /// The value at grid point k into *v, or false where the table has none (k ≥ valid()).
  bool get(long long k, double* v) const;
  /// The value at time t into *v when t is bitwise a grid point t(k) with k < valid(), else false.
  bool find(double t, double* v) const;
  std::size_t bytes() const { return values_.size() * sizeof(double); }

 private:
  TimeGrid grid_;
  std::vector<double> values_;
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

  /// This expression's table on `grid` (TimeTable), built on the first request and shared by
  /// every thread. The tables of the last kKeptTimeTables grids requested are kept (at most
  /// kTimeTableBytes for all of them); while one is kept, operator() and at_time read it at its
  /// grid points. Null when the expression is not a function of t alone (or is a constant), when
  /// the table alone would exceed kTimeTableBytes, or when tables are off.
  std::shared_ptr<const TimeTable> time_table(const TimeGrid& grid) const;
  static constexpr std::size_t kKeptTimeTables = 4;
  static constexpr std::size_t kTimeTableBytes = std::size_t{32} << 20;

  /// Tests' switch: off, time_table() returns null and no table is read (the direct path).
  static void set_time_tables_enabled(bool on);
  static bool time_tables_enabled();
  /// Tests' proof that the table path ran: reads of a table value (TimeTable::get, and table hits
  /// of operator()) in every thread since the last reset, counted only while counting is on.
  static void count_time_table_reads(bool on);
  static long long time_table_reads();
  static void reset_time_table_reads();

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace uchosma
