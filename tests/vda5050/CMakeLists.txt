# Issue 14: VDA 5050 orders through the real server (label "integration").
relayplan_cc_test(NAME vda5050_api_test
  SRCS vda5050_api_test.cc
  DEPS relayplan::proto gRPC::grpc++ absl::strings
  LABELS integration
  TIMEOUT 120)
target_compile_definitions(vda5050_api_test PRIVATE
  RELAYPLAN_SERVER_BINARY="$<TARGET_FILE:relayplan-server>")
add_dependencies(vda5050_api_test relayplan-server)

if(TARGET relayplan-dispatch)
  add_executable(vda5050_check_realised check_realised.cc)
  target_link_libraries(vda5050_check_realised PRIVATE relayplan::api relayplan::mission relayplan::vda5050
                        relayplan::comm relayplan::grid absl::strings absl::str_format)
  relayplan_warnings(vda5050_check_realised)
endif()
