#pragma once
// The message the uchosma programs print for an error in their input files, shared by
// uchosma-verify, uchosma-sim and uchosma-tune (each maps it to its exit code 2, "bad input").
// Header-only.
#include <exception>
#include <optional>
#include <string>

#include "uchosma/controllers/registry.hpp"
#include "uchosma/plants/registry.hpp"
#include "uchosma/problem/problem_file.hpp"

namespace uchosma::cli {

/// "PROGRAM: …" for a ProblemError (its message already names file, line, column and key), a
/// ControllerSpecError ("PROGRAM: PROBLEM: controller: …") or a PlantSpecError
/// ("PROGRAM: PROBLEM: …"); nullopt for any other exception, which the program handles itself.
inline std::optional<std::string> input_error_message(const std::exception& e, std::string_view program,
                                                      std::string_view problem) {
  const std::string head = std::string(program) + ": ";
  if (dynamic_cast<const ProblemError*>(&e)) return head + e.what();
  if (dynamic_cast<const ControllerSpecError*>(&e)) return head + std::string(problem) + ": controller: " + e.what();
  if (dynamic_cast<const PlantSpecError*>(&e)) return head + std::string(problem) + ": " + e.what();
  return std::nullopt;
}

}  // namespace uchosma::cli
