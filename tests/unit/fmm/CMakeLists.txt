# tests for fmm
relayplan_cc_test(NAME fmm_test
  SRCS fast_marching_test.cc
  DEPS relayplan::fmm)
