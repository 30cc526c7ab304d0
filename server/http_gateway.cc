#include "server/http_gateway.h"

#include <civetweb.h>
#include <grpcpp/grpcpp.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "google/protobuf/arena.h"
#include "google/protobuf/duration.pb.h"
#include "google/protobuf/util/json_util.h"
#include "google/rpc/error_details.pb.h"
#include "proto/api/json.h"
#include "proto/message_json.h"
#include "proto/status_details.h"
#include "relayplan/v1/planner_service.grpc.pb.h"
#include "server/json_log.h"
#include "server/status_conversion.h"

namespace relayplan::server {
namespace {

namespace v1 = relayplan::v1;
using Clock = std::chrono::steady_clock;

struct HttpReply {
  int http_status = 200;
  std::string body;
  std::string code = "OK";  // google.rpc.Code name, for the log
  std::string request_id;
  std::string retry_after;  // seconds, for 429
  // Where the time went (the log's parse_ms, call_ms, print_ms).
  double parse_ms = 0;
  double call_ms = 0;
  double print_ms = 0;
};

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// google.rpc.Code's name ("UNKNOWN" for a number that is not a code).
std::string CodeName(int code) {
  return code >= 0 && code <= 16 ? StatusCodeName(static_cast<absl::StatusCode>(code)) : "UNKNOWN";
}

// A google.rpc.Status as the reply.
HttpReply StatusReply(const google::rpc::Status& status, int http_status = 0) {
  HttpReply reply;
  reply.http_status = http_status != 0 ? http_status : HttpStatusForCode(status.code());
  reply.code = CodeName(status.code());
  absl::StatusOr<std::string> json = api::ToJson(status, /*pretty=*/false);
  reply.body = json.ok() ? *std::move(json)
                         : absl::StrCat(R"({"code":)", status.code(), R"(,"message":"details not printable"})");
  if (const auto retry = FindDetail<google::rpc::RetryInfo>(status); retry.has_value()) {
    const double seconds = retry->retry_delay().seconds() + retry->retry_delay().nanos() / 1e9;
    reply.retry_after = absl::StrCat(std::max<int64_t>(1, static_cast<int64_t>(std::ceil(seconds))));
  }
  return reply;
}

HttpReply ErrorReply(const absl::Status& status, int http_status = 0) {
  return StatusReply(ToRpcStatus(status), http_status);
}

absl::Status BadBody(std::string_view description) {
  absl::Status status = ErrorWithInfo(absl::StatusCode::kInvalidArgument,
                                      absl::StrCat("body: ", std::string(description)), error_reason::kInvalidArgument);
  google::rpc::BadRequest bad;
  google::rpc::BadRequest::FieldViolation* violation = bad.add_field_violations();
  violation->set_field("body");
  violation->set_description(std::string(description));
  AttachDetail(status, bad);
  return status;
}

std::string Header(mg_connection* connection, const char* name) {
  const char* value = mg_get_header(connection, name);
  return value == nullptr ? std::string() : std::string(value);
}

// The query parameter `name`, URL-decoded; empty when absent.
std::string QueryParameter(const mg_request_info& info, const char* name) {
  if (info.query_string == nullptr) return {};
  char value[128];
  const int length = mg_get_var(info.query_string, std::strlen(info.query_string), name, value, sizeof value);
  return length > 0 ? std::string(value, static_cast<size_t>(length)) : std::string();
}

bool PrintableHeaderValue(std::string_view value) {
  if (value.empty() || value.size() > 128) return false;
  for (const char c : value) {
    if (c < 0x21 || c > 0x7e) return false;
  }
  return true;
}

// One route: parse the JSON body into the request, forward it, print the
// response.
using Forward = std::function<HttpReply(const std::string& body, grpc::ClientContext& context)>;

template <typename Request, typename Response>
Forward MakeForward(v1::DeploymentPlanner::Stub* stub,
                    grpc::Status (v1::DeploymentPlanner::Stub::*rpc)(grpc::ClientContext*, const Request&, Response*),
                    int64_t max_message_bytes) {
  return [stub, rpc, max_message_bytes](const std::string& body, grpc::ClientContext& context) -> HttpReply {
    const Clock::time_point parse_start = Clock::now();
    Request request;
    if (absl::Status parsed = api::FromJson(body, request); !parsed.ok()) {
      return ErrorReply(BadBody(std::string(parsed.message())));
    }
    const size_t bytes = request.ByteSizeLong();
    if (bytes > static_cast<size_t>(max_message_bytes)) {
      return ErrorReply(ErrorWithInfo(absl::StatusCode::kResourceExhausted,
                                      absl::StrCat("request of ", bytes, " bytes exceeds the message limit of ",
                                                   max_message_bytes, " bytes (--max_message_bytes)"),
                                      error_reason::kLimitExceeded),
                        413);
    }
    // On an arena: a plan's response holds ~10^5 path-point messages, which
    // the heap would allocate and free one by one.
    google::protobuf::Arena arena;
    Response& response = *google::protobuf::Arena::CreateMessage<Response>(&arena);
    const double parse_ms = MillisecondsSince(parse_start);
    const Clock::time_point call_start = Clock::now();
    const grpc::Status status = (stub->*rpc)(&context, request, &response);
    HttpReply reply;
    reply.parse_ms = parse_ms;
    reply.call_ms = MillisecondsSince(call_start);
    const auto& initial = context.GetServerInitialMetadata();
    if (auto it = initial.find("x-request-id"); it != initial.end()) {
      reply.request_id.assign(it->second.data(), it->second.size());
    }
    if (!status.ok()) {
      google::rpc::Status rpc_status;
      std::optional<google::rpc::Status> parsed;
      if (!status.error_details().empty()) parsed = ParseRpcStatus(status.error_details());
      if (parsed.has_value() && parsed->code() == static_cast<int>(status.error_code())) {
        rpc_status = *std::move(parsed);
      } else {
        rpc_status.set_code(static_cast<int>(status.error_code()));
        rpc_status.set_message(status.error_message());
      }
      HttpReply error = StatusReply(rpc_status);
      error.request_id = std::move(reply.request_id);
      error.parse_ms = reply.parse_ms;
      error.call_ms = reply.call_ms;
      return error;
    }
    const Clock::time_point print_start = Clock::now();
    reply.body = MessageToJsonFast(response);  // util's printer takes seconds on a big plan
    reply.print_ms = MillisecondsSince(print_start);
    return reply;
  };
}

}  // namespace

std::optional<std::chrono::milliseconds> ParseGrpcTimeout(std::string_view value) {
  if (value.size() < 2 || value.size() > 9) return std::nullopt;  // at most 8 digits (gRPC spec)
  const char unit = value.back();
  int64_t amount = 0;
  for (const char c : value.substr(0, value.size() - 1)) {
    if (c < '0' || c > '9') return std::nullopt;
    amount = amount * 10 + (c - '0');
  }
  double ms = 0;
  switch (unit) {
    case 'H': ms = amount * 3600e3; break;
    case 'M': ms = amount * 60e3; break;
    case 'S': ms = amount * 1e3; break;
    case 'm': ms = static_cast<double>(amount); break;
    case 'u': ms = amount / 1e3; break;
    case 'n': ms = amount / 1e6; break;
    default: return std::nullopt;
  }
  return std::chrono::milliseconds(static_cast<int64_t>(std::ceil(ms)));
}

int HttpStatusForCode(int code) {
  switch (code) {
    case 0: return 200;
    case 1: return 499;
    case 3: return 400;
    case 4: return 504;
    case 5: return 404;
    case 6: return 409;
    case 7: return 403;
    case 8: return 429;
    case 9: return 400;
    case 10: return 409;
    case 11: return 400;
    case 12: return 501;
    case 14: return 503;
    case 16: return 401;
    default: return 500;  // UNKNOWN, INTERNAL, DATA_LOSS
  }
}

struct HttpGateway::Impl {
  HttpGatewayOptions options;
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::DeploymentPlanner::Stub> stub;
  std::map<std::string, Forward, std::less<>> routes;
  mg_context* context = nullptr;

