// Theorem 1 and Lemma 1 checks (docs/theory.md §5, §7): one Condition per id, in the order of
// conditions.hpp, each with the numbers a user needs to see why it holds or fails.
#include "uchosma/theory/conditions.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "theory/exponents.hpp"
#include "uchosma/theory/alpha.hpp"
#include "uchosma/theory/fixed_time.hpp"
#include "uchosma/theory/hurwitz.hpp"
#include "uchosma/theory/residuals.hpp"

namespace uchosma {
namespace {

/// Relative tolerance of the `alpha_recursion` condition for explicitly given α_i (lets users
/// write 0.3333 for 1/3).
constexpr double kAlphaRecursionTolerance = 1e-3;

using theory_detail::num;
using theory_detail::vec;
using theory_detail::polynomial_text;
using theory_detail::verdict;

void validate_delta(double Delta, const char* who) {
  if (!(Delta >= 0.0) || !std::isfinite(Delta)) {
    std::ostringstream os;
    os << who << ": Delta = " << Delta << " must be finite and >= 0";
    throw std::invalid_argument(os.str());
  }
}


}  // namespace

bool TheoremReport::all_hold() const {
  for (const auto& c : conditions)
    if (!c.holds) return false;
  return true;
}

double lemma1_tmax(double lambda1, double lambda2) {
  if (!(lambda1 > 0.0) || !(lambda2 > 0.0) || !std::isfinite(lambda1) || !std::isfinite(lambda2)) {
    std::ostringstream os;
    os << "lemma1_tmax: lambda1 = " << lambda1 << ", lambda2 = " << lambda2
       << " must both be finite and > 0";
    throw std::invalid_argument(os.str());
  }
  return (6.0 / lambda2) * std::pow(lambda2 / lambda1, 4.0) +
         (2.0 / lambda1) * std::pow(lambda1 / lambda2, 0.75);
}

std::vector<Condition> super_twisting_conditions(const SuperTwistingGains& g, double Delta) {
  validate_delta(Delta, "super_twisting_conditions");
  const std::vector<Residual> rs = super_twisting_residuals(g, Delta);
  std::vector<Condition> out;
  {
    Condition c;
    c.id = "sta_gain_1";
    c.value = g.lambda1;
    c.bound = 2.0 * std::sqrt(Delta);
    c.margin = c.value - c.bound;
    c.holds = residual(rs, c.id) < 0.0;
    c.text = "λ1 = " + num(c.value) + " must exceed 2√Δ = " + num(c.bound) + " (Δ = " +
             num(Delta) + ")" + verdict(c.holds, c.margin);
    out.push_back(c);
  }
  {
    Condition c;
    c.id = "sta_gain_2";
    c.value = g.lambda2;
    c.bound = 2.0 * Delta;
    c.margin = c.value - c.bound;
    c.holds = residual(rs, c.id) < 0.0;
    c.text = "λ2 = " + num(c.value) + " must exceed 2Δ = " + num(c.bound) + " (Δ = " + num(Delta) +
             ")" + verdict(c.holds, c.margin);
    out.push_back(c);
  }
  return out;
}

std::optional<std::string> lemma1_not_covered(const SuperTwistingGains& g) {
  // The printed φ2 differs from φ1′φ1 only in the 2μ1μ2 term: with μ2 = 0 it is the same law.
  if (g.phi2 == Phi2Form::corrected || g.mu2 == 0.0) return std::nullopt;
  return "φ2 = \"as_printed\" (eq. 12 as printed, with 2μ1μ2|z|) is not φ1′φ1, the form the "
         "proofs of Lemma 1 and Theorem 1 need";
}

std::optional<std::string> theorem1_not_covered(const UchosmaGains& g) {
  std::string why;
  switch (g.nominal.variant) {
    case UchosmaVariant::theorem:
      break;
    case UchosmaVariant::printed_4_1:
    case UchosmaVariant::printed_4_4:
      why = "variant \"" + std::string(to_string(g.nominal.variant)) +
            "\" (s_i = x_i + η_i ⌈x_i⌋^α_i, as printed) is not eq. (9)'s law "
            "(s_i = x_i + η_i ⌈x_i⌋^(1/α_i)), the one Theorem 1 is proved for";
      break;
    case UchosmaVariant::printed_4_2:
      why = "variant \"printed_4_2\" (outer exponents 1/α_i for i ≥ 2, as printed in Sec. 4.2) is "
            "not eq. (9)'s law (outer exponents α_i), the one Theorem 1 is proved for";
      break;
    case UchosmaVariant::fixed_time:
      why = "variant \"fixed_time\" adds the high-degree part −Σ k∞_i ⌈x_i⌋^β_i to eq. (9)'s law, "
            "the one Theorem 1 is proved for (its own conditions: docs/theory.md §13)";
      break;
  }
  if (auto st = lemma1_not_covered(g.sta)) why += (why.empty() ? "" : "; ") + *st;
  if (why.empty()) return std::nullopt;
  return why;
}

TheoremReport check_theorem1(const UchosmaGains& g, double Delta) {
  validate_delta(Delta, "check_theorem1");
  const NominalGains& nom = g.nominal;
  const int n = nom.n();
  const auto un = static_cast<std::size_t>(n);
  if (n < 1 || nom.eta.size() != un || nom.alpha.size() != un) {
    std::ostringstream os;
    os << "check_theorem1: k, eta and alpha must have the same length n >= 1 (got " << nom.k.size()
       << ", " << nom.eta.size() << ", " << nom.alpha.size() << ")";
    throw std::invalid_argument(os.str());
  }
  const std::vector<double> chi = g.chi();
  const double d0 = g.delta0;

  TheoremReport rep;
  rep.conditions = super_twisting_conditions(g.sta, Delta);
  const std::vector<Residual> nominal = theorem1_residuals(g);

  {  // alpha_range
    Condition c;
    c.id = "alpha_range";
    c.value = g.alpha;
    c.bound = g.alpha < 0.5 ? 0.0 : 1.0;  // the nearer end of (0, 1)
    c.margin = std::min(g.alpha, 1.0 - g.alpha);
    c.holds = g.alpha > 0.0 && g.alpha < 1.0;
    if (std::isnan(g.alpha)) c.margin = -std::numeric_limits<double>::infinity();
    c.text = "α = " + num(g.alpha) + " must lie in (0, 1)" + verdict(c.holds, c.margin);
    rep.conditions.push_back(c);
  }
  {  // alpha_recursion
    Condition c;
    c.id = "alpha_recursion";
    c.value = alpha_recursion_residual(nom.alpha);
    c.bound = kAlphaRecursionTolerance;
    c.margin = c.bound - c.value;
    c.holds = c.value <= c.bound;
    if (g.alpha_explicit) {
      std::string ref;
      const double last = nom.alpha.back();
      if (last > 0.0 && last < 1.0) ref = ", eq. (13) gives " + vec(alpha_recursion(n, last));
      c.text = "explicit α_i = " + vec(nom.alpha) + " must follow eq. (13) from α_n = " +
               num(last) + ref + ": largest relative deviation " + num(c.value) +
               " vs tolerance " + num(c.bound) + (c.holds ? " — holds" : " — fails");
    } else {
      c.text = "α_i = " + vec(nom.alpha) + " generated by eq. (13) from α = " + num(g.alpha) +
               ": holds by construction (deviation " + num(c.value) + ")";
    }
    rep.conditions.push_back(c);
  }
  {  // chi_positive: worst index = smallest χ_i
    std::size_t w = 0;
    for (std::size_t i = 1; i < un; ++i)
      if (chi[i] < chi[w]) w = i;
    Condition c;
    c.id = "chi_positive";
    c.value = chi[w];
    c.bound = 0.0;
    c.margin = c.value;
    c.holds = c.value > 0.0;
    c.text = "χ_i = η_i k_i must be > 0 for every i; smallest is χ_" + std::to_string(w + 1) +
             " = " + num(c.value) + " (χ = " + vec(chi) + ")" + verdict(c.holds, c.margin);
    rep.conditions.push_back(c);
  }
  {  // gain_dominance: k_i > χ_i Δ0^{1−α_i}, 0 < Δ0 ≤ 1
    Condition c;
    c.id = "gain_dominance";
    if (!(d0 > 0.0 && d0 <= 1.0)) {
      c.value = d0;
      c.bound = 1.0;
      c.margin = std::isnan(d0) ? -std::numeric_limits<double>::infinity()
                                : (d0 > 1.0 ? 1.0 - d0 : d0);
      c.holds = false;
      c.text = "Δ0 = " + num(d0) + " must lie in (0, 1] for k_i > χ_i Δ0^{1−α_i} to be checked: fails";
    } else {
      std::size_t w = 0;
      double worst = std::numeric_limits<double>::infinity();
      double d0_max = std::numeric_limits<double>::infinity();  // Δ0 < d0_max satisfies every i
      for (std::size_t i = 0; i < un; ++i) {
        const double b = chi[i] * std::pow(d0, 1.0 - nom.alpha[i]);
        const double m = nom.k[i] - b;
        if (m < worst) {
          worst = m;
          w = i;
        }
        if (chi[i] > 0.0) d0_max = std::min(d0_max, std::pow(nom.k[i] / chi[i], 1.0 / (1.0 - nom.alpha[i])));
      }
      const std::string i1 = std::to_string(w + 1);
      c.value = nom.k[w];
      c.bound = chi[w] * std::pow(d0, 1.0 - nom.alpha[w]);
      c.margin = c.value - c.bound;
      c.holds = true;  // every gain_dominance[i] residual: η_i Δ0^{1−α_i} < 1
      for (std::size_t i = 0; i < un; ++i) c.holds = c.holds && nominal[i].g < 0.0;
      c.text = "worst index " + i1 + ": k_" + i1 + " = " + num(c.value) + " must exceed χ_" + i1 +
               " Δ0^(1−α_" + i1 + ") = " + num(c.bound) + " (χ_" + i1 + " = " + num(chi[w]) +
               ", Δ0 = " + num(d0) + ", α_" + i1 + " = " + num(nom.alpha[w]) + ")" +
               verdict(c.holds, c.margin);
      if (!c.holds) {
        if (d0_max > 0.0 && std::isfinite(d0_max))
          c.text += "; it holds for every i when Δ0 < min_i (k_i/χ_i)^(1/(1−α_i)) = " + num(d0_max);
        else
          c.text += "; no Δ0 in (0, 1] satisfies it";
      }
    }
    rep.conditions.push_back(c);
  }
  {  // hurwitz
    std::vector<double> a(un);
    for (std::size_t i = 0; i < un; ++i)
      a[i] = nom.k[i] * std::pow(d0, nom.alpha[i] - 1.0) + chi[i];
    rep.hurwitz.coefficients = a;
    Condition c;
    c.id = "hurwitz";
    c.bound = 0.0;
    bool finite = true;
    for (double v : a) finite = finite && std::isfinite(v);
    if (!finite) {
      c.holds = false;
      c.value = c.margin = -std::numeric_limits<double>::infinity();
      c.text = "coefficients a_i = k_i Δ0^(α_i−1) + χ_i = " + vec(a) + " are not finite: fails";
    } else {
      const HurwitzResult h = hurwitz_test(monic_from_paper_coefficients(a));
      // The Routh test decides exactly where the eigenvalue margin of the residual is rounding
      // (roots on the imaginary axis); both must agree for the condition to hold.
      c.holds = h.hurwitz && residual(nominal, "hurwitz") < 0.0;
      c.value = c.margin = h.margin;
      c.text = polynomial_text(a) + " (a_i = k_i Δ0^(α_i−1) + χ_i) must be Hurwitz: Routh test " +
               (h.hurwitz ? "passes" : "fails") + ", slowest root has real part " +
               num(-h.margin) + " (margin " + num(h.margin) + ")";
    }
    rep.hurwitz.holds = c.holds;
    rep.hurwitz.margin = c.margin;
    rep.conditions.push_back(c);
  }

  if (g.sta.lambda1 > 0.0 && g.sta.lambda2 > 0.0 && std::isfinite(g.sta.lambda1) &&
      std::isfinite(g.sta.lambda2))
    rep.tmax_lemma1 = lemma1_tmax(g.sta.lambda1, g.sta.lambda2);
  else
    rep.tmax_lemma1 = std::numeric_limits<double>::quiet_NaN();
  rep.notes.push_back("α = " + num(g.alpha) +
                      ": Theorem 1 also needs α ∈ (1 − ε, 1) for an unknown ε > 0; this cannot be "
                      "checked analytically — the simulation checks it.");
  rep.notes.push_back("Lemma 1's T_max = " + num(rep.tmax_lemma1) +
                      " is the paper's claim (it ignores μ1, μ2); it is tested by simulation, not "
                      "assumed.");
  rep.not_covered = theorem1_not_covered(g);
  rep.result = "Theorem 1";
  return rep;
}

std::optional<std::string> fixed_time_not_covered(const UchosmaGains& g) {
  if (!g.nominal.fixed_time())
    throw std::invalid_argument("fixed_time_not_covered: variant " + std::string(to_string(g.nominal.variant)) +
                                " is not fixed_time");
  std::string why;
  const int n = g.nominal.n();
  if (!fixed_time_conditions_suffice(n))
    why = "variant \"fixed_time\" with n = " + std::to_string(n) +
          ": docs/theory.md §13 proves its conditions sufficient for n ≤ 2 only; for n ≥ 3 the "
          "global asymptotic stability of the chain under u0_ft and under its approximations at 0 "
          "and at infinity is not proven (the Hurwitz conditions are what they need as α, β → 1, "
          "by amounts nobody gives), so a passing check is not a proof: the uniformity study is "
          "evidence only";
  if (auto st = lemma1_not_covered(g.sta)) why += (why.empty() ? "" : "; ") + *st;
  if (why.empty()) return std::nullopt;
  return why;
}

TheoremReport check_fixed_time(const UchosmaGains& g, double Delta) {
  validate_delta(Delta, "check_fixed_time");
  if (!g.nominal.fixed_time())
    throw std::invalid_argument("check_fixed_time: variant " + std::string(to_string(g.nominal.variant)) +
                                " is not fixed_time (use check_theorem1)");
  const FixedTimeGains ft = fixed_time_gains(g.nominal);
  TheoremReport rep;
  rep.conditions = super_twisting_conditions(g.sta, Delta);
  for (Condition& c : fixed_time_conditions(ft)) rep.conditions.push_back(std::move(c));
  if (g.sta.lambda1 > 0.0 && g.sta.lambda2 > 0.0 && std::isfinite(g.sta.lambda1) &&
      std::isfinite(g.sta.lambda2))
    rep.tmax_lemma1 = lemma1_tmax(g.sta.lambda1, g.sta.lambda2);
  else
    rep.tmax_lemma1 = std::numeric_limits<double>::quiet_NaN();
  rep.notes.push_back(
      "Variant fixed_time: Theorem 1's chi_positive, gain_dominance and hurwitz (and Δ0) belong to "
      "its proof for eq. (9)'s law and are not conditions here; sta_gain_1 and sta_gain_2 (Lemma 1, "
      "for the super-twisting part u_D, which is unchanged) are. Once u_D holds σ = 0 the chain "
      "follows x_n' = u0_ft (eq. 20), the law the fixed-time conditions are about "
      "(docs/theory.md §13).");
  for (auto& n : fixed_time_notes(ft)) rep.notes.push_back(std::move(n));
  rep.notes.push_back("Lemma 1's T_max = " + num(rep.tmax_lemma1) +
                      " is the paper's claim for the σ-subsystem (it ignores μ1, μ2); it is tested "
                      "by simulation, not assumed.");
  rep.not_covered = fixed_time_not_covered(g);
  rep.result =
      "the fixed-time result of docs/theory.md §13 (Andrieu, Praly & Astolfi 2008, Theorem 2.20, "
      "and the energy argument for n <= 2) for u0_ft, with Lemma 1 for u_D";
  return rep;
}

TheoremReport check_uchosma(const UchosmaGains& g, double Delta) {
  return g.nominal.fixed_time() ? check_fixed_time(g, Delta) : check_theorem1(g, Delta);
}

TheoremReport check_lemma1(const SuperTwistingGains& g, double Delta) {
  TheoremReport rep;
  rep.conditions = super_twisting_conditions(g, Delta);
  if (g.lambda1 > 0.0 && g.lambda2 > 0.0 && std::isfinite(g.lambda1) && std::isfinite(g.lambda2))
    rep.tmax_lemma1 = lemma1_tmax(g.lambda1, g.lambda2);
  else
    rep.tmax_lemma1 = std::numeric_limits<double>::quiet_NaN();
  rep.notes.push_back("Lemma 1's T_max = " + num(rep.tmax_lemma1) +
                      " is the paper's claim (it ignores μ1, μ2 and does not scale like a time); it "
                      "is tested by simulation, not assumed.");
  rep.not_covered = lemma1_not_covered(g);
  rep.result = "Lemma 1";
  return rep;
}

}  // namespace uchosma
