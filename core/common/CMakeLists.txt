relayplan_cc_library(NAME common
  HDRS bad_input.h geometry.h parallel_for.h stage_timing.h status_macros.h stop_condition.h thread_pool.h
  SRCS bad_input.cc thread_pool.cc
  DEPS absl::status absl::statusor absl::strings absl::cord Threads::Threads)

# relayplan::json_string: JSON string literals, the one implementation
# (standard library only; relayplan::proto and the server use it too).
relayplan_cc_library(NAME json_string
  HDRS json_string.h
  SRCS json_string.cc)

relayplan_cc_library(NAME allocator_tuning
  HDRS allocator_tuning.h
  SRCS allocator_tuning.cc)

relayplan_cc_library(NAME memory_budget
  HDRS memory_budget.h
  SRCS memory_budget.cc
  DEPS absl::status
  PRIVATE_DEPS absl::strings)
