#pragma once
// Gains as JSON: the `controller` object written by `uchosma-verify --json` and by the tuner, and
// read back by `--gains FILE` (apply_gains_file in problem_file.hpp; problems/README.md, "Gains
// files"). For kind "uchosma" the shape is
//   {"kind": "uchosma", "variant": "theorem", "n": 2, "alpha": [α_1, ..., α_n],
//    "k": [...], "chi": [...], "eta": [...], "lambda": [λ1, λ2], "mu": [μ1, μ2], "delta0": Δ0}
// (plus "phi2": "as_printed" when the printed φ2 is selected); other kinds write "kind", "variant"
// (when set), "n" and their registry parameters (a length-1 vector as a plain number).
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "uchosma/controllers/registry.hpp"
#include "uchosma/problem/problem.hpp"

namespace uchosma {

/// The JSON object for `spec` on a loop of order n. Throws ControllerSpecError when the spec
/// cannot be built for that order.
nlohmann::json controller_to_json(const ControllerSpec& spec, int n);

/// Reads and validates (through make_controller) a controller object for a loop of order n.
/// Rules: "n", when present, must equal n; an "alpha" list of n exponents becomes α = α_n when it
/// is the recursion of eq. (13) (relative 1e-9), explicit "alphas" otherwise; when both "chi"
/// and "eta" are given they must agree, χ_i = η_i k_i within 1e-9 relative, and η is kept.
/// On failure returns a spec with an empty kind and sets *error to "KEY: REASON" (when error is
/// not null).
ControllerSpec controller_from_json(const nlohmann::json& j, int n, std::string* error);

/// apply_gains_file (problem_file.hpp) on a parsed gains object: the same shapes, checks and
/// messages, `file` naming the origin in them ("" for gains built in code). Throws ProblemError.
void apply_gains(Problem& problem, const nlohmann::json& root, const std::filesystem::path& file);

}  // namespace uchosma
