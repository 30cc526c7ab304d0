relayplan_cc_benchmark(NAME order_benchmark
  SRCS tour_solver_benchmark.cc
  DEPS relayplan::order)
