relayplan_cc_test(NAME comm_test
  SRCS line_of_sight_model_test.cc
  DEPS relayplan::comm relayplan::grid Threads::Threads)
