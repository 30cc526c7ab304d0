# PlanDeployment over loopback against the in-process planner, and warm
# throughput / latency under an 8-client load (reported, not asserted).
relayplan_cc_benchmark(NAME server_benchmark
  SRCS server_benchmark.cc
  DEPS relayplan::planner relayplan::api relayplan::proto relayplan::grid relayplan::server_runtime gRPC::grpc++
       absl::strings)
target_compile_definitions(server_benchmark PRIVATE RELAYPLAN_SERVER_BINARY="$<TARGET_FILE:relayplan-server>")
add_dependencies(server_benchmark relayplan-server)
