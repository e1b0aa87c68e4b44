#pragma once
// `robot_arm`: the single-link manipulator of paper Sec. 4.1, eq. (27):
//   x1' = x2,
//   x2' = −(g l / J) cos x1 + u / J + d(t,x),     J = m l² + I.
// With the paper's m = 3 kg, l = 1 m, I = 0.5 kg·m², g = 9.8 m/s²: J = 3.5, g l / J = 2.8 and
// 1/J = 0.2857, the numbers printed in eq. (27). NOTE: the paper's gravity term g l cos x1 omits
// the mass (the physical gravity torque is m g l cos x1, which would give 8.4, not 2.8). We follow
// eq. (27) as printed, so problem files reproduce the paper; a user who wants the physical torque
// can set `gravity` to m·g.
// The disturbance d enters as in eq. (27): added to x2' directly (not divided by J).
//
// Orders: one loop "x" of order 2. Physical state x = (joint angle x1, angular velocity x2).
// Reference (optional): r = [r, r', r''] in t; chain coordinates e = (x1 − r, x2 − r')
// (e = x without reference).
// Actuator map: the linearising input with NOMINAL parameters (m, l, inertia, gravity):
//   u = J (v + (g l / J) cos x1 + r'')   (eq. 28 before the feed-forward of r'').
// The dynamics (rhs) use the TRUE parameters true_m, true_l, true_inertia (default: nominal).
// Lumped disturbance: F = e2' − v. Without mismatch F = d exactly. With mismatch (J, l nominal;
// J_t, l_t true) substituting the nominal input into the true dynamics gives
//   F = (J / J_t − 1)(v + r'') + (g (l − l_t) / J_t) cos x1 + d,
// which depends on the chain input v; lumped_disturbance computes it exactly through rhs.
#include <cstdint>
#include <string>
#include <vector>

#include "uchosma/expr/expression.hpp"
#include "uchosma/plants/plant.hpp"
#include "uchosma/plants/robot_arm_model.hpp"

namespace uchosma {

struct RobotArmParams {
  double m = 3.0;          ///< link mass [kg] (nominal)
  double l = 1.0;          ///< link length [m] (nominal)
  double inertia = 0.5;    ///< I [kg·m²] (nominal)
  double gravity = 9.8;    ///< g [m/s²] (nominal and true)
  double true_m = 3.0;     ///< mass used by the dynamics
  double true_l = 1.0;     ///< length used by the dynamics
  double true_inertia = 0.5;  ///< inertia used by the dynamics

  double nominal_J() const { return m * l * l + inertia; }
  double true_J() const { return true_m * true_l * true_l + true_inertia; }
  bool has_mismatch() const { return true_m != m || true_l != l || true_inertia != inertia; }
};

class RobotArmPlant final : public Plant {
 public:
  /// d is an expression over t, x1, x2; reference empty or [r, r', r''] in t alone.
  RobotArmPlant(const RobotArmParams& params, Expression d, std::vector<Expression> reference = {});

  std::string_view kind() const override { return "robot_arm"; }
  int state_dim() const override { return 2; }
  std::vector<LoopInfo> loops() const override { return {{"x", 2}}; }

  void state_from_chain(double t, const double* e, double* x) const override;
  void chain_from_state(double t, const double* x, double* e) const override;
  void actuator_from_chain(double t, const double* x, const double* v, double* u) const override;
  void rhs(double t, const double* x, const double* u, double* dx) const override;
  void chain_rate(double t, const double* x, const double* dx, double* de) const override;
  std::string describe() const override;
  LanePlant lane_plant() const override;
  std::vector<const Expression*> time_expressions() const override;
  /// e2' = −(g l_t/J_t) cos x1 + u/J_t + d − r'': g l_t/J_t + u_max/J_t + sup |d| + sup |r''| over
  /// [0, horizon] (sampled); nullopt when d depends on the state.
  std::optional<double> chain_rate_bound(int loop, double u_max, double horizon) const override;

  const RobotArmParams& params() const { return p_; }

 private:
  double ref(int k, double t) const { return reference_.empty() ? 0.0 : reference_[k].at_time(t); }
  void time_terms(double t, double* tt) const;

  RobotArmParams p_;
  RobotArmModel::Params model_;
  Expression d_;
  std::vector<Expression> reference_;
  std::uint64_t id_;  ///< unique per construction: the key of time_terms' per-thread memo
};

}  // namespace uchosma
