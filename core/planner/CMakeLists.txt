# relayplan::planner: the Pipeline (the one sequence of Algorithm 1's stages,
# AUTO included) and the one-call facade over it.
# relayplan::planner_requests: the Pipeline's request and result values only.
relayplan_cc_library(NAME planner_requests
  HDRS requests.h
  DEPS relayplan::plan relayplan::order relayplan::relay relayplan::common)

relayplan_cc_library(NAME planner
  HDRS pipeline.h planner.h
  SRCS pipeline.cc planner.cc
  DEPS relayplan::planner_requests relayplan::team relayplan::mission relayplan::travel relayplan::order relayplan::relay relayplan::fmm relayplan::comm
       relayplan::grid relayplan::common absl::status absl::statusor Threads::Threads
  PRIVATE_DEPS absl::strings)
