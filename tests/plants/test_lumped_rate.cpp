// The lumped disturbance's rate dF/dt = ∂F/∂t + ∇F · x' (plants/lumped_rate.hpp) against hand
// derivations: the symbolic gradient of F = f + g d, and each plant kind's form or why it has none.
#include <gtest/gtest.h>

#include <cmath>

#include "uchosma/plants/lumped_rate.hpp"
#include "uchosma/plants/registry.hpp"

namespace uchosma {
namespace {

// f = x1 x2, g = 2, d = x1 sin t:  F = x1 x2 + 2 x1 sin t,
//   ∂F/∂t = 2 x1 cos t,  ∂F/∂x1 = x2 + 2 sin t,  ∂F/∂x2 = x1.
TEST(LumpedRate, GradientOfFPlusGDByHand) {
  const LumpedRateForm f =
      lumped_rate_form(Expression("x1*x2", 2), Expression("2", 2), Expression("x1*sin(t)", 2), 2);
  ASSERT_FALSE(f.dt_zero);
  ASSERT_EQ(f.active.size(), 2u);
  EXPECT_FALSE(f.time_only());
  const double t = 0.7, x[2] = {1.3, -0.4}, dx[2] = {0.25, 3.0};
  const double expected = 2 * x[0] * std::cos(t) + (x[1] + 2 * std::sin(t)) * dx[0] + x[0] * dx[1];
  EXPECT_NEAR(f(t, x, dx), expected, 1e-14);
}

// F = d = 2 + 4 sin(t/2) + 0.6 sin(10 t) (problems/robot_arm.toml): dF/dt = 2 cos(t/2) + 6 cos(10 t),
// a function of t alone.
TEST(LumpedRate, TimeOnlyDisturbance) {
  const LumpedRateForm f = lumped_rate_form(Expression(), Expression("1", 2),
                                            Expression("2 + 4*sin(t/2) + 0.6*sin(10*t)", 2), 2);
  EXPECT_TRUE(f.time_only());
  const double x[2] = {5.0, -7.0}, dx[2] = {100.0, 1e3};
  for (double t : {0.0, 0.3, 2.0, 11.0})
    EXPECT_NEAR(f(t, x, dx), 2 * std::cos(t / 2) + 6 * std::cos(10 * t), 1e-13) << t;
}

TEST(LumpedRate, EveryPlantKindHasItsFormOrSaysWhy) {
  PlantSpec chain;
  chain.kind = "chain";
  chain.params = {{"order", 2.0}, {"f", std::string("x1")}, {"g", std::string("1")}};
  chain.disturbance = "sin(t)";
  const auto c = make_plant(chain);
  ASSERT_TRUE(c->has_lumped_rate()) << c->lumped_rate_unavailable();
  // F = x1 + sin t: dF/dt = x1' + cos t = x2 + cos t.
  const double x[2] = {0.5, -1.5}, dx[2] = {-1.5, 9.0};
  double dF = 0.0;
  ASSERT_TRUE(c->lumped_rate(1.1, x, dx, &dF));
  EXPECT_NEAR(dF, x[1] + std::cos(1.1), 1e-14);

  // A function without a symbolic derivative: no form, and the reason names it.
  chain.params["f"] = std::string("min(x1, 1)");
  const auto m = make_plant(chain);
  EXPECT_FALSE(m->has_lumped_rate());
  EXPECT_NE(m->lumped_rate_unavailable().find("min"), std::string::npos) << m->lumped_rate_unavailable();
  EXPECT_FALSE(m->lumped_rate(0.0, x, dx, &dF));
  // Nor has a comparison or ?: (compiled for the lanes, but piecewise): the reason names it.
  for (const auto& [text, op] : {std::pair<std::string, std::string>{"x1 ? 1 : -1", "'?:'"},
                                 {"2*(x1 >= 0.5)", "'>='"}, {"x1 && x2", "'&&'"}}) {
    chain.params["f"] = text;
    const auto q = make_plant(chain);
    EXPECT_FALSE(q->has_lumped_rate()) << text;
    EXPECT_NE(q->lumped_rate_unavailable().find(op + " has no symbolic derivative"), std::string::npos)
        << text << ": " << q->lumped_rate_unavailable();
    EXPECT_FALSE(q->lumped_rate(0.0, x, dx, &dF)) << text;
  }

  PlantSpec arm;
  arm.kind = "robot_arm";
  arm.disturbance = "x2*cos(t)";
  const auto a = make_plant(arm);
  ASSERT_TRUE(a->has_lumped_rate());
  // F = d = x2 cos t: dF/dt = x2' cos t − x2 sin t.
  ASSERT_TRUE(a->lumped_rate(0.4, x, dx, &dF));
  EXPECT_NEAR(dF, dx[1] * std::cos(0.4) - x[1] * std::sin(0.4), 1e-14);
  arm.params = {{"true_m", 3.3}};  // a mismatch: F depends on the chain input v
  EXPECT_FALSE(make_plant(arm)->has_lumped_rate());

  PlantSpec heli;
  heli.kind = "helicopter";
  const auto h = make_plant(heli);
  EXPECT_FALSE(h->has_lumped_rate());
  EXPECT_NE(h->lumped_rate_unavailable().find("chain inputs"), std::string::npos);

  // A state_space plant p' = v, v' = -p + 2 (u + d), y = p, d = p t: F = a + b d = -p + 2 p t,
  // dF/dt = 2 p + (2 t − 1) p' = 2 p + (2 t − 1) v.
  PlantSpec ss;
  ss.kind = "state_space";
  ss.params = {{"states", std::vector<std::string>{"p", "v"}}, {"f", std::vector<std::string>{"v", "-p"}},
               {"g", std::vector<std::string>{"0", "2"}}, {"output", std::string("p")}};
  ss.disturbance = "p*t";
  const auto s = make_plant(ss);
  ASSERT_TRUE(s->has_lumped_rate()) << s->lumped_rate_unavailable();
  const double t = 0.8;
  ASSERT_TRUE(s->lumped_rate(t, x, dx, &dF));
  EXPECT_NEAR(dF, 2 * x[0] + (2 * t - 1) * dx[0], 1e-14);
}

}  // namespace
}  // namespace uchosma
