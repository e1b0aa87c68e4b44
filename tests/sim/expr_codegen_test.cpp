// Compiled expressions (lib/include/uchosma/expr/codegen.hpp): the syntax tree, the generated
// code against muparser (the reference), the cache and its fallbacks, and inputs that try to
// reach the generated source. The compiler runs only for the few distinct plants here; the cache
// is shared by the test run (UCHOSMA_CACHE_DIR, tests/CMakeLists.txt), so each is compiled once.
#include <gtest/gtest.h>
#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "sim/simd_cpu.hpp"
#include "uchosma/expr/codegen.hpp"
#include "uchosma/expr/syntax_tree.hpp"
#include "uchosma/plants/chain.hpp"
#include "uchosma/plants/state_space.hpp"
#include "uchosma/plants/state_space_model.hpp"
#include "uchosma/problem/problem_file.hpp"

namespace uchosma {
namespace {

namespace fs = std::filesystem;

/// Sets an environment variable for the scope of the object.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* v = std::getenv(name)) old_ = v, had_ = true;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (had_) ::setenv(name_, old_.c_str(), 1);
    else ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

/// A fresh directory under the build tree, removed at the end.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    path_ = fs::path(UCHOSMA_BINARY_DIR) / "test-tmp" / (tag + "-" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
    ::chmod(path_.c_str(), 0700);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::vector<std::string> names(int n) {
  std::vector<std::string> v = {"t"};
  for (int i = 1; i <= n; ++i) {
    std::string name = "x";  // not "x" + to_string(i): g++ 12 -Wrestrict false positive
    name += std::to_string(i);
    v.push_back(name);
  }
  return v;
}

TEST(SyntaxTree, CoversTheGrammarOfTheShippedFiles) {
  for (const std::string text :
       {"(-2*x1 - 0.5*x2 - 0.3*tanh(x2/0.5))/1.0", "1/1.0", "0.2*sin(t)", "2 + 4*sin(t/2) + 0.6*sin(10*t)",
        "-0.5*x2 - 2*sign(x2)", "2^3^2", "-x1^2", "2^-1", "pow(2, 0.5)", "atan2(1, 1)", "min(x1, x2, 3)",
        "pi*_e + _pi", "1e-3 + .5 + 5.", "ln(x1) + log10(x2) + log2(t)"}) {
    const expr::ParseOutcome r = expr::parse_syntax_tree(text, names(2));
    EXPECT_TRUE(r.tree) << text << ": " << r.why;
  }
}

TEST(SyntaxTree, RefusesWhatItDoesNotCoverAndSaysWhere) {
  struct Case {
    std::string text, why;
  };
  for (const Case& c : {Case{"x1 = 2", "unsupported token '=' at position 3"},
                        Case{"x1 < = 2", "unsupported token '=' at position 5"},
                        Case{"x1 & x2", "unsupported token '&' at position 3"},
                        Case{"x1 | x2", "unsupported token '|' at position 3"},
                        Case{"!x1", "unsupported token '!' at position 0"},
                        Case{"x1 ! = x2", "unsupported token '!' at position 3"},
                        Case{"x1 ? x2", "'?' at position 3 has no matching ':'"},
                        Case{"x1 ? (x2 : 1)", "expected ')' ':' at position 9"},
                        Case{"(x1 ? x2) : 1", "'?' at position 4 has no matching ':'"},
                        Case{"? x1", "unsupported token '?' at position 0"},
                        Case{"x1 : x2", "unsupported token ':' at position 3"},
                        Case{"x1 ? : x2", "unsupported token ':' at position 5"},
                        Case{"x1 ? x2 :", "unexpected end at position 9"},
                        Case{"x1 ? x2 : 1 : 2", "unsupported token ':' at position 12"},
                        Case{"1 ? system(\"x\") : 0", "function 'system' at position 4 is not in the whitelist"},
                        Case{"x1 > 0 ? x1); system(\"id\" : 0", "has no matching ':'"},
                        // muparser folds && and || of constants truncating to int (0.5 && 1 = 0 there,
                        // 1 for the same values in variables): left to muparser
                        Case{"0.5 && 1", "both operands of '&&' at position 4 are constants"},
                        Case{"x1 + (sin(0.5) || -0.25)", "both operands of '||' at position 15 are constants"},
                        Case{"x1^0 && 0.5", "both operands of '&&' at position 5 are constants"},
                        Case{"x1^(1 - 1) || 0.5", "both operands of '||' at position 11 are constants"},
                        Case{std::string(101, '(') + "x1" + std::string(101, ')'), "nesting deeper than 100"},
                        Case{[] {
                               std::string s;  // 101 nested conditions: x1 ? (x1 ? (... : 0) : 0)
                               for (int i = 0; i < 101; ++i) s += "x1 ? ";
                               s += "1";
                               for (int i = 0; i < 101; ++i) s += " : 0";
                               return s;
                             }(),
                             "nesting deeper than 100"},
                        Case{[] {
                               std::string s;  // an else chain of 101: x1 > 0 ? 0 : x1 > 1 ? 1 : ...
                               for (int i = 0; i < 101; ++i) s += "x1 > " + std::to_string(i) + " ? 0 : ";
                               return s + "1";
                             }(),
                             "nesting deeper than 100"},
                        Case{"system(1)", "function 'system' at position 0 is not in the whitelist"},
                        Case{"x3", "unknown name 'x3' at position 0"},
                        Case{"x1); system(\"id\"", "unsupported token ')' at position 2"},
                        Case{"#include <x>", "unsupported token '#' at position 0"},
                        Case{"sin(x1, x2)", "function 'sin' at position 0 takes 1 arguments"},
                        Case{"1e999", "number out of range"},
                        Case{std::string(101, '(') + "x1" + std::string(101, ')'), "nesting deeper than 100"}}) {
    const expr::ParseOutcome r = expr::parse_syntax_tree(c.text, names(2));
    EXPECT_FALSE(r.tree) << c.text;
    EXPECT_NE(r.why.find(c.why), std::string::npos) << c.text << ": " << r.why;
  }
  // 100 levels are taken; long flat input is bounded by the node count, not the stack.
  EXPECT_TRUE(expr::parse_syntax_tree(std::string(100, '(') + "x1" + std::string(100, ')'), names(2)).tree);
  std::string flat = "x1";
  for (int i = 0; i < 12000; ++i) flat += "+x1";
  EXPECT_NE(expr::parse_syntax_tree(flat, names(2)).why.find("more than 20000 nodes"), std::string::npos);
}

/// The value of a syntax tree, by a walk written here from the grammar's stated semantics
/// (syntax_tree.hpp), not by the library: a check of the tree's shape against muparser.
double walk(const expr::Tree& tree, double t, const double* x) {
  std::vector<double> v(tree.nodes.size());
  for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
    const expr::Node& n = tree.nodes[i];
    auto a = [&](std::size_t k) { return v[static_cast<std::size_t>(n.args[k])]; };
    using expr::Op;
    switch (n.op) {
      case Op::number: v[i] = n.value; break;
      case Op::variable: v[i] = n.var == 0 ? t : x[n.var - 1]; break;
      case Op::neg: v[i] = -a(0); break;
      case Op::add: v[i] = a(0) + a(1); break;
      case Op::sub: v[i] = a(0) - a(1); break;
      case Op::mul: v[i] = a(0) * a(1); break;
      case Op::div: v[i] = a(0) / a(1); break;
      case Op::pow: v[i] = std::pow(a(0), a(1)); break;
      case Op::lt: v[i] = a(0) < a(1); break;
      case Op::gt: v[i] = a(0) > a(1); break;
      case Op::le: v[i] = a(0) <= a(1); break;
      case Op::ge: v[i] = a(0) >= a(1); break;
      case Op::eq: v[i] = a(0) == a(1); break;
      case Op::ne: v[i] = a(0) != a(1); break;
      case Op::land: v[i] = a(0) && a(1); break;
      case Op::lor: v[i] = a(0) || a(1); break;
      case Op::cond: v[i] = a(0) ? a(1) : a(2); break;
      case Op::call:
        if (n.fn == expr::Fn::min || n.fn == expr::Fn::max) {
          v[i] = a(0);
          for (std::size_t k = 1; k < n.args.size(); ++k)
            v[i] = n.fn == expr::Fn::min ? std::min(v[i], a(k)) : std::max(v[i], a(k));
        } else if (n.fn == expr::Fn::sum) {
          v[i] = 0;
          for (std::size_t k = 0; k < n.args.size(); ++k) v[i] += a(k);
        } else if (n.fn == expr::Fn::sqrt) {
          v[i] = std::sqrt(a(0));
        } else if (n.fn == expr::Fn::log) {
          v[i] = std::log(a(0));
        } else {
          ADD_FAILURE() << "walk: a function the test does not use";
        }
        break;
    }
  }
  return v.back();
}

/// Comparisons, &&, ||, ?: with muparser's precedence and associativity, mixed with arithmetic
/// and functions; values at points with equal coordinates, zeros of both signs, infinities and
/// NaN, where muparser's answer is 1 or 0 (a NaN compares false except by !=, is true in && and ||
/// and as a condition).
const std::vector<std::string>& logic_expressions() {
  static const std::vector<std::string> v = {
      "x1 < x2", "x1 > x2", "x1 <= x2", "x1 >= x2", "x1 == x2", "x1 != x2", "x1 && x2", "x1 || x2",
      "x1 && 0", "0 || x2", "x1 ? x2 : t", "x1 > 0 ? x2 : -x2", "t >= 1 ? 0 : 1",
      "x1 < x2 < t", "t > x1 > x2", "x1 == x2 < t", "x1 != x2 == t", "x1 + 1 < x2 * 2", "-x1 < x2",
      "-x1^2 < x2", "x1^2 <= 3 - x2", "x1 - x2 >= t/2",
      "x1 || x2 && 0", "x1 && x2 || t", "x1 > 0 || x2 > 0 && t > 1", "(x1 || x2) && t", "x1 && x2 < t",
      "x1 > 0 ? 1 : x2 > 0 ? 2 : 3", "x1 > 0 ? x2 > 0 ? 1 : 2 : 3", "(x1 > 0 ? x1 : x2) * 2 + 1",
      "x1 + (x2 < 0) * 3", "-(x1 < x2)", "1 + x1 ? 2 : 3", "x1 ? 2 : 3 + x2", "2 * x1 ? 3 : 4",
      "x1 < x2 ? t : x2 > t ? x1 : x2", "(x1 ? x2 : t) ? 5 : 6", "x1 > 0 && x2 > 0 ? x1 : x2 || t",
      "x1 > 0 ? sqrt(-1) : 2", "x1 < 0 ? log(x1) : x1", "x2 != 0 ? x1/x2 : 0", "x1 > x2 ? 1/(x1 - x2) : -1",
      "min(x1 > 0 ? x1 : 0, x2)", "sum(x1 < x2, x2 < x1, x1 == x2)", "max(x1, x2 ? t : x1, x1 && t)",
      "x1 ^ (x2 > 0)", "(x1 > 0)^2 + (x2 <= x1)^3", "x1 == x1", "x1 != x1", "x1 && 0.5",
      "t*0 == 0 ? x1 : x2", "x1^2 > 1 && x2^2 > 1", "x1^2 && 2", "x1^1 || 0.5"};
  return v;
}

/// Points: t, x1, x2 with equal values, signed zeros, ±inf and NaN.
std::vector<std::array<double, 3>> logic_points() {
  const double inf = INFINITY, nan = NAN;
  std::vector<std::array<double, 3>> p = {{0, 0, 0},     {1, 0.5, 0.5},  {1, 0.5, -0.5}, {0.5, -0.5, 0.5},
                                          {2, 0.0, -0.0}, {1, -0.0, 1},  {0, 3, 2},      {3, 1, 2},
                                          {1, inf, 1},   {1, -inf, inf}, {1, nan, 1},    {1, 1, nan},
                                          {nan, 0, 0},   {1, nan, nan},  {0.25, -2, -2}, {1.5, 2, -3}};
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 16; ++k) p.push_back({std::abs(u(rng)), u(rng), u(rng)});
  return p;
}

