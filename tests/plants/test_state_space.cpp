// `state_space` plant: relative degree and Lie derivatives against hand derivations and against
// the linear-algebra closed form C A^k B; bad input, each with its own key and reason.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "uchosma/plants/registry.hpp"
#include "uchosma/plants/state_space.hpp"

namespace uchosma {
namespace {

using ::testing::HasSubstr;
using Strings = std::vector<std::string>;

PlantSpec spec(Strings states, Strings f, Strings g, std::string output, std::string d = "0") {
  PlantSpec s;
  s.kind = "state_space";
  s.params = {{"states", std::move(states)}, {"f", std::move(f)}, {"g", std::move(g)},
              {"output", std::move(output)}};
  s.disturbance = std::move(d);
  return s;
}

std::shared_ptr<const StateSpacePlant> build(const PlantSpec& s) {
  auto p = std::dynamic_pointer_cast<const StateSpacePlant>(make_plant(s));
  EXPECT_NE(p, nullptr);
  return p;
}

/// Pendulum driven through a first-order actuator (the example):
/// θ' = ω, ω' = −9.81 sin θ − 0.1 ω + 2 i, i' = −5 i + 4 (u + d).
PlantSpec pendulum(std::string output) {
  return spec({"theta", "omega", "i"}, {"omega", "-9.81*sin(theta) - 0.1*omega + 2*i", "-5*i"},
              {"0", "0", "4"}, std::move(output), "0.3*sin(2*t)");
}

std::vector<std::vector<double>> points(int n, int count = 20) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  std::vector<std::vector<double>> out(static_cast<std::size_t>(count));
  for (auto& x : out)
    for (int i = 0; i < n; ++i) x.push_back(U(rng));
  return out;
}

double rel(double v) { return 1e-12 * (1.0 + std::abs(v)); }

// y = θ: L_g h = L_g L_f h = 0, L_g L_f² h = 2·4 = 8, so r = 3 with
//   L_f h = ω,  L_f² h = −9.81 sin θ − 0.1 ω + 2 i,
//   L_f³ h = −9.81 ω cos θ − 0.1 (−9.81 sin θ − 0.1 ω + 2 i) + 2 (−5 i)
//          = −9.81 ω cos θ + 0.981 sin θ + 0.01 ω − 10.2 i.
TEST(StateSpace, PendulumWithActuatorHasRelativeDegreeThree) {
  const auto p = build(pendulum("theta"));
  ASSERT_EQ(p->relative_degree(), 3);
  EXPECT_EQ(p->state_dim(), 3);
  EXPECT_EQ(p->chain_dim(), 3);
  EXPECT_TRUE(p->physical_initial_conditions());
  EXPECT_EQ(p->state_names(), (Strings{"theta", "omega", "i"}));
  const auto& nf = p->normal_form();
  for (const auto& x : points(3)) {
    const double th = x[0], om = x[1], i = x[2], t = 0.37;
    const double phi3 = -9.81 * std::sin(th) - 0.1 * om + 2 * i;
    const double a = -9.81 * om * std::cos(th) + 0.981 * std::sin(th) + 0.01 * om - 10.2 * i;
    EXPECT_NEAR(nf.phi[0](t, x.data()), th, rel(th));
    EXPECT_NEAR(nf.phi[1](t, x.data()), om, rel(om));
    EXPECT_NEAR(nf.phi[2](t, x.data()), phi3, rel(phi3));
    EXPECT_NEAR(nf.phi[3](t, x.data()), a, rel(a));
    EXPECT_NEAR(nf.b(t, x.data()), 8.0, rel(8.0));
    // F = a + b d
    double F = 0;
    p->lumped_disturbance(t, x.data(), nullptr, &F);
    const double want = a + 8.0 * 0.3 * std::sin(2 * t);
    EXPECT_NEAR(F, want, rel(want));
  }
}

// The disturbance is not differentiated: a piecewise d (comparisons, ?:, &&) is taken, printed
// back over x1..xN and evaluated as the file's text says; only the lumped rate has no form.
TEST(StateSpace, APiecewiseDisturbanceIsTakenWithoutALumpedRate) {
  PlantSpec s = pendulum("theta");
  s.disturbance = "t > 0.5 ? (omega >= 0 && i != 1 ? 0.25 : -1) : 2*(theta < omega < i) - 3";
  const auto p = build(s);
  ASSERT_NE(p, nullptr);
  EXPECT_FALSE(p->has_lumped_rate());
  EXPECT_THAT(p->lumped_rate_unavailable(), HasSubstr("has no symbolic derivative"));
  for (double t : {0.25, 0.75})
    for (const auto& x : {std::vector<double>{0.1, 0.2, 0.3}, {0.3, 0.2, 0.1}, {0.1, 0.2, 1.0}, {0.0, -0.2, 5.0}}) {
      const double th = x[0], om = x[1], i = x[2];
      const double d = t > 0.5 ? (om >= 0 && i != 1 ? 0.25 : -1.0) : 2.0 * ((th < om) < i) - 3.0;
      const double a = -9.81 * om * std::cos(th) + 0.981 * std::sin(th) + 0.01 * om - 10.2 * i;
      EXPECT_DOUBLE_EQ(p->normal_form().d(t, x.data()), d) << t << " " << th << " " << om << " " << i;
      double F = 0;
      p->lumped_disturbance(t, x.data(), nullptr, &F);
      EXPECT_NEAR(F, a + 8.0 * d, rel(a + 8.0 * d));
    }
}

// y = ω: L_g ω = 0, L_g L_f ω = 8: r = 2 < 3 (θ is internal), L_f² ω = the pendulum's L_f³ θ.
TEST(StateSpace, OutputWithInternalDynamics) {
  const auto p = build(pendulum("omega"));
  ASSERT_EQ(p->relative_degree(), 2);
  EXPECT_EQ(p->state_dim(), 3);
  EXPECT_EQ(p->chain_dim(), 2);
  EXPECT_THAT(p->describe(), HasSubstr("internal dynamics of dimension 1"));
  for (const auto& x : points(3)) {
    const double th = x[0], om = x[1], i = x[2];
    const double a = -9.81 * om * std::cos(th) + 0.981 * std::sin(th) + 0.01 * om - 10.2 * i;
    EXPECT_NEAR(p->normal_form().phi[2](0.0, x.data()), a, rel(a));
    EXPECT_NEAR(p->input_gain(0.0, x.data()), 8.0, rel(8.0));
  }
  // y = i: the input enters at once, r = 1, the pendulum is internal.
  EXPECT_EQ(build(pendulum("i"))->relative_degree(), 1);
}

// x' = A x + B u, y = C x: r is the first k with C A^(k−1) B ≠ 0, b = C A^(r−1) B and
// L_f^r h = C A^r x, computed here with Eigen (independent of the symbolic path).
TEST(StateSpace, LinearPlantNormalFormIsCAkB) {
  Eigen::Matrix3d A;
  A << -1, 2, 0, 0, -3, 1, 1, 0.5, -2;
  const Eigen::Vector3d B(0, 0, 1);
  const Strings f{"-x + 2*y", "-3*y + z", "x + 0.5*y - 2*z"}, g{"0", "0", "1"};
  for (const auto& [output, C] :
       {std::pair<std::string, Eigen::RowVector3d>{"x", {1, 0, 0}}, {"2*y - 0.25*x", {-0.25, 2, 0}}}) {
    std::vector<Eigen::RowVector3d> CA{C};  // C A^k, k = 0..3
    for (int k = 1; k <= 3; ++k) CA.push_back(CA.back() * A);
    int r = 0;
    for (int k = 1; k <= 3 && r == 0; ++k)
      if (std::abs(CA[static_cast<std::size_t>(k - 1)] * B) > 1e-14) r = k;
    const auto p = build(spec({"x", "y", "z"}, f, g, output));
    ASSERT_EQ(p->relative_degree(), r) << output;
    const double b = CA[static_cast<std::size_t>(r - 1)] * B;
    for (const auto& xs : points(3, 8)) {
      const Eigen::Vector3d x(xs[0], xs[1], xs[2]);
      EXPECT_NEAR(p->input_gain(0.0, xs.data()), b, rel(b)) << output;
      for (int k = 0; k <= r; ++k) {
        const double want = CA[static_cast<std::size_t>(k)] * x;
        EXPECT_NEAR(p->normal_form().phi[static_cast<std::size_t>(k)](0.0, xs.data()), want, rel(want))
            << output << " k=" << k;
      }
    }
  }
}

// x1' = x2, x2' = −x1 + x1 u, y = x1: r = 2 with b = x1, which vanishes at x1 = 0: the actuator
// map is NaN there and the plant says why and where.
TEST(StateSpace, StateDependentAndSingularInputMap) {
  const auto p = build(spec({"p", "v"}, {"v", "-p"}, {"0", "p"}, "p"));
  ASSERT_EQ(p->relative_degree(), 2);
  const double x[2] = {0.5, 1.0}, v = 2.0;
  double u = 0;
  p->actuator_from_chain(0.0, x, &v, &u);
  EXPECT_NEAR(u, v / 0.5, 1e-15);  // u = b⁻¹ v
  const double x0[2] = {0.0, 1.0};
  p->actuator_from_chain(0.0, x0, &v, &u);
  EXPECT_TRUE(std::isnan(u));
  EXPECT_THAT(p->singular_input_map(1.5, x0), HasSubstr("singular input map"));
  EXPECT_THAT(p->singular_input_map(1.5, x0), HasSubstr("p = 0"));
  EXPECT_EQ(p->singular_input_map(1.5, x), "");
}

// Time-varying f and h: φ2 = ∂h/∂t + L_f h. h = x1 − sin t, x1' = x2 + t: φ2 = −cos t + x2 + t.
TEST(StateSpace, TimeDerivativesEnterTheChain) {
  const auto p = build(spec({"x1", "x2"}, {"x2 + t", "0"}, {"0", "1"}, "x1 - sin(t)"));
  ASSERT_EQ(p->relative_degree(), 2);
  const double x[2] = {0.3, -0.7}, t = 0.9;
  double e[2];
  p->chain_from_state(t, x, e);
  EXPECT_NEAR(e[0], 0.3 - std::sin(t), 1e-15);
  EXPECT_NEAR(e[1], -std::cos(t) - 0.7 + t, 1e-15);
  // a = ∂φ2/∂t + L_f φ2 = sin t + 1
  EXPECT_NEAR(p->normal_form().phi[2](t, x), std::sin(t) + 1.0, 1e-15);
}

// The chain coordinates of a physical state come back from state_from_chain (Gauss–Newton).
TEST(StateSpace, StateFromChainInvertsTheChainMap) {
  const auto p = build(pendulum("theta"));
  for (const auto& x : points(3, 5)) {
    double e[3], x2[3], e2[3];
    p->chain_from_state(0.2, x.data(), e);
    p->state_from_chain(0.2, e, x2);
    p->chain_from_state(0.2, x2, e2);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(e2[k], e[k], 1e-10);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(x2[k], x[static_cast<std::size_t>(k)], 1e-9);  // r = N: unique
  }
}

// ---- bad input --------------------------------------------------------------------------------
struct Bad {
  const char* name;
  PlantSpec spec;
  const char* section;
  const char* key;
  const char* fragment;
};

std::vector<Bad> bad_cases() {
  const Strings st{"a", "b"}, f{"b", "-a"}, g{"0", "1"};
  return {
      {"duplicate_state", spec({"a", "a"}, f, g, "a"), "plant", "states", "listed twice"},
      {"reserved_state", spec({"a", "sin"}, f, g, "a"), "plant", "states", "reserved"},
      {"not_a_name", spec({"a", "2b"}, f, g, "a"), "plant", "states", "not a name"},
      {"f_too_short", spec(st, {"b"}, g, "a"), "plant", "f", "expected 2 expressions (one per state), got 1"},
      {"g_too_long", spec(st, f, {"0", "1", "2"}, "a"), "plant", "g", "expected 2 expressions (one per state), got 3"},
      {"unknown_name", spec(st, {"b", "-a + q"}, g, "a"), "plant", "f", "unknown name 'q'"},
      {"unknown_name_output", spec(st, f, g, "x1"), "plant", "output", "unknown name 'x1'"},
      {"system_call", spec(st, {"system(1)", "-a"}, g, "a"), "plant", "f", "function 'system' at position 0 is not in the whitelist"},
      {"semicolon", spec(st, f, {"0", "1; 2"}, "a"), "plant", "g", "unsupported token ';'"},
      {"quote", spec(st, f, g, "\"a\""), "plant", "output", "unsupported token '\"'"},
      {"deep_nesting", spec(st, f, g, std::string(150, '(') + "a" + std::string(150, ')')), "plant", "output",
       "nesting deeper than 100"},
      {"not_differentiable", spec(st, {"b", "min(a, b)"}, g, "a"), "plant", "f", "has no symbolic derivative"},
      {"not_differentiable_cond", spec(st, {"b", "a ? -a : b"}, g, "a"), "plant", "f",
       "operator '?:' has no symbolic derivative"},
      {"not_differentiable_compare", spec(st, f, {"0", "1 + (a < b)"}, "a"), "plant", "g",
       "operator '<' has no symbolic derivative"},
      {"not_differentiable_output", spec(st, f, g, "a || b"), "plant", "output",
       "operator '||' has no symbolic derivative"},
      {"unbalanced_cond", spec(st, {"b", "a ? b"}, g, "a"), "plant", "f", "'?' at position 2 has no matching ':'"},
      {"empty", spec(st, {"b", " "}, g, "a"), "plant", "f", "empty expression"},
      {"no_relative_degree", spec({"a", "b", "c"}, {"b", "0", "-c"}, {"0", "1", "0"}, "c"), "plant", "output",
       "relative degree is undefined"},
      {"zero_input", spec(st, f, {"0", "0"}, "a"), "plant", "output", "relative degree is undefined"},
      {"bad_disturbance", spec(st, f, g, "a", "exec(a)"), "disturbance", "d", "not in the whitelist"},
  };
}

TEST(StateSpaceBadInput, EachHasItsKeyAndReason) {
  for (const Bad& c : bad_cases()) {
    try {
      (void)make_plant(c.spec);
      ADD_FAILURE() << c.name << ": no error";
    } catch (const PlantSpecError& e) {
      EXPECT_EQ(e.section(), c.section) << c.name << ": " << e.what();
      EXPECT_EQ(e.key(), c.key) << c.name << ": " << e.what();
      EXPECT_THAT(e.what(), HasSubstr(c.fragment)) << c.name;
    }
  }
}

TEST(StateSpaceBadInput, ReferenceNeedsRPlusOneEntries) {
  PlantSpec s = pendulum("theta");  // r = 3: [r, r', r'', r''']
  s.reference = {"sin(t)", "cos(t)", "-sin(t)"};
  try {
    (void)make_plant(s);
    ADD_FAILURE() << "no error";
  } catch (const PlantSpecError& e) {
    EXPECT_EQ(e.section(), "reference");
    EXPECT_THAT(e.what(), HasSubstr("expected 4 expressions"));
  }
  s.reference.push_back("-cos(t)");
  const auto p = make_plant(s);
  const double x[3] = {0.5, 0.0, 0.0};
  double e[3];
  p->chain_from_state(1.0, x, e);
  EXPECT_NEAR(e[0], 0.5 - std::sin(1.0), 1e-15);
  EXPECT_NEAR(e[1], -std::cos(1.0), 1e-15);
}


// GiNaC orders a sum's terms by hashes that change with every construction (and process); the
// derived functions are put in an order of their own, so every construction gives the same
// texts (the same rounding, and the same cache key for the compiled module, expr/codegen.hpp).
TEST(StateSpace, TheDerivedFunctionsAreTheSameTextsOnEveryConstruction) {
  StateSpaceInput in;
  in.states = {"theta", "omega", "i"};
  in.f = {"omega", "-9.81*sin(theta) - 0.1*omega + 2*i + 0.3*omega*i", "-5*i - 0.2*omega*theta"};
  in.g = {"0", "0", "4 + theta^2"};
  in.output = "theta + 0.1*omega";
  in.disturbance = "0.3*sin(2*t)";
  auto texts = [&] {
    const StateSpaceNormalForm nf = state_space_normal_form(in);
    std::vector<std::string> out{nf.b.text()};
    for (const Expression& e : nf.phi) out.push_back(e.text());
    for (const Expression& e : nf.dphi_dt) out.push_back(e.text());
    for (const auto& row : nf.dphi_dx)
      for (const Expression& e : row) out.push_back(e.text());
    return out;
  };
  const std::vector<std::string> first = texts();
  ASSERT_EQ(first.size(), 1u + 3u + 2u + 2u * 3u);  // r = 2: φ1..φ3, b, 2 ∂t and 2×3 ∂x
  for (int k = 0; k < 8; ++k) EXPECT_EQ(texts(), first) << "construction " << k + 2;
}

}  // namespace
}  // namespace uchosma
