# Only with libmosquitto (dispatch/ builds relayplan::vehicle_state then).
if(TARGET relayplan::vehicle_state)
  relayplan_cc_benchmark(NAME dispatch_benchmark
    SRCS dispatch_benchmark.cc
    DEPS relayplan::planner relayplan::vda5050 relayplan::vehicle_state relayplan::grid absl::strings)
endif()