TEST(SyntaxTree, LogicHasMuparsersPrecedenceAndValues) {
  for (const std::string& text : logic_expressions()) {
    const expr::ParseOutcome r = expr::parse_syntax_tree(text, names(2));
    ASSERT_TRUE(r.tree) << text << ": " << r.why;
    const Expression e(text, 2);
    for (const auto& p : logic_points()) {
      const double x[2] = {p[1], p[2]};
      const double want = e(p[0], x), got = walk(*r.tree, p[0], x);
      EXPECT_EQ(std::isnan(got), std::isnan(want)) << text << " at " << p[0] << "," << p[1] << "," << p[2];
      if (!std::isnan(want)) {
        EXPECT_EQ(got, want) << text << " at " << p[0] << "," << p[1] << "," << p[2];
      }
    }
  }
  // constants: what muparser folds is left alone, the rest is the tree's
  for (const std::string text : {"1 ? 2 : 3 ? 4 : 5", "0 ? 2 : 0 ? 4 : 5", "1 ? 0 ? 3 : 4 : 5", "3 > 2 > 1",
                                 "2 == 2 < 3", "1 < 2 ? 3 : 4 > 5 ? 6 : 7", "(0 ? 1 : 2) ? 3 : 4", "-2^2 < -3",
                                 "1 + 0 ? 2 : 3", "2^1 ? 3 : 4", "sin(1 ? 2 : 3)", "-1 ? 2 : 3"}) {
    const expr::ParseOutcome r = expr::parse_syntax_tree(text, names(2));
    ASSERT_TRUE(r.tree) << text << ": " << r.why;
    const double x[2] = {0, 0};
    if (text.rfind("sin", 0) == 0) {
      EXPECT_EQ(r.tree->nodes.back().op, expr::Op::call);
      EXPECT_EQ(r.tree->nodes[r.tree->nodes.size() - 2].op, expr::Op::cond);
      continue;
    }
    EXPECT_EQ(walk(*r.tree, 0, x), Expression(text, 2)(0, x)) << text;
  }
  // a chain of 50 conditions, inside the nesting limit
  std::string chain;
  for (int i = 0; i < 50; ++i) chain += "x1 > " + std::to_string(i) + "/10 ? " + std::to_string(i) + " : ";
  chain += "-1";
  const expr::ParseOutcome r = expr::parse_syntax_tree(chain, names(2));
  ASSERT_TRUE(r.tree) << r.why;
  for (double x1 : {-1.0, 0.0, 0.05, 0.25, 2.5, 4.85, 9.0, std::nan("")}) {
    const double x[2] = {x1, 0};
    EXPECT_EQ(walk(*r.tree, 0, x), Expression(chain, 2)(0, x)) << x1;
  }
}

