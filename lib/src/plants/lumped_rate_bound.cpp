// lumped_rate_box_bound (plants/lumped_rate.hpp): one syntax tree for
//   dF/dt = ∂F/∂t + Σ_j ∂F/∂x_j · (drift_j + input_j · (u + d))
// over the variables (t, x1..xn, u), enclosed cell by cell (expr/interval.hpp).
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "uchosma/expr/interval.hpp"
#include "uchosma/plants/lumped_rate.hpp"
#include "plants/tree_build.hpp"

namespace uchosma {

namespace {

using expr::Interval;
using expr::Node;
using expr::Op;
using expr::Tree;

using tree_build::append;
using tree_build::binary;
using tree_build::state_name;
using tree_build::tree_of;
using tree_build::variable;

void variables_used(const Tree& t, std::set<int>* used) {
  for (const Node& n : t.nodes)
    if (n.op == Op::variable) used->insert(n.var);
}

}  // namespace

std::optional<RateBoxBound> lumped_rate_box_bound(const LumpedRateSlot& slot, const RateBox& box, std::string* why) {
  auto fail = [&](const std::string& w) -> std::optional<RateBoxBound> {
    if (why) *why = w;
    return std::nullopt;
  };
  if (!slot.form) return fail(slot.why);
  if (!slot.flow) return fail("the plant states its lumped disturbance's rate in closed form, not as expressions");
  const LumpedRateForm& form = *slot.form;
  const LumpedRateFlow& flow = *slot.flow;
  const int n = static_cast<int>(flow.drift.size());
  if (static_cast<int>(box.x.size()) != n)
    return fail("the box has " + std::to_string(box.x.size()) + " rows for " + std::to_string(n) + " states");
  if (!(box.u_max >= 0.0) || !std::isfinite(box.u_max)) return fail("u_max must be a finite number >= 0");

  // The tree of dF/dt over (t, x1..xn, u).
  Tree rate;
  int sum = -1;
  try {
    if (!form.dt_zero) sum = append(rate, tree_of(form.dt, "dF/dt's time derivative", n));
    const int u = variable(rate, n + 1);
    for (int j : form.active) {
      const std::size_t k = static_cast<std::size_t>(j);
      const int dFdx = append(rate, tree_of(form.dx[k], "dF/d" + state_name(j + 1), n));
      const int drift = append(rate, tree_of(flow.drift[k], "the flow's drift", n));
      const int input = append(rate, tree_of(flow.input[k], "the flow's input field", n));
      const int d = append(rate, tree_of(flow.d, "d", n));
      const int xdot = binary(rate, Op::add, drift, binary(rate, Op::mul, input, binary(rate, Op::add, u, d)));
      const int term = binary(rate, Op::mul, dFdx, xdot);
      sum = sum < 0 ? term : binary(rate, Op::add, sum, term);
    }
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  }
  if (sum < 0) {  // dF/dt ≡ 0
    RateBoxBound r;
    r.cells = 1;
    r.splits.assign(static_cast<std::size_t>(n + 1), 1);
    r.attained_x.resize(static_cast<std::size_t>(n));
    return r;
  }
  // Split along the variables the rate uses (t is variable 0, x_j is j): about max_cells cells.
  std::set<int> used;
  variables_used(rate, &used);
  std::vector<int> split_dims;  // 0 = t, j = x_j
  for (int v = 0; v <= n; ++v)
    if (used.count(v) && (v == 0 ? box.t_hi > box.t_lo : box.x[static_cast<std::size_t>(v - 1)].second > box.x[static_cast<std::size_t>(v - 1)].first))
      split_dims.push_back(v);
  int per = 1;
  if (!split_dims.empty()) {
    const double target = std::max(1, box.max_cells);
    per = std::max(1, static_cast<int>(std::floor(std::pow(target, 1.0 / static_cast<double>(split_dims.size())) + 1e-9)));
  }
  std::vector<int> splits(static_cast<std::size_t>(n + 1), 1);  // indexed by variable
  for (int v : split_dims) splits[static_cast<std::size_t>(v)] = per;
  auto range = [&](int v) -> std::pair<double, double> {
    return v == 0 ? std::pair{box.t_lo, box.t_hi} : box.x[static_cast<std::size_t>(v - 1)];
  };

  RateBoxBound r;
  r.cells = 1;
  for (int s : splits) r.cells *= s;
  r.splits.assign(splits.begin() + 1, splits.end());
  r.splits.push_back(splits[0]);
  r.attained = -1.0;
  std::vector<int> index(static_cast<std::size_t>(n + 1), 0);
  std::vector<Interval> cell(static_cast<std::size_t>(n + 2)), point(static_cast<std::size_t>(n + 2));
  for (int c = 0; c < r.cells; ++c) {
    for (int v = 0, rest = c; v <= n; ++v) {  // the cell's index along each variable
      index[static_cast<std::size_t>(v)] = rest % splits[static_cast<std::size_t>(v)];
      rest /= splits[static_cast<std::size_t>(v)];
    }
    for (int v = 0; v <= n; ++v) {
      const auto [lo, hi] = range(v);
      const int k = splits[static_cast<std::size_t>(v)], i = index[static_cast<std::size_t>(v)];
      // Cell edges computed from the box's ends (the last edge is hi exactly), so cells cover it.
      const double a = i == 0 ? lo : lo + (hi - lo) * i / k;
      const double b = i == k - 1 ? hi : lo + (hi - lo) * (i + 1) / k;
      cell[static_cast<std::size_t>(v)] = {a, b};
      point[static_cast<std::size_t>(v)] = {0.5 * (a + b), 0.5 * (a + b)};
    }
    cell[static_cast<std::size_t>(n + 1)] = {-box.u_max, box.u_max};
    std::string w;
    const std::optional<Interval> e = expr::evaluate_interval(rate, cell, &w);
    if (!e) {
      std::string where;
      for (int v = 0; v <= n; ++v)
        where += (v ? ", " : "") + (v == 0 ? std::string("t") : state_name(v)) + " in [" +
                 std::to_string(cell[static_cast<std::size_t>(v)].lo) + ", " +
                 std::to_string(cell[static_cast<std::size_t>(v)].hi) + "]";
      return fail("dF/dt has no finite enclosure on the cell " + where + ": " + w);
    }
    r.bound = std::max({r.bound, std::abs(e->lo), std::abs(e->hi)});
    // dF/dt is affine in u: its largest |value| at the centre is at u = ±u_max.
    for (double u : {-box.u_max, box.u_max}) {
      point[static_cast<std::size_t>(n + 1)] = {u, u};
      const std::optional<Interval> p = expr::evaluate_interval(rate, point, nullptr);
      if (!p) continue;
      const double value = std::abs(0.5 * (p->lo + p->hi));
      if (value > r.attained) {
        r.attained = value;
        r.attained_t = point[0].lo;
        r.attained_x.clear();
        for (int j = 1; j <= n; ++j) r.attained_x.push_back(point[static_cast<std::size_t>(j)].lo);
        r.attained_u = u;
      }
    }
  }
  r.attained = std::max(r.attained, 0.0);
  return r;
}

}  // namespace uchosma
