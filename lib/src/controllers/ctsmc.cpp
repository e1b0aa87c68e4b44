// Continuous terminal sliding-mode controller (see ctsmc.hpp for the exact law).
#include "uchosma/controllers/ctsmc.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "controllers/spec_reader.hpp"
#include "controllers/kinds.hpp"

namespace uchosma {

bool CtsmcGains::IsValid(std::string* why) const {
  auto bad = [&](const char* name, double v) {
    if (why) *why = std::string(name) + " = " + detail::format_number(v) + " must be finite and > 0";
    return false;
  };
  if (!std::isfinite(k1) || !(k1 > 0.0)) return bad("k1", k1);
  if (!std::isfinite(k2) || !(k2 > 0.0)) return bad("k2", k2);
  if (!std::isfinite(L) || !(L > 0.0)) return bad("L", L);
  if (!std::isfinite(alpha) || !(alpha > 0.0)) return bad("alpha", alpha);
  return true;
}

CtsmcLaw CtsmcGains::law() const {
  CtsmcLaw l;
  l.surface_gain = alpha / std::sqrt(L);
  l.control_gain = -k1 * std::cbrt(L * L);
  l.rate_gain = -k2 * L;
  l.three_halves = pow_form(1.5);
  l.third = pow_form(1.0 / 3.0);
  return l;
}

CtsmcGains ctsmc_gains_from_spec(const ControllerSpec& spec, int n) {
  detail::SpecReader r(spec, n);
  r.require_order(2, 2);
  CtsmcGains g;
  const auto k = r.vector_positive("k", 2);
  g.k1 = k[0];
  g.k2 = k[1];
  g.L = r.scalar_positive("L");
  g.alpha = r.scalar_positive("alpha");
  r.finish();
  return g;
}

CtsmcController::CtsmcController(CtsmcGains gains) : gains_(gains) {
  std::string why;
  if (!gains_.IsValid(&why)) throw std::invalid_argument("CtsmcController: " + why);
  law_ = gains_.law();
}

std::string CtsmcController::describe() const {
  using detail::format_number;
  return "ctsmc: φ_L = x1 + " + format_number(gains_.alpha) + "/√" + format_number(gains_.L) +
         " ⌈x2⌋^(3/2), u = −" + format_number(gains_.k1) + "·" + format_number(gains_.L) +
         "^(2/3) ⌈φ_L⌋^(1/3) + w, w' = −" + format_number(gains_.k2) + "·" + format_number(gains_.L) +
         " sign φ_L";
}

/// The registry's entry for kind "ctsmc" (registry.cpp lists every entry).
ControllerKindInfo ctsmc_kind() {
  ControllerKindInfo k;
  k.kind = "ctsmc";
  k.description =
      "continuous terminal sliding mode (Kamal et al., Automatica 2016): φ_L = x1 + α L^(−1/2) ⌈x2⌋^(3/2), "
      "u = −k1 L^(2/3) ⌈φ_L⌋^(1/3) + w, w' = −k2 L sign φ_L";
  k.parameters = {{"k", "[k1, k2] > 0", true},
                  {"L", "L > 0, Lipschitz constant of the disturbance (scales the gains)", true},
                  {"alpha", "α > 0, coefficient of the terminal surface", true}};
  k.min_order = k.max_order = 2;
  k.make = [](const ControllerSpec& s, int n) -> std::unique_ptr<Controller> {
    return std::make_unique<CtsmcController>(ctsmc_gains_from_spec(s, n));
  };
  k.example = [](int n) {
    if (n != 2) return ControllerSpec{"", "", "", {}};
    // The paper's Sec. 4.1 gains.
    return ControllerSpec{"ctsmc", "", "", {{"k", {10.0, 5.0}}, {"L", {5.0}}, {"alpha", {1.0}}}};
  };
  return k;
}

}  // namespace uchosma
