relayplan_cc_library(NAME testing
  HDRS testing/status_matchers.h testing/paths.h
  DEPS relayplan::common GTest::gmock)
if(RELAYPLAN_BUILD_TESTS)
  foreach(module common grid fmm comm relay order allocate mission planner api)
    add_subdirectory(unit/${module})
  endforeach()
  add_subdirectory(integration)
endif()
if(RELAYPLAN_BUILD_BENCHMARKS)
  add_subdirectory(benchmark)
endif()
