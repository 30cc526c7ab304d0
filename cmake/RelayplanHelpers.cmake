# relayplan_cc_library(NAME name HDRS ... SRCS ... DEPS ...)
#   Defines the static library relayplan_<name> with the alias relayplan::<name>.
#   The include root is the repository top, so headers are included as
#   "core/<module>/<file>.h". Warnings are errors on our own targets.
function(relayplan_cc_library)
  cmake_parse_arguments(ARG "" "NAME" "HDRS;SRCS;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target relayplan_${ARG_NAME})
  if(ARG_SRCS)
    add_library(${target} STATIC ${ARG_SRCS} ${ARG_HDRS})
    target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    relayplan_warnings(${target})
  else()
    add_library(${target} INTERFACE ${ARG_HDRS})
    target_include_directories(${target} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
  endif()
  add_library(relayplan::${ARG_NAME} ALIAS ${target})
endfunction()

function(relayplan_warnings target)
  # Errors with GCC, the project's compiler; clang (the fuzz build) only warns.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  else()
    target_compile_options(${target} PRIVATE -Wall -Wextra)
  endif()
endfunction()

# relayplan_cc_test(NAME name SRCS ... DEPS ... [LABELS ...])
#   A GoogleTest binary registered with ctest (one ctest entry per binary, so
#   the suite stays quick to enumerate). Tests run from the repository top so
#   that ../shared is reachable as PROJECT_SOURCE_DIR/../shared.
function(relayplan_cc_test)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "SRCS;DEPS;LABELS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SRCS})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} relayplan::testing GTest::gtest GTest::gmock GTest::gtest_main)
  relayplan_warnings(${ARG_NAME})
  add_test(NAME ${ARG_NAME} COMMAND ${ARG_NAME} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  set_tests_properties(${ARG_NAME} PROPERTIES TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "RELAYPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}" LABELS "${ARG_LABELS}")
endfunction()

# relayplan_cc_benchmark(NAME name SRCS ... DEPS ...)
#   A Google Benchmark binary, also registered with ctest as a one-iteration
#   smoke run (label "benchmark").
function(relayplan_cc_benchmark)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;DEPS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SRCS})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} relayplan_benchmark_main benchmark::benchmark)
  relayplan_warnings(${ARG_NAME})
  add_test(NAME ${ARG_NAME}_smoke COMMAND ${ARG_NAME} --benchmark_min_time=0.0001 --benchmark_repetitions=1
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${ARG_NAME}_smoke PROPERTIES TIMEOUT 600 LABELS benchmark
    ENVIRONMENT "RELAYPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR};RELAYPLAN_BENCHMARK_SMOKE=1")
endfunction()
