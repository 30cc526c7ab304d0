# relayplan::grid_digest: DESIGN.md's grid digest, the one implementation
# (OpenSSL only; relayplan::proto computes it on the wire message with it).
relayplan_cc_library(NAME grid_digest
  HDRS grid_digest.h
  SRCS grid_digest.cc
  PRIVATE_DEPS OpenSSL::Crypto)

relayplan_cc_library(NAME grid
  HDRS occupancy_grid.h map_loader.h office_map.h scenarios.h
  SRCS occupancy_grid.cc map_loader.cc office_map.cc scenarios.cc
  DEPS relayplan::common
  PRIVATE_DEPS relayplan::grid_digest yaml-cpp PNG::PNG)
