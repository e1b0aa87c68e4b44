// Minimum-time lower bounds for short chains of integrators (minimum_time.hpp).
#include "uchosma/theory/minimum_time.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace uchosma {
namespace {

void check(double A, const char* who) {
  if (!(A > 0.0) || !std::isfinite(A))
    throw std::invalid_argument(std::string(who) + ": the rate bound A = " + std::to_string(A) +
                                " must be finite and > 0");
}

}  // namespace

double min_time_to_origin_order2(double e1, double e2, double A) {
  check(A, "min_time_to_origin_order2");
  if (!std::isfinite(e1) || !std::isfinite(e2))
    throw std::invalid_argument("min_time_to_origin_order2: the state must be finite");
  const double s = e1 + e2 * std::abs(e2) / (2.0 * A);
  if (s > 0.0) return (e2 + 2.0 * std::sqrt(A * e1 + 0.5 * e2 * e2)) / A;
  if (s < 0.0) return (-e2 + 2.0 * std::sqrt(-A * e1 + 0.5 * e2 * e2)) / A;
  return std::abs(e2) / A;
}

std::optional<double> min_time_to_box(const std::vector<double>& e, double A, double eps) {
  check(A, "min_time_to_box");
  if (!(eps >= 0.0)) throw std::invalid_argument("min_time_to_box: eps must be >= 0");
  if (e.size() == 1) return std::max(0.0, (std::abs(e[0]) - eps) / A);
  if (e.size() != 2) return std::nullopt;
  const double t_eps = (eps + 2.0 * std::sqrt(A * eps + 0.5 * eps * eps)) / A;
  return std::max(0.0, min_time_to_origin_order2(e[0], e[1], A) - t_eps);
}

}  // namespace uchosma
