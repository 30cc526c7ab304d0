# relayplan::vda5050: VDA 5050 2.0 orders from a plan's task graph and the
# event-driven release logic of a master control (no transport, no gRPC).
relayplan_cc_library(NAME vda5050
  HDRS orders.h fleet_release.h
  SRCS orders.cc fleet_release.cc
  DEPS relayplan::plan relayplan::task_graph relayplan::common absl::status absl::statusor absl::span
  PRIVATE_DEPS relayplan::json_string absl::strings absl::str_format)
