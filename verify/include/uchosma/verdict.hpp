#pragma once
// The verdict of a full verification (README.md "Verifying by simulation"); the programs map it
// to their exit codes, the library never does.
#include <optional>
#include <string_view>

namespace uchosma {

enum class Verdict {
  verified,      ///< every covered condition holds and no bound was violated in the tests
  violated,      ///< an analytic condition fails, or Lemma 1's T_max was exceeded
  inconclusive,  ///< a case did not settle, the run was stopped, or no result covers the law
};

/// "verified", "violated", "inconclusive": the words of report.json and the terminal.
std::string_view to_string(Verdict v);
/// The inverse of to_string; nullopt for any other word.
std::optional<Verdict> verdict_from_string(std::string_view s);

}  // namespace uchosma
