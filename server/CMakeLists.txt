# relayplan-server and its components. Only deployment_planner_service.cc,
# server_runner.cc, http_gateway.cc, status_conversion.cc, call_budget.cc and main.cc include
# gRPC headers; the rest is plain C++ on absl and protobuf messages.
relayplan_cc_library(NAME server_components
  HDRS concurrency_limiter.h json_log.h map_cache.h request_limits.h
       server_metrics.h status_conversion.h call_budget.h
  SRCS concurrency_limiter.cc json_log.cc map_cache.cc request_limits.cc
       server_metrics.cc status_conversion.cc call_budget.cc
  DEPS relayplan::api relayplan::proto relayplan::planner relayplan::relay relayplan::comm relayplan::fmm relayplan::grid relayplan::common absl::flat_hash_map absl::flat_hash_set
       absl::str_format absl::strings absl::status absl::statusor gRPC::grpc++ prometheus-cpp::pull
       prometheus-cpp::core spdlog::spdlog
  PRIVATE_DEPS relayplan::json_string)

# The HTTP/JSON gateway (civetweb, Debian libcivetweb-dev; also what
# prometheus-cpp's exposer runs on): forwards to the service in-process.
find_path(RELAYPLAN_CIVETWEB_INCLUDE civetweb.h REQUIRED)
find_library(RELAYPLAN_CIVETWEB_LIBRARY civetweb REQUIRED)
relayplan_cc_library(NAME http_gateway
  HDRS http_gateway.h
  SRCS http_gateway.cc
  DEPS absl::status absl::statusor
  PRIVATE_DEPS relayplan::server_components relayplan::api relayplan::proto gRPC::grpc++ absl::strings
               ${RELAYPLAN_CIVETWEB_LIBRARY})
target_include_directories(relayplan_http_gateway SYSTEM PRIVATE ${RELAYPLAN_CIVETWEB_INCLUDE})

relayplan_cc_library(NAME server_runtime
  HDRS deployment_planner_service.h server_runner.h tls_files.h
  SRCS deployment_planner_service.cc server_runner.cc tls_files.cc
  DEPS relayplan::server_components gRPC::grpc++ gRPC::grpc++_reflection OpenSSL::SSL OpenSSL::Crypto
  PRIVATE_DEPS relayplan::http_gateway relayplan::allocator_tuning)

add_executable(relayplan-server main.cc)
target_link_libraries(relayplan-server PRIVATE relayplan::server_runtime relayplan::allocator_tuning absl::flags absl::flags_parse
                      absl::flags_usage absl::flags_config Threads::Threads)
relayplan_warnings(relayplan-server)
