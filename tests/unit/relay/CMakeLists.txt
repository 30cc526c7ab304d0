relayplan_cc_test(NAME relay_test
  SRCS relay_tree_test.cc
  DEPS relayplan::relay relayplan::grid)
