// The verifier's internal-dynamics report (InternalDynamics, report.json's internal_dynamics) on
// a state_space plant y'' = u + d with an internal state z' = a z + y that no loop controls:
// a = −1 decays (bounded), a = 0.5 grows as e^{0.5 t} once y has settled (growing: inconclusive),
// a = 5 leaves the divergence limit 1e12 before the horizon (e^{5 t} from z(0) ≥ 0.5 passes it
// near t = 5.7 s: diverged). A chain plant has none.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../internal_dynamics_problem.hpp"
#include "scenario_only.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma_verify/report_writer.hpp"
#include "uchosma_verify/verifier.hpp"

namespace uchosma::verifier {
namespace {

Problem internal_problem(const std::string& a) { return uchosma::testing::internal_dynamics_problem(a); }

bool mentions(const std::vector<std::string>& lines, const std::string& what) {
  for (const auto& l : lines)
    if (l.find(what) != std::string::npos) return true;
  return false;
}

TEST(InternalDynamics, DecayingInternalStateIsBounded) {
  const VerificationResult r = verify_problem(internal_problem("-1"), scenario_only());
  ASSERT_TRUE(r.internal_dynamics.has_value());
  const InternalDynamics& d = *r.internal_dynamics;
  EXPECT_EQ(d.dim, 1);
  EXPECT_EQ(d.verdict, InternalVerdict::bounded);
  EXPECT_EQ(d.runs, 8 + static_cast<int>(r.worst_case.adversarial.size()));
  EXPECT_EQ(d.growing_runs, 0);
  // z decreases from its initial value (y ≤ 0.5 < z early on): the sup is the box's z = 1.
  EXPECT_EQ(d.sup[2], 1.0);
  EXPECT_LT(d.sup_late[2], 0.01);
  EXPECT_EQ(d.late_from, 7.5);
  EXPECT_FALSE(mentions(r.reasons, "internal dynamics"));
  EXPECT_FALSE(mentions(r.conditions.warnings, "internal dynamics"));
  const nlohmann::json j = to_json(r)["internal_dynamics"];
  EXPECT_EQ(j["verdict"], "bounded");
  EXPECT_EQ(j["states"], (nlohmann::json{"y", "w", "z"}));
  EXPECT_TRUE(j["first_growing"].is_null());
  EXPECT_NE(format_summary(r).find("internal dynamics (dimension 1), " + std::to_string(d.runs) +
                                   " runs of the scenario: stayed bounded; sup |y| = "),
            std::string::npos)
      << format_summary(r);
}

TEST(InternalDynamics, GrowingInternalStateMakesTheVerdictInconclusive) {
  const VerificationResult r = verify_problem(internal_problem("0.5"), scenario_only());
  ASSERT_TRUE(r.internal_dynamics.has_value());
  const InternalDynamics& d = *r.internal_dynamics;
  EXPECT_EQ(d.verdict, InternalVerdict::growing);
  EXPECT_EQ(d.growing_runs, d.runs);  // every run starts at z ≥ 0.5 and grows
  ASSERT_TRUE(d.growth.has_value());
  EXPECT_EQ(d.growth->state, 2);
  EXPECT_EQ(d.growth->source, "grid");
  // Late over early sup of a growing run: about e^{0.5 · 2.5} = 3.49 (tests/sim/state_bounds_test.cpp).
  EXPECT_NEAR(d.growth->late / d.growth->early, std::exp(1.25), 0.05);
  EXPECT_EQ(r.worst_case.worst.result.status, SimStatus::settled);  // the chain itself settles
  EXPECT_EQ(r.verdict, Verdict::inconclusive);
  EXPECT_TRUE(mentions(r.reasons, "internal dynamics were still growing"));
  EXPECT_TRUE(mentions(r.conditions.warnings, "still growing"));
  const nlohmann::json j = to_json(r)["internal_dynamics"];
  EXPECT_EQ(j["verdict"], "growing");
  EXPECT_EQ(j["first_growing"]["state"], "z");

  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("uchosma_internal_" + std::to_string(::getpid()));
  const ReportFiles files = write_report(internal_problem("0.5"), r, dir);
  std::ifstream in(files.markdown);
  std::stringstream md;
  md << in.rdbuf();
  EXPECT_NE(md.str().find("## Internal dynamics"), std::string::npos);
  EXPECT_NE(md.str().find("still growing at the end"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(InternalDynamics, DivergingInternalStateIsDiverged) {
  const VerificationResult r = verify_problem(internal_problem("5"), scenario_only());
  ASSERT_TRUE(r.internal_dynamics.has_value());
  EXPECT_EQ(r.internal_dynamics->verdict, InternalVerdict::diverged);
  EXPECT_GT(r.internal_dynamics->diverged, 0);
  EXPECT_EQ(r.worst_case.worst.result.status, SimStatus::diverged);
  EXPECT_EQ(r.verdict, Verdict::inconclusive);
  EXPECT_TRUE(mentions(r.conditions.warnings, "diverged"));
}

TEST(InternalDynamics, AChainPlantHasNone) {
  Problem p = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/mass_spring_friction.toml");
  p.scenario.grid = {2, 2};
  p.scenario.horizon = 1.0;
  const VerificationResult r = verify_problem(p, scenario_only());
  EXPECT_FALSE(r.internal_dynamics.has_value());
  EXPECT_TRUE(to_json(r)["internal_dynamics"].is_null());
}

}  // namespace
}  // namespace uchosma::verifier
