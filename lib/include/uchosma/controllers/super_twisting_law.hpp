#pragma once
// The (uniform) super-twisting law, paper eqs. (2)–(3) and (10)–(12), with docs/theory.md §9.1's
// correction of φ2:
//   u_D = −λ1 φ1(σ) + v,   v' = −λ2 φ2(σ),
//   φ1(z) = μ1 ⌈z⌋^{1/2} + μ2 ⌈z⌋^{3/2},
//   φ2(z) = φ1'(z) φ1(z) = (μ1²/2) sign z + 2 μ1 μ2 z + (3/2) μ2² ⌈z⌋²        (corrected, default)
//   φ2(z) = (μ1²/2) sign z + 2 μ1 μ2 |z| + (3/2) μ2² ⌈z⌋²                     (as printed, eq. 12)
// The standard super-twisting algorithm is the case μ1 = 1, μ2 = 0: φ1 = ⌈z⌋^{1/2}, φ2 = ½ sign z.
#include <cmath>
#include <string>
#include <string_view>

#include "uchosma/math/signed_power.hpp"

namespace uchosma {

/// Which φ2 to use. `corrected` is the theory's; `as_printed` reproduces the paper's typo.
enum class Phi2Form { corrected, as_printed };
std::string_view to_string(Phi2Form f);
/// Parses "corrected" / "as_printed"; returns false for anything else.
bool parse_phi2_form(std::string_view text, Phi2Form* out);

/// Gains of the super-twisting part. λ1, λ2 > 0, μ1 > 0, μ2 ≥ 0.
struct SuperTwistingGains {
  double lambda1 = 0.0;
  double lambda2 = 0.0;
  double mu1 = 1.0;
  double mu2 = 0.0;
  Phi2Form phi2 = Phi2Form::corrected;

  /// True when every gain is finite and in range; otherwise `why` names the field and rule.
  bool IsValid(std::string* why) const;
};

/// φ1(z) = μ1 ⌈z⌋^{1/2} + μ2 ⌈z⌋^{3/2}.
template <class T>
T phi1(const SuperTwistingGains& g, const T& z) {
  return g.mu1 * signed_power(z, 0.5) + g.mu2 * signed_power(z, 1.5);
}

/// φ1'(z) = μ1 / (2|z|^{1/2}) + (3/2) μ2 |z|^{1/2} for z ≠ 0 (infinite at 0).
template <class T>
T phi1_derivative(const SuperTwistingGains& g, const T& z) {
  using std::abs;
  using std::sqrt;
  const T r = sqrt(abs(z));
  return g.mu1 / (2.0 * r) + 1.5 * g.mu2 * r;
}

/// φ2(z) in the selected form; sign(0) = 0 (the implicit engine resolves the set-valued case).
template <class T>
T phi2(const SuperTwistingGains& g, const T& z) {
  using std::abs;
  const T lin = g.phi2 == Phi2Form::corrected ? T(z) : T(abs(z));
  return 0.5 * g.mu1 * g.mu1 * sign(z) + 2.0 * g.mu1 * g.mu2 * lin +
         1.5 * g.mu2 * g.mu2 * signed_power(z, 2.0);
}

/// u_D = −λ1 φ1(σ) + v.
template <class T>
T super_twisting_output(const SuperTwistingGains& g, const T& sigma, const T& v) {
  return -g.lambda1 * phi1(g, sigma) + v;
}

/// v' = −λ2 φ2(σ).
template <class T>
T super_twisting_integrator_rate(const SuperTwistingGains& g, const T& sigma) {
  return -g.lambda2 * phi2(g, sigma);
}

}  // namespace uchosma