// (sin(t)^2 is std::pow in muparser: only a bare variable's x^2..x^4 are products.)
TEST(SyntaxTree, TheGeneratedCodeNamesOnlyTheVariablesAndWhitelistedFunctions) {
  const auto r = expr::parse_syntax_tree("-x2 + 0.1*sin(t)^2", names(2));
  ASSERT_TRUE(r.tree);
  EXPECT_EQ(expr::generate_function(*r.tree, "f"),
            "template <class T, class O>\nT f(const T& t, const T* x) {\n"
            "  const T v0 = x[1];\n  const T v1 = -v0;\n  const T v2 = O::c(0x1.999999999999ap-4);\n"
            "  const T v3 = t;\n  const T v4 = O::sin(v3);\n  const T v5 = O::c(0x1p+1);\n"
            "  const T v6 = O::pow(v4, v5);\n  const T v7 = v2 * v6;\n  const T v8 = v1 + v7;\n"
            "  return v8;\n}\n");
  const auto c = expr::parse_syntax_tree("x1 >= 0 && t != 1 ? x2 : -1", names(2));
  ASSERT_TRUE(c.tree);
  EXPECT_EQ(expr::generate_function(*c.tree, "d"),
            "template <class T, class O>\nT d(const T& t, const T* x) {\n"
            "  const T v0 = x[0];\n  const T v1 = O::c(0x0p+0);\n  const T v2 = O::le(v1, v0);\n"
            "  const T v3 = t;\n  const T v4 = O::c(0x1p+0);\n  const T v5 = O::ne(v3, v4);\n"
            "  const T v6 = O::land(v2, v5);\n  const T v7 = x[1];\n  const T v8 = O::c(0x1p+0);\n"
            "  const T v9 = -v8;\n  const T v10 = O::cond(v6, v7, v9);\n  return v10;\n}\n");
}

