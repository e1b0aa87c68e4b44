// `chain` plant (lib/include/uchosma/plants/chain.hpp).
#include "uchosma/plants/chain.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace uchosma {

ChainPlant::ChainPlant(int order, Expression f, Expression g, Expression d,
                       std::vector<Expression> reference)
    : n_(order), f_(std::move(f)), g_(std::move(g)), d_(std::move(d)),
      reference_(std::move(reference)) {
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
}

void ChainPlant::state_from_chain(double t, const double* e, double* x) const {
  for (int i = 0; i < n_; ++i) x[i] = e[i] + ref(i, t);
}

void ChainPlant::chain_from_state(double t, const double* x, double* e) const {
  for (int i = 0; i < n_; ++i) e[i] = x[i] - ref(i, t);
}

void ChainPlant::actuator_from_chain(double t, const double* x, const double* v, double* u) const {
  const double g = g_(t, x);
  if (g == 0.0 || !std::isfinite(g)) {
    u[0] = std::numeric_limits<double>::quiet_NaN();  // the simulation reports divergence
    return;
  }
  u[0] = (v[0] + ref(n_, t)) / g;
}

void ChainPlant::rhs(double t, const double* x, const double* u, double* dx) const {
  for (int i = 0; i + 1 < n_; ++i) dx[i] = x[i + 1];
  dx[n_ - 1] = f_(t, x) + g_(t, x) * (u[0] + d_(t, x));
}

void ChainPlant::chain_rate(double t, const double* /*x*/, const double* dx, double* de) const {
  for (int i = 0; i < n_; ++i) de[i] = dx[i] - ref(i + 1, t);
}

void ChainPlant::lumped_disturbance(double t, const double* x, const double* /*v*/,
                                    double* F) const {
  F[0] = f_(t, x) + g_(t, x) * d_(t, x);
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
