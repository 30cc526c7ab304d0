relayplan_cc_test(NAME planner_test
  SRCS planner_test.cc pipeline_test.cc
  DEPS relayplan::planner relayplan::grid)
