#pragma once
// The plant interface (docs/theory.md §1). A plant is an immutable model of physical dynamics
//   x' = F(t, x, u)          (x: physical state, u: actuator inputs, disturbance included)
// together with the change of coordinates to one or more chains of integrators ("loops"), each of
// order n_l, in which the controller works:
//   e = chain_from_state(t, x)  (tracking errors, loop after loop),   e_{n_l}' = F_l(t,x) + v_l
// where v_l is the chain input the loop's controller asks for and F_l the lumped disturbance.
// The plant owns the map from chain inputs v to actuator inputs u (e.g. u = g⁻¹ v for chains,
// the linearising input of the robot arm). Every plant states its order(s), that map and its
// lumped disturbance in its header, so a declared Δ can be checked.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "uchosma/expr/interval.hpp"
#include "uchosma/plants/car_model.hpp"
#include "uchosma/plants/chain_model.hpp"
#include "uchosma/plants/helicopter_model.hpp"
#include "uchosma/plants/lumped_rate.hpp"
#include "uchosma/plants/robot_arm_model.hpp"
#include "uchosma/plants/state_space_model.hpp"

namespace uchosma {

class Expression;

/// What the vector engine needs of a plant: which lane model (a template over the scalar type,
/// instantiated for SIMD lanes in lib/src/sim/vector/), its parameters as plain data, and the
/// expressions the engine evaluates for it: the time-only terms (`time_terms`, once per step, into
/// the model's tt; none: zeros) and the disturbance d(t, x) (once per step when it depends on t
/// alone, else lane by lane). `none`: the plant runs on the scalar engines. `chain`: a chain of
/// order chain_order (kMinLaneChainOrder..kMaxLaneChainOrder) whose f, g, d are compiled (ChainModel; its d is
/// in the compiled functions, so `disturbance` is null). `state_space`: a state_space plant of
/// relative degree chain_order (kMinLaneChainOrder..kMaxLaneChainOrder) and at most
/// kMaxLaneStateSpaceStates states whose normal form is compiled (StateSpaceModel; d compiled too).
struct LanePlant {
  enum class Kind { none, robot_arm, car, helicopter, chain, state_space };
  Kind kind = Kind::none;
  RobotArmModel::Params robot_arm;
  CarModel::Params car;
  HelicopterModel::Params helicopter;
  ChainLaneParams chain;
  StateSpaceLaneParams state_space;
  int chain_order = 0;  ///< the one loop's order (chain, state_space)
  std::vector<const Expression*> time_terms;
  const Expression* disturbance = nullptr;
};

/// Enclosures over a box of physical states, every t in [0, t_hi] and every |u_j| ≤ u_max, the
/// disturbance included (Plant::box_rates; docs/theory.md §12, "Reachable boxes").
struct BoxRates {
  std::vector<expr::Interval> dx;  ///< x_j' for each physical state
  expr::Interval last_rate;        ///< the loop's e_n' (reference r^(n) included)
};

struct LoopInfo {
  std::string name;  ///< "x" for single-loop plants, "pitch"/"yaw" for the helicopter
  int order = 1;
};

/// Thrown when a chain-coordinate initial condition has no physical state (e.g. a car heading
/// that cannot produce the requested deviation rate).
class PlantDomainError : public std::domain_error {
 public:
  using std::domain_error::domain_error;
};

class Plant {
 public:
  virtual ~Plant() = default;

  virtual std::string_view kind() const = 0;
  /// Dimension of the physical state x.
  virtual int state_dim() const = 0;
  /// Number of actuator inputs u.
  virtual int input_dim() const { return static_cast<int>(loops().size()); }
  /// The chain loops, in the order their coordinates appear in e and their inputs in v.
  virtual std::vector<LoopInfo> loops() const = 0;
  /// Σ n_l, the length of e.
  int chain_dim() const;
  /// True when initial conditions are physical states (ic_box / ics over x, `state_space`);
  /// false (every other plant): they are chain coordinates e, mapped by state_from_chain.
  virtual bool physical_initial_conditions() const { return false; }
  /// The length of an initial condition without the laws' own states: state_dim() when
  /// physical_initial_conditions(), else chain_dim().
  int ic_dim() const { return physical_initial_conditions() ? state_dim() : chain_dim(); }
  /// Dimension of the internal dynamics: directions of the physical state that the chain
  /// coordinates do not fix and no loop controls (a state_space plant of relative degree r < N:
  /// N − r). The verifier reports whether the physical state stayed bounded when it is > 0. 0 by
  /// default: the built-in plants have none, or, for the car, only the distance X travelled
  /// along the path, which grows by design.
  virtual int internal_dynamics_dim() const { return 0; }
  /// Names of the physical state's entries (default x1..x{state_dim}).
  virtual std::vector<std::string> state_names() const;
  /// Where the input map is singular at (t, x), so that no input gives the law's chain input
  /// (the actuator map's NaN): what vanished, with t and x; "" where it is regular. A run whose
  /// input is not finite there stops as SimStatus::singular_input with this message, any other
  /// non-finite input as `diverged`.
  virtual std::string singular_input_map(double /*t*/, const double* /*x*/) const { return {}; }

