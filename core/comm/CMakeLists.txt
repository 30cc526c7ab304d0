# relayplan::comm: communication models (line of sight) and coverage areas.
relayplan_cc_library(NAME comm
  HDRS communication_model.h line_of_sight_model.h
  SRCS communication_model.cc line_of_sight_model.cc
  DEPS relayplan::grid absl::status absl::statusor absl::span absl::strings
  PRIVATE_DEPS absl::inlined_vector)
