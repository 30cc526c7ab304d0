relayplan_cc_test(NAME mission_test
  SRCS mission_test.cc
  DEPS relayplan::planner relayplan::mission)
relayplan_cc_test(NAME lower_bound_test
  SRCS lower_bound_test.cc
  DEPS relayplan::planner relayplan::mission relayplan::grid)
relayplan_cc_test(NAME dispatch_policy_test
  SRCS dispatch_policy_test.cc
  DEPS relayplan::mission)
relayplan_cc_test(NAME task_graph_test
  SRCS task_graph_test.cc
  DEPS relayplan::planner relayplan::mission)
relayplan_cc_test(NAME path_detail_test
  SRCS path_detail_test.cc
  DEPS relayplan::planner relayplan::mission)
