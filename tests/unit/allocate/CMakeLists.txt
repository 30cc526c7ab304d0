relayplan_cc_test(NAME allocate_linear_assignment_test
  SRCS linear_assignment_test.cc brute_force.h
  DEPS relayplan::allocate)
relayplan_cc_test(NAME allocate_relay_priority_test
  SRCS relay_priority_test.cc brute_force.h
  DEPS relayplan::allocate)
relayplan_cc_test(NAME allocate_reassign_test
  SRCS reassign_test.cc
  DEPS relayplan::allocate)
