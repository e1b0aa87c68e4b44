// `robot_arm` plant, paper Sec. 4.1 (lib/include/uchosma/plants/robot_arm.hpp).
#include "uchosma/plants/robot_arm.hpp"

#include <atomic>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace uchosma {

namespace {

// cos x1 is needed by the actuator map and by the dynamics at the same x1 in every simulation
// step: a per-thread single-entry memo computes it once (exact: the same std::cos value).
double cos_memo(double x) {
  thread_local double last_x = std::numeric_limits<double>::quiet_NaN();
  thread_local double last_cos = std::numeric_limits<double>::quiet_NaN();
  if (x != last_x) {
    last_cos = std::cos(x);
    last_x = x;
  }
  return last_cos;
}

std::uint64_t next_id() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

}  // namespace

RobotArmPlant::RobotArmPlant(const RobotArmParams& params, Expression d,
                             std::vector<Expression> reference)
    : p_(params), d_(std::move(d)), reference_(std::move(reference)), id_(next_id()) {
  if (d_.n_states() != 2 && d_.n_states() != 0)
    throw std::invalid_argument("robot_arm: disturbance must be an expression over t, x1, x2");
  if (!reference_.empty()) {
    if (reference_.size() != 3)
      throw std::invalid_argument("robot_arm: reference needs 3 expressions [r, r', r'']");
    for (const Expression& r : reference_)
      if (r.depends_on_state())
        throw std::invalid_argument("robot_arm: reference '" + r.text() + "' must depend on t only");
  }
  if (!(p_.nominal_J() > 0.0) || !(p_.true_J() > 0.0))
    throw std::invalid_argument("robot_arm: m l^2 + I must be positive");
  model_.J = p_.nominal_J();
  model_.gl_J = p_.gravity * p_.l / model_.J;
  model_.Jt = p_.true_J();
  model_.gtl_Jt = p_.gravity * p_.true_l / model_.Jt;
  model_.inv_Jt = 1.0 / model_.Jt;
  // Without mismatch F = d exactly (robot_arm.hpp); with it F depends on the chain input v.
  rate_ = p_.has_mismatch()
              ? LumpedRateSlot::none("with a parameter mismatch the robot arm's lumped disturbance depends on the chain input v")
              : LumpedRateSlot::of(Expression(), Expression("1", 2), d_, 2);
}

// r, r', r'' at t. The chain map, the actuator map and the chain rate read them at the same t
// in every step, and so does every trajectory of a lockstep block: a per-thread memo keyed by
// (plant, t) evaluates the three expressions once (the same values: they depend on t alone).
void RobotArmPlant::time_terms(double t, double* tt) const {
  if (reference_.empty()) {
    tt[0] = tt[1] = tt[2] = 0.0;
    return;
  }
  struct Memo {
    std::uint64_t id = 0;  // 0: empty (ids start at 1)
    double t = 0.0, tt[3] = {};
  };
  thread_local Memo memo;
  if (memo.id != id_ || !(memo.t == t)) {
    for (int k = 0; k < 3; ++k) memo.tt[k] = reference_[static_cast<std::size_t>(k)].at_time(t);
    memo.id = id_;
    memo.t = t;
  }
  for (int k = 0; k < 3; ++k) tt[k] = memo.tt[k];
}

std::vector<const Expression*> RobotArmPlant::time_expressions() const {
  std::vector<const Expression*> out{&d_};
  for (const Expression& r : reference_) out.push_back(&r);
  return out;
}

LanePlant RobotArmPlant::lane_plant() const {
  LanePlant l;
  l.kind = LanePlant::Kind::robot_arm;
  l.robot_arm = model_;
  for (const Expression& r : reference_) l.time_terms.push_back(&r);
  l.disturbance = &d_;
  return l;
}

void RobotArmPlant::state_from_chain(double t, const double* e, double* x) const {
  x[0] = e[0] + ref(0, t);
  x[1] = e[1] + ref(1, t);
}

void RobotArmPlant::chain_from_state(double t, const double* x, double* e) const {
  double tt[3];
  time_terms(t, tt);
  RobotArmModel::chain(model_, tt, {0.0}, x, e);  // e does not read cos x1
}

void RobotArmPlant::actuator_from_chain(double t, const double* x, const double* v,
                                        double* u) const {
  double tt[3];
  time_terms(t, tt);
  RobotArmModel::actuator(model_, tt, {cos_memo(x[0])}, x, v, u);
}

void RobotArmPlant::rhs(double t, const double* x, const double* u, double* dx) const {
  const double d = d_(t, x);
  RobotArmModel::rhs(model_, nullptr, {cos_memo(x[0])}, x, u, &d, dx);
}

void RobotArmPlant::chain_rate(double t, const double* x, const double* dx, double* de) const {
  double tt[3];
  time_terms(t, tt);
  RobotArmModel::chain_rate(model_, tt, {0.0}, x, dx, de);  // e' does not read cos x1
}

std::optional<double> RobotArmPlant::chain_rate_bound(int /*loop*/, double u_max, double horizon) const {
  if (d_.depends_on_state()) return std::nullopt;
  const double J = p_.true_J();
  const double d = sampled_sup_abs([&](double t) { return d_.at_time(t); }, horizon);
  const double r = sampled_sup_abs([&](double t) { return ref(2, t); }, horizon);
  const double A = p_.gravity * p_.true_l / J + u_max / J + d + r;
  if (!std::isfinite(A)) return std::nullopt;
  return A;
}

std::string RobotArmPlant::describe() const {
  std::ostringstream s;
  s << "robot_arm (paper eq. 27), order 2: x2' = -(g l/J) cos x1 + u/J + d, J = m l^2 + I; nominal m="
    << p_.m << " l=" << p_.l << " I=" << p_.inertia << " g=" << p_.gravity
    << " (J=" << p_.nominal_J() << ")";
  if (p_.has_mismatch())
    s << "; true m=" << p_.true_m << " l=" << p_.true_l << " I=" << p_.true_inertia
      << " (J=" << p_.true_J() << ")";
  s << "; d = " << d_.text();
  if (!reference_.empty())
    s << "; reference [" << reference_[0].text() << ", " << reference_[1].text() << ", "
      << reference_[2].text() << "]";
  s << "; actuator u = J (v + (g l/J) cos x1 + r'') with nominal values; lumped disturbance F = d"
    << (p_.has_mismatch() ? " + model-mismatch terms" : " (exact)");
  return s.str();
}

}  // namespace uchosma
