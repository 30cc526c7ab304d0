// The service's hardening (issue 15) through a real gRPC server on
// 127.0.0.1, in process so that the test can hold the solve slot and read
// the map cache: admission before work (fault 3), unparsable request bytes
// (fault 4), responses over the message limit (fault 5).
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/planner/pipeline.h"
#include "gmock/gmock.h"
#include "google/rpc/error_details.pb.h"
#include "grpcpp/generic/generic_stub.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "proto/api/grid_conversion.h"
#include "proto/grid_digest.h"
#include "proto/status_details.h"
#include "relayplan/v1/planner_service.grpc.pb.h"
#include "server/concurrency_limiter.h"
#include "server/deployment_planner_service.h"
#include "server/map_cache.h"
#include "server/server_metrics.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr auto kCallTimeout = std::chrono::seconds(20);

// An open 30 x 30 room at 0.5 m with a wall and a door: small requests whose
// plans carry paths of many points.
relayplan::v1::OccupancyGrid Room(int variant = 0) {
  relayplan::v1::OccupancyGrid grid;
  grid.set_width(30);
  grid.set_height(30);
  grid.set_resolution_m(0.5);
  std::string data(30 * 30, '\0');
  for (int y = 0; y < 30; ++y) {
    if (y < 12 || y > 14) data[y * 30 + 15] = static_cast<char>(100);
  }
  data[0] = static_cast<char>(variant % 50);  // a grid of its own per variant
  grid.set_data(data);
  return grid;
}

relayplan::v1::PlanDeploymentRequest RoomPlan(int goals, const relayplan::v1::OccupancyGrid& grid) {
  relayplan::v1::PlanDeploymentRequest request;
  *request.mutable_map()->mutable_grid() = grid;
  request.mutable_base_station()->set_x(1.25);
  request.mutable_base_station()->set_y(1.25);
  for (int i = 0; i < goals; ++i) {
    relayplan::v1::Goal* goal = request.add_goals();
    goal->mutable_position()->set_x(0.25 + 0.5 * ((i * 7) % 30 == 15 ? 16 : (i * 7) % 30));
    goal->mutable_position()->set_y(0.25 + 0.5 * ((i * 11) % 30));
  }
  for (int r = 0; r < 3; ++r) {
    relayplan::v1::Robot* robot = request.add_robots();
    robot->set_id(absl::StrCat("r", r));
    robot->mutable_start_position()->set_x(1.25);
    robot->mutable_start_position()->set_y(1.25);
  }
  request.set_strategy(relayplan::v1::STRATEGY_S1_CLUSTER_DISTANCE);
  request.set_comm_range_m(3.0);
  return request;
}

std::optional<google::rpc::ErrorInfo> ErrorInfoOf(const grpc::Status& status) {
  const auto wire = ParseRpcStatus(status.error_details());
  if (!wire.has_value()) return std::nullopt;
  return FindDetail<google::rpc::ErrorInfo>(*wire);
}

class HardenedServerTest : public ::testing::Test {
 protected:
  void Start(int64_t max_message_bytes = int64_t{64} << 20) {
    map_cache_ = std::make_unique<server::MapCache>(int64_t{16} << 20);
    limiter_ = std::make_unique<server::ConcurrencyLimiter>(1, std::chrono::milliseconds(10));
    PipelineOptions options;
    options.field_cache_bytes = int64_t{64} << 20;
    planner_ = std::make_unique<Pipeline>(options);
    metrics_ = std::make_unique<server::ServerMetrics>();
    service_ = server::MakeDeploymentPlannerService(server::ServiceDependencies{
        server::RequestLimits{}, map_cache_.get(), limiter_.get(), planner_.get(), metrics_.get(), max_message_bytes});
    grpc::ServerBuilder builder;
    int port = 0;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
    builder.RegisterService(service_.get());
    builder.SetMaxReceiveMessageSize(static_cast<int>(max_message_bytes));
    builder.SetMaxSendMessageSize(static_cast<int>(max_message_bytes));
    server_ = builder.BuildAndStart();
    ASSERT_NE(server_, nullptr);
    ASSERT_GT(port, 0);
    grpc::ChannelArguments arguments;
    arguments.SetMaxReceiveMessageSize(64 << 20);
    channel_ = grpc::CreateCustomChannel(absl::StrCat("127.0.0.1:", port), grpc::InsecureChannelCredentials(),
                                         arguments);
    stub_ = relayplan::v1::DeploymentPlanner::NewStub(channel_);
  }

