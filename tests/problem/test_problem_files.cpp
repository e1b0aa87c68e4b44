// The shipped problem files load, carry the paper's numbers, and the reader's rules (defaults,
// per-loop controller tables, broadcasting, required keys) behave as problems/README.md says.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "uchosma/problem/comparison.hpp"
#include "uchosma/problem/problem_file.hpp"

namespace {

using uchosma::load_problem;
using uchosma::parse_problem;
using uchosma::Problem;
using uchosma::ProblemError;

std::filesystem::path problems_dir() { return UCHOSMA_PROBLEMS_DIR; }

std::vector<double> param(const uchosma::ControllerSpec& s, const std::string& key) {
  auto it = s.params.find(key);
  return it == s.params.end() ? std::vector<double>{} : it->second;
}

class ShippedProblem : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedProblem, LoadsAndIsConsistent) {
  const auto file = problems_dir() / (GetParam() + ".toml");
  Problem p;
  ASSERT_NO_THROW(p = load_problem(file)) << file;
  EXPECT_EQ(p.name, GetParam());
  EXPECT_EQ(p.file, file);
  ASSERT_TRUE(p.plant);
  EXPECT_EQ(p.controllers.size(), p.plant->loops().size());
  EXPECT_GT(p.scenario.horizon, p.simulation.step);
  const auto ics = p.scenario.initial_conditions();
  EXPECT_FALSE(ics.empty());
  for (const auto& x : ics) EXPECT_EQ(x.size(), ics.front().size());
}

INSTANTIATE_TEST_SUITE_P(Problems, ShippedProblem,
                         ::testing::Values("robot_arm", "car", "helicopter", "helicopter_pitch", "double_integrator",
                                           "chain3", "uniform_sta", "mass_spring_friction", "robot_arm_fixed_time",
                                           "pendulum_motor"));

// The state_space problem: relative degree 3 from its physics, initial conditions over its three
// states (the 3 x 3 x 3 grid of physical states, not chain coordinates).
TEST(ShippedProblems, PendulumMotorIsAStateSpacePlant) {
  const Problem p = load_problem(problems_dir() / "pendulum_motor.toml");
  EXPECT_EQ(p.plant->kind(), "state_space");
  EXPECT_TRUE(p.plant->physical_initial_conditions());
  ASSERT_EQ(p.plant->loops().size(), 1u);
  EXPECT_EQ(p.plant->loops()[0].order, 3);
  EXPECT_EQ(p.plant->state_names(), (std::vector<std::string>{"theta", "omega", "i"}));
  const auto ics = p.scenario.initial_conditions();
  ASSERT_EQ(ics.size(), 27u);
  EXPECT_EQ(ics.front(), (std::vector<double>{-0.3, -0.5, -0.5}));
}

TEST(ShippedProblems, EveryTomlFileInProblemsIsListed) {
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(problems_dir())) {
    if (e.path().extension() != ".toml") continue;
    ++count;
    EXPECT_NO_THROW((void)load_problem(e.path())) << e.path();
  }
  EXPECT_GE(count, 6);
}

