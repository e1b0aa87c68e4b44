// The minimum-time bound through a reachable box (plants/reachable_bound.hpp, docs/theory.md §12).
#include "uchosma/plants/reachable_bound.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "uchosma/plants/plant.hpp"

namespace uchosma {

namespace {

using expr::Interval;

constexpr int kEnlargements = 60;     // box enlargements per candidate T
constexpr double kGrowth = 1.25;      // each enlargement reaches 1.25 x0 ± T·D: room for D's growth
constexpr int kHalvings = 40;         // T down to 2^-40 of the first guess
constexpr int kDoublings = 10;        // T up (towards the horizon) while the bound reaches T
constexpr int kBisections = 12;
constexpr int kContractions = 20;    // B -> x0 ± T·D(B) after certification, at most
constexpr double kRunaway = 1e12;     // a box this many times the start's size is not closing

double magnitude(const Interval& i) { return std::max(std::abs(i.lo), std::abs(i.hi)); }

// x0 − r and x0 + r rounded outward (one ulp beyond the rounded-to-nearest value; r = 0 exact).
Interval around(double x0, double r) {
  if (r == 0.0) return {x0, x0};
  constexpr double inf = std::numeric_limits<double>::infinity();
  return {std::nextafter(x0 - r, -inf), std::nextafter(x0 + r, inf)};
}

std::string box_text(const std::vector<Interval>& box) {
  std::string s;
  for (std::size_t j = 0; j < box.size(); ++j) s += fmt::format("{}[{:.6g}, {:.6g}]", j ? ", " : "", box[j].lo, box[j].hi);
  return s;
}

struct Candidate {
  bool ok = false;
  std::string why;
  double bound = 0.0, A = 0.0;
  bool clamped = false;
  std::vector<Interval> box;
  MinimumTimeMethod method = MinimumTimeMethod::closed_form;
};

// A certified box B shrinks to B' = x0 ± T·D(B): D(B') ⊂ D(B) (enclosures are monotone under
// inclusion), so x0 ± T·D(B') ⊂ B' and B' is certified too; checked again all the same, and
// repeated while it still shrinks by more than 10⁻³ (at most kContractions times).
std::vector<Interval> contract(const Plant& plant, int loop, const std::vector<double>& x0, double T, double u_max,
                               std::vector<Interval> box) {
  for (int k = 0; k < kContractions; ++k) {
    std::vector<Interval> next(box.size());
    std::optional<BoxRates> rates = plant.box_rates(loop, box, T, u_max, nullptr);
    if (!rates) return box;
    for (std::size_t j = 0; j < box.size(); ++j) next[j] = around(x0[j], T * magnitude(rates->dx[j]) * (1.0 + 1e-12));
    rates = plant.box_rates(loop, next, T, u_max, nullptr);
    if (!rates) return box;
    double shrink = 0.0;
    for (std::size_t j = 0; j < box.size(); ++j) {
      const Interval need = around(x0[j], T * magnitude(rates->dx[j]) * (1.0 + 1e-12));
      if (need.lo < next[j].lo || need.hi > next[j].hi) return box;
      const double width = box[j].hi - box[j].lo;
      if (width > 0.0) shrink = std::max(shrink, 1.0 - (next[j].hi - next[j].lo) / width);
    }
    box = std::move(next);
    if (shrink < 1e-3) break;
  }
  return box;
}

}  // namespace

std::optional<std::vector<Interval>> certify_reachable_box(const Plant& plant, int loop, const std::vector<double>& x0,
                                                           double T, double u_max, std::string* why) {
  auto fail = [&](const std::string& w) -> std::optional<std::vector<Interval>> {
    if (why) *why = w;
    return std::nullopt;
  };
  if (static_cast<int>(x0.size()) != plant.state_dim())
    return fail(fmt::format("the start has {} entries for {} states", x0.size(), plant.state_dim()));
  for (double v : x0)
    if (!std::isfinite(v)) return fail("the start is not finite");
  if (!(T >= 0.0) || !std::isfinite(T)) return fail("the horizon T must be finite and >= 0");
  std::vector<Interval> box;
  for (double v : x0) box.push_back({v, v});
  std::vector<double> D(x0.size(), 0.0);
  for (int k = 0; k < kEnlargements; ++k) {
    std::string w;
    const std::optional<BoxRates> rates = plant.box_rates(loop, box, T, u_max, &w);
    if (!rates) return fail(fmt::format("no enclosure of the flow on the box {} at T = {:.6g}: {}", box_text(box), T, w));
    bool inside = true;
    std::vector<Interval> next = box;
    for (std::size_t j = 0; j < x0.size(); ++j) {
      D[j] = magnitude(rates->dx[j]);
      const double reach = T * D[j] * (1.0 + 1e-12);  // covers the product's rounding
      if (!std::isfinite(reach))
        return fail(fmt::format("the reachable box grows without bound at T = {:.6g} (|x{}'| <= {:.6g} on {})", T, j + 1,
                                D[j], box_text(box)));
      const Interval need = around(x0[j], reach);
      if (need.lo < box[j].lo || need.hi > box[j].hi) inside = false;
      const Interval grown = around(x0[j], kGrowth * reach);
      next[j] = {std::min(box[j].lo, grown.lo), std::max(box[j].hi, grown.hi)};
    }
    // Every trajectory stays in x0 ± tD ⊂ box before it could first leave the box: it never does.
    if (inside) return contract(plant, loop, x0, T, u_max, std::move(box));
    box = std::move(next);
    double start = 1.0, size = 0.0;
    for (std::size_t j = 0; j < x0.size(); ++j) {
      start = std::max(start, std::abs(x0[j]));
      size = std::max({size, std::abs(box[j].lo), std::abs(box[j].hi)});
    }
    if (size > kRunaway * start)
      return fail(fmt::format("the reachable box grows without bound at T = {:.6g}: after {} enlargements it is {} "
                              "(T too long for how fast the flow grows with the state)",
                              T, k + 1, box_text(box)));
  }
  std::string rates;
  for (std::size_t j = 0; j < D.size(); ++j) rates += fmt::format("{}|x{}'| <= {:.6g}", j ? ", " : "", j + 1, D[j]);
  return fail(fmt::format("the reachable box did not close in {} enlargements at T = {:.6g}: {} on {} (T too long "
                          "for how fast the flow grows with the state)",
                          kEnlargements, T, rates, box_text(box)));
}

ReachableMinimumTime reachable_minimum_time(const Plant& plant, int loop, const std::vector<double>& x0, double u_max,
                                            double eps, double horizon) {
  ReachableMinimumTime out;
  auto fail = [&](const std::string& w) {
    out.computed = false;
    out.why = w;
    return out;
  };
  const auto loops = plant.loops();
  if (loop < 0 || loop >= static_cast<int>(loops.size())) return fail("no such loop");
  if (!(u_max >= 0.0) || !std::isfinite(u_max)) return fail("u_max must be a finite number >= 0");
  if (!(eps >= 0.0) || !std::isfinite(eps)) return fail("eps must be a finite number >= 0");
  if (!(horizon > 0.0) || !std::isfinite(horizon)) return fail("the horizon must be finite and > 0");
  if (static_cast<int>(x0.size()) != plant.state_dim())
    return fail(fmt::format("the start has {} entries for {} states", x0.size(), plant.state_dim()));
  int offset = 0;
  for (int l = 0; l < loop; ++l) offset += loops[static_cast<std::size_t>(l)].order;
  const int order = loops[static_cast<std::size_t>(loop)].order;
  std::vector<double> all(static_cast<std::size_t>(plant.chain_dim()));
  plant.chain_from_state(0.0, x0.data(), all.data());
  const std::vector<double> e(all.begin() + offset, all.begin() + offset + order);
  for (double v : e)
    if (!std::isfinite(v)) return fail("the start's chain coordinates are not finite");

  // The chain bound for rate bound A, clamped to T (docs/theory.md §12, "Reachable boxes").
  auto chain_bound = [&](double A, double T, Candidate* c) {
    c->A = A;
    double time = 0.0;
    if (A > 0.0) {
      const MinimumTimeBound b = min_time_to_box(e, A, eps);
      time = b.time;
      c->method = b.method;
    } else {  // e_n' ≡ 0 on the box: the chain cannot move, so it never reaches the ε-box from outside it
      bool outside = false;
      for (double v : e) outside = outside || std::abs(v) > eps;
      time = outside ? std::numeric_limits<double>::infinity() : 0.0;
    }
    c->clamped = time >= T;
    c->bound = std::min(time, T);
  };
  auto evaluate = [&](double T) {
    Candidate c;
    ++out.tried;
    std::optional<std::vector<Interval>> box = certify_reachable_box(plant, loop, x0, T, u_max, &c.why);
    if (!box) return c;
    const std::optional<BoxRates> rates = plant.box_rates(loop, *box, T, u_max, &c.why);
    if (!rates) return c;
    const double A = magnitude(rates->last_rate);
    if (!std::isfinite(A)) {
      c.why = "the chain's last rate has no finite bound on the box";
      return c;
    }
    chain_bound(A, T, &c);
    c.box = std::move(*box);
    c.ok = true;
    return c;
  };

  // The first guess: the chain bound with the rate at x0 alone (on [0, horizon]), which no
  // box around x0 can beat by much.
  std::string w;
  std::vector<Interval> point;
  for (double v : x0) point.push_back({v, v});
  const std::optional<BoxRates> at_start = plant.box_rates(loop, point, horizon, u_max, &w);
  if (!at_start) return fail(w);
  Candidate first;
  chain_bound(magnitude(at_start->last_rate), horizon, &first);
  if (first.bound <= 0.0) {  // from there the ε-box is within reach at once: the bound is 0
    out.computed = true;
    out.A = first.A;
    out.box = point;
    out.method = first.method;
    return out;
  }
  Candidate best;
  double best_T = 0.0;
  auto keep = [&](const Candidate& c, double T) {
    if (c.ok && (!best.ok || c.bound > best.bound)) {
      best = c;
      best_T = T;
    }
  };
  double T = first.bound, lo = 0.0, hi = std::numeric_limits<double>::infinity();
  std::string last_why;
  for (int i = 0; i < kHalvings && lo == 0.0; ++i, T *= 0.5) {  // down until the bound reaches T
    const Candidate c = evaluate(T);
    keep(c, T);
    if (!c.ok) last_why = c.why;
    if (c.ok && c.clamped) lo = T;
    else hi = T;
  }
  if (!best.ok) return fail(fmt::format("no horizon down to {:.3g} s certifies a reachable box: {}", T * 2.0, last_why));
  if (lo > 0.0 && hi == std::numeric_limits<double>::infinity()) {  // the first guess held: try longer
    for (int i = 0; i < kDoublings && lo < horizon; ++i) {
      const double t = std::min(2.0 * lo, horizon);
      const Candidate c = evaluate(t);
      keep(c, t);
      if (c.ok && c.clamped) lo = t;
      else {
        hi = t;
        break;
      }
    }
  }
  if (lo > 0.0 && std::isfinite(hi))
    for (int i = 0; i < kBisections; ++i) {
      const double mid = std::sqrt(lo * hi);
      const Candidate c = evaluate(mid);
      keep(c, mid);
      if (c.ok && c.clamped) lo = mid;
      else hi = mid;
    }
  out.computed = true;
  out.time = best.bound;
  out.T = best_T;
  out.A = best.A;
  out.clamped = best.clamped;
  out.box = std::move(best.box);
  out.method = best.method;
  return out;
}

}  // namespace uchosma
