#pragma once
// Verifier options for tests of what the worst-case search's runs report (the lumped rate, the
// internal dynamics, the Delta box): no Lemma 1 test, no uniformity study, a short adversarial
// search.
#include "uchosma_verify/verifier.hpp"

namespace uchosma::verifier {

inline VerifyOptions scenario_only() {
  VerifyOptions o;
  o.lemma1 = false;
  o.uniformity = false;
  o.adversarial_starts = 2;
  o.adversarial_evaluations = 6;
  return o;
}

}  // namespace uchosma::verifier
