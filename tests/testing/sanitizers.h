// Whether the tests were compiled for ThreadSanitizer (tests/run.sh --tsan;
// GCC and clang define __SANITIZE_THREAD__ / thread_sanitizer), which runs
// instrumented code 5-15x slower. Suites that plan whole missions shrink
// their work under it (fewer goals, team sizes or maps) and keep every
// threaded path (AUTO's strategies on the pool, the travel table's marches,
// the server's calls), so that the TSan leg runs them all within their
// timeouts.
#ifndef RELAYPLAN_TESTS_TESTING_SANITIZERS_H_
#define RELAYPLAN_TESTS_TESTING_SANITIZERS_H_

namespace relayplan::testing {

#if defined(__SANITIZE_THREAD__)
inline constexpr bool kUnderTsan = true;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
inline constexpr bool kUnderTsan = true;
#else
inline constexpr bool kUnderTsan = false;
#endif
#else
inline constexpr bool kUnderTsan = false;
#endif

// `normal`, or `tsan` under ThreadSanitizer.
template <typename T>
constexpr T UnlessTsan(T normal, T tsan) {
  return kUnderTsan ? tsan : normal;
}

}  // namespace relayplan::testing

#endif  // RELAYPLAN_TESTS_TESTING_SANITIZERS_H_
