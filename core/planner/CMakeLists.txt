# relayplan::planner: the whole of Algorithm 1 as one facade, and AUTO.
relayplan_cc_library(NAME planner
  HDRS planner.h
  SRCS planner.cc
  DEPS relayplan::mission relayplan::order relayplan::relay relayplan::fmm relayplan::comm relayplan::grid
       relayplan::common absl::status absl::statusor Threads::Threads
  PRIVATE_DEPS absl::strings)
