// Linear state feedback.
#include "uchosma/controllers/linear.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controllers/spec_reader.hpp"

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

}  // namespace uchosma
