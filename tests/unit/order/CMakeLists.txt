relayplan_cc_test(NAME order_tour_solver_test
  SRCS tour_solver_test.cc
  DEPS relayplan::order)
relayplan_cc_test(NAME order_cluster_order_test
  SRCS cluster_order_test.cc
  DEPS relayplan::order)
