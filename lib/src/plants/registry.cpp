// The plant registry (lib/include/uchosma/plants/registry.hpp). Every kind validates every key
// of its PlantSpec here, so the plant classes can assume valid input; lib/src/plants/KEYS.md
// lists the keys and defaults.
#include "uchosma/plants/registry.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "uchosma/expr/expression.hpp"
#include "uchosma/plants/car.hpp"
#include "uchosma/plants/chain.hpp"
#include "uchosma/plants/helicopter.hpp"
#include "uchosma/plants/robot_arm.hpp"
#include "uchosma/plants/state_space.hpp"

namespace uchosma {
namespace {

std::string fmt_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

enum class Sign { any, positive, non_negative };

/// Reads the [plant] keys of a spec; unknown keys are rejected up front against the kind's list.
class ParamReader {
 public:
  ParamReader(const PlantSpec& spec, const std::vector<PlantParameterInfo>& infos) : spec_(spec) {
    std::set<std::string> known;
    for (const auto& info : infos) known.insert(info.key);
    for (const auto& [key, value] : spec.params) {
      if (!known.count(key)) {
        std::string list;
        for (const auto& info : infos) list += (list.empty() ? "" : ", ") + info.key;
        throw PlantSpecError("plant", key,
                             "unknown key for plant kind '" + spec.kind + "' (known keys: " +
                                 (list.empty() ? "none" : list) + ")");
      }
    }
    for (const auto& info : infos)
      if (info.required && !spec.params.count(info.key))
        throw PlantSpecError("plant", info.key, "missing required key (" + info.meaning + ")");
  }

  bool has(const std::string& key) const { return spec_.params.count(key) > 0; }

  double number(const std::string& key, double fallback, Sign sign = Sign::any) const {
    auto it = spec_.params.find(key);
    if (it == spec_.params.end()) return fallback;
    const double* v = std::get_if<double>(&it->second);
    if (!v) throw PlantSpecError("plant", key, "expected a number, got " + type_name(it->second));
    if (!std::isfinite(*v)) throw PlantSpecError("plant", key, "must be finite, got " + fmt_number(*v));
    if (sign == Sign::positive && !(*v > 0.0))
      throw PlantSpecError("plant", key, "must be positive, got " + fmt_number(*v));
    if (sign == Sign::non_negative && !(*v >= 0.0))
      throw PlantSpecError("plant", key, "must be non-negative, got " + fmt_number(*v));
    return *v;
  }

  std::string string(const std::string& key, const std::string& fallback) const {
    auto it = spec_.params.find(key);
    if (it == spec_.params.end()) return fallback;
    const std::string* v = std::get_if<std::string>(&it->second);
    if (!v) throw PlantSpecError("plant", key, "expected a string, got " + type_name(it->second));
    return *v;
  }

  /// A list of strings (required: the caller checked `has`).
  std::vector<std::string> strings(const std::string& key) const {
    const PlantValue& value = spec_.params.at(key);
    if (const auto* v = std::get_if<std::vector<std::string>>(&value)) return *v;
    if (const auto* v = std::get_if<std::vector<double>>(&value); v && v->empty()) return {};
    throw PlantSpecError("plant", key, "expected a list of strings, got " + type_name(value));
  }

  Expression expression(const std::string& key, const std::string& fallback, int n_states) const {
    const std::string text = string(key, fallback);
    try {
      return Expression(text, n_states);
    } catch (const ExpressionError& e) {
      throw PlantSpecError("plant", key, e.what());
    }
  }

