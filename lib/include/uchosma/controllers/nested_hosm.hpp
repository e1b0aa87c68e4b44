#pragma once
// Levant's nested r-sliding controllers, the paper's HODSMC for any order (its ref. [2]):
//   u = −α Ψ_{r−1,r}(σ, σ̇, …, σ^(r−1)),
//   Ψ_{0,r} = sign σ,
//   Ψ_{i,r} = sign(σ^(i) + β_i N_{i,r} Ψ_{i−1,r}),                         i = 1 … r−1,
//   N_{i,r} = (|σ|^{p/r} + |σ̇|^{p/(r−1)} + … + |σ^(i−1)|^{p/(r−i+1)})^{(r−i)/p},
//   p = lcm(1, …, r),  α > 0,  β_i > 0 (so N_{1,r} = |σ|^{(r−1)/r}).
// With Levant's β (the defaults of this law) the first four members are
//   r = 1:  u = −α sign σ
//   r = 2:  u = −α sign(σ̇ + |σ|^{1/2} sign σ)
//   r = 3:  u = −α sign(σ̈ + 2 (|σ̇|³ + |σ|²)^{1/6} sign(σ̇ + |σ|^{2/3} sign σ))
//   r = 4:  u = −α sign{σ⃛ + 3 (σ̈⁶ + σ̇⁴ + |σ|³)^{1/12} sign[σ̈ + (σ̇⁴ + |σ|³)^{1/6} sign(σ̇ + 0.5 |σ|^{3/4} sign σ)]}
// i.e. β = (1), (1, 2), (0.5, 1, 3).
// Source: A. Levant, "Higher-order sliding modes, differentiation and output-feedback control",
// Int. J. Control 76(9/10), 2003, 924–941, Sec. 3 (first in A. Levant, "Universal SISO
// sliding-mode controllers with finite-time convergence", IEEE TAC 46(9), 2001). Levant: with
// the β_i chosen (sufficiently large, in this order) the law makes σ = … = σ^(r−1) = 0 in finite
// time for σ^(r) = h + g u, |h| ≤ C, 0 < K_m ≤ g ≤ K_M, once α is large enough; no closed-form
// bound on α is given. On this toolkit's chain coordinates e_1..e_n (σ = e_1, σ^(i) = e_{i+1},
// the plant's actuator map makes e_n' = v + F) that means α above the lumped disturbance F plus a
// margin the β_i require.
//
// Homogeneity: under the dilation d_κ: σ^(i) → κ^{r−i} σ^(i) every N_{i,r} scales by κ^{r−i}, so
// each sign argument scales by a positive factor and u(d_κ x) = u(x); trajectories of
// σ^(r) = u map to trajectories, t → κ t (the tests use this).
//
// The control takes the values −α, 0, α only: discontinuous by design (the paper's Fig. 13);
// is_continuous() is false and the law is odd.
#include <cmath>
#include <string>
#include <vector>

#include "uchosma/controllers/controller.hpp"
#include "uchosma/controllers/lane_model_controller.hpp"
#include "uchosma/controllers/registry.hpp"
#include "uchosma/math/signed_power.hpp"

namespace uchosma {

/// Highest order with Levant's default β (and the highest this law is registered for).
inline constexpr int kNestedHosmMaxOrder = kNestedHosmLawOrder;

struct NestedHosmGains {
  int r = 0;                 ///< the sliding order = loop order, 1..kNestedHosmMaxOrder
  double alpha = 0.0;        ///< α > 0, the control magnitude
  std::vector<double> beta;  ///< β_1..β_{r−1} > 0
  /// 1 ≤ r ≤ kNestedHosmMaxOrder, α finite and > 0, r − 1 finite β_i > 0.
  bool IsValid(std::string* why) const;
};

/// Levant's β for order r (2003, Sec. 3): (), (1), (1, 2), (0.5, 1, 3). Empty outside 1..4.
std::vector<double> nested_hosm_default_beta(int r);

/// p = lcm(1, …, r): 1, 2, 6, 12 for r = 1..4.
int nested_hosm_p(int r);

/// The law as plain data for order r, magnitude α and β_1..β_{r−1} (1 ≤ r ≤ kNestedHosmMaxOrder,
/// r − 1 values of β): comparison_laws.hpp's nested_hosm_norm, nested_hosm_psi and
/// nested_hosm_control read it.
NestedHosmLaw nested_hosm_law(int r, double alpha, const std::vector<double>& beta);

/// N_{i,r}(x) for 1 ≤ i ≤ r − 1, x = (σ, σ̇, …) (comparison_laws.hpp's template on doubles).
/// Overflow-safe: when the sum overflows it is evaluated in logarithms.
inline double nested_hosm_norm(int i, int r, const double* x) {
  return nested_hosm_norm(nested_hosm_law(r, 1.0, nested_hosm_default_beta(r)), i, x);
}

/// Ψ_{i,r}(x) ∈ {−1, 0, 1} for 0 ≤ i ≤ r − 1 (g.r = r) and u = −α Ψ_{r−1,r}(x) of valid gains.
inline double nested_hosm_psi(const NestedHosmGains& g, int i, const double* x) {
  return nested_hosm_psi(nested_hosm_law(g.r, g.alpha, g.beta), i, x);
}
inline double nested_hosm_control(const NestedHosmGains& g, const double* x) {
  return nested_hosm_control(nested_hosm_law(g.r, g.alpha, g.beta), x);
}

/// Keys: alpha (> 0, required), beta (n − 1 values > 0; default Levant's). Orders 1..4.
NestedHosmGains nested_hosm_gains_from_spec(const ControllerSpec& spec, int n);

class NestedHosmController final
    : public LaneModelController<NestedHosmLoopModel, LaneLaw::Kind::nested_hosm, &LaneLaw::nested_hosm> {
 public:
  explicit NestedHosmController(NestedHosmGains gains);
  std::string_view kind() const override { return "nested_hosm"; }
  int order() const override { return gains_.r; }
  double control(const double* e, const double* /*z*/) const override { return nested_hosm_control(law_, e); }
  bool is_continuous() const override { return false; }
  std::string describe() const override;
  const NestedHosmGains& gains() const { return gains_; }

 private:
  NestedHosmGains gains_;
};

}  // namespace uchosma
