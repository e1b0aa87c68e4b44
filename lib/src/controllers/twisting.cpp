// Twisting algorithm (the paper's HODSMC).
#include "uchosma/controllers/twisting.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "controllers/spec_reader.hpp"

namespace uchosma {

bool TwistingGains::IsValid(std::string* why) const {
  if (std::isfinite(K1) && std::isfinite(K2) && K2 > 0.0 && K1 > K2) return true;
  if (why) {
    std::ostringstream os;
    os << "K = (" << K1 << ", " << K2 << ") must be finite with K1 > K2 > 0";
    *why = os.str();
  }
  return false;
}

TwistingGains twisting_gains_from_spec(const ControllerSpec& spec, int n) {
  detail::SpecReader r(spec, n);
  r.require_order(2, 2);
  const auto K = r.vector_positive("K", 2);
  detail::SpecReader::require("K", 0, K[0] > K[1], K[0], "must exceed K2 (twisting needs K1 > K2 > 0)");
  r.finish();
  return TwistingGains{K[0], K[1]};
}

TwistingController::TwistingController(TwistingGains gains) : gains_(gains) {
  std::string why;
  if (!gains_.IsValid(&why)) throw std::invalid_argument("TwistingController: " + why);
  law_ = gains_.law();
}

std::string TwistingController::describe() const {
  return "twisting: u = −" + detail::format_number(gains_.K1) + " sign x1 − " +
         detail::format_number(gains_.K2) + " sign x2";
}

}  // namespace uchosma
