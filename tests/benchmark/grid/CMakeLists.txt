relayplan_cc_benchmark(NAME grid_benchmark
  SRCS grid_benchmark.cc
  DEPS relayplan::grid)
