// Bhat–Bernstein law: validation and spec.
#include "uchosma/controllers/bhat_bernstein.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "controllers/spec_reader.hpp"
#include "uchosma/controllers/uchosma.hpp"
#include "controllers/kinds.hpp"

namespace uchosma {

bool BhatBernsteinGains::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (k.empty()) return fail("k: at least one gain is needed");
  if (k.size() > static_cast<std::size_t>(kMaxLawOrder))
    return fail("k: order n = " + std::to_string(k.size()) + " is above the largest supported, " +
                std::to_string(kMaxLawOrder));
  if (alpha.size() != k.size())
    return fail("alpha: " + std::to_string(alpha.size()) + " values for n = " + std::to_string(k.size()));
  for (std::size_t i = 0; i < k.size(); ++i) {
    std::ostringstream os;
    if (!std::isfinite(k[i]) || !(k[i] > 0.0)) {
      os << "k[" << i + 1 << "] = " << k[i] << " must be finite and > 0";
      return fail(os.str());
    }
    if (!(alpha[i] > 0.0 && alpha[i] < 1.0)) {
      os << "alpha[" << i + 1 << "] = " << alpha[i] << " must lie in (0, 1)";
      return fail(os.str());
    }
  }
  return true;
}

BhatBernsteinGains bhat_bernstein_gains_from_spec(const ControllerSpec& spec, int n) {
  ControllerSpec s = spec;
  s.kind = "bhat_bernstein";  // uchosma_gains_from_spec then forces η = 0 and no u_D
  const UchosmaGains u = uchosma_gains_from_spec(s, n);
  BhatBernsteinGains g;
  g.k = u.nominal.k;
  g.alpha = u.nominal.alpha;
  g.alpha_explicit = u.alpha_explicit;
  return g;
}

NominalLaw BhatBernsteinGains::law() const {
  NominalLaw l;
  l.n = std::min(n(), kMaxLawOrder);
  for (int i = 0; i < l.n; ++i) {
    l.k[i] = k[static_cast<std::size_t>(i)];
    l.eta[i] = 0.0;
    l.p[i] = SignedPowerForm(alpha[static_cast<std::size_t>(i)]).plain();
    l.q[i] = SignedPowerForm(1.0).plain();  // η = 0: the inner power only has to be cheap
  }
  return l;
}

BhatBernsteinController::BhatBernsteinController(BhatBernsteinGains gains) : gains_(std::move(gains)) {
  std::string why;
  if (!gains_.IsValid(&why)) throw std::invalid_argument("BhatBernsteinController: " + why);
  law_ = gains_.law();
}

LaneLaw BhatBernsteinController::lane_law() const {
  LaneLaw l;
  l.kind = LaneLaw::Kind::nominal;
  l.nominal = law_;
  return l;
}

std::string BhatBernsteinController::describe() const {
  return "bhat_bernstein (n = " + std::to_string(gains_.n()) + "): u = −Σ k_i ⌈x_i⌋^α_i, k = " +
         detail::format_vector(gains_.k) + ", α = " + detail::format_vector(gains_.alpha);
}

/// The registry's entry for kind "bhat_bernstein" (registry.cpp lists every entry).
ControllerKindInfo bhat_bernstein_kind() {
  ControllerKindInfo k;
  k.kind = "bhat_bernstein";
  k.description = "Bhat–Bernstein finite-time law: u = −Σ k_i ⌈x_i⌋^α_i (paper eq. 23; MCSS 2005)";
  k.parameters = {{"alpha", "α = α_n ∈ (0,1); the rest from eq. (13) (or give alphas)", false},
                  {"alphas", "α_1..α_n given explicitly", false},
                  {"k", "k_1..k_n > 0", true}};
  k.min_order = 1;
  k.max_order = -1;
  k.make = [](const ControllerSpec& s, int n) -> std::unique_ptr<Controller> {
    return std::make_unique<BhatBernsteinController>(bhat_bernstein_gains_from_spec(s, n));
  };
  k.example = [](int n) {
    if (n < 1) return ControllerSpec{"", "", "", {}};
    return ControllerSpec{"bhat_bernstein", "", "", {{"alpha", {0.75}}, {"k", detail::binomial_coefficients(n, 2.0)}}};
  };
  return k;
}

}  // namespace uchosma
