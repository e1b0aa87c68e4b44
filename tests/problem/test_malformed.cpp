// Malformed problem files: every file under tests/problem/bad/ has exactly one defect and its own
// expected error (dotted key, a fragment of the reason, and the line where one is meaningful).
// The table and the folder must agree, so a new bad file cannot go untested.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "uchosma/problem/problem_file.hpp"

namespace {

struct BadCase {
  const char* file;      ///< tests/problem/bad/FILE.toml
  const char* key;       ///< ProblemError::key()
  const char* fragment;  ///< must occur in ProblemError::reason()
  int line;              ///< expected ProblemError::line(); 0 = no position (a missing key)
};

const BadCase kCases[] = {
    {"syntax_error", "", "TOML syntax error", 3},
    {"unknown_root_key", "nmae", "did you mean 'name'", 2},
    {"unknown_table", "simulaton", "did you mean 'simulation'", 27},
    {"unknown_key_plant", "plant.ordr", "did you mean 'order'", 6},
    {"unknown_key_disturbance", "disturbance.delta", "did you mean 'Delta'", 10},
    {"unknown_key_reference", "reference.rr", "did you mean 'r'", 12},
    {"unknown_key_controller", "controller.lamda", "did you mean 'lambda'", 16},
    {"unknown_key_scenario", "scenario.horizn", "did you mean 'horizon'", 22},
    {"unknown_key_simulation", "simulation.methd", "did you mean 'method'", 26},
    {"unknown_key_tuning", "tuning.u_maks", "did you mean 'u_max'", 28},
    {"section_not_table", "plant", "expected a table, got string", 3},
    {"wrong_type_horizon", "scenario.horizon", "expected a number, got string", 22},
    {"wrong_type_grid_float", "scenario.grid", "entry 1: expected an integer, got float", 21},
    {"wrong_type_plant_order", "plant.order", "expected a number", 5},
    {"wrong_type_controller_kind", "controller.kind", "expected a string, got integer", 12},
    {"missing_name", "name", "missing required key", 0},
    {"missing_plant_table", "plant", "missing required table [plant]", 0},
    {"missing_plant_kind", "plant.kind", "missing required key in [plant]", 3},
    {"missing_controller_kind", "controller.kind", "missing required key in [controller]", 11},
    {"missing_chain_order", "plant.order", "missing required key", 3},
    {"missing_delta", "disturbance.Delta", "super-twisting part", 7},
    {"missing_grid", "scenario.grid", "missing required key", 19},
    {"wrong_length_k", "controller.k", "expected 2 values, got 1", 14},
    {"wrong_length_ic_box_row", "scenario.ic_box", "entry 2: expected [lo, hi], got 3 numbers", 21},
    {"wrong_length_ic_box", "scenario.ic_box", "expected 2 rows", 20},
    {"grid_ic_box_mismatch", "scenario.grid", "expected 2 entries (one per ic_box row), got 1", 21},
    {"grid_zero", "scenario.grid", "entry 2: must be >= 1", 21},
    {"grid_too_large", "scenario.grid", "more than the limit", 21},
    {"ic_box_reversed", "scenario.ic_box", "lo > hi", 20},
    {"ics_wrong_dim", "scenario.ics", "entry 2: expected 2 coordinates", 22},
    {"nan_gain", "controller.k", "must be a finite number, got nan", 15},
    {"inf_horizon", "scenario.horizon", "must be a finite number, got inf", 22},
    {"negative_step", "simulation.step", "must be > 0", 25},
    {"step_not_below_horizon", "simulation.step", "must be smaller than scenario.horizon", 25},
    {"horizon_zero", "scenario.horizon", "must be > 0", 22},
    {"eps_negative", "scenario.eps", "must be > 0", 23},
    {"negative_delta", "disturbance.Delta", "must be >= 0", 9},
    {"delta_unknown_string", "disturbance.Delta", "a number >= 0, \"estimate\"", 9},
    {"delta_margin_not_above_one", "disturbance.Delta_margin", "must be > 1", 10},
    {"delta_margin_without_estimate", "disturbance.Delta_margin", "only used with Delta = \"estimate\"", 10},
    {"delta_estimate_no_rate", "disturbance.Delta", "needs the rate of the lumped disturbance", 10},
    {"max_steps_exceeded", "simulation.step", "exceeds simulation.max_steps", 25},
    {"alpha_out_of_range", "controller.alpha", "must lie in (0, 1)", 13},
    {"negative_gain", "controller.k", "must be > 0", 14},
    {"unknown_plant_kind", "plant.kind", "unknown plant kind 'chian'; did you mean 'chain'", 4},
    {"unknown_controller_kind", "controller.kind", "did you mean 'uchosma'", 12},
    {"unknown_variant", "controller.variant", "did you mean 'printed_4_1'", 13},
    {"bad_phi2", "controller.phi2", "expected \"corrected\" or \"as_printed\"", 13},
    {"unknown_method", "simulation.method", "unknown method 'rk4'", 25},
    {"unknown_plant_integrator", "simulation.plant_integrator", "unknown integrator 'rk45'; did you mean 'rk4'", 26},
    {"expression_unknown_variable", "plant.f", "x3", 6},
    {"expression_syntax_error", "disturbance.d", "Unexpected operator", 8},
    {"reference_wrong_count", "reference.r", "expected 3 expressions", 12},
    {"reference_not_time_only", "reference.r", "function of t only", 12},
    {"both_eta_chi", "controller.chi", "not both", 16},
    {"both_alpha_alphas", "controller.alphas", "not both", 14},
    {"controller_order_unsupported", "controller", "supports orders 1..1", 11},
    {"sta_ic_dimension", "scenario.ic_box", "(z1, z2)", 17},
    {"helicopter_unknown_loop", "controller.roll", "must name a loop of plant 'helicopter'; known loops: pitch, yaw", 17},
    {"helicopter_loop_override_length", "controller.yaw.k", "(loop 'yaw', order 2)", 18},
    {"helicopter_encoder_counts_length", "simulation.encoder_counts", "expected 2 entries (one per loop", 18},
    {"tuning_free_unknown", "tuning.free", "did you mean 'lambda'", 28},
    {"tuning_bounds_reversed", "tuning.bounds.k", "lo > hi", 28},
    {"tuning_bounds_unknown", "tuning.bounds.kappa", "not a parameter of the controller", 28},
    {"state_space_duplicate_state", "plant.states", "entry 3: 'theta' is listed twice", 5},
    {"state_space_states_not_strings", "plant.states", "expected a list of strings, got a list of numbers", 5},
    {"state_space_unknown_name", "plant.f", "entry 3: '-5*i + q': unknown name 'q' at position 7", 6},
    {"state_space_f_wrong_length", "plant.f", "expected 3 expressions (one per state), got 2", 6},
    {"state_space_deep_nesting", "plant.f", "nesting deeper than 100", 6},
    {"state_space_semicolon", "plant.g", "entry 3: '4; 5': unsupported token ';' at position 1", 7},
    {"state_space_system_call", "plant.output", "function 'system' at position 0 is not in the whitelist", 8},
    {"state_space_no_relative_degree", "plant.output", "the relative degree is undefined", 8},
    {"state_space_reference_length", "reference.r", "expected 4 expressions", 4},
    {"state_space_ic_box_chain_dim", "scenario.ic_box", "expected 3 rows [lo, hi] (the physical state (theta, omega, i))", 23},
};

std::filesystem::path bad_dir() { return std::filesystem::path(UCHOSMA_TESTS_DIR) / "problem" / "bad"; }

class MalformedProblem : public ::testing::TestWithParam<BadCase> {};

TEST_P(MalformedProblem, GivesItsOwnError) {
  const BadCase& c = GetParam();
  const auto file = bad_dir() / (std::string(c.file) + ".toml");
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  try {
    (void)uchosma::load_problem(file);
    FAIL() << c.file << ": loaded without error";
  } catch (const uchosma::ProblemError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.key(), c.key) << what;
    EXPECT_NE(e.reason().find(c.fragment), std::string::npos)
        << "reason lacks \"" << c.fragment << "\": " << what;
    EXPECT_EQ(e.line(), c.line) << what;
    if (c.line > 0) {
      EXPECT_GT(e.column(), 0) << what;
    }
    // The message format: FILE:LINE:COL: KEY: REASON (position omitted when unknown).
    std::string prefix = file.string() + ":";
    if (c.line > 0) prefix += std::to_string(e.line()) + ":" + std::to_string(e.column()) + ":";
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
    if (!e.key().empty()) {
      EXPECT_NE(what.find(" " + e.key() + ": "), std::string::npos) << what;
    }
    EXPECT_NE(what.find(e.reason()), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(BadFiles, MalformedProblem, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<BadCase>& info) {
                           return std::string(info.param.file);
                         });

TEST(MalformedProblemTable, CoversEveryFileInTheFolder) {
  std::set<std::string> listed, present;
  for (const auto& c : kCases) {
    EXPECT_TRUE(listed.insert(c.file).second) << "listed twice: " << c.file;
  }
  for (const auto& entry : std::filesystem::directory_iterator(bad_dir())) {
    if (entry.path().extension() == ".toml") present.insert(entry.path().stem().string());
  }
  EXPECT_EQ(listed, present);
  EXPECT_GE(listed.size(), 20u);
}

TEST(MalformedProblemTable, ErrorsDifferFromEachOther) {
  // "Each with its own error": no two cases expect the same (key, fragment).
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& c : kCases) {
    EXPECT_TRUE(seen.insert({c.key, c.fragment}).second) << c.file;
  }
}

// The error of one entry of a vector points at that entry: the factories and the plant registry
// pass its index as data (ControllerSpecError::index, PlantSpecError::index). The expected
// line and column are found in the text itself.
struct Where {
  int line = 0, column = 0;
};
Where find_in(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  if (at == std::string::npos) return {};
  Where w{1, 1};
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++w.line;
      w.column = 1;
    } else {
      ++w.column;
    }
  }
  return w;
}

