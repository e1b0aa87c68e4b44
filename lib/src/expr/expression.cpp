// Expressions through muparser (lib/include/uchosma/expr/expression.hpp).
//
// muparser binds variables by address and keeps its bytecode in the parser object, so a parser
// is not safe to share between threads. An Expression is immutable: it owns the text and the
// variable names, and every thread compiles its own parser on first use. The per-thread parsers
// live in a thread_local cache keyed by the expression's unique id, fronted by a small
// direct-mapped table so the simulation hot path (f, g, d evaluated every step) is one compare and
// one Eval(). Expressions that use no variable at all are folded to a constant at construction;
// expressions of t alone keep their last (t, value) in the per-thread parser, so evaluating them
// again at the same t (several times per step, and once per trajectory of a lockstep block of the
// batch engine) costs one compare.
//
// Time tables (TimeTable, Expression::time_table): the Impl keeps the tables of its last few
// grids behind a mutex, and a generation counter says when that list changed; each thread's
// parser holds a copy of the list, refreshed when the generation moves, so a table read by t
// (operator()) takes no lock. A table is built with this thread's parser by the very evaluation
// the direct path runs (eval_direct), so its values are those of at_time bit for bit.
#include "uchosma/expr/expression.hpp"

#include "uchosma/expr/syntax_tree.hpp"

#include <muParser.h>

#include <algorithm>
#include <array>
#include <limits>
#include <atomic>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <new>
#include <optional>
#include <set>
#include <unordered_map>

namespace uchosma {
namespace {

double pow_fn(double a, double b) { return std::pow(a, b); }

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

/// Position of `name` as a whole identifier in `text`, or npos.
std::size_t find_identifier(const std::string& text, const std::string& name) {
  auto is_id = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  for (std::size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + 1)) {
    const bool left = at == 0 || !is_id(text[at - 1]);
    const bool right = at + name.size() >= text.size() || !is_id(text[at + name.size()]);
    if (left && right) return at;
  }
  return std::string::npos;
}

std::string allowed_list(int n_states, const std::vector<std::string>& extra) {
  std::string s = "t";
  if (n_states == 1) s += ", x1";
  if (n_states == 2) s += ", x1, x2";
  if (n_states > 2) s += ", x1..x" + std::to_string(n_states);
  for (const auto& e : extra) s += ", " + e;
  return s;
}

/// One compiled parser with its own variable storage (t, x1..xn, extra...).
struct CompiledParser {
  mu::Parser parser;
  std::vector<double> vars;
  /// Last (t, value) of a time-only expression on this thread: the simulation evaluates r(t),
  /// r'(t), d(t) several times per step (and once per trajectory of a lockstep block) at one t.
  double last_t = std::numeric_limits<double>::quiet_NaN();
  double last_value = 0.0;
  /// This thread's copy of the expression's kept time tables (Impl::tables) as of generation
  /// tables_seen.
  std::uint64_t tables_seen = 0;
  std::vector<std::shared_ptr<const TimeTable>> tables;
};

/// The evaluation at t of a time-only expression: at_time's and its table's.
double eval_direct(CompiledParser& cp, double t) {
  cp.vars[0] = t;
  return cp.parser.Eval();
}

std::atomic<bool> g_tables_on{true};
std::atomic<bool> g_count_reads{false};
std::atomic<long long> g_reads{0};

void count_read() {
  if (g_count_reads.load(std::memory_order_relaxed)) g_reads.fetch_add(1, std::memory_order_relaxed);
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

}  // namespace

bool TimeTable::get(long long k, double* v) const {
  if (k < 0 || k >= valid()) return false;
  *v = values_[static_cast<std::size_t>(k)];
  count_read();
  return true;
}

bool TimeTable::find(double t, double* v) const {
  long long k = grid_.K;
  if (!same_bits(t, grid_.T)) {
    const double q = t / grid_.h;
    if (!(q >= 0.0 && q < static_cast<double>(grid_.K))) return false;  // NaN t: never a point
    k = std::llround(q);
    if (k >= grid_.K || !same_bits(t, grid_.t(k))) return false;
  }
  return get(k, v);
}

struct Expression::Impl {
  std::uint64_t id = 0;
  std::string text;
  int n_states = 0;
  std::vector<std::string> names;  ///< t, x1..xn, extra..., in binding order
  bool uses_state = false;
  bool uses_time = false;
  bool uses_extra = false;
  bool is_constant = false;
  /// Depends on t alone: its value is cached per thread by t (CompiledParser::last_t).
  bool time_only = false;
  double constant_value = 0.0;
  /// The syntax tree, when the text is in the grammar the tree covers (validated by muparser
  /// first, so its messages stay those of every other error).
  std::optional<expr::Tree> tree;
  std::string not_compiled;
  /// The kept time tables, newest first (Expression::time_table), and the count of their changes.
  mutable std::mutex tables_mutex;
  mutable std::vector<std::shared_ptr<const TimeTable>> tables;
  mutable std::atomic<std::uint64_t> tables_generation{0};

