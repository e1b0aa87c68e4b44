// Linear state feedback.
#include "uchosma/controllers/linear.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controllers/spec_reader.hpp"
#include "controllers/kinds.hpp"

namespace uchosma {

bool LinearGains::IsValid(std::string* why) const {
  if (k.empty()) {
    if (why) *why = "k: at least one gain is needed";
    return false;
  }
  if (k.size() > static_cast<std::size_t>(kMaxLawOrder)) {
    if (why) *why = "k: order n = " + std::to_string(k.size()) + " is above the largest supported, " +
                    std::to_string(kMaxLawOrder);
    return false;
  }
  for (std::size_t i = 0; i < k.size(); ++i) {
    if (!std::isfinite(k[i]) || !(k[i] > 0.0)) {
      if (why) *why = "k[" + std::to_string(i + 1) + "] = " + detail::format_number(k[i]) + " must be finite and > 0";
      return false;
    }
  }
  return true;
}

LinearLaw LinearGains::law() const {
  LinearLaw l;
  l.n = std::min(n(), kMaxLawOrder);
  for (int i = 0; i < l.n; ++i) l.k[i] = k[static_cast<std::size_t>(i)];
  return l;
}

LinearGains linear_gains_from_spec(const ControllerSpec& spec, int n) {
  detail::SpecReader r(spec, n);
  r.require_order(1, -1);
  LinearGains g;
  g.k = r.vector_positive("k", static_cast<std::size_t>(n));
  r.finish();
  return g;
}

LinearController::LinearController(LinearGains gains) : gains_(std::move(gains)) {
  std::string why;
  if (!gains_.IsValid(&why)) throw std::invalid_argument("LinearController: " + why);
  law_ = gains_.law();
}

std::string LinearController::describe() const {
  return "linear: u = −Σ k_i x_i, k = " + detail::format_vector(gains_.k);
}

/// The registry's entry for kind "linear" (registry.cpp lists every entry).
ControllerKindInfo linear_kind() {
  ControllerKindInfo k;
  k.kind = "linear";
  k.description = "linear state feedback: u = −Σ k_i x_i";
  k.parameters = {{"k", "k_1..k_n > 0 (s^n + k_n s^(n−1) + … + k_1 should be Hurwitz)", true}};
  k.min_order = 1;
  k.max_order = -1;
  k.make = [](const ControllerSpec& s, int n) -> std::unique_ptr<Controller> {
    return std::make_unique<LinearController>(linear_gains_from_spec(s, n));
  };
  k.example = [](int n) {
    if (n < 1) return ControllerSpec{"", "", "", {}};
    return ControllerSpec{"linear", "", "", {{"k", detail::binomial_coefficients(n, 2.0)}}};
  };
  return k;
}

}  // namespace uchosma
