#include "core/common/bad_input.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;

TEST(BadInputTest, NamesTheFieldInTheMessageAndCarriesItAsAValue) {
  const absl::Status status = BadInput({"robots", 3, "start"}, "coordinates must be finite numbers");
  EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument, "robots[3].start: coordinates must be finite numbers"));
  ASSERT_TRUE(GetBadInput(status).has_value());
  EXPECT_EQ(*GetBadInput(status), (InputField{"robots", 3, "start"}));

  EXPECT_EQ(InputFieldName({"", -1, "speed_mps"}), "speed_mps");
  EXPECT_EQ(InputFieldName({"goals", -1, ""}), "goals");
  EXPECT_EQ(InputFieldName({"tree.clusters", 2, "chain[1]"}), "tree.clusters[2].chain[1]");
  EXPECT_EQ(InputFieldName({}), "");
  EXPECT_THAT(BadInput({}, "something"), StatusIs(absl::StatusCode::kInvalidArgument, "something"));
  EXPECT_EQ(*GetBadInput(BadInput({"", -1, "speed_mps"}, "x")), (InputField{"", -1, "speed_mps"}));
}

TEST(BadInputTest, OtherStatusesCarryNoField) {
  EXPECT_FALSE(GetBadInput(absl::InvalidArgumentError("robots[3].start: is outside")).has_value());
  EXPECT_FALSE(GetBadInput(absl::OkStatus()).has_value());
  // A field attached to another code is readable, but it is not bad input.
  const absl::Status verdict = WithInputField(absl::FailedPreconditionError("x_mc not linked"), {"clusters", 1, "x_mc"});
  EXPECT_FALSE(GetBadInput(verdict).has_value());
  ASSERT_TRUE(GetInputField(verdict).has_value());
  EXPECT_EQ(*GetInputField(verdict), (InputField{"clusters", 1, "x_mc"}));
  EXPECT_TRUE(WithInputField(absl::OkStatus(), {"a", 0, "b"}).ok());
}

}  // namespace
}  // namespace relayplan
