# Unit tests of client/ (registered from client/CMakeLists.txt).
relayplan_cc_test(NAME picture_test
  SRCS picture_test.cc
  DEPS relayplan::picture relayplan::proto_generated)

relayplan_cc_test(NAME cli_test
  SRCS cli_test.cc
  DEPS relayplan::relayctl_lib relayplan::client relayplan::api relayplan::grid)

relayplan_cc_test(NAME deployment_planner_client_test
  SRCS deployment_planner_client_test.cc
  DEPS relayplan::client relayplan::proto relayplan::grpc_health_proto gRPC::grpc++ absl::synchronization)

relayplan_cc_test(NAME eval_runner_test
  SRCS eval_runner_test.cc
  DEPS relayplan::eval relayplan::grid absl::strings absl::str_format)

relayplan_cc_test(NAME eval_command_test
  SRCS eval_command_test.cc
  DEPS relayplan::relayctl_lib relayplan::eval)
