# Install and export rules: `cmake --install build --prefix P`, then
# find_package(relayplan CONFIG COMPONENTS ...) with CMAKE_PREFIX_PATH=P gives
#   component core    relayplan::<stage> for every library of core/ (grid, fmm,
#                     comm, relay, order, allocate, mission, team, planner, ...);
#                     needs abseil, Eigen3, yaml-cpp, libpng, OpenSSL; no
#                     protobuf, gRPC or prometheus
#   component client  relayplan::client (the C++ client library: digest
#                     handshake, deadlines, retries, status details) with
#                     relayplan::proto and the generated relayplan.v1 messages;
#                     needs protobuf, gRPC, abseil, OpenSSL; no core but
#                     the `shared` set below
# Both load the export set `shared` first: the libraries of core/ that
# relayplan::proto links too (relayplan::grid_digest and
# relayplan::json_string, the one digest and JSON string implementations;
# OpenSSL and the standard library only), so neither component needs the other.
# Without COMPONENTS both are loaded. Headers keep their repository paths
# (include/core/grid/occupancy_grid.h, include/client/...,
# include/relayplan/v1/grid.pb.h). Static libraries only.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(RELAYPLAN_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/relayplan)

# Every library target defined below `dir` (core/ holds libraries only).
function(relayplan_library_targets dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(subdir ${subdirs})
    relayplan_library_targets(${subdir} more)
    list(APPEND targets ${more})
  endforeach()
  set(libraries)
  foreach(target ${targets})
    get_target_property(type ${target} TYPE)
    if(type MATCHES "^(STATIC|INTERFACE)_LIBRARY$")
      list(APPEND libraries ${target})
    endif()
  endforeach()
  set(${out} ${libraries} PARENT_SCOPE)
endfunction()

# The include folders of the build (the source top, the generated code) hold
# for the build only; installed, every header is below include/.
function(relayplan_relocate_includes target)
  get_target_property(type ${target} TYPE)
  foreach(property INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
    get_target_property(dirs ${target} ${property})
    if(NOT dirs)
      continue()
    endif()
    set(relocated)
    foreach(dir ${dirs})
      if(dir MATCHES "^\\$<")
        list(APPEND relocated "${dir}")
      else()
        list(APPEND relocated "$<BUILD_INTERFACE:${dir}>")
      endif()
    endforeach()
    if(property STREQUAL "INTERFACE_INCLUDE_DIRECTORIES")
      list(APPEND relocated "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
    endif()
    set_target_properties(${target} PROPERTIES ${property} "${relocated}")
  endforeach()
endfunction()

# Exported names drop the relayplan_ prefix: relayplan_grid -> relayplan::grid.
# A sanitizer build's libraries need its runtime in the consumer's link too.
function(relayplan_install_component component)
  foreach(target ${ARGN})
    relayplan_relocate_includes(${target})
    if(RELAYPLAN_SANITIZE OR RELAYPLAN_FUZZ)
      target_link_options(${target} INTERFACE -fsanitize=address,undefined)
    elseif(RELAYPLAN_TSAN)
      target_link_options(${target} INTERFACE -fsanitize=thread)
    endif()
    string(REGEX REPLACE "^relayplan_" "" exported ${target})
    set_target_properties(${target} PROPERTIES EXPORT_NAME ${exported})
  endforeach()
  install(TARGETS ${ARGN} EXPORT relayplan-${component}-targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ${component}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT relayplan-${component}-targets NAMESPACE relayplan::
    DESTINATION ${RELAYPLAN_INSTALL_CMAKEDIR} COMPONENT ${component})
endfunction()

# Libraries of core/ that the client component links as well.
set(RELAYPLAN_SHARED_TARGETS relayplan_grid_digest relayplan_json_string)
relayplan_install_component(shared ${RELAYPLAN_SHARED_TARGETS})

relayplan_library_targets(${PROJECT_SOURCE_DIR}/core RELAYPLAN_CORE_TARGETS)
list(REMOVE_ITEM RELAYPLAN_CORE_TARGETS ${RELAYPLAN_SHARED_TARGETS})
relayplan_install_component(core ${RELAYPLAN_CORE_TARGETS})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/core COMPONENT core
  FILES_MATCHING PATTERN "*.h")

relayplan_install_component(client
  relayplan_proto_generated relayplan_grpc_health_proto relayplan_proto relayplan_client)
install(FILES ${PROJECT_SOURCE_DIR}/client/deployment_planner_client.h ${PROJECT_SOURCE_DIR}/client/status_text.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/client COMPONENT client)
install(FILES ${PROJECT_SOURCE_DIR}/proto/grid_digest.h ${PROJECT_SOURCE_DIR}/proto/message_json.h
              ${PROJECT_SOURCE_DIR}/proto/status_details.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/proto COMPONENT client)
# Generated headers: relayplan/v1/*.pb.h, google/rpc/*.pb.h, grpc/health/v1/*.pb.h.
foreach(generated ${PROJECT_BINARY_DIR}/proto/relayplan ${PROJECT_BINARY_DIR}/proto/relayplan_proto_generated_gen/
                  ${PROJECT_BINARY_DIR}/proto/relayplan_grpc_health_proto_gen/)
  install(DIRECTORY ${generated} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT client
    FILES_MATCHING PATTERN "*.pb.h")
endforeach()

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/relayplanConfig.cmake.in
  ${PROJECT_BINARY_DIR}/relayplanConfig.cmake INSTALL_DESTINATION ${RELAYPLAN_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/relayplanConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/relayplanConfig.cmake ${PROJECT_BINARY_DIR}/relayplanConfigVersion.cmake
  DESTINATION ${RELAYPLAN_INSTALL_CMAKEDIR} COMPONENT core)
