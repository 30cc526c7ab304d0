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
  relayplan_cc_test(NAME vehicle_state_test
    SRCS vehicle_state_test.cc
    DEPS relayplan::vehicle_state)

  add_executable(vda5050_check_realised check_realised.cc)
  target_link_libraries(vda5050_check_realised PRIVATE relayplan::api relayplan::mission relayplan::vda5050
                        relayplan::comm relayplan::grid absl::strings absl::str_format)
  relayplan_warnings(vda5050_check_realised)
endif()

# relayplan-dispatch refuses serial numbers that are no MQTT topic level
# (a few seconds; no broker).
if(TARGET relayplan-dispatch)
  add_test(NAME vda5050_dispatch_bad_input
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dispatch_bad_input.sh
            --relayctl $<TARGET_FILE:relayctl> --dispatch $<TARGET_FILE:relayplan-dispatch>)
  set_tests_properties(vda5050_dispatch_bad_input PROPERTIES LABELS integration TIMEOUT 60)
endif()

# The end-to-end run on virtual VDA 5050 vehicles (label "e2e"; about a
# minute): mosquitto, relayplan-dispatch, vda-5050-lib's virtual AGVs (npm ci
# into this test's build folder). Exit 77 (mosquitto/node/npm missing) is a
# skip.
if(TARGET relayplan-dispatch)
  add_test(NAME vda5050_e2e
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/run_e2e.sh
            --relayctl $<TARGET_FILE:relayctl> --dispatch $<TARGET_FILE:relayplan-dispatch>
            --checker $<TARGET_FILE:vda5050_check_realised> --npm-dir ${CMAKE_CURRENT_BINARY_DIR}/e2e-npm
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(vda5050_e2e PROPERTIES LABELS "integration;e2e" TIMEOUT 400 SKIP_RETURN_CODE 77)
endif()