// ---- compiled values against muparser

class Compiled : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!testing::cpu_runs_simd()) GTEST_SKIP() << "this build or CPU has no vector engine";
  }
};

/// Distance in units in the last place (0 for equal values, both NaN included).
std::uint64_t ulps(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return 0;
  if (std::isnan(a) || std::isnan(b)) return UINT64_MAX;
  auto key = [](double v) {
    const auto u = std::bit_cast<std::int64_t>(v);
    return u < 0 ? INT64_MIN - u : u;
  };
  const std::int64_t ka = key(a), kb = key(b);
  return ka > kb ? static_cast<std::uint64_t>(ka - kb) : static_cast<std::uint64_t>(kb - ka);
}

/// f, g, d compiled for order 2 compared with muparser on `points` random (t, x1, x2): the double
/// instance within `double_ulps`, the lane instance within `lane_ulps`.
void expect_matches_muparser(const std::string& f, const std::string& g, const std::string& d,
                             std::uint64_t double_ulps, std::uint64_t lane_ulps) {
  const Expression ef(f, 2), eg(g, 2), ed(d, 2);
  const expr::ChainOutcome c = expr::compile_chain(2, ef, eg, ed);
  ASSERT_TRUE(c.ok) << c.why;
  const int W = c.fn.width;
  ASSERT_GE(W, 2);
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<double> xs(2 * W), out(3 * W);
  const Expression* e[3] = {&ef, &eg, &ed};
  for (int k = 0; k < 200; ++k) {
    const double t = std::abs(u(rng));
    for (int i = 0; i < W; ++i) {
      xs[i] = u(rng);
      xs[W + i] = i == 0 ? 0.0 : u(rng);  // a zero in x2 (sign, division)
    }
    c.fn.lanes(t, xs.data(), out.data());
    for (int i = 0; i < W; ++i) {
      const double x[2] = {xs[i], xs[W + i]};
      double s[3];
      c.fn.scalar(t, x, s);
      for (int j = 0; j < 3; ++j) {
        const double ref = (*e[j])(t, x);
        EXPECT_LE(ulps(s[j], ref), double_ulps) << e[j]->text() << " at t=" << t << " x=" << x[0] << "," << x[1]
                                                << ": " << s[j] << " vs " << ref;
        EXPECT_LE(ulps(out[j * W + i], s[j]), lane_ulps) << e[j]->text() << " lane " << i << " at t=" << t
                                                         << " x=" << x[0] << "," << x[1];
      }
    }
  }
}

