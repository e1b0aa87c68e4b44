// Higher-order super-twisting controller (see hostc.hpp for the exact law).
#include "uchosma/controllers/hostc.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "controllers/spec_reader.hpp"
#include "controllers/kinds.hpp"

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

/// The registry's entry for kind "hostc" (registry.cpp lists every entry).
ControllerKindInfo hostc_kind() {
  ControllerKindInfo k;
  k.kind = "hostc";
  k.description =
      "higher-order super-twisting (Kamal et al., VSS 2014): u = −Σ k_i ⌈x_i⌋^(1/(n+2−i)) + w, "
      "w' = −k_{n+1} sign x1";
  k.parameters = {{"k", "k_1..k_n, then the integral gain k_{n+1}; all > 0 (n + 1 values)", true}};
  k.min_order = 2;
  k.max_order = 3;  // see hostc.hpp: no stabilising gains are known to us for n >= 4
  k.make = [](const ControllerSpec& s, int n) -> std::unique_ptr<Controller> {
    return std::make_unique<HostcController>(hostc_gains_from_spec(s, n));
  };
  k.example = [](int n) {
    if (n < 2 || n > 3) return ControllerSpec{"", "", "", {}};
    // n = 2: continuous-twisting-like gains for |ρ'| ≤ 1; n = 3: (s + 2)^3 and k4 = 1. Both
    // were checked to converge in simulation (undisturbed and with ρ = 0.5 sin t).
    std::vector<double> kk = n == 2 ? std::vector<double>{25.0, 15.0, 2.3} : std::vector<double>{8.0, 12.0, 6.0, 1.0};
    return ControllerSpec{"hostc", "", "", {{"k", kk}}};
  };
  return k;
}

}  // namespace uchosma
