// The uniform and the standard super-twisting controllers on a first-order loop.
#include "uchosma/controllers/super_twisting.hpp"

#include <stdexcept>

#include "controllers/spec_reader.hpp"
#include "controllers/kinds.hpp"

namespace uchosma {

SuperTwistingGains uniform_sta_gains_from_spec(const ControllerSpec& spec, int n) {
  detail::SpecReader r(spec, n);
  r.require_order(1, 1);
  SuperTwistingGains g;
  const auto lam = r.vector_positive("lambda", 2);
  g.lambda1 = lam[0];
  g.lambda2 = lam[1];
  const auto mu = r.vector("mu", 2);
  detail::SpecReader::require("mu", 0, mu[0] > 0.0, mu[0], "must be > 0");
  detail::SpecReader::require("mu", 1, mu[1] >= 0.0, mu[1], "must be >= 0");
  g.mu1 = mu[0];
  g.mu2 = mu[1];
  if (!spec.phi2.empty() && !parse_phi2_form(spec.phi2, &g.phi2))
    throw ControllerSpecError("phi2", "unknown form '" + spec.phi2 + "' (corrected, as_printed)");
  r.finish(false, true);
  return g;
}

SuperTwistingGains sta_gains_from_spec(const ControllerSpec& spec, int n) {
  detail::SpecReader r(spec, n);
  r.require_order(1, 1);
  SuperTwistingGains g;
  const auto lam = r.vector_positive("lambda", 2);
  g.lambda1 = lam[0];
  g.lambda2 = lam[1];
  g.mu1 = 1.0;
  g.mu2 = 0.0;  // both φ2 forms coincide when μ2 = 0
  r.finish(false, false);
  return g;
}

SuperTwistingController::SuperTwistingController(SuperTwistingGains gains, bool standard)
    : standard_(standard) {
  std::string why;
  if (!gains.IsValid(&why)) throw std::invalid_argument("SuperTwistingController: " + why);
  if (standard && (gains.mu1 != 1.0 || gains.mu2 != 0.0))
    throw std::invalid_argument("SuperTwistingController: the standard algorithm needs mu1 = 1, mu2 = 0");
  split_.gains = gains;
  law_ = gains.law();
  split_.sigma_state = 0;
  split_.integral_index = -1;
  split_.v_index = 0;
}

std::string SuperTwistingController::describe() const {
  const auto& g = split_.gains;
  if (standard_)
    return "sta: u = −" + detail::format_number(g.lambda1) + " ⌈e1⌋^(1/2) + v, v' = −" +
           detail::format_number(g.lambda2) + " · ½ sign e1";
  return "uniform_sta: λ = (" + detail::format_number(g.lambda1) + ", " + detail::format_number(g.lambda2) +
         "), μ = (" + detail::format_number(g.mu1) + ", " + detail::format_number(g.mu2) + "), φ2 " +
         std::string(to_string(g.phi2));
}

/// The registry's entry for kind "uniform_sta" (registry.cpp lists every entry).
ControllerKindInfo uniform_sta_kind() {
  ControllerKindInfo k;
  k.kind = "uniform_sta";
  k.description =
      "uniform super-twisting on a first-order loop: u = −λ1 φ1(e1) + v, v' = −λ2 φ2(e1) (paper eqs. "
      "2–3, Lemma 1; φ2 corrected)";
  k.parameters = {{"lambda", "[λ1, λ2] > 0", true},
                  {"mu", "[μ1 > 0, μ2 ≥ 0] of φ1(z) = μ1⌈z⌋^(1/2) + μ2⌈z⌋^(3/2)", true}};
  k.min_order = k.max_order = 1;
  k.make = [](const ControllerSpec& s, int n) -> std::unique_ptr<Controller> {
    return std::make_unique<SuperTwistingController>(uniform_sta_gains_from_spec(s, n), false);
  };
  k.example = [](int n) {
    if (n != 1) return ControllerSpec{"", "", "", {}};
    return ControllerSpec{"uniform_sta", "", "", {{"lambda", {4.4, 3.0}}, {"mu", {1.0, 1.0}}}};
  };
  return k;
}

/// The registry's entry for kind "sta" (registry.cpp lists every entry).
ControllerKindInfo sta_kind() {
  ControllerKindInfo k;
  k.kind = "sta";
  k.description =
      "standard super-twisting (Levant 1993): u = −λ1 ⌈e1⌋^(1/2) + v, v' = −λ2 · ½ sign e1";
  k.parameters = {{"lambda", "[λ1, λ2] > 0 (the k1, k2 of the standard algorithm)", true}};
  k.min_order = k.max_order = 1;
  k.make = [](const ControllerSpec& s, int n) -> std::unique_ptr<Controller> {
    return std::make_unique<SuperTwistingController>(sta_gains_from_spec(s, n), true);
  };
  k.example = [](int n) {
    if (n != 1) return ControllerSpec{"", "", "", {}};
    return ControllerSpec{"sta", "", "", {{"lambda", {3.0, 4.0}}}};
  };
  return k;
}

}  // namespace uchosma
