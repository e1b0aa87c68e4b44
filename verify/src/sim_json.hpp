#pragma once
// SimResult → report.json pieces shared by the verifier's and the comparison's objects
// (README.md "report.json"): a time the run may lack is a number or null.
#include <nlohmann/json.hpp>

#include <optional>

#include "uchosma/sim/result.hpp"

namespace uchosma::verifier {

/// The number, or null when empty.
inline nlohmann::json value_or_null(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

/// settling_time: t_s, or null when the run did not settle.
inline nlohmann::json settling_json(const SimResult& r) { return value_or_null(r.settling_time); }

/// entered_at: the last entry into the ε-ball of a run that did not settle in time, or null.
inline nlohmann::json entered_json(const SimResult& r) { return value_or_null(r.entered_at); }

}  // namespace uchosma::verifier
