# relayplan::planner: the Pipeline (the one sequence of Algorithm 1's stages,
# AUTO included) and the one-call facade over it.
relayplan_cc_library(NAME planner
  HDRS pipeline.h planner.h
  SRCS pipeline.cc planner.cc
  DEPS relayplan::team relayplan::mission relayplan::order relayplan::relay relayplan::fmm relayplan::comm
       relayplan::grid relayplan::common absl::status absl::statusor Threads::Threads
  PRIVATE_DEPS absl::strings)
