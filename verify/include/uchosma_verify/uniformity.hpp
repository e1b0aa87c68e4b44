#pragma once
// The uniformity study T(R) (README.md "Verifying by simulation", docs/theory.md §8, §13): the
// worst settling time over a few directions from initial conditions of max-norm R = 10^-2 … 10^K,
// the fitted laws and the verdict `uniform` / `grows` / `inconclusive`. The verifier runs it on
// the verified controllers, the comparison (comparison.hpp) on every row's.
#include <atomic>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "uchosma/problem/problem.hpp"
#include "uchosma/sim/simulate.hpp"

namespace uchosma::verifier {

/// What the uniformity study concludes about T(R) (README.md "Verifying by simulation").
enum class UniformityVerdict {
  uniform,       ///< bounded: the last radii's worst times do not rise
  grows,         ///< rising, or a radius did not settle within the horizon
  inconclusive,  ///< too few radii R >= 1 settled to tell
};
/// "uniform", "grows", "inconclusive": the words of report.json and the terminal.
std::string_view to_string(UniformityVerdict v);

struct UniformityStudy {
  std::vector<double> radii;                ///< R = 10^k actually run
  std::vector<std::string> directions;      ///< e.g. "axis 1", "axis 2", "diagonal +", ...
  std::vector<std::vector<double>> times;   ///< times[d][r]: settling time, NaN when not settled
  std::vector<double> worst;                ///< worst over directions per radius (NaN: unsettled)
  std::string stopped;                      ///< why the radii stop where they do
  // Fits over the settled worst times:
  double log_a = 0.0, log_b = 0.0, log_rms = 0.0;           ///< T ≈ a + b log10 R
  double pow_a = 0.0, pow_c = 0.0, pow_p = 0.0, pow_rms = 0.0;  ///< T ≈ a + c R^p
  double lambda_min = 0.0;            ///< slowest rate of s^n + Σ k_i η_i^{α_i} s^{i−1} (0: n/a)
  double predicted_slope = 0.0;       ///< ln(10)/λ_min: docs/theory.md §8's growth per decade
  UniformityVerdict verdict = UniformityVerdict::inconclusive;
  std::string law;                    ///< the fitted law in words
  double bound = 0.0;                 ///< largest worst time over the settled radii (NaN: none)
  double settled_radius_max = 0.0;    ///< the largest radius every direction settled from
  /// The radii stop because a run left the divergence limit or the plant's domain (the end of
  /// what the study can measure, not a settling time), as `stopped` says.
  bool range_limited = false;
};

/// How the study runs; the verifier fills it from its VerifyOptions.
struct UniformityOptions {
  int max_exponent = 6;                      ///< R = 10^k for k = −2 … this (stops earlier if needed)
  int threads = 0;                           ///< 0 = all cores; results are the same for any count
  const std::atomic<bool>* stop = nullptr;   ///< set from outside to stop early ("interrupted")
  /// Progress callback (stage name, fraction done in [0, 1]); may be empty.
  std::function<void(const std::string&, double)> progress;
  std::string stage = "uniformity";          ///< the stage name given to `progress`
};

/// The study on `loop`, the closed loop of `problem`'s plant under `controllers` (the specs `loop`
/// was built from; docs/theory.md §8's λ_min is of the first). Numerical outcomes are in the
/// result; an interrupted study has `stopped` = "interrupted" and the radii done so far.
UniformityStudy uniformity_study(const Problem& problem, const std::vector<ControllerSpec>& controllers,
                                 const ClosedLoop& loop, const SimOptions& sim, const UniformityOptions& options);

/// The report.json "uniformity" object (README.md documents every field); comparison rows carry
/// the same object.
nlohmann::json to_json(const UniformityStudy& study);

}  // namespace uchosma::verifier
