#pragma once

// Whether this build runs under AddressSanitizer or ThreadSanitizer. GCC says so with a macro
// (__SANITIZE_ADDRESS__, __SANITIZE_THREAD__), clang with __has_feature: both are asked, so
// that the code that must know (stack sizes, a test that counts page faults) knows under
// either compiler.
#if defined(__has_feature)
#define LANCER_HAS_FEATURE(feature) __has_feature(feature)
#else
#define LANCER_HAS_FEATURE(feature) 0
#endif

namespace lancer {

#if defined(__SANITIZE_ADDRESS__) || LANCER_HAS_FEATURE(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif

#if defined(__SANITIZE_THREAD__) || LANCER_HAS_FEATURE(thread_sanitizer)
inline constexpr bool kThreadSanitizer = true;
#else
inline constexpr bool kThreadSanitizer = false;
#endif

}  // namespace lancer
