#pragma once
// Levant's quasi-continuous second-order sliding-mode law for n = 2:
//   u = −a (x2 + ⌈x1⌋^{1/2}) / (|x2| + |x1|^{1/2}),   u(0, 0) = 0,   a > 0.
// Source: A. Levant, "Quasi-continuous high-order sliding-mode controllers", IEEE TAC 50(11),
// 2005, 1812–1816 (the r = 2 member of the family). The law is continuous everywhere except at
// the origin (|u| ≤ a), so is_continuous() is false.
#include <cmath>
#include <string>

#include "uchosma/controllers/controller.hpp"
#include "uchosma/controllers/lane_model_controller.hpp"
#include "uchosma/controllers/registry.hpp"
#include "uchosma/math/signed_power.hpp"

namespace uchosma {

struct QuasiContinuousGains {
  double a = 0.0;  ///< a > 0
  bool IsValid(std::string* why) const;
  /// The law as plain data: u = quasi_continuous_control(law(), x), comparison_laws.hpp.
  QuasiContinuousLaw law() const { return QuasiContinuousLaw{a, pow_form(0.5)}; }
};

/// u of gains g (comparison_laws.hpp's template on doubles).
inline double quasi_continuous_control(const QuasiContinuousGains& g, const double* x) {
  return quasi_continuous_control(g.law(), x);
}

/// Keys: a. Only n = 2.
QuasiContinuousGains quasi_continuous_gains_from_spec(const ControllerSpec& spec, int n);

class QuasiContinuousController final
    : public LaneModelController<QuasiContinuousLoopModel, LaneLaw::Kind::quasi_continuous, &LaneLaw::quasi_continuous> {
 public:
  explicit QuasiContinuousController(QuasiContinuousGains gains);
  std::string_view kind() const override { return "quasi_continuous"; }
  int order() const override { return 2; }
  double control(const double* e, const double* /*z*/) const override {
    return quasi_continuous_control(law_, e);
  }
  bool is_continuous() const override { return false; }
  std::string describe() const override;
  const QuasiContinuousGains& gains() const { return gains_; }

 private:
  QuasiContinuousGains gains_;
};

}  // namespace uchosma
