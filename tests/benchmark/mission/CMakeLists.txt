relayplan_cc_benchmark(NAME mission_grid_benchmark
  SRCS mission_grid_benchmark.cc
  DEPS relayplan::planner relayplan::mission relayplan::grid absl::strings)
