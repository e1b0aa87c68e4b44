#pragma once
// The super-twisting laws on a first-order loop (relative degree 1, n = 1), e1' = u + F(t):
//
//   uniform_sta  u = −λ1 φ1(e1) + v,   v' = −λ2 φ2(e1),
//                φ1(z) = μ1 ⌈z⌋^{1/2} + μ2 ⌈z⌋^{3/2},  φ2 = φ1' φ1 (corrected, docs/theory.md §9.1),
//                the uniform super-twisting algorithm of the paper's eqs. (2)–(3) and Lemma 1
//                (after Cruz-Zavala, Moreno, Fridman, "Uniform robust exact differentiator",
//                IEEE TAC 56(11), 2011);
//   sta          the standard super-twisting algorithm, μ1 = 1, μ2 = 0:
//                u = −k1 ⌈e1⌋^{1/2} + v,  v' = −k2 ½ sign e1   (k1 = λ1, k2 = λ2; Levant,
//                "Sliding order and sliding accuracy in sliding mode control", IJC 58(6), 1993,
//                in the φ-normalisation of Moreno & Osorio, IEEE TAC 57(4), 2012).
//
// The laws themselves are SuperTwistingLoopModel (controllers/uchosma_loop.hpp) on the templates of
// super_twisting_law.hpp and implicit_super_twisting.hpp, written once for any scalar: the scalar
// engines and the vector engine's lanes run the same model.
// Internal state z = (v); −v estimates F once e1 = 0. The initial condition of these loops is
// (z1, z2) of paper eq. (5), z2 = v + F: augmented_dim() = 1 (see Controller::augmented_dim).
#include <string>

#include "uchosma/controllers/controller.hpp"
#include "uchosma/controllers/lane_model_controller.hpp"
#include "uchosma/controllers/registry.hpp"
#include "uchosma/controllers/super_twisting_law.hpp"

namespace uchosma {

/// Keys: lambda [λ1, λ2] (> 0), mu [μ1 > 0, μ2 ≥ 0]; spec.phi2 "corrected" (default) / "as_printed".
/// Only n = 1. Throws ControllerSpecError naming the key.
SuperTwistingGains uniform_sta_gains_from_spec(const ControllerSpec& spec, int n);
/// Keys: lambda [k1, k2] (> 0) only; μ1 = 1, μ2 = 0 forced. Only n = 1.
SuperTwistingGains sta_gains_from_spec(const ControllerSpec& spec, int n);

class SuperTwistingController final
    : public LaneModelController<SuperTwistingLoopModel, LaneLaw::Kind::super_twisting,
                                 &LaneLaw::super_twisting> {
 public:
  /// `standard` selects the kind name "sta" (gains must then have μ1 = 1, μ2 = 0) instead of
  /// "uniform_sta". Throws std::invalid_argument for invalid gains.
  SuperTwistingController(SuperTwistingGains gains, bool standard);

  std::string_view kind() const override { return standard_ ? "sta" : "uniform_sta"; }
  int order() const override { return 1; }
  int internal_dim() const override { return 1; }
  double control(const double* e, const double* z) const override {
    double vchain, dz, sigma, u0;
    evaluate(e, z, &vchain, &dz, &sigma, &u0);
    return vchain;
  }
  void internal_rate(const double* e, const double* z, double* dz) const override {
    double vchain, sigma, u0;
    evaluate(e, z, &vchain, dz, &sigma, &u0);
  }
  const SuperTwistingSplit* super_twisting() const override { return &split_; }
  std::optional<double> disturbance_estimate(const double* z) const override { return -z[0]; }
  int augmented_dim() const override { return 1; }
  bool is_odd() const override { return split_.gains.phi2 == Phi2Form::corrected; }
  std::string describe() const override;

  const SuperTwistingGains& gains() const { return split_.gains; }

 private:
  SuperTwistingSplit split_;
  bool standard_;
};

}  // namespace uchosma