  static int Handle(mg_connection* connection, void* data) {
    return static_cast<Impl*>(data)->Serve(connection);
  }

  int Serve(mg_connection* connection) {
    const Clock::time_point start = Clock::now();
    const mg_request_info& info = *mg_get_request_info(connection);
    const std::string path = info.local_uri != nullptr ? info.local_uri : "";
    const std::string verb = info.request_method != nullptr ? info.request_method : "";
    // civetweb's workers run on small fixed stacks (its USE_STACK_SIZE), too
    // small for protobuf's JSON converter and descriptor building: the
    // request is served on a thread with the default stack.
    HttpReply reply;
    std::thread worker([&] { reply = Dispatch(connection, info, path, verb); });
    worker.join();
    Send(connection, reply);
    LogEvent event("http");
    event.Add("verb", verb)
        .Add("path", path.substr(0, 100))
        .Add("status", reply.http_status)
        .Add("code", reply.code)
        .Add("ms", MillisecondsSince(start))
        .Add("parse_ms", reply.parse_ms)
        .Add("call_ms", reply.call_ms)
        .Add("print_ms", reply.print_ms)
        .Add("bytes", static_cast<int64_t>(reply.body.size()))
        .Add("peer", absl::StrCat(info.remote_addr, ":", info.remote_port));
    if (!reply.request_id.empty()) event.Add("request_id", reply.request_id);
    if (reply.http_status >= 500) {
      event.Error();
    } else {
      event.Info();
    }
    return 1;
  }

