# The client side (DESIGN.md "Layout"):
#   relayplan::client   the C++ client library of relayplan.v1.DeploymentPlanner
#                       (digest handshake, deadlines, retries, TLS, status
#                       details); depends on relayplan::proto only, no core.
#                       Only deployment_planner_client.cc includes gRPC headers.
#   relayplan::picture  SVG / PNG pictures of maps, fields, trees and plans
#                       (wire messages + libpng; no core, no gRPC)
#   relayplan::plan_viewer  the plan as one self-contained HTML page
#                       (wire messages only)
#   relayplan::relayctl_lib  relayctl's pieces (flags read by CLI11, inputs,
#                       summaries, progress, the eval command)
#   relayplan::eval     the evaluation runner (issue 12): the paper's Sect. 6
#                       grid in-process through the core facade, one CSV row
#                       per run (core + yaml-cpp; no proto, no gRPC)
#   relayctl            the CLI (DESIGN.md "The CLI contract"), one file per
#                       subcommand in relayctl/; --local runs the server's
#                       service in-process (relayplan::server_runtime) behind
#                       an in-process channel, through relayplan::client
relayplan_cc_library(NAME client
  HDRS deployment_planner_client.h status_text.h
  SRCS deployment_planner_client.cc status_text.cc
  DEPS relayplan::proto absl::status absl::statusor absl::strings
  PRIVATE_DEPS relayplan::grpc_health_proto gRPC::grpc++ absl::str_format)

relayplan_cc_library(NAME picture
  HDRS picture.h picture_font.h
  SRCS picture.cc picture_font.cc
  DEPS relayplan::proto_generated absl::status absl::statusor absl::span
  PRIVATE_DEPS PNG::PNG absl::strings absl::str_format)

# The plan viewer: plan_viewer.html is compiled in as a raw string
# (regenerated when the page changes).
set(RELAYPLAN_VIEWER_PAGE ${CMAKE_CURRENT_SOURCE_DIR}/plan_viewer.html)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RELAYPLAN_VIEWER_PAGE})
file(READ ${RELAYPLAN_VIEWER_PAGE} RELAYPLAN_VIEWER_PAGE_TEXT)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/client/plan_viewer_page.inc
  CONTENT "R\"relayplan_page(@RELAYPLAN_VIEWER_PAGE_TEXT@)relayplan_page\"\n" @ONLY)
relayplan_cc_library(NAME plan_viewer
  HDRS plan_viewer.h
  SRCS plan_viewer.cc
  DEPS relayplan::proto_generated absl::status absl::statusor
  PRIVATE_DEPS absl::strings absl::str_format)
target_include_directories(relayplan_plan_viewer PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

relayplan_cc_library(NAME eval
  HDRS eval_runner.h
  SRCS eval_runner.cc
  DEPS relayplan::common relayplan::comm relayplan::grid relayplan::order absl::status absl::statusor
  PRIVATE_DEPS relayplan::planner relayplan::mission relayplan::relay relayplan::fmm yaml-cpp absl::strings absl::str_format Threads::Threads)

relayplan_cc_library(NAME relayctl_lib
  HDRS cli_flags.h cli_inputs.h progress.h cli_output.h eval_command.h
  SRCS cli_flags.cc cli_inputs.cc progress.cc cli_output.cc eval_command.cc
  DEPS relayplan::eval relayplan::api relayplan::proto relayplan::grid relayplan::common absl::status absl::statusor
       absl::strings
  PRIVATE_DEPS relayplan::json_string CLI11::CLI11 absl::str_format Threads::Threads)

# relayctl plan --vda5050-out (issue 14)
relayplan_cc_library(NAME vda5050_out
  HDRS vda5050_out.h
  SRCS vda5050_out.cc
  DEPS relayplan::proto_generated absl::status
  PRIVATE_DEPS relayplan::api absl::strings)

add_executable(relayctl
  relayctl/main.cc relayctl/command.cc relayctl/outputs.cc relayctl/request_flags.cc relayctl/backend.cc
  relayctl/map_info.cc relayctl/map_export.cc relayctl/field.cc relayctl/relay_tree.cc relayctl/order.cc
  relayctl/allocate.cc relayctl/plan.cc relayctl/simulate.cc relayctl/health.cc)
target_link_libraries(relayctl PRIVATE CLI11::CLI11 relayplan::relayctl_lib relayplan::vda5050_out relayplan::allocator_tuning relayplan::client relayplan::picture relayplan::plan_viewer relayplan::api
                      relayplan::server_runtime spdlog::spdlog
                      relayplan::mission relayplan::comm relayplan::fmm relayplan::grid absl::str_format absl::strings Threads::Threads)
relayplan_warnings(relayctl)

if(RELAYPLAN_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/unit/client ${CMAKE_CURRENT_BINARY_DIR}/tests_unit_client)
  # tests/integration/CMakeLists.txt belongs to the server tests; relayctl's
  # end-to-end test is registered here.
  relayplan_cc_test(NAME relayctl_test
    SRCS ${PROJECT_SOURCE_DIR}/tests/integration/relayctl_test.cc
    DEPS relayplan::proto relayplan::api relayplan::grid absl::strings
    LABELS integration
    TIMEOUT 300)
  target_compile_definitions(relayctl_test PRIVATE
    RELAYCTL_BINARY="$<TARGET_FILE:relayctl>"
    RELAYPLAN_SERVER_BINARY="$<TARGET_FILE:relayplan-server>")
  add_dependencies(relayctl_test relayctl relayplan-server)
endif()
