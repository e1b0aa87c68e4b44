// Levant's quasi-continuous law for n = 2.
#include "uchosma/controllers/quasi_continuous.hpp"

#include <sstream>
#include <stdexcept>

#include "controllers/spec_reader.hpp"
#include "controllers/kinds.hpp"

namespace uchosma {

bool QuasiContinuousGains::IsValid(std::string* why) const {
  if (std::isfinite(a) && a > 0.0) return true;
  if (why) *why = "a = " + detail::format_number(a) + " must be finite and > 0";
  return false;
}

QuasiContinuousGains quasi_continuous_gains_from_spec(const ControllerSpec& spec, int n) {
  detail::SpecReader r(spec, n);
  r.require_order(2, 2);
  QuasiContinuousGains g;
  g.a = r.scalar_positive("a");
  r.finish();
  return g;
}

QuasiContinuousController::QuasiContinuousController(QuasiContinuousGains gains) : gains_(gains) {
  std::string why;
  if (!gains_.IsValid(&why)) throw std::invalid_argument("QuasiContinuousController: " + why);
  law_ = gains_.law();
}

std::string QuasiContinuousController::describe() const {
  return "quasi_continuous: u = −" + detail::format_number(gains_.a) +
         " (x2 + ⌈x1⌋^(1/2)) / (|x2| + |x1|^(1/2))";
}

/// The registry's entry for kind "quasi_continuous" (registry.cpp lists every entry).
ControllerKindInfo quasi_continuous_kind() {
  ControllerKindInfo k;
  k.kind = "quasi_continuous";
  k.description =
      "Levant's quasi-continuous law (IEEE TAC 2005): u = −a (x2 + ⌈x1⌋^(1/2)) / (|x2| + |x1|^(1/2))";
  k.parameters = {{"a", "a > 0, the control magnitude bound", true}};
  k.min_order = k.max_order = 2;
  k.make = [](const ControllerSpec& s, int n) -> std::unique_ptr<Controller> {
    return std::make_unique<QuasiContinuousController>(quasi_continuous_gains_from_spec(s, n));
  };
  k.example = [](int n) {
    if (n != 2) return ControllerSpec{"", "", "", {}};
    return ControllerSpec{"quasi_continuous", "", "", {{"a", {10.0}}}};
  };
  return k;
}

}  // namespace uchosma
