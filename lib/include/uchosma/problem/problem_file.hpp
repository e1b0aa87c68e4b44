#pragma once
// Reading problem files (TOML, toml++) and gains files (JSON, the `controller` object of
// `uchosma-verify --json`). Every key is checked: unknown keys, wrong types, missing keys,
// wrong-length vectors and expressions that do not parse are errors (ProblemError, problem.hpp)
// naming the file, line:column, key and reason (problems/README.md). The reader is one producer of
// the types of problem.hpp; a problem built in code goes through complete_problem() instead.
#include <filesystem>
#include <stdexcept>
#include <string>

#include "uchosma/problem/problem.hpp"

namespace uchosma {


/// Reads and validates a problem file; builds the plant and checks the controller specs against
/// the registries. Throws ProblemError.
Problem load_problem(const std::filesystem::path& file);
/// Same from text (`origin` is used as the file name in messages).
Problem parse_problem(const std::string& text, const std::filesystem::path& origin);

/// Reads a gains file: a JSON object in the shape of the `controller` object written by
/// `uchosma-verify --json` (or `{"controller": {...}}`, or `{"controllers": [...]}` for several
/// loops), and replaces the problem's controller(s). Throws ProblemError.
void apply_gains_file(Problem& problem, const std::filesystem::path& file);

}  // namespace uchosma
