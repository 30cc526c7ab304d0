// The real relayplan-server binary on 127.0.0.1: health, error details on
// the wire, the digest handshake, limits, reflection, metrics, request ids,
// TLS, and the SIGTERM drain.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <string>

#include "gmock/gmock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpc/reflection/v1alpha/reflection.grpc.pb.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "proto/grid_digest.h"
#include "proto/status_details.h"
#include "relayplan/v1/planner_service.grpc.pb.h"
#include "tests/integration/server_process.h"

namespace relayplan {
namespace {

using ::relayplan::testing::ServerProcess;
using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::Optional;
using ::testing::Ne;
using ::testing::Not;

constexpr auto kCallTimeout = std::chrono::seconds(10);

std::unique_ptr<grpc::ClientContext> Context() {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + kCallTimeout);
  return context;
}

relayplan::v1::OccupancyGrid FreeGrid(uint32_t width, uint32_t height) {
  relayplan::v1::OccupancyGrid grid;
  grid.set_width(width);
  grid.set_height(height);
  grid.set_resolution_m(0.2);
  grid.set_data(std::string(static_cast<size_t>(width) * height, '\0'));
  return grid;
}

relayplan::v1::ComputeRelayTreeRequest TreeRequest(const relayplan::v1::OccupancyGrid& grid) {
  relayplan::v1::ComputeRelayTreeRequest request;
  *request.mutable_map()->mutable_grid() = grid;
  request.mutable_base_station()->set_x(0.3);
  request.mutable_base_station()->set_y(0.3);
  auto* goal = request.add_goals();
  goal->set_id("g0");
  goal->mutable_position()->set_x(1.5);
  goal->mutable_position()->set_y(1.5);
  return request;
}

std::vector<std::string> ViolationFields(const grpc::Status& status) {
  std::vector<std::string> fields;
  const auto wire = ParseRpcStatus(status.error_details());
  if (!wire.has_value()) return fields;
  const auto bad_request = FindDetail<google::rpc::BadRequest>(*wire);
  if (!bad_request.has_value()) return fields;
  for (const auto& violation : bad_request->field_violations()) fields.push_back(violation.field());
  return fields;
}

std::optional<google::rpc::ErrorInfo> ErrorInfoOf(const grpc::Status& status) {
  const auto wire = ParseRpcStatus(status.error_details());
  if (!wire.has_value()) return std::nullopt;
  return FindDetail<google::rpc::ErrorInfo>(*wire);
}

grpc::health::v1::HealthCheckResponse::ServingStatus Health(grpc::Channel& channel, const std::string& service,
                                                            grpc::Status* status_out = nullptr) {
  auto stub = grpc::health::v1::Health::NewStub(std::shared_ptr<grpc::Channel>(&channel, [](grpc::Channel*) {}));
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  auto context = Context();
  const grpc::Status status = stub->Check(context.get(), request, &response);
  if (status_out != nullptr) *status_out = status;
  return status.ok() ? response.status() : grpc::health::v1::HealthCheckResponse::UNKNOWN;
}

// GET /metrics over a plain socket to 127.0.0.1.
std::string HttpGetMetrics(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return "";
  timeval timeout{5, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof(timeout));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string response;
  if (connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0) {
    const std::string request = "GET /metrics HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
    if (send(fd, request.data(), request.size(), 0) == static_cast<ssize_t>(request.size())) {
      char buffer[4096];
      ssize_t n;
      while ((n = recv(fd, buffer, sizeof(buffer), 0)) > 0) response.append(buffer, static_cast<size_t>(n));
    }
  }
  close(fd);
  return response;
}

class ServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new ServerProcess({"--reflection", "--max_goals=50", "--max_cells=1000000"});
    ASSERT_TRUE(server_->ok()) << server_->log();
    channel_ = new std::shared_ptr<grpc::Channel>(
        grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials()));
  }
  static void TearDownTestSuite() {
    delete channel_;
    delete server_;
  }
  void SetUp() override { ASSERT_TRUE(server_->ok()); }

  static std::unique_ptr<relayplan::v1::DeploymentPlanner::Stub> Planner() {
    return relayplan::v1::DeploymentPlanner::NewStub(*channel_);
  }

  static ServerProcess* server_;
  static std::shared_ptr<grpc::Channel>* channel_;
};

