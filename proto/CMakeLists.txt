# The API (relayplan/v1/*.proto) and the libraries around it:
#   relayplan::proto_generated  generated C++ and gRPC stubs of relayplan.v1 and
#                               google.rpc (status, error_details); no warnings
#   relayplan::proto            + the grid digest on the message, JSON printing
#                               and the absl::Status payload helpers (no core
#                               but relayplan::grid_digest and
#                               relayplan::json_string, the one digest and
#                               JSON string implementations: std/OpenSSL only)
#   relayplan::api              FromProto/ToProto with core values, JSON
#   relayplan::grpc_health_proto     client stubs of grpc.health.v1
#   relayplan::grpc_reflection_proto client stubs of grpc.reflection.v1alpha
#
# CMake 3.25's protobuf_generate derives output paths from the .proto's path
# relative to this folder, whose layout mirrors the package, so our files are
# generated as relayplan/v1/x.pb.h. Files from system folders (Debian's
# golang-github-gogo-googleapis-dev and grpc-proto) are generated with
# relayplan_generate_system_protos below, which keeps their canonical names
# (google/rpc/status.pb.h, grpc/health/v1/health.grpc.pb.h).

set(RELAYPLAN_GRPC_PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>")
set(RELAYPLAN_PROTOBUF_INCLUDE /usr/include)
if(Protobuf_INCLUDE_DIRS)
  list(GET Protobuf_INCLUDE_DIRS 0 RELAYPLAN_PROTOBUF_INCLUDE)
endif()

# relayplan_generate_system_protos(TARGET t ROOT dir FILES rel/a.proto ... [GRPC])
#   Runs protoc on files below ROOT (relative names kept) into
#   ${CMAKE_CURRENT_BINARY_DIR}/<t>_gen and adds the sources to t.
function(relayplan_generate_system_protos)
  cmake_parse_arguments(ARG "GRPC" "TARGET;ROOT" "FILES" ${ARGN})
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/${ARG_TARGET}_gen)
  file(MAKE_DIRECTORY ${out_dir})
  foreach(rel ${ARG_FILES})
    string(REGEX REPLACE "\\.proto$" "" stem ${rel})
    set(outputs ${out_dir}/${stem}.pb.h ${out_dir}/${stem}.pb.cc)
    set(args --cpp_out=${out_dir})
    if(ARG_GRPC)
      list(APPEND outputs ${out_dir}/${stem}.grpc.pb.h ${out_dir}/${stem}.grpc.pb.cc)
      list(APPEND args --grpc_out=${out_dir} --plugin=${RELAYPLAN_GRPC_PLUGIN})
    endif()
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND protobuf::protoc ${args} -I ${ARG_ROOT} -I ${RELAYPLAN_PROTOBUF_INCLUDE} ${ARG_ROOT}/${rel}
      DEPENDS ${ARG_ROOT}/${rel} protobuf::protoc gRPC::grpc_cpp_plugin
      COMMENT "Generating C++ from ${rel}"
      VERBATIM)
    target_sources(${ARG_TARGET} PRIVATE ${outputs})
  endforeach()
  target_include_directories(${ARG_TARGET} SYSTEM PUBLIC ${out_dir})
endfunction()

# --- generated code ---------------------------------------------------------
add_library(relayplan_proto_generated STATIC
  relayplan/v1/common.proto
  relayplan/v1/grid.proto
  relayplan/v1/map_info.proto
  relayplan/v1/order.proto
  relayplan/v1/plan.proto
  relayplan/v1/planner_service.proto
  relayplan/v1/relay_tree.proto)
# google/api/annotations.proto (the google.api.http routes) is imported from
# the googleapis folder; IMPORT_DIRS comes after this folder, so our output
# paths stay relayplan/v1/x.pb.h.
find_path(RELAYPLAN_GOOGLEAPIS_DIR google/rpc/status.proto
  PATHS /usr/share/gocode/src/github.com/gogo/googleapis REQUIRED NO_DEFAULT_PATH)
