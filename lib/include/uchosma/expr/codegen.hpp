#pragma once
// Compiled expressions (problems/README.md "Compiled expressions"): C++ generated from the
// syntax trees (expr/syntax_tree.hpp) of a chain plant's f, g and d, or of a state_space plant's
// normal form (docs/new-plant.md §7), compiled at run time by the
// system compiler into a shared object, cached on disk and loaded with dlopen. The generated
// source is one template over the scalar type, instantiated for double and for the vector
// engine's lane type. muparser stays the reference and the fallback.
//
// Cache: $UCHOSMA_CACHE_DIR, else $XDG_CACHE_HOME/uchosma, else $HOME/.cache/uchosma; created
// 0700, and refused (fall back to muparser) when it is not a directory owned by the user or when
// group or others may write it. An entry is <key>.so with <key>.sum (a checksum of the .so's
// bytes): key = a hash of the full generated source, the compiler's identity and the flags.
// Written to temporary names and renamed, so concurrent processes are safe; an entry whose
// checksum does not match is rebuilt.
// Environment: UCHOSMA_EXPR_COMPILE=off forces the fallback (silently); UCHOSMA_CXX names the
// compiler (default g++ on PATH).
#include <string>
#include <vector>

#include "uchosma/expr/expression.hpp"
#include "uchosma/expr/syntax_tree.hpp"
#include "uchosma/plants/chain_model.hpp"

namespace uchosma::expr {

/// `template <class T, class O> T name(const T& t, const T* x)`: the tree as C++ over T, where
/// variable 0 is t and variable i ≥ 1 is x[i − 1]; numbers are hexadecimal literals, functions
/// O::name from the whitelist. Nothing of the expression's text reaches the source.
std::string generate_function(const Tree& tree, const std::string& name);

/// A function's name in the generated source (a C++ identifier) and its tree.
struct NamedTree {
  std::string name;
  const Tree* tree = nullptr;
};

/// The full source of a module (prelude included) computing `outputs`, trees over t, x1..xn, in
/// their order: entry points uchosma_module_scalar(t, x, out) (out[k] = output k) and
/// uchosma_module_lanes(t, x, out) (x in n rows of W doubles, out in outputs.size() rows of W),
/// with uchosma_module_width, _states and _outputs. `what` heads the source as a comment.
/// Every plant from expressions goes through it: a chain's f, g, d; a state_space plant's
/// normal form (plants/state_space_model.hpp).
std::string functions_source(const std::string& what, int n, const std::vector<NamedTree>& outputs);

/// The full source of a chain plant of order n with these f, g, d (functions_source of the three).
std::string chain_source(int n, const Tree& f, const Tree& g, const Tree& d);

enum class CacheResult { hit, built, rebuilt };

struct ModuleOutcome {
  void* handle = nullptr;  ///< dlopen handle, null on failure (then `why` says why)
  std::string why;
  CacheResult cache = CacheResult::built;
  std::string path;        ///< the cache entry's .so
};

/// The module compiled from `source`: from this process's table, else the disk cache, else the
/// compiler. `process_table` false skips the first (tests of the disk cache).
ModuleOutcome load_module(const std::string& source, bool process_table = true);

struct ChainOutcome {
  bool ok = false;
  ChainFunctions fn;
  std::string why;  ///< when !ok: why the plant stays on muparser
};

/// An expression over t, x1..xn and its function's name in the generated source.
struct NamedExpression {
  std::string name;
  const Expression* expression = nullptr;
};

/// The expressions compiled into one module (functions_source), or why not: fn.scalar and
/// fn.lanes compute all of them at once, in their order. Never throws for a compiler or cache
/// problem: every failure is a reason, and the caller falls back to muparser.
ChainOutcome compile_functions(const std::string& what, int n, const std::vector<NamedExpression>& outputs);

/// f, g, d of a chain plant of order n compiled (compile_functions of the three), or why not. Never throws for a compiler or
/// cache problem: every failure is a reason, and the caller falls back to muparser.
ChainOutcome compile_chain(int n, const Expression& f, const Expression& g, const Expression& d);

/// False when UCHOSMA_EXPR_COMPILE=off.
bool compilation_enabled();

/// The cache directory in use (after the checks above), or "" with `why` set.
std::string cache_directory(std::string* why);

}  // namespace uchosma::expr