ServerProcess* ServerTest::server_ = nullptr;
std::shared_ptr<grpc::Channel>* ServerTest::channel_ = nullptr;

TEST_F(ServerTest, HealthIsServing) {
  EXPECT_EQ(Health(**channel_, ""), grpc::health::v1::HealthCheckResponse::SERVING);
  EXPECT_EQ(Health(**channel_, "relayplan.v1.DeploymentPlanner"), grpc::health::v1::HealthCheckResponse::SERVING);
  grpc::Status status;
  Health(**channel_, "no.such.Service", &status);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(ServerTest, BadRequestCarriesEveryFieldPath) {
  relayplan::v1::ComputeRelayTreeRequest request = TreeRequest(FreeGrid(10, 10));
  request.mutable_map()->mutable_grid()->mutable_data()->resize(99);  // not width x height
  request.mutable_goals(0)->mutable_position()->set_x(std::nan(""));
  request.set_comm_range_m(-2);
  relayplan::v1::ComputeRelayTreeResponse response;
  auto context = Context();
  const grpc::Status status = Planner()->ComputeRelayTree(context.get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("map.grid.data"));
  const std::vector<std::string> fields = ViolationFields(status);
  EXPECT_THAT(fields, Contains("map.grid.data"));
  EXPECT_THAT(fields, Contains("goals[0].position.x"));
  EXPECT_THAT(fields, Contains("comm_range_m"));
  const auto info = ErrorInfoOf(status);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->reason(), "INVALID_ARGUMENT");
  EXPECT_EQ(info->domain(), "relayplan.dev");
  // Still serving afterwards.
  EXPECT_EQ(Health(**channel_, ""), grpc::health::v1::HealthCheckResponse::SERVING);
}

