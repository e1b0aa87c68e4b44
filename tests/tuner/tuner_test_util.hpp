#pragma once
// Helpers of the tuner tests: problem text with a replaced [tuning] section, the tiny problem.
#include <fstream>
#include <sstream>
#include <string>

#include "uchosma/problem/problem_file.hpp"

namespace uchosma::tuner::testing {

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string tiny_path() { return std::string(UCHOSMA_TESTS_DIR) + "/tuner/tiny.toml"; }

/// tiny.toml with its [tuning] section replaced by `tuning` (which includes the header).
inline std::string tiny_with_tuning(const std::string& tuning) {
  std::string text = read_text(tiny_path());
  return text.substr(0, text.find("[tuning]")) + tuning;
}

inline Problem tiny_problem() { return load_problem(tiny_path()); }

}  // namespace uchosma::tuner::testing
