#pragma once
// Registry of controller laws by name, used by problem files, gains files and the contract tests
// (a law is tested the moment it is registered: tests/controllers/contract_test.cpp).
//
// A law is configured from a ControllerSpec: a kind, an optional variant and named numeric
// parameters (scalars are vectors of length 1). Each registered kind lists the keys it accepts;
// anything else is an error naming the key.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "uchosma/controllers/controller.hpp"

namespace uchosma {

struct ControllerSpec {
  std::string kind = "uchosma";
  std::string variant;                               ///< "" = the kind's default
  std::string phi2;                                  ///< "" = corrected (uchosma, sta kinds)
  std::map<std::string, std::vector<double>> params;  ///< e.g. {"k", {5, 6}}, {"alpha", {0.5}}
  bool operator==(const ControllerSpec&) const = default;
};

/// Thrown by a factory for a spec it cannot build; `key` names the parameter ("" if none) and
/// `index` the entry of that vector the reason is about (0-based; the message counts from 1).
class ControllerSpecError : public std::invalid_argument {
 public:
  ControllerSpecError(std::string key, const std::string& reason, std::optional<std::size_t> index = std::nullopt)
      : std::invalid_argument(key.empty() ? reason : key + ": " + reason), key_(std::move(key)), index_(index) {}
  const std::string& key() const { return key_; }
  const std::optional<std::size_t>& index() const { return index_; }

 private:
  std::string key_;
  std::optional<std::size_t> index_;
};

struct ControllerParameterInfo {
  std::string key;
  std::string meaning;   ///< one line, for problems/README.md and --help
  bool required = false;
};

struct ControllerKindInfo {
  std::string kind;
  std::string description;   ///< the law in one line with its source
  std::vector<std::string> variants;  ///< allowed variants (first is the default); may be empty
  std::vector<ControllerParameterInfo> parameters;
  /// Builds the law for a loop of order n. Throws ControllerSpecError.
  std::function<std::unique_ptr<Controller>(const ControllerSpec&, int n)> make;
  /// Orders this law supports: min_order..max_order (max_order < 0: unbounded).
  int min_order = 1;
  int max_order = -1;
  /// A valid example spec for order n (for contract tests and docs); empty kind if n unsupported.
  std::function<ControllerSpec(int n)> example;
  /// A valid example spec of a variant that needs keys `example` lacks (uchosma's fixed_time:
  /// k_inf, beta), for order n; empty kind when that variant needs none (then `example` with the
  /// variant set is one). May be empty.
  std::function<ControllerSpec(int n, const std::string& variant)> variant_example;
};

/// All registered laws, in a fixed order.
const std::vector<ControllerKindInfo>& controller_registry();
/// The entry for `kind`, or nullptr.
const ControllerKindInfo* find_controller_kind(const std::string& kind);
/// Builds a controller; throws ControllerSpecError for an unknown kind, key, variant, a
/// wrong-length vector or an invalid value.
std::unique_ptr<Controller> make_controller(const ControllerSpec& spec, int n);

}  // namespace uchosma
