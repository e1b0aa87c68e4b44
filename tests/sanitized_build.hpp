#pragma once
// Whether this test binary is instrumented by AddressSanitizer (scripts/sanitize, README.md
// "Reliability"), under which simulations run 10–100× slower. Long engine-agreement studies then
// run a shorter horizon from fewer starts: the same code paths and the same assertions, fewer
// steps. The Release suite runs them in full.
namespace uchosma::testing {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitizedBuild = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitizedBuild = true;
#else
inline constexpr bool kSanitizedBuild = false;
#endif
#else
inline constexpr bool kSanitizedBuild = false;
#endif

/// `full` in the Release suite, `light` under the sanitizers.
template <class T>
constexpr T full_or_light(T full, T light) {
  return kSanitizedBuild ? light : full;
}

}  // namespace uchosma::testing
