relayplan_cc_test(NAME vda5050_test
  SRCS orders_test.cc
  DEPS relayplan::vda5050 relayplan::mission)