TEST_F(ServerTest, MissingFieldsAndBaseStationOffTheMap) {
  relayplan::v1::ComputeRelayTreeRequest empty;
  relayplan::v1::ComputeRelayTreeResponse response;
  auto context = Context();
  grpc::Status status = Planner()->ComputeRelayTree(context.get(), empty, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(ViolationFields(status), ::testing::IsSupersetOf({"map", "base_station", "goals"}));

  relayplan::v1::ComputeRelayTreeRequest off_map = TreeRequest(FreeGrid(10, 10));
  off_map.mutable_base_station()->set_x(50.0);
  auto context2 = Context();
  status = Planner()->ComputeRelayTree(context2.get(), off_map, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(ViolationFields(status), Contains("base_station"));
  EXPECT_THAT(status.error_message(), HasSubstr("outside"));
}

TEST_F(ServerTest, UnknownDigestIsMapNotCached) {
  relayplan::v1::ComputeRelayTreeRequest request = TreeRequest(FreeGrid(10, 10));
  const std::string digest(64, 'e');
  request.mutable_map()->set_digest(digest);
  relayplan::v1::ComputeRelayTreeResponse response;
  auto context = Context();
  const grpc::Status status = Planner()->ComputeRelayTree(context.get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  const auto info = ErrorInfoOf(status);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->reason(), "MAP_NOT_CACHED");
  EXPECT_EQ(info->metadata().at("digest"), digest);
}

TEST_F(ServerTest, DigestHandshakeWithValidateOnly) {
  const relayplan::v1::OccupancyGrid grid = FreeGrid(12, 9);
  relayplan::v1::ComputeRelayTreeRequest by_digest = TreeRequest(grid);
  by_digest.set_validate_only(true);
  by_digest.mutable_map()->set_digest(ComputeGridDigest(grid));
  relayplan::v1::ComputeRelayTreeResponse response;
  auto first = Context();
  EXPECT_EQ(Planner()->ComputeRelayTree(first.get(), by_digest, &response).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);

  relayplan::v1::ComputeRelayTreeRequest with_grid = TreeRequest(grid);
  with_grid.set_validate_only(true);
  auto second = Context();
  const grpc::Status sent = Planner()->ComputeRelayTree(second.get(), with_grid, &response);
  ASSERT_TRUE(sent.ok()) << sent.error_message();
  ASSERT_GE(response.metrics().stages_size(), 1);
  EXPECT_EQ(response.metrics().stages(0).stage(), "validate");
  EXPECT_EQ(response.metrics().stages(0).cache_misses(), 1);

  auto third = Context();
  const grpc::Status cached = Planner()->ComputeRelayTree(third.get(), by_digest, &response);
  ASSERT_TRUE(cached.ok()) << cached.error_message();
  EXPECT_EQ(response.metrics().stages(0).cache_hits(), 1);
}

TEST_F(ServerTest, ComputeRelayTreeThenOrderClusters) {
  const relayplan::v1::OccupancyGrid grid = FreeGrid(10, 10);
  relayplan::v1::ComputeRelayTreeResponse response;
  auto context = Context();
  const grpc::Status status = Planner()->ComputeRelayTree(context.get(), TreeRequest(grid), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  const relayplan::v1::RelayTree& tree = response.tree();
  EXPECT_EQ(tree.map_digest(), ComputeGridDigest(grid));
  EXPECT_EQ(tree.comm_range_m(), 10.0);  // the default
  ASSERT_EQ(tree.clusters_size(), 1);    // the goal is linked to the BS directly
  EXPECT_TRUE(tree.clusters(0).at_base_station());
  EXPECT_EQ(tree.clusters(0).goal_indices_size(), 1);
  EXPECT_EQ(tree.goals(0).id(), "g0");
  ASSERT_GE(response.metrics().stages_size(), 2);
  EXPECT_EQ(response.metrics().stages(1).stage(), "relay_tree");

  // The tree taken back and ordered.
  relayplan::v1::OrderClustersRequest order;
  order.mutable_map()->set_digest(tree.map_digest());
  *order.mutable_tree() = tree;
  order.add_robots()->mutable_start_position()->set_x(0.3);
  order.set_strategy(relayplan::v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS);
  relayplan::v1::OrderClustersResponse order_response;
  auto order_context = Context();
  const grpc::Status ordered = Planner()->OrderClusters(order_context.get(), order, &order_response);
  ASSERT_TRUE(ordered.ok()) << ordered.error_message();
  EXPECT_EQ(order_response.order().strategy(), relayplan::v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS);
  EXPECT_EQ(order_response.order().map_digest(), tree.map_digest());
  ASSERT_EQ(order_response.order().graph_size(), 1);
  EXPECT_EQ(order_response.order().graph(0).parent(), -1);
  EXPECT_EQ(order_response.order().policy(), relayplan::v1::CHAIN_POLICY_LOWEST_LEVEL_CHAINS);
}

TEST_F(ServerTest, RequestTimeoutIsDeadlineExceeded) {
  relayplan::v1::ComputeRelayTreeRequest request = TreeRequest(FreeGrid(1000, 1000));
  for (int i = 0; i < 40; ++i) {
    auto* goal = request.add_goals();
    goal->set_id("far" + std::to_string(i));
    goal->mutable_position()->set_x(20.0 + 4.0 * i);
    goal->mutable_position()->set_y(199.0 - 4.0 * i);
  }
  request.mutable_timeout()->set_nanos(1000000);  // 1 ms
  relayplan::v1::ComputeRelayTreeResponse response;
  auto context = Context();
  // The code is the check: a tree on this grid that ignored the 1 ms budget
  // would come back OK (no timed assertion: it failed under TSan's slowdown).
  const grpc::Status status = Planner()->ComputeRelayTree(context.get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
  EXPECT_EQ(Health(**channel_, ""), grpc::health::v1::HealthCheckResponse::SERVING);
}

TEST_F(ServerTest, LimitsAreInvalidArgumentWithLimitExceeded) {
  relayplan::v1::ComputeRelayTreeRequest request = TreeRequest(FreeGrid(10, 10));
  for (int i = 0; i < 50; ++i) *request.add_goals() = request.goals(0);
  relayplan::v1::ComputeRelayTreeResponse response;
  auto context = Context();
  grpc::Status status = Planner()->ComputeRelayTree(context.get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  auto info = ErrorInfoOf(status);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->reason(), "LIMIT_EXCEEDED");
  EXPECT_EQ(info->metadata().at("limit"), "max_goals");
  EXPECT_EQ(info->metadata().at("requested"), "51");
  EXPECT_THAT(ViolationFields(status), Contains("goals"));

  relayplan::v1::ComputeRelayTreeRequest huge = TreeRequest(FreeGrid(1, 1));
  huge.mutable_map()->mutable_grid()->set_width(2000);
  huge.mutable_map()->mutable_grid()->set_height(2000);
  auto context2 = Context();
  status = Planner()->ComputeRelayTree(context2.get(), huge, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  info = ErrorInfoOf(status);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->metadata().at("limit"), "max_cells");
}

TEST_F(ServerTest, OrderClustersRefusesAuto) {
  relayplan::v1::OrderClustersRequest request;
  *request.mutable_map()->mutable_grid() = FreeGrid(10, 10);
  request.set_strategy(relayplan::v1::STRATEGY_AUTO);
  request.add_robots()->mutable_start_position()->set_x(0.3);
  relayplan::v1::OrderClustersResponse response;
  auto context = Context();
  const grpc::Status status = Planner()->OrderClusters(context.get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(ViolationFields(status), Contains("strategy"));
  EXPECT_THAT(ViolationFields(status), Contains("tree"));
  const auto wire = ParseRpcStatus(status.error_details());
  ASSERT_TRUE(wire.has_value());
  const auto bad_request = FindDetail<google::rpc::BadRequest>(*wire);
  ASSERT_TRUE(bad_request.has_value());
  bool names_auto = false;
  for (const auto& violation : bad_request->field_violations()) {
    names_auto |= violation.field() == "strategy" && violation.description().find("AUTO") != std::string::npos;
  }
  EXPECT_TRUE(names_auto);
}

TEST_F(ServerTest, RequestIdIsEchoed) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + kCallTimeout);
  context.AddMetadata("x-request-id", "it-42");
  relayplan::v1::ComputeRelayTreeResponse response;
  const grpc::Status status = Planner()->ComputeRelayTree(&context, relayplan::v1::ComputeRelayTreeRequest(), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  const auto& metadata = context.GetServerInitialMetadata();
  auto it = metadata.find("x-request-id");
  ASSERT_NE(it, metadata.end());
  EXPECT_EQ(std::string(it->second.data(), it->second.size()), "it-42");
}

TEST_F(ServerTest, ReflectionListsTheService) {
  auto stub = grpc::reflection::v1alpha::ServerReflection::NewStub(*channel_);
  auto context = Context();
  auto stream = stub->ServerReflectionInfo(context.get());
  grpc::reflection::v1alpha::ServerReflectionRequest request;
  request.set_list_services("");
  ASSERT_TRUE(stream->Write(request));
  grpc::reflection::v1alpha::ServerReflectionResponse response;
  ASSERT_TRUE(stream->Read(&response));
  std::vector<std::string> names;
  for (const auto& service : response.list_services_response().service()) names.push_back(service.name());
  EXPECT_THAT(names, Contains("relayplan.v1.DeploymentPlanner"));
  EXPECT_THAT(names, Contains("grpc.health.v1.Health"));

  request.set_file_containing_symbol("relayplan.v1.DeploymentPlanner");
  ASSERT_TRUE(stream->Write(request));
  ASSERT_TRUE(stream->Read(&response));
  EXPECT_GE(response.file_descriptor_response().file_descriptor_proto_size(), 1);
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

TEST_F(ServerTest, MetricsAnswerOverHttp) {
  relayplan::v1::ComputeRelayTreeResponse response;
  auto context = Context();
  (void)Planner()->ComputeRelayTree(context.get(), relayplan::v1::ComputeRelayTreeRequest(), &response);
  const std::string metrics = HttpGetMetrics(server_->metrics_port());
  EXPECT_THAT(metrics, HasSubstr("200 OK"));
  EXPECT_THAT(metrics, HasSubstr("relayplan_rpc_requests_total{"));
  EXPECT_THAT(metrics, HasSubstr("method=\"ComputeRelayTree\""));
  EXPECT_THAT(metrics, HasSubstr("code=\"INVALID_ARGUMENT\""));
  EXPECT_THAT(metrics, HasSubstr("relayplan_rpc_latency_seconds_bucket"));
  EXPECT_THAT(metrics, HasSubstr("relayplan_solves_in_flight 0"));
  EXPECT_THAT(metrics, HasSubstr("relayplan_map_cache_bytes"));
}

TEST_F(ServerTest, LogLinesAreJsonWithRequestIds) {
  for (const char* id : {"log-check-7", "has space"}) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + kCallTimeout);
    context.AddMetadata("x-request-id", id);
    relayplan::v1::ComputeRelayTreeResponse response;
    (void)Planner()->ComputeRelayTree(&context, relayplan::v1::ComputeRelayTreeRequest(), &response);
  }
  const std::string log = server_->log();
  EXPECT_THAT(log, HasSubstr("\"event\":\"serving\""));
  EXPECT_THAT(log, HasSubstr("\"event\":\"rpc\",\"method\":\"ComputeRelayTree\",\"request_id\":\"log-check-7\""));
  // An id that is not 1..128 printable characters is replaced by a fresh one.
  EXPECT_THAT(log, ::testing::Not(HasSubstr("has space")));
}

// Issue 15, fault 2: the travel table's buffers count against
// --request_memory_bytes. A 300 x 300 free grid with goals spread over it
// needs about 1.2 MB before its descent trees (a march and a scratch of 4
// bytes a cell per thread): 1 MB refuses it, the default plans it.
relayplan::v1::PlanDeploymentRequest SpreadPlanRequest() {
  relayplan::v1::PlanDeploymentRequest request;
  *request.mutable_map()->mutable_grid() = FreeGrid(300, 300);
  request.mutable_base_station()->set_x(30.1);
  request.mutable_base_station()->set_y(30.1);
  for (int i = 0; i < 12; ++i) {
    auto* goal = request.add_goals();
    std::string id = "g";
    id += std::to_string(i);
    goal->set_id(id);
    goal->mutable_position()->set_x(2.1 + 4.9 * i);
    goal->mutable_position()->set_y(57.9 - 4.7 * i);
  }
  for (int r = 0; r < 8; ++r) {
    auto* robot = request.add_robots();
    std::string id = "r";
    id += std::to_string(r);
    robot->set_id(id);
    *robot->mutable_start_position() = request.base_station();
  }
  request.set_strategy(relayplan::v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS);
  return request;
}

TEST(ServerMemoryBudgetTest, TravelTableBeyondTheBudgetIsLimitExceeded) {
  ServerProcess server({"--request_memory_bytes=1000000"}, /*metrics=*/false);
  ASSERT_TRUE(server.ok()) << server.log();
  auto stub = relayplan::v1::DeploymentPlanner::NewStub(
      grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));
  relayplan::v1::PlanDeploymentResponse response;
  auto context = Context();
  const grpc::Status status = stub->PlanDeployment(context.get(), SpreadPlanRequest(), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr("request_memory_bytes: the travel table"));
  const auto info = ErrorInfoOf(status);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->reason(), "LIMIT_EXCEEDED");
  EXPECT_EQ(info->metadata().at("limit"), "request_memory_bytes");
  EXPECT_EQ(info->metadata().at("maximum"), "1000000");
  EXPECT_GT(std::stoll(info->metadata().at("requested")), 1000000);
  EXPECT_EQ(Health(*grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()), ""),
            grpc::health::v1::HealthCheckResponse::SERVING);
}

