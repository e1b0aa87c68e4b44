#pragma once
// `state_space`: a plant written as its physics (docs/new-plant.md §7, docs/theory.md §1),
//   x' = f(t, x) + g(t, x) (u + d(t, x)),     y = h(t, x),     x in R^N,
// with named states and expressions for the N entries of f and g, the output h and d. The
// toolkit finds the chain of integrators itself (the normal form): with
//   φ_1 = h,   φ_{k+1} = ∂φ_k/∂t + L_f φ_k        (L_v φ = ∇φ · v, the Lie derivative),
// the relative degree r is the first k with L_g φ_k ≢ 0 (L_g φ_1 ≡ ... ≡ L_g φ_{r−1} ≡ 0);
// none up to k = N is bad input. Then along every solution
//   φ_k' = φ_{k+1}  (k < r),     φ_r' = a + b (u + d),    a = φ_{r+1} = L_f^r h,  b = L_g L_f^{r−1} h,
// so the plant is a chain of order r, exactly like `chain` (chain.hpp) with f → a, g → b.
//
// Orders: one loop "x" of order r. Physical state x (N entries, the `states` in file order).
// Chain coordinates: e_k = φ_k(t, x) − r^(k−1)(t), k = 1..r (optional reference [r, ..., r^(r)]).
// Actuator map (ChainEquations::actuator, the chain plant's): u = b⁻¹ (v + r^(r)), NaN where b
// is 0 or not finite: the run is `diverged` and its message says the input map is singular and
// where (state, time).
// Lumped disturbance: F = a + b d (a not compensated, as for `chain`).
// Initial conditions are physical states (physical_initial_conditions()); when r < N the other
// N − r directions (internal dynamics) are simulated with the rest and only the chain is
// controlled.
//
// The expressions are parsed once into syntax trees (expr/syntax_tree.hpp, the whitelist) over
// the state names; the trees become GiNaC expressions, which are differentiated and turned back
// into syntax trees over t, x1..xN, and from those into Expressions: every derived function
// runs through the same evaluation code as a chain plant's f and g — muparser on the scalar
// engine, and on the vector engine one compiled function of all of them (expr/codegen.hpp,
// the chain's pipeline) for 2 ≤ r ≤ 4 and N ≤ 4. The equations are StateSpaceEquations
// (state_space_model.hpp), shared by both engines. No text of the file reaches GiNaC's parser.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "uchosma/expr/expression.hpp"
#include "uchosma/plants/plant.hpp"

namespace uchosma {

/// Bad input to the symbolic analysis: `key` is "states", "f", "g", "output" or "d", `index` the
/// 0-based vector entry (−1: the whole key), what() the reason.
class StateSpaceError : public std::invalid_argument {
 public:
  StateSpaceError(std::string key, int index, const std::string& reason)
      : std::invalid_argument(reason), key_(std::move(key)), index_(index) {}
  const std::string& key() const { return key_; }
  int index() const { return index_; }

 private:
  std::string key_;
  int index_;
};

/// What the user writes: state names, f and g (one expression per state), the output h and the
/// disturbance d, all over t and the state names.
struct StateSpaceInput {
  std::vector<std::string> states;
  std::vector<std::string> f, g;
  std::string output;
  std::string disturbance = "0";
};

/// The normal form found symbolically. Every Expression is over t, x1..xN (x_i = states[i−1]);
/// the `*_text` members print the same functions over the state names (reports, docs).
struct StateSpaceNormalForm {
  int relative_degree = 0;
  std::vector<Expression> f, g;  ///< N each
  Expression d;
  std::vector<Expression> phi;   ///< φ_1..φ_{r+1}; phi[r] = a = L_f^r h
  Expression b;                  ///< L_g L_f^{r−1} h
  std::vector<Expression> dphi_dt;               ///< ∂φ_k/∂t, k = 1..r
  std::vector<std::vector<Expression>> dphi_dx;  ///< ∂φ_k/∂x_j, k = 1..r, j = 1..N
  std::vector<std::string> phi_text;  ///< φ_1..φ_{r+1} over the state names
  std::string b_text;
};

/// The symbolic analysis: parses, differentiates and converts. Throws StateSpaceError for bad
/// input (names, lengths, syntax, functions without a symbolic derivative, no relative degree).
StateSpaceNormalForm state_space_normal_form(const StateSpaceInput& in);

class StateSpacePlant final : public Plant {
 public:
  /// reference: empty or r + 1 expressions in t alone (std::invalid_argument otherwise).
  StateSpacePlant(std::vector<std::string> states, StateSpaceNormalForm form,
                  std::vector<Expression> reference = {});

  std::string_view kind() const override { return "state_space"; }
  int state_dim() const override { return n_; }
  std::vector<LoopInfo> loops() const override { return {{"x", r_}}; }
  bool physical_initial_conditions() const override { return true; }
  std::vector<std::string> state_names() const override { return states_; }
  int internal_dynamics_dim() const override { return n_ - r_; }

  /// A physical state with chain coordinates e: Gauss–Newton from x = 0 on φ(t, x) = e + r(t)
  /// (the smallest step each time, so for r < N the internal directions stay near 0).
  /// PlantDomainError when it does not converge.
  void state_from_chain(double t, const double* e, double* x) const override;
  void chain_from_state(double t, const double* x, double* e) const override;
  void actuator_from_chain(double t, const double* x, const double* v, double* u) const override;
  void rhs(double t, const double* x, const double* u, double* dx) const override;
  /// e_k' = ∂φ_k/∂t + ∇φ_k · dx − r^(k) (exact, from the symbolic gradients).
  void chain_rate(double t, const double* x, const double* dx, double* de) const override;
  /// F = a + b d (closed form, independent of v).
  void lumped_disturbance(double t, const double* x, const double* v, double* F) const override;
  std::string singular_input_map(double t, const double* x) const override;
  std::string describe() const override;
  /// The lane model (StateSpaceModel, plants/state_space_model.hpp) when 2 ≤ r ≤ 4, N ≤ 4 and
  /// the normal form compiles (on the first call; a one-line notice on stderr when it does not,
  /// and the plant stays on the scalar engine).
  LanePlant lane_plant() const override;
  std::vector<const Expression*> time_expressions() const override;
  /// x' = f + g (u + d) and e_r' = a + b (u + d) − r^(r) over the box, enclosed from the normal
  /// form's syntax trees (plants/reachable_bound.hpp).
  std::optional<BoxRates> box_rates(int loop, const std::vector<expr::Interval>& x, double t_hi, double u_max,
                                    std::string* why) const override;

  int relative_degree() const { return r_; }
  const StateSpaceNormalForm& normal_form() const { return form_; }
  /// b = L_g L_f^{r−1} h at (t, x).
  double input_gain(double t, const double* x) const { return form_.b(t, x); }

 private:
  double ref(int k, double t) const { return reference_.empty() ? 0.0 : reference_[k].at_time(t); }

  std::vector<std::string> states_;
  int n_, r_;
  StateSpaceNormalForm form_;
  std::vector<Expression> reference_;
  struct Compiled;
  std::shared_ptr<Compiled> compiled_;  ///< the compiled normal form, made once on first use
};

}  // namespace uchosma
