relayplan_cc_test(NAME grid_test
  SRCS occupancy_grid_test.cc grid_digest_test.cc map_loader_test.cc scenarios_test.cc
  DEPS relayplan::grid relayplan::grid_digest PNG::PNG)
# Replaces malloc to see what the loaders ask for: not under the sanitizers.
if(NOT RELAYPLAN_SANITIZE AND NOT RELAYPLAN_TSAN)
  relayplan_cc_test(NAME grid_memory_test
    SRCS map_loader_memory_test.cc
    DEPS relayplan::grid PNG::PNG)
endif()
