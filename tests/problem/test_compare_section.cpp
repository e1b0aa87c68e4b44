// The [compare] section (problems/README.md): [compare.LABEL] tables read exactly like [controller]
// (same checks and positions, per-loop sub-tables), `kinds` choosing and ordering the rows,
// registry examples for kinds without a table, and the names of uchosma-verify --compare.
#include <gtest/gtest.h>

#include <string>

#include "uchosma/problem/comparison.hpp"
#include "uchosma/problem/problem_file.hpp"

namespace {

using namespace uchosma;

// Line numbers in the tests below count from the first line of this text (line 1: name).
const std::string kArm = R"toml(name = "arm"
[plant]
kind = "robot_arm"
[disturbance]
d = "2 + 4*sin(t/2)"
Delta = 8.0
[controller]
kind = "uchosma"
alpha = 0.5
k = [5.0, 6.0]
eta = [1.0, 1.0]
lambda = [4.4, 3.0]
mu = [2.0, 4.0]
)toml";

Problem parse(const std::string& compare) { return parse_problem(kArm + compare, "arm.toml"); }

ProblemError parse_error(const std::string& compare) {
  try {
    parse(compare);
  } catch (const ProblemError& e) {
    return e;
  }
  ADD_FAILURE() << "no ProblemError for:\n" << compare;
  return ProblemError("", 0, 0, "", "");
}

TEST(CompareSection, AbsentMeansNoComparison) {
  const Problem p = parse("");
  EXPECT_FALSE(p.compare.present);
  EXPECT_TRUE(p.compare.entries.empty());
  ASSERT_EQ(p.file_controllers.size(), 1u);
  EXPECT_TRUE(same_controller(p.file_controllers[0], p.controllers[0]));
}

TEST(CompareSection, TablesInFileOrderKindDefaultsToLabel) {
  const Problem p = parse(R"toml([compare.twisting]
K = [10.0, 5.0]
[compare.ctsmc]
k = [10.0, 5.0]
L = 5.0
alpha = 1.0
[compare.slow]
kind = "linear"
k = [1.0, 2.0]
)toml");
  ASSERT_TRUE(p.compare.present);
  ASSERT_EQ(p.compare.entries.size(), 3u);
  EXPECT_EQ(p.compare.entries[0].label, "twisting");  // file order, not alphabetical
  EXPECT_EQ(p.compare.entries[1].label, "ctsmc");
  EXPECT_EQ(p.compare.entries[2].label, "slow");
  EXPECT_EQ(p.compare.entries[0].controllers.at(0).kind, "twisting");
  EXPECT_EQ(p.compare.entries[0].controllers.at(0).params.at("K"), (std::vector<double>{10.0, 5.0}));
  EXPECT_EQ(p.compare.entries[2].controllers.at(0).kind, "linear");
  EXPECT_FALSE(p.compare.entries[0].example_gains);
}

TEST(CompareSection, KindsChoosesOrdersAndFallsBackToRegistryExamples) {
  const Problem p = parse(R"toml([compare]
kinds = ["linear", "twisting"]
[compare.twisting]
K = [12.0, 6.0]
[compare.ctsmc]
k = [10.0, 5.0]
L = 5.0
alpha = 1.0
)toml");
  ASSERT_EQ(p.compare.entries.size(), 2u);
  EXPECT_EQ(p.compare.entries[0].label, "linear");
  EXPECT_TRUE(p.compare.entries[0].example_gains);
  EXPECT_EQ(p.compare.entries[0].controllers.at(0).kind, "linear");
  EXPECT_EQ(p.compare.entries[1].label, "twisting");
  EXPECT_FALSE(p.compare.entries[1].example_gains);
  EXPECT_EQ(p.compare.entries[1].controllers.at(0).params.at("K"), (std::vector<double>{12.0, 6.0}));
  EXPECT_EQ(p.compare.tables.size(), 2u);  // ctsmc is read (and checked) but not chosen
}

TEST(CompareSection, CommandLineNamesResolveLabelsAndKinds) {
  const Problem p = parse("[compare.mine]\nkind = \"twisting\"\nK = [20.0, 8.0]\n");
  const auto rows = resolve_comparison(p, {"mine", "ctsmc"});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].controllers.at(0).params.at("K"), (std::vector<double>{20.0, 8.0}));
  EXPECT_TRUE(rows[1].example_gains);
  EXPECT_EQ(rows[1].controllers.at(0).kind, "ctsmc");
  EXPECT_THROW(resolve_comparison(p, {"twistin"}), std::invalid_argument);
  EXPECT_THROW(resolve_comparison(p, {"mine", "mine"}), std::invalid_argument);
  try {
    resolve_comparison(p, {"ctsmc", "twistin"});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("entry 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean 'twisting'"), std::string::npos) << e.what();
  }
}

