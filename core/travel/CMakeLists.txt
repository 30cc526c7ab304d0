# relayplan::travel: the travel table of a tree (FMM distances and paths
# between its BS, relay positions and goals) and the order stage's cluster
# costs read from it.
relayplan_cc_library(NAME travel
  HDRS travel_table.h travel_costs.h
  SRCS travel_table.cc travel_costs.cc
  DEPS relayplan::fmm relayplan::order relayplan::relay relayplan::grid relayplan::common relayplan::memory_budget
       Eigen3::Eigen absl::flat_hash_map absl::status absl::statusor absl::span
  PRIVATE_DEPS absl::strings)
