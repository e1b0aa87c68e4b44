#pragma once
// Continuous terminal sliding-mode controller (CTSMC) for n = 2, x1' = x2, x2' = u + ρ(t):
//
//   φ_L = x1 + α L^{−1/2} ⌈x2⌋^{3/2},
//   u   = −k1 L^{2/3} ⌈φ_L⌋^{1/3} + w,      w' = −k2 L ⌈φ_L⌋^0 (= −k2 L sign φ_L),   w(0) = 0.
//
// Source: S. Kamal, J. A. Moreno, A. Chalanga, B. Bandyopadhyay, L. M. Fridman, "Continuous
// terminal sliding-mode controller", Automatica 69 (2016) 308–314; the UCHOSMA paper compares
// with it in Sec. 4.1 using k1 = 10, k2 = 5, L = 5, α = 1.
//
// What exactly is implemented, and why: the text of the Automatica paper was not available while
// writing this (the stored references had only abstracts). The structure — a terminal surface
// φ of homogeneity weight 3 for the weights (3, 2) of (x1, x2), a continuous term ⌈φ⌋^{1/3} and
// the integral of a discontinuous term ⌈φ⌋^0 that compensates a Lipschitz ρ (−w → ρ) — is the
// well-known form of that controller. The placement of L is our choice: L is the Lipschitz
// constant |ρ'| ≤ L, and the gains are written so that (k1, k2, α) are the gains for L = 1; the
// exact time-scaling symmetry x → L x (same t) maps the L = 1 closed loop onto the L closed loop.
// With L = 1 the law is u = −k1 ⌈x1 + α ⌈x2⌋^{3/2}⌋^{1/3} + w, w' = −k2 sign(…).
// Internal state z = (w); −w estimates ρ once the state is at the origin.
#include <cmath>
#include <string>

#include "uchosma/controllers/controller.hpp"
#include "uchosma/controllers/lane_model_controller.hpp"
#include "uchosma/controllers/registry.hpp"
#include "uchosma/math/signed_power.hpp"

namespace uchosma {

struct CtsmcGains {
  double k1 = 0.0;     ///< > 0
  double k2 = 0.0;     ///< > 0
  double L = 1.0;      ///< Lipschitz constant of the disturbance, > 0
  double alpha = 1.0;  ///< surface coefficient, > 0
  bool IsValid(std::string* why) const;
  /// The law as plain data (the gains α/√L, −k1 ∛(L²), −k2 L): comparison_laws.hpp's
  /// ctsmc_surface, ctsmc_control and ctsmc_integrator_rate.
  CtsmcLaw law() const;
};

/// φ_L, u and w' of gains g (comparison_laws.hpp's templates on doubles).
inline double ctsmc_surface(const CtsmcGains& g, const double* x) { return ctsmc_surface(g.law(), x); }
inline double ctsmc_control(const CtsmcGains& g, const double* x, double w) { return ctsmc_control(g.law(), x, w); }
inline double ctsmc_integrator_rate(const CtsmcGains& g, const double* x) {
  return ctsmc_integrator_rate(g.law(), x);
}

/// Keys: k [k1, k2], L, alpha (all > 0). Only n = 2.
CtsmcGains ctsmc_gains_from_spec(const ControllerSpec& spec, int n);

class CtsmcController final
    : public LaneModelController<CtsmcLoopModel, LaneLaw::Kind::ctsmc, &LaneLaw::ctsmc> {
 public:
  explicit CtsmcController(CtsmcGains gains);
  std::string_view kind() const override { return "ctsmc"; }
  int order() const override { return 2; }
  int internal_dim() const override { return 1; }
  double control(const double* e, const double* z) const override { return ctsmc_control(law_, e, z[0]); }
  void internal_rate(const double* e, const double* /*z*/, double* dz) const override {
    dz[0] = ctsmc_integrator_rate(law_, e);
  }
  std::optional<double> disturbance_estimate(const double* z) const override { return -z[0]; }
  std::string describe() const override;
  const CtsmcGains& gains() const { return gains_; }

 private:
  CtsmcGains gains_;
};

}  // namespace uchosma
