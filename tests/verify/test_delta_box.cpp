// The verifier's interval bound over [disturbance] Delta_box (DeltaBoxCheck, report.json
// Delta.box): the closed form of a chain whose rate is −x2 + cos t, the warnings against a declared
// Δ, and whether the worst case's runs stayed in the box (from their state bounds and peak |u|).
#include <gtest/gtest.h>

#include <string>

#include "../delta_box_problem.hpp"
#include "scenario_only.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma_verify/verifier.hpp"

namespace uchosma::verifier {
namespace {

// x1'' = −x1 + u + sin t: F = −x1 + sin t, dF/dt = −x2 + cos t, whose sup over |x2| ≤ b is b + 1.
Problem problem(const std::string& box, double u_max, double Delta) {
  return uchosma::testing::delta_box_problem("-x1", "sin(t)", box, u_max, std::to_string(Delta), 4.0);
}

bool mentions(const std::vector<std::string>& lines, const std::string& what) {
  for (const auto& l : lines)
    if (l.find(what) != std::string::npos) return true;
  return false;
}

TEST(DeltaBox, TheBoundIsReportedAndTheRunsStayedInside) {
  const VerificationResult r = verify_problem(problem("[[-10.0, 10.0], [-10.0, 10.0]]", 1e3, 20.0), scenario_only());
  ASSERT_TRUE(r.conditions.delta_box.has_value());
  const DeltaBoxCheck& b = *r.conditions.delta_box;
  ASSERT_TRUE(b.bound.has_value()) << b.unavailable;
  EXPECT_NEAR(b.bound->bound, 11.0, 1e-11);  // 10 + 1
  EXPECT_EQ(b.runs_inside, "yes");
  const nlohmann::json j = to_json(r)["Delta"]["box"];
  EXPECT_NEAR(j["bound"].get<double>(), 11.0, 1e-11);
  EXPECT_EQ(j["runs_inside"], "yes");
  EXPECT_FALSE(mentions(r.conditions.warnings, "Delta_box"));
  EXPECT_NE(format_summary(r).find("the runs stayed in the box: yes"), std::string::npos) << format_summary(r);
}

TEST(DeltaBox, RunsOutsideTheBoxOrAboveItsInputAreSaid) {
  // The grid's corners start at |x1| = 1 (and overshoot a little), outside [-0.5, 0.5].
  const VerificationResult out = verify_problem(problem("[[-0.5, 0.5], [-10.0, 10.0]]", 1e3, 20.0), scenario_only());
  ASSERT_TRUE(out.conditions.delta_box.has_value());
  EXPECT_EQ(out.conditions.delta_box->runs_inside, "no");
  EXPECT_NE(out.conditions.delta_box->runs_note.find("x1 ranged over [-1.02"), std::string::npos)
      << out.conditions.delta_box->runs_note;
  EXPECT_TRUE(mentions(out.conditions.warnings, "the runs left Delta_box"));
  // An input bound below the runs' peak |u|.
  const VerificationResult u = verify_problem(problem("[[-10.0, 10.0], [-10.0, 10.0]]", 0.1, 20.0), scenario_only());
  EXPECT_EQ(u.conditions.delta_box->runs_inside, "no");
  EXPECT_NE(u.conditions.delta_box->runs_note.find("peak |u|"), std::string::npos);
  // Boxes off centre, decided by the states' ranges: the runs start at x2 = ±1, so x2 leaves
  // [−0.5, 10], and stays in [−3, 10] (they settle from the box [-1, 1]^2 without large swings).
  const VerificationResult c = verify_problem(problem("[[-10.0, 10.0], [-0.5, 10.0]]", 1e3, 20.0), scenario_only());
  EXPECT_EQ(c.conditions.delta_box->runs_inside, "no");
  EXPECT_NE(c.conditions.delta_box->runs_note.find("x2 ranged over"), std::string::npos);
  const VerificationResult in = verify_problem(problem("[[-10.0, 10.0], [-3.0, 10.0]]", 1e3, 20.0), scenario_only());
  EXPECT_EQ(in.conditions.delta_box->runs_inside, "yes") << in.conditions.delta_box->runs_note;
}

TEST(DeltaBox, ADeclaredDeltaBelowTheRateInTheBoxIsWarned) {
  // Over |x2| ≤ 2 the rate reaches (nearly) 3 at a cell's centre; Δ = 2 is below it, Δ = 2.999
  // between that value and the bound 3.
  const ConditionsCheck low = check_conditions(problem("[[-1.0, 1.0], [-2.0, 2.0]]", 5.0, 2.0));
  EXPECT_TRUE(mentions(low.warnings, "a value the rate takes in Delta_box"));
  const ConditionsCheck ok = check_conditions(problem("[[-1.0, 1.0], [-2.0, 2.0]]", 5.0, 3.5));
  EXPECT_FALSE(mentions(ok.warnings, "Delta_box"));
  const nlohmann::json j = to_json(ok)["Delta"]["box"];
  EXPECT_NEAR(j["bound"].get<double>(), 3.0, 1e-12);
  EXPECT_TRUE(j["runs_inside"].is_null());  // no runs in the conditions check
}

}  // namespace
}  // namespace uchosma::verifier
