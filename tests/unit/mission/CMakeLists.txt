relayplan_cc_test(NAME mission_test
  SRCS mission_test.cc
  DEPS relayplan::planner relayplan::mission)
relayplan_cc_test(NAME travel_table_test
  SRCS travel_table_test.cc
  DEPS relayplan::planner relayplan::mission relayplan::relay relayplan::comm relayplan::grid)
relayplan_cc_test(NAME lower_bound_test
  SRCS lower_bound_test.cc
  DEPS relayplan::planner relayplan::mission relayplan::grid)
