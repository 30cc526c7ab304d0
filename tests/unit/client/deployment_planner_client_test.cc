// DeploymentPlannerClient against an in-process fake DeploymentPlanner on
// 127.0.0.1: the digest handshake, x-map-digest metadata, retries of
// UNAVAILABLE, deadlines, status details and health. (The real server is
// exercised by tests/integration/relayctl_test.)
#include "client/deployment_planner_client.h"

#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/status_text.h"
#include "gmock/gmock.h"
#include "google/rpc/error_details.pb.h"
#include "gtest/gtest.h"
#include "proto/grid_digest.h"
#include "proto/status_details.h"
#include "relayplan/v1/planner_service.grpc.pb.h"

namespace relayplan::client {
namespace {

namespace v1 = relayplan::v1;
using ::testing::HasSubstr;

grpc::Status ToGrpc(const absl::Status& status) {
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()),
                      ToRpcStatus(status).SerializeAsString());
}

class FakePlanner final : public v1::DeploymentPlanner::Service {
 public:
  grpc::Status ComputeRelayTree(grpc::ServerContext* context, const v1::ComputeRelayTreeRequest* request,
                                v1::ComputeRelayTreeResponse* response) override {
    std::lock_guard<std::mutex> lock(mutex_);
    ++calls_;
    const auto metadata = context->client_metadata().find("x-map-digest");
    metadata_.push_back(metadata == context->client_metadata().end()
                            ? std::string()
                            : std::string(metadata->second.data(), metadata->second.size()));
    grids_received_.push_back(request->map().has_grid());
    if (unavailable_left_ > 0) {
      --unavailable_left_;
      return grpc::Status(grpc::StatusCode::UNAVAILABLE, "warming up");
    }
    if (request->goals_size() == 0) {
      absl::Status status = absl::InvalidArgumentError("goals: at least one goal is required");
      google::rpc::BadRequest bad;
      auto* violation = bad.add_field_violations();
      violation->set_field("goals");
      violation->set_description("at least one goal is required");
      AttachDetail(status, bad);
      return ToGrpc(status);
    }
    std::string digest;
    if (request->map().has_grid()) {
      digest = ComputeGridDigest(request->map().grid());
      known_.insert(digest);
    } else {
      digest = request->map().digest();
      if (known_.count(digest) == 0) {
        return ToGrpc(ErrorWithInfo(absl::StatusCode::kFailedPrecondition, "map: digest not cached; send the grid",
                                    error_reason::kMapNotCached));
      }
    }
    response->mutable_tree()->set_map_digest(digest);
    return grpc::Status::OK;
  }

