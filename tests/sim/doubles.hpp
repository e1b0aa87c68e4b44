#pragma once
// Small test doubles for the simulation tests: plants and laws whose closed loops have known
// answers, independent of the controller and plant libraries.
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "uchosma/controllers/controller.hpp"
#include "uchosma/plants/plant.hpp"
#include "uchosma/sim/simulate.hpp"

namespace uchosma::testing {

/// Chain of integrators of order n with unit input gain: x_n' = u + d(t) (d defaults to 0).
class ChainDouble final : public Plant {
 public:
  explicit ChainDouble(int n, std::function<double(double)> d = {}) : n_(n), d_(std::move(d)) {}
  std::string_view kind() const override { return "chain_double"; }
  int state_dim() const override { return n_; }
  std::vector<LoopInfo> loops() const override { return {{"x", n_}}; }
  void state_from_chain(double, const double* e, double* x) const override {
    for (int i = 0; i < n_; ++i) x[i] = e[i];
  }
  void chain_from_state(double, const double* x, double* e) const override {
    for (int i = 0; i < n_; ++i) e[i] = x[i];
  }
  void actuator_from_chain(double, const double*, const double* v, double* u) const override {
    u[0] = v[0];
  }
  void rhs(double t, const double* x, const double* u, double* dx) const override {
    for (int i = 0; i + 1 < n_; ++i) dx[i] = x[i + 1];
    dx[n_ - 1] = u[0] + (d_ ? d_(t) : 0.0);
  }
  void chain_rate(double, const double*, const double* dx, double* de) const override {
    for (int i = 0; i < n_; ++i) de[i] = dx[i];
  }
  std::string describe() const override { return "chain double"; }

 private:
  int n_;
  std::function<double(double)> d_;
};

/// Two independent chains (orders n1, n2): two loops, for multi-loop layout tests.
class TwoChainsDouble final : public Plant {
 public:
  TwoChainsDouble(int n1, int n2) : n1_(n1), n2_(n2) {}
  std::string_view kind() const override { return "two_chains_double"; }
  int state_dim() const override { return n1_ + n2_; }
  std::vector<LoopInfo> loops() const override { return {{"a", n1_}, {"b", n2_}}; }
  void state_from_chain(double, const double* e, double* x) const override {
    for (int i = 0; i < n1_ + n2_; ++i) x[i] = e[i];
  }
  void chain_from_state(double, const double* x, double* e) const override {
    for (int i = 0; i < n1_ + n2_; ++i) e[i] = x[i];
  }
  void actuator_from_chain(double, const double*, const double* v, double* u) const override {
    u[0] = v[0];
    u[1] = v[1];
  }
  void rhs(double, const double* x, const double* u, double* dx) const override {
    for (int i = 0; i + 1 < n1_; ++i) dx[i] = x[i + 1];
    dx[n1_ - 1] = u[0];
    for (int i = n1_; i + 1 < n1_ + n2_; ++i) dx[i] = x[i + 1];
    dx[n1_ + n2_ - 1] = u[1];
  }
  void chain_rate(double, const double*, const double* dx, double* de) const override {
    for (int i = 0; i < n1_ + n2_; ++i) de[i] = dx[i];
  }
  std::string describe() const override { return "two chains"; }

 private:
  int n1_, n2_;
};

/// Unstable first-order plant x' = a x + u (for divergence tests).
class UnstableDouble final : public Plant {
 public:
  explicit UnstableDouble(double a) : a_(a) {}
  std::string_view kind() const override { return "unstable_double"; }
  int state_dim() const override { return 1; }
  std::vector<LoopInfo> loops() const override { return {{"x", 1}}; }
  void state_from_chain(double, const double* e, double* x) const override { x[0] = e[0]; }
  void chain_from_state(double, const double* x, double* e) const override { e[0] = x[0]; }
  void actuator_from_chain(double, const double*, const double* v, double* u) const override {
    u[0] = v[0];
  }
  void rhs(double, const double* x, const double* u, double* dx) const override {
    dx[0] = a_ * x[0] + u[0];
  }
  void chain_rate(double, const double*, const double* dx, double* de) const override {
    de[0] = dx[0];
  }
  std::string describe() const override { return "unstable"; }

 private:
  double a_;
};

/// u = −Σ k_i e_i (static linear state feedback).
class LinearLaw final : public Controller {
 public:
  explicit LinearLaw(std::vector<double> k) : k_(std::move(k)) {}
  std::string_view kind() const override { return "linear_double"; }
  int order() const override { return static_cast<int>(k_.size()); }
  double control(const double* e, const double*) const override {
    double u = 0.0;
    for (std::size_t i = 0; i < k_.size(); ++i) u -= k_[i] * e[i];
    return u;
  }
  std::string describe() const override { return "linear double"; }