// |u(0)| of the paper's Sec. 4.1 gains on robot_arm.toml from chain coordinates (e1, e2), as the
// implicit engine applies it at its first step h (docs/theory.md §4, §11), from the formulas:
// u0 = −5⌈s1⌋^{1/3} − 6⌈s2⌋^{1/2}, s_i = e_i + ⌈e_i⌋^{1/α_i} (η = 1, α = (1/3, 1/2)); σ0 = e2,
// v0 = 0, F0 = d(0) = 2; z solves z + hλ1 φ1(z) + h²λ2 φ2(z) = σ0 + h (v0 + F0) (bisection here),
// φ1 = 2⌈z⌋^{1/2} + 4⌈z⌋^{3/2}, φ2 = φ1′φ1 = 2 sign z + 16 z + 24 ⌈z⌋², λ = (4.4, 3);
// v1 = v0 − hλ2 φ2(z); the chain input u0 − λ1 φ1(z) + v1 goes through eq. (28):
// u = J (v + (gl/J) cos x1 + r''), J = 3.5, gl/J = 2.8, x1 = e1 + r(0) = e1, r''(0) = 2.
double paper_arm_u_at_start(double e1, double e2, double h) {
  auto sp = [](double x, double p) { return x == 0.0 ? 0.0 : std::copysign(std::pow(std::abs(x), p), x); };
  const double u0 = -5.0 * sp(e1 + sp(e1, 3.0), 1.0 / 3.0) - 6.0 * sp(e2 + sp(e2, 2.0), 0.5);
  auto phi1 = [&](double z) { return 2.0 * sp(z, 0.5) + 4.0 * sp(z, 1.5); };
  auto phi2 = [&](double z) { return 2.0 * (z > 0 ? 1.0 : -1.0) + 16.0 * z + 24.0 * sp(z, 2.0); };
  const double w = e2 + h * 2.0;
  double lo = -2.0 * std::abs(w), hi = 0.0;  // w < 0: the root is in (2w, 0)
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mid + h * 4.4 * phi1(mid) + h * h * 3.0 * phi2(mid) - w > 0.0 ? hi : lo) = mid;
  }
  const double z = 0.5 * (lo + hi);
  const double v1 = -h * 3.0 * phi2(z);
  return std::abs(3.5 * (u0 - 4.4 * phi1(z) + v1 + 2.8 * std::cos(e1) + 2.0));
}

TEST(ShippedProblems, RobotArmHasThePaperNumbers) {
  const Problem p = load_problem(problems_dir() / "robot_arm.toml");
  EXPECT_EQ(p.plant_spec.kind, "robot_arm");
  EXPECT_EQ(p.disturbance.d, "2 + 4*sin(t/2) + 0.6*sin(10*t)");
  EXPECT_EQ(p.plant_spec.disturbance, p.disturbance.d);
  EXPECT_DOUBLE_EQ(p.disturbance.Delta, 8.0);
  ASSERT_EQ(p.plant_spec.reference.size(), 3u);
  const auto& c = p.controllers.at(0);
  EXPECT_EQ(c.kind, "uchosma");
  EXPECT_EQ(c.variant, "theorem");
  EXPECT_EQ(param(c, "alpha"), (std::vector<double>{0.5}));
  EXPECT_EQ(param(c, "k"), (std::vector<double>{5.0, 6.0}));
  EXPECT_EQ(param(c, "eta"), (std::vector<double>{1.0, 1.0}));
  EXPECT_EQ(param(c, "lambda"), (std::vector<double>{4.4, 3.0}));
  EXPECT_EQ(param(c, "mu"), (std::vector<double>{2.0, 4.0}));
  EXPECT_EQ(param(c, "delta0"), (std::vector<double>{1.0}));
  EXPECT_EQ(p.scenario.grid, (std::vector<int>{21, 21}));
  const auto ics = p.scenario.initial_conditions();
  ASSERT_EQ(ics.size(), 21u * 21u + 2u);
  EXPECT_EQ(ics.front(), (std::vector<double>{-100.0, -30.0}));
  EXPECT_EQ(ics[20], (std::vector<double>{-100.0, 30.0}));
  EXPECT_EQ(ics[440], (std::vector<double>{100.0, 30.0}));
  EXPECT_EQ(ics[441], (std::vector<double>{-100.0, -30.0}));
  EXPECT_EQ(ics[442], (std::vector<double>{-30.0, -100.0}));
  EXPECT_EQ(p.simulation.method, uchosma::SimulationMethod::implicit);
  EXPECT_DOUBLE_EQ(p.simulation.step, 1e-4);
  EXPECT_TRUE(p.tuning.present);
  EXPECT_EQ(p.tuning.free, (std::vector<std::string>{"k", "eta", "alpha", "lambda", "mu"}));
  // u_max is the paper gains' peak |u| at the problem's step (tuner/README.md), reached at t = 0
  // from (−30, −100): recomputed here by hand, not from a simulation's output.
  EXPECT_GE(paper_arm_u_at_start(-30.0, -100.0, p.simulation.step), p.tuning.u_max);
  EXPECT_LT(paper_arm_u_at_start(-30.0, -100.0, p.simulation.step), p.tuning.u_max + 0.1);
  EXPECT_DOUBLE_EQ(p.tuning.hurwitz_margin, 0.1);
  ASSERT_EQ(p.tuning.bounds.count("alpha"), 1u);
  EXPECT_DOUBLE_EQ(p.tuning.bounds.at("alpha").first, 0.5);
  EXPECT_DOUBLE_EQ(p.tuning.bounds.at("alpha").second, 0.95);
  EXPECT_FALSE(p.tuning.max_total_variation.has_value());
}