  /// A fresh parser bound to its own variable storage. The text was validated at construction.
  std::unique_ptr<CompiledParser> compile() const {
    auto cp = std::make_unique<CompiledParser>();
    cp->vars.assign(names.size(), 0.0);
    configure(cp->parser, cp->vars);
    cp->parser.SetExpr(text);
    return cp;
  }

  void configure(mu::Parser& p, std::vector<double>& storage) const {
    p.DefineFun("pow", pow_fn);
    p.DefineConst("pi", 3.14159265358979323846);
    for (std::size_t i = 0; i < names.size(); ++i) p.DefineVar(names[i], &storage[i]);
  }
};

namespace {

std::atomic<std::uint64_t> g_next_id{1};

/// Per-thread parsers. Entries of destroyed expressions are swept when the map grows.
struct ThreadCache {
  struct Entry {
    std::weak_ptr<const void> owner;
    std::unique_ptr<CompiledParser> parser;
  };
  static constexpr std::size_t kSlots = 16;
  std::array<std::uint64_t, kSlots> slot_id{};
  std::array<CompiledParser*, kSlots> slot_parser{};
  std::unordered_map<std::uint64_t, Entry> map;
  std::size_t sweep_at = 256;

  /// The parser of expression `id` on this thread, compiled by `compile` on first use. `owner`
  /// is taken by reference and converted to a weak_ptr only on a miss: a shared_ptr copy per
  /// call would be an atomic refcount update on a cache line every thread shares.
  template <class Owner, class Compile>
  CompiledParser* get(std::uint64_t id, const Owner& owner, const Compile& compile) {
    const std::size_t slot = id % kSlots;
    if (slot_id[slot] == id) return slot_parser[slot];
    auto it = map.find(id);
    if (it == map.end()) {
      if (map.size() >= sweep_at) sweep();
      it = map.emplace(id, Entry{owner, compile()}).first;
    }
    slot_id[slot] = id;
    slot_parser[slot] = it->second.parser.get();
    return slot_parser[slot];
  }

