// What binds at the tuned gains (binding.hpp).
#include "uchosma_tuner/binding.hpp"

#include <fmt/format.h>

#include <cmath>

#include "uchosma_tuner/tuner.hpp"

namespace uchosma::tuner {
namespace {

// How to search further past a bound of this coordinate.
std::string advice(const Coordinate& c, bool upper) {
  if (!upper && c.lo_from_theorem)
    return "the super-twisting condition binds (Theorem 1's lower bound, raised by 10^-3); a larger "
           "Delta would raise it, nothing lowers it";
  if (c.param == "delta0" && upper && c.hi >= 1.0) return "Delta0 <= 1 is Theorem 1's own bound";
  if (c.param == "alpha" && ((upper && c.hi >= 1.0) || (!upper && c.lo <= 0.0)))
    return "alpha must stay inside (0, 1)";
  if (c.param == "integral_start" && ((upper && c.hi >= 1.0) || (!upper && c.lo <= 0.0)))
    return "integral_start lies in [0, 1]";
  return fmt::format("widen tuning.bounds.{} to search further", c.param);
}

bool near_lower(const Coordinate& c, double v) {
  return c.log_scale ? v <= c.lo * (1.0 + kBindingTolerance) : v - c.lo <= kBindingTolerance * (c.hi - c.lo);
}

bool near_upper(const Coordinate& c, double v) {
  return c.log_scale ? v >= c.hi / (1.0 + kBindingTolerance) : c.hi - v <= kBindingTolerance * (c.hi - c.lo);
}

}  // namespace

std::string_view to_string(Binding::Kind k) {
  switch (k) {
    case Binding::Kind::lower_bound: return "lower_bound";
    case Binding::Kind::upper_bound: return "upper_bound";
    case Binding::Kind::constraint: return "constraint";
  }
  return "?";
}

std::vector<Binding> what_binds(const Problem& problem, const SearchSpace& space,
                                const SettlingObjective& objective, const std::vector<double>& theta,
                                const ScanResult& full) {
  std::vector<Binding> out;
  const auto& coords = space.coordinates();
  for (std::size_t i = 0; i < coords.size() && i < theta.size(); ++i) {
    const Coordinate& c = coords[i];
    const double v = theta[i];
    // A degenerate box (lo = hi) pins the parameter: both ends, reported once as the upper.
    const bool upper = near_upper(c, v), lower = !upper && near_lower(c, v);
    if (!upper && !lower) continue;
    Binding b;
    b.kind = upper ? Binding::Kind::upper_bound : Binding::Kind::lower_bound;
    b.name = c.name;
    b.value = v;
    b.limit = upper ? c.hi : c.lo;
    b.text = fmt::format("{} = {:.6g} is at its {} bound {:.6g}; {}", c.name, v, upper ? "upper" : "lower",
                         b.limit, advice(c, upper));
    out.push_back(std::move(b));
  }

  // The analytic constraints, in the objective's order (its names say which is which).
  const std::vector<std::string> names = objective.constraint_names();
  const std::vector<double> g = objective.analytic_constraints(theta);
  const double m_req = objective.required_hurwitz_margin();
  for (std::size_t j = 0; j < g.size() && j < names.size(); ++j) {
    const std::string& name = names[j];
    const std::string base = name.substr(name.find('.') == std::string::npos ? 0 : name.find('.') + 1);
    Binding b;
    b.name = name;
    if (base.rfind("gain_dominance", 0) == 0) {
      b.value = g[j] + (1.0 - kStrictMargin);  // η_i Δ0^{1−α_i}
      b.limit = 1.0 - kStrictMargin;
      if (b.value < b.limit * (1.0 - kBindingTolerance)) continue;
      b.text = fmt::format("{}: eta_i Delta0^(1-alpha_i) = {:.6g} at its limit {:.6g} (Theorem 1's k_i > chi_i "
                           "Delta0^(1-alpha_i)) limits eta_i", name, b.value, b.limit);
    } else if (base == "hurwitz" || base == "hurwitz_origin" || base == "hurwitz_infinity") {
      b.value = m_req - g[j];  // the margin
      b.limit = m_req;
      if (b.value > b.limit * (1.0 + kBindingTolerance)) continue;
      b.text = fmt::format("{}: Hurwitz margin {:.6g} at its required minimum {:.6g} (tuning.hurwitz_margin)",
                           name, b.value, b.limit);
    } else if (base == "sta_gain_1_mu" || base == "sta_gain_2_mu") {
      b.value = 1.0 / (g[j] + 1.0);  // λ / its lower bound for this μ1
      b.limit = 1.0;
      if (b.value > 1.0 + kBindingTolerance) continue;
      b.text = fmt::format("{}: lambda{} is {:.4g} times its lower bound for this mu1 ({}): the super-twisting "
                           "condition on the gains the law has binds",
                           name, base == "sta_gain_1_mu" ? 1 : 2, b.value,
                           base == "sta_gain_1_mu" ? "lambda1 mu1 > 2 sqrt(Delta)" : "lambda2 mu1^2/2 > Delta");
    } else {
      continue;
    }
    out.push_back(std::move(b));
  }
  if (problem.tuning.u_max > 0 && full.peak_u >= problem.tuning.u_max * (1.0 - kBindingTolerance)) {
    Binding b;
    b.name = "u_max";
    b.value = full.peak_u;
    b.limit = problem.tuning.u_max;
    b.text = fmt::format("u_max: peak |u| = {:.6g} is within 1 % of tuning.u_max = {:.6g}: the actuator bound "
                         "limits the settling time", b.value, b.limit);
    out.push_back(std::move(b));
  }
  if (const auto& tv = problem.tuning.max_total_variation;
      tv && full.max_total_variation_rate >= *tv * (1.0 - kBindingTolerance)) {
    Binding b;
    b.name = "total_variation";
    b.value = full.max_total_variation_rate;
    b.limit = *tv;
    b.text = fmt::format("total_variation: {:.6g} per s of simulated time is within 1 % of "
                         "tuning.max_total_variation = {:.6g} per s", b.value, b.limit);
    out.push_back(std::move(b));
  }
  return out;
}

nlohmann::json to_json(const Binding& b) {
  return {{"kind", std::string(to_string(b.kind))}, {"name", b.name}, {"value", b.value}, {"limit", b.limit},
          {"text", b.text}};
}

}  // namespace uchosma::tuner