TEST(ServerMemoryBudgetTest, TheDefaultBudgetPlansTheSameRequest) {
  ServerProcess server({}, /*metrics=*/false);
  ASSERT_TRUE(server.ok()) << server.log();
  auto stub = relayplan::v1::DeploymentPlanner::NewStub(
      grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));
  relayplan::v1::PlanDeploymentResponse response;
  auto context = Context();
  const grpc::Status status = stub->PlanDeployment(context.get(), SpreadPlanRequest(), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_GT(response.plan().mission_time_s(), 0.0);
}

TEST(ServerDrainTest, SigtermReportsNotServingThenExitsZero) {
  ServerProcess server({"--drain_delay_s=0.3", "--drain_grace_s=1"}, /*metrics=*/false);
  ASSERT_TRUE(server.ok()) << server.log();
  auto channel = grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials());
  auto stub = grpc::health::v1::Health::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  grpc::health::v1::HealthCheckRequest request;
  auto watch = stub->Watch(&context, request);
  grpc::health::v1::HealthCheckResponse update;
  ASSERT_TRUE(watch->Read(&update));
  EXPECT_EQ(update.status(), grpc::health::v1::HealthCheckResponse::SERVING);

  server.Signal(SIGTERM);
  ASSERT_TRUE(watch->Read(&update));
  EXPECT_EQ(update.status(), grpc::health::v1::HealthCheckResponse::NOT_SERVING);
  // The watch is cancelled at the end of the grace period; the process exits
  // 0 (the 15 s only bounds the test: the drain itself takes 1.3 s).
  while (watch->Read(&update)) {
  }
  EXPECT_THAT(server.WaitForExit(std::chrono::seconds(15)), Optional(0)) << server.log();
  EXPECT_THAT(server.log(), HasSubstr("\"event\":\"stopped\""));
}