  HttpReply Dispatch(mg_connection* connection, const mg_request_info& info, const std::string& path,
                     const std::string& verb) {
    const auto route = routes.find(path);
    if (route == routes.end()) {
      return ErrorReply(absl::NotFoundError(
          absl::StrCat("no route ", path.substr(0, 100),
                       "; POST /v1/computeRelayTree, /v1/orderClusters, /v1/allocate or /v1/planDeployment")));
    }
    if (verb != "POST") return ErrorReply(absl::UnimplementedError(absl::StrCat(path, " takes POST")), 405);

    const int64_t max_body = options.max_body_bytes;
    if (info.content_length > max_body) return TooLarge(info.content_length, max_body);
    std::string body;
    if (info.content_length > 0) body.reserve(static_cast<size_t>(info.content_length));
    char buffer[64 * 1024];
    while (true) {
      const int read = mg_read(connection, buffer, sizeof buffer);
      if (read <= 0) break;
      body.append(buffer, static_cast<size_t>(read));
      if (static_cast<int64_t>(body.size()) > max_body) return TooLarge(static_cast<int64_t>(body.size()), max_body);
    }

    std::chrono::milliseconds deadline = options.default_deadline;
    bool named = false;
    if (const std::string header = Header(connection, "grpc-timeout"); !header.empty()) {
      const std::optional<std::chrono::milliseconds> parsed = ParseGrpcTimeout(header);
      if (!parsed.has_value()) {
        return ErrorReply(BadField("grpc-timeout", "must be digits and a unit H, M, S, m, u or n (e.g. 500m)"));
      }
      deadline = *parsed;
      named = true;
    }
    if (const std::string query = QueryParameter(info, "timeout"); !query.empty()) {
      google::protobuf::Duration duration;
      const std::string quoted = absl::StrCat("\"", query, "\"");
      if (!google::protobuf::util::JsonStringToMessage(quoted, &duration).ok() || duration.seconds() < 0 ||
          duration.nanos() < 0) {
        return ErrorReply(BadField("timeout", "must be a non-negative duration such as 2.5s"));
      }
      const std::chrono::milliseconds from_query(duration.seconds() * 1000 + (duration.nanos() + 999999) / 1000000);
      deadline = named ? std::min(deadline, from_query) : from_query;
    }

    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + deadline);
    if (const std::string id = Header(connection, "x-request-id"); PrintableHeaderValue(id)) {
      context.AddMetadata("x-request-id", id);
    }
    if (const std::string digest = Header(connection, "x-map-digest"); PrintableHeaderValue(digest)) {
      context.AddMetadata("x-map-digest", digest);
    }
    return route->second(body, context);
  }

  static absl::Status BadField(std::string_view field, std::string_view description) {
    absl::Status status = ErrorWithInfo(absl::StatusCode::kInvalidArgument, absl::StrCat(std::string(field), ": ", std::string(description)),
                                        error_reason::kInvalidArgument);
    google::rpc::BadRequest bad;
    google::rpc::BadRequest::FieldViolation* violation = bad.add_field_violations();
    violation->set_field(std::string(field));
    violation->set_description(std::string(description));
    AttachDetail(status, bad);
    return status;
  }