  void TearDown() override {
    if (server_ != nullptr) server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(5));
  }

  std::unique_ptr<grpc::ClientContext> Context() {
    auto context = std::make_unique<grpc::ClientContext>();
    context->set_deadline(std::chrono::system_clock::now() + kCallTimeout);
    return context;
  }

  // Sends raw bytes as the request of `method` (e.g. "PlanDeployment").
  grpc::Status SendBytes(const std::string& method, const std::string& bytes) {
    grpc::GenericStub generic(channel_);
    grpc::CompletionQueue queue;
    auto context = Context();
    const grpc::Slice slice(bytes);
    const grpc::ByteBuffer request(&slice, 1);
    auto call = generic.PrepareUnaryCall(context.get(), "/relayplan.v1.DeploymentPlanner/" + method, request, &queue);
    call->StartCall();
    grpc::ByteBuffer response;
    grpc::Status status;
    call->Finish(&response, &status, reinterpret_cast<void*>(1));
    void* tag = nullptr;
    bool ok = false;
    EXPECT_TRUE(queue.Next(&tag, &ok));
    queue.Shutdown();
    while (queue.Next(&tag, &ok)) {
    }
    return status;
  }

  std::unique_ptr<server::MapCache> map_cache_;
  std::unique_ptr<server::ConcurrencyLimiter> limiter_;
  std::unique_ptr<Pipeline> planner_;
  std::unique_ptr<server::ServerMetrics> metrics_;
  std::unique_ptr<grpc::Service> service_;
  std::unique_ptr<grpc::Server> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<relayplan::v1::DeploymentPlanner::Stub> stub_;
};

TEST_F(HardenedServerTest, RefusedRequestsTouchNoCacheValidateOnlyIncluded) {
  Start();
  const relayplan::v1::OccupancyGrid grid = Room(1);
  const std::string digest = ComputeGridDigest(grid);
  absl::StatusOr<server::ConcurrencyLimiter::Permit> held = limiter_->TryAcquire();  // the only slot
  ASSERT_OK(held);

  relayplan::v1::PlanDeploymentRequest request = RoomPlan(5, grid);
  request.set_validate_only(true);
  relayplan::v1::PlanDeploymentResponse response;
  grpc::Status status = stub_->PlanDeployment(Context().get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  request.set_validate_only(false);
  status = stub_->PlanDeployment(Context().get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  const server::MapCacheStats refused = map_cache_->stats();
  EXPECT_EQ(refused.insertions, 0);
  EXPECT_EQ(refused.entries, 0);
  EXPECT_EQ(refused.misses, 0);

  { auto released = std::move(*held); }
  relayplan::v1::PlanDeploymentRequest by_digest = RoomPlan(5, grid);
  by_digest.mutable_map()->set_digest(digest);
  by_digest.set_validate_only(true);
  status = stub_->PlanDeployment(Context().get(), by_digest, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << status.error_message();
  const auto info = ErrorInfoOf(status);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->reason(), error_reason::kMapNotCached);

  // Admitted, validate-only caches the grid.
  request.set_validate_only(true);
  EXPECT_TRUE(stub_->PlanDeployment(Context().get(), request, &response).ok());
  EXPECT_TRUE(stub_->PlanDeployment(Context().get(), by_digest, &response).ok());
  EXPECT_EQ(map_cache_->stats().entries, 1);
}

TEST_F(HardenedServerTest, UnparsableRequestBytesAreInvalidArgument) {
  Start();
  for (const std::string method : {"ComputeRelayTree", "OrderClusters", "Allocate", "PlanDeployment"}) {
    SCOPED_TRACE(method);
    // Field 1 (map) as a length-delimited field claiming 100 bytes, then 2.
    const grpc::Status status = SendBytes(method, std::string("\x0a\x64\x01\x02", 4));
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr("do not parse as a relayplan.v1." + method + "Request"));
  }
  // Bytes that parse (here: an empty message) go through validation as usual.
  const grpc::Status empty = SendBytes("PlanDeployment", "");
  EXPECT_EQ(empty.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(empty.error_message(), Not(HasSubstr("do not parse")));
  // Counted under their real code.
  const std::string metrics = metrics_->Serialize();
  EXPECT_THAT(metrics, HasSubstr("relayplan_rpc_requests_total{code=\"INVALID_ARGUMENT\",method=\"Allocate\"} 1"));
  EXPECT_THAT(metrics,
              HasSubstr("relayplan_rpc_requests_total{code=\"INVALID_ARGUMENT\",method=\"PlanDeployment\"} 2"));
}

TEST_F(HardenedServerTest, ResponseOverTheMessageLimitSaysSoBeforeSending) {
  // A limit just above the request: its plan (tree, order, schedules with
  // paths) is larger than the request, and is refused before sending.
  const relayplan::v1::PlanDeploymentRequest request = RoomPlan(60, Room(2));
  const int64_t kLimit = static_cast<int64_t>(request.ByteSizeLong()) + 512;
  Start(kLimit);
  relayplan::v1::PlanDeploymentResponse response;
  const grpc::Status status = stub_->PlanDeployment(Context().get(), request, &response);
  ASSERT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr("--max_message_bytes"));
  const auto info = ErrorInfoOf(status);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->reason(), error_reason::kResponseTooLarge);
  EXPECT_EQ(info->metadata().at("limit"), "max_message_bytes");
  EXPECT_EQ(info->metadata().at("maximum"), absl::StrCat(kLimit));
  EXPECT_GT(std::stoll(info->metadata().at("response_bytes")), kLimit);

  EXPECT_THAT(metrics_->Serialize(),
              HasSubstr("relayplan_rpc_requests_total{code=\"INVALID_ARGUMENT\",method=\"PlanDeployment\"} 1"));

  // The same request with fewer goals fits and is answered.
  const relayplan::v1::PlanDeploymentRequest small = RoomPlan(1, Room(2));
  EXPECT_TRUE(stub_->PlanDeployment(Context().get(), small, &response).ok());
}

}  // namespace
}  // namespace relayplan
