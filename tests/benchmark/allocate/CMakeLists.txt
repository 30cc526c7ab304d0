relayplan_cc_benchmark(NAME allocate_linear_assignment_benchmark
  SRCS linear_assignment_benchmark.cc
  DEPS relayplan::allocate)
