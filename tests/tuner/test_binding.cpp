// What binds at tuned gains (binding.hpp): parameters within 1 % of a bound of the tiny problem's
// box, and constraints within 1 % of their limit, against hand-computed values.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tuner_test_util.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma_tuner/binding.hpp"
#include "uchosma_tuner/tuner.hpp"

namespace uchosma::tuner {
namespace {

using ::testing::HasSubstr;
using testing::tiny_problem;

struct Tiny {
  Problem problem = tiny_problem();
  SearchSpace space = SearchSpace::from_problem(problem);
  SettlingObjective objective{problem, space, problem.scenario.initial_conditions(),
                              sim_options_from_problem(problem), 1};

  void refresh() {
    space = SearchSpace::from_problem(problem);
    objective = SettlingObjective{problem, space, problem.scenario.initial_conditions(),
                                  sim_options_from_problem(problem), 1};
  }
  int index(const std::string& name) const {
    for (std::size_t i = 0; i < space.coordinates().size(); ++i)
      if (space.coordinates()[i].name == name) return static_cast<int>(i);
    return -1;
  }
};

const Binding* find(const std::vector<Binding>& v, const std::string& name) {
  for (const auto& b : v)
    if (b.name == name) return &b;
  return nullptr;
}

TEST(WhatBinds, ParametersWithinOnePercentOfABound) {
  Tiny t;  // bounds: k [0.5, 30], eta [0.05, 0.99], alpha [0.5, 0.9], lambda [0.5, 40] raised
  std::vector<double> theta = t.space.start_theta();
  theta[t.index("k[1]")] = 30.0;        // on the upper bound
  theta[t.index("k[2]")] = 29.75;       // 30 / 29.75 = 1.0084: within 1 %
  theta[t.index("eta[1]")] = 0.3;       // inside
  theta[t.index("eta[2]")] = 0.05 * 1.02;  // 2 % above the lower bound: not binding
  theta[t.index("alpha")] = 0.5 + 0.003;   // linear: 0.003 < 1 % of the width 0.4
  const int l1 = t.index("lambda[1]");
  theta[l1] = t.space.coordinates()[l1].lo;  // Theorem 1's raised lower bound
  theta[t.index("lambda[2]")] = 10.0;
  ScanResult full;
  full.peak_u = 1.0;
  const std::vector<Binding> b = what_binds(t.problem, t.space, t.objective, theta, full);

  const Binding* k1 = find(b, "k[1]");
  ASSERT_NE(k1, nullptr);
  EXPECT_EQ(k1->kind, Binding::Kind::upper_bound);
  EXPECT_EQ(k1->limit, 30.0);
  EXPECT_THAT(k1->text, HasSubstr("k[1] = 30 is at its upper bound 30; widen tuning.bounds.k"));
  ASSERT_NE(find(b, "k[2]"), nullptr);
  EXPECT_EQ(find(b, "eta[1]"), nullptr);
  EXPECT_EQ(find(b, "eta[2]"), nullptr);
  const Binding* a = find(b, "alpha");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->kind, Binding::Kind::lower_bound);
  const Binding* lam = find(b, "lambda[1]");
  ASSERT_NE(lam, nullptr);
  EXPECT_THAT(lam->text, HasSubstr("super-twisting condition binds"));
  EXPECT_NEAR(lam->limit, 1.001 * 2.0 * std::sqrt(0.5), 1e-12);
  EXPECT_EQ(find(b, "lambda[2]"), nullptr);
  EXPECT_EQ(find(b, "u_max"), nullptr);  // peak 1 of u_max 60
}

TEST(WhatBinds, ConstraintsWithinOnePercentOfTheirLimit) {
  Tiny t;
  // The start gains k = (2, 3), eta = (0.5, 0.5), Delta0 = 1: a_1 = 2 + 1 = 3, a_2 = 3 + 1.5 = 4.5,
  // s^2 + 4.5 s + 3 has real roots, the slowest at -(2.25 - sqrt(2.25^2 - 3)).
  const double margin = 2.25 - std::sqrt(2.25 * 2.25 - 3.0);  // 0.81386
  t.problem.tuning.hurwitz_margin = 0.995 * margin;
  t.refresh();
  std::vector<double> theta = t.space.start_theta();
  ScanResult full;
  full.peak_u = 0.995 * t.problem.tuning.u_max;
  std::vector<Binding> b = what_binds(t.problem, t.space, t.objective, theta, full);
  const Binding* h = find(b, "hurwitz");
  ASSERT_NE(h, nullptr);
  EXPECT_NEAR(h->value, margin, 1e-9);
  EXPECT_EQ(h->limit, 0.995 * margin);
  const Binding* u = find(b, "u_max");
  ASSERT_NE(u, nullptr);
  EXPECT_THAT(u->text, HasSubstr("the actuator bound limits the settling time"));
  EXPECT_EQ(find(b, "gain_dominance[1]"), nullptr);  // eta_1 Delta0^(1-alpha_1) = 0.5

  // Away from the limits nothing binds: margin 20 % above the requirement, peak 2 % below u_max.
  t.problem.tuning.hurwitz_margin = margin / 1.2;
  t.refresh();
  full.peak_u = 0.98 * t.problem.tuning.u_max;
  b = what_binds(t.problem, t.space, t.objective, theta, full);
  EXPECT_EQ(find(b, "hurwitz"), nullptr);
  EXPECT_EQ(find(b, "u_max"), nullptr);

  // eta_1 on its upper bound 0.99 with Delta0 = 1: k_1 > chi_1 becomes 0.99 against 0.999.
  theta[t.index("eta[1]")] = 0.99;
  b = what_binds(t.problem, t.space, t.objective, theta, full);
  const Binding* g = find(b, "gain_dominance[1]");
  ASSERT_NE(g, nullptr);
  EXPECT_NEAR(g->value, 0.99, 1e-12);
  EXPECT_NEAR(g->limit, 0.999, 1e-12);
  EXPECT_NE(find(b, "eta[1]"), nullptr);
}

TEST(WhatBinds, TotalVariationPerSecondWithinOnePercentOfTheBound) {
  Tiny t;
  t.problem.tuning.max_total_variation = 10.0;  // per second of simulated time
  t.refresh();
  const std::vector<double> theta = t.space.start_theta();
  ScanResult full;
  full.max_total_variation_rate = 9.95;  // 0.5 % below
  std::vector<Binding> b = what_binds(t.problem, t.space, t.objective, theta, full);
  const Binding* tv = find(b, "total_variation");
  ASSERT_NE(tv, nullptr);
  EXPECT_EQ(tv->value, 9.95);
  EXPECT_EQ(tv->limit, 10.0);
  EXPECT_THAT(tv->text, HasSubstr("per s"));
  full.max_total_variation_rate = 9.8;  // 2 % below: room left
  b = what_binds(t.problem, t.space, t.objective, theta, full);
  EXPECT_EQ(find(b, "total_variation"), nullptr);
}

}  // namespace
}  // namespace uchosma::tuner
