#pragma once
// The tests' access to the shipped problem files (problems/*.toml, UCHOSMA_PROBLEMS_DIR), and the
// bitwise comparison of two runs that must be the same run (a batch job and its lone run, the
// engines with and without a cache).
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/result.hpp"

namespace uchosma::testing {

inline Problem shipped(const std::string& name) {
  return load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/" + name + ".toml");
}

/// A shipped problem with its disturbance d replaced (parsed as "<name>_fault.toml").
inline Problem shipped_with_d(const std::string& name, const std::string& d) {
  std::ifstream in(std::string(UCHOSMA_PROBLEMS_DIR) + "/" + name + ".toml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string edited =
      std::regex_replace(text.str(), std::regex("\nd = \"[^\"]*\""), "\nd = \"" + d + "\"");
  return parse_problem(edited, name + "_fault.toml");
}

/// Every outcome and metric of the two runs equal to the bit.
inline void expect_same_results(const SimResult& a, const SimResult& b, const std::string& what) {
  EXPECT_EQ(a.engine, b.engine) << what;
  EXPECT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.steps, b.steps) << what;
  EXPECT_EQ(a.t_end, b.t_end) << what;
  EXPECT_EQ(a.settling_time.has_value(), b.settling_time.has_value()) << what;
  if (a.settling_time && b.settling_time) {
    EXPECT_EQ(*a.settling_time, *b.settling_time) << what;
  }
  EXPECT_EQ(a.peak_u, b.peak_u) << what;
  EXPECT_EQ(a.total_variation, b.total_variation) << what;
  EXPECT_EQ(a.integral_u2, b.integral_u2) << what;
  EXPECT_EQ(a.itae, b.itae) << what;
  EXPECT_EQ(a.sup_sigma_after_settling, b.sup_sigma_after_settling) << what;
  EXPECT_EQ(a.disturbance_error_after_settling, b.disturbance_error_after_settling) << what;
  EXPECT_EQ(a.message, b.message) << what;
  ASSERT_EQ(a.lumped_rate.has_value(), b.lumped_rate.has_value()) << what;
  if (a.lumped_rate) {
    EXPECT_EQ(a.lumped_rate->value, b.lumped_rate->value) << what;
    EXPECT_EQ(a.lumped_rate->t, b.lumped_rate->t) << what;
    EXPECT_EQ(a.lumped_rate->x, b.lumped_rate->x) << what;
  }
}

}  // namespace uchosma::testing
