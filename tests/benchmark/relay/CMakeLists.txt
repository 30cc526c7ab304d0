relayplan_cc_benchmark(NAME relay_benchmark
  SRCS relay_benchmark.cc
  DEPS relayplan::relay relayplan::grid absl::strings absl::flat_hash_map)
