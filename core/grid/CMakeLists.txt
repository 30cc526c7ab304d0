relayplan_cc_library(NAME grid
  HDRS occupancy_grid.h
  SRCS occupancy_grid.cc
  DEPS relayplan::common
  PRIVATE_DEPS OpenSSL::Crypto)
