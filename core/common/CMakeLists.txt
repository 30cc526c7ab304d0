relayplan_cc_library(NAME common
  HDRS bad_input.h geometry.h parallel_for.h stage_timing.h status_macros.h stop_condition.h
  SRCS bad_input.cc
  DEPS absl::status absl::statusor absl::strings absl::cord Threads::Threads)

relayplan_cc_library(NAME allocator_tuning
  HDRS allocator_tuning.h
  SRCS allocator_tuning.cc)
