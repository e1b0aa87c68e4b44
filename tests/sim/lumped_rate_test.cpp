// sup |dF/dt| along a run (SimOptions::lumped_rate, SimResult::lumped_rate) against the closed
// form of dF/dt evaluated on the run's own recorded trajectory, on the scalar and the vector
// engine, and the same rate from a chain plant and its state-space restatement.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../sanitized_build.hpp"
#include "uchosma/plants/registry.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"

namespace uchosma {
namespace {

Problem chain_problem(const std::string& f, const std::string& d) {
  return parse_problem(R"toml(
name = "rate"
[plant]
kind = "chain"
order = 2
f = ")toml" + f + R"toml("
g = "1"
[disturbance]
d = ")toml" + d + R"toml("
Delta = 3.0
[controller]
kind = "uchosma"
alpha = 0.5
k = [5.0, 6.0]
eta = [0.5, 0.5]
lambda = [6.0, 8.0]
mu = [1.0, 1.0]
delta0 = 0.5
[scenario]
ics = [[1.0, -0.5]]
horizon = 4.0
eps = 1e-3
[simulation]
method = "implicit"
step = 1e-3
)toml",
                       "rate.toml");
}

/// The run's peak against max over its recorded points (every step) of |closed(t, x)|.
template <class Closed>
void expect_peak_matches(const SimResult& r, Closed closed) {
  ASSERT_TRUE(r.lumped_rate.has_value());
  ASSERT_TRUE(r.trajectory.has_value());
  const Trajectory& tr = *r.trajectory;
  double best = -1.0;
  std::size_t at = 0;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    const double a = std::abs(closed(tr.t[k], tr.x[k].data()));
    if (a > best) {
      best = a;
      at = k;
    }
  }
  EXPECT_NEAR(r.lumped_rate->value, best, 1e-12 * (1 + best));
  EXPECT_EQ(r.lumped_rate->t, tr.t[at]);
  ASSERT_EQ(r.lumped_rate->x.size(), tr.x[at].size());
  for (std::size_t i = 0; i < tr.x[at].size(); ++i) EXPECT_EQ(r.lumped_rate->x[i], tr.x[at][i]);
}

SimOptions recorded(const Problem& p, bool vector) {
  SimOptions o = sim_options_from_problem(p);
  o.horizon = testing::full_or_light(4.0, 1.5);
  o.record_trajectory = true;
  o.output_rate = 0.0;  // every step
  o.lumped_rate = true;
  o.vector_lanes = vector;
  return o;
}

// f = x1, g = 1, d = sin t: F = x1 + sin t, dF/dt = x1' + cos t = x2 + cos t (state-dependent).
// f = 0, d = 2 sin 3t: dF/dt = 6 cos 3t (t alone; the vector engine's once-per-step path).
TEST(LumpedRateSim, PeakIsTheClosedFormOnTheRunOnEveryEngine) {
  struct Case {
    std::string f, d;
    double (*closed)(double, const double*);
  };
  const Case cases[] = {
      {"x1", "sin(t)", [](double t, const double* x) { return x[1] + std::cos(t); }},
      {"0", "2*sin(3*t)", [](double t, const double*) { return 6 * std::cos(3 * t); }},
  };
  for (const Case& c : cases) {
    const Problem p = chain_problem(c.f, c.d);
    const ClosedLoop loop = make_closed_loop(p);
    const SimResult scalar = simulate(loop, {1.0, -0.5}, recorded(p, false));
    EXPECT_EQ(scalar.engine, SimEngine::scalar_fixed_step);
    expect_peak_matches(scalar, c.closed);
    if (!runs_on_vector_engine(loop, recorded(p, true))) {
      GTEST_SKIP() << "the vector engine does not run here (no SIMD kernels for this CPU/build)";
    }
    const SimResult vec = simulate(loop, {1.0, -0.5}, recorded(p, true));
    EXPECT_EQ(vec.engine, SimEngine::vector_lanes);
    expect_peak_matches(vec, c.closed);
  }
}

TEST(LumpedRateSim, OffByDefaultAndWithoutAForm) {
  const Problem p = chain_problem("x1", "sin(t)");
  SimOptions o = sim_options_from_problem(p);
  o.horizon = 0.5;
  EXPECT_FALSE(simulate(make_closed_loop(p), {1.0, -0.5}, o).lumped_rate.has_value());
  o.lumped_rate = true;
  const Problem m = chain_problem("min(x1, 1)", "sin(t)");  // no symbolic derivative
  EXPECT_FALSE(simulate(make_closed_loop(m), {1.0, -0.5}, o).lumped_rate.has_value());
}

// problems/mass_spring_friction.toml (a chain) and the same plant as a state_space plant over
// (p, v): the two plants' gradients come from different expressions (the file's f, g; GiNaC's
// L_f^2 h and L_g L_f h), and give the same rate on the same run.
TEST(LumpedRateSim, StateSpaceAndItsChainFormObserveTheSameRate) {
  const Problem cp = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/mass_spring_friction.toml");
  Problem sp = cp;
  PlantSpec s;
  s.kind = "state_space";
  s.params = {{"states", std::vector<std::string>{"p", "v"}},
              {"f", std::vector<std::string>{"v", "(-2*p - 0.5*v - 0.3*tanh(v/0.5))/1.0"}},
              {"g", std::vector<std::string>{"0", "1/1.0"}},
              {"output", std::string("p")}};
  s.disturbance = cp.disturbance.d;
  sp.plant_spec = s;
  sp.plant = make_plant(s);
  SimOptions o = sim_options_from_problem(cp);
  o.horizon = testing::full_or_light(6.0, 2.0);
  o.settings.step = 1e-3;
  o.lumped_rate = true;
  o.vector_lanes = false;
  for (const std::vector<double>& ic : {std::vector<double>{1.0, 0.0}, {-0.5, 0.8}}) {
    const SimResult a = simulate(make_closed_loop(cp), ic, o), b = simulate(make_closed_loop(sp), ic, o);
    ASSERT_TRUE(a.lumped_rate && b.lumped_rate);
    EXPECT_NEAR(a.lumped_rate->value, b.lumped_rate->value, 1e-7 * (1 + a.lumped_rate->value));
    EXPECT_NEAR(a.lumped_rate->t, b.lumped_rate->t, 1e-12);
  }
}

}  // namespace
}  // namespace uchosma
