// `chain` plant (lib/include/uchosma/plants/chain.hpp).
#include "uchosma/plants/chain.hpp"

#include <cmath>
#include <iostream>
#include <limits>
#include <mutex>
#include <set>
#include <stdexcept>

#include "plants/box_rates.hpp"
#include "uchosma/expr/codegen.hpp"

namespace uchosma {

struct ChainPlant::Compiled {
  std::once_flag once;
  expr::ChainOutcome outcome;
};

ChainPlant::ChainPlant(int order, Expression f, Expression g, Expression d,
                       std::vector<Expression> reference)
    : n_(order), f_(std::move(f)), g_(std::move(g)), d_(std::move(d)),
      reference_(std::move(reference)), compiled_(std::make_shared<Compiled>()) {
  if (n_ < 1) throw std::invalid_argument("chain: order must be >= 1");
  for (const Expression* e : {&f_, &g_, &d_})
    if (e->n_states() != n_ && e->n_states() != 0)
      throw std::invalid_argument("chain: expression '" + e->text() + "' is over " +
                                  std::to_string(e->n_states()) + " states, expected " +
                                  std::to_string(n_));
  if (!reference_.empty()) {
    if (static_cast<int>(reference_.size()) != n_ + 1)
      throw std::invalid_argument("chain: reference needs " + std::to_string(n_ + 1) +
                                  " expressions [r, r', ..., r^(n)], got " +
                                  std::to_string(reference_.size()));
    for (const Expression& r : reference_)
      if (r.depends_on_state())
        throw std::invalid_argument("chain: reference '" + r.text() + "' must depend on t only");
  }
  rate_ = LumpedRateSlot::of(f_, g_, d_, n_);  // F = f + g d
  if (rate_.form) {  // x' = (x2, ..., xn, f) + (0, ..., 0, g) (u + d)
    auto flow = std::make_shared<LumpedRateFlow>();
    for (int i = 0; i < n_; ++i) {
      std::string next = "x";  // (not "x" + std::to_string: GCC 12's -Wrestrict false positive)
      next += std::to_string(i + 2);
      flow->drift.push_back(i + 1 < n_ ? Expression(next, n_) : f_);
      flow->input.push_back(i + 1 < n_ ? Expression("0", n_) : g_);
    }
    flow->d = d_;
    rate_.flow = std::move(flow);
  }
}

void ChainPlant::state_from_chain(double t, const double* e, double* x) const {
  for (int i = 0; i < n_; ++i) x[i] = e[i] + ref(i, t);
}

void ChainPlant::chain_from_state(double t, const double* x, double* e) const {
  double tt[65];
  time_terms(t, tt, n_);
  ChainEquations::chain(n_, tt, x, e);
}

void ChainPlant::actuator_from_chain(double t, const double* x, const double* v, double* u) const {
  u[0] = ChainEquations::actuator(g_(t, x), v[0], ref(n_, t));
}

std::string ChainPlant::singular_input_map(double t, const double* x) const { return singular_where("g", g_(t, x), t, x); }

void ChainPlant::rhs(double t, const double* x, const double* u, double* dx) const {
  ChainEquations::rhs(n_, ChainEquations::Local<double>{f_(t, x), g_(t, x), d_(t, x)}, x, u, dx);
}

void ChainPlant::chain_rate(double t, const double* /*x*/, const double* dx, double* de) const {
  double tt[66];
  time_terms(t, tt, n_ + 1);
  ChainEquations::chain_rate(n_, tt, dx, de);
}

void ChainPlant::time_terms(double t, double* tt, int count) const {
  for (int k = 0; k < count; ++k) tt[k] = ref(k, t);
}

void ChainPlant::lumped_disturbance(double t, const double* x, const double* /*v*/,
                                    double* F) const {
  F[0] = f_(t, x) + g_(t, x) * d_(t, x);
}

std::vector<const Expression*> ChainPlant::time_expressions() const {
  std::vector<const Expression*> out{&f_, &g_, &d_};
  for (const Expression& r : reference_) out.push_back(&r);
  return out;
}

LanePlant ChainPlant::lane_plant() const {
  LanePlant l;
  if (n_ < kMinLaneChainOrder || n_ > kMaxLaneChainOrder) return l;
  Compiled& c = *compiled_;
  std::call_once(c.once, [&] {
    c.outcome = expr::compile_chain(n_, f_, g_, d_);
    if (c.outcome.ok || !expr::compilation_enabled()) return;
    static std::mutex m;  // one notice per reason and process
    static std::set<std::string> told;
    std::lock_guard<std::mutex> lock(m);
    if (told.insert(c.outcome.why).second)
      std::cerr << "uchosma: chain plant expressions run through muparser on the scalar engine ("
                << c.outcome.why << ")\n";
  });
  if (!c.outcome.ok) return l;
  l.kind = LanePlant::Kind::chain;
  l.chain.fn = c.outcome.fn;
  l.chain_order = n_;
  for (const Expression& r : reference_) l.time_terms.push_back(&r);
  return l;
}

std::optional<double> ChainPlant::chain_rate_bound(int /*loop*/, double u_max, double horizon) const {
  if (!rate_independent_of_state()) return std::nullopt;
  const double f = sampled_sup_abs([&](double t) { return f_.at_time(t); }, horizon);
  const double g = sampled_sup_abs([&](double t) { return g_.at_time(t); }, horizon);
  const double d = sampled_sup_abs([&](double t) { return d_.at_time(t); }, horizon);
  const double r = sampled_sup_abs([&](double t) { return ref(n_, t); }, horizon);
  const double A = f + g * (u_max + d) + r;
  if (!std::isfinite(A)) return std::nullopt;
  return A;
}

std::optional<BoxRates> ChainPlant::box_rates(int /*loop*/, const std::vector<expr::Interval>& x, double t_hi,
                                              double u_max, std::string* why) const {
  std::vector<FlowRow> rows(static_cast<std::size_t>(n_));
  for (int j = 0; j + 1 < n_; ++j) rows[static_cast<std::size_t>(j)].next_state = j + 2;  // x_j' = x_{j+1}
  rows.back() = FlowRow{&f_, 0, &g_};
  return affine_box_rates(rows, d_, f_, g_, reference_.empty() ? nullptr : &reference_.back(), x, t_hi, u_max, why);
}

std::string ChainPlant::describe() const {
  std::string s = "chain of order " + std::to_string(n_) + ": x" + std::to_string(n_) +
                  "' = f + g (u + d), f = " + f_.text() + ", g = " + g_.text() +
                  ", d = " + d_.text();
  if (has_reference()) {
    s += "; reference r = [";
    for (std::size_t i = 0; i < reference_.size(); ++i)
      s += (i ? ", " : "") + reference_[i].text();
    s += "], e = x - (r, ..., r^(n-1))";
  }
  s += "; actuator u = g^-1 (v" + std::string(has_reference() ? " + r^(n)" : "") +
       "); lumped disturbance F = f + g d";
  return s;
}

}  // namespace uchosma
