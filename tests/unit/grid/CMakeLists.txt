relayplan_cc_test(NAME grid_test
  SRCS occupancy_grid_test.cc map_loader_test.cc scenarios_test.cc
  DEPS relayplan::grid PNG::PNG)