// Arithmetic, x^2..x^4 (muparser's products), min/max/sum/avg folded as muparser folds them,
// abs, sign, rint (floor(x + 0.5)) and sqrt are the same IEEE operations in the same order on all
// three: equal to the bit.
TEST_F(Compiled, ArithmeticIsMuparsersToTheBit) {
  expect_matches_muparser("(-2*x1 - 0.5*x2 - 0.3*x2/0.5)/1.0 + t",
                          "1/(1 + 0.1*x1^2) - x2^3 + -x1^4 + x2/x1",
                          "min(x1, x2, 0.5) + max(x1, -x2) - abs(x1)*sign(x2) + rint(x1*3) + "
                          "sqrt(abs(x2)) + sum(x1, x2, t) + avg(x1, t)",
                          0, 0);
}

// A power of anything but a bare variable is std::pow in muparser (its products are for x^2..x^4
// of a variable only): (x1 + 0.1)^3 as a product differs from muparser by an ulp in ~27 % of the
// points. The double instance is muparser's to the bit; the lanes call SLEEF's pow (≤ 2 ulps).
TEST_F(Compiled, PowersOfExpressionsAreMuparsersPow) {
  expect_matches_muparser("(x1 + 0.1)^3", "(2*x2)^2", "1.0137^3 * x1", 0, 2);
}

// The transcendental functions: the double instance calls the same libm functions as muparser
// (equal to the bit); the lanes call SLEEF's (≤ 1 ulp from the exact value, as glibc's, so ≤ 2
// ulps apart). Each is alone in its expression, so no cancellation magnifies the difference.
TEST_F(Compiled, TranscendentalFunctionsAreWithinTwoUlps) {
  expect_matches_muparser("sin(x1)", "tanh(x2)", "exp(x1)", 0, 2);
  expect_matches_muparser("cos(x2)", "log(abs(x1))", "atan2(x1, x2)", 0, 2);
}

