#pragma once
// Command-line parsing shared by the uchosma programs (uchosma-verify, uchosma-sim, uchosma-tune).
// Header-only; needs CLI11, which only the programs link.
#include <CLI/CLI.hpp>

#include <optional>

namespace uchosma::cli {

/// Parses argv into `app`. Returns nullopt when the program should go on; otherwise the exit
/// code: 0 after printing --help, `bad_input` after printing CLI11's message for a parse error.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, int bad_input) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return bad_input;
  }
  return std::nullopt;
}

}  // namespace uchosma::cli