  grpc::Status PlanDeployment(grpc::ServerContext* context, const v1::PlanDeploymentRequest*,
                              v1::PlanDeploymentResponse*) override {
    for (int i = 0; i < 100 && !context->IsCancelled(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return grpc::Status(grpc::StatusCode::CANCELLED, "slow");
  }

  void FailNext(int count) {
    std::lock_guard<std::mutex> lock(mutex_);
    unavailable_left_ = count;
  }
  void Forget() {
    std::lock_guard<std::mutex> lock(mutex_);
    known_.clear();
  }
  int calls() {
    std::lock_guard<std::mutex> lock(mutex_);
    return calls_;
  }
  std::vector<std::string> metadata() {
    std::lock_guard<std::mutex> lock(mutex_);
    return metadata_;
  }
  std::vector<bool> grids_received() {
    std::lock_guard<std::mutex> lock(mutex_);
    return grids_received_;
  }

 private:
  std::mutex mutex_;
  std::set<std::string> known_;
  std::vector<std::string> metadata_;
  std::vector<bool> grids_received_;
  int unavailable_left_ = 0;
  int calls_ = 0;
};

class ClientTest : public ::testing::Test {
 protected:
  void SetUp() override {
    grpc::EnableDefaultHealthCheckService(true);
    grpc::ServerBuilder builder;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port_);
    builder.RegisterService(&service_);
    server_ = builder.BuildAndStart();
    ASSERT_NE(server_, nullptr);
    ASSERT_GT(port_, 0);
    ClientOptions options;
    options.target = absl::StrCat("127.0.0.1:", port_);
    options.default_deadline = std::chrono::seconds(10);
    options.retry.initial_backoff = std::chrono::milliseconds(10);
    options.retry.max_backoff = std::chrono::milliseconds(50);
    auto client = DeploymentPlannerClient::Create(options);
    ASSERT_TRUE(client.ok()) << client.status();
    client_ = *std::move(client);
  }
  void TearDown() override {
    if (server_) server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  }

  static v1::ComputeRelayTreeRequest Request(int goals = 1) {
    v1::ComputeRelayTreeRequest request;
    v1::OccupancyGrid* grid = request.mutable_map()->mutable_grid();
    grid->set_width(4);
    grid->set_height(3);
    grid->set_resolution_m(0.5);
    grid->set_data(std::string(12, '\0'));
    for (int i = 0; i < goals; ++i) request.add_goals()->set_id(absl::StrCat("g", i));
    return request;
  }

  FakePlanner service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  std::unique_ptr<DeploymentPlannerClient> client_;
};

TEST_F(ClientTest, HandshakeSendsDigestThenGridOnceThenDigest) {
  const v1::ComputeRelayTreeRequest request = Request();
  const std::string digest = ComputeGridDigest(request.map().grid());
  HandshakeInfo info;
  auto first = client_->ComputeRelayTree(request, {}, &info);
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ(first->tree().map_digest(), digest);
  EXPECT_TRUE(info.sent_grid);
  EXPECT_EQ(info.attempts, 2);
  EXPECT_EQ(info.digest, digest);

  auto second = client_->ComputeRelayTree(request, {}, &info);
  ASSERT_TRUE(second.ok()) << second.status();
  EXPECT_FALSE(info.sent_grid);
  EXPECT_EQ(info.attempts, 1);
  EXPECT_EQ(service_.grids_received(), (std::vector<bool>{false, true, false}));
  for (const std::string& value : service_.metadata()) EXPECT_EQ(value, digest);
  EXPECT_TRUE(IsWellFormedDigest(digest));
}

TEST_F(ClientTest, ReplicaThatLostTheMapGetsTheGridAgain) {
  ASSERT_TRUE(client_->ComputeRelayTree(Request()).ok());
  service_.Forget();
  HandshakeInfo info;
  ASSERT_TRUE(client_->ComputeRelayTree(Request(), {}, &info).ok());
  EXPECT_TRUE(info.sent_grid);
}

TEST_F(ClientTest, DigestOnlyRequestReturnsMapNotCached) {
  v1::ComputeRelayTreeRequest request = Request();
  const std::string digest = ComputeGridDigest(request.map().grid());
  request.mutable_map()->set_digest(digest);
  auto response = client_->ComputeRelayTree(request);
  ASSERT_EQ(response.status().code(), absl::StatusCode::kFailedPrecondition);
  const auto info = GetDetail<google::rpc::ErrorInfo>(response.status());
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->reason(), "MAP_NOT_CACHED");
  EXPECT_THAT(DescribeStatus(response.status()), HasSubstr("MAP_NOT_CACHED"));
  EXPECT_TRUE(IsBadInput(response.status()));
}

TEST_F(ClientTest, UnavailableIsRetriedWithBackoff) {
  ASSERT_TRUE(client_->ComputeRelayTree(Request()).ok());  // the grid is known now
  const int before = service_.calls();
  service_.FailNext(2);
  auto response = client_->ComputeRelayTree(Request());
  ASSERT_TRUE(response.ok()) << response.status();
  EXPECT_EQ(service_.calls() - before, 3);
}

