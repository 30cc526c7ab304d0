relayplan_cc_benchmark(NAME fmm_benchmark
  SRCS fmm_benchmark.cc
  DEPS relayplan::fmm relayplan::grid)
