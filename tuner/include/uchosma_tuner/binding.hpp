#pragma once
// What limits tuned gains (README.md, "What binds"): every free parameter that ends within
// 1 % of a bound of its box (relative to the bound on log scale, to the box's width on linear
// scale), and every constraint active at the result, within 1 % of its limit:
//   gain_dominance[i]   η_i Δ0^{1−α_i} ≤ 1 − 10⁻³     (k_i > χ_i Δ0^{1−α_i})
//   hurwitz             Hurwitz margin ≥ tuning.hurwitz_margin
//   hurwitz_origin, hurwitz_infinity   the same for variant fixed_time's two polynomials
//                       (k and k∞, docs/theory.md §13)
//   sta_gain_1_mu/_2_mu λ1 μ1 > 2√Δ, λ2 μ1²/2 > Δ     (μ free; with μ fixed they are λ's bounds)
//   u_max               peak |u| ≤ tuning.u_max        (full grid, problem's step)
//   total_variation     total variation per second ≤ tuning.max_total_variation
// Each comes with the numbers and, for a bound, what to change to search further.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "uchosma_tuner/objective.hpp"
#include "uchosma_tuner/search_space.hpp"

namespace uchosma::tuner {

struct ScanResult;

struct Binding {
  enum class Kind { lower_bound, upper_bound, constraint };
  Kind kind = Kind::constraint;
  std::string name;    ///< a coordinate ("k[1]", "pitch.alpha") or a constraint ("u_max", "hurwitz")
  double value = 0.0;  ///< the parameter, or the constrained quantity (peak |u|, margin, ...)
  double limit = 0.0;  ///< the bound, or the constraint's limit
  std::string text;    ///< one line for the user
};
std::string_view to_string(Binding::Kind k);

/// Relative distance within which a bound or a constraint counts as binding.
inline constexpr double kBindingTolerance = 0.01;

/// The bounds and constraints that bind at θ. `full` is θ's full-grid scan at the problem's step
/// (peak |u|, total variation); `objective` gives the analytic constraints in its order.
std::vector<Binding> what_binds(const Problem& problem, const SearchSpace& space,
                                const SettlingObjective& objective, const std::vector<double>& theta,
                                const ScanResult& full);

nlohmann::json to_json(const Binding& b);

}  // namespace uchosma::tuner
