relayplan_cc_test(NAME team_test
  SRCS team_admission_test.cc
  DEPS relayplan::team relayplan::grid)
