#pragma once

// Whether this build runs under AddressSanitizer or ThreadSanitizer. GCC says so with a macro
// (__SANITIZE_ADDRESS__, __SANITIZE_THREAD__), clang with __has_feature: both are asked, so
// that the code that must know (stack sizes, a test that counts page faults) knows under
// either compiler.
namespace lancer {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

#if defined(__SANITIZE_THREAD__)
inline constexpr bool kThreadSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
inline constexpr bool kThreadSanitizer = true;
#else
inline constexpr bool kThreadSanitizer = false;
#endif
#else
inline constexpr bool kThreadSanitizer = false;
#endif

}  // namespace lancer