 private:
  std::vector<double> k_;
};

/// A law that returns NaN (for the divergence-on-non-finite test).
class NanLaw final : public Controller {
 public:
  std::string_view kind() const override { return "nan_double"; }
  int order() const override { return 1; }
  double control(const double*, const double*) const override { return std::nan(""); }
  std::string describe() const override { return "nan"; }
};

/// The uniform super-twisting algorithm on a first-order loop, written independently of the
/// controller library: u = −λ1 φ1(σ) + v, v' = −λ2 φ2(σ), σ = e_1, z = (v), IC (z1, z2).
/// `expose_split = false` hides super_twisting() so the engine takes the generic path.
class UniformStaDouble final : public Controller {
 public:
  UniformStaDouble(SuperTwistingGains g, bool expose_split = true)
      : g_(g), expose_(expose_split) {
    split_.gains = g;
    split_.sigma_state = 0;
    split_.integral_index = -1;
    split_.v_index = 0;
  }
  std::string_view kind() const override { return "uniform_sta_double"; }
  int order() const override { return 1; }
  int internal_dim() const override { return 1; }
  void initial_internal(const double*, double* z) const override { z[0] = 0.0; }
  double control(const double* e, const double* z) const override {
    return -g_.lambda1 * phi1(e[0]) + z[0];
  }
  void internal_rate(const double* e, const double*, double* dz) const override {
    dz[0] = -g_.lambda2 * phi2(e[0]);
  }
  const SuperTwistingSplit* super_twisting() const override { return expose_ ? &split_ : nullptr; }
  std::optional<double> disturbance_estimate(const double* z) const override { return -z[0]; }
  int augmented_dim() const override { return expose_ ? 1 : 0; }
  std::string describe() const override { return "uniform sta double"; }

  double phi1(double s) const {
    const double a = std::abs(s), sg = (s > 0) - (s < 0);
    return g_.mu1 * sg * std::pow(a, 0.5) + g_.mu2 * sg * std::pow(a, 1.5);
  }
  double phi2(double s) const {
    const double a = std::abs(s), sg = (s > 0) - (s < 0);
    return 0.5 * g_.mu1 * g_.mu1 * sg + 2.0 * g_.mu1 * g_.mu2 * s + 1.5 * g_.mu2 * g_.mu2 * sg * a * a;
  }

 private:
  SuperTwistingGains g_;
  bool expose_;
  SuperTwistingSplit split_;
};

/// UCHOSMA-shaped law on a chain of order n, written independently: u0 = −Σ k_i ⌈e_i⌋^{p_i}
/// (no inner surface), σ = e_n − I, I' = u0, u = u0 − λ1 φ1(σ) + v, v' = −λ2 φ2(σ).
class SplitLawDouble final : public Controller {
 public:
  SplitLawDouble(std::vector<double> k, std::vector<double> p, SuperTwistingGains g)
      : k_(std::move(k)), p_(std::move(p)), sta_(g) {
    split_.gains = g;
    split_.sigma_state = static_cast<int>(k_.size()) - 1;
    split_.integral_index = 0;
    split_.v_index = 1;
  }
  std::string_view kind() const override { return "split_double"; }
  int order() const override { return static_cast<int>(k_.size()); }
  int internal_dim() const override { return 2; }
  double u0(const double* e) const {
    double u = 0.0;
    for (std::size_t i = 0; i < k_.size(); ++i) {
      const double a = std::abs(e[i]), sg = (e[i] > 0) - (e[i] < 0);
      u -= k_[i] * sg * std::pow(a, p_[i]);
    }
    return u;
  }
  double control(const double* e, const double* z) const override {
    const double s = e[k_.size() - 1] - z[0];
    return u0(e) - split_.gains.lambda1 * sta_.phi1(s) + z[1];
  }
  void internal_rate(const double* e, const double* z, double* dz) const override {
    const double s = e[k_.size() - 1] - z[0];
    dz[0] = u0(e);
    dz[1] = -split_.gains.lambda2 * sta_.phi2(s);
  }
  std::optional<double> nominal(const double* e) const override { return u0(e); }
  const SuperTwistingSplit* super_twisting() const override { return &split_; }
  std::optional<double> disturbance_estimate(const double* z) const override { return -z[1]; }
  std::string describe() const override { return "split double"; }

 private:
  std::vector<double> k_, p_;
  UniformStaDouble sta_;
  SuperTwistingSplit split_;
};

inline ClosedLoop make_loop(std::shared_ptr<const Plant> p,
                            std::vector<std::shared_ptr<const Controller>> c) {
  ClosedLoop cl;
  cl.plant = std::move(p);
  cl.controllers = std::move(c);
  return cl;
}

/// The method's name, for test messages.
inline const char* name(SimulationMethod m) {
  return m == SimulationMethod::euler ? "euler" : m == SimulationMethod::implicit ? "implicit" : "sampled";
}

inline SimOptions options(SimulationMethod m, double h, double horizon, double eps = 1e-3) {
  SimOptions o;
  o.settings.method = m;
  o.settings.step = h;
  o.horizon = horizon;
  o.eps = eps;
  return o;
}

}  // namespace uchosma::testing