  static HttpReply TooLarge(int64_t bytes, int64_t limit) {
    return ErrorReply(ErrorWithInfo(absl::StatusCode::kResourceExhausted,
                                    absl::StrCat("body of ", bytes, " bytes exceeds the HTTP body limit of ", limit,
                                                 " bytes"),
                                    error_reason::kLimitExceeded),
                      413);
  }

  static void Send(mg_connection* connection, const HttpReply& reply) {
    mg_response_header_start(connection, reply.http_status);
    mg_response_header_add(connection, "Content-Type", "application/json", -1);
    const std::string length = absl::StrCat(reply.body.size());
    mg_response_header_add(connection, "Content-Length", length.c_str(), -1);
    if (!reply.request_id.empty()) mg_response_header_add(connection, "x-request-id", reply.request_id.c_str(), -1);
    if (!reply.retry_after.empty()) mg_response_header_add(connection, "Retry-After", reply.retry_after.c_str(), -1);
    mg_response_header_send(connection);
    mg_write(connection, reply.body.data(), reply.body.size());
  }
};

absl::StatusOr<std::unique_ptr<HttpGateway>> HttpGateway::Start(const HttpGatewayOptions& options,
                                                                std::shared_ptr<grpc::Channel> channel) {
  if (options.listen.empty()) return absl::InvalidArgumentError("--http_listen: must be HOST:PORT");
  if (options.threads < 1) return absl::InvalidArgumentError("http threads: must be at least 1");
  if (options.default_deadline <= std::chrono::milliseconds::zero()) {
    return absl::InvalidArgumentError("http default deadline: must be positive");
  }
  static std::once_flag library_once;
  std::call_once(library_once, [] { mg_init_library(0); });

  std::unique_ptr<HttpGateway> gateway(new HttpGateway());
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  if (impl->options.max_body_bytes <= 0) impl->options.max_body_bytes = 4 * options.max_message_bytes;
  impl->channel = std::move(channel);
  impl->stub = v1::DeploymentPlanner::NewStub(impl->channel);
  v1::DeploymentPlanner::Stub* stub = impl->stub.get();
  const int64_t limit = options.max_message_bytes;
  impl->routes.emplace("/v1/computeRelayTree",
                       MakeForward(stub, &v1::DeploymentPlanner::Stub::ComputeRelayTree, limit));
  impl->routes.emplace("/v1/orderClusters", MakeForward(stub, &v1::DeploymentPlanner::Stub::OrderClusters, limit));
  impl->routes.emplace("/v1/allocate", MakeForward(stub, &v1::DeploymentPlanner::Stub::Allocate, limit));
  impl->routes.emplace("/v1/planDeployment", MakeForward(stub, &v1::DeploymentPlanner::Stub::PlanDeployment, limit));

  const std::string threads = absl::StrCat(options.threads);
  const char* civet_options[] = {"listening_ports", options.listen.c_str(), "num_threads", threads.c_str(),
                                 "enable_keep_alive", "yes", "request_timeout_ms", "600000", nullptr};
  mg_callbacks callbacks{};
  callbacks.log_message = [](const mg_connection*, const char*) { return 1; };  // ours are the "http" lines
  impl->context = mg_start(&callbacks, nullptr, civet_options);
  if (impl->context == nullptr) return absl::UnavailableError(absl::StrCat("cannot listen on --http_listen ", options.listen));
  mg_set_request_handler(impl->context, "/", &Impl::Handle, impl.get());
  mg_server_port ports[4];
  const int count = mg_get_server_ports(impl->context, 4, ports);
  if (count < 1) {
    mg_stop(impl->context);
    return absl::UnavailableError(absl::StrCat("no port bound for --http_listen ", options.listen));
  }
  gateway->port_ = ports[0].port;
  gateway->impl_ = std::move(impl);
  return gateway;
}

void HttpGateway::Stop() {
  if (impl_ != nullptr && impl_->context != nullptr) {
    mg_stop(impl_->context);
    impl_->context = nullptr;
  }
}

HttpGateway::~HttpGateway() { Stop(); }

}  // namespace relayplan::server