protobuf_generate(TARGET relayplan_proto_generated LANGUAGE cpp IMPORT_DIRS ${RELAYPLAN_GOOGLEAPIS_DIR})
protobuf_generate(TARGET relayplan_proto_generated LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  IMPORT_DIRS ${RELAYPLAN_GOOGLEAPIS_DIR}
  PLUGIN ${RELAYPLAN_GRPC_PLUGIN})
relayplan_generate_system_protos(TARGET relayplan_proto_generated ROOT ${RELAYPLAN_GOOGLEAPIS_DIR}
  FILES google/rpc/status.proto google/rpc/error_details.proto google/api/http.proto
        google/api/annotations.proto)
target_include_directories(relayplan_proto_generated SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(relayplan_proto_generated PUBLIC protobuf::libprotobuf gRPC::grpc++)
add_library(relayplan::proto_generated ALIAS relayplan_proto_generated)

find_path(RELAYPLAN_GRPC_PROTO_DIR grpc/health/v1/health.proto
  PATHS /usr/share/grpc-proto REQUIRED NO_DEFAULT_PATH)

add_library(relayplan_grpc_health_proto STATIC)
relayplan_generate_system_protos(TARGET relayplan_grpc_health_proto ROOT ${RELAYPLAN_GRPC_PROTO_DIR}
  FILES grpc/health/v1/health.proto GRPC)
target_link_libraries(relayplan_grpc_health_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
add_library(relayplan::grpc_health_proto ALIAS relayplan_grpc_health_proto)

# Client stubs only: never link together with gRPC::grpc++_reflection, which
# carries its own copy of these messages.
add_library(relayplan_grpc_reflection_proto STATIC)
relayplan_generate_system_protos(TARGET relayplan_grpc_reflection_proto ROOT ${RELAYPLAN_GRPC_PROTO_DIR}
  FILES grpc/reflection/v1alpha/reflection.proto GRPC)
target_link_libraries(relayplan_grpc_reflection_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
add_library(relayplan::grpc_reflection_proto ALIAS relayplan_grpc_reflection_proto)

# --- relayplan::proto (no core) ------------------------------------------------
relayplan_cc_library(NAME proto
  HDRS grid_digest.h message_json.h status_details.h
  SRCS grid_digest.cc message_json.cc status_details.cc
  DEPS relayplan::proto_generated absl::status absl::strings absl::cord
  PRIVATE_DEPS relayplan::grid_digest relayplan::json_string)

# --- relayplan::api (messages <-> core values) ---------------------------------
# The relay tree value types are used header-only; the order's strategy names
# and GraphOrder come from relayplan::order, the plan's names from
# relayplan::plan, the Pipeline's requests and results from
# relayplan::planner_requests (values only: api does not link the planner).
set(RELAYPLAN_API_CORE_DEPS relayplan::common relayplan::memory_budget relayplan::grid relayplan::order relayplan::plan
    relayplan::planner_requests
    relayplan::vda5050)
relayplan_cc_library(NAME api
  HDRS api/field_violations.h api/fleet_conversion.h api/grid_conversion.h api/relay_tree_conversion.h
       api/order_conversion.h api/plan_conversion.h api/request_conversion.h api/request_defaults.h api/request_limits.h api/strategy.h api/json.h
       api/vda5050_orders.h
  SRCS api/field_violations.cc api/fleet_conversion.cc api/grid_conversion.cc api/relay_tree_conversion.cc
       api/order_conversion.cc api/plan_conversion.cc api/request_conversion.cc api/request_limits.cc api/strategy.cc api/json.cc
       api/vda5050_orders.cc
  DEPS relayplan::proto ${RELAYPLAN_API_CORE_DEPS} absl::flat_hash_map absl::flat_hash_set absl::str_format absl::strings
       absl::status absl::statusor absl::time)
