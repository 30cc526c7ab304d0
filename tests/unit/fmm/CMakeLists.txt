# tests for fmm
relayplan_cc_test(NAME fmm_test
  SRCS fast_marching_test.cc obstacle_distance_test.cc path_descent_test.cc field_cache_test.cc
  DEPS relayplan::fmm relayplan::grid Threads::Threads)
