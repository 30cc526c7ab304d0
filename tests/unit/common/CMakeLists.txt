relayplan_cc_test(NAME common_test
  SRCS allocator_tuning_test.cc bad_input_test.cc json_string_test.cc parallel_for_test.cc stop_condition_test.cc
  DEPS relayplan::allocator_tuning relayplan::common relayplan::json_string)
