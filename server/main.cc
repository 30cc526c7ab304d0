// relayplan-server: the planning service of DESIGN.md "Service". Every flag
// is listed by --help.
#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/flags/usage_config.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/common/allocator_tuning.h"
#include "server/json_log.h"
#include "server/server_runner.h"

ABSL_FLAG(std::string, listen, "0.0.0.0:50051", "gRPC address HOST:PORT; port 0 picks a free port (see --port_file).");
ABSL_FLAG(std::string, port_file, "",
          "If set, write the bound gRPC port (one decimal line) to this file once the server is serving.");
ABSL_FLAG(std::string, metrics_listen, "",
          "Prometheus /metrics HTTP address HOST:PORT (e.g. 0.0.0.0:9464); empty turns metrics off; port 0 picks a "
          "free port (see --metrics_port_file).");
ABSL_FLAG(std::string, metrics_port_file, "", "If set, write the bound metrics port (one decimal line) to this file.");
ABSL_FLAG(int64_t, max_cells, int64_t{16} << 20,
          "Largest grid accepted, width x height cells; beyond it INVALID_ARGUMENT with reason LIMIT_EXCEEDED.");
ABSL_FLAG(int64_t, max_goals, 10000, "Most goals in one request (LIMIT_EXCEEDED beyond).");
ABSL_FLAG(int64_t, max_robots, 1000, "Most robots in one request (LIMIT_EXCEEDED beyond).");
ABSL_FLAG(int64_t, max_message_bytes, int64_t{64} << 20,
          "Largest request or response message, bytes. A larger request: RESOURCE_EXHAUSTED from gRPC; a larger "
          "response: INVALID_ARGUMENT with reason RESPONSE_TOO_LARGE, before it is sent.");
ABSL_FLAG(int, max_concurrent_solves, 0,
          "Solves running at once; more get RESOURCE_EXHAUSTED with RetryInfo. 0: one per hardware thread.");
ABSL_FLAG(int64_t, retry_delay_ms, 250, "The retry delay RetryInfo suggests when the server is saturated, ms.");
ABSL_FLAG(int64_t, cache_bytes, int64_t{512} << 20, "Bound on the planning core's field cache (FMM fields), bytes.");
ABSL_FLAG(int64_t, request_memory_bytes, int64_t{256} << 20,
          "Bound on one request's buffers outside the field cache (the travel table's distances and descent trees, "
          "its marches and scratch), bytes; a request beyond it is INVALID_ARGUMENT with reason LIMIT_EXCEEDED. "
          "0: no bound.");
ABSL_FLAG(bool, auto_local_search, true,
          "AUTO also runs LS, the local search over the cluster order (about twice AUTO's time on the default "
          "scenario for a 0.5-5 % shorter mission); false: AUTO compares the 17 strategies only.");
ABSL_FLAG(int64_t, map_cache_bytes, int64_t{256} << 20,
          "Bound on the map cache (grids by digest, for the digest handshake), bytes; LRU.");
ABSL_FLAG(double, drain_delay_s, 1.0,
          "On SIGTERM/SIGINT: seconds between reporting NOT_SERVING on health and stopping to accept calls.");
ABSL_FLAG(double, drain_grace_s, 10.0,
          "On SIGTERM/SIGINT: seconds in-flight calls get to finish before they (and open health watches) are "
          "cancelled.");
ABSL_FLAG(std::string, tls_cert, "", "PEM certificate chain; with --tls_key serves TLS instead of plaintext.");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of --tls_cert.");
ABSL_FLAG(std::string, tls_client_ca, "",
          "PEM CA bundle; when given, clients must present a certificate it signed (mutual TLS).");
ABSL_FLAG(std::string, http_listen, "",
          "HTTP/JSON address HOST:PORT for POST /v1/<rpc> (the google.api.http routes); empty turns it off; port 0 "
          "picks a free port (see --http_port_file).");
ABSL_FLAG(std::string, http_port_file, "", "If set, write the bound HTTP/JSON port (one decimal line) to this file.");
ABSL_FLAG(int, http_threads, 8, "HTTP/JSON requests served at once (each waits for its gRPC call).");
ABSL_FLAG(bool, reflection, false, "Serve grpc.reflection.v1alpha server reflection.");
ABSL_FLAG(bool, log_json, false, "Log JSON lines instead of text.");

namespace {

bool WritePortFile(const std::string& path, int port) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    if (!out) return false;
    out << port << "\n";
    if (!out) return false;
  }
  return std::rename(temporary.c_str(), path.c_str()) == 0;
}

std::chrono::milliseconds Seconds(double seconds) {
  if (!(seconds > 0)) return std::chrono::milliseconds(0);
  return std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000.0));
}

}  // namespace

