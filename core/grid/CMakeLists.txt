relayplan_cc_library(NAME grid
  HDRS occupancy_grid.h map_loader.h office_map.h scenarios.h
  SRCS occupancy_grid.cc map_loader.cc office_map.cc scenarios.cc
  DEPS relayplan::common
  PRIVATE_DEPS OpenSSL::Crypto yaml-cpp PNG::PNG)