TEST_F(ClientTest, RetriesStopAtMaxAttempts) {
  ASSERT_TRUE(client_->ComputeRelayTree(Request()).ok());
  const int before = service_.calls();
  service_.FailNext(10);
  auto response = client_->ComputeRelayTree(Request());
  EXPECT_EQ(response.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_EQ(service_.calls() - before, 4);
  service_.FailNext(0);
}

TEST_F(ClientTest, BadRequestDetailsSurvive) {
  auto response = client_->ComputeRelayTree(Request(/*goals=*/0));
  ASSERT_EQ(response.status().code(), absl::StatusCode::kInvalidArgument);
  const auto bad = GetDetail<google::rpc::BadRequest>(response.status());
  ASSERT_TRUE(bad.has_value());
  ASSERT_EQ(bad->field_violations_size(), 1);
  EXPECT_EQ(bad->field_violations(0).field(), "goals");
  const std::string text = DescribeStatus(response.status());
  EXPECT_THAT(text, HasSubstr("INVALID_ARGUMENT: goals: at least one goal is required"));
  EXPECT_EQ(text.find('\n'), std::string::npos);
}

TEST_F(ClientTest, PerCallDeadline) {
  v1::PlanDeploymentRequest request;
  *request.mutable_map() = Request().map();
  CallOptions call;
  call.deadline = std::chrono::milliseconds(100);
  // The code says the per-call deadline was applied (no wall-clock bound:
  // timed assertions fail on a loaded machine).
  auto response = client_->PlanDeployment(request, call);
  EXPECT_EQ(response.status().code(), absl::StatusCode::kDeadlineExceeded);
}

TEST_F(ClientTest, HealthCheck) {
  auto status = client_->CheckHealth();
  ASSERT_TRUE(status.ok()) << status.status();
  EXPECT_EQ(*status, ServingStatus::kServing);
  auto unknown = client_->CheckHealth("no.such.Service");
  ASSERT_TRUE(unknown.ok()) << unknown.status();
  EXPECT_EQ(*unknown, ServingStatus::kServiceUnknown);
}

TEST(ClientCreateTest, RejectsBadOptions) {
  ClientOptions options;
  options.target = "";
  EXPECT_EQ(DeploymentPlannerClient::Create(options).status().code(), absl::StatusCode::kInvalidArgument);
  options.target = "127.0.0.1:1";
  options.use_tls = true;
  options.tls.root_ca_file = "/nonexistent/ca.pem";
  auto missing = DeploymentPlannerClient::Create(options);
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr("/nonexistent/ca.pem"));
  options.tls.root_ca_file.clear();
  options.tls.client_cert_file = "/tmp/cert.pem";
  EXPECT_EQ(DeploymentPlannerClient::Create(options).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(ClientCreateTest, UnreachableServerIsUnavailable) {
  ClientOptions options;
  options.target = "127.0.0.1:1";
  options.retry.max_attempts = 2;
  options.retry.initial_backoff = std::chrono::milliseconds(10);
  options.retry.max_backoff = std::chrono::milliseconds(10);
  options.default_deadline = std::chrono::seconds(5);
  auto client = DeploymentPlannerClient::Create(options);
  ASSERT_TRUE(client.ok());
  auto health = (*client)->CheckHealth();
  EXPECT_EQ(health.status().code(), absl::StatusCode::kUnavailable);
}

TEST(ClientCreateTest, ServiceConfigHasRetryPolicy) {
  const std::string json = DeploymentPlannerClient::RetryServiceConfigJson(RetryOptions{});
  EXPECT_THAT(json, HasSubstr("\"service\":\"relayplan.v1.DeploymentPlanner\""));
  EXPECT_THAT(json, HasSubstr("\"retryableStatusCodes\":[\"UNAVAILABLE\"]"));
  EXPECT_THAT(json, HasSubstr("\"maxAttempts\":4"));
  RetryOptions none;
  none.max_attempts = 1;
  EXPECT_EQ(DeploymentPlannerClient::RetryServiceConfigJson(none).find("retryPolicy"), std::string::npos);
}

}  // namespace
}  // namespace relayplan::client
