// Levant's quasi-continuous law for n = 2.
#include "uchosma/controllers/quasi_continuous.hpp"

#include <sstream>
#include <stdexcept>

#include "controllers/spec_reader.hpp"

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

}  // namespace uchosma
