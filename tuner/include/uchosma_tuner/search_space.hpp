#pragma once
// The tuner's search space: which UCHOSMA gains of which loops are free, within
// which bounds, and the map between a parameter vector θ and the loops' ControllerSpecs.
//
// Free names (problem file `[tuning] free`), each applied to every tuned loop:
//   k       k_1..k_n        log scale
//   eta     η_1..η_n        log scale            (or `chi`, χ_i = η_i k_i, never both)
//   chi     χ_1..χ_n        log scale
//   alpha   α = α_n         linear, bounds inside (0, 1); α_1..α_{n−1} always from eq. (13)
//   lambda  λ1, λ2          log scale
//   mu      μ1, μ2          log scale
//   delta0  Δ0              log scale, bounds inside (0, 1]         (not for variant fixed_time)
//   integral_start  ι       linear, bounds inside [0, 1]
//   k_inf   k∞_1..k∞_n      log scale                                (variant fixed_time only)
//   beta    β = β_n         linear, bounds inside (1, β_max(n)); β_1..β_{n−1} always from eq. (13)
//                           (variant fixed_time only; docs/theory.md §13)
// Bounds (`[tuning] bounds`) give one [lo, hi] per name for all its entries. Missing bounds
// default to [v_min/10, 10 v_max] around the problem's values (α: [0.5, 0.95], Δ0: [0.05, 1],
// β: 1 + [0.05, 0.95] (β_max(n) − 1), for n = 1 [1.05, 3]).
//
// The optimisers work on u ∈ [0, 1]^d: u = (log θ − log lo)/(log hi − log lo) on log scale,
// (θ − lo)/(hi − lo) on linear scale, so every coordinate has the same resolution.
//
// Theorem 1's sta_gain_1 (λ1 > 2√Δ) and sta_gain_2 (λ2 > 2Δ) are single-coordinate bounds: they
// are enforced by PARAMETRISATION — the lower bounds of λ1, λ2 are raised to (1 + 1e-3)·2√Δ and
// (1 + 1e-3)·2Δ — so every back end honours them exactly, with no constraint function.
// chi_positive and alpha_range hold by construction too (positive log-scale bounds, α bounds in
// (0, 1)), and so do variant fixed_time's beta_range (β bounds inside (1, β_max(n))) and
// beta_recursion (β_i from β_n). The coupled conditions are constraints (objective.hpp).
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "uchosma/controllers/registry.hpp"
#include "uchosma/controllers/uchosma.hpp"
#include "uchosma/problem/problem.hpp"
#include "uchosma/theory/residuals.hpp"

namespace uchosma::tuner {

/// No gains in the search box can satisfy Theorem 1 (e.g. λ's upper bound below 2Δ, or a fixed
/// λ that violates it): exit code 3 of uchosma-tune. what() names the key and the numbers.
class InfeasibleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Relative safety margin for the strict inequalities of Theorem 1 (λ1 > 2√Δ becomes
/// λ1 ≥ (1 + kStrictMargin) 2√Δ, and so on).
inline constexpr double kStrictMargin = 1e-3;

/// The tuner enforces Theorem 1's conditions and the same conditions on the super-twisting gains
/// the law has (uchosma/theory/residuals.hpp: lambda1_lower_bound, lambda2_lower_bound), with
/// the strict inequalities tightened by kStrictMargin: with μ1 < 1 the σ-subsystem need not
/// converge under Theorem 1's alone (found by uchosma-verify's Lemma 1 test on a tune with μ
/// free, tuner/README.md).

struct Coordinate {
  std::string name;    ///< e.g. "k[2]", "lambda[1]", "alpha", "pitch.k[1]" for several loops
  int loop = 0;        ///< index into Problem::controllers
  std::string param;   ///< "k", "eta", "chi", "alpha", "lambda", "mu", "delta0", "integral_start",
                       ///< "k_inf", "beta"
  int index = 0;       ///< entry within the parameter (0-based)
  double lo = 0.0, hi = 0.0;
  bool log_scale = true;
  bool lo_from_theorem = false;  ///< lo was raised to a super-twisting condition (λ's bounds)
};

class SearchSpace {
 public:
  /// Builds the space from `problem.tuning`. `loops` names the loops to tune (empty: every loop
  /// whose controller is `uchosma`). Throws ProblemError ("FILE: tuning.KEY: REASON") for bad
  /// free names or bounds and InfeasibleError when Theorem 1's box conditions cannot hold.
  static SearchSpace from_problem(const Problem& problem, const std::vector<std::string>& loops = {});

  int dimension() const { return static_cast<int>(coords_.size()); }
  const std::vector<Coordinate>& coordinates() const { return coords_; }
  const std::vector<int>& tuned_loops() const { return loops_; }
  const std::vector<std::string>& loop_names() const { return loop_names_; }
  /// μ is a free parameter: then the objective adds the μ-scaled super-twisting constraints
  /// λ1 μ1 > 2√Δ and λ2 μ1²/2 > Δ (SettlingObjective); with μ fixed, λ's lower bounds include
  /// them (from_problem).
  bool mu_free() const;

  /// θ of the problem's own gains, clamped into the box (so the start point is always inside).
  std::vector<double> start_theta() const;
  std::vector<double> to_unit(const std::vector<double>& theta) const;
  std::vector<double> from_unit(const std::vector<double>& u) const;  ///< u clamped to [0, 1]

  /// The gains of every tuned loop for θ (untuned loops keep the problem's gains).
  std::vector<UchosmaGains> gains(const std::vector<double>& theta) const;
  /// The problem's controllers with the tuned loops replaced by θ's gains.
  std::vector<ControllerSpec> specs(const std::vector<double>& theta) const;
  /// θ with the nominal part scaled by s: u0 = −Σ k_i ⌈s_i⌋^{α_i} is linear in the k_i at fixed
  /// η_i, so every free k_i (and every free χ_i = η_i k_i, which keeps η_i) is multiplied by s and
  /// u0 becomes s·u0; for variant fixed_time the free k∞_i too (u0_ft is linear in (k, k∞)).
  /// nullopt when k (or, for a fixed_time loop, k_inf) is not free or a scaled value leaves its
  /// bounds. The tuner's u_max restoration (tuner.hpp) uses it.
  std::optional<std::vector<double>> scale_nominal_part(const std::vector<double>& theta, double s) const;
  /// θ read back from gains (the inverse of gains(), used by the round-trip tests).
  std::vector<double> theta_from_gains(const std::vector<UchosmaGains>& gains) const;

  double Delta() const { return Delta_; }

 private:
  std::vector<Coordinate> coords_;
  std::vector<int> loops_;                 ///< tuned loop indices
  std::vector<std::string> loop_names_;    ///< names of the tuned loops
  std::vector<ControllerSpec> base_specs_; ///< the problem's controllers
  std::vector<UchosmaGains> base_gains_;   ///< per tuned loop
  std::vector<int> orders_;                ///< per tuned loop
  double Delta_ = 0.0;
};

}  // namespace uchosma::tuner
