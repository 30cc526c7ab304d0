relayplan_cc_test(NAME grid_test
  SRCS occupancy_grid_test.cc
  DEPS relayplan::grid)