int main(int argc, char** argv) {
  relayplan::KeepFreedMemoryForReuse();
  absl::SetProgramUsageMessage(
      "the stateless gRPC planning service for robot relay-chain deployment\n"
      "(relayplan.v1.DeploymentPlanner, grpc.health.v1, optional reflection and Prometheus metrics).\n"
      "SIGTERM or SIGINT drains: health NOT_SERVING, --drain_delay_s, then --drain_grace_s for in-flight calls, "
      "exit 0.\n"
      "Usage: relayplan-server [--listen HOST:PORT] [--http_listen HOST:PORT] [--metrics_listen HOST:PORT] [flags]");
  // --help lists this file's flags (absl would look for a file named after
  // the program).
  absl::FlagsUsageConfig usage;
  usage.contains_help_flags = [](absl::string_view file) { return absl::StrContains(file, "server/main"); };
  usage.contains_helpshort_flags = usage.contains_help_flags;
  absl::SetFlagsUsageConfig(usage);
  absl::ParseCommandLine(argc, argv);
  relayplan::server::ConfigureLogging(absl::GetFlag(FLAGS_log_json));

  // Block the stop signals in every thread; one thread takes them with sigwait.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  relayplan::server::ServerOptions options;
  options.listen = absl::GetFlag(FLAGS_listen);
  options.metrics_listen = absl::GetFlag(FLAGS_metrics_listen);
  options.limits.max_cells = absl::GetFlag(FLAGS_max_cells);
  options.limits.max_goals = absl::GetFlag(FLAGS_max_goals);
  options.limits.max_robots = absl::GetFlag(FLAGS_max_robots);
  options.max_message_bytes = absl::GetFlag(FLAGS_max_message_bytes);
  options.max_concurrent_solves = absl::GetFlag(FLAGS_max_concurrent_solves);
  options.retry_delay = std::chrono::milliseconds(absl::GetFlag(FLAGS_retry_delay_ms));
  options.cache_bytes = absl::GetFlag(FLAGS_cache_bytes);
  options.map_cache_bytes = absl::GetFlag(FLAGS_map_cache_bytes);
  options.request_memory_bytes = absl::GetFlag(FLAGS_request_memory_bytes);
  options.auto_local_search = absl::GetFlag(FLAGS_auto_local_search);
  options.drain_delay = Seconds(absl::GetFlag(FLAGS_drain_delay_s));
  options.drain_grace = Seconds(absl::GetFlag(FLAGS_drain_grace_s));
  options.tls_cert = absl::GetFlag(FLAGS_tls_cert);
  options.tls_key = absl::GetFlag(FLAGS_tls_key);
  options.tls_client_ca = absl::GetFlag(FLAGS_tls_client_ca);
  options.reflection = absl::GetFlag(FLAGS_reflection);
  options.http_listen = absl::GetFlag(FLAGS_http_listen);
  options.http_threads = absl::GetFlag(FLAGS_http_threads);

  auto server = relayplan::server::PlannerServer::Start(options);
  if (!server.ok()) {
    relayplan::server::LogEvent("start_failed").Add("error", server.status().ToString()).Error();
    return 1;
  }
  const std::string port_file = absl::GetFlag(FLAGS_port_file);
  if (!port_file.empty() && !WritePortFile(port_file, (*server)->port())) {
    relayplan::server::LogEvent("start_failed").Add("error", "cannot write --port_file " + port_file).Error();
    return 1;
  }
  const std::string metrics_port_file = absl::GetFlag(FLAGS_metrics_port_file);
  if (!metrics_port_file.empty() && (*server)->metrics_port() != 0 &&
      !WritePortFile(metrics_port_file, (*server)->metrics_port())) {
    relayplan::server::LogEvent("start_failed").Add("error", "cannot write --metrics_port_file " + metrics_port_file).Error();
    return 1;
  }
  const std::string http_port_file = absl::GetFlag(FLAGS_http_port_file);
  if (!http_port_file.empty() && (*server)->http_port() != 0 &&
      !WritePortFile(http_port_file, (*server)->http_port())) {
    relayplan::server::LogEvent("start_failed").Add("error", "cannot write --http_port_file " + http_port_file).Error();
    return 1;
  }
  relayplan::server::LogEvent("serving")
      .Add("listen", options.listen)
      .Add("port", (*server)->port())
      .Add("metrics_port", (*server)->metrics_port())
      .Add("http_port", (*server)->http_port())
      .Add("tls", !options.tls_cert.empty())
      .Add("mutual_tls", !options.tls_client_ca.empty())
      .Add("reflection", options.reflection)
      .Info();

  relayplan::server::PlannerServer* running = server->get();
  std::thread signal_thread([running, stop_signals] {
    int signal_number = 0;
    sigwait(&stop_signals, &signal_number);
    relayplan::server::LogEvent("signal").Add("signal", signal_number == SIGTERM ? "SIGTERM" : "SIGINT").Info();
    running->Drain();
  });
  running->Wait();
  signal_thread.join();
  server->reset();
  relayplan::server::LogEvent("stopped").Add("clean", true).Info();
  return 0;
}