  void sweep() {
    for (auto it = map.begin(); it != map.end();)
      it = it->second.owner.expired() ? map.erase(it) : std::next(it);
    slot_id.fill(0);
    slot_parser.fill(nullptr);
    sweep_at = std::max<std::size_t>(256, 2 * map.size());
  }
};

thread_local ThreadCache t_cache;

[[noreturn]] void rethrow_parse_error(const mu::ParserError& e, const std::string& text,
                                      int n_states, const std::vector<std::string>& extra) {
  const std::string quoted = "'" + text + "'";
  const int pos = e.GetPos();
  switch (e.GetCode()) {
    case mu::ecUNASSIGNABLE_TOKEN:
      throw ExpressionError("unknown variable or token '" + e.GetToken() + "' at position " +
                            std::to_string(pos) + " in " + quoted + " (variables: " +
                            allowed_list(n_states, extra) + ")");
    case mu::ecUNEXPECTED_PARENS: {
      // "foo(t)" with foo unknown: muparser sees the name as a variable and trips on "(" (a
      // stray ")" after a name, as in "x1) + 1", is a plain syntax error).
      if (pos < 0 || static_cast<std::size_t>(pos) >= text.size() || text[static_cast<std::size_t>(pos)] != '(')
        break;
      int b = pos;
      while (b > 0 && (std::isalnum(static_cast<unsigned char>(text[b - 1])) || text[b - 1] == '_'))
        --b;
      if (b < pos) {
        const std::string name = text.substr(b, pos - b);
        throw ExpressionError("unknown function '" + name + "' at position " + std::to_string(b) +
                              " in " + quoted);
      }
      break;
    }
    case mu::ecUNEXPECTED_EOF:
    case mu::ecEMPTY_EXPRESSION:
      if (text.find_first_not_of(" \t\r\n") == std::string::npos)
        throw ExpressionError("empty expression");
      break;
    default:
      break;
  }
  std::string msg = "syntax error in " + quoted + ": " + e.GetMsg();
  if (pos >= 0 && msg.find("position") == std::string::npos)
    msg += " (at position " + std::to_string(pos) + ")";
  throw ExpressionError(msg);
}

}  // namespace

// The constant 0 is shared: default-constructed expressions are common and need no parser.
Expression::Expression() {
  static const std::shared_ptr<const Impl> zero = [] {
    auto impl = std::make_shared<Impl>();
    impl->id = g_next_id.fetch_add(1, std::memory_order_relaxed);
    impl->text.assign(1, '0');  // not = "0": g++ 12 -Wrestrict false positive
    impl->names = {"t"};
    impl->is_constant = true;
    impl->tree = expr::parse_syntax_tree(impl->text, impl->names).tree;
    return impl;
  }();
  impl_ = zero;
}

Expression::Expression(const std::string& text, int n_states,
                       const std::vector<std::string>& extra_variables) {
  if (n_states < 0) throw ExpressionError("negative number of states");
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw ExpressionError("empty expression");

  // muparser accepts assignments ("x1 = 3", "t += 1") to bound variables; in a problem file they
  // are always a mistake (a typo for "==", or an attempt to set the state), so reject them.
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '=') continue;
    if (i + 1 < text.size() && text[i + 1] == '=') {
      ++i;  // "==": comparison
      continue;
    }
    const char prev = i > 0 ? text[i - 1] : ' ';
    if (prev == '<' || prev == '>' || prev == '!') continue;  // "<=", ">=", "!="
    throw ExpressionError("assignment '=' at position " + std::to_string(i) + " in '" + text +
                          "': an expression computes a value (write '==' to compare)");
  }

  auto impl = std::make_shared<Impl>();
  impl->id = g_next_id.fetch_add(1, std::memory_order_relaxed);
  impl->text = text;
  impl->n_states = n_states;
  impl->names.push_back("t");
  for (int i = 1; i <= n_states; ++i) {
    std::string name = "x";  // not "x" + to_string(i): g++ 12 -Wrestrict false positive
    name += std::to_string(i);
    impl->names.push_back(std::move(name));
  }
  std::set<std::string> seen(impl->names.begin(), impl->names.end());
  for (const auto& name : extra_variables) {
    if (!is_identifier(name))
      throw ExpressionError("invalid extra variable name '" + name + "'");
    if (!seen.insert(name).second)
      throw ExpressionError("extra variable '" + name + "' clashes with another variable");
    impl->names.push_back(name);
  }

  // Validate once on this thread: syntax, unknown names (muparser never creates variables
  // implicitly because no variable factory is installed), and which variables are used.
  std::vector<double> storage(impl->names.size(), 0.0);
  mu::Parser p;
  try {
    impl->configure(p, storage);
    p.SetExpr(text);
    const mu::varmap_type& used = p.GetUsedVar();
    for (const auto& [name, ptr] : used) {
      if (ptr == nullptr) {
        const auto at = find_identifier(text, name);
        throw ExpressionError("unknown variable '" + name + "'" +
                              (at != std::string::npos ? " at position " + std::to_string(at) : "") +
                              " in '" + text + "' (variables: " +
                              allowed_list(n_states, extra_variables) + ")");
      }
      if (name == "t")
        impl->uses_time = true;
      else if (name.size() > 1 && name[0] == 'x' &&
               std::find(impl->names.begin() + 1, impl->names.begin() + 1 + n_states, name) !=
                   impl->names.begin() + 1 + n_states)
        impl->uses_state = true;
      else
        impl->uses_extra = true;
    }
    impl->time_only = impl->uses_time && !impl->uses_state && !impl->uses_extra;
    const double v = p.Eval();  // full parse: reports syntax errors GetUsedVar may not
    if (p.GetNumResults() != 1)
      throw ExpressionError("'" + text + "' is a list of " + std::to_string(p.GetNumResults()) +
                            " expressions; expected a single expression");
    if (used.empty()) {
      impl->is_constant = true;
      impl->constant_value = v;
    }
  } catch (const mu::ParserError& e) {
    rethrow_parse_error(e, text, n_states, extra_variables);
  }
  expr::ParseOutcome parsed = expr::parse_syntax_tree(text, impl->names);
  impl->tree = std::move(parsed.tree);
  impl->not_compiled = std::move(parsed.why);
  impl_ = std::move(impl);
}