 protected:
  /// singular_input_map's text where the input coefficient `what` = value is 0 at (t, x):
  /// "singular input map, what = 0 at t = ..., (x1 = ..., ...)"; "" otherwise (a NaN or infinite
  /// coefficient is a non-finite value of the plant: the run is `diverged`).
  std::string singular_where(const std::string& what, double value, double t, const double* x) const;

 public:

  /// Physical state for chain coordinates e at time t (initial conditions are given in chain
  /// coordinates). Throws PlantDomainError when e is not reachable.
  virtual void state_from_chain(double t, const double* e, double* x) const = 0;
  /// Chain coordinates (tracking errors) of physical state x at time t.
  virtual void chain_from_state(double t, const double* x, double* e) const = 0;
  /// Actuator inputs for chain inputs v (one per loop), using the plant's nominal model.
  virtual void actuator_from_chain(double t, const double* x, const double* v, double* u) const = 0;
  /// Physical dynamics with actuator inputs u (true model, disturbance included).
  virtual void rhs(double t, const double* x, const double* u, double* dx) const = 0;
  /// d e / dt along the flow dx at (t, x): exact for every built-in plant.
  virtual void chain_rate(double t, const double* x, const double* dx, double* de) const = 0;

  /// Lumped disturbance of each loop, F_l = e_{n_l}' − v_l, when the actuator applies the chain
  /// inputs v through actuator_from_chain (true dynamics). Default: through rhs and chain_rate.
  virtual void lumped_disturbance(double t, const double* x, const double* v, double* F) const;

  /// dF_l/dt = ∂F_l/∂t + ∇_x F_l · dx at (t, x) along the flow dx, exactly (plants/lumped_rate.hpp),
  /// for the plant's one loop into dF[0]. False (dF untouched) when the plant has no form of it:
  /// lumped_rate_unavailable() says why.
  bool lumped_rate(double t, const double* x, const double* dx, double* dF) const {
    if (!rate_.form) return false;
    dF[0] = (*rate_.form)(t, x, dx);
    return true;
  }
  bool has_lumped_rate() const { return rate_.form != nullptr; }
  /// dF/dt depends on t alone (the same for every state): engines evaluate it once per step.
  bool lumped_rate_time_only() const { return rate_.form && rate_.form->time_only(); }
  /// Why there is no lumped_rate ("" when there is one).
  const std::string& lumped_rate_unavailable() const { return rate_.why; }
  /// The form and flow of the rate (lumped_rate_box_bound's input).
  const LumpedRateSlot& lumped_rate_slot() const { return rate_; }

  /// A bound A ≥ |e_n'| on the rate of loop `loop`'s last chain coordinate over every state and
  /// every t in [0, horizon] when every actuator input obeys |u_j| ≤ u_max, the disturbance
  /// included: what the minimum-time bound needs (theory/minimum_time.hpp, docs/theory.md §12).
  /// Time-only terms are sampled (sampled_sup_abs). nullopt where the plant states none (the
  /// default; state-dependent f, g or d, coupled loops).
  virtual std::optional<double> chain_rate_bound(int loop, double u_max, double horizon) const;

  /// Interval enclosures of x' and of loop `loop`'s e_n' over the box x (one interval per state),
  /// t in [0, t_hi] and |u_j| ≤ u_max, for the minimum-time bound of plants whose rate depends on
  /// the state (plants/reachable_bound.hpp). chain and state_space enclose their syntax trees; car
  /// and helicopter instantiate their model templates with expr::IntervalScalar. nullopt with
  /// `why` where the plant has no interval form of its equations (the default: robot_arm, whose
  /// chain_rate_bound is state-independent) or its equations have no finite enclosure on the box.
  virtual std::optional<BoxRates> box_rates(int loop, const std::vector<expr::Interval>& x, double t_hi,
                                            double u_max, std::string* why) const;

  /// The plant's lane model for the vector engine (kind none by default).
  virtual LanePlant lane_plant() const { return {}; }

  /// The plant's expressions that it evaluates at every grid point of a run (references, the
  /// disturbance, ...): the engines tabulate those of t alone on their time grid, once for every
  /// run (Expression::time_table; the others are skipped). Default: none.
  virtual std::vector<const Expression*> time_expressions() const { return {}; }

  /// Human-readable summary: orders, actuator map, lumped disturbance.
  virtual std::string describe() const = 0;

 protected:
  /// Set by the plants whose lumped disturbance is F = f + g d of expressions (one loop).
  LumpedRateSlot rate_;
};

/// max |f(t)| over [0, horizon] sampled at 20001 points, times 1 + 10⁻³ (a sampled sup, not a
/// proven one: the margin covers smooth functions between samples, not spikes narrower than them).
double sampled_sup_abs(const std::function<double(double)>& f, double horizon);

}  // namespace uchosma
