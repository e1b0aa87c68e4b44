#include "uchosma_tuner/search_space.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>

#include "uchosma/problem/problem_file.hpp"
#include "uchosma/theory/alpha.hpp"
#include "uchosma/theory/fixed_time.hpp"

namespace uchosma::tuner {
namespace {

const std::vector<std::string>& known_free() {
  static const std::vector<std::string> names{"k", "eta", "chi", "alpha", "lambda", "mu", "delta0",
                                               "integral_start", "k_inf", "beta"};
  return names;
}

std::string known_list() {
  std::string s;
  for (const auto& n : known_free()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// Values of a parameter of one loop's gains (η for "eta", χ for "chi").
std::vector<double> values_of(const UchosmaGains& g, const std::string& p) {
  if (p == "k") return g.nominal.k;
  if (p == "eta") return g.nominal.eta;
  if (p == "chi") return g.chi();
  if (p == "alpha") return {g.alpha};
  if (p == "lambda") return {g.sta.lambda1, g.sta.lambda2};
  if (p == "mu") return {g.sta.mu1, g.sta.mu2};
  if (p == "integral_start") return {g.integral_start};
  if (p == "k_inf") return g.nominal.k_inf;
  if (p == "beta") return {g.beta};
  return {g.delta0};  // delta0
}

/// The free names that belong to variant fixed_time only ("k_inf", "beta"), and "delta0", which
/// it does not have (docs/theory.md §13).
void check_variant_names(const UchosmaGains& g, const std::string& loop, const std::set<std::string>& free,
                         const std::function<ProblemError(const std::string&, const std::string&)>& fail) {
  const std::string variant(to_string(g.nominal.variant));
  const std::string where = loop.empty() ? "the controller" : "loop '" + loop + "'";
  if (!g.nominal.fixed_time()) {
    for (const char* name : {"k_inf", "beta"})
      if (free.count(name))
        throw fail("tuning.free", fmt::format("'{}' belongs to variant \"fixed_time\" only (docs/theory.md §13); "
                                              "{} has variant \"{}\"", name, where, variant));
  } else if (free.count("delta0")) {
    throw fail("tuning.free", fmt::format("'delta0' is a constant of Theorem 1's conditions; {} has variant "
                                          "\"fixed_time\", whose conditions (docs/theory.md §13) have none", where));
  }
}

}  // namespace

bool SearchSpace::mu_free() const {
  for (const auto& c : coords_)
    if (c.param == "mu") return true;
  return false;
}

SearchSpace SearchSpace::from_problem(const Problem& problem, const std::vector<std::string>& loops) {
  const auto fail = [&](const std::string& key, const std::string& reason) -> ProblemError {
    return ProblemError(problem.file, 0, 0, key, reason);
  };
  const TuningSettings& t = problem.tuning;
  if (!t.present) throw fail("tuning", "the problem has no [tuning] section (problems/README.md)");
  if (t.free.empty()) throw fail("tuning.free", "no free parameters: nothing to tune");

  SearchSpace s;
  s.Delta_ = problem.disturbance.Delta;
  s.base_specs_ = problem.controllers;
  const std::vector<LoopInfo> infos = problem.plant->loops();

  // Which loops.
  std::set<std::string> wanted(loops.begin(), loops.end());
  for (const auto& w : wanted) {
    bool found = false;
    for (const auto& li : infos) found = found || li.name == w;
    if (!found) {
      std::string names;
      for (const auto& li : infos) names += (names.empty() ? "" : ", ") + li.name;
      throw fail("loops", "'" + w + "' is not a loop of plant '" + problem.plant_spec.kind +
                              "' (loops: " + names + ")");
    }
  }
  for (std::size_t l = 0; l < infos.size(); ++l) {
    const bool uchosma = problem.controllers[l].kind == "uchosma";
    if (!wanted.empty()) {
      if (!wanted.count(infos[l].name)) continue;
      if (!uchosma)
        throw fail("controller", "loop '" + infos[l].name + "' has controller kind '" +
                                     problem.controllers[l].kind +
                                     "'; the tuner tunes kind 'uchosma' only");
    } else if (!uchosma) {
      continue;
    }
    s.loops_.push_back(static_cast<int>(l));
    s.loop_names_.push_back(infos[l].name);
    s.orders_.push_back(infos[l].order);
    s.base_gains_.push_back(uchosma_gains_from_spec(problem.controllers[l], infos[l].order));
  }
  if (s.loops_.empty())
    throw fail("controller", "no loop has controller kind 'uchosma': nothing the tuner can tune");

  // Free names.
  std::set<std::string> free(t.free.begin(), t.free.end());
  for (const auto& f : t.free) {
    if (f == "alphas")
      throw fail("tuning.free", "'alphas' cannot be free: the alpha_i always follow eq. (13); "
                                "free 'alpha' (alpha_n) instead");
    if (std::find(known_free().begin(), known_free().end(), f) == known_free().end())
      throw fail("tuning.free", "'" + f + "' cannot be tuned (tunable: " + known_list() + ")");
  }
  if (free.count("eta") && free.count("chi"))
    throw fail("tuning.free", "'eta' and 'chi' are the same gains (chi_i = eta_i k_i); free one of them");
  for (const auto& [key, range] : t.bounds) {
    if (!free.count(key))
      throw fail("tuning.bounds." + key, "bounds given but '" + key + "' is not in tuning.free");
  }

  const bool several = infos.size() > 1;
  for (std::size_t tl = 0; tl < s.loops_.size(); ++tl) {
    const UchosmaGains& g = s.base_gains_[tl];
    check_variant_names(g, several ? s.loop_names_[tl] : "", free, fail);
    const int order = s.orders_[tl];
    for (const auto& p : known_free()) {  // fixed order, whatever the order in the file
      if (!free.count(p)) continue;
      const std::string key = "tuning.bounds." + p;
      const std::vector<double> v = values_of(g, p);
      double lo = 0, hi = 0;
      const bool log_scale = p != "alpha" && p != "integral_start" && p != "beta";  // ι may be 0
      const double bmax = beta_max(order);
      if (auto it = t.bounds.find(p); it != t.bounds.end()) {
        lo = it->second.first;
        hi = it->second.second;
      } else if (p == "alpha") {
        lo = 0.5, hi = 0.95;
      } else if (p == "beta") {  // inside (1, β_max(n)); n = 1 (no upper limit): [1.05, 3]
        lo = 1.0 + 0.05 * (std::isfinite(bmax) ? bmax - 1.0 : 1.0);
        hi = std::isfinite(bmax) ? 1.0 + 0.95 * (bmax - 1.0) : 3.0;
      } else if (p == "delta0") {
        lo = 0.05, hi = 1.0;
      } else if (p == "integral_start") {
        lo = 0.0, hi = 1.0;
      } else {
        const double vmin = *std::min_element(v.begin(), v.end());
        const double vmax = *std::max_element(v.begin(), v.end());
        if (!(vmin > 0))
          throw fail(key, fmt::format("no bounds given and the problem's value {} is not > 0; "
                                      "give bounds [lo, hi] with lo > 0", vmin));
        lo = vmin / 10.0, hi = vmax * 10.0;
      }
      if (!(lo < hi))
        throw fail(key, fmt::format("empty range [{}, {}]: lo must be < hi (remove '{}' from "
                                    "tuning.free to keep it fixed)", lo, hi, p));
      if (log_scale && !(lo > 0))
        throw fail(key, fmt::format("lo must be > 0 (searched on a log scale), got {}", lo));
      if (p == "alpha" && !(lo > 0 && hi < 1))
        throw fail(key, fmt::format("must lie inside (0, 1) (Theorem 1: 0 < alpha < 1), got [{}, {}]",
                                    lo, hi));
      if (p == "beta" && !(lo > 1 && hi < bmax))
        throw fail(key, fmt::format("must lie inside (1, {}) for n = {} (beta_range, docs/theory.md §13: "
                                    "1 < beta < 1 + 1/(n - 1)), got [{}, {}]",
                                    std::isfinite(bmax) ? fmt::format("{:g}", bmax) : std::string("inf"), order, lo, hi));
      if (p == "integral_start" && !(lo >= 0 && hi <= 1))
        throw fail(key, fmt::format("must lie inside [0, 1] (I(0) = integral_start x_n(0)), got [{}, {}]",
                                    lo, hi));
      if (p == "delta0" && hi > 1)
        throw fail(key, fmt::format("must lie inside (0, 1] (Theorem 1: 0 < Delta0 <= 1), got [{}, {}]",
                                    lo, hi));
      for (std::size_t i = 0; i < v.size(); ++i) {
        Coordinate c;
        c.loop = s.loops_[tl];
        c.param = p;
        c.index = static_cast<int>(i);
        c.lo = lo;
        c.hi = hi;
        c.log_scale = log_scale;
        const std::string prefix = several ? s.loop_names_[tl] + "." : "";
        c.name = v.size() == 1 ? prefix + p : fmt::format("{}{}[{}]", prefix, p, i + 1);
        if (p == "lambda") {  // Theorem 1's sta_gain_1 / sta_gain_2 by parametrisation
          // With μ fixed, the μ-scaled conditions too (lambda1_lower_bound); with μ free they are
          // constraints of the objective.
          const double mu1 = free.count("mu") ? 1.0 : g.sta.mu1;
          const double need = i == 0 ? lambda1_lower_bound(s.Delta_, mu1, kStrictMargin)
                                    : lambda2_lower_bound(s.Delta_, mu1, kStrictMargin);
          const std::string cond = i == 0 ? "sta_gain_1 (lambda1 > 2 sqrt(Delta), and lambda1 mu1 > 2 sqrt(Delta))"
                                          : "sta_gain_2 (lambda2 > 2 Delta, and lambda2 mu1^2 / 2 > Delta)";
          if (hi <= need)
            throw InfeasibleError(fmt::format(
                "{}: upper bound {} is below {:.6g} for Delta = {} and mu1 = {}: no lambda in the box satisfies {}",
                key, hi, need / (1.0 + kStrictMargin), s.Delta_, mu1, cond));
          c.lo = std::max(lo, need);
          c.lo_from_theorem = need > lo;
        }
        s.coords_.push_back(c);
      }
    }
    // A fixed λ must satisfy the box conditions itself.
    if (!free.count("lambda")) {
      if (!(g.sta.lambda1 > 2.0 * std::sqrt(s.Delta_)))
        throw InfeasibleError(fmt::format(
            "controller.lambda: lambda1 = {} is fixed (not in tuning.free) and fails sta_gain_1 "
            "(> 2 sqrt(Delta) = {:.6g}); free 'lambda' or change it", g.sta.lambda1, 2.0 * std::sqrt(s.Delta_)));
      if (!(g.sta.lambda2 > 2.0 * s.Delta_))
        throw InfeasibleError(fmt::format(
            "controller.lambda: lambda2 = {} is fixed (not in tuning.free) and fails sta_gain_2 "
            "(> 2 Delta = {:.6g}); free 'lambda' or change it", g.sta.lambda2, 2.0 * s.Delta_));
    }
  }
  return s;
}

std::vector<double> SearchSpace::start_theta() const {
  std::vector<double> theta;
  const std::vector<UchosmaGains> g = base_gains_;
  for (const auto& c : coords_) {
    const std::size_t tl = static_cast<std::size_t>(
        std::find(loops_.begin(), loops_.end(), c.loop) - loops_.begin());
    const double v = values_of(g[tl], c.param)[static_cast<std::size_t>(c.index)];
    theta.push_back(std::clamp(v, c.lo, c.hi));
  }
  return theta;
}

std::optional<std::vector<double>> SearchSpace::scale_nominal_part(const std::vector<double>& theta,
                                                                   double s) const {
  if (theta.size() != coords_.size()) throw std::invalid_argument("scale_nominal_part: wrong length of theta");
  std::vector<double> out = theta;
  bool any_k = false, any_k_inf = false;
  for (std::size_t i = 0; i < coords_.size(); ++i) {
    const Coordinate& c = coords_[i];
    if (c.param != "k" && c.param != "chi" && c.param != "k_inf") continue;
    any_k = any_k || c.param == "k";
    any_k_inf = any_k_inf || c.param == "k_inf";
    out[i] = theta[i] * s;
    if (out[i] < c.lo || out[i] > c.hi) return std::nullopt;
  }
  if (!any_k) return std::nullopt;
  // Variant fixed_time: u0_ft is linear in (k, k∞) together, so both must be free.
  for (const UchosmaGains& g : base_gains_)
    if (g.nominal.fixed_time() && !any_k_inf) return std::nullopt;
  return out;
}

std::vector<double> SearchSpace::to_unit(const std::vector<double>& theta) const {
  std::vector<double> u(theta.size());
  for (std::size_t i = 0; i < coords_.size(); ++i) {
    const Coordinate& c = coords_[i];
    u[i] = c.log_scale ? std::log(theta[i] / c.lo) / std::log(c.hi / c.lo)
                       : (theta[i] - c.lo) / (c.hi - c.lo);
  }
  return u;
}

std::vector<double> SearchSpace::from_unit(const std::vector<double>& u) const {
  std::vector<double> theta(u.size());
  for (std::size_t i = 0; i < coords_.size(); ++i) {
    const Coordinate& c = coords_[i];
    const double x = std::clamp(u[i], 0.0, 1.0);
    theta[i] = c.log_scale ? c.lo * std::exp(x * std::log(c.hi / c.lo)) : c.lo + x * (c.hi - c.lo);
    theta[i] = std::clamp(theta[i], c.lo, c.hi);  // exp/log rounding at the ends
  }
  return theta;
}

std::vector<UchosmaGains> SearchSpace::gains(const std::vector<double>& theta) const {
  std::vector<UchosmaGains> out = base_gains_;
  // First every k, then the rest: χ needs the new k.
  std::vector<std::vector<double>> chi(out.size());
  for (std::size_t i = 0; i < coords_.size(); ++i) {
    const Coordinate& c = coords_[i];
    const std::size_t tl = static_cast<std::size_t>(
        std::find(loops_.begin(), loops_.end(), c.loop) - loops_.begin());
    UchosmaGains& g = out[tl];
    const std::size_t j = static_cast<std::size_t>(c.index);
    const double v = theta[i];
    if (c.param == "k") g.nominal.k[j] = v;
    else if (c.param == "eta") g.nominal.eta[j] = v;
    else if (c.param == "chi") {
      if (chi[tl].empty()) chi[tl] = base_gains_[tl].chi();
      chi[tl][j] = v;
    } else if (c.param == "alpha") g.alpha = v;
    else if (c.param == "lambda") (j == 0 ? g.sta.lambda1 : g.sta.lambda2) = v;
    else if (c.param == "mu") (j == 0 ? g.sta.mu1 : g.sta.mu2) = v;
    else if (c.param == "integral_start") g.integral_start = v;
    else if (c.param == "k_inf") g.nominal.k_inf[j] = v;
    else if (c.param == "beta") g.beta = v;
    else g.delta0 = v;
  }
  for (std::size_t tl = 0; tl < out.size(); ++tl) {
    UchosmaGains& g = out[tl];
    if (!chi[tl].empty())
      for (std::size_t j = 0; j < g.nominal.k.size(); ++j) g.nominal.eta[j] = chi[tl][j] / g.nominal.k[j];
    g.alpha_explicit = false;
    g.nominal.alpha = alpha_recursion(orders_[tl], g.alpha);
    if (g.nominal.fixed_time()) {  // β_i always from eq. (13)'s recursion, like the α_i
      g.beta_explicit = false;
      g.nominal.beta = beta_recursion(orders_[tl], g.beta);
    }
    g.nominal.finalize();
  }
  return out;
}

std::vector<ControllerSpec> SearchSpace::specs(const std::vector<double>& theta) const {
  std::vector<ControllerSpec> out = base_specs_;
  const std::vector<UchosmaGains> g = gains(theta);
  for (std::size_t tl = 0; tl < loops_.size(); ++tl) {
    ControllerSpec s = spec_from_uchosma_gains(g[tl]);
    out[static_cast<std::size_t>(loops_[tl])] = s;
  }
  return out;
}

std::vector<double> SearchSpace::theta_from_gains(const std::vector<UchosmaGains>& gains) const {
  std::vector<double> theta;
  for (const auto& c : coords_) {
    const std::size_t tl = static_cast<std::size_t>(
        std::find(loops_.begin(), loops_.end(), c.loop) - loops_.begin());
    theta.push_back(values_of(gains[tl], c.param)[static_cast<std::size_t>(c.index)]);
  }
  return theta;
}

}  // namespace uchosma::tuner