double Expression::operator()(double t, const double* x, const double* extra) const {
  const Impl& impl = *impl_;
  if (impl.is_constant) return impl.constant_value;
  CompiledParser* cp = t_cache.get(impl.id, impl_, [&impl] { return impl.compile(); });
  if (impl.time_only) {
    if (t == cp->last_t) return cp->last_value;  // NaN t never matches: evaluated every time
    if (impl.tables_generation.load(std::memory_order_acquire) != cp->tables_seen) {
      std::lock_guard<std::mutex> lock(impl.tables_mutex);
      cp->tables = impl.tables;
      cp->tables_seen = impl.tables_generation.load(std::memory_order_relaxed);
    }
    bool found = false;
    if (!cp->tables.empty() && g_tables_on.load(std::memory_order_relaxed))
      for (std::size_t i = 0; i < cp->tables.size() && !found; ++i)
        found = cp->tables[i]->find(t, &cp->last_value);
    if (!found) cp->last_value = eval_direct(*cp, t);
    cp->last_t = t;
    return cp->last_value;
  }
  double* v = cp->vars.data();
  v[0] = t;
  const int n = impl.n_states;
  // A null x or extra (at_time) leaves NaN in those variables, never stale values from another call.
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < n; ++i) v[1 + i] = x ? x[i] : kNaN;
  const std::size_t n_extra = impl.names.size() - 1 - static_cast<std::size_t>(n);
  for (std::size_t i = 0; i < n_extra; ++i) v[1 + n + i] = extra ? extra[i] : kNaN;
  return cp->parser.Eval();
}

const std::string& Expression::text() const { return impl_->text; }
int Expression::n_states() const { return impl_->n_states; }
bool Expression::depends_on_state() const { return impl_->uses_state; }
bool Expression::depends_on_time() const { return impl_->uses_time; }
const expr::Tree* Expression::syntax_tree() const { return impl_->tree ? &*impl_->tree : nullptr; }
const std::string& Expression::not_compiled_reason() const { return impl_->not_compiled; }

std::shared_ptr<const TimeTable> Expression::time_table(const TimeGrid& grid) const {
  const Impl& impl = *impl_;
  if (!impl.time_only || !g_tables_on.load(std::memory_order_relaxed)) return nullptr;
  if (static_cast<double>(grid.K + 1) * sizeof(double) > static_cast<double>(kTimeTableBytes))
    return nullptr;
  std::lock_guard<std::mutex> lock(impl.tables_mutex);
  for (auto it = impl.tables.begin(); it != impl.tables.end(); ++it)
    if (same_bits((*it)->grid().h, grid.h) && same_bits((*it)->grid().T, grid.T)) {
      std::rotate(impl.tables.begin(), it, it + 1);  // the most recently asked for is kept longest
      return impl.tables.front();
    }
  // Built under the lock: a second thread asking for it waits rather than builds it again.
  CompiledParser* cp = t_cache.get(impl.id, impl_, [&impl] { return impl.compile(); });
  std::shared_ptr<const TimeTable> table;
  try {
    table = std::make_shared<const TimeTable>(grid, [cp](double t) { return eval_direct(*cp, t); });
  } catch (const std::bad_alloc&) {  // no memory for it: the caller evaluates at every step
    return nullptr;
  }
  std::size_t bytes = table->bytes();
  for (const auto& kept : impl.tables) bytes += kept->bytes();
  impl.tables.insert(impl.tables.begin(), table);
  while (impl.tables.size() > kKeptTimeTables || (bytes > kTimeTableBytes && impl.tables.size() > 1)) {
    bytes -= impl.tables.back()->bytes();
    impl.tables.pop_back();
  }
  impl.tables_generation.fetch_add(1, std::memory_order_release);
  return table;
}

void Expression::set_time_tables_enabled(bool on) { g_tables_on.store(on, std::memory_order_relaxed); }
bool Expression::time_tables_enabled() { return g_tables_on.load(std::memory_order_relaxed); }
void Expression::count_time_table_reads(bool on) { g_count_reads.store(on, std::memory_order_relaxed); }
long long Expression::time_table_reads() { return g_reads.load(std::memory_order_relaxed); }
void Expression::reset_time_table_reads() { g_reads.store(0, std::memory_order_relaxed); }

}  // namespace uchosma
