// Levant's nested r-sliding controllers (the paper's HODSMC of any order, nested_hosm.hpp).
#include "uchosma/controllers/nested_hosm.hpp"

#include <sstream>
#include <stdexcept>
#include <utility>

#include "controllers/spec_reader.hpp"
#include "controllers/kinds.hpp"

namespace uchosma {

std::vector<double> nested_hosm_default_beta(int r) {
  switch (r) {
    case 1: return {};
    case 2: return {1.0};
    case 3: return {1.0, 2.0};
    case 4: return {0.5, 1.0, 3.0};
    default: return {};
  }
}

int nested_hosm_p(int r) {
  int p = 1;
  for (int k = 2; k <= r; ++k) {
    int a = p, b = k;  // p = lcm(p, k)
    while (b != 0) {
      const int t = a % b;
      a = b;
      b = t;
    }
    p = p / a * k;
  }
  return p;
}

NestedHosmLaw nested_hosm_law(int r, double alpha, const std::vector<double>& beta) {
  NestedHosmLaw l;
  l.r = r;
  l.alpha = alpha;
  if (r < 1 || r > kNestedHosmMaxOrder) return l;
  for (int i = 0; i + 1 < r && i < static_cast<int>(beta.size()); ++i) l.beta[i] = beta[static_cast<std::size_t>(i)];
  const double p = nested_hosm_p(r);
  l.first = pow_form(double(r - 1) / r);
  for (int j = 0; j < r; ++j) {
    l.term_exp[j] = p / (r - j);
    l.term[j] = pow_form(l.term_exp[j]);
  }
  for (int i = 1; i < r; ++i) {
    l.outer_exp[i] = double(r - i) / p;
    l.outer[i] = pow_form(l.outer_exp[i]);
  }
  return l;
}

bool NestedHosmGains::IsValid(std::string* why) const {
  std::ostringstream os;
  if (r < 1 || r > kNestedHosmMaxOrder) {
    os << "r = " << r << " must be in 1.." << kNestedHosmMaxOrder;
  } else if (!(std::isfinite(alpha) && alpha > 0.0)) {
    os << "alpha = " << alpha << " must be finite and > 0";
  } else if (beta.size() != static_cast<std::size_t>(r - 1)) {
    os << "beta has " << beta.size() << " values, needs r - 1 = " << r - 1;
  } else {
    for (std::size_t i = 0; i < beta.size(); ++i) {
      if (!(std::isfinite(beta[i]) && beta[i] > 0.0)) {
        os << "beta entry " << i + 1 << " = " << beta[i] << " must be finite and > 0";
        break;
      }
    }
  }
  if (os.str().empty()) return true;
  if (why) *why = os.str();
  return false;
}

NestedHosmGains nested_hosm_gains_from_spec(const ControllerSpec& spec, int n) {
  detail::SpecReader rd(spec, n);
  rd.require_order(1, kNestedHosmMaxOrder);
  NestedHosmGains g;
  g.r = n;
  g.alpha = rd.scalar_positive("alpha");
  g.beta = rd.has("beta") ? rd.vector_positive("beta", static_cast<std::size_t>(n - 1)) : nested_hosm_default_beta(n);
  rd.finish();
  return g;
}

NestedHosmController::NestedHosmController(NestedHosmGains gains) : gains_(std::move(gains)) {
  std::string why;
  if (!gains_.IsValid(&why)) throw std::invalid_argument("NestedHosmController: " + why);
  law_ = nested_hosm_law(gains_.r, gains_.alpha, gains_.beta);
}

std::string NestedHosmController::describe() const {
  // The law written out, innermost first: Ψ0 = sign x1, Ψi = sign(x_{i+1} + β_i N_i Ψ_{i−1}).
  std::string psi = "sign x1";
  for (int i = 1; i < gains_.r; ++i) {
    psi = "sign(x" + std::to_string(i + 1) + " + " + detail::format_number(gains_.beta[static_cast<std::size_t>(i - 1)]) +
          " N" + std::to_string(i) + " " + psi + ")";
  }
  return "nested_hosm (Levant 2003, r = " + std::to_string(gains_.r) + ", p = " +
         std::to_string(nested_hosm_p(gains_.r)) + "): u = −" + detail::format_number(gains_.alpha) + " " + psi +
         (gains_.r > 1 ? ", N_i = (Σ_{j<i} |x_{j+1}|^(p/(r−j)))^((r−i)/p)" : "");
}

/// The registry's entry for kind "nested_hosm" (registry.cpp lists every entry).
ControllerKindInfo nested_hosm_kind() {
  ControllerKindInfo k;
  k.kind = "nested_hosm";
  k.description =
      "Levant's nested r-sliding controller (the paper's HODSMC, its ref. [2]: IJC 76(9/10), 2003): "
      "u = −α Ψ_{r−1,r}, Ψ_0 = sign x1, Ψ_i = sign(x_{i+1} + β_i N_{i,r} Ψ_{i−1}), "
      "N_{i,r} = (Σ_{j<i} |x_{j+1}|^(p/(r−j)))^((r−i)/p), p = lcm(1..r)";
  k.parameters = {{"alpha", "α > 0, the control magnitude (must dominate the lumped disturbance)", true},
                  {"beta", "β_1..β_{n−1} > 0 (n − 1 values; default Levant's: (1), (1, 2), (0.5, 1, 3))", false}};
  k.min_order = 1;
  k.max_order = kNestedHosmMaxOrder;
  k.make = [](const ControllerSpec& s, int n) -> std::unique_ptr<Controller> {
    return std::make_unique<NestedHosmController>(nested_hosm_gains_from_spec(s, n));
  };
  k.example = [](int n) {
    if (n < 1 || n > kNestedHosmMaxOrder) return ControllerSpec{"", "", "", {}};
    // α above the threshold measured on the unperturbed chain σ^(n) = u with Levant's β (step
    // 1e-4, 100 random starts: about 0.4, 3.8 and 10 for n = 2, 3, 4), with room for a
    // disturbance of a few units (tests/controllers/nested_hosm_test.cpp).
    const double alpha[] = {2.0, 5.0, 8.0, 20.0};
    ControllerSpec s{"nested_hosm", "", "", {{"alpha", {alpha[n - 1]}}}};
    if (n > 1) s.params["beta"] = nested_hosm_default_beta(n);
    return s;
  };
  return k;
}

}  // namespace uchosma
