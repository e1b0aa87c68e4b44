#include "uchosma/controllers/implicit_super_twisting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uchosma {

ImplicitSuperTwistingStep solve_implicit_super_twisting(const SuperTwistingGains& g, double a,
                                                        double b, double w) {
  const double jump = 0.5 * b * g.mu1 * g.mu1;
  if (std::abs(w) <= jump) {
    // z = 0; φ2(0) ∈ [−μ1²/2, μ1²/2] is the selection with b φ2 = w.
    return {0.0, b > 0.0 ? w / b : 0.0};
  }
  const double s = w > 0.0 ? 1.0 : -1.0;
  // For z = s r², the corrected φ2's linear term is 2μ1μ2 z (sign s); the as-printed one uses |z|.
  const double lin_sign = g.phi2 == Phi2Form::corrected ? s : 1.0;
  // f(r) = s·r² + a s (μ1 r + μ2 r³) + b (s μ1²/2 + 2 μ1 μ2 lin_sign r² + s 1.5 μ2² r⁴) − w,
  // written as s·q(r) − w with q(r) increasing in r on [0, ∞) for the corrected form.
  const double c2 = 1.0 + 2.0 * b * g.mu1 * g.mu2 * lin_sign * s;
  auto q = [&](double r) {
    const double r2 = r * r;
    return r2 * c2 + a * (g.mu1 * r + g.mu2 * r2 * r) + b * (0.5 * g.mu1 * g.mu1 + 1.5 * g.mu2 * g.mu2 * r2 * r2);
  };
  auto dq = [&](double r) {
    const double r2 = r * r;
    return 2.0 * r * c2 + a * (g.mu1 + 3.0 * g.mu2 * r2) + 6.0 * b * g.mu2 * g.mu2 * r2 * r;
  };
  const double target = std::abs(w);  // q(r) = |w|
  // Bracket: q(0) = b μ1²/2 < |w|; grow r_hi until q(r_hi) ≥ |w|.
  double lo = 0.0;
  double hi = std::sqrt(target);
  if (g.mu2 > 0.0 && b > 0.0) hi = std::min(hi, std::pow(target / (1.5 * b * g.mu2 * g.mu2), 0.25));
  if (a * g.mu1 > 0.0) hi = std::min(hi, target / (a * g.mu1));
  hi = std::max(hi, 1e-300);
  for (int i = 0; i < 2000 && q(hi) < target; ++i) hi *= 2.0;
  // Safeguarded Newton: a step that leaves the bracket (lo, hi) is a bisection. The tolerances are
  // relative to r, which is √|σ| and so may be far below 1.
  constexpr double tol = 4.0 * std::numeric_limits<double>::epsilon();
  double r = 0.5 * (lo + hi);
  for (int it = 0; it < 200; ++it) {
    const double f = q(r) - target;
    if (f == 0.0) break;  // an exact root: keep it (a bisection step would leave it)
    if (f > 0.0) hi = r; else lo = r;
    const double d = dq(r);
    double next = d > 0.0 ? r - f / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - r) <= tol * r || hi - lo <= tol * hi) {
      r = next;
      break;
    }
    r = next;
  }
  const double z = s * r * r;
  return {z, phi2(g, z)};
}

}  // namespace uchosma
