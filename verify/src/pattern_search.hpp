#pragma once
// The verifier's batch pattern search (the closed-loop adversarial refinement and Lemma 1's
// search over (direction, log-radius)): several starts in lockstep, each round's points of every
// start evaluated in one call, so that the engines run them as lanes, where NLopt's methods
// would ask for one point at a time.
//
// Each start begins in its grid cell, jittered by up to ±cell/4 (seeded), with step cell/2. Every
// round evaluates, for each start with budget left, its 2·dim compass points x ± step_j e_j and
// 2·dim seeded random points in x ± step, clamped to the box. A start moves to its worst
// candidate when that is worse than its best so far (step × 1.5, at most half the box), else its
// step halves; it stops when its budget is spent or its step is below 10⁻⁶ of the box. The result
// depends on the seed only, never on how `evaluate` shares out its points.
#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace uchosma::verifier {

struct SearchBox {
  std::vector<double> lo, hi, cell;  ///< per coordinate; cell = the grid spacing
};

template <class Result>
struct SearchStart {
  std::vector<double> x, step;
  Result best;  ///< the worst outcome found from this start (its point is x)
  int evaluations = 0;
  bool done = false;
  std::mt19937_64 rng;
};

/// The search from starts (a grid point and its result each). evaluate(points) returns one
/// Result per point; worse(a, b) is true when a is strictly worse than b; stop() ends the search
/// before the next round. Returns the starts with their best results.
template <class Result, class Evaluate, class Worse, class Stop>
std::vector<SearchStart<Result>> pattern_search(const std::vector<std::vector<double>>& start_x,
                                                const std::vector<Result>& start_result,
                                                const SearchBox& box, int budget, std::uint64_t seed,
                                                Evaluate&& evaluate, Worse&& worse, Stop&& stop) {
  const std::size_t dim = box.lo.size(), starts = start_x.size();
  const std::vector<double>&lo = box.lo, &hi = box.hi, &cell = box.cell;
  std::vector<SearchStart<Result>> st(starts);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (std::size_t s = 0; s < starts; ++s) {
    SearchStart<Result>& a = st[s];
    a.rng.seed(seed * 0x9E3779B97F4A7C15ull + s);
    a.best = start_result[s];
    a.x = start_x[s];
    a.step.assign(dim, 0.0);
    for (std::size_t j = 0; j < dim; ++j) {
      if (hi[j] > lo[j]) a.x[j] = std::clamp(a.x[j] + 0.25 * unit(a.rng) * cell[j], lo[j], hi[j]);
      a.step[j] = hi[j] > lo[j] ? 0.5 * cell[j] : 0.0;
    }
  }
  for (;;) {
    if (stop()) break;
    std::vector<std::vector<double>> points;
    std::vector<std::size_t> owner;
    for (std::size_t s = 0; s < starts; ++s) {
      SearchStart<Result>& a = st[s];
      if (a.done) continue;
      std::vector<std::vector<double>> mine;
      for (std::size_t j = 0; j < dim; ++j) {
        if (!(a.step[j] > 0.0)) continue;
        for (double sign : {-1.0, 1.0}) {
          std::vector<double> q = a.x;
          q[j] = std::clamp(q[j] + sign * a.step[j], lo[j], hi[j]);
          mine.push_back(std::move(q));
        }
      }
      for (std::size_t r = 0; r < 2 * dim; ++r) {
        std::vector<double> q = a.x;
        for (std::size_t j = 0; j < dim; ++j) q[j] = std::clamp(q[j] + unit(a.rng) * a.step[j], lo[j], hi[j]);
        mine.push_back(std::move(q));
      }
      const std::size_t left = static_cast<std::size_t>(budget) - static_cast<std::size_t>(a.evaluations);
      if (mine.size() > left) mine.resize(left);
      for (auto& q : mine) {
        points.push_back(std::move(q));
        owner.push_back(s);
      }
    }
    if (points.empty()) break;
    std::vector<Result> results = evaluate(points);
    std::vector<std::size_t> round_best(starts, points.size());  // index into points, or none
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::size_t s = owner[i];
      ++st[s].evaluations;
      if (round_best[s] == points.size() || worse(results[i], results[round_best[s]])) round_best[s] = i;
    }
    for (std::size_t s = 0; s < starts; ++s) {
      SearchStart<Result>& a = st[s];
      if (a.done || round_best[s] == points.size()) continue;
      const bool better = worse(results[round_best[s]], a.best);
      if (better) {
        a.best = std::move(results[round_best[s]]);
        a.x = points[round_best[s]];
      }
      bool tiny = true;
      for (std::size_t j = 0; j < dim; ++j) {
        a.step[j] = better ? std::min(1.5 * a.step[j], 0.5 * (hi[j] - lo[j])) : 0.5 * a.step[j];
        tiny = tiny && !(a.step[j] > 1e-6 * (hi[j] - lo[j]));
      }
      a.done = tiny || a.evaluations >= budget;
    }
  }
  return st;
}

}  // namespace uchosma::verifier
