// Where the implicit method keeps σ after settling (docs/theory.md §11). The implicit step
// predicts σ_{k+1} = 0 exactly whenever |w| ≤ h²λ2μ1²/2; what σ = e_n − I then is at the next
// grid point depends on how the plant's explicit Euler step moves e_n:
//  - When e_n is the physical state itself (chain plants, the robot arm without a reference),
//    e_n moves by exactly h·(v_chain + F) and σ is rounding only: |σ| ≤ a few ulps of h·|u|.
//    Explicit Euler, by contrast, chatters around σ = 0 with an amplitude of order h·λ2μ1²/2.
//  - With a reference, e_n = x_n − r^{(n−1)}(t): Euler moves x_n by h x_n' while r^{(n−1)}
//    moves by its exact increment, so each step leaves the consistency error
//        σ(t + h) = h r^{(n)}(t) − (r^{(n−1)}(t + h) − r^{(n−1)}(t)) = −(h²/2) r^{(n+1)}(t) + O(h³),
//    for the robot arm's r = sin² t (n = 2, r''' = −4 sin 2t): σ ≈ 2h² sin 2t.
// Both runs go through the vector engine (the arm) and the scalar engine.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"

namespace uchosma {
namespace {

// A shipped problem with regex edits applied to its text.
Problem edited(const std::string& name, const std::vector<std::pair<std::string, std::string>>& edits) {
  std::ifstream in(std::string(UCHOSMA_PROBLEMS_DIR) + "/" + name + ".toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  for (const auto& [from, to] : edits) {
    const std::string before = s;
    s = std::regex_replace(s, std::regex(from), to);
    EXPECT_NE(s, before) << name << ": the edit '" << from << "' changed nothing";
  }
  return parse_problem(s, name + "_edited.toml");
}

const std::pair<std::string, std::string> kNoReference{"\n\\[reference\\]\nr = \\[[^\n]*\\]", ""};
// The arm's shipped gains keep σ = 0 only while |dF/dt| < λ2μ1²/2 = 6 (docs/theory.md §4), and
// its d(t) alone reaches |d'| = 8: it leaves the sliding set for short spells. λ2 = 10 (bound
// 20) with d = 2 keeps it there: after settling |dF/dt| ≤ 2.8|x2| + |r'''| ≤ 2.8·2 + 4.
const std::pair<std::string, std::string> kArmSliding{"\nlambda = \\[4\\.4, 3\\.0\\]", "\nlambda = [4.4, 10.0]"};
const std::pair<std::string, std::string> kArmConstantD{"\nd = \"[^\"]*\"", "\nd = \"2\""};

SimOptions options(const Problem& p, SimulationMethod m, double h, double horizon, bool lanes) {
  SimOptions o = sim_options_from_problem(p);
  o.settings.method = m;
  o.settings.step = h;
  o.horizon = horizon;
  o.vector_lanes = lanes;
  return o;
}

struct Case {
  std::string what;
  Problem p;
  std::vector<double> ic;
};

std::vector<Case> linear_chain_cases() {
  return {
      {"double_integrator theorem", edited("double_integrator", {}), {4.0, -3.0}},
      {"double_integrator fixed_time",
       edited("double_integrator", {{"\ndelta0 = [0-9.]+", "\nvariant = \"fixed_time\"\nk_inf = [1.0, 1.0]\nbeta = 1.25"}}),
       {4.0, -3.0}},
      {"robot_arm theorem, r = 0", edited("robot_arm", {kNoReference, kArmSliding, kArmConstantD}), {-30.0, 10.0}},
      // λ2μ1²/2 = 34 > |d'| ≤ 8 with the shipped fixed-time gains.
      {"robot_arm fixed_time, r = 0", edited("robot_arm_fixed_time", {kNoReference}), {-30.0, 10.0}},
  };
}

TEST(ImplicitSliding, SigmaIsRoundingOnlyWhereTheLastChainCoordinateIsAState) {
  const double h = 1e-4;
  for (const Case& c : linear_chain_cases())
  for (bool lanes : {true, false}) {
    const std::string what = c.what + (lanes ? " (vector engine allowed)" : " (scalar engine)");
    const ClosedLoop loop = make_closed_loop(c.p);
    const SimResult imp = simulate(loop, c.ic, options(c.p, SimulationMethod::implicit, h, 10.0, lanes));
    const SimResult eul = simulate(loop, c.ic, options(c.p, SimulationMethod::euler, h, 10.0, lanes));
    ASSERT_EQ(imp.status, SimStatus::settled) << what;
    ASSERT_EQ(eul.status, SimStatus::settled) << what;
    // Rounding: σ is recomputed as e_n − I from values of size ≤ max(|e_n|, |I|) after steps
    // h·(v_chain + F) with |v_chain|, |F| ≤ peak |u| + sup |d| (≤ 1e3 here): a few ulps of
    // h·1e3 is ~1e-16; 1e-13 leaves room for the accumulated I.
    EXPECT_LE(imp.sup_sigma_after_settling, 1e-13) << what;
    // Explicit Euler's super-twisting chatters in a band of order h² (Levant's accuracy of the
    // discretised algorithm; observed 7e-8 to 5e-7 here): far above the implicit method's.
    EXPECT_GE(eul.sup_sigma_after_settling, 1e-9) << what;
  }
}

TEST(ImplicitSliding, WithAReferenceSigmaIsTheEulerStepsConsistencyError) {
  const Problem p = edited("robot_arm", {kArmSliding, kArmConstantD});
  const ClosedLoop loop = make_closed_loop(p);
  for (double h : {1e-4, 5e-5})
  for (bool lanes : {true, false}) {
    SimOptions o = options(p, SimulationMethod::implicit, h, 12.0, lanes);
    o.record_trajectory = true;
    o.output_rate = 100.0;
    const SimResult r = simulate(loop, {-30.0, 10.0}, o);
    ASSERT_EQ(r.status, SimStatus::settled) << h;
    ASSERT_TRUE(r.trajectory.has_value());
    const Trajectory& tr = *r.trajectory;
    int checked = 0;
    for (std::size_t j = 0; j < tr.t.size(); ++j) {
      if (tr.t[j] < *r.settling_time + 0.5) continue;
      // The step from τ = t − h: σ(t) = h r''(τ) − (r'(t) − r'(τ)) exactly (= 2h² sin 2t + O(h³)),
      // up to the rounding of the case above.
      const double t = tr.t[j], tau = t - h;
      const double predicted = 2.0 * h * std::cos(2.0 * tau) - (std::sin(2.0 * t) - std::sin(2.0 * tau));
      EXPECT_NEAR(tr.sigma[j][0], predicted, 1e-13)
          << "h = " << h << " t = " << tr.t[j] << (lanes ? " vector" : " scalar");
      ++checked;
    }
    EXPECT_GT(checked, 300) << h;
  }
}

}  // namespace
}  // namespace uchosma
