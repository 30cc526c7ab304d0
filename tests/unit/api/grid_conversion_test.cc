#include "proto/api/grid_conversion.h"

#include <string>

#include "gmock/gmock.h"
#include "google/rpc/error_details.pb.h"
#include "gtest/gtest.h"
#include "proto/status_details.h"
#include "tests/testing/status_matchers.h"

namespace relayplan::api {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::Field;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::UnorderedElementsAre;

relayplan::v1::OccupancyGrid SmallGrid() {
  relayplan::v1::OccupancyGrid grid;
  grid.set_width(3);
  grid.set_height(2);
  grid.set_resolution_m(0.5);
  grid.mutable_origin()->set_x(-1.0);
  grid.mutable_origin()->set_y(2.0);
  grid.set_data(std::string("\x00\x64\xff\x00\x41\x00", 6));
  return grid;
}

std::vector<std::string> Fields(const ViolationCollector& violations) {
  std::vector<std::string> fields;
  for (const auto& violation : violations.violations()) fields.push_back(violation.field);
  return fields;
}

TEST(GridConversionTest, RoundTrip) {
  const relayplan::v1::OccupancyGrid wire = SmallGrid();
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, FromProto(wire));
  EXPECT_EQ(message.width, 3);
  EXPECT_EQ(message.height, 2);
  EXPECT_EQ(message.resolution, 0.5);
  EXPECT_EQ(message.origin, (MapOrigin{-1.0, 2.0, 0.0}));
  EXPECT_EQ(message.data, (std::vector<int8_t>{0, 100, -1, 0, 65, 0}));
  EXPECT_EQ(ToProto(message).SerializeAsString(), wire.SerializeAsString());
}

TEST(GridConversionTest, CollectsEveryViolationWithFieldPaths) {
  relayplan::v1::OccupancyGrid wire = SmallGrid();
  wire.set_resolution_m(-0.1);
  wire.mutable_origin()->set_yaw(std::numeric_limits<double>::infinity());
  wire.set_data(std::string("\x00\x65\x80", 3));  // too short, and 101 and -128
  ViolationCollector violations;
  EXPECT_FALSE(FromProto(wire, "map.grid", violations).has_value());
  EXPECT_THAT(Fields(violations), UnorderedElementsAre("map.grid.resolution_m", "map.grid.origin.yaw",
                                                       "map.grid.data", "map.grid.data[1]", "map.grid.data[2]"));
  const absl::Status status = violations.ToStatus();
  EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("(and 4 more problems)")));
  const auto bad_request = GetDetail<google::rpc::BadRequest>(status);
  ASSERT_TRUE(bad_request.has_value());
  EXPECT_EQ(bad_request->field_violations_size(), 5);
  const auto info = GetDetail<google::rpc::ErrorInfo>(status);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->reason(), "INVALID_ARGUMENT");
  EXPECT_EQ(info->domain(), "relayplan.dev");
}

TEST(GridConversionTest, EmptyAndHugeGrids) {
  relayplan::v1::OccupancyGrid wire;
  wire.set_resolution_m(0.2);
  ViolationCollector violations;
  EXPECT_FALSE(FromProto(wire, "g", violations).has_value());
  EXPECT_THAT(Fields(violations), ElementsAre("g.width", "g.height"));

  wire.set_width(1u << 20);
  wire.set_height(1u << 20);
  ViolationCollector huge;
  EXPECT_FALSE(FromProto(wire, "g", huge).has_value());
  ASSERT_EQ(huge.violations().size(), 1u);
  EXPECT_EQ(huge.violations()[0].field, "g.width");
  EXPECT_THAT(huge.violations()[0].description, HasSubstr("exceeds"));
}

TEST(GridConversionTest, NamesOnlyTheFirstBadBytes) {
  relayplan::v1::OccupancyGrid wire;
  wire.set_width(10);
  wire.set_height(1);
  wire.set_resolution_m(1.0);
  wire.set_data(std::string(10, '\x7f'));
  ViolationCollector violations;
  EXPECT_FALSE(FromProto(wire, "", violations).has_value());
  EXPECT_THAT(Fields(violations), ElementsAre("data[0]", "data[1]", "data[2]", "data"));
  EXPECT_THAT(violations.violations().back().description, HasSubstr("7 more bytes"));
}

TEST(GoalConversionTest, PositionsIdsAndPaths) {
  google::protobuf::RepeatedPtrField<relayplan::v1::Goal> goals;
  auto* a = goals.Add();
  a->set_id("a");
  a->mutable_position()->set_x(1.0);
  a->mutable_position()->set_y(2.0);
  auto* unnamed = goals.Add();
  unnamed->mutable_position()->set_x(3.0);
  ViolationCollector ok;
  auto converted = FromProto(goals, "goals", ok);
  ASSERT_TRUE(converted.has_value());
  ASSERT_EQ(converted->size(), 2u);
  EXPECT_EQ((*converted)[0].id, "a");
  EXPECT_EQ((*converted)[0].position, (Point2{1.0, 2.0}));
  EXPECT_EQ((*converted)[1].id, "1");  // empty id -> index

  auto* duplicate = goals.Add();
  duplicate->set_id("a");
  duplicate->mutable_position()->set_y(std::nan(""));
  goals.Add()->set_id("no-position");
  ViolationCollector violations;
  EXPECT_FALSE(FromProto(goals, "goals", violations).has_value());
  EXPECT_THAT(Fields(violations), ElementsAre("goals[2].id", "goals[2].position.y", "goals[3].position"));
}

TEST(PointConversionTest, RequiredAndFinite) {
  ViolationCollector violations;
  EXPECT_FALSE(FromProto(relayplan::v1::Point2(), false, "base_station", violations).has_value());
  EXPECT_THAT(violations.violations(),
              ElementsAre(AllOf(Field(&FieldViolation::field, "base_station"),
                                Field(&FieldViolation::description, HasSubstr("required")))));
  ViolationCollector none;
  EXPECT_TRUE(FromProto(relayplan::v1::Point2(), true, "p", none).has_value());
  EXPECT_TRUE(none.empty());
  EXPECT_THAT(none.violations(), IsEmpty());
}

}  // namespace
}  // namespace relayplan::api