TEST(ServerTlsTest, ServesTlsWithTheGivenCertificate) {
  char pattern[] = "/tmp/relayplan-tls-XXXXXX";
  ASSERT_NE(mkdtemp(pattern), nullptr);
  const std::string dir = pattern;
  const std::string command = "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost -addext "
                              "subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " +
                              dir + "/key.pem -out " + dir + "/cert.pem >/dev/null 2>&1";
  if (std::system(command.c_str()) != 0) GTEST_SKIP() << "openssl is not available";
  ServerProcess server({"--tls_cert=" + dir + "/cert.pem", "--tls_key=" + dir + "/key.pem"}, /*metrics=*/false);
  ASSERT_TRUE(server.ok()) << server.log();

  std::ifstream in(dir + "/cert.pem");
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  auto secure = grpc::CreateChannel(server.address(), grpc::SslCredentials(ssl));
  EXPECT_EQ(Health(*secure, ""), grpc::health::v1::HealthCheckResponse::SERVING);

  auto plaintext = grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials());
  grpc::Status status;
  Health(*plaintext, "", &status);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE);
  std::filesystem::remove_all(dir);
}

TEST(ServerTlsTest, KeyOfAnotherCertificateIsReportedAsSuch) {
  char pattern[] = "/tmp/relayplan-tls-XXXXXX";
  ASSERT_NE(mkdtemp(pattern), nullptr);
  const std::string dir = pattern;
  for (const std::string name : {"a", "b"}) {
    const std::string command = "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost -keyout " +
                                dir + "/" + name + "-key.pem -out " + dir + "/" + name + "-cert.pem >/dev/null 2>&1";
    if (std::system(command.c_str()) != 0) GTEST_SKIP() << "openssl is not available";
  }
  {
    ServerProcess server({"--tls_cert=" + dir + "/a-cert.pem", "--tls_key=" + dir + "/b-key.pem"}, false);
    EXPECT_FALSE(server.ok());
    EXPECT_THAT(server.WaitForExit(std::chrono::seconds(15)), Optional(Ne(0)));
    EXPECT_THAT(server.log(), HasSubstr("--tls_key does not match --tls_cert"));
    EXPECT_THAT(server.log(), Not(HasSubstr("cannot listen")));
  }
  {
    // A certificate given as the key, and a key given as the client CA.
    ServerProcess server({"--tls_cert=" + dir + "/a-cert.pem", "--tls_key=" + dir + "/a-cert.pem"}, false);
    EXPECT_THAT(server.WaitForExit(std::chrono::seconds(15)), Optional(Ne(0)));
    EXPECT_THAT(server.log(), HasSubstr("--tls_key holds no unencrypted PEM private key"));
  }
  {
    ServerProcess server({"--tls_cert=" + dir + "/a-cert.pem", "--tls_key=" + dir + "/a-key.pem",
                          "--tls_client_ca=" + dir + "/b-key.pem"},
                         false);
    EXPECT_THAT(server.WaitForExit(std::chrono::seconds(15)), Optional(Ne(0)));
    EXPECT_THAT(server.log(), HasSubstr("--tls_client_ca holds no PEM certificate"));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace relayplan
