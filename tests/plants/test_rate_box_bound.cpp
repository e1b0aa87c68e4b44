// Interval enclosures of syntax trees (expr/interval.hpp) and the bound of |dF/dt| over a box
// (lumped_rate_box_bound, plants/lumped_rate.hpp): exact enclosures where every variable occurs
// once, closed-form suprema, and the invariant that the bound covers the rate the plant itself
// evaluates (Plant::rhs, Plant::lumped_rate: muparser, independent of the interval code) at
// sampled points of the box.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "../delta_box_problem.hpp"
#include "uchosma/expr/expression.hpp"
#include "uchosma/expr/interval.hpp"
#include "uchosma/plants/registry.hpp"
#include "uchosma/problem/problem_file.hpp"

namespace uchosma {
namespace {

using expr::Interval;

std::optional<Interval> enclose(const std::string& text, const std::vector<Interval>& box, std::string* why = nullptr) {
  const Expression e(text, static_cast<int>(box.size()) - 1);
  EXPECT_NE(e.syntax_tree(), nullptr) << text;
  return expr::evaluate_interval(*e.syntax_tree(), box, why);
}

// Over t in [0, 1], x1 in [-1, 2], x2 in [0.5, 3]: enclosures that are exact (each variable once,
// monotone pieces), up to the outward rounding.
TEST(IntervalEnclosure, ExactWhereEveryVariableOccursOnce) {
  const std::vector<Interval> box{{0.0, 1.0}, {-1.0, 2.0}, {0.5, 3.0}};
  struct Case {
    const char* text;
    double lo, hi;
  } cases[] = {{"x1^2", 0.0, 4.0},          {"x1 + 2*x2", 0.0, 8.0},     {"-x1", -2.0, 1.0},
               {"1/x2", 1.0 / 3.0, 2.0},     {"exp(x1)", std::exp(-1.0), std::exp(2.0)},
               {"sqrt(x2)", std::sqrt(0.5), std::sqrt(3.0)}, {"abs(x1)", 0.0, 2.0},
               {"sin(10*t)", -1.0, 1.0},    {"cos(x1)", std::cos(2.0), 1.0},  {"tanh(x1)", std::tanh(-1.0), std::tanh(2.0)},
               {"sign(x1)", -1.0, 1.0},     {"min(x1, x2)", -1.0, 2.0},  {"x2^0.5", std::sqrt(0.5), std::sqrt(3.0)}};
  for (const Case& c : cases) {
    const std::optional<Interval> r = enclose(c.text, box);
    ASSERT_TRUE(r) << c.text;
    EXPECT_LE(r->lo, c.lo) << c.text;
    EXPECT_GE(r->hi, c.hi) << c.text;
    EXPECT_NEAR(r->lo, c.lo, 1e-14 * (1 + std::abs(c.lo))) << c.text;
    EXPECT_NEAR(r->hi, c.hi, 1e-14 * (1 + std::abs(c.hi))) << c.text;
  }
}

// The defining property on expressions where variables repeat: every value at a point of the box
// (Expression, muparser) lies in the enclosure.
TEST(IntervalEnclosure, ContainsEveryValueOfTheBox) {
  const std::vector<Interval> box{{0.0, 10.0}, {-1.5, 0.7}, {0.2, 2.5}};
  const char* texts[] = {"x1*x2 - x1^3 + sin(t)*x2", "tanh(x2/0.5)*x1 - 0.3*x1^2", "exp(-x2)*cos(3*t + x1)",
                         "x2/(1 + x1^2)", "log(x2) + atan(x1*t)", "(x1 - x2)^2 - x1*x2", "pow(x2, x1)",
                         "max(x1, -x2) * min(t, 2)", "sqrt(x2 + x1^2) - cosh(x1)"};
  std::mt19937_64 rng(7);
  for (const char* text : texts) {
    const std::optional<Interval> r = enclose(text, box);
    ASSERT_TRUE(r) << text;
    const Expression e(text, 2);
    for (int k = 0; k < 2000; ++k) {
      const double t = std::uniform_real_distribution<>(box[0].lo, box[0].hi)(rng);
      const double x[2] = {std::uniform_real_distribution<>(box[1].lo, box[1].hi)(rng),
                           std::uniform_real_distribution<>(box[2].lo, box[2].hi)(rng)};
      const double v = e(t, x);
      EXPECT_GE(v, r->lo) << text;
      EXPECT_LE(v, r->hi) << text;
    }
  }
}

TEST(IntervalEnclosure, NoFiniteEnclosureSaysWhy) {
  const std::vector<Interval> box{{0.0, 1.0}, {-1.0, 2.0}};
  for (const auto& [text, fragment] : std::vector<std::pair<std::string, std::string>>{
           {"1/x1", "contains 0"},
           {"log(x1)", "reaches 0 or below"},
           {"sqrt(x1)", "below 0"},
           {"asin(x1)", "domain"},
           {"tan(2*x1)", "pole"},
           {"x1^0.5", "non-integer exponent"}}) {
    std::string why;
    EXPECT_FALSE(enclose(text, box, &why)) << text;
    EXPECT_NE(why.find(fragment), std::string::npos) << text << ": " << why;
  }
}

Problem chain_problem(const std::string& f, const std::string& d, const std::string& box, double u_max,
                      const std::string& delta = "10.0") {
  return testing::delta_box_problem(f, d, box, u_max, delta, 10.0);
}

RateBox box_of(const Problem& p) {
  RateBox b;
  b.x = p.disturbance.Delta_box;
  b.t_hi = p.scenario.horizon;
  b.u_max = p.disturbance.Delta_u_max;
  return b;
}

// F = −x1 + sin t, dF/dt = −x2 + cos t: over |x2| ≤ 2, t ∈ [0, 10] the sup is 3 (x2 = −2, t = 0),
// and each variable occurs once, so the bound is 3 up to rounding; u does not enter.
TEST(RateBoxBound, ClosedFormWithoutDependency) {
  const Problem p = chain_problem("-x1", "sin(t)", "[[-1.0, 1.0], [-2.0, 2.0]]", 5.0);
  std::string why;
  const std::optional<RateBoxBound> b = lumped_rate_box_bound(p.plant->lumped_rate_slot(), box_of(p), &why);
  ASSERT_TRUE(b) << why;
  EXPECT_GE(b->bound, 3.0);
  EXPECT_NEAR(b->bound, 3.0, 1e-12);
  EXPECT_LE(b->attained, b->bound);
  EXPECT_GT(b->attained, 2.9);
  // dF/dt uses x2 and t, not x1: the box is split along those two only.
  EXPECT_EQ(b->splits[0], 1);
  EXPECT_GT(b->splits[1], 1);
  EXPECT_GT(b->splits[2], 1);
  EXPECT_LE(b->cells, 4096);
}

// F = 0.5 x2², dF/dt = x2 (0.5 x2² + u) over |x2| ≤ 1, |u| ≤ 2: sup 2.5 at x2 = ±1, u = ±2, a corner,
// where the cell's enclosure is tight despite x2 occurring twice.
TEST(RateBoxBound, ClosedFormWithTheInput) {
  const Problem p = chain_problem("0.5*x2^2", "0", "[[-1.0, 1.0], [-1.0, 1.0]]", 2.0);
  std::string why;
  const std::optional<RateBoxBound> b = lumped_rate_box_bound(p.plant->lumped_rate_slot(), box_of(p), &why);
  ASSERT_TRUE(b) << why;
  EXPECT_GE(b->bound, 2.5);
  EXPECT_NEAR(b->bound, 2.5, 1e-12);
  EXPECT_LE(b->attained, b->bound);
  EXPECT_GT(b->attained, 2.4);
  EXPECT_EQ(std::abs(b->attained_u), 2.0);
}

// problems/mass_spring_friction.toml over |x1|, |x2| ≤ 1.1, |u| ≤ 50 (its header's box): the bound
// covers the plant's own rate at 20 000 sampled points and inputs, is at most the hand bound 61.7
// of the file's comment (which adds worst cases term by term), and is within 5 % of the largest
// sampled value.
TEST(RateBoxBound, CoversThePlantsOwnRateOnMassSpringFriction) {
  Problem p = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/mass_spring_friction.toml");
  RateBox box;
  box.x = {{-1.1, 1.1}, {-1.1, 1.1}};
  box.t_hi = p.scenario.horizon;
  box.u_max = 50.0;
  std::string why;
  const std::optional<RateBoxBound> b = lumped_rate_box_bound(p.plant->lumped_rate_slot(), box, &why);
  ASSERT_TRUE(b) << why;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<> x(-1.1, 1.1), u(-50.0, 50.0), t(0.0, 10.0);
  double sampled = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double xs[2] = {x(rng), x(rng)};
    const double us[1] = {k % 4 == 0 ? 50.0 : (k % 4 == 1 ? -50.0 : u(rng))};
    double dx[2], dF = 0.0;
    const double tk = t(rng);
    p.plant->rhs(tk, xs, us, dx);
    ASSERT_TRUE(p.plant->lumped_rate(tk, xs, dx, &dF));
    sampled = std::max(sampled, std::abs(dF));
    ASSERT_LE(std::abs(dF), b->bound) << "x = (" << xs[0] << ", " << xs[1] << "), u = " << us[0];
  }
  EXPECT_LE(b->bound, 61.7);
  EXPECT_LE(b->bound, 1.05 * sampled) << "sampled sup " << sampled;
  EXPECT_LE(b->attained, b->bound);
}

TEST(RateBoxBound, PlantsWithoutExpressionsSayWhy) {
  const Problem p = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/robot_arm.toml");
  RateBox box;
  box.x = {{-1.0, 1.0}, {-1.0, 1.0}};
  box.t_hi = 1.0;
  box.u_max = 1.0;
  std::string why;
  EXPECT_FALSE(lumped_rate_box_bound(p.plant->lumped_rate_slot(), box, &why));
  EXPECT_NE(why.find("closed form"), std::string::npos) << why;
}

// Delta = "bound" takes the bound as Delta when the file is read (3 for the closed form above).
TEST(RateBoxBound, DeltaBoundIsTheBound) {
  const Problem p = chain_problem("-x1", "sin(t)", "[[-1.0, 1.0], [-2.0, 2.0]]", 5.0, "\"bound\"");
  EXPECT_TRUE(p.disturbance.Delta_bound);
  EXPECT_NEAR(p.disturbance.Delta, 3.0, 1e-12);
  EXPECT_GE(p.disturbance.Delta, 3.0);
}

TEST(RateBoxBound, BadKeysAreReportedWithTheKey) {
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const ProblemError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([] { chain_problem("-x1", "0", "[[-1.0, 1.0]]", 5.0); }).find("expected 2 rows"), std::string::npos);
  EXPECT_NE(message([] { chain_problem("-x1", "0", "[[1.0, -1.0], [0.0, 1.0]]", 5.0); }).find("lo > hi"), std::string::npos);
  EXPECT_NE(message([] { chain_problem("1/x1", "0", "[[-1.0, 1.0], [0.0, 1.0]]", 5.0, "\"bound\""); })
                .find("contains 0"),
            std::string::npos);
  EXPECT_NE(message([] { chain_problem("-x1", "0", "[[-1.0, 1.0], [-1.0, 1.0]]", -1.0); }).find("Delta_u_max"),
            std::string::npos);
}

}  // namespace
}  // namespace uchosma
