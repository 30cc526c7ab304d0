relayplan_cc_test(NAME travel_table_test
  SRCS travel_table_test.cc
  DEPS relayplan::travel relayplan::relay relayplan::comm relayplan::grid)
