// Theorem 1's conditions as residuals (lib/include/uchosma/theory/residuals.hpp).
#include "uchosma/theory/residuals.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "uchosma/theory/hurwitz.hpp"

namespace uchosma {
namespace {

/// m − the stability margin of s^n + a_n s^{n−1} + … + a_1; +∞ when a coefficient is not finite.
double hurwitz_residual(const std::vector<double>& a, double m) {
  for (double v : a)
    if (!std::isfinite(v)) return std::numeric_limits<double>::infinity();
  return m - stability_margin(monic_from_paper_coefficients(a));
}

/// bound / x − 1 (< 0 when x > bound); +∞ when x is not finite and > 0.
double ratio_residual(double bound, double x) {
  return x > 0.0 && std::isfinite(x) ? bound / x - 1.0 : std::numeric_limits<double>::infinity();
}

}  // namespace

double lambda1_lower_bound(double Delta, double mu1, double strict) {
  return (1.0 + strict) * 2.0 * std::sqrt(Delta) * std::max(1.0, 1.0 / mu1);
}

double lambda2_lower_bound(double Delta, double mu1, double strict) {
  return (1.0 + strict) * 2.0 * Delta * std::max(1.0, 1.0 / (mu1 * mu1));
}

std::vector<Residual> fixed_time_residuals(const UchosmaGains& g, const ResidualMargins& m) {
  return {{"hurwitz_origin", hurwitz_residual(g.nominal.k, m.hurwitz)},
          {"hurwitz_infinity", hurwitz_residual(g.nominal.k_inf, m.hurwitz)}};
}

std::vector<Residual> nominal_residuals(const UchosmaGains& g, const ResidualMargins& m) {
  return g.nominal.fixed_time() ? fixed_time_residuals(g, m) : theorem1_residuals(g, m);
}

std::vector<Residual> theorem1_residuals(const UchosmaGains& g, const ResidualMargins& m) {
  const NominalGains& nom = g.nominal;
  std::vector<Residual> out;
  std::vector<double> a;
  for (std::size_t i = 0; i < nom.k.size(); ++i) {
    const double ai = nom.alpha[i];
    out.push_back({"gain_dominance[" + std::to_string(i + 1) + "]",
                   nom.eta[i] * std::pow(g.delta0, 1.0 - ai) - (1.0 - m.strict)});
    a.push_back(nom.k[i] * std::pow(g.delta0, ai - 1.0) + nom.eta[i] * nom.k[i]);
  }
  out.push_back({"hurwitz", hurwitz_residual(a, m.hurwitz)});
  return out;
}

std::vector<Residual> super_twisting_residuals(const SuperTwistingGains& g, double Delta, const ResidualMargins& m) {
  // Δ = 0 (an undisturbed plant, problems/README.md) is valid: every bound is 0, so any
  // positive gain satisfies it.
  if (!(Delta >= 0.0) || !std::isfinite(Delta))
    throw std::invalid_argument("super_twisting_residuals: Delta = " + std::to_string(Delta) + " must be finite and >= 0");
  const double inf = std::numeric_limits<double>::infinity();
  const bool mu_ok = g.mu1 > 0.0 && std::isfinite(g.mu1);
  return {
      {"sta_gain_1", ratio_residual((1.0 + m.strict) * 2.0 * std::sqrt(Delta), g.lambda1)},
      {"sta_gain_2", ratio_residual((1.0 + m.strict) * 2.0 * Delta, g.lambda2)},
      {"sta_gain_1_mu", mu_ok ? ratio_residual(lambda1_lower_bound(Delta, g.mu1, m.strict), g.lambda1) : inf},
      {"sta_gain_2_mu", mu_ok ? ratio_residual(lambda2_lower_bound(Delta, g.mu1, m.strict), g.lambda2) : inf},
  };
}

double residual(const std::vector<Residual>& rs, const std::string& id) {
  for (const Residual& r : rs)
    if (r.id == id) return r.g;
  throw std::out_of_range("no residual '" + id + "'");
}

}  // namespace uchosma
