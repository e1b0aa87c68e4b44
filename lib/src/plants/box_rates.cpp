// affine_box_rates (box_rates.hpp).
#include "plants/box_rates.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "plants/tree_build.hpp"
#include "uchosma/expr/interval.hpp"

namespace uchosma {

namespace {

using expr::Interval;
using expr::Op;
using expr::Tree;
using tree_build::append;
using tree_build::binary;
using tree_build::tree_of;
using tree_build::variable;

// drift + input (u + d) over (t, x1..xn, u); input null: the drift alone.
Tree affine(int n, const Expression* drift, int next_state, const Expression* input, const Expression& d,
            const std::string& what) {
  Tree out;
  const int dr = drift ? append(out, tree_of(*drift, what, n)) : variable(out, next_state);
  if (!input) return out;
  const int in = append(out, tree_of(*input, what + "'s input field", n));
  const int dd = append(out, tree_of(d, "d", n));
  const int u = variable(out, n + 1);
  binary(out, Op::add, dr, binary(out, Op::mul, in, binary(out, Op::add, u, dd)));
  return out;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// vars = (t, x1..xn, u): the box without u.
std::string box_text(const std::vector<Interval>& vars) {
  return box_description(std::vector<Interval>(vars.begin() + 1, vars.end() - 1), vars[0].hi);
}

}  // namespace

std::string box_description(const std::vector<Interval>& x, double t_hi) {
  std::string s = "t in [0, " + number(t_hi) + "]";
  for (std::size_t j = 0; j < x.size(); ++j)
    s += std::string(", ") + tree_build::state_name(static_cast<int>(j + 1)) + " in [" + number(x[j].lo) + ", " +
         number(x[j].hi) + "]";
  return s;
}

std::optional<expr::IntervalScalar> model_box_disturbance(std::string_view plant, const Expression& d, int n,
                                                          const std::vector<Interval>& x, double t_hi, double u_max,
                                                          std::string* why) {
  auto fail = [&](const std::string& w) -> std::optional<expr::IntervalScalar> {
    if (why) *why = std::string(plant) + ": " + w;
    return std::nullopt;
  };
  if (static_cast<int>(x.size()) != n)
    return fail(std::string("the box has ") + std::to_string(x.size()) + " rows for " + std::to_string(n) + " states");
  for (std::size_t j = 0; j < x.size(); ++j)
    if (!(x[j].lo <= x[j].hi) || !std::isfinite(x[j].lo) || !std::isfinite(x[j].hi))
      return fail(std::string("the box's ") + tree_build::state_name(static_cast<int>(j + 1)) +
                  " row is not a finite interval lo <= hi");
  if (!(u_max >= 0.0) || !std::isfinite(u_max)) return fail("u_max must be a finite number >= 0");
  if (!(t_hi >= 0.0) || !std::isfinite(t_hi)) return fail("the time range [0, t_hi] needs a finite t_hi >= 0");
  std::vector<Interval> vars;
  vars.reserve(x.size() + 1);
  vars.push_back({0.0, t_hi});
  vars.insert(vars.end(), x.begin(), x.end());
  std::string w;
  std::optional<Interval> e;
  try {
    e = expr::evaluate_interval(tree_of(d, "the disturbance d", n), vars, &w);
  } catch (const std::invalid_argument& ex) {
    return fail(ex.what());
  }
  if (!e) return fail("the disturbance d = '" + d.text() + "' has no finite enclosure on " + box_description(x, t_hi) + ": " + w);
  return expr::IntervalScalar(*e);
}

std::optional<BoxRates> affine_box_rates(const std::vector<FlowRow>& rows, const Expression& d, const Expression& a,
                                         const Expression& b, const Expression* ref_n,
                                         const std::vector<Interval>& x, double t_hi, double u_max,
                                         std::string* why) {
  auto fail = [&](const std::string& w) -> std::optional<BoxRates> {
    if (why) *why = w;
    return std::nullopt;
  };
  const int n = static_cast<int>(rows.size());
  if (static_cast<int>(x.size()) != n)
    return fail("the box has " + std::to_string(x.size()) + " rows for " + std::to_string(n) + " states");
  if (!(u_max >= 0.0) || !std::isfinite(u_max)) return fail("u_max must be a finite number >= 0");
  if (!(t_hi >= 0.0) || !std::isfinite(t_hi)) return fail("the time range [0, t_hi] needs a finite t_hi >= 0");
  std::vector<Interval> vars;
  vars.push_back({0.0, t_hi});
  vars.insert(vars.end(), x.begin(), x.end());
  vars.push_back({-u_max, u_max});
  BoxRates out;
  try {
    for (int j = 0; j < n; ++j) {
      const FlowRow& r = rows[static_cast<std::size_t>(j)];
      const std::string what = "the flow's " + tree_build::state_name(j + 1) + "'";
      std::string w;
      const std::optional<Interval> e = expr::evaluate_interval(affine(n, r.drift, r.next_state, r.input, d, what), vars, &w);
      if (!e) return fail(what + " has no finite enclosure on " + box_text(vars) + ": " + w);
      out.dx.push_back(*e);
    }
    Tree last = affine(n, &a, 0, &b, d, "the chain's last rate");
    if (ref_n) {
      const int root = static_cast<int>(last.nodes.size()) - 1;
      const int r = append(last, tree_of(*ref_n, "r^(n)", n));
      binary(last, Op::sub, root, r);
    }
    std::string w;
    const std::optional<Interval> e = expr::evaluate_interval(last, vars, &w);
    if (!e) return fail("the chain's last rate has no finite enclosure on " + box_text(vars) + ": " + w);
    out.last_rate = *e;
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  }
  return out;
}

}  // namespace uchosma
