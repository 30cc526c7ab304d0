# Server-infrastructure tests: the server's components on their own, and the
# real relayplan-server binary on 127.0.0.1 (label "integration").
relayplan_cc_test(NAME server_components_test
  SRCS server_components_test.cc
  DEPS relayplan::server_components relayplan::api
  LABELS integration)

relayplan_cc_test(NAME server_integration_test
  SRCS server_integration_test.cc
  DEPS relayplan::proto relayplan::grpc_health_proto relayplan::grpc_reflection_proto gRPC::grpc++
  LABELS integration
  TIMEOUT 120)
target_compile_definitions(server_integration_test PRIVATE
  RELAYPLAN_SERVER_BINARY="$<TARGET_FILE:relayplan-server>")
add_dependencies(server_integration_test relayplan-server)

# The planning RPCs on the default scenario (chained vs one-shot, AUTO, bad
# input, load, SIGTERM under load, re-planning). Smaller scenarios when built
# with RELAYPLAN_SANITIZE.
relayplan_cc_test(NAME planning_integration_test
  SRCS planning_integration_test.cc
  DEPS relayplan::api relayplan::proto relayplan::grid relayplan::mission relayplan::comm relayplan::grpc_health_proto
       gRPC::grpc++
  LABELS integration
  TIMEOUT 240)
target_compile_definitions(planning_integration_test PRIVATE
  RELAYPLAN_SERVER_BINARY="$<TARGET_FILE:relayplan-server>"
  $<$<OR:$<BOOL:${RELAYPLAN_SANITIZE}>,$<BOOL:${RELAYPLAN_TSAN}>>:RELAYPLAN_SANITIZED=1>)
add_dependencies(planning_integration_test relayplan-server)

# A non-C++ client: Debian's python3-grpcio (/usr/bin/python3, not a pyenv
# python) with stubs generated from proto/ at test time. Exit 77 = skipped
# (grpcio or grpc_tools missing).
add_test(NAME python_client_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_client_test.py
          $<TARGET_FILE:relayplan-server> ${PROJECT_SOURCE_DIR}/proto)
set_tests_properties(python_client_test PROPERTIES LABELS integration TIMEOUT 120 SKIP_RETURN_CODE 77)

# Load: 8 clients x 50 mixed requests through the real server (label "load";
# ctest -L load runs it alone; RELAYPLAN_LOAD_CLIENTS / _REQUESTS scale it).
relayplan_cc_test(NAME load_test
  SRCS load_test.cc
  DEPS relayplan::api relayplan::proto relayplan::grid gRPC::grpc++
  LABELS "integration;load"
  TIMEOUT 600)
target_compile_definitions(load_test PRIVATE
  RELAYPLAN_SERVER_BINARY="$<TARGET_FILE:relayplan-server>"
  $<$<OR:$<BOOL:${RELAYPLAN_SANITIZE}>,$<BOOL:${RELAYPLAN_TSAN}>>:RELAYPLAN_SANITIZED=1>)
add_dependencies(load_test relayplan-server)

# Admission, unparsable bytes and oversized responses through an in-process
# gRPC server on 127.0.0.1 (issue 15).
relayplan_cc_test(NAME server_hardening_test
  SRCS server_hardening_test.cc
  DEPS relayplan::server_runtime relayplan::api relayplan::proto gRPC::grpc++
  LABELS integration)
