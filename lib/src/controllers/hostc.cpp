// Higher-order super-twisting controller (see hostc.hpp for the exact law).
#include "uchosma/controllers/hostc.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "controllers/spec_reader.hpp"

namespace uchosma {

bool HostcGains::IsValid(std::string* why) const {
  if (k.size() < 3) {
    if (why) *why = "k: needs n + 1 >= 3 gains (n >= 2), got " + std::to_string(k.size());
    return false;
  }
  if (k.size() > static_cast<std::size_t>(kMaxLawOrder) + 1) {
    if (why) *why = "k: order n = " + std::to_string(k.size() - 1) + " is above the largest supported, " +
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

HostcLaw HostcGains::law() const {
  HostcLaw l;
  l.n = std::min(n(), kMaxLawOrder);
  for (int i = 0; i < l.n; ++i) {
    l.k[i] = k[static_cast<std::size_t>(i)];
    l.p[i] = pow_form(hostc_exponent(n(), i));
  }
  l.k_integral = k[static_cast<std::size_t>(n())];
  return l;
}

HostcGains hostc_gains_from_spec(const ControllerSpec& spec, int n) {
  detail::SpecReader r(spec, n);
  r.require_order(2, 3);
  HostcGains g;
  g.k = r.vector_positive("k", static_cast<std::size_t>(n) + 1);
  r.finish();
  return g;
}

HostcController::HostcController(HostcGains gains) : gains_(std::move(gains)) {
  std::string why;
  if (!gains_.IsValid(&why)) throw std::invalid_argument("HostcController: " + why);
  law_ = gains_.law();
}

std::string HostcController::describe() const {
  const int n = gains_.n();
  std::string s = "hostc (n = " + std::to_string(n) + "): u = ";
  for (int i = 0; i < n; ++i)
    s += "−" + detail::format_number(gains_.k[static_cast<std::size_t>(i)]) + " ⌈x" +
         std::to_string(i + 1) + "⌋^(1/" + std::to_string(n + 1 - i) + ") ";
  return s + "+ w, w' = −" + detail::format_number(gains_.k[static_cast<std::size_t>(n)]) + " sign x1";
}

}  // namespace uchosma