 private:
  static std::string type_name(const PlantValue& v) {
    if (std::holds_alternative<double>(v)) return "a number";
    if (std::holds_alternative<std::string>(v)) return "a string";
    if (std::holds_alternative<std::vector<std::string>>(v)) return "a list of strings";
    return "a list of numbers";
  }
  const PlantSpec& spec_;
};

Expression disturbance(const PlantSpec& spec, int n_states) {
  try {
    return Expression(spec.disturbance, n_states);
  } catch (const ExpressionError& e) {
    throw PlantSpecError("disturbance", "d", e.what());
  }
}

/// r = [r, r', ..., r^(order)] as expressions in t alone; empty when no reference is given.
std::vector<Expression> reference(const PlantSpec& spec, int order) {
  std::vector<Expression> r;
  if (spec.reference.empty()) return r;
  if (static_cast<int>(spec.reference.size()) != order + 1)
    throw PlantSpecError("reference", "r",
                         "expected " + std::to_string(order + 1) +
                             " expressions [r, r', ..., r^(" + std::to_string(order) +
                             ")] for order " + std::to_string(order) + ", got " +
                             std::to_string(spec.reference.size()));
  for (std::size_t i = 0; i < spec.reference.size(); ++i) {
    try {
      r.emplace_back(spec.reference[i], 0);
    } catch (const ExpressionError& e) {
      throw PlantSpecError("reference", "r",
                           "entry " + std::to_string(i + 1) + ": " + e.what() + " (a reference is a function of t only)",
                           i);
    }
  }
  return r;
}

void no_reference(const PlantSpec& spec, const std::string& why) {
  if (!spec.reference.empty())
    throw PlantSpecError("reference", "r", "plant kind '" + spec.kind + "' takes no reference: " + why);
}

// ---------------------------------------------------------------------------------------------
std::vector<PlantParameterInfo> chain_params() {
  return {{"order", "chain order n (integer >= 1)", true},
          {"f", "drift f(t, x1..xn), expression (default \"0\"); part of the lumped disturbance", false},
          {"g", "input gain g(t, x1..xn), expression (default \"1\")", false}};
}

std::shared_ptr<const Plant> make_chain(const PlantSpec& spec) {
  const ParamReader r(spec, chain_params());
  const double order_d = r.number("order", 0.0, Sign::positive);
  if (order_d != std::floor(order_d) || order_d > 64)
    throw PlantSpecError("plant", "order", "must be an integer in 1..64, got " + fmt_number(order_d));
  const int n = static_cast<int>(order_d);
  Expression f = r.expression("f", "0", n);
  Expression g = r.expression("g", "1", n);
  Expression d = disturbance(spec, n);
  std::vector<Expression> ref = reference(spec, n);
  return std::make_shared<ChainPlant>(n, std::move(f), std::move(g), std::move(d), std::move(ref));
}

PlantSpec chain_example() {
  PlantSpec s;
  s.kind = "chain";
  s.params = {{"order", 2.0}, {"f", std::string("-0.5*x2 + sin(x1)")},
              {"g", std::string("2 + cos(x1)")}};
  s.disturbance = "2 + 4*sin(t/2) + 0.6*sin(10*t)";
  s.reference = {"sin(t)^2", "sin(2*t)", "2*cos(2*t)"};
  return s;
}

// ---------------------------------------------------------------------------------------------
std::vector<PlantParameterInfo> state_space_params() {
  return {{"states", "names of the physical states, a list of strings (used in f, g, output and d)", true},
          {"f", "drift f(t, x), one expression per state", true},
          {"g", "input vector field g(t, x), one expression per state", true},
          {"output", "the controlled output y = h(t, x), an expression", true}};
}

std::shared_ptr<const Plant> make_state_space(const PlantSpec& spec) {
  const ParamReader r(spec, state_space_params());
  StateSpaceInput in;
  in.states = r.strings("states");
  in.f = r.strings("f");
  in.g = r.strings("g");
  in.output = r.string("output", "");
  in.disturbance = spec.disturbance;
  StateSpaceNormalForm form;
  try {
    form = state_space_normal_form(in);
  } catch (const StateSpaceError& e) {
    if (e.key() == "d") throw PlantSpecError("disturbance", "d", e.what());
    if (e.index() < 0) throw PlantSpecError("plant", e.key(), e.what());
    const auto i = static_cast<std::size_t>(e.index());
    throw PlantSpecError("plant", e.key(), "entry " + std::to_string(i + 1) + ": " + e.what(), i);
  }
  std::vector<Expression> ref = reference(spec, form.relative_degree);
  return std::make_shared<StateSpacePlant>(in.states, std::move(form), std::move(ref));
}

PlantSpec state_space_example() {
  PlantSpec s;  // a pendulum driven through a first-order actuator (relative degree 3)
  s.kind = "state_space";
  s.params = {{"states", std::vector<std::string>{"theta", "omega", "i"}},
              {"f", std::vector<std::string>{"omega", "-9.81*sin(theta) - 0.1*omega + 2*i", "-5*i"}},
              {"g", std::vector<std::string>{"0", "0", "4"}},
              {"output", std::string("theta")}};
  s.disturbance = "0.2*sin(t)";
  return s;
}

// ---------------------------------------------------------------------------------------------
std::vector<PlantParameterInfo> robot_arm_params() {
  return {{"m", "link mass [kg], nominal (default 3)", false},
          {"l", "link length [m], nominal (default 1)", false},
          {"inertia", "moment of inertia I [kg m^2], nominal (default 0.5)", false},
          {"gravity", "gravitational acceleration g [m/s^2] (default 9.8)", false},
          {"true_m", "mass used by the dynamics (default: m)", false},
          {"true_l", "length used by the dynamics (default: l)", false},
          {"true_inertia", "inertia used by the dynamics (default: inertia)", false}};
}

std::shared_ptr<const Plant> make_robot_arm(const PlantSpec& spec) {
  const ParamReader r(spec, robot_arm_params());
  RobotArmParams p;
  p.m = r.number("m", p.m, Sign::positive);
  p.l = r.number("l", p.l, Sign::positive);
  p.inertia = r.number("inertia", p.inertia, Sign::non_negative);
  p.gravity = r.number("gravity", p.gravity, Sign::non_negative);
  p.true_m = r.number("true_m", p.m, Sign::positive);
  p.true_l = r.number("true_l", p.l, Sign::positive);
  p.true_inertia = r.number("true_inertia", p.inertia, Sign::non_negative);
  return std::make_shared<RobotArmPlant>(p, disturbance(spec, 2), reference(spec, 2));
}

PlantSpec robot_arm_example() {
  PlantSpec s;
  s.kind = "robot_arm";
  s.disturbance = "2 + 4*sin(t/2) + 0.6*sin(10*t)";  // paper Sec. 4.1
  s.reference = {"sin(t)^2", "sin(2*t)", "2*cos(2*t)"};
  return s;
}

// ---------------------------------------------------------------------------------------------
std::vector<PlantParameterInfo> car_params() {
  return {{"speed", "longitudinal speed V [m/s] (default 10)", false},
          {"wheelbase", "distance between the axles L [m] (default 5)", false},
          {"path_amplitude", "a in the path y = a sin(w x) + c [m] (default 10)", false},
          {"path_frequency", "w in the path [1/m] (default 0.05)", false},
          {"path_offset", "c in the path [m] (default 5)", false},
          {"disturbance_channel",
           "\"chain\" (default: e3' = v + d) or \"steering_rate\" (theta' = u + d)", false}};
}

std::shared_ptr<const Plant> make_car(const PlantSpec& spec) {
  const ParamReader r(spec, car_params());
  no_reference(spec, "the path is set by the path_* keys");
  CarParams p;
  p.speed = r.number("speed", p.speed, Sign::positive);
  p.wheelbase = r.number("wheelbase", p.wheelbase, Sign::positive);
  p.path_amplitude = r.number("path_amplitude", p.path_amplitude);
  p.path_frequency = r.number("path_frequency", p.path_frequency);
  p.path_offset = r.number("path_offset", p.path_offset);
  const std::string channel = r.string("disturbance_channel", "chain");
  if (channel == "chain")
    p.disturbance_channel = CarParams::DisturbanceChannel::chain;
  else if (channel == "steering_rate")
    p.disturbance_channel = CarParams::DisturbanceChannel::steering_rate;
  else
    throw PlantSpecError("plant", "disturbance_channel",
                         "expected \"chain\" or \"steering_rate\", got \"" + channel + "\"");
  return std::make_shared<CarPlant>(p, disturbance(spec, 4));
}

PlantSpec car_example() {
  PlantSpec s;
  s.kind = "car";
  s.disturbance = "2 + 0.2*sin(t)";  // paper Sec. 4.2
  return s;
}

// ---------------------------------------------------------------------------------------------
std::vector<PlantParameterInfo> helicopter_params() {
  return {{"Kpp", "thrust torque constant, pitch motor [N m/V] (default 0.204)", false},
          {"Kyy", "thrust torque constant, yaw motor [N m/V] (default 0.072)", false},
          {"Kpy", "cross torque on pitch from yaw motor [N m/V] (default 0.0068)", false},
          {"Kyp", "cross torque on yaw from pitch motor [N m/V] (default 0.0219)", false},
          {"Bp", "damping about pitch (default 0.8)", false},
          {"By", "damping about yaw (default 0.318)", false},
          {"Mh", "mass of the helicopter [kg] (default 1.3872; not used by eq. 29)", false},
          {"d1", "pitch motor distance from hinge [m] (default 0.186)", false},
          {"d2", "yaw motor distance from hinge [m] (default 0.186)", false},
          {"Jp", "moment of inertia about pitch [kg m^2] (default 0.0384)", false},
          {"Jy", "moment of inertia about yaw [kg m^2] (default 0.0432)", false},
          {"Mp", "moving mass about pitch [kg] (default 0.633)", false},
          {"My", "moving mass about yaw [kg] (default 0.667)", false},
          {"gravity", "g [m/s^2] (default 9.8)", false},
          {"pitch_setpoint", "constant pitch set-point r_p [rad] (default 0)", false},
          {"yaw_setpoint", "constant yaw set-point r_y [rad] (default 0)", false}};
}

std::shared_ptr<const Plant> make_helicopter(const PlantSpec& spec) {
  const ParamReader r(spec, helicopter_params());
  no_reference(spec, "use the keys pitch_setpoint and yaw_setpoint");
  HelicopterParams p;
  p.Kpp = r.number("Kpp", p.Kpp, Sign::positive);
  p.Kyy = r.number("Kyy", p.Kyy, Sign::positive);
  p.Kpy = r.number("Kpy", p.Kpy, Sign::non_negative);
  p.Kyp = r.number("Kyp", p.Kyp, Sign::non_negative);
  p.Bp = r.number("Bp", p.Bp, Sign::non_negative);
  p.By = r.number("By", p.By, Sign::non_negative);
  p.Mh = r.number("Mh", p.Mh, Sign::positive);
  p.d1 = r.number("d1", p.d1, Sign::positive);
  p.d2 = r.number("d2", p.d2, Sign::positive);
  p.Jp = r.number("Jp", p.Jp, Sign::positive);
  p.Jy = r.number("Jy", p.Jy, Sign::positive);
  p.Mp = r.number("Mp", p.Mp, Sign::positive);
  p.My = r.number("My", p.My, Sign::positive);
  p.gravity = r.number("gravity", p.gravity, Sign::non_negative);
  p.pitch_setpoint = r.number("pitch_setpoint", p.pitch_setpoint);
  p.yaw_setpoint = r.number("yaw_setpoint", p.yaw_setpoint);
  return std::make_shared<HelicopterPlant>(p, disturbance(spec, 4));
}

PlantSpec helicopter_example() {
  PlantSpec s;
  s.kind = "helicopter";
  s.params = {{"pitch_setpoint", 0.3}, {"yaw_setpoint", -0.5}};
  s.disturbance = "0.1*sin(t)";
  return s;
}

}  // namespace

const std::vector<PlantKindInfo>& plant_registry() {
  static const std::vector<PlantKindInfo> registry = {
      {"chain",
       "chain of integrators x_n' = f(t,x) + g(t,x)(u + d), optional reference; F = f + g d",
       chain_params(), make_chain, chain_example},
      {"state_space",
       "x' = f(t,x) + g(t,x)(u + d) with output y = h(t,x); relative degree r and the chain "
       "e_k = L_f^(k-1) h found symbolically; F = L_f^r h + L_g L_f^(r-1) h d",
       state_space_params(), make_state_space, state_space_example},
      {"robot_arm",
       "single-link manipulator of paper Sec. 4.1 (eq. 27) with the linearising input; F = d "
       "(+ mismatch)",
       robot_arm_params(), make_robot_arm, robot_arm_example},
      {"car",
       "kinematic car of paper Sec. 4.2 following y = a sin(w x) + c, relative degree 3; F = d",
       car_params(), make_car, car_example},
      {"helicopter",
       "2-DOF helicopter of paper Sec. 4.3 (eq. 29, Table 1), pitch and yaw loops of order 2",
       helicopter_params(), make_helicopter, helicopter_example},
  };
  return registry;
}

const PlantKindInfo* find_plant_kind(const std::string& kind) {
  for (const PlantKindInfo& info : plant_registry())
    if (info.kind == kind) return &info;
  return nullptr;
}

std::shared_ptr<const Plant> make_plant(const PlantSpec& spec) {
  const PlantKindInfo* info = find_plant_kind(spec.kind);
  if (!info) {
    std::string known;
    for (const PlantKindInfo& k : plant_registry()) known += (known.empty() ? "" : ", ") + k.kind;
    throw PlantSpecError("plant", "kind", "unknown plant kind '" + spec.kind + "' (known: " + known + ")");
  }
  return info->make(spec);
}

}  // namespace uchosma
