// Non-virtual and default parts of the Plant interface (lib/include/uchosma/plants/plant.hpp).
#include "uchosma/plants/plant.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace uchosma {

int Plant::chain_dim() const {
  int n = 0;
  for (const LoopInfo& loop : loops()) n += loop.order;
  return n;
}

std::vector<std::string> Plant::state_names() const {
  std::vector<std::string> names;
  for (int i = 1; i <= state_dim(); ++i) {
    std::string name = "x";  // not "x" + to_string(i): g++ 12 -Wrestrict false positive
    name += std::to_string(i);
    names.push_back(std::move(name));
  }
  return names;
}

std::string Plant::singular_where(const std::string& what, double value, double t, const double* x) const {
  if (value != 0.0) return {};  // a NaN coefficient is a non-finite value (diverged), not a zero
  std::ostringstream s;
  s.precision(6);
  s << "singular input map, " << what << " = " << value << " at t = " << t << ", (";
  const std::vector<std::string> names = state_names();
  for (std::size_t i = 0; i < names.size(); ++i) s << (i ? ", " : "") << names[i] << " = " << x[i];
  s << ")";
  return s.str();
}

// F_l = e_{n_l}' − v_l along the true flow when the actuator applies actuator_from_chain(v).
// Not in the simulation hot path (verification, Δ sampling), so plain vectors are fine.
void Plant::lumped_disturbance(double t, const double* x, const double* v, double* F) const {
  std::vector<double> u(static_cast<std::size_t>(input_dim()));
  std::vector<double> dx(static_cast<std::size_t>(state_dim()));
  std::vector<double> de(static_cast<std::size_t>(chain_dim()));
  actuator_from_chain(t, x, v, u.data());
  rhs(t, x, u.data(), dx.data());
  chain_rate(t, x, dx.data(), de.data());
  int offset = 0, l = 0;
  for (const LoopInfo& loop : loops()) {
    offset += loop.order;
    F[l] = de[static_cast<std::size_t>(offset - 1)] - v[l];
    ++l;
  }
}

std::optional<double> Plant::chain_rate_bound(int /*loop*/, double /*u_max*/, double /*horizon*/) const {
  return std::nullopt;
}

std::optional<BoxRates> Plant::box_rates(int /*loop*/, const std::vector<expr::Interval>& /*x*/, double /*t_hi*/,
                                         double /*u_max*/, std::string* why) const {
  if (why)
    *why = "plant '" + std::string(kind()) +
           "' has no interval form of its equations (Plant::box_rates)";
  return std::nullopt;
}

double sampled_sup_abs(const std::function<double(double)>& f, double horizon) {
  constexpr int kSamples = 20001;
  double sup = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const double v = std::abs(f(horizon * i / (kSamples - 1)));
    if (!std::isfinite(v)) return v;
    sup = std::max(sup, v);
  }
  return sup * (1.0 + 1e-3);
}

}  // namespace uchosma
