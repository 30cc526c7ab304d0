# relayplan::relay: maximum-connectivity relays, Voronoi-path chains, clusters
# (paper Sect. 4), and the independent tree validator.
relayplan_cc_library(NAME relay
  HDRS relay_tree.h relay_tree_builder.h relay_tree_validator.h
  SRCS relay_tree_builder.cc relay_tree_validator.cc
  DEPS relayplan::grid relayplan::comm relayplan::fmm relayplan::common absl::status absl::statusor absl::span
  PRIVATE_DEPS absl::strings absl::str_format absl::flat_hash_map)
