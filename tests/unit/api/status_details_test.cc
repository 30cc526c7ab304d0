#include "proto/status_details.h"

#include <memory>

#include "gtest/gtest.h"

namespace relayplan {
namespace {

TEST(StatusDetailsTest, WireRoundTripKeepsDetails) {
  absl::Status status = ErrorWithInfo(absl::StatusCode::kResourceExhausted, "busy", error_reason::kOverloaded,
                                      {{"max_concurrent_solves", "2"}});
  AttachRetryInfo(status, std::chrono::milliseconds(1250));
  const google::rpc::Status wire = ToRpcStatus(status);
  EXPECT_EQ(wire.code(), static_cast<int>(absl::StatusCode::kResourceExhausted));
  EXPECT_EQ(wire.message(), "busy");
  EXPECT_EQ(wire.details_size(), 2);
  const auto info = FindDetail<google::rpc::ErrorInfo>(wire);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->reason(), "OVERLOADED");
  EXPECT_EQ(info->domain(), "relayplan.dev");
  EXPECT_EQ(info->metadata().at("max_concurrent_solves"), "2");
  const auto retry = FindDetail<google::rpc::RetryInfo>(wire);
  ASSERT_TRUE(retry.has_value());
  EXPECT_EQ(retry->retry_delay().seconds(), 1);
  EXPECT_EQ(retry->retry_delay().nanos(), 250000000);

  const auto parsed = ParseRpcStatus(wire.SerializeAsString());
  ASSERT_TRUE(parsed.has_value());
  const absl::Status back = FromRpcStatus(*parsed);
  EXPECT_EQ(back.code(), absl::StatusCode::kResourceExhausted);
  ASSERT_TRUE(GetDetail<google::rpc::RetryInfo>(back).has_value());
}

TEST(StatusDetailsTest, DefaultErrorInfoNamesTheCode) {
  const google::rpc::Status wire = ToRpcStatus(absl::DeadlineExceededError("late"));
  const auto info = FindDetail<google::rpc::ErrorInfo>(wire);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->reason(), "DEADLINE_EXCEEDED");
  EXPECT_EQ(wire.details_size(), 1);
}

TEST(StatusDetailsTest, DetailsAreSortedByTypeUrlWhateverTheStatusAddress) {
  // absl::Status visits payloads in an order that depends on the object's address; ToRpcStatus must not.
  for (int copy = 0; copy < 32; ++copy) {
    auto status = std::make_unique<absl::Status>(absl::StatusCode::kResourceExhausted, "busy");
    AttachRetryInfo(*status, std::chrono::milliseconds(10));
    google::rpc::BadRequest bad_request;
    bad_request.add_field_violations()->set_field("goals");
    AttachDetail(*status, bad_request);
    const google::rpc::Status wire = ToRpcStatus(*status);
    ASSERT_EQ(wire.details_size(), 3);
    EXPECT_EQ(wire.details(0).type_url(), "type.googleapis.com/google.rpc.BadRequest");
    EXPECT_EQ(wire.details(1).type_url(), "type.googleapis.com/google.rpc.ErrorInfo");
    EXPECT_EQ(wire.details(2).type_url(), "type.googleapis.com/google.rpc.RetryInfo");
  }
}

TEST(StatusDetailsTest, OkCarriesNothing) {
  absl::Status ok;
  AttachRetryInfo(ok, std::chrono::milliseconds(5));
  EXPECT_TRUE(ok.ok());
  EXPECT_EQ(ToRpcStatus(ok).details_size(), 0);
}

}  // namespace
}  // namespace relayplan
