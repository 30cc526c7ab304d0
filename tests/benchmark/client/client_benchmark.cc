// The default scenario's PlanDeployment (default map, BS centre, 200 goals
// seed 1, 20 robots, C1; warm: the grid is cached, the client sends its
// digest) as an integrator's client sees it, against one relayplan-server on
// 127.0.0.1:
//   BM_CppGrpcPlanDeployment  relayplan::client::DeploymentPlannerClient
//   BM_HttpJsonPlanDeployment POST /v1/planDeployment (--http_listen) from a
//                             minimal keep-alive HTTP/1.1 client, until the
//                             whole JSON answer has arrived
// The Python client's figure comes from compare_clients.py, which starts one
// server, runs this binary against it (RELAYPLAN_BENCH_TARGET=HOST:PORT,
// RELAYPLAN_BENCH_HTTP_PORT=PORT) and times relayplan.Client on the same
// server. Without those variables this binary starts its own server.
// Targets (issue 13): Python <= 1.3x and HTTP <= 1.5x the C++ gRPC client.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>

#include "benchmark/benchmark.h"
#include "client/deployment_planner_client.h"
#include "google/protobuf/util/json_util.h"
#include "tests/integration/planning_scenarios.h"
#include "tests/integration/server_process.h"

namespace relayplan {
namespace {

namespace pb = ::relayplan::v1;
using ::relayplan::testing::DefaultScenario;
using ::relayplan::testing::ServerProcess;

struct Endpoint {
  std::string target;
  int http_port = 0;
};

const Endpoint& TheServer() {
  static const Endpoint* endpoint = [] {
    auto* result = new Endpoint;
    const char* target = std::getenv("RELAYPLAN_BENCH_TARGET");
    const char* http = std::getenv("RELAYPLAN_BENCH_HTTP_PORT");
    if (target != nullptr && http != nullptr) {
      result->target = target;
      result->http_port = std::atoi(http);
      return result;
    }
    char pattern[] = "/tmp/relayplan-client-bench-XXXXXX";
    const std::string dir = mkdtemp(pattern);
    // Destroyed at exit, which stops the server.
    static ServerProcess server({"--http_listen=127.0.0.1:0", "--http_port_file=" + dir + "/http_port"}, false);
    result->target = server.address();
    for (int i = 0; i < 500 && result->http_port == 0; ++i) {
      std::ifstream in(dir + "/http_port");
      if (!(in >> result->http_port)) usleep(10000);
    }
    return result;
  }();
  return *endpoint;
}

pb::PlanDeploymentRequest Request() {
  return DefaultScenario(200, 20, 1, pb::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS, /*send_grid=*/true);
}

void BM_CppGrpcPlanDeployment(benchmark::State& state) {
  client::ClientOptions options;
  options.target = TheServer().target;
  auto planner = client::DeploymentPlannerClient::Create(options).value();
  const pb::PlanDeploymentRequest request = Request();
  auto warm = planner->PlanDeployment(request);  // caches the grid and the fields
  if (!warm.ok()) {
    state.SkipWithError(std::string(warm.status().message()).c_str());
    return;
  }
  for (auto _ : state) {
    auto response = planner->PlanDeployment(request);
    if (!response.ok()) state.SkipWithError(std::string(response.status().message()).c_str());
    benchmark::DoNotOptimize(response);
  }
  state.counters["mission_time_s"] = warm->plan().mission_time_s();
}
BENCHMARK(BM_CppGrpcPlanDeployment)->Unit(benchmark::kMillisecond)->UseRealTime();

// One keep-alive HTTP/1.1 connection; Post returns the body ("" on failure).
class HttpConnection {
 public:
  explicit HttpConnection(int port) {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const int one = 1;
    setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    if (connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
      close(fd_);
      fd_ = -1;
    }
  }
  ~HttpConnection() {
    if (fd_ >= 0) close(fd_);
  }

  std::string Post(const std::string& path, const std::string& body, int* status) {
    *status = 0;
    if (fd_ < 0) return {};
    const std::string head = "POST " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n" +
                             "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n";
    if (!SendAll(head) || !SendAll(body)) return {};
    std::string data;
    size_t header_end;
    while ((header_end = data.find("\r\n\r\n")) == std::string::npos) {
      if (!Receive(data)) return {};
    }
    *status = std::atoi(data.c_str() + 9);
    const size_t at = data.find("Content-Length: ");
    if (at == std::string::npos || at > header_end) return {};
    const size_t length = std::strtoul(data.c_str() + at + 16, nullptr, 10);
    while (data.size() < header_end + 4 + length) {
      if (!Receive(data)) return {};
    }
    return data.substr(header_end + 4, length);
  }

 private:
  bool SendAll(const std::string& bytes) {
    size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<size_t>(n);
    }
    return true;
  }
  bool Receive(std::string& data) {
    char buffer[1 << 16];
    const ssize_t n = recv(fd_, buffer, sizeof buffer, 0);
    if (n <= 0) return false;
    data.append(buffer, static_cast<size_t>(n));
    return true;
  }
  int fd_ = -1;
};

void BM_HttpJsonPlanDeployment(benchmark::State& state) {
  std::string body;
  (void)google::protobuf::util::MessageToJsonString(Request(), &body);  // the grid; the server caches it
  HttpConnection connection(TheServer().http_port);
  int status = 0;
  std::string warm = connection.Post("/v1/planDeployment", body, &status);
  if (status != 200) {
    state.SkipWithError(("warm-up answered HTTP " + std::to_string(status) + ": " + warm.substr(0, 200)).c_str());
    return;
  }
  pb::PlanDeploymentRequest by_digest = Request();
  by_digest.mutable_map()->set_digest(DefaultMap().digest());  // what a client sends once the grid is cached
  body.clear();
  (void)google::protobuf::util::MessageToJsonString(by_digest, &body);
  std::string answer;
  for (auto _ : state) {
    answer = connection.Post("/v1/planDeployment", body, &status);
    if (status != 200) {
      state.SkipWithError(("HTTP " + std::to_string(status)).c_str());
      break;
    }
    benchmark::DoNotOptimize(answer);
  }
  // Parsing the JSON is the caller's business (and protobuf's own JSON parser
  // is far slower than the JSON libraries integrators use); parsed once here
  // to check the answer.
  pb::PlanDeploymentResponse response;
  if (!google::protobuf::util::JsonStringToMessage(answer, &response).ok()) state.SkipWithError("unparsable JSON");
  state.counters["mission_time_s"] = response.plan().mission_time_s();
  state.counters["response_bytes"] = static_cast<double>(answer.size());
}
BENCHMARK(BM_HttpJsonPlanDeployment)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace relayplan
