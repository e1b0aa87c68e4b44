// PlantSpec validation: each malformed spec gets its own error naming section, key and reason.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "uchosma/plants/registry.hpp"

namespace uchosma {
namespace {

using ::testing::HasSubstr;

struct SpecCase {
  std::string name;
  PlantSpec spec;
  std::string section, key, reason;
};

PlantSpec make(std::string kind, std::map<std::string, PlantValue> params,
               std::string d = "0", std::vector<std::string> ref = {}) {
  PlantSpec s;
  s.kind = std::move(kind);
  s.params = std::move(params);
  s.disturbance = std::move(d);
  s.reference = std::move(ref);
  return s;
}

const double kInf = std::numeric_limits<double>::infinity();

std::vector<SpecCase> cases() {
  return {
      {"unknown_kind", make("pendulum", {}), "plant", "kind", "unknown plant kind 'pendulum'"},
      {"chain_missing_order", make("chain", {}), "plant", "order", "missing required key"},
      {"chain_order_zero", make("chain", {{"order", 0.0}}), "plant", "order", "must be positive"},
      {"chain_order_fraction", make("chain", {{"order", 2.5}}), "plant", "order", "integer"},
      {"chain_order_string", make("chain", {{"order", std::string("2")}}), "plant", "order",
       "expected a number"},
      {"chain_f_number", make("chain", {{"order", 2.0}, {"f", 1.0}}), "plant", "f", "expected a string"},
      {"chain_f_syntax", make("chain", {{"order", 2.0}, {"f", std::string("x1 +* 2")}}), "plant", "f",
       "position"},
      {"chain_g_unknown_var", make("chain", {{"order", 2.0}, {"g", std::string("1 + x3")}}), "plant",
       "g", "'x3'"},
      {"chain_g_empty", make("chain", {{"order", 1.0}, {"g", std::string("")}}), "plant", "g", "empty"},
      {"chain_d_syntax", make("chain", {{"order", 2.0}}, "sin(t"), "disturbance", "d", "syntax error"},
      {"chain_reference_length", make("chain", {{"order", 2.0}}, "0", {"sin(t)", "cos(t)"}),
       "reference", "r", "expected 3 expressions"},
      {"chain_reference_state", make("chain", {{"order", 1.0}}, "0", {"x1", "0"}), "reference", "r",
       "'x1'"},
      {"robot_arm_negative_mass", make("robot_arm", {{"m", -3.0}}), "plant", "m", "must be positive"},
      {"robot_arm_nan_length", make("robot_arm", {{"l", std::nan("")}}), "plant", "l", "finite"},
      {"robot_arm_inf_true_inertia", make("robot_arm", {{"true_inertia", kInf}}), "plant",
       "true_inertia", "finite"},
      {"robot_arm_reference_length", make("robot_arm", {}, "0", {"0", "0"}), "reference", "r",
       "expected 3"},
      {"robot_arm_unknown_key", make("robot_arm", {{"mass", 3.0}}), "plant", "mass", "unknown key"},
      {"car_zero_speed", make("car", {{"speed", 0.0}}), "plant", "speed", "must be positive"},
      {"car_bad_channel", make("car", {{"disturbance_channel", std::string("wheel")}}), "plant",
       "disturbance_channel", "\"steering_rate\""},
      {"car_reference", make("car", {}, "0", {"0", "0", "0", "0"}), "reference", "r", "takes no reference"},
      {"car_d_unknown_var", make("car", {}, "x5"), "disturbance", "d", "'x5'"},
      {"helicopter_zero_Jp", make("helicopter", {{"Jp", 0.0}}), "plant", "Jp", "must be positive"},
      {"helicopter_negative_damping", make("helicopter", {{"By", -0.1}}), "plant", "By",
       "non-negative"},
      {"helicopter_reference", make("helicopter", {}, "0", {"0", "0", "0"}), "reference", "r",
       "pitch_setpoint"},
      {"helicopter_setpoint_string", make("helicopter", {{"yaw_setpoint", std::string("1")}}), "plant",
       "yaw_setpoint", "expected a number"},
  };
}

class PlantSpecErrors : public ::testing::TestWithParam<SpecCase> {};

TEST_P(PlantSpecErrors, NamesSectionKeyAndReason) {
  const SpecCase& c = GetParam();
  try {
    make_plant(c.spec);
    ADD_FAILURE() << "no error";
  } catch (const PlantSpecError& e) {
    EXPECT_EQ(e.section(), c.section);
    EXPECT_EQ(e.key(), c.key);
    EXPECT_THAT(e.what(), HasSubstr(c.reason));
    EXPECT_THAT(e.what(), HasSubstr(c.section + "." + c.key + ": "));
  }
}

INSTANTIATE_TEST_SUITE_P(Malformed, PlantSpecErrors, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

TEST(PlantRegistryValid, DefaultsOfEveryKindBuild) {
  for (const PlantKindInfo& info : plant_registry()) {
    PlantSpec s;
    s.kind = info.kind;
    if (info.kind == "chain") s.params["order"] = 3.0;
    if (info.kind == "state_space") s.params = info.example().params;  // states, f, g, output are required
    const auto p = make_plant(s);
    EXPECT_EQ(p->kind(), info.kind);
  }
}

TEST(PlantRegistryValid, NonPhysicalKeysAcceptZeroAndNegatives) {
  EXPECT_NO_THROW(make_plant(make("car", {{"path_amplitude", 0.0}, {"path_offset", -3.0}})));
  EXPECT_NO_THROW(make_plant(make("helicopter", {{"pitch_setpoint", -0.5}, {"Kpy", 0.0}})));
  EXPECT_NO_THROW(make_plant(make("robot_arm", {{"gravity", 0.0}})));
}

TEST(PlantRegistryValid, FindUnknownKindIsNull) {
  EXPECT_EQ(find_plant_kind("nope"), nullptr);
  ASSERT_NE(find_plant_kind("car"), nullptr);
  EXPECT_EQ(find_plant_kind("car")->kind, "car");
}

}  // namespace
}  // namespace uchosma
