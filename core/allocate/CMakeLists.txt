relayplan_cc_library(NAME allocate
  HDRS linear_assignment.h relay_priority.h reassign.h
  SRCS linear_assignment.cc relay_priority.cc reassign.cc
  DEPS relayplan::common Eigen3::Eigen absl::status absl::statusor absl::strings absl::span)
