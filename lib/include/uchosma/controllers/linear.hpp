#pragma once
// Linear state feedback for the chain of integrators:
//   u = −Σ_{i=1..n} k_i x_i,   k_i > 0
// (asymptotically stable iff s^n + k_n s^{n−1} + … + k_1 is Hurwitz; the textbook baseline, e.g.
// Khalil, "Nonlinear Systems", 3rd ed., 2002, §12). It rejects no persistent disturbance.
#include <string>
#include <vector>

#include "uchosma/controllers/controller.hpp"
#include "uchosma/controllers/lane_model_controller.hpp"
#include "uchosma/controllers/registry.hpp"

namespace uchosma {

struct LinearGains {
  std::vector<double> k;  ///< k_i > 0
  int n() const { return static_cast<int>(k.size()); }
  /// 1 ≤ n ≤ kMaxLawOrder, every k_i finite and > 0.
  bool IsValid(std::string* why) const;
  /// The law as plain data (valid gains only): u = linear_law(law(), x), comparison_laws.hpp.
  LinearLaw law() const;
};

/// u of valid gains (linear_law on doubles).
inline double linear_control(const LinearGains& g, const double* x) { return linear_law(g.law(), x); }

/// Keys: k (n values). n = 1..kMaxLawOrder (the plain-data law holds up to 8 gains, as
/// bhat_bernstein's).
LinearGains linear_gains_from_spec(const ControllerSpec& spec, int n);

class LinearController final
    : public LaneModelController<LinearLoopModel, LaneLaw::Kind::linear, &LaneLaw::linear> {
 public:
  explicit LinearController(LinearGains gains);
  std::string_view kind() const override { return "linear"; }
  int order() const override { return gains_.n(); }
  double control(const double* e, const double* /*z*/) const override { return linear_law(law_, e); }
  std::string describe() const override;
  const LinearGains& gains() const { return gains_; }

 private:
  LinearGains gains_;
};

}  // namespace uchosma
