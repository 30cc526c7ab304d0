# relayplan-dispatch (issue 14): a reference VDA 5050 master control running
# a plan's task graph over MQTT (libmosquitto, Debian libmosquitto-dev).
# Without libmosquitto the dispatcher and its end-to-end test are skipped.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(MOSQUITTO QUIET IMPORTED_TARGET libmosquitto)
endif()
if(NOT MOSQUITTO_FOUND)
  message(STATUS "libmosquitto not found (docker/install-deps.sh installs libmosquitto-dev): relayplan-dispatch is not built")
  return()
endif()

find_package(nlohmann_json 3.11 REQUIRED)  # Debian nlohmann-json3-dev

relayplan_cc_library(NAME vehicle_state
  HDRS vehicle_state.h
  SRCS vehicle_state.cc
  DEPS absl::status absl::statusor
  PRIVATE_DEPS relayplan::common nlohmann_json::nlohmann_json absl::strings)

add_executable(relayplan-dispatch main.cc)
target_link_libraries(relayplan-dispatch PRIVATE relayplan::vehicle_state relayplan::vda5050 relayplan::api
                      PkgConfig::MOSQUITTO absl::strings absl::str_format)
relayplan_warnings(relayplan-dispatch)
