#pragma once
// Exit codes of uchosma-verify (README.md "Exit codes").
namespace uchosma::verifier {
inline constexpr int kExitVerified = 0;      ///< every condition holds, no bound violated in tests
inline constexpr int kExitViolated = 1;      ///< a condition fails or a bound was violated
inline constexpr int kExitBadInput = 2;      ///< unreadable problem/gains file, invalid option
inline constexpr int kExitInconclusive = 3;  ///< e.g. not settled within the horizon
}  // namespace uchosma::verifier