std::string tiny_text() {
  std::ifstream in(std::filesystem::path(UCHOSMA_TESTS_DIR) / "tuner" / "tiny.toml");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void expect_error_at(const std::string& text, const std::string& key, const std::string& fragment,
                     const std::string& at) {
  const Where w = find_in(text, at);
  ASSERT_GT(w.line, 0) << at;
  try {
    (void)uchosma::parse_problem(text, "entries.toml");
    FAIL() << "parsed without error";
  } catch (const uchosma::ProblemError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(e.reason().find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), w.line) << e.what();
    EXPECT_EQ(e.column(), w.column) << e.what();
  }
}

TEST(ProblemFile, AnEntrysErrorPointsAtTheEntry) {
  std::string text = tiny_text();
  const std::string k = "k = [2.0, 3.0]";
  ASSERT_NE(text.find(k), std::string::npos);
  expect_error_at(std::string(text).replace(text.find(k), k.size(), "k = [2.0, -3.0]"), "controller.k",
                  "entry 2 = -3 must be > 0", "-3.0]");
  // The reference's second expression is not a function of t only (counted from 1, as above).
  const std::string plant = "[disturbance]";
  const std::string with_reference =
      std::string(text).replace(text.find(plant), plant.size(), "[reference]\nr = [\"0\", \"x1\", \"0\"]\n\n[disturbance]");
  expect_error_at(with_reference, "reference.r", "entry 2: ", "\"x1\"");
}

TEST(ProblemFile, MissingFileIsAProblemError) {
  EXPECT_THROW((void)uchosma::load_problem(bad_dir() / "does_not_exist.toml"), uchosma::ProblemError);
}

}  // namespace
