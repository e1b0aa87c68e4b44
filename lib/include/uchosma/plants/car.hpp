#pragma once
// `car`: the kinematic car of paper Sec. 4.2 following the path y = G(x):
//   X' = V cos ψ,  Y' = V sin ψ,  ψ' = (V/L) tan θ,  θ' = u  (steering-angle rate),
//   G(X) = a sin(w X) + c      (paper: V = 10 m/s, L = 5 m, a = 10, w = 0.05, c = 5).
// Physical state x = (X, Y, ψ, θ); one loop "x" of order 3 (relative degree 3 in u).
//
// Chain coordinates (derivation; G', G'', G''' are derivatives of G at X, ω := (V/L) tan θ):
//   e1 = Y − G(X)
//   e2 = e1' = V sin ψ − G' V cos ψ = V (sin ψ − G' cos ψ)
//   e3 = e2' = V (cos ψ ψ' + G' sin ψ ψ' − G'' X' cos ψ)
//            = V (A ω − V G'' cos²ψ),          A := cos ψ + G' sin ψ
//   e3' = V (A' ω + A ω' − V G''' X' cos²ψ + 2 V G'' cos ψ sin ψ ψ')
//       with A' = ω (G' cos ψ − sin ψ) + V G'' cos ψ sin ψ  and  ω' = (V/L) sec²θ θ',
//   so e3' = f + g1 θ' with
//       f  = V [A' ω − V² G''' cos³ψ + 2 V G'' cos ψ sin ψ ω],
//       g1 = V A (V/L) sec²θ.
//   (The tests check e2 ≈ de1/dt, e3 ≈ de2/dt and e3' ≈ f + g1 u by finite differences along a
//   path integrated with RK4.) chain_rate uses the exact partial derivatives of (e1, e2, e3).
// Actuator map (feedback linearisation, paper "u1 = (−f + u)/g1"): u = (v − f) / g1; NaN when
// g1 = 0 or is not finite (A = 0: the car is perpendicular to the path's tangent, or |θ| = π/2),
// so the run stops as singular_input (Plant::singular_input_map) instead of throwing in the hot path.
// Disturbance (key disturbance_channel):
//   "chain" (default, the paper's "x3' = u + d"): matched in chain coordinates, e3' = v + d, i.e.
//       θ' = u + d / g1;  lumped disturbance F = d exactly.
//   "steering_rate": an actuator disturbance θ' = u + d; F = g1 d.
// Initial conditions in chain coordinates: state_from_chain puts the car at X = 0, Y = e1 + G(0)
// and solves e2 for ψ on the forward branch (A > 0):  ψ = atan G'(0) + asin(e2 / (V √(1 + G'(0)²))),
// then e3 for θ = atan(L ω / V), ω = (e3/V + V G''(0) cos²ψ) / A. |e2| ≥ V √(1 + G'(0)²) is not
// reachable (PlantDomainError). Paper IC x = y = ψ = θ = 0 is e = (−5, −5, 0).
// Minimum-time bound (docs/theory.md §12): box_rates encloses the same model over a box of states.
#include <string>

#include "uchosma/expr/expression.hpp"
#include "uchosma/plants/car_model.hpp"
#include "uchosma/plants/plant.hpp"

namespace uchosma {

struct CarParams {
  enum class DisturbanceChannel { chain, steering_rate };
  double speed = 10.0;          ///< V [m/s]
  double wheelbase = 5.0;       ///< L [m]
  double path_amplitude = 10.0; ///< a in G(X) = a sin(w X) + c [m]
  double path_frequency = 0.05; ///< w [1/m]
  double path_offset = 5.0;     ///< c [m]
  DisturbanceChannel disturbance_channel = DisturbanceChannel::chain;
};

/// e, f, g1 of the car at one state (see the derivation above).
struct CarChainTerms {
  double e[3];
  double f;
  double g1;
};

class CarPlant final : public Plant {
 public:
  /// d is an expression over t and the physical state x1..x4 = (X, Y, ψ, θ).
  CarPlant(const CarParams& params, Expression d);

  std::string_view kind() const override { return "car"; }
  int state_dim() const override { return 4; }
  std::vector<LoopInfo> loops() const override { return {{"x", 3}}; }

  void state_from_chain(double t, const double* e, double* x) const override;
  void chain_from_state(double t, const double* x, double* e) const override;
  void actuator_from_chain(double t, const double* x, const double* v, double* u) const override;
  std::string singular_input_map(double t, const double* x) const override;
  void rhs(double t, const double* x, const double* u, double* dx) const override;
  void chain_rate(double t, const double* x, const double* dx, double* de) const override;
  std::string describe() const override;
  LanePlant lane_plant() const override;
  std::vector<const Expression*> time_expressions() const override;
  /// CarModel's local, rhs and chain_rate instantiated with expr::IntervalScalar over the box, θ' =
  /// u + d (or u + d / g1) with |u| ≤ u_max and d enclosed over [0, t_hi] and the box; nullopt
  /// with `why` where the model has none there (θ reaching ±π/2: the pole of tan θ; A = 0: g1's
  /// division). docs/theory.md §12, "Reachable boxes".
  std::optional<BoxRates> box_rates(int loop, const std::vector<expr::Interval>& x, double t_hi, double u_max,
                                    std::string* why) const override;

  /// Chain coordinates and e3' = f + g1 θ' at physical state x.
  CarChainTerms chain_terms(const double* x) const;
  /// k-th derivative of the path G at X, k = 0..3.
  double path(double X, int k) const;
  const CarParams& params() const { return p_; }

 private:
  const CarModel::Local<double>& local(const double* x) const;

  CarParams p_;
  CarModel::Params model_;
  Expression d_;
};

}  // namespace uchosma
