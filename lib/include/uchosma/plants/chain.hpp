#pragma once
// `chain`: a chain of integrators of order n (paper eq. 8) with expressions for f, g and d,
//   x1' = x2, ..., x(n-1)' = xn,   xn' = f(t,x) + g(t,x) (u + d(t,x)),
// and an optional reference r(t) for x1 given with its first n derivatives,
//   r = [r, r', ..., r^(n)]  (exactly n + 1 expressions in t).
//
// Orders: one loop "x" of order n. Physical state x (n entries); f, g and d are expressions in t
// and the physical state x1..xn.
// Chain coordinates (tracking errors): e_i = x_i − r^(i−1)(t), i = 1..n (e = x without reference).
// Actuator map (feed-forward of the reference, nothing else):
//   u = g(t,x)⁻¹ (v + r^(n)(t)),  so  e_n' = v + F  with
// Lumped disturbance: F = f(t,x) + g(t,x) d(t,x).
// f is deliberately NOT compensated: it is part of the lumped disturbance (paper Assumption 2,
// docs/theory.md §1), so the declared Δ must bound |d/dt (f + g d)|.
// Where g(t,x) is 0 or not finite the actuator map returns NaN instead of throwing: this runs in
// the simulation hot path, and the simulation reports a non-finite value as `diverged`.
// The equations are ChainEquations (chain_model.hpp), with f, g, d from muparser here; the vector
// engine runs the same equations with f, g, d compiled (expr/codegen.hpp), for orders
// kMinLaneChainOrder..kMaxLaneChainOrder, compiled on first use.
#include <memory>
#include <string>
#include <vector>

#include "uchosma/expr/expression.hpp"
#include "uchosma/plants/plant.hpp"

namespace uchosma {

class ChainPlant final : public Plant {
 public:
  /// f, g, d are expressions over t, x1..x{order}; reference is empty or order + 1 expressions
  /// in t alone. Throws std::invalid_argument when the shapes do not fit.
  ChainPlant(int order, Expression f, Expression g, Expression d,
             std::vector<Expression> reference = {});

  std::string_view kind() const override { return "chain"; }
  int state_dim() const override { return n_; }
  std::vector<LoopInfo> loops() const override { return {{"x", n_}}; }

  void state_from_chain(double t, const double* e, double* x) const override;
  void chain_from_state(double t, const double* x, double* e) const override;
  void actuator_from_chain(double t, const double* x, const double* v, double* u) const override;
  std::string singular_input_map(double t, const double* x) const override;
  void rhs(double t, const double* x, const double* u, double* dx) const override;
  void chain_rate(double t, const double* x, const double* dx, double* de) const override;
  /// F = f + g d (closed form, independent of v).
  void lumped_disturbance(double t, const double* x, const double* v, double* F) const override;
  std::string describe() const override;
  /// The chain lane model when f, g, d compile (on the first call; a one-line notice on stderr
  /// when they do not, and the plant stays on the scalar engine).
  LanePlant lane_plant() const override;
  std::vector<const Expression*> time_expressions() const override;
  /// When f, g, d depend on t alone: sup |f| + sup |g| (u_max + sup |d|) + sup |r^(n)| over
  /// [0, horizon] (sampled); nullopt when any of them depends on the state.
  std::optional<double> chain_rate_bound(int loop, double u_max, double horizon) const override;
  /// x' = (x2, ..., xn, f + g (u + d)) and e_n' = f + g (u + d) − r^(n) over the box, enclosed
  /// from the expressions' syntax trees (plants/reachable_bound.hpp).
  std::optional<BoxRates> box_rates(int loop, const std::vector<expr::Interval>& x, double t_hi, double u_max,
                                    std::string* why) const override;

  bool has_reference() const { return !reference_.empty(); }
  /// True when f, g and d are functions of t alone, so x_n' = f + g (u + d) does not depend on
  /// the state: the `sampled` engine then propagates the chain exactly between samples.
  bool rate_independent_of_state() const {
    return !f_.depends_on_state() && !g_.depends_on_state() && !d_.depends_on_state();
  }

 private:
  /// r, r', ..., r^(count−1) at t (zeros without a reference).
  void time_terms(double t, double* tt, int count) const;
  double ref(int k, double t) const { return reference_.empty() ? 0.0 : reference_[k].at_time(t); }

  int n_;
  Expression f_, g_, d_;
  std::vector<Expression> reference_;
  struct Compiled;
  std::shared_ptr<Compiled> compiled_;  ///< compiled f, g, d, made once on first use
};

}  // namespace uchosma
