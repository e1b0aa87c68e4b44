// A `state_space` plant that is already a chain (p' = v, v' = f + g (u + d), y = p) against the
// shipped `chain` problem it restates (problems/mass_spring_friction.toml): two independent paths
// (the chain plant's f, g from the file; the state-space plant's from GiNaC's Lie derivatives)
// give the same trajectory and settling time. And a run through a singular input map stops with
// the plant's reason and the place.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "../sanitized_build.hpp"
#include "sim/simd_cpu.hpp"
#include "uchosma/plants/registry.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"

namespace uchosma {
namespace {

using Strings = std::vector<std::string>;

Problem chain_problem() {
  return load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/mass_spring_friction.toml");
}

/// The chain problem with a state_space plant over position p and velocity v.
Problem state_space_problem(const std::string& f2, const std::string& g2, const std::string& d) {
  Problem p = chain_problem();
  PlantSpec s;
  s.kind = "state_space";
  s.params = {{"states", Strings{"p", "v"}}, {"f", Strings{"v", f2}}, {"g", Strings{"0", g2}},
              {"output", std::string("p")}};
  s.disturbance = d;
  p.plant_spec = s;
  p.plant = make_plant(s);
  return p;
}

/// The same plant as its physics: the file's f over x1 = p, x2 = v.
Problem state_space_problem() {
  return state_space_problem("(-2*p - 0.5*v - 0.3*tanh(v/0.5))/1.0", "1/1.0", chain_problem().disturbance.d);
}

TEST(StateSpaceSim, ChainWrittenAsStateSpaceMatchesTheChainPlant) {
  const Problem cp = chain_problem(), sp = state_space_problem();
  ASSERT_EQ(sp.plant->loops()[0].order, 2);
  SimOptions o = sim_options_from_problem(cp);
  o.horizon = testing::full_or_light(6.0, 3.0);
  o.settings.step = 1e-3;
  o.record_trajectory = true;
  o.output_rate = 50.0;
  o.vector_lanes = false;  // both on the scalar engine: only the plant's path differs
  const ClosedLoop cl = make_closed_loop(cp), sl = make_closed_loop(sp);
  for (const std::vector<double>& ic : {std::vector<double>{1.0, 0.0}, {-0.5, 0.8}}) {
    const SimResult a = simulate(cl, ic, o), b = simulate(sl, ic, o);  // x = e: no reference
    ASSERT_EQ(a.status, b.status) << b.message;
    ASSERT_EQ(a.trajectory->t.size(), b.trajectory->t.size());
    // The derived expressions round differently from the file's (GiNaC reorders sums and
    // works on exact rationals), so the runs agree to rounding, not bit for bit.
    for (std::size_t k = 0; k < a.trajectory->t.size(); ++k)
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(a.trajectory->x[k][static_cast<std::size_t>(i)], b.trajectory->x[k][static_cast<std::size_t>(i)], 1e-8);
        EXPECT_NEAR(a.trajectory->e[k][static_cast<std::size_t>(i)], b.trajectory->e[k][static_cast<std::size_t>(i)], 1e-8);
      }
    if (a.status == SimStatus::settled) {
      EXPECT_NEAR(*a.settling_time, *b.settling_time, 1.5 * o.settings.step);
    }
    EXPECT_NEAR(a.peak_u, b.peak_u, 1e-6 * (1 + a.peak_u));
  }
}

// p' = v, v' = −p + (p + 0.2) u, y = p: b = p + 0.2 vanishes at p = −0.2, where the run starts.
TEST(StateSpaceSim, SingularInputMapStopsTheRunWithItsPlace) {
  const Problem sp = state_space_problem("-p", "p + 0.2", "0");
  SimOptions o = sim_options_from_problem(sp);
  o.horizon = 3.0;
  o.settings.step = 1e-3;
  o.settings.method = SimulationMethod::euler;
  const SimResult r = simulate(make_closed_loop(sp), {-0.2, 0.0}, o);
  EXPECT_EQ(r.status, SimStatus::singular_input);
  EXPECT_EQ(r.steps, 0);
  EXPECT_NE(r.message.find("singular input map"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("p = -0.2"), std::string::npos) << r.message;
  // Started away from it the same plant runs (the status is the place's, not the plant's).
  EXPECT_NE(simulate(make_closed_loop(sp), {0.3, 0.0}, o).status, SimStatus::singular_input);
}

// A chain whose g reaches 0 at t = 1 stops there as singular_input, on either engine; one whose f
// is not finite stays `diverged` (the input map is regular there).
Problem chain_with(const std::string& f, const std::string& g, const std::string& method) {
  return parse_problem(R"toml(
name = "g_vanishes"
[plant]
kind = "chain"
order = 2
f = ")toml" + f + "\"\ng = \"" + g + R"toml("
[disturbance]
Delta = 0.0
[controller]
kind = "uchosma"
alpha = 0.5
k = [5.0, 6.0]
eta = [0.5, 0.5]
lambda = [4.4, 3.0]
mu = [1.0, 1.0]
[scenario]
ics = [[0.5, 0.5], [-0.5, 0.25]]
horizon = 2.0
[simulation]
step = 1e-3
method = ")toml" + method + "\"\n", "g_vanishes.toml");
}

TEST(StateSpaceSim, AChainsVanishingGIsASingularInputAndANonFiniteFIsADivergence) {
  for (const char* method : {"euler", "implicit"}) {
    // g = 2 before t = 1 and 0 from t = 1 on, in functions the vector engine compiles
    const Problem vanishing = chain_with("0", "sign(1 - t) + abs(sign(1 - t))", method);
    const SimOptions o = sim_options_from_problem(vanishing);
    const ClosedLoop loop = make_closed_loop(vanishing);
    // lone runs and one batch (on the vector engine where the CPU has it): the same outcome
    std::vector<BatchJob> jobs;
    for (const auto& ic : vanishing.scenario.ics) jobs.push_back(BatchJob{ic, nullptr});
    const std::vector<SimResult> batch = simulate_batch(loop, jobs, o, 1).results;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const SimResult r = simulate(loop, jobs[i].e0, o);
      EXPECT_EQ(r.status, SimStatus::singular_input) << method;
      EXPECT_NEAR(r.t_end, 1.0, 1e-9) << method;
      EXPECT_NE(r.message.find("singular input map, g = 0 at t = 1, (x1 = "), std::string::npos) << r.message;
      EXPECT_EQ(batch[i].status, r.status) << method;
      EXPECT_EQ(batch[i].message, r.message) << method;
      EXPECT_EQ(batch[i].engine, testing::cpu_runs_simd() ? SimEngine::vector_lanes : SimEngine::scalar_fixed_step);
    }
    const Problem blows = chain_with("1/(x1 - x1)", "1", method);
    const SimResult d = simulate(make_closed_loop(blows), blows.scenario.ics[0], sim_options_from_problem(blows));
    EXPECT_EQ(d.status, SimStatus::diverged) << method;
    EXPECT_EQ(d.message.find("singular"), std::string::npos) << d.message;
  }
}

}  // namespace
}  // namespace uchosma
