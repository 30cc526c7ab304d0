# The integrator's clients on the default scenario against one server:
# the C++ gRPC client and HTTP/JSON here; compare_clients.py adds the Python
# client on the same server and prints the ratios (issue 13).
relayplan_cc_benchmark(NAME client_benchmark
  SRCS client_benchmark.cc
  DEPS relayplan::client relayplan::api relayplan::proto relayplan::grid relayplan::planner gRPC::grpc++ absl::strings)
target_compile_definitions(client_benchmark PRIVATE RELAYPLAN_SERVER_BINARY="$<TARGET_FILE:relayplan-server>")
add_dependencies(client_benchmark relayplan-server)
