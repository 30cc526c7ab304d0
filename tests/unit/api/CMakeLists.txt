relayplan_cc_test(NAME api_test
  SRCS grid_digest_test.cc grid_conversion_test.cc relay_tree_conversion_test.cc strategy_test.cc
       order_conversion_test.cc plan_conversion_test.cc request_conversion_test.cc
       status_details_test.cc json_test.cc message_json_test.cc
  DEPS relayplan::api relayplan::proto relayplan::grid relayplan::grid_digest relayplan::testing)
