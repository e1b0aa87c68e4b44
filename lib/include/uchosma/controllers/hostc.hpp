#pragma once
// Higher-order super-twisting controller (HOSTC) for the chain x_i' = x_{i+1}, x_n' = u + ρ(t),
// n = 2 or 3:
//
//   u  = −Σ_{i=1..n} k_i ⌈x_i⌋^{1/(n+2−i)} + w,      w' = −k_{n+1} ⌈x_1⌋^0 (= −k_{n+1} sign x1),
//   w(0) = 0.
//
// Source: S. Kamal, A. Chalanga, J. A. Moreno, L. Fridman, B. Bandyopadhyay, "Higher order
// super-twisting algorithm", 13th Int. Workshop on Variable Structure Systems (VSS), 2014; the
// UCHOSMA paper compares with it in Sec. 4.2 (n = 3).
//
// What exactly is implemented, and why: the text of the VSS paper was not available while writing
// this. We implement the form that defines the idea — a continuous homogeneous finite-time law of
// degree −1 for the weights (n+1, n, …, 2) of (x1, …, xn) plus the integral of a discontinuous
// term, so the control is continuous and w → −ρ compensates a Lipschitz disturbance. The
// continuous part is Bhat–Bernstein's law with α_n = 1/2 (its exponents 1/(n+2−i) are eq. (13)'s
// α_i for α = 1/2); the integral acts on sign x1, which for n = 1 gives back the standard
// super-twisting algorithm (u = −k1 ⌈x1⌋^{1/2} + w, w' = −k2 sign x1) and for n = 2 the continuous
// twisting algorithm of Torres-González, Fridman, Moreno (CDC 2015) without its sign x2 term.
// Gains must be verified by simulation (the verifier does); no analytic condition is claimed.
// Orders: the registry accepts n = 2, 3 only. For n ≥ 4 the exponents go down to 1/(n+1), far from
// the "α close to 1" regime in which Bhat–Bernstein's law is known to be stable, and a random
// search over gains found none that stabilised the chain; the paper itself uses HOSTC at n = 3.
// Internal state z = (w); −w estimates ρ at the origin.
#include <string>
#include <vector>

#include "uchosma/controllers/controller.hpp"
#include "uchosma/controllers/lane_model_controller.hpp"
#include "uchosma/controllers/registry.hpp"
#include "uchosma/math/signed_power.hpp"

namespace uchosma {

struct HostcGains {
  std::vector<double> k;  ///< k_1..k_{n+1}, all > 0 (k_{n+1} is the integral gain)

  int n() const { return static_cast<int>(k.size()) - 1; }
  /// 2 ≤ n ≤ kMaxLawOrder, every k_i finite and > 0.
  bool IsValid(std::string* why) const;
  /// The law as plain data (valid gains only): comparison_laws.hpp's hostc_control and
  /// hostc_integrator_rate.
  HostcLaw law() const;
};

/// Exponent of x_i (i = 0..n−1, zero-based) in the continuous part: 1/(n+1−i).
inline double hostc_exponent(int n, int i) { return 1.0 / static_cast<double>(n + 1 - i); }

/// u = −Σ k_i ⌈x_i⌋^{1/(n+2−i)} + w and w' = −k_{n+1} sign x1 of gains g (comparison_laws.hpp's
/// templates on doubles).
inline double hostc_control(const HostcGains& g, const double* x, double w) { return hostc_control(g.law(), x, w); }
inline double hostc_integrator_rate(const HostcGains& g, const double* x) {
  return hostc_integrator_rate(g.law(), x);
}

/// Keys: k (n + 1 values: k_1..k_n, then the integral gain k_{n+1}). n = 2 or 3.
HostcGains hostc_gains_from_spec(const ControllerSpec& spec, int n);

class HostcController final
    : public LaneModelController<HostcLoopModel, LaneLaw::Kind::hostc, &LaneLaw::hostc> {
 public:
  explicit HostcController(HostcGains gains);
  std::string_view kind() const override { return "hostc"; }
  int order() const override { return gains_.n(); }
  int internal_dim() const override { return 1; }
  double control(const double* e, const double* z) const override { return hostc_control(law_, e, z[0]); }
  void internal_rate(const double* e, const double* /*z*/, double* dz) const override {
    dz[0] = hostc_integrator_rate(law_, e);
  }
  std::optional<double> disturbance_estimate(const double* z) const override { return -z[0]; }
  std::string describe() const override;
  const HostcGains& gains() const { return gains_; }

 private:
  HostcGains gains_;
};

}  // namespace uchosma
