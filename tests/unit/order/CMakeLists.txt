relayplan_cc_test(NAME order_tour_solver_test
  SRCS tour_solver_test.cc
  DEPS relayplan::order)