TEST(ShippedProblems, RobotArmFixedTimeIsTheArmUnderTheFixedTimeVariant) {
  // problems/robot_arm_fixed_time.toml: robot_arm.toml's plant, d, Δ and reference; variant
  // fixed_time with k∞ = (1, 1), β = 4/3 (β_i = (2, 4/3)), ι = 1, λ = (6, 17); |x_i| ≤ 10^4.
  const Problem p = load_problem(problems_dir() / "robot_arm_fixed_time.toml");
  const Problem arm = load_problem(problems_dir() / "robot_arm.toml");
  EXPECT_EQ(p.plant_spec.kind, "robot_arm");
  EXPECT_EQ(p.disturbance.d, arm.disturbance.d);
  EXPECT_EQ(p.disturbance.Delta, arm.disturbance.Delta);
  const uchosma::ControllerSpec& c = p.controllers.at(0);
  EXPECT_EQ(c.variant, "fixed_time");
  EXPECT_EQ(param(c, "k_inf"), (std::vector<double>{1.0, 1.0}));
  EXPECT_EQ(param(c, "beta"), (std::vector<double>{4.0 / 3.0}));
  EXPECT_EQ(param(c, "integral_start"), (std::vector<double>{1.0}));
  EXPECT_TRUE(param(c, "delta0").empty());
  ASSERT_EQ(p.scenario.ic_box.size(), 2u);
  for (const auto& row : p.scenario.ic_box) {
    EXPECT_EQ(row.first, -1e4);
    EXPECT_EQ(row.second, 1e4);
  }
  // |u(0)| at the corner (10^4, 10^4) with ι = 1 (σ(0) = 0, v(0) = 0), r = sin² t:
  // u = 3.5 (u0_ft + 2.8 cos(10^4) + 2), u0_ft = −5 (10^4 + 10^12)^(1/3) − 6 (10^4 + 10^8)^(1/2)
  // − 10^8 − (10^4)^(4/3): the tuning's u_max = 3.5114e8 is this peak, rounded up.
  const double u0 = -5.0 * std::cbrt(1e4 + 1e12) - 6.0 * std::sqrt(1e4 + 1e8) - 1e8 - std::pow(1e4, 4.0 / 3.0);
  const double u = 3.5 * (u0 + 2.8 * std::cos(1e4) + 2.0);
  EXPECT_NEAR(std::abs(u), 3.51139e8, 1e3);
  EXPECT_GT(p.tuning.u_max, std::abs(u));
  EXPECT_LT(p.tuning.u_max, 1.0001 * std::abs(u));
  // Its one comparison row, [compare.theorem], is problems/robot_arm.toml's controller: the
  // theorem variant with the paper's Sec. 4.1 gains, for T(R) beside the fixed-time law's.
  ASSERT_TRUE(p.compare.present);
  ASSERT_EQ(p.compare.entries.size(), 1u);
  EXPECT_EQ(p.compare.entries[0].label, "theorem");
  EXPECT_FALSE(p.compare.entries[0].example_gains);
  ASSERT_EQ(p.compare.entries[0].controllers.size(), 1u);
  EXPECT_TRUE(uchosma::same_controller(p.compare.entries[0].controllers[0], arm.controllers.at(0)));
}

