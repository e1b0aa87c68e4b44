#pragma once
// Twisting algorithm, the paper's HODSMC (Sec. 4.1, its ref. [2]), for n = 2:
//   u = −K1 sign x1 − K2 sign x2,   K1 > K2 > 0.
// Source: S. V. Emel'yanov, S. K. Korovin, A. Levant (1986); A. Levant, "Sliding order and
// sliding accuracy in sliding mode control", Int. J. Control 58(6), 1993. Discontinuous: it
// chatters by design (the paper's Figs. 3, 13).
#include <string>

#include "uchosma/controllers/controller.hpp"
#include "uchosma/controllers/lane_model_controller.hpp"
#include "uchosma/controllers/registry.hpp"
#include "uchosma/math/signed_power.hpp"

namespace uchosma {

struct TwistingGains {
  double K1 = 0.0;
  double K2 = 0.0;
  /// Finite and K1 > K2 > 0 (needed for convergence of the unperturbed double integrator).
  bool IsValid(std::string* why) const;
  /// The law as plain data: u = twisting_law(law(), x), comparison_laws.hpp.
  TwistingLaw law() const { return TwistingLaw{K1, K2}; }
};

/// u (twisting_law on doubles).
inline double twisting_control(const TwistingGains& g, const double* x) { return twisting_law(g.law(), x); }

/// Keys: K [K1, K2]. Only n = 2.
TwistingGains twisting_gains_from_spec(const ControllerSpec& spec, int n);

class TwistingController final
    : public LaneModelController<TwistingLoopModel, LaneLaw::Kind::twisting, &LaneLaw::twisting> {
 public:
  explicit TwistingController(TwistingGains gains);
  std::string_view kind() const override { return "twisting"; }
  int order() const override { return 2; }
  double control(const double* e, const double* /*z*/) const override { return twisting_law(law_, e); }
  bool is_continuous() const override { return false; }
  std::string describe() const override;
  const TwistingGains& gains() const { return gains_; }

 private:
  TwistingGains gains_;
};

}  // namespace uchosma
