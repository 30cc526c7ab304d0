# relayplan-server and its components. Only deployment_planner_service.cc,
# server_runner.cc, status_conversion.cc, call_budget.cc and main.cc include
# gRPC headers; the rest is plain C++ on absl and protobuf messages.
relayplan_cc_library(NAME server_components
  HDRS concurrency_limiter.h json_log.h map_cache.h request_limits.h request_validation.h
       server_metrics.h status_conversion.h call_budget.h
  SRCS concurrency_limiter.cc json_log.cc map_cache.cc request_limits.cc request_validation.cc
       server_metrics.cc status_conversion.cc call_budget.cc
  DEPS relayplan::api relayplan::proto relayplan::planner relayplan::relay relayplan::comm relayplan::fmm relayplan::grid relayplan::common absl::flat_hash_map absl::flat_hash_set
       absl::str_format absl::strings absl::status absl::statusor gRPC::grpc++ prometheus-cpp::pull
       prometheus-cpp::core spdlog::spdlog)

relayplan_cc_library(NAME server_runtime
  HDRS deployment_planner_service.h server_runner.h
  SRCS deployment_planner_service.cc server_runner.cc
  DEPS relayplan::server_components gRPC::grpc++ gRPC::grpc++_reflection)

add_executable(relayplan-server main.cc)
target_link_libraries(relayplan-server PRIVATE relayplan::server_runtime relayplan::allocator_tuning absl::flags absl::flags_parse
                      absl::flags_usage absl::flags_config Threads::Threads)
relayplan_warnings(relayplan-server)