TEST(ShippedProblems, CarHelicopterAndStaShapes) {
  const Problem car = load_problem(problems_dir() / "car.toml");
  EXPECT_EQ(car.plant->chain_dim(), 3);
  EXPECT_EQ(param(car.controllers[0], "k"), (std::vector<double>{1.0, 1.5, 1.5}));
  EXPECT_DOUBLE_EQ(car.disturbance.Delta, 0.2);
  EXPECT_EQ(car.scenario.initial_conditions().size(), 125u + 1u);

  const Problem heli = load_problem(problems_dir() / "helicopter.toml");
  ASSERT_EQ(heli.controllers.size(), 2u);
  for (const auto& c : heli.controllers) {
    EXPECT_EQ(param(c, "k"), (std::vector<double>{10.0, 5.0}));
    EXPECT_EQ(param(c, "eta"), (std::vector<double>{1.0, 2.0}));
    EXPECT_EQ(param(c, "lambda"), (std::vector<double>{2.0, 4.0}));
  }
  EXPECT_EQ(heli.scenario.initial_conditions().front().size(), 4u);
  EXPECT_TRUE(heli.scenario.measured_loops.empty());

  // The pitch-loop problem: the paper's pitch gains, yaw with lambda and Delta0 raised to
  // Theorem 1, the pitch loop's metrics.
  const Problem pitch = load_problem(problems_dir() / "helicopter_pitch.toml");
  EXPECT_EQ(param(pitch.controllers[0], "lambda"), (std::vector<double>{2.0, 4.0}));
  EXPECT_EQ(param(pitch.controllers[1], "lambda"), (std::vector<double>{3.3, 5.3}));
  EXPECT_EQ(param(pitch.controllers[1], "delta0"), (std::vector<double>{0.2}));
  EXPECT_EQ(pitch.scenario.measured_loops, (std::vector<std::string>{"pitch"}));

  const Problem sta = load_problem(problems_dir() / "uniform_sta.toml");
  EXPECT_EQ(sta.plant->chain_dim(), 1);
  // (z1, z2): one chain coordinate plus the super-twisting state.
  EXPECT_EQ(sta.scenario.ic_box.size(), 2u);
  EXPECT_EQ(sta.scenario.initial_conditions().back(), (std::vector<double>{0.0, 5.0}));
}

// ---- rules of the reader, on small in-memory files -------------------------------------------

const char* kHelicopter = R"(name = "h"
[plant]
kind = "helicopter"
[disturbance]
Delta = 1.0
[controller]
kind = "uchosma"
alpha = 0.5
k = [10.0, 5.0]
eta = [1.0, 2.0]
lambda = [2.0, 4.0]
mu = [1.0, 1.0]
)";

