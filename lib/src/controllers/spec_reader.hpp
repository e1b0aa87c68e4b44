#pragma once
// Internal helper of the controller factories: reads named parameters from a ControllerSpec,
// validating length, finiteness and range, and rejects keys nobody asked for. Every error is a
// ControllerSpecError naming the key.
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "uchosma/controllers/registry.hpp"

namespace uchosma::detail {

class SpecReader {
 public:
  SpecReader(const ControllerSpec& spec, int n) : spec_(spec), n_(n) {}

  bool has(const std::string& key) const { return spec_.params.count(key) != 0; }

  /// A vector of exactly `len` finite entries.
  std::vector<double> vector(const std::string& key, std::size_t len) {
    used_.insert(key);
    auto it = spec_.params.find(key);
    if (it == spec_.params.end()) throw ControllerSpecError(key, "missing required parameter");
    const auto& v = it->second;
    if (v.size() != len) {
      std::ostringstream os;
      os << "expected " << len << " value" << (len == 1 ? "" : "s") << ", got " << v.size();
      throw ControllerSpecError(key, os.str());
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i])) {
        std::ostringstream os;
        os << "entry " << i + 1 << " = " << v[i] << " is not finite";
        throw ControllerSpecError(key, os.str(), i);
      }
    }
    return v;
  }
  std::vector<double> vector_positive(const std::string& key, std::size_t len) {
    auto v = vector(key, len);
    for (std::size_t i = 0; i < v.size(); ++i) require(key, i, v[i] > 0.0, v[i], "must be > 0");
    return v;
  }
  std::vector<double> vector_nonnegative(const std::string& key, std::size_t len) {
    auto v = vector(key, len);
    for (std::size_t i = 0; i < v.size(); ++i) require(key, i, v[i] >= 0.0, v[i], "must be >= 0");
    return v;
  }
  double scalar(const std::string& key) { return vector(key, 1)[0]; }
  double scalar_or(const std::string& key, double fallback) {
    return has(key) ? scalar(key) : fallback;
  }
  double scalar_positive(const std::string& key) { return vector_positive(key, 1)[0]; }

  static void require(const std::string& key, std::size_t i, bool ok, double v, const char* rule) {
    if (ok) return;
    std::ostringstream os;
    os << "entry " << i + 1 << " = " << v << " " << rule;
    throw ControllerSpecError(key, os.str(), i);
  }

  /// Unknown keys (never read) are errors; so are a variant or φ2 form for kinds without them.
  void finish(bool accepts_variant = false, bool accepts_phi2 = false) const {
    for (const auto& [key, value] : spec_.params) {
      (void)value;
      if (!used_.count(key))
        throw ControllerSpecError(key, "unknown parameter for controller kind '" + spec_.kind + "'");
    }
    if (!accepts_variant && !spec_.variant.empty())
      throw ControllerSpecError("variant", "controller kind '" + spec_.kind +
                                               "' has no variants (got '" + spec_.variant + "')");
    if (!accepts_phi2 && !spec_.phi2.empty())
      throw ControllerSpecError("phi2", "controller kind '" + spec_.kind +
                                            "' has no phi2 option (got '" + spec_.phi2 + "')");
  }

  /// Throws unless min_order <= n <= max_order (max_order < 0: unbounded).
  void require_order(int min_order, int max_order) const {
    if (n_ < min_order || (max_order >= 0 && n_ > max_order)) {
      std::ostringstream os;
      os << "controller kind '" << spec_.kind << "' supports orders " << min_order << ".."
         << (max_order < 0 ? std::string("any") : std::to_string(max_order)) << ", not n = " << n_;
      throw ControllerSpecError("", os.str());
    }
  }

  int n() const { return n_; }
  const ControllerSpec& spec() const { return spec_; }

 private:
  const ControllerSpec& spec_;
  int n_;
  std::set<std::string> used_;
};

/// "(a, b, c)" with 4 significant digits, for describe().
inline std::string format_vector(const std::vector<double>& v) {
  std::ostringstream os;
  os.precision(4);
  os << "(";
  for (std::size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
  os << ")";
  return os.str();
}
inline std::string format_number(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

}  // namespace uchosma::detail
