relayplan_cc_test(NAME mission_test
  SRCS mission_test.cc
  DEPS relayplan::planner relayplan::mission)