TEST(ProblemReader, PerLoopTableOverridesKeysOfOneLoop) {
  const Problem p = parse_problem(std::string(kHelicopter) + "[controller.yaw]\nk = [3, 4]\nchi = [1.5, 2]\n",
                                  "mem.toml");
  ASSERT_EQ(p.controllers.size(), 2u);
  EXPECT_EQ(param(p.controllers[0], "k"), (std::vector<double>{10.0, 5.0}));
  EXPECT_EQ(param(p.controllers[0], "eta"), (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(param(p.controllers[1], "k"), (std::vector<double>{3.0, 4.0}));
  // chi in the loop table replaces the inherited eta (one parameter written two ways).
  EXPECT_TRUE(param(p.controllers[1], "eta").empty());
  EXPECT_EQ(param(p.controllers[1], "chi"), (std::vector<double>{1.5, 2.0}));
  EXPECT_EQ(param(p.controllers[1], "lambda"), (std::vector<double>{2.0, 4.0}));
}

TEST(ProblemReader, PerLoopTableWithAnotherKindInheritsNothing) {
  const Problem p = parse_problem(
      std::string(kHelicopter) + "[controller.pitch]\nkind = \"linear\"\nk = [4, 4]\n", "mem.toml");
  EXPECT_EQ(p.controllers[0].kind, "linear");
  EXPECT_EQ(p.controllers[0].params.size(), 1u);
  EXPECT_EQ(p.controllers[1].kind, "uchosma");
}

TEST(ProblemReader, ScalarActuatorSettingsApplyToEveryInput) {
  const Problem p = parse_problem(std::string(kHelicopter) +
                                      "[simulation]\nmethod = \"sampled\"\nu_limit = 24\n"
                                      "encoder_counts = [4096, 8192]\nmax_steps = 1000000\n",
                                  "mem.toml");
  EXPECT_EQ(p.simulation.method, uchosma::SimulationMethod::sampled);
  EXPECT_EQ(p.simulation.u_limit, (std::vector<double>{24.0, 24.0}));
  EXPECT_EQ(p.simulation.encoder_counts, (std::vector<double>{4096.0, 8192.0}));
  EXPECT_EQ(p.simulation.max_steps, 1000000);
}

TEST(ProblemReader, DefaultsWhenOptionalSectionsAreAbsent) {
  const Problem p = parse_problem(R"(name = "lin"
[plant]
kind = "chain"
order = 2
[controller]
kind = "linear"
k = [1, 2]
)",
                                  "mem.toml");
  // No super-twisting part: Delta may be omitted (then 0) and d defaults to "0".
  EXPECT_EQ(p.disturbance.d, "0");
  EXPECT_EQ(p.disturbance.Delta, 0.0);
  const uchosma::ScenarioSettings s;
  EXPECT_EQ(p.scenario.horizon, s.horizon);
  EXPECT_EQ(p.scenario.eps, s.eps);
  EXPECT_FALSE(p.scenario.dwell.has_value());  // the simulation's default
  EXPECT_TRUE(p.scenario.initial_conditions().empty());
  EXPECT_EQ(p.simulation.method, uchosma::SimulationMethod::implicit);
  EXPECT_FALSE(p.tuning.present);
  // Integers are accepted where numbers are expected.
  EXPECT_EQ(param(p.controllers[0], "k"), (std::vector<double>{1.0, 2.0}));
}

TEST(ProblemReader, DwellIsReadAndChecked) {
  const std::string base = "name = \"lin\"\n[plant]\nkind = \"chain\"\norder = 1\n[controller]\nkind = \"linear\"\n"
                           "k = [1]\n[scenario]\nhorizon = 4.0\n";
  const Problem p = parse_problem(base + "dwell = 0.5\n", "mem.toml");
  ASSERT_TRUE(p.scenario.dwell.has_value());
  EXPECT_EQ(*p.scenario.dwell, 0.5);
  EXPECT_EQ(*parse_problem(base + "dwell = 0\n", "mem.toml").scenario.dwell, 0.0);
  EXPECT_THROW(parse_problem(base + "dwell = 4.0\n", "mem.toml"), ProblemError);
  EXPECT_THROW(parse_problem(base + "dwell = -1\n", "mem.toml"), ProblemError);
}

TEST(ProblemReader, ErrorWithoutPositionOmitsLineAndColumn) {
  try {
    (void)parse_problem("[plant]\nkind = \"chain\"\norder = 1\n", "nameless.toml");
    FAIL();
  } catch (const ProblemError& e) {
    EXPECT_EQ(std::string(e.what()), "nameless.toml: name: missing required key (at the top of the file)");
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.file(), "nameless.toml");
  }
}

TEST(ProblemReader, UnknownKeyFarFromAnyListsTheKnownKeys) {
  try {
    (void)parse_problem(std::string(kHelicopter) + "zzzzzzzz = 1\n", "mem.toml");
    FAIL();
  } catch (const ProblemError& e) {
    EXPECT_EQ(e.key(), "controller.zzzzzzzz");
    EXPECT_NE(e.reason().find("known keys: kind, variant, phi2, alpha"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 13);
    EXPECT_EQ(e.column(), 1);
  }
}

}  // namespace
