// Whether the test binary is built with AddressSanitizer (scripts/test-sanitize, the CMake option
// ECAIF_SANITIZE), and the skip of the tests that replay whole batches there.

#pragma once

#include <gtest/gtest.h>

namespace ecaif::testing_support {

// True in a build instrumented by AddressSanitizer (GCC's __SANITIZE_ADDRESS__, clang's
// __has_feature(address_sanitizer)); false in the Release and Debug builds.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

}  // namespace ecaif::testing_support

// Skips the calling test in a sanitizer build. For the tests that replay whole batches or suites
// only to compare their files (a minute or more each under ASan): the code they run is run under
// the sanitizers by shorter tests, and the Release build's ctest (scripts/test) runs them all.
// docs/reliability.md, "Sanitizers", lists them.
#define ECAIF_SKIP_UNDER_SANITIZERS()                                                      \
  if (::ecaif::testing_support::kSanitized)                                                \
  GTEST_SKIP() << "a whole-batch replay: run by the Release build's ctest, not under the " \
                  "sanitizers"