// A state_space plant's normal form compiled into one function (StateSpaceLayout's order)
// against its own Expressions through muparser: the double instance to the bit (the same libm
// calls), the lanes to the bit where a function has no sin or cos and within 1e-13 where it has
// (SLEEF, as TranscendentalFunctionsAreWithinTwoUlps). N = 3, r = 2: every slot of the layout
// is used, so a slot in the wrong place fails.
TEST_F(Compiled, AStateSpaceNormalFormIsMuparsersInTheLayoutsOrder) {
  StateSpaceInput in;
  in.states = {"p", "v", "w"};
  in.f = {"v", "-2*p - 0.5*v + 0.3*sin(w) + t", "-w + 0.5*p*v"};
  in.g = {"0", "1 + 0.1*p^2", "0.5"};
  in.output = "p";
  in.disturbance = "0.5*cos(2*t) + 0.1*v";
  const StateSpacePlant plant(in.states, state_space_normal_form(in));
  const StateSpaceNormalForm& nf = plant.normal_form();
  ASSERT_EQ(nf.relative_degree, 2);
  const LanePlant lp = plant.lane_plant();
  ASSERT_EQ(lp.kind, LanePlant::Kind::state_space);
  ASSERT_EQ(lp.state_space.n, 3);
  ASSERT_EQ(lp.chain_order, 2);
  const ChainFunctions& fn = lp.state_space.fn;
  const StateSpaceLayout L{3, 2};
  std::vector<const Expression*> slot(static_cast<std::size_t>(L.count()), nullptr);
  for (int i = 0; i < 3; ++i) {
    slot[static_cast<std::size_t>(L.f(i))] = &nf.f[static_cast<std::size_t>(i)];
    slot[static_cast<std::size_t>(L.g(i))] = &nf.g[static_cast<std::size_t>(i)];
  }
  slot[static_cast<std::size_t>(L.d())] = &nf.d;
  slot[static_cast<std::size_t>(L.b())] = &nf.b;
  for (int k = 0; k < 2; ++k) {
    slot[static_cast<std::size_t>(L.phi(k))] = &nf.phi[static_cast<std::size_t>(k)];
    slot[static_cast<std::size_t>(L.dphi_dt(k))] = &nf.dphi_dt[static_cast<std::size_t>(k)];
    for (int j = 0; j < 3; ++j)
      slot[static_cast<std::size_t>(L.dphi_dx(k, j))] = &nf.dphi_dx[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
  }
  for (const Expression* e : slot) ASSERT_NE(e, nullptr) << "the layout leaves a slot unused";
  const int W = fn.width, M = L.count();
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<double> xs(3 * W), lanes(static_cast<std::size_t>(M * W)), s(static_cast<std::size_t>(M));
  for (int k = 0; k < 100; ++k) {
    const double t = std::abs(u(rng));
    for (double& x : xs) x = u(rng);
    fn.lanes(t, xs.data(), lanes.data());
    for (int i = 0; i < W; ++i) {
      const double x[3] = {xs[i], xs[W + i], xs[2 * W + i]};
      fn.scalar(t, x, s.data());
      for (int m = 0; m < M; ++m) {
        const Expression& e = *slot[static_cast<std::size_t>(m)];
        const bool transcendental = e.text().find("sin") != std::string::npos || e.text().find("cos") != std::string::npos;
        EXPECT_EQ(ulps(s[m], e(t, x)), 0u) << "slot " << m << " " << e.text();
        const double lane = lanes[static_cast<std::size_t>(m * W + i)];
        if (transcendental)  // SLEEF's ≤ 1 ulp, magnified by the sums around it (values ~10)
          EXPECT_LE(std::abs(lane - s[m]), 1e-13) << "slot " << m << " lane " << i << " " << e.text();
        else
          EXPECT_EQ(ulps(lane, s[m]), 0u) << "slot " << m << " lane " << i << " " << e.text();
      }
    }
  }
}

// Comparisons, &&, ||, ?: compiled: every expression of logic_expressions() in one module (one
// compiler run), each as its double and its lane instance, against muparser at logic_points()
// spread over the lanes (so that neighbouring lanes take different branches, and a branch not
// taken yields NaN or inf in some lanes). All are IEEE operations and selects: equal to the bit.
TEST_F(Compiled, LogicIsMuparsersToTheBitOnDoublesAndLanes) {
  const std::vector<std::string>& texts = logic_expressions();
  std::vector<Expression> exprs;
  for (const auto& t : texts) exprs.emplace_back(t, 2);
  const Expression one("1", 2), zero("0", 2);
  std::string src = expr::chain_source(2, *one.syntax_tree(), *one.syntax_tree(), *zero.syntax_tree());
  src += "namespace uchosma_generated {\n";
  std::string scalar = "extern \"C\" double probe_scalar(int k, double t, const double* x) {\n"
                       "  using O = uchosma::expr_ops::Ops<double>;\n  switch (k) {\n";
  std::string lanes = "extern \"C\" void probe_lanes(int k, const double* t, const double* x, double* out) {\n"
                      "  using V = uchosma::sim_detail::lanes::Vec;\n  using O = uchosma::expr_ops::Ops<V>;\n"
                      "  constexpr int W = uchosma::sim_detail::lanes::W;\n"
                      "  const V tv = V::load_unaligned(t);\n"
                      "  const V xv[2] = {V::load_unaligned(x), V::load_unaligned(x + W)};\n"
                      "  V r(0.0);\n  switch (k) {\n";
  for (std::size_t k = 0; k < exprs.size(); ++k) {
    ASSERT_NE(exprs[k].syntax_tree(), nullptr) << texts[k] << ": " << exprs[k].not_compiled_reason();
    const std::string name = "e" + std::to_string(k);
    src += expr::generate_function(*exprs[k].syntax_tree(), name);
    scalar += "    case " + std::to_string(k) + ": return " + name + "<double, O>(t, x);\n";
    lanes += "    case " + std::to_string(k) + ": r = " + name + "<V, O>(tv, xv); break;\n";
  }
  src += "}  // namespace uchosma_generated\nusing namespace uchosma_generated;\n";
  src += scalar + "  }\n  return 0;\n}\n" + lanes + "  }\n  r.store_unaligned(out);\n}\n";
  const expr::ModuleOutcome m = expr::load_module(src);
  ASSERT_NE(m.handle, nullptr) << m.why;
  using Scalar = double (*)(int, double, const double*);
  using Lanes = void (*)(int, const double*, const double*, double*);
  using Int = int (*)();
  const auto fs = reinterpret_cast<Scalar>(::dlsym(m.handle, "probe_scalar"));
  const auto fl = reinterpret_cast<Lanes>(::dlsym(m.handle, "probe_lanes"));
  const auto width = reinterpret_cast<Int>(::dlsym(m.handle, "uchosma_module_width"));
  ASSERT_TRUE(fs && fl && width);
  const int W = width();
  const auto pts = logic_points();
  std::vector<double> tl(static_cast<std::size_t>(W)), xl(2 * static_cast<std::size_t>(W)),
      out(static_cast<std::size_t>(W));
  for (std::size_t k = 0; k < exprs.size(); ++k)
    for (std::size_t b = 0; b < pts.size(); b += static_cast<std::size_t>(W)) {
      for (int i = 0; i < W; ++i) {
        const auto& p = pts[(b + static_cast<std::size_t>(i)) % pts.size()];
        tl[static_cast<std::size_t>(i)] = p[0];
        xl[static_cast<std::size_t>(i)] = p[1];
        xl[static_cast<std::size_t>(W + i)] = p[2];
      }
      fl(static_cast<int>(k), tl.data(), xl.data(), out.data());
      for (int i = 0; i < W; ++i) {
        const auto& p = pts[(b + static_cast<std::size_t>(i)) % pts.size()];
        const double x[2] = {p[1], p[2]};
        const double ref = exprs[k](p[0], x), s = fs(static_cast<int>(k), p[0], x);
        const std::string at = texts[k] + " at " + std::to_string(p[0]) + "," + std::to_string(p[1]) + "," +
                               std::to_string(p[2]);
        EXPECT_EQ(ulps(s, ref), 0u) << at << ": " << s << " vs " << ref;
        EXPECT_EQ(ulps(out[static_cast<std::size_t>(i)], ref), 0u) << at << " lane " << i << ": "
                                                                  << out[static_cast<std::size_t>(i)] << " vs " << ref;
      }
    }
}

// ---- the cache

std::string probe_source(const std::string& tag) {
  return "// cache probe " + tag + "\nextern \"C\" int uchosma_probe() { return 7; }\n";
}

TEST(ExprCache, ADirectoryOthersMayWriteOrAnotherUserOwnsIsRefused) {
  TempDir tmp("cache-perm");
  const fs::path dir = tmp.path() / "c";
  fs::create_directory(dir);
  ScopedEnv env("UCHOSMA_CACHE_DIR", dir.string());
  ::chmod(dir.c_str(), 0777);
  expr::ModuleOutcome m = expr::load_module(probe_source("perm-777"), false);
  EXPECT_EQ(m.handle, nullptr);
  EXPECT_NE(m.why.find("writable by group or others"), std::string::npos) << m.why;
  ::chmod(dir.c_str(), 0720);
  m = expr::load_module(probe_source("perm-720"), false);
  EXPECT_NE(m.why.find("writable by group or others"), std::string::npos) << m.why;
  EXPECT_TRUE(fs::is_empty(dir)) << "nothing is written to a refused directory";
  // a symbolic link to a private directory is refused too (it is not the directory itself)
  ::chmod(dir.c_str(), 0700);
  const fs::path link = tmp.path() / "link";
  fs::create_directory_symlink(dir, link);
  {
    ScopedEnv env2("UCHOSMA_CACHE_DIR", link.string());
    m = expr::load_module(probe_source("perm-link"), false);
    EXPECT_NE(m.why.find("is not a directory"), std::string::npos) << m.why;
  }
  if (::geteuid() == 0) {  // only root can give a directory to another user
    ASSERT_EQ(::chown(dir.c_str(), 65534, 65534), 0);
    m = expr::load_module(probe_source("perm-owner"), false);
    EXPECT_NE(m.why.find("belongs to another user"), std::string::npos) << m.why;
    ASSERT_EQ(::chown(dir.c_str(), 0, 0), 0);
  }
  // a missing directory is created 0700
  const fs::path fresh = tmp.path() / "fresh";
  ScopedEnv env3("UCHOSMA_CACHE_DIR", fresh.string());
  m = expr::load_module(probe_source("perm-fresh"), false);
  EXPECT_NE(m.handle, nullptr) << m.why;
  struct stat st {};
  ASSERT_EQ(::lstat(fresh.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);
}

TEST(ExprCache, AChainPlantFallsBackToMuparserWhenTheCacheIsRefused) {
  TempDir tmp("cache-plant");
  ::chmod(tmp.path().c_str(), 0777);
  ScopedEnv env("UCHOSMA_CACHE_DIR", tmp.path().string());
  // an expression no other test compiles, so this process has not loaded it already
  const ChainPlant p(2, Expression("-x1 - 0.125*x2", 2), Expression("1", 2), Expression("0.375", 2));
  EXPECT_EQ(p.lane_plant().kind, LanePlant::Kind::none);
  ::chmod(tmp.path().c_str(), 0700);
}

TEST(ExprCache, ACorruptedEntryIsDetectedAndRebuilt) {
  TempDir tmp("cache-corrupt");
  ScopedEnv env("UCHOSMA_CACHE_DIR", tmp.path().string());
  const std::string src = probe_source("corrupt");
  expr::ModuleOutcome m = expr::load_module(src, false);
  ASSERT_NE(m.handle, nullptr) << m.why;
  EXPECT_EQ(m.cache, expr::CacheResult::built);
  m = expr::load_module(src, false);
  EXPECT_EQ(m.cache, expr::CacheResult::hit);
  const std::string so = m.path, sum = so.substr(0, so.size() - 3) + ".sum";
  for (const std::string& victim : {so, sum}) {
    {
      std::fstream f(victim, std::ios::in | std::ios::out | std::ios::binary);
      ASSERT_TRUE(f) << victim;
      f.seekp(std::max<std::streamoff>(0, static_cast<std::streamoff>(fs::file_size(victim)) / 2));
      f.put('\x5a');
      f.put('\xa5');
    }
    m = expr::load_module(src, false);
    EXPECT_NE(m.handle, nullptr) << m.why;
    EXPECT_EQ(m.cache, expr::CacheResult::rebuilt) << victim;
    EXPECT_EQ(expr::load_module(src, false).cache, expr::CacheResult::hit) << victim;
  }
  // no temporary files are left behind
  for (const auto& entry : fs::directory_iterator(tmp.path()))
    EXPECT_NE(entry.path().filename().string().rfind("tmp-", 0), 0u) << entry.path();
}

TEST(ExprCache, NoCompilerOrAFailedCompilationIsAReasonNotACrash) {
  TempDir tmp("cache-nocc");
  ScopedEnv env("UCHOSMA_CACHE_DIR", tmp.path().string());
  {
    ScopedEnv cxx("UCHOSMA_CXX", "/nonexistent/g++");
    const expr::ModuleOutcome m = expr::load_module(probe_source("nocc"), false);
    EXPECT_EQ(m.handle, nullptr);
    EXPECT_NE(m.why.find("no C++ compiler found"), std::string::npos) << m.why;
  }
  const expr::ModuleOutcome m = expr::load_module("this is not C++\n", false);
  EXPECT_EQ(m.handle, nullptr);
  EXPECT_NE(m.why.find("failed (exit 1)"), std::string::npos) << m.why;
  EXPECT_TRUE(fs::is_empty(tmp.path())) << "a failed compilation leaves nothing in the cache";
}

TEST(ExprCache, CompilationCanBeForcedOff) {
  ScopedEnv off("UCHOSMA_EXPR_COMPILE", "off");
  EXPECT_FALSE(expr::compilation_enabled());
  const Expression f("-x1", 2), g("1", 2), d("0", 2);
  const expr::ChainOutcome c = expr::compile_chain(2, f, g, d);
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.why, "UCHOSMA_EXPR_COMPILE=off");
  EXPECT_EQ(ChainPlant(2, f, g, d).lane_plant().kind, LanePlant::Kind::none);
  // A state_space plant stays on muparser too (the scalar engine).
  StateSpaceInput in;
  in.states = {"p", "v"};
  in.f = {"v", "-p"};
  in.g = {"0", "1"};
  in.output = "p";
  EXPECT_EQ(StateSpacePlant(in.states, state_space_normal_form(in)).lane_plant().kind, LanePlant::Kind::none);
}

// ---- input that tries to reach the generated source

// Each is refused by the expression layer with the problem file, the key and the reason, before
// anything is generated: the cache directory stays empty.
TEST(ExprSecurity, InjectionAttemptsAreRejectedBeforeAnythingIsCompiled) {
  TempDir tmp("cache-inject");
  ScopedEnv env("UCHOSMA_CACHE_DIR", tmp.path().string());
  const std::string head = "name = \"inject\"\n[plant]\nkind = \"chain\"\norder = 2\ng = \"1\"\nf = ";
  const std::string tail = R"(
[disturbance]
d = "0"
Delta = 1.0
[controller]
kind = "uchosma"
alpha = 0.75
k = [6.0, 6.0]
chi = [3.0, 3.0]
lambda = [8.0, 30.0]
mu = [1.0, 1.0]
[scenario]
ic_box = [[-1.0, 1.0], [-1.0, 1.0]]
grid = [2, 2]
horizon = 1.0
[simulation]
method = "euler"
step = 1e-3
)";
  for (const std::string f :
       {R"('x1); system("id"')", R"('__builtin_trap()')", R"('#include <cstdlib>')", R"('"x1"')",
        R"('x1; x2')", R"('{x1}')", R"('x1 \\ 2')", R"('x1 + abc')", R"('asm("int3")')",
        R"('x1 /* c */')", R"('x1 // c')", R"('O::c(1)')", R"('x[5]')", R"('v0')"}) {
    SCOPED_TRACE(f);
    try {
      (void)parse_problem(head + f + tail, "inject.toml");
      ADD_FAILURE() << "accepted";
    } catch (const std::exception& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("inject.toml"), std::string::npos) << what;
      EXPECT_NE(what.find("plant.f"), std::string::npos) << what;
    }
  }
  EXPECT_TRUE(fs::is_empty(tmp.path()));
}

}  // namespace
}  // namespace uchosma
