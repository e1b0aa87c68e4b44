#pragma once
// `helicopter`: the Quanser 2-DOF helicopter of paper Sec. 4.3, eq. (29), Table 1's parameters.
// Physical state x = (θ1, θ1', θ2, θ2') = (pitch, pitch rate, yaw, yaw rate); inputs
// u = (V_p, V_y) (motor voltages) with
//   τ1 = K_pp V_p + K_py V_y,   τ2 = K_yp V_p + K_yy V_y,
//   x1' = x2,
//   x2' = [−B_p x2 + (M_y g d2 − M_p g d1) cos x1 − (M_y d2² + M_p d1²) x4² cos x1 sin x1 + τ1] / J_p + d,
//   x3' = x4,
//   x4' = [−B_y x4 + 2 (M_p d1² + M_y d2²) x2 x4 cos x1 sin x1 + τ2] / J_y + d.
// Denominators: eq. (29) prints M_p d1² + M_y d2² + I_T for both rows, but I_T is not in Table 1
// and eqs. (30)–(31) divide ζ1 by J_p and ζ2 by J_y; we read the pitch row's denominator as J_p
// and the yaw row's as J_y (J_p, J_y the total moments of inertia about each axis), which makes
// eq. (29) with the paper's actuator map reduce exactly to eqs. (30)–(31).
// M_h (mass of the helicopter) is accepted for completeness but does not enter eq. (29).
// The [disturbance] d(t, x) is added to both loops' chain inputs (to x2' and to x4'), as the
// matched d of the other examples.
//
// Loops: "pitch" (order 2, e = (θ1 − r_p, θ1')) then "yaw" (order 2, e = (θ2 − r_y, θ2')), with
// constant set-points r_p = pitch_setpoint, r_y = yaw_setpoint (default 0).
// Actuator map (paper, below eq. 31), chain inputs v = (u_p, u_y):
//   V_p = (K_pp / J_p)⁻¹ (u_p + (B_p / J_p) x2),   V_y = (K_yy / J_y)⁻¹ (u_y + (B_y / J_y) x4).
// Lumped disturbances (eqs. 30–31, with V_p, V_y from the actuator map, so they depend on v):
//   F_pitch = ζ1 + d,  ζ1 = [(M_y g d2 − M_p g d1) cos x1 − (M_y d2² + M_p d1²) x4² cos x1 sin x1 + K_py V_y] / J_p
//   F_yaw   = ζ2 + d,  ζ2 = [2 (M_p d1² + M_y d2²) x2 x4 cos x1 sin x1 + K_yp V_p] / J_y
// computed exactly through rhs by lumped_disturbance.
// Minimum-time bound (docs/theory.md §12): box_rates encloses the same model over a box of states.
#include <string>

#include "uchosma/expr/expression.hpp"
#include "uchosma/plants/helicopter_model.hpp"
#include "uchosma/plants/plant.hpp"

namespace uchosma {

struct HelicopterParams {  // Table 1 of the paper
  double Kpp = 0.204;    ///< thrust torque constant, pitch motor [N·m/V]
  double Kyy = 0.072;    ///< thrust torque constant, yaw motor [N·m/V]
  double Kpy = 0.0068;   ///< cross torque on pitch from yaw motor [N·m/V]
  double Kyp = 0.0219;   ///< cross torque on yaw from pitch motor [N·m/V]
  double Bp = 0.800;     ///< damping about pitch [N/V as printed]
  double By = 0.318;     ///< damping about yaw [N/V as printed]
  double Mh = 1.3872;    ///< mass of the helicopter [kg] (not used by eq. 29)
  double d1 = 0.186;     ///< pitch motor distance from hinge [m]
  double d2 = 0.186;     ///< yaw motor distance from hinge [m]
  double Jp = 0.0384;    ///< moment of inertia about pitch [kg·m²]
  double Jy = 0.0432;    ///< moment of inertia about yaw [kg·m²]
  double Mp = 0.633;     ///< moving mass about pitch [kg]
  double My = 0.667;     ///< moving mass about yaw [kg]
  double gravity = 9.8;  ///< g [m/s²]
  double pitch_setpoint = 0.0;  ///< r_p [rad]
  double yaw_setpoint = 0.0;    ///< r_y [rad]
};

class HelicopterPlant final : public Plant {
 public:
  /// d is an expression over t and x1..x4.
  HelicopterPlant(const HelicopterParams& params, Expression d);

  std::string_view kind() const override { return "helicopter"; }
  int state_dim() const override { return 4; }
  int input_dim() const override { return 2; }
  std::vector<LoopInfo> loops() const override { return {{"pitch", 2}, {"yaw", 2}}; }

  void state_from_chain(double t, const double* e, double* x) const override;
  void chain_from_state(double t, const double* x, double* e) const override;
  void actuator_from_chain(double t, const double* x, const double* v, double* u) const override;
  void rhs(double t, const double* x, const double* u, double* dx) const override;
  void chain_rate(double t, const double* x, const double* dx, double* de) const override;
  std::string describe() const override;
  LanePlant lane_plant() const override;
  std::vector<const Expression*> time_expressions() const override;
  /// HelicopterModel's local, rhs and chain_rate instantiated with expr::IntervalScalar over the
  /// box, with both voltages |V_p|, |V_y| ≤ u_max and d enclosed over [0, t_hi] and the box; the
  /// last rate is loop `loop`'s (pitch: x2', yaw: x4'). docs/theory.md §12, "Reachable boxes".
  std::optional<BoxRates> box_rates(int loop, const std::vector<expr::Interval>& x, double t_hi, double u_max,
                                    std::string* why) const override;

  const HelicopterParams& params() const { return p_; }

 private:
  HelicopterParams p_;
  HelicopterModel::Params model_;
  Expression d_;
};

}  // namespace uchosma
