// GoogleTest matchers for absl::Status / absl::StatusOr (Debian's abseil ships
// none):
//   EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("range")));
//   EXPECT_OK(status_or);  ASSERT_OK_AND_ASSIGN(auto value, MakeIt());
#ifndef RELAYPLAN_TESTS_TESTING_STATUS_MATCHERS_H_
#define RELAYPLAN_TESTS_TESTING_STATUS_MATCHERS_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/common/status_macros.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace relayplan::testing {

inline const absl::Status& GetStatus(const absl::Status& status) { return status; }
template <typename T>
const absl::Status& GetStatus(const absl::StatusOr<T>& status_or) {
  return status_or.status();
}

MATCHER_P2(StatusIs, code, message_matcher,
           std::string("has code ") + absl::StatusCodeToString(code)) {
  const absl::Status& status = GetStatus(arg);
  if (status.code() != code) {
    *result_listener << "code is " << absl::StatusCodeToString(status.code()) << ": "
                     << status.message();
    return false;
  }
  return ::testing::ExplainMatchResult(message_matcher, std::string(status.message()),
                                       result_listener);
}

MATCHER(IsOk, "is OK") {
  const absl::Status& status = GetStatus(arg);
  if (!status.ok()) *result_listener << status.ToString();
  return status.ok();
}

}  // namespace relayplan::testing

#define EXPECT_OK(expr) EXPECT_THAT((expr), ::relayplan::testing::IsOk())
#define ASSERT_OK(expr) ASSERT_THAT((expr), ::relayplan::testing::IsOk())
#define RELAYPLAN_ASSERT_OK_AND_ASSIGN_IMPL(statusor, lhs, expr) \
  auto statusor = (expr);                                        \
  ASSERT_OK(statusor);                                           \
  lhs = std::move(statusor).value()
#define ASSERT_OK_AND_ASSIGN(lhs, expr) \
  RELAYPLAN_ASSERT_OK_AND_ASSIGN_IMPL(RELAYPLAN_STATUS_CONCAT(relayplan_test_statusor_, __LINE__), lhs, expr)

#endif  // RELAYPLAN_TESTS_TESTING_STATUS_MATCHERS_H_
