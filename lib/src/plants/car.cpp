// `car` plant, paper Sec. 4.2 (lib/include/uchosma/plants/car.hpp has the derivation).
#include "uchosma/plants/car.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "plants/box_rates.hpp"
#include "uchosma/expr/interval_scalar.hpp"

namespace uchosma {

CarPlant::CarPlant(const CarParams& params, Expression d) : p_(params), d_(std::move(d)) {
  if (d_.n_states() != 4 && d_.n_states() != 0)
    throw std::invalid_argument("car: disturbance must be an expression over t, x1..x4");
  if (!(p_.speed > 0.0) || !(p_.wheelbase > 0.0))
    throw std::invalid_argument("car: speed and wheelbase must be positive");
  model_.V = p_.speed;
  model_.L = p_.wheelbase;
  model_.a = p_.path_amplitude;
  model_.w = p_.path_frequency;
  model_.c = p_.path_offset;
  model_.chain_channel = p_.disturbance_channel == CarParams::DisturbanceChannel::chain;
  // Channel "chain": F = d exactly (car.hpp); "steering_rate": F = g1 d, g1 a function of the
  // state with no symbolic form here.
  rate_ = model_.chain_channel
              ? LumpedRateSlot::of(Expression(), Expression("1", 4), d_, 4)
              : LumpedRateSlot::none("with disturbance_channel = \"steering_rate\" the car's lumped disturbance g1 d has no symbolic rate");
}

double CarPlant::path(double X, int k) const {
  const double a = p_.path_amplitude, w = p_.path_frequency;
  const double s = std::sin(w * X), c = std::cos(w * X);
  switch (k) {
    case 0: return a * s + p_.path_offset;
    case 1: return a * w * c;
    case 2: return -a * w * w * s;
    case 3: return -a * w * w * w * c;
    default: throw std::invalid_argument("car: path derivative order must be 0..3");
  }
}

// A simulation step asks for e (chain_from_state), the actuator map (f, g1), g1 again in rhs and
// the partial derivatives (chain_rate) at one state x: a per-thread single-entry memo keyed by
// the plant's parameters and x computes the model's local terms once per step (exact: the same
// values).
const CarModel::Local<double>& CarPlant::local(const double* x) const {
  struct Memo {
    double key[9];
    CarModel::Local<double> value;
    bool valid = false;
  };
  thread_local Memo m;
  const double key[9] = {p_.speed, p_.wheelbase, p_.path_amplitude, p_.path_frequency,
                         p_.path_offset, x[0], x[1], x[2], x[3]};
  bool hit = m.valid;
  for (int i = 0; hit && i < 9; ++i) hit = m.key[i] == key[i];
  if (!hit) {
    m.value = CarModel::local(model_, x);
    for (int i = 0; i < 9; ++i) m.key[i] = key[i];
    m.valid = true;
  }
  return m.value;
}

CarChainTerms CarPlant::chain_terms(const double* x) const {
  const CarModel::Local<double>& q = local(x);
  return {{q.e[0], q.e[1], q.e[2]}, q.f, q.g1};
}

std::vector<const Expression*> CarPlant::time_expressions() const {
  return {&d_};
}

LanePlant CarPlant::lane_plant() const {
  LanePlant l;
  l.kind = LanePlant::Kind::car;
  l.car = model_;
  l.disturbance = &d_;
  return l;
}

void CarPlant::state_from_chain(double /*t*/, const double* e, double* x) const {
  const double V = p_.speed, L = p_.wheelbase;
  const double G0 = path(0.0, 0), G1 = path(0.0, 1), G2 = path(0.0, 2);
  const double rho = std::sqrt(1.0 + G1 * G1);
  const double s = e[1] / (V * rho);
  if (!std::isfinite(s) || !(std::abs(s) < 1.0) || !std::isfinite(e[0]) || !std::isfinite(e[2])) {
    std::ostringstream msg;
    msg << "car: chain state (" << e[0] << ", " << e[1] << ", " << e[2]
        << ") is not reachable: |e2| must be below V*sqrt(1 + G'(0)^2) = " << V * rho;
    throw PlantDomainError(msg.str());
  }
  const double psi = std::atan(G1) + std::asin(s);
  const double cp = std::cos(psi), sp = std::sin(psi);
  const double A = cp + G1 * sp;  // = rho cos(asin s) > 0
  const double omega = (e[2] / V + V * G2 * cp * cp) / A;
  x[0] = 0.0;
  x[1] = e[0] + G0;
  x[2] = psi;
  x[3] = std::atan(L * omega / V);
}

void CarPlant::chain_from_state(double /*t*/, const double* x, double* e) const {
  CarModel::chain(model_, nullptr, local(x), x, e);
}

void CarPlant::actuator_from_chain(double /*t*/, const double* x, const double* v,
                                   double* u) const {
  CarModel::actuator(model_, nullptr, local(x), x, v, u);
}

std::string CarPlant::singular_input_map(double t, const double* x) const {
  return singular_where("g1", local(x).g1, t, x);
}

void CarPlant::rhs(double t, const double* x, const double* u, double* dx) const {
  const double d = d_(t, x);
  CarModel::rhs(model_, nullptr, local(x), x, u, &d, dx);
}

void CarPlant::chain_rate(double /*t*/, const double* x, const double* dx, double* de) const {
  CarModel::chain_rate(model_, nullptr, local(x), x, dx, de);
}

std::string CarPlant::describe() const {
  std::ostringstream s;
  s << "car (paper Sec. 4.2), order 3: X' = V cos psi, Y' = V sin psi, psi' = (V/L) tan theta, "
       "theta' = u; V="
    << p_.speed << " L=" << p_.wheelbase << ", path G(X) = " << p_.path_amplitude << " sin("
    << p_.path_frequency << " X) + " << p_.path_offset
    << "; e1 = Y - G(X), e3' = f + g1 theta'; actuator u = (v - f)/g1; d = " << d_.text()
    << (p_.disturbance_channel == CarParams::DisturbanceChannel::chain
            ? " matched in chain coordinates (e3' = v + d), lumped disturbance F = d"
            : " on the steering rate (theta' = u + d), lumped disturbance F = g1 d");
  return s.str();
}

std::optional<BoxRates> CarPlant::box_rates(int loop, const std::vector<expr::Interval>& x, double t_hi, double u_max,
                                            std::string* why) const {
  using IS = expr::IntervalScalar;
  auto fail = [&](const std::string& w) -> std::optional<BoxRates> {
    if (why) *why = "car: " + w;
    return std::nullopt;
  };
  if (loop != 0) return fail(fmt::format("no loop {} (the car has one loop)", loop));
  const std::optional<IS> d = model_box_disturbance("car", d_, 4, x, t_hi, u_max, why);
  if (!d) return std::nullopt;
  const std::string where = fmt::format(" on {} with |u| <= {:.6g}", box_description(x, t_hi), u_max);
  IS xi[4];
  for (int j = 0; j < 4; ++j) xi[j] = IS(x[static_cast<std::size_t>(j)]);
  const CarModel::Local<IS> l = CarModel::local(model_, xi);
  if (!l.omega.enclosed())
    return fail("omega = (V/L) tan theta has no finite enclosure" + where + " (theta = x4 reaches +-pi/2, a pole of tan)");
  const IS u(-u_max, u_max);
  IS dx[4], de[3];
  CarModel::rhs(model_, nullptr, l, xi, &u, &*d, dx);
  CarModel::chain_rate(model_, nullptr, l, xi, dx, de);
  static const char* const names[4] = {"X' = V cos psi", "Y' = V sin psi", "psi' = omega", "theta'"};
  for (int j = 0; j < 4; ++j) {
    if (dx[j].enclosed()) continue;
    std::string w = std::string(names[j]) + " has no finite enclosure" + where;
    if (j == 3 && model_.chain_channel)
      w += " (theta' = u + d / g1 and g1 = V A (V/L) / cos^2 theta reaches 0: A = cos psi + G'(X) sin psi, the heading "
           "at a right angle to the path's tangent)";
    return fail(w);
  }
  if (!de[2].enclosed()) return fail("the chain's last rate e3' has no finite enclosure" + where);
  BoxRates out;
  for (const IS& v : dx) out.dx.push_back(v.interval());
  out.last_rate = de[2].interval();
  return out;
}

}  // namespace uchosma
