# relayplan::mission: event-driven execution of a cluster order, the plan
# validator and the mission-time lower bound (paper Sect. 5.1 and 6).
# relayplan::plan: the plan's value types (robots, schedules, tasks) and their
# names, shared by core/team, the executor, core/vda5050 and proto/api.
relayplan_cc_library(NAME plan
  HDRS plan.h
  SRCS plan.cc
  DEPS relayplan::relay relayplan::common absl::span)

# relayplan::task_graph: a plan's task graph, its earliest-start schedule and
# the schedule derived from it (task_graph.h); shared by the executor, the
# validator and core/vda5050, which therefore does not link the executor.
relayplan_cc_library(NAME task_graph
  HDRS task_graph.h
  SRCS task_graph.cc
  DEPS relayplan::plan relayplan::common absl::status absl::statusor absl::span
  PRIVATE_DEPS relayplan::fmm absl::strings)

relayplan_cc_library(NAME mission
  HDRS delay_simulator.h dispatch_policy.h executor.h lower_bound.h plan_validator.h
  SRCS delay_simulator.cc dispatch_policy.cc executor.cc lower_bound.cc plan_validator.cc
  DEPS relayplan::plan relayplan::task_graph relayplan::team relayplan::travel relayplan::relay relayplan::order relayplan::allocate relayplan::fmm relayplan::comm relayplan::grid
       relayplan::common relayplan::memory_budget Eigen3::Eigen absl::status absl::statusor absl::span
       absl::flat_hash_map
  PRIVATE_DEPS absl::strings)
