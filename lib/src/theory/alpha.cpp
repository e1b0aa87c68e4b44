// α recursion of eq. (13) and its closed form (docs/theory.md §2).
#include "uchosma/theory/alpha.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace uchosma {
namespace {

void validate(int n, double alpha, const char* who) {
  if (n < 1) {
    std::ostringstream os;
    os << who << ": order n = " << n << " must be at least 1";
    throw std::invalid_argument(os.str());
  }
  if (!(alpha > 0.0 && alpha < 1.0)) {  // also rejects NaN
    std::ostringstream os;
    os << who << ": alpha = " << alpha << " must lie in the open interval (0, 1)";
    throw std::invalid_argument(os.str());
  }
}

}  // namespace

std::vector<double> alpha_recursion(int n, double alpha) {
  validate(n, alpha, "alpha_recursion");
  std::vector<double> a(static_cast<std::size_t>(n));
  // a[i] = α_{i+1}; α_{n+1} = 1 seeds the recursion.
  double next = 1.0;           // α_{i+1}
  double cur = alpha;          // α_i
  a[static_cast<std::size_t>(n - 1)] = cur;
  for (int i = n - 1; i >= 1; --i) {
    const double prev = cur * next / (2.0 * next - cur);  // α_{i−1} = α_i α_{i+1} / (2α_{i+1} − α_i)
    a[static_cast<std::size_t>(i - 1)] = prev;
    next = cur;
    cur = prev;
  }
  return a;
}

std::vector<double> alpha_closed_form(int n, double alpha) {
  validate(n, alpha, "alpha_closed_form");
  std::vector<double> a(static_cast<std::size_t>(n));
  for (int i = 1; i <= n; ++i)
    a[static_cast<std::size_t>(i - 1)] = alpha / (1.0 + (n - i) * (1.0 - alpha));
  return a;
}

double alpha_recursion_residual(const std::vector<double>& alphas) {
  if (alphas.empty()) throw std::invalid_argument("alpha_recursion_residual: no exponents given");
  const double last = alphas.back();
  if (!(last > 0.0 && last < 1.0)) return std::numeric_limits<double>::infinity();
  const auto ref = alpha_recursion(static_cast<int>(alphas.size()), last);
  double worst = 0.0;
  for (std::size_t i = 0; i < alphas.size(); ++i) {
    if (!std::isfinite(alphas[i])) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, std::abs(alphas[i] - ref[i]) / ref[i]);
  }
  return worst;
}

}  // namespace uchosma
