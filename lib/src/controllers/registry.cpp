// The registry of controller laws: one table of entries, each defined beside its law (kinds.hpp),
// with its keys, orders, factory and an example spec per supported order (contract tests
// instantiate every entry × order).
#include "uchosma/controllers/registry.hpp"

#include <cmath>

#include "controllers/kinds.hpp"

namespace uchosma {

std::vector<double> detail::binomial_coefficients(int n, double r) {
  std::vector<double> a(static_cast<std::size_t>(n));
  for (int i = 1; i <= n; ++i) {
    double c = 1.0;  // C(n, i−1)
    for (int j = 0; j < i - 1; ++j) c = c * (n - j) / (j + 1);
    a[static_cast<std::size_t>(i - 1)] = c * std::pow(r, n - i + 1);
  }
  return a;
}

namespace {

/// The table of laws, in the order of --help and the docs.
std::vector<ControllerKindInfo> build_registry() {
  std::vector<ControllerKindInfo> r = {
      uchosma_kind(),
      uniform_sta_kind(),
      sta_kind(),
      bhat_bernstein_kind(),
      twisting_kind(),
      quasi_continuous_kind(),
      nested_hosm_kind(),
      ctsmc_kind(),
      hostc_kind(),
      linear_kind(),
  };

  // Every factory rejects orders outside the declared range with a ControllerSpecError.
  for (auto& k : r) {
    auto inner = k.make;
    const int lo = k.min_order, hi = k.max_order;
    const std::string name = k.kind;
    k.make = [inner, lo, hi, name](const ControllerSpec& s, int n) -> std::unique_ptr<Controller> {
      if (n < lo || (hi >= 0 && n > hi))
        throw ControllerSpecError("", "controller kind '" + name + "' supports orders " + std::to_string(lo) +
                                          ".." + (hi < 0 ? std::string("any") : std::to_string(hi)) +
                                          ", not n = " + std::to_string(n));
      return inner(s, n);
    };
  }
  return r;
}

}  // namespace

const std::vector<ControllerKindInfo>& controller_registry() {
  static const std::vector<ControllerKindInfo> registry = build_registry();
  return registry;
}

const ControllerKindInfo* find_controller_kind(const std::string& kind) {
  for (const auto& k : controller_registry())
    if (k.kind == kind) return &k;
  return nullptr;
}

std::unique_ptr<Controller> make_controller(const ControllerSpec& spec, int n) {
  const ControllerKindInfo* k = find_controller_kind(spec.kind);
  if (!k) {
    std::string known;
    for (const auto& e : controller_registry()) known += (known.empty() ? "" : ", ") + e.kind;
    throw ControllerSpecError("kind", "unknown controller kind '" + spec.kind + "' (known: " + known + ")");
  }
  return k->make(spec, n);
}

}  // namespace uchosma
