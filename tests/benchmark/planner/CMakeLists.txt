relayplan_cc_benchmark(NAME planner_benchmark
  SRCS planner_benchmark.cc
  DEPS relayplan::planner relayplan::grid absl::strings)