TEST(CompareSection, HelicopterPerLoopSubTables) {
  const std::string text = R"toml(name = "heli"
[plant]
kind = "helicopter"
[disturbance]
Delta = 2.6
[controller]
kind = "uchosma"
alpha = 0.5
k = [10.0, 5.0]
eta = [1.0, 2.0]
lambda = [2.0, 4.0]
mu = [1.0, 1.0]
[compare.soft]
kind = "uchosma"
alpha = 0.5
k = [0.2, 0.15]
eta = [2.0, 4.0]
lambda = [9.0, 6.0]
mu = [1.0, 1.0]
[compare.soft.yaw]
k = [0.3, 0.2]
[compare.mixed.pitch]
kind = "linear"
k = [4.0, 4.0]
[compare.mixed.yaw]
kind = "bhat_bernstein"
alpha = 0.5
k = [4.0, 4.0]
)toml";
  const Problem p = parse_problem(text, "heli.toml");
  ASSERT_EQ(p.compare.entries.size(), 2u);
  const auto& soft = p.compare.entries[0].controllers;
  ASSERT_EQ(soft.size(), 2u);
  EXPECT_EQ(soft[0].params.at("k"), (std::vector<double>{0.2, 0.15}));
  EXPECT_EQ(soft[1].params.at("k"), (std::vector<double>{0.3, 0.2}));
  EXPECT_EQ(soft[1].params.at("lambda"), (std::vector<double>{9.0, 6.0}));  // inherited
  const auto& mixed = p.compare.entries[1].controllers;
  EXPECT_EQ(mixed.at(0).kind, "linear");
  EXPECT_EQ(mixed.at(1).kind, "bhat_bernstein");

  // A wrong loop name in a compare table is reported like one in [controller].
  try {
    parse_problem(text + "[compare.soft.roll]\nk = [1.0, 1.0]\n", "heli.toml");
    ADD_FAILURE() << "no error";
  } catch (const ProblemError& e) {
    EXPECT_EQ(e.key(), "compare.soft.roll");
    EXPECT_NE(e.reason().find("must name a loop"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 29);
  }
}

struct Malformed {
  const char* name;
  const char* compare;   ///< appended after kArm (which ends at line 13)
  const char* key;
  const char* fragment;
  int line;
};

class CompareMalformed : public ::testing::TestWithParam<Malformed> {};

TEST_P(CompareMalformed, NamesKeyReasonAndLine) {
  const Malformed& m = GetParam();
  const ProblemError e = parse_error(m.compare);
  EXPECT_EQ(e.key(), m.key) << e.what();
  EXPECT_NE(e.reason().find(m.fragment), std::string::npos) << e.what();
  EXPECT_EQ(e.line(), m.line) << e.what();
  EXPECT_EQ(e.file().string(), "arm.toml");
}

const Malformed kMalformed[] = {
    {"unknown_key_in_table", "[compare.twisting]\nK2 = [10.0, 5.0]\n", "compare.twisting.K2", "did you mean 'K'", 15},
    {"missing_required_gain", "[compare.twisting]\n", "compare.twisting.K", "missing required", 14},
    {"wrong_length", "[compare.ctsmc]\nk = [10.0]\nL = 5.0\nalpha = 1.0\n", "compare.ctsmc.k", "expected 2 values", 15},
    {"bad_gain_entry", "[compare.twisting]\nK = [5.0, 10.0]\n", "compare.twisting.K", "K1 > K2", 15},
    {"label_not_a_kind", "[compare.fast]\nk = [1.0, 2.0]\n", "compare.fast", "is not a controller kind", 14},
    {"unknown_kind", "[compare.fast]\nkind = \"twistng\"\n", "compare.fast.kind", "did you mean 'twisting'", 15},
    {"unknown_key_in_compare", "[compare]\nkind = [\"twisting\"]\n", "compare.kind", "did you mean 'kinds'", 15},
    {"kinds_unknown_name", "[compare]\nkinds = [\"ctsmc\", \"twistin\"]\n", "compare.kinds", "entry 2: 'twistin' is neither", 15},
    {"kinds_twice", "[compare]\nkinds = [\"ctsmc\", \"ctsmc\"]\n", "compare.kinds", "listed twice", 15},
    {"kinds_not_strings", "[compare]\nkinds = [1, 2]\n", "compare.kinds", "expected a string", 15},
    {"example_for_unsupported_order", "[compare]\nkinds = [\"sta\"]\n", "compare.kinds", "no example gains for a loop of order 2", 15},
    {"sub_table_not_a_loop", "[compare.twisting]\nK = [10.0, 5.0]\n[compare.twisting.pitch]\nK = [1.0, 0.5]\n",
     "compare.twisting.pitch", "must name a loop", 16},
    {"variant_of_kind_without_variants", "[compare.twisting]\nK = [10.0, 5.0]\nvariant = \"printed_4_1\"\n",
     "compare.twisting.variant", "has no variants", 16},
};

INSTANTIATE_TEST_SUITE_P(All, CompareMalformed, ::testing::ValuesIn(kMalformed),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
