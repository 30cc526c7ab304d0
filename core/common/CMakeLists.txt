relayplan_cc_library(NAME common
  HDRS bad_input.h geometry.h parallel_for.h stage_timing.h status_macros.h stop_condition.h thread_pool.h
  SRCS bad_input.cc thread_pool.cc
  DEPS absl::status absl::statusor absl::strings absl::cord Threads::Threads)

relayplan_cc_library(NAME allocator_tuning
  HDRS allocator_tuning.h
  SRCS allocator_tuning.cc)

relayplan_cc_library(NAME memory_budget
  HDRS memory_budget.h
  SRCS memory_budget.cc
  DEPS absl::status
  PRIVATE_DEPS absl::strings)
