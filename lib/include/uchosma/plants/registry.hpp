#pragma once
// Registry of plant kinds ("chain", "state_space", "robot_arm", "car", "helicopter"), used by problem files and
// the contract tests. A plant is configured from a PlantSpec: the [plant] table's keys (numbers,
// strings, lists), the [disturbance] expression and the optional [reference]. Each kind lists the
// keys it accepts; anything else is a PlantSpecError naming the key.
// The keys, defaults and validity rules of every kind are listed in lib/src/plants/KEYS.md.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "uchosma/plants/plant.hpp"

namespace uchosma {

/// A value in the [plant] table: a number, a string (expression or name), a list of numbers or
/// a list of strings (names or expressions, `state_space`).
using PlantValue = std::variant<double, std::string, std::vector<double>, std::vector<std::string>>;

struct PlantSpec {
  std::string kind = "chain";
  std::map<std::string, PlantValue> params;  ///< [plant] keys other than kind
  std::string disturbance = "0";             ///< [disturbance] d, an expression in t and x
  std::vector<std::string> reference;        ///< [reference] r = [r, r', ..., r^(n)] or empty
};

class PlantSpecError : public std::invalid_argument {
 public:
  /// `section` is "plant", "disturbance" or "reference"; `key` the key within it; `index` the
  /// entry of that list the reason is about (0-based; the message counts from 1).
  PlantSpecError(std::string section, std::string key, const std::string& reason,
                 std::optional<std::size_t> index = std::nullopt)
      : std::invalid_argument(section + "." + key + ": " + reason),
        section_(std::move(section)),
        key_(std::move(key)),
        index_(index) {}
  const std::string& section() const { return section_; }
  const std::string& key() const { return key_; }
  const std::optional<std::size_t>& index() const { return index_; }

 private:
  std::string section_, key_;
  std::optional<std::size_t> index_;
};

struct PlantParameterInfo {
  std::string key;
  std::string meaning;
  bool required = false;
};

struct PlantKindInfo {
  std::string kind;
  std::string description;
  std::vector<PlantParameterInfo> parameters;
  std::function<std::shared_ptr<const Plant>(const PlantSpec&)> make;  ///< throws PlantSpecError
  std::function<PlantSpec()> example;  ///< a valid spec (contract tests, docs)
};

const std::vector<PlantKindInfo>& plant_registry();
const PlantKindInfo* find_plant_kind(const std::string& kind);
std::shared_ptr<const Plant> make_plant(const PlantSpec& spec);

}  // namespace uchosma
