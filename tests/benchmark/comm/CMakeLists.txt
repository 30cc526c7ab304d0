relayplan_cc_benchmark(NAME comm_benchmark
  SRCS line_of_sight_benchmark.cc
  DEPS relayplan::comm relayplan::grid)
