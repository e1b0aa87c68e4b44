// Twisting algorithm (the paper's HODSMC).
#include "uchosma/controllers/twisting.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "controllers/spec_reader.hpp"
#include "controllers/kinds.hpp"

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

/// The registry's entry for kind "twisting" (registry.cpp lists every entry).
ControllerKindInfo twisting_kind() {
  ControllerKindInfo k;
  k.kind = "twisting";
  k.description = "twisting (the paper's HODSMC): u = −K1 sign x1 − K2 sign x2, K1 > K2 > 0";
  k.parameters = {{"K", "[K1, K2] with K1 > K2 > 0", true}};
  k.min_order = k.max_order = 2;
  k.make = [](const ControllerSpec& s, int n) -> std::unique_ptr<Controller> {
    return std::make_unique<TwistingController>(twisting_gains_from_spec(s, n));
  };
  k.example = [](int n) {
    if (n != 2) return ControllerSpec{"", "", "", {}};
    return ControllerSpec{"twisting", "", "", {{"K", {10.0, 5.0}}}};  // the paper's Sec. 4.1 gains
  };
  return k;
}

}  // namespace uchosma
