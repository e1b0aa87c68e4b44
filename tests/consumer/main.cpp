// Downstream use of the installed library (README.md "Library"): a problem built in code, tuned
// with a tiny budget, its gains checked against Theorem 1, a problem whose verdict is known
// verified, and a tune stopped by its callback. Exit 0 only when every check holds.
#include <cmath>
#include <cstdio>

#include "uchosma/theory/alpha.hpp"
#include "uchosma/tune.hpp"
#include "uchosma/verify.hpp"

namespace {

int failures = 0;
void check(bool ok, const char* what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what);
  if (!ok) ++failures;
}

/// Stops the tune after three evaluations.
struct StopAfterThree : uchosma::TuneCallback {
  uchosma::CallbackReturn operator()(const uchosma::TuneProgress& p) override {
    return p.evaluations >= 3 ? uchosma::CallbackReturn::stop : uchosma::CallbackReturn::continue_run;
  }
};

}  // namespace

int main() {
  // --- README.md "Library" example ----------------------------------------------------------
  uchosma::Problem problem;
  problem.name = "double_integrator";
  problem.plant_spec = uchosma::chain_plant(2);              // x2' = u + d
  problem.disturbance = {"0.5*sin(t)", 0.5};                 // d and Δ ≥ |d'|
  problem.controllers = {uchosma::uchosma_controller(0.5, {2, 3}, {0.5, 0.5}, {2, 2})};
  problem.scenario.ic_box = {{-2, 2}, {-2, 2}};
  problem.scenario.grid = {3, 3};
  problem.scenario.horizon = 8;
  problem.simulation.step = 1e-3;
  problem.tuning.free = {"k", "eta", "alpha", "lambda"};
  problem.tuning.u_max = 60;
  uchosma::complete_problem(problem);
  uchosma::TuneOptions options;
  options.budget = 20;
  uchosma::TuneSummary tuned;
  uchosma::tune(options, problem, &tuned);
  std::printf("%s\n", tuned.BriefReport().c_str());
  // -------------------------------------------------------------------------------------------

  check(tuned.usable() && tuned.gains.size() == 1, "the tune returns usable gains");
  problem.controllers = tuned.gains;
  // Theorem 1's conditions through the public checker ...
  uchosma::VerifyOptions conditions;
  conditions.conditions_only = true;
  uchosma::VerifySummary checked;
  uchosma::verify(conditions, problem, &checked);
  check(checked.conditions == uchosma::ConditionsVerdict::holds, "the tuned gains satisfy Theorem 1's conditions");
  // ... and two of them by hand: λ1 > 2√Δ, λ2 > 2Δ (Lemma 1), α_1 from eq. (13).
  const auto& g = tuned.gains[0].params;
  check(g.at("lambda")[0] > 2 * std::sqrt(0.5) && g.at("lambda")[1] > 2 * 0.5, "lambda1 > 2 sqrt(Delta), lambda2 > 2 Delta");
  const double alpha = g.at("alpha")[0];
  check(alpha > 0 && alpha < 1 && std::abs(uchosma::alpha_recursion(2, alpha)[0] - alpha / (2 - alpha)) < 1e-12,
        "alpha_1 = alpha_2 / (2 - alpha_2) (eq. 13)");

  // λ1 = 1 < 2√0.5: Lemma 1's first condition fails, so the full verification says violated.
  uchosma::Problem weak = problem;
  weak.controllers = {uchosma::uchosma_controller(0.5, {2, 3}, {0.5, 0.5}, {1, 2})};
  uchosma::VerifyOptions light;
  light.lemma1 = false;
  light.adversarial = false;
  light.uniformity = false;
  uchosma::VerifySummary verdict;
  uchosma::verify(light, weak, &verdict);
  std::printf("%s\n", verdict.BriefReport().c_str());
  check(verdict.verdict == uchosma::Verdict::violated, "lambda1 below 2 sqrt(Delta) is violated");

  // A callback that returns stop ends the tune early, with the best gains of what it evaluated.
  StopAfterThree stop;
  options.callbacks.push_back(&stop);
  uchosma::TuneSummary stopped;
  uchosma::tune(options, problem, &stopped);
  check(stopped.termination == uchosma::Termination::interrupted && stopped.evaluations == 3 &&
            stopped.gains.size() == 1,
        "a callback's stop ends the tune after 3 evaluations with its best gains");
  return failures == 0 ? 0 : 1;
}
