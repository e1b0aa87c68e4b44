#pragma once
// Theorem 1's conditions on the gains as residuals g: a condition holds when g < 0 (docs/theory.md
// §5, §7). One definition for the conditions check (conditions.hpp), the tuner's constraints
// (which ask g ≤ 0 with margins) and the warning on the super-twisting gains the law has.
//
// Residual ids, with margins m (ResidualMargins; all 0 for the check):
//   gain_dominance[i]  η_i Δ0^{1−α_i} − (1 − m.strict)       k_i > χ_i Δ0^{1−α_i}, χ_i = η_i k_i
//   hurwitz            m.hurwitz − stability margin of s^n + a_n s^{n−1} + … + a_1,
//                      a_i = k_i Δ0^{α_i−1} + χ_i
// or, for variant fixed_time (docs/theory.md §13), in their place:
//   hurwitz_origin     m.hurwitz − stability margin of s^n + k_n s^{n−1} + … + k_1
//   hurwitz_infinity   the same with k∞
// and for the super-twisting part:
//   sta_gain_1         (1 + m.strict) 2√Δ / λ1 − 1           λ1 > 2√Δ (Theorem 1, μ1 = 1)
//   sta_gain_2         (1 + m.strict) 2Δ / λ2 − 1            λ2 > 2Δ
//   sta_gain_1_mu      lambda1_lower_bound(Δ, μ1, m.strict) / λ1 − 1
//   sta_gain_2_mu      lambda2_lower_bound(Δ, μ1, m.strict) / λ2 − 1
// A residual that cannot be evaluated (non-finite gains) is NaN or +∞: it does not hold.
#include <string>
#include <vector>

#include "uchosma/controllers/super_twisting_law.hpp"
#include "uchosma/controllers/uchosma.hpp"

namespace uchosma {

struct Residual {
  std::string id;
  double g = 0.0;  ///< < 0: the condition holds
};

struct ResidualMargins {
  double strict = 0.0;   ///< relative margin of the strict inequalities: x > b becomes x ≥ (1 + strict) b
  double hurwitz = 0.0;  ///< stability margin the Hurwitz polynomials must have (−max Re root)
};

/// Lower bounds on λ1, λ2 for Theorem 1's conditions and the same conditions on the super-twisting
/// gains the law has for a given μ1: φ1 ≈ μ1⌈σ⌋^{1/2} near 0 and φ2's discontinuous term is
/// (μ1²/2) sign σ, so the effective gains are λ1 μ1 and λ2 μ1²/2 and the classical conditions
/// λ1 μ1 > 2√Δ, λ2 μ1²/2 > Δ. Theorem 1 states them for μ1 = 1; with μ1 < 1 they are stronger
/// than Theorem 1's and σ need not converge without them. Both times (1 + strict).
double lambda1_lower_bound(double Delta, double mu1, double strict);
double lambda2_lower_bound(double Delta, double mu1, double strict);

/// gain_dominance[1..n] and hurwitz (Theorem 1's, whatever the variant).
std::vector<Residual> theorem1_residuals(const UchosmaGains& g, const ResidualMargins& m = {});
/// hurwitz_origin and hurwitz_infinity (variant fixed_time's).
std::vector<Residual> fixed_time_residuals(const UchosmaGains& g, const ResidualMargins& m = {});
/// The residuals of the gains' own variant: fixed_time_residuals for fixed_time, else theorem1_residuals.
std::vector<Residual> nominal_residuals(const UchosmaGains& g, const ResidualMargins& m = {});

/// sta_gain_1, sta_gain_2, sta_gain_1_mu, sta_gain_2_mu. Throws std::invalid_argument for a Δ
/// that is not finite and ≥ 0 (Δ = 0: every bound is 0, any positive gain holds).
std::vector<Residual> super_twisting_residuals(const SuperTwistingGains& g, double Delta, const ResidualMargins& m = {});

/// The residual `id` of `rs`; throws std::out_of_range when there is none.
double residual(const std::vector<Residual>& rs, const std::string& id);

}  // namespace uchosma
