// `helicopter` plant, paper Sec. 4.3 eq. (29) (lib/include/uchosma/plants/helicopter.hpp).
#include "uchosma/plants/helicopter.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "plants/box_rates.hpp"
#include "uchosma/expr/interval_scalar.hpp"

namespace uchosma {

HelicopterPlant::HelicopterPlant(const HelicopterParams& params, Expression d)
    : p_(params), d_(std::move(d)) {
  if (d_.n_states() != 4 && d_.n_states() != 0)
    throw std::invalid_argument("helicopter: disturbance must be an expression over t, x1..x4");
  if (!(p_.Kpp > 0.0) || !(p_.Kyy > 0.0) || !(p_.Jp > 0.0) || !(p_.Jy > 0.0))
    throw std::invalid_argument("helicopter: Kpp, Kyy, Jp, Jy must be positive");
  const HelicopterParams& p = p_;
  model_ = {p.Kpp, p.Kyy, p.Kpy, p.Kyp, p.Bp, p.By, p.Jp, p.Jy,
            p.My * p.gravity * p.d2 - p.Mp * p.gravity * p.d1,
            p.My * p.d2 * p.d2 + p.Mp * p.d1 * p.d1,
            2.0 * (p.Mp * p.d1 * p.d1 + p.My * p.d2 * p.d2),
            p.pitch_setpoint, p.yaw_setpoint};
  rate_ = LumpedRateSlot::none("the helicopter's lumped disturbances depend on the chain inputs v (the cross torques K_py V_y, K_yp V_p)");
}

std::vector<const Expression*> HelicopterPlant::time_expressions() const {
  return {&d_};
}

LanePlant HelicopterPlant::lane_plant() const {
  LanePlant l;
  l.kind = LanePlant::Kind::helicopter;
  l.helicopter = model_;
  l.disturbance = &d_;
  return l;
}

void HelicopterPlant::state_from_chain(double /*t*/, const double* e, double* x) const {
  x[0] = e[0] + p_.pitch_setpoint;
  x[1] = e[1];
  x[2] = e[2] + p_.yaw_setpoint;
  x[3] = e[3];
}

void HelicopterPlant::chain_from_state(double /*t*/, const double* x, double* e) const {
  HelicopterModel::chain(model_, nullptr, HelicopterModel::Local<double>{}, x, e);  // no trig
}

void HelicopterPlant::actuator_from_chain(double /*t*/, const double* x, const double* v,
                                          double* u) const {
  HelicopterModel::actuator(model_, nullptr, HelicopterModel::Local<double>{}, x, v, u);  // no trig
}

void HelicopterPlant::rhs(double t, const double* x, const double* u, double* dx) const {
  const double d = d_(t, x);
  HelicopterModel::rhs(model_, nullptr, HelicopterModel::local(model_, x), x, u, &d, dx);
}

void HelicopterPlant::chain_rate(double /*t*/, const double* x, const double* dx,
                                 double* de) const {
  HelicopterModel::chain_rate(model_, nullptr, HelicopterModel::Local<double>{}, x, dx, de);
}

std::string HelicopterPlant::describe() const {
  std::ostringstream s;
  s << "helicopter (paper eq. 29, Table 1), loops pitch (order 2) and yaw (order 2); inputs V_p, V_y "
       "with tau1 = Kpp Vp + Kpy Vy, tau2 = Kyp Vp + Kyy Vy; denominators J_p (pitch), J_y (yaw); "
       "set-points pitch="
    << p_.pitch_setpoint << " yaw=" << p_.yaw_setpoint
    << "; actuator V_p = (Jp/Kpp)(u_p + (Bp/Jp) x2), V_y = (Jy/Kyy)(u_y + (By/Jy) x4); "
       "lumped disturbances F_pitch = zeta1 + d, F_yaw = zeta2 + d (eqs. 30-31); d = "
    << d_.text();
  return s.str();
}

std::optional<BoxRates> HelicopterPlant::box_rates(int loop, const std::vector<expr::Interval>& x, double t_hi,
                                                   double u_max, std::string* why) const {
  using IS = expr::IntervalScalar;
  auto fail = [&](const std::string& w) -> std::optional<BoxRates> {
    if (why) *why = "helicopter: " + w;
    return std::nullopt;
  };
  if (loop != 0 && loop != 1) return fail(fmt::format("no loop {} (loops: 0 pitch, 1 yaw)", loop));
  const std::optional<IS> d = model_box_disturbance("helicopter", d_, 4, x, t_hi, u_max, why);
  if (!d) return std::nullopt;
  IS xi[4];
  for (int j = 0; j < 4; ++j) xi[j] = IS(x[static_cast<std::size_t>(j)]);
  const HelicopterModel::Local<IS> l = HelicopterModel::local(model_, xi);
  const IS u[2] = {IS(-u_max, u_max), IS(-u_max, u_max)};
  IS dx[4], de[4];
  HelicopterModel::rhs(model_, nullptr, l, xi, u, &*d, dx);
  HelicopterModel::chain_rate(model_, nullptr, l, xi, dx, de);
  for (int j = 0; j < 4; ++j)
    if (!dx[j].enclosed())  // an overflow: the box or u_max is far beyond the rig's range
      return fail(fmt::format("x{}' has no finite enclosure on {} with |V_p|, |V_y| <= {:.6g}", j + 1,
                              box_description(x, t_hi), u_max));
  const int last = HelicopterModel::loop_offset[loop] + HelicopterModel::loop_order[loop] - 1;
  BoxRates out;
  for (const IS& v : dx) out.dx.push_back(v.interval());
  out.last_rate = de[last].interval();
  if (!de[last].enclosed()) return fail("the chain's last rate has no finite enclosure on " + box_description(x, t_hi));
  return out;
}

}  // namespace uchosma
